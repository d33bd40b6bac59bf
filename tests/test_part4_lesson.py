"""Lesson 8 (notebook 06a): the facts' numbers through the package calls the notebook makes, the VFI rows of
dqlesson.constraints against the lesson's loop, the exercises checked on the spot (each asked before the page
gives it away), and the notebook's structure."""
from __future__ import annotations

import math
from pathlib import Path

import nbformat
import numpy as np
import pytest

pytest.importorskip("quadprog")

from dqlesson import constraints  # noqa: E402
from dqlesson.lessons import part4  # noqa: E402
from dqlesson.homework import part4 as check  # noqa: E402
from dqlesson.robotics import (E_, DQ_Geometry, DQ_Kinematics, i_, j_, joint_limit_constraint,  # noqa: E402
                               planar_robot_dh, qp_control_run, translation, vec4)

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "06a_qp_control.ipynb"
WALLS = (-j_ - 2 * E_, j_ - 2 * E_)


def tip(robot, q):
    return translation(robot.fkm(q)).vec3()


@pytest.fixture(scope="module")
def runs():
    """The notebook's three package runs (the calls of its cells), once."""
    robot = planar_robot_dh([1.0] * 7)
    limit = np.full(7, part4.JOINT_LIMIT)
    shaft = planar_robot_dh([1.0] * 7)
    shaft.set_effector(1 + 0.5 * E_ * (part4.SHAFT_LENGTH * i_))
    return {
        "joint_limits": (robot, qp_control_run(robot, np.zeros(7), vec4(7 * j_), gain=part4.ETA, damping=part4.DAMPING,
                                               constraints=lambda q: joint_limit_constraint(q, -limit, limit,
                                                                                            part4.ETA_JL))),
        "walls": (robot, qp_control_run(robot, part4.WALLS_START * np.ones(7), vec4(7 * j_), gain=part4.ETA,
                                        damping=part4.DAMPING,
                                        constraints=lambda q: constraints.joint_plane_constraint(robot, q, WALLS,
                                                                                                 part4.ETA_D))),
        "entry_sphere": (shaft, qp_control_run(shaft, part4.SPHERE_START * np.ones(7), vec4(-i_ + 4 * j_),
                                               gain=part4.ETA, damping=part4.DAMPING,
                                               constraints=lambda q: constraints.entry_sphere_constraint(
                                                   shaft, q, 5 * j_, part4.D_SAFE, part4.ETA_D))),
    }


# ---------------------------------------------------------------------- the facts' numbers
def test_joint_limit_run(runs):
    robot, run = runs["joint_limits"]
    assert tuple(tip(robot, run.q_final)[:2].round(4)) == (0.7455, 5.6701)
    assert round(float(np.abs(run.q).max()), 4) == 0.3856 and np.abs(run.q).max() < math.pi / 8
    # the exercise's prediction: a joint held at its bound for the 400 steps before the last sample
    assert np.abs(run.q).max() == pytest.approx(part4.JOINT_LIMIT * (1 - (1 - part4.ETA_JL * part4.TAU) ** 400),
                                                abs=1e-6)
    assert [int(r) for r in run.active(0)] == list(range(7, 14))
    assert [int(r) for r in run.active(-1)] == list(range(7, 12))
    assert not any(set(run.active(k)) & set(range(7)) for k in range(len(run.time)))    # no lower limit, ever


def test_walls_run(runs):
    robot, run = runs["walls"]
    assert tuple(tip(robot, run.q_final)[:2].round(4)) == (0.0001, 1.9623)
    d = np.array([constraints.joint_plane_distances(robot, q, WALLS) for q in run.q])
    assert d.shape == (401, 7, 2) and round(float(d.min()), 4) == 0.0381 and d.min() > 0
    assert [int(r) for r in run.active(-1)] == [12]              # the effector's top-wall row


def test_entry_sphere_run(runs):
    robot, run = runs["entry_sphere"]
    d = np.array([constraints.line_to_point_distance(robot, q, 5 * j_) for q in run.q])
    assert round(float(d[0]), 4) == 0.0253
    assert round(float(d.max()), 4) == 0.2473 < part4.D_SAFE
    assert tuple(tip(robot, run.q_final)[:2].round(4)) == (-1.0, 4.0)
    assert np.linalg.norm(tip(robot, run.q_final) - [-1, 4, 0]) < 1e-5


def test_the_printed_active_sets_are_far_from_the_tolerance(runs):
    """The notebook prints the active rows at the first and last steps: every margin there is clearly 0 or clearly
    positive, so no last-bit difference can change what it prints."""
    for name in ("joint_limits", "walls"):
        margin = runs[name][1].margin[[0, -1]]
        assert np.all((np.abs(margin) < 1e-12) | (margin > 1e-3)), name


def test_the_checker_judges_against_the_same_runs(runs):
    for name in check.SCENARIOS:
        np.testing.assert_array_equal(check.lesson_run(name)[1].q, runs[name][1].q)


# ---------------------------------------------------------------------- the VFI rows
def test_joint_plane_rows_are_the_lessons_loop():
    robot, q = planar_robot_dh([1.0] * 7), np.array(part4.DEMO_POSTURE)
    W, w = constraints.joint_plane_constraint(robot, q, WALLS, 0.5)
    assert W.shape == (14, 7) and w.shape == (14,)
    for i in range(7):
        x = robot.fkm(q, i)
        Jt = np.hstack([DQ_Kinematics.translation_jacobian(robot.pose_jacobian(q, i), x), np.zeros((4, 6 - i))])
        for j, plane in enumerate(WALLS):
            np.testing.assert_allclose(W[2 * i + j], -DQ_Kinematics.point_to_plane_distance_jacobian(Jt, translation(x),
                                                                                                   plane)[0], atol=1e-12)
            assert w[2 * i + j] == pytest.approx(0.5 * DQ_Geometry.point_to_plane_distance(translation(x), plane))
    # a row's distance has the row's Jacobian: −W is the derivative of w / η_d
    h = 1e-6
    numeric = np.array([(constraints.joint_plane_constraint(robot, q + h * e, WALLS, 0.5)[1]
                         - constraints.joint_plane_constraint(robot, q - h * e, WALLS, 0.5)[1]) / (2 * h)
                        for e in np.eye(7)]).T
    np.testing.assert_allclose(-W * 0.5, numeric, atol=1e-6)


def test_entry_sphere_row_is_the_squared_distances_derivative():
    robot = planar_robot_dh([1.0] * 7)
    robot.set_effector(1 + 0.5 * E_ * (2 * i_))
    q, p, h = np.array(part4.DEMO_POSTURE), 5 * j_, 1e-6
    W, w = constraints.entry_sphere_constraint(robot, q, p, 0.25, 2.0)
    D = constraints.line_to_point_distance(robot, q, p) ** 2
    assert W.shape == (1, 7) and w[0] == pytest.approx(2.0 * (0.0625 - D))
    numeric = [(constraints.line_to_point_distance(robot, q + h * e, p) ** 2
                - constraints.line_to_point_distance(robot, q - h * e, p) ** 2) / (2 * h) for e in np.eye(7)]
    np.testing.assert_allclose(W[0], numeric, atol=1e-6)


@pytest.mark.parametrize("call,match", [
    (lambda r: constraints.joint_plane_constraint(r, [0.0] * 7, []), "at least one plane"),
    (lambda r: constraints.joint_plane_constraint(r, [0.0] * 7, WALLS, eta_d=0.0), "eta_d"),
    (lambda r: constraints.joint_plane_distances(r, [0.0] * 6, WALLS), "q must have 7"),
    (lambda r: constraints.joint_plane_distances(r, [0.0] * 7, [2 * j_]), "planes\\[0\\]"),
    (lambda r: constraints.entry_sphere_constraint(r, [0.0] * 7, 5 * j_, -0.25), "d_safe"),
    (lambda r: constraints.entry_sphere_constraint(r, [0.0] * 7, 1 + j_, 0.25), "point"),
    (lambda r: constraints.effector_line("robot", [0.0] * 7), "DQ_SerialManipulatorDH"),
])
def test_bad_input_names_the_argument(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call(planar_robot_dh([1.0] * 7))


# ---------------------------------------------------------------------- the exercises
@pytest.mark.parametrize("name, right, wrong, words", [
    ("qp_damping", 0.5, 0.25, "d plays λ²"),
    ("max_q_limits", 0.3856, math.pi / 8, "never closes"),
    ("top_normal_y", -1.0, 1.0, "away from the arm"),
    ("walls_stop_y", 1.9623, 2.0, "never reaches 0"),
    ("walls_active_rows", 1.0, 14.0, "holds the arm"),
    ("walls_stop_y_slow", 1.7228, 1.9623, "η_d = 1's run"),
    ("sphere_D_safe", 0.0625, 0.25, "squared distances"),
])
def test_exercises_take_right_answers_and_name_the_slip(name, right, wrong, words):
    assert check.check_exercise(name, right, show_report=False)
    assert not check.check_exercise(name, right * 1.02, show_report=False)
    assert not check.check_exercise(name, wrong, show_report=False)
    exercise = check.EXERCISES[name]
    assert any(words in message for _, message in exercise.mistakes())
    assert exercise.right() == pytest.approx(right, rel=5e-4)


def test_exercises_unanswered_and_unknown():
    assert not check.check_exercise("qp_damping", None, show_report=False)
    assert not check.check_exercise("qp_damping", "half", show_report=False)
    with pytest.raises(ValueError, match="exercise 'lambda'"):
        check.check_exercise("lambda", 0.5)


# ---------------------------------------------------------------------- the notebook
def cells():
    return nbformat.read(NOTEBOOK, 4).cells


def test_each_exercise_comes_before_what_gives_it_away():
    source = "\n".join(c.source for c in cells())
    reveals = {"qp_damping": "QP with d = 0.25 gives", "max_q_limits": "for k in range(steps):",
               "top_normal_y": "top_wall = -j_ - 2 * E_", "walls_stop_y": "d_walls = np.array",
               "walls_active_rows": "print(\"active at the last step:\"", "walls_stop_y_slow": "run_slow = qp_control_run",
               "sphere_D_safe": "D_safe = d_safe**2"}
    assert set(reveals) == set(check.EXERCISES)
    for name, reveal in reveals.items():
        assert source.index(f'check_exercise("{name}"') < source.index(reveal), name


def test_exercise_cells_and_answers_are_hidden_from_the_app():
    for cell in cells():
        if "check_exercise(" in cell.source and "import" not in cell.source or "<summary>Answer" in cell.source:
            assert "voila-hide" in cell.metadata.get("tags", []), cell.source[:60]
        if cell.source.startswith("#"):
            assert "voila-hide" not in cell.metadata.get("tags", [])


def test_the_committed_outputs_show_the_facts_and_nothing_that_varies():
    text = []
    for cell in cells():
        for output in cell.get("outputs", []):
            assert output.output_type != "error" and output.get("name") != "stderr"
            text.append(output.get("text", "") + output.get("data", {}).get("text/plain", ""))
    text = "\n".join(text)
    for fact in ("(0.7455, 5.6701)", "max|q| = 0.3856 rad < π/8", "(0.0001, 1.9623)", "0.0381 m", "at most 0.2473 m",
                 "(-1.0, 4.0)", "['link 7 end, top wall']"):
        assert fact in text, fact
    assert "/work/" not in text and "Warning" not in text
