"""Part 2 of the homework check, tried as a class of students would: control loops written in
several right styles, all accepted; the usual mistakes in a loop, each rejected in the row that
shows it, with the cause named (the sign, τ, ητ, the target, Jᵀ for J⁺, aliasing, the
stopping rule) where the run's steps show it.

The task's numbers come from :mod:`dqlesson.lesson`, so that a change of the homework is one edit.
"""
import math

import numpy as np
import pytest

from dqlesson import DQ, j_, lesson, vec3
from dqlesson.control import closed_loop_position_control, closed_loop_position_control_batch
from dqlesson.homework import check_position_control, controller, position_control_report
from dqlesson.robots import TwoDofPlanarRobot as Reference

from .test_homework_robot_class import Student, parts

TD, THETA0, (HL1, HL2) = lesson.HOMEWORK_TD, lesson.HOMEWORK_THETA0, lesson.HOMEWORK_LENGTHS
ETA, TAU, THRESHOLD, MAX = lesson.ETA, lesson.TAU, lesson.THRESHOLD, lesson.MAX_ITERATIONS
REACH = HL1 + HL2
#: A target beyond the reach (on the line of t_d) and the damping that lets the loop settle there.
BEYOND = (TD[0], 1.25 * TD[1], TD[2])
DAMPING = 0.3


class Robot:
    """A right robot in numpy (fast enough for 10 000-step loops): fkm gives 3 numbers."""

    def __init__(self, l1, l2):
        self.l1, self.l2 = l1, l2

    def fkm(self, theta):
        a, b = np.ravel(theta)
        return np.array([self.l1 * math.cos(a) + self.l2 * math.cos(a + b),
                         self.l1 * math.sin(a) + self.l2 * math.sin(a + b), 0.0])

    def translation_jacobian(self, theta):
        a, b = np.ravel(theta)
        s1, c1, s12, c12 = math.sin(a), math.cos(a), math.sin(a + b), math.cos(a + b)
        return np.array([[-self.l1 * s1 - self.l2 * s12, -self.l2 * s12],
                         [self.l1 * c1 + self.l2 * c12, self.l2 * c12], [0.0, 0.0]])


ROBOT = Robot(HL1, HL2)


def lesson_loop(td=TD, theta0=THETA0, eta=ETA, tau=TAU, *, inverse=np.linalg.pinv, sign=-1.0, step=None,
                stop=True, steps=MAX, robot=ROBOT):
    """The solution's loop: error, J⁺, one Euler step, then the stopping rule; knobs for the usual mistakes."""
    td = np.asarray(td, dtype=float)
    theta = np.array(theta0, dtype=float)
    history = [theta]
    previous = None
    for _ in range(steps):
        error = robot.fkm(theta) - td
        theta_dot = sign * eta * inverse(robot.translation_jacobian(theta)) @ error
        theta = theta + (tau if step is None else step) * theta_dot
        history.append(theta)
        if stop and previous is not None and np.linalg.norm(error - previous) / tau <= THRESHOLD:
            break
        previous = error
    return np.array(history)


# ---------------------------------------------------------------------- right, in other styles
def rule_before_step():
    """Checks the rule first and breaks before stepping: the history ends one row earlier."""
    theta, history, previous = np.array(THETA0), [np.array(THETA0)], None
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        history.append(theta)
        previous = error
    return history                                    # a list of arrays


def with_dual_quaternions():
    """The lesson's style: fkm a pure quaternion, t_d = 2ĵ, vec3 where numbers are needed, a while loop."""
    robot, td = Student(HL1, HL2), 2 * j_
    theta = np.array([0.0, math.pi / 2])
    history, error_old, k = [theta], None, 0
    while k < MAX:
        error = robot.fkm(theta) - td
        theta = theta - TAU * ETA * np.linalg.pinv(robot.translation_jacobian(theta)) @ vec3(error)
        history.append(theta)
        if error_old is not None and (error - error_old).norm().vec4()[0] / TAU <= THRESHOLD:
            break
        error_old, k = error, k + 1
    return np.array(history)


def columns():
    """θ kept as a column (2, 1): the history is (N, 2, 1)."""
    theta = np.array([[THETA0[0]], [THETA0[1]]])
    history, previous = [theta], None
    for _ in range(MAX):
        error = (ROBOT.fkm(theta) - np.array(TD)).reshape(3, 1)
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        history.append(theta)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return np.array(history)


def copies_in_place():
    """``theta += …`` is fine when each row appended is a copy."""
    theta, history, previous = np.array(THETA0, dtype=float), [np.array(THETA0, dtype=float)], None
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        theta -= TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        history.append(theta.copy())
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return history


def stops_on_the_error():
    """Stops when the error itself is small (a rule of its own: the check notes it, and accepts)."""
    theta, history = np.array(THETA0), [np.array(THETA0)]
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        if np.linalg.norm(error) < 1e-4:
            break
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        history.append(theta)
    return np.array(history)


def damped(td=BEYOND, damping=DAMPING):
    """The damped pseudo-inverse Jᵀ(JJᵀ + λ²I)⁻¹ for a target beyond the reach."""
    return lesson_loop(td=td, inverse=lambda J: J.T @ np.linalg.inv(J @ J.T + damping ** 2 * np.eye(3)))


class OwnTrajectory:
    """A student's own record of the run, with theta (N, 2) and final_theta (2,)."""

    def __init__(self, history):
        self.theta, self.final_theta = np.asarray(history)[:-1], np.asarray(history)[-1]


RIGHT = {
    "the solution's loop": (lambda: lesson_loop(), {}),
    "rule checked before the step": (rule_before_step, {}),
    "dual quaternions and a while loop": (with_dual_quaternions, {}),
    "θ as a column, history (N, 2, 1)": (columns, {}),
    "a list of lists": (lambda: lesson_loop().tolist(), {}),
    "only the final θ, as a column": (lambda: lesson_loop()[-1].reshape(2, 1), {}),
    "theta += … with copies": (copies_in_place, {}),
    "stops on the error itself": (stops_on_the_error, {}),
    "damped, beyond the reach": (damped, {"td": BEYOND}),
    "the student's own trajectory object": (lambda: OwnTrajectory(lesson_loop()), {}),
    "an instance of the student's robot": (lambda: lesson_loop(), {"robot": Robot(HL1, HL2)}),
}


def judged(result, robot=Robot, **options):
    report = position_control_report(robot, result, **options)
    return report, parts(report)


@pytest.mark.parametrize("style", RIGHT)
def test_every_right_style_passes(style):
    make, options = RIGHT[style]
    report, r = judged(make(), robot=options.pop("robot", Robot), **options)
    assert report.passed, str(report)
    assert [p for p, _, _ in report.rows][:2] == ["run", "start"]


def test_the_solutions_loop_passes_every_row():
    _, r = judged(lesson_loop())
    assert {p: s for p, (s, _) in r.items()} == {"run": "note", "start": "passed", "target": "passed",
                                                   "path": "passed", "stop": "passed", "reached": "passed"}
    assert "as soon as the stopping rule held" in r["stop"][1]


def test_a_rule_of_ones_own_is_noted_not_failed():
    _, r = judged(stops_on_the_error())
    assert r["stop"][0] == "note" and "before the lesson's stopping rule held" in r["stop"][1]


def test_beyond_the_reach_the_nearest_point_is_accepted():
    _, r = judged(damped(), td=BEYOND)
    rho = math.hypot(*BEYOND)
    assert r["target"][0] == "note" and f"(|t_d| = {rho:g} m > l1 + l2 = {REACH:g} m)" in r["target"][1]
    assert r["reached"][0] == "passed" and "the nearest reachable point" in r["reached"][1]


def test_inside_the_inner_circle_the_target_row_says_why():
    _, r = judged(lesson_loop(td=(0.1, 0, 0), steps=5), td=(0.1, 0.0), l1=1.0, l2=0.5)
    assert "|t_d| = 0.1 m < |l1 - l2| = 0.5 m" in r["target"][1]


def test_the_same_posture_one_turn_further_is_the_same_start():
    report, _ = judged(lesson_loop(theta0=(THETA0[0] + 2 * math.pi, THETA0[1])))
    assert report.passed, str(report)


def test_check_function_shows_the_report_and_returns_bool(capsys):
    assert check_position_control(Robot, lesson_loop()) is True
    assert check_position_control(Robot, lesson_loop(sign=1.0, steps=300)) is False
    out = capsys.readouterr().out
    assert "Checking the position-control run: all checks passed" in out and "path     FAILED" in out


# ---------------------------------------------------------------------- the usual mistakes
def aliased():
    """``theta += …`` and ``append(theta)``: every row is the same array, changed in place."""
    theta, previous = np.array(THETA0, dtype=float), None
    history = [theta]
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        theta += -TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        history.append(theta)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return np.array(history)


def never_updates():
    """Computes the new θ but appends the old one."""
    theta, history = np.array(THETA0), []
    for _ in range(30):
        error = ROBOT.fkm(theta) - np.array(TD)
        new_theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error  # noqa: F841
        history.append(theta)
    return np.array(history)


def without_theta0():
    return lesson_loop()[1:]


def nan_after(k=10):
    history = lesson_loop()
    history[k:] = np.nan
    return history


def dqlesson_run():
    return closed_loop_position_control(Reference(HL1, HL2), list(THETA0), TD)


SHORT_TD = (TD[0], 0.75 * TD[1], TD[2])      # a typo in the target: 1.5ĵ for 2ĵ

#: (name, the run, options for the check, the row that fails, words its message must hold)
MISTAKES = [
    ("the sign flipped", lambda: lesson_loop(sign=1.0), {}, "path", ["error grew", "sign is flipped"]),
    ("the stopping rule ignored", lambda: lesson_loop(stop=False), {}, "stop",
     ["held at step", f"went on to step {MAX}", "is the break missing"]),
    ("a fixed 200 steps", lambda: lesson_loop(stop=False, steps=200), {}, "stop", ["went on to step 200", "break"]),
    ("a fixed 20 steps", lambda: lesson_loop(stop=False, steps=20), {}, "stop",
     ["ended after 20 steps", "had not held", "fixed number of steps"]),
    ("theta += … appended", aliased, {}, "history", ["same θ", "in place", "theta = theta + tau * theta_dot",
                                                       "theta.copy()"]),
    ("θ never updated", never_updates, {}, "history", ["θ never changes", "does the loop update theta"]),
    ("a target typo", lambda: lesson_loop(td=SHORT_TD), {}, "reached",
     ["stopped moving", f"aims at t_d = ({SHORT_TD[0]:g}, {SHORT_TD[1]:g}, 0) instead of (0, 2, 0)"]),
    ("the target's sign", lambda: lesson_loop(td=(0, -2, 0)), {}, "path",
     ["error grew", "aims at t_d = (0, -2, 0) instead of (0, 2, 0)"]),
    ("τ forgotten", lambda: lesson_loop(step=1.0, steps=50), {}, "path", ["the step misses its τ"]),
    ("ητ = 2", lambda: lesson_loop(eta=2 / TAU, steps=2000), {}, "path", ["ητ ≈ 2", "1 − ητ = -1", "cannot settle"]),
    ("a gain too small", lambda: lesson_loop(eta=5.0, steps=60), {}, "stop",
     ["ended after 60 steps", "ητ ≈ 0.005", "check η and τ"]),
    ("Jᵀ for J⁺", lambda: lesson_loop(inverse=lambda J: J.T), {}, "reached",
     ["stopped moving", "transpose", "np.linalg.pinv"]),
    ("θ(0) in degrees", lambda: lesson_loop(theta0=(0, 90)), {}, "start", ["started at θ = [0, 90]", "in degrees?"]),
    ("θ(0) missing from the history", without_theta0, {}, "start", ["θ(0) is missing", "theta_history = [theta]"]),
    ("the break left in", lambda: lesson_loop(steps=0), {}, "reached", ["the loop made no steps"]),
    ("the plain pseudo-inverse beyond the reach", lambda: lesson_loop(td=BEYOND), {"td": BEYOND}, "path",
     ["joint speeds reach", "rpm", "stretched arm", "damped pseudo-inverse"]),
    ("NaN", nan_after, {}, "path", ["not finite from step 10", "diverged"]),
    ("dqlesson's Trajectory", dqlesson_run, {}, "run", ["Trajectory from dqlesson's controller", "your own loop"]),
    ("dqlesson's robot class", lambda: lesson_loop(), {"robot": Reference}, "run",
     ["dqlesson's own class", "the class you wrote in part 1"]),
    ("the history transposed", lambda: lesson_loop().T, {}, "run", ["transposed?"]),
    ("three joints", lambda: np.zeros((4, 3)), {}, "run", ["(N, 2)"]),
    ("not numbers", lambda: "theta_history", {}, "run", ["expected the θ history"]),
]


@pytest.mark.parametrize("name,make,options,part,words", MISTAKES, ids=[m[0] for m in MISTAKES])
def test_each_usual_mistake_is_named(name, make, options, part, words):
    options = dict(options)
    report, r = judged(make(), robot=options.pop("robot", Robot), **options)
    assert not report.passed, str(report)
    status, message = r[part]
    assert status == "failed", str(report)
    for word in words:
        assert word in message, str(report)


def test_only_one_row_gets_the_laws_diagnosis():
    report, _ = judged(lesson_loop(sign=1.0))
    assert sum("sign is flipped" in m for _, _, m in report.rows) == 1


def test_a_lone_final_theta_is_judged_where_it_ended():
    report, r = judged(lesson_loop()[-1])
    assert report.passed and r["start"][0] == r["path"][0] == r["stop"][0] == "note", str(report)
    report, r = judged(np.array([0.0, math.pi / 2]))
    assert r["reached"][0] == "failed"
    _, r = judged([np.nan, 0.0])
    assert r["path"][0] == "failed" and "not finite" in r["path"][1]


def test_lengths_come_from_the_robot_not_its_code():
    class Lies(Robot):
        def fkm(self, theta):
            return np.array(TD)                # always claims to be at the target

    report, r = judged(lesson_loop(steps=0), robot=Lies(HL1, HL2))
    assert not report.passed and r["reached"][0] == "failed"
    report, r = judged(lesson_loop(steps=5), robot=object())
    assert "cannot tell the link lengths" in r["run"][1]


def test_dqlesson_batches_are_refused_too():
    batch = closed_loop_position_control_batch(Reference(HL1, HL2), [THETA0], TD)
    _, r = judged(batch)
    assert r["run"][0] == "failed" and "dqlesson's controller" in r["run"][1]


def test_a_check_never_raises():
    class Hostile:
        def __array__(self, *args, **kwargs):
            raise RuntimeError("no")

    for result, td in ((Hostile(), TD), (lesson_loop(), "two j"), (None, TD), ([[1, 2], [3]], TD)):
        report = position_control_report(Robot, result, td=td)
        assert not report.passed and report.rows[0][1] == "failed"


def test_the_check_is_quick_on_the_longest_run():
    import time

    history = lesson_loop(stop=False)
    start = time.perf_counter()
    judged(history)
    assert time.perf_counter() - start < 1.0
    assert controller.TOLERANCE == 1e-3
