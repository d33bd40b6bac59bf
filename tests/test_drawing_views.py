"""dqlesson.drawing.views: off-screen figures render the same bytes for the same state, leave
pyplot alone, and importing dqlesson.drawing imports no matplotlib."""
import subprocess
import sys

import matplotlib.pyplot as plt
import pytest
from matplotlib.figure import Figure

from dqlesson import drawing


def test_figure_view_renders_the_same_png_for_the_same_state(lesson_robot):
    figures = plt.get_fignums()
    view = drawing.FigureView()
    drawing.plot_robot(lesson_robot, 0.4, view.ax)
    first = view.png()
    assert first.startswith(b"\x89PNG") and view.png() == first
    assert plt.get_fignums() == figures  # not a pyplot figure


def test_figure_view_reset_gives_an_empty_figure_of_the_same_layout():
    view = drawing.FigureView(figsize=(4, 2), ncols=2)
    old = view.figure
    view.figure.colorbar(view.ax.pcolormesh([[0, 1]]), ax=view.ax)
    assert len(view.figure.axes) == 3
    view.reset()
    assert view.figure is not old and len(view.figure.axes) == 2 == len(view.axes)
    assert tuple(view.figure.get_size_inches()) == (4, 2)


def test_new_axes_keeps_given_axes_and_makes_a_figure_for_none(close_figures):
    ax = Figure().add_subplot()
    assert drawing.new_axes(ax) == [ax]
    made = drawing.new_axes(None, nrows=3, figsize=(5, 6), sharex=True)
    assert len(made) == 3 and made[0].figure in map(plt.figure, plt.get_fignums())
    assert made[1].get_shared_x_axes().joined(made[0], made[1])


def test_importing_drawing_imports_no_matplotlib():
    code = "import sys, dqlesson.drawing; print(sorted(m for m in sys.modules if m.startswith('matplotlib')))"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == "[]\n"
