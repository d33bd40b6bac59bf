"""Part 3's lesson (notebook 05a) in a real browser, as a student uses it: JupyterLab (run all,
drag the posture, pick a damping and a start, press Run controller, scrub the frames) and Voilà
(the notebook as an app). Screenshots land in the test's tmp_path."""

from __future__ import annotations

import math

from browser_harness import (
    assert_no_error_outputs,
    click_button,
    click_to_image_ms,
    img_bytes,
    open_voila,
    run_lab_notebook,
    screenshot,
    set_slider,
    slider_to_image_ms,
    wait_for_img,
    wait_for_img_change,
)

LESSON = "notebooks/05a_singularities.ipynb"
START_REGULAR = "θᵢ(0) = π/12"


def assert_shows_a_true_picture(img, panel, view=0):
    """The picture the page shows at `img` is the one a panel built anew in this process draws for
    the same settings (up to a few antialiased pixels), and that picture passes the kernel-side
    checks of tests/test_widgets_pictures.py: every legend entry has its curve's colour, the
    y-limits hold the data shown and no more. `panel` is closed."""
    from dqlesson.widgets import part3  # noqa: F401  (the panels' module, imported as in the kernel)

    from ..test_widgets_pictures import STRAY_PIXELS, changed_pixels, picture_problems

    try:
        assert panel.error is None, panel.error
        changed = changed_pixels(img_bytes(img), panel.images[view].value)
        assert changed <= STRAY_PIXELS, f"the page's picture differs from one drawn anew in {changed} pixels"
        assert not picture_problems(panel)
    finally:
        panel.close()


def test_lab_part3_posture_damping_and_frames(lab_server, page, tmp_path):
    run_lab_notebook(page, lab_server, LESSON, tmp_path, timeout=180)

    # (a) the posture slider (log): the arm, σ plot and message follow it
    posture = page.locator(".dq-posture-panel")
    sigma_img = posture.locator(".widget-image").nth(1)
    wait_for_img(sigma_img)
    ms = slider_to_image_ms(posture, "θ [rad]", 1e-5, sigma_img)
    print(f"\nLab: posture slider → new σ plot in {ms:.0f} ms")
    posture.get_by_text("σ₂/θ = 8.45", exact=False).wait_for()
    posture.get_by_text("max|u| = 4.8e+05 rad/s", exact=False).wait_for()
    screenshot(page, tmp_path, "lab-1-posture", show=posture)

    # (b) the damping panel: new settings wait for Run controller; then the run from π/12
    damping = page.locator(".dq-damping-panel")
    arm_img, norms_img = damping.locator(".widget-image").nth(0), damping.locator(".widget-image").nth(1)
    norms_before = wait_for_img(norms_img)
    wait_for_img(arm_img)
    set_slider(damping, "damping λ", 0.1)
    damping.get_by_role("button", name=START_REGULAR, exact=True).click()
    damping.get_by_text("press Run controller", exact=False).wait_for()
    assert norms_img.get_attribute("src") == norms_before
    ms = click_to_image_ms(damping, "Run controller", norms_img)
    print(f"Lab: damping Run controller → new norm plots in {ms:.0f} ms")
    damping.get_by_text("λ = 0.1: max‖u‖ = 5.03 rad/s", exact=False).wait_for()
    arm_before = wait_for_img(arm_img)
    damping.locator(".widget-play button").nth(1).click()      # ■: back to the first frame
    wait_for_img_change(arm_img, arm_before)
    damping.get_by_text("frame 1 of 101: t = 0.000 s (sample 1 of 101)", exact=False).wait_for()
    screenshot(page, tmp_path, "lab-2-damping-run", show=damping)

    # (c) plot_u: the percentage slider redraws live
    plot_u = page.locator(".dq-plot-u-panel")
    img = plot_u.locator(".widget-image")
    wait_for_img(img)
    slider_to_image_ms(plot_u, "shown [%]", 50, img)
    plot_u.get_by_text("50 samples", exact=False).wait_for()
    from dqlesson.widgets.part3 import plot_u_panel

    assert_shows_a_true_picture(img, plot_u_panel(50))

    # (d) the case: a new damping, then a new start; after each the page's picture is the
    # true one (legend colours = curve colours, limits from the data shown)
    before = wait_for_img(img)
    set_slider(plot_u, "damping λ", 1.0)
    before = wait_for_img_change(img, before)
    assert_shows_a_true_picture(img, plot_u_panel(50, damping=1.0))
    plot_u.get_by_role("button", name=START_REGULAR, exact=True).click()
    wait_for_img_change(img, before)
    assert_shows_a_true_picture(img, plot_u_panel(50, damping=1.0, start=math.pi / 12))
    screenshot(page, tmp_path, "lab-3-plot-u", show=plot_u)
    assert_no_error_outputs(page)


def test_voila_part3_app(voila_server, page, tmp_path):
    open_voila(page, voila_server(LESSON))
    damping = page.locator(".dq-damping-panel")
    norms_img = damping.locator(".widget-image").nth(1)
    before = wait_for_img(norms_img)
    screenshot(page, tmp_path, "voila-1-loaded")
    damping.get_by_role("button", name=START_REGULAR, exact=True).click()
    click_button(damping, "Run controller")
    wait_for_img_change(norms_img, before)
    damping.get_by_text("λ = 1: max‖u‖ = 4.33 rad/s", exact=False).wait_for()
    from dqlesson.widgets.part3 import damping_panel

    fresh = damping_panel(start=math.pi / 12)
    fresh.run_button.click()
    assert_shows_a_true_picture(norms_img, fresh, view=1)
    screenshot(page, tmp_path, "voila-2-run", show=damping)
    assert_no_error_outputs(page)
    text = page.locator("body").inner_text()       # the app shows no exercise to type into (voila-hide)
    assert "Exercise" not in text and "Run All" not in text and "not answered yet" not in text
