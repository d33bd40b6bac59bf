"""The built JupyterLite site in headless Chromium: JupyterLab lists the course notebooks and
offers the Pyodide kernel. No kernel is started: Pyodide's runtime comes from a CDN, which
this machine cannot reach (tests/test_jupyterlite.py says what else is checked)."""
from __future__ import annotations

import functools
import http.server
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


def test_lite_site_lists_the_notebooks(page, lite_url, tmp_path):
    page.goto(f"{lite_url}/lab/index.html", timeout=60_000)
    listing = page.locator(".jp-DirListing-content")
    for name in ("01_robot_control_basics.ipynb", "02_homework.ipynb", "03_explorations.ipynb", "solutions"):
        listing.get_by_text(name, exact=True).wait_for(timeout=60_000)
    page.locator(".jp-LauncherCard", has_text="Python (Pyodide)").first.wait_for(timeout=60_000)
    bh.screenshot(page, tmp_path, "jupyterlite-lab")
    listing.get_by_text("solutions", exact=True).dblclick()
    listing.get_by_text("02_homework_solution.ipynb", exact=True).wait_for(timeout=30_000)
    bh.assert_no_error_outputs(page)
