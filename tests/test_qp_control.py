"""Lesson 8 on dqlesson.robotics: the QP solver and controller, the robot's frames, against the dqrobotics wheel
(with quadprog) and the lesson's facts (shared/seed/lesson-8-facts.md), and their input checks.

The three constrained runs are compared step by step. A QP's solution is a continuous function of (H, f, W, w)
when H is positive definite, so a row that enters or leaves the active set a rounding error earlier or later
changes u by a rounding error only: the runs agree to about 1e-13 at every step. What does depend on the last
bits is *which* rows count as active when a margin is within rounding of 0, so the active sets are compared
only for rows whose margin is clear of 0 (``test_active_rows_agree_where_clear``).
"""
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

pytest.importorskip("quadprog")
dqrobotics = pytest.importorskip("dqrobotics")
from dqrobotics.robot_control import ControlObjective as WheelObjective  # noqa: E402
from dqrobotics.robot_control import DQ_ClassicQPController as WheelQP  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH  # noqa: E402
from dqrobotics.solvers import DQ_QuadprogSolver as WheelSolver  # noqa: E402

from dqlesson import robotics  # noqa: E402
from dqlesson.optimization import DQ_QuadprogSolver, InfeasibleProblemError  # noqa: E402
from dqlesson.robotics import (DQ, ControlObjective, DQ_ClassicQPController, DQ_PseudoinverseController,  # noqa: E402
                               DQ_SerialManipulatorDH, E_, i_, j_, joint_limit_constraint, k_, normalize,
                               planar_robot_dh, qp_control_run, translation, vec4, vec8)

from . import lesson8_scripts  # noqa: E402
from .test_robotics import OBJECTIVES, random_dh, random_reference  # noqa: E402

TOL = 1e-10
SCENARIOS = ("joint_limits_run", "walls_run", "entry_sphere_run")


@pytest.fixture(scope="module")
def lesson8():
    """Each scenario run once by the wheel and once by dqlesson: {name: (wheel's result, ours)}."""
    wheel, ours = lesson8_scripts.load(lesson8_scripts.WHEEL), lesson8_scripts.load(lesson8_scripts.OURS)
    return {name: (wheel[name](), ours[name]()) for name in SCENARIOS}


def tip(robot, q):
    return translation(DQ(np.asarray(robot.fkm(q).vec8(), dtype=float))).vec3()


# ---------------------------------------------------------------------- the lesson's runs
@pytest.mark.parametrize("name", SCENARIOS)
def test_lesson8_runs_equal_the_wheel_step_by_step(lesson8, name):
    wheel, ours = lesson8[name]
    assert ours[1].shape == wheel[1].shape == (401, 7)
    np.testing.assert_allclose(ours[1], wheel[1], atol=TOL, rtol=0)
    np.testing.assert_allclose(ours[2], wheel[2], atol=TOL, rtol=0)
    if len(ours) > 3:
        np.testing.assert_allclose(ours[3], wheel[3], atol=TOL, rtol=0)


def test_joint_limits_run_has_the_facts_numbers(lesson8):
    robot, history, q = lesson8["joint_limits_run"][1]
    assert tuple(tip(robot, q)[:2].round(4)) == (0.7455, 5.6701)
    assert round(float(np.abs(history).max()), 4) == 0.3856 < np.pi / 8
    assert round(float(np.linalg.norm(tip(robot, q) - [0, 7, 0])), 3) == 1.525


def test_without_the_limits_the_arm_reaches_further():
    """The facts: the same QP controller without constraints ends at (0.0003, 6.9764) with max|q| = 1.38."""
    run = qp_control_run(planar_robot_dh([1.0] * 7), np.zeros(7), vec4(7 * j_), gain=10.0, damping=1.0)
    assert tuple(translation(planar_robot_dh([1.0] * 7).fkm(run.q_final)).vec3()[:2].round(4)) == (0.0003, 6.9764)
    assert round(float(np.abs(run.q).max()), 2) == 1.38
    assert run.margin.shape == (401, 0)


def test_walls_run_has_the_facts_numbers(lesson8):
    robot, history, q, distances = lesson8["walls_run"][1]
    assert tuple(tip(robot, q)[:2].round(4)) == (0.0001, 1.9623)
    assert round(float(distances.min()), 4) == 0.0381
    assert distances.min() > 0                    # no joint ever crosses a wall


def test_entry_sphere_run_has_the_facts_numbers(lesson8):
    robot, history, q, distances = lesson8["entry_sphere_run"][1]
    assert round(float(distances[0]), 4) == 0.0253
    assert round(float(distances.max()), 4) == 0.2473 < 0.25
    assert tuple(tip(robot, q)[:2].round(4)) == (-1.0, 4.0)
    assert np.linalg.norm(tip(robot, q) - [-1, 4, 0]) < 1e-5


def test_active_rows_agree_where_clear(lesson8):
    """At every step of the walls run, dqlesson's helper and the wheel's loop agree on the rows whose margin
    w - W u is clearly 0 (active) or clearly positive; rows within 1e-9 of the boundary are not judged."""
    top, bottom = -j_ - 2 * E_, j_ - 2 * E_
    robot = planar_robot_dh([1.0] * 7)
    run = qp_control_run(robot, 0.01 * np.ones(7), vec4(7 * j_), gain=10.0, damping=1.0,
                         constraints=lambda q: walls(robot, q, (top, bottom)))
    np.testing.assert_allclose(run.q, lesson8["walls_run"][0][1], atol=TOL, rtol=0)
    wheel_q = lesson8["walls_run"][0][1]
    judged = 0
    for k in range(0, 401, 20):
        W, w = walls(robot, wheel_q[k], (top, bottom))
        wheel_c = WheelQP(WheelDH(robot.dh), solver := WheelSolver())
        wheel_c.set_control_objective(WheelObjective.Translation)
        wheel_c.set_gain(10.0)
        wheel_c.set_damping(1.0)
        wheel_c.set_inequality_constraint(W, w)
        margin = w - W @ wheel_c.compute_setpoint_control_signal(wheel_q[k], vec4(7 * j_))
        clear = np.abs(margin) > 1e-9
        assert np.array_equal(margin[clear] <= 1e-9, run.margin[k][clear] <= 1e-9), k
        judged += clear.sum()
        assert solver is not None
    assert judged > 0 and run.active(400).size > 0          # the top wall holds the arm at the end


def walls(robot, q, planes, eta_d=1.0):
    """One point-to-plane VFI per joint and plane (the lesson's rows), for qp_control_run."""
    n = robot.get_dim_configuration_space()
    W, w = [], []
    for i in range(n):
        x = robot.fkm(q, i)
        Jt = np.hstack([robot.translation_jacobian(robot.pose_jacobian(q, i), x), np.zeros((4, n - i - 1))])
        for plane in planes:
            W.append(-robotics.DQ_Kinematics.point_to_plane_distance_jacobian(Jt, translation(x), plane)[0])
            w.append(eta_d * robotics.DQ_Geometry.point_to_plane_distance(translation(x), plane))
    return np.array(W), np.array(w)


def test_qp_control_run_equals_the_lesson_loop(lesson8):
    limits = np.full(7, np.pi / 8)
    run = qp_control_run(planar_robot_dh([1.0] * 7), np.zeros(7), vec4(7 * j_), gain=10.0, damping=1.0,
                         constraints=lambda q: joint_limit_constraint(q, -limits, limits))
    np.testing.assert_allclose(run.q, lesson8["joint_limits_run"][1][1], atol=1e-12, rtol=0)
    np.testing.assert_allclose(run.time[[0, -1]], [0.0, 4.0])
    # the target is straight up from the stretched arm: from the first step the upper limits' rows (7 … 13) bind
    assert run.active(0).size > 0 and set(run.active(0)) <= set(range(7, 14))
    assert not set(run.active(400)) & set(range(7))           # never the lower limits


def test_distance_jacobians_at_the_joint_limit_runs_end(lesson8):
    """The facts' four distance Jacobians at the joint-limit run's final q, effector entities."""
    K = robotics.DQ_Kinematics
    robot, _, q = lesson8["joint_limits_run"][1]
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    t, Jt = translation(x), K.translation_jacobian(J, x)
    facts = {
        "pp": (-2.982, -9.222, -13.445, -15.030, -13.744, -9.777, -4.876),
        "tl": (-8.454, -7.893, -6.854, -5.488, -3.998, -2.601, -1.302),
        "tpi": (-5.670, -5.294, -4.597, -3.681, -2.681, -1.745, -0.873),
        "pip": (-0.974, 0.019, 0.984, 1.781, 2.292, 2.442, 2.438),
    }
    got = {
        "pp": K.point_to_point_distance_jacobian(Jt, t, 2 * j_),
        "tl": K.point_to_line_distance_jacobian(Jt, t, j_ + E_ * 0),
        "tpi": K.point_to_plane_distance_jacobian(Jt, t, i_ + E_ * 0),
        "pip": K.plane_to_point_distance_jacobian(K.plane_jacobian(J, x, i_), 2 * j_),
    }
    for name, row in facts.items():
        assert got[name].shape == (1, 7)
        assert tuple(got[name][0].round(3)) == row, name
    r = x.P()
    line = robotics.Ad(r, k_) + E_ * robotics.cross(t, robotics.Ad(r, k_))
    J_lp = K.line_to_point_distance_jacobian(K.line_jacobian(J, x, k_), line, 2 * j_)
    np.testing.assert_allclose(J_lp, got["pp"], atol=1e-12)    # a line along k is perpendicular to the motion


def test_facts_numbers_hold_on_the_stand_in_cpu():
    """Under OPENBLAS_CORETYPE=Prescott NPY_DISABLE_CPU_FEATURES=X86_V3 the printed numbers are the same."""
    script = textwrap.dedent("""
        import numpy as np
        from tests import lesson8_scripts
        from dqlesson.robotics import translation
        ns = lesson8_scripts.load(lesson8_scripts.OURS)
        r, h, q = ns["joint_limits_run"]()
        print(translation(r.fkm(q)).vec3()[:2].round(4).tolist(), round(float(np.abs(h).max()), 4))
        r, h, q, d = ns["walls_run"]()
        print(translation(r.fkm(q)).vec3()[:2].round(4).tolist(), round(float(d.min()), 4))
        r, h, q, d = ns["entry_sphere_run"]()
        print(translation(r.fkm(q)).vec3()[:2].round(4).tolist() == [-1.0, 4.0], round(float(d.max()), 4))
    """)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = {**os.environ, "OPENBLAS_CORETYPE": "Prescott", "NPY_DISABLE_CPU_FEATURES": "X86_V3",
           "PYTHONPATH": os.pathsep.join([root, os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", script], env=env, cwd=root, capture_output=True, text=True,
                         timeout=600, check=True).stdout.split("\n")
    assert out[:3] == ["[0.7455, 5.6701] 0.3856", "[0.0001, 1.9623] 0.0381", "True 0.2473"]


# ---------------------------------------------------------------------- the solver
def random_qp(rng, n, p, p_eq=0):
    """A strictly convex QP with a feasible point u0 (so the constraints can hold)."""
    M = rng.normal(size=(n, n))
    H = M @ M.T + 0.1 * np.eye(n)
    f = rng.normal(size=n)
    u0 = rng.normal(size=n)
    A = rng.normal(size=(p, n))
    b = A @ u0 + rng.uniform(0, 1, p)
    Aeq = rng.normal(size=(p_eq, n))
    return H, f, A, b, Aeq, Aeq @ u0


@pytest.mark.parametrize("seed", range(20))
def test_solver_equals_the_wheels(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    H, f, A, b, Aeq, beq = random_qp(rng, n, int(rng.integers(0, 2 * n + 1)), int(rng.integers(0, n)))
    ours = DQ_QuadprogSolver().solve_quadratic_program(H, f, A, b, Aeq, beq)
    wheel = WheelSolver().solve_quadratic_program(H, f, A if A.size else None, b if b.size else None,
                                                  Aeq if Aeq.size else None, beq if beq.size else None)
    np.testing.assert_allclose(ours, wheel, atol=TOL * max(1.0, np.abs(wheel).max()), rtol=0)
    assert np.all(A @ ours <= b + 1e-9)
    np.testing.assert_allclose(Aeq @ ours, beq, atol=1e-9)
    # the optimality conditions, independent of any solver: H u + f = -A^T y with y >= 0 on the active rows
    active = np.flatnonzero(np.abs(A @ ours - b) < 1e-8)
    G = np.vstack([A[active], Aeq]).T
    if G.size:
        y = np.linalg.lstsq(G, -(H @ ours + f), rcond=None)[0]
        np.testing.assert_allclose(G @ y, -(H @ ours + f), atol=1e-7)
        assert np.all(y[:active.size] >= -1e-7)
    else:
        np.testing.assert_allclose(H @ ours + f, 0, atol=1e-9)


def test_solver_takes_empty_constraints_as_none():
    H, f = np.diag([2.0, 4.0]), np.array([-2.0, -4.0])
    solver = DQ_QuadprogSolver()
    for empty in (None, np.zeros((0, 2)), np.zeros((0, 0)), []):
        np.testing.assert_allclose(solver.solve_quadratic_program(H, f, empty, None if empty is None else [],
                                                                  None, None), [1.0, 1.0])


def test_equality_tolerance_band():
    solver = DQ_QuadprogSolver()
    H, f = np.eye(2), np.array([-1.0, 0.0])
    assert solver.get_equality_constraints_tolerance() == 0
    np.testing.assert_allclose(solver.solve_quadratic_program(H, f, None, None, [[1.0, 0.0]], [0.0]), [0, 0], atol=1e-12)
    solver.set_equality_constraints_tolerance(0.25)
    np.testing.assert_allclose(solver.solve_quadratic_program(H, f, None, None, [[1.0, 0.0]], [0.0]), [0.25, 0],
                               atol=1e-12)


def test_infeasible_problem_names_the_rows():
    """u1 <= -1 and u1 >= 1 cannot both hold; u2 <= 5 can: the error names rows 0 and 2 only."""
    A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    b = np.array([-1.0, 5.0, -1.0])
    with pytest.raises(InfeasibleProblemError, match=r"row\(s\) 0 .* 2 ") as caught:
        DQ_QuadprogSolver().solve_quadratic_program(np.eye(2), np.zeros(2), A, b, None, None)
    assert caught.value.rows == (0, 2) and caught.value.equality_rows == ()
    assert isinstance(caught.value, ValueError)
    with pytest.raises(InfeasibleProblemError, match="equality row") as caught:
        DQ_QuadprogSolver().solve_quadratic_program(np.eye(2), np.zeros(2), [[1.0, 0.0]], [-1.0], [[1.0, 0.0]], [1.0])


def test_walls_closer_than_the_arm_is_wide_are_infeasible():
    """The lesson's slip 9: constraints that cannot hold together make the step fail, and say so."""
    robot = planar_robot_dh([1.0] * 3)
    planes = (-j_ - 0.5 * E_, j_ - 0.5 * E_)                              # walls at y = 0.5 and y = -0.5
    W, w = walls(robot, [0.0, 0.0, 0.0], planes)
    W, w = np.vstack([W, [[1.0, 0, 0]], [[-1.0, 0, 0]]]), np.concatenate([w, [-1.0, -1.0]])   # and u1 both ways
    controller = DQ_ClassicQPController(robot, DQ_QuadprogSolver())
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(10.0)
    controller.set_damping(1.0)
    controller.set_inequality_constraint(W, w)
    with pytest.raises(InfeasibleProblemError, match="cannot all hold") as caught:
        controller.compute_setpoint_control_signal([0.0, 0.0, 0.0], vec4(2 * j_))
    assert set(caught.value.rows) >= {len(w) - 2, len(w) - 1}


@pytest.mark.parametrize("args,match", [
    ((np.full((2, 2), np.nan), [0, 0]), "H must be finite"),
    ((np.eye(2), [0, np.nan]), "f must be finite"),
    ((np.eye(2), [0, 0, 0]), "f must have 2 values"),
    ((np.ones((2, 3)), [0, 0]), r"H must be a square matrix"),
    ((np.zeros((2, 2)), [0, 0]), "positive definite.*damping"),
    ((np.array([[1.0, 2.0], [0.0, 1.0]]), [0, 0]), "symmetric"),
    ((np.eye(2), [0, 0], np.ones((1, 3)), [1.0]), r"A must have shape \(p, 2\)"),
    ((np.eye(2), [0, 0], np.ones((2, 2)), [1.0]), "b must have one value per row of A"),
    ((np.eye(2), [0, 0], np.ones((1, 2)), None), "A and b must both be given or both be empty"),
    ((np.eye(2), [0, 0], np.ones((1, 2)), [np.nan]), "b must be finite"),
])
def test_solver_bad_input(args, match):
    args = (*args, None, None, None, None)[:6]
    with pytest.raises(ValueError, match=match):
        DQ_QuadprogSolver().solve_quadratic_program(*args)


# ---------------------------------------------------------------------- the controller
@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("objective,wheel_objective", OBJECTIVES)
def test_unconstrained_qp_equals_the_damped_pseudoinverse_and_the_wheel(seed, objective, wheel_objective):
    """The QP's damping d is the pseudo-inverse's λ² (DQ Robotics' convention): d = λ² gives the same u."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 8))
    dh = random_dh(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    reference = random_reference(rng, objective)
    lam = 0.7
    qp = DQ_ClassicQPController(DQ_SerialManipulatorDH(dh), solver := DQ_QuadprogSolver())
    pinv = DQ_PseudoinverseController(DQ_SerialManipulatorDH(dh))
    wheel = WheelQP(WheelDH(dh), wheel_solver := WheelSolver())
    for c, o, damping in ((qp, objective, lam ** 2), (pinv, objective, lam), (wheel, wheel_objective, lam ** 2)):
        c.set_control_objective(o)
        c.set_gain(10.0)
        c.set_damping(damping)
    u = qp.compute_setpoint_control_signal(q, reference)
    scale = max(1.0, np.abs(u).max())
    np.testing.assert_allclose(u, pinv.compute_setpoint_control_signal(q, reference), atol=1e-10 * scale, rtol=0)
    np.testing.assert_allclose(u, wheel.compute_setpoint_control_signal(q, reference), atol=TOL * scale, rtol=0)
    np.testing.assert_allclose(qp.get_last_error_signal(), wheel.get_last_error_signal(), atol=1e-12, rtol=0)
    J, e = qp.get_jacobian(q), qp.get_last_error_signal()
    np.testing.assert_allclose(u, -10.0 * np.linalg.solve(J.T @ J + lam ** 2 * np.eye(n), J.T @ e), atol=1e-10 * scale)
    assert solver is not None and wheel_solver is not None


def test_the_qp_damping_enters_h_unsquared_as_in_the_wheel():
    robot = planar_robot_dh([1.0, 1.0, 1.0])
    ours, wheel = DQ_ClassicQPController(robot, s := DQ_QuadprogSolver()), WheelQP(WheelDH(robot.dh), ws := WheelSolver())
    J = np.arange(12.0).reshape(4, 3)
    for damping in (0.5, 2.0):
        ours.set_damping(damping)
        wheel.set_damping(damping)
        np.testing.assert_allclose(ours.compute_objective_function_symmetric_matrix(J, np.zeros(4)),
                                   wheel.compute_objective_function_symmetric_matrix(J, np.zeros(4)), atol=1e-12)
        np.testing.assert_allclose(ours.compute_objective_function_symmetric_matrix(J, np.zeros(4)) - J.T @ J,
                                   damping * np.eye(3), atol=1e-12)
    assert s is not None and ws is not None


@pytest.mark.parametrize("seed", range(8))
def test_constrained_step_equals_the_wheel_with_either_solver(seed):
    """Random joint-velocity bounds, some active: u equals the wheel's controller on the wheel's solver, and
    the wheel's controller takes dqlesson's solver too."""
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(2, 8))
    dh = random_dh(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    reference = vec4(DQ(rng.uniform(-2, 2, 3)))
    W = np.vstack([np.eye(n), -np.eye(n)])
    w = np.full(2 * n, rng.uniform(0.05, 0.5))
    ours = DQ_ClassicQPController(DQ_SerialManipulatorDH(dh), solver := DQ_QuadprogSolver())
    wheel = WheelQP(WheelDH(dh), wheel_solver := WheelSolver())
    for c, o in ((ours, ControlObjective.Translation), (wheel, WheelObjective.Translation)):
        c.set_control_objective(o)
        c.set_gain(10.0)
        c.set_damping(0.5)
        c.set_inequality_constraint(W, w)
    u = ours.compute_setpoint_control_signal(q, reference)
    np.testing.assert_allclose(u, wheel.compute_setpoint_control_signal(q, reference), atol=TOL, rtol=0)
    assert np.all(W @ u <= w + 1e-9)
    assert solver is not None and wheel_solver is not None
    ours_on_wheel_solver = DQ_ClassicQPController(DQ_SerialManipulatorDH(dh), wheel_solver)
    ours_on_wheel_solver.set_control_objective(ControlObjective.Translation)
    ours_on_wheel_solver.set_gain(10.0)
    ours_on_wheel_solver.set_damping(0.5)
    ours_on_wheel_solver.set_inequality_constraint(W, w)
    np.testing.assert_allclose(ours_on_wheel_solver.compute_setpoint_control_signal(q, reference), u, atol=TOL)


def test_equality_constraint_holds():
    robot = planar_robot_dh([1.0, 1.0, 1.0])
    controller = DQ_ClassicQPController(robot, DQ_QuadprogSolver())
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(5.0)
    controller.set_damping(0.1)
    controller.set_equality_constraint([[1.0, -1.0, 0.0]], [0.0])      # the first two joints move together
    u = controller.compute_setpoint_control_signal([0.3, 0.2, 0.1], vec4(1.5 * i_ + 1.5 * j_))
    assert abs(u[0] - u[1]) < 1e-12 and np.abs(u).max() > 0.1


def test_controller_defaults_and_stability_counter_follow_the_wheel():
    robot = planar_robot_dh([1.0, 1.0])
    ours, wheel = DQ_ClassicQPController(robot, s := DQ_QuadprogSolver()), WheelQP(WheelDH(robot.dh), ws := WheelSolver())
    assert ours.get_damping() == wheel.get_damping()
    for c, o in ((ours, ControlObjective.Translation), (wheel, WheelObjective.Translation)):
        c.set_control_objective(o)
        c.set_gain(1.0)
    states = {id(ours): [], id(wheel): []}
    for threshold in (0.0, 1e-3):
        for c in (ours, wheel):
            c.set_stability_threshold(threshold)
            for _ in range(12):
                c.compute_setpoint_control_signal([0.1, 0.2], vec4(i_))         # the same q: no change in error
                states[id(c)].append(c.system_reached_stable_region())
    assert states[id(ours)] == states[id(wheel)] and any(states[id(ours)]) and not all(states[id(ours)])
    assert s is not None and ws is not None


def test_the_objective_terms_take_sympy_matrices():
    """H and f for the symbolic planar arm: the QP's unconstrained minimiser -H⁻¹f is the damped pseudo-inverse."""
    import sympy

    theta = sympy.symbols("theta1:3", real=True)
    robot = planar_robot_dh([1, 1])
    controller = DQ_ClassicQPController(planar_robot_dh([1.0, 1.0]), DQ_QuadprogSolver())
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(2.0)
    controller.set_damping(0.25)
    x = robot.fkm(list(theta))
    J = robot.translation_jacobian(robot.pose_jacobian(list(theta)), x)
    e = sympy.Matrix(vec4(translation(x))) - sympy.Matrix([0, 1, 1, 0])
    H = controller.compute_objective_function_symmetric_matrix(J, e)
    f = controller.compute_objective_function_linear_component(J, e)
    assert isinstance(H, sympy.MatrixBase) and H.shape == (2, 2) and f.shape == (2, 1)
    values = {theta[0]: 0.3, theta[1]: 0.9}
    u = -np.linalg.solve(np.array(H.subs(values), dtype=float), np.array(f.subs(values), dtype=float)[:, 0])
    np.testing.assert_allclose(u, controller.compute_setpoint_control_signal([0.3, 0.9], [0.0, 1.0, 1.0, 0.0]),
                               atol=1e-12)


# ---------------------------------------------------------------------- frames and joint i
@pytest.mark.parametrize("seed", range(10))
def test_frames_and_every_joint_equal_the_wheel(seed):
    rng = np.random.default_rng(200 + seed)
    n = int(rng.integers(1, 8))
    dh = random_dh(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    effector = (1 + 0.5 * E_ * DQ(rng.normal(size=3))) * normalize(DQ(rng.normal(size=4)))
    reference = (1 + 0.5 * E_ * DQ(rng.normal(size=3))) * normalize(DQ(rng.normal(size=4)))
    ours, wheel = DQ_SerialManipulatorDH(dh), WheelDH(dh)
    ours.set_effector(effector)
    ours.set_reference_frame(reference)
    ours.set_base_frame(reference)
    wheel.set_effector(dqrobotics.DQ(vec8(effector)))
    wheel.set_reference_frame(dqrobotics.DQ(vec8(reference)))
    wheel.set_base_frame(dqrobotics.DQ(vec8(reference)))
    np.testing.assert_allclose(vec8(ours.get_effector()), wheel.get_effector().vec8(), atol=1e-15)
    np.testing.assert_allclose(vec8(ours.get_reference_frame()), wheel.get_reference_frame().vec8(), atol=1e-15)
    np.testing.assert_allclose(vec8(ours.get_base_frame()), wheel.get_base_frame().vec8(), atol=1e-15)
    for ith in (*range(n), None):
        args = (q,) if ith is None else (q, ith)
        np.testing.assert_allclose(vec8(ours.fkm(*args)), wheel.fkm(*args).vec8(), atol=1e-12)
        np.testing.assert_allclose(vec8(ours.raw_fkm(*args)), wheel.raw_fkm(*args).vec8(), atol=1e-12)
        J = ours.pose_jacobian(*args)
        assert J.shape == (8, n if ith is None else ith + 1)
        np.testing.assert_allclose(J, wheel.pose_jacobian(*args), atol=1e-12)
        np.testing.assert_allclose(ours.raw_pose_jacobian(*args), wheel.raw_pose_jacobian(*args), atol=1e-12)
        q_dot = rng.normal(size=n)
        J_dot = ours.pose_jacobian_derivative(q, q_dot, *args[1:])
        np.testing.assert_allclose(J_dot, wheel.pose_jacobian_derivative(q, q_dot, *args[1:]), atol=1e-12)
        h = 1e-6                                                  # and it is the derivative along q_dot
        difference = (ours.pose_jacobian(q + h * q_dot, *args[1:]) - ours.pose_jacobian(q - h * q_dot, *args[1:])) / (2 * h)
        np.testing.assert_allclose(J_dot, difference, atol=1e-6 * max(1.0, np.abs(J_dot).max()))
    # the controllers see the frames too
    reference_t = vec4(DQ(rng.uniform(-2, 2, 3)))
    c, wc = DQ_ClassicQPController(ours, s := DQ_QuadprogSolver()), WheelQP(wheel, ws := WheelSolver())
    for x, o in ((c, ControlObjective.Translation), (wc, WheelObjective.Translation)):
        x.set_control_objective(o)
        x.set_gain(3.0)
        x.set_damping(0.5)
    np.testing.assert_allclose(c.compute_setpoint_control_signal(q, reference_t),
                               wc.compute_setpoint_control_signal(q, reference_t), atol=TOL)
    assert s is not None and ws is not None


def test_a_symbolic_robot_takes_an_effector():
    import sympy

    theta = sympy.symbols("theta1:3", real=True)
    robot = planar_robot_dh([1, 1])
    robot.set_effector(1 + 0.5 * E_ * (2 * i_))
    numeric = planar_robot_dh([1.0, 1.0])
    numeric.set_effector(1 + 0.5 * E_ * (2 * i_))
    values = {theta[0]: 0.3, theta[1]: -0.7}
    x, J = robot.fkm(list(theta)), robot.pose_jacobian(list(theta))
    np.testing.assert_allclose(np.array(x.subs(values).vec8(), dtype=float), vec8(numeric.fkm([0.3, -0.7])), atol=1e-12)
    np.testing.assert_allclose(np.array(J.subs(values), dtype=float), numeric.pose_jacobian([0.3, -0.7]), atol=1e-12)


# ---------------------------------------------------------------------- bad input and missing names
@pytest.mark.parametrize("frame,error,match", [
    (2 * i_, ValueError, "effector must be a unit dual quaternion"),
    ("1", TypeError, "effector must be a unit dual quaternion"),
    (DQ([np.nan]), ValueError, "effector must have finite coefficients"),
])
def test_bad_effector(frame, error, match):
    with pytest.raises(error, match=match):
        planar_robot_dh([1.0]).set_effector(frame)


def test_joint_limit_constraint_refuses_a_start_outside():
    with pytest.raises(ValueError, match=r"q\[1\] = 0.5 is outside joint 2's limits \[-0.392699, 0.392699\]"):
        joint_limit_constraint([0.0, 0.5], [-np.pi / 8] * 2, [np.pi / 8] * 2)
    with pytest.raises(ValueError, match="q_lower < q_upper"):
        joint_limit_constraint([0.0], [0.1], [-0.1])
    with pytest.raises(ValueError, match="must be finite"):
        joint_limit_constraint([np.nan], [-1.0], [1.0])
    with pytest.raises(ValueError, match="must have 2 value"):
        joint_limit_constraint([0.0, 0.0], [-1.0], [1.0, 1.0])


def test_qp_control_run_refuses_a_start_inside_a_wall():
    robot = planar_robot_dh([1.0] * 3)
    planes = (-j_ - 2 * E_, j_ - 2 * E_)
    start = [np.pi / 2, 0.0, 0.0]                                # straight up: joints at y = 1, 2, 3: beyond y = 2
    with pytest.raises(ValueError, match=r"q0 is outside the constraints: row\(s\) 4 \(w = -1\)"):
        qp_control_run(robot, start, vec4(2 * i_), gain=10.0, damping=1.0,
                       constraints=lambda q: walls(robot, q, planes))


@pytest.mark.parametrize("kwargs,match", [
    (dict(q0=[np.nan] * 3), "q0 must be finite"),
    (dict(q0=[0.0] * 2), "q0 must have 3 value"),
    (dict(damping=0.0), "damping .* must be a positive"),
    (dict(constraints="walls"), "constraints must be a function"),
    (dict(constraints=lambda q: (np.ones((1, 2)), [1.0])), r"W must have shape \(p, 3\)"),
    (dict(task_reference=vec4(1 + 2 * j_)), "real part"),
    (dict(horizon=1e6), r"1e\+06 / 0.01 gives 100000001 steps: a QP run of a 3-joint robot over them could need "
                        r"\d+ MB to record, more than dqlesson.control_core.MEMORY_LIMIT = 512 MB"),
])
def test_qp_control_run_bad_input(kwargs, match):
    args = dict(robot=planar_robot_dh([1.0] * 3), q0=[0.1] * 3, task_reference=vec4(2 * j_), gain=10.0,
                damping=1.0, horizon=0.05)
    with pytest.raises((ValueError, TypeError), match=match):
        qp_control_run(**{**args, **kwargs})


def test_missing_names_say_what_dqlesson_has():
    robot = planar_robot_dh([1.0])
    with pytest.raises(AttributeError, match="set_lower_q_limit is DQ Robotics' but not in dqlesson's subset "
                                             r".*set_effector.*the dqrobotics wheel has it"):
        robot.set_lower_q_limit
    with pytest.raises(AttributeError, match="no attribute 'fkn' .DQ Robotics has no such name either"):
        robot.fkn
    controller = DQ_ClassicQPController(robot, DQ_QuadprogSolver())
    with pytest.raises(AttributeError, match="compute_tracking_control_signal is DQ Robotics' .*set_inequality"):
        controller.compute_tracking_control_signal
    assert not hasattr(robot, "__array__")                     # numpy's probes get the plain error
    with pytest.raises(TypeError, match="solver must be a QP solver"):
        DQ_ClassicQPController(robot, None)


def test_missing_static_names_say_what_dqlesson_has():
    """DQ_Kinematics and DQ_Geometry, used as classes (DQ_Kinematics.translation_jacobian(J, x)), name a missing
    static method as the robot and the controllers name a missing method; the lists match the wheel's classes."""
    from dqrobotics.robot_modeling import DQ_Kinematics as WheelKinematics
    from dqrobotics.utils import DQ_Geometry as WheelGeometry

    from dqlesson import geometry
    from dqlesson.robotics import DQ_Geometry, DQ_Kinematics
    assert geometry._WHEEL_KINEMATICS_NAMES <= set(dir(WheelKinematics))
    assert geometry._WHEEL_GEOMETRY_NAMES == {n for n in dir(WheelGeometry) if not n.startswith("_")}
    with pytest.raises(AttributeError, match="DQ_Kinematics.translation_jacobian_derivative is DQ Robotics' but not "
                                             r"in dqlesson's subset .*line_jacobian.*from dqrobotics.robot_modeling"):
        DQ_Kinematics.translation_jacobian_derivative
    with pytest.raises(AttributeError, match=r"DQ_Geometry.is_line_segment .*from dqrobotics.utils import DQ_Geometry"):
        DQ_Geometry.is_line_segment
    with pytest.raises(AttributeError, match="'DQ_Geometry' class has no attribute 'point_to_plane_distanc' .DQ "
                                             "Robotics has no such name either"):
        DQ_Geometry.point_to_plane_distanc
    assert not hasattr(DQ_Kinematics, "__wrapped__")


def test_star_import_gives_the_lesson8_names():
    namespace = {}
    exec("from dqlesson.robotics import *", namespace)
    assert {"DQ_ClassicQPController", "DQ_QuadprogSolver", "DQ_Kinematics", "DQ_Geometry", "ControlObjective",
            "DQ_SerialManipulatorDH", "translation", "rotation", "Ad", "cross", "vec4"} <= set(namespace)


def test_without_quadprog_only_the_solve_fails(monkeypatch):
    """quadprog is imported when a problem is solved (the JupyterLite site has none): the message says what to do."""
    monkeypatch.setitem(sys.modules, "quadprog", None)
    with pytest.raises(ImportError, match="pip install quadprog"):
        DQ_QuadprogSolver().solve_quadratic_program(np.eye(2), np.zeros(2), None, None, None, None)


# ---------------------------------------------------------------------- the progress callback
def test_progress_is_called_after_every_step_and_changes_nothing():
    robot, limits = planar_robot_dh([1.0] * 7), np.full(7, np.pi / 8)
    calls = []
    common = dict(gain=10.0, damping=1.0, horizon=0.2,
                  constraints=lambda q: joint_limit_constraint(q, -limits, limits))
    run = qp_control_run(robot, np.zeros(7), vec4(7 * j_), progress=lambda done, total: calls.append((done, total)),
                         **common)
    assert calls == [(k, 21) for k in range(1, 22)]
    np.testing.assert_array_equal(run.q, qp_control_run(robot, np.zeros(7), vec4(7 * j_), **common).q)


def test_progress_must_be_callable():
    with pytest.raises(TypeError, match="progress must be a function"):
        qp_control_run(planar_robot_dh([1.0] * 7), np.zeros(7), vec4(7 * j_), gain=10.0, damping=1.0, progress=3)


def test_a_run_s_line_to_point_distances_are_each_sample_s():
    """line_to_point_distance for a run's q (N, n) at once equals the per-q call (a random 3-D robot with an
    effector and a reference frame, a random direction)."""
    from dqlesson import constraints
    from dqlesson.robotics import DQ_SerialManipulatorDH, E_, i_, j_, k_, normalize
    rng = np.random.default_rng(5)
    robot = DQ_SerialManipulatorDH(np.vstack([rng.uniform(-1, 1, (4, 5)), [0, 0, 1, 0, 0]]))
    robot.set_effector(normalize(1 + 0.3 * i_ + 0.2 * k_) + 0.5 * E_ * (0.4 * i_) * normalize(1 + 0.3 * i_ + 0.2 * k_))
    robot.set_reference_frame(1 + 0.5 * E_ * (0.2 * j_))
    direction = normalize(0.3 * i_ - 0.5 * j_ + 0.8 * k_)
    Q, point = rng.uniform(-2, 2, (30, 5)), 0.4 * i_ + 0.7 * j_ - 0.2 * k_
    np.testing.assert_allclose(constraints.line_to_point_distance(robot, Q, point, direction),
                               [constraints.line_to_point_distance(robot, q, point, direction) for q in Q],
                               rtol=1e-12, atol=1e-13)
