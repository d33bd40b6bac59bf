"""Notebook 04a's panels (dqlesson.widgets.part2) driven as a student drives them: move a slider,
press Run controller, scrub the frames, read what the panel shows.

Expected numbers are the lesson facts' re-run values (DQ Robotics 26.4.0a7, matching the MATLAB
outputs) or closed forms of the planar arm, never values taken from the code under test.
"""

import re

import numpy as np
import pytest

from dqlesson.widgets import part2 as panels


@pytest.fixture
def fkm():
    panel = panels.dh_fkm_panel()
    yield panel
    panel.close()


def controller(objective, **kwargs):
    return panels.pose_control_panel(objective, **kwargs)


def test_the_fkm_panel_opens_on_the_lessons_demo(fkm):
    """q = (−0.1, 0.55, −1.02): t = 2.7374î − 0.2045ĵ, J_t rows (0 | 0.2045 0.1047 0.5396 | 2.7374 1.7423 0.8419 | 0)."""
    assert fkm.error is None
    assert np.allclose(fkm.state["t"], [2.7374, -0.2045, 0.0], atol=5e-5)
    assert np.allclose(fkm.state["jacobians"]["translation"],
                       [[0, 0, 0], [0.2045, 0.1047, 0.5396], [2.7374, 1.7423, 0.8419], [0, 0, 0]], atol=5e-5)
    assert "2.7374î − 0.2045ĵ" in fkm.message.value
    table = fkm.message.value.split("J<sub>t</sub> (4×3), rank 2:")[1]
    cells = [float(c) for c in re.findall(r">(-?[0-9.]+)</td>", table)]
    assert cells == [0, 0, 0, 0.2045, 0.1047, 0.5396, 2.7374, 1.7423, 0.8419, 0, 0, 0]     # no "-0.0000" either
    assert "-0.0000" not in fkm.message.value and "[[" not in fkm.message.value
    assert fkm.state["ranks"] == {"pose": 3, "rotation": 1, "translation": 2}


def test_dragging_the_sliders_follows_the_planar_closed_form(fkm):
    before = fkm.output.value
    q = (0.4, -1.1, 2.0)
    for i, value in enumerate(q, start=1):
        fkm.sliders[f"theta{i}"].value = value
    c = np.cumsum(q)
    expected = [np.cos(c).sum(), np.sin(c).sum(), 0.0]
    assert np.allclose(fkm.state["t"], expected, atol=1e-12)
    assert fkm.state["phi"] == pytest.approx(sum(q))
    assert fkm.output.value != before and fkm.error is None


def test_the_stretched_arm_loses_a_rank(fkm):
    """All joints 0: the tip at (3, 0), x = 1 + 1.5εî, and J_t of rank 1 (it can only move along y)."""
    for i in (1, 2, 3):
        fkm.sliders[f"theta{i}"].value = 0.0
    assert np.allclose(fkm.state["t"], [3, 0, 0])
    assert "1 + E*(1.5i)" in fkm.message.value
    assert fkm.state["ranks"]["translation"] == 1


@pytest.mark.parametrize("objective, t, phi, max_u", [
    ("translation", (1.2465, 1.2509), None, 1.46),
    ("rotation", None, 0.500, 2.47),
    ("pose", (1.2445, 1.2516), 0.500, 9.77),
])
def test_each_controller_reproduces_the_lessons_run(objective, t, phi, max_u):
    panel = controller(objective)
    try:
        panel.run_button.click()
        assert panel.error is None
        if t is not None:
            assert np.allclose(panel.state["final_t"][:2], t, atol=5e-5)
        if phi is not None:
            assert round(panel.state["final_phi"], 3) == phi
        assert round(panel.state["max_u"], 2) == max_u
        assert len(panel.trajectory.time) == 101 and panel.frame.max == 100
        assert f"{objective}" in panel.message.value
    finally:
        panel.close()


def test_sliders_take_effect_on_run_only():
    panel = controller("translation")
    try:
        first = panel.state["final_t"].copy()
        robot_image, plot_image = panel.images[0].value, panel.images[1].value
        panel.sliders["tx"].value = -1.0
        panel.sliders["ty"].value = 1.5
        panel.sliders["eta"].value = 10.0
        assert "press <b>Run controller</b>" in panel.message.value
        assert np.array_equal(panel.state["final_t"], first)
        panel.run_button.click()
        assert np.allclose(panel.state["final_t"][:2], (-1.0, 1.5), atol=1e-3)    # η = 10: 0.9^100 of the error left
        assert panel.images[0].value != robot_image and panel.images[1].value != plot_image
        assert "Settings changed" not in panel.message.value
    finally:
        panel.close()


def test_the_frame_slider_scrubs_the_run():
    panel = controller("pose")
    try:
        last = panel.images[0].value
        panel.frame.value = 0
        assert panel.frame_label.value == "frame 1 of 101: t = 0.000 s (sample 1 of 101)"
        assert panel.images[0].value != last
        start = panel.animation.effector.get_xydata()[0]
        assert np.allclose(start, [0.623, 1.408], atol=1e-3)          # the lesson's start t
        panel.frame.value = 100
        assert panel.frame_label.value == "frame 101 of 101: t = 1.000 s (sample 101 of 101)"
    finally:
        panel.close()


def test_a_smaller_tau_makes_more_steps_and_the_initial_posture_is_used():
    panel = controller("rotation")
    try:
        panel.sliders["tau"].value = 0.005
        for i, v in enumerate((0.0, 0.0, 0.0), start=1):
            panel.sliders[f"q{i}"].value = v
        panel.run_button.click()
        assert len(panel.trajectory.time) == 201
        assert np.allclose(panel.trajectory.theta[0], 0.0)
        assert round(panel.state["final_phi"], 2) == 0.49
    finally:
        panel.close()


def test_a_bad_objective_or_start_is_refused_with_its_range():
    with pytest.raises(ValueError, match="objective = 'posture'"):
        controller("posture")
    with pytest.raises(ValueError, match="q_init"):
        controller("pose", q_init=(1.0, 2.0))
    with pytest.raises(ValueError, match="outside its slider's range"):
        controller("pose", td=(5.0, 0.0))


def test_a_closed_panel_frees_its_figures():
    panel = controller("pose")
    panel.close()
    assert panel.closed and panel.figure is None and panel.trajectory is None


def test_re_runs_keep_the_figures_bounded():
    """Ten runs leave one set of plot lines and at most the view's background cache."""
    panel = controller("translation")
    try:
        for eta in (2.0, 4.0, 6.0, 8.0, 10.0) * 2:
            panel.sliders["eta"].value = eta
            panel.run_button.click()
        plots = panel.views[1]
        runs = [[line for line in ax.lines if line.get_label() != "_frame"] for ax in plots.axes]  # not the cursor
        assert len(runs[0]) == 1 and len(runs[1]) == 3
        assert len(plots._backgrounds) <= plots.max_backgrounds
        assert panel.error is None
    finally:
        panel.close()


def test_the_time_plots_mark_the_frame_shown():
    panel = controller("translation")
    try:
        panel.frame.value = 30
        cursors = [line for _, line in panel.animation.cursors]
        assert len(cursors) == 2 and all(line.get_xdata()[0] == pytest.approx(0.30) for line in cursors)
        panel.frame.value = 0
        assert all(line.get_xdata()[0] == 0.0 for line in cursors)
    finally:
        panel.close()


@pytest.mark.parametrize("lengths", [[1.0], [1.0, 1.0], [0.5, 0.5, 0.5, 0.5]])
def test_a_control_panel_runs_an_arm_of_any_number_of_links(lengths):
    """``lengths=`` gives the panel another planar arm: one slider per joint, the lesson's start repeated
    or cut to the arm's joints, and a run that follows the same law (its run equals the package's)."""
    from dqlesson import robotics
    panel = panels.pose_control_panel("translation", lengths=lengths)
    try:
        assert panel.error is None, panel.error
        n = len(lengths)
        assert [name for name in panel.sliders if name.startswith("q")] == [f"q{i}" for i in range(1, n + 1)]
        q0 = np.resize((-0.4, 1.71, 0.85), n)
        np.testing.assert_allclose(panel.trajectory.run.q[0], q0)
        run = robotics.pseudoinverse_control_run(robotics.planar_robot_dh(lengths), q0, panel.trajectory.run.task_reference,
                                                 robotics.ControlObjective.Translation, gain=panel.trajectory.run.gain,
                                                 damping=0.0, tau=panel.trajectory.run.tau, horizon=1.0)
        np.testing.assert_allclose(panel.trajectory.run.q, run.q, rtol=1e-12, atol=1e-12)
    finally:
        panel.close()


def test_joints_that_move_alike_stay_visible_on_each_other():
    """The rotation objective turns the three joints alike: their u curves coincide, and each
    has its own dash so that all three show (one showed before), as the legend says."""
    panel = controller("rotation")
    try:
        lines = [line for line in panel.views[1].figure.axes[1].get_lines() if line.get_label().startswith("u")]
        assert [line.get_label() for line in lines] == ["u1", "u2", "u3"]
        assert np.allclose(lines[0].get_ydata(), lines[1].get_ydata()) and np.allclose(lines[0].get_ydata(),
                                                                                      lines[2].get_ydata())
        assert len({line.get_linestyle() for line in lines}) == 3
    finally:
        panel.close()
