r"""The lesson's exercises of Part 4 (notebook 06a, lesson 8: QP control under joint limits, walls and an
entry sphere), checked on the spot with the course's one number checker
(:func:`dqlesson.homework.checkpoints.check_number_exercise`), and the lesson's three runs they are
judged against (:func:`lesson_run`).

>>> check_exercise("qp_damping", 0.5, show_report=False), check_exercise("qp_damping", 0.25, show_report=False)
(True, False)
"""
from __future__ import annotations

import functools
import math

import numpy as np

from .. import constraints
from .. import lesson_part4 as part4
from ..dq import DQ, E_, i_, translation
from ..robotics import joint_limit_constraint, planar_robot_dh, qp_control_run, vec4
from .checkpoints import number_exercise_checker

__all__ = ["SCENARIOS", "lesson_robot", "wall_planes", "lesson_run", "EXERCISES",
           "check_exercise"]

#: The lesson's three runs.
SCENARIOS = ("joint_limits", "walls", "entry_sphere")


def _point(xyz):
    return DQ([0.0, *xyz])


def wall_planes(walls=part4.WALLS):
    """Walls given as ``((normal xyz, offset d), …)`` (default the lesson's two, top then bottom,
    :data:`dqlesson.lesson_part4.WALLS`) as the DQs n + E_ d."""
    return tuple(_point(normal) + E_ * offset for normal, offset in walls)


def lesson_robot(scenario):
    """The 7-DoF planar arm; for ``"entry_sphere"`` with the 2 m shaft as its effector."""
    robot = planar_robot_dh(list(part4.LENGTHS))
    if scenario == "entry_sphere":
        robot.set_effector(1 + 0.5 * E_ * (part4.SHAFT_LENGTH * i_))
    return robot


@functools.lru_cache(maxsize=8)
def lesson_run(scenario, eta=None):
    """The lesson's run ``scenario`` (one of :data:`SCENARIOS`) by :func:`dqlesson.robotics.qp_control_run`.

    ``eta`` replaces the constraints' gain (η_JL for the joint limits, η_d otherwise; None: the lesson's 1).
    The same call the notebook makes; kept (cached) for the exercises' answers.

    Returns
    -------
    (robot, QPRun)
    """
    if scenario not in SCENARIOS:
        raise ValueError(f"scenario {scenario!r}: one of {SCENARIOS}")
    robot = lesson_robot(scenario)
    common = dict(gain=part4.GAIN, damping=part4.DAMPING, tau=part4.TAU, horizon=part4.HORIZON)
    if scenario == "joint_limits":
        limit = np.full(part4.DOF, part4.JOINT_LIMIT)
        eta = part4.ETA_JL if eta is None else eta
        run = qp_control_run(robot, np.full(part4.DOF, part4.JOINT_LIMITS_START), vec4(_point(part4.JOINT_LIMITS_TARGET)),
                             constraints=lambda q: joint_limit_constraint(q, -limit, limit, eta), **common)
    elif scenario == "walls":
        planes, eta = wall_planes(), part4.ETA_D if eta is None else eta
        run = qp_control_run(robot, np.full(part4.DOF, part4.WALLS_START), vec4(_point(part4.WALLS_TARGET)),
                             constraints=lambda q: constraints.joint_plane_constraint(robot, q, planes, eta), **common)
    else:
        p, eta = _point(part4.INCISION), part4.ETA_D if eta is None else eta
        run = qp_control_run(robot, np.full(part4.DOF, part4.SPHERE_START), vec4(_point(part4.SPHERE_TARGET)),
                             constraints=lambda q: constraints.entry_sphere_constraint(robot, q, p, part4.D_SAFE, eta),
                             **common)
    return robot, run


def _final_y(scenario, eta=None):
    robot, run = lesson_run(scenario, eta)
    return float(translation(robot.fkm(run.q_final)).vec3()[1])


# ---------------------------------------------------------------------- the lesson's exercises (notebook 06a)
#: The QP damping d of the first exercise (DQ_ClassicQPController.set_damping(d)).
EXERCISE_QP_DAMPING = 0.25
#: η_d of the walls run in the "what η_d changes" exercise [1/s].
EXERCISE_ETA_D = 0.5

#: name -> (title, dqlesson's answer, [(a wrong answer, the mistake it shows)]), each computed when asked.
EXERCISES = {
    "qp_damping": (f"the pseudo-inverse's λ that gives the QP's u with set_damping({EXERCISE_QP_DAMPING:g})",
                   lambda: math.sqrt(EXERCISE_QP_DAMPING),
                   lambda: [(EXERCISE_QP_DAMPING, "that is d itself: the QP's H is JᵀJ + d I, so d plays λ², and "
                                                  "λ = √d"),
                            (EXERCISE_QP_DAMPING ** 2, "that squares d once more: d is already λ²")]),
    "max_q_limits": ("max|q| over the joint-limit run",
                     lambda: float(np.abs(lesson_run("joint_limits")[1].q).max()),
                     lambda: [(part4.JOINT_LIMIT, "that is the limit π/8 itself: the row u ≤ η_JL (q⁺ − q) lets "
                                                  "the gap to the limit shrink by the factor (1 − η_JL τ) per step, "
                                                  "so it never closes")]),
    "top_normal_y": ("the ĵ coefficient of the top wall's normal (the wall y = 2 above the arm)",
                     lambda: float(wall_planes()[0].vec8()[2]),
                     lambda: [(1.0, "that normal points up, away from the arm: every distance on the arm's side would "
                                    "be negative, and q(0) would already break the rows")]),
    "walls_stop_y": ("y of the effector at t = 4 s under the walls y = ±2 [m]", lambda: _final_y("walls"),
                     lambda: [(2.0, "that is the wall itself: the VFI lets the distance shrink at most by the factor "
                                    "(1 − η_d τ) per step, so it never reaches 0"),
                              (part4.WALLS_TARGET[1], "that is t_d: the top wall is in the way")]),
    "walls_active_rows": ("how many of the 14 rows are active at the last step",
                          lambda: float(lesson_run("walls")[1].active(-1).size),
                          lambda: [(14.0, "a row is active only where w − W u = 0, where its bound holds the arm "
                                          "back"),
                                   (7.0, "not every link end's top row: only the one at its bound"),
                                   (2.0, "the bottom wall holds nothing back at the end: the arm is far above it")]),
    "walls_stop_y_slow": (f"y of the effector at t = 4 s with η_d = {EXERCISE_ETA_D:g} [m]",
                          lambda: _final_y("walls", EXERCISE_ETA_D),
                          lambda: [(_final_y("walls"), "that is η_d = 1's run: a smaller η_d lets the distance "
                                                       "shrink more slowly"),
                                   (2.0, "that is the wall itself: the distance never reaches 0")]),
    "sphere_D_safe": ("D_safe, the bound of the entry sphere's squared distance [m²]",
                      lambda: part4.D_SAFE ** 2,
                      lambda: [(part4.D_SAFE, "that is d_safe: the row compares squared distances, D_safe = d_safe²")]),
}


#: Check one of notebook 06a's exercises (see :data:`EXERCISES`); show a one-row report.
check_exercise = number_exercise_checker(EXERCISES, "06a")
