"""dqlesson.widgets.panel: the one slider factory, and a Panel built from parts (compute, draw,
static picture, animation) that keeps what a run produced in its documented attributes."""
import base64
import io
import math
import subprocess
import sys
import contextlib
import threading
import time
import types
import warnings
from unittest import mock

import ipywidgets
import numpy as np
import PIL.Image
import pytest

from dqlesson import drawing
from dqlesson.lessons import part1 as lesson
from dqlesson.widgets import Panel, Readout, slider


def test_slider_from_a_lesson_spec():
    theta = slider(lesson.FKM_THETA_SLIDER, "θ1 [rad]")
    assert (theta.min, theta.max, theta.step, theta.value) == (*lesson.FKM_THETA_SLIDER.range, lesson.FKM_THETA_SLIDER.step,
                                                               lesson.FKM_THETA_SLIDER.value)
    assert theta.readout_format == ".2f" and theta.continuous_update
    assert slider(lesson.CLOSED_LOOP_ETA_SLIDER, "η [1/s]", 50.0, continuous=False).value == 50.0
    with pytest.raises(ValueError, match=r"θ1 \[rad\] = 9.0 is outside its slider's range \[-8, 8\]"):
        slider(lesson.FKM_THETA_SLIDER, "θ1 [rad]", 9.0)
    with pytest.raises(TypeError, match="real number"):
        slider(lesson.FKM_THETA_SLIDER, "θ1 [rad]", "1")


def test_log_slider_spans_the_spec_in_decades():
    tau = slider(lesson.MAP_TAU_SLIDER, "sampling τ [s]", log=True)
    assert isinstance(tau, ipywidgets.FloatLogSlider)
    assert (tau.base ** tau.min, tau.base ** tau.max) == pytest.approx(lesson.MAP_TAU_SLIDER.range)
    assert tau.value == lesson.MAP_TAU_SLIDER.value


def counting_panel(ok, **parts):
    """A button panel whose compute doubles a gain and whose draw records what it drew."""
    drawn = []
    panel = Panel("demo", "Demo", {"gain": slider(lesson.DAMPING_SLIDER, "gain")}, [drawing.FigureView()],
                  compute=lambda values: Readout([f"gain {values['gain']:g}"], state={"twice": 2 * values["gain"]},
                                                 result=values["gain"]),
                  draw=drawn.append, **parts)
    return ok(panel), drawn


def test_button_panel_computes_on_construction_and_on_click_only(ok):
    panel, drawn = counting_panel(ok)
    assert len(drawn) == 1 and panel.state == {"twice": 2 * lesson.DAMPING_SLIDER.value}
    assert panel.run_button.description == "Run controller" and "dq-demo-panel" in panel.widget._dom_classes
    panel.sliders["gain"].value = 0.3
    assert len(drawn) == 1 and "press <b>Run controller</b>" in panel.message.value
    panel.run_button.click()
    assert len(drawn) == 2 and panel.result == 0.3 and panel.state["twice"] == pytest.approx(0.6)
    assert panel.message.value == "gain 0.3" and set(panel.timings) == {"compute", "draw", "total"}
    assert panel.summary() == "Demo: gain = 0.3 in [0.01, 0.5]; press 'Run controller' to re-run\ngain 0.3"


def fails_from_the_second_call(error, answer=None):
    """A callable that records its argument, answers ``answer(argument)`` once, then raises ``error``."""
    calls = []

    def call(argument):
        calls.append(argument)
        if len(calls) > 1:
            raise error
        return answer(argument) if answer else None

    call.calls = calls
    return call


def test_a_failing_draw_keeps_the_last_good_state(ok):
    draw = fails_from_the_second_call(ZeroDivisionError("no picture"))
    panel = ok(Panel("demo", "Demo", {"gain": slider(lesson.DAMPING_SLIDER, "gain")}, [drawing.FigureView()],
                     compute=lambda values: Readout(["fine"], result=values["gain"]), draw=draw))
    panel.sliders["gain"].value = 0.3
    panel.run_button.click()
    assert panel.error == "ZeroDivisionError: no picture" and "Error" in panel.message.value
    assert panel.result == lesson.DAMPING_SLIDER.value


def pixels(png_bytes):
    return np.asarray(PIL.Image.open(io.BytesIO(png_bytes)).convert("RGB"))


def test_static_picture_and_plain_text_for_pages_without_a_kernel(ok):
    panel, _ = counting_panel(ok, static=lambda p: b"\x89PNG static " + str(p.result).encode())
    bundle = panel._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    # what static gives (here no picture PIL can read, so it stays as it is)
    assert base64.b64decode(bundle["image/png"]) == f"\x89PNG static {lesson.DAMPING_SLIDER.value}".encode("latin1")
    assert bundle["text/plain"] == panel.summary() and "gain 0.1" in bundle["text/plain"]
    # by default: the main figure with the readouts written below it
    plain, _ = counting_panel(ok)
    figure, static = pixels(plain.views[0].png()), pixels(plain.static_png())
    assert static.shape[1] == figure.shape[1] and static.shape[0] > figure.shape[0]
    np.testing.assert_array_equal(static[:figure.shape[0]], figure)
    assert (static[figure.shape[0]:] < 128).any()  # the text "gain 0.1" under it


def test_a_panel_always_displays_even_when_its_picture_cannot_be_drawn(ok):
    def static(panel):
        raise OverflowError("a robot too long to draw")

    panel, _ = counting_panel(ok, static=static)
    bundle = panel._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert pixels(base64.b64decode(bundle["image/png"])).shape[0] > 0  # the message alone


def test_animated_panel_has_its_view_from_construction_and_scrubs(ok, lesson_robot, closed_run):
    animation = drawing.TrajectoryAnimation(lesson_robot, theta=[0.0], max_frames=10)
    view = animation.view
    panel = ok(Panel("anim", "Anim", {}, [view], compute=lambda values: Readout(["ran"], trajectory=closed_run),
                     draw=lambda readout: None, animation=animation))
    assert panel.views[0] is view and panel.trajectory is closed_run
    assert panel.frame.max == panel.play.max == 9 == panel.frame.value
    panel.frame.value = 0
    theta = closed_run.theta[0, 0]
    assert animation.robot_artist.links.get_xydata()[-1] == pytest.approx([math.cos(theta), math.sin(theta)])
    assert "frame" in panel.timings
    with pytest.raises(ValueError, match="views\\[0\\]"):
        Panel("anim", "Anim", {}, [drawing.FigureView()], compute=lambda values: Readout(),
              draw=lambda readout: None, animation=animation)


def test_a_failing_first_run_leaves_an_empty_animation_that_ignores_the_frame_slider(lesson_robot):
    animation = drawing.TrajectoryAnimation(lesson_robot)

    def compute(values):
        raise ValueError("theta0 out of range")

    panel = Panel("anim", "Anim", {}, [animation.view], compute=compute, draw=lambda readout: None,
                  animation=animation)
    assert panel.error == "ValueError: theta0 out of range" and panel.trajectory is None
    panel.show_frame(0)  # no run yet: nothing to show, no IndexError
    assert panel.error == "ValueError: theta0 out of range" and np.all(animation.frames == [])


def test_panels_draw_without_pyplot_or_a_backend():
    # the closed-loop panel draws the most: robot, animation, error plot and the static run summary
    code = ("import sys; from dqlesson import widgets; p = widgets.closed_loop_panel(); p.static_png(); "
            "print(p.error, 'matplotlib.pyplot' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == "None False\n"


# ---------------------------------------------------------------------- clicks from the browser
@contextlib.contextmanager
def browser_message():
    """The kernel handling a message from a widget in the browser (its parent message a comm_msg)."""
    parent = {"header": {"msg_type": "comm_msg", "msg_id": "click-1"}, "metadata": {}}
    kernel = types.SimpleNamespace(get_parent=lambda channel=None: parent)
    with mock.patch("IPython.get_ipython", lambda: types.SimpleNamespace(kernel=kernel)):
        yield


def browser_click(panel):
    """What a click in the browser does: the button's click, while the kernel handles a comm message."""
    with browser_message():
        panel.run_button.click()


def gated_panel(ok):
    """A button panel whose computation waits at ``gate`` (open at first) and records its input."""
    gate, computed, drawn = threading.Event(), [], []
    gate.set()

    def compute(values):
        assert gate.wait(10), "the test never opened the gate"
        computed.append(values["gain"])
        return Readout([f"gain {values['gain']:g}"], result=values["gain"])

    panel = ok(Panel("demo", "Demo", {"gain": slider(lesson.DAMPING_SLIDER, "gain")}, [drawing.FigureView()],
                     compute=compute, draw=lambda readout: drawn.append(readout.result)))
    computed.clear(), drawn.clear()
    return panel, gate, computed, drawn


def wait_until(condition, timeout=10):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.005)


def test_browser_clicks_during_a_run_do_not_pile_up_and_the_latest_settings_win(ok):
    panel, gate, computed, drawn = gated_panel(ok)
    gate.clear()
    browser_click(panel)  # returns at once: the run waits in its worker
    wait_until(lambda: panel.running)
    assert panel.run_button.description == "Running…" and computed == []
    for gain in (0.2, 0.3, 0.4):  # the student moves the slider and clicks again, three times
        panel.sliders["gain"].value = gain
        browser_click(panel)
    gate.set()
    wait_until(lambda: not panel.running)
    # the first run's settings were replaced while it computed: it is not drawn; one more run
    # with the latest settings follows, not three
    assert computed == [lesson.DAMPING_SLIDER.value, 0.4] and drawn == [0.4]
    assert panel.result == 0.4 and panel.message.value == "gain 0.4"
    assert panel.run_button.description == "Run controller"


def test_code_clicks_stay_synchronous(ok):
    panel, gate, computed, drawn = gated_panel(ok)
    panel.sliders["gain"].value = 0.3
    panel.run_button.click()  # tests, nbval, a notebook cell: done when click() returns
    assert computed == [0.3] and drawn == [0.3] and panel.result == 0.3 and not panel.running


def test_where_no_thread_can_start_a_browser_click_runs_at_once(ok, monkeypatch):
    panel, gate, computed, drawn = gated_panel(ok)

    def no_threads(self):
        raise RuntimeError("can't start new thread")  # Pyodide

    monkeypatch.setattr(threading.Thread, "start", no_threads)
    panel.sliders["gain"].value = 0.2
    browser_click(panel)
    assert drawn == [0.2] and not panel.running and panel.run_button.description == "Run controller"


def test_an_error_in_a_browser_started_run_is_shown_not_lost(ok):
    compute = fails_from_the_second_call(ZeroDivisionError("in the worker"), lambda values: Readout(["fine"]))
    panel = ok(Panel("demo", "Demo", {"gain": slider(lesson.DAMPING_SLIDER, "gain")}, [drawing.FigureView()],
                     compute=compute, draw=lambda readout: None))
    browser_click(panel)
    wait_until(lambda: not panel.running and len(compute.calls) == 2)
    assert panel.error == "ZeroDivisionError: in the worker" and "Error" in panel.message.value


@pytest.fixture
def thread_errors(monkeypatch):
    """Exceptions that escaped a thread (they would only reach the kernel's log)."""
    caught = []
    monkeypatch.setattr(threading, "excepthook", lambda args: caught.append(args.exc_value))
    return caught


def test_a_click_arriving_as_the_worker_finishes_is_not_lost(ok, monkeypatch):
    panel, gate, computed, drawn = gated_panel(ok)
    finishing, resume = threading.Event(), threading.Event()
    flags = panel._flags

    class Gate:  # the worker takes the flags lock to finish: a click arrives just before it does
        def __enter__(self):
            if threading.current_thread().name.startswith("dqlesson-") and not finishing.is_set():
                finishing.set()
                assert resume.wait(10)
            return flags.__enter__()

        def __exit__(self, *exc):
            return flags.__exit__(*exc)

    panel._flags = Gate()
    browser_click(panel)
    assert finishing.wait(10)
    panel.sliders["gain"].value = 0.3
    browser_click(panel)  # the worker has computed, and is about to stop
    resume.set()
    wait_until(lambda: not panel.running and drawn and drawn[-1] == 0.3)
    assert computed == [lesson.DAMPING_SLIDER.value, 0.3]


def test_re_executing_a_cell_during_a_browser_run_raises_nothing_in_the_worker(ok, thread_errors):
    panel, gate, computed, drawn = gated_panel(ok)
    gate.clear()
    browser_click(panel)
    wait_until(lambda: panel.running)
    panel.close()  # what re-executing the cell does to the panel it made before
    gate.set()
    wait_until(lambda: not panel.running)
    time.sleep(0.05)
    assert thread_errors == [] and drawn == [] and panel.widget is None


def test_live_sliders_do_not_wait_for_a_browser_run_and_warnings_stay_where_they_arise(ok):
    panel, gate, computed, drawn = gated_panel(ok)
    live = ok(Panel("live", "Live", {"gain": slider(lesson.DAMPING_SLIDER, "gain")}, [drawing.FigureView()], live=True,
                    compute=lambda values: Readout([f"live {values['gain']:g}"]), draw=lambda readout: None))
    gate.clear()
    browser_click(panel)
    wait_until(lambda: panel.running)
    # while the other run waits at its gate (10 s at most): had the slider waited for it, it would have ended
    live.sliders["gain"].value = 0.3
    assert live.message.value == "live 0.3" and panel.running
    with warnings.catch_warnings(record=True) as own:  # a student's cell warns meanwhile
        warnings.simplefilter("always")
        warnings.warn("the student's own warning")
    gate.set()
    wait_until(lambda: not panel.running)
    assert [str(w.message) for w in own] == ["the student's own warning"]
    assert "student" not in panel.message.value and "Warning" not in panel.message.value


def test_a_panel_shows_its_own_warnings_only_not_raw_numpy_ones(ok):
    from dqlesson.control import StabilityWarning

    def compute(values):
        with np.errstate(over="warn"):
            np.float64(10.0) ** 400  # "overflow encountered in scalar power"
        warnings.warn("eta * tau = 3 is beyond the limit", StabilityWarning)
        return Readout(["ran"])

    panel = ok(Panel("demo", "Demo", {}, [drawing.FigureView()], live=True, compute=compute, draw=lambda r: None))
    assert "beyond the limit" in panel.message.value and "overflow" not in panel.message.value
    panel.run()  # the same warning again: still shown (the filters would show it once)
    panel._guard(panel.run)
    assert panel.message.value.count("beyond the limit") == 1 and panel.error is None


def test_a_robot_calling_sys_exit_is_shown_in_the_panel():
    def compute(values):
        raise SystemExit(3)

    panel = Panel("demo", "Demo", {}, [drawing.FigureView()], live=True, compute=compute, draw=lambda r: None)
    assert panel.error.startswith("SystemExit") and "SystemExit(3)" in panel.message.value


def test_a_log_sliders_nan_message_gives_its_range_in_its_units():
    tau = slider(lesson.MAP_TAU_SLIDER, "sampling τ [s]", log=True)
    panel = Panel("demo", "Demo", {"tau": tau}, [drawing.FigureView()], live=True,
                  compute=lambda values: Readout(["ran"]), draw=lambda r: None)
    tau.value = float("nan")
    assert "in [0.0001, 0.01]" in panel.error, panel.error
