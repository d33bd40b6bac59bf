"""dqlesson.drawing.runs: plotted data equal the run's data; the error plot's floor and
prediction follow the lesson's formulas; the animation moves the robot along the run."""
import math
import warnings

import numpy as np
import pytest
from matplotlib.figure import Figure

from dqlesson import drawing
from dqlesson.lessons import part1 as lesson
from dqlesson.control import closed_loop_position_control, closed_loop_position_control_batch
from dqlesson.planar import TwoDofPlanarRobot

pytestmark = pytest.mark.usefixtures("close_figures")

#: Samples of the lesson's open loop: 0, τ, ..., T_FINAL.
OPEN_SAMPLES = round(lesson.T_FINAL / lesson.TAU) + 1
HOMEWORK_ARM = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS)


def test_velocities_plot_desired_and_achieved_per_axis(open_run, closed_run):
    axes = drawing.plot_velocities(open_run)
    assert len(axes) == 3
    for ax, desired_velocity, achieved_velocity in zip(axes, open_run.td_dot.T, open_run.t_dot.T):
        desired, achieved = ax.lines[:2]
        assert desired.get_ydata() == pytest.approx(desired_velocity)
        assert achieved.get_ydata() == pytest.approx(achieved_velocity)
        assert ax.get_ylim() == lesson.OPEN_LOOP_TD_DOT_SLIDER[0].range
    assert len(axes[0].lines[0].get_ydata()) == OPEN_SAMPLES
    assert axes[0].lines[0].get_ydata() == pytest.approx(lesson.OPEN_LOOP_TD_DOT_SLIDER[0].value)
    assert axes[2].lines[1].get_ydata() == pytest.approx(np.zeros(OPEN_SAMPLES))  # no motion along z
    with pytest.raises(ValueError, match="open-loop"):
        drawing.plot_velocities(closed_run)


ERROR = r"error $\|\tilde{t}\| = \|t - t_d\|$"


def labelled(ax):
    return {line.get_label(): line for line in ax.lines}


def test_error_plot_log_scale_prediction_and_floor(lesson_robot, closed_run):
    ax = drawing.plot_error(closed_run, robot=lesson_robot)
    assert ax.get_yscale() == "log"
    lines = labelled(ax)
    td = closed_run.td
    assert lines[ERROR].get_ydata() == pytest.approx(np.linalg.norm(closed_run.t - td, axis=1))
    floor = lesson.L1 - math.hypot(td[0], td[1])  # the target is inside the circle of radius l1
    assert lines["distance target–workspace"].get_ydata() == pytest.approx([floor, floor])
    nearest = lesson.L1 * td[:2] / math.hypot(td[0], td[1])
    approach = lines["distance to the nearest reachable point"].get_ydata()
    assert approach[0] == pytest.approx(np.linalg.norm(closed_run.t[0, :2] - nearest))
    # the 1-DoF robot turns towards the target at the rate eta' = eta |t_d| / l1, not eta
    rate = lesson.ETA * math.hypot(td[0], td[1]) / lesson.L1
    predicted = lines[r"predicted $|1-\eta'\tau|^k$, $\eta' = \eta\|t_d\|/l_1$"].get_ydata()
    factor = 1 - rate * lesson.TAU
    assert predicted == pytest.approx(approach[0] * factor ** np.arange(closed_run.iterations))
    # ... which the run follows: near the end the distance shrinks by that factor per step
    assert approach[-1] / approach[-2] == pytest.approx(factor, rel=1e-3)
    assert ax.get_ylabel() == "distance [m]"
    low, high = ax.get_ylim()
    assert math.log10(low) == round(math.log10(low)) and math.log10(high) == round(math.log10(high))


def test_error_plot_legend_is_below_the_curves(lesson_robot, closed_run):
    ax = drawing.plot_error(closed_run, robot=lesson_robot)
    ax.figure.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    assert legend.y1 < ax.get_window_extent().y0  # under the axes, so it covers no curve


def test_error_plot_at_the_centre_and_from_the_target(lesson_robot):
    centre = closed_loop_position_control(lesson_robot, 1.38841, [0, 0, 0])
    ax = drawing.plot_error(centre, robot=lesson_robot)  # every point of the circle is nearest
    assert set(labelled(ax)) == {ERROR, "distance target–workspace"}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "Data has no positive values" from matplotlib
        on_target = closed_loop_position_control(lesson_robot, 0.5, [math.cos(0.5), math.sin(0.5), 0])
        ax = drawing.plot_error(on_target, robot=lesson_robot)
        ax.figure.canvas.draw()
    assert "started on the target" in ax.texts[0].get_text()


def test_error_plot_axis_follows_the_measured_curves_over_a_long_run():
    # 4 s beyond the reach: the prediction e^(-200 t) falls to e^-800, 0 in floats
    steps = 4000
    run = closed_loop_position_control(HOMEWORK_ARM, lesson.HOMEWORK_THETA0, [0, 2.5, 0], max_iterations=steps)
    assert run.iterations == steps and np.exp(-lesson.ETA * run.time[-1]) == 0
    ax = drawing.plot_error(run, robot=HOMEWORK_ARM)
    low, high = ax.get_ylim()
    measured = np.concatenate([line.get_ydata() for line in ax.lines if "predicted" not in line.get_label()])
    smallest = measured[measured > 0].min()
    assert smallest / 100 < low < smallest  # not 1e-300
    assert measured.max() < high < 100 * measured.max()


def test_error_plot_without_floor_for_a_reachable_target():
    run = closed_loop_position_control(HOMEWORK_ARM, [0.3, 1.2], [1.0, 0.8, 0])
    ax = drawing.plot_error(run, robot=HOMEWORK_ARM, log=False)
    assert ax.get_yscale() == "linear"
    assert [line.get_label() for line in ax.lines] == [ERROR, r"predicted $|1-\eta\tau|^k$"]
    steps = np.arange(run.iterations)
    assert ax.lines[1].get_ydata() == pytest.approx(run.error_norm[0] * (1 - lesson.ETA * lesson.TAU) ** steps)
    assert ax.get_ylabel() == r"error $\|\tilde{t}\|$ [m]"
    # without a robot the prediction says what it assumes
    assert "if $JJ^+ = I$" in drawing.plot_error(run).lines[1].get_label()


def test_error_norm_is_drawn_per_step(closed_run):
    ax = drawing.plot_error_norm(closed_run, Figure().add_subplot(), title="the lesson's run")
    x, y = ax.lines[0].get_data()
    assert list(x) == list(range(closed_run.iterations)) and y == pytest.approx(closed_run.error_norm)
    assert ax.get_yscale() == "log" and ax.get_title() == "the lesson's run"


# TODO(lead): planar.nearest_reachable_point is the error plot's floor; its cases belong in test_planar.py.
@pytest.mark.parametrize("lengths, point, expected", [
    ((1.0,), (3, 4, 0), (0.6, 0.8, 0)),
    ((1.0,), (0.3, 0.4, 7), (0.6, 0.8, 0)),
    ((1.0, 0.5), (0.1, 0, 0), (0.5, 0, 0)),
    ((1.0, 0.5), (0, 0, 0), (0.5, 0, 0)),
    ((1.0, 0.5), (0, -3, 0), (0, -1.5, 0)),
    ((1.0, 1.0), (0.2, -0.3, 0), (0.2, -0.3, 0)),
])
def test_nearest_reachable_point(lengths, point, expected):
    from dqlesson.planar import PlanarRobot

    assert PlanarRobot(list(lengths)).nearest_reachable_point(point) == pytest.approx(expected)


def test_frame_indices():
    assert list(drawing.frame_indices(5)) == [0, 1, 2, 3, 4]
    frames = drawing.frame_indices(OPEN_SAMPLES, 100)
    assert len(frames) <= 100 and frames[0] == 0 and frames[-1] == OPEN_SAMPLES - 1
    assert np.all(np.diff(frames) > 0)
    with pytest.raises(ValueError, match="at least one sample"):
        drawing.frame_indices(0)
    with pytest.raises(ValueError, match="max_frames must be at least 2"):
        drawing.frame_indices(5, 1)


def test_trajectory_frame_shows_the_path_so_far_and_the_target(lesson_robot, closed_run):
    ax = drawing.plot_trajectory_frame(lesson_robot, closed_run, 10, target=closed_run.td)
    path = ax.lines[0].get_xydata()
    assert len(path) == 11 and path[-1] == pytest.approx(closed_run.t[10, :2])
    assert ax.lines[-1].get_xydata()[0] == pytest.approx(closed_run.td[:2])  # the target's blue x
    with pytest.raises(IndexError, match="not in a run"):
        drawing.plot_trajectory_frame(lesson_robot, closed_run, closed_run.iterations)


def test_animation_moves_the_robot_and_the_velocity_arrows(lesson_robot, open_run):
    animation = drawing.TrajectoryAnimation(lesson_robot, open_run, max_frames=20, velocity_scale=0.1)
    assert len(animation.frames) == 20 and animation.k == OPEN_SAMPLES - 1  # shows the last frame
    k = animation.show(5)
    assert k == animation.frames[5] == animation.k
    theta = open_run.theta[k, 0]
    assert animation.robot_artist.links.get_xydata()[-1] == pytest.approx([math.cos(theta), math.sin(theta)])
    desired = animation.arrows["desired"]
    assert np.subtract(desired.xy, desired.xyann) == pytest.approx(0.1 * open_run.td_dot[k, :2])
    with pytest.raises(IndexError, match="frame 20 is not in 0 .. 19"):
        animation.show(20)


def test_animation_starts_empty_and_takes_a_run_later(lesson_robot, closed_run):
    animation = drawing.TrajectoryAnimation(lesson_robot, theta=[1.0])
    assert animation.trajectory is None and animation.k is None and len(animation.frames) == 0
    assert animation.robot_artist.links.get_xydata()[-1] == pytest.approx([math.cos(1.0), math.sin(1.0)])
    assert animation.png().startswith(b"\x89PNG")
    with pytest.raises(IndexError):
        animation.show(0)
    assert animation.set_trajectory(closed_run, target=closed_run.td) == closed_run.iterations - 1
    assert animation.target.get_xydata()[0] == pytest.approx(closed_run.td[:2])


def test_run_summary_has_the_robot_beside_the_velocities_or_the_error(lesson_robot, open_run, closed_run):
    assert len(drawing.plot_run_summary(lesson_robot, open_run).axes) == 4  # robot + x, y, z
    view = drawing.plot_run_summary(lesson_robot, closed_run)
    robot_ax, error_ax = view.axes
    assert robot_ax.lines[-1].get_label() == "target"
    assert error_ax.lines[0].get_ydata() == pytest.approx(closed_run.error_norm)


def test_run_summary_of_the_open_loop_shows_both_velocity_arrows_at_the_last_sample(lesson_robot, open_run):
    """The committed picture of the open-loop panel is this summary: its text promises the arrows."""
    robot_ax = drawing.plot_run_summary(lesson_robot, open_run, velocity_scale=0.1).axes[0]
    desired, achieved = [a for a in robot_ax.texts if hasattr(a, "xyann")]
    tip = open_run.t[-1, :2]
    for arrow, velocity in ((desired, open_run.td_dot[-1]), (achieved, open_run.t_dot[-1])):
        assert arrow.xyann == pytest.approx(tip) and np.subtract(arrow.xy, arrow.xyann) == pytest.approx(0.1 * velocity[:2])
    labels = [line.get_label() for line in robot_ax.get_legend().get_lines()]
    assert labels == ["desired velocity (0.1 m per m/s)", "achieved velocity (0.1 m per m/s)"]
    assert not any(hasattr(a, "xyann") for a in drawing.plot_run_summary(lesson_robot, open_run).axes[0].texts)


def test_joint_motion_plots_speed_norm_and_wrapped_joint_angle():
    plain = closed_loop_position_control(HOMEWORK_ARM, lesson.HOMEWORK_THETA0, [0, 2.5, 0], max_iterations=300)
    damped = closed_loop_position_control(HOMEWORK_ARM, lesson.HOMEWORK_THETA0, [0, 2.5, 0], damping=0.3)
    speed, angle = drawing.plot_joint_motion([plain, damped], ["plain", "damped"], xlim=(0, 0.2))
    np.testing.assert_allclose(speed.lines[1].get_ydata(), np.linalg.norm(damped.theta_dot, axis=1))
    x, wrapped = angle.lines[0].get_data()
    breaks = np.isnan(wrapped)
    assert np.all(np.abs(wrapped[~breaks]) <= math.pi) and np.array_equal(np.isnan(x), breaks)
    np.testing.assert_allclose(np.cos(wrapped[~breaks]), np.cos(plain.theta[:, 1]), atol=1e-12)
    # a break (not a vertical line across the plot) wherever the wrapped angle jumps by 2π
    assert np.all(np.abs(np.diff(wrapped)[~np.isnan(np.diff(wrapped))]) < math.pi)
    assert speed.get_xlim() == (0, 0.2) and [t.get_text() for t in speed.get_legend().get_texts()] == ["plain", "damped"]


def test_batch_plots_show_every_run_of_the_batch():
    batch = closed_loop_position_control_batch(HOMEWORK_ARM, lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD,
                                               damping=[0.0, 0.1], max_iterations=200)
    error, speed = drawing.plot_damping_comparison(batch)
    assert [line.get_label() for line in error.lines] == ["pseudo-inverse", r"damped, $\lambda$ = 0.1 m"]
    assert error.lines[1].get_ydata() == pytest.approx(np.maximum(batch.run(1).error_norm, drawing.runs.LOG_FLOOR))
    ax = drawing.plot_posture_runs(HOMEWORK_ARM, batch)
    finals = [line for line in ax.lines if line.get_label().startswith("posture")]
    np.testing.assert_allclose([line.get_xydata()[-1] for line in finals],
                               [HOMEWORK_ARM.joint_positions(theta)[-1, :2] for theta in batch.final_theta])


def test_joint_offset_shows_an_overshoot_that_a_norm_cannot(lesson_robot, closed_run):
    from dqlesson.control import StabilityWarning

    with warnings.catch_warnings():  # eta tau = 2.2, but the 1-DoF robot sees 2.2 |t_d| / l1 = 1.75 < 2: stable
        warnings.simplefilter("error", StabilityWarning)
        run = closed_loop_position_control(lesson_robot, closed_run.theta[0], closed_run.td, eta=2200.0)
    assert run.converged
    ax = drawing.plot_joint_offset(run, Figure().add_subplot(), steps=30)
    offset = run.theta[:30, 0] - run.final_theta[0]
    line, above, below = ax.lines[:3]
    assert line.get_ydata() == pytest.approx(offset)
    assert np.all(above.get_ydata() >= 0) and np.all(below.get_ydata() < 0)
    signs = np.sign(offset[3:])
    assert np.all(signs[1:] == -signs[:-1])  # the joint passes its final value every step
    assert ax.get_yscale() == "symlog" and "overshoot" not in ax.get_title()
    # the norm of the error never changes sign: it cannot show this
    assert np.all(run.error_norm >= 0)


@pytest.mark.parametrize("beyond", [1e-5, 0.1])
def test_the_error_plot_draws_the_floor_when_the_message_says_out_of_reach(beyond):
    """One decision of "out of reach" for the plot and the run's message (steps.out_of_reach): a target
    1e-5 m beyond the 2-link arm's reach is within its tolerance, 0.1 m is not."""
    from dqlesson.control_core import out_of_reach
    td = [0.0, HOMEWORK_ARM.reach + beyond, 0.0]
    run = closed_loop_position_control(HOMEWORK_ARM, [0.3, 1.2], td)
    labels = [line.get_label() for line in drawing.plot_error(run, robot=HOMEWORK_ARM).lines]
    assert ("distance target–workspace" in labels) == out_of_reach(HOMEWORK_ARM, td)[0] == (beyond > 1e-3)
