"""dqlesson's own answers to Parts 2 and 3's homeworks: the reference runs the judges compare with.

The class grader withholds this module from the student's kernel (``HOMEWORK.withheld``); the
judges import it outside the kernel. In a notebook, its results are refused as a student's work
by their origin (:func:`dqlesson.robotics.made_by_a_run`, and the copies :func:`reference_norms`
hands out are registered the same way).

>>> run = reference_run("translation")
>>> run.q.shape, round(float(run.error_norm[-1]), 3)
((101, 7), 0.035)
"""
from __future__ import annotations

import functools

import numpy as np

from .. import lesson_part2, lesson_part3
from .. import robotics

__all__ = ["reference_run", "damping_runs", "reference_norms"]


def reference_run(objective, q_init=None, *, eta=lesson_part2.HOMEWORK_ETA, tau=lesson_part2.HOMEWORK_TAU,
                  horizon=lesson_part2.HOMEWORK_HORIZON, given=None):
    """Part 2's run by dqlesson's controller: the q used at each sample, (101, 7).

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    q_init : sequence of 7 floats, optional
        The start (default θ_i = π/8).
    eta, tau, horizon : float
        Gain [1/s], sampling time [s] and horizon [s].
    given : dict, optional
        Other given values (``target_position``, ``target_turn``), as the grader's variations change them.

    Returns
    -------
    dqlesson.robotics.PseudoinverseRun
    """
    from .part2 import references
    robot = robotics.planar_robot_dh([1.0] * lesson_part2.HOMEWORK_DOF)
    objectives = {"translation": robotics.ControlObjective.Translation,
                  "rotation": robotics.ControlObjective.Rotation, "pose": robotics.ControlObjective.Pose}
    q0 = lesson_part2.HOMEWORK_Q_INIT if q_init is None else q_init
    return robotics.pseudoinverse_control_run(robot, np.asarray(q0, float), references(given)[objective],
                                              objectives[objective], gain=eta, tau=tau, horizon=horizon)


@functools.lru_cache(maxsize=32)
def damping_runs(start, gain=lesson_part3.GAIN, tau=lesson_part3.TAU, horizon=lesson_part3.HORIZON,
                 dampings=lesson_part3.HOMEWORK_DAMPINGS):
    """Part 3's nine runs from θᵢ(0) = ``start``: (error norms, control norms), each (len(dampings), N)."""
    batch = robotics.pseudoinverse_control_run(robotics.planar_robot_dh(lesson_part3.LENGTHS),
                                               [float(start)] * lesson_part3.DOF,
                                               np.array([0.0, *lesson_part3.TARGET]),
                                               robotics.ControlObjective.Translation, gain=gain,
                                               damping=np.array(dampings, dtype=float), tau=tau, horizon=horizon)
    runs = [batch.run(b) for b in range(len(dampings))]
    return (np.array([r.error_norm for r in runs]), np.array([r.control_norm for r in runs]))


def reference_norms(condition):
    """Part 3's answer for one condition: (error norms, control norms), each 9×101, rows in the
    order of :data:`~dqlesson.lesson_part3.HOMEWORK_DAMPINGS`.

    Parameters
    ----------
    condition : str
        ``"singular"`` (θᵢ(0) = 0) or ``"regular"`` (θᵢ(0) = π/12).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Copies (changing them changes no later check), known by origin as dqlesson's.
    """
    if condition not in lesson_part3.CONDITIONS:
        raise ValueError(f"condition = {condition!r}: it is one of {sorted(lesson_part3.CONDITIONS)}")
    errors, controls = (a.copy() for a in damping_runs(lesson_part3.CONDITIONS[condition]))
    for array in (errors, controls):
        robotics._RUN_ARRAYS[id(array)] = array
    return errors, controls
