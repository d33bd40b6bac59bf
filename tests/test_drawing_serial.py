"""dqlesson.drawing.serial: the top view of a DH arm. Expected positions come from the planar arm's closed form
(cumulative sums of cos and sin of the summed joint angles), not from the code drawn."""
import math

import numpy as np
import pytest
from matplotlib.figure import Figure

from dqlesson.drawing.serial import AXIS_COLORS, plot_serial_arm
from dqlesson.robotics import E_, DQ_SerialManipulatorDH, i_, j_, k_, planar_robot_dh, vec4, vec8

pytestmark = pytest.mark.usefixtures("close_figures")


def planar_positions(lengths, q):
    angles = np.cumsum(q)
    x = np.concatenate([[0], np.cumsum(np.multiply(lengths, np.cos(angles)))])
    y = np.concatenate([[0], np.cumsum(np.multiply(lengths, np.sin(angles)))])
    return np.column_stack([x, y])


def test_links_joints_and_effector_frame():
    q = [-0.1, 0.55, -1.02]
    arm = plot_serial_arm(planar_robot_dh([1, 0.5, 0.8]), q, Figure().add_subplot())
    expected = planar_positions([1, 0.5, 0.8], q)
    np.testing.assert_allclose(arm.links.get_xydata(), expected, atol=1e-12)
    np.testing.assert_allclose(arm.joints.get_xydata(), expected[:-1], atol=1e-12)
    assert arm.base.get_xydata().tolist() == [[0.0, 0.0]]
    phi = sum(q)
    x_axis, y_axis = (line.get_xydata() for line in arm.effector)
    np.testing.assert_allclose(x_axis[0], expected[-1], atol=1e-12)
    direction = (x_axis[1] - x_axis[0]) / np.linalg.norm(x_axis[1] - x_axis[0])
    np.testing.assert_allclose(direction, [math.cos(phi), math.sin(phi)], atol=1e-12)
    direction = (y_axis[1] - y_axis[0]) / np.linalg.norm(y_axis[1] - y_axis[0])
    np.testing.assert_allclose(direction, [-math.sin(phi), math.cos(phi)], atol=1e-12)
    assert [line.get_color() for line in arm.effector] == list(AXIS_COLORS)
    assert arm.target == ()
    assert set(arm.artists) <= set(arm.ax.lines) and len(arm.artists) == 5


@pytest.mark.parametrize("as_array", [False, True])
def test_target_pose_and_translation(as_array):
    gamma, td = 0.49, 1.25 * i_ + 1.25 * j_
    rd = math.cos(gamma / 2) + k_ * math.sin(gamma / 2)
    xd = rd + E_ * td * rd / 2
    robot = planar_robot_dh([1, 1, 1])
    arm = plot_serial_arm(robot, [0.0] * 3, Figure().add_subplot(), target=vec8(xd) if as_array else xd)
    x_axis, y_axis = (line.get_xydata() for line in arm.target)
    np.testing.assert_allclose(x_axis[0], [1.25, 1.25], atol=1e-12)
    np.testing.assert_allclose(np.arctan2(*(x_axis[1] - x_axis[0])[::-1]), gamma, atol=1e-12)
    np.testing.assert_allclose(np.arctan2(*(y_axis[1] - y_axis[0])[::-1]), gamma + math.pi / 2, atol=1e-12)
    assert all(line.get_linestyle() == "--" for line in arm.target)
    # a translation t_d is the frame 1 + E t_d / 2: axes along x and y
    arm = plot_serial_arm(robot, [0.0] * 3, Figure().add_subplot(), target=vec4(7 * j_) if as_array else 7 * j_)
    x_axis, y_axis = (line.get_xydata() for line in arm.target)
    np.testing.assert_allclose(x_axis[0], [0, 7], atol=1e-12)
    assert x_axis[1][1] == pytest.approx(7) and x_axis[1][0] > 0
    assert y_axis[1][0] == pytest.approx(0) and y_axis[1][1] > 7


def test_set_q_moves_in_place():
    robot = planar_robot_dh([1] * 7)
    ax = Figure().add_subplot()
    arm = plot_serial_arm(robot, [0.0] * 7, ax, target=7 * j_, limits=7.5)
    n = len(ax.lines)
    q = np.linspace(0.1, 0.7, 7)
    positions = arm.set_q(q)
    assert len(ax.lines) == n
    np.testing.assert_allclose(arm.links.get_xydata(), planar_positions([1] * 7, q), atol=1e-12)
    np.testing.assert_allclose(positions[:, :2], planar_positions([1] * 7, q), atol=1e-12)
    np.testing.assert_allclose(arm.effector[0].get_xydata()[0], planar_positions([1] * 7, q)[-1], atol=1e-12)
    np.testing.assert_allclose(arm.target[0].get_xydata()[0], [0, 7])  # the target stays


def test_limits():
    robot = planar_robot_dh([1, 1, 1])
    ax = plot_serial_arm(robot, [0.0] * 3, Figure().add_subplot()).ax
    assert ax.get_xlim() == pytest.approx((-3.3, 3.3)) and ax.get_ylim() == pytest.approx((-3.3, 3.3))
    ax = plot_serial_arm(robot, [0.0] * 3, Figure().add_subplot(), limits=((-0.3, 2), (-2, 2))).ax
    assert ax.get_xlim() == (-0.3, 2) and ax.get_ylim() == (-2, 2)
    ax = plot_serial_arm(robot, [0.0] * 3, Figure().add_subplot(), limits=7).ax
    assert ax.get_xlim() == (-7, 7)


def test_prismatic_joint_and_new_figure():
    """A revolute joint turning a prismatic one along z then a link along x: seen from above, the link."""
    robot = DQ_SerialManipulatorDH([[0, 0], [0, 0.2], [0, 1], [0, 0], [0, 1]])
    arm = plot_serial_arm(robot, [math.pi / 2, 0.5])
    np.testing.assert_allclose(arm.links.get_xydata(), [[0, 0], [0, 0], [0, 1]], atol=1e-12)
    assert arm.ax.figure is not None


@pytest.mark.parametrize("target,match", [([1, 2, 3], "target must be a pose"),
                                          (2 + k_, "target must be a unit dual quaternion"),
                                          (vec4(1 + i_), "target must be a unit dual quaternion")])
def test_bad_targets(target, match):
    with pytest.raises(ValueError, match=match):
        plot_serial_arm(planar_robot_dh([1, 1]), [0.0, 0.0], Figure().add_subplot(), target=target)


def test_bad_joint_values():
    with pytest.raises(ValueError, match=r"q must have 2 value"):
        plot_serial_arm(planar_robot_dh([1, 1]), [0.0], Figure().add_subplot())


def test_serial_arm_can_end_at_the_effector():
    """SerialArm(effector=True) adds the effector (a tool set with set_effector) after the last link's frame:
    lesson 8's 2 m shaft along the last link, so the drawing's last point is the tool's tip."""
    from dqlesson.drawing.serial import SerialArm, arm_run
    from dqlesson.robotics import qp_control_run

    robot = planar_robot_dh([1.0, 1.0])
    robot.set_effector(1 + 0.5 * E_ * (2 * i_))
    q = [0.3, -0.5]
    links = planar_positions([1.0, 1.0], q)
    tip = links[-1] + 2 * np.array([math.cos(-0.2), math.sin(-0.2)])
    np.testing.assert_allclose(SerialArm(robot, reach=4).joint_positions(q)[:, :2], links, atol=1e-12)
    np.testing.assert_allclose(SerialArm(robot, reach=4, effector=True).joint_positions(q)[:, :2],
                               np.vstack([links, tip]), atol=1e-12)
    run = qp_control_run(robot, q, vec4(3 * j_), gain=10.0, damping=1.0, horizon=0.02)
    assert np.allclose(arm_run(SerialArm(robot, reach=4, effector=True), run).t[0][:2], tip, atol=1e-12)


@pytest.mark.parametrize("effector", [False, True])
def test_a_run_s_end_points_are_each_sample_s_drawn_end(effector):
    """arm_run computes the end of the drawn arm for the whole run at once: the same as the drawing's
    joint_positions(q)[-1] sample by sample (a random 3-D robot with a prismatic joint, an effector and a
    reference frame)."""
    from dqlesson.drawing.serial import SerialArm, arm_run
    from dqlesson.robotics import frame_translations, qp_control_run

    rng = np.random.default_rng(8)
    table = np.vstack([rng.uniform(-1, 1, (4, 4)), [0, 1, 0, 0]])
    robot = DQ_SerialManipulatorDH(table)
    robot.set_effector(1 + 0.5 * E_ * (0.3 * i_ + 0.2 * k_))
    robot.set_reference_frame(1 + 0.5 * E_ * (0.1 * j_))
    arm = SerialArm(robot, reach=4, effector=effector)
    run = qp_control_run(robot, rng.uniform(-1, 1, 4), vec4(0.5 * i_ + 0.5 * j_), gain=5.0, damping=0.1,
                         horizon=0.1)
    each = np.array([arm.joint_positions(q)[-1] for q in run.q])
    np.testing.assert_allclose(arm_run(arm, run).t, each, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(frame_translations(robot, run.q), [frame_translations(robot, q) for q in run.q],
                               rtol=1e-12, atol=1e-12)


def test_planar_angle_is_in_minus_pi_to_pi_and_is_the_rotation_s_angle():
    from dqlesson.drawing.serial import planar_angle
    from dqlesson.robotics import DQ
    rng = np.random.default_rng(3)
    robot = planar_robot_dh([1.0, 0.5, 0.25])
    for q in rng.uniform(-2 * math.pi, 2 * math.pi, (200, 3)):
        phi = planar_angle(robot.fkm(q))
        assert -math.pi < phi <= math.pi
        assert abs(math.remainder(phi - q.sum(), 2 * math.pi)) < 1e-12
    half_turn = DQ([0.0, 0.0, 0.0, 1.0])                      # r = k̂ and r = −k̂: both φ = π
    assert planar_angle(half_turn) == planar_angle(-half_turn) == pytest.approx(math.pi, abs=0)
