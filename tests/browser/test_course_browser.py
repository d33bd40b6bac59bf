"""The course as a class meets it (issue 26), in JupyterLab in Chromium at 1280×800:

* the README's command (``JUPYTER_CONFIG_PATH=tools/jupyter … jupyter lab``) prints a URL that
  opens the lesson itself, and JupyterLab's news announcements are off;
* a notebook saved in JupyterLab (what autosave does) and reopened the next day, without the
  kernel that made its panels, shows the panels' pictures — never "model not found";
* the projector setting: at ``set_scale(1.5)`` every panel's picture is ≥ 1.4× wider on
  screen than at scale 1 (or as wide as the notebook's column), the panel's text is ≥ 14 px
  at scale 1 and ≥ 20 px at 1.5 as the browser computes it, every panel with its controls is
  ≤ 768 px tall at scale 1, and at 150 % browser zoom no control is clipped;
* screenshots of every panel at scale 1 and 1.5 land in the test's tmp_path (``panel-*.png``).

The server is started the README's way, from a copy of the course in a temporary folder (its
notebooks may be written); it is shared by the tests of this file.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

import browser_harness as bh

REPO = Path(__file__).resolve().parents[2]
LESSON = "notebooks/01_robot_control_basics.ipynb"
URL = re.compile(r"http://127\.0\.0\.1:\d+/lab/tree/\S+\?token=[0-9a-f]+")
MODEL_NOT_FOUND = "model not found"

#: Every panel of Parts 1–3, as a notebook cell makes it (name, code).
PANELS = [
    ("fkm", "widgets.fkm_panel()"), ("ikm", "widgets.ikm_panel()"), ("dkm", "widgets.dkm_panel()"),
    ("idkm", "widgets.idkm_panel()"), ("open-loop", "widgets.open_loop_panel()"),
    ("closed-loop", "widgets.closed_loop_panel()"), ("gain-sampling", "widgets.gain_sampling_panel()"),
    ("final-point", "widgets.final_point_panel()"), ("singularity", "widgets.singularity_panel()"),
    ("redundancy", "widgets.redundancy_panel()"), ("dh-fkm", "part2.dh_fkm_panel()"),
    ("translation-control", 'part2.pose_control_panel("translation")'),
    ("rotation-control", 'part2.pose_control_panel("rotation")'),
    ("pose-control", 'part2.pose_control_panel("pose")'), ("posture", "part3.posture_panel()"),
    ("damping", "part3.damping_panel()"), ("plot-u", "part3.plot_u_panel()"),
]
#: Panel text [px] the browser must compute, at scale 1 and at the projection scale 1.5.
TEXT_PX = {1.0: 14.0, 1.5: 20.0}
#: The tallest a panel with its controls may be at scale 1 [px]: a 1280×800 projector's page.
PANEL_HEIGHT = 768


KERNEL = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}


def _notebook(cells) -> nbformat.NotebookNode:
    return nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": KERNEL})


def _panels_notebook(path: Path, scale: float) -> None:
    cells = [nbformat.v4.new_code_cell("from dqlesson import widgets\nfrom dqlesson.widgets import part2, part3\n"
                                       f"widgets.set_scale({scale})")]
    cells += [nbformat.v4.new_code_cell(code) for _, code in PANELS]
    nbformat.write(_notebook(cells), path)


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    """JupyterLab started as the README says, on a copy of the course; yields (root, printed URL, log)."""
    root = tmp_path_factory.mktemp("course")
    shutil.copytree(REPO / "tools" / "jupyter", root / "tools" / "jupyter")
    (root / "notebooks").mkdir()
    shutil.copy(REPO / LESSON, root / LESSON)
    _panels_notebook(root / "notebooks" / "panels-scale-1.ipynb", 1.0)
    _panels_notebook(root / "notebooks" / "panels-scale-1.5.ipynb", 1.5)
    base = tmp_path_factory.mktemp("course-server")
    env = {k: v for k, v in os.environ.items() if not k.startswith("JUPYTER")}
    env.update(JUPYTER_CONFIG_PATH=str(root / "tools" / "jupyter"), JUPYTER_CONFIG_DIR=str(base / "config"),
               JUPYTER_DATA_DIR=str(base / "data"), JUPYTER_RUNTIME_DIR=str(base / "runtime"),
               IPYTHONDIR=str(base / "ipython"), PYTHONUNBUFFERED="1")
    env.pop("MPLBACKEND", None)
    log_path = base / "server.log"
    port = bh.free_port()
    with open(log_path, "w") as log:
        # the README's command, plus a port of its own and the app exposed to the test's scripts
        proc = subprocess.Popen([sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root",
                                 "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
                                 "--LabApp.expose_app_in_browser=True", f"--LabApp.workspaces_dir={base / 'ws'}"],
                                cwd=root, env=env, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)
    try:
        deadline, url = time.monotonic() + bh.DEFAULT_TIMEOUT, None
        while time.monotonic() < deadline and proc.poll() is None and url is None:
            found = URL.findall(log_path.read_text(errors="replace"))
            url = found[0] if found else None
            time.sleep(0.3)
        assert url, f"no URL printed within {bh.DEFAULT_TIMEOUT:.0f} s:\n{log_path.read_text()[-3000:]}"
        yield root, url, log_path
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)


def _server_url(url: str, path: str) -> str:
    """The printed URL pointed at another notebook (same server, same token)."""
    head, token = url.split("/lab/tree/")[0], url.split("?token=")[1]
    return f"{head}/lab/tree/{path}?token={token}"


_JS_OPEN = """(path) => { const app = window.jupyterapp; if (!app) return false;
  const w = app.shell.currentWidget; if (!w || !w.context || w.context.path !== path) return false;
  const k = w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
  return !!(k && k.status === 'idle'); }"""


def _open(page, url: str, path: str) -> None:
    page.goto(url)
    page.wait_for_function(_JS_OPEN, arg=path, polling=250, timeout=bh.DEFAULT_TIMEOUT * 2000)


def test_printed_url_opens_the_lesson_without_news(course, page):
    root, url, _ = course
    assert "/lab/tree/notebooks/01_robot_control_basics.ipynb?token=" in url
    _open(page, url, LESSON)          # the lesson itself, not the Launcher or the file browser
    page.locator(".jp-RenderedHTMLCommon h1").first.wait_for()
    assert "Robot Control Basics" in page.locator(".jp-RenderedHTMLCommon h1").first.inner_text()
    disabled = page.evaluate("() => JSON.parse(document.getElementById('jupyter-config-data').textContent)"
                             ".disabledExtensions")
    assert "@jupyterlab/apputils-extension:announcements" in disabled
    assert page.get_by_text("Jupyter news", exact=False).count() == 0


def test_saved_notebook_reopens_with_its_pictures(course, page):
    root, url, _ = course
    path = "notebooks/saved.ipynb"
    cells = [nbformat.v4.new_markdown_cell("# Saved and reopened"),
             nbformat.v4.new_code_cell("from dqlesson import widgets"),
             nbformat.v4.new_code_cell("widgets.fkm_panel()"), nbformat.v4.new_code_cell("widgets.closed_loop_panel()")]
    nbformat.write(_notebook(cells), root / path)
    _open(page, _server_url(url, path), path)
    bh.run_all_cells(page, timeout=240)
    for panel in (".dq-fkm-panel", ".dq-closed-loop-panel"):
        bh.wait_for_img(page.locator(f"{panel} .widget-image").first)
    # what autosave does: the document saved through the server's contents API
    page.evaluate("() => { window.jupyterapp.commands.execute('docmanager:save'); }")
    deadline = time.monotonic() + bh.DEFAULT_TIMEOUT
    while time.monotonic() < deadline:
        saved = json.loads((root / path).read_text())
        if any(cell.get("outputs") for cell in saved["cells"]):
            break
        time.sleep(0.3)
    outputs = [o for cell in saved["cells"] for o in cell.get("outputs", [])]
    bundles = [o.get("data", {}) for o in outputs]
    assert not any("application/vnd.jupyter.widget-view+json" in b for b in bundles)
    assert sum("image/png" in b for b in bundles) == 2 and "widgets" not in saved["metadata"]
    # the next morning: the kernel that made the panels is gone, the notebook is opened again
    page.evaluate("() => window.jupyterapp.shell.currentWidget.sessionContext.shutdown()")
    page.wait_for_timeout(500)
    _open(page, _server_url(url, path), path)
    # counted in this notebook's own tab: the workspace also restores the tabs other tests opened
    # (lesson 01's pictures, rendered in a hidden tab, once made this count 3 on a loaded machine)
    tab = _current_tab(page)
    tab.locator(".jp-OutputArea-output img").nth(1).wait_for()
    assert tab.locator(".jp-OutputArea-output img").count() == 2
    assert page.get_by_text(MODEL_NOT_FOUND, exact=False).count() == 0


def _current_tab(page):
    """The notebook tab in front. Tests count and measure in it alone: the workspace reopens the
    tabs earlier tests opened, and their outputs sit in the page too (hidden)."""
    return page.locator("#" + page.evaluate("() => window.jupyterapp.shell.currentWidget.id"))


_JS_MEASURE = """(names) => { const out = {}; const tab = window.jupyterapp.shell.currentWidget.node;
  for (const name of names) {
    const box = tab.querySelector(`.dq-${name}-panel`);
    if (!box) { out[name] = null; continue; }
    const column = box.closest('.jp-OutputArea-output').getBoundingClientRect().width;
    const texts = [...box.querySelectorAll('.widget-label, .widget-readout, .widget-html-content, button, .widget-inline-hbox label')]
      .filter(e => e.offsetParent !== null && e.textContent.trim());
    const sizes = texts.map(e => parseFloat(getComputedStyle(e).fontSize));
    const img = box.querySelector('.widget-image');
    out[name] = {height: box.getBoundingClientRect().height, column,
                 image: img ? img.getBoundingClientRect().width : 0,
                 smallest: Math.min(...sizes), texts: sizes.length};
  }
  return out; }"""

_JS_CLIPPED = """(names) => { const problems = []; const tab = window.jupyterapp.shell.currentWidget.node;
  for (const name of names) {
    const box = tab.querySelector(`.dq-${name}-panel`);
    if (!box) continue;
    const area = box.closest('.jp-OutputArea-output').getBoundingClientRect();
    // a slider's track may overhang by half its handle: only text is checked for being cut
    for (const e of box.querySelectorAll('.widget-slider, .widget-readout, .widget-label, button, .widget-toggle-buttons')) {
      if (e.offsetParent === null) continue;
      const r = e.getBoundingClientRect();
      if (r.right > area.right + 1 || r.left < area.left - 1)
        problems.push(`${name}: ${e.className} "${e.textContent.trim().slice(0, 30)}" reaches ${r.left.toFixed(0)}–${r.right.toFixed(0)} px, the output ${area.left.toFixed(0)}–${area.right.toFixed(0)}`);
      else if (!e.classList.contains('widget-slider') && e.scrollWidth > e.clientWidth + 1 && e.clientWidth > 0)
        problems.push(`${name}: ${e.className} "${e.textContent.trim().slice(0, 30)}" cut (${e.scrollWidth} px of text in ${e.clientWidth})`);
    }
  }
  return problems; }"""


def _run_panels(page, url, scale, tmp_path):
    path = f"notebooks/panels-scale-{scale:g}.ipynb"
    page.set_viewport_size({"width": 1280, "height": 800})
    _open(page, _server_url(url, path), path)
    page.evaluate("() => window.jupyterapp.shell.collapseLeft()")
    bh.run_all_cells(page, timeout=900)
    names, tab = [name for name, _ in PANELS], _current_tab(page)
    for name in names:
        bh.wait_for_img(tab.locator(f".dq-{name}-panel .widget-image").first, timeout=120)
    measured = page.evaluate(_JS_MEASURE, names)
    for name in names:  # what the screen shows with the panel's top at the top of the notebook
        tab.locator(f".dq-{name}-panel").evaluate("e => e.scrollIntoView({block: 'start'})")
        page.wait_for_timeout(200)
        page.screenshot(path=str(tmp_path / f"panel-{name}-scale-{scale:g}.png"))
    return measured


def test_projection_scale_text_height_and_zoom(course, page, tmp_path):
    root, url, _ = course
    at1 = _run_panels(page, url, 1.0, tmp_path)
    # 150 % browser zoom at 1280×800 lays the page out in 853×533 CSS pixels
    page.set_viewport_size({"width": 853, "height": 533})
    page.wait_for_timeout(1000)
    clipped = page.evaluate(_JS_CLIPPED, [name for name, _ in PANELS])
    page.evaluate("() => window.jupyterapp.shell.currentWidget.sessionContext.shutdown()")
    at15 = _run_panels(page, url, 1.5, tmp_path)
    problems = []
    for name, _ in PANELS:
        one, big = at1[name], at15[name]
        if one is None or big is None:
            problems.append(f"{name}: panel not shown ({one}, {big})")
            continue
        print(f"{name}: height {one['height']:.0f} px; text ≥ {one['smallest']:.1f} / {big['smallest']:.1f} px; "
              f"picture {one['image']:.0f} → {big['image']:.0f} px (column {one['column']:.0f})")
        if one["height"] > PANEL_HEIGHT:
            problems.append(f"{name}: {one['height']:.0f} px tall at scale 1 (> {PANEL_HEIGHT})")
        for scale, got in ((1.0, one), (1.5, big)):
            if got["smallest"] < TEXT_PX[scale]:
                problems.append(f"{name}: text of {got['smallest']:.1f} px at scale {scale:g} (< {TEXT_PX[scale]:g})")
        assert one["column"] > 600 and big["column"] > 600, (name, one, big)     # the notebook's column
        if big["image"] < min(1.4 * one["image"], big["column"] - 2):
            problems.append(f"{name}: picture {one['image']:.0f} px at scale 1, {big['image']:.0f} px at 1.5")
    assert not problems + clipped, "\n".join(problems + clipped)


def test_voila_app_keeps_every_heading_and_intro(voila_server, page):
    """Part 2's app: the headings and introductions that sat in hidden answer cells are shown,
    the exercises and answers are not."""
    bh.open_voila(page, voila_server("notebooks/04a_dh_pose_control.ipynb"))
    page.locator(".dq-pose-control-panel .widget-image").first.wait_for()
    for heading in ("5.3 Translation control", "5.4", "3.2 FKM from the DH table", "A robot as a class"):
        assert page.get_by_role("heading", name=heading).count() >= 1, heading
    assert page.get_by_text("The lesson's FKM demo", exact=False).count() == 1
    assert page.get_by_text("Exercise 3.1", exact=False).count() == 0
