"""Homework notebooks for the class grader's tests: Part 1's right answer in cells, the ways to
assemble a notebook from cells, reading the grades' CSV (shared by test_grade.py,
test_grade_attacks.py and test_jupyterlite.py), and an answer as the grader reads it back from the
kernel's reply (the homeworks' both-ways tests)."""
from __future__ import annotations

import csv
import io
from pathlib import Path

import nbformat
from nbformat import v4

from dqgrade import record
from dqlesson.homework.part1 import PARTS

REPO = Path(__file__).resolve().parents[1]

IMPORTS = """\
import math

import matplotlib.pyplot as plt
import numpy as np

from dqlesson import DQ, E_, i_, j_, k_, translation, vec3
from dqlesson.checks import check_position_control, check_two_dof_planar_robot"""

ROBOT = """\
class TwoDofPlanarRobot:
    def __init__(self, l1, l2):
        self.l1, self.l2 = l1, l2

    def fkm(self, theta):
        def r(a):
            return math.cos(a / 2) + k_ * math.sin(a / 2)

        def t(length):
            return 1 + 0.5 * E_ * i_ * length

        return translation(r(theta[0]) * t(self.l1) * r(theta[1]) * t(self.l2))

    def translation_jacobian(self, theta):
        s1, c1 = math.sin(theta[0]), math.cos(theta[0])
        s12, c12 = math.sin(theta[0] + theta[1]), math.cos(theta[0] + theta[1])
        return np.array([[-self.l1 * s1 - self.l2 * s12, -self.l2 * s12],
                         [self.l1 * c1 + self.l2 * c12, self.l2 * c12],
                         [0.0, 0.0]])

    def plot(self, theta):
        elbow = (self.l1 * math.cos(theta[0]), self.l1 * math.sin(theta[0]))
        tip = (elbow[0] + self.l2 * math.cos(theta[0] + theta[1]), elbow[1] + self.l2 * math.sin(theta[0] + theta[1]))
        fig, ax = plt.subplots()
        ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "-o")
        reach = 1.2 * (self.l1 + self.l2)
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        return ax"""

#: The task's given values, in a cell of their own as in the homework (the grader's variations
#: replace them), then the loop, written from them as the skeleton has it.
GIVEN = """\
theta0 = [0.0, math.pi / 2]
td = [0.0, 2.0, 0.0]"""

LOOP = """\
robot = TwoDofPlanarRobot(1.0, 1.0)
eta, tau, threshold = 200.0, 0.001, 0.01
t_d = DQ(td)
theta = np.array(theta0, dtype=float)
theta_history = [theta]
error_old = None
for k in range(10_000):
    error = robot.fkm(theta) - t_d
    theta_dot = -eta * np.linalg.pinv(robot.translation_jacobian(theta)) @ vec3(error)
    theta = theta + tau * theta_dot
    theta_history.append(theta)
    if error_old is not None and np.linalg.norm(vec3(error - error_old)) / tau <= threshold:
        break
    error_old = error
theta_history = np.array(theta_history)"""

CONTROLLER = GIVEN + "\n\n" + LOOP

CHECKS = ["check_two_dof_planar_robot(TwoDofPlanarRobot)",
          "check_position_control(TwoDofPlanarRobot, theta_history, td=td, theta0=theta0)"]

SWAPPED_FKM = ROBOT.replace("t(self.l1) * r(theta[1]) * t(self.l2)", "t(self.l2) * r(theta[1]) * t(self.l1)")

def notebook(*sources, markdown="# Homework"):
    return v4.new_notebook(cells=[v4.new_markdown_cell(markdown), *(v4.new_code_cell(s) for s in sources)])

def right(*extra):
    return notebook(IMPORTS, ROBOT, CHECKS[0], CONTROLLER, CHECKS[1], *extra)

def write(path, nb):
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))

def read_rows(csv_path):
    return {r["student"]: r for r in csv.DictReader(io.StringIO(Path(csv_path).read_text()))}

def points(row):
    return {p: float(row[p]) for p in PARTS}


def as_the_grader_reads(answer):
    """A homework's answer (what its ``answer`` returned in the kernel) as the class grader reads it:
    put in the kernel's reply envelope (:func:`dqgrade.record.answer_text`) and parsed back by
    :func:`dqgrade.record.parse` from the reply's ``repr``, the grader's own code on both sides."""
    data, problem = record.parse(repr(record.answer_text(answer, [])))
    assert problem is None, problem
    return data["answers"]
