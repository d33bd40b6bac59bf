"""The homework checks, under their old name: ``from dqlesson.checks import check_…`` keeps working.

The code lives in the package :mod:`dqlesson.homework` (see its docstring for the rules the
checks keep and the module of each job):

- :func:`check_two_dof_planar_robot` — part 1, the robot class;
- :func:`check_position_control` — part 2, the run of the student's loop.

``CALL_TIME_LIMIT`` and ``CHECK_TIME_LIMIT`` here are copies: to change a limit, set
``dqlesson.homework.fault.CALL_TIME_LIMIT`` (or ``CHECK_TIME_LIMIT``).
"""
from .homework import (CALL_TIME_LIMIT, CHECK_TIME_LIMIT, CheckReport, check_position_control,
                       check_two_dof_planar_robot, position_control_report, two_dof_planar_robot_report)

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control", "CALL_TIME_LIMIT", "CHECK_TIME_LIMIT"]
