"""The lesson's checkpoint exercises, answered as students answer them: right (in every form),
rounded, in degrees, close, wrong, infinite, not at all — and the message each one reads."""
import math

import numpy as np
import pytest
import sympy

from dqlesson.homework import checkpoints as cp
from dqlesson.homework.report import FAILED, NOT_TESTED, PASSED

#: Exercise 3.1: t_x = 0.5 m, l1 = 1 m; the other branch is −π/3 (written here from the geometry,
#: not from the check: cos(±60°) = 0.5).
OTHER = -math.pi / 3
#: Exercise 7.1: t_d = (2.4, −1.8, 0) m is 3 m from the base, so the tip stops 3 − 1 = 2 m from it.
FINAL_ERROR = 2.0
#: Exercise 8.2: the lesson's target (0.16, −0.78) m; ητ < 2 l1/‖t_d‖.
GAIN_LIMIT = 2 / math.hypot(0.16, 0.78)


def reported(check, *answer, **options):
    """``(passed, status, message, text, html)`` of one check call, its report captured."""
    shown = []
    original = cp.show
    cp.show = shown.append
    try:
        passed = check(*answer, **options)
    finally:
        cp.show = original
    (report,) = shown
    (_, status, message), = report.rows
    return passed, status, message, str(report), report._repr_html_()


# ---------------------------------------------------------------------- Exercise 3.1, the other IKM branch
@pytest.mark.parametrize("answer", [OTHER, OTHER + 2 * math.pi, OTHER - 4 * math.pi, np.float64(OTHER),
                                    -sympy.acos(sympy.Rational(1, 2)), [OTHER], -1.047, -1.05, 5.236])
def test_other_branch_right_and_rounded_answers_pass(answer):
    passed, status, message, _, _ = reported(cp.check_other_ikm_branch, answer)
    assert passed and status == PASSED and "the other branch" in message


@pytest.mark.parametrize("answer", [-1.0, -1.08, -1.01])
def test_other_branch_close_answers_ask_for_more_digits(answer):
    passed, status, message, _, _ = reported(cp.check_other_ikm_branch, answer)
    assert not passed and status == FAILED
    assert "close" in message and "more digits" in message and "expression" in message


@pytest.mark.parametrize("answer,named", [
    (-60, "read in degrees, that is the right joint value"), (300, "read in degrees, that is the right joint value"),
    (60, "read in degrees, that is the branch robot.ikm_tx already gives"), (-420, "read in degrees, that is the right joint value"),
    (120, "read in degrees, that is the mirror across the y axis"), (-120, "read in degrees, that is the mirror across the y axis"),
])
def test_other_branch_recognises_degrees_for_every_branch_and_sign(answer, named):
    passed, status, message, _, _ = reported(cp.check_other_ikm_branch, answer)
    assert not passed and named in message and "radians" in message


@pytest.mark.parametrize("answer,named", [
    (math.pi / 3, "already gives"), (2 * math.pi / 3, "mirror across the y axis"),
    (0.3, "t_x = l1 cos θ1 = 0.955"),
])
def test_other_branch_names_the_mistake(answer, named):
    passed, status, message, _, _ = reported(cp.check_other_ikm_branch, answer)
    assert not passed and status == FAILED and named in message and "close" not in message


def test_other_branch_of_another_coordinate():
    # t_x = 0.02 m: the other branch is -acos(0.02) = -1.5508 rad; three digits pass
    assert reported(cp.check_other_ikm_branch, -1.551, tx=0.02)[0]
    assert "t_x = l1 cos θ1" in reported(cp.check_other_ikm_branch, 1.0, tx=0.02)[2]


# ---------------------------------------------------------------------- not answered, unreadable
@pytest.mark.parametrize("check,answer", [
    (cp.check_other_ikm_branch, (None,)), (cp.check_pinv_by_hand, (None,)), (cp.check_stable_range, (None, None)),
    (cp.check_stable_range, (0, None)), (cp.check_final_error, (None,)), (cp.check_gain_limit, (None,)),
])
def test_an_unanswered_exercise_is_neutral(check, answer):
    passed, status, _, text, page = reported(check, *answer)
    assert not passed and status == NOT_TESTED
    assert text.endswith("not answered yet (replace None by your answer and run the cell)")
    assert "failed" not in text and "failed" not in page and "<table" not in page and "#cf222e" not in page


def test_unreadable_answers():
    message = reported(cp.check_other_ikm_branch, "1.5")[2]
    assert "is the text '1.5'" in message
    message = reported(cp.check_other_ikm_branch, sympy.Symbol("x"))[2]
    assert "holds symbols (x)" in message
    passed, _, _, text, page = reported(cp.check_other_ikm_branch, 0.3)
    assert "some checks failed" in text and "#cf222e" in page          # an answered wrong exercise is red


# ---------------------------------------------------------------------- Exercise 5.1, J+ by hand
@pytest.mark.parametrize("answer", [[-0.5, 0, 0], [[-0.5, 0, 0]], [[-0.5], [0], [0]], np.array([-0.5, 0.0, 0.0]),
                                    sympy.Matrix([[-sympy.Rational(1, 2), 0, 0]]), (-0.5, 1e-17, 0), [-0.501, 0, 0]])
def test_pinv_by_hand_accepts_rows_columns_sympy_and_rounding(answer):
    assert reported(cp.check_pinv_by_hand, answer)[0]


@pytest.mark.parametrize("answer,named", [([-2, 0, 0], "Jᵀ itself"), ([-1, 0, 0], "divided by l1 once"),
                                          ([0.5, 0, 0], "sign is flipped"), ([-0.5, 0], "three entries"),
                                          ([0, -0.5, 0], "compute Jᵀ at this θ1 first"), ([-0.48, 0, 0], "close")])
def test_pinv_by_hand_names_the_mistake(answer, named):
    passed, _, message, _, _ = reported(cp.check_pinv_by_hand, answer)
    assert not passed and named in message


# ---------------------------------------------------------------------- Exercise 8.1, the stable range
@pytest.mark.parametrize("low,high,passed,named", [
    (0, 2, True, "0 < ητ < 2"), (0.0, 2.0000001, True, "0 < ητ < 2"), (0, 1.995, True, "0 < ητ < 2"),
    (0, 1.95, False, "close"), (0, 1, False, "alternating its sign"),
    (-2, 2, False, "cannot be"), (0, 4, False, "|1 − ητ| < 1"),
    (0, math.inf, False, "a larger gain is not always better"), (0, float("inf"), False, "the error grows"),
])
def test_stable_range(low, high, passed, named):
    result = reported(cp.check_stable_range, low, high)
    assert result[0] is passed and named in result[2]
    assert "not finite" not in result[2]


# ---------------------------------------------------------------------- Exercise 8.2, the one-link limit
@pytest.mark.parametrize("answer,passed,named", [
    (GAIN_LIMIT, True, "η up to 2511"), (2.51, True, "2 l1/‖t_d‖"), (2.45, False, "close"),
    (2, False, "J J⁺ = I"), (2 * math.hypot(0.16, 0.78), False, "upside down"),
    (1 / math.hypot(0.16, 0.78), False, "the fastest run"), (math.inf, False, "has a limit too"),
])
def test_gain_limit(answer, passed, named):
    result = reported(cp.check_gain_limit, answer)
    assert result[0] is passed and named in result[2]


# ---------------------------------------------------------------------- Exercise 7.1, the final error
@pytest.mark.parametrize("answer,passed,named", [
    (math.hypot(2.4, 1.8) - 1, True, "nearest"), (2, True, "nearest"), (2.005, True, "nearest"),
    (2.05, False, "close"), (3, False, "distance from the base"), (4, False, "farthest point"),
    (0, False, "cannot reach 0"), (1.5, False, "where on its circle"),
])
def test_final_error(answer, passed, named):
    result = reported(cp.check_final_error, answer)
    assert result[0] is passed and named in result[2]


def test_final_error_rounded_for_the_lessons_far_target():
    # (1.5, 1.5): √4.5 − 1 = 1.1213 m; 1.12 is that value rounded to three digits
    assert reported(cp.check_final_error, 1.12, td=(1.5, 1.5, 0))[0]
    assert "close" in reported(cp.check_final_error, 1.1, td=(1.5, 1.5, 0))[2]
