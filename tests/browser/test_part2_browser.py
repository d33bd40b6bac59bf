"""Notebook 04a (Part 2) in a real browser, as a student uses it: JupyterLab (run all, drag the
FKM sliders, change a controller's target and press Run controller, scrub the frames) and Voilà
(the notebook as an app). Screenshots land in the test's tmp_path.
"""

from __future__ import annotations

from browser_harness import (
    assert_no_error_outputs,
    click_button,
    open_voila,
    run_lab_notebook,
    screenshot,
    set_slider,
    wait_for_img,
    wait_for_img_change,
    wait_for_kernel_idle,
)

LESSON = "notebooks/04a_dh_pose_control.ipynb"


def test_lab_part2_sliders_run_and_frames(lab_server, page, tmp_path):
    run_lab_notebook(page, lab_server, LESSON, tmp_path, timeout=180)

    # FKM: the stretched arm, x = 1 + 1.5 ε i, and J_t of rank 1
    fkm = page.locator(".dq-dh-fkm-panel")
    img = fkm.locator(".widget-image")
    before = wait_for_img(img)
    for name in ("θ1 [rad]", "θ2 [rad]", "θ3 [rad]"):
        set_slider(fkm, name, 0)
    wait_for_img_change(img, before)
    fkm.get_by_text("1 + E*(1.5i)", exact=False).wait_for()
    fkm.get_by_text("t = translation(x) = 3.0000î + 0.0000ĵ m", exact=False).wait_for()
    fkm.get_by_text("(4×3), rank 1", exact=False).wait_for()
    screenshot(page, tmp_path, "lab-1-fkm-stretched", show=fkm)

    # pose control: a new target takes effect on Run controller
    pose = page.locator(".dq-pose-control-panel")
    arm, plots = pose.locator(".widget-image").nth(0), pose.locator(".widget-image").nth(1)
    arm_before, plots_before = wait_for_img(arm), wait_for_img(plots)
    set_slider(pose, "t_x [m]", -1)
    set_slider(pose, "γ [rad]", 2)
    pose.get_by_text("press Run controller", exact=False).wait_for()
    assert plots.get_attribute("src") == plots_before
    click_button(pose, "Run controller")
    wait_for_img_change(plots, plots_before)
    arm_after = wait_for_img_change(arm, arm_before)
    pose.get_by_text("target t_d = (-1.00, 1.25) m and γ = 2.00 rad", exact=False).wait_for()
    # the frame slider (no readout of its own: its label counts) goes back to the first sample on ■
    pose.locator(".widget-play button").nth(1).click()
    wait_for_img_change(arm, arm_after)
    pose.get_by_text("frame 1 of 101: t = 0.000 s (sample 1 of 101)", exact=False).wait_for()
    wait_for_kernel_idle(page, LESSON)
    screenshot(page, tmp_path, "lab-2-pose-run", show=pose)
    assert_no_error_outputs(page)


def test_voila_part2_app(voila_server, page, tmp_path):
    open_voila(page, voila_server(LESSON))
    translation = page.locator(".dq-translation-control-panel")
    plots = translation.locator(".widget-image").nth(1)
    before = wait_for_img(plots)
    screenshot(page, tmp_path, "voila-1-loaded")
    set_slider(translation, "η [1/s]", 10)
    click_button(translation, "Run controller")
    wait_for_img_change(plots, before)
    translation.get_by_text("η = 10 1/s", exact=False).wait_for()
    screenshot(page, tmp_path, "voila-2-translation-run", show=translation)
    assert_no_error_outputs(page)
    text = page.locator("body").inner_text()       # the app shows no exercise to type into (voila-hide)
    assert "Exercise" not in text and "Run All" not in text and "not answered yet" not in text
