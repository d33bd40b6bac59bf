"""The homework checks, under their old name: ``from dqlesson.checks import check_…`` keeps working.

The code lives in the package :mod:`dqlesson.homework` (see its docstring for the rules the
checks keep and the module of each job):

- :func:`check_two_dof_planar_robot` — part 1, the robot class;
- :func:`check_position_control` — part 2, the run of the student's loop.

The checks' CPU-time limits are :data:`~dqlesson.homework.fault.CALL_CPU_LIMIT` (one call) and
:data:`~dqlesson.homework.fault.CHECK_CPU_LIMIT` (all the calls of one check); set them there.
"""
from .homework import (CheckReport, check_position_control,
                       check_two_dof_planar_robot, position_control_report, two_dof_planar_robot_report)

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control"]
