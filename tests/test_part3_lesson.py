"""Lesson 7's numbers (dqlesson.lessons.part3) against the lesson's facts, recomputed with numpy
and the dqrobotics wheel; the rank demo is the 3×4 one the text describes."""
import numpy as np
import pytest

from dqlesson.lessons import part3


def test_the_matrices_have_the_lessons_ranks_and_singular_values():
    assert np.linalg.matrix_rank(np.array(part3.IDENTITY)) == 3
    assert np.linalg.matrix_rank(np.array(part3.A_RANK_DEFICIENT)) == 2
    A = np.array(part3.A_FULL_ROW_RANK)
    assert A.shape == (3, 4) and np.linalg.matrix_rank(A) == 3
    np.testing.assert_allclose(np.linalg.svd(A, compute_uv=False), [6.8394, 2.0939, 0.9158], atol=1e-4)
    B = np.array(part3.B_RANK_DEFICIENT)
    assert B.shape == (3, 4) and np.linalg.matrix_rank(B) == 2
    np.testing.assert_allclose(B @ np.linalg.pinv(B), [[0.5, 0, 0.5], [0, 1, 0], [0.5, 0, 0.5]], atol=1e-12)
    row = B.reshape(1, 12)                      # the Python port's slip: one row of twelve
    assert np.linalg.matrix_rank(row) == 1 and np.allclose(row @ np.linalg.pinv(row), [[1.0]])


def test_the_task_and_the_controls():
    """What the lesson's numbers are for, not the numbers copied: the target lies at the arm's reach
    (the runs end in a singular posture), the singular start is singular and the regular one is not,
    the nine dampings start with the plain pseudo-inverse and grow, the horizon's samples are the
    lesson's 0:τ:T, and every slider starts within its range."""
    from dqlesson.robotics import planar_robot_dh, translation_jacobian

    robot = planar_robot_dh(part3.LENGTHS)

    def rank(theta):
        q = np.full(part3.DOF, theta)
        return np.linalg.matrix_rank(np.asarray(translation_jacobian(robot.pose_jacobian(q), robot.fkm(q))))

    assert np.linalg.norm(part3.TARGET) == pytest.approx(sum(part3.LENGTHS))
    assert rank(part3.CONDITIONS[part3.CONDITION_SINGULAR]) < rank(part3.CONDITIONS[part3.CONDITION_REGULAR]) == 2
    dampings = part3.HOMEWORK_DAMPINGS
    assert dampings[0] == 0 and all(a < b for a, b in zip(dampings, dampings[1:]))
    assert part3.SAMPLES == len(np.arange(0.0, part3.HORIZON + part3.TAU / 2, part3.TAU))
    for slider in (part3.POSTURE_SLIDER, part3.DAMPING_SLIDER, part3.PERCENTAGE_SLIDER, part3.PLOT_U_DAMPING_SLIDER):
        assert slider.low <= slider.value <= slider.high


def test_ranks_of_the_lessons_postures_with_the_wheel():
    dqrobotics = pytest.importorskip("dqrobotics")
    from dqrobotics.robot_modeling import DQ_SerialManipulatorDH

    robot = DQ_SerialManipulatorDH(np.array([[0.0] * 7, [0.0] * 7, [1.0] * 7, [0.0] * 7, [0.0] * 7]))

    def rank(q):
        return np.linalg.matrix_rank(robot.translation_jacobian(robot.pose_jacobian(q), robot.fkm(q)))

    assert rank(np.random.default_rng(part3.RANDOM_SEED).random(7)) == 2 and rank(np.zeros(7)) == 1
    assert dqrobotics.vec3(dqrobotics.translation(robot.fkm(np.zeros(7)))).tolist() == [7.0, 0.0, 0.0]
