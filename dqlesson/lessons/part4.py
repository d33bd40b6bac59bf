r"""Every number of lesson 8 ("Optimization-based Robot Control": QP control of the 7-DoF planar arm under
joint limits, two walls and an entry sphere), once.

Points and directions are (x, y, z) [m]; a plane is (its unit normal, its offset d) for
:math:`n_\pi + \varepsilon d_\pi`, the plane :math:`\langle p, n_\pi\rangle = d_\pi`.

>>> DOF, ETA, DAMPING, TAU, HORIZON, SAMPLES
(7, 10.0, 1.0, 0.01, 4.0, 401)
>>> round(JOINT_LIMIT, 4), ETA_JL, ETA_D, D_SAFE
(0.3927, 1.0, 1.0, 0.25)
>>> WALLS
(((0.0, -1.0, 0.0), -2.0), ((0.0, 1.0, 0.0), -2.0))
"""
from __future__ import annotations

import math

from .part1 import Slider, sample_count

__all__ = ["DOF", "LENGTHS", "ETA", "DAMPING", "TAU", "HORIZON", "SAMPLES", "JOINT_LIMIT", "ETA_JL",
           "JOINT_LIMITS_START", "JOINT_LIMITS_TARGET", "WALLS", "WALL_NAMES", "ETA_D", "WALLS_START",
           "WALLS_TARGET", "INCISION", "D_SAFE", "SHAFT_LENGTH", "SPHERE_START", "SPHERE_TARGET",
           "DEMO_POSTURE", "HALF_WIDTH_SLIDER", "CONSTRAINT_ETA_SLIDER", "TARGET_X_SLIDER", "TARGET_Y_SLIDER", "TOP_WALL_SLIDER",
           "BOTTOM_WALL_SLIDER", "D_SAFE_SLIDER", "INCISION_X_SLIDER", "INCISION_Y_SLIDER", "VS050_DH", "VS050_SHAFT",
           "VS050_START", "HOMEWORK_TAU", "HOLD_TIME", "HOLD_STEPS", "CUBE_CENTRE", "CUBE_HALF", "CUBE_TARGETS",
           "SPHERE_CENTRE", "SPHERE_RADIUS", "SPHERE_TARGETS"]

# ---------------------------------------------------------------------- the robot and the controller
#: Joints of the planar arm; every link 1 m (DH: θ = d = α = 0, a = 1), all revolute.
DOF = 7
LENGTHS = (1.0,) * DOF
#: DQ_ClassicQPController's gain η [1/s] and damping (DQ Robotics' d in H = JᵀJ + d I; d = 1 = λ² here).
ETA, DAMPING = 10.0, 1.0
#: Sampling time τ [s] and horizon T [s]: samples t = 0, τ, …, T.
TAU, HORIZON = 0.01, 4.0
SAMPLES = sample_count(HORIZON, TAU)

# ---------------------------------------------------------------------- joint limits
#: Every joint in [−π/8, π/8] [rad]; η_JL [1/s] (the lesson uses 1 without naming it).
JOINT_LIMIT = math.pi / 8
ETA_JL = 1.0
#: q(0) = 0 (every joint) and t_d = 7ĵ, out of reach within the limits.
JOINT_LIMITS_START = 0.0
JOINT_LIMITS_TARGET = (0.0, 7.0, 0.0)

# ---------------------------------------------------------------------- the distance Jacobians
#: A posture at which the notebook compares each distance Jacobian with a finite difference [rad].
DEMO_POSTURE = (0.3, -0.2, 0.4, 0.1, -0.3, 0.5, 0.2)

# ---------------------------------------------------------------------- the walls
#: The top wall y = 2 (normal −ĵ) and the bottom wall y = −2 (normal ĵ): normals toward the robot.
WALLS = (((0.0, -1.0, 0.0), -2.0), ((0.0, 1.0, 0.0), -2.0))
WALL_NAMES = ("top", "bottom")
#: The VFIs' gain η_d [1/s] (walls and entry sphere).
ETA_D = 1.0
#: q(0) = 0.01 (every joint) [rad], t_d = 7ĵ (beyond the top wall).
WALLS_START = 0.01
WALLS_TARGET = (0.0, 7.0, 0.0)

# ---------------------------------------------------------------------- the entry sphere
#: The incision point p = 5ĵ and the safe radius d_safe [m].
INCISION = (0.0, 5.0, 0.0)
D_SAFE = 0.25
#: A shaft of 2 m along the last link's x axis: the effector 1 + ½ε(2î); the shaft's line runs along î.
SHAFT_LENGTH = 2.0
#: q(0) = π/8 (every joint) [rad], t_d = −î + 4ĵ for the shaft's tip.
SPHERE_START = math.pi / 8
SPHERE_TARGET = (-1.0, 4.0, 0.0)

# ---------------------------------------------------------------------- the panels' controls
#: The joint limits' half-width q⁺ = −q⁻ [rad]: π/16 … π/2 in steps of π/64 (π/8, the lesson's, on the grid).
HALF_WIDTH_SLIDER = Slider(math.pi / 16, math.pi / 2, math.pi / 64, JOINT_LIMIT)
#: The constraints' gain, η_JL (joint limits) or η_d (VFIs) [1/s] (the lesson's 1 for both).
CONSTRAINT_ETA_SLIDER = Slider(0.1, 5.0, 0.1, 1.0)
#: The target's x and y [m] (the lesson's 7ĵ for the joint limits and the walls).
TARGET_X_SLIDER = Slider(-7.0, 7.0, 0.1, 0.0)
TARGET_Y_SLIDER = Slider(-7.0, 7.0, 0.1, 7.0)
#: The walls' heights y [m]; the ranges reach past the arm at q(0) (a wall on the wrong side of the start is
#: refused with a message).
TOP_WALL_SLIDER = Slider(-1.0, 5.0, 0.05, -WALLS[0][1])
BOTTOM_WALL_SLIDER = Slider(-5.0, 1.0, 0.05, WALLS[1][1])
#: The entry sphere's radius d_safe [m] and the incision point's x, y [m].
D_SAFE_SLIDER = Slider(0.05, 1.0, 0.01, D_SAFE)
INCISION_X_SLIDER = Slider(-3.0, 3.0, 0.05, INCISION[0])
INCISION_Y_SLIDER = Slider(2.0, 7.0, 0.05, INCISION[1])

# ---------------------------------------------------------------------- homework 06b (the Denso VS050)
#: The VS050's standard DH rows θ, d [m], a [m], α (six revolute joints), one tuple per row of the table.
VS050_DH = ((-math.pi, math.pi / 2, -math.pi / 2, 0.0, math.pi, 0.0),
            (0.345, 0.0, 0.0, 0.255, 0.0, 0.07),
            (0.0, 0.25, 0.01, 0.0, 0.0, 0.0),
            (math.pi / 2, 0.0, -math.pi / 2, math.pi / 2, math.pi / 2, 0.0))
#: The shaft [m] along the last joint's z axis: the effector 1 + ½ε(0.2k̂); the tool tip is its end.
VS050_SHAFT = 0.2
#: q(0) of both homework runs [rad].
VS050_START = (0.0, math.pi / 3, math.pi / 3, 0.0, math.pi / 3, 0.0)
#: Each target is held for HOLD_STEPS steps of τ = HOMEWORK_TAU (4 s): the q before each step is stored,
#: 4 × 400 = 1600 rows (1601 with the q after the last step).
HOMEWORK_TAU, HOLD_TIME = 0.01, 4.0
HOLD_STEPS = round(HOLD_TIME / HOMEWORK_TAU)
#: The 5 cm cube the tool tip stays in: centre p₁ and half side [m]; its four targets (x, y, z) [m].
CUBE_CENTRE, CUBE_HALF = (0.45, 0.0, 0.08), 0.025
CUBE_TARGETS = ((0.60, 0.0, 0.08), (0.20, 0.0, 0.15), (0.45, 0.0, 0.08), (0.45, 0.0, 0.0))
#: The entry sphere the shaft's line stays in: centre p₂ and radius [m]; its four targets for the tip [m].
SPHERE_CENTRE, SPHERE_RADIUS = (0.45, 0.0, 0.2), 0.005
SPHERE_TARGETS = ((0.45, 0.0, 0.03), (0.48, 0.0, 0.03), (0.41, 0.0, 0.03), (0.40, 0.0, 0.01))
