"""The built JupyterLite site in headless Chromium: JupyterLab lists the course notebooks and
offers the Pyodide kernel, and says so in a banner when it cannot fetch Pyodide's runtime. No
kernel is started: the runtime comes from a CDN, which this machine cannot reach
(tests/test_jupyterlite.py says what else is checked)."""
from __future__ import annotations

import functools
import http.server
import re
import threading

import pytest

from ..lite_site import built_site
import browser_harness as bh


@pytest.fixture(scope="module")
def lite_url(tmp_path_factory):
    """The site served on 127.0.0.1 by a thread of this process."""
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(built_site(tmp_path_factory)))
    handler.log_message = lambda *args: None
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


#: The runtime's files on its CDN (what the kernel fetches first: pyodide.mjs).
PYODIDE = re.compile(r"^https://[^/]+/pyodide/.*/pyodide\.m?js$")
RUNTIME_STATE = "() => document.documentElement.dataset.dqlessonRuntime"


def test_lite_site_lists_the_notebooks(page, lite_url, tmp_path):
    page.goto(f"{lite_url}/lab/index.html", timeout=bh.bound(60) * 1000)
    listing = page.locator(".jp-DirListing-content")
    for name in ("01_robot_control_basics.ipynb", "02_homework.ipynb", "03_explorations.ipynb", "solutions"):
        listing.get_by_text(name, exact=True).wait_for(timeout=bh.bound(60) * 1000)
    page.locator(".jp-LauncherCard", has_text="Python (Pyodide)").first.wait_for(timeout=bh.bound(60) * 1000)
    bh.screenshot(page, tmp_path, "jupyterlite-lab")
    listing.get_by_text("solutions", exact=True).dblclick()
    listing.get_by_text("02_homework_solution.ipynb", exact=True).wait_for(timeout=bh.bound(30) * 1000)
    # the runtime answered (here by the test's stand-in for the internet): no banner
    assert page.wait_for_function(RUNTIME_STATE, timeout=bh.bound(60) * 1000).json_value() == "reachable"
    assert page.locator("#dqlesson-runtime-banner").count() == 0
    assert any(PYODIDE.match(url) for url in page.dq_offline)
    bh.assert_no_error_outputs(page)


def test_lite_page_says_when_it_cannot_fetch_its_python_runtime(page, lite_url, tmp_path):
    page.route(PYODIDE, lambda route: route.abort("internetdisconnected"))  # a browser with no internet
    page.goto(f"{lite_url}/notebooks/index.html?path=01_robot_control_basics.ipynb", timeout=bh.bound(60) * 1000)
    banner = page.locator("#dqlesson-runtime-banner")
    banner.wait_for(state="visible", timeout=bh.bound(60) * 1000)
    assert page.evaluate(RUNTIME_STATE) == "unreachable"
    text = banner.inner_text()
    assert text.startswith("This page needs internet to load its Python runtime (Pyodide from https://"), text
    assert "no notebook cell can run here" in text
    page.locator(".jp-Notebook").first.wait_for(timeout=bh.bound(60) * 1000)  # the notebook opens below it
    assert banner.is_visible()
    bh.screenshot(page, tmp_path, "jupyterlite-no-runtime")
