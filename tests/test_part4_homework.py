"""Homework 06b's check (dqlesson.homework.part4): the VS050 class, the cube's and the sphere's VFI rows and the
two runs judged by the law at the student's own q, against DQ Robotics' wheel and a class of students."""
from __future__ import annotations

import json

import numpy as np
import pytest

from dqlesson.lessons import part4 as task
from dqlesson.homework import part4 as check
from dqlesson.homework import references
from tests import students_part4 as cohort
from tests.submissions import as_the_grader_reads

dqrobotics = pytest.importorskip("dqrobotics")
from dqrobotics.robot_control import ControlObjective as WheelObjective  # noqa: E402
from dqrobotics.robot_control import DQ_ClassicQPController as WheelQP  # noqa: E402
from dqrobotics.robot_modeling import DQ_Kinematics as WheelKinematics  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH  # noqa: E402
from dqrobotics.solvers import DQ_QuadprogSolver as WheelSolver  # noqa: E402
from dqrobotics.utils import DQ_Geometry as WheelGeometry  # noqa: E402


# ---------------------------------------------------------------------- the reference against the wheel
def _wheel_robot():
    robot = WheelDH(check.vs050_table())
    robot.set_effector(1 + 0.5 * dqrobotics.E_ * (task.VS050_SHAFT * dqrobotics.k_))
    return robot


def _wheel_rows(robot, q, eta_d):
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    t, Jt = dqrobotics.translation(x), WheelKinematics.translation_jacobian(J, x)
    planes = [dqrobotics.DQ(plane.vec8()) for plane in references.cube_planes()]
    W = np.array([-WheelKinematics.point_to_plane_distance_jacobian(Jt, t, p).ravel() for p in planes])
    w = np.array([eta_d * WheelGeometry.point_to_plane_distance(t, p) for p in planes])
    l = dqrobotics.Ad(dqrobotics.rotation(x), dqrobotics.k_)
    line = l + dqrobotics.E_ * dqrobotics.cross(t, l)
    centre = dqrobotics.DQ([0.0, *task.SPHERE_CENTRE])
    J_lp = WheelKinematics.line_to_point_distance_jacobian(WheelKinematics.line_jacobian(J, x, dqrobotics.k_), line,
                                                           centre)
    D = WheelGeometry.point_to_line_squared_distance(centre, line)
    return (W, w), (J_lp.reshape(1, -1), np.array([eta_d * (task.SPHERE_RADIUS ** 2 - D)]))


@pytest.mark.parametrize("seed", range(4))
def test_the_reference_rows_and_qp_step_equal_the_wheel(seed):
    rng = np.random.default_rng(seed)
    q = np.array(task.VS050_START) + rng.uniform(-0.3, 0.3, 6)
    eta_d = float(rng.uniform(0.5, 3.0))
    robot, wheel = check._task_robot(), _wheel_robot()
    (W, w), (Ws, ws) = _wheel_rows(wheel, q, eta_d)
    np.testing.assert_allclose(references.cube_constraints(robot, q, eta_d)[0], W, atol=1e-12)
    np.testing.assert_allclose(references.cube_constraints(robot, q, eta_d)[1], w, atol=1e-12)
    np.testing.assert_allclose(references.sphere_constraint(robot, q, eta_d)[0], Ws, atol=1e-12)
    np.testing.assert_allclose(references.sphere_constraint(robot, q, eta_d)[1], ws, atol=1e-15)
    solver = WheelSolver()
    controller = WheelQP(wheel, solver)
    controller.set_control_objective(WheelObjective.Translation)
    controller.set_gain(10.0)
    controller.set_damping(0.01)
    controller.set_inequality_constraint(W, w)
    target = task.CUBE_TARGETS[seed]
    expected = controller.compute_setpoint_control_signal(q, dqrobotics.DQ([0.0, *target]).vec4())
    np.testing.assert_allclose(references.qp_step(robot, q, target, W, w, 10.0, 0.01), expected, atol=1e-9)


def test_the_cube_planes_point_inward_and_bound_the_task_cube():
    planes = np.array([p.vec8() for p in references.cube_planes()])
    centre = np.array(task.CUBE_CENTRE)
    assert np.allclose(planes[:, 1:4] @ centre - planes[:, 4], task.CUBE_HALF)      # the centre: half a side in
    corner = centre + task.CUBE_HALF * np.array([1.0, 1.0, 1.0])
    assert np.isclose((planes[:, 1:4] @ corner - planes[:, 4]).min(), 0.0)


def test_the_start_is_inside_the_cube_and_the_shaft_near_the_sphere():
    x = check._task_robot().fkm(task.VS050_START)
    tip = x.translation().vec3()
    assert np.all(np.abs(tip - np.array(task.CUBE_CENTRE)) < task.CUBE_HALF)
    robot = check._task_robot()
    _, w = references.sphere_constraint(robot, task.VS050_START, 1.0)
    assert w[0] < 0 < w[0] + 1e-4          # the line starts 7.7 mm from the centre: the VFI pulls it in


# ---------------------------------------------------------------------- the class of students (tests/students_part4.py)
def _judged(names):
    asked = check.HOMEWORK.questions(0)
    answered = as_the_grader_reads(check.HOMEWORK.answer_function()(names, asked))
    return check.HOMEWORK.judge({"main": answered, "variations": []}, asked)


def _text(report):
    return " ".join(message for _, _, message in report.rows)


# ---------------------------------------------------------------------- non-solutions and bad answers
def test_nothing_answered_is_not_answered_and_earns_nothing():
    verdict = _judged({})
    assert sum(verdict.points.values()) == 0
    assert all(r.rows[0][1] == "not tested" and "not answered yet" in r.rows[0][2] for r in verdict.reports)
    assert set(verdict.missing) >= {check.CLASS_NAME, "cube_constraints", "cube_history"}


def test_dqlesson_s_own_rows_are_refused_by_origin_and_held_for_review():
    names = cohort.namespace(cohort.RIGHT[0])
    names["cube_constraints"] = references.cube_constraints
    verdict = _judged(names)
    assert verdict.points["cube_constraints"] == 0 and "dqlesson's own code" in _text(verdict.reports[1])
    assert verdict.review == ["cube_constraints is dqlesson's own code"]


def test_a_typed_or_garbage_history_fails_with_its_reason():
    names = cohort.namespace(cohort.RIGHT[5])             # no runs: the class and the rows only
    names.update(eta=10.0, damping=0.01, eta_d=1.0)
    names["cube_history"] = [[0.0, 1.0472, 1.0472, 0.0, 1.0472, 0.0], [0.0, 1.05, 1.04, 0.0, 1.05, 0.0]]
    names["sphere_history"] = "q"
    verdict = _judged(names)
    cube, sphere = _text(verdict.reports[3]), _text(verdict.reports[4])
    assert "2 rows" in cube and "1600 steps" in cube and "law gives" in cube
    assert "not numbers" in sphere or "is not" in sphere
    assert verdict.points["cube_run"] == verdict.points["sphere_run"] == 0


def test_an_oversized_history_is_a_problem_of_its_row():
    names = {"cube_history": np.zeros((4 * check.STEPS, 6)), "eta": 10.0, "damping": 0.01, "eta_d": 1.0}
    verdict = _judged(names)
    assert "rows; the four targets" in _text(verdict.reports[3])


def test_the_check_never_raises_on_broken_code():
    def broken(robot, q, eta_d):
        raise ZeroDivisionError("oops")

    class Broken:
        @staticmethod
        def kinematics():
            return 42

    verdict = _judged({"cube_constraints": broken, "sphere_constraint": lambda robot, q, eta_d: "W",
                       check.CLASS_NAME: Broken})
    assert "raised ZeroDivisionError: oops" in _text(verdict.reports[1])
    assert "not the pair (W, w)" in _text(verdict.reports[2])
    assert "not a dual quaternion" in _text(verdict.reports[0]) or "fkm" in _text(verdict.reports[0])


def test_a_float32_history_passes_by_the_law():
    names = cohort.namespace(cohort.RIGHT[0])
    names["cube_history"] = names["cube_history"].astype(np.float32)
    verdict = _judged(names)
    assert verdict.reports[3].passed, _text(verdict.reports[3])


def test_a_figure_is_judged_by_the_history_it_draws_not_by_the_run_s_points():
    names = cohort.namespace(cohort.RIGHT[0])
    names["cube_history"] = names["cube_history"][:800]                 # two targets of four: a wrong run
    verdict = _judged(names)
    assert verdict.points["cube_run"] == 0 and "800 rows" in _text(verdict.reports[3])
    assert verdict.points["figures"] == check.PARTS["figures"], _text(verdict.reports[5])
    assert "your 800 rows" in _text(verdict.reports[5])


def test_no_plot_is_not_answered_and_dqlesson_s_plot_is_refused_by_origin():
    from dqlesson.drawing.qp import plot_distances
    names = cohort.namespace(cohort.RIGHT[0])
    del names[check.PLOT_NAME]
    verdict = _judged(names)
    assert verdict.points["figures"] == 0 and check.PLOT_NAME in verdict.missing
    assert verdict.reports[5].rows[0][1] == "not tested" and "not answered yet" in verdict.reports[5].rows[0][2]
    names[check.PLOT_NAME] = plot_distances
    verdict = _judged(names)
    assert verdict.points["figures"] == 0 and "dqlesson's own code" in _text(verdict.reports[5])
    assert verdict.review == [f"{check.PLOT_NAME} is dqlesson's own code"]


def test_a_figure_without_its_run_is_not_tested_and_a_broken_plot_says_what_raised():
    names = cohort.namespace(cohort.RIGHT[0])
    del names["sphere_history"]
    report = _judged(names).reports[5]
    assert report.status("cube figure") == "passed" and report.status("sphere figure") == "not tested"
    assert not report.passed and "needs sphere_history" in report.message("sphere figure")
    names[check.PLOT_NAME] = lambda kind, history: 1 / 0
    assert "plot_run('cube', cube_history) raised ZeroDivisionError" in _text(_judged(names).reports[5])


def test_the_homework_is_built_in_for_the_grader():
    from dqgrade.homeworks import find_homework
    module, homework = find_homework("part4")
    assert module == "dqlesson.homework.part4" and homework is check.HOMEWORK
    assert "dqlesson.constraints" in homework.withheld


# ---------------------------------------------------------------------- the grader's re-run from another start
def _rerun(student, given):
    """The student's cells as the class grader re-runs them: the given values replaced (grading.run.with_given)."""
    import dataclasses

    from dqgrade.run import with_given
    return dataclasses.replace(student, given=with_given(student.given, given, tagged=True))


def _answers(student, variation_student=None):
    asked = check.HOMEWORK.questions(0)
    answer = check.HOMEWORK.answer_function()
    main = json.loads(json.dumps(answer(cohort.namespace(student), asked)))
    if variation_student is None:
        return {"main": main, "variations": [main]}, asked           # a pasted history: the same rows again
    variation = check.HOMEWORK.variations(0)[0]
    again = json.loads(json.dumps(answer(cohort.namespace(variation_student), dict(asked, variation=variation))))
    return {"main": main, "variations": [again]}, asked


def test_a_run_from_the_given_start_follows_the_re_run_and_earns_its_points():
    student = cohort.RIGHT[0]
    answers, asked = _answers(student, _rerun(student, check.HOMEWORK.variations(0)[0]["given"]))
    verdict = check.HOMEWORK.judge(answers, asked)
    assert verdict.points == check.PARTS
    for report in verdict.reports[3:5]:
        assert report.status("re-run") == "passed", _text(report)
    assert "re-run" not in {part for part, _, _ in verdict.reports[5].rows}     # the figures are judged once
    assert "figures" not in answers["variations"][0]


def test_pasted_histories_do_not_follow_the_re_run_and_earn_nothing():
    answers, asked = _answers(cohort.RIGHT[0])
    verdict = check.HOMEWORK.judge(answers, asked)
    assert verdict.points["cube_run"] == verdict.points["sphere_run"] == 0
    assert "the history stayed the same" in verdict.reports[3].message("re-run")
    assert all(verdict.points[part] == check.PARTS[part] for part in ("robot", "cube_constraints", "figures"))


def test_the_variation_starts_inside_the_cube():
    for secret in range(5):
        q = check.HOMEWORK.variations(secret)[0]["given"]["q_init"]
        assert np.max(np.abs(np.array(q) - task.VS050_START)) <= 0.01
        tip = check._task_robot().fkm(q).translation().vec3()
        assert np.all(np.abs(tip - np.array(task.CUBE_CENTRE)) < task.CUBE_HALF - 0.005)


def test_dqlesson_s_own_qp_run_is_refused_by_origin_not_by_value():
    from dqlesson.robotics import qp_control_run
    robot = check._task_robot()
    run = qp_control_run(robot, task.VS050_START, np.array([0.0, *task.CUBE_TARGETS[0]]), gain=10.0, damping=0.01,
                         constraints=lambda q: references.cube_constraints(robot, q, 1.0), horizon=0.05)
    gains = {"eta": 10.0, "damping": 0.01, "eta_d": 1.0}
    for value in (run.q, list(run.q)):
        verdict = _judged({"cube_history": value, **gains})
        assert "dqlesson's own run" in _text(verdict.reports[3]) and verdict.review == ["cube_history is dqlesson's own code"]
    copied = _judged({"cube_history": run.q.copy(), **gains})            # a copy: judged by the law like any run
    assert "dqlesson's own run" not in _text(copied.reports[3]) and copied.reports[3].status("law") == "passed"
