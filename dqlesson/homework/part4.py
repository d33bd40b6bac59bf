r"""Part 4's checks: the lesson's exercises (notebook 06a, lesson 8: QP control under joint limits, walls and
an entry sphere), checked on the spot with the course's one number checker
(:func:`dqlesson.homework.checkpoints.check_number_exercise`) against the lesson's three runs
(:func:`lesson_run`); and homework 06b (:data:`HOMEWORK`), the Denso VS050 with a 20 cm shaft under VFIs.

The homework's student notebook (``06b_homework.ipynb``) defines ``VS050RobotDH`` (``kinematics()``),
the gains ``eta``, ``damping``, ``eta_d`` (the student's choice), ``cube_constraints(robot, q, eta_d)``
and ``sphere_constraint(robot, q, eta_d)`` (each ``(W, w)``) and the runs' ``cube_history`` and
``sphere_history`` (1600 rows), and ``plot_run(kind, history)``, the figures. :func:`homework_answer` (in the student's kernel) calls the class and the
functions at the questions' postures and reads the histories; :func:`homework_judge` (in the grader)
judges the poses, the rows (matched to the task's in any order, the usual slip named), and each run by
the law at the student's own q with the declared gains, and the constraint at every sample, and each figure
against the curves of the history it was drawn from. The
notebook's ``check_*`` functions are these two through JSON: one verdict.

>>> check_exercise("qp_damping", 0.5, show_report=False), check_exercise("qp_damping", 0.25, show_report=False)
(True, False)
>>> sorted(homework_judge({"main": homework_answer({}, homework_questions(0))}).points.values())
[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ..lessons import part4 as task
from ..dq import DQ, E_, i_, k_, translation
from ..optimization import InfeasibleProblemError
from ..robotics import (ControlObjective, DQ_SerialManipulatorDH, batch_task, joint_limit_constraint,
                        link_end_translations, planar_robot_dh, qp_control_run, robot_kinematics, vec4)
from .checkpoints import Exercise, number_exercise_checker
from .fault import call, time_budget
from .figures import record_axes
from .law import Candidate, diagnose, fit_factor, law_gaps, unchanging
from .origin import dqlesson_origin, holds_a_run, refusal
from .report import FAILED, NOT_TESTED, PASSED, CheckReport, texts_apart
from .series import read_rows
from .spec import Homework, Verdict, rerun_rows
from .values import dq_coefficients, float_array

__all__ = ["SCENARIOS", "lesson_robot", "wall_planes", "lesson_run", "EXERCISES", "check_exercise",
           "CLASS_NAME", "PARTS", "vs050_table", "homework_questions", "homework_answer", "homework_judge",
           "homework_variations", "robot_report", "constraint_report", "run_report", "WITHHELD", "HOMEWORK", "check_vs050_robot",
           "check_cube_constraints", "check_sphere_constraint", "check_run", "check_figures", "figures_report", "PLOT_NAME"]

#: The lesson's three runs.
SCENARIOS = ("joint_limits", "walls", "entry_sphere")


def _point(xyz):
    return DQ([0.0, *xyz])


def wall_planes(walls=task.WALLS):
    """Walls given as ``((normal xyz, offset d), …)`` (default the lesson's two, top then bottom,
    :data:`dqlesson.lessons.part4.WALLS`) as the DQs n + E_ d."""
    return tuple(_point(normal) + E_ * offset for normal, offset in walls)


def lesson_robot(scenario):
    """The 7-DoF planar arm; for ``"entry_sphere"`` with the 2 m shaft as its effector."""
    robot = planar_robot_dh(list(task.LENGTHS))
    if scenario == "entry_sphere":
        robot.set_effector(1 + 0.5 * E_ * (task.SHAFT_LENGTH * i_))
    return robot


@functools.lru_cache(maxsize=8)
def lesson_run(scenario, constraint_eta=None):
    """The lesson's run ``scenario`` (one of :data:`SCENARIOS`) by :func:`dqlesson.robotics.qp_control_run`.

    ``constraint_eta`` replaces the constraints' gain (η_JL for the joint limits, η_d otherwise; None: the
    lesson's 1); the controller's own η is the lesson's.
    The same call the notebook makes; kept (cached) for the exercises' answers.

    Returns
    -------
    (robot, QPRun)
    """
    if scenario not in SCENARIOS:
        raise ValueError(f"scenario {scenario!r}: one of {SCENARIOS}")
    from .. import constraints            # here: the homework's grading kernel withholds it (WITHHELD)
    robot = lesson_robot(scenario)
    common = dict(gain=task.ETA, damping=task.DAMPING, tau=task.TAU, horizon=task.HORIZON)
    if scenario == "joint_limits":
        limit = np.full(task.DOF, task.JOINT_LIMIT)
        eta_jl = task.ETA_JL if constraint_eta is None else constraint_eta
        run = qp_control_run(robot, np.full(task.DOF, task.JOINT_LIMITS_START), vec4(_point(task.JOINT_LIMITS_TARGET)),
                             constraints=lambda q: joint_limit_constraint(q, -limit, limit, eta_jl), **common)
    elif scenario == "walls":
        planes, eta_d = wall_planes(), task.ETA_D if constraint_eta is None else constraint_eta
        run = qp_control_run(robot, np.full(task.DOF, task.WALLS_START), vec4(_point(task.WALLS_TARGET)),
                             constraints=lambda q: constraints.joint_plane_constraint(robot, q, planes, eta_d), **common)
    else:
        p, eta_d = _point(task.INCISION), task.ETA_D if constraint_eta is None else constraint_eta
        run = qp_control_run(robot, np.full(task.DOF, task.SPHERE_START), vec4(_point(task.SPHERE_TARGET)),
                             constraints=lambda q: constraints.entry_sphere_constraint(robot, q, p, task.D_SAFE, eta_d),
                             **common)
    return robot, run


def _final_y(scenario, constraint_eta=None):
    robot, run = lesson_run(scenario, constraint_eta)
    return float(translation(robot.fkm(run.q_final)).vec3()[1])


# ---------------------------------------------------------------------- the lesson's exercises (notebook 06a)
#: The QP damping d of the first exercise (DQ_ClassicQPController.set_damping(d)).
EXERCISE_QP_DAMPING = 0.25
#: η_d of the walls run in the "what η_d changes" exercise [1/s].
EXERCISE_ETA_D = 0.5

#: name -> its :class:`~dqlesson.homework.checkpoints.Exercise` (answers computed when asked).
EXERCISES = {
    "qp_damping": Exercise(f"the pseudo-inverse's λ that gives the QP's u with set_damping({EXERCISE_QP_DAMPING:g})",
                   lambda: math.sqrt(EXERCISE_QP_DAMPING),
                   lambda: [(EXERCISE_QP_DAMPING, "that is d itself: the QP's H is JᵀJ + d I, so d plays λ², and "
                                                  "λ = √d"),
                            (EXERCISE_QP_DAMPING ** 2, "that squares d once more: d is already λ²")]),
    "max_q_limits": Exercise("max|q| over the joint-limit run",
                     lambda: float(np.abs(lesson_run("joint_limits")[1].q).max()),
                     lambda: [(task.JOINT_LIMIT, "that is the limit π/8 itself: the row u ≤ η_JL (q⁺ − q) lets "
                                                  "the gap to the limit shrink by the factor (1 − η_JL τ) per step, "
                                                  "so it never closes")]),
    "top_normal_y": Exercise("the ĵ coefficient of the top wall's normal (the wall y = 2 above the arm)",
                     lambda: float(wall_planes()[0].vec8()[2]),
                     lambda: [(1.0, "that normal points up, away from the arm: every distance on the arm's side would "
                                    "be negative, and q(0) would already break the rows")]),
    "walls_stop_y": Exercise("y of the effector at t = 4 s under the walls y = ±2 [m]", lambda: _final_y("walls"),
                     lambda: [(2.0, "that is the wall itself: the VFI lets the distance shrink at most by the factor "
                                    "(1 − η_d τ) per step, so it never reaches 0"),
                              (task.WALLS_TARGET[1], "that is t_d: the top wall is in the way")]),
    "walls_active_rows": Exercise("how many of the 14 rows are active at the last step",
                          lambda: float(lesson_run("walls")[1].active(-1).size),
                          lambda: [(14.0, "a row is active only where w − W u = 0, where its bound holds the arm "
                                          "back"),
                                   (7.0, "not every link end's top row: only the one at its bound"),
                                   (2.0, "the bottom wall holds nothing back at the end: the arm is far above it")]),
    "walls_stop_y_slow": Exercise(f"y of the effector at t = 4 s with η_d = {EXERCISE_ETA_D:g} [m]",
                          lambda: _final_y("walls", EXERCISE_ETA_D),
                          lambda: [(_final_y("walls"), "that is η_d = 1's run: a smaller η_d lets the distance "
                                                       "shrink more slowly"),
                                   (2.0, "that is the wall itself: the distance never reaches 0")]),
    "sphere_D_safe": Exercise("D_safe, the bound of the entry sphere's squared distance [m²]",
                      lambda: task.D_SAFE ** 2,
                      lambda: [(task.D_SAFE, "that is d_safe: the row compares squared distances, D_safe = d_safe²")]),
}


#: Check one of notebook 06a's exercises (see :data:`EXERCISES`); show a one-row report.
check_exercise = number_exercise_checker(EXERCISES, "06a")


# ====================================================================== homework 06b: the VS050 under VFIs
# The student's notebook (06b_homework.ipynb) defines, by these names:
#: the robot class, the gains the student chose, the two constraint functions and the two runs' joint values.
CLASS_NAME = "VS050RobotDH"
GAIN_NAMES = ("eta", "damping", "eta_d")
FUNCTION_NAMES = {"cube_constraints": "cube", "sphere_constraint": "sphere"}
HISTORY_NAMES = {"cube": "cube_history", "sphere": "sphere_history"}
#: The student's figure: ``plot_run(kind, history)`` draws one run's task error and distances.
PLOT_NAME = "plot_run"
#: A figure's record keeps at most this many axes, lines per axes and points per line (a bounded answer).
MAX_AXES, MAX_LINES = 12, 12
#: Points per part of the class grader.
PARTS = {"robot": 2.0, "cube_constraints": 1.5, "sphere_constraint": 1.5, "cube_run": 2.0, "sphere_run": 2.0,
         "figures": 1.0}
#: Poses, rows and steps match when they differ by at most this share of their size (plus ABSOLUTE).
RELATIVE, ABSOLUTE = 1e-6, 1e-9
#: The law judges these steps of each held target (the first ones, the last) and DRAWN more drawn with the seed.
LAW_FIRST, DRAWN = 3, 3
#: A step follows the law within this share of its size (a QP solved by another solver is ~1e-8 off).
LAW_RTOL = 1e-4
#: How far [m] the tip may be outside a face, or the shaft's line beyond the sphere, at a stored sample.
CONSTRAINT_SLACK = 1e-6
TARGETS = {"cube": task.CUBE_TARGETS, "sphere": task.SPHERE_TARGETS}
CONSTRAINT_ROWS = {"cube": 6, "sphere": 1}
STEPS = len(task.CUBE_TARGETS) * task.HOLD_STEPS
FACES = ("x = 0.425 (normal +î)", "x = 0.475 (normal −î)", "y = −0.025 (normal +ĵ)", "y = 0.025 (normal −ĵ)",
         "z = 0.055 (normal +k̂)", "z = 0.105 (normal −k̂)")


def vs050_table():
    """The VS050's DH table (5, 6): the rows θ, d, a, α of :data:`dqlesson.lessons.part4.VS050_DH` and the
    joint types (0, revolute) — the table the task gives; the judge's robot is built from it."""
    return np.vstack([np.array(task.VS050_DH, dtype=float), np.zeros(6)])


def _task_robot(effector=True):
    """A DQ_SerialManipulatorDH of the task's table (the shaft as effector): what the constraint functions are
    called with, so that a mistake in the student's class does not cost twice."""
    robot = DQ_SerialManipulatorDH(vs050_table())
    if effector:
        robot.set_effector(1 + 0.5 * E_ * (task.VS050_SHAFT * k_))
    return robot


def homework_questions(secret=0):
    """What the check asks, drawn from ``secret``: three postures for the class and the constraint functions
    (near q(0), where the tip is near the cube and the shaft near the sphere) and two η_d (1 and a drawn one).

    >>> q = homework_questions(1)
    >>> len(q["postures"]), q["eta_ds"][0], q == homework_questions(1)
    (3, 1.0, True)
    """
    rng = np.random.default_rng([int(secret), 4])
    start = np.array(task.VS050_START)
    postures = [start + rng.uniform(-0.15, 0.15, 6) for _ in range(3)]
    return {"seed": int(secret), "postures": [np.round(p, 6).tolist() for p in postures],
            "eta_ds": [1.0, round(float(rng.uniform(1.5, 4.0)), 4)]}


# ---------------------------------------------------------------------- answering (in the student's kernel)
def _own(value, what, instead):
    """A refusal when ``value`` is dqlesson's own code (by origin), else None."""
    origin = dqlesson_origin(value)
    return refusal(what, origin, instead) if origin else None


def _matrix(value, name):
    """``value`` as a float array (listed), or a problem."""
    array, problem = float_array(value)
    return ({"problem": f"{name} {problem}"} if array is None else
            {"value": array.tolist(), "shape": list(array.shape)})


#: What a skeleton's ``raise NotImplementedError`` stands for: not answered yet (no points, never a failure).
_SKELETON = "not written yet"


def _student_robot(cls):
    """The robot of the student's class, ``(robot or None, problem or None)``."""
    if cls is None:
        return None, None
    refused = _own(cls, CLASS_NAME, "write the class with the task's DH table")
    if refused:
        return None, refused
    kinematics = getattr(cls, "kinematics", None)
    if not callable(kinematics):
        return None, (f"{CLASS_NAME} has no kinematics(): write a static method kinematics() that returns the "
                      "DQ_SerialManipulatorDH")
    ok, robot = call(kinematics)
    if not ok and robot.startswith("raised NotImplementedError"):
        return None, _SKELETON
    return (robot, None) if ok else (None, f"{CLASS_NAME}.kinematics() {robot}")


def _answer_robot(cls, robot, problem, postures):
    if cls is None or problem == _SKELETON:
        return {"found": False}
    if problem:
        return {"found": True, "problem": problem, "own": "dqlesson's own code" in problem}
    poses = []
    for q in postures:
        ok, x = call(getattr(robot, "fkm", None) or (lambda q: None), q)
        if not ok:
            return {"found": True, "problem": f"robot.fkm({np.round(q, 3).tolist()}) {x}"}
        coefficients, problem = dq_coefficients(x)
        if coefficients is None:
            return {"found": True, "problem": f"robot.fkm(q) returned {type(x).__name__}"
                                              f"{': ' + problem if problem else ''}, not a dual quaternion"}
        poses.append(np.asarray(coefficients, float).tolist())
    return {"found": True, "poses": poses}


def _rows_at(function, name, robot, postures, eta_ds):
    """The function's (W, w) at every posture and η_d with ``robot``, or a problem."""
    rows = []
    for q in postures:
        for eta_d in eta_ds:
            ok, returned = call(function, robot, np.array(q), eta_d)
            if not ok and returned.startswith("raised NotImplementedError"):
                return {"problem": _SKELETON}
            if not ok:
                return {"problem": f"{name}(robot, q, eta_d={eta_d:g}) {returned}"}
            if not isinstance(returned, (tuple, list)) or len(returned) != 2:
                return {"problem": f"{name} returned {type(returned).__name__}, not the pair (W, w)"}
            rows.append({"q": q, "eta_d": eta_d, "W": _matrix(returned[0], "W"), "w": _matrix(returned[1], "w")})
    return {"rows": rows}


def _unusable(function, name, instead, arguments):
    """The answer for a student's function that cannot be called — not defined, dqlesson's own (by origin), not a
    function — or None when it can."""
    if function is None:
        return {"found": False}
    refused = _own(function, name, instead)
    if refused:
        return {"found": True, "problem": refused, "own": True}
    if not callable(function):
        return {"found": True, "problem": f"{name} is not a function: define {name}({arguments})"}
    return None


def _answer_function(function, name, postures, eta_ds, own_robot=None):
    """The function's rows with the task's robot and, when the class gives one, with the student's robot (a
    function written on DQ Robotics' wheel may take only the wheel's robot)."""
    unusable = _unusable(function, name, "write the rows yourself with DQ_Kinematics and DQ_Geometry", "robot, q, eta_d")
    if unusable:
        return unusable
    found = {"found": True, **_rows_at(function, name, _task_robot(), postures, eta_ds)}
    if found.get("problem") == _SKELETON:
        return {"found": False}
    if own_robot is not None:
        own = _rows_at(function, name, own_robot, postures, eta_ds)
        found["own_robot"] = own
        if "problem" in found and "rows" in own:
            found = {"found": True, "rows": own["rows"], "with_own_robot": True}
    return found


def _answer_history(value, name):
    if value is None:
        return {"found": False}
    refused = _own(value, name, "store the q of your own loop")
    if refused is None and holds_a_run(value):
        refused = (f"{name} holds the q of dqlesson's own run (qp_control_run): store the q of your own loop "
                   "(your controller, your rows)")
    if refused:
        return {"found": True, "problem": refused, "own": True}
    read = read_rows(value, 6, name=name, empty=": the loop stored no q")
    if read.problem:
        return {"found": True, "problem": read.problem}
    if len(read.rows) > 2 * STEPS:
        return {"found": True, "problem": f"{name} has {len(read.rows)} rows; the four targets of 4 s make "
                                          f"{STEPS} steps"}
    return {"found": True, "rows": read.rows.tolist(), "aliased": read.aliased, "dtype": str(read.dtype)}


def _answer_figures(function, histories):
    """What ``plot_run`` draws for each run whose history is there, per axes (the y-data of its lines)."""
    unusable = _unusable(function, PLOT_NAME, "draw the figures yourself with matplotlib", "kind, history")
    if unusable:
        return unusable
    found = {"found": True}
    for kind, name in HISTORY_NAMES.items():
        if histories.get(kind) is None:
            continue
        drawn = record_axes(function, (kind, histories[kind]), PLOT_NAME, f"{PLOT_NAME}({kind!r}, {name})")
        if "raised NotImplementedError" in drawn.get("problem", ""):
            return {"found": False}
        if "axes" in drawn:
            drawn["axes"] = [dict(ax, lines=[line[:2 * STEPS + 2] for line in ax["lines"][:MAX_LINES]])
                             for ax in drawn["axes"][:MAX_AXES]]
        found[kind] = drawn
    return found


def homework_answer(namespace, questions):
    """The homework's answers in ``namespace`` as plain data (runs in the student's kernel; never raises)."""
    data = {"missing": [name for name in (CLASS_NAME, *GAIN_NAMES, *FUNCTION_NAMES, *HISTORY_NAMES.values(),
                                          PLOT_NAME) if name not in namespace]}
    with time_budget():
        cls = namespace.get(CLASS_NAME)
        robot, problem = _student_robot(cls)
        data["robot"] = _answer_robot(cls, robot, problem, questions["postures"])
        for name, kind in FUNCTION_NAMES.items():
            data[kind] = _answer_function(namespace.get(name), name, questions["postures"], questions["eta_ds"], robot)
        gains = {}
        for name in GAIN_NAMES:
            value, _ = float_array(namespace.get(name)) if namespace.get(name) is not None else (None, None)
            gains[name] = float(value) if value is not None and value.size == 1 else None
        data["gains"] = gains
        for kind, name in HISTORY_NAMES.items():
            ok, read = call(_answer_history, namespace.get(name), name)
            data[f"{kind}_run"] = read if ok else {"found": True, "problem": f"{name} could not be read: it {read}"}
        if "variation" not in questions:          # a re-run judges the runs; the figures are judged once
            data["figures"] = _answer_figures(namespace.get(PLOT_NAME),
                                              {kind: namespace.get(name) for kind, name in HISTORY_NAMES.items()})
    return data


# ---------------------------------------------------------------------- judging (in the grader)
def _close(a, b, relative=RELATIVE):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    scale = max(float(np.max(np.abs(b), initial=0.0)), 1.0)
    return bool(np.all(np.abs(a - b) <= relative * scale + ABSOLUTE))


def _same_pose(a, b):
    """Equal poses: a unit dual quaternion and its negative are the same pose."""
    return _close(a, b) or _close(-np.asarray(a, float), b)


def _robot_variants():
    """(robot, the mistake it shows) of the usual slips in the class."""
    table = vs050_table()
    found = [(_task_robot(effector=False), "the pose is the flange's: set the shaft as the effector, "
                                           "robot.set_effector(1 + 0.5*E_*(0.2*k_)) (20 cm along the last z axis)")]
    for effector, words in ((1 + 0.5 * E_ * (task.VS050_SHAFT * i_), "the shaft runs along î; it runs along the last "
                                                                     "joint's z axis, 1 + 0.5*E_*(0.2*k_)"),
                            (1 + E_ * (task.VS050_SHAFT * k_), "the effector 1 + ε(0.2k̂) moves 40 cm: the ½ is "
                                                               "missing, 1 + 0.5*E_*(0.2*k_)"),
                            (1 + 0.5 * E_ * (20 * k_), "the shaft is 20 m long: 20 cm is 0.2 m")):
        robot = DQ_SerialManipulatorDH(table)
        robot.set_effector(effector)
        found.append((robot, words))
    degrees = table.copy()
    degrees[[0, 3]] = np.degrees(degrees[[0, 3]])
    robot = DQ_SerialManipulatorDH(degrees)
    robot.set_effector(1 + 0.5 * E_ * (task.VS050_SHAFT * k_))
    found.append((robot, "θ and α of the table are in degrees: DH angles are radians (−π, π/2, …)"))
    modified = table.copy()
    modified[[1, 2]] = modified[[2, 1]]
    robot = DQ_SerialManipulatorDH(modified)
    robot.set_effector(1 + 0.5 * E_ * (task.VS050_SHAFT * k_))
    found.append((robot, "the d and a rows are swapped: the rows are θ, d, a, α (d = 0.345 m is the first joint's "
                         "offset along z)"))
    return found


def _unread(report, part, data, what):
    """Add the row of an answer not given ("not answered yet: <what>") or not read (its problem); True then."""
    if not data.get("found"):
        report.add(part, NOT_TESTED, f"not answered yet: {what}")
    elif "problem" in data:
        report.add(part, FAILED, data["problem"])
    return not data.get("found") or "problem" in data


def robot_report(data, questions):
    """The report on the class: its poses at the questions' postures against the task's robot."""
    report = CheckReport(f"Checking {CLASS_NAME}")
    if _unread(report, "fkm", data, f"define the class {CLASS_NAME} with kinematics()"):
        return report
    right = _task_robot()
    for q, pose in zip(questions["postures"], data["poses"]):
        expected = right.fkm(q).vec8()
        if _same_pose(pose, expected):
            continue
        cause = next((words for robot, words in _robot_variants() if _same_pose(pose, robot.fkm(q).vec8())), None)
        mine, theirs = texts_apart(np.round(pose, 12), np.round(expected, 12))
        report.add("fkm", FAILED, f"at q = {np.round(q, 3).tolist()}: " +
                   (cause if cause else f"fkm(q) = {mine}, the task's robot gives {theirs}"))
        return report
    report.add("fkm", PASSED, f"the poses at {len(data['poses'])} postures are the task's (with the 20 cm shaft)")
    return report


def _reference_rows(kind, robot, q, eta_d):
    from . import references  # here: withheld from the grading kernel (WITHHELD)
    return (references.cube_constraints if kind == "cube" else references.sphere_constraint)(robot, q, eta_d)


def _row_variants(kind, q, eta_d, W, w):
    """(W', w', mistake) rows a usual slip gives instead of the reference rows (W, w)."""
    found = [(-W, -w, "the normal points outward: each face's normal must point into the cube (toward the "
                      "tip), so that the distance d is ≥ 0 inside" if kind == "cube" else
              "this is the restricted-zone form −J u ≤ η_d (D − D_safe): it keeps the shaft out of the sphere; "
              "the entry sphere is a safe zone, J_lp u ≤ η_d (D_safe − D)"),
             (-W, w, "the row is J_d u ≤ η_d d, the safe-zone sign: staying on a face's inner side is a restricted "
                     "zone, −J_d u ≤ η_d d" if kind == "cube" else
              "W has the wrong sign: the safe zone's row is J_lp u ≤ η_d (D_safe − D)"),
             (W, -w, "w has the wrong sign: w = η_d d (d ≥ 0 inside the cube)" if kind == "cube" else
              "w has the wrong sign: w = η_d (D_safe − D)")]
    if eta_d != 1.0:
        found.append((W, w / eta_d, f"w is not multiplied by η_d (here η_d = {eta_d:g}): w = η_d d" if kind == "cube"
                      else f"w is not multiplied by η_d (here η_d = {eta_d:g}): w = η_d (D_safe − D)"))
    if kind == "cube":
        flange = _task_robot(effector=False)
        Wf, wf = _reference_rows("cube", flange, q, eta_d)
        found.append((Wf, wf, "the rows are the flange's (raw_fkm, or a robot without the shaft), not the tool tip's: "
                              "use robot.fkm(q) and robot.pose_jacobian(q), which hold the effector"))
    else:
        from . import references  # here: withheld from the grading kernel (WITHHELD)
        robot, r = _task_robot(), task.SPHERE_RADIUS
        D = r * r - w[0] / eta_d                     # the squared distance, from the task's own row
        found += [(W, np.array([eta_d * (r - math.sqrt(D))]), "w uses distances, not squared distances: with J_lp "
                                                               "(the squared distance's Jacobian) w = η_d (D_safe − D), "
                                                               "D_safe = d_safe²"),
                  (W, np.array([eta_d * (r - D)]), "w = η_d (d_safe − D) mixes a radius with a squared distance: "
                                                   "D_safe = d_safe² = 2.5e-05 m²"),
                  (*references.sphere_constraint(robot, q, eta_d, direction=i_),
                   "the shaft's line runs along î: it runs along the effector's k̂, DQ_Kinematics.line_jacobian(J, x, k_)")]
        t, Jt = (a[0, -1] for a in link_end_translations(robot, q))          # the tip (the effector's end)
        gap = t[1:] - np.array(task.SPHERE_CENTRE)
        found.append((2 * gap @ Jt[1:], np.array([eta_d * (r * r - gap @ gap)]),
                      "this bounds the tip's distance to the centre (a point-to-point VFI): the entry sphere bounds "
                      "the shaft's line, DQ_Kinematics.line_to_point_distance_jacobian"))
    return found


def constraint_report(kind, data):
    """The report on ``cube_constraints`` or ``sphere_constraint``: its rows against the task's, in any order."""
    name = next(n for n, k in FUNCTION_NAMES.items() if k == kind)
    report = CheckReport(f"Checking {name}")
    if _unread(report, "rows", data, f"define {name}(robot, q, eta_d) returning (W, w)"):
        return report
    found = _rows_problem(kind, data["rows"])
    own = data.get("own_robot", {}).get("rows")
    if found is not None and own is not None and not data.get("with_own_robot") and _rows_problem(kind, own) is None:
        found = None                   # right with the student's own robot (code on DQ Robotics' wheel)
    if found is not None:
        report.add("rows", FAILED, found + (" (with your VS050RobotDH: dqlesson's robot made your function raise)"
                                            if data.get("with_own_robot") else ""))
        return report
    report.add("rows", PASSED, f"the rows at {len(data['rows'])} (q, η_d) are the task's"
                               + (" (any order)" if kind == "cube" else ""))
    return report


def _rows_problem(kind, rows):
    """What is wrong with the rows a constraint function gave (the first problem), or None."""
    robot, p = _task_robot(), CONSTRAINT_ROWS[kind]
    for entry in rows:
        q, eta_d = np.array(entry["q"]), entry["eta_d"]
        where = f"at q = {np.round(q, 3).tolist()}, η_d = {eta_d:g}"
        for part in ("W", "w"):
            if "problem" in entry[part]:
                return f"{where}: {entry[part]['problem']}"
        W, w = np.array(entry["W"]["value"], dtype=float), np.array(entry["w"]["value"], dtype=float)
        if W.ndim == 1 and p == 1:
            W = W.reshape(1, -1)
        w = w.reshape(-1)
        if W.ndim != 2 or W.shape[1] != 6:
            return (f"{where}: W has shape {W.shape}; each row needs one entry per joint, (p, 6) — pad a Jacobian "
                    "of fewer columns with zeros")
        if len(w) != len(W):
            return f"{where}: W has {len(W)} rows and w {len(w)} entries: one w per row"
        W_ref, w_ref = _reference_rows(kind, robot, q, eta_d)
        mine = list(zip(W, w))
        unmatched = [i for i in range(p) if not any(_close(Wj, W_ref[i]) and _close(wj, w_ref[i]) for Wj, wj in mine)]
        if not unmatched and len(W) == p:
            continue
        if not unmatched:
            return (f"{where}: {len(W)} rows, {p} expected — every row of the task is there, and more: one row per "
                    "face" if kind == "cube" else f"{where}: {len(W)} rows; the entry sphere is one row")
        for W_v, w_v, words in _row_variants(kind, q, eta_d, W_ref, w_ref):
            W_v = np.atleast_2d(W_v)
            hit = [i for i in unmatched if any(_close(Wj, W_v[i]) and _close(wj, w_v[i]) for Wj, wj in mine)]
            if hit:
                faces = "every face" if len(hit) == len(FACES) else "face " + ", ".join(FACES[i] for i in hit)
                return f"{where}: {words}" + (f" ({faces})" if kind == "cube" else "")
        if kind == "cube" and len(W) < p:
            return (f"{where}: {len(W)} rows; one per face, six: the face(s) "
                    f"{', '.join(FACES[i] for i in unmatched)} missing or wrong")
        return (f"{where}: {len(unmatched)} of the {p} rows match no row of the task"
                + (f" (the face {FACES[unmatched[0]]}, first)" if kind == "cube" else "")
                + f": W row {np.round(W_ref[unmatched[0]], 5).tolist()}, w = {w_ref[unmatched[0]]:.6g}")
    return None


def _checked_steps(steps, seed):
    """The steps the law judges: per held target its first LAW_FIRST and its last, DRAWN drawn with ``seed``."""
    rng = np.random.default_rng([int(seed), 5])
    found = set()
    for j in range(len(task.CUBE_TARGETS)):
        start, end = j * task.HOLD_STEPS, min((j + 1) * task.HOLD_STEPS, steps)
        if start >= steps:
            break
        found.update(range(start, min(start + LAW_FIRST, end)))
        found.add(end - 1)
        found.update(int(k) for k in rng.integers(start, end, size=DRAWN))
    return sorted(found)


def _law_step(kind, q, target, gains, *, eta_d=None, drop=None, tau=task.HOMEWORK_TAU, unconstrained=False):
    """τu of the task's law at ``q`` (the QP with the task's rows and the student's gains)."""
    from . import references  # here: withheld from the grading kernel (WITHHELD)
    robot = _task_robot()
    W, w = _reference_rows(kind, robot, q, gains["eta_d"] if eta_d is None else eta_d)
    if drop is not None:
        W, w = np.delete(W, drop, axis=0), np.delete(w, drop)
    if unconstrained:
        W, w = np.zeros((0, 6)), np.zeros(0)
    return tau * references.qp_step(robot, q, target, W, w, gains["eta"], gains["damping"])


def _step_cause(kind, rows, k, target_index, gains, step):
    """Why step k is not the law's ``step``, from the catalogue; None when no usual mistake explains it."""
    q, delta = rows[k], rows[k + 1] - rows[k]
    targets, target = TARGETS[kind], TARGETS[kind][target_index]
    law = lambda aim=target, **options: lambda: _law_step(kind, q, aim, gains, **options)
    factor, residual = fit_factor(delta[None], step[None])
    unconstrained = residual <= LAW_RTOL          # the step is c × the law's: no row is active here

    def eta_words(eta_factor):
        gain = f"the gain η = {eta_factor * gains['eta']:g}, not the η = {gains['eta']:g} you declared"
        if unconstrained and math.isclose(factor, eta_factor, rel_tol=1e-3):
            return (f"your step is {factor:.4g} × τu: τ = {factor * task.HOMEWORK_TAU:g} s where the task's "
                    f"τ is {task.HOMEWORK_TAU:g} s, or {gain}")
        return f"the steps follow {gain}: set_gain(eta) with the eta you declare"

    catalogue = [Candidate("target", law(other),
                           f"step {k} aims at target {j + 1}, {other}, where the task holds target {target_index + 1}: "
                           f"each target for {task.HOLD_TIME:g} s ({task.HOLD_STEPS} steps), in the task's order")
                 for j, other in enumerate(targets) if j != target_index]
    if gains["eta_d"] != 1.0:
        catalogue.append(Candidate("eta_d", law(eta_d=1.0), f"the rows use η_d = 1, not the η_d = "
                                                           f"{gains['eta_d']:g} you declared: pass eta_d to the rows"))
    catalogue.append(Candidate("no rows", law(unconstrained=True),
                               "the step is the QP's without constraints: set_inequality_constraint(W, w) at every step"))
    if kind == "cube":
        catalogue += [Candidate("face", law(drop=face), f"the face {FACES[face]} is missing from the rows: the tip must "
                                                        "stay on every face's side") for face in range(6)]
    catalogue += [Candidate("gain", lambda f=eta_factor: _law_step(kind, q, target, dict(gains, eta=f * gains["eta"])),
                            eta_words(eta_factor)) for eta_factor in (2.0, 0.5, 10.0, 0.1)]
    catalogue.append(Candidate("tau", step, lambda c: "each step is u, not τu: q ← q + τu"
                               if math.isclose(c, 1 / task.HOMEWORK_TAU, rel_tol=1e-3) else
                               f"your step is {c:.4g} × τu: τ = {task.HOMEWORK_TAU:g} s and the η you declared "
                               f"({gains['eta']:g}) must be the ones the loop uses", scaled=True))
    fits = lambda law_step: bool(law_gaps(rows, law_step[None], rtol=LAW_RTOL, delta=delta[None])[0] <= 1)
    found = diagnose(delta[None], catalogue, fits, errors=(InfeasibleProblemError, ValueError))
    return found.message if found else None


def _distances(kind, rows):
    """The tip (N, 3) at every row and what the task bounds there: the signed distances (N, 6) to the cube's
    faces (inward normals, ≥ 0 inside), or the shaft line's distance (N, 1) to the sphere's centre [m]."""
    x, J = robot_kinematics(_task_robot(), rows)
    tips = _tips(x, J)
    if kind == "cube":
        from . import references  # here: withheld from the grading kernel (WITHHELD)
        planes = np.array([pl.vec8() for pl in references.cube_planes()], dtype=float)
        return tips, tips @ planes[:, 1:4].T - planes[:, 4]
    from ..constraints import line_to_point_distance         # withheld in the grading kernel: the judge is outside it
    return tips, line_to_point_distance(_task_robot(), rows, DQ([0.0, *task.SPHERE_CENTRE]), k_)[:, None]


def _constraint_row(kind, rows):
    """(status, message) of the constraint at every stored sample."""
    tips, distances = _distances(kind, rows)
    if kind == "cube":
        bad = np.argwhere(distances < -CONSTRAINT_SLACK)
        if bad.size:
            k, face = bad[0]
            return FAILED, (f"at sample {k} (t = {k * task.HOMEWORK_TAU:.2f} s) the tip is at "
                            f"{np.round(tips[k], 4).tolist()}, {-distances[k, face] * 1000:.2f} mm outside the "
                            f"face {FACES[face]}")
        return PASSED, f"the tip stays in the cube at all {len(rows)} samples (closest to a face: " \
                       f"{distances.min() * 1000:.2f} mm)"
    d = distances[:, 0]
    r = task.SPHERE_RADIUS
    inside = np.nonzero(d <= r + CONSTRAINT_SLACK)[0]
    if not inside.size:
        return FAILED, (f"the shaft's line never enters the sphere: {d.min() * 1000:.2f} mm from its centre at best "
                        f"(radius {r * 1000:g} mm)")
    out = np.nonzero((d > max(d[0], r) + CONSTRAINT_SLACK) | ((np.arange(len(d)) > inside[0]) & (d > r + CONSTRAINT_SLACK)))[0]
    if out.size:
        k = int(out[0])
        return FAILED, (f"at sample {k} (t = {k * task.HOMEWORK_TAU:.2f} s) the shaft's line is "
                        f"{d[k] * 1000:.3f} mm from the sphere's centre, outside its {r * 1000:g} mm")
    entered = f" from sample {inside[0]} on (it starts {d[0] * 1000:.2f} mm away)" if inside[0] else ""
    return PASSED, (f"the shaft's line stays within {r * 1000:g} mm of the centre{entered}: at most "
                    f"{d[inside[0]:].max() * 1000:.3f} mm")


def _held(kind, k):
    """The index of the target held at step (or row) ``k``, an int or an array of them (the q after the last
    step still belongs to the last target)."""
    return np.minimum(np.asarray(k) // task.HOLD_STEPS, len(TARGETS[kind]) - 1)


def _tips(x, J):
    """The translations (N, 3) of poses x (N, 8) with their Jacobians J (N, 8, 6), in one batched pass."""
    return batch_task(ControlObjective.Translation, x, J)[0][:, 1:]


def run_report(kind, data, gains, seed=0, start=task.VS050_START):
    """The report on ``cube_history`` or ``sphere_history``: start, length, the law at the student's q at the
    checked steps (with the declared η, d and η_d), and the constraint at every sample. ``start`` is the
    given q(0) (a variation's other start)."""
    name = HISTORY_NAMES[kind]
    report = CheckReport(f"Checking the {'cube' if kind == 'cube' else 'entry-sphere'} run ({name})")
    parts = ("history", "start", "law", "constraint")
    if not data.get("found"):
        report.add_first(parts, NOT_TESTED, f"not answered yet: store the q of each step in {name}",
                         "needs the history")
        return report
    missing = [g for g in GAIN_NAMES if not isinstance(gains.get(g), float) or not math.isfinite(gains[g])]
    problem = data.get("problem") or (f"declare the gains you chose as numbers: {', '.join(missing)}"
                                      if missing else None)
    if problem is None and not (gains["eta"] > 0 and gains["damping"] >= 0 and gains["eta_d"] > 0):
        problem = f"the gains must be η > 0, d ≥ 0 and η_d > 0; got {gains}"
    if problem is None:
        rows = np.array(data["rows"], dtype=float)
        if not np.all(np.isfinite(rows)):
            problem = f"{name} holds numbers that are not finite (nan or inf): the run blew up"
    if problem:
        report.add_first(parts, FAILED, problem, "needs the history")
        return report
    length_ok = len(rows) in (STEPS, STEPS + 1)
    report.add("history", PASSED if length_ok else FAILED,
               f"{len(rows)} rows of 6 joint values" + ("" if length_ok else
               f": the {len(TARGETS[kind])} targets held {task.HOLD_TIME:g} s each are {STEPS} steps of "
               f"τ = {task.HOMEWORK_TAU:g} s (store q before each step; the q after the last one may be a row more)"))
    start = np.array(start, dtype=float)
    slack = 4 * float(np.finfo(np.float32).eps) * (1 + np.abs(start))
    if np.all(np.abs(rows[0] - start) <= slack):
        report.add("start", PASSED, "q(0) is the given q_init")
    elif np.allclose(rows[0], np.degrees(start), rtol=1e-6):
        report.add("start", FAILED, "q(0) is in degrees: store radians")
    else:
        mine, theirs = texts_apart(rows[0], start)
        report.add("start", FAILED, f"q(0) = {mine}, the task's start is {theirs}")
    frozen = unchanging(rows, lambda q: np.allclose(q, start), aliased=bool(data.get("aliased")))
    if frozen:
        report.add("law", FAILED, "every row is the same array, the last q: q += τu changes the array the list "
                                  "holds — store q.copy(), or write q = q + τu" if frozen == "aliased" else
                   "q never changes: τu is never added to q (q = q + τu), or u is 0 (gain set? target?)")
    elif len(rows) < 2:
        report.add("law", FAILED, "one row is no run: store q at every step")
    else:
        dtype = np.float32 if data.get("dtype") == "float32" else np.float64
        steps = len(rows) - 1
        try:
            for k in _checked_steps(min(steps, STEPS), seed):
                j = int(_held(kind, k))
                expected = _law_step(kind, rows[k], TARGETS[kind][j], gains)
                delta = rows[k + 1] - rows[k]
                if law_gaps(rows, expected[None], dtype, LAW_RTOL, delta=delta[None])[0] <= 1:
                    continue
                cause = _step_cause(kind, rows, k, j, gains, expected)
                mine, theirs = texts_apart(delta, expected)
                line = f"step {k} (t = {k * task.HOMEWORK_TAU:.2f} s) is {mine}, the law gives {theirs}"
                report.add("law", FAILED, f"{cause}. ({line})" if cause else
                           f"{line}: not τ times the QP's u at your q with your η = {gains['eta']:g}, "
                           f"d = {gains['damping']:g} and η_d = {gains['eta_d']:g}, and the task's rows")
                break
            else:
                report.add("law", PASSED, f"the {len(_checked_steps(min(steps, STEPS), seed))} steps checked follow "
                                          f"q ← q + τu, u the QP's at your q (η = {gains['eta']:g}, "
                                          f"d = {gains['damping']:g}, η_d = {gains['eta_d']:g})")
        except InfeasibleProblemError as error:
            report.add("law", FAILED, f"at your q the task's QP has no solution ({str(error)[:120]}): the run "
                                      "left the constraints")
    report.add("constraint", *_constraint_row(kind, rows))
    return report


#: A drawn line is a curve when every point is within this share of the curve's largest value (a figure is
#: read by eye; float32 rows and another order of the sums stay far inside it).
FIGURE_RTOL = 1e-4
#: The units a figure may draw lengths in: metres or millimetres.
FIGURE_SCALES = (1.0, 1e3)


def _draws(line, curve):
    """Whether a drawn line's y-data is ``curve`` (N,), in metres or millimetres, a sample per row (from row 0,
    or from row 1: the values after each step)."""
    y = np.asarray(line, dtype=float)
    n = len(curve)
    if not n - 1 <= len(y) <= n or not np.all(np.isfinite(y)):
        return False
    tolerance = FIGURE_RTOL * float(np.max(np.abs(curve))) + 1e-12
    return any(np.all(np.abs(y / scale - curve[o:o + len(y)]) <= tolerance)
               for scale in FIGURE_SCALES for o in range(n - len(y) + 1))


def _level(line, value):
    """Whether a drawn line is the constant ``value`` (a bound such as d_safe, in m or mm)."""
    y = np.asarray(line, dtype=float)
    return bool(np.all(np.isfinite(y))) and any(np.allclose(y / scale, value, rtol=1e-6, atol=0) for scale in FIGURE_SCALES)


def _axes_with(axes, curve):
    """The indices of the axes holding a line that draws ``curve``."""
    return [i for i, ax in enumerate(axes) if any(_draws(line, curve) for line in ax["lines"])]


def _error_missing(axes, kind, tips, error, targets):
    """Why no line is the task error ‖ỹ‖, from what the figure does draw."""
    name = HISTORY_NAMES[kind]
    mistakes = [(error ** 2, "a line is ‖ỹ‖², the squared norm: draw ‖ỹ‖ = ‖t − t_d‖ (np.linalg.norm)"),
                *((tips[:, j] - targets[:, j], "the error's x, y, z are drawn: draw its norm ‖ỹ‖ = ‖t − t_d‖, one line")
                  for j in range(3) if np.ptp(tips[:, j] - targets[:, j]) > 0),
                *((tips[:, j], "a line is the tip's position: the task error is ‖t − t_d‖, with the target held at "
                               "that step") for j in range(3) if np.ptp(tips[:, j]) > 0),
                (np.linalg.norm(tips - targets[:1], axis=1), "the error is measured to the first target throughout: "
                                                             "each step's error uses the target held then")]
    found = next((words for curve, words in mistakes if _axes_with(axes, curve)), None)
    return found or (f"no line is the task error ‖ỹ‖ = ‖t − t_d‖ at every row of {name} (the target held at each "
                     "step): compute it from robot.fkm(q), one value per row")


def _figure_row(kind, drawn, rows):
    """(status, message) of one run's figure, judged against the curves of the student's own history."""
    axes = drawn["axes"]
    call_text = f"{PLOT_NAME}({kind!r}, {HISTORY_NAMES[kind]})"
    if not axes:
        return FAILED, (f"{call_text} drew no line: draw the task error ‖ỹ‖ over time and, in subplots, "
                        + ("the tip's distance to each face" if kind == "cube" else "the line's distance to p2"))
    tips, distances = _distances(kind, rows)
    targets = np.array(TARGETS[kind], dtype=float)[_held(kind, np.arange(len(rows)))]
    error = np.linalg.norm(tips - targets, axis=1)
    with_error = _axes_with(axes, error)
    if not with_error:
        return FAILED, _error_missing(axes, kind, tips, error, targets)
    where = [_axes_with(axes, d) for d in distances.T]
    if kind == "cube":
        missing = [face for face, found in enumerate(where) if not found]
        if missing and all(_axes_with(axes, -distances[:, face]) for face in missing):
            return FAILED, ("the distances drawn are negative inside the cube: with inward normals d = ⟨t, n⟩ − d_π "
                            "is ≥ 0 inside (the normals point outward)")
        if missing:
            return FAILED, (f"the tip's distance to {len(missing)} of the six faces is not drawn "
                            f"({', '.join(FACES[face] for face in missing[:3])}{' …' if len(missing) > 3 else ''}): "
                            "one line per face, d = ⟨t, n⟩ − d_π")
        if not any(set(found) - set(with_error) for found in where):
            return FAILED, "the distances share the task error's axes: draw them in subplots of their own"
        return PASSED, f"the task error and the six faces' distances of your {len(rows)} rows, in subplots"
    r = task.SPHERE_RADIUS
    squared = _axes_with(axes, distances[:, 0] ** 2)
    if where[0] or squared:
        own, bound = (where[0], r) if where[0] else (squared, r * r)
        if not set(own) - set(with_error):
            return FAILED, "the distance shares the task error's axes: draw it in a subplot of its own"
        if not any(_level(line, bound) for i in own for line in axes[i]["lines"]):
            if any(_level(line, r) for i in own for line in axes[i]["lines"]):
                return FAILED, ("the squared distance D is drawn against the 5 mm line: draw d = √D against "
                                "d_safe, or D against D_safe = d_safe²")
            return FAILED, (f"the {r * 1000:g} mm line is missing beside the distance: plt.axhline(sphere_radius) "
                            "in its subplot" if where[0] else
                            "the squared distance D is drawn without D_safe = d_safe² beside it")
        return PASSED, f"the task error and the shaft line's distance to p2 with the {r * 1000:g} mm line, in subplots"
    centre = np.linalg.norm(tips - np.array(task.SPHERE_CENTRE), axis=1)
    if _axes_with(axes, centre):
        return FAILED, ("a line is the tip's distance to p2: the sphere bounds the shaft's line, "
                        "DQ_Geometry.point_to_line_squared_distance(p2, line), its square root")
    return FAILED, ("no line is the shaft line's distance to p2 at every row of sphere_history: "
                    "√DQ_Geometry.point_to_line_squared_distance(p2, line)")


def figures_report(data, runs):
    """The report on ``plot_run``: per run, what it drew for the student's own history (task error, distances,
    the bound), judged as a figure whatever the run's numbers are (a wrong run loses its own points)."""
    report = CheckReport(f"Checking the figures ({PLOT_NAME})")
    rows = [f"{kind} figure" for kind in HISTORY_NAMES]
    if not data or not data.get("found"):
        report.add_first(rows, NOT_TESTED, f"not answered yet: write {PLOT_NAME}(kind, history) and draw both runs",
                         "needs plot_run")
        return report
    if "problem" in data:
        report.add_first(rows, FAILED, data["problem"], "needs plot_run")
        return report
    for kind, name in HISTORY_NAMES.items():
        run, drawn = runs.get(f"{kind}_run", {}), data.get(kind)
        if not run.get("rows") or drawn is None:
            report.add(f"{kind} figure", NOT_TESTED, f"needs {name}: the figure is drawn from the run")
        elif "problem" in drawn:
            report.add(f"{kind} figure", FAILED, drawn["problem"])
        else:
            report.add(f"{kind} figure", *_figure_row(kind, drawn, np.array(run["rows"], dtype=float)))
    return report


def homework_variations(secret=0):
    """One re-run of the notebook with another start drawn from ``secret``: each joint of ``q_init`` moved by
    up to 0.01 rad, the tip still 5 mm or more inside the cube.

    >>> homework_variations(1) == homework_variations(1), len(homework_variations(1)[0]["given"]["q_init"])
    (True, 6)
    """
    rng = np.random.default_rng([int(secret), 6])
    centre = np.array(task.CUBE_CENTRE)
    for _ in range(100):
        q = np.array(task.VS050_START) + rng.uniform(-0.01, 0.01, 6)
        tip = _tips(*robot_kinematics(_task_robot(), q[None]))[0]
        if np.all(np.abs(tip - centre) <= task.CUBE_HALF - 0.005):
            break
    return [{"given": {"q_init": np.round(q, 6).tolist()}}]


def _rerun_rows(reports, answers, seed):
    """Each passed run must pass again in each re-run from another q_init (a row ``re-run``): a history
    computed by the student's loop starts there; a pasted one does not."""

    def rerun(kind, variation, again):
        history = again[f"{kind}_run"]
        report = run_report(kind, history, again["gains"], seed, start=variation["given"]["q_init"])
        return report.problem, history.get("rows") == answers["main"][f"{kind}_run"].get("rows")

    words = ("re-run from another q_init: your loop started there and followed the law",
             "re-run from another q_init, the history stayed the same: compute it with your loop from q_init, not "
             "typed or pasted numbers",
             "re-run from another q_init, your run did not follow it: start from the given q_init, not its numbers")
    rerun_rows(list(zip(reports[3:], HISTORY_NAMES)), answers, homework_variations(seed), rerun, lambda *_: words)


def homework_judge(answers, questions=None):
    """The verdict on :func:`homework_answer`'s answers (runs in the grader): :data:`PARTS`' points; a run's points
    need its ``re-run`` rows (each variation's) to pass too."""
    data = answers["main"] if isinstance(answers, dict) and "main" in answers else answers
    questions = homework_questions(questions or 0) if not isinstance(questions, dict) else questions
    seed = int(questions.get("seed", 0))
    reports = [robot_report(data["robot"], questions), constraint_report("cube", data["cube"]),
               constraint_report("sphere", data["sphere"]),
               run_report("cube", data["cube_run"], data["gains"], seed),
               run_report("sphere", data["sphere_run"], data["gains"], seed),
               figures_report(data.get("figures"), data)]
    if isinstance(answers, dict) and "main" in answers:
        _rerun_rows(reports, answers, seed)
    points = {part: PARTS[part] * report.passed for part, report in zip(PARTS, reports)}
    review = [f"{what} is dqlesson's own code" for what, entry in
              ((CLASS_NAME, data["robot"]), *((n, data[k]) for n, k in FUNCTION_NAMES.items()),
               (PLOT_NAME, data.get("figures") or {}),
               *((n, data[f"{k}_run"]) for k, n in HISTORY_NAMES.items())) if entry.get("own")]
    return Verdict(points=points, reports=reports, missing=list(data.get("missing", [])), review=review)


#: Modules absent from the grading kernel: the reference answers and the package's VFI builders (the rows are
#: the student's work), and what holds whole runs.
WITHHELD = ("dqlesson.homework.references", "dqlesson.constraints", "dqlesson.control_batch", "dqlesson.explorations",
            "dqlesson.bench")


def _homework():
    return Homework(key="part4", notebook="06b_homework.ipynb", parts=PARTS, questions=homework_questions,
                    answer="dqlesson.homework.part4:homework_answer", judge=homework_judge,
                    variations=homework_variations, withheld=WITHHELD)


HOMEWORK = _homework()


def check_vs050_robot(cls, *, show_report=True):
    """Check the class ``VS050RobotDH`` (its ``kinematics()``, the poses at drawn q): show the report, return
    True or False."""
    return HOMEWORK.check_part({CLASS_NAME: cls}, 0, show_report)


def check_cube_constraints(function, cls=None, *, show_report=True):
    """Check ``cube_constraints(robot, q, eta_d) -> (W, w)`` against the task's six rows (any order).

    ``cls`` (your ``VS050RobotDH``) lets a function written on DQ Robotics' wheel, which takes only the
    wheel's robot, be called with your robot; the grader passes it too.
    """
    return HOMEWORK.check_part({"cube_constraints": function, CLASS_NAME: cls}, 1, show_report)


def check_sphere_constraint(function, cls=None, *, show_report=True):
    """Check ``sphere_constraint(robot, q, eta_d) -> (W, w)`` against the task's row (``cls`` as for
    :func:`check_cube_constraints`)."""
    return HOMEWORK.check_part({"sphere_constraint": function, CLASS_NAME: cls}, 2, show_report)


def check_figures(plot_run, cube_history, sphere_history, *, show_report=True):
    """Check ``plot_run(kind, history)``: it is called on each history on a figure of the check's own, and what it
    draws is judged against the task error and the distances of that very history (in m or mm, from row 0 or 1).
    With ``show_report``, the report is shown and ``plot_run`` called once more on each history, for the notebook
    to show the figures.

    Returns
    -------
    bool
    """
    histories = dict(zip(HISTORY_NAMES, (cube_history, sphere_history)))
    namespace = {PLOT_NAME: plot_run, **{HISTORY_NAMES[kind]: history for kind, history in histories.items()}}
    passed = HOMEWORK.check_part(namespace, 5, show_report)
    if show_report and callable(plot_run):
        for kind, history in histories.items():       # the check drew on figures of its own: now the notebook's
            if history is not None:
                call(plot_run, kind, history)
    return passed


def check_run(kind, history, eta, damping, eta_d, *, show_report=True):
    """Check a run's stored joint values by the law at your own q, with the gains you chose.

    Parameters
    ----------
    kind : {"cube", "sphere"}
    history : array-like (1600, 6)
        The q before each step of the four targets, 400 steps each (the q after the last may be a row more).
    eta, damping, eta_d : float
        The gains the loop used: ``set_gain(eta)``, ``set_damping(damping)`` and the VFIs' η_d.
    show_report : bool
        Show the report.

    Returns
    -------
    bool
    """
    if kind not in HISTORY_NAMES:
        raise ValueError(f"kind = {kind!r}: one of {', '.join(HISTORY_NAMES)}")
    namespace = {HISTORY_NAMES[kind]: history, "eta": eta, "damping": damping, "eta_d": eta_d}
    return HOMEWORK.check_part(namespace, 3 if kind == "cube" else 4, show_report)
