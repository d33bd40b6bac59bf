"""The lesson's panels driven as a student drives them: move a slider, press Run controller,
look at what the panel shows. Expected values come from the lesson's formulas or from calling
the controllers directly with the same numbers; defaults from dqlesson.lessons.part1."""
import base64
import dataclasses
import io
import math

import numpy as np
import PIL.Image
import pytest

from dqlesson import control, drawing, widgets
from dqlesson.lessons import part1 as lesson
from dqlesson.planar import OneDofPlanarRobot, TwoDofPlanarRobot

HOMEWORK_ARM = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS)


def png(image):
    value = bytes(image.value)
    assert value.startswith(b"\x89PNG")
    return value


def link_end(panel, ax_index=0):
    return panel.views[0].axes[ax_index].lines[0].get_xydata()[-1]


def labelled(ax, label):
    """The one line of ``ax`` labelled ``label``."""
    (line,) = [line for line in ax.lines if line.get_label() == label]
    return line


def descendants(widget):
    """A widget and every widget inside it."""
    yield widget
    for child in getattr(widget, "children", ()):
        yield from descendants(child)


def slider_values(panel, *names):
    return [panel.sliders[name].value for name in names]


def test_fkm_panel_redraws_live(ok, drive):
    panel = ok(widgets.fkm_panel())
    assert panel.sliders["theta1"].value == lesson.FKM_THETA_SLIDER.value
    assert (panel.sliders["theta1"].min, panel.sliders["theta1"].max) == lesson.FKM_THETA_SLIDER.range
    assert panel.run_button is None and panel.play is None
    before = png(panel.output)
    drive(panel, theta1=0.5)
    assert png(panel.output) != before
    assert link_end(panel) == pytest.approx([math.cos(0.5), math.sin(0.5)])
    assert panel.state["position"] == pytest.approx([math.cos(0.5), math.sin(0.5), 0])
    assert "(0.8776, 0.4794, 0.0000)" in panel.message.value
    print(f"fkm: compute {panel.timings['compute'] * 1000:.1f} ms, draw {panel.timings['draw'] * 1000:.1f} ms")


def test_fkm_panel_works_for_two_joints_and_rejects_bad_defaults(drive):
    panel = drive(widgets.fkm_panel(HOMEWORK_ARM, theta=lesson.HOMEWORK_THETA0), theta2=0.0)
    assert link_end(panel) == pytest.approx([sum(lesson.HOMEWORK_LENGTHS), 0.0])
    with pytest.raises(ValueError, match="outside its slider's range"):
        widgets.fkm_panel(theta=lesson.FKM_THETA_SLIDER.high + 1)
    with pytest.raises(ValueError, match="theta must have 2 value"):
        widgets.fkm_panel(HOMEWORK_ARM, theta=0.0)


def test_ikm_panel_both_branches(ok, drive):
    panel = ok(widgets.ikm_panel())
    assert slider_values(panel, "tx", "ty") == [lesson.IKM_TX_SLIDER.value, lesson.IKM_TY_SLIDER.value]
    drive(panel, tx=0.5, ty=-0.5)
    solutions = panel.state["solutions"]
    assert solutions["tx"] == pytest.approx((math.pi / 3, -math.pi / 3))
    assert solutions["ty"] == pytest.approx((-math.pi / 6, math.pi + math.pi / 6))
    # the solid robot of each side ends at the chosen coordinate
    tx_side, ty_side = panel.views[0].axes
    assert labelled(tx_side, "solution").get_xydata()[-1] == pytest.approx([0.5, math.sqrt(0.75)])
    assert labelled(ty_side, "solution").get_xydata()[-1] == pytest.approx([math.sqrt(0.75), -0.5])
    assert labelled(ty_side, "other solution").get_xydata()[-1] == pytest.approx([-math.sqrt(0.75), -0.5])


def test_ikm_panel_beyond_the_reach_says_so(drive):
    panel = drive(widgets.ikm_panel(OneDofPlanarRobot(0.5)), tx=0.8)  # a message, not an error
    assert panel.state["solutions"]["tx"] is None
    assert "no solution" in panel.message.value and "out of reach" in panel.message.value
    assert "nan" not in panel.message.value.lower()
    assert panel.state["solutions"]["ty"] is not None  # the other side still works
    with pytest.raises(TypeError, match="OneDofPlanarRobot"):
        widgets.ikm_panel(HOMEWORK_ARM)


def test_dkm_panel_arrow_is_the_end_effector_velocity(ok, drive):
    panel = ok(widgets.dkm_panel())
    assert slider_values(panel, "theta1", "theta1_dot") == [lesson.DKM_THETA_SLIDER.value, lesson.DKM_THETA_DOT_SLIDER.value]
    drive(panel, theta1=0.3, theta1_dot=-0.7)
    expected = [-math.sin(0.3) * -0.7, math.cos(0.3) * -0.7, 0.0]
    assert panel.state["t_dot"] == pytest.approx(expected)
    (arrow,) = panel.views[0].ax.texts
    start, tip = np.array(arrow.xyann), np.array(arrow.xy)
    assert start == pytest.approx([math.cos(0.3), math.sin(0.3)])
    assert tip - start == pytest.approx(expected[:2])
    assert f"{-math.sin(0.3) * -0.7:.4f}" in panel.message.value


def test_idkm_panel_splits_the_requested_velocity(ok, drive):
    panel = ok(widgets.idkm_panel())
    assert slider_values(panel, "theta1", "vx", "vy", "vz") == [lesson.IDKM_THETA_SLIDER.value,
                                                                 *(s.value for s in lesson.IDKM_VELOCITY_SLIDER)]
    drive(panel, theta1=0.4, vx=0.5, vy=-0.2, vz=0.9)
    v = np.array([0.5, -0.2, 0.9])
    u = np.array([-math.sin(0.4), math.cos(0.4), 0.0])  # the tangent of the circle
    state = panel.state
    assert state["theta_dot"] == pytest.approx([u @ v])
    assert state["realised"] == pytest.approx((u @ v) * u)
    assert state["discarded"] == pytest.approx(v - (u @ v) * u)
    assert state["discarded"][2] == pytest.approx(0.9)  # all of vz is discarded
    requested, realised, discarded = panel.views[0].ax.texts
    legend = [text.get_text() for text in panel.views[0].ax.get_legend().get_texts()]
    assert "⊙ out of, ⊗ into the page" in legend[-1]  # v_z, which no arrow in the plane can show
    (mark,) = [line for line in panel.views[0].ax.get_lines() if "page" in line.get_label()]
    tip = panel.state["position"][:2]
    assert mark.get_visible() and np.ravel(mark.get_data()) == pytest.approx(tip)
    out_size = mark.get_markersize()
    drive(panel, vz=-0.3)                  # into the page, slower: another symbol, a smaller mark
    assert mark.get_marker() == r"$\otimes$" and mark.get_markersize() < out_size
    drive(panel, vz=0.0)
    assert not mark.get_visible()
    assert np.subtract(realised.xy, realised.xyann) == pytest.approx(((u @ v) * u)[:2])
    assert np.array(requested.xy) == pytest.approx(np.array(discarded.xy))  # realised + discarded = v


def test_open_loop_panel_runs_only_on_the_button(ok, lesson_robot, open_run):
    panel = ok(widgets.open_loop_panel())
    assert slider_values(panel, "theta1", "vx", "vy", "vz") == [lesson.OPEN_LOOP_THETA0_SLIDER.value,
                                                                 *(s.value for s in lesson.OPEN_LOOP_TD_DOT_SLIDER)]
    assert (panel.sliders["vx"].min, panel.sliders["vx"].max) == lesson.OPEN_LOOP_TD_DOT_SLIDER[0].range
    first = panel.trajectory
    np.testing.assert_array_equal(first.theta, open_run.theta)
    panel.sliders["theta1"].value = 1.0
    panel.sliders["vx"].value = -2.0
    panel.sliders["vz"].value = 0.0
    assert panel.trajectory is first and "press <b>Run controller</b>" in panel.message.value
    panel.run_button.click()
    ok(panel)
    expected = control.open_loop_velocity_control(lesson_robot, 1.0, [-2.0, lesson.OPEN_LOOP_TD_DOT_SLIDER[1].value, 0.0])
    assert panel.trajectory.theta == pytest.approx(expected.theta)
    for ax, achieved in zip(panel.views[1].axes, expected.t_dot.T):
        assert labelled(ax, "achieved").get_ydata() == pytest.approx(achieved)
    assert f"Ran {expected.iterations} steps" in panel.message.value
    # the animation: at most MAX_FRAMES frames, scrubbing moves the robot
    assert panel.frame.max == len(panel.animation.frames) - 1 == widgets.part1.MAX_FRAMES - 1
    assert panel.frame.value == panel.frame.max
    panel.frame.value = 0
    ok(panel)
    assert link_end(panel) == pytest.approx([math.cos(1.0), math.sin(1.0)])
    print(f"open loop: compute {panel.timings['compute'] * 1000:.1f} ms, draw {panel.timings['draw'] * 1000:.1f} ms, "
          f"frame {panel.timings['frame'] * 1000:.1f} ms")


def test_closed_loop_panel_defaults_and_a_new_target(ok, drive, lesson_robot, closed_run):
    panel = ok(widgets.closed_loop_panel())
    assert slider_values(panel, "theta1", "tx", "ty", "eta") == [
        lesson.CLOSED_LOOP_THETA0_SLIDER.value, *(s.value for s in lesson.CLOSED_LOOP_TD_SLIDER), lesson.CLOSED_LOOP_ETA_SLIDER.value]
    assert (panel.sliders["theta1"].min, panel.sliders["theta1"].max) == pytest.approx(lesson.CLOSED_LOOP_THETA0_SLIDER.range)
    assert (panel.sliders["tx"].min, panel.sliders["tx"].max) == lesson.CLOSED_LOOP_TD_SLIDER[0].range
    np.testing.assert_array_equal(panel.trajectory.theta, closed_run.theta)
    assert panel.state["outcome"].converged and "Stopped after 73 steps" in panel.message.value
    assert "(the stopping rule held), not at the target" in panel.message.value  # (0.16, -0.78) is inside l1
    drive(panel, theta1=-1.0, tx=0.0, ty=1.0, eta=100.0)
    expected = control.closed_loop_position_control(lesson_robot, -1.0, [0.0, 1.0, 0.0], eta=100.0)
    assert panel.trajectory.theta == pytest.approx(expected.theta)
    assert f"Stopped after {expected.iterations} steps" in panel.message.value and "at the target" in panel.message.value
    target = panel.animation.target.get_xydata()
    assert target.tolist() == [[0.0, 1.0]]
    assert labelled(panel.views[1].ax, r"error $\|\tilde{t}\| = \|t - t_d\|$").get_ydata() == pytest.approx(
        expected.error_norm)
    print(f"closed loop: compute {panel.timings['compute'] * 1000:.1f} ms, draw {panel.timings['draw'] * 1000:.1f} ms")


def test_closed_loop_panel_target_outside_the_reach_and_a_run_that_does_not_settle(drive):
    panel = drive(widgets.closed_loop_panel(), tx=2.0, ty=2.0)
    assert panel.trajectory.t[-1][:2] == pytest.approx([math.sqrt(0.5)] * 2, abs=1e-3)
    assert "out of this robot's reach" in panel.message.value
    assert "settled at the nearest reachable point (0.7071, 0.7071)" in panel.message.value
    assert f"distance {math.hypot(2, 2) - 1:.4f} m" in panel.message.value
    drive(panel, eta=lesson.CLOSED_LOOP_ETA_SLIDER.high)  # the joint sees eta*|td|/l1*tau = 2.8 > 2: unstable
    assert not panel.trajectory.converged and panel.trajectory.iterations == lesson.MAX_ITERATIONS
    assert f"Did not settle within {lesson.MAX_ITERATIONS} steps" in panel.message.value
    assert "not at the nearest reachable point" in panel.message.value


def test_closed_loop_panel_shows_warnings_and_exceptions(monkeypatch):
    panel = widgets.closed_loop_panel(tau=0.005, eta=600.0)  # ητ‖t_d‖/l1 = 3 · 0.796 = 2.39 > 2: a StabilityWarning
    assert panel.error is None
    assert "Warning" in panel.message.value and "unstable" in panel.message.value
    shown = panel.trajectory

    def broken(*args, **kwargs):
        raise RuntimeError("the controller broke")

    monkeypatch.setattr(widgets.part1, "closed_loop_position_control", broken)
    panel.run_button.click()  # must not raise, must not vanish
    assert panel.error == "RuntimeError: the controller broke"
    assert "RuntimeError: the controller broke" in panel.message.value
    assert panel.trajectory is shown  # nothing kept from a failed run
    monkeypatch.undo()
    panel.run_button.click()
    assert panel.error is None


def test_closed_loop_panel_for_the_homework_robot(ok):
    panel = ok(widgets.closed_loop_panel(HOMEWORK_ARM, theta0=lesson.HOMEWORK_THETA0, td=lesson.HOMEWORK_TD))
    assert set(panel.sliders) == {"theta1", "theta2", "tx", "ty", "eta"}
    assert panel.sliders["tx"].max == widgets.part1.TARGET_SPAN * sum(lesson.HOMEWORK_LENGTHS)
    run = panel.trajectory
    assert run.converged and "rule held), at the target" in panel.message.value and "reach" not in panel.message.value
    # the arm drawing has two links and ends at the final sample
    assert panel.animation.robot_artist.links.get_xydata()[-1] == pytest.approx(run.t[-1, :2])
    # without a kernel: what the panel shows (the robot at the last sample beside the error plot) and the sliders as text
    bundle = panel._repr_mimebundle_()
    summary = np.asarray(PIL.Image.open(io.BytesIO(base64.b64decode(bundle["image/png"]))).convert("RGB"))
    robot, error = (np.asarray(PIL.Image.open(io.BytesIO(view.png())).convert("RGB")) for view in panel.views)
    row = max(robot.shape[0], error.shape[0])       # each picture centred in the row's height
    assert summary.shape[1] == robot.shape[1] + error.shape[1] and summary.shape[0] > row
    top = (row - robot.shape[0]) // 2
    np.testing.assert_array_equal(summary[top:top + robot.shape[0], :robot.shape[1]], robot)
    top = (row - error.shape[0]) // 2
    np.testing.assert_array_equal(summary[top:top + error.shape[0], robot.shape[1]:], error)
    assert "theta2 = 1.5708 in [-3.14159, 3.14159]" in bundle["text/plain"]


def test_closed_loop_report_in_words(lesson_robot, closed_run):
    converged, where = widgets.closed_loop_report(lesson_robot, closed_run)  # the target is inside the circle
    # one convention for time: the last sample's, as the animation's title gives it
    last = f"{closed_run.time[-1]:.3f} s"
    assert converged.startswith(f"Stopped after {closed_run.iterations} steps (t = 0 … {last}) (the stopping rule "
                                "held), not at the target")
    assert drawing.sample_title(closed_run, -1) == f"t = {last} (sample {closed_run.iterations} of {closed_run.iterations})"
    assert where.startswith("Target (0.1600, -0.7800) m is out of this robot's reach: settled at the nearest")


# ---------------------------------------------------------------------- messages that are so
CENTRE, AWAY = "centre of the circle", "Did not move"


@pytest.mark.parametrize("robot, theta0, td, words", [
    (OneDofPlanarRobot(lesson.L1), lesson.CLOSED_LOOP_THETA0_SLIDER.value, (0.0, 0.0), CENTRE),  # every point is nearest
    (OneDofPlanarRobot(lesson.L1), math.pi, (1.0, 0.0), AWAY),  # the arm points away from the target
    (HOMEWORK_ARM, (0.0, 0.0), (-2.0, 0.0), AWAY),  # stretched, pointing away
    (HOMEWORK_ARM, (0.0, math.pi), (1.0, 0.0), AWAY),  # folded onto itself
], ids=["centre", "1-dof-away", "2-dof-stretched-away", "2-dof-folded"])
def test_a_run_that_never_moves_says_so_and_why(ok, robot, theta0, td, words):
    panel = ok(widgets.closed_loop_panel(robot, theta0=theta0, td=td))
    message, outcome = panel.message.value, panel.state["outcome"]
    assert words in message and not outcome.moved
    assert "Converged" not in message and "settled at the nearest reachable point" not in message
    assert np.abs(panel.trajectory.theta - panel.trajectory.theta[0]).max() <= 1e-12  # indeed
    if words == AWAY:
        assert "J<sup>+</sup>t̃ = 0" in message and "equilibrium" in message and "within reach" in message
    else:  # no "nearest point (1, 0)" while the arm sits elsewhere on the circle
        assert outcome.equidistant and np.allclose(outcome.nearest, outcome.final_t)
        assert "(1.0000, 0.0000)" not in message and "1.0000 m from it" in message


@pytest.mark.parametrize("converged", [True, False], ids=["rule-met-by-accident", "steps-used-up"])
def test_a_run_whose_joint_speeds_blew_up_is_never_called_settled(converged):
    # the plain pseudo-inverse 0.5 m beyond the reach: chaos after the blow-up, so whether the
    # stopping rule ever holds depends on rounding — the report must read right either way
    run = control.closed_loop_position_control(HOMEWORK_ARM, lesson.HOMEWORK_THETA0, (0.0, 2.5, 0.0), max_iterations=300)
    run = dataclasses.replace(run, converged=converged)
    peak = np.linalg.norm(run.theta_dot, axis=1).max()
    message = " ".join(widgets.closed_loop_report(HOMEWORK_ARM, run))
    assert message.startswith(f"The joint speeds blew up (up to {peak:.3g} rad/s, more than 10 times those of the "
                              f"first step)")
    assert "chaotic" in message and "depend on rounding" in message and "damped pseudo-inverse" in message
    assert ("happened to hold after 300 steps" if converged else "did not settle within 300 steps") in message
    assert "Converged" not in message and "settled at" not in message
    assert "out of this robot's reach: where this run ended says nothing about the nearest reachable point " \
           "(0.0000, 2.0000) m" in message


def test_a_start_on_the_target_is_a_clean_result(ok):
    theta = 0.5
    panel = ok(widgets.closed_loop_panel(theta0=theta, td=(math.cos(theta), math.sin(theta))))
    message = panel.message.value
    assert message.startswith("Started on the target") and "Warning" not in message
    assert "started on the target" in panel.views[1].ax.texts[0].get_text()


def test_the_idkm_message_calls_vz_perpendicular_whatever_its_sign(drive):
    for vz in (-0.71, 0.5):
        panel = drive(widgets.idkm_panel(), vz=vz)
        assert f"v<sub>z</sub> = {vz:g} m/s is perpendicular to the plane" in panel.message.value


def test_the_static_picture_carries_the_readouts(ok):
    panel = ok(widgets.dkm_panel())
    static = PIL.Image.open(io.BytesIO(panel.static_png()))
    figure = PIL.Image.open(io.BytesIO(panel.views[0].png()))
    assert static.width == figure.width and static.height > figure.height  # the message under the figure
    assert "ṫ = J_t θ̇ = " in panel.summary() and "<sub>" not in panel.summary()


@pytest.mark.parametrize("make, name", [
    (widgets.fkm_panel, "theta1"), (widgets.ikm_panel, "tx"), (widgets.dkm_panel, "theta1_dot"),
    (widgets.idkm_panel, "vz"), (widgets.open_loop_panel, "vx"), (widgets.closed_loop_panel, "eta"),
])
def test_nan_from_code_is_refused_like_any_bad_value(ok, make, name):
    panel = ok(make())
    shown, images = panel.trajectory, [bytes(image.value) for image in panel.images]
    panel.sliders[name].value = float("nan")
    if panel.run_button is not None:
        panel.run_button.click()
    assert panel.error.startswith("ValueError") and "nan" in panel.error and "finite" in panel.error
    assert "Error" in panel.message.value and "nan, nan" not in panel.message.value
    assert panel.trajectory is shown and [bytes(image.value) for image in panel.images] == images


def test_after_a_failed_run_scrubbing_keeps_the_error_and_its_message(ok, monkeypatch):
    panel = ok(widgets.closed_loop_panel())

    def broken(*args, **kwargs):
        raise RuntimeError("the controller broke")

    monkeypatch.setattr(widgets.part1, "closed_loop_position_control", broken)
    panel.sliders["eta"].value = 300.0
    panel.run_button.click()
    assert panel.error == "RuntimeError: the controller broke" and "Error" in panel.message.value
    panel.frame.value = 0  # scrub the last good run
    assert panel.error == "RuntimeError: the controller broke" and "Error" in panel.message.value
    panel.sliders["eta"].value = 400.0  # the stale note keeps the error in view
    assert panel.error is not None and "Error" in panel.message.value and "press <b>Run controller</b>" in panel.message.value
    monkeypatch.undo()
    panel.run_button.click()
    ok(panel)


def test_an_interrupted_run_leaves_figures_and_trajectory_on_the_last_good_run(ok, monkeypatch):
    panel = ok(widgets.closed_loop_panel())
    shown, images = panel.trajectory, [bytes(image.value) for image in panel.images]
    plot_error = drawing.plot_error

    def interrupted(*args, **kwargs):
        plot_error(*args, **kwargs)  # the new run is half drawn ...
        raise KeyboardInterrupt  # ... when the student presses stop

    monkeypatch.setattr(widgets.part1.drawing, "plot_error", interrupted)
    panel.sliders["eta"].value = 500.0
    panel.run_button.click()
    assert panel.error.startswith("KeyboardInterrupt") and "last complete run" in panel.message.value
    assert panel.trajectory is shown and [bytes(image.value) for image in panel.images] == images
    # the figures point at the run the images show: scrubbing shows that run, not the interrupted one
    assert panel.animation.trajectory is shown
    monkeypatch.undo()
    panel.frame.value = 0
    assert link_end(panel) == pytest.approx([math.cos(shown.theta[0, 0]), math.sin(shown.theta[0, 0])])


@pytest.mark.parametrize("settings", [dict(tau=-1.0), dict(threshold=0.0), dict(max_iterations=0),
                                      dict(robot=OneDofPlanarRobot(1e308))], ids=["tau", "threshold", "max-it", "huge"])
def test_a_panel_always_displays_its_controls_and_its_error(settings):
    panel = widgets.closed_loop_panel(**settings)
    assert panel.error is not None and "Error" in panel.message.value
    bundle = panel._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle and panel.summary() == bundle["text/plain"]
    assert "Error" in bundle["text/plain"] and base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")
    assert panel.run_button in list(descendants(panel.widget)) and panel.message in panel.widget.children


# ---------------------------------------------------------------------- a student's robot
class NoReach:
    """A robot as a student may write it: fkm and Jacobian, no reach or nearest_reachable_point."""

    dof = 2

    def __init__(self):
        self.robot = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS)

    def fkm(self, theta):
        return self.robot.fkm(theta)

    def translation_jacobian(self, theta):
        return self.robot.translation_jacobian(theta)

    def joint_positions(self, theta):
        return self.robot.joint_positions(theta)


class Exits(TwoDofPlanarRobot):
    """A student's robot whose fkm ends the program (exit() left in a method)."""

    def fkm(self, theta):
        raise SystemExit("bye")


def test_a_student_robot_without_reach_gets_the_panel_to_say_what_is_missing():
    panel = widgets.closed_loop_panel(NoReach())  # returns a panel, raises nothing
    assert panel.error.startswith("TypeError: NoReach has no reach") and "nearest_reachable_point" in panel.error
    assert "Subclass" in panel.message.value and panel.trajectory is None


def test_a_student_robot_raising_system_exit_is_shown_in_the_panel():
    panel = widgets.closed_loop_panel(Exits(*lesson.HOMEWORK_LENGTHS), theta0=lesson.HOMEWORK_THETA0,
                                      td=lesson.HOMEWORK_TD)
    assert panel.error is not None and "SystemExit" in panel.error and "bye" in panel.error
    panel.run_button.click()  # again: still shown, nothing escapes
    assert "SystemExit" in panel.message.value


def test_a_run_too_slow_to_settle_is_not_blamed_on_eta_or_the_target(ok):
    panel = ok(widgets.closed_loop_panel(tau=1e-4, max_iterations=200, eta=10.0))  # ητ = 0.001
    text = panel.message.value
    assert "still approaching" in text and "a larger η" in text and "smaller η" not in text


# ---------------------------------------------------------------------- where the frame is
def test_scrubbing_marks_the_frame_on_the_time_plots_and_the_label_counts_frames(ok):
    panel = ok(widgets.closed_loop_panel())
    run, (cursor,) = panel.trajectory, [line for view, line in panel.animation.cursors]
    frames = panel.animation.frames
    assert panel.frame.readout is False  # the label says which frame: no second count beside it
    before = bytes(panel.images[1].value)
    panel.frame.value = 10
    ok(panel)
    k = frames[10]
    assert cursor.get_xdata()[0] == pytest.approx(run.time[k])
    assert bytes(panel.images[1].value) != before  # the error plot was redrawn with its cursor
    assert panel.frame_label.value == f"frame 11 of {len(frames)}: {drawing.sample_title(run, k)}"
    open_loop = ok(widgets.open_loop_panel())
    open_loop.frame.value = 0
    assert [line.get_xdata()[0] for _, line in open_loop.animation.cursors] == [0.0, 0.0, 0.0]
    assert open_loop.frame_label.value.startswith(f"frame 1 of {len(open_loop.animation.frames)}: t = 0.000 s")


@pytest.mark.parametrize("make", ["dkm_panel", "idkm_panel", "open_loop_panel"])
def test_robot_legends_sit_below_the_robot_never_over_its_arrows(ok, make):
    panel = ok(getattr(widgets, make)())
    ax = panel.views[0].ax
    renderer = panel.figure.canvas.get_renderer()
    legend, axes_box = ax.get_legend().get_window_extent(renderer), ax.get_window_extent(renderer)
    assert legend.y1 <= axes_box.y0 + 1  # wherever the arm points, the legend is outside the plot


def test_no_raw_numpy_warning_reaches_the_message(drive):
    """Notebook 01's run at η = 1000 towards (2, 2): ητ|t_d|/l1 = 2.8 > 2, the joint speeds overflow."""
    panel = drive(widgets.closed_loop_panel(), tx=2.0, ty=2.0, eta=1000.0)
    assert "encountered" not in panel.message.value and "overflow" not in panel.message.value
    assert "Did not settle" in panel.message.value or "blew up" in panel.message.value


def test_readouts_print_numbers_not_numpy(drive):
    dkm = drive(widgets.dkm_panel(), theta1=0.0)
    assert "J<sub>t</sub>(θ) = (0.0000, 1.0000, 0.0000)<sup>T</sup> m/rad" in dkm.message.value
    assert "[[" not in dkm.message.value
    ikm = drive(widgets.ikm_panel(), tx=1.0, ty=0.0)  # at the reach by x both solutions are θ1 = 0
    assert "θ1 = arccos(tx / l1) = 0.0000 rad" in ikm.message.value and "-0.0000" not in ikm.message.value
    assert "the two solutions coincide here" in ikm.message.value
    redundancy = drive(widgets.redundancy_panel())
    assert "reference (0." in redundancy.message.value and "yours (" in redundancy.message.value
    assert "[" not in redundancy.message.value
