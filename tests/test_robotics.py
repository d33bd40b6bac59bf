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
from dqlesson.symbolic import simplify_dq  # noqa: E402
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


def kept_singular_values(J):
    s = np.linalg.svd(J, compute_uv=False)
    return s[s > max(J.shape) * s[0] * np.finfo(float).eps]


def svd_rounding(J, error, gain):
    """4x the first-order rounding of u = -gain J^+ e that any backward-stable method has (the problem's own):
    eps sigma_1 / sigma_r^2 ||e|| gain over the singular values above max(m, n) eps sigma_1 [rad/s]."""
    kept = kept_singular_values(J)
    return 4 * np.finfo(float).eps * kept[0] / kept[-1] ** 2 * np.linalg.norm(error) * gain if kept.size else 0.0


def inverse_rounding(J, error, gain, damping):
    """4x the first-order rounding of the wheel's damped law, which inverts A = J^T J + lambda^2 I:
    eps cond(A) ||A^-1|| ||J^T e|| gain, with ||A^-1|| <= 1/lambda^2 [rad/s]."""
    A = J.T @ J + damping ** 2 * np.eye(J.shape[1])
    return 4 * np.finfo(float).eps * np.linalg.cond(A) * np.linalg.norm(J.T @ error) * gain / damping ** 2


def assert_equals_the_wheel(u, wheel_u, J, error, wheel_error, gain, damping, exact=False):
    """u equals the wheel's to 1e-12 of max(1, max|u|), or, where that is larger, to what the rounding of the
    wheel's method gives: the problem's own (svd_rounding), its inverse's (inverse_rounding, damped), and the last
    bits by which the two errors differ (e is y - y_d, e.g. 1e-4 = 7.0001 - 7), through gain ||J^+|| <= gain /
    sigma_r. With ``exact`` (damped only) u also equals the law evaluated in 50 digits to 1e-12 of max(1, max|u|)
    or to the problem's own rounding."""
    floor = TOL * max(1.0, np.abs(wheel_u).max())
    own = svd_rounding(J, error, gain)
    kept = kept_singular_values(J)
    through_error = 4 * gain * np.linalg.norm(error - wheel_error) / kept[-1] if kept.size else 0.0
    wheel = own + through_error + (inverse_rounding(J, error, gain, damping) if damping > 0 else 0.0)
    np.testing.assert_allclose(u, wheel_u, atol=max(floor, wheel), rtol=0)
    if exact and damping > 0:
        np.testing.assert_allclose(u, exact_damped_control(J, error, gain, damping), atol=max(floor, own), rtol=0)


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
    assert_equals_the_wheel(u, wu, ours.get_jacobian(q), ours.get_last_error_signal(), wheel.get_last_error_signal(),
                            3.0, damping, exact=True)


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
        assert np.argmax(run.control_norm) == 1 and round(run.u[1, 0]) == -281  # t = 0.01 s; the figure's j1 ~ -280
    assert round(run.control_norm.max()) == max_u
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


HOMEWORK_TABLE = {  # lesson 7's homework, re-run with the wheel (facts): max ||u|| per damping, ||e(0)||
    0.0: dict(e0=9.90, max_u=[440, 440, 438, 293, 146, 80, 49, 35, 22]),
    math.pi / 12: dict(e0=3.50, max_u=[5.04, None, None, None, None, None, None, None, 4.33]),
}


def assert_same_steps_as_the_wheel(robot, wq, wu, we, damping):
    """At every joint vector of the wheel's run, dqlesson's controller gives the wheel's error (to 1e-12) and u (see
    assert_equals_the_wheel; at every tenth step also the law in 50 digits). For lambda = 0.001 the wheel's rounding
    reaches 1e-5 of u at q = 0 (cond(J^T J + lambda^2 I) = 1.4e8), and the two trajectories part by as much."""
    controller = DQ_PseudoinverseController(robot)
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(10.0)
    controller.set_damping(damping)
    for k, (q, u_wheel, e_wheel) in enumerate(zip(wq, wu, we)):
        u = controller.compute_setpoint_control_signal(q, LESSON7_TD)
        np.testing.assert_allclose(controller.get_last_error_signal(), e_wheel, atol=TOL, rtol=0)
        assert_equals_the_wheel(u, u_wheel, controller.get_jacobian(q), controller.get_last_error_signal(), e_wheel,
                                10.0, damping, exact=k % 10 == 0)


@pytest.mark.parametrize("theta0,final_first,final_last", [(0.0, 4e-4, 0.091), (math.pi / 12, 1e-4, 0.076)])
def test_lesson7_homework_table(theta0, final_first, final_last):
    """The nine controllers at once equal the nine one at a time and the wheel's loops; the facts' table holds."""
    robot = planar_robot_dh([1] * 7)
    batch = pseudoinverse_control_run(robot, [theta0] * 7, LESSON7_TD, ControlObjective.Translation, gain=10.0,
                                      damping=DAMPINGS)
    assert batch.batched and batch.size == 9 and batch.u.shape == (9, 101, 7) and batch.error.shape == (9, 101, 4)
    table = HOMEWORK_TABLE[theta0]
    np.testing.assert_allclose(batch.error_norm[:, 0], table["e0"], atol=5e-3)
    for b, (damping, expected) in enumerate(zip(DAMPINGS, table["max_u"])):
        single = pseudoinverse_control_run(robot, [theta0] * 7, LESSON7_TD, ControlObjective.Translation, gain=10.0,
                                           damping=damping)
        run = batch.run(b)
        assert run.damping == damping and not run.batched
        for name in ("q", "u", "error", "error_norm", "control_norm", "q_final"):
            np.testing.assert_allclose(getattr(run, name), getattr(single, name), rtol=1e-12, atol=1e-12)
        wq, wu, we, _ = wheel_run(robot.dh, [theta0] * 7, LESSON7_TD, WheelObjective.Translation, 10.0, damping)
        assert_same_steps_as_the_wheel(robot, wq, wu, we, damping)
        if expected is not None:
            digits = 2 if expected < 10 else 0
            assert round(run.control_norm.max(), digits) == expected
    assert round(batch.error_norm[0, -1], 4) == final_first
    assert round(batch.error_norm[-1, -1], 3) == final_last
    assert np.all(np.diff(batch.error_norm[:, -1]) > 0)  # more damping, further from t_d after 1 s


@pytest.mark.parametrize("theta,max_u,max_abs_u", [(math.pi / 2, 15, 25), (1e-5, 3.82e5, None), (1e-9, 3.82e9, None)])
def test_lesson7_one_step(theta, max_u, max_abs_u):
    """One step toward 7j at a uniform posture: max(u) (the lesson's signed maximum) grows as 1/theta."""
    controller = DQ_PseudoinverseController(planar_robot_dh([1] * 7))
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(10.0)
    u = controller.compute_setpoint_control_signal([theta] * 7, LESSON7_TD)
    assert float(f"{u.max():.3g}") == max_u
    if max_abs_u is not None:
        assert round(np.abs(u).max(), 6) == max_abs_u
    J = controller.get_jacobian([theta] * 7)
    s = np.linalg.svd(J, compute_uv=False)
    assert np.linalg.matrix_rank(J) == 2 and round(s[0], 2) == round(math.sqrt(140), 2) if theta < 1e-3 else True


def test_singular_posture_ranks():
    robot = planar_robot_dh([1] * 7)
    J0 = robot.translation_jacobian(robot.pose_jacobian([0.0] * 7), robot.fkm([0.0] * 7))
    assert np.linalg.matrix_rank(J0) == 1
    q = np.random.default_rng(7).uniform(0, 1, 7)
    assert np.linalg.matrix_rank(robot.translation_jacobian(robot.pose_jacobian(q), robot.fkm(q))) == 2


def test_pinv_cut_off_is_the_wheels():
    """dqrobotics' pinv drops singular values below max(m, n) eps sigma_1 (7 eps = 1.55e-15 for J_t, 4x7), numpy's
    below 1e-15 sigma_1; the controller uses the wheel's. At the uniform posture theta_i = theta,
    sigma_2/sigma_1 = 0.714 theta, so the two cut-offs decide differently for theta in about (1.4e-15, 2.2e-15):
    there numpy's keeps sigma_2 (u ~ 1e15) and the wheel's drops it (u is the rank-1 step of q = 0, max 3.5)."""
    robot = planar_robot_dh([1] * 7)

    def max_u(controller, theta):
        return np.abs(controller.compute_setpoint_control_signal(np.full(7, theta), LESSON7_TD)).max()

    ours, wheel = DQ_PseudoinverseController(robot), WheelController(WheelDH(robot.dh))
    for c, o in ((ours, ControlObjective.Translation), (wheel, WheelObjective.Translation)):
        c.set_control_objective(o)
        c.set_gain(10.0)
    for theta in (0.0, 1e-15, 1.8e-15, 3e-15, 1e-9):
        assert max_u(ours, theta) == pytest.approx(max_u(wheel, theta), rel=1e-9)
    assert max_u(ours, 1.8e-15) == pytest.approx(3.5, rel=1e-12)
    J = robot.translation_jacobian(robot.pose_jacobian(np.full(7, 1.8e-15)), robot.fkm(np.full(7, 1.8e-15)))
    assert np.abs(np.linalg.pinv(J) @ np.ones(4)).max() > 1e12      # numpy's cut-off keeps sigma_2 there


@pytest.mark.parametrize("objective,wheel_objective", OBJECTIVES)
@pytest.mark.parametrize("seed", range(6))
def test_run_equals_the_wheel_loop_on_random_robots(seed, objective, wheel_objective):
    """The batched kinematics of the run (revolute and prismatic joints) equal the wheel's step by step."""
    rng = np.random.default_rng(200 + seed)
    n = int(rng.integers(1, 8))
    dh = random_dh(rng, n)
    q0 = rng.uniform(-np.pi, np.pi, n)
    reference = random_reference(rng, objective)
    damping = [0.0, 0.3][seed % 2]
    run = pseudoinverse_control_run(DQ_SerialManipulatorDH(dh), q0, reference, objective, gain=2.0,
                                    damping=damping, horizon=0.05)
    wq, wu, we, wq_final = wheel_run(dh, q0, reference, wheel_objective, 2.0, damping, steps=6)
    assert run.q.shape == (6, n)
    np.testing.assert_allclose(run.q, wq, atol=1e-10, rtol=0)
    np.testing.assert_allclose(run.error, we, atol=1e-10, rtol=0)
    np.testing.assert_allclose(run.u, wu, atol=1e-10 * max(1, np.abs(wu).max()), rtol=0)


def test_lesson6_homework_seven_dof():
    """The n-DoF planar arm of the homework: start t = (0, 5.027), phi = 7 pi / 8; the three controllers, eta = 5."""
    robot = planar_robot_dh([1] * 7)
    q0 = [math.pi / 8] * 7
    x0 = robot.fkm(q0)
    np.testing.assert_allclose(translation(x0).vec3(), [0, 5.027, 0], atol=5e-4)
    assert x0.rotation_angle() == pytest.approx(7 * math.pi / 8, abs=1e-12)
    td = 5 * i_ + 2 * j_
    rd = math.cos(-math.pi / 8) + k_ * math.sin(-math.pi / 8)
    xd = rd + E_ * td * rd / 2
    for objective, reference, final in [(ControlObjective.Translation, vec4(td), 0.035),
                                        (ControlObjective.Rotation, vec4(rd), 0.015),
                                        (ControlObjective.Pose, vec8(xd), 0.017)]:
        assert round(pseudoinverse_control_run(robot, q0, reference, objective, gain=5.0).error_norm[-1], 3) == final
        assert pseudoinverse_control_run(robot, q0, reference, objective, gain=10.0).error_norm[-1] < 2e-4


def test_references_as_dqs_and_arrays_alike():
    robot = planar_robot_dh([1, 1, 1])
    for objective, as_dq, as_array in [(ControlObjective.Translation, TD, vec4(TD)),
                                       (ControlObjective.Rotation, RD, vec4(RD)),
                                       (ControlObjective.Pose, XD, vec8(XD).reshape(8, 1))]:
        a = pseudoinverse_control_run(robot, LESSON6_Q0, as_dq, objective, gain=5.0, horizon=0.1)
        b = pseudoinverse_control_run(robot, LESSON6_Q0, as_array, objective, gain=5.0, horizon=0.1)
        np.testing.assert_array_equal(a.u, b.u)


def test_horizon_and_time():
    robot = planar_robot_dh([1, 1, 1])
    run = pseudoinverse_control_run(robot, LESSON6_Q0, TD, ControlObjective.Translation, gain=5.0, tau=0.1,
                                    horizon=0.5)
    np.testing.assert_allclose(run.time, [0, 0.1, 0.2, 0.3, 0.4, 0.5])
    np.testing.assert_allclose(run.q_final, run.q[-1] + 0.1 * run.u[-1])
    np.testing.assert_allclose(run.q[1:], run.q[:-1] + 0.1 * run.u[:-1])
    np.testing.assert_allclose(run.control_norm, np.linalg.norm(run.u, axis=1))
    assert len(pseudoinverse_control_run(robot, LESSON6_Q0, TD, ControlObjective.Translation, gain=5.0,
                                         horizon=0.0).time) == 1


# ---------------------------------------------------------------------- input checks
@pytest.mark.parametrize("dh,error,match", [
    (np.zeros((4, 3)), ValueError, r"5×n table .* got shape \(4, 3\)"),
    (np.zeros((5, 0)), ValueError, r"n >= 1"),
    ([[0], [0], [1], [0], [2]], ValueError, r"dh\[4, 0\] .* must be 0 \(revolute\) or 1 \(prismatic\), got 2"),
    ([[0], [0], [1], [0], [0.5]], ValueError, r"got 0.5"),
    ([[0], [0], [np.nan], [0], [0]], ValueError, r"dh\[2, 0\] \(a of joint 1\)"),
    ([[0], [0], ["1"], [0], [0]], TypeError, r"dh\[2, 0\]"),
    ("table", TypeError, r"5×n table"),
])
def test_bad_dh_tables(dh, error, match):
    with pytest.raises(error, match=match):
        DQ_SerialManipulatorDH(dh)


def test_bad_joint_values():
    robot = planar_robot_dh([1, 1, 1])
    with pytest.raises(ValueError, match=r"q must have 3 value\(s\) \(rad for a revolute joint"):
        robot.fkm([0.0, 0.0])
    with pytest.raises(ValueError, match=r"q must be finite"):
        robot.pose_jacobian([0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match=r"ith .* must be a whole number in \[0, 2\], got 3"):
        robot.fkm([0.0] * 3, 3)
    with pytest.raises(ValueError, match=r"pose_jacobian must be an 8×n"):
        robotics.translation_jacobian(np.zeros((4, 3)), robot.fkm([0.0] * 3))
    with pytest.raises(TypeError, match=r"x must be the pose"):
        robotics.translation_jacobian(np.zeros((8, 3)), [1, 0, 0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"lengths\[1\] \(a link length in m\) must be a positive"):
        planar_robot_dh([1, 0])


def test_bad_controller_settings():
    controller = DQ_PseudoinverseController(planar_robot_dh([1, 1, 1]))
    with pytest.raises(RuntimeError, match=r"set_control_objective"):
        controller.compute_setpoint_control_signal(LESSON6_Q0, vec4(TD))
    with pytest.raises(TypeError, match=r"objective must be ControlObjective.Translation"):
        controller.set_control_objective(WheelObjective.Translation)
    controller.set_control_objective(ControlObjective.Translation)
    with pytest.raises(RuntimeError, match=r"set_gain"):
        controller.compute_setpoint_control_signal(LESSON6_Q0, vec4(TD))
    with pytest.raises(ValueError, match=r"gain \(the controller gain eta in 1/s\) must be a positive"):
        controller.set_gain(0)
    with pytest.raises(ValueError, match=r"damping .* at least 0"):
        controller.set_damping(-0.1)
    with pytest.raises(RuntimeError, match=r"no control signal computed yet"):
        controller.get_last_error_signal()
    with pytest.raises(TypeError, match=r"robot must be a DQ_SerialManipulatorDH"):
        DQ_PseudoinverseController(planar_robot_dh([1]).dh)           # a DH table is not a robot


def test_the_wheels_robot_is_read_by_its_getters():
    """DQ Robotics' own DQ_SerialManipulatorDH (the class 04b's exercise names) drives dqlesson's
    controller as dqlesson's robot of the same table does."""
    dh = planar_robot_dh([1, 1, 1]).dh
    mine, wheels = (DQ_PseudoinverseController(robot) for robot in (planar_robot_dh([1, 1, 1]), WheelDH(dh)))
    for controller in (mine, wheels):
        controller.set_control_objective(ControlObjective.Translation)
        controller.set_gain(5.0)
    np.testing.assert_array_equal(wheels.compute_setpoint_control_signal(LESSON6_Q0, vec4(TD)),
                                  mine.compute_setpoint_control_signal(LESSON6_Q0, vec4(TD)))


@pytest.mark.parametrize("objective,reference,match", [
    (ControlObjective.Translation, vec8(XD), r"Translation must be vec4\(t_d\) .* 4 numbers; got 8"),
    (ControlObjective.Translation, vec4(RD), r"real part \(first entry\) is 0.97"),
    (ControlObjective.Rotation, vec4(TD), r"Rotation must be vec4\(r_d\) of a unit quaternion .* norm 1.76"),
    (ControlObjective.Pose, vec4(RD), r"Pose must be vec8\(x_d\) .* 8 numbers; got 4"),
    (ControlObjective.Pose, 2 * vec8(XD), r"norm 2.0"),
    (ControlObjective.Pose, vec8(RD + E_ * (1 + TD)), r"vec4\(P\)·vec4\(D\) is 0.97"),
    (ControlObjective.Translation, [0, np.nan, 0, 0], r"task_reference must be finite"),
    (ControlObjective.Translation, "1.25i", r"task_reference must be real number"),
])
def test_bad_references(objective, reference, match):
    controller = DQ_PseudoinverseController(planar_robot_dh([1, 1, 1]))
    controller.set_control_objective(objective)
    controller.set_gain(5.0)
    with pytest.raises((ValueError, TypeError), match=match):
        controller.compute_setpoint_control_signal(LESSON6_Q0, reference)
    with pytest.raises((ValueError, TypeError), match=match):
        pseudoinverse_control_run(planar_robot_dh([1, 1, 1]), LESSON6_Q0, reference, objective, gain=5.0)


def test_bad_run_arguments():
    robot = planar_robot_dh([1, 1, 1])
    run = lambda **kw: pseudoinverse_control_run(robot, **{**dict(q0=LESSON6_Q0, task_reference=vec4(TD),  # noqa: E731
                                                                  objective=ControlObjective.Translation, gain=5.0),
                                                           **kw})
    with pytest.raises(ValueError, match=r"q0 must have 3 value"):
        run(q0=[0.0])
    with pytest.raises(TypeError, match=r"objective must be ControlObjective"):
        run(objective="Translation")
    with pytest.raises(ValueError, match=r"gain .* positive"):
        run(gain=-5.0)
    with pytest.raises(ValueError, match=r"tau .* positive"):
        run(tau=0.0)
    with pytest.raises(ValueError, match=r"horizon .* at least 0"):
        run(horizon=-1.0)
    with pytest.raises(ValueError, match=r"damping must be finite numbers with 0 <= damping"):
        run(damping=[0.1, -0.1])
    with pytest.raises(ValueError, match=r"damping must be one number or one per run"):
        run(damping=np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"run index must be a whole number in \[-2, 1\]"):
        run(damping=[0.0, 1.0]).run(2)
    with pytest.raises(ValueError, match=r"numeric DH table"):
        pseudoinverse_control_run(planar_robot_dh(sympy.symbols("l1:4", positive=True)), LESSON6_Q0, vec4(TD),
                                  ControlObjective.Translation, gain=5.0)


def test_bench_rows_run():
    """The benchmark's block for lessons 6-7 runs and times the same runs for dqlesson and the wheel (the times
    themselves are never tested)."""
    from dqlesson import bench

    lines = []
    rows = bench.robotics_bench(rounds=1, out=lines.append)
    assert len(rows) == 4 and all(seconds > 0 and wheel > 0 for _, seconds, wheel in rows)
    assert len(lines) == 2 + len(rows) and "wheel" in lines[0]


def test_symbolic_translation_jacobian_is_the_derivative_of_the_closed_form():
    """With symbolic lengths: t is the planar closed form and J_t its sympy Jacobian, exactly (no floats)."""
    theta = sympy.symbols("theta1:4", real=True)
    lengths = sympy.symbols("l1:4", positive=True)
    robot = planar_robot_dh(lengths)
    x = robot.fkm(theta)
    angles = [sum(theta[:i + 1]) for i in range(3)]
    tx = sum(l * sympy.cos(a) for l, a in zip(lengths, angles))
    ty = sum(l * sympy.sin(a) for l, a in zip(lengths, angles))
    t = simplify_dq(translation(x)).vec3()
    assert sympy.expand(t[0] - tx) == 0 and sympy.expand(t[1] - ty) == 0 and t[2] == 0
    Jt = robot.translation_jacobian(robot.pose_jacobian(theta), x)
    expected = sympy.Matrix([[0] * 3, [sympy.diff(tx, q) for q in theta], [sympy.diff(ty, q) for q in theta],
                             [0] * 3])
    assert (Jt - expected).applyfunc(sympy.expand) == sympy.zeros(4, 3)
    assert not Jt.atoms(sympy.Float)


def test_symbolic_general_dh_equals_the_wheel_after_substitution():
    """A revolute joint with a symbolic offset d, length a and twist alpha, then a prismatic one: the wheel's
    numbers after substitution (general symbolic tables work, but simplifying them takes seconds per entry)."""
    q = sympy.symbols("q1:3", real=True)
    a, d, alpha = sympy.symbols("a d alpha", real=True)
    dh = [[0, 0], [d, 0], [a, 1], [alpha, 0], [0, 1]]
    robot = DQ_SerialManipulatorDH(dh)
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    Jt, Jr = robot.translation_jacobian(J, x), robotics.rotation_jacobian(J)
    values = {a: 0.7, d: -0.3, alpha: 0.9, q[0]: 0.25, q[1]: -0.6}
    numeric_dh = np.array([[0, 0], [-0.3, 0], [0.7, 1], [0.9, 0], [0, 1]])
    wheel = WheelDH(numeric_dh)
    wx, wJ = wheel.fkm(np.array([0.25, -0.6])), wheel.pose_jacobian(np.array([0.25, -0.6]))
    np.testing.assert_allclose(np.array(x.subs(values).vec8(), dtype=float), wheel_vec8(wx), atol=TOL)
    np.testing.assert_allclose(np.array(J.subs(values), dtype=float), wJ, atol=TOL)
    np.testing.assert_allclose(np.array(Jt.subs(values), dtype=float), wheel.translation_jacobian(wJ, wx), atol=TOL)
    np.testing.assert_allclose(np.array(Jr.subs(values), dtype=float), wheel.rotation_jacobian(wJ), atol=TOL)


def test_dh_link_is_the_four_factor_product_in_closed_form():
    """The facts' closed form of one link (P and D in half angles) equals dh_link, for numbers and symbols."""
    theta, d, a, alpha = sympy.symbols("theta d a alpha", real=True)
    ct, st, ca, sa = sympy.cos(theta / 2), sympy.sin(theta / 2), sympy.cos(alpha / 2), sympy.sin(alpha / 2)
    P = [ca * ct, sa * ct, sa * st, ca * st]
    D = [-(a * sa * ct + d * ca * st) / 2, (a * ca * ct - d * sa * st) / 2, (a * ca * st + d * sa * ct) / 2,
         (d * ca * ct - a * sa * st) / 2]
    link = robotics.dh_link(theta, d, a, alpha)
    assert all(sympy.expand(c - e) == 0 for c, e in zip(link.vec8(), P + D))
    values = dict(theta=0.4, d=-0.7, a=1.3, alpha=2.2)
    numeric = robotics.dh_link(*values.values())
    np.testing.assert_allclose(vec8(numeric), [float(e.subs({theta: 0.4, d: -0.7, a: 1.3, alpha: 2.2}))
                                               for e in P + D], atol=1e-15)
    with pytest.raises(ValueError, match=r"alpha \(rad\) must be a finite number"):
        robotics.dh_link(0.0, 0.0, 1.0, math.inf)


LESSON_STYLE_SCRIPT = '''
import numpy as np
dh = np.array([[0, 0, 0], [0, 0, 0], [1, 1, 1], [0, 0, 0], [0, 0, 0]], dtype=float)
robot = DQ_SerialManipulatorDH(dh)
q = np.array([-0.4, 1.71, 0.85])
x = robot.fkm(q)
J = robot.pose_jacobian(q)
Jt = robot.translation_jacobian(J, x)
Jr = robot.rotation_jacobian(J)
td = 1.25 * i_ + 1.25 * j_
rd = np.cos(0.49 / 2) + k_ * np.sin(0.49 / 2)
xd = rd + 0.5 * E_ * td * rd
results = [vec8(x), J, Jt, Jr, robot.get_dim_configuration_space()]
for objective, reference in ((ControlObjective.Translation, vec4(td)), (ControlObjective.Rotation, vec4(rd)),
                             (ControlObjective.Pose, vec8(xd))):
    controller = DQ_PseudoinverseController(robot)
    controller.set_control_objective(objective)
    controller.set_gain(5)
    controller.set_damping(0)
    q = np.array([-0.4, 1.71, 0.85])
    for time in np.arange(0, 1 + 0.01, 0.01):
        u = controller.compute_setpoint_control_signal(q, reference)
        q = q + 0.01 * u
    results += [q, controller.get_last_error_signal(), vec3(translation(robot.fkm(q)))]
'''


def test_lesson_style_code_runs_by_changing_only_its_imports():
    """The same source under DQ Robotics' imports and under dqlesson.robotics' gives the same numbers."""
    wheel_header = ("from dqrobotics import *\nfrom dqrobotics.robot_modeling import DQ_SerialManipulatorDH\n"
                    "from dqrobotics.robot_control import DQ_PseudoinverseController, ControlObjective\n")
    ours_header = "from dqlesson.robotics import *\n"
    wheel, ours = {}, {}
    exec(wheel_header + LESSON_STYLE_SCRIPT, wheel)
    exec(ours_header + LESSON_STYLE_SCRIPT, ours)
    assert len(ours["results"]) == len(wheel["results"]) == 14
    for a, b in zip(ours["results"], wheel["results"]):
        np.testing.assert_allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), atol=1e-11, rtol=0)


def test_no_matplotlib_below_drawing():
    import subprocess
    import sys

    code = "import sys, dqlesson.robotics; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_memory_bound_and_stability_warning():
    from dqlesson.control import StabilityWarning

    robot = planar_robot_dh([1, 1, 1])
    with pytest.raises(ValueError, match=r"horizon / tau = 1e\+06 / 0.01 gives 100000001 steps: a run of a 3-joint robot over them could need \d+ MB to record, more than dqlesson.control_core.MEMORY_LIMIT = 512 MB"):
        pseudoinverse_control_run(robot, LESSON6_Q0, TD, ControlObjective.Translation, gain=5.0, horizon=1e6)
    with pytest.warns(StabilityWarning, match=r"ητ = 2.5 > 2: the discrete closed loop is unstable to first order.* "
                                                r"here that is ητ < 2\b"):
        run = pseudoinverse_control_run(robot, LESSON6_Q0, TD, ControlObjective.Translation, gain=250.0, horizon=0.1)
    assert np.all(np.isfinite(run.q))
    with pytest.warns(StabilityWarning), pytest.raises(FloatingPointError, match=r"q is no longer finite"):
        pseudoinverse_control_run(robot, LESSON6_Q0, TD, ControlObjective.Translation, gain=1e308, tau=10.0,
                                  horizon=100.0)


def test_the_last_kinematics_are_reused_only_for_the_same_table_and_q():
    """A control step asks for the pose and Jacobian at one q twice (its constraint rows, then the controller):
    the second answer is the first one's, read-only; another table or another q is computed anew."""
    from dqlesson import robotics
    rng = np.random.default_rng(7)
    q = rng.uniform(-1, 1, 3)
    first, second = robotics.planar_robot_dh([1.0, 1.0, 1.0]), robotics.planar_robot_dh([1.0, 2.0, 1.0])
    x1, J1 = robotics.batch_kinematics(first._dh, q[None])
    x2, J2 = robotics.batch_kinematics(first._dh, q[None])
    assert x1 is x2 and J1 is J2 and not x1.flags.writeable and not J1.flags.writeable
    frames = robotics._batch_frames(first._dh, q[None])
    np.testing.assert_array_equal(x1, frames[:, -1])
    other, _ = robotics.batch_kinematics(second._dh, q[None])
    assert not np.allclose(other, x1)                                  # the same q, another table
    moved, _ = robotics.batch_kinematics(first._dh, (q + 1e-9)[None])
    assert moved is not x1 and not np.array_equal(moved, x1)
    fkm_only, none = robotics.batch_kinematics(first._dh, (q + 2e-9)[None], jacobian=False)
    assert none is None
    _, J3 = robotics.batch_kinematics(first._dh, (q + 2e-9)[None])    # a pose alone cached: the Jacobian made
    assert J3 is not None and J3.shape == (1, 8, 3)
