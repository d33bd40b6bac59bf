"""Part 1's homework declared on the judging kernel: the 2-DoF robot class and its position controller.

:data:`HOMEWORK` (:class:`~dqlesson.homework.spec.Homework`, v2) is what the class grader and
nbgrader judge, and what the notebook's checks call, so the three never disagree:

- :func:`questions` — from the grader's secret: the link lengths and joint values the class is
  asked at (:func:`~dqlesson.homework.part1.robot_class.inputs`), the plots, the task's given values
  (θ(0), t_d) and the law (η, τ, λ, the stopping rule);
- :func:`answer` — in the student's kernel (:mod:`.answers`; it imports nothing of
  :data:`WITHHELD`): what the student's class and loop give at the questions, as bounded JSON;
- :func:`judge` — outside: the homework's checks (:mod:`.robot_class`, :mod:`.controller`) judge
  that record directly (:mod:`.recorded` reads it; a question not answered there fails its check),
  then the variations' runs: each must start at its own θ(0) and follow the law toward its own t_d;
- :func:`variations` — another θ(0) and t_d within the robot's reach, drawn from the secret.

The notebook's ``check_two_dof_planar_robot`` / ``check_position_control`` and the report
functions of :mod:`dqlesson.homework` are :func:`robot_report` and :func:`controller_report`:
the same :func:`answer` (its output sent through JSON) and the same :func:`judge`, with
questions from a fixed seed and no variations.
"""
from __future__ import annotations

import math

import numpy as np

from ...dq import DQ
from ...lessons import part1 as lesson
from ..fault import fault_text, judged
from ..report import FAILED, NOT_TESTED, PASSED, CheckReport, number_text, show, theta_text
from ..series import UNANSWERED
from ..spec import Homework, Verdict, rerun_rows
from ..values import LENGTH_POSTURES, dq_coefficients, float_array
from .answers import ROBOT_NAME, answer
from .controller import OWN_ROWS, run_report
from .history import HISTORY_NAME
from .recorded import Recorded, check_answers, recorded_history
from .robot_class import REFERENCES, _check_seed, class_report, inputs

__all__ = ["PARTS", "HOMEWORK", "REFERENCES", "WITHHELD", "questions", "answer", "judge", "variations", "robot_report",
           "controller_report", "check_two_dof_planar_robot", "check_position_control", "controller_passed",
           "OWN_ROWS"]

#: The parts graded and their points: the rows of the class check, and the controller run
#: (all rows of its check passed, in the main run and every variation).
PARTS = {"constructor": 1, "fkm": 3, "translation_jacobian": 3, "plot": 1, "controller": 2}
#: The parts the class check's rows give.
ROBOT_PARTS = ("constructor", "fkm", "translation_jacobian", "plot")
#: The modules absent from the grading kernel: only those that neither the notebook's own check
#: cells nor the course's solution import. The checks judge a run with dqlesson's robot and
#: controller in the kernel too, and the solution imports dqlesson.widgets (and so the
#: explorations), so those stay importable; their results are refused by :data:`REFERENCES`.
WITHHELD = ("dqlesson.bench", "dqlesson.homework.references")


def controller_passed(report):
    """Whether a controller report earns the controller's points: the report passed. The check
    itself judges every part of the run and never passes one it could not judge (a final θ alone,
    θ(0) alone: those parts are NOT TESTED), so its verdict is the points rule, here and in the
    nbgrader cells.

    Parameters
    ----------
    report : CheckReport
        What :func:`~dqlesson.homework.position_control_report` returned.

    Returns
    -------
    bool

    >>> import math
    >>> from dqlesson.homework import position_control_report
    >>> controller_passed(position_control_report(None, [math.pi / 2, 0.0]))     # the final angle typed in
    False
    """
    return report.passed


# ---------------------------------------------------------------------- the questions (in the grader)
def _law(eta=lesson.ETA, tau=lesson.TAU, damping=0.0, threshold=lesson.THRESHOLD,
         max_iterations=lesson.MAX_ITERATIONS, tolerance=None):
    law = {"eta": float(eta), "tau": float(tau), "damping": float(damping), "threshold": float(threshold),
           "max_iterations": int(max_iterations)}
    return law if tolerance is None else dict(law, tolerance=float(tolerance))


def questions(secret=None, *, given=None, law=None, lengths=None):
    """What the homework asks, as JSON-able data, drawn from ``secret``.

    Parameters
    ----------
    secret : int >= 0 or None
        The grader's secret (None: the notebook's fixed inputs).
    given : dict, optional
        The task's given values ``{"theta0": [θ1, θ2], "td": [x, y, z]}`` (default the homework's).
    law : dict, optional
        ``eta``, ``tau``, ``damping``, ``threshold``, ``max_iterations`` (and ``tolerance``) of the
        law the run must follow (default the lesson's).
    lengths : (l1, l2), optional
        The run's link lengths, when not the homework's l1 = l2 = 1 m.

    Returns
    -------
    dict
        ``seed``, ``lengths`` (the class is built with each pair), ``configurations`` (fkm and
        the Jacobian are asked at each, with every pair, and at the :data:`LENGTH_POSTURES`),
        ``plots``, ``given``, ``law``, ``run_lengths`` and ``own_rows``.

    >>> q = questions(7)
    >>> q["given"], q["run_lengths"], len(q["configurations"])
    ({'theta0': [0.0, 1.5707963267948966], 'td': [0.0, 2.0, 0.0]}, None, 9)
    """
    asked = inputs(secret)
    given = {"theta0": [float(v) for v in lesson.HOMEWORK_THETA0],
             "td": [float(v) for v in lesson.HOMEWORK_TD]} if given is None else given
    return {"homework": "part1", "seed": secret,
            "lengths": [list(pair) for pair in asked.lengths],
            "configurations": [list(theta) for theta in asked.configurations],
            "postures": [list(theta) for theta in LENGTH_POSTURES],
            "plots": [[list(pair), list(theta)] for pair, theta in asked.plots],
            "given": given, "law": law or _law(), "run_lengths": None if lengths is None else list(lengths),
            "own_rows": OWN_ROWS}


def variations(secret):
    """One re-run of the controller cells with another θ(0) and t_d, drawn from ``secret``.

    The target lies well inside the reach of the homework's robot (0.6 m to 1.7 m from the base),
    θ(0) away from the straight and folded postures (|θ2| in [0.5, 2.5] rad), and the straight line
    from the start's end effector to the target (the path of the lesson's loop, t̃ shrinking along
    it) keeps 0.3 m from the base, where the arm would fold. Pure arithmetic: no reference robot.

    >>> variations(3) == variations(3), variations(3) != variations(4)
    (True, True)
    """
    rng = np.random.default_rng([0 if secret is None else int(secret), 1])
    l1, l2 = lesson.HOMEWORK_LENGTHS
    for _ in range(100):
        radius, angle = rng.uniform(0.6, 1.7), rng.uniform(-math.pi, math.pi)
        td = np.array([round(float(radius * math.cos(angle)), 3), round(float(radius * math.sin(angle)), 3)])
        a = round(float(rng.uniform(-math.pi, math.pi)), 3)
        b = round(float(rng.choice([-1, 1]) * rng.uniform(0.5, 2.5)), 3)
        start = np.array([l1 * math.cos(a) + l2 * math.cos(a + b), l1 * math.sin(a) + l2 * math.sin(a + b)])
        line = td - start
        along = float(np.clip(-start @ line / (line @ line), 0, 1)) if line @ line > 0 else 0.0
        if np.linalg.norm(start + along * line) >= 0.3:
            return [{"given": {"theta0": [a, b], "td": [float(td[0]), float(td[1]), 0.0]}}]
    return [{"given": {"theta0": [0.3, 1.2], "td": [1.0, 0.8, 0.0]}}]


def _controller(recorded, data, asked, given, title=None):
    law = dict(asked.get("law") or _law())
    lengths = asked.get("run_lengths") or (None, None)
    td = given["td"]
    if isinstance(td, list) and len(td) == 8:       # a dual quaternion that is no pure quaternion
        td = DQ([float(v) for v in td])
    report = run_report(recorded, recorded_history(data), td=td, theta0=given["theta0"], l1=lengths[0],
                        l2=lengths[1], **law)
    if title:
        report.title = title
    return report


def _unanswered_class():
    """The class report of ``TwoDofPlanarRobot = None``: not answered yet."""
    report = CheckReport(f"Checking {ROBOT_NAME}")
    report.add_first(ROBOT_PARTS, NOT_TESTED, f"{ROBOT_NAME} {UNANSWERED} — define your class and run its cell",
                     "needs your class")
    return report


def _reports(data, asked):
    """``{"robot": CheckReport, "controller": CheckReport}`` (those judged) of one answer."""
    check_answers(data)
    reports = {}
    if data.get("fault"):
        report = CheckReport("Checking Part 1")
        report.add("check", FAILED, fault_text(data["fault"]))
        return {"robot": report}
    recorded = Recorded(data) if data["class"] is not None else None
    if recorded is not None and asked.get("only") != "controller":
        reports["robot"] = class_report(recorded, seed=asked.get("seed"))
    elif ROBOT_NAME not in data["missing"] and asked.get("only") != "controller":
        reports["robot"] = _unanswered_class()
    if data["history"] is not None:                 # judged by the task's given values, never the record's
        reports["controller"] = _controller(recorded, data, asked, asked["given"])
    return reports


def _rerun_rows(controller, answers, asked):
    """The controller report's ``re-run`` rows: each variation's run starts at its own θ(0) and follows the law
    toward its own t_d (the kernel's :func:`~dqlesson.homework.spec.rerun_rows`)."""
    main = answers["main"]

    def rerun(_, variation, data):
        check_answers(data)
        if data["history"] is None:
            return "theta_history is missing in the re-run", False
        recorded = Recorded(data) if data["class"] is not None else None
        report = _controller(recorded, data, asked, dict(asked["given"], **variation["given"]))
        return report.problem, main.get("history") == data["history"]

    def words(_, variation):
        given = dict(asked["given"], **variation["given"])
        where = f"θ(0) = {theta_text(given['theta0'])}, t_d = ({', '.join(number_text(v) for v in given['td'])})"
        return (f"re-run from {where}: your loop started there and followed the law",
                f"re-run from {where}, theta_history stayed the same: compute it with your loop from theta0 and td, "
                "not from numbers typed in",
                f"re-run from {where}, your run did not follow them: use theta0 and td, not their numbers")

    rerun_rows([(controller, "controller")], answers, asked.get("variations") or [], rerun, words)


def judge(answers, asked):
    """The verdict on the answers, computed here with the homework's checks.

    Parameters
    ----------
    answers : dict
        ``{"main": answer, "variations": [answer, …]}``, each what :func:`answer` returned.
    asked : dict
        What :func:`questions` returned.

    Returns
    -------
    Verdict
        The points of :data:`PARTS` (each part of the class check passed; the controller when the
        main run's check passed and so did its ``re-run`` row of every variation), the reports, the names missing, and a
        review reason when an answer came from dqlesson's own code (the refused parts earn nothing
        already; the grader holds the row's other points until the instructor accepts it).

    Raises
    ------
    ValueError, KeyError, TypeError
        For answers whose parts are malformed.
    """
    main = answers["main"]
    reports = _reports(main, asked)
    points = dict.fromkeys(PARTS, 0)
    robot, controller = reports.get("robot"), reports.get("controller")
    if robot:
        for part in ROBOT_PARTS:
            status = next((s for p, s, _ in robot.rows if p == part), FAILED)
            points[part] = PARTS[part] if status == PASSED else 0
    shown = [r for r in (robot, controller) if r]
    if controller:
        _rerun_rows(controller, answers, asked)
        points["controller"] = PARTS["controller"] if controller_passed(controller) else 0
    review = []
    if (main.get("class") or {}).get("origin"):
        review.append(f"{ROBOT_NAME} is dqlesson's own class ({main['class']['origin']})")
    if (main.get("history") or {}).get("kind") == "dqlesson":
        review.append(f"{HISTORY_NAME} comes from dqlesson's own code ({main['history']['origin']})")
    return Verdict(points, shown, [str(m) for m in main["missing"]], review)


def _questions_for_grader(secret):
    """:func:`questions` with the variations' given values (the judge judges each re-run by them)."""
    return dict(questions(secret), variations=variations(secret))


#: Part 1 for the class grader and nbgrader.
HOMEWORK = Homework(key="part1", notebook="02_homework.ipynb", parts=PARTS, questions=_questions_for_grader,
                    answer=f"{__name__}:answer", judge=judge, variations=variations, withheld=WITHHELD)


# ---------------------------------------------------------------------- the notebook's checks
def _in_notebook(namespace, asked):
    """The verdict on ``namespace`` the notebook's way: :func:`answer`, JSON, :func:`judge`."""
    return HOMEWORK.check(namespace, questions=asked)


def robot_report(cls, seed=None) -> CheckReport:
    """The report on the student's class, computed as the class grader computes it.

    Parameters
    ----------
    cls : type or callable
        The student's class (a function that builds the robot, or an instance, will do).
    seed : int >= 0 or None
        None: the fixed inputs; an integer: the random joint values drawn from it.

    Returns
    -------
    CheckReport
    """
    _check_seed(seed)
    if cls is None:                                 # the skeleton's placeholder
        return _unanswered_class()
    return _judged_here(f"Checking {getattr(cls, '__name__', type(cls).__name__)}", "class",
                        lambda: _in_notebook({ROBOT_NAME: cls}, questions(seed)).reports[0])


def controller_report(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *, tolerance=None,
                      l1=None, l2=None, eta=lesson.ETA, tau=lesson.TAU, damping=0.0, threshold=lesson.THRESHOLD,
                      max_iterations=lesson.MAX_ITERATIONS) -> CheckReport:
    """The report on a run of the student's loop, computed as the class grader computes it.

    Parameters are those of :func:`~dqlesson.homework.part1.controller.run_report`; ``tolerance=None`` stands
    for its default, :data:`~dqlesson.homework.part1.controller.TOLERANCE`.
    """
    def compute():
        given = {"theta0": _plain(theta0), "td": _plain(td)}
        lengths = None if l1 is None and l2 is None else (l1 if l1 is not None else lesson.HOMEWORK_LENGTHS[0],
                                                          l2 if l2 is not None else lesson.HOMEWORK_LENGTHS[1])
        asked = dict(questions(None, given=given, lengths=lengths,
                               law=_law(eta, tau, damping, threshold, max_iterations, tolerance)), only="controller")
        namespace = {HISTORY_NAME: result} if robot is None else {ROBOT_NAME: robot, HISTORY_NAME: result}
        return _in_notebook(namespace, asked).reports[-1]

    return _judged_here("Checking the position-control run", "run", compute)


def _judged_here(title, what, compute):
    """``compute()``'s report; the check's own fault, or a kernel without dqlesson's reference robot
    (the grader's), is a row of a report titled ``title`` instead."""
    return judged(title, compute, withheld=WITHHELD,
                  note=f"dqlesson's reference robot is not in this kernel: the class grader judges your {what} outside it")


def _plain(value):
    """A given value (a DQ, numbers, a sympy number) as JSON numbers; anything else as it is."""
    coefficients, _ = dq_coefficients(value)
    if coefficients is not None:                    # not pure: all 8, so that the check names it
        pure = not np.any(coefficients[[0, 4, 5, 6, 7]])
        return [float(v) for v in (coefficients[1:4] if pure else coefficients)]
    array, problem = float_array(value)
    return [float(v) for v in np.ravel(array)] if problem is None else value


def check_two_dof_planar_robot(cls, seed=None) -> bool:
    """Show the report of :func:`robot_report` and return whether all passed.

    >>> class Robot:
    ...     pass
    >>> check_two_dof_planar_robot(Robot)
    Checking Robot: some checks failed
      constructor           FAILED      Robot(1, 0.5) raised TypeError: Robot() takes no arguments
      fkm                   NOT TESTED  needs a constructor that runs
      translation_jacobian  NOT TESTED  needs a constructor that runs
      plot                  NOT TESTED  needs a constructor that runs
    False
    """
    report = robot_report(cls, seed)
    show(report)
    return report.passed


def check_position_control(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, **options) -> bool:
    """Show the report of :func:`controller_report` and return whether all passed.

    ``options`` are ``tolerance``, ``l1``, ``l2``, ``eta``, ``tau``, ``damping``, ``threshold``,
    ``max_iterations`` (the task's, by default).
    """
    report = controller_report(robot, result, td, theta0, **options)
    show(report)
    return report.passed
