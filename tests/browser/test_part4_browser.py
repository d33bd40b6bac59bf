"""Part 4's lesson (notebook 06a) in a real browser, as a student uses it: JupyterLab (run all, move
the walls, press Run controller, scrub the frames and read which rows hold the arm back) and Voilà
(the notebook as an app: the entry sphere run with the constraints off). Screenshots land in the
test's tmp_path."""

from __future__ import annotations

from browser_harness import (
    assert_no_error_outputs,
    click_button,
    click_to_image_ms,
    open_voila,
    run_lab_notebook,
    screenshot,
    set_slider,
    wait_for_img,
    wait_for_img_change,
)

LESSON = "notebooks/06a_qp_control.ipynb"


def test_lab_part4_walls_run_and_frames(lab_server, page, tmp_path):
    run_lab_notebook(page, lab_server, LESSON, tmp_path, timeout=300)

    # (a) the joint limits' panel as Run All left it: the facts' run, joints 1-5 at their upper limit
    limits = page.locator(".dq-joint-limits-panel")
    wait_for_img(limits.locator(".widget-image").nth(0))
    limits.get_by_text("(x, y) = (0.7455, 5.6701) m", exact=False).wait_for()
    limits.get_by_text("held back by the upper limit q1, q2, q3, q4, q5", exact=False).wait_for()

    # (b) the walls: a lower top wall waits for Run controller, then stops the effector below it
    walls = page.locator(".dq-walls-panel")
    arm_img, distance_img = walls.locator(".widget-image").nth(0), walls.locator(".widget-image").nth(1)
    before = wait_for_img(distance_img)
    wait_for_img(arm_img)
    set_slider(walls, "top wall y [m]", 1.5)
    walls.get_by_text("press Run controller", exact=False).wait_for()
    assert distance_img.get_attribute("src") == before
    ms = click_to_image_ms(walls, "Run controller", distance_img)
    print(f"\nLab: walls Run controller → new distance plots in {ms:.0f} ms")
    walls.get_by_text("active at the last step: effector – top wall", exact=False).wait_for()
    walls.get_by_text("held back by a wall: effector (top)", exact=False).wait_for()     # the frame label
    arm_before = wait_for_img(arm_img)
    walls.locator(".widget-play button").nth(1).click()      # ■: back to the first frame
    wait_for_img_change(arm_img, arm_before)
    walls.get_by_text("frame 1 of 101: t = 0.000 s (sample 1 of 401); held back by a wall:", exact=False).wait_for()
    screenshot(page, tmp_path, "lab-1-walls-run", show=walls)
    assert_no_error_outputs(page)


def test_voila_part4_app(voila_server, page, tmp_path):
    open_voila(page, voila_server(LESSON))
    sphere = page.locator(".dq-entry-sphere-panel")
    distance_img = sphere.locator(".widget-image").nth(1)
    before = wait_for_img(distance_img)
    sphere.get_by_text("at most 0.2473 m over the run (d_safe = 0.25 m)", exact=False).wait_for()
    screenshot(page, tmp_path, "voila-1-loaded")
    sphere.get_by_role("button", name="off", exact=True).click()
    click_button(sphere, "Run controller")
    wait_for_img_change(distance_img, before)
    sphere.get_by_text("Constraints off", exact=False).wait_for()
    screenshot(page, tmp_path, "voila-2-constraints-off", show=sphere)
    assert_no_error_outputs(page)
    text = page.locator("body").inner_text()       # the app shows no exercise to type into (voila-hide)
    assert "Exercise" not in text and "Run All" not in text and "not answered yet" not in text
