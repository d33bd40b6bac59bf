"""dqlesson.drawing.maps: the maps show the explorations' numbers (grey where a run did not
converge), the stability lines ητ = 2 and ητ = limit, and joint paths wrapped without jumps."""
import math

import numpy as np
import pytest
from matplotlib.figure import Figure

from dqlesson import drawing
from dqlesson.lessons import part1 as lesson
from dqlesson.explorations import FinalPointMap, GainSamplingMap

pytestmark = pytest.mark.usefixtures("close_figures")


def test_gain_map_greys_out_what_did_not_converge_and_draws_both_limits():
    eta, tau = np.geomspace(*lesson.ETA_GRID[:2], 3), np.geomspace(*lesson.TAU_GRID[:2], 2)
    converged = np.array([[True, True, False], [True, False, False]])
    gain_map = GainSamplingMap(eta, tau, np.arange(1, 7).reshape(2, 3), converged, limit=2.5, max_iterations=2000)
    ax = drawing.plot_gain_sampling_map(gain_map, point=(lesson.ETA, lesson.TAU))
    shown = ax.collections[0].get_array()
    assert list(np.ma.getmaskarray(shown).ravel()) == list(~converged.ravel())
    lines = {line.get_label(): line for line in ax.lines}
    assert lines[r"$\eta\tau = 2$"].get_ydata() == pytest.approx(2 / eta[[0, -1]])
    assert lines[r"$\eta\tau = 2.5$ (this target)"].get_ydata() == pytest.approx(2.5 / eta[[0, -1]])
    assert lines["chosen run"].get_xydata()[0] == pytest.approx([lesson.ETA, lesson.TAU])
    assert ax.get_xscale() == ax.get_yscale() == "log" and len(ax.figure.axes) == 2  # and its colour bar


def test_final_point_map_shows_the_offset_and_the_steps():
    grid = np.linspace(-math.pi, math.pi, 3)
    offset = np.array([[0.0, math.pi, -0.1], [0.2, 0.0, -math.pi], [0.0, 0.0, 0.0]])
    final_map = FinalPointMap(grid, grid, 0.8, offset, np.full((3, 3), 40), np.ones((3, 3), bool))
    left, right = drawing.plot_final_point_map(final_map)
    np.testing.assert_allclose(left.collections[0].get_array(), np.abs(offset))
    np.testing.assert_array_equal(right.collections[0].get_array(), np.full((3, 3), 40))
    assert "0.8 m" in left.figure.get_suptitle()


def test_manipulability_map_draws_paths_wrapped_and_broken_where_they_wrap():
    grid = np.linspace(-math.pi, math.pi, 5)
    w = np.abs(np.sin(grid))[:, None] * np.ones(5)
    path = np.array([[3.0, 0.0], [3.3, 0.1], [3.5, 0.2]])  # crosses θ1 = π
    ax = drawing.plot_manipulability_map(grid, grid, w, Figure().add_subplot(), paths=[path], labels=["run"])
    drawn = ax.lines[0].get_xydata()
    assert np.isnan(drawn[1]).all()  # the break where θ1 wraps
    assert drawn[[0, 2, 3]] == pytest.approx(np.c_[[3.0, 3.3 - 2 * math.pi, 3.5 - 2 * math.pi], [0, 0.1, 0.2]])
    assert ax.lines[1].get_xydata()[0] == pytest.approx(path[0])  # the start ■
    assert ax.get_legend().get_texts()[0].get_text() == "run"


def test_a_path_along_another_stays_visible():
    """Two runs that take the same joint path (Part 3's singularity panel, away from the
    singularity): path 0 solid and wider below, path 1 dashed on top, so both show."""
    path = np.array([[0.0, 1.6], [0.8, 1.0], [1.6, 0.0]])
    ax = drawing.plot_joint_paths([path, path], Figure().add_subplot(), labels=["pseudo-inverse", "damped"])
    first, second = (line for line in ax.lines if line.get_label() in ("pseudo-inverse", "damped"))
    assert (first.get_linestyle(), second.get_linestyle()) == ("-", "--")
    assert first.get_linewidth() > second.get_linewidth() and first.get_zorder() <= second.get_zorder()
