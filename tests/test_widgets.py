"""Every panel driven as a student drives it: move a slider, press Run controller, look at
what the panel shows. Expected values come from the lesson's formulas or from calling the
controllers directly with the same numbers."""
import base64
import math
import time

import numpy as np
import pytest

from dqlesson import control, widgets
from dqlesson.robots import OneDofPlanarRobot, TwoDofPlanarRobot


def ok(panel):
    """The panel shows no error (a swallowed or displayed exception fails the test)."""
    assert panel.error is None, panel.error
    assert "Error" not in panel.message.value, panel.message.value
    return panel


def png(image):
    value = bytes(image.value)
    assert value.startswith(b"\x89PNG")
    return value


def link_end(panel, ax_index=0):
    return panel.views[0].axes[ax_index].lines[0].get_xydata()[-1]


def test_fkm_panel_redraws_live():
    panel = ok(widgets.fkm_panel())
    assert panel.sliders["theta1"].value == -2.28
    assert (panel.sliders["theta1"].min, panel.sliders["theta1"].max) == (-8, 8)
    assert panel.run_button is None
    before = png(panel.output)
    panel.sliders["theta1"].value = 0.5
    ok(panel)
    assert png(panel.output) != before
    assert link_end(panel) == pytest.approx([math.cos(0.5), math.sin(0.5)])
    assert "(0.8776, 0.4794, 0.0000)" in panel.message.value
    print(f"fkm redraw: {panel.timings['redraw'] * 1000:.0f} ms")


def test_fkm_panel_works_for_two_joints_and_rejects_bad_defaults():
    panel = ok(widgets.fkm_panel(TwoDofPlanarRobot(1.0, 1.0), theta=(0.0, math.pi / 2)))
    panel.sliders["theta2"].value = 0.0
    assert link_end(panel) == pytest.approx([2.0, 0.0])
    with pytest.raises(ValueError, match="outside its slider's range"):
        widgets.fkm_panel(theta=9.0)


def test_ikm_panel_both_branches():
    panel = ok(widgets.ikm_panel())
    assert (panel.sliders["tx"].value, panel.sliders["ty"].value) == (0.02, -0.16)
    panel.sliders["tx"].value = 0.5
    panel.sliders["ty"].value = -0.5
    ok(panel)
    assert panel.solutions["tx"] == pytest.approx((math.pi / 3, -math.pi / 3))
    assert panel.solutions["ty"] == pytest.approx((-math.pi / 6, math.pi + math.pi / 6))
    # the solid robot of each side ends at the chosen coordinate
    tx_side, ty_side = panel.views[0].axes
    assert tx_side.lines[-3].get_xydata()[-1] == pytest.approx([0.5, math.sqrt(0.75)])
    assert ty_side.lines[-3].get_xydata()[-1] == pytest.approx([math.sqrt(0.75), -0.5])


def test_ikm_panel_beyond_the_reach_says_so():
    panel = ok(widgets.ikm_panel(OneDofPlanarRobot(0.5)))
    panel.sliders["tx"].value = 0.8
    ok(panel)  # a message, not an error
    assert panel.solutions["tx"] is None
    assert "no solution" in panel.message.value and "out of reach" in panel.message.value
    assert "nan" not in panel.message.value.lower()
    assert panel.solutions["ty"] is not None  # the other side still works


def test_dkm_panel_arrow_is_the_end_effector_velocity():
    panel = ok(widgets.dkm_panel())
    assert (panel.sliders["theta1"].value, panel.sliders["theta1_dot"].value) == (-3.15, 0.36)
    panel.sliders["theta1"].value = 0.3
    panel.sliders["theta1_dot"].value = -0.7
    ok(panel)
    expected = [-math.sin(0.3) * -0.7, math.cos(0.3) * -0.7, 0.0]
    assert panel.t_dot == pytest.approx(expected)
    start, tip = np.array(panel.arrow.xyann), np.array(panel.arrow.xy)
    assert start == pytest.approx([math.cos(0.3), math.sin(0.3)])
    assert tip - start == pytest.approx(expected[:2])
    assert f"{-math.sin(0.3) * -0.7:.4f}" in panel.message.value


def test_idkm_panel_splits_the_requested_velocity():
    panel = ok(widgets.idkm_panel())
    assert [panel.sliders[n].value for n in ("theta1", "vx", "vy", "vz")] == [-1.06, -0.19, 0.74, -0.71]
    panel.sliders["theta1"].value = 0.4
    for name, value in zip(("vx", "vy", "vz"), (0.5, -0.2, 0.9)):
        panel.sliders[name].value = value
    ok(panel)
    v = np.array([0.5, -0.2, 0.9])
    u = np.array([-math.sin(0.4), math.cos(0.4), 0.0])  # the tangent of the circle
    assert panel.theta_dot == pytest.approx([u @ v])
    assert panel.realised == pytest.approx((u @ v) * u)
    assert panel.discarded == pytest.approx(v - (u @ v) * u)
    assert panel.discarded[2] == pytest.approx(0.9)  # all of vz is discarded
    realised = panel.arrows["realised"]
    assert np.array(realised.xy) - np.array(realised.xyann) == pytest.approx(((u @ v) * u)[:2])
    requested = panel.arrows["requested"]
    assert np.array(requested.xy) == pytest.approx(np.array(panel.arrows["discarded"].xy))


def test_open_loop_panel_runs_only_on_the_button():
    panel = ok(widgets.open_loop_panel())
    defaults = [panel.sliders[n].value for n in ("theta1", "vx", "vy", "vz")]
    assert defaults == [-3.58, 3.29, 3.7, 3.5]
    assert (panel.sliders["vx"].min, panel.sliders["vx"].max) == (-5, 5)
    first = panel.trajectory
    assert first.iterations == 251
    panel.sliders["theta1"].value = 1.0
    panel.sliders["vx"].value = -2.0
    panel.sliders["vz"].value = 0.0
    assert panel.trajectory is first and "press <b>Run controller</b>" in panel.message.value
    panel.run_button.click()
    ok(panel)
    expected = control.open_loop_velocity_control(OneDofPlanarRobot(1.0), 1.0, [-2.0, 3.7, 0.0])
    assert panel.trajectory.theta == pytest.approx(expected.theta)
    assert panel.trajectory.t_dot == pytest.approx(expected.t_dot)
    velocity_axes = panel.views[1].axes
    for i, ax in enumerate(velocity_axes):
        assert ax.lines[1].get_ydata() == pytest.approx(expected.t_dot[:, i])
        assert ax.get_ylim() == (-5.0, 5.0)
    assert "Ran 251 steps" in panel.message.value
    # the animation: at most 100 frames, scrubbing moves the robot
    assert panel.frame.max == len(panel.animation.frames) - 1 <= 99
    assert panel.frame.value == panel.frame.max
    panel.frame.value = 0
    ok(panel)
    assert link_end(panel) == pytest.approx([math.cos(1.0), math.sin(1.0)])
    print(f"open loop: run {panel.timings['run'] * 1000:.0f} ms, run+draw "
          f"{panel.timings['run_and_draw'] * 1000:.0f} ms, frame {panel.timings['frame'] * 1000:.0f} ms")


def test_closed_loop_panel_defaults_and_a_new_target():
    panel = ok(widgets.closed_loop_panel())
    values = [panel.sliders[n].value for n in ("theta1", "tx", "ty", "eta")]
    assert values == [1.38841, 0.16, -0.78, 200.0]
    assert panel.sliders["theta1"].min == pytest.approx(-math.pi)
    assert (panel.sliders["tx"].min, panel.sliders["tx"].max) == (-2, 2)
    assert panel.trajectory.converged and "Converged in" in panel.message.value
    panel.sliders["theta1"].value = -1.0
    panel.sliders["tx"].value = 0.0
    panel.sliders["ty"].value = 1.0
    panel.sliders["eta"].value = 100.0
    panel.run_button.click()
    ok(panel)
    expected = control.closed_loop_position_control(OneDofPlanarRobot(1.0), -1.0, [0.0, 1.0, 0.0], eta=100.0)
    assert panel.trajectory.theta == pytest.approx(expected.theta)
    assert panel.trajectory.t[-1] == pytest.approx([0.0, 1.0, 0.0], abs=1e-3)
    assert f"Converged in {expected.iterations} steps" in panel.message.value
    target = panel.animation.view.ax.lines
    assert any(line.get_label() == "target" and list(line.get_xydata()[0]) == [0.0, 1.0] for line in target)
    error_line = panel.views[1].ax.lines[0]
    assert error_line.get_ydata() == pytest.approx(expected.error_norm)
    print(f"closed loop: run+draw {panel.timings['run_and_draw'] * 1000:.0f} ms")


def test_closed_loop_panel_target_outside_the_reach():
    panel = ok(widgets.closed_loop_panel())
    panel.sliders["tx"].value = 2.0
    panel.sliders["ty"].value = 2.0
    panel.run_button.click()
    ok(panel)
    assert panel.trajectory.t[-1][:2] == pytest.approx([math.sqrt(0.5)] * 2, abs=1e-3)
    assert "out of this robot's reach" in panel.message.value
    assert "settled at the nearest reachable point (0.7071, 0.7071)" in panel.message.value
    assert f"distance {math.hypot(2, 2) - 1:.4f} m" in panel.message.value


def test_closed_loop_panel_reports_a_run_that_does_not_settle():
    panel = ok(widgets.closed_loop_panel())
    panel.sliders["tx"].value = 2.0
    panel.sliders["ty"].value = 2.0
    panel.sliders["eta"].value = 1000.0  # the joint sees eta*|td|/l1*tau = 2.8 > 2: unstable
    start = time.perf_counter()
    panel.run_button.click()
    print(f"10 000 steps run+draw: {(time.perf_counter() - start) * 1000:.0f} ms")
    ok(panel)
    assert not panel.trajectory.converged and panel.trajectory.iterations == 10_000
    assert "Did not settle within 10000 steps" in panel.message.value
    assert "not at the nearest reachable point" in panel.message.value


def test_closed_loop_panel_shows_warnings_and_exceptions(monkeypatch):
    panel = widgets.closed_loop_panel(tau=0.005, eta=500.0)  # eta*tau = 2.5: a StabilityWarning
    assert panel.error is None
    assert "Warning" in panel.message.value and "unstable" in panel.message.value

    def broken(*args, **kwargs):
        raise RuntimeError("the controller broke")

    monkeypatch.setattr(widgets, "closed_loop_position_control", broken)
    panel.run_button.click()  # must not raise, must not vanish
    assert panel.error == "RuntimeError: the controller broke"
    assert "RuntimeError: the controller broke" in panel.message.value
    monkeypatch.undo()
    panel.run_button.click()
    assert panel.error is None


def test_closed_loop_panel_for_the_homework_robot():
    panel = ok(widgets.closed_loop_panel(TwoDofPlanarRobot(1, 1), theta0=(0, math.pi / 2), td=(0, 2)))
    assert set(panel.sliders) == {"theta1", "theta2", "tx", "ty", "eta"}
    assert panel.sliders["theta2"].value == pytest.approx(math.pi / 2)
    assert panel.sliders["tx"].max == 3.0  # 1.5 times the reach
    run = panel.trajectory
    expected = control.closed_loop_position_control(TwoDofPlanarRobot(1, 1), (0, math.pi / 2), [0, 2, 0])
    assert run.theta == pytest.approx(expected.theta)
    assert run.converged and run.t[-1] == pytest.approx([0, 2, 0], abs=1e-3)
    assert "Converged in" in panel.message.value and "reach" not in panel.message.value
    # the arm drawing has two links and ends at the final sample
    assert panel.views[0].ax.lines[1].get_xydata()[-1] == pytest.approx(run.t[-1, :2])
    panel.sliders["theta1"].value = 0.5
    panel.sliders["tx"].value = 2.5  # beyond the reach 2
    panel.sliders["ty"].value = 0.0
    panel.run_button.click()
    ok(panel)
    assert "out of this robot's reach" in panel.message.value


def test_panels_show_a_static_figure_and_plain_text_without_a_kernel():
    for panel in (widgets.fkm_panel(), widgets.closed_loop_panel()):
        bundle = panel._repr_mimebundle_()
        assert "application/vnd.jupyter.widget-view+json" in bundle
        assert base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")
        assert "0x" not in bundle["text/plain"] and panel.title in bundle["text/plain"]
