"""Calling a student's code safely — the old module name of :mod:`~dqlesson.homework.fault` and
:mod:`~dqlesson.homework.origin` (kept for the notebooks, tests and modules that import it).

>>> call(int, "12")
(True, 12)
"""
from __future__ import annotations

from .fault import (CALL_CPU_LIMIT, CALL_TIME_LIMIT, CALL_WALL_LIMIT, CHECK_CPU_LIMIT, CHECK_TIME_LIMIT,
                    MESSAGE_LENGTH, TooSlow, _deadline, call, call_with_theta, fault_row, cpu_limit, error_text,
                    time_budget)
from .origin import dqlesson_origin

__all__ = ["CALL_TIME_LIMIT", "CHECK_TIME_LIMIT", "CALL_CPU_LIMIT", "CALL_WALL_LIMIT", "CHECK_CPU_LIMIT",
           "MESSAGE_LENGTH", "TooSlow", "cpu_limit", "time_budget", "call", "call_with_theta", "fault_row",
           "error_text", "dqlesson_origin", "_deadline"]
