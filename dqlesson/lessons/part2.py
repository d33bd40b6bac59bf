r"""Every number of lesson 6 (Robot Control Basics, Part 2) and of its homework, once.

The 3-DoF planar arm of the lesson (all links 1 m), its FKM demo, the controllers' defaults and
the sliders of the live controls; the homework's 7-DoF arm, start, targets and the values the
course chose where the homework names none (η, τ, T). The panels of notebook 04a, the homework
check and the tests read them from here.

>>> FKM_Q
(-0.1, 0.55, -1.02)
>>> len(time_samples(TAU, HORIZON))
101
"""
from __future__ import annotations

import math

from .part1 import Slider, sample_count

__all__ = ["ANGLE", "LENGTHS", "FKM_Q", "FKM_Q_SLIDER", "TAU", "HORIZON", "Q_INIT", "TD", "GAMMA", "ETA", "DAMPING",
           "Q_INIT_SLIDER", "TARGET_SLIDER", "GAMMA_SLIDER", "ETA_SLIDER", "TAU_SLIDER",
           "HOMEWORK_DOF", "HOMEWORK_Q_INIT", "HOMEWORK_TD", "HOMEWORK_TURN", "HOMEWORK_ETA",
           "HOMEWORK_TAU", "HOMEWORK_HORIZON", "OBJECTIVES", "time_samples"]

# ---------------------------------------------------------------------- the 3-DoF arm of lesson 6
#: Link lengths l1, l2, l3 [m]: the DH table has θ = d = α = 0, a = l_i, all joints revolute.
LENGTHS = (1.0, 1.0, 1.0)
#: The angle sliders span [−3.14, 3.14] rad, the lesson's [−π, π] rounded to its step 0.01: a slider
#: only takes values min + k·step, so that with min = −π neither 0 nor any round angle could be set.
ANGLE = 3.14
#: The FKM demo's joint values [rad] and their live sliders (step 0.01).
FKM_Q = (-0.1, 0.55, -1.02)
FKM_Q_SLIDER = tuple(Slider(-ANGLE, ANGLE, 0.01, v) for v in FKM_Q)

#: The controllers: sampling time τ [s] and the fixed horizon T [s] (samples 0, τ, ..., T: 101).
TAU = 0.01
HORIZON = 1.0
#: Start posture [rad], target translation (t_x, t_y) [m] and rotation angle γ about z [rad].
Q_INIT = (-0.4, 1.71, 0.85)
TD = (1.25, 1.25)
GAMMA = 0.49
#: Gain η [1/s] and damping λ (zero: the lesson has not taught damping yet).
ETA = 5.0
DAMPING = 0.0

#: The controllers' sliders (the original live controls, plus η and τ).
Q_INIT_SLIDER = tuple(Slider(-ANGLE, ANGLE, 0.01, v) for v in Q_INIT)
TARGET_SLIDER = tuple(Slider(-3.0, 3.0, 0.01, v) for v in TD)
GAMMA_SLIDER = Slider(-ANGLE, ANGLE, 0.01, GAMMA)
ETA_SLIDER = Slider(0.5, 20.0, 0.5, ETA)
TAU_SLIDER = Slider(0.001, 0.05, 0.001, TAU)

#: The three control objectives, in the lesson's order.
OBJECTIVES = ("translation", "rotation", "pose")

# ---------------------------------------------------------------------- the homework (7-DoF arm)
#: The homework arm: 7 links of 1 m, θ_i(0) = π/8.
HOMEWORK_DOF = 7
HOMEWORK_Q_INIT = (math.pi / 8,) * HOMEWORK_DOF
#: Target translation t_d = 5î + 2ĵ [m].
HOMEWORK_TD = (5.0, 2.0)
#: The target rotation r_d = cos(−π/8) + k̂ sin(−π/8): a turn of −π/4 about z (half-angles!).
HOMEWORK_TURN = -math.pi / 4
#: The homework's values where it names none: η [1/s], τ [s], T [s].
HOMEWORK_ETA = 5.0
HOMEWORK_TAU = 0.01
HOMEWORK_HORIZON = 1.0


def time_samples(tau, horizon):
    """The controllers' sample times 0, τ, 2τ, ..., T (the lessons' fixed horizon), as a list.

    Parameters
    ----------
    tau : float
        The sampling time τ > 0 [s].
    horizon : float
        The last time T ≥ 0 [s]; a T that is not a multiple of τ ends at the last sample before it.

    Returns
    -------
    list of float
        :func:`~dqlesson.lessons.part1.sample_count` times (101 for τ = 0.01 s, T = 1 s).

    >>> time_samples(0.25, 1.0)
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    if not (isinstance(tau, (int, float)) and math.isfinite(tau) and tau > 0):
        raise ValueError(f"tau = {tau!r}: the sampling time must be a positive number of seconds")
    if not (isinstance(horizon, (int, float)) and math.isfinite(horizon) and horizon >= 0):
        raise ValueError(f"horizon = {horizon!r}: the horizon must be a number of seconds ≥ 0")
    return [k * tau for k in range(sample_count(horizon, tau))]
