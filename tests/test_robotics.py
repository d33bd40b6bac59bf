"""dqlesson.robotics against the dqrobotics wheel, the facts of lessons 6 and 7, and its own input checks."""
import math

import numpy as np
import pytest
import sympy

dqrobotics = pytest.importorskip("dqrobotics")
from dqrobotics.robot_control import ControlObjective as WheelObjective  # noqa: E402
from dqrobotics.robot_control import DQ_PseudoinverseController as WheelController  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH  # noqa: E402

from dqlesson import robotics  # noqa: E402
from dqlesson.robotics import (DQ, ControlObjective, DQ_PseudoinverseController, DQ_SerialManipulatorDH,  # noqa: E402
                               E_, i_, j_, k_, planar_robot_dh, pseudoinverse_control_run, translation, vec4, vec8)

TOL = 1e-12
OBJECTIVES = [(ControlObjective.Translation, WheelObjective.Translation),
              (ControlObjective.Rotation, WheelObjective.Rotation),
              (ControlObjective.Pose, WheelObjective.Pose)]


def random_dh(rng, n):
    """A random DH table (5, n): angles in [-pi, pi], lengths in [-1, 1], a random mix of joint types."""
    return np.vstack([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1, 1, n), rng.uniform(-1, 1, n),
                      rng.uniform(-np.pi, np.pi, n), rng.integers(0, 2, n).astype(float)])


def wheel_vec8(x):
    return np.asarray(x.vec8(), dtype=float)


CASES = [(seed, n) for seed in range(12) for n in (1, 2, 3, 5, 7)]


@pytest.mark.parametrize("seed,n", CASES)
def test_kinematics_equal_the_wheel(seed, n):
    rng = np.random.default_rng(seed)
    dh = random_dh(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    ours, wheel = DQ_SerialManipulatorDH(dh), WheelDH(dh)
    x, wx = ours.fkm(q), wheel.fkm(q)
    np.testing.assert_allclose(vec8(x), wheel_vec8(wx), atol=TOL, rtol=0)
    J, wJ = ours.pose_jacobian(q), wheel.pose_jacobian(q)
    assert J.shape == (8, n)
    np.testing.assert_allclose(J, wJ, atol=TOL, rtol=0)
    np.testing.assert_allclose(ours.translation_jacobian(J, x), wheel.translation_jacobian(wJ, wx), atol=TOL, rtol=0)
    np.testing.assert_allclose(robotics.rotation_jacobian(J), wheel.rotation_jacobian(wJ), atol=TOL, rtol=0)
    for ith in range(n):
        np.testing.assert_allclose(vec8(ours.fkm(q, ith)), wheel_vec8(wheel.fkm(q, ith)), atol=TOL, rtol=0)
        np.testing.assert_allclose(ours.pose_jacobian(q, ith), wheel.pose_jacobian(q, ith), atol=TOL, rtol=0)


def random_reference(rng, objective):
    r = (DQ(rng.normal(size=4))).normalize()
    t = DQ(rng.uniform(-2, 2, 3))
    if objective is ControlObjective.Translation:
        return vec4(t)
    if objective is ControlObjective.Rotation:
        return vec4(r)
    return vec8(r + E_ * t * r / 2)


def exact_damped_control(J, error, gain, damping):
    """-gain (J^T J + damping^2 I)^-1 J^T error in 50 digits (mpmath): the law without rounding."""
    import mpmath

    with mpmath.workdps(50):
        Jm, em = mpmath.matrix(J.tolist()), mpmath.matrix(list(error))
        u = -gain * (Jm.T * Jm + mpmath.mpf(damping) ** 2 * mpmath.eye(J.shape[1])) ** -1 * Jm.T * em
        return np.array(u.tolist(), dtype=float).ravel()


@pytest.mark.parametrize("damping", [0.0, 0.05, 1.0])
@pytest.mark.parametrize("objective,wheel_objective", OBJECTIVES)
@pytest.mark.parametrize("seed,n", CASES[::3])
def test_controller_equals_the_wheel(seed, n, objective, wheel_objective, damping):
    """u and the error equal the wheel's to 1e-12 (relative to max|u|), except where the wheel's own rounding is
    larger: its damped law inverts J^T J + lambda^2 I, which loses cond(J^T J + lambda^2 I) * eps; there u is
    checked against the law evaluated in 50 digits instead (to 1e-12)."""
    rng = np.random.default_rng(100 + seed)
    dh = random_dh(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    reference = random_reference(rng, objective)
    ours, wheel = DQ_PseudoinverseController(DQ_SerialManipulatorDH(dh)), WheelController(WheelDH(dh))
    for c, o in ((ours, objective), (wheel, wheel_objective)):
        c.set_control_objective(o)
        c.set_gain(3.0)
        c.set_damping(damping)
    u, wu = ours.compute_setpoint_control_signal(q, reference), wheel.compute_setpoint_control_signal(q, reference)
    np.testing.assert_allclose(ours.get_last_error_signal(), wheel.get_last_error_signal(), atol=TOL, rtol=0)
    scale = max(1.0, np.abs(wu).max())
    J = ours.get_jacobian(q)
    if damping > 0:
        wheel_rounding = 4 * np.finfo(float).eps * np.linalg.cond(J.T @ J + damping ** 2 * np.eye(n))
        np.testing.assert_allclose(u, exact_damped_control(J, ours.get_last_error_signal(), 3.0, damping),
                                   atol=TOL * scale, rtol=0)
    else:
        s = np.linalg.svd(J, compute_uv=False)
        kept = s[s > max(J.shape) * s[0] * np.finfo(float).eps]
        wheel_rounding = 4 * np.finfo(float).eps * kept[0] / kept[-1] if kept.size else 0.0  # J = 0: u = 0
    np.testing.assert_allclose(u, wu, atol=max(TOL, wheel_rounding) * scale, rtol=0)


def wheel_run(dh, q0, reference, wheel_objective, gain, damping, steps=101, tau=0.01):
    """The lessons' loop on the wheel: (q used at each step (N, n), u (N, n), error (N, m), q_final)."""
    c = WheelController(WheelDH(dh))
    c.set_control_objective(wheel_objective)
    c.set_gain(gain)
    c.set_damping(damping)
    q = np.array(q0, dtype=float)
    qs, us, es = [], [], []
    for _ in range(steps):
        u = c.compute_setpoint_control_signal(q, reference)
        qs.append(q.copy()), us.append(u), es.append(c.get_last_error_signal())
        q = q + tau * u
    return np.array(qs), np.array(us), np.array(es), q


LESSON6_Q0 = [-0.4, 1.71, 0.85]
TD = 1.25 * i_ + 1.25 * j_
GAMMA = 0.49
RD = math.cos(GAMMA / 2) + k_ * math.sin(GAMMA / 2)
XD = RD + E_ * TD * RD / 2


@pytest.mark.parametrize("objective,wheel_objective,reference,t_final,phi_final,max_u", [
    (ControlObjective.Translation, WheelObjective.Translation, vec4(TD), (1.2465, 1.2509), None, 1.46),
    (ControlObjective.Rotation, WheelObjective.Rotation, vec4(RD), None, 0.500, 2.47),
    (ControlObjective.Pose, WheelObjective.Pose, vec8(XD), (1.2445, 1.2516), 0.500, 9.77),
])
def test_lesson6_control_runs(objective, wheel_objective, reference, t_final, phi_final, max_u):
    robot = planar_robot_dh([1, 1, 1])
    run = pseudoinverse_control_run(robot, LESSON6_Q0, reference, objective, gain=5.0)
    wq, wu, we, wq_final = wheel_run(robot.dh, LESSON6_Q0, reference, wheel_objective, 5.0, 0.0)
    assert run.time.shape == (101,) and run.q.shape == (101, 3)
    np.testing.assert_allclose(run.q, wq, atol=1e-12, rtol=0)
    np.testing.assert_allclose(run.u, wu, atol=1e-11, rtol=0)
    np.testing.assert_allclose(run.error, we, atol=1e-12, rtol=0)
    np.testing.assert_allclose(run.q_final, wq_final, atol=1e-12, rtol=0)
    x = robot.fkm(run.q_final)
    if t_final is not None:
        np.testing.assert_allclose(translation(x).vec3()[:2], t_final, atol=5e-5)
    if phi_final is not None:
        assert round(x.rotation_angle(), 3) == phi_final
    assert round(np.abs(run.u).max(), 2) == max_u


def test_lesson6_fkm_demo():
    robot = planar_robot_dh([1, 1, 1])
    q = [-0.1, 0.55, -1.02]
    x = robot.fkm(q)
    np.testing.assert_allclose(vec8(x), [0.9597, 0, 0, -0.2812, 0, 1.3422, 0.2867, 0], atol=5e-5)
    np.testing.assert_allclose(translation(x).vec3(), [2.7374, -0.2045, 0], atol=5e-5)
    Jt = robot.translation_jacobian(robot.pose_jacobian(q), x)
    np.testing.assert_allclose(Jt, [[0, 0, 0], [0.2045, 0.1047, 0.5396], [2.7374, 1.7423, 0.8419], [0, 0, 0]],
                               atol=5e-5)


LESSON7_TD = vec4(7 * j_)
DAMPINGS = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1]


@pytest.mark.parametrize("damping,max_u,final_error", [(0.0, 440, None), (1.0, 22, 0.09)])
def test_lesson7_runs(damping, max_u, final_error):
    robot = planar_robot_dh([1] * 7)
    run = pseudoinverse_control_run(robot, [0.0] * 7, LESSON7_TD, ControlObjective.Translation, gain=10.0,
                                    damping=damping)
    if damping == 0:
        np.testing.assert_allclose(run.u[0], [3.5, 3, 2.5, 2, 1.5, 1, 0.5], atol=1e-12)
    assert round(run.control_norm.max(), -1 if max_u > 100 else 0) == max_u
    if final_error is not None:
        assert round(run.error_norm[-1], 2) == final_error
    wq, wu, we, _ = wheel_run(robot.dh, [0.0] * 7, LESSON7_TD, WheelObjective.Translation, 10.0, damping)
    np.testing.assert_allclose(run.u, wu, rtol=1e-9, atol=1e-9 * np.abs(wu).max())
    np.testing.assert_allclose(run.error, we, atol=1e-9)


def test_symbolic_planar_arm_equals_numeric():
    theta = sympy.symbols("theta1:4", real=True)
    robot = planar_robot_dh([1, 1, 1])
    x = robot.fkm(theta)
    J = robot.pose_jacobian(theta)
    Jt = robot.translation_jacobian(J, x)
    assert x.is_symbolic and isinstance(J, sympy.MatrixBase) and J.shape == (8, 3) and Jt.shape == (4, 3)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (4, 3)):
        values = dict(zip(theta, q))
        wheel = WheelDH(robot.dh)
        wx, wJ = wheel.fkm(q), wheel.pose_jacobian(q)
        np.testing.assert_allclose(np.array(x.subs(values).vec8(), dtype=float), wheel_vec8(wx), atol=TOL)
        np.testing.assert_allclose(np.array(J.subs(values), dtype=float), wJ, atol=TOL)
        np.testing.assert_allclose(np.array(Jt.subs(values), dtype=float), wheel.translation_jacobian(wJ, wx),
                                   atol=TOL)
