r"""Interactive panels of the lesson: sliders, a "Run controller" button, animations.

The only part of the package that imports ipywidgets. One function per section of the
lesson (:mod:`~dqlesson.widgets.part1`; Parts 2–4: :mod:`~dqlesson.widgets.part2`,
:mod:`~dqlesson.widgets.part3`, :mod:`~dqlesson.widgets.part4`) and of the explorations
(:mod:`~dqlesson.widgets.explorations`) returns a :class:`Panel`
(:mod:`~dqlesson.widgets.panel`); showing it in a notebook (the last expression of a cell)
displays the live widgets and, for pages without a kernel (GitHub, a saved notebook), a
static PNG of the state it was displayed in, plus a short plain-text summary.

Every panel is driven like a student drives it, in a notebook and in tests alike::

    panel = closed_loop_panel()
    panel.sliders["tx"].value = 1.5
    panel.run_button.click()
    panel.trajectory.converged, panel.message.value

A callback never loses an exception: whatever goes wrong (bad input, a warning, a bug) is
shown in ``panel.message`` and kept in ``panel.error``. Figures are off-screen matplotlib
figures rendered into ``ipywidgets.Image`` views (no Output widgets, no pyplot state).

**For a lecture**, ``widgets.set_scale(1.5)`` before the panels' cells (or ``DQLESSON_SCALE=1.5``
in the environment of ``jupyter lab`` or ``voila``) makes every panel half as large again on
screen (:func:`~dqlesson.drawing.views.set_scale`): its pictures are shown at their own, larger
size (wrapping below each other where a row is full), and its sliders, labels, buttons and
messages grow with them (text of 14 px at scale 1, 21 px at 1.5). Rows of controls wrap
rather than clip at a high browser zoom.
"""
from .explorations import final_point_panel, gain_sampling_panel, redundancy_panel, singularity_panel
from .part1 import (closed_loop_panel, closed_loop_report, dkm_panel, fkm_panel, idkm_panel, ikm_panel,
                     open_loop_panel)
from ..drawing.views import get_scale, set_scale
from .panel import Panel, Readout, RunButton, slider

__all__ = ["Panel", "fkm_panel", "ikm_panel", "dkm_panel", "idkm_panel", "open_loop_panel",
           "closed_loop_panel", "closed_loop_report", "gain_sampling_panel", "final_point_panel",
           "singularity_panel", "redundancy_panel", "Readout", "slider", "RunButton", "set_scale", "get_scale"]
