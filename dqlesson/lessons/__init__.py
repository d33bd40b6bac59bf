"""Every number of the course, one module per part: ``part1`` (the lesson and homework 02), ``part2``
(notebooks 04a and 04b), ``part3`` (05a and 05b), ``part4`` (lesson 8: 06a and 06b).

Defaults, targets and slider ranges live here once; the robots, controllers, panels, checks and
the benchmark read them, so that a change of the course is one edit. ``from dqlesson import lessons``
loads all four (they import nothing of dqlesson's but ``part1``'s ``Slider`` and ``sample_count``).
"""
from . import part1, part2, part3, part4

__all__ = ["part1", "part2", "part3", "part4"]
