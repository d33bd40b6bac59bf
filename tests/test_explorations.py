"""Explorations: the maps' numbers against the theory (the panels: tests/test_widgets_explorations.py)."""
import math

import numpy as np
import pytest

from dqlesson import explorations as ex
from dqlesson.lessons import part1 as lesson
from dqlesson.kinematics import wrap_angle
from dqlesson.planar import PlanarRobot, TwoDofPlanarRobot

#: How close the runs' settling points must be to the predicted ones [rad or m].
SETTLED = 1e-3


def test_gain_map_boundary_is_the_effective_gain():
    etas, taus = np.linspace(1000, 3000, 41), np.array([0.001])
    gain_map = ex.gain_sampling_map(etas, taus)
    d = math.hypot(*ex.LESSON_TD[:2])
    assert gain_map.limit == pytest.approx(2 / d)
    g = etas * taus[0] * d  # the 1-DoF loop's discrete gain
    assert gain_map.converged[0, g < 1.9].all()
    assert not gain_map.converged[0, (g > 2.05) & (g < 2.6)].any()
    # a 2-DoF robot with a reachable target: the limit is eta tau = 2 itself
    two = ex.gain_sampling_map(etas, taus, robot=TwoDofPlanarRobot(1, 0.5), theta0=(0.3, 1.0), td=(0.6, 0.8, 0))
    assert two.limit == 2 and two.converged[0, etas * 0.001 < 1.5].all()
    assert not two.converged[0, (etas * 0.001 > 2.05)].any()


def test_final_points_nearest_unless_started_opposite():
    grid = np.linspace(-math.pi, math.pi, 37)
    final_map = ex.final_point_map(grid, grid, distance=1.5)
    opposite = np.isclose(np.abs(wrap_angle(grid[None, :] - grid[:, None])), math.pi)
    np.testing.assert_array_equal(final_map.stuck, opposite)
    assert np.all(np.abs(final_map.offset[~opposite]) < SETTLED)
    half = ex.stuck_half_width(1.5)
    band = ex.final_point_map(math.pi + np.array([0.5, 0.9, 1.1, 2.0]) * half, [0.0], distance=1.5)
    assert band.stuck[0].tolist() == [True, True, False, False]


def test_manipulability_and_null_space():
    theta = np.random.default_rng(5).uniform(-3, 3, (20, 2))
    np.testing.assert_allclose(ex.manipulability_at(TwoDofPlanarRobot(1.0, 0.5), theta),
                               0.5 * np.abs(np.sin(theta[:, 1])), atol=1e-12)
    three = PlanarRobot(lesson.REDUNDANT_LENGTHS)
    n = ex.null_space(three, lesson.REDUNDANT_REFERENCE)
    assert n.shape == (1, 3)
    np.testing.assert_allclose(three.translation_jacobian(lesson.REDUNDANT_REFERENCE) @ n[0], 0, atol=1e-12)
    assert ex.null_space(TwoDofPlanarRobot(1, 1), [0.2, 0.7]).shape == (0, 2)


def test_damping_bounds_the_speeds_beyond_the_reach():
    batch = ex.damping_comparison(0.1, 2.05)
    speeds = np.abs(batch.theta_dot).max(axis=(0, 2))
    assert not batch.converged[0] and batch.converged[1] and speeds[1] < 300 < 1e4 < speeds[0]
    assert batch.error_norm[-1, 1] == pytest.approx(0.05, abs=SETTLED)  # the nearest reachable point
    with pytest.raises(ValueError, match="damping .* must be a positive"):
        ex.damping_comparison(0.0)
