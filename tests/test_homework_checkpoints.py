"""The lesson's checkpoint exercises: every correct form accepted, each known mistake named."""
import math

import numpy as np
import pytest
import sympy

from dqlesson import lesson
from dqlesson.homework import checkpoints as cp
from dqlesson.homework.report import FAILED, NOT_TESTED, PASSED

TX, L1 = lesson.IKM_TX.value, lesson.L1
OTHER = -math.acos(TX / L1)


def row(report):
    (only,) = report.rows
    return only


@pytest.mark.parametrize("answer", [OTHER, OTHER + 2 * math.pi, OTHER - 4 * math.pi, np.float64(OTHER),
                                    -sympy.acos(sympy.Rational(1, 50)), [OTHER], round(OTHER, 6)])
def test_other_branch_accepts_every_form_of_the_right_angle(answer):
    part, status, message = row(cp.checkpoint_report("ikm", "t", answer, cp._other_branch_judge(TX, L1)))
    assert status == PASSED and "the other branch" in message
    assert cp.check_other_ikm_branch(answer, show_report=False)


@pytest.mark.parametrize("answer,named", [
    (math.acos(TX), "already gives"), (math.pi - math.acos(TX), "mirror across the y axis"),
    (math.degrees(OTHER), "degrees"), (0.3, "t_x = l1 cos θ1 = 0.955"),
])
def test_other_branch_names_the_mistake(answer, named):
    part, status, message = row(cp.checkpoint_report("ikm", "t", answer, cp._other_branch_judge(TX, L1)))
    assert status == FAILED and named in message


def test_unanswered_and_unreadable_answers():
    assert row(cp.checkpoint_report("ikm", "t", None, cp._other_branch_judge(TX, L1)))[1] == NOT_TESTED
    part, status, message = row(cp.checkpoint_report("ikm", "t", "1.5", cp._other_branch_judge(TX, L1)))
    assert status == FAILED and "is the text '1.5'" in message
    assert row(cp.checkpoint_report("ikm", "t", sympy.Symbol("x"), cp._other_branch_judge(TX, L1)))[1] == FAILED
    assert not cp.check_stable_range(None, 2, show_report=False)


@pytest.mark.parametrize("answer", [[-0.5, 0, 0], [[-0.5, 0, 0]], [[-0.5], [0], [0]], np.array([-0.5, 0.0, 0.0]),
                                    sympy.Matrix([[-sympy.Rational(1, 2), 0, 0]]), (-0.5, 1e-17, 0)])
def test_pinv_by_hand_accepts_rows_columns_and_sympy(answer):
    assert cp.check_pinv_by_hand(answer, show_report=False)


@pytest.mark.parametrize("answer,named", [([-2, 0, 0], "Jᵀ itself"), ([-1, 0, 0], "divided by l1 once"),
                                          ([0.5, 0, 0], "sign is flipped"), ([-0.5, 0], "three entries"),
                                          ([0, -0.5, 0], "expected [-0.5, 0, 0]")])
def test_pinv_by_hand_names_the_mistake(answer, named, capsys):
    assert not cp.check_pinv_by_hand(answer, show_report=True)
    assert named in capsys.readouterr().out


@pytest.mark.parametrize("low,high,passed,named", [
    (0, 2, True, "0 < ητ < 2"), (0.0, 2.0000001, True, "0 < ητ < 2"), (0, 1, False, "alternating its sign"),
    (-2, 2, False, "cannot be"), (0, 4, False, "|1 − ητ| < 1"),
])
def test_stable_range(low, high, passed, named, capsys):
    assert cp.check_stable_range(low, high) is passed
    assert named in capsys.readouterr().out


@pytest.mark.parametrize("answer,passed,named", [
    (math.hypot(1.5, 1.5) - 1, True, "nearest"), (1.1213, True, "nearest"), (1.12, False, "expected the distance"),
    (math.hypot(1.5, 1.5), False, "distance from the base"), (math.hypot(1.5, 1.5) + 1, False, "farthest point"),
    (0, False, "cannot reach 0"),
])
def test_final_error(answer, passed, named, capsys):
    assert cp.check_final_error(answer, td=(1.5, 1.5, 0)) is passed
    assert named in capsys.readouterr().out
