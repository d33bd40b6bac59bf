r"""Part 2 of the homework: a position-control run of the 2-DoF robot, judged by the joint values it visited.

:func:`position_control_report` takes the θ history of the student's loop (or only its final
θ) and judges it with dqlesson's :class:`~dqlesson.robots.TwoDofPlanarRobot` of the student's
link lengths — the student's own fkm is never used. It judges the whole run, not only its two
ends:

- ``start``: θ(0) is the task's (modulo 2π);
- ``target``: the task's t_d is reachable, or what the best run can do;
- ``path``: θ stays finite, the error never grows far above its start, the joint speeds do
  not blow up;
- ``stop``: the run ends at the first step that meets the lesson's stopping rule
  :math:`\|(\tilde{\boldsymbol t}_k - \tilde{\boldsymbol t}_{k-1})/\tau\| \le` threshold;
- ``reached``: the end effector ends within the tolerance of t_d (or of the nearest
  reachable point).

When a row fails, the law the steps follow (:func:`~dqlesson.homework.history.fit_law`) names
what differs from the lesson's loop: the sign, τ, ητ, the target, Jᵀ for J⁺. A history whose
rows are all one array gets the aliasing hint. dqlesson's own runs (a
:class:`~dqlesson.control.Trajectory`) and robot class are refused as the student's work. The
task's numbers are the lesson's: :data:`~dqlesson.lesson.HOMEWORK_THETA0`,
:data:`~dqlesson.lesson.HOMEWORK_TD`, :data:`~dqlesson.lesson.HOMEWORK_LENGTHS`,
:data:`~dqlesson.lesson.ETA`, :data:`~dqlesson.lesson.TAU`, :data:`~dqlesson.lesson.THRESHOLD`.
"""
from __future__ import annotations

import math

import numpy as np

from .. import lesson
from ..dq import DQ
from ..kinematics import pseudo_inverse
from .history import Run, describe_law, fit_law, read_history
from .mistakes import reference
from .report import FAILED, NOT_TESTED, NOTE, PASSED, CheckReport, number_text, show, theta_text, vector_text
from .robot_class import CONFIGURATIONS, FKM_TOLERANCE
from .sandbox import call, call_with_theta, dqlesson_origin
from .values import float_array, stored_lengths, translation_of

__all__ = ["position_control_report", "check_position_control", "TOLERANCE"]

#: How close [m] the end effector must end to t_d, unless the caller says otherwise.
TOLERANCE = 1e-3
#: How far [rad] θ(0) may be from the task's start (modulo 2π).
START_TOLERANCE = 1e-6
#: How far [m] the error may rise above its start before the run counts as moving away
#: (a fraction of the reach l1 + l2).
GROWTH = 0.1
#: Joint speeds this many times those of the first step count as blowing up.
SPEED_GROWTH = 10.0
#: The parts after ``run``, in order.
PARTS = ("start", "target", "path", "stop", "reached")


def _angle_gap(a, b):
    """Largest joint difference, modulo 2π (θ and θ + 2π are the same posture)."""
    d = (np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi
    return float(np.max(np.abs(d)))


def _target(td):
    """The target as 3 floats [m] from a pure quaternion or 3 (or 2: z = 0) numbers, or None."""
    if isinstance(td, DQ):
        return np.asarray(td.vec3(), dtype=float)
    array, problem = float_array(td)
    if problem or array.size not in (2, 3):
        return None
    array = array.reshape(-1)
    return np.append(array, 0.0) if array.size == 2 else array


def _lengths(robot, l1, l2):
    """``(l1, l2, None)`` to judge with, or ``(None, None, what is wrong)`` (see :func:`position_control_report`)."""
    homework_l1, homework_l2 = lesson.HOMEWORK_LENGTHS
    if l1 is not None or l2 is not None:
        return (l1 if l1 is not None else homework_l1), (l2 if l2 is not None else homework_l2), None
    if isinstance(robot, type) or robot is None:
        return homework_l1, homework_l2, None
    stored = stored_lengths(robot)
    if stored is None:
        return None, None, (f"cannot tell the link lengths of {type(robot).__name__}: it has no numeric l1 and l2; "
                            f"pass them, e.g. check_position_control(robot, theta_history, l1=1, l2=1)")
    return stored[0], stored[1], None


class _Judge:
    """The rows of one report, with the law fitted once, when a row first needs it."""

    def __init__(self, report, run, td, eta, tau, threshold, tolerance):
        self.report, self.run, self.td = report, run, td
        self.eta, self.tau, self.threshold, self.tolerance = eta, tau, threshold, tolerance
        self._law = None
        self._diagnosed = False

    def fail(self, part, message):
        """A failed row; the first one (of path, stop, reached) gets what the fitted law says."""
        if not self._diagnosed and self.run is not None:
            self._diagnosed = True
            law = describe_law(fit_law(self.run), self.td, self.eta, self.tau, self.tolerance)
            if law:
                message += f" — {law}"
        self.report.add(part, FAILED, message)


def _robot_note(report, robot, l1, l2, theta0):
    """A note ``robot`` when the student's own robot disagrees with dqlesson's at θ(0): the run follows it."""
    if robot is None:
        return
    made = call(robot, l1, l2) if isinstance(robot, type) else (True, robot)
    method = getattr(made[1], "fkm", None) if made[0] else None
    if not callable(method):
        return
    for theta in (theta0, CONFIGURATIONS[0]):
        ok, value = call_with_theta(method, theta)
        t, problem = translation_of(value, 1e-9 * (l1 + l2)) if ok else (None, value)
        expected = reference(l1, l2).fkm(list(theta)).vec3()
        if problem or not np.allclose(t, expected, rtol=0, atol=FKM_TOLERANCE * (l1 + l2)):
            gave = problem or f"gives {vector_text(t)}"
            report.add("robot", NOTE, f"your robot's fkm {gave} at θ = {theta_text(theta)}, where dqlesson's gives "
                                      f"{vector_text(expected)}: the loop follows your fkm — fix part 1 first")
            return


def _refuse_trajectory(report, result):
    report.add("run", FAILED, f"this is a {type(result).__name__} from dqlesson's controller "
                              f"({dqlesson_origin(result)}), not a run of your loop: pass the theta_history your "
                              f"own loop filled")
    for part in PARTS:
        report.add(part, NOT_TESTED, "needs a run of your loop")


def _same_rows(report, history, theta0):
    """The aliasing check: True (after a failed row ``history``) if every row of the history is the same θ."""
    if len(history) < 2 or not np.all(history == history[0]):
        return False
    if _angle_gap(history[0], theta0) <= START_TOLERANCE:
        report.add("history", FAILED, f"θ never changes: all {len(history)} rows of theta_history are θ(0) = "
                                      f"{theta_text(history[0])} — does the loop update theta "
                                      f"(theta = theta + tau * theta_dot)?")
    else:
        report.add("history", FAILED, f"all {len(history)} rows of theta_history are the same θ = "
                                      f"{theta_text(history[0])}: the loop appended one array and then changed it in "
                                      f"place (theta += … or theta[:] = …). Write theta = theta + tau * theta_dot, "
                                      f"which makes a new array each step (or append theta.copy())")
    for part in PARTS:
        report.add(part, NOT_TESTED, "needs the θ of every step")
    return True


def _start(report, history, theta0, l1, l2, td, eta, tau):
    if history is None:
        report.add("start", NOTE, "not checked: pass the whole θ history (θ(0) first) to check the start")
        return
    first = history[0]
    if np.all(np.isfinite(first)) and _angle_gap(first, theta0) <= START_TOLERANCE:
        report.add("start", PASSED, f"θ(0) = {theta_text(first)}")
        return
    message = f"started at θ = {theta_text(first)}, expected θ(0) = {theta_text(theta0)}"
    if np.allclose(first, np.degrees(theta0), rtol=0, atol=1e-6):
        message += " — in degrees? Joint values are radians (π/2 rad is 90°)"
    robot = reference(l1, l2)
    step = -eta * tau * pseudo_inverse(robot.translation_jacobian(list(theta0))) @ (robot.fkm(list(theta0)).vec3() - td)
    if np.all(np.isfinite(first)) and _angle_gap(first, theta0 + step) <= START_TOLERANCE:
        message += (" — that is θ after the first step: θ(0) is missing from the history; start it with "
                    "theta_history = [theta] before the loop")
    report.add("start", FAILED, message)


def _target_row(report, robot, td, tolerance, l1, l2):
    """The row ``target``; returns the nearest reachable point's distance from t_d [m]."""
    nearest = robot.nearest_reachable_point(td)
    gap = float(np.linalg.norm(td - nearest))
    if gap <= tolerance:
        report.add("target", PASSED, f"t_d = {vector_text(td)} is reachable")
        return gap
    rho = math.hypot(td[0], td[1])
    why = (f"|t_d| = {number_text(rho)} m > l1 + l2 = {number_text(l1 + l2)} m" if rho > l1 + l2 else
           f"|t_d| = {number_text(rho)} m < |l1 - l2| = {number_text(abs(l1 - l2))} m" if rho < abs(l1 - l2) else
           f"t_z = {number_text(td[2])} m: the arm moves in the plane z = 0")
    report.add("target", NOTE, f"t_d = {vector_text(td)} is out of reach ({why}); the best a controller can do "
                               f"is the nearest point {vector_text(nearest)}, {number_text(gap)} m away")
    return gap


def _path(judge, run, reach, out_of_reach):
    """The row ``path``: finite, no growing error, no exploding joint speeds. False if θ is not finite."""
    finite = np.all(np.isfinite(run.theta), axis=1)
    if not finite.all():
        k = int(np.argmin(finite))
        judge.fail("path", f"θ is not finite from step {k} on ({theta_text(run.theta[k])}): the run diverged")
        return False
    distance, speeds, seen = run.distance, run.speeds, []
    peak = int(np.argmax(distance))
    if distance[peak] > distance[0] + GROWTH * reach:
        seen.append(f"the error grew from {number_text(distance[0])} m at the start to "
                    f"{number_text(distance[peak])} m at step {peak}: the arm moved away from t_d")
    fastest = int(np.argmax(speeds))
    if speeds[0] > 0 and speeds[fastest] > SPEED_GROWTH * speeds[0]:
        why = ("at the stretched arm the pseudo-inverse divides by a vanishing singular value; for a target beyond "
               "the reach the damped pseudo-inverse Jᵀ(JJᵀ + λ²I)⁻¹ keeps them bounded" if out_of_reach else
               "near a singular posture (arm stretched or folded) the pseudo-inverse divides by a vanishing "
               "singular value")
        seen.append(f"the joint speeds reach {number_text(speeds[fastest])} rad/s (about "
                    f"{number_text(speeds[fastest] * 60 / (2 * math.pi))} rpm) at step {fastest}, "
                    f"{number_text(speeds[fastest] / speeds[0])} times those of the first step: {why}")
    if seen:                   # the first symptom is the one to fix, unless the target is out of reach:
        judge.fail("path", "; ".join(seen[::-1]) if out_of_reach else seen[0])   # then the speeds say why
    else:
        judge.report.add("path", PASSED, f"θ stays finite, the error falls from {number_text(distance[0])} m without "
                                         f"growing, and the joint speeds peak at {number_text(speeds.max())} rad/s")
    return True


def _stop(judge, run, threshold, max_iterations, arrived):
    """The row ``stop``: the run ends at the first step that meets the stopping rule."""
    rule = (f"‖(t̃_k − t̃_(k−1))/τ‖ ≤ {number_text(threshold)} m/s (τ = {number_text(run.tau)} s; "
            f"pass tau=… if your loop uses another)")
    last = run.steps
    met = run.rule_met(threshold)
    if met is not None:
        earliest, latest = met
        if last <= latest + 1:
            judge.report.add("stop", PASSED, f"ended at step {last}, as soon as the stopping rule held "
                                             f"(‖(t̃_k − t̃_(k−1))/τ‖ ≤ {number_text(threshold)} m/s at step {earliest})")
        else:
            endless = " (it ran all its steps: is the break missing, or its condition never true?)" \
                if last >= max_iterations else ""
            judge.fail("stop", f"the stopping rule {rule} held at step {earliest}, but the loop went on to step "
                               f"{last}{endless}: break out of the loop as soon as it holds")
        return
    still = number_text(run.error_rates[-1])
    if arrived:
        judge.report.add("stop", NOTE, f"ended at step {last} near t_d, before the lesson's stopping rule held (the "
                                       f"error still changed by {still} m/s): the lesson's loop runs until the error "
                                       f"stops changing")
    elif last >= max_iterations:
        judge.fail("stop", f"the stopping rule {rule} never held in {last} steps: the run did not settle (the error "
                           f"still changed by {still} m/s at the end)")
    else:
        judge.fail("stop", f"the loop ended after {last} steps, though the stopping rule {rule} had not held (the "
                           f"error still changed by {still} m/s): does it stop too early, after a fixed number of "
                           f"steps?")


def _reached(judge, run, final_t, td, gap, tolerance):
    distance = float(np.linalg.norm(final_t - td))
    where = f"ended at t = {vector_text(final_t)}, {number_text(distance)} m from t_d"
    if distance <= gap + tolerance:
        nearest = ": the nearest reachable point" if gap > tolerance else ""
        judge.report.add("reached", PASSED, f"{where} (tolerance {number_text(tolerance)} m){nearest}")
    elif run is None:
        judge.report.add("reached", FAILED, f"{where} (tolerance {number_text(tolerance)} m)")
    elif run.steps == 0:
        judge.fail("reached", f"the loop made no steps: the history holds only θ(0), so the end effector stays at "
                              f"{vector_text(final_t)}, {number_text(distance)} m from t_d")
    elif run.rule_met(judge.threshold) is not None:
        judge.fail("reached", f"{where}, where it stopped moving: the error stopped changing before the end "
                              f"effector arrived")
    else:
        judge.fail("reached", f"{where}, still moving ({number_text(run.error_rates[-1])} m/s) when the run ended")


def _build_report(report, robot, result, td, theta0, tolerance, l1, l2, eta, tau, threshold, max_iterations):
    origin = dqlesson_origin(result)
    if origin:
        _refuse_trajectory(report, result)
        return
    l1, l2, problem = _lengths(robot, l1, l2)
    history, final, shape_problem = read_history(result)
    target = _target(td)
    problem = problem or shape_problem or (None if target is not None else
                                           f"the target td={td!r} is not a pure quaternion or 3 numbers [m]")
    if problem:
        report.add("run", FAILED, problem)
        return
    steps = f"{len(history) - 1} step(s) from θ(0)" if history is not None else "only the final θ given"
    robot_origin = dqlesson_origin(robot) if robot is not None else None
    if robot_origin:
        report.add("run", FAILED, f"{steps}; but {getattr(robot, '__name__', type(robot).__name__)} is dqlesson's own "
                                  f"class (from {robot_origin}): run your loop with the class you wrote in part 1 and "
                                  f"pass that")
    else:
        report.add("run", NOTE, f"{steps}; judged with dqlesson's TwoDofPlanarRobot({number_text(l1)}, "
                                f"{number_text(l2)}), τ = {number_text(tau)} s")
    theta0 = np.asarray(theta0, dtype=float)
    if not robot_origin:
        _robot_note(report, robot, l1, l2, theta0)
    if history is not None and _same_rows(report, history, theta0):
        return
    _start(report, history, theta0, l1, l2, target, eta, tau)
    judge_robot = reference(l1, l2)
    gap = _target_row(report, judge_robot, target, tolerance, l1, l2)
    run = Run(history, target, tau, l1, l2) if history is not None else None
    judge = _Judge(report, run, target, eta, tau, threshold, tolerance)
    if run is None:
        if not np.all(np.isfinite(final)):
            judge.fail("path", f"the final θ {theta_text(final)} is not finite: the run diverged")
            report.add("reached", NOT_TESTED, "needs finite joint values")
            return
        report.add("path", NOTE, "not checked: pass the whole θ history to check the way there")
        report.add("stop", NOTE, "not checked: pass the whole θ history to check the stopping rule")
        _reached(judge, None, judge_robot.fkm(list(final)).vec3(), target, gap, tolerance)
        return
    if run.steps == 0:
        report.add("path", NOT_TESTED, "the loop made no steps")
        report.add("stop", NOT_TESTED, "the loop made no steps")
    elif not _path(judge, run, l1 + l2, gap > tolerance):
        report.add("stop", NOT_TESTED, "needs finite joint values")
        report.add("reached", NOT_TESTED, "needs finite joint values")
        return
    else:
        arrived = float(np.linalg.norm(run.t[-1] - target)) <= gap + tolerance
        _stop(judge, run, threshold, max_iterations, arrived)
    _reached(judge, run, run.t[-1], target, gap, tolerance)


def position_control_report(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *,
                            tolerance=TOLERANCE, l1=None, l2=None, eta=lesson.ETA, tau=lesson.TAU,
                            threshold=lesson.THRESHOLD, max_iterations=lesson.MAX_ITERATIONS) -> CheckReport:
    r"""Check a position-control run of the 2-DoF robot from the joint values the student's loop visited.

    Parameters
    ----------
    robot : the student's class or robot — only its lengths are used (``l1``/``l2``, or
        ``lengths``; a class means the homework's :data:`~dqlesson.lesson.HOMEWORK_LENGTHS`,
        l1 = l2 = 1 m). ``l1=``, ``l2=`` override them. The judge is dqlesson's FKM, never the
        student's.
    result : the joint values the loop visited, θ(0) first and the final θ last: shape (N, 2)
        in any container (a list of arrays, rows as columns (N, 2, 1)), or just the final θ
        (2,) or (2, 1) — then only where it ended is checked.
    td : the task's target, a pure quaternion or 3 (or 2) numbers [m]; the homework's 2ĵ.
    theta0 : the task's start [rad]; the homework's (0, π/2).
    tolerance : how close [m] the end effector must end to t_d (or, for a target out of
        reach, to the nearest point the arm can reach).
    eta, tau, threshold, max_iterations : the loop's gain [1/s], sampling time [s], stopping
        threshold [m/s] and bound on the steps, the lesson's by default. τ and the threshold
        decide where the stopping rule holds; η τ is what the steps are compared with.

    Returns
    -------
    CheckReport
        Rows ``run`` (what was given), then ``start``, ``target``, ``path``, ``stop`` and
        ``reached`` (or ``history`` for a history whose rows are all one array). Never
        raises: a fault of the check itself becomes a row ``check``.
    """
    report = CheckReport("Checking the position-control run")
    try:
        _build_report(report, robot, result, td, theta0, tolerance, l1, l2, eta, tau, threshold, max_iterations)
    except Exception as e:  # noqa: BLE001 — a check never raises
        report.add("check", FAILED, f"the check itself failed ({type(e).__name__}: {e}); your run may be right — "
                                    f"please tell your instructor")
    return report


def check_position_control(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *,
                           tolerance=TOLERANCE, l1=None, l2=None, eta=lesson.ETA, tau=lesson.TAU,
                           threshold=lesson.THRESHOLD, max_iterations=lesson.MAX_ITERATIONS) -> bool:
    """Show the report of :func:`position_control_report` and return whether all passed.

    Parameters
    ----------
    robot, result, td, theta0, tolerance, l1, l2, eta, tau, threshold, max_iterations
        As for :func:`position_control_report`.

    Returns
    -------
    bool
        True when no row failed. The report is shown as a table in a notebook and printed
        elsewhere:

    >>> check_position_control(None, [[0, 1.5707963267948966]])
    Checking the position-control run: some checks failed
      run      NOTE        0 step(s) from θ(0); judged with dqlesson's TwoDofPlanarRobot(1, 1), τ = 0.001 s
      start    PASSED      θ(0) = [0, 1.5708]
      target   PASSED      t_d = (0, 2, 0) is reachable
      path     NOT TESTED  the loop made no steps
      stop     NOT TESTED  the loop made no steps
      reached  FAILED      the loop made no steps: the history holds only θ(0), so the end effector stays at (1, 1, 0), 1.41421 m from t_d
    False
    """
    report = position_control_report(robot, result, td, theta0, tolerance=tolerance, l1=l1, l2=l2, eta=eta, tau=tau,
                                     threshold=threshold, max_iterations=max_iterations)
    show(report)
    return report.passed
