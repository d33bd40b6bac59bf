"""A class of students for Part 4's homework (notebook 06b), written as the code they would type.

A student is the notebook's code cells: the given cell (imports and the task's numbers), the class
``VS050RobotDH``, the gains they chose, ``cube_constraints``, ``sphere_constraint``, the loop ``run`` and
the two runs. ``RIGHT`` holds right styles, ``MISTAKES`` the usual mistakes, each with the part that must
fail and the words its cause must contain. A run costs seconds, so a student whose style or mistake
lies outside the loop keeps only the runs it needs (``runs``); :func:`namespace` runs a student's cells
as a notebook would (a cell that raises stops there) and keeps the namespaces it made.
"""
from __future__ import annotations

import dataclasses
import functools

GIVEN = """
import math

import numpy as np

from dqlesson import DQ, E_, i_, j_, k_, translation, vec4, Ad, cross
from dqlesson.robotics import (ControlObjective, DQ_ClassicQPController, DQ_Geometry, DQ_Kinematics,
                               DQ_QuadprogSolver, DQ_SerialManipulatorDH)

pi = math.pi
tau = 0.01
q_init = np.array([0.0, pi / 3, pi / 3, 0.0, pi / 3, 0.0])
steps_per_target = 400
cube_centre, cube_half = np.array([0.45, 0.0, 0.08]), 0.025
cube_targets = [(0.60, 0.0, 0.08), (0.20, 0.0, 0.15), (0.45, 0.0, 0.08), (0.45, 0.0, 0.0)]
sphere_centre, sphere_radius = DQ([0, 0.45, 0.0, 0.2]), 0.005
sphere_targets = [(0.45, 0.0, 0.03), (0.48, 0.0, 0.03), (0.41, 0.0, 0.03), (0.40, 0.0, 0.01)]
"""

CLASS = """
class VS050RobotDH:
    @staticmethod
    def kinematics():
        dh = np.array([[-pi, pi / 2, -pi / 2, 0, pi, 0],
                       [0.345, 0, 0, 0.255, 0, 0.07],
                       [0, 0.25, 0.01, 0, 0, 0],
                       [pi / 2, 0, -pi / 2, pi / 2, pi / 2, 0],
                       [0, 0, 0, 0, 0, 0]])
        robot = DQ_SerialManipulatorDH(dh)
        robot.set_effector(1 + 0.5 * E_ * (0.2 * k_))
        return robot
"""

GAINS = """
eta, damping, eta_d = 10.0, 0.01, 1.0
"""

CUBE = """
planes = []
for axis, normal in ((0, i_), (1, j_), (2, k_)):
    for side in (-1, 1):
        corner = cube_centre.copy()
        corner[axis] += side * cube_half
        n = -side * normal                                  # inward: toward the cube's centre
        planes.append(n + E_ * float(corner @ vec4(n)[1:]))

def cube_constraints(robot, q, eta_d):
    x = robot.fkm(q)
    J = robot.pose_jacobian(q)
    t = translation(x)
    Jt = DQ_Kinematics.translation_jacobian(J, x)
    W = np.vstack([-DQ_Kinematics.point_to_plane_distance_jacobian(Jt, t, plane) for plane in planes])
    w = np.array([eta_d * DQ_Geometry.point_to_plane_distance(t, plane) for plane in planes])
    return W, w
"""

SPHERE = """
def sphere_constraint(robot, q, eta_d):
    x = robot.fkm(q)
    J = robot.pose_jacobian(q)
    l = Ad(x.P(), k_)
    line = l + E_ * cross(translation(x), l)
    Jl = DQ_Kinematics.line_jacobian(J, x, k_)
    Jlp = DQ_Kinematics.line_to_point_distance_jacobian(Jl, line, sphere_centre)
    D = DQ_Geometry.point_to_line_squared_distance(sphere_centre, line)
    return np.atleast_2d(Jlp), np.array([eta_d * (sphere_radius ** 2 - D)])
"""

LOOP = """
def run(targets, constraints):
    robot = VS050RobotDH.kinematics()
    solver = DQ_QuadprogSolver()
    controller = DQ_ClassicQPController(robot, solver)
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(eta)
    controller.set_damping(damping)
    q = q_init.copy()
    history = []
    for target in targets:
        td = vec4(DQ([0, *target]))
        for k in range(steps_per_target):
            history.append(q.copy())
            W, w = constraints(robot, q, eta_d)
            controller.set_inequality_constraint(W, w)
            u = controller.compute_setpoint_control_signal(q, td)
            q = q + tau * u
    return np.array(history)
"""

RUNS = {"cube": "cube_history = run(cube_targets, cube_constraints)\n",
        "sphere": "sphere_history = run(sphere_targets, sphere_constraint)\n"}


PLOT = """
import matplotlib.pyplot as plt

def plot_run(kind, history):
    robot = VS050RobotDH.kinematics()
    targets = cube_targets if kind == "cube" else sphere_targets
    t = tau * np.arange(len(history))
    poses = [robot.fkm(q) for q in history]
    tips = np.array([vec4(translation(x))[1:] for x in poses])
    aims = np.array([targets[min(k // steps_per_target, len(targets) - 1)] for k in range(len(history))])
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True)
    top.plot(t, np.linalg.norm(tips - aims, axis=1))
    top.set_ylabel("task error [m]")
    if kind == "cube":
        for axis, name in enumerate("xyz"):
            bottom.plot(t, tips[:, axis] - (cube_centre[axis] - cube_half), label=f"{name} low")
            bottom.plot(t, cube_centre[axis] + cube_half - tips[:, axis], label=f"{name} high")
        bottom.legend()
    else:
        distances = []
        for x in poses:
            l = Ad(x.P(), k_)
            line = l + E_ * cross(translation(x), l)
            distances.append(math.sqrt(DQ_Geometry.point_to_line_squared_distance(sphere_centre, line)))
        bottom.plot(t, distances)
        bottom.axhline(sphere_radius, color="k", linestyle="--")
    bottom.set_xlabel("t [s]")
    plt.show()
"""


@dataclasses.dataclass(frozen=True)
class Student:
    """One student's cells (the solution's where not given) and, for a mistake, what must fail and why."""

    name: str
    part: str = ""
    words: tuple = ()
    given: str = GIVEN
    cls: str = CLASS
    gains: str = GAINS
    cube: str = CUBE
    sphere: str = SPHERE
    loop: str = LOOP
    runs: tuple = ("cube", "sphere")
    run_cells: tuple = ()
    plot: str = PLOT

    def cells(self):
        runs = self.run_cells or tuple(RUNS[kind] for kind in self.runs)
        return (self.given, self.cls, self.gains, self.cube, self.sphere, self.loop, *runs, self.plot)


def edit(text, old, new):
    """``text`` with ``old`` replaced by ``new`` (which must be there)."""
    if old not in text:
        raise ValueError(f"{old!r} is not in the cell")
    return text.replace(old, new)


def _run_cells(cells, names):
    """Run the cells in ``names`` in order; False when one raised (a cell that raises stops the notebook's run)."""
    for i, cell in enumerate(cells):
        try:
            exec(compile(cell, f"<cell {i}>", "exec"), names)
        except Exception:  # noqa: BLE001 - a cell that raises stops the notebook's run here
            return False
    return True


@functools.lru_cache(maxsize=64)
def _namespace(cells):
    names = {}
    return names, _run_cells(cells, names)


def namespace(student):
    """The names a student's notebook defines, its cells run in order (a copy: a test may change it). The
    cells before the figure's are run once for every student who shares them (the runs take seconds); the
    figure's cell, which only defines ``plot_run``, then runs in a copy."""
    *cells, plot = student.cells()
    names, ran = _namespace(tuple(cells))
    names = dict(names)
    if ran:
        _run_cells((plot,), names)
    return names


WHEEL_GIVEN = edit(edit(GIVEN, "from dqlesson import DQ, E_, i_, j_, k_, translation, vec4, Ad, cross",
                        "from dqrobotics import DQ, E_, i_, j_, k_, translation, vec4, Ad, cross"),
                   """from dqlesson.robotics import (ControlObjective, DQ_ClassicQPController, DQ_Geometry, DQ_Kinematics,
                               DQ_QuadprogSolver, DQ_SerialManipulatorDH)""",
                   """from dqrobotics.robot_control import ControlObjective, DQ_ClassicQPController
from dqrobotics.robot_modeling import DQ_Kinematics, DQ_SerialManipulatorDH
from dqrobotics.solvers import DQ_QuadprogSolver
from dqrobotics.utils import DQ_Geometry""")

OWN_QP = """
import quadprog

def run(targets, constraints):
    robot = VS050RobotDH.kinematics()
    q = q_init.copy()
    history = np.zeros((len(targets) * steps_per_target, 6))
    row = 0
    for target in targets:
        for k in range(steps_per_target):
            history[row] = q
            row += 1
            x = robot.fkm(q)
            J = robot.pose_jacobian(q)
            Jt = DQ_Kinematics.translation_jacobian(J, x)
            e = vec4(translation(x)) - np.array([0.0, *target])
            H = Jt.T @ Jt + damping * np.eye(6)
            f = eta * Jt.T @ e
            W, w = constraints(robot, q, eta_d)
            u = quadprog.solve_qp(H, -f, -W.T, -w)[0]       # min 1/2 u'Hu + f'u  s.t.  W u <= w
            q = q + tau * u
    return history
"""

RIGHT = [
    Student("the solution"),
    Student("DQ Robotics' wheel throughout", given=WHEEL_GIVEN),
    Student("its own QP with quadprog, a preallocated history", loop=OWN_QP),
    Student("the q after the last step kept too", loop=edit(LOOP, "    return np.array(history)",
                                                          "    history.append(q.copy())\n    return np.array(history)")),
    Student("other gains, a list of lists", gains="eta, damping, eta_d = 5, 0.1, 2.0\n",
            loop=edit(LOOP, "    return np.array(history)", "    return [list(row) for row in history]")),
    Student("kinematics as a classmethod, the table as lists", runs=(),
            cls=edit(edit(CLASS, "    @staticmethod\n    def kinematics():", "    @classmethod\n    def kinematics(cls):"),
                     "robot = DQ_SerialManipulatorDH(dh)", "robot = DQ_SerialManipulatorDH(dh.tolist())")),
    Student("the planes written out, the rows in another order", runs=(), cube="""
planes = [-i_ - E_ * 0.475, i_ + E_ * 0.425, -j_ - E_ * 0.025, j_ - E_ * 0.025, -k_ - E_ * 0.105, k_ + E_ * 0.055]

def cube_constraints(robot, q, eta_d):
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    t, Jt = translation(x), DQ_Kinematics.translation_jacobian(J, x)
    rows = [(-DQ_Kinematics.point_to_plane_distance_jacobian(Jt, t, p)[0], eta_d * DQ_Geometry.point_to_plane_distance(t, p))
            for p in planes]
    return np.array([r for r, _ in rows]), np.array([d for _, d in rows])
"""),
    Student("the sphere's row with its own numpy", runs=(), sphere=edit(
        SPHERE, "    D = DQ_Geometry.point_to_line_squared_distance(sphere_centre, line)\n",
        "    t, p, v = vec4(translation(x))[1:], vec4(sphere_centre)[1:], vec4(l)[1:]\n"
        "    gap = p - t\n    D = gap @ gap - (gap @ v) ** 2\n").replace("np.atleast_2d(Jlp)", "Jlp.reshape(1, 6)")),
    Student("the cube's rows on the wheel's robot", runs=(), given=WHEEL_GIVEN),
    Student("figures in millimetres, a subplot per face, the figure returned", plot="""
import matplotlib.pyplot as plt

def plot_run(kind, history):
    robot = VS050RobotDH.kinematics()
    targets = np.repeat(np.array(cube_targets if kind == "cube" else sphere_targets), steps_per_target, axis=0)
    tips = np.array([vec4(translation(robot.fkm(q)))[1:] for q in history])
    fig, axes = plt.subplots(4, 2, figsize=(8, 9))
    axes[0, 0].plot(1000 * np.linalg.norm(tips - targets[:len(tips)], axis=1))
    axes[0, 0].set_title("task error [mm]")
    if kind == "cube":
        low, high = cube_centre - cube_half, cube_centre + cube_half
        for face, ax in enumerate(axes.flat[1:7]):
            axis = face // 2
            ax.plot(1000 * (tips[:, axis] - low[axis] if face % 2 == 0 else high[axis] - tips[:, axis]))
    else:
        d = [1000 * math.sqrt(DQ_Geometry.point_to_line_squared_distance(
                 sphere_centre, Ad(x.P(), k_) + E_ * cross(translation(x), Ad(x.P(), k_)))) for x in map(robot.fkm, history)]
        axes[0, 1].plot(d)
        axes[0, 1].axhline(5.0)
    return fig
"""),
    Student("the sphere's squared distance against D_safe, the cube's with DQ_Geometry, from row 1 on", plot="""
import matplotlib.pyplot as plt

def plot_run(kind, history):
    robot = VS050RobotDH.kinematics()
    targets = cube_targets if kind == "cube" else sphere_targets
    rows = list(enumerate(history))[1:]
    errors, second = [], []
    for k, q in rows:
        x = robot.fkm(q)
        t = translation(x)
        errors.append(np.linalg.norm(vec4(t - DQ([0, *targets[min(k // steps_per_target, 3)]]))))
        if kind == "cube":
            second.append([DQ_Geometry.point_to_plane_distance(t, plane) for plane in planes])
        else:
            l = Ad(x.P(), k_)
            second.append(DQ_Geometry.point_to_line_squared_distance(sphere_centre, l + E_ * cross(t, l)))
    plt.subplot(1, 2, 1)
    plt.plot(errors)
    plt.subplot(1, 2, 2)
    plt.plot(second)
    if kind == "sphere":
        plt.plot([0, len(second)], [sphere_radius ** 2] * 2, "k:")
    plt.show()
"""),
]

#: Right styles of the class, the gains and the two constraint functions (one run at most: they cost little).
RIGHT += [
    Student("the table built from each joint's column and transposed", runs=(), cls="""
class VS050RobotDH:
    @staticmethod
    def kinematics():
        joints = [(-pi, 0.345, 0, pi / 2, 0), (pi / 2, 0, 0.25, 0, 0), (-pi / 2, 0, 0.01, -pi / 2, 0),
                  (0, 0.255, 0, pi / 2, 0), (pi, 0, 0, pi / 2, 0), (0, 0.07, 0, 0, 0)]
        robot = DQ_SerialManipulatorDH(np.array(joints, dtype=float).T)
        robot.set_effector(1 + 0.5 * E_ * (0.2 * k_))
        return robot
"""),
    Student("the effector as its eight coefficients", runs=(),
            cls=edit(CLASS, "robot.set_effector(1 + 0.5 * E_ * (0.2 * k_))", "robot.set_effector(DQ([1, 0, 0, 0, 0, 0, 0, 0.1]))")),
    Student("np.pi, and the effector's ½ written after ε", runs=(),
            cls=edit(CLASS.replace("pi", "np.pi"), "1 + 0.5 * E_ * (0.2 * k_)", "1 + E_ * 0.5 * 0.2 * k_")),
    Student("kinematics handing the work to a function of the notebook", runs=(), cls="""
def build_vs050():
    dh = [[-pi, pi / 2, -pi / 2, 0, pi, 0], [0.345, 0, 0, 0.255, 0, 0.07], [0, 0.25, 0.01, 0, 0, 0],
          [pi / 2, 0, -pi / 2, pi / 2, pi / 2, 0], [0, 0, 0, 0, 0, 0]]
    robot = DQ_SerialManipulatorDH(np.array(dh))
    robot.set_effector(1 + 0.5 * E_ * (0.2 * k_))
    return robot


class VS050RobotDH:
    kinematics = staticmethod(build_vs050)
"""),
    Student("gains written as integers where they are whole, judged in the cube's run", runs=("cube",),
            gains="eta, damping, eta_d = 10, 0.01, 1\n"),
    Student("the cube's rows concatenated, w a list", runs=(), cube=edit(CUBE, 
        """    W = np.vstack([-DQ_Kinematics.point_to_plane_distance_jacobian(Jt, t, plane) for plane in planes])
    w = np.array([eta_d * DQ_Geometry.point_to_plane_distance(t, plane) for plane in planes])""",
        """    W = np.concatenate([-DQ_Kinematics.point_to_plane_distance_jacobian(Jt, t, plane) for plane in planes], axis=0)
    w = [eta_d * DQ_Geometry.point_to_plane_distance(t, plane) for plane in planes]""")),
    Student("the shaft's direction rotated by hand, r k r*", runs=(),
            sphere=edit(SPHERE, "    l = Ad(x.P(), k_)\n", "    r = x.P()\n    l = r * k_ * r.conj()\n")),
    Student("the sphere's row and w as plain lists", runs=(),
            sphere=edit(SPHERE, "    return np.atleast_2d(Jlp), np.array([eta_d * (sphere_radius ** 2 - D)])",
                           "    return np.atleast_2d(Jlp).tolist(), [eta_d * (sphere_radius ** 2 - D)]")),
    Student("the sphere's distance Jacobian of the line taken from the pose's own line Jacobian", runs=(),
            sphere=edit(SPHERE, "    Jl = DQ_Kinematics.line_jacobian(J, x, k_)\n",
                           "    Jl = DQ_Kinematics.line_jacobian(robot.pose_jacobian(q), robot.fkm(q), k_)\n")),
]


def _plot(old, new):
    return edit(PLOT, old, new)


def _cube(old, new):
    return edit(CUBE, old, new)


def _sphere(old, new):
    return edit(SPHERE, old, new)


MISTAKES = [
    # the class
    Student("no effector", "robot", ("flange", "set_effector"), runs=(),
            cls=edit(CLASS, "        robot.set_effector(1 + 0.5 * E_ * (0.2 * k_))\n", "")),
    Student("the shaft along î", "robot", ("along î",), runs=(), cls=edit(CLASS, "(0.2 * k_)", "(0.2 * i_)")),
    Student("the ½ missing in the effector", "robot", ("½",), runs=(), cls=edit(CLASS, "1 + 0.5 * E_ *", "1 + E_ *")),
    Student("d and a rows swapped", "robot", ("d and a rows",), runs=(),
            cls=edit(CLASS, """                       [0.345, 0, 0, 0.255, 0, 0.07],
                       [0, 0.25, 0.01, 0, 0, 0],""", """                       [0, 0.25, 0.01, 0, 0, 0],
                       [0.345, 0, 0, 0.255, 0, 0.07],""")),
    Student("the table in degrees", "robot", ("degrees",), runs=(),
            cls=edit(edit(CLASS, "[-pi, pi / 2, -pi / 2, 0, pi, 0]", "[-180, 90, -90, 0, 180, 0]"),
                     "[pi / 2, 0, -pi / 2, pi / 2, pi / 2, 0]", "[90, 0, -90, 90, 90, 0]")),
    # the cube's rows
    Student("outward normals", "cube_constraints", ("outward",), runs=(),
            cube=_cube("n = -side * normal", "n = side * normal")),
    Student("the safe-zone sign", "cube_constraints", ("safe-zone sign",), runs=(),
            cube=_cube("W = np.vstack([-DQ_Kinematics", "W = np.vstack([DQ_Kinematics")),
    Student("η_d left out of w", "cube_constraints", ("not multiplied by η_d",), runs=(),
            cube=_cube("eta_d * DQ_Geometry.point_to_plane_distance", "DQ_Geometry.point_to_plane_distance")),
    Student("the flange's rows", "cube_constraints", ("flange",), runs=(),
            cube=_cube("    x = robot.fkm(q)\n    J = robot.pose_jacobian(q)",
                       "    x = robot.raw_fkm(q)\n    J = robot.raw_pose_jacobian(q)")),
    Student("a face missing", "cube_constraints", ("5 rows", "z = 0.105"), runs=(),
            cube=_cube("for plane in planes])\n    w", "for plane in planes[:5]])\n    w").replace(
                "for plane in planes])\n    return", "for plane in planes[:5]])\n    return")),
    Student("a Jacobian of five joints, not padded", "cube_constraints", ("shape", "pad"), runs=(),
            cube=_cube("    J = robot.pose_jacobian(q)\n", "    J = robot.pose_jacobian(q)[:, :5]\n")),
    # the sphere's row
    Student("the restricted-zone form", "sphere_constraint", ("restricted-zone",), runs=(),
            sphere=_sphere("return np.atleast_2d(Jlp), np.array([eta_d * (sphere_radius ** 2 - D)])",
                           "return -np.atleast_2d(Jlp), np.array([eta_d * (D - sphere_radius ** 2)])")),
    Student("d for D", "sphere_constraint", ("not squared distances",), runs=(),
            sphere=_sphere("(sphere_radius ** 2 - D)", "(sphere_radius - np.sqrt(D))")),
    Student("d_safe for D_safe", "sphere_constraint", ("D_safe = d_safe²",), runs=(),
            sphere=_sphere("(sphere_radius ** 2 - D)", "(sphere_radius - D)")),
    Student("the shaft's line along î", "sphere_constraint", ("along î",), runs=(),
            sphere=_sphere("l = Ad(x.P(), k_)", "l = Ad(x.P(), i_)").replace("line_jacobian(J, x, k_)",
                                                                               "line_jacobian(J, x, i_)")),
    Student("η_d left out of the sphere's w", "sphere_constraint", ("not multiplied by η_d",), runs=(),
            sphere=_sphere("eta_d * (sphere_radius ** 2 - D)", "(sphere_radius ** 2 - D)")),
    Student("the tip's distance to the centre", "sphere_constraint", ("tip's distance",), runs=(), sphere="""
def sphere_constraint(robot, q, eta_d):
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    t, Jt = translation(x), DQ_Kinematics.translation_jacobian(J, x)
    J_pp = DQ_Kinematics.point_to_point_distance_jacobian(Jt, t, sphere_centre)
    D = DQ_Geometry.point_to_point_squared_distance(t, sphere_centre)
    return np.atleast_2d(J_pp), np.array([eta_d * (sphere_radius ** 2 - D)])
"""),
    # the runs
    Student("the targets in another order", "cube_run", ("aims at target",), runs=(),
            run_cells=("cube_history = run(cube_targets[::-1], cube_constraints)\n",)),
    Student("each target held 300 steps", "cube_run", ("aims at target", "400 steps"), runs=(),
            gains=GAINS + "steps_per_target = 300\n",
            run_cells=("cube_history = run(cube_targets + [cube_targets[-1]], cube_constraints)[:1600]\n",)),
    Student("each target held 401 steps (t = 0 … 4 s inclusive)", "sphere_run", ("1604 rows", "aims at target 1"),
            runs=("sphere",), loop=edit(LOOP, "for k in range(steps_per_target):",
                                         "for k in range(steps_per_target + 1):")),
    Student("the sphere's targets in another order", "sphere_run", ("aims at target",), runs=(),
            run_cells=("sphere_history = run(sphere_targets[1:] + sphere_targets[:1], sphere_constraint)\n",)),
    Student("the sphere run without its row", "sphere_run", ("without constraints",), runs=(),
            run_cells=("sphere_history = run(sphere_targets, lambda robot, q, eta_d: (np.zeros((0, 6)), np.zeros(0)))\n",)),
    Student("the sphere run's row made with η_d = 1, η_d = 3 declared", "sphere_run", ("η_d = 1",), runs=("sphere",),
            gains="eta, damping, eta_d = 10.0, 0.01, 3.0\n",
            loop=edit(LOOP, "W, w = constraints(robot, q, eta_d)", "W, w = constraints(robot, q, 1.0)")),
    Student("the sphere run appended without a copy", "sphere_run", ("same array",), runs=("sphere",),
            loop=edit(edit(LOOP, "history.append(q.copy())", "history.append(q)"), "q = q + tau * u", "q += tau * u")),
    Student("the sphere run's gain other than declared", "sphere_run", ("η = 5", "you declared"), runs=("sphere",),
            loop=edit(LOOP, "controller.set_gain(eta)", "controller.set_gain(eta / 2)")),
    Student("the sphere's targets held 300 steps", "sphere_run", ("aims at target",), runs=(),
            gains=GAINS + "steps_per_target = 300\n",
            run_cells=("sphere_history = run(sphere_targets + [sphere_targets[-1]], sphere_constraint)[:1600]\n",)),
    Student("the sphere run with τ = 0.001 typed", "sphere_run", ("0.1 × τu",), runs=("sphere",),
            loop=edit(LOOP, "q = q + tau * u", "q = q + 0.001 * u")),
    Student("the sphere run from q = 0", "sphere_run", ("the task's start",), runs=("sphere",),
            loop=edit(LOOP, "q = q_init.copy()", "q = np.zeros(6)")),
    Student("τ = 0.001 typed in the update", "cube_run", ("0.1 × τu",), runs=("cube",),
            loop=edit(LOOP, "q = q + tau * u", "q = q + 0.001 * u")),
    Student("no constraints set", "cube_run", ("without constraints",), runs=("cube",),
            loop=edit(LOOP, "            controller.set_inequality_constraint(W, w)\n", "")),
    Student("the rows made with η_d = 1, η_d = 3 declared", "cube_run", ("η_d = 1",), runs=("cube",),
            gains="eta, damping, eta_d = 10.0, 0.01, 3.0\n",
            loop=edit(LOOP, "W, w = constraints(robot, q, eta_d)", "W, w = constraints(robot, q, 1.0)")),
    Student("q appended without a copy", "cube_run", ("same array",), runs=("cube",),
            loop=edit(edit(LOOP, "history.append(q.copy())", "history.append(q)"), "q = q + tau * u", "q += tau * u")),
    Student("another η than declared", "cube_run", ("η = 20", "you declared"), runs=("cube",),
            loop=edit(LOOP, "controller.set_gain(eta)", "controller.set_gain(2 * eta)")),
    Student("the start q = 0", "cube_run", ("the task's start",), runs=("cube",),
            loop=edit(LOOP, "q = q_init.copy()", "q = np.zeros(6)")),
    Student("the error's components drawn", "figures", ("x, y, z",),
            plot=_plot("top.plot(t, np.linalg.norm(tips - aims, axis=1))", "top.plot(t, tips - aims)")),
    Student("the squared error drawn", "figures", ("‖ỹ‖²",),
            plot=_plot("np.linalg.norm(tips - aims, axis=1))", "np.sum((tips - aims) ** 2, axis=1))")),
    Student("the error to the first target throughout", "figures", ("first target",),
            plot=_plot("top.plot(t, np.linalg.norm(tips - aims, axis=1))",
                       "top.plot(t, np.linalg.norm(tips - np.array(targets[0]), axis=1))")),
    Student("the distances in the error's axes", "figures", ("share the task error's axes",),
            plot=_plot("fig, (top, bottom) = plt.subplots(2, 1, sharex=True)", "fig, top = plt.subplots()\n    bottom = top")),
    Student("the distances with outward normals", "figures", ("outward",), plot=_plot(
        """            bottom.plot(t, tips[:, axis] - (cube_centre[axis] - cube_half), label=f"{name} low")
            bottom.plot(t, cube_centre[axis] + cube_half - tips[:, axis], label=f"{name} high")""",
        """            bottom.plot(t, (cube_centre[axis] - cube_half) - tips[:, axis], label=f"{name} low")
            bottom.plot(t, tips[:, axis] - cube_centre[axis] - cube_half, label=f"{name} high")""")),
    Student("a face left out", "figures", ("1 of the six faces", "z = 0.105"), plot=_plot(
        """            bottom.plot(t, cube_centre[axis] + cube_half - tips[:, axis], label=f"{name} high")""",
        """            if name != "z":
                bottom.plot(t, cube_centre[axis] + cube_half - tips[:, axis], label=f"{name} high")""")),
    Student("the 5 mm line left out", "figures", ("5 mm line is missing",),
            plot=_plot('        bottom.axhline(sphere_radius, color="k", linestyle="--")\n', "")),
    Student("the squared distance against the 5 mm line", "figures", ("squared distance D is drawn against",),
            plot=_plot("distances.append(math.sqrt(DQ_Geometry", "distances.append((DQ_Geometry")),
    Student("the tip's distance to p2", "figures", ("tip's distance to p2",), plot=_plot(
        "distances.append(math.sqrt(DQ_Geometry.point_to_line_squared_distance(sphere_centre, line)))",
        "distances.append(np.linalg.norm(vec4(translation(x) - sphere_centre)))")),
    Student("the figure saved and closed, never shown", "figures", ("closes its figure without showing it",),
            plot=_plot("    plt.show()", "    import io\n    fig.savefig(io.BytesIO())\n    plt.close(fig)")),
    Student("gains not declared", "cube_run", ("declare the gains",), runs=("cube",), gains="""
eta_value, damping, eta_d = 10.0, 0.01, 1.0
eta = eta_value
del eta
""", loop=edit(LOOP, "controller.set_gain(eta)", "controller.set_gain(eta_value)")),
]
