r"""The usual mistakes in a 2-DoF robot's ``fkm`` and ``translation_jacobian``, and how to spot one.

Each catalogue entry is ``(what it looks like, model)``: the model ``(l1, l2, θ1, θ2) -> array``
computes what a method with that mistake returns. Every model is built from dqlesson's
:class:`~dqlesson.planar.TwoDofPlanarRobot` (its pose, translation, joint positions and
Jacobian) with changed inputs or a changed product, so that no kinematics is written twice.
:func:`diagnose` names a mistake only when it explains *every* answer the student gave;
the entries differ from each other and from the right answer on the checks' inputs
(``tests/test_homework_mistakes.py`` makes sure).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ...dq import D, P, k_, vec4
from ...planar import TwoDofPlanarRobot

__all__ = ["reference", "right_fkm", "right_jacobian", "right_joint_positions", "FKM_MISTAKES", "JACOBIAN_MISTAKES",
           "diagnose", "sign_slip"]


@functools.lru_cache(maxsize=64)
def reference(l1, l2):
    """dqlesson's robot with these lengths (the judge), one per pair."""
    return TwoDofPlanarRobot(l1, l2)


def right_fkm(l1, l2, a, b):
    """The right translation ``(x, y, z)`` [m]."""
    return reference(l1, l2).fkm([a, b]).vec3()


def right_jacobian(l1, l2, a, b):
    """The right translation Jacobian (3, 2)."""
    return reference(l1, l2).translation_jacobian([a, b])


def right_joint_positions(l1, l2, a, b):
    """Base, elbow and end effector (3, 3) [m]."""
    return reference(l1, l2).joint_positions([a, b])


def _turned(v, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


def _columns(first, second):
    return np.column_stack([first, second])


def _absolute_theta2(l1, l2, a, b):
    """The Jacobian of l1(cos θ1, sin θ1) + l2(cos θ2, sin θ2): the right one of θ = (θ1, θ2 − θ1), unmixed."""
    J = right_jacobian(l1, l2, a, b - a)
    return _columns(J[:, 0] - J[:, 1], J[:, 1])


def _rotation_jacobian_vec3(l1, l2, a, b):
    """vec3 of ∂r/∂θi, the rotation's Jacobian cut to 3 rows: ∂r/∂θi = ½ k̂ r for both joints (r = P(x))."""
    column = np.asarray((0.5 * k_ * P(reference(l1, l2).pose([a, b]))).vec3(), dtype=float)
    return _columns(column, column)


def _reshaped(l1, l2, a, b):
    """The columns ∂t/∂θ1, ∂t/∂θ2 written as rows and reshaped to (3, 2) instead of transposed."""
    return right_jacobian(l1, l2, a, b).T.reshape(3, 2)


#: The pose, as a message writes it.
_POSE = "x = r(θ1) t(l1) r(θ2) t(l2)"

#: The usual mistakes in fkm, tried in this order: (what is wrong — what to do, model).
FKM_MISTAKES = (
    ("l1 and l2 are swapped: link 1, from the base, is l1 long", lambda l1, l2, a, b: right_fkm(l2, l1, a, b)),
    ("θ2 is used as an absolute angle: it is measured from link 1, so link 2 points at θ1 + θ2",
     lambda l1, l2, a, b: right_fkm(l1, l2, a, b - a)),
    ("the angles are taken as degrees: θ is in radians, use it as it is",
     lambda l1, l2, a, b: right_fkm(l1, l2, math.radians(a), math.radians(b))),
    (f"link 2 is missing: {_POSE}", lambda l1, l2, a, b: right_joint_positions(l1, l2, a, b)[1]),
    (f"link 1 is missing: {_POSE}",
     lambda l1, l2, a, b: right_joint_positions(l1, l2, a, b)[2] - right_joint_positions(l1, l2, a, b)[1]),
    ("l1 is used for both links: link 2 is l2 long", lambda l1, l2, a, b: right_fkm(l1, l1, a, b)),
    ("l2 is used for both links: link 1 is l1 long", lambda l1, l2, a, b: right_fkm(l2, l2, a, b)),
    ("the lengths are left out (each link 1 m): a link of length l is 1 + ½ε l î",
     lambda l1, l2, a, b: right_fkm(1.0, 1.0, a, b)),
    ("each joint turns by 2θ: the half angle is missing, r(θ) = cos(θ/2) + k̂ sin(θ/2)",
     lambda l1, l2, a, b: right_fkm(l1, l2, 2 * a, 2 * b)),
    ("joint 1 turns by 2θ1: its half angle is missing, r(θ1) = cos(θ1/2) + k̂ sin(θ1/2)",
     lambda l1, l2, a, b: right_fkm(l1, l2, 2 * a, b)),
    ("joint 2 turns by 2θ2: its half angle is missing, r(θ2) = cos(θ2/2) + k̂ sin(θ2/2)",
     lambda l1, l2, a, b: right_fkm(l1, l2, a, 2 * b)),
    ("twice as far: the dual part is doubled — t(l) = 1 + ½ε l î, and translation(x) has the 2",
     lambda l1, l2, a, b: 2 * right_fkm(l1, l2, a, b)),
    ("link 1 is twice as long: its ½ is missing, t(l1) = 1 + ½ε l1 î", lambda l1, l2, a, b: right_fkm(2 * l1, l2, a, b)),
    ("link 2 is twice as long: its ½ is missing, t(l2) = 1 + ½ε l2 î", lambda l1, l2, a, b: right_fkm(l1, 2 * l2, a, b)),
    ("everything is half as far: the translation is 2·D(x)·P(x)*, the 2 is missing",
     lambda l1, l2, a, b: 0.5 * right_fkm(l1, l2, a, b)),
    ("x and y are swapped: vec3 is (x, y, z)", lambda l1, l2, a, b: right_fkm(l1, l2, a, b)[[1, 0, 2]]),
    ("the joints turn the wrong way: r(θ) = cos(θ/2) + k̂ sin(θ/2), with a plus",
     lambda l1, l2, a, b: right_fkm(l1, l2, -a, -b)),
    (f"each link comes before its joint's rotation: turn, then walk — {_POSE}",
     lambda l1, l2, a, b: right_fkm(l1, l2, 0.0, a)),
    (f"both rotations come before the links: {_POSE}", lambda l1, l2, a, b: right_fkm(l1, l2, a + b, 0.0)),
    (f"r(θ2) comes after link 2, where it turns nothing: {_POSE}", lambda l1, l2, a, b: right_fkm(l1, l2, a, 0.0)),
    (f"the product is written from the tip back to the base: {_POSE}", lambda l1, l2, a, b: right_fkm(l2, l1, 0.0, b)),
    ("the links point along ĵ: a link of length l is 1 + ½ε l î, along x",
     lambda l1, l2, a, b: right_fkm(l1, l2, a + math.pi / 2, b)),
    ("the translation is taken as 2·P(x)*·D(x): the order is 2·D(x)·P(x)*",
     lambda l1, l2, a, b: _turned(right_fkm(l1, l2, a, b), -(a + b))),
    ("it returns the dual part D(x): return translation(x) = 2·D(x)·P(x)*",
     lambda l1, l2, a, b: np.asarray(vec4(D(reference(l1, l2).pose([a, b]))), dtype=float)[1:]),
)

#: The usual mistakes in translation_jacobian, as :data:`FKM_MISTAKES` (models give (3, 2)).
JACOBIAN_MISTAKES = (
    ("the columns are swapped: column i is ∂t/∂θi", lambda l1, l2, a, b: right_jacobian(l1, l2, a, b)[:, ::-1]),
    ("the x and y rows are swapped: the rows are x, y, z", lambda l1, l2, a, b: right_jacobian(l1, l2, a, b)[[1, 0, 2]]),
    ("reshape(3, 2) of the rows ∂t/∂θ1, ∂t/∂θ2 keeps their order: use .T or np.column_stack", _reshaped),
    ("l1 and l2 are swapped: link 1 is l1 long", lambda l1, l2, a, b: right_jacobian(l2, l1, a, b)),
    ("l1 is used for both links: link 2's terms have l2", lambda l1, l2, a, b: right_jacobian(l1, l1, a, b)),
    ("the lengths are left out: each term has its link's length, e.g. ∂x/∂θ2 = −l2 sin(θ1 + θ2)",
     lambda l1, l2, a, b: right_jacobian(1.0, 1.0, a, b)),
    ("in column 1 (∂t/∂θ1) l1 and l2 are swapped",
     lambda l1, l2, a, b: _columns(right_jacobian(l2, l1, a, b)[:, 0], right_jacobian(l1, l2, a, b)[:, 1])),
    ("column 2 (∂t/∂θ2) has l1 where l2 belongs",
     lambda l1, l2, a, b: _columns(right_jacobian(l1, l2, a, b)[:, 0], right_jacobian(l2, l1, a, b)[:, 1])),
    ("θ2 is used as an absolute angle: link 2 points at θ1 + θ2", _absolute_theta2),
    ("the angles are taken as degrees: θ is in radians",
     lambda l1, l2, a, b: right_jacobian(l1, l2, math.radians(a), math.radians(b))),
    ("link 2 is missing: its terms belong in both columns", lambda l1, l2, a, b: _columns(
        right_jacobian(l1, l2, a, b)[:, 0] - right_jacobian(l1, l2, a, b)[:, 1], np.zeros(3))),
    ("column 1 lacks link 2's terms: turning θ1 moves link 2 too",
     lambda l1, l2, a, b: _columns(right_jacobian(l1, l2, a, b)[:, 0] - right_jacobian(l1, l2, a, b)[:, 1],
                                   right_jacobian(l1, l2, a, b)[:, 1])),
    ("column 2 repeats column 1: ∂t/∂θ2 = l2·(−sin(θ1+θ2), cos(θ1+θ2), 0)",
     lambda l1, l2, a, b: _columns(right_jacobian(l1, l2, a, b)[:, 0], right_jacobian(l1, l2, a, b)[:, 0])),
    ("this is the rotation's Jacobian (∂r/∂θ): differentiate the translation t", _rotation_jacobian_vec3),
    ("the whole matrix has the wrong sign: ∂x/∂θ1 = −l1 sin θ1 − l2 sin(θ1 + θ2)",
     lambda l1, l2, a, b: -right_jacobian(l1, l2, a, b)),
)


def diagnose(mistakes, answers, tolerance):
    """The mistake that explains every answer, if one does.

    Parameters
    ----------
    mistakes : sequence of (str, callable)
        :data:`FKM_MISTAKES` or :data:`JACOBIAN_MISTAKES`.
    answers : list of ((l1, l2, θ1, θ2), numpy.ndarray)
        The inputs and what the student's method gave for them.
    tolerance : callable
        ``(l1, l2) -> float``: the agreement asked for these lengths.

    Returns
    -------
    str or None
        The description of the first mistake whose model matches every answer, else None.
    """
    for name, model in mistakes:
        if all(np.allclose(model(*inputs), answer, rtol=0, atol=tolerance(*inputs[:2])) for inputs, answer in answers):
            return name
    return None


def sign_slip(answers, tolerance):
    """Which Jacobian entries have the right size but the wrong sign on every input.

    Parameters and tolerance as in :func:`diagnose` (the answers are (3, 2) arrays).

    Returns
    -------
    str or None
        The entries, as text, or None if the sizes differ too or no sign is wrong.
    """
    wrong = np.zeros((3, 2), dtype=bool)
    for inputs, answer in answers:
        expected, atol = right_jacobian(*inputs), tolerance(*inputs[:2])
        if not np.allclose(np.abs(answer), np.abs(expected), rtol=0, atol=atol):
            return None
        wrong |= (np.abs(answer - expected) > atol) & (np.abs(expected) > atol)
    if not wrong.any():
        return None
    entries = [f"J[{r}, {c}] (∂{'xyz'[r]}/∂θ{c + 1})" for r, c in zip(*np.nonzero(wrong))]
    return f"{', '.join(entries)} {'has' if len(entries) == 1 else 'have'} the wrong sign (a sign slip)"
