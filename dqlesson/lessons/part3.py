r"""Every number of lesson 7 ("Robot Control Basics, Part 3": task-space singularities of a
7-DoF planar robot) and of its homework, once: the robot, the controller, the lesson's
matrices, the postures it tries, the controls of its panels.

The panels, the notebooks and the homework check read them from here (``dqlesson.lessons.part1``
holds Part 1's).

>>> DOF, ETA, TAU, HORIZON, TARGET
(7, 10.0, 0.01, 1.0, (0.0, 7.0, 0.0))
>>> len(HOMEWORK_DAMPINGS), HOMEWORK_DAMPINGS[0], HOMEWORK_DAMPINGS[-1]
(9, 0.0, 1.0)
>>> [round(theta, 4) for theta in CONDITIONS.values()]
[0.0, 0.2618]
"""
from __future__ import annotations

import math

from .part1 import Slider, sample_count

__all__ = ["DOF", "LENGTHS", "ETA", "TAU", "HORIZON", "SAMPLES", "shown_samples", "TARGET", "IDENTITY", "A_RANK_DEFICIENT",
           "A_FULL_ROW_RANK", "B_RANK_DEFICIENT", "DEMO_DAMPING", "RANDOM_SEED", "ONE_STEP_POSTURES",
           "HOMEWORK_DAMPINGS", "CONDITIONS", "CONDITION_LABELS", "POSTURE_SLIDER",
           "DAMPING_SLIDER", "PERCENTAGE_SLIDER", "PLOT_U_DAMPING_SLIDER", "CONDITION_SINGULAR", "CONDITION_REGULAR"]

# ---------------------------------------------------------------------- the robot and its controller
#: Joints of the planar arm; every link is 1 m long (DH: θ = d = α = 0, a = 1), reach 7 m.
DOF = 7
LENGTHS = (1.0,) * DOF
#: Gain η [1/s], sampling time τ [s] and horizon T [s]: samples t = 0, τ, …, T.
ETA, TAU, HORIZON = 10.0, 0.01, 1.0
#: Samples of a run: 0, τ, …, T.
SAMPLES = sample_count(HORIZON, TAU)


def shown_samples(samples, percentage) -> int:
    """How many of ``samples`` the first ``percentage`` % of a run are: the lesson's ``plot_u`` rule
    ``round(p/100 · N)``, at least 1.

    >>> shown_samples(101, 10), shown_samples(101, 100), shown_samples(101, 0.5)
    (10, 101, 1)
    """
    if not 0 < percentage <= 100:
        raise ValueError(f"percentage = {percentage!r}: it is a share of the run in (0, 100] %")
    return max(1, min(samples, round(percentage / 100 * samples)))


#: The target t_d = 7ĵ [m]: at full reach, so the posture that reaches it is itself singular.
TARGET = (0.0, 7.0, 0.0)

# ---------------------------------------------------------------------- rank and the SVD
IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
#: A square matrix of rank 2 (two equal rows).
A_RANK_DEFICIENT = ((0.0, 0.0, 1.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0))
#: A 3×4 matrix of full row rank 3: A A† = I₃.
A_FULL_ROW_RANK = ((2.0, 0.0, 1.0, 2.0), (0.0, 0.0, 1.0, 4.0), (0.0, 1.0, 0.0, 5.0))
#: A 3×4 matrix of rank 2 (rows 1 and 3 equal): B B† ≠ I₃. The lesson's Python port typed it
#: as one 1×12 row, which has rank 1 and B B† = [[1]].
B_RANK_DEFICIENT = ((2.0, 0.0, 1.0, 2.0), (0.0, 0.0, 1.0, 4.0), (2.0, 0.0, 1.0, 2.0))
#: λ of the damped pseudo-inverse demo on B.
DEMO_DAMPING = 0.01
#: The seed of the "random posture" at which J_t has rank 2.
RANDOM_SEED = 7
#: The uniform postures θ_i = θ of the one-step test [rad].
ONE_STEP_POSTURES = (math.pi / 2, 1e-5, 1e-9)

# ---------------------------------------------------------------------- the lesson's runs and the homework
#: The homework's nine controllers: the plain pseudo-inverse (λ = 0) and eight dampings.
HOMEWORK_DAMPINGS = (0.0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1.0)
#: The homework's two starts, θ_i(0) = θ for every joint [rad]: singular, and π/12.
CONDITION_SINGULAR, CONDITION_REGULAR = "singular", "regular"
CONDITIONS = {CONDITION_SINGULAR: 0.0, CONDITION_REGULAR: math.pi / 12}
CONDITION_LABELS = {CONDITION_SINGULAR: "condition 1: θᵢ(0) = 0 (singular start)",
                    CONDITION_REGULAR: "condition 2: θᵢ(0) = π/12"}

# ---------------------------------------------------------------------- the panels' controls
#: A uniform posture θ_i = θ [rad], on a log slider (step in decades).
POSTURE_SLIDER = Slider(1e-9, math.pi / 2, 0.01, math.pi / 2)
#: The damping λ, on a log slider over the MATLAB lesson's range [1e-6, 1] (default 1).
DAMPING_SLIDER = Slider(1e-6, 1.0, 0.01, 1.0)
#: plot_u's share of the run shown [%] (the lesson: the first 10 %).
PERCENTAGE_SLIDER = Slider(1.0, 100.0, 1.0, 10.0)
#: The plot_u panel's damping λ: linear over [0, 1] (0, the plain pseudo-inverse, included).
PLOT_U_DAMPING_SLIDER = Slider(0.0, DAMPING_SLIDER.high, 0.01, 0.0)
