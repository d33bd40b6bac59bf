"""dqlesson's own answers to Parts 3 and 4's homeworks: Part 3's damping runs (and Part 4's constraints
and QP step, for the judge's robot) the judges compare with. Part 2's judge needs no reference run: it
checks each step against the law.

The class grader withholds this module from the student's kernel (``HOMEWORK.withheld``); the
judges import it outside the kernel. In a notebook, the runs of dqlesson's controllers are refused
as a student's work by their origin (:func:`dqlesson.robotics.made_by_a_run`).

>>> errors, controls = damping_runs(0.0)          # from θᵢ(0) = 0, the nine dampings of the homework
>>> errors.shape, controls.shape
((9, 101), (9, 101))
"""
from __future__ import annotations

import functools

import numpy as np

from .. import lessons
from .. import robotics

__all__ = ["damping_runs", "cube_planes", "cube_constraints",
           "sphere_constraint", "qp_step"]


@functools.lru_cache(maxsize=32)
def damping_runs(start, gain=lessons.part3.ETA, tau=lessons.part3.TAU, horizon=lessons.part3.HORIZON,
                 dampings=lessons.part3.HOMEWORK_DAMPINGS):
    """Part 3's nine runs from θᵢ(0) = ``start``: (error norms, control norms), each (len(dampings), N),
    known by origin as dqlesson's (:func:`dqlesson.robotics.mark_as_run`): in a notebook, a student's
    answer that is these arrays is refused."""
    batch = robotics.pseudoinverse_control_run(robotics.planar_robot_dh(lessons.part3.LENGTHS),
                                               [float(start)] * lessons.part3.DOF,
                                               np.array([0.0, *lessons.part3.TARGET]),
                                               robotics.ControlObjective.Translation, gain=gain,
                                               damping=np.array(dampings, dtype=float), tau=tau, horizon=horizon)
    runs = [batch.run(b) for b in range(len(dampings))]
    norms = (np.array([r.error_norm for r in runs]), np.array([r.control_norm for r in runs]))
    robotics.mark_as_run(*norms)
    return norms


# ---------------------------------------------------------------------- Part 4: the VS050 homework
def cube_planes(centre=lessons.part4.CUBE_CENTRE, half=lessons.part4.CUBE_HALF):
    """The cube's six faces as planes n + ε d with inward normals (−x, +x, −y, +y, −z, +z faces)."""
    planes = []
    for axis in range(3):
        for side in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = -side                       # the face at centre + side·half looks back inward
            point = np.array(centre, dtype=float)
            point[axis] += side * half
            planes.append(robotics.DQ([0.0, *normal]) + robotics.E_ * float(point @ normal))
    return planes


def cube_constraints(robot, q, eta_d, planes=None):
    """The six point-to-plane VFIs that keep the tool tip in the cube: W (6, 6), w (6,), −J_d u ≤ η_d d."""
    from ..geometry import DQ_Geometry, DQ_Kinematics  # with the constraints below: Part 4's judge only
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    t, Jt = robotics.translation(x), DQ_Kinematics.translation_jacobian(J, x)
    planes = cube_planes() if planes is None else planes
    W = [-np.asarray(DQ_Kinematics.point_to_plane_distance_jacobian(Jt, t, plane), float).ravel() for plane in planes]
    w = [eta_d * DQ_Geometry.point_to_plane_distance(t, plane) for plane in planes]
    return np.array(W).reshape(len(planes), -1), np.array(w, dtype=float)


def sphere_constraint(robot, q, eta_d, direction=robotics.k_):
    """The line-to-point VFI (safe zone, squared distances) that keeps the shaft's line within the entry
    sphere: W (1, 6), w (1,), J_lp u ≤ η_d (D_safe − D); the shaft runs along the effector's k̂ (``direction``
    another axis, for the judge's catalogue of slips)."""
    from ..constraints import entry_sphere_constraint  # here: withheld from Part 4's grading kernel
    return entry_sphere_constraint(robot, q, robotics.DQ([0.0, *lessons.part4.SPHERE_CENTRE]),
                                   lessons.part4.SPHERE_RADIUS, eta_d, direction=direction)


def qp_step(robot, q, target, W, w, eta, damping):
    """τ-free step of the law: the QP controller's u at q for the tip's target (x, y, z) under W u ≤ w."""
    controller = robotics.DQ_ClassicQPController(robot, _SOLVER)
    controller.set_control_objective(robotics.ControlObjective.Translation)
    controller.set_gain(eta)
    controller.set_damping(damping)
    controller.set_inequality_constraint(W, w)
    return controller.compute_setpoint_control_signal(q, np.array([0.0, *target]))


_SOLVER = robotics.DQ_QuadprogSolver()
