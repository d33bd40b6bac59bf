"""Part 4's panels driven as a student drives them: move a slider, flip the constraints switch, press Run
controller, scrub the frames; the numbers they show against the lesson's facts
(shared/seed/lesson-8-facts.md) and against qp_control_run called directly."""
from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("quadprog")

from dqlesson.lessons import part4  # noqa: E402
from dqlesson.homework.part4 import lesson_robot  # noqa: E402
from dqlesson.optimization import InfeasibleProblemError  # noqa: E402
from dqlesson.robotics import frame_translations, i_, j_, qp_control_run, translation, vec4  # noqa: E402
from dqlesson.widgets import part4 as panels  # noqa: E402


@pytest.fixture(scope="module")
def limits():
    panel = panels.joint_limit_panel()
    yield panel
    panel.close()


@pytest.fixture(scope="module")
def walls():
    panel = panels.walls_panel()
    yield panel
    panel.close()


def press(panel):
    """Press Run controller as a cell does; a swallowed exception would leave panel.error set."""
    panel.run_button.click()
    return panel


# ---------------------------------------------------------------------- joint limits
def test_joint_limit_panel_shows_the_facts_numbers(limits):
    assert limits.error is None
    assert limits.state["final"] == (0.7455, 5.6701) and limits.state["max_abs_q"] == 0.3856
    assert limits.state["upper_active"] == [1, 2, 3, 4, 5]
    assert "(x, y) = (0.7455, 5.6701) m" in limits.message.value
    assert "max|q| = 0.3856 rad over the run, the limits ±0.3927 rad" in limits.message.value
    assert limits.sliders["half_width"].value == pytest.approx(math.pi / 8, abs=0)
    assert limits.frame.max == panels.FRAMES - 1
    assert limits.frame_label.value == ("frame 101 of 101: t = 4.000 s (sample 401 of 401); held back by the upper "
                                        "limit q1, q2, q3, q4, q5")          # as the message's last step says
    # the histories: seven joints, each with its two limits
    axes = limits.views[1].axes[:7]
    assert all(ax.get_title() == f"joint {j + 1}" for j, ax in enumerate(axes))
    assert [sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_label() not in ("_frame",)
                   and len(line.get_xdata()) == 2 and line.get_ydata()[0] == line.get_ydata()[1])
            for ax in axes[:1]] == [[pytest.approx(-math.pi / 8), pytest.approx(math.pi / 8)]]


def test_joint_limit_panel_switch_off_gives_the_unconstrained_run(limits):
    limits.sliders["constraints"].value = 0.0
    assert "press <b>Run controller</b>" in limits.message.value
    press(limits)
    try:
        assert limits.error is None
        assert limits.state["final"] == (0.0003, 6.9764) and round(limits.state["max_abs_q"], 2) == 1.38
        assert "Constraints off" in limits.message.value
        free = qp_control_run(lesson_robot("joint_limits"), np.zeros(7), vec4(7 * j_), gain=10.0, damping=1.0)
        np.testing.assert_array_equal(limits.trajectory.run.q, free.q)
        assert limits.views[1].axes[0].get_ylim()[1] > 1.38        # the histories' range follows the run
    finally:
        limits.sliders["constraints"].value = 1.0
        press(limits)
    assert limits.state["final"] == (0.7455, 5.6701)


def test_joint_limit_panel_half_width_and_eta(limits):
    limits.sliders["half_width"].value = part4.HALF_WIDTH_SLIDER.low + 2 * part4.HALF_WIDTH_SLIDER.step   # 3π/32
    limits.sliders["eta_jl"].value = 2.0
    press(limits)
    try:
        assert limits.error is None
        half = 3 * math.pi / 32
        assert limits.state["max_abs_q"] == round(half * (1 - (1 - 0.02) ** 400), 4) < half
        assert limits.state["max_abs_q"] == round(float(np.abs(limits.trajectory.run.q).max()), 4)
    finally:
        limits.sliders["half_width"].value = part4.JOINT_LIMIT
        limits.sliders["eta_jl"].value = 1.0


def test_joint_limit_panel_shows_its_progress(limits):
    seen = []
    limits.report_progress = lambda fraction, text=None: seen.append((fraction, text))
    try:
        limits.sliders["target_x"].value = 0.5
        press(limits)
    finally:
        del limits.report_progress
        limits.sliders["target_x"].value = 0.0
    assert limits.error is None
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert (pytest.approx(panels.STEPS_SHARE), "QP step 401 of 401") in seen
    assert sum(text.startswith("QP step") for _, text in seen) == math.ceil(401 / panels.REPORT_EVERY)
    assert not limits.progress_label.value and limits.progress.layout.display == "none"   # hidden after the run


def test_the_frame_slider_moves_the_drawn_arm(limits):
    before, history = limits.images[0].value, limits.images[1].value
    limits.frame.value = 0
    robot = lesson_robot("joint_limits")
    np.testing.assert_allclose(limits.animation.robot_artist.positions, frame_translations(robot, np.zeros(7)),
                               atol=1e-12)
    assert limits.images[0].value != before and limits.images[1].value != history     # the arm and the cursors
    assert all(line.get_xdata()[0] == 0.0 for _, line in limits.animation.cursors)
    limits.frame.value = 50
    np.testing.assert_allclose(limits.animation.robot_artist.positions,
                               frame_translations(robot, limits.trajectory.theta[200]), atol=1e-12)
    rows = limits.trajectory.run.active(200)              # W stacks the lower limits' rows, then the upper's
    upper, lower = [f"q{r - 6}" for r in rows if r >= 7], [f"q{r + 1}" for r in rows if r < 7]
    assert upper
    assert limits.frame_label.value == ("frame 51 of 101: t = 2.000 s (sample 201 of 401); held back by the upper "
                                        f"limit {', '.join(upper)}" + (f"; by the lower {', '.join(lower)}"
                                                                       if lower else ""))
    assert limits.error is None


def test_the_frame_label_names_the_rows_active_at_the_frame_shown(walls):
    run = walls.trajectory.run
    for frame, sample in ((0, 0), (30, 120), (100, 400)):
        walls.frame.value = frame
        names = [f"{'effector' if r // 2 == 6 else f'link {r // 2 + 1} end'} ({('top', 'bottom')[r % 2]})"
                 for r in run.active(sample)]
        assert walls.frame_label.value.endswith("; held back by a wall: " + ", ".join(names)), walls.frame_label.value
    assert walls.frame_label.value.endswith("held back by a wall: effector (top)")   # the last step, as the message
    walls.sliders["constraints"].value = 0.0
    press(walls)
    try:
        assert walls.frame_label.value == "frame 101 of 101: t = 4.000 s (sample 401 of 401)"   # no rows: no note
    finally:
        walls.sliders["constraints"].value = 1.0
        press(walls)


def test_joint_limit_panel_start_outside_the_limits_is_shown_in_the_panel():
    panel = panels.joint_limit_panel(start=0.5)
    try:
        assert panel.error is not None and panel.trajectory is None
        assert "q[0] = 0.5 is outside joint 1's limits" in panel.error and "What to change" in panel.error
        assert "Error" in panel.message.value and "widen them" in panel.message.value
        panel.sliders["half_width"].value = math.pi / 4                    # wider limits: the run starts
        press(panel)
        assert panel.error is None and panel.state["max_abs_q"] <= math.pi / 4
    finally:
        panel.close()


def test_an_infeasible_step_is_named_in_the_panel(limits, monkeypatch):
    def infeasible(*args, **kwargs):
        raise InfeasibleProblemError("step 7 (t = 0.07 s, q = [0.0]): the rows 3, 10 cannot all hold", (3, 10))

    shown = limits.state
    monkeypatch.setattr(panels, "qp_control_run", infeasible)
    limits.sliders["eta_jl"].value = 3.0
    press(limits)
    assert limits.error.startswith("InfeasibleProblemError: step 7 (t = 0.07 s")
    assert "cannot all hold at this step" in limits.message.value and "lower η_JL" in limits.message.value
    assert limits.state is shown                              # the last good run is still shown
    monkeypatch.undo()
    limits.sliders["eta_jl"].value = 1.0
    press(limits)
    assert limits.error is None


# ---------------------------------------------------------------------- walls
def test_walls_panel_stops_the_effector_below_the_top_wall(walls):
    assert walls.error is None
    assert walls.state["final"] == (0.0001, 1.9623) and walls.state["min_distance"] == 0.0381
    assert walls.state["active"] == [12]                        # row 2·6 + 0: the effector, the top wall
    assert "(x, y) = (0.0001, 1.9623) m" in walls.message.value
    assert "active at the last step: effector – top wall" in walls.message.value
    assert walls.result.shape == (401, 7, 2) and walls.result.min() > 0
    top, bottom = walls.views[1].axes
    assert [len([line for line in ax.get_lines() if line.get_label() != "_frame"]) for ax in (top, bottom)] == [8, 8]
    assert walls.views[1].axes[0].get_lines()[-1].get_ydata()[0] == 0.0             # the zero line
    wall_lines = [line for line in walls.views[0].ax.get_lines() if line.get_label().endswith("wall")]
    assert sorted(line.get_ydata()[0] for line in wall_lines) == [-2.0, 2.0]


def test_walls_panel_bad_walls_are_shown_in_the_panel(walls):
    walls.sliders["top"].value = 0.1                            # below the arm's link ends at q(0)
    press(walls)
    assert walls.error is not None and "q0 is outside the constraints: row(s)" in walls.error
    assert "What to change" in walls.message.value and "top wall above" in walls.message.value
    assert walls.state["final"] == (0.0001, 1.9623)           # the last good run is still shown
    walls.sliders["top"].value = -1.0
    walls.sliders["bottom"].value = 0.5
    press(walls)
    assert "must lie above the bottom wall" in walls.error
    walls.sliders["top"].value, walls.sliders["bottom"].value = 2.0, -2.0


def test_walls_panel_switch_off_crosses_the_top_wall(walls):
    walls.sliders["constraints"].value = 0.0
    press(walls)
    try:
        assert walls.error is None and "Constraints off" in walls.message.value
        free = qp_control_run(lesson_robot("walls"), np.full(7, 0.01), vec4(7 * j_), gain=10.0, damping=1.0)
        np.testing.assert_array_equal(walls.trajectory.run.q, free.q)
        y = translation(lesson_robot("walls").fkm(free.q_final)).vec3()[1]
        assert walls.state["final"][1] == round(y, 4) > 2.0 and walls.state["min_distance"] < 0
        assert "the arm crosses the walls" in walls.message.value
    finally:
        walls.sliders["constraints"].value = 1.0


# ---------------------------------------------------------------------- the entry sphere
def test_entry_sphere_panel_keeps_the_shaft_within_d_safe():
    panel = panels.entry_sphere_panel()
    try:
        assert panel.error is None
        assert panel.state["final"] == (-1.0, 4.0)
        assert panel.state["first_distance"] == 0.0253 and panel.state["max_distance"] == 0.2473
        assert "at most 0.2473 m over the run (d_safe = 0.25 m)" in panel.message.value
        lines = panel.views[1].ax.get_lines()
        assert lines[-1].get_ydata()[0] == 0.25 and lines[-1].get_label() == "d_safe"
        # the arm is drawn to the shaft's tip, which ends on the target
        np.testing.assert_allclose(panel.animation.robot_artist.positions[-1][:2], (-1.0, 4.0), atol=1e-4)
        panel.sliders["constraints"].value = 0.0
        press(panel)
        assert panel.error is None and "Constraints off" in panel.message.value
        robot = lesson_robot("entry_sphere")
        free = qp_control_run(robot, np.full(7, math.pi / 8), vec4(-1 * i_ + 4 * j_), gain=10.0, damping=1.0)
        np.testing.assert_array_equal(panel.trajectory.run.q, free.q)
        assert panel.state["max_distance"] > 0.25 and "the shaft leaves the sphere" in panel.message.value
        panel.sliders["constraints"].value = 1.0
        panel.sliders["incision_x"].value = 1.0                      # the shaft's line is far from this point
        press(panel)
        assert "q0 is outside the constraints" in panel.error and "enlarge d_safe" in panel.message.value
        assert not panel.state["constraints"]                        # the last good run is still shown
    finally:
        panel.close()


def test_the_switch_is_a_two_valued_control():
    switch = panels.constraints_switch(False)
    try:
        assert switch.value == 0.0 and (switch.min, switch.max) == (0.0, 1.0)
    finally:
        switch.close()


def test_the_pictures_are_true(limits, walls):
    """The course's picture checks (tests/test_widgets_pictures.py): a cached background draws what a fresh
    figure draws, legends match their lines, limits follow the data."""
    from .test_widgets_pictures import picture_problems

    assert picture_problems(limits) == [] and picture_problems(walls) == []
