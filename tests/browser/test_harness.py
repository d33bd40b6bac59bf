"""Proof of the browser harness on a tiny widget notebook written at test time.

Each interface is driven like a student would: JupyterLab (run all, move the slider, click),
Voilà (load the app, move, click), Notebook 7 (open, run all, the widget shows). A last test
checks that the harness notices errors, including one swallowed by a button callback.
"""

from __future__ import annotations

import time

import nbformat
import pytest
from browser_harness import (
    DEFAULT_TIMEOUT,
    assert_no_error_outputs,
    bound,
    click_button,
    kernel_tracebacks,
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

DEMO_CELL = """\
import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import clear_output, display

theta1 = widgets.FloatSlider(value=0.0, min=-3.0, max=3.0, step=0.01, description="theta1")
run = widgets.Button(description="Run controller")
out = widgets.Output()
runs = [0]

def draw(*_):
    with out:
        clear_output(wait=True)
        fig, ax = plt.subplots(figsize=(4, 3))
        t = np.linspace(0, 2 * np.pi, 100)
        ax.plot(t, np.sin(t + theta1.value))
        ax.set_title(f"theta1 = {theta1.value:.2f}, runs = {runs[0]}")
        plt.show()

def on_run(_):
    runs[0] += 1
    draw()

theta1.observe(draw, names="value")
run.on_click(on_run)
display(widgets.VBox([theta1, run, out]))
draw()
"""

BROKEN_CELLS = [
    'import ipywidgets as widgets\nboom = widgets.Button(description="Divide by zero")\n'
    "boom.on_click(lambda _: 1 / 0)\nboom",
    ('raise KeyError("expected")', ["raises-exception"]),  # an error the lesson shows on purpose
    'raise ValueError("boom")',
]


#: A notebook with cells an app user cannot use, tagged voila-hide (markdown and code).
VOILA_HIDE_CELLS = [
    ("**Exercise** — replace None with your answer and run the cell.", ["voila-hide"], "markdown"),
    ('print("HIDDEN-CODE-" + "OUTPUT")', ["voila-hide"]),
    'print("SHOWN-" + "OUTPUT")',
]


def write_notebook(path, cells):
    """Write a notebook; a cell is its source or (source, tags) (code) or (source, tags, "markdown")."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python",
    }  # fmt: skip
    for cell in cells:
        src, tags, kind = (cell, [], "code") if isinstance(cell, str) else (*cell, "code")[:3]
        new = nbformat.v4.new_markdown_cell if kind == "markdown" else nbformat.v4.new_code_cell
        nb.cells.append(new(src, metadata={"tags": tags} if tags else {}))
    nbformat.write(nb, path)
    return path


@pytest.fixture(scope="module")
def demo_root(served_root):
    """The session servers' root, its folder demo/ holding the demo notebooks (no server of its own)."""
    (served_root / "demo").mkdir(exist_ok=True)
    write_notebook(served_root / "demo" / "widget_demo.ipynb", [DEMO_CELL])
    write_notebook(served_root / "demo" / "broken_demo.ipynb", BROKEN_CELLS)
    write_notebook(served_root / "demo" / "voila_demo.ipynb", [*VOILA_HIDE_CELLS, DEMO_CELL])
    return served_root


@pytest.fixture
def demo_lab(lab_server, demo_root):
    return lab_server  # each test starts without kernels (lab_server shuts them down)


def test_lab_server_serves_repository_root(lab_server):
    names = {item["name"] for item in lab_server.api("GET", "api/contents")["content"]}
    assert {"dqlesson", "tests"} <= names


def test_lab_slider_and_button_redraw(demo_lab, demo_root, page, tmp_path):
    nb_file = demo_root / "demo" / "widget_demo.ipynb"
    saved = nb_file.read_bytes()

    open_lab_notebook(page, demo_lab, "demo/widget_demo.ipynb")
    run_all_cells(page)
    img = page.locator(".widget-output img")
    first = wait_for_img(img)
    screenshot(page, tmp_path, "lab-1-after-run-all", show=img)

    set_slider(page, "theta1", 1.5)
    second = wait_for_img_change(img, first)
    screenshot(page, tmp_path, "lab-2-after-slider", show=img)

    click_button(page, "Run controller")
    wait_for_img_change(img, second)
    screenshot(page, tmp_path, "lab-3-after-click", show=img)

    assert_no_error_outputs(page)
    assert nb_file.read_bytes() == saved, "JupyterLab wrote into the notebook (autosave?)"


def test_voila_hides_tagged_cells_and_redraws_on_slider_and_button(voila_server, demo_root, page, tmp_path):
    """One app, two behaviours: the course's Voilà configuration (tools/voila/voila.py, the README's
    command) neither shows nor runs a cell tagged voila-hide, and runs the others; the widgets redraw."""
    server = voila_server(demo_root / "demo" / "voila_demo.ipynb")
    open_voila(page, server)
    page.get_by_text("SHOWN-OUTPUT").wait_for()
    text = page.locator("body").inner_text()
    assert "replace None" not in text and "HIDDEN-CODE-OUTPUT" not in text
    img = page.locator(".widget-output img")
    first = wait_for_img(img)
    screenshot(page, tmp_path, "voila-1-loaded")

    set_slider(page, "theta1", -2)
    second = wait_for_img_change(img, first)
    click_button(page, "Run controller")
    wait_for_img_change(img, second)
    screenshot(page, tmp_path, "voila-2-after-slider-and-click")
    assert_no_error_outputs(page)


def test_notebook7_opens_runs_and_shows_widget(notebook7_server, demo_root, page, tmp_path):
    nb_file = demo_root / "demo" / "widget_demo.ipynb"
    saved = nb_file.read_bytes()
    open_notebook7(page, notebook7_server, "demo/widget_demo.ipynb")
    run_all_cells(page)
    slider(page, "theta1").wait_for(state="visible")
    img = page.locator(".widget-output img")
    wait_for_img(img)
    screenshot(page, tmp_path, "nb7-after-run-all", show=img)
    assert_no_error_outputs(page)  # accepts Notebook 7.6.5's known start-up error, see harness
    assert nb_file.read_bytes() == saved, "Notebook 7 wrote into the notebook (autosave?)"


def test_harness_reports_errors(demo_lab, page):
    open_lab_notebook(page, demo_lab, "demo/broken_demo.ipynb")
    with pytest.raises(AssertionError, match="ValueError: boom") as failure:
        run_all_cells(page)  # runs past the raises-exception cell, stops at the ValueError
    assert "KeyError" not in str(failure.value)

    click_button(page, "Divide by zero")  # JupyterLab swallows this one (log console only)
    deadline = time.monotonic() + bound(DEFAULT_TIMEOUT)  # the kernel writes it to its log file
    while not any("ZeroDivisionError" in t for t in kernel_tracebacks(page)):
        assert time.monotonic() < deadline, "the click's traceback was not recorded"
        time.sleep(0.1)

    with pytest.raises(AssertionError) as failure:
        assert_no_error_outputs(page)
    message = str(failure.value)
    assert "stderr output" in message  # the ValueError cell, as the student sees it
    assert "kernel traceback: ValueError: boom" in message
    assert "kernel traceback: ZeroDivisionError" in message
    # Tagged errors are the test's to accept, by pattern:
    with pytest.raises(AssertionError, match="ZeroDivisionError") as failure:
        assert_no_error_outputs(page, ignore=("KeyError", "ValueError"))
    assert "KeyError" not in str(failure.value)


@pytest.mark.parametrize("load, cores, stretch", [(0.3, 2, 1.0), (6.0, 2, 3.0), (25.0, 2, 10.0), (6.0, 8, 1.0)])
def test_waits_stretch_with_the_load_per_core_and_stay_bounded(monkeypatch, load, cores, stretch):
    import browser_harness as bh

    monkeypatch.setattr(bh.os, "getloadavg", lambda: (load, 0.0, 0.0))
    monkeypatch.setattr(bh.os, "sched_getaffinity", lambda pid: set(range(cores)), raising=False)
    assert bh.patience() == stretch
    assert bh.bound(60) == 60 * stretch
