"""dqlesson: dual quaternions for numbers and symbols, planar robots and their controllers.

The package behind the course "Robot Control Basics", Parts 1–3, and "Optimization-based Robot
Control" (Part 4). The algebra keeps DQ Robotics'
names, so ``from dqlesson import *`` gives ``DQ``, ``i_``, ``j_``, ``k_``, ``E_``,
``translation``, ``vec3``, ... as in the lesson.
"""
from .dq import *  # noqa: F401,F403
from .dq import __all__ as _dq_all

__all__ = list(_dq_all)
