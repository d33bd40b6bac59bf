"""Every live picture equals a picture drawn from scratch for the same settings (issue 26, item 1).

Each panel of Parts 1–4 is driven the way a student drives it: every control is set to its
lowest, highest and a middle value in turn (a Run-button panel is run after each), and after
each change every figure of the panel is checked for three things:

* the PNG the panel shows equals the PNG of the same figure drawn anew, with no cached
  background (a legend or an axis left over from an earlier run would differ), up to a few
  antialiased pixels where an axis tile meets a spine;
* every legend entry has the colour of a curve of its axes carrying the same label (the
  legend's palette is the curves' palette: no joint drawn grey that the legend calls blue);
* the y-limits of a time plot (x label "time …") hold every finite value drawn on it (curves and bounds) and are
  not more than ten times wider than the values (limits from the data shown, not from a run
  before).
"""
import io
import itertools

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from PIL import Image

from dqlesson import widgets
from dqlesson.widgets import part2, part3

pytest.importorskip("quadprog")
from dqlesson.widgets import part4  # noqa: E402


def _controls(panel):
    """(name, control, values to try) for every control of the panel."""
    for name, control in panel.sliders.items():
        if hasattr(control, "options") and not hasattr(control, "step"):  # a Choice: each option
            values = [value for _, value in control.options]
        else:
            values = [control.max, control.min, control.min + (control.max - control.min) * 0.37]
            if hasattr(control, "base"):  # a log slider: exponents
                values = [control.base ** v for v in values]
        yield name, control, values


def _legend_colours_match(ax):
    legend = ax.get_legend()
    if legend is None:
        return []
    curves = {}
    for line in ax.get_lines():
        curves.setdefault(line.get_label(), set()).add(to_rgba(line.get_color()))
    wrong = []
    for handle, text in zip(legend.legend_handles, legend.get_texts()):
        if not hasattr(handle, "get_color"):
            continue
        label = text.get_text()
        if label in curves and to_rgba(handle.get_color()) not in curves[label]:
            wrong.append(f"legend {label!r} is {handle.get_color()}, its curve {sorted(curves[label])}")
    return wrong


def _limits_follow_data(ax):
    if not ax.get_xlabel().startswith("time") or ax.get_yscale() != "linear":
        return []
    values = np.concatenate([np.asarray(line.get_ydata(), float) for line in ax.get_lines()
                             if line.get_visible() and len(line.get_ydata()) > 1
                             and (line.get_transform() is ax.transData        # a curve,
                                  or line.get_transform() == ax.get_yaxis_transform())]   # a bound (axhline);
                            or [np.zeros(0)])                                  # not a cursor in axes units
    values = values[np.isfinite(values)]
    if values.size == 0:
        return []
    low, high = sorted(ax.get_ylim())
    span = max(values.max() - values.min(), 1e-9)
    problems = []
    if values.min() < low - 1e-9 * span or values.max() > high + 1e-9 * span:
        problems.append(f"y-limits {low:.3g} … {high:.3g} clip the data {values.min():.3g} … {values.max():.3g}")
    if high - low > 10 * span + 1e-6:
        problems.append(f"y-limits {low:.3g} … {high:.3g} far wider than the data {values.min():.3g} … "
                        f"{values.max():.3g}")
    return problems


#: Pixels in which a picture drawn on cached backgrounds and tiles may differ from one drawn anew:
#: where an axis tile meets a spine, antialiasing can differ in a pixel or two per tick. A
#: stale legend entry or curve differs in hundreds.
STRAY_PIXELS = 16


def changed_pixels(first, second):
    """How many pixels of two PNGs of one size differ visibly (by more than 30 over R, G and B)."""
    a, b = (np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int) for png in (first, second))
    if a.shape != b.shape:
        return a.size
    return int(np.count_nonzero(np.abs(a - b).sum(axis=-1) > 30))


def picture_problems(panel):
    """What is wrong with the pictures the panel shows now (empty when nothing is)."""
    problems = []
    for i, view in enumerate(panel.views):
        shown = panel.images[i].value
        live = view.png()
        view.invalidate()
        fresh = view.png()
        changed = changed_pixels(live, fresh)
        if changed > STRAY_PIXELS:
            problems.append(f"view {i}: the picture drawn on a cached background differs from one drawn anew "
                            f"in {changed} pixels")
        if shown != fresh and panel.animation is None:
            problems.append(f"view {i}: the image shown is not the figure's current picture")
        for ax in view.figure.axes:
            problems += [f"view {i}: {p}" for p in _legend_colours_match(ax) + _limits_follow_data(ax)]
    return problems


PANELS = {
    "fkm": widgets.fkm_panel, "ikm": widgets.ikm_panel, "dkm": widgets.dkm_panel, "idkm": widgets.idkm_panel,
    "open-loop": widgets.open_loop_panel, "closed-loop": widgets.closed_loop_panel,
    "dh-fkm": part2.dh_fkm_panel,
    "translation-control": lambda: part2.pose_control_panel("translation"),
    "pose-control": lambda: part2.pose_control_panel("pose"),
    "posture": part3.posture_panel, "damping": part3.damping_panel, "plot-u": part3.plot_u_panel,
    "redundancy": widgets.redundancy_panel,
    "joint-limits": part4.joint_limit_panel, "walls": part4.walls_panel, "entry-sphere": part4.entry_sphere_panel,
}


@pytest.mark.parametrize("name", sorted(PANELS))
def test_every_control_redraws_a_true_picture(name):
    panel = PANELS[name]()
    try:
        assert panel.error is None, panel.error
        problems = [f"at start: {p}" for p in picture_problems(panel)]
        for control_name, control, values in _controls(panel):
            for value in values:
                control.value = value
                if panel.run_button is not None:
                    panel.run_button.click()
                if panel.error is not None:  # a setting the panel refuses says so; nothing to compare
                    continue
                problems += [f"{control_name} = {control.value:g}: {p}" for p in picture_problems(panel)]
        assert not problems, "\n".join(itertools.islice(problems, 12))
    finally:
        panel.close()


def test_plot_u_colours_and_limits_after_damping_and_start():
    """The issue's case: after a change of damping or start the fastest joint keeps its legend
    colour and the y-limits follow the new data (±20 rad/s damped, not ±300)."""
    panel = part3.plot_u_panel()
    try:
        first = list(panel.views[0].ax.get_ylim())
        panel.sliders["damping"].value = 1.0
        ax = panel.views[0].ax
        colours = [line.get_color() for line in ax.get_lines()]
        assert colours == [f"C{j}" for j in range(len(colours))]
        fastest = np.abs(panel.state["run"].u[:panel.state["samples"]]).max()
        low, high = ax.get_ylim()
        assert max(abs(low), abs(high)) < 2 * fastest < max(abs(v) for v in first)
        assert not picture_problems(panel)
    finally:
        panel.close()


#: ipywidgets' label font (13 px; DejaVu Sans here, as in headless Chromium) and its margins (4 px each side).
_LABEL_FONT_PX, _LABEL_PADDING_PX = 13, 8


@pytest.mark.parametrize("name", sorted(PANELS))
def test_every_control_s_label_fits_its_width(name):
    """A label wider than its box is cut with an ellipsis ("bottom wall y…" was): every slider's and switch's
    description, measured in the label font, fits the description width the panel gives it."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath
    font = FontProperties(family="DejaVu Sans", size=_LABEL_FONT_PX)
    panel = PANELS[name]()
    try:
        cut = []
        for control_name, control, _ in _controls(panel):
            width = control.style.description_width
            if not control.description or not width.endswith("px"):
                continue
            text = TextPath((0, 0), control.description, prop=font).get_extents().width
            if text + _LABEL_PADDING_PX > float(width[:-2]):
                cut.append(f"{control_name}: {control.description!r} is {text:.0f} px + padding, the label {width}")
        assert not cut, "\n".join(cut)
    finally:
        panel.close()


@pytest.mark.parametrize("name,control,values", [
    ("damping", "damping", (0.5, 0.1, 0.01, 0.2)),        # the legend names λ: drawn on the background
    ("plot-u", "percentage", (40.0, 50.0, 60.0, 80.0)),   # limits and title follow the samples: tiles
])
def test_a_new_setting_draws_no_new_background(name, control, values):
    """A Run (or a move) that changes only what the background need not show draws none: the figures'
    full draws (a log axis's ticks cost 200 ms) stay where they were, and the pictures stay true."""
    panel = PANELS[name]()
    try:
        panel.sliders[control].value = values[0]
        if panel.run_button is not None:
            panel.run_button.click()
        drawn = [view.backgrounds_drawn for view in panel.views]
        for value in values[1:]:
            panel.sliders[control].value = value
            if panel.run_button is not None:
                panel.run_button.click()
            assert panel.error is None, panel.error
        assert [view.backgrounds_drawn for view in panel.views] == drawn
        assert not picture_problems(panel)  # (it draws each picture anew to compare)
    finally:
        panel.close()
