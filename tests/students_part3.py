"""A class of students for Part 3's homework (notebook 05b), written as the code they would type.

A student is the notebook's code cells: the given cell (imports, the robot and the task's numbers,
which the grader may rewrite), ``damping_comparison``, the two calls that store the norms, and
``plot_damping_comparison``. ``RIGHT`` holds right styles, ``MISTAKES`` the usual mistakes, each
with the part that must fail and the words its cause must contain. :func:`namespace` runs a
student's cells as a notebook would (a cell that raises stops there).
"""
from __future__ import annotations

import dataclasses
import functools

GIVEN = """
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from dqlesson import j_, vec4
from dqlesson.robotics import ControlObjective, DQ_PseudoinverseController, DQ_SerialManipulatorDH

dh = np.array([[0.0] * 7, [0.0] * 7, [1.0] * 7, [0.0] * 7, [0] * 7])
robot = DQ_SerialManipulatorDH(dh)

eta, tau, T = 10.0, 0.01, 1.0
theta0_singular = 0.0
theta0_regular = math.pi / 12
td = 7 * j_
dampings = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1]
"""

RUNS = """
def damping_comparison(theta0):
    error_norms, control_norms, joint_values = {}, {}, {}
    for lam in dampings:
        controller = DQ_PseudoinverseController(robot)
        controller.set_control_objective(ControlObjective.Translation)
        controller.set_gain(eta)
        controller.set_damping(lam)
        q = np.full(7, theta0)
        errors, controls, qs = [], [], []
        for k in range(round(T / tau) + 1):
            u = controller.compute_setpoint_control_signal(q, vec4(td))
            qs.append(q)
            errors.append(np.linalg.norm(controller.get_last_error_signal()))
            controls.append(np.linalg.norm(u))
            q = q + tau * u
        error_norms[lam], control_norms[lam], joint_values[lam] = errors, controls, qs
    return error_norms, control_norms, joint_values
"""

#: The law written out with numpy: STEP computes u from J (4×7) and e (4,).
OWN_LAW = """
def damping_comparison(theta0):
    error_norms, control_norms, joint_values = {}, {}, {}
    for lam in dampings:
        q = np.full(7, theta0)
        errors, controls, qs = [], [], []
        for k in range(round(T / tau) + 1):
            x = robot.fkm(q)
            J = robot.translation_jacobian(robot.pose_jacobian(q), x)
            e = vec4(x.translation()) - vec4(td)
            STEP
            qs.append(q)
            errors.append(np.linalg.norm(e))
            controls.append(np.linalg.norm(u))
            q = q + tau * u
        error_norms[lam], control_norms[lam], joint_values[lam] = errors, controls, qs
    return error_norms, control_norms, joint_values
"""

RIGHT_STEP = ("u = -eta * (np.linalg.pinv(J) @ e if lam == 0 else "
              "np.linalg.solve(J.T @ J + lam ** 2 * np.eye(7), J.T @ e))")

CALLS = """
error_norms_singular, control_norms_singular, joint_values_singular = damping_comparison(theta0_singular)
error_norms_regular, control_norms_regular, joint_values_regular = damping_comparison(theta0_regular)
"""

PLOT = """
def plot_damping_comparison(error_norms, control_norms):
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for lam in error_norms:
        time = tau * np.arange(len(error_norms[lam]))
        left.semilogy(time, error_norms[lam], label=f"λ = {lam:g}")
        right.semilogy(time, control_norms[lam], label=f"λ = {lam:g}")
    right.legend()
    return fig
"""

#: A plot for storage as sequences (lists, arrays): one line per entry.
PLOT_SEQUENCES = """
def plot_damping_comparison(error_norms, control_norms):
    fig, axes = plt.subplots(1, 2)
    for errors, controls in zip(error_norms, control_norms):
        axes[0].semilogy(errors)
        axes[1].semilogy(controls)
    return fig
"""


@dataclasses.dataclass(frozen=True)
class Student:
    """One student's cells and, for a mistake, the part that fails and the words of its cause."""

    name: str
    runs: str = RUNS
    calls: str = CALLS
    plot: str = PLOT
    given: str = GIVEN
    part: str | None = None
    words: tuple = ()

    def cells(self):
        return [self.given, self.runs, self.calls, self.plot]


def edit(text, old, new):
    """``text`` with ``old`` replaced by ``new`` (which must be there)."""
    if old not in text:
        raise ValueError(f"{old!r} is not in the cell")
    return text.replace(old, new)


def after(text):
    """The calls cell with more lines after it (storage in another form)."""
    return CALLS + text


def law(step):
    return OWN_LAW.replace("STEP", step)


AS_LISTS = after("""
error_norms_singular = [error_norms_singular[lam] for lam in dampings]
control_norms_singular = [control_norms_singular[lam] for lam in dampings]
joint_values_singular = [joint_values_singular[lam] for lam in dampings]
""")

RIGHT = [
    Student("the solution"),
    Student("DQ Robotics' robot and controller", given=edit(edit(GIVEN, "from dqlesson import j_, vec4", "from dqrobotics import j_, vec4"),
                                                            "from dqlesson.robotics import ControlObjective, DQ_PseudoinverseController, DQ_SerialManipulatorDH",
                                                            "from dqrobotics.robot_control import ControlObjective, DQ_PseudoinverseController\n"
                                                            "from dqrobotics.robot_modeling import DQ_SerialManipulatorDH")),
    Student("lists of nine lists", calls=AS_LISTS, plot=PLOT_SEQUENCES),
    Student("9×101 arrays", calls=after("""
error_norms_singular = np.array([error_norms_singular[lam] for lam in dampings])
control_norms_singular = np.array([control_norms_singular[lam] for lam in dampings])
error_norms_regular = np.array([error_norms_regular[lam] for lam in dampings])
control_norms_regular = np.array([control_norms_regular[lam] for lam in dampings])
"""), plot=PLOT_SEQUENCES),
    Student("101×9 arrays, one column per controller", calls=after("""
error_norms_singular = np.array([error_norms_singular[lam] for lam in dampings]).T
control_norms_singular = np.array([control_norms_singular[lam] for lam in dampings]).T
"""), plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, axes = plt.subplots(1, 2)
    axes[0].semilogy(error_norms)
    axes[1].semilogy(control_norms)
    return fig
"""),
    Student("the nine series in reverse order, unlabelled", calls=after("""
error_norms_singular = [error_norms_singular[lam] for lam in reversed(dampings)]
control_norms_singular = [control_norms_singular[lam] for lam in reversed(dampings)]
joint_values_singular = [joint_values_singular[lam] for lam in reversed(dampings)]
error_norms_regular = [error_norms_regular[lam] for lam in reversed(dampings)]
control_norms_regular = [control_norms_regular[lam] for lam in reversed(dampings)]
joint_values_regular = [joint_values_regular[lam] for lam in reversed(dampings)]
"""), plot=PLOT_SEQUENCES),
    Student("text keys 'λ=0.1'", calls=after("""
error_norms_regular = {f"lambda={lam}": v for lam, v in error_norms_regular.items()}
control_norms_regular = {f"lambda={lam}": v for lam, v in control_norms_regular.items()}
joint_values_regular = {f"lambda={lam}": v for lam, v in joint_values_regular.items()}
""")),
    Student("labelled, in another order", calls=after("""
order = [0.5, 0, 1, 0.01, 0.3, 0.001, 0.2, 0.4, 0.1]
error_norms_singular = {lam: error_norms_singular[lam] for lam in order}
control_norms_singular = {lam: control_norms_singular[lam] for lam in order}
joint_values_singular = {lam: joint_values_singular[lam] for lam in order}
""")),
    Student("error vectors instead of norms", runs=edit(RUNS, "errors.append(np.linalg.norm(controller.get_last_error_signal()))",
                                                        "errors.append(np.array(controller.get_last_error_signal()))"),
            plot=edit(PLOT, "left.semilogy(time, error_norms[lam], label=f\"λ = {lam:g}\")",
                      "left.semilogy(time, np.linalg.norm(error_norms[lam], axis=1), label=f\"λ = {lam:g}\")")),
    Student("vec3 of the error", runs=law(RIGHT_STEP).replace("errors.append(np.linalg.norm(e))",
                                                              "errors.append(np.linalg.norm(e[1:]))")),
    Student("no joint values kept (None)", calls=after("joint_values_singular = None\njoint_values_regular = None\n")),
    Student("joint values as a 9×101×7 array", calls=after("""
joint_values_singular = np.array([joint_values_singular[lam] for lam in dampings])
joint_values_singular = {lam: joint_values_singular[i] for i, lam in enumerate(dampings)}
""")),
    Student("the law written out with numpy", runs=law(RIGHT_STEP)),
    Student("float32 norms", calls=after("""
error_norms_regular = {lam: np.float32(v) for lam, v in error_norms_regular.items()}
control_norms_regular = {lam: np.float32(v) for lam, v in control_norms_regular.items()}
""")),
    Student("a figure shown, then closed", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, (left, right) = plt.subplots(1, 2)
    for lam in error_norms:
        left.semilogy(error_norms[lam])
        right.semilogy(control_norms[lam])
    plt.show()
    plt.close(fig)
"""),
    Student("linear axes, plt.subplot", plot="""
def plot_damping_comparison(error_norms, control_norms):
    plt.figure(figsize=(10, 4))
    plt.subplot(1, 2, 1)
    for lam, errors in error_norms.items():
        plt.plot(errors, label=str(lam))
    plt.subplot(1, 2, 2)
    for lam, controls in control_norms.items():
        plt.plot(controls, label=str(lam))
    plt.legend()
"""),
    Student("set_yscale('log') and add_subplot", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig = plt.figure()
    ax1, ax2 = fig.add_subplot(121), fig.add_subplot(122)
    for lam in dampings:
        ax1.plot(error_norms[lam])
        ax2.plot(control_norms[lam])
    ax1.set_yscale("log")
    ax2.set_yscale("log")
    return fig
"""),
    Student("a while loop", runs=edit(edit(RUNS, "        for k in range(round(T / tau) + 1):\n",
                                           "        t = 0.0\n        while t <= T + tau / 2:\n"),
                                      "            q = q + tau * u\n", "            q = q + tau * u\n            t += tau\n")),
    Student("tuples of norms", calls=after("""
error_norms_regular = tuple(tuple(error_norms_regular[lam]) for lam in dampings)
control_norms_regular = tuple(tuple(control_norms_regular[lam]) for lam in dampings)
joint_values_regular = tuple(joint_values_regular[lam] for lam in dampings)
""")),
    Student("copies of q stored and q += τu", runs=edit(edit(RUNS, "qs.append(q)", "qs.append(q.copy())"),
                                                        "q = q + tau * u", "q += tau * u")),
    Student("norms as numpy arrays per controller", runs=edit(RUNS, "error_norms[lam], control_norms[lam], joint_values[lam] = errors, controls, qs",
                                                              "error_norms[lam], control_norms[lam] = np.array(errors), np.array(controls)\n"
                                                              "        joint_values[lam] = np.array(qs)")),
    Student("the figure returned as axes", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, axes = plt.subplots(1, 2, sharex=True)
    for lam in error_norms:
        axes[0].semilogy(error_norms[lam])
        axes[1].semilogy(control_norms[lam])
    return axes
"""),
]

SINGULAR, REGULAR, FIGURE = "singular", "regular", "figure"


def _both(name, part_words, **cells):
    """The same mistake made in both conditions' storage (one student per condition's part)."""
    return [Student(f"{name}", part=SINGULAR, words=part_words, **cells)]


MISTAKES = [
    Student("λ for λ² in the damping", runs=law("u = -eta * (np.linalg.pinv(J) @ e if lam == 0 else "
                                                "np.linalg.solve(J.T @ J + lam * np.eye(7), J.T @ e))"),
            part=SINGULAR, words=("λ",)),
    Student("λ for λ², no joint values", runs=law("u = -eta * (np.linalg.pinv(J) @ e if lam == 0 else "
                                                  "np.linalg.solve(J.T @ J + lam * np.eye(7), J.T @ e))"),
            calls=after("joint_values_singular = joint_values_regular = None\n"), part=REGULAR, words=("λI, not λ²I",)),
    Student("set_damping(λ²)", runs=edit(RUNS, "controller.set_damping(lam)", "controller.set_damping(lam ** 2)"),
            calls=after("joint_values_singular = joint_values_regular = None\n"), part=SINGULAR,
            words=("set_damping(λ²)",)),
    Student("the starts swapped", calls="""
error_norms_singular, control_norms_singular, joint_values_singular = damping_comparison(theta0_regular)
error_norms_regular, control_norms_regular, joint_values_regular = damping_comparison(theta0_singular)
""", part=SINGULAR, words=("starts from",)),
    Student("the starts swapped, no joint values", calls="""
error_norms_singular, control_norms_singular, _ = damping_comparison(theta0_regular)
error_norms_regular, control_norms_regular, _ = damping_comparison(theta0_singular)
joint_values_singular = joint_values_regular = None
""", part=REGULAR, words=("other start",)),
    Student("η = 5", runs=edit(RUNS, "controller.set_gain(eta)", "controller.set_gain(5.0)"), part=SINGULAR,
            words=("ητ = ", "0.05")),
    Student("η = 5, no joint values", runs=edit(RUNS, "controller.set_gain(eta)", "controller.set_gain(5.0)"),
            calls=after("joint_values_singular = joint_values_regular = None\n"), part=REGULAR, words=("η = 5",)),
    Student("η = 1", runs=law(RIGHT_STEP.replace("-eta", "-1.0")), part=REGULAR, words=("ητ = 0.01",)),
    Student("τ = 0.001 over 101 samples", runs=edit(edit(RUNS, "q = q + tau * u", "q = q + 0.001 * u"),
                                                    "range(round(T / tau) + 1)", "range(101)"),
            calls=after("joint_values_singular = joint_values_regular = None\n"), part=SINGULAR,
            words=("τ = 0.001",)),
    Student("norms of τu", runs=edit(RUNS, "controls.append(np.linalg.norm(u))", "controls.append(np.linalg.norm(tau * u))"),
            part=SINGULAR, words=("norms of τu",)),
    Student("norms of τu (regular)", runs=edit(RUNS, "controls.append(np.linalg.norm(u))",
                                               "controls.append(np.linalg.norm(tau * u))"),
            part=REGULAR, words=("norms of τu",)),
    Student("norms stored after the update", runs=edit(edit(RUNS, "            errors.append(np.linalg.norm(controller.get_last_error_signal()))\n", ""),
                                                       "            q = q + tau * u\n",
                                                       "            q = q + tau * u\n            controller.compute_setpoint_control_signal(q, vec4(td))\n"
                                                       "            errors.append(np.linalg.norm(controller.get_last_error_signal()))\n"),
            part=SINGULAR, words=("after each update",)),
    Student("the first sample dropped", calls=after("""
error_norms_regular = {lam: v[1:] for lam, v in error_norms_regular.items()}
control_norms_regular = {lam: v[1:] for lam, v in control_norms_regular.items()}
"""), part=REGULAR, words=("first sample",)),
    Student("the last sample missing", runs=edit(RUNS, "range(round(T / tau) + 1)", "range(round(T / tau))"),
            part=SINGULAR, words=("last sample",)),
    Student("the last sample missing (regular)", runs=edit(RUNS, "range(round(T / tau) + 1)", "range(round(T / tau))"),
            part=REGULAR, words=("last sample",)),
    Student("a controller missing", given=edit(GIVEN, "dampings = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1]",
                                               "dampings = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5]"),
            part=SINGULAR, words=("is missing",)),
    Student("a controller missing (regular)", given=edit(GIVEN, "dampings = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1]",
                                                         "dampings = [0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1]"),
            part=REGULAR, words=("λ = 0", "is missing")),
    Student("a damping typed 0.02", given=edit(GIVEN, "0.01, 0.1, 0.2, 0.3", "0.01, 0.1, 0.02, 0.3"), part=SINGULAR,
            words=("λ = 0.02",)),
    Student("dqlesson's reference runs copied", calls=after("""
from dqlesson.homework.references import damping_runs
error_norms_singular, control_norms_singular = damping_runs(0.0)
joint_values_singular = None
"""), part=SINGULAR, words=("dqlesson's own run",)),
    Student("pseudoinverse_control_run copied", calls=after("""
from dqlesson.robotics import pseudoinverse_control_run
batch = pseudoinverse_control_run(robot, [theta0_regular] * 7, vec4(td), ControlObjective.Translation, gain=eta,
                                  damping=np.array(dampings, dtype=float))
error_norms_regular = list(batch.error_norm)
control_norms_regular = list(batch.control_norm)
joint_values_regular = None
"""), part=REGULAR, words=("dqlesson's own run",)),
    Student("norms rounded from a printout", calls=after("""
error_norms_regular = {lam: [round(float(v), 2) for v in vs] for lam, vs in error_norms_regular.items()}
joint_values_regular = None
"""), part=REGULAR, words=("λ = 0",)),
    Student("the joint values of the other start", calls=after("""
joint_values_regular = joint_values_singular
"""), part=REGULAR, words=("starts from",)),
    Student("joint values stored after the update", runs=edit(edit(RUNS, "            qs.append(q)\n", ""),
                                                              "            q = q + tau * u\n",
                                                              "            q = q + tau * u\n            qs.append(q)\n"),
            part=SINGULAR, words=("starts from",)),
    Student("the same array appended (q += τu)", runs=edit(RUNS, "q = q + tau * u", "q += tau * u"),
            part=REGULAR, words=("same array",)),
    Student("joint values in degrees", runs=edit(RUNS, "qs.append(q)", "qs.append(np.degrees(q))"),
            part=REGULAR, words=("degrees",)),
    Student("a horizon of 2 s", runs=edit(RUNS, "range(round(T / tau) + 1)", "range(round(2 * T / tau) + 1)"),
            calls=after("joint_values_singular = joint_values_regular = None\n"), part=SINGULAR, words=("201",)),
    Student("error and control norms swapped", calls=after("""
error_norms_regular, control_norms_regular = control_norms_regular, error_norms_regular
joint_values_regular = None
"""), part=REGULAR, words=("λ = 0",)),
    Student("the norms typed for three controllers", calls=after("""
error_norms_singular = [[9.9, 9.8, 9.7], [9.9, 9.8, 9.7], [9.9, 9.8, 9.7]]
"""), part=SINGULAR, words=("typed",)),
    Student("the error norms undefined", calls="error_norms_regular = None\n" + CALLS.split("\n")[1] + "\n",
            part=REGULAR, words=("is None",)),
    # the figure
    Student("a 2×1 figure", plot=edit(PLOT, "plt.subplots(1, 2, figsize=(11, 4))", "plt.subplots(2, 1, figsize=(11, 4))"),
            part=FIGURE, words=("2×1",)),
    Student("the sides swapped", plot=edit(edit(PLOT, "left.semilogy(time, error_norms[lam]", "left.semilogy(time, control_norms[lam]"),
                                           "right.semilogy(time, control_norms[lam]", "right.semilogy(time, error_norms[lam]"),
            part=FIGURE, words=("swapped",)),
    Student("only the plain pseudo-inverse drawn", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, (left, right) = plt.subplots(1, 2)
    left.semilogy(error_norms[0])
    right.semilogy(control_norms[0])
    return fig
""", part=FIGURE, words=("1 and 1 lines",)),
    Student("one axes for everything", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, ax = plt.subplots()
    for lam in error_norms:
        ax.semilogy(error_norms[lam])
        ax.semilogy(control_norms[lam])
    return fig
""", part=FIGURE, words=("1 axes",)),
    Student("the plot not written", plot="""
def plot_damping_comparison(error_norms, control_norms):
    raise NotImplementedError("plot_damping_comparison is not written yet")
""", part=FIGURE, words=("NotImplementedError",)),
    Student("the figure saved and closed, never shown", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, (left, right) = plt.subplots(1, 2)
    for lam in error_norms:
        left.semilogy(error_norms[lam])
        right.semilogy(control_norms[lam])
    plt.close(fig)
""", part=FIGURE, words=("closes its figure", "never appears")),
    Student("the error norms on both sides", plot=edit(PLOT, "right.semilogy(time, control_norms[lam]",
                                                       "right.semilogy(time, error_norms[lam]"),
            part=FIGURE, words=("of 9 lines each",)),
    Student("the plot of the regular run's numbers", plot=edit(edit(PLOT, "left.semilogy(time, error_norms[lam]",
                                                                    "left.semilogy(time, error_norms_regular[lam]"),
                                                               "right.semilogy(time, control_norms[lam]",
                                                               "right.semilogy(time, control_norms_regular[lam]"),
            part=FIGURE, words=("the norms the plot was given",)),
    Student("a 1×3 figure", plot=edit(edit(PLOT, "fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))",
                                           "fig, (left, right, extra) = plt.subplots(1, 3)"),
                                      "    right.legend()\n", "    right.legend()\n    extra.plot([1, 2, 3])\n"),
            part=FIGURE, words=("3 axes",)),
    Student("no plot function", plot="", part=FIGURE, words=("not defined",)),
    Student("only the control norms drawn", plot="""
def plot_damping_comparison(error_norms, control_norms):
    fig, (left, right) = plt.subplots(1, 2)
    for lam in control_norms:
        right.semilogy(control_norms[lam])
    return fig
""", part=FIGURE, words=("1 axes",)),
]


@functools.lru_cache(maxsize=None)
def _runs_namespace(given, runs, calls):
    names = {"__name__": "__main__"}
    for cell in (given, runs, calls):
        try:
            exec(compile(cell, "<student>", "exec"), names)
        except Exception:  # noqa: BLE001 - a cell that raises is what the notebook shows
            return names, False
    return names, True


def namespace(student):
    """The names a student's notebook defines, its cells run in order (a cell that raises stops the rest)."""
    names, complete = _runs_namespace(student.given, student.runs, student.calls)
    names = dict(names)
    if complete:
        try:
            exec(compile(student.plot, f"<{student.name}>", "exec"), names)
        except Exception:  # noqa: BLE001
            pass
    return names
