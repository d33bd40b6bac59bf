r"""Every number of the lesson and of its homework, once: defaults, targets, slider ranges.

The controls of the DQ Robotics lesson's live script are :class:`Slider` specifications:
range, step and default. The panels, the explorations, the benchmark and the homework checks
read them from here, so that a change of the course is one edit.

>>> CLOSED_LOOP_THETA0_SLIDER
Slider(low=-3.141592653589793, high=3.141592653589793, step=0.01, value=1.38841)
>>> HOMEWORK_TD
(0.0, 2.0, 0.0)
"""
from __future__ import annotations

import dataclasses
import math

__all__ = ["Slider", "sample_count", "L1", "TAU", "T_FINAL", "ETA", "THRESHOLD", "MAX_ITERATIONS", "PLOT_LIMITS",
           "FKM_THETA_SLIDER", "IKM_TX_SLIDER", "IKM_TY_SLIDER", "DKM_THETA_SLIDER", "DKM_THETA_DOT_SLIDER",
           "IDKM_THETA_SLIDER", "IDKM_VELOCITY_SLIDER", "OPEN_LOOP_THETA0_SLIDER", "OPEN_LOOP_TD_DOT_SLIDER",
           "CLOSED_LOOP_THETA0_SLIDER", "CLOSED_LOOP_TD_SLIDER", "CLOSED_LOOP_ETA_SLIDER",
           "CLOSED_LOOP_TD", "OPEN_LOOP_VELOCITY",
           "HOMEWORK_LENGTHS", "HOMEWORK_THETA0", "HOMEWORK_TD",
           "ETA_GRID", "TAU_GRID", "MAP_ETA_SLIDER", "MAP_TAU_SLIDER", "ANGLE_GRID_POINTS",
           "FINAL_POINT_DISTANCE_SLIDER", "DAMPING_SLIDER", "SINGULAR_TARGET_Y_SLIDER", "REDUNDANT_LENGTHS",
           "REDUNDANT_TD", "REDUNDANT_REFERENCE", "REDUNDANT_START"]


def sample_count(horizon, tau) -> int:
    """How many samples 0, τ, 2τ, … a run over [0, T] has: ``floor(T/τ) + 1``, the lessons' ``0:tau:T``
    (a T that is not a multiple of τ ends at the last sample before it; 1e-9 absorbs T/τ's rounding,
    so that 1/0.01 gives 101). The one count of every part: the planar controllers, the DH robots'
    runs and each lesson's ``SAMPLES``.

    >>> sample_count(1.0, 0.01), sample_count(1.0, 0.3), sample_count(0.0, 0.1)
    (101, 4, 1)
    """
    return math.floor(horizon / tau + 1e-9) + 1


@dataclasses.dataclass(frozen=True)
class Slider:
    """A control of the lesson: the range [low, high], the step and the default ``value``."""

    low: float
    high: float
    step: float
    value: float

    def __post_init__(self):
        if not (self.low <= self.value <= self.high and self.step > 0):
            raise ValueError(f"a slider's default must lie in its range and its step be positive: {self}")

    @property
    def range(self):
        """``(low, high)``."""
        return self.low, self.high


# ---------------------------------------------------------------------- the 1-DoF lesson
#: Link length of the lesson's robot [m].
L1 = 1.0
#: Sampling time [s].
TAU = 0.001
#: Final time of the open loop [s]: samples 0, τ, ..., 0.25 (251 of them).
T_FINAL = 0.25
#: Gain of the closed loop [1/s].
ETA = 200.0
#: The closed loop stops when the error changes by at most this much per second [m/s].
THRESHOLD = 0.01
#: The bound on a closed-loop run that never settles (steps).
MAX_ITERATIONS = 10_000
#: The robot plots show the plane [-2, 2] × [-2, 2] m (reach 1 m plus a margin).
PLOT_LIMITS = 2.0

FKM_THETA_SLIDER = Slider(-8.0, 8.0, 0.01, -2.28)                      # [rad], live
IKM_TX_SLIDER = Slider(-1.0, 1.0, 0.01, 0.02)                          # [m], live
IKM_TY_SLIDER = Slider(-1.0, 1.0, 0.01, -0.16)                         # [m], live
DKM_THETA_SLIDER = Slider(-8.0, 8.0, 0.01, -3.15)                      # [rad], live
DKM_THETA_DOT_SLIDER = Slider(-1.0, 1.0, 0.01, 0.36)                   # [rad/s], live
IDKM_THETA_SLIDER = Slider(-8.0, 8.0, 0.01, -1.06)                     # [rad], live
IDKM_VELOCITY_SLIDER = tuple(Slider(-1.0, 1.0, 0.01, v) for v in (-0.19, 0.74, -0.71))   # vx, vy, vz [m/s]
OPEN_LOOP_THETA0_SLIDER = Slider(-8.0, 8.0, 0.01, -3.58)               # [rad], on "Run controller"
OPEN_LOOP_TD_DOT_SLIDER = tuple(Slider(-5.0, 5.0, 0.01, v) for v in (3.29, 3.7, 3.5))    # [m/s]
CLOSED_LOOP_THETA0_SLIDER = Slider(-math.pi, math.pi, 0.01, 1.38841)   # [rad], on "Run controller"
CLOSED_LOOP_TD_SLIDER = tuple(Slider(-2.0, 2.0, 0.01, v) for v in (0.16, -0.78))         # tx, ty [m]
#: The defaults above as the controllers take them: the closed loop's target (tx, ty, 0) [m]
#: and the open loop's desired velocity (vx, vy, vz) [m/s].
CLOSED_LOOP_TD = (*(s.value for s in CLOSED_LOOP_TD_SLIDER), 0.0)
OPEN_LOOP_VELOCITY = tuple(s.value for s in OPEN_LOOP_TD_DOT_SLIDER)
#: The gain as a slider (not in the original lesson, which fixed η = 200 1/s).
CLOSED_LOOP_ETA_SLIDER = Slider(10.0, 1000.0, 1.0, ETA)

# ---------------------------------------------------------------------- the homework
#: The 2-DoF robot of the homework: l1 = l2 = 1 m.
HOMEWORK_LENGTHS = (1.0, 1.0)
#: Its start θ(0) [rad] and its target t_d = 2ĵ [m]: on the boundary of the workspace.
HOMEWORK_THETA0 = (0.0, math.pi / 2)
HOMEWORK_TD = (0.0, 2.0, 0.0)

# ---------------------------------------------------------------------- the explorations (notebook 03)
#: The η–τ map: log-spaced grids (first, last, points).
ETA_GRID = (10.0, 5000.0, 50)                                  # η [1/s]
TAU_GRID = (1e-4, 1e-2, 40)                                    # τ [s]
MAP_ETA_SLIDER = Slider(10.0, 5000.0, 0.01, ETA)              # log slider: step in decades
MAP_TAU_SLIDER = Slider(1e-4, 1e-2, 0.01, TAU)
#: Points per axis of the maps over joint angles in [-π, π].
ANGLE_GRID_POINTS = 121
#: The distance |t_d| of the final-point map [m].
FINAL_POINT_DISTANCE_SLIDER = Slider(0.05, 2.5, 0.05, 0.8)
#: Damping λ [m] and target height y [m] of the singularity comparison (t_d = y ĵ).
DAMPING_SLIDER = Slider(0.01, 0.5, 0.01, 0.1)
SINGULAR_TARGET_Y_SLIDER = Slider(1.5, 2.5, 0.01, 2.0)
#: The redundant 3-DoF chain: lengths [m], target [m], a bent reference posture and the
#: default start of the second run [rad] (stretched would start on a singularity).
REDUNDANT_LENGTHS = (1.0, 0.7, 0.5)
REDUNDANT_TD = (0.6, 1.2, 0.0)
REDUNDANT_REFERENCE = (0.3, 0.6, 0.9)
REDUNDANT_START = (1.5, -1.0, -1.0)
