"""A live panel dragged in the browser draws in a worker, and the moves that arrive while it draws
are drawn as one, with the latest values; from code (a cell, a test) a move is still drawn at once;
and the panels' PNG encoder gives PIL's pixels."""
import io
import threading

import numpy as np
import PIL.Image
import pytest

from dqlesson import drawing
from dqlesson.lessons import part1 as lesson
from dqlesson.widgets import Panel, Readout, slider

from .test_widgets_panel import browser_message, wait_until  # the kernel handling a message from the browser


def live_panel(ok):
    """A live panel whose drawing waits at ``gate`` (open at first) and records what it drew."""
    gate, drawn = threading.Event(), []
    gate.set()

    def draw(readout):
        assert gate.wait(10), "the test never opened the gate"
        drawn.append(readout.result)

    panel = ok(Panel("demo", "Demo", {"gain": slider(lesson.DAMPING_SLIDER, "gain")}, [drawing.FigureView()],
                     compute=lambda values: Readout([f"gain {values['gain']:g}"], result=values["gain"]), draw=draw,
                     live=True))
    drawn.clear()
    return panel, gate, drawn


def test_a_drag_from_the_browser_draws_the_first_and_the_latest_move_only(ok):
    panel, gate, drawn = live_panel(ok)
    gate.clear()
    with browser_message():
        panel.sliders["gain"].value = 0.2          # returns at once: the drawing waits in its worker
        wait_until(lambda: panel.running)
        for gain in (0.3, 0.4, 0.5):               # the drag goes on while it draws
            panel.sliders["gain"].value = gain
    gate.set()
    wait_until(lambda: not panel.running)
    # the move being drawn when the others came is finished, then one more with the latest value
    # follows, not three
    assert drawn[-1] == 0.5 and 0.3 not in drawn and 0.4 not in drawn and len(drawn) <= 2
    assert panel.result == 0.5 and panel.message.value == "gain 0.5" and panel.error is None


def test_a_move_from_code_is_drawn_at_once(ok):
    panel, _, drawn = live_panel(ok)
    for gain in (0.2, 0.3):
        panel.sliders["gain"].value = gain
        assert drawn[-1] == gain and panel.result == gain and not panel.running


def test_an_error_in_a_dragged_panel_is_shown(ok):
    panel, _, _ = live_panel(ok)
    panel._compute = lambda values: 1 / 0
    with browser_message():
        panel.sliders["gain"].value = 0.2
    wait_until(lambda: not panel.running and panel.error is not None)
    assert panel.error.startswith("ZeroDivisionError") and "Error" in panel.message.value


@pytest.mark.parametrize("size", [(2.8, 2.1), (3.9, 3.9), (3.33, 2.47)])
def test_the_encoder_gives_the_pixels_pil_reads_back(size):
    view = drawing.FigureView(figsize=size, dpi=100)
    view.ax.plot([0, 1, 0.3], [0, 1, 0.8], color="tab:red")
    view.ax.set_title("θ₁ = 0.5 rad")
    view.png()  # draws the canvas
    canvas = view.figure.canvas
    png = drawing.encode_png(canvas)
    width, height = canvas.get_width_height(physical=True)
    expected = np.asarray(canvas.buffer_rgba())[:, :, :3]
    image = PIL.Image.open(io.BytesIO(png))
    assert image.format == "PNG" and image.mode == "RGB" and image.size == (width, height)
    assert np.array_equal(np.asarray(image), expected)
    assert drawing.encode_png(canvas) == png     # same pixels, same bytes
