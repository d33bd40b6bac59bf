"""The explorations' panels driven like a student: move a slider, press Run controller, and
compare what the panel keeps in ``panel.result`` with calling dqlesson.explorations directly."""
import numpy as np
import pytest

from dqlesson import widgets
from dqlesson.lessons import part1 as lesson
from dqlesson.control import StabilityWarning, closed_loop_position_control


@pytest.fixture(scope="module")
def gain_panel():
    """One gain–sampling panel for the module: its map alone is 2000 closed-loop runs."""
    return widgets.gain_sampling_panel()


def test_gain_panel_runs_the_chosen_point(ok, drive, gain_panel, lesson_robot, closed_run):
    panel = ok(gain_panel)
    gain_map = panel.state["gain_map"]
    assert (gain_map.eta.size, gain_map.tau.size) == (lesson.ETA_GRID[2], lesson.TAU_GRID[2])
    drive(panel, eta=3000.0, tau=lesson.TAU)  # a warning, not an error: ητ‖t_d‖/l1 = 2.39 > 2
    with pytest.warns(StabilityWarning):
        expected = closed_loop_position_control(lesson_robot, closed_run.theta[0], closed_run.td, eta=3000.0,
                                                tau=lesson.TAU, max_iterations=gain_map.max_iterations)
    assert (panel.result.iterations, panel.result.converged) == (expected.iterations, expected.converged)
    assert "Warning" in panel.message.value and "ητ‖t_d‖/l1 = 2.39 &gt; 2" in panel.message.value
    assert "η = 3e+03 1/s, τ = 0.001 s, ητ = 3" in panel.message.value
    star = [line for line in panel.figure.axes[0].lines if line.get_label() == "chosen run"][0]
    assert star.get_xydata().tolist() == [[3000.0, lesson.TAU]]
    assert panel.state["gain_map"] is gain_map  # the map is computed once


def test_gain_panel_shows_its_log_ranges_without_a_kernel(gain_panel):
    bundle = gain_panel._repr_mimebundle_()
    assert bundle["image/png"]
    assert "eta = 3000 in [10, 5000]" in bundle["text/plain"]
    assert "tau = 0.001 in [0.0001, 0.01]" in bundle["text/plain"]


def test_final_point_panel_follows_the_distance_and_keeps_the_last_map_on_an_error(ok, drive):
    panel = ok(widgets.final_point_panel())
    assert panel.result.distance == lesson.FINAL_POINT_DISTANCE_SLIDER.value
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


# ---------------------------------------------------------------------- the same settings, the same picture
def legend_matches_lines(ax):
    """Every entry of the axes' legend has the colour of the lines it names."""
    from matplotlib.colors import to_rgba

    legend = ax.get_legend()
    if legend is None:
        return
    for handle, text in zip(legend.legend_handles, legend.get_texts()):
        lines = [line for line in ax.lines if line.get_label() == text.get_text()]
        if hasattr(handle, "get_color") and lines:
            assert {to_rgba(line.get_color()) for line in lines} == {to_rgba(handle.get_color())}, text.get_text()


def test_pressing_run_again_gives_the_same_picture_and_legends_name_the_lines_colours(ok):
    from dqlesson import drawing

    panel = ok(widgets.singularity_panel())
    first = bytes(panel.output.value)
    for _ in range(3):
        panel.run_button.click()
        assert bytes(panel.output.value) == first  # no colour cycle: run 0 red, run 1 blue, every time
    for ax in panel.figure.axes:
        legend_matches_lines(ax)
    paths = [line for line in panel.figure.axes[0].lines if line.get_label() in ("pseudo-inverse", "damped")]
    assert [line.get_color() for line in paths] == [drawing.run_color(0), drawing.run_color(1)]
    errors = [line.get_color() for line in panel.figure.axes[1].lines if not line.get_label().startswith("_")]
    assert errors == [drawing.run_color(0), drawing.run_color(1)]  # the same runs, the same colours in every plot


def test_the_gain_panel_draws_its_curve_in_one_colour(ok, gain_panel):
    gain_panel.sliders["eta"].value, gain_panel.sliders["tau"].value = 300.0, lesson.TAU
    gain_panel.run_button.click()
    first = bytes(gain_panel.output.value)
    gain_panel.run_button.click()
    gain_panel.run_button.click()
    assert bytes(gain_panel.output.value) == first
    for ax in gain_panel.figure.axes:
        legend_matches_lines(ax)


def test_a_tiny_sampling_time_is_called_slow_not_unstable(ok, drive, gain_panel):
    drive(gain_panel, eta=10.0, tau=1e-4)  # ητ = 0.001: each step closes 0.1 % of the error
    text = gain_panel.message.value
    assert "did not stop within" in text and "each step closes only about 0.1 %" in text
    assert "reach" not in text and "smaller η" not in text


@pytest.mark.parametrize("distance", [0.05, 0.1])
def test_final_point_panel_runs_at_the_low_end_of_its_slider(ok, drive, distance):
    panel = drive(widgets.final_point_panel(), distance=distance)
    assert panel.result.distance == distance and panel.result.offset.shape == (lesson.ANGLE_GRID_POINTS,) * 2


def test_the_final_point_map_in_batches_is_the_map_in_one_batch():
    from dqlesson import explorations
    from dqlesson.widgets.explorations import ANGLES, _final_point_map

    whole, parts = explorations.final_point_map(ANGLES, ANGLES, distance=0.8), _final_point_map(0.8)
    for name in ("offset", "iterations", "converged", "phi", "theta0"):
        np.testing.assert_array_equal(getattr(parts, name), getattr(whole, name), err_msg=name)
