"""Lesson 8's three scenarios as DQ Robotics' Python lesson would write them (our own code, the lesson's calls).

``LESSON8`` is one source with an ``{imports}`` slot; :func:`load` runs it with the wheel's imports
(:data:`WHEEL`) or with dqlesson's (:data:`OURS`, the only change), and returns its namespace:
``joint_limits_run()``, ``walls_run()`` and ``entry_sphere_run()`` each return the robot, the joint values
each step used (N, 7), the final q and (walls, entry sphere) the distances per step.
"""
LESSON8 = '''
from math import pi
import numpy as np
{imports}

class SevenDoFPlanarRobotDH:
    @staticmethod
    def kinematics():
        dh = np.array([np.zeros(7), np.zeros(7), np.ones(7), np.zeros(7), np.zeros(7)])
        return DQ_SerialManipulatorDH(dh)

tau = 0.01
final_time = 4
samples = int(round(final_time / tau)) + 1

def make_controller(robot):
    solver = DQ_QuadprogSolver()
    controller = DQ_ClassicQPController(robot, solver)
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(10.0)
    controller.set_damping(1.0)
    return controller, solver

def joint_limits_run():
    robot = SevenDoFPlanarRobotDH.kinematics()
    controller, solver = make_controller(robot)
    q_minus = -(pi / 8) * np.ones(7)
    q_plus = (pi / 8) * np.ones(7)
    eta_jl = 1.0
    q = np.zeros(7)
    td = 7 * j_
    history = []
    for k in range(samples):
        W = np.vstack((-np.eye(7), np.eye(7)))
        w = np.hstack((-eta_jl * (q_minus - q), eta_jl * (q_plus - q)))
        controller.set_inequality_constraint(W, w)
        u = controller.compute_setpoint_control_signal(q, vec4(td))
        history.append(q.copy())
        q = q + u * tau
    return robot, np.array(history), q

def walls_run():
    robot = SevenDoFPlanarRobotDH.kinematics()
    controller, solver = make_controller(robot)
    top_plane = -j_ - 2 * E_
    bottom_plane = j_ - 2 * E_
    eta_d = 1.0
    q = 0.01 * np.ones(7)
    td = 7 * j_
    history, distances = [], []
    n = robot.get_dim_configuration_space()
    for k in range(samples):
        W, w, ds = [], [], []
        for i in range(n):
            x_i = robot.fkm(q, i)
            J_i = robot.pose_jacobian(q, i)
            t_i = translation(x_i)
            Jt_i = DQ_Kinematics.translation_jacobian(J_i, x_i)
            Jt_i = np.hstack((Jt_i, np.zeros((4, n - i - 1))))
            for plane in (top_plane, bottom_plane):
                Jd = DQ_Kinematics.point_to_plane_distance_jacobian(Jt_i, t_i, plane)
                d = DQ_Geometry.point_to_plane_distance(t_i, plane)
                W.append(-Jd)
                w.append(eta_d * d)
                ds.append(d)
        controller.set_inequality_constraint(np.vstack(W), np.array(w))
        u = controller.compute_setpoint_control_signal(q, vec4(td))
        history.append(q.copy())
        distances.append(ds)
        q = q + u * tau
    return robot, np.array(history), q, np.array(distances)

def entry_sphere_run():
    robot = SevenDoFPlanarRobotDH.kinematics()
    robot.set_effector(1 + 0.5 * E_ * 2 * i_)
    controller, solver = make_controller(robot)
    p = 5 * j_
    d_safe = 0.25
    D_safe = d_safe ** 2
    eta_d = 1.0
    q = (pi / 8) * np.ones(7)
    td = -1 * i_ + 4 * j_
    history, distances = [], []
    for k in range(samples):
        x = robot.fkm(q)
        Jx = robot.pose_jacobian(q)
        t = translation(x)
        r = rotation(x)
        l = Ad(r, i_)
        l_dq = l + E_ * cross(t, l)
        Jl = DQ_Kinematics.line_jacobian(Jx, x, i_)
        Jlp = DQ_Kinematics.line_to_point_distance_jacobian(Jl, l_dq, p)
        D = DQ_Geometry.point_to_line_squared_distance(p, l_dq)
        controller.set_inequality_constraint(Jlp, np.array([eta_d * (D_safe - D)]))
        u = controller.compute_setpoint_control_signal(q, vec4(td))
        history.append(q.copy())
        distances.append(np.sqrt(D))
        q = q + u * tau
    return robot, np.array(history), q, np.array(distances)
'''

WHEEL = """from dqrobotics import *
from dqrobotics.utils import DQ_Geometry
from dqrobotics.robot_control import ControlObjective, DQ_ClassicQPController
from dqrobotics.robot_modeling import DQ_Kinematics, DQ_SerialManipulatorDH
from dqrobotics.solvers import DQ_QuadprogSolver"""
OURS = "from dqlesson.robotics import *"


def load(imports):
    """The namespace of :data:`LESSON8` run with ``imports``."""
    ns = {}
    exec(LESSON8.format(imports=imports), ns)
    return ns
