r"""Checks for the homework: a 2-DoF planar robot class and its position controller.

A student calls one function after each part and reads a short report::

    check_two_dof_planar_robot(TwoDofPlanarRobot)           # part 1: the class
    check_position_control(TwoDofPlanarRobot, theta_history) # part 2: the run of the loop

Each shows a table (HTML in a notebook, text elsewhere) with one row per part — passed, or the
input that exposed the fault, what came back and what was expected, and the usual mistake
behind it when one explains every answer — and returns ``True`` or ``False``. The
``*_report`` functions return the report object instead, for tests and for instructors.

Rules the checks keep:

- Fair to every correct answer: values are compared, not representations (a DQ or three
  numbers, rows or columns, sympy numbers, lengths behind properties or in a dataclass, the
  class or an instance), within tolerances that a numerical derivative meets.
- The judge is dqlesson's own :class:`~dqlesson.robots.TwoDofPlanarRobot`; the student's code
  is only ever the thing judged, never the reference. dqlesson's own robot class and its
  controller's ``Trajectory`` are refused as the student's work, with a message saying so.
- Inputs are seeded: several link lengths (always some with :math:`l_1 \ne l_2`, so that
  swapped lengths show) and several joint values — the same every run by default, drawn afresh
  from ``seed=n`` (the class grader draws one per submission); ``robot_class.inputs(seed)``
  lists them.
- Part 2 is judged by the law it follows: every step of the θ history against
  :math:`-\tau\eta J^+ \tilde t`, the stop at the first step that meets the rule, the arm at rest.
- A check never raises: every call into the student's code is wrapped and an exception
  becomes a line of the report ("fkm raised ZeroDivisionError: …"); a fault of the check
  itself becomes a row ``check``.
- A check is bounded in time: a fixed number of calls, each within
  :data:`~dqlesson.homework.sandbox.CALL_TIME_LIMIT` seconds where ``SIGALRM`` can enforce it
  (the main thread on Unix — a notebook kernel; not Pyodide), all of them within
  :data:`~dqlesson.homework.sandbox.CHECK_TIME_LIMIT` (checked between calls, everywhere).
- The student's figures are never touched: ``plot`` is watched on a figure of the check's own.

The modules:

- :mod:`~dqlesson.homework.report` — :class:`CheckReport`, the statuses, showing a report and
  writing numbers, vectors and matrices in its messages;
- :mod:`~dqlesson.homework.sandbox` — calling student code: the time limits, an exception made a
  line, arguments changed in place, dqlesson's own objects told apart;
- :mod:`~dqlesson.homework.values` — what came back, read as values;
- :mod:`~dqlesson.homework.figures` — what a plot drew, found without disturbing pyplot;
- :mod:`~dqlesson.homework.mistakes` — the catalogues of usual mistakes in fkm and the Jacobian;
- :mod:`~dqlesson.homework.robot_class` — part 1, the class: constructor, ``fkm``,
  ``translation_jacobian``, ``plot``;
- :mod:`~dqlesson.homework.history` — a run read from its θ history, and the law its steps follow;
- :mod:`~dqlesson.homework.controller` — part 2, the run judged row by row;
- :mod:`~dqlesson.homework.checkpoints` — the lesson's short exercises (notebook 01), checked alike.

The task's numbers (start, target, link lengths, η, τ, the stopping threshold) are
:mod:`dqlesson.lesson`'s.
"""
from .controller import check_position_control, position_control_report
from .report import CheckReport
from .robot_class import check_two_dof_planar_robot, two_dof_planar_robot_report
from .sandbox import CALL_TIME_LIMIT, CHECK_TIME_LIMIT

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control", "CALL_TIME_LIMIT", "CHECK_TIME_LIMIT"]
