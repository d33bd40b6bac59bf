r"""The homework of Part 2 (lesson 6): an n-DoF planar DH robot class and three 7-DoF controllers.

A student calls one function per part and reads a short report::

    check_n_dof_planar_robot_dh(NDofPlanarRobotDH)          # the class: kinematics(n)
    check_control("translation", translation_history)       # each controller's stored q's
    check_control("rotation", rotation_history)
    check_control("pose", pose_history)

The class grader uses :data:`HOMEWORK` (:class:`~dqlesson.homework.spec.Homework`):
:func:`answer` runs in the student's kernel and returns plain numbers — the pose that the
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
  :func:`~dqlesson.homework.fault.call`, within :data:`~dqlesson.homework.fault.CHECK_CPU_LIMIT`).

>>> sorted(PARTS.items())
[('pose_control', 2.0), ('robot_class', 3.0), ('rotation_control', 2.0), ('translation_control', 2.0)]
"""
from __future__ import annotations

import inspect
import math
import time

import numpy as np

from ..lessons import part2 as task
from ..dq import DQ, E_, hamiplus8, translation, vec4, vec8
from ..kinematics import pseudo_inverse, rotation_z
from .checkpoints import Exercise, number_exercise_checker
from .law import Candidate, damped_fit, diagnose, law_gaps, name_factor, unchanging
from .series import read_rows
from .report import FAILED, NOT_TESTED, NOTE, PASSED, CheckReport, number_text, texts_apart, theta_text
from .fault import call, fault_text, time_budget
from .origin import dqlesson_origin, holds_a_run
from .spec import Homework, Verdict, rerun_rows
from .values import dq_coefficients, float_array, short_repr

__all__ = ["PARTS", "CLASS_NAME", "HISTORY_NAMES", "inputs", "judge", "robot_report", "control_report",
           "check_n_dof_planar_robot_dh", "check_control", "check_exercise", "EXERCISES", "GIVEN",
           "questions", "answer", "variations", "WITHHELD", "HOMEWORK"]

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
FKM_ATOL = 1e-9
#: How near each stored step must be to τu, relative to the step's size (plus what float32
#: storage of q rounds away: :data:`FLOAT32_ROUNDING` of each stored q, twice in a difference).
LAW_TOLERANCE = 1e-3
#: The rounding of a q stored in float32 (numpy's float32 eps), relative to |q|.
FLOAT32_ROUNDING = float(np.finfo(np.float32).eps)
#: How near q(0) must be to the start, relative to |q(0)| (a float32 start passes).
START_RTOL = 4 * FLOAT32_ROUNDING
#: At most this many rows of a history are judged (a longer record is a problem of its row), and the
#: judging of one submission stops after CPU_BUDGET seconds of CPU time.
MAX_HISTORY, CPU_BUDGET = 4 * 101, 20.0
#: The task: η, τ and T (the homework names none; the course chose these).
ETA, TAU, HORIZON = task.HOMEWORK_ETA, task.HOMEWORK_TAU, task.HOMEWORK_HORIZON
#: Rows of a history: one q per sample 0, τ, …, T (101), or one more with the q after the last step.
SAMPLES = len(task.time_samples(TAU, HORIZON))
#: What an empty history and one of a single row most likely mean (the reader's problem says it).
EMPTY = ": the loop stored no q (is the loop's break still there?)"
ONE_ROW = (f": only one q, so the loop ran once or kept only the last q — store the q of every step (with "
           f"τ = {TAU:g} s the loop over t = 0, τ, …, T runs {SAMPLES} times; are η and τ swapped?)")


# ---------------------------------------------------------------------- the task's references
#: The task's given values: the notebook's cell tagged ``given`` assigns them, and the grader's
#: variations change them (another start and target), so a run must come from the student's loop.
GIVEN = {"q_init": list(task.HOMEWORK_Q_INIT), "target_position": list(task.HOMEWORK_TD),
         "target_turn": task.HOMEWORK_TURN}


def _robotics():
    from .. import robotics  # the DH robot and controller (a module of its own)
    return robotics


def _given(given=None):
    """The task's given values, with ``given``'s in place of the defaults."""
    values = dict(GIVEN)
    values.update(given or {})
    return values


def _td(given=None):
    x, y = _given(given)["target_position"]
    return DQ([0.0, float(x), float(y), 0.0])


def task_references(given=None):
    """The task's references: ``{"translation": vec4(t_d), "rotation": vec4(r_d), "pose": vec8(x_d)}``.

    Parameters
    ----------
    given : dict, optional
        Given values other than the task's (:data:`GIVEN`): ``target_position`` [m], ``target_turn`` [rad].

    Returns
    -------
    dict of str to numpy.ndarray
        Shapes (4,), (4,), (8,): t_d = 5î + 2ĵ, r_d = cos(−π/8) + k̂ sin(−π/8) (a −π/4 turn),
        x_d = r_d + ½ε t_d r_d.
    """
    rd, td = rotation_z(float(_given(given)["target_turn"])), _td(given)
    return {"translation": np.asarray(vec4(td), float), "rotation": np.asarray(vec4(rd), float),
            "pose": np.asarray(vec8(rd + 0.5 * E_ * td * rd), float)}


def _wrong_references(objective, given=None):
    """``(name, vector)`` references a student reaches by a usual slip, for ``objective``."""
    values = _given(given)
    turn = float(values["target_turn"])
    td, rd = _td(given), rotation_z(turn)
    half, full = number_text(turn / 2), number_text(turn)
    right = f"r_d = cos({half}) + k̂ sin({half}), the turn by {full} rad (a quaternion holds half the angle)"
    turns = [(f"r_d is a turn by {number_text(turn / 2)} rad, cos({number_text(turn / 4)}) + k̂ sin(…): " + right,
              rotation_z(turn / 2)),
             (f"r_d = cos({full}) + k̂ sin({full}), a turn by {number_text(2 * turn)} rad: " + right,
              rotation_z(2 * turn)),
             (f"r_d turns the other way ({number_text(-turn)} rad): " + right, rotation_z(-turn))]
    x, y = values["target_position"]
    wrong_td = DQ([0.0, float(y), float(x), 0.0])
    swapped = f"t_d = {number_text(y)}î + {number_text(x)}ĵ (x and y swapped): t_d = {number_text(x)}î + {number_text(y)}ĵ"
    if objective == "translation":
        return [(swapped, np.asarray(vec4(wrong_td), float))]
    if objective == "rotation":
        return [(name, np.asarray(vec4(r), float)) for name, r in turns]
    poses = [("x_d = r_d + ε t_d r_d: the ½ is missing (x_d = r_d + ½ε t_d r_d)", rd + E_ * td * rd),
             ("x_d = r_d + ½ t_d r_d: the ε is missing (x_d = r_d + ½ε t_d r_d)", rd + 0.5 * td * rd),
             ("x_d = r_d + ½ε r_d t_d: t_d is then taken in the rotated frame (x_d = r_d + ½ε t_d r_d)",
              rd + 0.5 * E_ * rd * td),
             ("x_d = r_d + ½ε t_d: the product with r_d is missing (x_d = r_d + ½ε t_d r_d)", rd + 0.5 * E_ * td),
             (swapped, rd + 0.5 * E_ * wrong_td * rd)]
    poses += [(name, r + 0.5 * E_ * td * r) for name, r in turns]
    return [(name, np.asarray(vec8(x), float)) for name, x in poses]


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


def _record_robot(cls, questions):
    if cls is None:
        return {"found": False}
    if dqlesson_origin(cls) is not None:
        return {"found": True, "own": dqlesson_origin(cls)}
    answers = []
    for n, q in questions["inputs"]:
        ok, robot = _kinematics(cls, n)
        if ok and robot is None:
            ok, robot = False, ("returned None, which has no fkm method (not answered yet?): build the DH table and "
                                "return DQ_SerialManipulatorDH(table)")
        if ok and not callable(getattr(robot, "fkm", None)):
            ok, robot = False, (f"returned {short_repr(robot)}, which has no fkm method: return the robot, "
                                "DQ_SerialManipulatorDH(table)")
        if not ok:      # the report names the first failure: nothing more is asked (a hang costs one limit)
            return {"found": True, "answers": answers, "failed": {"n": n, "q": list(q), "kinematics": robot}}
        answers.append(_answer(robot, n, q))
    return {"found": True, "answers": answers}


def _own_run(value):
    """Words on ``value`` when it comes from dqlesson's reference code (by origin: its type or its memory), else None."""
    origin = dqlesson_origin(value)
    if origin is not None and not isinstance(value, (list, tuple, np.ndarray)):
        return f"is dqlesson's own ({origin})"
    if holds_a_run(value):
        return "holds the q of dqlesson's own run (pseudoinverse_control_run)"
    return None


def _record_history(value, name):
    """A history as plain data, read by the judging kernel's reader (rows (N, 7), float type, aliasing)."""
    if value is None:
        return {"found": False}
    own = _own_run(value)
    if own is not None:
        return {"found": True, "own": own}
    if isinstance(value, (list, tuple)) and value and all(callable(getattr(v, "vec8", None)) for v in value[:10]):
        return {"found": True, "problem": f"{name} holds dual quaternions: store the joint values q, one row per step"}
    read = read_rows(value, task.HOMEWORK_DOF, name=name, empty=EMPTY, one_row=ONE_ROW)
    if read.problem is not None:
        return {"found": True, "problem": read.problem}
    if len(read.rows) > MAX_HISTORY:          # kept short (the judge refuses it): the record stays small
        return {"found": True, "rows": read.rows[:MAX_HISTORY + 1].tolist(), "aliased": bool(read.aliased)}
    return {"found": True, "rows": read.rows.tolist(), "aliased": bool(read.aliased), "dtype": str(read.dtype)}


def _loop_table(namespace):
    """The DH table (5, n) of the robot the student's loops used (``robot``), when it tells it."""
    robot = namespace.get("robot")
    if robot is None or not callable(getattr(robot, "get_as", None)):
        return None
    rows = []
    for _, getter in _TABLE_ROWS:
        ok, values = call(getattr(robot, getter)) if callable(getattr(robot, getter, None)) else (False, None)
        array, _ = float_array(values) if ok else (None, None)
        if array is None or array.size != task.HOMEWORK_DOF:
            return None
        rows.append([float(v) for v in np.ravel(array)])
    return rows


def answer(namespace, questions):
    """The student's answers to ``questions``, as plain JSON data (runs in the student's kernel; never raises).

    Parameters
    ----------
    namespace : dict
        The notebook's names: :data:`CLASS_NAME`, the three :data:`HISTORY_NAMES` and ``robot``.
    questions : dict
        :func:`questions`' (with ``"variation"`` for a re-run with other given values: then only the
        histories are read).

    Returns
    -------
    dict
        ``{"robot": …, "histories": {objective: …}, "loop_table": 5×7 or None, "missing": [names not
        defined]}`` (a name set to None is defined: its part is "not answered yet").
    """
    with time_budget():
        robot = None
        if "variation" not in questions:
            try:
                robot = _record_robot(namespace.get(CLASS_NAME), questions)
            except Exception as exc:  # noqa: BLE001 - a fault of the check is recorded, never raised
                robot = {"found": True, "check": f"{type(exc).__name__}: {exc}"}
        histories = {}
        for objective, name in HISTORY_NAMES.items():
            try:
                histories[objective] = _record_history(namespace.get(name), name)
            except Exception as exc:  # noqa: BLE001
                histories[objective] = {"found": True, "problem": f"could not be read ({type(exc).__name__})"}
        try:
            table = _loop_table(namespace)
        except Exception:  # noqa: BLE001
            table = None
    names = ([] if "variation" in questions else [CLASS_NAME]) + list(HISTORY_NAMES.values())
    return {"robot": robot, "histories": histories, "loop_table": table,
            "missing": [name for name in names if name not in namespace]}     # None is "not answered yet"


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
             ("the α row holds π/8: α twists the next joint's axis about x (0 for a planar arm); the start "
              "posture π/8 goes into q", of_table(_table(n, alpha=math.pi / 8))),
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
    return bool(a.shape == b.shape == (8,) and min(np.max(np.abs(a - b)), np.max(np.abs(a + b))) <= FKM_ATOL)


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
    """The report on the class from its answer (``answer(namespace, questions(seed))["robot"]``).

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
        report.add("check", FAILED, fault_text(data["check"]))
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
_OBJECTIVES = {"translation": "Translation", "rotation": "Rotation", "pose": "Pose"}


class _Law:
    """The task's signals at a history's rows, batched: task variables and Jacobians per objective."""

    def __init__(self, rows, table=None):
        robotics = _robotics()
        dh = np.asarray(table, float) if table is not None else robotics.planar_robot_dh([1.0] * task.HOMEWORK_DOF).dh
        self.rows = rows
        x, J = robotics.batch_kinematics(dh, rows)
        self.x, self.J = x, J
        self.signals = {name: robotics.batch_task(getattr(robotics.ControlObjective, enum), x, J)
                        for name, enum in _OBJECTIVES.items()}

    def steps(self, objective, reference, *, jacobian=None, damping=0.0, step_gain=ETA * TAU, frozen=False):
        """τu = −ητ J⁺_λ (y − y_d) at rows 0 … N − 2 (N − 1, 7), with ``step_gain`` = ητ; ``jacobian``
        another objective's J."""
        y, J = self.signals[objective]
        J = self.signals[jacobian or objective][1]
        if frozen:
            J = np.broadcast_to(J[:1], J.shape)
        J, e = J[:-1], y[:-1] - reference
        rcond = max(J.shape[-2:]) * np.finfo(float).eps
        return -step_gain * np.einsum("bij,bj->bi", pseudo_inverse(J, damping, rcond=rcond), e)

    def invariant_steps(self, reference):
        """Steps of the law with the invariant pose error vec8(x_d* x − 1) and its Jacobian H⁻₈… (pose)."""
        xd_conj = np.asarray(vec8(DQ(list(reference)).conj()), float)
        H = np.asarray(hamiplus8(DQ(list(xd_conj))), float)
        e = self.x[:-1] @ H.T - np.eye(8)[0]
        J = np.einsum("ij,bjk->bik", H, self.J[:-1])
        rcond = 8 * np.finfo(float).eps
        return -ETA * TAU * np.einsum("bij,bj->bi", pseudo_inverse(J, 0.0, rcond=rcond), e)


def _gap(delta, steps, rows):
    """Per step, how far ``delta`` is from the law's ``steps``, against the tolerance (≤ 1 fits), as the kernel's
    :func:`~dqlesson.homework.law.law_gaps` measures it, with float32's rounding as the slack (a float32 history passes)."""
    return law_gaps(np.asarray(rows, dtype=float), steps, np.float32, LAW_TOLERANCE, delta=delta)


def _fits(delta, steps, rows):
    return bool(len(delta) and np.all(_gap(delta, steps, rows) <= 1.0))


def _gain_words(c, rows):
    """A usual cause of steps c times the law's (the rows' count tells whether τ is the task's)."""
    named = name_factor(c, [(-1.0, "each step is −τu: the sign is flipped — the error is y − y_d (not y_d − y), "
                                   "and u = −ηJ⁺(y − y_d) with the minus"),
                            (1 / TAU, "each step is u, not τu: τ is left out of the update (q ← q + u): it is "
                                      "q ← q + τu")], rtol=1e-3)
    if named:
        return named
    tau_right = len(rows) in (SAMPLES, SAMPLES + 1)
    gain = c * ETA
    if tau_right and abs(gain - TAU) <= 1e-3 * TAU:
        return (f"each step is {number_text(c)} × τu: the gain is η = {number_text(gain)}, τ's value — are η and τ "
                f"swapped? (η = {ETA:g} 1/s, τ = {TAU:g} s)")
    if tau_right and c > 0:
        return (f"each step is {number_text(c)} × τu: the gain is η = {number_text(gain)} (your {len(rows)} rows say "
                f"τ = {TAU:g} s is right); the task's gain is η = {ETA:g}")
    return (f"each step is {number_text(c)} × τu: ητ = {number_text(c * ETA * TAU)}, the task's ητ = "
            f"{number_text(ETA * TAU)} (η = {ETA:g}, τ = {TAU:g} s; {len(rows)} rows, the horizon has {SAMPLES})")


def _candidates(objective, given):
    """``(cause or None, objective of y, reference, Jacobian objective)`` of the laws a loop may follow."""
    refs = task_references(given)
    found = [(None, objective, refs[objective], None)]
    found += [(name, objective, ref, None) for name, ref in _wrong_references(objective, given)]
    found += [(f"the {other} objective (ControlObjective.{_OBJECTIVES[other]}) with its reference was set, not the "
               f"{objective} one", other, refs[other], None) for other in task.OBJECTIVES if other != objective]
    swap = {"translation": "rotation", "rotation": "translation"}.get(objective)
    if swap:
        found.append((f"the {swap} Jacobian is used with the {objective} error: the {objective} objective's "
                      f"Jacobian is {'J_t' if objective == 'translation' else 'J_r'}", objective, refs[objective], swap))
    return found


def _diagnose(law, rows, delta, objective, given):
    """Words on the law the steps follow instead, or None."""
    refs = task_references(given)
    right = law.steps(objective, refs[objective])
    if _fits(rows[1:], right, rows):
        return "q is replaced by τu each step (q ← τu): add it, q ← q + τu"
    if len(rows) > 2 and np.allclose(delta[0], 0.0, atol=1e-15) and _fits(delta[1:], right[1:], rows[1:]):
        return "q(0) is stored twice (rows 1 and 2 are the same): store q once per step, before the update"
    missing = np.nonzero(_gap(delta, right, rows) > 1.0)[0]
    if len(missing) == 1:
        k = int(missing[0])
        then = _law_at(rows[k] + right[k])
        two = right[k] + then.steps(objective, refs[objective])[0] if then is not None else None
        if two is not None and np.linalg.norm(delta[k] - two) <= LAW_TOLERANCE * np.linalg.norm(two) + 1e-12:
            return f"a sample is missing after row {k + 1}: its step is two steps of the law — store q at every step"
    ref = refs[objective]
    laws = [(cause, law.steps(other, reference, jacobian=jacobian))
            for cause, other, reference, jacobian in _candidates(objective, given)]
    damped = ("the steps follow a damped pseudo-inverse (λ > 0): the task's damping is λ = 0 — set_damping(0), or "
              "numpy's pinv(J)")
    y, J = law.signals[objective]
    catalogue = [Candidate("law", steps, cause) for cause, steps in laws if cause is not None]
    fitted = damped_fit(J[:-1], y[:-1] - ref, delta)
    if fitted is not None:              # the task's gain, with the λ the steps show
        catalogue.append(Candidate("damping", lambda: law.steps(objective, ref, damping=fitted[1]), damped))
    catalogue += [Candidate("gain", steps, lambda c, cause=cause: _gain_words(c, rows) + (f"; and {cause}" if cause
                                                                                          else ""), scaled=True)
                  for cause, steps in laws]
    if objective == "pose":
        catalogue.append(Candidate("invariant", lambda: law.invariant_steps(ref),
                                   "the steps follow the invariant error x_d* x − 1 (with its own Jacobian): the "
                                   "task's controller uses ỹ = vec8(x) − vec8(x_d) and J_x (DQ_PseudoinverseController "
                                   "with ControlObjective.Pose)"))
    catalogue += [Candidate("frozen", lambda: law.steps(objective, ref, frozen=True),
                            "the Jacobian is computed once, at q(0): compute J(q) at every step's q"),
                  Candidate("transpose", lambda: -np.einsum("bji,bj->bi", J[:-1], y[:-1] - ref),
                            lambda c: "the steps follow Jᵀ (the transpose), not J⁺ (the pseudo-inverse): u = −η J⁺ "
                                      "(y − y_d)" if c > 0 else None, scaled=True)]
    found = diagnose(delta, catalogue, lambda steps: _fits(delta, steps, rows))
    return found.message if found else None


def _law_at(q):
    """The law's signals at one posture (a one-row history), or None for a non-finite q."""
    q = np.atleast_2d(np.asarray(q, float))
    return _Law(np.vstack([q, q])) if np.all(np.isfinite(q)) else None


def _start_row(report, rows, law, objective, given):
    """The ``start`` row: q(0) against the given start, naming degrees or a q stored after its update."""
    start = np.asarray(_given(given)["q_init"], float)
    first = rows[0]
    tolerance = START_RTOL * (1.0 + np.abs(start))
    if np.all(np.abs(first - start) <= tolerance):
        report.add("start", PASSED, f"q(0) is the given start q_init ({theta_text(start[:1])[1:-1]} … rad)")
        return True
    if np.allclose(first, np.degrees(start), rtol=1e-6):
        report.add("start", FAILED, f"q(0) = {theta_text(first[:2])[:-1]}, …]: that is q_init in degrees — store "
                                    "radians (the controller works in radians)")
        return False
    one = _law_at(start)
    after = start + one.steps(objective, task_references(given)[objective])[0] if one is not None else None
    if after is not None and np.allclose(first, after, rtol=1e-6, atol=1e-9):
        report.add("start", FAILED, "q(0) is the q after the first update: store q before q ← q + τu")
        return False
    mine, expected = texts_apart(first, start)
    report.add("start", FAILED, f"q(0) = {mine}, expected the given start q_init = {expected} (store q before the "
                                "first update, and start from q_init)")
    return False


def control_report(objective, data, seed=0, *, given=None, loop_table=None) -> CheckReport:
    """The report on one controller's history from its answer.

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    data : dict
        ``answer(...)["histories"][objective]``.
    seed : int
        Unused (the controllers' task has no random part); kept for the grader's one signature.
    given : dict, optional
        The given values the run was made with (default :data:`GIVEN`).
    loop_table : list, optional
        The DH table (5×7) of the robot the student's loop used, when it tells it.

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
        report.add_first(parts, NOT_TESTED, f"not answered yet: store the q of each step in {name}",
                         "needs the history")
        return report
    rows, problem = None, data.get("problem")
    if data.get("own"):
        problem = f"{name} {data['own']}: store the q's of your own loop (your controller, your robot, your references)"
    elif problem is None:             # the record comes from the student's kernel: its rows are checked again
        ok, rows = call(np.asarray, data.get("rows"), dtype=float)
        if not ok or rows.ndim != 2 or rows.shape[1] != task.HOMEWORK_DOF or not len(rows):
            problem = f"{name}: the recorded rows are not rows of 7 numbers"
        elif len(rows) > MAX_HISTORY:
            problem = f"{name} has more than {MAX_HISTORY} rows: the horizon t = 0, τ, …, T has {SAMPLES} steps"
        elif not np.all(np.isfinite(rows)):
            problem = f"{name} holds numbers that are not finite (nan or inf): the run blew up"
    if problem is not None:
        report.add_first(parts, FAILED, problem, "needs the history")
        return report
    report.add("history", PASSED, f"{len(rows)} rows of 7 joint values")
    delta = np.diff(rows, axis=0)
    start = np.asarray(_given(given)["q_init"], float)
    frozen = unchanging(rows, lambda q: np.allclose(q, start, rtol=START_RTOL), aliased=bool(data.get("aliased")))
    if frozen:
        if frozen == "aliased":
            cause = ("every row is the same array, the last q: q += τu changes the array the list already holds — "
                     "store q.copy(), or write q = q + τu")
        elif objective == "translation" and np.allclose(
                _law_at(start).steps("translation", task_references(given)["translation"], jacobian="rotation"), 0.0):
            cause = ("q never changes, as with the rotation Jacobian J_r and the translation error (J_r⁺ ỹ = 0): "
                     "the translation objective's Jacobian is J_t — or τu is never added to q")
        else:
            cause = ("q never changes: u is 0 at every step (gain set? reference the target?) or τu is never added "
                     "to q (q = q + τu)")
        report.add("start", NOT_TESTED, "needs a run that moves")
        alike = f"all {len(rows)} rows" if np.all(rows == rows[-1]) else f"rows 1–{len(rows) - 1}"
        report.add("law", FAILED, f"{alike} are equal: {cause}")
        report.add("horizon", NOT_TESTED, "needs a run that moves")
        return report
    law = _Law(rows)
    _start_row(report, rows, law, objective, given)
    if len(rows) < 2:
        report.add("law", FAILED, "one row is no run: store q at every step of the loop")
        report.add("horizon", NOT_TESTED, "needs a run")
        return report
    steps = law.steps(objective, task_references(given)[objective])
    if _fits(delta, steps, rows):
        report.add("law", PASSED, f"every step q(k+1) − q(k) is τu(q(k)), u = −ηJ⁺(y − y_d), η = {number_text(ETA)}, "
                                  f"τ = {number_text(TAU)} s")
    elif loop_table is not None and not np.allclose(np.asarray(loop_table, float), _table(task.HOMEWORK_DOF)) \
            and _fits(delta, _Law(rows, loop_table).steps(objective, task_references(given)[objective]), rows):
        report.add("law", PASSED, "your loop follows the law for your robot (kinematics(7)); the robot is wrong "
                                  "— its check says how")
    else:
        bad = int(np.argmax(_gap(delta, steps, rows) > 1.0))
        cause = _diagnose(law, rows, delta, objective, given)
        if cause is None and np.allclose(np.radians(rows[0]), np.asarray(_given(given)["q_init"]), rtol=1e-6):
            radians = np.radians(rows)
            in_radians = _Law(radians).steps(objective, task_references(given)[objective])
            if _fits(np.diff(radians, axis=0), in_radians, radians):
                cause = "the q's are stored in degrees: the steps are the law's in radians — store radians"
        if cause is None and loop_table is not None:
            cause = _diagnose(_Law(rows, loop_table), rows, delta, objective, given)
            cause = f"{cause} (with your robot, kinematics(7))" if cause else None
        if len(rows) == 2 and cause is None:
            cause = "a jump from q(0) to one other q, typed or copied: store the q of every step of the loop"
        mine, expected = texts_apart(delta[bad], steps[bad])
        line = f"step {bad} (t = {number_text(bad * TAU)} s) is {mine}, the law gives {expected}"
        rounded = next((d for d in range(1, 7) if np.allclose(rows, rows.round(d), rtol=0, atol=1e-12)), None)
        if cause is None and rounded is not None:
            cause = (f"every value has {rounded} decimals: numbers typed or copied from a printout are rounded — "
                     "store the q's of the loop itself")
        if cause is None:
            u_start = _law_at(_given(given)["q_init"])
            u0 = u_start.steps(objective, task_references(given)[objective])[0] / TAU if u_start is not None else None
            if u0 is not None and np.allclose(rows[0], u0, rtol=1e-6):
                cause = "these are the control signals u, not the joint values q: store q (the u is q's rate)"
        report.add("law", FAILED, (f"{cause}. ({line})" if cause else
                                   f"{line} (no usual mistake explains the steps; the law is judged with the right "
                                   "7-link arm — if NDofPlanarRobotDH fails its check, fix it first)"))
    if len(rows) in (SAMPLES, SAMPLES + 1):
        report.add("horizon", PASSED, f"t = 0, τ, …, {number_text(HORIZON)} s: {SAMPLES} steps")
    else:
        report.add("horizon", FAILED, f"{len(rows)} rows: the horizon t = 0, τ, …, {number_text(HORIZON)} s has "
                                      f"{SAMPLES} steps (store q before each update; the q after the last one may "
                                      "be a row more)")
    last = law.signals[objective][0][min(len(rows), SAMPLES) - 1] - task_references(given)[objective]
    report.add("final error", NOTE, f"‖y − y_d‖ at t = {number_text((min(len(rows), SAMPLES) - 1) * TAU)} s: "
                                    f"{np.linalg.norm(last):.3f}")
    return report


# ---------------------------------------------------------------------- the homework for the grader
def questions(secret=0):
    """What the class check asks, drawn from ``secret``: the ``(n, q)`` of :func:`inputs`.

    >>> questions(3)["inputs"][0][0], questions(3) == questions(3)
    (1, True)
    """
    return {"seed": int(secret), "inputs": [[n, list(q)] for n, q in inputs(secret)]}


def variations(secret=0):
    """One re-run with another start and target drawn from ``secret`` (the task's given values changed).

    Returns
    -------
    list of dict
        ``[{"given": {"q_init": [7 floats], "target_position": [x, y], "target_turn": float}}]``.

    >>> variations(1) == variations(1), len(variations(1)[0]["given"]["q_init"])
    (True, 7)
    """
    rng = np.random.default_rng([int(secret), 2])
    start = float(rng.uniform(0.2, 0.6))
    radius, angle = rng.uniform(3.0, 5.5), rng.uniform(0.1, 1.2)
    return [{"given": {"q_init": [round(start, 6)] * task.HOMEWORK_DOF,
                       "target_position": [round(float(radius * math.cos(angle)), 6),
                                           round(float(radius * math.sin(angle)), 6)],
                       "target_turn": round(float(rng.uniform(-1.2, 1.2)), 6)}}]


def _parts_reports(answers, questions_, seed):
    main = answers["main"]
    if not isinstance(main, dict) or not isinstance(main.get("histories"), dict):
        raise ValueError("a Part 2 answer is a dict with 'robot' and 'histories'")
    reports = [robot_report(main["robot"], seed)]
    table = main.get("loop_table")
    for objective in task.OBJECTIVES:
        reports.append(control_report(objective, main["histories"][objective], seed, loop_table=table))
    return reports


def _variation_rows(reports, answers, seed):
    """Each passed controller must pass again with each variation's start and target (rows ``other start``)."""
    def rerun(objective, variation, again):
        history = again["histories"][objective]
        report = control_report(objective, history, seed, given=variation["given"],
                                loop_table=again.get("loop_table"))
        return report.problem, history.get("rows") == answers["main"]["histories"][objective].get("rows")

    words = ("re-run with another start and target: your loop followed them",
             "re-run with another q_init and target, the history stayed the same: compute it with your loop from "
             "q_init, t_d and r_d, not typed or pasted numbers",
             "re-run with another q_init and target, your run did not follow them: use the given names (q_init, "
             "target_position, target_turn), not their numbers")
    rerun_rows(list(zip(reports[1:], task.OBJECTIVES)), answers, variations(seed), rerun, lambda *_: words,
               row="other start")


def judge(answers, questions_=None) -> Verdict:
    """The verdict on :func:`answer`'s answers (runs in the grader).

    Parameters
    ----------
    answers : dict
        ``{"main": answer, "variations": [answer, …]}`` (a bare answer counts as ``main``).
    questions_ : dict, optional
        :func:`questions`' (default: those of secret 0).

    Returns
    -------
    Verdict
        Full points for each part whose report passed, 0 otherwise; the answers by dqlesson's own code
        are review reasons.
    """
    if isinstance(answers, dict) and "main" not in answers:
        answers = {"main": answers, "variations": []}
    questions_ = questions(questions_ or 0) if not isinstance(questions_, dict) else questions_
    seed = int(questions_.get("seed", 0))
    started = time.process_time()
    reports = _parts_reports(answers, questions_, seed)
    if time.process_time() - started < CPU_BUDGET:
        _variation_rows(reports, answers, seed)
    main = answers["main"]
    missing = main.get("missing")
    if not (isinstance(missing, list) and all(m in (CLASS_NAME, *HISTORY_NAMES.values()) for m in missing)):
        raise ValueError("not a record of Part 2's homework: its missing names")
    review = [f"{HISTORY_NAMES[o]} {main['histories'][o]['own']}" for o in task.OBJECTIVES
              if main["histories"][o].get("own")]
    if (main["robot"] or {}).get("own"):
        review.append(f"{CLASS_NAME} is dqlesson's own ({main['robot']['own']})")
    points = {part: (value if report.passed else 0.0) for (part, value), report in zip(PARTS.items(), reports)}
    return Verdict(points=points, reports=reports, missing=missing, review=review)


def check_n_dof_planar_robot_dh(cls, *, show_report=True):
    """Check the class ``NDofPlanarRobotDH``: shows the report and returns True or False.

    Parameters
    ----------
    cls : class or instance
        The student's class (``kinematics(n)`` static, class or instance method).
    show_report : bool
        Show the report (HTML in a notebook).

    Returns
    -------
    bool
    """
    return HOMEWORK.check_part({CLASS_NAME: cls}, 0, show_report)


def check_control(objective, history, robot=None, *, show_report=True):
    """Check one controller's stored joint values: shows the report and returns True or False.

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    history : array-like (101, 7)
        The q used at each sample t = 0, τ, …, 1 s (the q after the last step may be a row more).
    robot : DQ_SerialManipulatorDH, optional
        The robot the loop used (``robot`` of the notebook): a loop right for a wrong robot is told so.
    show_report : bool
        Show the report.

    Returns
    -------
    bool
    """
    if objective not in HISTORY_NAMES:
        raise ValueError(f"objective = {objective!r}: one of {', '.join(HISTORY_NAMES)}")
    return HOMEWORK.check_part({HISTORY_NAMES[objective]: history, "robot": robot},
                               1 + task.OBJECTIVES.index(objective), show_report)


# ---------------------------------------------------------------------- the lesson's exercises (notebook 04a)
def _demo_angle():
    return sum(task.FKM_Q)


#: name -> its :class:`~dqlesson.homework.checkpoints.Exercise` (answers computed when asked).
EXERCISES = {
    "phi": Exercise("the rotation angle of the end effector at the demo q [rad]", _demo_angle,
                    lambda: [(-_demo_angle(), "the sign: every joint turns about +z, so the angles add as they are, "
                                              "θ1 + θ2 + θ3"),
                             (_demo_angle() / 2, "that is half the angle: x's rotation is cos(φ/2) + k̂ sin(φ/2), "
                                                 "so φ is twice the half-angle you read")], angle=True),
    "rank_jt": Exercise("the rank of J_t (4×3) at the demo q", lambda: 2.0,
                        lambda: [(3.0, "J_t has 4 rows and 3 columns, but its real-part row and its z row are always "
                                       "zero: the end effector moves in the plane, 2 directions at most"),
                                 (4.0, "a 4×3 matrix has rank 3 at most, and two of J_t's rows are zero")]),
    "rank_jr": Exercise("the rank of J_r (4×3) at the demo q", lambda: 1.0,
                        lambda: [(3.0, "every joint turns about the same axis z: the three columns of J_r are equal"),
                                 (2.0, "all three columns of J_r are equal: one direction (the turn about z)")]),
    "remaining": Exercise("the fraction (1 − ητ)^100 of the initial error left after the 100 updates of the "
                          "linearised loop, η = 5, τ = 0.01", lambda: (1 - task.ETA * task.TAU) ** 100,
                          lambda: [(math.exp(-task.ETA * task.HORIZON),
                                    "that is e^(−ηT), the continuous-time loop's: the discrete loop multiplies the "
                                    "error by 1 − ητ per step"),
                                   ((1 - task.ETA * task.TAU) ** 101, "101 factors: the error at t = 1 s has had 100 "
                                                                      "updates")], percent=True),
}


#: Check one of notebook 04a's exercises (see :data:`EXERCISES`); show a one-row report.
check_exercise = number_exercise_checker(EXERCISES, "04a")


#: The modules that hold answers (dqlesson's reference runs and batch runs): absent in the grading kernel.
WITHHELD = ("dqlesson.homework.references", "dqlesson.control_batch", "dqlesson.explorations", "dqlesson.bench")

HOMEWORK = Homework(key="part2", notebook="04b_homework.ipynb", parts=PARTS, questions=questions,
                    answer=f"{__name__}:answer", judge=judge, variations=variations, withheld=WITHHELD)
