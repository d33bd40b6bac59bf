"""The lesson notebook in a real browser, as a student uses it: JupyterLab (run all, drag,
press Run controller, play), Voilà (the notebook as an app) and Notebook 7 (widgets render).

Screenshots of every state land in the test's tmp_path. Times from an action to the new
figure, taken in the page, are printed as medians over three or four actions (run with -s to
see them); they are measurements, not assertions (python -m dqlesson.bench measures the
panels' response times more closely).
"""

from __future__ import annotations

import json
import statistics
from pathlib import Path


from browser_harness import (
    assert_no_error_outputs,
    clear_all_outputs,
    click_button,
    click_to_image_ms,
    open_lab_notebook,
    open_notebook7,
    open_voila,
    rapid_clicks,
    run_all_cells,
    screenshot,
    set_slider,
    slider,
    slider_to_image_ms,
    wait_for_img,
    wait_for_img_change,
    wait_for_kernel_idle,
)
from playwright.sync_api import TimeoutError as PWTimeout

LESSON = "notebooks/01_robot_control_basics.ipynb"
# The one error the lesson shows on purpose (a cell tagged raises-exception).
SHOWN_ON_PURPOSE = (r"tx = 1\.2 m is out of reach", r"----> 1 robot\.ikm_tx\(1\.2\)")


#: The tallest a controller panel may be [px]: a 768-px screen less JupyterLab's menu, tab and
#: notebook bars (about 100 px). The closed-loop panel is about 642 px with its progress bar.
PROJECTOR_HEIGHT = 668


def tagged_cells(notebook, tag):
    """The cells of a notebook (path from the repository's root) tagged ``tag``."""
    cells = json.loads((Path(__file__).resolve().parents[2] / notebook).read_text(encoding="utf-8"))["cells"]
    return [cell for cell in cells if tag in cell.get("metadata", {}).get("tags", [])]


def run_lesson(page):
    """Run all cells of the opened lesson anew (its saved outputs cleared first)."""
    clear_all_outputs(page)
    run_all_cells(page, timeout=120)


def report(where, what, times_ms):
    """Print the median (and the range) of in-page times from an action to its new image."""
    print(f"{where}: {what}: median {statistics.median(times_ms):.0f} ms over {len(times_ms)} "
          f"(min {min(times_ms):.0f}, max {max(times_ms):.0f})")


def runs_to_image(panel, image, slider_name, values):
    """For each value: move the (run-only) slider, then time Run controller → new image."""
    times = []
    for value in values:
        set_slider(panel, slider_name, value)
        times.append(click_to_image_ms(panel, "Run controller", image))
    return times


def test_lab_lesson_sliders_buttons_and_animation(lab_server, page, tmp_path):
    open_lab_notebook(page, lab_server, LESSON)
    run_lesson(page)
    screenshot(page, tmp_path, "lab-0-after-run-all")

    # (a) FKM: a new theta1 redraws the robot
    fkm = page.locator(".dq-fkm-panel")
    img = fkm.locator(".widget-image")
    wait_for_img(img)
    print()
    report("Lab", "FKM slider → new image", [slider_to_image_ms(fkm, "θ1 [rad]", v, img)
                                             for v in (0.5, -3.0, 4.0, 1.0)])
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
    click_button(open_loop, "Run controller")
    wait_for_img_change(velocity_img, velocity_before)
    wait_for_img_change(robot_img, robot_before)
    report("Lab", "open-loop Run controller → new velocity plot",
           runs_to_image(open_loop, velocity_img, "vy [m/s]", (-3, 4, 3.7)))
    screenshot(page, tmp_path, "lab-2-open-loop-run", show=open_loop)
    label = open_loop.locator(".widget-html").filter(has_text="frame ").first
    open_loop.locator(".widget-play button").nth(1).click()  # stop: back to frame 0
    page.wait_for_function("(el) => el.innerText.startsWith('frame 1 of 100')", arg=label.element_handle(),
                           timeout=60_000, polling=100)
    open_loop.locator(".widget-play button").first.click()  # the play button
    try:  # the frame slider has no readout: its label counts the frames
        page.wait_for_function("(el) => el.innerText.startsWith('frame 100 of 100')", arg=label.element_handle(),
                               timeout=120_000, polling=100)
    except PWTimeout:
        raise AssertionError(f"the animation stopped at {label.inner_text()}") from None
    wait_for_kernel_idle(page, LESSON)  # it drew the frames the Play widget asked for
    screenshot(page, tmp_path, "lab-3-open-loop-played", show=open_loop)

    # (c) closed loop: a target out of reach; the robot settles at the nearest point
    closed = page.locator(".dq-closed-loop-panel")
    closed_img, error_img = closed.locator(".widget-image").nth(0), closed.locator(".widget-image").nth(1)
    wait_for_img(closed_img), wait_for_img(error_img)
    report("Lab", "closed-loop Run controller → new robot image",
           runs_to_image(closed, closed_img, "η [1/s]", (100, 800, 200)))
    # clicks while a run is going do not pile up: 10 clicks on a run that never settles
    set_slider(closed, "tx [m]", 2)
    set_slider(closed, "ty [m]", 2)
    set_slider(closed, "η [1/s]", 1000)
    elapsed, saw_running = rapid_clicks(closed, "Run controller", clicks=10, gap_ms=20)
    print(f"Lab: 10 clicks on a run that never settles (10000 steps): idle again after {elapsed:.0f} ms")
    assert saw_running  # the button said Running… meanwhile
    closed.get_by_text("Did not settle within 10000 steps", exact=False).wait_for()
    set_slider(closed, "η [1/s]", 200)
    closed_before, error_before = wait_for_img(closed_img), wait_for_img(error_img)
    click_button(closed, "Run controller")
    wait_for_img_change(closed_img, closed_before)
    wait_for_img_change(error_img, error_before)
    closed.get_by_text("settled at the nearest reachable point (0.7071, 0.7071)", exact=False).wait_for()
    screenshot(page, tmp_path, "lab-4-closed-loop-unreachable", show=closed)
    # a closed-loop panel with its controls fits a 768-px-tall projector under JupyterLab's bars
    height = closed.bounding_box()["height"]
    print(f"Lab: the closed-loop panel is {height:.0f} px tall")
    assert height <= PROJECTOR_HEIGHT, height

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
    wait_for_img(closed_img)
    print()
    report("Voilà", "closed-loop Run controller → new error plot",
           runs_to_image(closed, closed_img, "η [1/s]", (50, 800, 60)))
    closed.get_by_text("Stopped after").first.wait_for()
    screenshot(page, tmp_path, "voila-2-after-slider-and-run", show=closed)
    assert_no_error_outputs(page, ignore=SHOWN_ON_PURPOSE)
    # the app shows what an app user can use: no exercise to type into (cells tagged voila-hide;
    # the mechanism itself is tested on a fixture notebook in test_harness.py)
    assert tagged_cells(LESSON, "voila-hide")
    text = page.locator("body").inner_text()
    assert "replace None" not in text and "Run All" not in text


def test_notebook7_lesson_renders_widgets(notebook7_server, page, tmp_path):
    open_notebook7(page, notebook7_server, LESSON)
    run_lesson(page)
    fkm = page.locator(".dq-fkm-panel")
    slider(fkm, "θ1 [rad]").wait_for(state="visible")
    wait_for_img(fkm.locator(".widget-image"))
    assert page.locator(".dq-closed-loop-panel .widget-image").count() == 2
    screenshot(page, tmp_path, "nb7-after-run-all", show=fkm)
    assert_no_error_outputs(page, ignore=SHOWN_ON_PURPOSE)
