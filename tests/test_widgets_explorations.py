"""The explorations' panels driven like a student: move a slider, press Run controller, and
compare what the panel keeps in ``panel.result`` with calling dqlesson.explorations directly."""
import numpy as np
import pytest

from dqlesson import lesson, widgets
from dqlesson.control import StabilityWarning, closed_loop_position_control


@pytest.fixture(scope="module")
def gain_panel():
    """One gain–sampling panel for the module: its map alone is 2000 closed-loop runs."""
    return widgets.gain_sampling_panel()


def test_gain_panel_runs_the_chosen_point(ok, drive, gain_panel, lesson_robot, closed_run):
    panel = ok(gain_panel)
    gain_map = panel.state["gain_map"]
    assert (gain_map.eta.size, gain_map.tau.size) == (lesson.GAIN_GRID[2], lesson.SAMPLING_GRID[2])
    drive(panel, eta=2400.0, tau=lesson.TAU)  # a warning, not an error
    with pytest.warns(StabilityWarning):
        expected = closed_loop_position_control(lesson_robot, closed_run.theta[0], closed_run.td, eta=2400.0,
                                                tau=lesson.TAU, max_iterations=gain_map.max_iterations)
    assert (panel.result.iterations, panel.result.converged) == (expected.iterations, expected.converged)
    assert "Warning" in panel.message.value and "eta * tau = 2.4" in panel.message.value
    assert "η = 2.4e+03 1/s, τ = 0.001 s, ητ = 2.4" in panel.message.value
    star = [line for line in panel.figure.axes[0].lines if line.get_label() == "chosen run"][0]
    assert star.get_xydata().tolist() == [[2400.0, lesson.TAU]]
    assert panel.state["gain_map"] is gain_map  # the map is computed once


def test_gain_panel_shows_its_log_ranges_without_a_kernel(gain_panel):
    bundle = gain_panel._repr_mimebundle_()
    assert bundle["image/png"]
    assert "eta = 2400 in [10, 5000]" in bundle["text/plain"]
    assert "tau = 0.001 in [0.0001, 0.01]" in bundle["text/plain"]


def test_final_point_panel_follows_the_distance_and_keeps_the_last_map_on_an_error(ok, drive):
    panel = ok(widgets.final_point_panel())
    assert panel.result.distance == lesson.FINAL_POINT_DISTANCE.value
    assert panel.result.offset.shape == (lesson.ANGLE_GRID_POINTS,) * 2
    drive(panel, distance=1.5)
    assert panel.result.distance == 1.5 and "farthest point" in panel.message.value
    # a start exactly opposite the target stays there: one per target direction, and ±π twice
    assert panel.result.stuck.sum() == lesson.ANGLE_GRID_POINTS + 1 and "1.5 m" in panel.figure.texts[0].get_text()
    drawn = panel.result
    panel.sliders["distance"].min = 0.0
    panel.sliders["distance"].value = 0.0  # the target at the base: no direction, the map refuses it
    panel.run_button.click()
    assert "ValueError" in panel.message.value and "distance" in panel.message.value
    assert panel.result is drawn  # the last good result stays


def test_singularity_panel_damping_slider(drive):
    panel = drive(widgets.singularity_panel(), target_y=2.05, damping=0.2)
    assert panel.result.damping.tolist() == [0.0, 0.2] and panel.result.td[0, 1] == 2.05
    assert "damped" in panel.message.value and len(panel.figure.axes) >= 3


def test_redundancy_panel_uses_the_chosen_posture(ok, drive):
    panel = ok(widgets.redundancy_panel())
    assert [panel.sliders[f"theta{i}"].value for i in (1, 2, 3)] == list(lesson.REDUNDANT_START)
    drive(panel, theta1=-0.5, theta2=2.0, theta3=1.0)
    np.testing.assert_allclose(panel.result.run(0).theta[0], lesson.REDUNDANT_REFERENCE)
    np.testing.assert_allclose(panel.result.run(1).theta[0], [-0.5, 2.0, 1.0])
    assert panel.result.converged.all() and "null-space" in panel.message.value
    with pytest.raises(ValueError, match="start must have 3 value"):
        widgets.redundancy_panel(start=(0.1, 0.2))
