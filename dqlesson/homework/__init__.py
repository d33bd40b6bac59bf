r"""Checks for the homework: a 2-DoF planar robot class and its position controller.

A student calls one function after each part and reads a short report::

    check_two_dof_planar_robot(TwoDofPlanarRobot)          # part 1: the class
    check_position_control(TwoDofPlanarRobot, theta_history) # part 2: the controller run

Each shows a table (HTML in a notebook, text elsewhere) with one row per part — passed, or the
input that exposed the fault, what came back and what was expected, and a guess at the usual
mistake behind it — and returns ``True`` or ``False``. The ``*_report`` functions return the
report object instead, for tests and for instructors.

Rules the checks keep:

- The judge is dqlesson's own :class:`~dqlesson.robots.TwoDofPlanarRobot`; the student's code is
  only ever the thing judged, never the reference.
- Inputs are seeded and fixed: several link lengths (always some with :math:`l_1 \ne l_2`, so that
  swapped lengths show) and several joint values, the same every run.
- A check never raises because of the student's code: every call into it is wrapped and an
  exception becomes a line of the report ("fkm raised ZeroDivisionError: …").
- A check is bounded in time: it makes a fixed, small number of calls and no loops of its own
  that depend on the student. Each call into student code gets :data:`CALL_TIME_LIMIT` seconds,
  enforced with ``SIGALRM`` where Python allows it (the main thread on Unix — a notebook
  kernel). Elsewhere, or in C code that never returns to Python, a method that loops forever
  cannot be stopped from inside; interrupt the kernel.

The modules:

- :mod:`~dqlesson.homework.report` — :class:`CheckReport`, the statuses, showing a report and
  writing numbers, vectors and matrices in its messages;
- :mod:`~dqlesson.homework.sandbox` — calling student code: the time limit, an exception made a
  line, the figures a call opens and the points it drew;
- :mod:`~dqlesson.homework.robot_class` — part 1, the class: constructor, ``fkm``,
  ``translation_jacobian``, ``plot``, and the catalogues of usual mistakes;
- :mod:`~dqlesson.homework.controller` — part 2, the controller run.

The task's numbers (start, target, link lengths) are :mod:`dqlesson.lesson`'s.
"""
from .controller import check_position_control, position_control_report
from .report import CheckReport
from .robot_class import check_two_dof_planar_robot, two_dof_planar_robot_report
from .sandbox import CALL_TIME_LIMIT

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control", "CALL_TIME_LIMIT"]
