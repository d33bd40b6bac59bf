"""Part 2 of the homework check, tried as a class of students would: control loops written in
many right styles, all accepted; the usual mistakes in a loop, each rejected with its cause named
(the law's row names what the steps follow instead; the history's row rows that do not belong;
the stop's row which early stop it is), and never with the controller's points.

Every student here is code that runs a loop with a robot (dqlesson's reference or a class
written by hand); no expected history is typed in. The task's numbers come from
:mod:`dqlesson.lessons.part1`, so that a change of the homework is one edit.
"""
import functools
import math
from pathlib import Path

import nbformat
import numpy as np
import pytest

from dqlesson import E_, i_, j_, k_, translation, vec3
from dqlesson.lessons import part1 as lesson
from dqlesson.control import closed_loop_position_control, closed_loop_position_control_batch
from dqlesson.homework import check_position_control, position_control_report
from dqlesson.homework.part1 import history
from dqlesson.planar import TwoDofPlanarRobot as Reference

TD, THETA0, (HL1, HL2) = lesson.HOMEWORK_TD, lesson.HOMEWORK_THETA0, lesson.HOMEWORK_LENGTHS
ETA, TAU, THRESHOLD, MAX = lesson.ETA, lesson.TAU, lesson.THRESHOLD, lesson.MAX_ITERATIONS
REACH = HL1 + HL2
#: A target beyond the reach (on the line of t_d) and the damping that lets the loop settle there.
BEYOND = (TD[0], 1.25 * TD[1], TD[2])
DAMPING = 0.3
#: The rows that give the controller its points: all of them must pass.
GRADED = ("run", "start", "law", "path", "stop", "reached")


# ---------------------------------------------------------------------- robots students write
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


class DQRobot(Robot):
    """The exercise's way: fkm the translation of r(θ1) t(l1) r(θ2) t(l2), a pure quaternion."""

    def fkm(self, theta):
        def r(angle):
            return math.cos(angle / 2) + k_ * math.sin(angle / 2)

        def t(length):
            return 1 + 0.5 * E_ * i_ * length

        return translation(r(theta[0]) * t(self.l1) * r(theta[1]) * t(self.l2))


class VectorOfDQ(DQRobot):
    """fkm with dual quaternions, returned as vec3."""

    def fkm(self, theta):
        return vec3(super().fkm(theta))


class NumericJacobian(Robot):
    """The Jacobian by finite differences of fkm (forward or central), as part 1 allows."""

    def __init__(self, l1, l2, h=1e-6, central=False):
        super().__init__(l1, l2)
        self.h, self.central = h, central

    def translation_jacobian(self, theta):
        theta, columns = np.ravel(theta).astype(float), []
        for i in range(2):
            d = np.zeros(2)
            d[i] = self.h
            low = self.fkm(theta - d) if self.central else self.fkm(theta)
            columns.append((self.fkm(theta + d) - low) / (self.h * (2 if self.central else 1)))
        return np.column_stack(columns)


class SwappedColumns(Robot):
    def translation_jacobian(self, theta):
        return super().translation_jacobian(theta)[:, ::-1]


class AbsoluteTheta2(Robot):
    """Link 2 taken to point at θ2 (not θ1 + θ2) in the Jacobian only."""

    def translation_jacobian(self, theta):
        a, b = np.ravel(theta)
        return np.array([[-self.l1 * math.sin(a), -self.l2 * math.sin(b)],
                         [self.l1 * math.cos(a), self.l2 * math.cos(b)], [0.0, 0.0]])


class RotationJacobian(Robot):
    """The Jacobian of the rotation (its x, y, z rows: only z moves) for the translation's."""

    def translation_jacobian(self, theta):
        half = (theta[0] + theta[1]) / 2
        return np.array([[0.0, 0.0], [0.0, 0.0], [0.5 * math.cos(half), 0.5 * math.cos(half)]])


class TwiceAsFar(Robot):
    """fkm without the ½ of the translations: every point twice as far."""

    def fkm(self, theta):
        return 2 * super().fkm(theta)


ROBOT = Robot(HL1, HL2)


def lesson_loop(td=TD, theta0=THETA0, eta=ETA, tau=TAU, *, inverse=np.linalg.pinv, sign=-1.0, step=None,
                stop=True, steps=MAX, robot=ROBOT):
    """The solution's loop: error, J⁺, one Euler step, append, then the stopping rule; knobs for the usual mistakes."""
    td = np.asarray(td, dtype=float)
    theta = np.array(theta0, dtype=float)
    theta_history = [theta]
    previous_error = None
    for _ in range(steps):
        error = robot.fkm(theta) - td
        theta_dot = sign * eta * inverse(robot.translation_jacobian(theta)) @ error
        theta = theta + (tau if step is None else step) * theta_dot
        theta_history.append(theta)
        if stop and previous_error is not None and np.linalg.norm(error - previous_error) / tau <= THRESHOLD:
            break
        previous_error = error
    return np.array(theta_history)


def damped_inverse(damping):
    return lambda J: J.T @ np.linalg.inv(J @ J.T + damping ** 2 * np.eye(3))


# ---------------------------------------------------------------------- right, in many styles
def the_notebooks_skeleton_filled():
    """The notebook's cell with its three TODOs done, with a DQ robot: td = 2ĵ, vec3 of the error."""
    robot = DQRobot(1.0, 1.0)
    eta, tau, threshold, max_iterations = 200.0, 0.001, 0.01, 10_000
    td = 2 * j_
    theta = np.array([0.0, math.pi / 2])
    theta_history = [theta]
    previous_error = None
    for k in range(max_iterations):
        error = robot.fkm(theta) - td
        theta_dot = -eta * np.linalg.pinv(robot.translation_jacobian(theta)) @ vec3(error)
        theta = theta + tau * theta_dot
        theta_history.append(theta)
        if previous_error is not None and np.linalg.norm(vec3(error - previous_error)) / tau <= threshold:
            break
        previous_error = error
    return np.array(theta_history)


def rule_before_step():
    """Checks the rule first and breaks before stepping: the history ends one row earlier; a list of arrays."""
    theta, theta_history, previous = np.array(THETA0), [np.array(THETA0)], None
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        previous = error
    return theta_history


def new_error_after_the_step():
    """Computes the error of the new θ right after the step and compares it with the old one."""
    theta, theta_history = np.array(THETA0), [np.array(THETA0)]
    error = ROBOT.fkm(theta) - np.array(TD)
    for _ in range(MAX):
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        new_error = ROBOT.fkm(theta) - np.array(TD)
        if np.linalg.norm(new_error - error) / TAU <= THRESHOLD:
            break
        error = new_error
    return np.array(theta_history)


def a_while_loop():
    """A while loop on the rule's quantity, the first step made before it."""
    td = np.array(TD)
    theta = np.array(THETA0)
    theta_history = [theta]
    error = ROBOT.fkm(theta) - td
    rate = math.inf
    while rate > THRESHOLD and len(theta_history) <= MAX:
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        new_error = ROBOT.fkm(theta) - td
        rate, error = np.linalg.norm(new_error - error) / TAU, new_error
    return np.array(theta_history)


def columns():
    """θ kept as a column (2, 1): the history is (N, 2, 1)."""
    theta = np.array([[THETA0[0]], [THETA0[1]]])
    theta_history, previous = [theta], None
    for _ in range(MAX):
        error = (ROBOT.fkm(theta) - np.array(TD)).reshape(3, 1)
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return np.array(theta_history)


def copies_in_place():
    """``theta += …`` is fine when each row appended is a copy."""
    theta, theta_history, previous = np.array(THETA0, dtype=float), [np.array(THETA0, dtype=float)], None
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        theta -= TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta.copy())
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return theta_history


def preallocated(fill=np.zeros, trim=True):
    """A preallocated array, filled row by row; trimmed to the rows the loop filled (or not: a mistake)."""
    theta_history = fill((MAX + 1, 2))
    theta_history[0] = THETA0
    previous = None
    for k in range(MAX):
        theta = theta_history[k]
        error = ROBOT.fkm(theta) - np.array(TD)
        theta_history[k + 1] = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return theta_history[:k + 2] if trim else theta_history


def plain_floats():
    """No numpy in the state: two floats, a list of tuples, the 2×2 system solved by Cramer's rule."""
    a, b = THETA0
    theta_history, previous = [(a, b)], None
    for _ in range(MAX):
        x, y, _ = ROBOT.fkm((a, b))
        ex, ey = x - TD[0], y - TD[1]
        (j11, j12), (j21, j22), _ = ROBOT.translation_jacobian((a, b))
        det = j11 * j22 - j12 * j21
        da, db = (j22 * ex - j12 * ey) / det, (-j21 * ex + j11 * ey) / det
        a, b = a - TAU * ETA * da, b - TAU * ETA * db
        theta_history.append((a, b))
        if previous is not None and math.hypot(ex - previous[0], ey - previous[1]) / TAU <= THRESHOLD:
            break
        previous = (ex, ey)
    return theta_history


def errors_kept():
    """Keeps every error in a list and compares the last two; the history grows with np.vstack."""
    theta = np.array(THETA0)
    theta_history, errors = theta.reshape(1, 2), []
    for _ in range(MAX):
        errors.append(ROBOT.fkm(theta) - np.array(TD))
        theta = theta + TAU * (-ETA * np.linalg.lstsq(ROBOT.translation_jacobian(theta), errors[-1], rcond=None)[0])
        theta_history = np.vstack([theta_history, theta])
        if len(errors) > 1 and np.linalg.norm((errors[-1] - errors[-2]) / TAU) < THRESHOLD:
            break
    return theta_history


def own_numbers(l1=0.7, l2=1.3, theta0=(0.3, 1.2), td=(0.2, 1.6, 0.0), eta=100.0, tau=0.002):
    """Another task: other lengths, start, target, gain and sampling time, told to the check."""
    return lesson_loop(td=td, theta0=theta0, eta=eta, tau=tau, robot=Robot(l1, l2))


def with_the_reference_robot():
    """dqlesson's robot in the loop (the check cannot know; the class passed is the student's), while k < …."""
    robot, td = Reference(HL1, HL2), 2 * j_
    theta, theta_history, previous_error, k = [0.0, math.pi / 2], [[0.0, math.pi / 2]], None, 0
    while k < MAX:
        error = robot.fkm(theta) - td
        theta = list(np.array(theta) - TAU * ETA * np.linalg.pinv(robot.translation_jacobian(theta)) @ vec3(error))
        theta_history.append(theta)
        if previous_error is not None and vec3(error - previous_error).dot(vec3(error - previous_error)) ** 0.5 <= \
                THRESHOLD * TAU:
            break
        previous_error, k = error, k + 1
    return theta_history


class OwnTrajectory:
    """A student's own record of the run, with theta (N, 2) and final_theta (2,)."""

    def __init__(self, theta_history):
        self.theta, self.final_theta = np.asarray(theta_history)[:-1], np.asarray(theta_history)[-1]


def explicit(inverse):
    return functools.partial(lesson_loop, inverse=inverse)


def xy_block(inverse):
    """J⁺ from the 2×2 block of the x and y rows (the z row is zero), padded back to 2×3."""
    return lambda J: np.column_stack([inverse(J[:2]), np.zeros(2)])


#: name: (the student, options for the check)
RIGHT = {
    "the solution's loop": (lesson_loop, {}),
    "the notebook's skeleton filled in, DQ robot": (the_notebooks_skeleton_filled, {}),
    "rule checked before the step": (rule_before_step, {}),
    "the new error compared right after the step": (new_error_after_the_step, {}),
    "a while loop": (a_while_loop, {}),
    "θ as a column, history (N, 2, 1)": (columns, {}),
    "a list of lists": (lambda: lesson_loop().tolist(), {}),
    "a tuple of tuples": (lambda: tuple(map(tuple, lesson_loop())), {}),
    "theta += … with copies": (copies_in_place, {}),
    "np.zeros preallocated and trimmed": (preallocated, {}),
    "np.full(nan) preallocated and trimmed": (lambda: preallocated(lambda shape: np.full(shape, np.nan)), {}),
    "plain floats, Cramer's rule": (plain_floats, {}),
    "errors kept in a list, np.vstack, lstsq": (errors_kept, {}),
    "(JᵀJ)⁻¹Jᵀ": (explicit(lambda J: np.linalg.inv(J.T @ J) @ J.T), {}),
    "Jᵀ(JJᵀ)⁻¹ of the x, y block": (explicit(xy_block(lambda J: J.T @ np.linalg.inv(J @ J.T))), {}),
    "np.linalg.inv of the x, y block": (explicit(xy_block(np.linalg.inv)), {}),
    "damped with a tiny λ = 1e-6": (explicit(damped_inverse(1e-6)), {}),
    "vec3 of the DQ robot's fkm in the solution's loop": (lambda: lesson_loop(robot=VectorOfDQ(HL1, HL2)), {}),
    "a Jacobian by forward differences": (lambda: lesson_loop(robot=NumericJacobian(HL1, HL2)), {}),
    "a Jacobian by central differences": (lambda: lesson_loop(robot=NumericJacobian(HL1, HL2, central=True)), {}),
    "dqlesson's reference robot inside the loop": (with_the_reference_robot, {}),
    "the student's own trajectory object": (lambda: OwnTrajectory(lesson_loop()), {}),
    "an instance of the student's robot": (lesson_loop, {"robot": Robot(HL1, HL2)}),
    "no robot given": (lesson_loop, {"robot": None}),
    "another task, told to the check": (own_numbers, {"l1": 0.7, "l2": 1.3, "theta0": (0.3, 1.2),
                                                      "td": (0.2, 1.6), "eta": 100.0, "tau": 0.002}),
    "damped beyond the reach, told to the check": (lambda: lesson_loop(td=BEYOND, inverse=damped_inverse(DAMPING)),
                                                   {"td": BEYOND, "damping": DAMPING}),
    "the history stored as float32": (lambda: lesson_loop(theta0=np.array(THETA0, dtype=np.float32),
                                                          td=np.array(TD, dtype=np.float32)).astype(np.float32), {}),
    "one turn further": (lambda: lesson_loop(theta0=(THETA0[0] + 2 * math.pi, THETA0[1])), {}),
    "the history transposed, one column per step (2, N)": (lambda: lesson_loop().T, {}),
}


def parts(report):
    """``{part: (status, message)}`` of a report."""
    return {part: (status, message) for part, status, message in report.rows}


def judged(result, robot=Robot, **options):
    report = position_control_report(robot, result, **options)
    return report, parts(report)


@pytest.mark.parametrize("style", RIGHT)
def test_every_right_style_passes(style):
    make, options = RIGHT[style]
    options = dict(options)
    report, r = judged(make(), robot=options.pop("robot", Robot), **options)
    assert report.passed, str(report)
    assert [p for p, _, _ in report.rows] == ["run", "start", "target", "law", "path", "stop", "reached"]


def test_there_are_25_right_styles():
    assert len(RIGHT) >= 25


def test_the_solutions_loop_passes_every_row():
    _, r = judged(lesson_loop())
    assert {p: s for p, (s, _) in r.items()} == {"run": "note", "start": "passed", "target": "note", "law": "passed",
                                                   "path": "passed", "stop": "passed", "reached": "passed"}
    assert f"all {len(lesson_loop()) - 1} steps are −τ η J⁺ t̃" in r["law"][1]
    assert "η = 200 1/s, τ = 0.001 s" in r["run"][1]


def test_the_history_may_hold_the_row_after_the_test_or_not():
    with_it, without = lesson_loop(), np.array(rule_before_step())
    assert len(with_it) == len(without) + 1 and np.allclose(with_it[:-1], without, rtol=0, atol=1e-12)
    for theta_history in (with_it, without):
        assert judged(theta_history)[0].passed
    assert not judged(with_it[:-2])[0].passed                  # one row short of the rule: an early stop
    assert not judged(lesson_loop(stop=False, steps=len(with_it)))[0].passed   # one row past it: too late


def test_the_law_follows_the_tau_and_eta_told():
    theta_history = lesson_loop(eta=100.0, tau=0.002)        # the same ητ, so the same steps
    assert judged(theta_history, eta=100.0, tau=0.002)[0].passed
    report, r = judged(lesson_loop(eta=100.0))
    assert r["law"][0] == "failed" and "η ≈ 100" in r["law"][1] and "200" in r["law"][1], str(report)


def test_beyond_the_reach_the_nearest_point_is_accepted():
    _, r = judged(lesson_loop(td=BEYOND, inverse=damped_inverse(DAMPING)), td=BEYOND, damping=DAMPING)
    rho = math.hypot(*BEYOND)
    assert r["target"][0] == "note" and f"(|t_d| = {rho:g} m > l1 + l2 = {REACH:g} m)" in r["target"][1]
    assert r["reached"][0] == "passed" and "the nearest reachable point" in r["reached"][1]


def test_inside_the_inner_circle_the_target_row_says_why():
    _, r = judged(lesson_loop(td=(0.1, 0, 0), steps=5), td=(0.1, 0.0), l1=1.0, l2=0.5)
    assert "|t_d| = 0.1 m < |l1 - l2| = 0.5 m" in r["target"][1]


def test_check_function_shows_the_report_and_returns_bool(capsys):
    assert check_position_control(Robot, lesson_loop()) is True
    assert check_position_control(Robot, lesson_loop(sign=1.0, steps=300)) is False
    out = capsys.readouterr().out
    assert "Checking the position-control run: all checks passed" in out and "law      FAILED" in out


# ---------------------------------------------------------------------- the usual mistakes
def aliased():
    """``theta += …`` and ``append(theta)``: every row is the same array, changed in place."""
    theta, previous = np.array(THETA0, dtype=float), None
    theta_history = [theta]
    for _ in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        theta += -TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return np.array(theta_history)


def never_updates():
    """Computes the new θ but appends the old one."""
    theta, theta_history = np.array(THETA0), []
    for _ in range(30):
        error = ROBOT.fkm(theta) - np.array(TD)
        new_theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error  # noqa: F841
        theta_history.append(theta)
    return np.array(theta_history)


def frozen_pseudo_inverse():
    """J⁺ computed once, at θ(0), before the loop."""
    J_pinv = np.linalg.pinv(ROBOT.translation_jacobian(np.array(THETA0)))
    return lesson_loop(inverse=lambda J: J_pinv)


def one_dof_index_copied():
    """The 1-DoF loop's ``[0]`` left in: θ̇ is one number (row 0 of J⁺ t̃), added to both joints."""
    return lesson_loop(inverse=lambda J: np.linalg.pinv(J)[:1])


def appended_twice():
    """Appends θ at the top of the loop and again after the step."""
    theta = np.array(THETA0)
    theta_history, previous = [theta], None
    for _ in range(MAX):
        theta_history.append(theta)
        error = ROBOT.fkm(theta) - np.array(TD)
        theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        if previous is not None and np.linalg.norm(error - previous) / TAU <= THRESHOLD:
            break
        previous = error
    return np.array(theta_history)


def final_appended_again():
    theta_history = list(lesson_loop())
    theta_history.append(theta_history[-1])                   # "to be sure the final θ is in"
    return np.array(theta_history)


def stop_test(test, eta=ETA, tau=TAU):
    """The solution's loop with its own break test ``test(error, previous_error, k)``; η and τ as the code names them."""
    theta = np.array(THETA0)
    theta_history, previous_error = [theta], None
    for k in range(MAX):
        error = ROBOT.fkm(theta) - np.array(TD)
        theta = theta - tau * eta * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
        theta_history.append(theta)
        if test(error, previous_error, k, tau):
            break
        previous_error = error
    return np.array(theta_history)


def joined_with_or():
    """``or`` for ``and``: the first pass computes error − None, the cell raises after one step, and the list stays."""
    theta = np.array(THETA0)
    theta_history, previous_error = [theta], None
    try:
        for _ in range(MAX):
            error = ROBOT.fkm(theta) - np.array(TD)
            theta = theta - TAU * ETA * np.linalg.pinv(ROBOT.translation_jacobian(theta)) @ error
            theta_history.append(theta)
            if previous_error is not None or np.linalg.norm(error - previous_error) / TAU <= THRESHOLD:
                break
            previous_error = error
    except TypeError:
        pass
    return theta_history


def the_untouched_skeleton():
    """The notebook's cell as it comes: the `break` first."""
    theta = np.array([0.0, math.pi / 2])
    theta_history = [theta]
    for _ in range(10_000):
        break
    return np.array(theta_history)


def without_theta0():
    return lesson_loop()[1:]


def nan_in_the_middle():
    theta_history = lesson_loop()
    theta_history[10] = np.nan
    return theta_history


def dqlesson_run():
    return closed_loop_position_control(Reference(HL1, HL2), list(THETA0), TD)


def rule(limit=THRESHOLD, reverse=False, divide=True):
    """A break test: ‖error − previous‖ (/ τ when ``divide``) compared with ``limit`` (>= when ``reverse``)."""
    def test(error, previous, k, tau):
        if previous is None:
            return False
        rate = np.linalg.norm(error - previous) / (tau if divide else 1)
        return rate >= limit if reverse else rate <= limit
    return test


SHORT_TD = (TD[0], 0.75 * TD[1], TD[2])      # a typo in the target: 1.5ĵ for 2ĵ

#: (name, the student, options for the check, the row that names it, words its message must hold)
MISTAKES = [
    ("η = 20", lambda: lesson_loop(eta=20.0), {}, "law", ["η ≈ 20 1/s", "the task asks η = 200"]),
    ("η = 1000", lambda: lesson_loop(eta=1000.0), {}, "law", ["η ≈ 1000 1/s", "200"]),
    ("J⁺ frozen at θ(0)", frozen_pseudo_inverse, {}, "law", ["J⁺ of θ(0)", "inside the loop"]),
    ("the 1-DoF [0] copied", one_dof_index_copied, {}, "law", ["both joints move by the same amount", "[0]"]),
    ("the sign flipped", lambda: lesson_loop(sign=1.0), {}, "law", ["sign is flipped"]),
    ("the sign flipped, no break", lambda: lesson_loop(sign=1.0, stop=False), {}, "law", ["sign is flipped"]),
    ("τ forgotten", lambda: lesson_loop(step=1.0, steps=50), {}, "law", ["τ is missing"]),
    ("τ applied twice", lambda: lesson_loop(step=TAU * TAU), {}, "law", ["τ is applied twice"]),
    ("τ in θ̇ where η belongs", lambda: lesson_loop(eta=TAU, steps=50), {}, "law", ["τ stands where η belongs"]),
    ("ητ = 2", lambda: lesson_loop(eta=2 / TAU, steps=2000), {}, "law", ["ητ ≈ 2", "cannot settle"]),
    ("Jᵀ for J⁺", lambda: lesson_loop(inverse=lambda J: J.T), {}, "law", ["Jᵀ t̃", "np.linalg.pinv"]),
    ("damped, not told", lambda: lesson_loop(inverse=damped_inverse(0.01)), {}, "law",
     ["damped pseudo-inverse", "λ ≈ 0.01", "damping=0.01"]),
    ("a target typo", lambda: lesson_loop(td=SHORT_TD), {}, "law",
     [f"aims at t_d = ({SHORT_TD[0]:g}, {SHORT_TD[1]:g}, 0), not (0, 2, 0)"]),
    ("the target's sign", lambda: lesson_loop(td=(0, -2, 0)), {}, "law", ["aims at t_d = (0, -2, 0)"]),
    ("Jacobian columns swapped", lambda: lesson_loop(robot=SwappedColumns(HL1, HL2)), {}, "law",
     ["wrong Jacobian", "columns are swapped", "fix translation_jacobian"]),
    ("Jacobian with θ2 absolute", lambda: lesson_loop(robot=AbsoluteTheta2(HL1, HL2)), {}, "law",
     ["wrong Jacobian", "absolute angle"]),
    ("fkm without its ½", lambda: lesson_loop(robot=TwiceAsFar(HL1, HL2)), {}, "law", ["wrong fkm", "twice as far"]),
    ("the rotation's Jacobian", lambda: lesson_loop(robot=RotationJacobian(HL1, HL2)), {"robot": RotationJacobian},
     "history", ["θ never changes", "your translation_jacobian", "fix part 1"]),
    ("a jump typed by hand", lambda: np.array([THETA0, (math.pi / 2, 0.0)]), {}, "law", ["a jump"]),
    ("the final θ typed by hand", lambda: [math.pi / 2, 0.0], {}, "history", ["only the final θ", "theta_history"]),
    ("only the final θ of a right run", lambda: lesson_loop()[-1].reshape(2, 1), {}, "history", ["only the final θ"]),
    ("the untouched skeleton", the_untouched_skeleton, {}, "history", ["only θ(0)", "`break`"]),
    ("θ appended twice per pass", appended_twice, {}, "history", ["twice in a row", "append it once"]),
    ("the final θ appended again", final_appended_again, {}, "history", ["last row repeats", "once more after"]),
    ("np.zeros not trimmed", lambda: preallocated(trim=False), {}, "history", ["all 0", "trim the history"]),
    ("np.full(nan) not trimmed", lambda: preallocated(lambda shape: np.full(shape, np.nan), trim=False), {},
     "history", ["all NaN", "trim the history"]),
    ("theta += … appended", aliased, {}, "history", ["same θ", "in place", "theta = theta + tau * theta_dot"]),
    ("θ never updated", never_updates, {}, "history", ["θ never changes", "does the loop update theta"]),
    ("θ never updated, no robot to ask", never_updates, {"robot": None}, "history",
     ["does the loop update theta", "check translation_jacobian"]),
    (">= for <=", lambda: stop_test(rule(reverse=True)), {}, "stop", ["first test", ">="]),
    ("or for and", joined_with_or, {}, "stop", ["first test", "or"]),
    ("η and τ swapped", lambda: stop_test(rule(), eta=TAU, tau=ETA), {}, "stop", ["first test", "/ eta"]),
    ("the rule without /τ", lambda: stop_test(rule(divide=False)), {}, "stop", ["divide by tau"]),
    ("the rule on the error itself", lambda: stop_test(lambda e, p, k, tau: np.linalg.norm(e) <= THRESHOLD), {},
     "stop", ["‖t̃_k‖ ≤ 0.01 m", "the error itself"]),
    ("a threshold typo, 0.1", lambda: stop_test(rule(limit=10 * THRESHOLD)), {}, "stop",
     ["≤ 0.1 m/s", "the threshold is 0.01 m/s"]),
    ("a fixed 20 steps", lambda: lesson_loop(stop=False, steps=20), {}, "stop", ["fixed 20 steps", "(at step 49)"]),
    ("the break missing", lambda: lesson_loop(stop=False), {}, "stop",
     ["held at step", f"went on to step {MAX}", "is the break missing"]),
    ("a fixed 200 steps", lambda: lesson_loop(stop=False, steps=200), {}, "stop", ["went on to step 200", "break"]),
    ("θ(0) in degrees", lambda: lesson_loop(theta0=(0, 90)), {}, "start", ["started at θ = [0, 90]", "in degrees?"]),
    ("θ(0) missing from the history", without_theta0, {}, "start", ["θ after the first step", "theta_history = [theta]"]),
    ("the plain pseudo-inverse beyond the reach", lambda: lesson_loop(td=BEYOND), {"td": BEYOND}, "path",
     ["joint speeds reach", "rpm", "beyond the reach", "damped pseudo-inverse"]),
    ("NaN in the middle", nan_in_the_middle, {}, "path", ["not finite from row 10", "diverged"]),
    ("NaN in the middle, the law's row", nan_in_the_middle, {}, "law", ["step 9 leads to θ = [nan, nan]"]),
    ("dqlesson's Trajectory", dqlesson_run, {}, "run", ["Trajectory comes from dqlesson's own code", "your own loop"]),
    ("dqlesson's robot class", lesson_loop, {"robot": Reference}, "run",
     ["dqlesson's own class", "the class you wrote in part 1"]),
    ("three joints", lambda: np.zeros((4, 3)), {}, "run", ["(N, 2)"]),
    ("not numbers", lambda: "theta_history", {}, "run", ["not numbers", "expected rows of 2 numbers"]),
]


@functools.lru_cache(maxsize=None)
def mistake_report(name):
    _, make, options, _, _ = next(m for m in MISTAKES if m[0] == name)
    options = dict(options)
    return judged(make(), robot=options.pop("robot", Robot), **options)


@pytest.mark.parametrize("name,part,words", [(m[0], m[3], m[4]) for m in MISTAKES], ids=[m[0] for m in MISTAKES])
def test_each_usual_mistake_is_named_and_earns_nothing(name, part, words):
    report, r = mistake_report(name)
    assert not report.passed, str(report)
    status, message = r[part]
    assert status == "failed", str(report)
    for word in words:
        assert word in message, str(report)


def test_there_are_45_mistakes():
    assert len(MISTAKES) >= 45


@pytest.mark.parametrize("name", [m[0] for m in MISTAKES])
def test_each_failing_row_is_short(name):
    report, _ = mistake_report(name)
    for part, status, message in report.rows:
        assert status != "failed" or len(message) <= 200, f"{part}: {len(message)} characters: {message}"


def notebook_cells(*starts):
    """The sources of notebook 02's code cells that start with (or hold) each of ``starts``, in order."""
    notebook = nbformat.read(Path(__file__).parent.parent / "notebooks" / "02_homework.ipynb", as_version=4)
    code = [cell.source for cell in notebook.cells if cell.cell_type == "code"]
    return [next(source for source in code if start in source) for start in starts]


def test_the_untouched_skeleton_gets_no_green_row():
    """The notebook's own cells, run as they come: imports, the class skeleton, the loop skeleton."""
    namespace = {}
    for source in notebook_cells("import numpy", "class TwoDofPlanarRobot", "theta0 = ", "theta_history = [theta]"):
        exec(source, namespace)                                     # noqa: S102 — the course's own cells
    assert np.asarray(namespace["theta_history"]).shape == (1, 2)
    report = position_control_report(namespace["TwoDofPlanarRobot"], namespace["theta_history"], td=2 * j_,
                                     theta0=(0, math.pi / 2))
    assert all(status != "passed" for _, status, _ in report.rows), str(report)
    assert "`break`" in parts(report)["history"][1]


@pytest.mark.parametrize("name", ["the final θ typed by hand", "a jump typed by hand", "the untouched skeleton",
                                  "only the final θ of a right run"])
def test_no_run_earns_no_controller_row(name):
    """Not every row can fail, but none that gives points passes on its own: law, stop and reached never do."""
    report, r = mistake_report(name)
    for part in ("law", "stop", "reached"):
        assert r[part][0] in ("failed", "not tested"), str(report)


def test_the_issues_two_cheats_fail_as_the_notebook_calls_the_check():
    """A final θ typed by hand, and a two-row history (one jump at about 2200 rad/s), with the notebook's arguments."""
    for result in ([math.pi / 2, 0.0], [[0, math.pi / 2], [math.pi / 2, 0]]):
        report = position_control_report(Robot, result, td=2 * j_, theta0=(0, math.pi / 2))
        assert not report.passed, str(report)


def test_reached_is_never_passed_while_the_arm_moves():
    for make in (lambda: lesson_loop(step=1.0, steps=50), lambda: lesson_loop(eta=2 / TAU, steps=2000),
                 lambda: np.array([THETA0, (math.pi / 2, 0.0)])):
        report, r = judged(make())
        assert r["reached"][0] == "failed" and "still moving" in r["reached"][1], str(report)


def test_the_laws_text_is_said_once_and_the_tau_note_is_gone():
    report, _ = judged(lesson_loop(sign=1.0))
    assert sum("sign is flipped" in m for _, _, m in report.rows) == 1
    assert not any("pass tau=" in m for _, _, m in report.rows)


def test_unused_and_repeated_rows_leave_the_rest_judged():
    """The history row names the rows; the others judge the run without them, and pass if it is right."""
    for name in ("np.zeros not trimmed", "θ appended twice per pass", "the final θ appended again"):
        report, r = mistake_report(name)
        assert {r[p][0] for p in ("start", "law", "path", "stop", "reached")} == {"passed"}, str(report)
        assert "the rows below judge it without them" in r["history"][1]


def test_a_zero_step_where_the_law_gives_zero_is_no_repeated_row():
    td = Reference(HL1, HL2).fkm(list(THETA0)).vec3()              # start on the target: the law stands still
    theta_history = lesson_loop(td=td, steps=3)
    report, r = judged(theta_history, td=td)
    assert "history" not in r and r["law"][0] == "passed", str(report)


def test_a_wrong_robot_is_noted_and_its_law_named():
    report, r = judged(lesson_loop(robot=SwappedColumns(HL1, HL2)), robot=SwappedColumns)
    assert r["robot"][0] == "note" and "translation_jacobian" in r["robot"][1] and "fix part 1" in r["robot"][1]
    assert r["law"][0] == "failed" and "columns are swapped" in r["law"][1]


def test_lengths_come_from_the_robot_not_its_code():
    class Lies(Robot):
        def fkm(self, theta):
            return np.array(TD)                # always claims to be at the target

    report, r = judged(lesson_loop(steps=3), robot=Lies(HL1, HL2))
    assert not report.passed and r["reached"][0] == "failed"
    report, r = judged(lesson_loop(steps=5), robot=object())
    assert "cannot tell the link lengths" in r["run"][1]


def test_lengths_with_other_names_are_read_from_the_robots_fkm():
    class OtherNames:
        def __init__(self, a1, a2):
            self.a1, self.a2 = a1, a2

        def fkm(self, theta):
            return Reference(self.a1, self.a2).fkm(list(np.ravel(theta)))

    report, r = judged(lesson_loop(), robot=OtherNames(HL1, HL2))
    assert report.passed, str(report)
    report, r = judged(lesson_loop(), robot=OtherNames(0.7, 1.3))   # other lengths: the run does not follow their law
    assert r["law"][0] == "failed", str(report)


def test_a_replay_that_answers_nothing_is_judged_by_the_numbers():
    """A robot that keeps its lengths and answers no call is judged by the numbers of its run alone."""
    class Replay:
        l1, l2 = HL1, HL2

        def fkm(self, theta):
            raise RuntimeError("not asked for this θ")

        translation_jacobian = fkm

    assert judged(lesson_loop(), robot=Replay())[0].passed
    report, r = judged(lesson_loop(robot=RotationJacobian(HL1, HL2)), robot=Replay())
    assert "does the loop update theta" in r["history"][1] and "check translation_jacobian" in r["history"][1]
    report, r = judged(lesson_loop(eta=20.0), robot=Replay())
    assert r["law"][0] == "failed" and "η ≈ 20" in r["law"][1], str(report)


def test_dqlesson_batches_are_refused_too():
    batch = closed_loop_position_control_batch(Reference(HL1, HL2), [THETA0], TD)
    _, r = judged(batch)
    assert r["run"][0] == "failed" and "dqlesson's own code" in r["run"][1]


def test_a_check_never_raises():
    class Hostile:
        def __array__(self, *args, **kwargs):
            raise RuntimeError("no")

    for result, td in ((Hostile(), TD), (lesson_loop(), "two j"), ([[1, 2], [3]], TD)):
        report = position_control_report(Robot, result, td=td)
        assert not report.passed and report.rows[0][1] == "failed"
    report = position_control_report(Robot, None)              # the skeleton's None: not answered, not failed
    assert not report.passed and report.rows[0][1:] == ("not tested", "theta_history is None: not answered yet")


def test_the_law_tolerance_is_relative_to_the_step():
    theta_history = lesson_loop()
    last = len(theta_history) - 2
    for factor, passes in ((2.0, False), (0.5, True)):
        nudged = theta_history.copy()
        nudged[-1] += factor * history.LAW_RTOL * (nudged[-1] - nudged[-2])   # the last step a little longer
        report, r = judged(nudged)
        assert report.passed is passes, str(report)
        if not passes:
            assert r["law"][1].startswith(f"step {last} is Δθ"), str(report)


def test_the_check_is_quick_on_the_longest_run():
    import time

    theta_history = lesson_loop(stop=False)
    judged(theta_history)                                         # the reference robot compiled
    start = time.process_time()                                   # CPU time: a loaded machine does not count
    judged(theta_history)
    assert time.process_time() - start < 5.0                      # about 0.1 s here: bounded, not timed


def test_the_target_is_read_as_the_controller_reads_it():
    """A target that is no pure quaternion is refused by name; DQ Robotics' pure quaternion is the target itself."""
    dqrobotics = pytest.importorskip("dqrobotics")
    history_ = lesson_loop()
    same = parts(position_control_report(Reference(1, 1), history_, td=dqrobotics.DQ([0.0, 0.0, 2.0, 0.0])))
    assert same == parts(position_control_report(Reference(1, 1), history_, td=2 * j_))
    for not_pure in (1 + 2 * j_, 2 * j_ + E_ * i_, dqrobotics.DQ([1.0, 0.0, 2.0, 0.0])):
        run_row = parts(position_control_report(Reference(1, 1), history_, td=not_pure))["run"]
        assert run_row[0] == "failed" and "is not a pure quaternion" in run_row[1], run_row
