"""The figures hold what they claim: robot lines end at the FKM, arrows equal J θ̇, plotted
data equal the run's data. Expected values come from the lesson's formulas, not from the code."""
import math

import matplotlib.pyplot as plt
import numpy as np
import pytest

from dqlesson import drawing
from dqlesson.control import closed_loop_position_control, open_loop_velocity_control
from dqlesson.robots import OneDofPlanarRobot, TwoDofPlanarRobot


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_robot_line_ends_at_the_end_effector():
    ax = drawing.plot_robot(TwoDofPlanarRobot(1.0, 0.5), [0.3, 0.4])
    x, y = ax.lines[0].get_data()
    assert x[-1] == pytest.approx(math.cos(0.3) + 0.5 * math.cos(0.7))
    assert y[-1] == pytest.approx(math.sin(0.3) + 0.5 * math.sin(0.7))
    assert ax.get_xlim() == (-2.0, 2.0)


def test_robot_artist_moves_the_drawing():
    robot = OneDofPlanarRobot(1.0)
    ax = plt.figure().add_subplot()
    artist = drawing.RobotArtist(robot, 0.0, ax)
    n = len(ax.lines)
    artist.set_theta(2.0)
    assert len(ax.lines) == n  # moved, not drawn again
    assert artist.links.get_xydata()[-1] == pytest.approx([math.cos(2.0), math.sin(2.0)])
    assert artist.end_effector.get_xydata()[0] == pytest.approx([math.cos(2.0), math.sin(2.0)])


def test_velocity_arrow_is_jacobian_times_theta_dot():
    robot, theta1, theta1_dot = OneDofPlanarRobot(1.5), -3.15, 0.36
    arrow = drawing.plot_velocity_arrow(robot, theta1, robot.translation_jacobian(theta1) @ [theta1_dot])
    start, tip = np.array(arrow.xyann), np.array(arrow.xy)
    assert start == pytest.approx([1.5 * math.cos(theta1), 1.5 * math.sin(theta1)])
    assert tip - start == pytest.approx([-1.5 * math.sin(theta1) * theta1_dot, 1.5 * math.cos(theta1) * theta1_dot])
    with pytest.raises(ValueError, match="3 components"):
        drawing.plot_velocity_arrow(robot, theta1, [1, 2])


def test_velocities_plot_desired_and_achieved_per_axis():
    run = open_loop_velocity_control(OneDofPlanarRobot(1.0), -3.58, [3.29, 3.7, 3.5])
    axes = drawing.plot_velocities(run)
    assert len(axes) == 3
    for i, ax in enumerate(axes):
        desired, achieved = ax.lines[:2]
        assert desired.get_ydata() == pytest.approx(np.full(251, [3.29, 3.7, 3.5][i]))
        assert achieved.get_ydata() == pytest.approx(run.t_dot[:, i])
        assert ax.get_ylim() == (-5.0, 5.0)
    assert axes[2].lines[1].get_ydata() == pytest.approx(np.zeros(251))  # no motion along z
    with pytest.raises(ValueError, match="open-loop"):
        drawing.plot_velocities(closed_loop_position_control(OneDofPlanarRobot(1.0), 0.0, [0, 1, 0]))


def test_error_plot_log_scale_prediction_and_floor():
    robot = OneDofPlanarRobot(1.0)
    run = closed_loop_position_control(robot, 1.38841, [0.16, -0.78, 0])
    ax = drawing.plot_error(run, robot=robot)
    assert ax.get_yscale() == "log"
    lines = {line.get_label(): line for line in ax.lines}
    error = lines[r"$\|\tilde{t}\|$ (error)"]
    assert error.get_ydata() == pytest.approx(np.linalg.norm(run.t - [0.16, -0.78, 0], axis=1))
    floor = 1 - math.hypot(0.16, 0.78)  # the target is inside the circle of radius 1
    assert lines["distance target-workspace"].get_ydata() == pytest.approx([floor, floor])
    nearest = np.array([0.16, -0.78]) / math.hypot(0.16, 0.78)
    approach = lines["distance to nearest reachable point"].get_ydata()
    assert approach[0] == pytest.approx(np.linalg.norm(run.t[0, :2] - nearest))
    predicted = lines[r"predicted $e^{-\eta t}$"].get_ydata()
    assert predicted == pytest.approx(approach[0] * np.exp(-200 * run.time))


def test_error_plot_axis_follows_the_measured_curves_over_a_long_run():
    # 10 s beyond the reach: the prediction e^(-200 t) falls to 1e-870 (0 in floats)
    arm = TwoDofPlanarRobot(1.0, 1.0)
    run = closed_loop_position_control(arm, [0, math.pi / 2], [0, 2.5, 0])
    assert run.iterations == 10_000
    ax = drawing.plot_error(run, robot=arm)
    low, high = ax.get_ylim()
    measured = np.concatenate([line.get_ydata() for line in ax.lines if "predicted" not in line.get_label()])
    assert measured[measured > 0].min() / 100 < low < measured[measured > 0].min()  # not 1e-300
    assert measured.max() < high < 100 * measured.max()
    assert measured.max() == pytest.approx(4.5, abs=1e-3)  # the arm swung round to (0, -2) at least once
    plt.close(ax.figure)


def test_error_plot_without_floor_for_a_reachable_target():
    arm = TwoDofPlanarRobot(1.0, 1.0)
    run = closed_loop_position_control(arm, [0.3, 1.2], [1.0, 0.8, 0])
    ax = drawing.plot_error(run, robot=arm, log=False)
    assert ax.get_yscale() == "linear"
    assert [line.get_label() for line in ax.lines] == [r"$\|\tilde{t}\|$ (error)", r"predicted $e^{-\eta t}$"]
    assert ax.lines[1].get_ydata()[0] == pytest.approx(run.error_norm[0])


@pytest.mark.parametrize("lengths, point, expected", [
    ((1.0,), (3, 4, 0), (0.6, 0.8, 0)),
    ((1.0,), (0.3, 0.4, 7), (0.6, 0.8, 0)),
    ((1.0, 0.5), (0.1, 0, 0), (0.5, 0, 0)),
    ((1.0, 0.5), (0, 0, 0), (0.5, 0, 0)),
    ((1.0, 0.5), (0, -3, 0), (0, -1.5, 0)),
    ((1.0, 1.0), (0.2, -0.3, 0), (0.2, -0.3, 0)),
])
def test_nearest_reachable_point(lengths, point, expected):
    robot = TwoDofPlanarRobot(*lengths) if len(lengths) == 2 else OneDofPlanarRobot(*lengths)
    assert robot.nearest_reachable_point(point) == pytest.approx(expected)


def test_frame_indices():
    assert list(drawing.frame_indices(5)) == [0, 1, 2, 3, 4]
    frames = drawing.frame_indices(251, 100)
    assert len(frames) <= 100 and frames[0] == 0 and frames[-1] == 250
    assert np.all(np.diff(frames) > 0)
    with pytest.raises(ValueError):
        drawing.frame_indices(0)


def test_trajectory_frame_and_animation_show_the_run():
    robot = OneDofPlanarRobot(1.0)
    run = closed_loop_position_control(robot, 1.38841, [0.16, -0.78, 0])
    ax = drawing.plot_trajectory_frame(robot, run, 10, target=run.td)
    path = ax.lines[0].get_xydata()
    assert len(path) == 11 and path[-1] == pytest.approx(run.t[10, :2])
    assert ax.lines[-1].get_xydata()[0] == pytest.approx([0.16, -0.78])  # the target's blue x
    animation = drawing.TrajectoryAnimation(robot, run, target=run.td, max_frames=20)
    assert len(animation.frames) == 20
    k = animation.show(5)
    assert k == animation.frames[5]
    theta = run.theta[k, 0]
    assert animation.robot_artist.links.get_xydata()[-1] == pytest.approx([math.cos(theta), math.sin(theta)])
    with pytest.raises(IndexError):
        animation.show(20)


def test_problem_definition_labels_every_joint_and_link():
    ax = drawing.plot_problem_definition(TwoDofPlanarRobot(1.0, 0.7), (0.5, 0.6))
    texts = {t.get_text() for t in ax.texts}
    assert {r"$\theta_1$", r"$\theta_2$", r"$l_1$", r"$l_2$", r"$\mathcal{F}_W$", "end effector"} <= texts


def test_figure_view_renders_the_same_png_for_the_same_state():
    view = drawing.FigureView()
    drawing.plot_robot(OneDofPlanarRobot(1.0), 0.4, view.ax)
    first = view.png()
    assert first.startswith(b"\x89PNG") and view.png() == first


def test_joint_motion_plots_speed_norm_and_wrapped_joint_angle():
    robot = TwoDofPlanarRobot(1.0, 1.0)
    plain = closed_loop_position_control(robot, [0, math.pi / 2], [0, 2.5, 0], max_iterations=300)
    damped = closed_loop_position_control(robot, [0, math.pi / 2], [0, 2.5, 0], damping=0.3)
    speed, angle = drawing.plot_joint_motion([plain, damped], ["plain", "damped"], xlim=(0, 0.2))
    np.testing.assert_allclose(speed.lines[1].get_ydata(), np.linalg.norm(damped.theta_dot, axis=1))
    wrapped = angle.lines[0].get_ydata()
    assert np.all(np.abs(wrapped) <= math.pi)
    np.testing.assert_allclose(np.cos(wrapped), np.cos(plain.theta[:, 1]), atol=1e-12)
    assert speed.get_xlim() == (0, 0.2) and [t.get_text() for t in speed.get_legend().get_texts()] == ["plain", "damped"]
    plt.close(speed.figure)
