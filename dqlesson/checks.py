"""The homework checks, under their old name: ``from dqlesson.checks import check_…`` keeps working.

The code lives in the package :mod:`dqlesson.homework`:

- :mod:`dqlesson.homework.report` — :class:`CheckReport` and the formatting of its messages;
- :mod:`dqlesson.homework.sandbox` — calling student code (time limit :data:`CALL_TIME_LIMIT`,
  exceptions made report lines, figures inspected);
- :mod:`dqlesson.homework.robot_class` — part 1, :func:`check_two_dof_planar_robot`;
- :mod:`dqlesson.homework.controller` — part 2, :func:`check_position_control`.

``CALL_TIME_LIMIT`` here is a copy: to change the limit, set
``dqlesson.homework.sandbox.CALL_TIME_LIMIT``.
"""
from .homework import (CALL_TIME_LIMIT, CheckReport, check_position_control, check_two_dof_planar_robot,
                       position_control_report, two_dof_planar_robot_report)

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control", "CALL_TIME_LIMIT"]
