"""The homework solution notebook in JupyterLab, as a student uses it: run all cells, move the
closed-loop panel's target beyond the two-link arm's reach, press Run controller.

Screenshots land in the test's tmp_path.
"""

from __future__ import annotations

from browser_harness import (
    assert_no_error_outputs,
    clear_all_outputs,
    click_button,
    open_lab_notebook,
    run_all_cells,
    screenshot,
    set_slider,
    wait_for_img,
    wait_for_img_change,
)

SOLUTION = "notebooks/solutions/02_homework_solution.ipynb"


def test_lab_solution_closed_loop_panel_target_out_of_reach(lab_server, page, tmp_path):
    open_lab_notebook(page, lab_server, SOLUTION)
    clear_all_outputs(page)  # saved execution counts would defeat run_all_cells' 'ran anew' check
    run_all_cells(page, timeout=120)
    closed = page.locator(".dq-closed-loop-panel")
    assert closed.count() == 1
    robot_img, error_img = closed.locator(".widget-image").nth(0), closed.locator(".widget-image").nth(1)
    robot_before, error_before = wait_for_img(robot_img), wait_for_img(error_img)
    closed.get_by_text("(the stopping rule held), at the target", exact=False).wait_for()  # target (0, 2) at the reach
    screenshot(page, tmp_path, "lab-1-solution-panel-defaults", show=closed)

    set_slider(closed, "ty [m]", 2.5)
    closed.get_by_text("press Run controller").wait_for()
    click_button(closed, "Run controller")
    wait_for_img_change(robot_img, robot_before)
    wait_for_img_change(error_img, error_before)  # the two figures arrive one after the other
    message = closed.get_by_text("Target (0.0000, 2.5000) m is out of this robot's reach", exact=False)
    message.wait_for()
    assert "nearest reachable point (0.0000, 2.0000) m" in message.inner_text()
    screenshot(page, tmp_path, "lab-2-solution-panel-out-of-reach", show=closed)

    set_slider(closed, "η [1/s]", 800)  # another gain: Run controller draws the run anew
    closed.get_by_text("press Run controller").wait_for()
    error_after = wait_for_img(error_img)
    click_button(closed, "Run controller")
    wait_for_img_change(error_img, error_after)
    assert_no_error_outputs(page)
