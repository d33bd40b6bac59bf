r"""The homework of Part 2 (lesson 6): an n-DoF planar DH robot class and three 7-DoF controllers.

A student calls one function per part and reads a short report::

    check_n_dof_planar_robot_dh(NDofPlanarRobotDH)          # the class: kinematics(n)
    check_control("translation", translation_history)       # each controller's stored q's
    check_control("rotation", rotation_history)
    check_control("pose", pose_history)

The class grader uses :data:`HOMEWORK` (:class:`~dqlesson.homework.spec.Homework`):
:func:`record` runs in the student's kernel and returns plain numbers — the pose that the
student's ``kinematics(n).fkm(q)`` gives for the seeded ``(n, q)`` of :func:`inputs`, the DH
table the robot keeps when it tells it, and each stored history — and :func:`judge` turns them
into a :class:`~dqlesson.homework.spec.Verdict` in the grader's own process.

How it judges:

- **The class by its values.** ``kinematics(n)`` may be a static, class or instance method, and
  may return dqlesson's or DQ Robotics' ``DQ_SerialManipulatorDH`` (any object with ``fkm``):
  its poses at the seeded joint values must equal those of dqlesson's planar robot with all
  lengths 1 (to 1e-9, the pose or its negative, which is the same pose). A wrong robot is
  compared with the usual mistakes (α and a swapped, lengths in the d row, lengths ≠ 1, the
  start posture written into the θ row, prismatic joints, a transposed table, modified DH, n
  ignored) and the DH rows it keeps, and the one that explains it is named.
- **The controllers by their law.** Each stored step must be
  :math:`q_{k+1} - q_k = \tau u_k` with :math:`u_k = -\eta J^+(q_k)\,(y(q_k) - y_d)`, recomputed
  here with dqlesson's robot at the student's own :math:`q_k` (relative tolerance
  :data:`LAW_TOLERANCE`), from :math:`q(0) = \pi/8` over the horizon :math:`t = 0, \tau, …, T`.
  Steps that follow another law are matched against the usual mistakes (another objective,
  the −π/8 turn for the −π/4 one, x_d without ε or ½, η or τ wrong, the sign, q not integrated,
  Jᵀ for J⁺) and the one that fits is named.
- Never raises (each call into student code goes through
  :func:`~dqlesson.homework.sandbox.call`, within :data:`~dqlesson.homework.sandbox.CHECK_TIME_LIMIT`).

>>> sorted(PARTS.items())
[('pose_control', 2.0), ('robot_class', 3.0), ('rotation_control', 2.0), ('translation_control', 2.0)]
"""
from __future__ import annotations

import inspect
import math

import numpy as np

from .. import lesson_part2 as task
from ..dq import DQ, E_, P, translation, vec4, vec8
from ..kinematics import rotation_z
from .history import law_step
from .checkpoints import checkpoint_report
from .report import FAILED, NOT_TESTED, NOTE, PASSED, CheckReport, number_text, show, theta_text
from .sandbox import call, dqlesson_origin, time_budget
from .spec import Verdict, from_record
from .values import dq_coefficients, float_array, short_repr

__all__ = ["PARTS", "CLASS_NAME", "HISTORY_NAMES", "inputs", "record", "judge", "robot_report", "control_report",
           "check_n_dof_planar_robot_dh", "check_control", "reference_run", "check_exercise", "EXERCISES",
           "HOMEWORK"]

#: Points per part, in the grades' column order.
PARTS = {"robot_class": 3.0, "translation_control": 2.0, "rotation_control": 2.0, "pose_control": 2.0}
#: The names the exercise notebook defines.
CLASS_NAME = "NDofPlanarRobotDH"
HISTORY_NAMES = {"translation": "translation_history", "rotation": "rotation_history", "pose": "pose_history"}
#: The numbers of joints the class is tried with (5 makes a transposed 5×5 table show).
DOFS = (1, 2, 3, 5, 7)
#: Joint values drawn per number of joints.
POSTURES = 2
#: How near the student's poses must be to dqlesson's (coefficients).
FKM_TOLERANCE = 1e-9
#: How near each stored step must be to τu, relative to the step's size.
LAW_TOLERANCE = 1e-3
#: How near q(0) must be to π/8 [rad].
START_TOLERANCE = 1e-9
#: The task: η, τ and T (the homework names none; the course chose these).
ETA, TAU, HORIZON = task.HOMEWORK_ETA, task.HOMEWORK_TAU, task.HOMEWORK_HORIZON
#: Rows of a history: one q per sample 0, τ, …, T (101), or one more with the q after the last step.
SAMPLES = len(task.time_samples(TAU, HORIZON))


# ---------------------------------------------------------------------- the task's references
def _robotics():
    from .. import robotics  # the DH robot and controller (a module of its own)
    return robotics


def _turn(angle):
    return rotation_z(angle)


def _td():
    return DQ([0.0, *task.HOMEWORK_TD, 0.0])


def references():
    """The task's references: ``{"translation": vec4(t_d), "rotation": vec4(r_d), "pose": vec8(x_d)}``.

    Returns
    -------
    dict of str to numpy.ndarray
        t_d = 5î + 2ĵ, r_d = cos(−π/8) + k̂ sin(−π/8) (a −π/4 turn), x_d = r_d + ½ε t_d r_d.
    """
    rd, td = _turn(task.HOMEWORK_TURN), _td()
    return {"translation": np.asarray(vec4(td), float), "rotation": np.asarray(vec4(rd), float),
            "pose": np.asarray(vec8(rd + 0.5 * E_ * td * rd), float)}


def _wrong_references(objective):
    """``(name, vector)`` references a student reaches by a usual slip, for ``objective``."""
    td, rd = _td(), _turn(task.HOMEWORK_TURN)
    turns = [("r_d as a −π/8 turn, cos(−π/16) + k̂ sin(−π/16): r_d = cos(−π/8) + k̂ sin(−π/8) is already the "
              "−π/4 turn (a quaternion holds half the angle)", _turn(-math.pi / 8)),
             ("r_d = cos(−π/4) + k̂ sin(−π/4), a −π/2 turn: the homework's r_d is cos(−π/8) + k̂ sin(−π/8)",
              _turn(-math.pi / 2)),
             ("r_d turning the other way, +π/4: the homework's is cos(−π/8) + k̂ sin(−π/8)", _turn(math.pi / 4))]
    wrong_td = DQ([0.0, task.HOMEWORK_TD[1], task.HOMEWORK_TD[0], 0.0])
    if objective == "translation":
        return [("t_d = 2î + 5ĵ (x and y swapped): t_d = 5î + 2ĵ", np.asarray(vec4(wrong_td), float))]
    if objective == "rotation":
        return [(name, np.asarray(vec4(r), float)) for name, r in turns]
    poses = [("x_d = r_d + ε t_d r_d: the ½ is missing (x_d = r_d + ½ε t_d r_d)", rd + E_ * td * rd),
             ("x_d = r_d + ½ t_d r_d: the ε is missing (x_d = r_d + ½ε t_d r_d)", rd + 0.5 * td * rd),
             ("x_d = r_d + ½ε r_d t_d: t_d is then taken in the rotated frame (x_d = r_d + ½ε t_d r_d)",
              rd + 0.5 * E_ * rd * td),
             ("t_d = 2î + 5ĵ (x and y swapped): t_d = 5î + 2ĵ", rd + 0.5 * E_ * wrong_td * rd)]
    poses += [(name, r + 0.5 * E_ * td * r) for name, r in turns]
    return [(name, np.asarray(vec8(x), float)) for name, x in poses]


def _task_signals(robot, q):
    """``{objective: (y(q), J(q))}`` for one posture, with dqlesson's robot."""
    robotics = _robotics()
    x = robot.fkm(q)
    Jx = np.asarray(robot.pose_jacobian(q), float)
    return {"translation": (np.asarray(vec4(translation(x)), float),
                            np.asarray(robotics.translation_jacobian(Jx, x), float)),
            "rotation": (np.asarray(vec4(P(x)), float), np.asarray(robotics.rotation_jacobian(Jx), float)),
            "pose": (np.asarray(vec8(x), float), Jx)}


def reference_run(objective, q_init=None, *, eta=ETA, tau=TAU, horizon=HORIZON):
    """The homework's run by dqlesson's controller: the q used at each sample, (101, 7).

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    q_init : sequence of 7 floats, optional
        The start (default θ_i = π/8).
    eta, tau, horizon : float
        Gain [1/s], sampling time [s] and horizon [s].

    Returns
    -------
    result of :func:`dqlesson.robotics.pseudoinverse_control_run`
    """
    robotics = _robotics()
    robot = robotics.planar_robot_dh([1.0] * task.HOMEWORK_DOF)
    objectives = {"translation": robotics.ControlObjective.Translation,
                  "rotation": robotics.ControlObjective.Rotation, "pose": robotics.ControlObjective.Pose}
    q0 = task.HOMEWORK_Q_INIT if q_init is None else q_init
    return robotics.pseudoinverse_control_run(robot, np.asarray(q0, float), references()[objective],
                                              objectives[objective], gain=eta, tau=tau, horizon=horizon)


# ---------------------------------------------------------------------- the questions
def inputs(seed=0):
    """The ``(n, q)`` the class is asked: :data:`POSTURES` joint values in [−π, π] per n of :data:`DOFS`.

    Parameters
    ----------
    seed : int or None
        The draw (None: 0, the notebook's).

    Returns
    -------
    list of (int, tuple of float)

    >>> [n for n, _ in inputs(3)]
    [1, 1, 2, 2, 3, 3, 5, 5, 7, 7]
    """
    rng = np.random.default_rng(0 if seed is None else seed)
    return [(n, tuple(float(v) for v in rng.uniform(-math.pi, math.pi, n))) for n in DOFS for _ in range(POSTURES)]


def _kinematics(cls, n):
    """Call the student's ``kinematics(n)`` in whatever style it is written: ``(ok, robot or text)``."""
    if isinstance(cls, type):
        static = inspect.getattr_static(cls, "kinematics", None)
        if static is None:
            return False, f"{cls.__name__} has no method kinematics"
        if not isinstance(static, (staticmethod, classmethod)):       # an instance method: make one
            ok, instance = call(cls)
            if not ok:
                ok, instance = call(cls, n)
            if not ok:
                return False, f"{cls.__name__}() {instance} (kinematics is an instance method: the class must build)"
            return call(instance.kinematics, n)
        return call(cls.kinematics, n)
    method = getattr(cls, "kinematics", None)
    if not callable(method):
        return False, f"{short_repr(cls)} has no method kinematics"
    return call(method, n)


#: The DH rows a robot tells (DQ Robotics' getters, which dqlesson's robot has too).
_TABLE_ROWS = (("theta", "get_thetas"), ("d", "get_ds"), ("a", "get_as"), ("alpha", "get_alphas"),
               ("type", "get_types"))


def _answer(robot, n, q):
    """What one robot answers for (n, q): its dimension, pose coefficients and DH rows."""
    answer = {"n": n, "q": list(q)}
    if callable(getattr(robot, "get_dim_configuration_space", None)):
        ok, dim = call(robot.get_dim_configuration_space)
        number, problem = float_array(dim) if ok else (None, dim)
        answer["dim"] = int(number) if number is not None and number.size == 1 else f"returned {short_repr(dim)}"
    ok, x = call(robot.fkm, np.array(q, dtype=float))
    if not ok:
        answer["fkm"] = f"fkm {x}"
        return answer
    coefficients, problem = dq_coefficients(x)
    if coefficients is None:
        array, problem2 = float_array(x)
        coefficients = array if array is not None and array.size == 8 else None
        problem = problem or (f"returned {short_repr(x)}, not a dual quaternion" if coefficients is None else None)
    answer["fkm"] = [float(c) for c in coefficients] if coefficients is not None else f"fkm {problem}"
    table = {}
    for row, getter in _TABLE_ROWS:
        if callable(getattr(robot, getter, None)):
            ok, values = call(getattr(robot, getter))
            array, _ = float_array(values) if ok else (None, None)
            if array is not None:
                table[row] = [float(v) for v in np.ravel(array)]
    if table:
        answer["table"] = table
    return answer


def _record_robot(cls, seed):
    if cls is None:
        return {"found": False}
    if dqlesson_origin(cls) is not None:
        return {"found": True, "own": dqlesson_origin(cls)}
    answers = []
    for n, q in inputs(seed):
        ok, robot = _kinematics(cls, n)
        if ok and not callable(getattr(robot, "fkm", None)):
            ok, robot = False, (f"returned {short_repr(robot)}, which has no fkm method: return the robot, "
                                "DQ_SerialManipulatorDH(table)")
        if not ok:      # the report names the first failure: nothing more is asked (a hang costs one limit)
            return {"found": True, "answers": answers, "failed": {"n": n, "q": list(q), "kinematics": robot}}
        answers.append(_answer(robot, n, q))
    return {"found": True, "answers": answers}


def _record_history(value):
    if value is None:
        return {"found": False}
    if dqlesson_origin(value) is not None:
        return {"found": True, "own": dqlesson_origin(value)}
    if isinstance(value, (list, tuple)) and value and all(callable(getattr(v, "vec8", None)) for v in value):
        return {"found": True, "problem": "holds dual quaternions: store the joint values q, one row per step"}
    array, problem = float_array(value)
    if array is None:
        return {"found": True, "problem": problem}
    if array.size > 100_000:
        return {"found": True, "problem": f"has {array.size} numbers: store one q (7 numbers) per step"}
    if not np.all(np.isfinite(array)):
        return {"found": True, "problem": "holds numbers that are not finite (nan or inf): the run blew up"}
    return {"found": True, "rows": np.atleast_1d(array).tolist()}


def record(namespace, seed=0):
    """The student's answers, as plain data (runs in the student's kernel; never raises).

    Parameters
    ----------
    namespace : dict
        The notebook's names: :data:`CLASS_NAME` and the three :data:`HISTORY_NAMES`.
    seed : int
        The draw of :func:`inputs`.

    Returns
    -------
    dict
        ``{"robot": …, "histories": {objective: …}}``, JSON-able.
    """
    with time_budget():
        try:
            robot = _record_robot(namespace.get(CLASS_NAME), seed)
        except Exception as exc:  # noqa: BLE001 - a fault of the check is recorded, never raised
            robot = {"found": True, "check": f"{type(exc).__name__}: {exc}"}
        histories = {}
        for objective, name in HISTORY_NAMES.items():
            try:
                histories[objective] = _record_history(namespace.get(name))
            except Exception as exc:  # noqa: BLE001
                histories[objective] = {"found": True, "problem": f"could not be read ({type(exc).__name__})"}
    return {"robot": robot, "histories": histories}


# ---------------------------------------------------------------------- judging the class
def _planar(lengths, *, table=None):
    robotics = _robotics()
    if table is not None:
        return robotics.DQ_SerialManipulatorDH(np.asarray(table, float))
    return robotics.planar_robot_dh(list(lengths))


def _modified_dh_pose(q):
    """The planar arm's pose in modified DH order (translate along x, then turn about z, per link)."""
    robotics = _robotics()
    x = DQ([1.0])
    for angle in q:
        x = x * robotics.dh_link(0.0, 0.0, 1.0, 0.0) * robotics.dh_link(angle, 0.0, 0.0, 0.0)
    return np.asarray(vec8(x), float)


def _table(n, *, theta=0.0, d=0.0, a=1.0, alpha=0.0, kind=0.0):
    return np.array([[theta] * n, [d] * n, [a] * n, [alpha] * n, [kind] * n], dtype=float)


def _robot_mistakes(n, length):
    """``(description, pose(q) function)`` of the usual mistakes for n joints."""
    def of_table(table):
        robot = _planar(None, table=table)
        return lambda q: np.asarray(vec8(robot.fkm(np.asarray(q, float))), float)

    found = [("a and α swapped: the a row (the third) holds the lengths, the α row (the fourth) zeros",
              of_table(_table(n, a=0.0, alpha=1.0))),
             ("the lengths in the d row (the second): d translates along z, a along x — put them in the a row",
              of_table(_table(n, d=1.0, a=0.0))),
             ("the θ row holds π/8: that is the start posture, which goes into q; the θ row is the offset, 0",
              of_table(_table(n, theta=math.pi / 8))),
             ("prismatic joints (type row 1): a revolute joint is type 0", of_table(_table(n, kind=1.0))),
             ("modified DH (DQ_SerialManipulatorMDH, translate then turn): the homework's robot is standard DH, "
              "DQ_SerialManipulatorDH", _modified_dh_pose),
             ("the lengths are 1, 2, …, n: every link is 1 m", of_table(_planar(range(1, n + 1)).dh))]
    if n == 5:
        found.append(("the table is transposed (joints in rows): DQ_SerialManipulatorDH takes 5 rows "
                      "θ, d, a, α, type and one column per joint", of_table(_table(5).T)))
    if length is not None and abs(length - 1.0) > 1e-6:
        found.insert(0, (f"links of {number_text(length)} m: every link of the homework's robot is 1 m",
                         of_table(_table(n, a=length))))
    return found


def _same_pose(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return bool(a.shape == b.shape == (8,) and min(np.max(np.abs(a - b)), np.max(np.abs(a + b))) <= FKM_TOLERANCE)


def _length_of(answers):
    """The link length a 1-DoF robot's answer tells: the norm of its translation [m], or None."""
    for a in answers:
        if a.get("n") == 1 and isinstance(a.get("fkm"), list):
            x = DQ(a["fkm"])
            return float(np.linalg.norm(np.asarray(vec4(translation(x)), float)))
    return None


def _table_problems(table, n):
    """Rows of a told DH table that differ from the planar arm's, in words."""
    if not table:
        return []
    expected = dict(zip(("theta", "d", "a", "alpha", "type"), _table(n)))
    words = []
    for row, values in table.items():
        values = np.asarray(values, float)
        if values.shape != (n,):
            words.append(f"its {row} row has {values.size} entries for {n} joints")
        elif not np.allclose(values, expected[row], atol=1e-12):
            words.append(f"its {row} row is {theta_text(values)}, the planar arm's is {theta_text(expected[row])}")
    return words


def robot_report(data, seed=0) -> CheckReport:
    """The report on the class from its record (``record(...)["robot"]``).

    Parameters
    ----------
    data : dict
        The recorded answers.
    seed : int
        The seed they were recorded with.

    Returns
    -------
    CheckReport
        Rows ``kinematics`` (built for every n, n joints each) and ``fkm`` (the poses).
    """
    report = CheckReport(f"Checking {CLASS_NAME}")
    if not data.get("found"):
        report.add("kinematics", NOT_TESTED, f"not answered yet: define the class {CLASS_NAME}")
        report.add("fkm", NOT_TESTED, "needs kinematics")
        return report
    if data.get("own"):
        report.add("kinematics", FAILED, f"this is dqlesson's own ({data['own']}): write your own class")
        report.add("fkm", NOT_TESTED, "needs your kinematics")
        return report
    if data.get("check"):
        report.add("check", FAILED, f"the check failed ({data['check']}): tell your instructor")
        return report
    answers = data["answers"]
    asked = [(a["n"], tuple(a["q"])) for a in answers] + ([(data["failed"]["n"], tuple(data["failed"]["q"]))]
                                                          if data.get("failed") else [])
    if asked != [(n, tuple(q)) for n, q in inputs(seed)][:len(asked)] or (len(asked) < len(inputs(seed))
                                                                          and not data.get("failed")):
        raise ValueError("the record's questions are not this seed's")
    failed = data.get("failed")
    if failed is not None:
        hint = ""
        if "5xn" in failed["kinematics"] or "5 × n" in failed["kinematics"] or "rows" in failed["kinematics"]:
            hint = (" — DQ_SerialManipulatorDH takes a 5 × n table: rows θ, d, a, α and the joint type (0 for "
                    "revolute), one column per joint; is a row missing, or the table transposed (n × 5)?")
        report.add("kinematics", FAILED, f"kinematics({failed['n']}) {failed['kinematics']}{hint}")
        report.add("fkm", NOT_TESTED, "needs kinematics")
        return report
    wrong_dim = next((a for a in answers if isinstance(a.get("dim"), int) and a["dim"] != a["n"]), None)
    if wrong_dim is not None:
        report.add("kinematics", FAILED, f"kinematics({wrong_dim['n']}) built a robot with {wrong_dim['dim']} joints: "
                                         "use n for the number of columns of the DH table")
        report.add("fkm", NOT_TESTED, "needs a robot with n joints")
        return report
    bad_dim = next((a for a in answers if isinstance(a.get("dim"), str)), None)
    report.add("kinematics", PASSED if bad_dim is None else NOTE,
               f"built robots for n = {', '.join(str(n) for n in DOFS)}" if bad_dim is None else
               f"get_dim_configuration_space() {bad_dim['dim']}")
    broken = next((a for a in answers if not isinstance(a.get("fkm"), list)), None)
    if broken is not None:
        report.add("fkm", FAILED, f"kinematics({broken['n']}).fkm({theta_text(broken['q'])}): {broken['fkm']}")
        return report
    expected = {}
    for a in answers:
        robot = expected.setdefault(a["n"], _planar([1.0] * a["n"]))
        a["expected"] = np.asarray(vec8(robot.fkm(np.asarray(a["q"], float))), float)
    wrong = [a for a in answers if not _same_pose(a["fkm"], a["expected"])]
    if not wrong:
        report.add("fkm", PASSED, f"the poses of all {len(answers)} questions (n = 1 … 7) equal those of the planar "
                                  "DH robot with links of 1 m")
        return report
    first = wrong[0]
    line = (f"kinematics({first['n']}).fkm({theta_text(first['q'])}) = {_dq_text(first['fkm'])}, "
            f"expected {_dq_text(first['expected'])} ({len(wrong)} of {len(answers)} poses differ)")
    length = _length_of(answers)
    cause = None
    for description, pose in _robot_mistakes(first["n"], length):
        if all(_same_pose(a["fkm"], pose(a["q"])) for a in answers if a["n"] == first["n"]):
            cause = description
            break
    told = _table_problems(first.get("table"), first["n"])
    if cause is not None:
        line += f". The usual mistake that explains it: {cause}"
    elif told:
        line += ". The table your robot keeps: " + "; ".join(told)
    report.add("fkm", FAILED, line)
    return report


def _dq_text(coefficients):
    return str(DQ([float(c) for c in coefficients]))


# ---------------------------------------------------------------------- judging a controller
def _rows(data):
    """The history as (N, 7) rows, or (None, problem)."""
    rows = np.asarray(data["rows"], float)
    dof = task.HOMEWORK_DOF
    if rows.size == 0:
        return None, "is empty: the loop stored no q (is the loop's break still there?)"
    if rows.ndim == 1:
        if rows.size == dof:
            return None, ("holds only one q (7 numbers), e.g. the final one: store every q the loop used, "
                          "one row per step")
        return None, f"holds {rows.size} numbers in one row: store one q (7 numbers) per step"
    if rows.ndim != 2 or dof not in rows.shape:
        return None, f"has shape {rows.shape}: store one q (7 numbers) per step, shape (101, 7)"
    if rows.shape[1] != dof:
        rows = rows.T                   # one column per step: read as rows
    return rows, None


def _law_steps(rows, objective, reference, signals):
    """The steps τu of the law at each stored q (all rows but the last)."""
    return np.array([law_step(signals[k][objective][1], signals[k][objective][0] - reference, ETA * TAU)
                     for k in range(len(rows) - 1)])


def _fits(delta, steps):
    """True when every step matches within the relative tolerance."""
    size = np.linalg.norm(steps, axis=1)
    return bool(np.all(np.linalg.norm(delta - steps, axis=1) <= LAW_TOLERANCE * size + 1e-12))


def _gain(delta, steps):
    """The factor c of the least-squares fit delta ≈ c steps."""
    denominator = float(np.sum(steps * steps))
    return float(np.sum(delta * steps)) / denominator if denominator > 0 else 0.0


def _gain_words(c):
    """A usual cause of steps c times the law's."""
    ratio = {100.0: "τ is left out of the update (q ← q + u): it is q ← q + τu",
             -1.0: "the sign is flipped: u = −ηJ⁺(y − y_d), with the minus",
             2.0: f"η = {2 * ETA:g}: the task's gain is η = {ETA:g}", 0.2: f"η = {ETA / 5:g}: the task's gain is η = {ETA:g}",
             0.1: f"τ = {TAU / 10:g}: the task's sampling time is τ = {TAU:g} s",
             10.0: f"τ = {10 * TAU:g}: the task's is τ = {TAU:g} s"}
    near = next((words for value, words in ratio.items() if abs(c - value) <= 1e-3 * abs(value)), None)
    return f"each step is {number_text(c)} times τu" + (f" — {near}" if near else
                                                          f": ητ = {number_text(c * ETA * TAU)}, the task's ητ = "
                                                          f"{number_text(ETA * TAU)} (η = {ETA:g}, τ = {TAU:g} s)")


def _diagnose(rows, delta, objective, signals):
    """Words on the law the steps follow instead, or None."""
    refs = references()
    if np.allclose(delta, 0.0, atol=1e-15):
        return ("q never changes: the loop must update it, q ← q + τu (or the controller's robot cannot move: "
                "check NDofPlanarRobotDH)")
    if _fits(rows[1:], _law_steps(rows, objective, refs[objective], signals)):
        return "q is replaced by τu each step (q ← τu): add it, q ← q + τu"
    candidates = [(None, objective, refs[objective])]
    candidates += [(name, objective, ref) for name, ref in _wrong_references(objective)]
    candidates += [(f"the {other} objective (ControlObjective.{other.capitalize()}) was set, "
                    f"not the {objective} one", other, refs[other]) for other in task.OBJECTIVES if other != objective]
    for name, other, reference in candidates:
        steps = _law_steps(rows, other, reference, signals)
        c = _gain(delta, steps)
        if _fits(delta, steps):
            return name
        if c != 0 and _fits(delta, c * steps):
            return _gain_words(c) + (f"; and {name}" if name else "")
    J = [signals[k][objective][1] for k in range(len(rows) - 1)]
    e = [signals[k][objective][0] - refs[objective] for k in range(len(rows) - 1)]
    transpose = np.array([-(Jk.T @ ek) for Jk, ek in zip(J, e)])
    c = _gain(delta, transpose)
    if c > 0 and _fits(delta, c * transpose):
        return "the steps follow Jᵀ (the transpose), not J⁺ (the pseudo-inverse): u = −η J⁺ (y − y_d)"
    return None


def control_report(objective, data, seed=0) -> CheckReport:
    """The report on one controller's history from its record.

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    data : dict
        ``record(...)["histories"][objective]``.
    seed : int
        Unused (the controllers' task has no random part); kept for the grader's one signature.

    Returns
    -------
    CheckReport
        Rows ``history``, ``start``, ``law``, ``horizon`` and a note with the final error.
    """
    if objective not in HISTORY_NAMES:
        raise ValueError(f"objective = {objective!r}: one of {', '.join(HISTORY_NAMES)}")
    name = HISTORY_NAMES[objective]
    report = CheckReport(f"Checking the {objective} controller ({name})")
    parts = ("history", "start", "law", "horizon")
    if not data.get("found"):
        report.add("history", NOT_TESTED, f"not answered yet: store the q of each step in {name}")
        for part in parts[1:]:
            report.add(part, NOT_TESTED, "needs the history")
        return report
    if data.get("own"):
        problem = f"is dqlesson's own ({data['own']}): store the q's of your own loop"
    else:
        problem = data.get("problem")
        rows = None
        if problem is None:
            rows, problem = _rows(data)
    if problem is not None:
        report.add("history", FAILED, f"{name} {problem}")
        for part in parts[1:]:
            report.add(part, NOT_TESTED, "needs the history")
        return report
    report.add("history", PASSED, f"{len(rows)} rows of 7 joint values")
    start = np.asarray(task.HOMEWORK_Q_INIT)
    if np.max(np.abs(rows[0] - start)) > START_TOLERANCE:
        report.add("start", FAILED, f"q(0) = {theta_text(rows[0])}, expected θ_i = π/8 = {number_text(start[0])} for "
                                    "all seven joints (store q before the first update)")
    else:
        report.add("start", PASSED, "q(0) = π/8 for all seven joints")
    if len(rows) < 2:
        report.add("law", FAILED, "one row is no run: store q at every step of the loop")
        report.add("horizon", NOT_TESTED, "needs a run")
        return report
    robot = _planar([1.0] * task.HOMEWORK_DOF)
    signals = [_task_signals(robot, q) for q in rows]
    delta = np.diff(rows, axis=0)
    steps = _law_steps(rows, objective, references()[objective], signals)
    if _fits(delta, steps):
        report.add("law", PASSED, f"every step q(k+1) − q(k) is τu(q(k)), u = −ηJ⁺(y − y_d), η = {number_text(ETA)}, "
                                  f"τ = {number_text(TAU)} s")
    else:
        bad = int(np.argmax(np.linalg.norm(delta - steps, axis=1) > LAW_TOLERANCE * np.linalg.norm(steps, axis=1)
                            + 1e-12))
        cause = _diagnose(rows, delta, objective, signals)
        if len(rows) == 2 and cause is None:
            cause = "a jump from q(0) to one other q, typed or copied: store the q of every step of the loop"
        line = (f"step {bad} (t = {number_text(bad * TAU)} s) is {theta_text(delta[bad])}, the law gives "
                f"{theta_text(steps[bad])}")
        rounded = next((d for d in range(1, 7) if np.allclose(rows, rows.round(d), rtol=0, atol=1e-12)), None)
        if cause is None and rounded is not None:
            cause = (f"every value has {rounded} decimals: numbers typed or copied from a printout are rounded — "
                     "store the q's of the loop itself")
        report.add("law", FAILED, line + (f". What the steps follow: {cause}" if cause else
                                          " (no usual mistake explains the steps; the law is judged with the "
                                          "right 7-link arm — if NDofPlanarRobotDH fails its check, fix it first)"))
    if len(rows) in (SAMPLES, SAMPLES + 1):
        report.add("horizon", PASSED, f"t = 0, τ, …, {number_text(HORIZON)} s: {SAMPLES} steps")
    else:
        report.add("horizon", FAILED, f"{len(rows)} rows: the horizon t = 0, τ, …, {number_text(HORIZON)} s has "
                                      f"{SAMPLES} steps (store q before each update; the q after the last one may "
                                      "be a row more)")
    last = signals[min(len(rows), SAMPLES) - 1][objective][0] - references()[objective]
    report.add("final error", NOTE, f"‖y − y_d‖ at t = {number_text((min(len(rows), SAMPLES) - 1) * TAU)} s: "
                                    f"{np.linalg.norm(last):.3f}")
    return report


# ---------------------------------------------------------------------- the grader's verdict
def judge(data, seed=0) -> Verdict:
    """The verdict on a :func:`record` (runs in the grader).

    Parameters
    ----------
    data : dict
        What :func:`record` returned.
    seed : int
        The seed it was recorded with.

    Returns
    -------
    Verdict
        Full points for each part whose report passed, 0 otherwise.
    """
    if not isinstance(data, dict) or not isinstance(data.get("histories"), dict):
        raise ValueError("a Part 2 record is a dict with 'robot' and 'histories'")
    reports = [robot_report(data["robot"], seed)]
    missing = [] if data["robot"].get("found") else [CLASS_NAME]
    for objective in task.OBJECTIVES:
        history = data["histories"][objective]
        reports.append(control_report(objective, history, seed))
        if not history.get("found"):
            missing.append(HISTORY_NAMES[objective])
    points = {part: (value if report.passed else 0.0) for (part, value), report in zip(PARTS.items(), reports)}
    return Verdict(points=points, reports=reports, missing=missing)


def _judge_here(record_data, report_of, show_report):
    try:
        report = report_of(record_data)
    except Exception as exc:  # noqa: BLE001 - the check never raises at the student
        report = CheckReport("Checking")
        report.add("check", FAILED, f"the check failed ({type(exc).__name__}: {exc}): tell your instructor")
    if show_report:
        show(report)
    return report.passed


def check_n_dof_planar_robot_dh(cls, *, seed=0, show_report=True):
    """Check the class ``NDofPlanarRobotDH``: shows the report and returns True or False.

    Parameters
    ----------
    cls : class or instance
        The student's class (``kinematics(n)`` static, class or instance method).
    seed : int
        The draw of joint values (the grader draws one per submission).
    show_report : bool
        Show the report (HTML in a notebook).

    Returns
    -------
    bool
    """
    data = record({CLASS_NAME: cls}, seed)["robot"]
    return _judge_here(data, lambda d: robot_report(d, seed), show_report)


def check_control(objective, history, *, show_report=True):
    """Check one controller's stored joint values: shows the report and returns True or False.

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    history : array-like (101, 7)
        The q used at each sample t = 0, τ, …, 1 s (the q after the last step may be a row more).
    show_report : bool
        Show the report.

    Returns
    -------
    bool
    """
    if objective not in HISTORY_NAMES:
        raise ValueError(f"objective = {objective!r}: one of {', '.join(HISTORY_NAMES)}")
    data = record({HISTORY_NAMES[objective]: history}, 0)["histories"][objective]
    return _judge_here(data, lambda d: control_report(objective, d), show_report)


# ---------------------------------------------------------------------- the lesson's exercises (notebook 04a)
#: Relative tolerance of an exercise's answer (an answer read off a plot or typed with 3 digits passes).
EXERCISE_TOLERANCE = 5e-3


def _demo_angle():
    return sum(task.FKM_Q)


#: name -> (title, expected value, [(wrong value, the mistake behind it)]).
EXERCISES = {
    "phi": ("the rotation angle of the end effector at the demo q [rad]", _demo_angle(),
            [(-_demo_angle(), "the sign: every joint turns about +z, so the angles add as they are, θ1 + θ2 + θ3"),
             (_demo_angle() / 2, "that is half the angle: x's rotation is cos(φ/2) + k̂ sin(φ/2), so φ is twice "
                                 "the half-angle you read")]),
    "rank_jt": ("the rank of J_t (4×3) at the demo q", 2.0,
                [(3.0, "J_t has 4 rows and 3 columns, but its real-part row and its z row are always zero: "
                       "the end effector moves in the plane, 2 directions at most"),
                 (4.0, "a 4×3 matrix has rank 3 at most, and two of J_t's rows are zero")]),
    "rank_jr": ("the rank of J_r (4×3) at the demo q", 1.0,
                [(3.0, "every joint turns about the same axis z: the three columns of J_r are equal"),
                 (2.0, "all three columns of J_r are equal: one direction (the turn about z)")]),
    "remaining": ("the fraction (1 − ητ)^100 of the initial error left after the 100 updates of the "
                  "linearised loop, η = 5, τ = 0.01", (1 - task.ETA * task.TAU) ** 100,
                  [(math.exp(-task.ETA * task.HORIZON), "that is e^(−ηT), the continuous-time loop's: the "
                                                        "discrete loop multiplies the error by 1 − ητ per step"),
                   ((1 - task.ETA * task.TAU) ** 101, "101 factors: the error at t = 1 s has had 100 updates")]),
}


def _close_relative(a, b):
    return abs(a - b) <= EXERCISE_TOLERANCE * max(abs(b), 1e-12)


def check_exercise(name, answer, *, show_report=True):
    """Check one of the lesson's exercises (notebook 04a): shows a one-row report, returns True or False.

    Parameters
    ----------
    name : str
        One of :data:`EXERCISES`.
    answer : number or None
        The student's answer (None: not answered yet).
    show_report : bool
        Show the report.

    Returns
    -------
    bool

    >>> check_exercise("rank_jt", 2, show_report=False), check_exercise("rank_jt", None, show_report=False)
    (True, False)
    """
    if name not in EXERCISES:
        raise ValueError(f"exercise {name!r}: one of {', '.join(EXERCISES)}")
    title, expected, mistakes = EXERCISES[name]

    def judge(value):
        if value.size != 1:
            return False, f"expected one number, got {value.size}"
        v = float(value.ravel()[0])
        if _close_relative(v, expected):
            return True, f"{number_text(v)}: right (to {EXERCISE_TOLERANCE:.1%})"
        hint = next((words for wrong, words in mistakes if _close_relative(v, wrong)), None)
        return False, f"{number_text(v)}: " + (hint or "not this one — look again at the cells above")

    report = checkpoint_report(name, title, answer, judge)
    if show_report:
        show(report)
    return report.passed


HOMEWORK = from_record("part2", "04b_homework.ipynb", PARTS, __name__, record, judge)
