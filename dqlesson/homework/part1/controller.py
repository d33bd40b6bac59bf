r"""Part 2 of the homework: a position-control run of the 2-DoF robot, judged by the law it claims to follow.

:func:`run_report` takes the θ history of the student's loop and judges it with
dqlesson's :class:`~dqlesson.planar.TwoDofPlanarRobot` of the student's link lengths — the
student's own code is never used for the verdict (only, where it can be called, to say why a
run went wrong). It judges the whole run, not only its two ends; the rows, after ``run`` (what
was given, and the numbers it is judged with):

- ``history`` (only when it fails): a final θ alone, θ(0) alone, every row the same array, rows
  a preallocated array kept unused, rows appended twice — the rows below then judge the
  history with those rows left out, so that the student sees what else is wrong;
- ``start``: θ(0) is the task's (modulo 2π);
- ``target`` (a note): the task's t_d is reachable, or what the best run can do;
- ``law``: every step is :math:`\boldsymbol\theta_{k+1} - \boldsymbol\theta_k = -\tau\eta J_t^{+}(\boldsymbol\theta_k)\tilde{\boldsymbol t}_k`
  with the task's η and τ, to :data:`~dqlesson.homework.part1.history.LAW_RTOL` of the step's size;
  when it is not, the law the steps do follow (:func:`~dqlesson.homework.part1.history.law_cause`)
  names what differs: η, τ, the sign, the target, Jᵀ, J⁺ of θ(0) reused, damping, one θ̇
  for both joints, a usual mistake of fkm or the Jacobian;
- ``path``: θ stays finite, the error never grows far above its start, the joint speeds do
  not blow up;
- ``stop``: the run ends at the first step that meets the lesson's stopping rule
  :math:`\|(\tilde{\boldsymbol t}_k - \tilde{\boldsymbol t}_{k-1})/\tau\| \le` threshold (the row
  after the test, as the lesson's loop appends it, or not); an early stop is named (the test
  reversed or joined with ``or``, η for τ, no ``/τ``, the error itself, another threshold, a
  fixed number of steps);
- ``reached``: the end effector ends within the tolerance of t_d (or of the nearest
  reachable point) and at rest (the error changing by at most the threshold).

Every row must pass for the run to pass (``report.passed``); a row ``NOT TESTED`` fails it too,
so a final θ typed by hand, a jump, or a history too short to follow the law never passes.
dqlesson's own runs (a :class:`~dqlesson.control.Trajectory`) and robot class are refused as
the student's work. The task's numbers are the lesson's: :data:`~dqlesson.lessons.part1.HOMEWORK_THETA0`,
:data:`~dqlesson.lessons.part1.HOMEWORK_TD`, :data:`~dqlesson.lessons.part1.HOMEWORK_LENGTHS`,
:data:`~dqlesson.lessons.part1.ETA`, :data:`~dqlesson.lessons.part1.TAU`, :data:`~dqlesson.lessons.part1.THRESHOLD`.
"""
from __future__ import annotations

import math

import numpy as np

from ...control import speed_blow_up
from ...kinematics import pseudo_inverse
from ...lessons import part1 as lesson
from ..fault import fault_row
from ..law import unchanging
from ..origin import ReferenceAnswer, reference_origin, refusal
from ..report import FAILED, NOT_TESTED, NOTE, PASSED, CheckReport, matrix_text, number_text, theta_text, vector_text
from ..series import problem_status
from ..values import (LENGTH_POSTURES, dq_coefficients, float_array, jacobian_of, lengths_from_translations,
                      read_translation, stored_lengths)
from .history import LAW_RTOL, RULE_SLACK, JudgedRun, law_cause, law_step, read_history, repeated_rows, unused_rows
from .mistakes import reference
from .robot_class import CONFIGURATIONS, FKM_TOLERANCE, JACOBIAN_TOLERANCE, REFERENCES

__all__ = ["run_report", "TOLERANCE", "ROWS", "REFERENCES"]

#: How close [m] the end effector must end to t_d, unless the caller says otherwise.
TOLERANCE = 1e-3
#: How far [rad] θ(0) may be from the task's start (modulo 2π).
START_TOLERANCE = 1e-6
#: How far [m] the error may rise above its start before the run counts as moving away
#: (a fraction of the reach l1 + l2).
GROWTH = 0.1
#: The report's rows after ``run`` (and the optional ``robot`` and ``history``), in order: all of
#: them must pass for the controller's points (the homework's parts and their points are
#: :data:`dqlesson.homework.part1.PARTS`).
ROWS = ("start", "target", "law", "path", "stop", "reached")
#: Rows of the history at which the student's own fkm and Jacobian are asked (a run of the
#: homework takes about 50 steps; a longer history is judged with dqlesson's robot only).
OWN_ROWS = 1000


def _angle_gap(a, b):
    """Largest joint difference, modulo 2π (θ and θ + 2π are the same posture)."""
    d = (np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi
    return float(np.max(np.abs(d)))


def _target(td):
    """The target as 3 floats [m] from a pure quaternion (dqlesson's or DQ Robotics') or 3 (or 2: z = 0)
    numbers, or None (also for a dual quaternion that is no pure quaternion)."""
    q, problem = dq_coefficients(td)
    if q is not None or problem:
        xyz, problem = read_translation(td)
        return None if problem else xyz
    array, problem = float_array(td)
    if problem or array.size not in (2, 3):
        return None
    array = array.reshape(-1)
    return np.append(array, 0.0) if array.size == 2 else array


def _fkm_lengths(robot):
    """The lengths ``(l1, l2)`` the robot's own fkm told at :data:`~dqlesson.homework.values.LENGTH_POSTURES`, or None."""
    told = []
    for theta in LENGTH_POSTURES:
        ok, value = robot.answer("fkm", theta)
        t, problem = read_translation(value) if ok else (None, value)
        if problem:
            return None
        told.append(t)
    return lengths_from_translations(*told, tolerance=FKM_TOLERANCE)


def _lengths(recorded, l1, l2):
    """``(l1, l2, None)`` to judge with, or ``(None, None, what is wrong)`` (see :func:`run_report`): those
    given, else an instance's (its attributes, or as its fkm tells), else the homework's."""
    homework_l1, homework_l2 = lesson.HOMEWORK_LENGTHS
    if l1 is not None or l2 is not None:
        return (l1 if l1 is not None else homework_l1), (l2 if l2 is not None else homework_l2), None
    robot = recorded.given() if recorded is not None and not (recorded.origin or recorded.base) else None
    if robot is None:                               # a class or a function: built with the homework's lengths
        return homework_l1, homework_l2, None
    stored = stored_lengths(robot.attributes) or _fkm_lengths(robot)
    if stored is None:
        return None, None, (f"cannot tell the link lengths of {recorded.name}: no numeric l1 and l2, and its fkm does "
                            f"not tell them; pass them, e.g. check_position_control(robot, theta_history, l1=1, l2=1)")
    return stored[0], stored[1], None


def _not_tested(report, why, rows=ROWS):
    for row in rows:
        if row != "target":                   # a note on the task, not on the run: left out
            report.add(row, NOT_TESTED, why)


# ---------------------------------------------------------------------- the student's robot, for the why only
def _student(recorded, l1, l2):
    """The student's robot with these lengths, as recorded (the instance given, or the one built), or None
    (never used for the verdict)."""
    if recorded is None or recorded.origin or recorded.base:
        return None
    robot = recorded.given()
    return robot if robot is not None else recorded.built((l1, l2))[0]


def _own(student, name, theta, l1, l2):
    """The student's ``fkm`` (3,) or ``translation_jacobian`` (3, 2) at θ as numbers, or ``(None, problem)``."""
    if name not in student.methods:
        return None, f"has no method {name}"
    ok, value = student.answer(name, theta)
    if not ok:
        return None, value
    if name == "fkm":
        return read_translation(value)
    return jacobian_of(value, reference(l1, l2).translation_jacobian(list(theta)))


def _robot_note(report, student, l1, l2, theta0):
    """A note ``robot`` when the student's robot disagrees with dqlesson's: the run follows it. True if added."""
    if student is None:
        return False
    judge = reference(l1, l2)
    for name, right, tolerance in (("fkm", lambda th: judge.fkm(list(th)).vec3(), FKM_TOLERANCE),
                                   ("translation_jacobian", lambda th: judge.translation_jacobian(list(th)),
                                    JACOBIAN_TOLERANCE)):
        for theta in (theta0, CONFIGURATIONS[0]):
            value, problem = _own(student, name, theta, l1, l2)
            expected = right(theta)
            if problem or not np.allclose(value, expected, rtol=0, atol=tolerance * (l1 + l2)):
                text = vector_text if name == "fkm" else matrix_text
                report.add("robot", NOTE, f"your robot's {name} {problem or 'gives ' + text(value)} at θ = "
                                          f"{theta_text(theta)}, dqlesson's {text(expected)}: the loop follows "
                                          f"yours — fix part 1 first")
                return True
    return False


def _own_run(student, run, eta, damping):
    """The run judged with the student's own fkm and Jacobian, if every step follows the law with them; else None."""
    if student is None or len(run.theta) > OWN_ROWS:
        return None
    t, J = [], []
    for theta in run.theta:
        position, problem = _own(student, "fkm", theta, run.l1, run.l2)
        jacobian, problem_j = _own(student, "translation_jacobian", theta, run.l1, run.l2) if not problem else (None, problem)
        if problem or problem_j or np.shape(position) != (3,) or np.shape(jacobian) != (3, 2):
            return None
        t.append(position)
        J.append(jacobian)
    own = JudgedRun(run.theta, run.td, run.tau, run.l1, run.l2, run.dtype, (np.array(t, dtype=float), np.array(J, dtype=float)))
    gaps = own.law_gaps(eta, damping)
    return own if np.all(gaps <= LAW_RTOL) else None


# ---------------------------------------------------------------------- the history's rows
def _refuse_trajectory(report, result, origin):
    name = getattr(result, "type_name", type(result).__name__)
    report.add("run", FAILED, refusal(f"this {name}", origin, "run your own loop (theta = theta + tau * theta_dot, "
                                                             "each θ appended) and pass the theta_history it filled"))
    _not_tested(report, "needs a run of your loop")


def _never_changes(report, history, theta0, student, l1, l2, td):
    """The history row for a history whose rows are all θ(0)."""
    count = len(history)
    J, _ = _own(student, "translation_jacobian", theta0, l1, l2) if student is not None else (None, None)
    error = reference(l1, l2).fkm(list(theta0)).vec3() - td
    if J is not None and np.linalg.norm(pseudo_inverse(J) @ error) <= 1e-12 * (1 + np.linalg.norm(error)):
        report.add("history", FAILED, f"θ never changes: your translation_jacobian at θ(0) is {matrix_text(J)}, "
                                      f"and its J⁺ t̃ is 0 — fix part 1 (rows x, y, z of ∂t/∂θ)")
    else:
        unknown = "" if J is not None else ", and is J⁺ t̃ not zero (check translation_jacobian)"
        report.add("history", FAILED, f"θ never changes: all {count} rows are θ(0) — does the loop update theta "
                                      f"(theta = theta + tau * theta_dot){unknown}?")


def _repeated_text(rows, count):
    """The history row's message for rows that repeat the row before them."""
    if len(rows) == 1 and rows[0] == count - 1:
        return "the last row repeats the one before: θ is appended once more after the loop — append each θ once"
    if len(rows) == 1 and rows[0] == 1:
        return "θ(0) is in the history twice: append θ after each step only, as theta_history = [theta] holds θ(0)"
    if len(rows) >= (count - 1) // 2 - 1 and np.all(np.diff(rows) == 2):
        return "each θ is in the history twice in a row: the loop appends θ twice per pass — append it once, after the step"
    shown = ", ".join(map(str, rows[:5])) + (", …" if len(rows) > 5 else "")
    return f"rows {shown} repeat the row before them ({len(rows)} in all): append each θ once"


def _clean_history(report, history, theta0, td, tau, l1, l2, eta, damping, student, aliased=False):
    """The history with unused and repeated rows left out, each named in a row ``history``; None if nothing to judge."""
    if len(history) == 1:
        only = "θ(0)" if _angle_gap(history[0], theta0) <= START_TOLERANCE else f"one row, θ = {theta_text(history[0])}"
        report.add("history", FAILED, f"only {only}: the loop made no steps — is the skeleton's `break` still the "
                                      f"first line of the loop?")
        _not_tested(report, "the loop made no steps")
        return None
    frozen = unchanging(history, lambda theta: _angle_gap(theta, theta0) <= START_TOLERANCE, aliased=aliased)
    if frozen == "aliased":
        alike = (f"all {len(history)} rows are the same θ = {theta_text(history[-1])}"
                 if np.all(history == history[-1]) else f"rows 1–{len(history) - 1} are the same θ")
        report.add("history", FAILED, f"{alike}: one array, appended and changed in place (theta += …), so every "
                                      f"row is the last θ — write theta = theta + tau * theta_dot")
    elif frozen:
        _never_changes(report, history, theta0, student, l1, l2, td)
    if frozen:
        _not_tested(report, "needs the θ of every step")
        return None
    unused = unused_rows(history)
    problems = []
    if unused:
        first, kind = unused
        problems.append(f"rows {first}–{len(history) - 1} are all {kind}, never filled: trim the history to the steps "
                        f"the loop ran")
        history = history[:first]
    repeated = repeated_rows(history, JudgedRun(history, td, tau, l1, l2).law_steps(eta, damping))
    if repeated.size:
        problems.append(_repeated_text(repeated, len(history)))
        history = np.delete(history, repeated, axis=0)
    if problems:
        report.add("history", FAILED, "; ".join(problems) + " (the rows below judge it without them)")
    if len(history) == 1:
        _not_tested(report, "the loop made no steps")
        return None
    return history


# ---------------------------------------------------------------------- the rows of a run
def _start(report, run, theta0, eta, damping):
    first = run.theta[0]
    if np.all(np.isfinite(first)) and _angle_gap(first, theta0) <= START_TOLERANCE:
        report.add("start", PASSED, f"θ(0) = {theta_text(first)}")
        return
    message = f"started at θ = {theta_text(first)}, expected θ(0) = {theta_text(theta0)}"
    if np.allclose(first, np.degrees(theta0), rtol=0, atol=1e-6):
        message += " — in degrees? Joint values are radians (π/2 rad is 90°)"
    t, J = reference(run.l1, run.l2).chain.fkm_jacobian(theta0)
    if np.all(np.isfinite(first)) and _angle_gap(first, theta0 + law_step(J, t - run.td, eta * run.tau,
                                                                           damping)) <= START_TOLERANCE:
        message += " — that is θ after the first step: start the history with θ(0), theta_history = [theta]"
    report.add("start", FAILED, message)


def _target_row(report, robot, td, tolerance, l1, l2):
    """The note ``target``; returns the nearest reachable point's distance from t_d [m]."""
    nearest = robot.nearest_reachable_point(td)
    gap = float(np.linalg.norm(td - nearest))
    if gap <= tolerance:
        report.add("target", NOTE, f"t_d = {vector_text(td)} is reachable")
        return gap
    rho = math.hypot(td[0], td[1])
    why = (f"|t_d| = {number_text(rho)} m > l1 + l2 = {number_text(l1 + l2)} m" if rho > l1 + l2 else
           f"|t_d| = {number_text(rho)} m < |l1 - l2| = {number_text(abs(l1 - l2))} m" if rho < abs(l1 - l2) else
           f"t_z = {number_text(td[2])} m: the arm moves in the plane z = 0")
    report.add("target", NOTE, f"t_d = {vector_text(td)} is out of reach ({why}); the best a controller can do "
                               f"is the nearest point {vector_text(nearest)}, {number_text(gap)} m away")
    return gap


def _law(report, run, eta, damping, tolerance, robot_differs):
    """The row ``law``: every step is −τ η J⁺ t̃ of the row before."""
    gaps = run.law_gaps(eta, damping)
    wrong = np.nonzero(~(gaps <= LAW_RTOL))[0]                     # NaN is wrong too
    if not wrong.size:
        damped = f", J⁺ damped by λ = {number_text(damping)} m" if damping else ""
        report.add("law", PASSED, f"all {run.steps} steps are −τ η J⁺ t̃{damped} (to {LAW_RTOL:g} of their size)")
        return
    k = int(wrong[0])
    step, law = run.theta[k + 1] - run.theta[k], run.law_steps(eta, damping)[k]
    message = f"step {k} is Δθ = {theta_text(step)}, not −τ η J⁺ t̃ = {theta_text(law)}"
    if not np.all(np.isfinite(step)):
        report.add("law", FAILED, f"step {k} leads to θ = {theta_text(run.theta[k + 1])}, which is not finite")
        return
    said = law_cause(run, eta, tolerance, damping)
    if said:
        message = f"from step {k}: {said}"
    elif robot_differs:
        message += ": your loop follows your robot (row robot)"
    elif run.steps < 3:
        message += ": a jump, not one step of the loop" if gaps[k] > 1 else ""
    report.add("law", FAILED, message)


def _path(report, run, reach, out_of_reach):
    """The row ``path``: finite, no growing error, no exploding joint speeds. False if θ is not finite."""
    finite = np.all(np.isfinite(run.theta), axis=1)
    if not finite.all():
        k = int(np.argmin(finite))
        report.add("path", FAILED, f"θ is not finite from row {k} on ({theta_text(run.theta[k])}): the run diverged")
        return False
    distance, speeds, seen = run.distance, run.speeds, []
    peak = int(np.argmax(distance))
    if distance[peak] > distance[0] + GROWTH * reach:
        seen.append(f"the error grew from {number_text(distance[0])} m to {number_text(distance[peak])} m at "
                    f"step {peak}: the arm moved away from t_d")
    fastest = speed_blow_up(speeds)
    if fastest is not None:
        why = ("beyond the reach J⁺ divides by a vanishing singular value: the damped pseudo-inverse keeps them "
               "bounded" if out_of_reach else "near a singular posture J⁺ divides by a vanishing singular value")
        seen.append(f"the joint speeds reach {number_text(speeds[fastest])} rad/s (about "
                    f"{number_text(speeds[fastest] * 60 / (2 * math.pi))} rpm) at step {fastest}: {why}")
    if seen:                   # the first symptom is the one to fix, unless the target is out of reach:
        report.add("path", FAILED, seen[-1] if out_of_reach else seen[0])   # then the speeds say why
    else:
        report.add("path", PASSED, f"θ stays finite, the error falls from {number_text(distance[0])} m without "
                                   f"growing, the joint speeds peak at {number_text(speeds.max())} rad/s")
    return True


def _first(holds):
    """The first k ≥ 1 at which a test on steps k = 1 … N holds (``holds`` (N,)), or None."""
    found = np.nonzero(holds)[0]
    return int(found[0]) + 1 if found.size else None


def _early_stop(run, threshold, eta, then):
    """Why a loop ended at step N before the stopping rule held: which test held first at step N − 1 or N."""
    last, rates = run.steps, run.error_rates
    changes, sizes = rates * run.tau, run.distance[1:]
    if last <= 2 and rates[0] > threshold:
        return (f"the loop stopped at step {last}, at its first test of the rule at the latest, where "
                f"‖(t̃_1 − t̃_0)/τ‖ = {number_text(rates[0])} m/s: check the test — <= (not >=), and (not or), / tau "
                f"(not / eta)")
    rule = f"‖(t̃_k − t̃_(k−1))/τ‖ ≤ {number_text(threshold)} m/s"
    tests = [(changes <= threshold, f"it stopped once ‖t̃_k − t̃_(k−1)‖ ≤ {number_text(threshold)}: divide by "
                                    f"tau, the rule is {rule}"),
             (changes / eta <= threshold, f"it divides by η where τ belongs (η and τ swapped?): the rule is {rule}"),
             (sizes <= threshold, f"it stopped once ‖t̃_k‖ ≤ {number_text(threshold)} m, the error itself: the rule "
                                  f"is on its change, {rule}")]
    tests += [(rates <= threshold * 10 ** m, f"it stopped once ‖(t̃_k − t̃_(k−1))/τ‖ ≤ "
                                             f"{number_text(threshold * 10 ** m)} m/s: the threshold is "
                                             f"{number_text(threshold)} m/s") for m in (1, 2, 3)]
    for holds, text in tests:
        if _first(holds) in (last - 1, last):
            return text
    then = f" (at step {then})" if then else ""
    if last % 10 == 0:
        return f"it ran a fixed {last} steps? Stop when the rule {rule} holds{then}, the bound on the steps aside"
    return (f"the loop ended at step {last}, before the rule {rule} held{then}; the error still changed by "
            f"{number_text(rates[-1])} m/s: check the break")


def _stop(report, run, threshold, max_iterations, eta, damping, law_ok):
    """The row ``stop``: the run ends at the first step that meets the stopping rule. True if it passed."""
    last, met = run.steps, run.rule_met(threshold)
    if met is not None:
        earliest, latest = met
        if last <= latest + 1:
            report.add("stop", PASSED, f"ended at step {last}, as soon as the stopping rule held (‖(t̃_k − "
                                       f"t̃_(k−1))/τ‖ ≤ {number_text(threshold)} m/s at step {earliest})")
            return True
        endless = " (all its steps: is the break missing?)" if last >= max_iterations else ""
        report.add("stop", FAILED, f"the stopping rule held at step {earliest}, but the loop went on to step "
                                   f"{last}{endless}: break as soon as it holds")
        return False
    if last >= max_iterations:
        report.add("stop", FAILED, f"the stopping rule never held in {last} steps: the run did not settle (the error "
                                   f"still changed by {number_text(run.error_rates[-1])} m/s at the end)")
        return False
    then = run.rule_after_end(eta, threshold, max_iterations, damping) if law_ok else None
    report.add("stop", FAILED, _early_stop(run, threshold, eta, then))
    return False


def _reached(report, run, gap, tolerance, threshold, at_rest):
    distance = float(run.distance[-1])
    where = f"ended at t = {vector_text(run.t[-1])}, {number_text(distance)} m from t_d"
    if distance <= gap + tolerance and at_rest:
        nearest = ": the nearest reachable point" if gap > tolerance else ""
        report.add("reached", PASSED, f"{where} (tolerance {number_text(tolerance)} m){nearest}, at rest")
    elif distance <= gap + tolerance:
        report.add("reached", FAILED, f"{where}, but still moving ({number_text(run.error_rates[-1])} m/s): it passed "
                                      f"t_d without settling there")
    elif run.rule_met(threshold) is not None:
        report.add("reached", FAILED, f"{where}, where the error stopped changing before the end effector arrived")
    else:
        report.add("reached", FAILED, f"{where}, still moving ({number_text(run.error_rates[-1])} m/s) when the run "
                                      f"ended")


def _build_report(report, robot, result, td, theta0, tolerance, l1, l2, eta, tau, damping, threshold,
                  max_iterations):
    origin = result.origin if isinstance(result, ReferenceAnswer) else reference_origin(result, REFERENCES)
    if origin:
        _refuse_trajectory(report, result, origin)
        return
    series, final = read_history(result)
    history, dtype, aliased, shape_problem = series.rows, series.dtype, series.aliased, series.problem
    l1, l2, problem = _lengths(robot, l1, l2)
    target = _target(td)
    problem = problem or shape_problem or (None if target is not None else
                                           f"the target td={td!r} is not a pure quaternion or 3 numbers [m]")
    if problem:
        report.add("run", problem_status(problem), problem)
        return
    steps = f"{len(history) - 1} step(s) from θ(0)" if history is not None else "only the final θ"
    law = (f"θ_(k+1) = θ_k − τ η J⁺ t̃_k, η = {number_text(eta)} 1/s, τ = {number_text(tau)} s"
           + (f", λ = {number_text(damping)} m" if damping else ""))
    if robot is not None and (robot.origin or robot.base):
        what = (f"dqlesson's own class (from {robot.origin})" if robot.origin else
                f"a subclass of dqlesson's {robot.base[1]} (from {robot.base[0]})")
        report.add("run", FAILED, f"{steps}; but {robot.name} is {what}: run your loop with the class you wrote in "
                                  f"part 1 and pass that")
    else:
        report.add("run", NOTE, f"{steps}; judged with dqlesson's TwoDofPlanarRobot({number_text(l1)}, "
                                f"{number_text(l2)}) and the law {law}")
    theta0 = np.asarray(theta0, dtype=float)
    student = _student(robot, l1, l2)
    robot_differs = _robot_note(report, student, l1, l2, theta0)
    judge_robot = reference(l1, l2)
    if history is None:
        report.add("history", FAILED, "only the final θ was given: pass theta_history, every θ the loop visited with "
                                      "θ(0) first, so that the run can be judged")
        t = judge_robot.fkm(list(final)).vec3() if np.all(np.isfinite(final)) else final
        _not_tested(report, "needs the θ history", ROWS[:-1])
        report.add("reached", NOT_TESTED, f"the final θ alone ends {number_text(np.linalg.norm(t - target))} m from "
                                          f"t_d; the run is judged from its history")
        return
    history = _clean_history(report, history, theta0, target, tau, l1, l2, eta, damping, student, aliased)
    if history is None:
        return
    run = JudgedRun(history, target, tau, l1, l2, dtype)
    _start(report, run, theta0, eta, damping)
    gap = _target_row(report, judge_robot, target, tolerance, l1, l2)
    _law(report, run, eta, damping, tolerance, robot_differs)
    if robot_differs and report.status("law") == FAILED:
        own = _own_run(student, run, eta, damping)
        if own is not None:
            index = next(i for i, row in enumerate(report.rows) if row[0] == "law")
            report.rows[index] = ("law", PASSED, f"all {run.steps} steps are −τ η J⁺ t̃ with your robot's fkm and "
                                                 f"Jacobian: your loop is right for your robot; the robot is wrong "
                                                 f"(row robot) — fix part 1")
            run = own
    if not _path(report, run, l1 + l2, gap > tolerance):
        _not_tested(report, "needs finite joint values", ("stop", "reached"))
        return
    law_ok = report.status("law") == PASSED
    stopped = _stop(report, run, threshold, max_iterations, eta, damping, law_ok)
    at_rest = stopped or run.error_rates[-1] <= threshold * (1 + RULE_SLACK)
    _reached(report, run, gap, tolerance, threshold, at_rest)


def run_report(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *,
               tolerance=TOLERANCE, l1=None, l2=None, eta=lesson.ETA, tau=lesson.TAU, damping=0.0,
               threshold=lesson.THRESHOLD, max_iterations=lesson.MAX_ITERATIONS) -> CheckReport:
    r"""Check a position-control run of the 2-DoF robot from the joint values the student's loop visited.

    Parameters
    ----------
    robot : ~dqlesson.homework.part1.recorded.Recorded or None
        The student's class or robot as the record keeps it — only its lengths are used for the
        verdict (an instance's ``l1``/``l2``, or ``lengths``, or as its fkm tells; a class or a function
        means the homework's :data:`~dqlesson.lessons.part1.HOMEWORK_LENGTHS`, l1 = l2 = 1 m).
        ``l1=``, ``l2=`` override them. The judge is dqlesson's FKM, never the student's; the
        student's recorded answers only say why a run went wrong (a note ``robot``).
    result : the joint values the loop visited, θ(0) first and the final θ last: shape (N, 2)
        in any container (a list of arrays, rows as columns (N, 2, 1)). Only the final θ, (2,)
        or (2, 1), is read but not judged: a final θ proves no run.
    td : the task's target, a pure quaternion or 3 (or 2) numbers [m]; the homework's 2ĵ.
    theta0 : the task's start [rad]; the homework's (0, π/2).
    l1, l2 : the run's link lengths [m], when the robot does not tell them (or tells others).
    tolerance : how close [m] the end effector must end to t_d (or, for a target out of
        reach, to the nearest point the arm can reach).
    eta, tau, damping : the law the steps must follow: gain η [1/s], sampling time τ [s] and the
        damped pseudo-inverse's λ [m] (0: the plain J⁺ the homework asks for), the lesson's by default.
    threshold, max_iterations : the stopping threshold [m/s] and the bound on the steps.

    Returns
    -------
    CheckReport
        Rows ``run`` (what was given, and the law it is judged by), then ``start``, ``target``
        (a note), ``law``, ``path``, ``stop`` and ``reached`` — with a note ``robot`` when the
        student's robot differs from dqlesson's and a failed ``history`` when rows are missing,
        unused or repeated. It passes when every row does. Never raises: a fault of the check
        itself becomes a row ``check``.
    """
    report = CheckReport("Checking the position-control run")
    with fault_row(report):
        _build_report(report, robot, result, td, theta0, tolerance, l1, l2, eta, tau, damping, threshold,
                      max_iterations)
    return report

