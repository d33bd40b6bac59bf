"""dqlesson.geometry (DQ_Kinematics, DQ_Geometry): against the dqrobotics wheel on random robots, points, lines
and planes, against finite differences of the distances (independent of any library), symbolic = numeric for
the planar arm, and the input checks."""
import numpy as np
import pytest
import sympy

dqrobotics = pytest.importorskip("dqrobotics")
from dqrobotics.robot_modeling import DQ_Kinematics as WK  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH  # noqa: E402
from dqrobotics.utils import DQ_Geometry as WG  # noqa: E402

from dqlesson.geometry import DQ_Geometry as G  # noqa: E402
from dqlesson.geometry import DQ_Kinematics as K  # noqa: E402
from dqlesson.robotics import (DQ, Ad, DQ_SerialManipulatorDH, E_, cross, i_, j_, k_, normalize,  # noqa: E402
                               planar_robot_dh, translation, vec8)

from .test_robotics import random_dh  # noqa: E402

TOL = 1e-10


def wheel(x):
    return dqrobotics.DQ(vec8(x))


def unit_pure(rng):
    return normalize(DQ(rng.normal(size=3)))


def entities(robot, q, direction):
    """The effector's point, line (along ``direction``) and plane (normal ``direction``), with their Jacobians."""
    x, J = robot.fkm(q), robot.pose_jacobian(q)
    t, Jt = translation(x), K.translation_jacobian(J, x)
    l = Ad(x.P(), direction)
    line = l + E_ * cross(t, l)
    plane = l + E_ * sum(a * b for a, b in zip(vec8(t)[1:4], vec8(l)[1:4]))
    return x, J, t, Jt, line, K.line_jacobian(J, x, direction), plane, K.plane_jacobian(J, x, direction)


def workspace(rng):
    p = DQ(rng.normal(size=3))
    lz = unit_pure(rng)
    line = lz + E_ * cross(DQ(rng.normal(size=3)), lz)
    plane = unit_pure(rng) + E_ * float(rng.normal())
    return p, line, plane


@pytest.mark.parametrize("seed", range(15))
def test_jacobians_and_distances_equal_the_wheel(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    dh = random_dh(rng, n)
    q = rng.uniform(-np.pi, np.pi, n)
    robot, wrobot = DQ_SerialManipulatorDH(dh), WheelDH(dh)
    v = unit_pure(rng)
    x, J, t, Jt, line, Jl, plane_r, Jpi = entities(robot, q, v)
    wx, wJ = wrobot.fkm(q), wrobot.pose_jacobian(q)
    p, lz, plane = workspace(rng)
    pairs = {
        "translation": (Jt, WK.translation_jacobian(wJ, wx)),
        "rotation": (K.rotation_jacobian(J), WK.rotation_jacobian(wJ)),
        "line": (Jl, WK.line_jacobian(wJ, wx, wheel(v))),
        "plane": (Jpi, WK.plane_jacobian(wJ, wx, wheel(v))),
        "point-point": (K.point_to_point_distance_jacobian(Jt, t, p),
                        WK.point_to_point_distance_jacobian(Jt, wheel(t), wheel(p))),
        "point-line": (K.point_to_line_distance_jacobian(Jt, t, lz),
                       WK.point_to_line_distance_jacobian(Jt, wheel(t), wheel(lz))),
        "line-point": (K.line_to_point_distance_jacobian(Jl, line, p),
                       WK.line_to_point_distance_jacobian(Jl, wheel(line), wheel(p))),
        "line-line": (K.line_to_line_distance_jacobian(Jl, line, lz),
                      WK.line_to_line_distance_jacobian(Jl, wheel(line), wheel(lz))),
        "point-plane": (K.point_to_plane_distance_jacobian(Jt, t, plane),
                        WK.point_to_plane_distance_jacobian(Jt, wheel(t), wheel(plane))),
        "plane-point": (K.plane_to_point_distance_jacobian(Jpi, p), WK.plane_to_point_distance_jacobian(Jpi, wheel(p))),
        "D point-point": (G.point_to_point_squared_distance(t, p), WG.point_to_point_squared_distance(wheel(t), wheel(p))),
        "D point-line": (G.point_to_line_squared_distance(t, lz), WG.point_to_line_squared_distance(wheel(t), wheel(lz))),
        "d point-plane": (G.point_to_plane_distance(t, plane), WG.point_to_plane_distance(wheel(t), wheel(plane))),
        "D line-line": (G.line_to_line_squared_distance(line, lz),
                        WG.line_to_line_squared_distance(wheel(line), wheel(lz))),
    }
    for name, (ours, theirs) in pairs.items():
        ours, theirs = np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float)
        assert ours.shape == theirs.shape, name
        np.testing.assert_allclose(ours, theirs, atol=TOL * max(1.0, np.abs(theirs).max()), rtol=0, err_msg=name)
    # the robot has the static Jacobians as methods too, as DQ Robotics' robots do
    np.testing.assert_allclose(robot.line_jacobian(J, x, v), Jl, atol=0)


@pytest.mark.parametrize("seed", range(6))
def test_distance_jacobians_are_the_derivatives_of_the_distances(seed):
    """Each J_d equals the central difference of its distance along q (h = 1e-6), to 1e-6 of its size."""
    rng = np.random.default_rng(50 + seed)
    n = int(rng.integers(2, 7))
    dh = random_dh(rng, n)
    robot = DQ_SerialManipulatorDH(dh)
    q0 = rng.uniform(-np.pi, np.pi, n)
    v = unit_pure(rng)
    p, lz, plane = workspace(rng)

    def distances(q):
        x, J, t, Jt, line, Jl, plane_r, Jpi = entities(robot, q, v)
        return np.array([G.point_to_point_squared_distance(t, p), G.point_to_line_squared_distance(t, lz),
                         G.point_to_line_squared_distance(p, line), G.line_to_line_squared_distance(line, lz),
                         G.point_to_plane_distance(t, plane), G.point_to_plane_distance(p, plane_r)])

    x, J, t, Jt, line, Jl, plane_r, Jpi = entities(robot, q0, v)
    analytic = np.vstack([K.point_to_point_distance_jacobian(Jt, t, p), K.point_to_line_distance_jacobian(Jt, t, lz),
                          K.line_to_point_distance_jacobian(Jl, line, p), K.line_to_line_distance_jacobian(Jl, line, lz),
                          K.point_to_plane_distance_jacobian(Jt, t, plane), K.plane_to_point_distance_jacobian(Jpi, p)])
    h = 1e-6
    numeric = np.column_stack([(distances(q0 + h * e) - distances(q0 - h * e)) / (2 * h) for e in np.eye(n)])
    np.testing.assert_allclose(analytic, numeric, atol=1e-6 * max(1.0, np.abs(analytic).max()), rtol=0)


def test_symbolic_planar_arm_distance_jacobians_equal_numeric():
    theta = sympy.symbols("theta1:3", real=True)
    symbolic, numeric = planar_robot_dh([1, 1]), planar_robot_dh([1.0, 1.0])
    values = [0.4, -1.1]
    subs = dict(zip(theta, values))
    p, plane, lz = 2 * j_, -j_ - 2 * E_, j_ + E_ * 0
    rows = []
    for robot, q in ((symbolic, list(theta)), (numeric, values)):
        x, J = robot.fkm(q), robot.pose_jacobian(q)
        t, Jt = translation(x), K.translation_jacobian(J, x)
        rows.append([K.point_to_point_distance_jacobian(Jt, t, p), K.point_to_plane_distance_jacobian(Jt, t, plane),
                     K.point_to_line_distance_jacobian(Jt, t, lz),
                     K.plane_to_point_distance_jacobian(K.plane_jacobian(J, x, i_), p),
                     K.line_jacobian(J, x, k_)])
    for s, f in zip(*rows):
        assert isinstance(s, sympy.MatrixBase)
        assert s.free_symbols <= set(theta)
        np.testing.assert_allclose(np.array(s.subs(subs), dtype=float), f, atol=1e-12)
    # the point-to-plane Jacobian of the tip to y = 2 (normal -j) is -(the y row of J_t), in closed form
    x = symbolic.fkm(list(theta))
    J_tpi = K.point_to_plane_distance_jacobian(K.translation_jacobian(symbolic.pose_jacobian(list(theta)), x),
                                               translation(x), plane)
    expected = sympy.Matrix([[-sympy.cos(theta[0]) - sympy.cos(theta[0] + theta[1]), -sympy.cos(theta[0] + theta[1])]])
    assert sympy.simplify(J_tpi - expected) == sympy.zeros(1, 2)
    d = G.point_to_plane_distance(translation(x), plane)
    assert sympy.simplify(d - (2 - sympy.sin(theta[0]) - sympy.sin(theta[0] + theta[1]))) == 0


def test_parallel_lines():
    """The squared distance of parallel lines is their distance (the wheel: inf); the Jacobian refuses them."""
    a, b = k_ + E_ * cross(3 * j_, k_), -k_ + E_ * cross(3 * j_ + i_, -k_)
    assert G.line_to_line_squared_distance(k_ + E_ * 0, a) == pytest.approx(9.0)
    assert G.line_to_line_squared_distance(k_ + E_ * 0, b) == pytest.approx(10.0)
    with pytest.raises(ValueError, match="are parallel"):
        K.line_to_line_distance_jacobian(np.zeros((8, 2)), k_ + E_ * 0, a)


@pytest.mark.parametrize("call,error,match", [
    (lambda: G.point_to_plane_distance(j_, 2 * j_ + E_ * 2), ValueError, r"unit normal n; \|n\| = 2.0"),
    (lambda: G.point_to_plane_distance(j_, j_ + E_ * i_), ValueError, "must be a plane n \\+ E_\\*d"),
    (lambda: G.point_to_plane_distance(j_, 1 + j_), ValueError, "must be a plane"),
    (lambda: G.point_to_plane_distance(j_, [0, 1, 0, 0, 2, 0, 0, 0]), TypeError, "plane must be a plane n"),
    (lambda: G.point_to_plane_distance(1 + j_, j_), ValueError, "point must be a point, a pure quaternion"),
    (lambda: G.point_to_plane_distance(DQ([np.nan, 0, 0]), j_), ValueError, "finite coefficients"),
    (lambda: G.point_to_line_squared_distance(j_, 2 * k_), ValueError, "unit direction"),
    (lambda: G.point_to_line_squared_distance(j_, k_ + E_ * k_), ValueError, "moment m perpendicular"),
    (lambda: K.point_to_plane_distance_jacobian(np.zeros((3, 2)), j_, k_), ValueError, r"shape \(4, n\)"),
    (lambda: K.point_to_plane_distance_jacobian(np.full((4, 2), np.nan), j_, k_), ValueError, "must be finite"),
    (lambda: K.line_jacobian(np.zeros((8, 2)), DQ([1]), 2 * k_), ValueError, "line_direction must be a unit pure"),
    (lambda: K.plane_jacobian(np.zeros((4, 2)), DQ([1]), k_), ValueError, r"pose_jacobian must be an 8×n"),
    (lambda: K.plane_to_point_distance_jacobian(np.zeros((8, 2)), "p"), TypeError, "workspace_point must be a point"),
    (lambda: K.translation_jacobian(np.zeros((8, 2)), [1, 0]), TypeError, "x must be the pose"),
])
def test_bad_input(call, error, match):
    with pytest.raises(error, match=match):
        call()
