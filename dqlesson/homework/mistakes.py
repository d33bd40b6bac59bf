r"""The usual mistakes in a 2-DoF robot's ``fkm`` and ``translation_jacobian``, and how to spot one.

Each catalogue entry is ``(what it looks like, model)``: the model ``(l1, l2, θ1, θ2) -> array``
computes what a method with that mistake returns. Every model is built from dqlesson's
:class:`~dqlesson.robots.TwoDofPlanarRobot` (its pose, translation, joint positions and
Jacobian) with changed inputs or a changed product, so that no kinematics is written twice.
:func:`diagnose` names a mistake only when it explains *every* answer the student gave;
the entries differ from each other and from the right answer on the checks' inputs
(``tests/test_homework_mistakes.py`` makes sure).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ..dq import D, vec4
from ..robots import TwoDofPlanarRobot

__all__ = ["reference", "fkm", "jacobian", "joint_positions", "FKM_MISTAKES", "JACOBIAN_MISTAKES", "diagnose",
           "sign_slip"]


@functools.lru_cache(maxsize=64)
def reference(l1, l2):
    """dqlesson's robot with these lengths (the judge), one per pair."""
    return TwoDofPlanarRobot(l1, l2)


def fkm(l1, l2, a, b):
    """The right translation ``(x, y, z)`` [m]."""
    return reference(l1, l2).fkm([a, b]).vec3()


def jacobian(l1, l2, a, b):
    """The right translation Jacobian (3, 2)."""
    return reference(l1, l2).translation_jacobian([a, b])


def joint_positions(l1, l2, a, b):
    """Base, elbow and end effector (3, 3) [m]."""
    return reference(l1, l2).joint_positions([a, b])


def _turned(v, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


def _columns(first, second):
    return np.column_stack([first, second])


def _absolute_theta2(l1, l2, a, b):
    """The Jacobian of l1(cos θ1, sin θ1) + l2(cos θ2, sin θ2): the right one of θ = (θ1, θ2 − θ1), unmixed."""
    J = jacobian(l1, l2, a, b - a)
    return _columns(J[:, 0] - J[:, 1], J[:, 1])


#: The usual mistakes in fkm, tried in this order.
FKM_MISTAKES = (
    ("l1 and l2 are swapped", lambda l1, l2, a, b: fkm(l2, l1, a, b)),
    ("θ2 is used as an absolute angle: it is measured from link 1, so link 2 points at θ1 + θ2",
     lambda l1, l2, a, b: fkm(l1, l2, a, b - a)),
    ("the angles are taken as degrees: they are radians",
     lambda l1, l2, a, b: fkm(l1, l2, math.radians(a), math.radians(b))),
    ("l2 is ignored (only link 1 counts)", lambda l1, l2, a, b: joint_positions(l1, l2, a, b)[1]),
    ("link 1 is left out: the end effector is at the elbow plus link 2",
     lambda l1, l2, a, b: joint_positions(l1, l2, a, b)[2] - joint_positions(l1, l2, a, b)[1]),
    ("l1 is used for both links", lambda l1, l2, a, b: fkm(l1, l1, a, b)),
    ("l2 is used for both links", lambda l1, l2, a, b: fkm(l2, l2, a, b)),
    ("each rotation turns by 2θ: the rotation by θ about z is cos(θ/2) + k̂ sin(θ/2)",
     lambda l1, l2, a, b: fkm(l1, l2, 2 * a, 2 * b)),
    ("everything is twice as far as it should be: the translations lack their ½ (a link of length l is "
     "1 + ½ε l î), or the translation is doubled (translation(x) already is 2·D(x)·P(x)*)",
     lambda l1, l2, a, b: 2 * fkm(l1, l2, a, b)),
    ("everything is half as far as it should be: the translation is 2·D(x)·P(x)*, the factor 2 is missing",
     lambda l1, l2, a, b: 0.5 * fkm(l1, l2, a, b)),
    ("x and y are swapped", lambda l1, l2, a, b: fkm(l1, l2, a, b)[[1, 0, 2]]),
    ("the rotations turn the wrong way: the rotation by θ about z is cos(θ/2) + k̂ sin(θ/2), with a plus",
     lambda l1, l2, a, b: fkm(l1, l2, -a, -b)),
    ("each link comes before its joint's rotation: the pose is r(θ1) t(l1) r(θ2) t(l2) — turn, then walk",
     lambda l1, l2, a, b: fkm(l1, l2, 0.0, a)),
    ("the links point along ĵ: a link of length l is a translation along x, 1 + ½ε l î",
     lambda l1, l2, a, b: fkm(l1, l2, a + math.pi / 2, b)),
    ("the translation is taken as 2·P(x)*·D(x): the order is 2·D(x)·P(x)*",
     lambda l1, l2, a, b: _turned(fkm(l1, l2, a, b), -(a + b))),
    ("it returns the dual part D(x), not the translation 2·D(x)·P(x)*",
     lambda l1, l2, a, b: np.asarray(vec4(D(reference(l1, l2).pose([a, b]))), dtype=float)[1:]),
)

#: The usual mistakes in translation_jacobian, as :data:`FKM_MISTAKES` (models give (3, 2)).
JACOBIAN_MISTAKES = (
    ("the columns are swapped: column i is ∂t/∂θi", lambda l1, l2, a, b: jacobian(l1, l2, a, b)[:, ::-1]),
    ("the x and y rows are swapped: the rows are x, y, z", lambda l1, l2, a, b: jacobian(l1, l2, a, b)[[1, 0, 2]]),
    ("l1 and l2 are swapped", lambda l1, l2, a, b: jacobian(l2, l1, a, b)),
    ("l1 is used for both links", lambda l1, l2, a, b: jacobian(l1, l1, a, b)),
    ("in column 1 (∂t/∂θ1) l1 and l2 are swapped",
     lambda l1, l2, a, b: _columns(jacobian(l2, l1, a, b)[:, 0], jacobian(l1, l2, a, b)[:, 1])),
    ("column 2 (∂t/∂θ2) has l1 where l2 belongs",
     lambda l1, l2, a, b: _columns(jacobian(l1, l2, a, b)[:, 0], jacobian(l2, l1, a, b)[:, 1])),
    ("θ2 is used as an absolute angle: link 2 points at θ1 + θ2", _absolute_theta2),
    ("the angles are taken as degrees: they are radians",
     lambda l1, l2, a, b: jacobian(l1, l2, math.radians(a), math.radians(b))),
    ("l2 is ignored (only link 1 counts)", lambda l1, l2, a, b: _columns(
        jacobian(l1, l2, a, b)[:, 0] - jacobian(l1, l2, a, b)[:, 1], np.zeros(3))),
    ("column 1 lacks link 2's terms: turning θ1 moves link 2 too",
     lambda l1, l2, a, b: _columns(jacobian(l1, l2, a, b)[:, 0] - jacobian(l1, l2, a, b)[:, 1],
                                   jacobian(l1, l2, a, b)[:, 1])),
    ("column 2 repeats column 1: turning θ2 moves link 2 only, ∂t/∂θ2 = l2·(−sin(θ1+θ2), cos(θ1+θ2), 0)",
     lambda l1, l2, a, b: _columns(jacobian(l1, l2, a, b)[:, 0], jacobian(l1, l2, a, b)[:, 0])),
    ("the whole matrix has the wrong sign", lambda l1, l2, a, b: -jacobian(l1, l2, a, b)),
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
        expected, atol = jacobian(*inputs), tolerance(*inputs[:2])
        if not np.allclose(np.abs(answer), np.abs(expected), rtol=0, atol=atol):
            return None
        wrong |= (np.abs(answer - expected) > atol) & (np.abs(expected) > atol)
    if not wrong.any():
        return None
    entries = [f"J[{r}, {c}] (∂{'xyz'[r]}/∂θ{c + 1})" for r, c in zip(*np.nonzero(wrong))]
    return f"{', '.join(entries)} {'has' if len(entries) == 1 else 'have'} the wrong sign (a sign slip)"
