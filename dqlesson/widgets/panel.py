r"""The Panel and its parts: one slider factory, the :class:`Readout` a computation returns,
and :class:`Panel`, which wires sliders, a Run button, an animation and figures together.

A panel is built from parts and never changed afterwards: what it computes, how it draws,
its picture for pages without a kernel and its animation are given to the constructor.
Everything a run produces lands in the attributes documented on :class:`Panel`.

>>> from dqlesson.lessons.part1 import Slider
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
>>> panel.close()                     # widgets closed, figures freed

How a panel keeps up with a student:

* **Drawing only what changed.** Each view caches the background of its figure (axes,
  ticks, maps) and draws only the moving artists on it (see
  :class:`~dqlesson.drawing.FigureView`); a slider move costs about one PNG encoding.
* **Clicks that don't pile up.** A click on **Run controller** *in the browser* starts the
  run in a worker thread and returns at once, so the kernel keeps reading the sliders; a click
  while a run is going only marks the panel as stale, and when the run ends one more run
  starts with the latest settings (a run whose settings changed while it computed is not
  drawn at all). The button says "Running…" meanwhile. ``run_button.click()`` from code
  (tests, nbval, a notebook cell) runs synchronously, as does a browser click where no thread
  can start (Pyodide).
* **Bounded memory.** Re-executing the cell that made a panel closes the panel the cell made
  before (JupyterLab and Notebook 7 name the cell in each request); :meth:`Panel.close` frees
  a panel's widgets, figures and runs at once.
"""
from __future__ import annotations

import base64
import contextlib
import dataclasses
import html
import inspect
import math
import re
import threading
import time
import warnings
import weakref
from typing import Any, Callable

import ipywidgets as widgets

from .. import drawing
from . import _compat
from ..argcheck import check_real

__all__ = ["Panel", "Readout", "slider", "RunButton", "note"]

#: Width [px at scale 1] of the sliders' labels and of a slider with its label.
LABEL_PX, SLIDER_PX = 125, 440
#: Width [px at scale 1] of the frame slider, which shares a row with Run controller, ▶ and its label.
FRAME_PX = 260
#: The panels' text [px at scale 1]: JupyterLab's own 14 px (its widgets' default is 13 px).
TEXT_PX = 14


def _px(pixels):
    """A CSS width of ``pixels`` at scale 1, at the lecture scale (:func:`~dqlesson.drawing.set_scale`)."""
    return f"{round(pixels * drawing.get_scale())}px"


def label_width():
    """The sliders' label width at the current lecture scale (a CSS length)."""
    return _px(LABEL_PX)


#: A panel with more sliders than this sets them in two columns (so that a closed-loop panel
#: with its figures fits a 768-px-tall projector).
ONE_COLUMN = 3
#: The Run button's label, and what it says while a run is going.
RUN, RUNNING = "Run controller", "Running…"


def panel_css(scale):
    """The style of a panel made at lecture ``scale``: a message of several lines set at text
    spacing, not at the height of a widget row (a closed-loop panel fits a 768-px-tall screen);
    its text at ``TEXT_PX × scale`` px (the widgets' labels, readouts, buttons and messages all
    read ``--jp-widgets-font-size``), rows as much taller, and rows of controls and of pictures
    that wrap rather than clip when the page is narrow (browser zoom).

    >>> "--jp-widgets-font-size: 21px" in panel_css(1.5)
    True
    """
    key = _scale_class(scale)
    return (f"<style>.dq-panel .widget-html-content {{ line-height: 1.4; }}"
            f".dq-panel.{key} {{ --jp-widgets-font-size: {TEXT_PX * scale:g}px; font-size: {TEXT_PX * scale:g}px;"
            f" --jp-widgets-inline-height: {28 * scale:g}px; --jp-widgets-inline-width: {300 * scale:g}px;"
            f" --jp-widgets-inline-width-short: {150 * scale:g}px; --jp-widgets-slider-handle-size: {16 * scale:g}px;"
            f" --jp-widgets-readout-width: {64 * scale:g}px; }}"
            f".dq-panel.{key} .widget-readout {{ min-width: {64 * scale:g}px; overflow: visible; }}"
            f".dq-panel .dq-wrap {{ flex-wrap: wrap; }}</style>")


def _scale_class(scale):
    return f"dq-scale-{round(100 * scale)}"
#: The note added to the message when run-only sliders have moved since the last run.
STALE = ("<i>Settings changed: press <b>Run controller</b> to run the controller with them "
         "(the figures show the last run).</i>")


def note(title, text):
    """One line of a panel's message that says what went wrong in a run and what to change:
    ``title`` in bold ("Out of reach"), then ``text`` (HTML), in the panels' warning colour."""
    return f"<span style='color:#a15c00'><b>{html.escape(title)}</b> — {text}</span>"


def _decimals(step):
    """Decimals a readout needs to show a multiple of ``step``: 0.01 → 2, 0.05 → 2, 1 → 0."""
    return max(0, -math.floor(math.log10(step)))


def slider(spec, description, value=None, *, log=False, continuous=True):
    """An ipywidgets slider for a :class:`dqlesson.lessons.part1.Slider` ``spec`` (range, step, default).

    ``value`` replaces the spec's default (it must lie in the range: else a ValueError that
    names it). ``log=True`` gives a ``FloatLogSlider`` over [low, high] whose step is in
    decades. ``continuous=False`` reports a value only when the student lets go.
    """
    value = spec.value if value is None else check_real(value, description)
    if not spec.low <= value <= spec.high:
        raise ValueError(f"{description} = {value!r} is outside its slider's range [{spec.low:g}, {spec.high:g}]")
    common = dict(value=value, step=spec.step, description=description, continuous_update=continuous,
                  style={"description_width": label_width()}, layout=widgets.Layout(width=_px(SLIDER_PX)))
    if log:
        return widgets.FloatLogSlider(min=math.log10(spec.low), max=math.log10(spec.high), base=10,
                                      readout_format=".3g", **common)
    made = widgets.FloatSlider(min=spec.low, max=spec.high, readout_format=f".{_decimals(spec.step)}f", **common)
    made.observe(lambda change: _snap(made, spec), names="value")  # first observer: before any run
    return made


def _on_grid(value, origin, step):
    """True when ``value`` is ``origin`` plus a whole number of ``step`` (to rounding)."""
    k = (value - origin) / step
    return abs(k - round(k)) < 1e-6


def _snap(control, spec):
    """Put a value typed into the readout (13.88 for a step of 0.1) on the step's grid (13.9), so
    that the panel computes with the number it shows. A value on the slider's own grid (low + k
    step, where a drag lands) or on the step's (k step: −1.0 on a slider from −π) is left as it is."""
    value = control.value
    if not (isinstance(value, (int, float)) and math.isfinite(value)):
        return  # refused with its name by Panel.values
    if _on_grid(value, spec.low, spec.step) or _on_grid(value, 0.0, spec.step):
        return
    snapped = min(max(round(round(value / spec.step) * spec.step, _decimals(spec.step)), spec.low), spec.high)
    if snapped != value:
        control.value = snapped


@dataclasses.dataclass(frozen=True)
class Readout:
    """What one computation of a panel produced (the panel copies it into its attributes).

    ``lines``: the message, one HTML line each; ``state``: the panel's own numbers (the IK
    solutions, ṫ, the arrows' vectors, ...), becomes ``panel.state``; ``trajectory``: the run
    to animate and summarise, becomes ``panel.trajectory``; ``result``: any other result (a
    map, a batch of runs), becomes ``panel.result``; ``frame_notes``: one short text per sample
    of the trajectory (e.g. the constraints active there), added to the frame slider's label at
    the frame shown.
    """

    lines: tuple = ()
    state: dict = dataclasses.field(default_factory=dict)
    trajectory: Any = None
    result: Any = None
    frame_notes: Any = None


class RunButton(widgets.Button):
    """The **Run controller** button: ``run_button.click()`` from code (a cell, a test, nbval)
    runs the panel synchronously; a click in the browser (the kernel is then handling a widget
    message, :func:`~dqlesson.widgets._compat.from_browser`) starts it in a worker thread."""


# ---------------------------------------------------------------------- one panel per cell execution
#: cell id -> (the request that last made panels there, weak references to those panels)
_PANELS_OF_CELL: dict = {}


def _register(panel):
    """Close the panels an earlier execution of the current cell made; remember this one."""
    where = _compat.current_cell()
    if where is None:
        return
    cell, request = where
    previous_request, previous = _PANELS_OF_CELL.get(cell, (None, []))
    if previous_request != request:
        for ref in previous:
            old = ref()
            if old is not None:
                old.close()
        previous = []
    previous.append(weakref.ref(panel))
    _PANELS_OF_CELL[cell] = (request, previous)


# ---------------------------------------------------------------------- warnings, per thread
class _WarningRouter:
    """Warnings of a panel's run go to that panel's message, and only those.

    While at least one panel run is going, ``warnings.showwarning`` (the documented hook) is this
    router, and an ``"always"`` filter for the package's own warnings sits first in the filters
    (a warning the student saw before still reaches the panel). A warning raised in the thread
    of a run goes to that run's list; any other (a student's own cell, another thread) goes on
    to the hook that was installed before. No lock is held during a run, so a live slider never
    waits for another panel's run.
    """

    def __init__(self):
        self._local = threading.local()
        self._lock = threading.Lock()
        self._active = 0
        self._previous = None
        self._filter = None

    def __call__(self, message, category, filename, lineno, file=None, line=None):
        sink = getattr(self._local, "sink", None)
        if sink is not None:
            sink.append(warnings.WarningMessage(message, category, filename, lineno, file, line))
        elif self._previous is not None:
            self._previous(message, category, filename, lineno, file, line)

    @contextlib.contextmanager
    def capture(self):
        """Collect the warnings of the calling thread in the list it yields."""
        sink, outer = [], getattr(self._local, "sink", None)
        with self._lock:
            if self._active == 0:
                self._previous = warnings.showwarning
                warnings.showwarning = self
                warnings.filterwarnings("always", module=r"dqlesson(\.|$)")
                self._filter = warnings.filters[0]
            self._active += 1
        self._local.sink = sink
        try:
            yield sink
        finally:
            self._local.sink = outer
            with self._lock:
                self._active -= 1
                if self._active == 0:
                    if warnings.showwarning is self:  # unless someone replaced it meanwhile
                        warnings.showwarning = self._previous
                    if self._filter in warnings.filters:
                        warnings.filters.remove(self._filter)
                    self._previous = self._filter = None


_ROUTER = _WarningRouter()


def _own(warning):
    """True for a warning of the package's own (StabilityWarning, ...): a panel shows these and
    leaves out raw ones ("overflow encountered in power"), whose cause its message explains."""
    return (getattr(warning.category, "__module__", "") or "").split(".")[0] == "dqlesson"


def _snapped(change):
    """True for the change of a value that :func:`_snap` has since replaced (its run is done)."""
    new = change["new"]
    return isinstance(new, (int, float)) and math.isfinite(new) and new != change["owner"].value


def _accepts_progress(compute):
    """True when ``compute`` takes a second argument (the panel's :meth:`Panel.report_progress`)."""
    try:
        parameters = list(inspect.signature(compute).parameters.values())
    except (TypeError, ValueError):
        return False
    positional = [p for p in parameters if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    return len(positional) >= 2 or any(p.kind is p.VAR_POSITIONAL for p in parameters)


def _bounds(s):
    """The range of a slider in its own units (a log slider keeps its exponents in min/max)."""
    return (s.base ** s.min, s.base ** s.max) if isinstance(s, widgets.FloatLogSlider) else (s.min, s.max)


def _lines(message):
    """A message's lines as plain text: its ``<br>``-separated lines, each row of a table (a matrix) on its own."""
    return [text for text in map(_plain, re.split(r"<br>|</tr>", message)) if text.strip()]


def _plain(line):
    """One message line without HTML: sub/superscripts as _x/^x, entities decoded."""
    line = re.sub(r"<sub>(.*?)</sub>", r"_\1", line)
    line = re.sub(r"<sup>(.*?)</sup>", r"^\1", line)
    line = line.replace("<table", " <table")
    return html.unescape(re.sub(r"<[^>]+>", "", line))


class Panel:
    r"""The widgets of one section, computing and drawing through the callables it is given.

    Parameters
    ----------
    name : the panel's name; the box gets the CSS class ``dq-<name>-panel``
    title : shown in bold above the sliders and in :meth:`summary`
    sliders : dict name -> ipywidgets slider (see :func:`slider`)
    views : list of :class:`~dqlesson.drawing.FigureView`; ``views[0]`` is the main figure
    compute : ``compute(values) -> Readout``, values = :meth:`values`; numbers only, no drawing
        (``compute(values, progress)`` for a long one: it calls ``progress(fraction, text)``)
    draw : ``draw(readout)``: draws a Readout into the views; no numbers computed
    live : True: every slider change computes and draws (no button); False: the sliders take
        effect on **Run controller**
    static : ``static(panel) -> bytes``, the PNG for pages without a kernel (default: the
        figures side by side, :func:`~dqlesson.drawing.side_by_side`); the message is added below
        it as text
    animation : a :class:`~dqlesson.drawing.TrajectoryAnimation` whose ``view`` is
        ``views[0]``; each run is shown in it, with Play/frame widgets to scrub through it
    message_beside : True: the message sits to the right of the pictures (a read-out of
        matrices beside the arm, so the arm and its sliders share one screen), else above them

    The panel computes and draws once on construction; whatever that first run does (an
    error included), the panel shows its controls and its message. Layout: more than
    ``ONE_COLUMN`` sliders go in two columns; Run controller, ▶ and the frame slider share one
    row (both rows wrap rather than clip on a narrow page); the images sit side by side at scale
    1, each keeping its share of the notebook's width (so a controller panel fits a
    768-px-tall screen), and at their own, larger size at a larger lecture scale (wrapping
    below each other). The panel's text is ``TEXT_PX`` px times the scale. Only the package's own warnings reach the
    message (a raw numpy "overflow" does not; neither does a warning of another thread or cell).

    Attributes
    ----------
    sliders, views, animation : as given
    images : one ``ipywidgets.Image`` per view; ``output`` is ``images[0]``
    figure : the main matplotlib Figure (``views[0].figure``)
    message : ``ipywidgets.HTML``: the last Readout's lines, warnings, or the error
    run_button : the **Run controller** :class:`RunButton` (None for a live panel)
    progress, progress_label : the bar and text beside it that show how far a run got, shown
        only while one goes (None for a live panel); see :meth:`report_progress`
    play, frame : ``ipywidgets.Play`` and the frame slider (None without an animation);
        ``frame_label`` says "frame i of n" and which sample it shows (the slider has no readout)
    trajectory, result, state : from the last Readout that was computed and drawn without an
        error (None, None, {} before the first); the images always show this Readout
    error : ``"Type: message"`` of the error the message shows, or None (the two always agree)
    timings : seconds of the last ``"compute"``, ``"draw"`` (drawing and PNG encoding),
        ``"frame"`` and ``"total"`` (a whole run)
    running : True while a run started from the browser is going
    closed : True after :meth:`close`
    widget : the ``ipywidgets.VBox`` shown in the notebook
    """

    def __init__(self, name: str, title: str, sliders: dict, views: list, *, compute: Callable[[dict], Readout],
                 draw: Callable[[Readout], None], live: bool = False, static: Callable[[Panel], bytes] | None = None,
                 animation=None, message_beside: bool = False):
        if animation is not None and (not views or views[0] is not animation.view):
            raise ValueError("the animation's view must be the panel's main view, views[0]")
        self.name, self.title = name, title
        self.sliders, self.views, self.animation = sliders, list(views), animation
        self._compute, self._draw, self._static = compute, draw, static
        self._beside = message_beside
        self.scale = drawing.get_scale()
        self.images = [widgets.Image(format="png", layout=self._image_layout(view)) for view in self.views]
        self.output = self.images[0] if self.images else None
        self.message = widgets.HTML(layout=widgets.Layout(min_height="2em"))
        # no icon: its glyph would become part of the button's accessible name
        self.run_button = None if live else RunButton(description=RUN, button_style="primary")
        # a run that takes a while shows how far it got (hidden between runs)
        self.progress = None if live else widgets.FloatProgress(value=0.0, min=0.0, max=1.0, description="",
                                                                 layout=widgets.Layout(display="none", width="160px"))
        self.progress_label = None if live else widgets.HTML(layout=widgets.Layout(display="none"))
        self._reports = _accepts_progress(compute)
        self.play = self.frame = self._link = self.frame_label = self._frame_box = None
        if animation is not None:
            self.play = widgets.Play(min=0, max=0, value=0, interval=60, description="Play")
            # no readout: the label beside it says "frame i of n" and the sample shown
            self.frame = widgets.IntSlider(min=0, max=0, value=0, description="frame", continuous_update=True,
                                           readout=False,
                                           style={"description_width": "auto"},
                                           layout=widgets.Layout(width=_px(FRAME_PX)))
            self._link = widgets.jslink((self.play, "value"), (self.frame, "value"))
            self.frame_label = widgets.HTML()  # frame i of n: t = kτ (sample k + 1 of N)
        self.trajectory = self.result = None
        self.state = {}
        self.error = None
        self.timings = {}
        self.running = self.closed = False
        self._shown = None          # the Readout the images show
        self._lines = ""            # the message without the stale note
        self._quiet = False         # while the frame widgets are pointed at a new run
        self._lock = threading.RLock()          # held while the figures are drawn and shown
        self._flags = threading.Lock()          # guards running and _pending
        self._pending = False       # settings changed while a browser-started run was going
        self._last_values = None    # the settings of the last run shown, and how often they repeated
        self._repeats = 0
        self._heading = widgets.HTML(f"{panel_css(self.scale)}<b>{html.escape(self.title)}</b>")
        self.widget = self._box()
        self._connect(live)
        _register(self)
        self._guard(self.run)

    def _image_layout(self, view):
        """Each picture at its own size in CSS pixels (the figure's inches × its dpi: larger at a
        larger lecture scale). At scale 1 the pictures stay side by side, each shrunk to its share
        of the notebook's width if need be (a controller panel fits a 768-px-tall screen); at a
        larger scale they keep their size and wrap below each other when the row is full."""
        widths = [v.figure.get_size_inches()[0] for v in self.views]
        inches, _ = view.figure.get_size_inches()
        pixels = f"{round(inches * view.dpi)}px"
        if self.scale <= 1:
            return widgets.Layout(width=pixels, max_width=f"{100 * inches / sum(widths):.2f}%", height="auto")
        return widgets.Layout(width=pixels, max_width="100%", height="auto")

    def _box(self):
        controls = [self._heading]
        sliders = list(self.sliders.values())
        self._columns = []
        if len(sliders) > ONE_COLUMN:
            half = (len(sliders) + 1) // 2
            self._columns = [widgets.VBox(sliders[:half]), widgets.VBox(sliders[half:])]
            controls.append(widgets.HBox(self._columns))
            controls[-1].add_class("dq-wrap")  # one column when two do not fit (zoom)
            self._columns.append(controls[-1])
        else:
            controls += sliders
        actions = [part for part in (self.run_button, self.progress, self.progress_label, self.play, self.frame,
                                     self.frame_label) if part is not None]
        if actions:
            self._frame_box = widgets.HBox(actions, layout=widgets.Layout(align_items="center"))
            self._frame_box.add_class("dq-wrap")
            controls.append(self._frame_box)
        if self._beside:  # a long read-out (matrices) to the right of the pictures, not above them
            self.message.layout.flex = "1 1 320px"
            self.message.layout.margin = "0 0 0 1em"
            self._image_box = widgets.HBox([*self.images, self.message])
            parts = [*controls, self._image_box]
        else:
            self._image_box = widgets.HBox(self.images)
            parts = [*controls, self.message, self._image_box]
        if self.scale > 1 or self._beside:
            self._image_box.add_class("dq-wrap")
        box = widgets.VBox(parts)
        box.add_class(f"dq-{self.name}-panel")
        box.add_class("dq-panel")
        box.add_class(_scale_class(self.scale))
        return box

    def _connect(self, live):
        if live:  # from the browser in a worker, which draws the latest values only (a drag's are coalesced)
            for s in self.sliders.values():
                # a value snapped to the grid (see _snap) has run already: skip the unsnapped one
                s.observe(lambda change: None if _snapped(change) else (
                    self._browser_click() if _compat.from_browser() else self._guard(self.run)), names="value")
        else:
            self.run_button.on_click(lambda _: self._browser_click() if _compat.from_browser() else self._guard(self.run))
            for s in self.sliders.values():  # run-only sliders: say that the figure is now stale
                s.observe(lambda _: self._stale(), names="value")
        if self.frame is not None:
            self.frame.observe(lambda change: self._guard(self.show_frame, change["new"], message=False),
                               names="value")

    # ------------------------------------------------------------------ what a page shows
    @property
    def figure(self):
        """The main matplotlib Figure (None once closed)."""
        return self.views[0].figure if self.views else None

    def values(self):
        """The sliders' current values, name -> float; a value that is not a finite number (a NaN
        set from code) is refused with a ValueError that names its slider."""
        values = {}
        for name, s in self.sliders.items():
            value = s.value
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                low, high = _bounds(s)
                raise ValueError(f"{s.description} = {value!r}: a slider takes finite numbers in "
                                 f"[{low:g}, {high:g}]")
            values[name] = value
        return values

    def _repr_mimebundle_(self, include=None, exclude=None, **kwargs):
        bundle = self.widget._repr_mimebundle_(**kwargs) or {}
        bundle["text/plain"] = self.summary()
        try:
            bundle["image/png"] = base64.b64encode(self.static_png()).decode("ascii")
        except Exception:  # noqa: BLE001 - a picture that cannot be made never hides the panel
            pass
        return bundle

    def summary(self):
        """Plain text of the panel's controls and message (what a page without widgets shows as text)."""
        parts = [f"{n} = {s.value:g} in [{_bounds(s)[0]:g}, {_bounds(s)[1]:g}]" for n, s in self.sliders.items()]
        run = "; press 'Run controller' to re-run" if self.run_button is not None else "; live"
        lines = [f"{self.title}: {', '.join(parts)}{run}"]
        lines += _lines(self.message.value)
        return "\n".join(lines)

    def static_png(self) -> bytes:
        """PNG of the current state for pages without a kernel: the figures side by side as the
        panel shows them (or ``static``'s picture), with the message below them as text."""
        lines = _lines(self.message.value)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # what a picture of a failed run warns is in the message
                picture = self._static(self) if self._static is not None else drawing.side_by_side(
                    [view.png() for view in self.views])
        except Exception:  # noqa: BLE001 - e.g. a robot too long to draw: the message still shows
            picture = None
        return drawing.with_caption(picture, lines)

    # ------------------------------------------------------------------ callbacks
    def run(self, superseded: Callable[[], bool] = lambda: False):
        """Compute with the sliders' values, draw, and show the result (the button's and, for a
        live panel, every slider's callback). Nothing is kept from a run that fails or is
        interrupted: the images, ``trajectory`` and the message keep showing the last good run.
        ``superseded()`` True after the computation drops its result (newer settings)."""
        compute = self._compute
        if self.closed or compute is None:
            return
        start = time.perf_counter()
        values = self.values()
        readout = compute(values, self.report_progress) if self._reports else compute(values)
        computed = time.perf_counter()
        self.report_progress(1.0, "drawing…")
        if superseded():
            return
        with self._lock:
            if self.closed:  # the cell was executed again while this run computed
                return
            try:
                pictures = self._picture(readout)
            except BaseException:
                self._redraw_shown()
                raise
            for image, picture in zip(self.images, pictures):
                image.value = picture
            self._shown = readout
            self.trajectory, self.result, self.state = readout.trajectory, readout.result, readout.state
            lines = list(readout.lines)
            if self.run_button is not None:
                if values == self._last_values:  # a click that changes nothing still answers
                    self._repeats += 1
                    lines.append(f"<i>Run again with the same settings ({self._repeats + 1} runs): the same "
                                 "result — move a slider to see another.</i>")
                else:
                    self._repeats = 0
                self._last_values = values
            self._set_message("<br>".join(lines))
            if self.animation is not None:
                self._set_frames()
        end = time.perf_counter()
        self.timings.update(compute=computed - start, draw=end - computed, total=end - start)

    def _picture(self, readout):
        """Draw a Readout into the views and return their PNGs (no widget is touched)."""
        if self.animation is not None:
            self.animation.set_trajectory(readout.trajectory, target=readout.trajectory.td)
        self._draw(readout)
        return [view.png() for view in self.views]

    def _redraw_shown(self):
        """Point the figures back at the Readout the images show (after a failed or interrupted draw)."""
        if self._shown is None:
            return
        try:
            self._picture(self._shown)
        except BaseException:  # noqa: BLE001 - the images still show the last good run
            pass

    def show_frame(self, i):
        """Show frame ``i`` of the animation (the Play/frame slider's callback). Ignored while a
        run is being drawn (the frame belongs to the run that is about to be replaced)."""
        if self._quiet or self.closed or self.animation.trajectory is None:
            return
        if not self._lock.acquire(blocking=False):
            return
        try:
            if self.closed:
                return
            start = time.perf_counter()
            self.animation.show(int(i))
            self.images[0].value = self.views[0].png()
            for view in self.animation.cursor_views:  # the time plots mark the frame
                self.images[self.views.index(view)].value = view.png()
            self.frame_label.value = self._frame_text()
            self.timings["frame"] = time.perf_counter() - start
        finally:
            self._lock.release()

    def _browser_click(self):
        """A click on Run controller (or, on a live panel, a slider's move) in the browser: run in a
        worker, or mark the running one stale — the worker then runs once more, with the latest
        values, so the moves of a drag that arrive while it draws are drawn as one."""
        if self.closed:
            return
        with self._flags:
            if self.running:
                self._pending = True
                return
            self.running, self._pending = True, False
        try:
            threading.Thread(target=self._work, name=f"dqlesson-{self.name}-run", daemon=True).start()
        except RuntimeError:  # no threads here (Pyodide): run now
            self._work()

    def _work(self):
        """Run until no newer settings are waiting; the button says Running… meanwhile."""
        try:
            self._busy(True)
            while True:
                self._guard(self.run, lambda: self._pending)
                with self._flags:  # a click now either finds the run going, or starts its own
                    if self.closed or not self._pending:
                        self.running = False
                        break
                    self._pending = False
        finally:
            with self._flags:
                self.running = False
            self._busy(False)

    def _busy(self, busy):
        button = self.run_button  # None once closed (close() may run in another thread)
        if button is not None and not self.closed:
            button.description = RUNNING if busy else RUN
            button.button_style = "warning" if busy else "primary"
            bar, label = self.progress, self.progress_label
            if bar is not None:
                bar.value = 0.0
                label.value = "computing…" if busy else ""
                bar.layout.display = label.layout.display = "" if busy else "none"

    def report_progress(self, fraction, text=None):
        """Show how far a run got: ``fraction`` in [0, 1] on the bar beside Run controller, and
        ``text`` ("3 of 8 rows of runs") beside it. A computation that takes a second argument gets
        this method as it (``compute(values, progress)``); a live panel has no bar."""
        bar, label = self.progress, self.progress_label
        if bar is None or self.closed:
            return
        bar.value = min(max(float(fraction), 0.0), 1.0)
        if text is not None:
            label.value = html.escape(text)

    def _guard(self, action, *args, message=True):
        """Run a callback; any exception or warning goes to the message, never to the log.

        ``message=False``: a callback that shows no message of its own (a frame) leaves the
        message and ``error`` as they are when it succeeds. An interruption (Ctrl-C, the
        kernel's stop button) is shown like an error; the panel keeps its last good run.
        """
        if self.closed:
            return
        busy = self.run_button is not None and action == self.run and not self.running
        if busy:
            self._busy(True)
        caught = []
        try:
            if message:
                with _ROUTER.capture() as caught:
                    action(*args)
            else:  # a frame: nothing in it warns
                action(*args)
        except (Exception, KeyboardInterrupt, SystemExit) as exc:  # noqa: BLE001 - shown, kept in error
            if isinstance(exc, KeyboardInterrupt):
                exc = KeyboardInterrupt("interrupted; the figures show the last complete run")
            elif isinstance(exc, SystemExit):  # e.g. a student's robot calling sys.exit() or exit()
                exc = SystemExit(f"SystemExit({exc.code!r}) raised during the run: the panel kept going")
            if not self.closed:
                self._show_error(exc)
            return
        finally:
            if busy:
                self._busy(False)
        caught = [w for w in caught if _own(w)]
        if not message or self.closed:
            return
        self.error = None
        if caught:
            notes = "".join(f"<br><span style='color:#a15c00'><b>Warning</b> — {html.escape(str(w.message))}"
                            f"</span>" for w in caught)
            self._set_message(self._lines + notes)

    def _show_error(self, exc):
        self.error = f"{type(exc).__name__}: {exc}"
        self._set_message(f"<span style='color:#b00020'><b>Error</b> — {html.escape(self.error)}</span>")

    def _set_message(self, lines):
        self._lines = lines
        self.message.value = lines

    def _stale(self):
        if self.closed:
            return
        with self._flags:
            if self.running:
                self._pending = True
        self.message.value = (self._lines + "<br>" if self._lines else "") + STALE

    def _frame_text(self):
        """The frame slider's label: "frame i of n" and its sample, and the Readout's note there."""
        title, notes, k = self.animation.frame_title(), getattr(self._shown, "frame_notes", None), self.animation.k
        return f"{title}; {html.escape(notes[k], quote=False)}" if title and notes is not None and k is not None else title

    def _set_frames(self):
        """Point the Play/frame widgets at the new run's last frame (drawn already)."""
        last = len(self.animation.frames) - 1
        self._quiet = True
        try:
            self.play.max = self.frame.max = last
            self.play.value = self.frame.value = last
            self.frame_label.value = self._frame_text()
        finally:
            self._quiet = False

    # ------------------------------------------------------------------ the end
    def close(self):
        """Close the panel's widgets (with their layouts and styles) and free its figures and
        runs: the panel shows nothing afterwards, and what still refers to it (IPython's ``Out``)
        holds only this empty shell. Re-executing the cell that made a panel does this for the
        panel it made before."""
        if self.closed:
            return
        self.closed = True
        with self._lock:
            parts = [*self.sliders.values(), *self.images, self.message, self.run_button, self.progress,
                     self.progress_label, self.play, self.frame,
                     self.frame_label, self._link, self._heading, self._frame_box, self._image_box, self.widget,
                     *self._columns]
            for part in parts:
                if part is None:
                    continue
                for own in (getattr(part, "layout", None), getattr(part, "style", None)):
                    if isinstance(own, widgets.Widget):
                        own.close()
                part.close()
            for view in self.views:
                view.close()
            self.sliders, self.views, self.images = {}, [], []
            self.output = self.message = self.run_button = self.play = self.frame = self.frame_label = None
            self.progress = self.progress_label = None
            self._link = self._heading = self._frame_box = self._image_box = self.widget = None
            self.trajectory = self.result = self._shown = None
            self.state, self._lines = {}, ""
            self._compute = self._draw = self._static = None
            self.animation = None
