"""Part 3's panels driven as a student drives them: move a slider, pick a start, press Run
controller, scrub the frames; the numbers they show against the dqrobotics wheel."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from dqlesson.lessons import part3
from dqlesson.drawing import singular
from dqlesson.widgets import part3 as panels

dqrobotics = pytest.importorskip("dqrobotics")
from dqrobotics.robot_control import ControlObjective, DQ_PseudoinverseController  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH  # noqa: E402

WHEEL = DQ_SerialManipulatorDH(np.array([[0.0] * 7, [0.0] * 7, [1.0] * 7, [0.0] * 7, [0.0] * 7]))


def wheel_run(theta, lam, steps=101):
    """The lesson's loop with DQ Robotics itself: (max ‖u‖, final ‖e‖, u(0))."""
    c = DQ_PseudoinverseController(WHEEL)
    c.set_control_objective(ControlObjective.Translation)
    c.set_gain(10.0)
    c.set_damping(lam)
    q, norms, errors, first = np.full(7, theta), [], [], None
    for _ in range(steps):
        u = c.compute_setpoint_control_signal(q, dqrobotics.vec4(7 * dqrobotics.j_))
        first = u if first is None else first
        norms.append(np.linalg.norm(u))
        errors.append(np.linalg.norm(c.get_last_error_signal()))
        q = q + 0.01 * u
    return max(norms), errors[-1], first


@pytest.fixture
def posture():
    panel = panels.posture_panel()
    yield panel
    panel.close()


@pytest.fixture(scope="module")
def damping():
    panel = panels.damping_panel()
    yield panel
    panel.close()


@pytest.mark.parametrize("theta, signed, magnitude", [(math.pi / 2, 15, 25), (1e-5, 3.82e5, None), (1e-9, 3.82e9, None)])
def test_posture_slider_shows_the_lessons_one_step(posture, theta, signed, magnitude):
    posture.sliders["theta"].value = theta
    assert posture.error is None
    q = np.full(7, theta)
    c = DQ_PseudoinverseController(WHEEL)
    c.set_control_objective(ControlObjective.Translation)
    c.set_gain(10.0)
    c.set_damping(0.0)
    u = c.compute_setpoint_control_signal(q, dqrobotics.vec4(7 * dqrobotics.j_))
    assert posture.state["max_u"] == pytest.approx(u.max(), rel=1e-6)
    assert posture.state["max_abs_u"] == pytest.approx(np.abs(u).max(), rel=1e-6)
    assert posture.state["max_u"] == pytest.approx(signed, rel=3e-3)
    if magnitude is not None:
        assert posture.state["max_abs_u"] == pytest.approx(magnitude, rel=1e-9)
    assert f"max|u| = {np.abs(u).max():.3g} rad/s" in posture.message.value
    assert "largest signed entry" in posture.message.value


def test_posture_slider_shows_sigma_and_rank(posture):
    posture.sliders["theta"].value = 1e-6
    sigma = posture.state["sigma"]
    assert sigma[0] == pytest.approx(math.sqrt(140), rel=1e-6)
    assert sigma[1] == pytest.approx(math.sqrt(1785) / 5 * 1e-6, rel=1e-4)        # σ₂ ≈ 8.45 θ
    assert posture.state["rank"] == 2 and "σ₂/θ = 8.45" in posture.message.value
    dots = [line for line in posture.views[1].ax.lines if line.get_label() == "chosen θ"][0]
    assert dots.get_xdata()[0] == pytest.approx(1e-6) and dots.get_ydata()[1] == pytest.approx(sigma[1])
    posture.sliders["theta"].value = math.pi / 2
    assert posture.state["rank"] == 2 and posture.state["sigma"][1] == pytest.approx(1.41, abs=0.01)
    # at the end of the θ range (the slider's default, π/2) the dots sit on the right spine: drawn whole
    assert dots.get_xdata()[0] == pytest.approx(posture.views[1].ax.get_xlim()[1]) and not dots.get_clip_on()


def test_damping_panel_reproduces_the_lessons_runs(damping):
    assert damping.sliders["damping"].value == 1.0 and damping.sliders["start"].value == 0.0
    peak, final, _ = wheel_run(0.0, 1.0)
    run = damping.trajectory.run
    assert run.control_norm.max() == pytest.approx(peak, rel=1e-6) and round(peak) == 22
    assert run.error_norm[-1] == pytest.approx(final, rel=1e-6) and round(final, 2) == 0.09
    assert "λ = 1: max‖u‖ = 22 rad/s" in damping.message.value
    assert "λ = 0 (plain J<sup>+</sup>): max‖u‖ = 440 rad/s (at t = 0.01 s)" in damping.message.value
    assert damping.frame.max == 100 and damping.frame_label.value == "frame 101 of 101: t = 1.000 s (sample 101 of 101)"


def test_damping_panel_run_controller_with_a_new_damping_and_start(damping):
    before = damping.images[1].value
    damping.sliders["damping"].value = 0.1
    damping.sliders["start"].value = part3.CONDITIONS["regular"]
    assert "press <b>Run controller</b>" in damping.message.value
    assert damping.trajectory.run.damping == 1.0                 # nothing ran yet
    damping.run_button.click()
    assert damping.error is None
    peak, final, _ = wheel_run(math.pi / 12, 0.1)
    assert damping.trajectory.run.control_norm.max() == pytest.approx(peak, rel=1e-6)
    assert damping.trajectory.run.error_norm[-1] == pytest.approx(final, rel=1e-6)
    assert damping.images[1].value != before
    axes = damping.views[1].axes
    runs = [[line for line in ax.get_lines() if line.get_label() != "_frame"] for ax in axes]   # not the time cursor
    assert len(runs[0]) == len(runs[1]) == 2
    damping.frame.value = 3
    assert damping.frame_label.value == "frame 4 of 101: t = 0.030 s (sample 4 of 101)"
    np.testing.assert_allclose(damping.animation.robot_artist.positions,
                               [np.zeros(3)] + [np.array(dqrobotics.translation(WHEEL.fkm(damping.trajectory.theta[3], i)).vec3())
                                                for i in range(7)], atol=1e-12)
    damping.sliders["damping"].value = 1.0
    damping.sliders["start"].value = 0.0
    damping.run_button.click()


def test_damping_panel_shows_bad_input_in_the_panel(damping):
    damping.sliders["damping"].value = 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        damping.sliders["damping"].value = float("nan")         # set from code: the slider keeps a NaN
        damping.run_button.click()
    assert damping.error is not None and "damping λ" in damping.error
    assert "Error" in damping.message.value and damping.trajectory.run.damping == 1.0
    damping.sliders["damping"].value = 1.0
    damping.run_button.click()
    assert damping.error is None


def test_condition_choice_refuses_an_unknown_start():
    with pytest.raises(ValueError, match="start = 0.5"):
        panels.condition_choice(0.5)
    choice = panels.condition_choice(math.pi / 12)
    assert (choice.min, choice.max) == (0.0, pytest.approx(math.pi / 12))
    choice.close()


def test_plot_u_panel_percentage(damping):
    panel = panels.plot_u_panel()
    try:
        _, _, first = wheel_run(0.0, 0.0, steps=1)
        assert panel.state["samples"] == 10 and "10 samples (t = 0 … 0.09 s)" in panel.message.value
        np.testing.assert_allclose(panel.state["run"].u[0], first, atol=1e-12)
        ax = panel.views[0].ax
        assert len(ax.get_lines()) == 7 and all(len(line.get_xdata()) == 10 for line in ax.get_lines())
        panel.sliders["percentage"].value = 50
        assert panel.state["samples"] == 50 and all(len(line.get_xdata()) == 50 for line in ax.get_lines())
        panel.sliders["damping"].value = 1.0
        assert np.abs(panel.state["run"].u[:50]).max() < 22
        assert panel.error is None
    finally:
        panel.close()


def test_plots_return_what_they_drew():
    import matplotlib.pyplot as plt

    time = np.arange(5) * 0.01
    axes = singular.plot_norms(time, np.ones((3, 5)), 2 * np.ones((3, 5)), labels=["a", "b", "c"], title="t")
    assert len(axes) == 2 and [len(ax.get_lines()) for ax in axes] == [3, 3]
    assert axes[0].get_yscale() == "log" and axes[1].get_legend() is not None
    ax = singular.plot_u(time, np.arange(35.0).reshape(5, 7), percentage=40)
    assert len(ax.get_lines()) == 7 and len(ax.get_lines()[0].get_xdata()) == 2
    ax = singular.plot_singular_values(np.array([1e-3, 1.0]), np.array([[11.8, 1e-2], [2.4, 1.4]]), mark=(1.0, 2.4, 1.4))
    assert len(ax.get_lines()) == 3
    with pytest.raises(ValueError, match="percentage = 0"):
        singular.plot_u(time, np.arange(35.0).reshape(5, 7), percentage=0)
    plt.close("all")


def test_memory_is_bounded_over_runs_and_re_executions(damping, monkeypatch):
    import gc
    import tracemalloc

    from ipywidgets.widgets.widget import _instances

    from dqlesson.widgets import panel as panel_module

    def click_all():
        for lam in (0.1, 1.0):
            damping.sliders["damping"].value = lam
            damping.run_button.click()

    click_all()                                   # warm-up: the backgrounds the panel keeps
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for _ in range(2):
            click_all()
        gc.collect()
        grown = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert grown < 2 * 0.5 * 2 ** 20, f"{grown / 2 ** 20:.2f} MiB after 4 runs"
    executions = iter(range(10 ** 9))
    monkeypatch.setattr(panel_module._compat, "current_cell", lambda: ("cell-5", f"request-{next(executions)}"))
    first = panels.posture_panel()
    widgets_after_first = len(_instances)
    second = panels.posture_panel()              # the cell executed again
    assert first.closed and not second.closed and len(_instances) <= widgets_after_first
    second.close()


def test_the_norm_plots_mark_the_frame_shown():
    panel = panels.damping_panel()
    try:
        panel.frame.value = 20
        cursors = [line for _, line in panel.animation.cursors]
        assert len(cursors) == 2 and all(line.get_xdata()[0] == pytest.approx(0.20) for line in cursors)
    finally:
        panel.close()
