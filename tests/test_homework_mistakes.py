"""The catalogues of usual mistakes: every entry is a real mistake (far from the right answer),
no two entries can be mistaken for each other on the checks' inputs — the fixed ones and those
a grader draws from a seed — and a diagnosis is only ever shown when one entry explains every
answer."""
import itertools

import numpy as np
import pytest

from dqlesson.homework.part1 import mistakes, robot_class

#: The seeds tried besides the fixed inputs (None): a grader draws others, the catalogue must hold for any.
SEEDS = (None, 1, 2)
INPUTS = [(l1, l2, *theta) for l1, l2 in robot_class.LENGTH_PAIRS for theta in robot_class.CONFIGURATIONS]
CATALOGUES = {"fkm": (mistakes.FKM_MISTAKES, mistakes.right_fkm, robot_class.FKM_TOLERANCE),
              "translation_jacobian": (mistakes.JACOBIAN_MISTAKES, mistakes.right_jacobian, robot_class.JACOBIAN_TOLERANCE)}


def inputs_of(seed):
    return [(l1, l2, *theta) for l1, l2 in robot_class.LENGTH_PAIRS for theta in robot_class.inputs(seed).configurations]


def largest_gap(f, g, inputs=INPUTS):
    return max(np.abs(f(*x) - g(*x)).max() / (x[0] + x[1]) for x in inputs)


@pytest.mark.parametrize("method", CATALOGUES)
def test_every_mistake_is_far_outside_the_tolerance(method):
    catalogue, right, tolerance = CATALOGUES[method]
    for name, model in catalogue:
        assert largest_gap(model, right) > 1000 * tolerance, name


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("method", CATALOGUES)
def test_no_two_mistakes_look_alike(method, seed):
    catalogue, _, tolerance = CATALOGUES[method]
    inputs = inputs_of(seed)
    for (a, f), (b, g) in itertools.combinations(catalogue, 2):
        assert largest_gap(f, g, inputs) > 1000 * tolerance, (a, b)


def test_a_diagnosis_needs_every_answer_explained():
    name, model = mistakes.FKM_MISTAKES[0]
    answers = [(x, model(*x)) for x in INPUTS]
    def within(l1, l2):
        return 1e-9 * (l1 + l2)

    assert mistakes.diagnose(mistakes.FKM_MISTAKES, answers, within) == name
    answers[0] = (INPUTS[0], mistakes.right_fkm(*INPUTS[0]))          # one answer right (l1 != l2): no longer the swap
    assert mistakes.diagnose(mistakes.FKM_MISTAKES, answers, within) is None
