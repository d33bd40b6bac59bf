r"""The Panel and its parts: one slider factory, the :class:`Readout` a computation returns,
and :class:`Panel`, which wires sliders, a Run button, an animation and figures together.

A panel is built from parts and never changed afterwards: what it computes, how it draws,
its picture for pages without a kernel and its animation are given to the constructor.
Everything a run produces lands in the attributes documented on :class:`Panel`.

>>> from dqlesson.lesson import Slider
>>> from dqlesson.drawing import FigureView
>>> gain = slider(Slider(1.0, 3.0, 0.5, 2.0), "gain")
>>> gain.value, gain.readout_format
(2.0, '.1f')
>>> panel = Panel("demo", "Twice the gain", {"gain": gain}, [FigureView(figsize=(1, 1))], live=True,
...               compute=lambda values: Readout([f"2 × gain = {2 * values['gain']:g}"]),
...               draw=lambda readout: None)
>>> gain.value = 2.5                  # a student moves the slider: the panel computes anew
>>> panel.message.value, panel.error
('2 × gain = 5', None)
"""
from __future__ import annotations

import base64
import dataclasses
import html
import math
import time
import warnings
from typing import Any, Callable

import ipywidgets as widgets

from ..argcheck import check_real

__all__ = ["Panel", "Readout", "slider"]

#: Width of the sliders' labels and of a slider with its label.
LABEL_WIDTH, SLIDER_WIDTH = "110px", "460px"


def _decimals(step):
    """Decimals a readout needs to show a multiple of ``step``: 0.01 → 2, 0.05 → 2, 1 → 0."""
    return max(0, -math.floor(math.log10(step)))


def slider(spec, description, value=None, *, log=False, continuous=True):
    """An ipywidgets slider for a :class:`dqlesson.lesson.Slider` ``spec`` (range, step, default).

    ``value`` replaces the spec's default (it must lie in the range: else a ValueError that
    names it). ``log=True`` gives a ``FloatLogSlider`` over [low, high] whose step is in
    decades. ``continuous=False`` reports a value only when the student lets go.
    """
    value = spec.value if value is None else check_real(value, description)
    if not spec.low <= value <= spec.high:
        raise ValueError(f"{description} = {value!r} is outside its slider's range [{spec.low:g}, {spec.high:g}]")
    common = dict(value=value, step=spec.step, description=description, continuous_update=continuous,
                  style={"description_width": LABEL_WIDTH}, layout=widgets.Layout(width=SLIDER_WIDTH))
    if log:
        return widgets.FloatLogSlider(min=math.log10(spec.low), max=math.log10(spec.high), base=10,
                                      readout_format=".3g", **common)
    return widgets.FloatSlider(min=spec.low, max=spec.high, readout_format=f".{_decimals(spec.step)}f", **common)


@dataclasses.dataclass(frozen=True)
class Readout:
    """What one computation of a panel produced (the panel copies it into its attributes).

    ``lines``: the message, one HTML line each; ``state``: the panel's own numbers (the IK
    solutions, ṫ, the arrows' vectors, ...), becomes ``panel.state``; ``trajectory``: the run
    to animate and summarise, becomes ``panel.trajectory``; ``result``: any other result (a
    map, a batch of runs), becomes ``panel.result``.
    """

    lines: tuple = ()
    state: dict = dataclasses.field(default_factory=dict)
    trajectory: Any = None
    result: Any = None


class Panel:
    r"""The widgets of one section, computing and drawing through the callables it is given.

    Parameters
    ----------
    name : the panel's name; the box gets the CSS class ``dq-<name>-panel``
    title : shown in bold above the sliders and in :meth:`summary`
    sliders : dict name -> ipywidgets slider (see :func:`slider`)
    views : list of :class:`~dqlesson.drawing.FigureView`; ``views[0]`` is the main figure
    compute : ``compute(values) -> Readout``, values = :meth:`values`; numbers only, no drawing
    draw : ``draw(readout)``: draws a Readout into the views; no numbers computed
    live : True: every slider change computes and draws (no button); False: the sliders take
        effect on **Run controller**
    static : ``static(panel) -> bytes``, the PNG for pages without a kernel (default: the
        main figure)
    animation : a :class:`~dqlesson.drawing.TrajectoryAnimation` whose ``view`` is
        ``views[0]``; each run is shown in it, with Play/frame widgets to scrub through it

    The panel computes and draws once on construction.

    Attributes
    ----------
    sliders, views, animation : as given
    images : one ``ipywidgets.Image`` per view; ``output`` is ``images[0]``
    figure : the main matplotlib Figure (``views[0].figure``)
    message : ``ipywidgets.HTML``: the last Readout's lines, warnings, or the error
    run_button : the **Run controller** button (None for a live panel)
    play, frame : ``ipywidgets.Play`` and the frame slider (None without an animation)
    trajectory, result, state : from the last Readout that was computed and drawn without an
        error (None, None, {} before the first)
    error : ``"Type: message"`` of the exception the last callback showed, or None
    timings : seconds of the last ``"compute"``, ``"draw"`` (draw and render) and ``"frame"``
    widget : the ``ipywidgets.VBox`` shown in the notebook
    """

    def __init__(self, name: str, title: str, sliders: dict, views: list, *, compute: Callable[[dict], Readout],
                 draw: Callable[[Readout], None], live: bool = False, static: Callable[[Panel], bytes] | None = None,
                 animation=None):
        if animation is not None and (not views or views[0] is not animation.view):
            raise ValueError("the animation's view must be the panel's main view, views[0]")
        self.name, self.title = name, title
        self.sliders, self.views, self.animation = sliders, list(views), animation
        self._compute, self._draw, self._static = compute, draw, static
        self.images = [widgets.Image(format="png", layout=widgets.Layout(max_width="100%")) for _ in self.views]
        self.output = self.images[0]
        self.message = widgets.HTML(layout=widgets.Layout(min_height="2em"))
        # no icon: its glyph would become part of the button's accessible name
        self.run_button = None if live else widgets.Button(description="Run controller", button_style="primary")
        self.play = self.frame = None
        if animation is not None:
            self.play = widgets.Play(min=0, max=0, value=0, interval=60, description="Play")
            self.frame = widgets.IntSlider(min=0, max=0, value=0, description="frame", continuous_update=True,
                                           style={"description_width": LABEL_WIDTH},
                                           layout=widgets.Layout(width=SLIDER_WIDTH))
            widgets.jslink((self.play, "value"), (self.frame, "value"))
        self.trajectory = self.result = None
        self.state = {}
        self.error = None
        self.timings = {}
        self._quiet = False  # while the frame widgets are pointed at a new run
        self.widget = self._box()
        self._connect(live)
        self._guard(self.run)

    def _box(self):
        controls = [widgets.HTML(f"<b>{html.escape(self.title)}</b>"), *self.sliders.values()]
        if self.run_button is not None:
            controls.append(self.run_button)
        if self.play is not None:
            controls.append(widgets.HBox([self.play, self.frame]))
        box = widgets.VBox([*controls, self.message, widgets.HBox(self.images)])
        box.add_class(f"dq-{self.name}-panel")
        return box

    def _connect(self, live):
        if live:
            for s in self.sliders.values():
                s.observe(lambda _: self._guard(self.run), names="value")
        else:
            self.run_button.on_click(lambda _: self._guard(self.run))
            for s in self.sliders.values():  # run-only sliders: say that the figure is now stale
                s.observe(lambda _: self._guard(self._stale), names="value")
        if self.frame is not None:
            self.frame.observe(lambda change: self._guard(self.show_frame, change["new"]), names="value")

    # ------------------------------------------------------------------ what a page shows
    @property
    def figure(self):
        """The main matplotlib Figure."""
        return self.views[0].figure

    def values(self):
        """The sliders' current values, name -> float."""
        return {name: s.value for name, s in self.sliders.items()}

    def _repr_mimebundle_(self, include=None, exclude=None, **kwargs):
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = self.summary()
        bundle["image/png"] = base64.b64encode(self.static_png()).decode("ascii")
        return bundle

    def summary(self):
        """Plain text of the panel's controls (what a page without widgets shows as text)."""
        def bounds(s):  # a log slider keeps its exponents in min/max
            return (s.base ** s.min, s.base ** s.max) if isinstance(s, widgets.FloatLogSlider) else (s.min, s.max)

        parts = [f"{n} = {s.value:g} in [{bounds(s)[0]:g}, {bounds(s)[1]:g}]" for n, s in self.sliders.items()]
        run = "; press 'Run controller' to re-run" if self.run_button is not None else "; live"
        return f"{self.title}: {', '.join(parts)}{run}"

    def static_png(self) -> bytes:
        """PNG of the current state for pages without a kernel (the main figure unless ``static`` was given)."""
        return self._static(self) if self._static is not None else self.views[0].png()

    # ------------------------------------------------------------------ callbacks
    def run(self):
        """Compute with the sliders' values, draw, and show the result (the button's and, for a
        live panel, every slider's callback). Nothing is kept from a run that fails."""
        start = time.perf_counter()
        readout = self._compute(self.values())
        computed = time.perf_counter()
        if self.animation is not None:
            self.animation.set_trajectory(readout.trajectory, target=readout.trajectory.td)
        self._draw(readout)
        self._render()
        self.trajectory, self.result, self.state = readout.trajectory, readout.result, readout.state
        self.message.value = "<br>".join(readout.lines)
        if self.animation is not None:
            self._set_frames()
        self.timings.update(compute=computed - start, draw=time.perf_counter() - computed)

    def show_frame(self, i):
        """Show frame ``i`` of the animation (the Play/frame slider's callback)."""
        if self._quiet or self.animation.trajectory is None:
            return
        start = time.perf_counter()
        self.animation.show(int(i))
        self._render(0)
        self.timings["frame"] = time.perf_counter() - start

    def _guard(self, action, *args):
        """Run a callback; any exception or warning goes to the message, never to the log."""
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                action(*args)
        except Exception as exc:  # noqa: BLE001 - shown to the student, kept in self.error
            self.error = f"{type(exc).__name__}: {exc}"
            self.message.value = (f"<span style='color:#b00020'><b>Error</b> — "
                                  f"{html.escape(self.error)}</span>")
            return
        self.error = None
        if caught:
            notes = "".join(f"<br><span style='color:#a15c00'><b>Warning</b> — {html.escape(str(w.message))}"
                            f"</span>" for w in caught)
            self.message.value += notes

    def _render(self, *indices):
        """Put the views' PNGs into their Image widgets (all, or those given)."""
        for i in indices or range(len(self.views)):
            self.images[i].value = self.views[i].png()

    def _stale(self):
        self.message.value = "Settings changed: press <b>Run controller</b> to run the controller with them."

    def _set_frames(self):
        """Point the Play/frame widgets at the new run's last frame (drawn already)."""
        last = len(self.animation.frames) - 1
        self._quiet = True
        try:
            self.play.max = self.frame.max = last
            self.play.value = self.frame.value = last
        finally:
            self._quiet = False
