"""The closed-loop panel of the homework solution notebook (built here as the notebook builds it,
for the homework's 2-DoF robot; nbval runs the notebook itself), driven as a student drives it:
defaults, Run controller, a target beyond the reach, a new θ(0). Every run is compared with
calling the controller directly with the same numbers."""
import math

import numpy as np
import pytest

from dqlesson import widgets
from dqlesson.control import SPEED_GROWTH, closed_loop_position_control
from dqlesson.planar import TwoDofPlanarRobot



@pytest.fixture
def panel():
    """The panel exactly as the solution notebook builds it."""
    return ok(widgets.closed_loop_panel(TwoDofPlanarRobot(1, 1), theta0=(0, math.pi / 2), td=(0, 2)))


def ok(panel):
    """No exception was caught and shown by the panel."""
    assert panel.error is None, panel.error
    assert "Error" not in panel.message.value, panel.message.value
    return panel


def run(panel):
    panel.run_button.click()
    return ok(panel).trajectory


def assert_same_run(actual, theta0, td):
    expected = closed_loop_position_control(TwoDofPlanarRobot(1, 1), theta0, td)
    for name in ("time", "theta", "theta_dot", "t", "error"):
        np.testing.assert_array_equal(getattr(actual, name), getattr(expected, name), err_msg=name)
    assert (actual.converged, actual.iterations) == (expected.converged, expected.iterations)


def test_defaults_then_run_controller(panel):
    values = {name: s.value for name, s in panel.sliders.items()}
    assert values == pytest.approx({"theta1": 0.0, "theta2": math.pi / 2, "tx": 0.0, "ty": 2.0, "eta": 200.0})
    trajectory = run(panel)
    assert trajectory.theta[0] == pytest.approx([0.0, math.pi / 2])
    assert trajectory.t[0] == pytest.approx([1.0, 1.0, 0.0])  # the elbow at (1, 0), link 2 up
    assert trajectory.converged
    assert np.linalg.norm(trajectory.t[-1] - [0.0, 2.0, 0.0]) < 1e-3
    assert "(the stopping rule held), at the target" in panel.message.value and "reach" not in panel.message.value
    assert_same_run(trajectory, (0, math.pi / 2), [0, 2, 0])


def test_a_target_beyond_the_reach_names_the_nearest_point(panel):
    panel.sliders["ty"].value = 2.5
    ok(panel)
    assert "press <b>Run controller</b>" in panel.message.value  # nothing runs before the click
    trajectory = run(panel)
    message = panel.message.value
    assert "(0.0000, 2.5000) m is out of this robot's reach" in message
    nearest = 2.0 * np.array([0.0, 2.5]) / 2.5  # reach l1 + l2 = 2 along the direction of the target
    assert f"nearest reachable point ({nearest[0]:.4f}, {nearest[1]:.4f}) m" in message
    assert_same_run(trajectory, (0, math.pi / 2), [0, 2.5, 0])
    # the plain pseudo-inverse there: the joint speeds blow up and the rest is chaos — whether the
    # stopping rule then holds depends on rounding, so the panel calls the run neither converged
    # nor settled, and its outcome says so too
    speeds = np.linalg.norm(trajectory.theta_dot, axis=1)
    assert speeds.max() > SPEED_GROWTH * speeds[0] and panel.state["outcome"].blew_up
    assert "joint speeds blew up" in message and "chaotic" in message
    assert "Converged" not in message and "settled" not in message
    assert not panel.state["outcome"].at_nearest


def test_eta_stays_in_its_range_and_theta_moves_the_start(panel):
    panel.sliders["eta"].value = 5000.0  # a student cannot type a gain beyond the slider
    assert panel.sliders["eta"].value == panel.sliders["eta"].max == 1000.0
    panel.sliders["eta"].value = 200.0
    panel.sliders["theta1"].value = 0.3
    trajectory = run(panel)
    assert trajectory.theta[0] == pytest.approx([0.3, math.pi / 2])
    assert trajectory.t[0][:2] == pytest.approx([math.cos(0.3) + math.cos(0.3 + math.pi / 2),
                                                 math.sin(0.3) + math.sin(0.3 + math.pi / 2)])
    assert_same_run(trajectory, (0.3, math.pi / 2), [0, 2, 0])
