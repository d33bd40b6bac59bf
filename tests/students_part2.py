"""A class of students for Part 2's homework (notebook 04b), written as the code they would type.

A student is the notebook's code cells: the given cell (``GIVEN``, which the grader may rewrite),
the class cell, the references cell and the loop cell. ``RIGHT`` holds right styles, ``MISTAKES``
the usual mistakes, each with the part that must fail and the words its cause must contain.
:func:`namespace` runs a student's cells as a notebook would (a cell that raises stops there),
with the given values replaced when ``given`` is passed, as the grader's variations do.
"""
from __future__ import annotations

import dataclasses
import re

IMPORTS = """
import math

import numpy as np

from dqlesson import DQ, E_, i_, j_, k_, P, translation, vec4, vec8
from dqlesson.robotics import DQ_SerialManipulatorDH, DQ_PseudoinverseController, ControlObjective
"""

GIVEN = """
n = 7
q_init = np.full(n, math.pi / 8)
target_position = [5.0, 2.0]
target_turn = -math.pi / 4
eta = 5.0
tau = 0.01
T = 1.0
"""

CLASS = """
class NDofPlanarRobotDH:
    @staticmethod
    def kinematics(n):
        dh = np.zeros((5, n))
        dh[2, :] = 1.0
        return DQ_SerialManipulatorDH(dh)
"""

REFS = """
t_d = target_position[0] * i_ + target_position[1] * j_
r_d = math.cos(target_turn / 2) + k_ * math.sin(target_turn / 2)
x_d = r_d + 0.5 * E_ * t_d * r_d
robot = NDofPlanarRobotDH.kinematics(n)
"""

LOOP = """
def run_controller(robot, objective, target):
    reference = vec8(target) if objective == ControlObjective.Pose else vec4(target)
    controller = DQ_PseudoinverseController(robot)
    controller.set_control_objective(objective)
    controller.set_gain(eta)
    controller.set_damping(0.0)
    q = q_init.copy()
    stored_q = []
    for time in np.arange(0.0, T + tau / 2, tau):
        u = controller.compute_setpoint_control_signal(q, reference)
        stored_q.append(q)
        q = q + tau * u
    return np.array(stored_q)


translation_history = run_controller(robot, ControlObjective.Translation, t_d)
rotation_history = run_controller(robot, ControlObjective.Rotation, r_d)
pose_history = run_controller(robot, ControlObjective.Pose, x_d)
"""

#: A loop with the law written out (numpy's pinv), for the mistakes only such a loop makes: LAW is the step.
OWN_LAW = """
def run_controller(robot, objective, target):
    q = np.array(q_init, dtype=float)
    J0 = None
    stored_q = []
    for time in np.arange(0.0, T + tau / 2, tau):
        x = robot.fkm(q)
        J_x = robot.pose_jacobian(q)
        if objective == ControlObjective.Translation:
            y, y_d, J = vec4(translation(x)), vec4(target), robot.translation_jacobian(J_x, x)
            J_other = J_x[:4]
        elif objective == ControlObjective.Rotation:
            y, y_d, J = vec4(P(x)), vec4(target), J_x[:4]
            J_other = robot.translation_jacobian(J_x, x)
        else:
            y, y_d, J = vec8(x), vec8(target), J_x
            J_other = J_x
        J0 = J if J0 is None else J0
        stored_q.append(q)
        LAW
    return np.array(stored_q)


translation_history = run_controller(robot, ControlObjective.Translation, t_d)
rotation_history = run_controller(robot, ControlObjective.Rotation, r_d)
pose_history = run_controller(robot, ControlObjective.Pose, x_d)
"""

RIGHT_LAW = "q = q - tau * eta * np.linalg.pinv(J) @ (y - y_d)"

WHEEL = """
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH
from dqrobotics.robot_control import DQ_PseudoinverseController as WheelController
from dqrobotics.robot_control import ControlObjective as WheelObjective
"""


@dataclasses.dataclass(frozen=True)
class Student:
    """One student's cells (``None``: the right one) and, for a mistake, what must fail and why."""

    name: str
    cls: str = CLASS
    refs: str = REFS
    loop: str = LOOP
    prelude: str = ""
    part: str | None = None          # the part that fails (PARTS' key)
    words: tuple = ()                # the cause's words, in that part's report
    passes: tuple = ()               # parts that must pass despite the mistake (one mistake costs once)

    def cells(self):
        return [IMPORTS + self.prelude, GIVEN, self.cls, self.refs, self.loop]


def edit(text, old, new):
    """``text`` with ``old`` replaced by ``new`` (which must be there: a typo in a student fails loudly)."""
    if old not in text:
        raise ValueError(f"{old!r} is not in the cell")
    return text.replace(old, new)


def law(step):
    return OWN_LAW.replace("LAW", step)


def table_class(body):
    return "class NDofPlanarRobotDH:\n    @staticmethod\n    def kinematics(n):\n" + body


RIGHT = [
    Student("the solution"),
    Student("class method, a list of int rows", cls="""
class NDofPlanarRobotDH:
    @classmethod
    def kinematics(cls, n):
        return DQ_SerialManipulatorDH([[0] * n, [0] * n, [1] * n, [0] * n, [0] * n])
"""),
    Student("an instance method with a stored length", cls="""
class NDofPlanarRobotDH:
    def __init__(self, length=1.0):
        self.length = length

    def kinematics(self, n):
        return DQ_SerialManipulatorDH(np.vstack([np.zeros(n), np.zeros(n), np.full(n, self.length),
                                                 np.zeros(n), np.zeros(n)]))
""", refs=edit(REFS, "NDofPlanarRobotDH.kinematics(n)", "NDofPlanarRobotDH().kinematics(n)")),
    Student("one row per joint, transposed", cls=table_class(
        "        joints = [[0.0, 0.0, 1.0, 0.0, 0] for _ in range(n)]\n"
        "        return DQ_SerialManipulatorDH(np.array(joints).T)\n")),
    Student("DQ Robotics' DQ_SerialManipulatorDH with dqlesson's controller", prelude=WHEEL, cls=table_class(
        "        dh = np.zeros((5, n))\n        dh[2, :] = 1.0\n        return WheelDH(dh)\n")),
    Student("DQ Robotics' robot and controller", prelude=WHEEL + "from dqrobotics import vec4 as wvec4, vec8 as wvec8\n",
            cls=table_class("        dh = np.zeros((5, n))\n        dh[2, :] = 1.0\n        return WheelDH(dh)\n"),
            loop=edit(edit(edit(LOOP, "controller = DQ_PseudoinverseController(robot)",
                                "controller = WheelController(robot)"),
                           "controller.set_control_objective(objective)",
                           "controller.set_control_objective({ControlObjective.Translation: WheelObjective.Translation,"
                           " ControlObjective.Rotation: WheelObjective.Rotation,"
                           " ControlObjective.Pose: WheelObjective.Pose}[objective])"),
                      "q = q_init.copy()", "q = np.array(q_init, dtype=float)")),
    Student("a sympy DH table", prelude="import sympy\n", cls=table_class(
        "        return DQ_SerialManipulatorDH(sympy.Matrix([[0] * n, [0] * n, [1] * n, [0] * n, [0] * n]))\n")),
    Student("a while loop with a counter", loop=edit(LOOP, """    for time in np.arange(0.0, T + tau / 2, tau):
        u = controller.compute_setpoint_control_signal(q, reference)
        stored_q.append(q)
        q = q + tau * u""", """    k = 0
    while k * tau <= T + 1e-9:
        u = controller.compute_setpoint_control_signal(q, reference)
        stored_q.append(q)
        q = q + tau * u
        k += 1""")),
    Student("range over the sample count", loop=edit(LOOP, "for time in np.arange(0.0, T + tau / 2, tau):",
                                                     "for k in range(round(T / tau) + 1):")),
    Student("a copy stored, then q += τu", loop=edit(edit(LOOP, "stored_q.append(q)", "stored_q.append(q.copy())"),
                                                      "q = q + tau * u", "q += tau * u")),
    Student("the law written out with numpy's pinv", loop=law(RIGHT_LAW)),
    Student("float32 histories", loop=edit(LOOP, "return np.array(stored_q)",
                                            "return np.array(stored_q, dtype=np.float32)")),
    Student("one column per step", loop=edit(LOOP, "return np.array(stored_q)", "return np.array(stored_q).T")),
    Student("the q after the last step kept too", loop=edit(LOOP, "    return np.array(stored_q)",
                                                            "    stored_q.append(q)\n    return np.array(stored_q)")),
    Student("a list of lists", loop=edit(edit(LOOP, "stored_q.append(q)", "stored_q.append(list(q))"),
                                         "return np.array(stored_q)", "return stored_q")),
    Student("a list of tuples", loop=edit(edit(LOOP, "stored_q.append(q)", "stored_q.append(tuple(q))"),
                                          "return np.array(stored_q)", "return stored_q")),
    Student("r_d by the exponential", prelude="from dqlesson.dq import exp\n",
            refs=edit(REFS, "r_d = math.cos(target_turn / 2) + k_ * math.sin(target_turn / 2)",
                      "r_d = exp(0.5 * target_turn * k_)")),
    Student("t_d from its coefficients, x_d with the ½ written first",
            refs=edit(edit(REFS, "t_d = target_position[0] * i_ + target_position[1] * j_",
                           "t_d = DQ([0, target_position[0], target_position[1], 0])"),
                      "x_d = r_d + 0.5 * E_ * t_d * r_d", "x_d = r_d + E_ * 0.5 * t_d * r_d")),
    Student("the task variables by the DQ's methods",
            loop=edit(LOOP, "reference = vec8(target) if objective == ControlObjective.Pose else vec4(target)",
                      "reference = target.vec8() if objective is ControlObjective.Pose else target.vec4()")),
    Student("the DH table built in a loop", cls=table_class(
        "        rows = [[], [], [], [], []]\n        for _ in range(n):\n"
        "            for row, value in zip(rows, (0.0, 0.0, 1.0, 0.0, 0.0)):\n                row.append(value)\n"
        "        return DQ_SerialManipulatorDH(rows)\n")),
    Student("the q's kept as rows of a preallocated array", loop=edit(edit(edit(LOOP, "stored_q = []",
                                                                        "stored_q = np.zeros((101, 7))"),
                                                                   "for time in np.arange(0.0, T + tau / 2, tau):",
                                                                   "for k in range(101):"),
                                                              "stored_q.append(q)", "stored_q[k] = q")),
    Student("float32 arithmetic in the loop", loop=edit(edit(LOOP, "q = q_init.copy()",
                                                             "q = np.asarray(q_init, dtype=np.float32)"),
                                                        "q = q + tau * u", "q = (q + tau * u).astype(np.float32)")),
]

CLASS_PART, T_PART, R_PART, P_PART = "robot_class", "translation_control", "rotation_control", "pose_control"
CONTROLS = (T_PART, R_PART, P_PART)


def _class(row_edit):
    return table_class("        dh = np.zeros((5, n))\n" + row_edit + "        return DQ_SerialManipulatorDH(dh)\n")


MISTAKES = [
    # the class (and loops run with it: right for that robot, so they keep their points)
    Student("the lengths in the d row", cls=_class("        dh[1, :] = 1.0\n"), part=CLASS_PART,
            words=("lengths in the d row",), passes=CONTROLS),
    Student("a and α swapped", cls=_class("        dh[3, :] = 1.0\n"), part=CLASS_PART, words=("a and α swapped",)),
    Student("π/8 in the θ row", cls=_class("        dh[2, :] = 1.0\n        dh[0, :] = math.pi / 8\n"),
            part=CLASS_PART, words=("θ row holds π/8",)),
    Student("π/8 in the α row (α for θ)", cls=_class("        dh[2, :] = 1.0\n        dh[3, :] = math.pi / 8\n"),
            part=CLASS_PART, words=("α row holds π/8",)),
    Student("prismatic joints", cls=_class("        dh[2, :] = 1.0\n        dh[4, :] = 1\n"), part=CLASS_PART,
            words=("prismatic",)),
    Student("modified DH", prelude="from dqrobotics.robot_modeling import DQ_SerialManipulatorMDH\n",
            cls=table_class("        dh = np.zeros((5, n))\n        dh[2, :] = 1.0\n"
                            "        return DQ_SerialManipulatorMDH(dh)\n"),
            part=CLASS_PART, words=("modified DH",)),
    Student("lengths 1, 2, …, n", cls=_class("        dh[2, :] = np.arange(1, n + 1)\n"), part=CLASS_PART,
            words=("1, 2, …, n",)),
    Student("links of 0.5 m", cls=_class("        dh[2, :] = 0.5\n"), part=CLASS_PART, words=("links of 0.5 m",)),
    Student("the table transposed", cls=table_class("        dh = np.zeros((n, 5))\n        dh[:, 2] = 1.0\n"
                                                    "        return DQ_SerialManipulatorDH(dh)\n"),
            part=CLASS_PART, words=("5 × n table",)),
    Student("n ignored", cls=table_class("        dh = np.zeros((5, 7))\n        dh[2, :] = 1.0\n"
                                         "        return DQ_SerialManipulatorDH(dh)\n"),
            part=CLASS_PART, words=("with 7 joints",)),
    Student("the table returned, not the robot", cls=table_class("        dh = np.zeros((5, n))\n"
                                                                 "        dh[2, :] = 1.0\n        return dh\n"),
            refs=edit(REFS, "robot = NDofPlanarRobotDH.kinematics(n)", "robot = DQ_SerialManipulatorDH("
                      "NDofPlanarRobotDH.kinematics(n))"),
            part=CLASS_PART, words=("no fkm method",)),
    Student("kinematics without self or staticmethod", cls="""
class NDofPlanarRobotDH:
    def kinematics(n):
        dh = np.zeros((5, n))
        dh[2, :] = 1.0
        return DQ_SerialManipulatorDH(dh)
""", refs=edit(REFS, "robot = NDofPlanarRobotDH.kinematics(n)", "robot = NDofPlanarRobotDH.kinematics(7)"),
            part=CLASS_PART, words=("TypeError",)),
    # the loops' law
    Student("η = 10", loop=edit(LOOP, "controller.set_gain(eta)", "controller.set_gain(10.0)"), part=T_PART,
            words=("η = 10", "τ = 0.01 s is right")),
    Student("η = 0.5", loop=edit(LOOP, "controller.set_gain(eta)", "controller.set_gain(0.5)"), part=T_PART,
            words=("η = 0.5",)),
    Student("η = 50 (a typo)", loop=edit(LOOP, "controller.set_gain(eta)", "controller.set_gain(50.0)"), part=T_PART,
            words=("η = 50",)),
    Student("η and τ swapped in the controller", loop=edit(LOOP, "controller.set_gain(eta)",
                                                           "controller.set_gain(tau)"),
            part=T_PART, words=("η = 0.01", "swapped")),
    Student("x_d − x, the error's sign", loop=law("q = q - tau * eta * np.linalg.pinv(J) @ (y_d - y)"), part=T_PART,
            words=("sign is flipped",)),
    Student("τ left out", loop=edit(LOOP, "q = q + tau * u", "q = q + u"), part=T_PART, words=("τ is left out",)),
    Student("q replaced by τu", loop=edit(LOOP, "q = q + tau * u", "q = tau * u"), part=T_PART,
            words=("replaced by τu",)),
    Student("the same array appended", loop=edit(LOOP, "q = q + tau * u", "q += tau * u"), part=T_PART,
            words=("same array", "q.copy()")),
    Student("q never integrated", loop=edit(LOOP, "q = q + tau * u", "q_next = q + tau * u"), part=T_PART,
            words=("q never changes",)),
    Student("q(0) stored twice", loop=edit(LOOP, "    stored_q = []\n", "    stored_q = [q]\n"), part=T_PART,
            words=("stored twice",)),
    Student("degrees", loop=edit(LOOP, "stored_q.append(q)", "stored_q.append(np.degrees(q))"), part=T_PART,
            words=("degrees",)),
    Student("u stored as q", loop=edit(LOOP, "stored_q.append(q)", "stored_q.append(u)"), part=T_PART,
            words=("control signals u",)),
    Student("q stored after the update", loop=edit(LOOP, "        stored_q.append(q)\n        q = q + tau * u",
                                                   "        q = q + tau * u\n        stored_q.append(q)"),
            part=T_PART, words=("after the first update",)),
    Student("a sample dropped", loop=edit(edit(LOOP, "for time in np.arange(0.0, T + tau / 2, tau):",
                                               "for k, time in enumerate(np.arange(0.0, T + tau / 2, tau)):"),
                                          "        stored_q.append(q)\n",
                                          "        if k != 50:\n            stored_q.append(q)\n"),
            part=T_PART, words=("a sample is missing",)),
    Student("a horizon one step short", loop=edit(LOOP, "np.arange(0.0, T + tau / 2, tau)", "np.arange(0.0, T, tau)"),
            part=T_PART, words=("100 rows",)),
    Student("a damping of 0.1", loop=edit(LOOP, "controller.set_damping(0.0)", "controller.set_damping(0.1)"),
            part=T_PART, words=("damped pseudo-inverse",)),
    Student("a damping of 0.37 (any λ is read from the steps)",
            loop=edit(LOOP, "controller.set_damping(0.0)", "controller.set_damping(0.37)"),
            part=T_PART, words=("damped pseudo-inverse",)),
    Student("Jᵀ for J⁺", loop=law("q = q - tau * eta * J.T @ (y - y_d)"), part=T_PART, words=("Jᵀ",)),
    Student("the Jacobian of q(0) only", loop=law("q = q - tau * eta * np.linalg.pinv(J0) @ (y - y_d)"), part=T_PART,
            words=("computed once",)),
    Student("the rotation Jacobian for the translation one",
            loop=law("q = q - tau * eta * np.linalg.pinv(J_other) @ (y - y_d)"), part=T_PART,
            words=("rotation Jacobian",)),
    Student("the rotation objective for translation",
            loop=edit(LOOP, "translation_history = run_controller(robot, ControlObjective.Translation, t_d)",
                      "translation_history = run_controller(robot, ControlObjective.Rotation, r_d)"),
            part=T_PART, words=("rotation objective",)),
    Student("t_d with x and y swapped", refs=edit(REFS, "t_d = target_position[0] * i_ + target_position[1] * j_",
                                                  "t_d = target_position[1] * i_ + target_position[0] * j_"),
            part=T_PART, words=("x and y swapped",)),
    Student("pseudoinverse_control_run's q", prelude="from dqlesson.robotics import pseudoinverse_control_run\n",
            loop=LOOP + "translation_history = pseudoinverse_control_run(robot, q_init, vec4(t_d), "
                        "ControlObjective.Translation, gain=eta).q\n", part=T_PART, words=("dqlesson's own",)),
    Student("poses stored", loop=edit(edit(LOOP, "stored_q.append(q)", "stored_q.append(robot.fkm(q))"),
                                      "return np.array(stored_q)", "return stored_q"),
            part=T_PART, words=("dual quaternions",)),
    Student("numbers rounded from a printout", loop=LOOP + "translation_history = np.round(translation_history, 3)\n",
            part=T_PART, words=("3 decimals",)),
    # the references
    Student("r_d as a −π/8 turn", refs=edit(REFS, "r_d = math.cos(target_turn / 2) + k_ * math.sin(target_turn / 2)",
                                            "r_d = math.cos(target_turn / 4) + k_ * math.sin(target_turn / 4)"),
            part=R_PART, words=("a quaternion holds half the angle",)),
    Student("r_d without the half angle", refs=edit(REFS, "r_d = math.cos(target_turn / 2) + k_ * "
                                                          "math.sin(target_turn / 2)",
                                                    "r_d = math.cos(target_turn) + k_ * math.sin(target_turn)"),
            part=R_PART, words=("a quaternion holds half the angle",)),
    Student("r_d turning the other way", refs=edit(REFS, "k_ * math.sin(target_turn / 2)",
                                                   "k_ * math.sin(-target_turn / 2)"),
            part=R_PART, words=("the other way",)),
    Student("x_d without ½", refs=edit(REFS, "x_d = r_d + 0.5 * E_ * t_d * r_d", "x_d = r_d + E_ * t_d * r_d"),
            part=P_PART, words=("the ½ is missing",)),
    Student("x_d without ε (the law written out: dqlesson's controller refuses a non-unit x_d)",
            refs=edit(REFS, "x_d = r_d + 0.5 * E_ * t_d * r_d", "x_d = r_d + 0.5 * t_d * r_d"), loop=law(RIGHT_LAW),
            part=P_PART, words=("the ε is missing",)),
    Student("x_d with r_d t_d", refs=edit(REFS, "x_d = r_d + 0.5 * E_ * t_d * r_d", "x_d = r_d + 0.5 * E_ * r_d * t_d"),
            part=P_PART, words=("rotated frame",)),
    Student("x_d without r_d in the dual part", refs=edit(REFS, "x_d = r_d + 0.5 * E_ * t_d * r_d",
                                                          "x_d = r_d + 0.5 * E_ * t_d"),
            part=P_PART, words=("product with r_d is missing",)),
    Student("the invariant pose error", prelude="from dqlesson.dq import hamiplus8, conj\n", loop=law(
        "q = q - tau * eta * np.linalg.pinv(hamiplus8(conj(target)) @ J) @ (vec8(conj(target) * x) - vec8(DQ([1])))"
        " if objective == ControlObjective.Pose else q - tau * eta * np.linalg.pinv(J) @ (y - y_d)"),
            part=P_PART, words=("invariant error",)),
]

_ASSIGNMENT = re.compile(r"^(\w+) = .*$", re.M)


def given_cell(given=None):
    """The given cell with ``given``'s values written in, as the grader rewrites it."""
    if not given:
        return GIVEN
    return _ASSIGNMENT.sub(lambda m: f"{m.group(1)} = {given[m.group(1)]!r}" if m.group(1) in given else m.group(0),
                           GIVEN)


def namespace(student, given=None):
    """The names a student's notebook defines, its cells run in order (a cell that raises stops the rest)."""
    names = {"__name__": "__main__"}
    cells = student.cells()
    cells[1] = given_cell(given)
    for cell in cells:
        try:
            exec(compile(cell, f"<{student.name}>", "exec"), names)
        except Exception:  # noqa: BLE001 - a student's cell that raises is what a notebook shows
            break
    return names
