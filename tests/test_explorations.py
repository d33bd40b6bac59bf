"""Explorations: the maps' numbers against the theory, and the panels driven like a student."""
import math

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from dqlesson import widgets as panels
from dqlesson import explorations as ex
from dqlesson.control import StabilityWarning, closed_loop_position_control
from dqlesson.robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot


def test_gain_map_boundary_is_the_effective_gain():
    etas, taus = np.linspace(1000, 3000, 41), np.array([0.001])
    gain_map = ex.gain_sampling_map(etas, taus)
    d = math.hypot(0.16, -0.78)
    assert gain_map.limit == pytest.approx(2 / d)
    g = etas * 0.001 * d  # the 1-DoF loop's discrete gain
    assert gain_map.converged[0, g < 1.9].all()
    assert not gain_map.converged[0, (g > 2.05) & (g < 2.6)].any()
    # a 2-DoF robot with a reachable target: the limit is eta tau = 2 itself
    two = ex.gain_sampling_map(etas, taus, robot=TwoDofPlanarRobot(1, 0.5), theta0=(0.3, 1.0), td=(0.6, 0.8, 0))
    assert two.limit == 2 and two.converged[0, etas * 0.001 < 1.5].all()
    assert not two.converged[0, (etas * 0.001 > 2.05)].any()


def test_final_points_nearest_unless_started_opposite():
    grid = np.linspace(-math.pi, math.pi, 37)
    final_map = ex.final_point_map(grid, grid, distance=1.5)
    opposite = np.isclose(np.abs(np.angle(np.exp(1j * (grid[None, :] - grid[:, None])))), math.pi)
    np.testing.assert_array_equal(final_map.stuck, opposite)
    assert np.all(np.abs(final_map.offset[~opposite]) < 1e-3)
    half = ex.stuck_half_width(1.5)
    band = ex.final_point_map(math.pi + np.array([0.5, 0.9, 1.1, 2.0]) * half, [0.0], distance=1.5)
    assert band.stuck[0].tolist() == [True, True, False, False]


def test_manipulability_and_null_space():
    theta = np.random.default_rng(5).uniform(-3, 3, (20, 2))
    np.testing.assert_allclose(ex.manipulability(TwoDofPlanarRobot(1.0, 0.5), theta),
                               0.5 * np.abs(np.sin(theta[:, 1])), atol=1e-12)
    three = PlanarRobot([1.0, 0.7, 0.5])
    n = ex.null_space(three, [0.3, 0.6, 0.9])
    assert n.shape == (1, 3)
    np.testing.assert_allclose(three.translation_jacobian([0.3, 0.6, 0.9]) @ n[0], 0, atol=1e-12)
    assert ex.null_space(TwoDofPlanarRobot(1, 1), [0.2, 0.7]).shape == (0, 2)


def test_damping_bounds_the_speeds_beyond_the_reach():
    batch = ex.damping_comparison(0.1, 2.05)
    speeds = np.abs(batch.theta_dot).max(axis=(0, 2))
    assert not batch.converged[0] and batch.converged[1] and speeds[1] < 300 < 1e4 < speeds[0]
    assert batch.error_norm[-1, 1] == pytest.approx(0.05, abs=1e-3)  # the nearest reachable point
    with pytest.raises(ValueError, match="damping"):
        ex.damping_comparison(0.0)


def _figure_texts(figure):
    return " ".join(ax.get_title() for ax in figure.axes)


def test_gain_panel_runs_the_chosen_point():
    panel = panels.gain_sampling_panel()
    assert "converged after" in panel.message.value and panel.result.eta == 200.0
    panel.sliders["eta"].value = 2400.0
    panel.sliders["tau"].value = 0.001
    panel.run_button.click()
    with pytest.warns(StabilityWarning):
        expected = closed_loop_position_control(OneDofPlanarRobot(1.0), 1.38841, (0.16, -0.78, 0), eta=2400.0,
                                                tau=0.001, max_iterations=2000)
    assert panel.result.iterations == expected.iterations and panel.result.converged == expected.converged
    assert "Warning" in panel.message.value and "eta * tau = 2.4" in panel.message.value
    assert "2.4e+03" in _figure_texts(panel.figure) or "2400" in _figure_texts(panel.figure)


def test_final_point_panel_follows_the_distance():
    panel = panels.final_point_panel()
    assert panel.result.distance == 0.8
    panel.sliders["distance"].value = 1.5
    panel.run_button.click()
    assert panel.result.distance == 1.5 and "farthest point" in panel.message.value
    assert panel.result.stuck.sum() == 122 and "1.5 m" in panel.figure.texts[0].get_text()


def test_singularity_panel_damping_slider():
    panel = panels.singularity_panel()
    panel.sliders["target_y"].value = 2.05
    panel.sliders["damping"].value = 0.2
    panel.run_button.click()
    assert panel.result.damping.tolist() == [0.0, 0.2] and panel.result.td[0, 1] == 2.05
    assert "damped" in panel.message.value and len(panel.figure.axes) >= 3


def test_redundancy_panel_uses_the_chosen_posture():
    panel = panels.redundancy_panel()
    for name, value in zip(["theta1", "theta2", "theta3"], [-0.5, 2.0, 1.0]):
        panel.sliders[name].value = value
    panel.run_button.click()
    np.testing.assert_allclose(panel.result.run(1).theta[0], [-0.5, 2.0, 1.0])
    assert panel.result.converged.all() and "null-space" in panel.message.value


def test_panel_shows_errors_in_its_message():
    panel = panels.final_point_panel()
    drawn = panel.result
    panel.sliders["distance"].min = 0.0
    panel.sliders["distance"].value = 0.0  # the target at the base: no direction, the map refuses it
    panel.run_button.click()
    assert "ValueError" in panel.message.value and "distance" in panel.message.value
    assert panel.result is drawn  # the last good result stays


def test_explorations_panels_show_a_static_figure_and_their_ranges():
    panel = panels.gain_sampling_panel()
    bundle = panel._repr_mimebundle_()
    assert bundle["image/png"] and "eta = 200 in [10, 5000]" in bundle["text/plain"]
    assert "tau = 0.001 in [0.0001, 0.01]" in bundle["text/plain"]
