"""The lesson notebook in a real browser, as a student uses it: JupyterLab (run all, drag,
press Run controller, play), Voilà (the notebook as an app) and Notebook 7 (widgets render).

Screenshots of every state land in the test's tmp_path. Times from an action to the new
figure are printed (run with -s to see them); they are measurements, not assertions.
"""

from __future__ import annotations

import time

from browser_harness import (
    assert_no_error_outputs,
    clear_all_outputs,
    click_button,
    open_lab_notebook,
    open_notebook7,
    open_voila,
    run_all_cells,
    screenshot,
    set_slider,
    slider,
    wait_for_img,
    wait_for_img_change,
)

LESSON = "notebooks/01_robot_control_basics.ipynb"
# The one error the lesson shows on purpose (a cell tagged raises-exception).
SHOWN_ON_PURPOSE = (r"tx = 1\.2 m is out of reach", r"----> 1 robot\.ikm_tx\(1\.2\)")


def run_lesson(page):
    """Run all cells of the opened lesson anew (its saved outputs cleared first)."""
    clear_all_outputs(page)
    run_all_cells(page, timeout=120)


def timed(action, wait, *args):
    start = time.monotonic()
    action()
    result = wait(*args)
    return result, time.monotonic() - start


def test_lab_lesson_sliders_buttons_and_animation(lab_server, page, tmp_path):
    open_lab_notebook(page, lab_server, LESSON)
    run_lesson(page)
    screenshot(page, tmp_path, "lab-0-after-run-all")

    # (a) FKM: a new theta1 redraws the robot
    fkm = page.locator(".dq-fkm-panel")
    img = fkm.locator(".widget-image")
    before = wait_for_img(img)
    _, seconds = timed(lambda: set_slider(fkm, "θ1 [rad]", 1.0), wait_for_img_change, img, before)
    print(f"\nLab: FKM slider to new image {seconds * 1000:.0f} ms (incl. typing)")
    fkm.get_by_text("(0.5403, 0.8415, 0.0000)").wait_for()
    screenshot(page, tmp_path, "lab-1-fkm-theta1", show=fkm)

    # (b) open loop: new sliders do nothing until Run controller; then new plots; play to the end
    open_loop = page.locator(".dq-open-loop-panel")
    robot_img, velocity_img = open_loop.locator(".widget-image").nth(0), open_loop.locator(".widget-image").nth(1)
    velocity_before = wait_for_img(velocity_img)
    robot_before = wait_for_img(robot_img)
    set_slider(open_loop, "θ1 [rad]", 0.5)
    set_slider(open_loop, "vx [m/s]", -2)
    set_slider(open_loop, "vz [m/s]", 0)
    open_loop.get_by_text("press Run controller").wait_for()
    assert velocity_img.get_attribute("src") == velocity_before
    _, seconds = timed(lambda: click_button(open_loop, "Run controller"), wait_for_img_change, velocity_img,
                       velocity_before)
    print(f"Lab: open-loop Run click to new velocity plot {seconds * 1000:.0f} ms")
    wait_for_img_change(robot_img, robot_before)
    screenshot(page, tmp_path, "lab-2-open-loop-run", show=open_loop)
    frame = slider(open_loop, "frame").locator(".widget-readout")
    set_slider(open_loop, "frame", 0)
    open_loop.locator(".widget-play button").first.click()  # the play button
    deadline = time.monotonic() + 60
    while frame.inner_text().strip() != "99":
        assert time.monotonic() < deadline, f"the animation stopped at frame {frame.inner_text()}"
        time.sleep(0.2)
    time.sleep(1.0)  # let the kernel draw the frames the Play widget asked for
    screenshot(page, tmp_path, "lab-3-open-loop-played", show=open_loop)

    # (c) closed loop: a target out of reach; the robot settles at the nearest point
    closed = page.locator(".dq-closed-loop-panel")
    closed_img, error_img = closed.locator(".widget-image").nth(0), closed.locator(".widget-image").nth(1)
    closed_before, error_before = wait_for_img(closed_img), wait_for_img(error_img)
    set_slider(closed, "tx [m]", 2)
    set_slider(closed, "ty [m]", 2)
    _, seconds = timed(lambda: click_button(closed, "Run controller"), wait_for_img_change, closed_img,
                       closed_before)
    print(f"Lab: closed-loop Run click to new robot image {seconds * 1000:.0f} ms")
    wait_for_img_change(error_img, error_before)
    closed.get_by_text("settled at the nearest reachable point (0.7071, 0.7071)", exact=False).wait_for()
    screenshot(page, tmp_path, "lab-4-closed-loop-unreachable", show=closed)

    # (d) nothing went wrong on the way
    assert_no_error_outputs(page, ignore=SHOWN_ON_PURPOSE)


def test_voila_lesson_app(voila_server, page, tmp_path):
    server = voila_server(LESSON)
    open_voila(page, server)
    fkm = page.locator(".dq-fkm-panel")
    img = fkm.locator(".widget-image")
    before = wait_for_img(img)
    screenshot(page, tmp_path, "voila-1-loaded")
    set_slider(fkm, "θ1 [rad]", -1)
    wait_for_img_change(img, before)
    closed = page.locator(".dq-closed-loop-panel")
    closed_img = closed.locator(".widget-image").nth(1)  # the error plot
    closed_before = wait_for_img(closed_img)
    set_slider(closed, "η [1/s]", 50)
    _, seconds = timed(lambda: click_button(closed, "Run controller"), wait_for_img_change, closed_img,
                       closed_before)
    print(f"\nVoilà: closed-loop Run click to new error plot {seconds * 1000:.0f} ms")
    closed.get_by_text("Converged in").wait_for()
    screenshot(page, tmp_path, "voila-2-after-slider-and-run", show=closed)
    assert_no_error_outputs(page, ignore=SHOWN_ON_PURPOSE)


def test_notebook7_lesson_renders_widgets(notebook7_server, page, tmp_path):
    open_notebook7(page, notebook7_server, LESSON)
    run_lesson(page)
    fkm = page.locator(".dq-fkm-panel")
    slider(fkm, "θ1 [rad]").wait_for(state="visible")
    wait_for_img(fkm.locator(".widget-image"))
    assert page.locator(".dq-closed-loop-panel .widget-image").count() == 2
    screenshot(page, tmp_path, "nb7-after-run-all", show=fkm)
    assert_no_error_outputs(page, ignore=SHOWN_ON_PURPOSE)
