"""Fixtures for the browser tests: Jupyter servers, a headless Chromium, a watched page.

Every test in tests/browser/ gets the `browser` marker (select with `-m browser`, leave out
with `-m "not browser"`). Without Chromium they are skipped with an install hint, unless env
CI or DQLESSON_REQUIRE_BROWSER=1 is set: then they fail.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))  # `import browser_harness` in any import mode

import browser_harness as bh  # noqa: E402


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "browser: drives JupyterLab / Notebook 7 / Voilà in headless Chromium"
    )


def pytest_collection_modifyitems(config, items):
    for item in items:
        if HERE in Path(str(item.path)).resolve().parents:
            item.add_marker(pytest.mark.browser)


def require_browser() -> None:
    problem = bh.browser_problem()
    if problem is None:
        return
    if bh.browser_required():
        pytest.fail(f"{problem} (browser tests are required: CI or DQLESSON_REQUIRE_BROWSER is set)",
                    pytrace=False)  # fmt: skip
    pytest.skip(f"{problem} (with CI=1 or DQLESSON_REQUIRE_BROWSER=1 this is a failure)")


def pytest_runtest_setup(item):
    if item.get_closest_marker("browser"):
        require_browser()  # before any server starts


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    report = yield
    setattr(item, f"dq_report_{report.when}", report)  # lets `page` screenshot failures
    return report


# ------------------------------------------------------------------------------- servers


@pytest.fixture(scope="session")
def jupyter_server(tmp_path_factory):
    """Factory: jupyter_server(kind, root_dir) -> Server; kind "lab" or "notebook".

    Session-wide; every server is stopped at the end. For a fresh server in a test folder use
    it with e.g. tmp_path as root_dir.
    """
    servers = []

    def start(kind: str, root_dir: Path) -> bh.Server:
        server = bh.start_server(kind, Path(root_dir), tmp_path_factory.mktemp(f"{kind}-server"))
        servers.append(server)
        return server

    yield start
    for server in servers:
        server.stop()


@pytest.fixture(scope="session")
def served_root(tmp_path_factory):
    """The folder the session's JupyterLab and Notebook 7 serve: a link to each entry of the
    repository's root (so "notebooks/x.ipynb" is the course's own file) beside real folders in which
    a test may write notebooks of its own (e.g. "demo/"), so that it needs no server of its own."""
    root = tmp_path_factory.mktemp("served")
    for entry in REPO_ROOT.iterdir():
        if entry.name not in (".git", ".venv"):
            (root / entry.name).symlink_to(entry)
    return root


@pytest.fixture(scope="session")
def _lab_session(jupyter_server, served_root):
    return jupyter_server("lab", served_root)


@pytest.fixture(scope="session")
def _notebook7_session(jupyter_server, served_root):
    return jupyter_server("notebook", served_root)


@pytest.fixture
def lab_server(_lab_session):
    """JupyterLab serving the repository root (open "notebooks/x.ipynb"; see served_root); kernels are
    shut down after each test, the server is shared by the session (one per xdist worker)."""
    yield _lab_session
    _lab_session.shutdown_kernels()


@pytest.fixture
def notebook7_server(_notebook7_session):
    """Notebook 7 (`jupyter notebook`) serving the repository root, like lab_server."""
    yield _notebook7_session
    _notebook7_session.shutdown_kernels()


@pytest.fixture
def voila_server(tmp_path_factory):
    """Factory: voila_server(notebook_path) -> Server running `voila NB`; stopped after the test."""
    servers = []

    def start(notebook_path) -> bh.Server:
        path = Path(notebook_path)
        if not path.is_absolute():
            path = REPO_ROOT / path
        server = bh.start_server("voila", path, tmp_path_factory.mktemp("voila-server"))
        servers.append(server)
        return server

    yield start
    for server in servers:
        server.stop()


# ------------------------------------------------------------------------------- browser


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium (/usr/bin/chromium or $DQLESSON_CHROMIUM) via Playwright's sync API."""
    require_browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=bh.chromium_path(), headless=True, args=bh.CHROMIUM_ARGS
        )
        yield b
        b.close()


@pytest.fixture
def page(browser, request, tmp_path):
    """A fresh page (own context) whose console errors and page errors are recorded for
    assert_no_error_outputs. On failure a screenshot lands in tmp_path/failure.png."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    context.set_default_timeout(bh.bound(bh.DEFAULT_TIMEOUT) * 1000)  # every wait, stretched on a loaded machine
    offline = bh.offline_routes(context)
    pg = context.new_page()
    bh.watch_page(pg)
    pg.dq_offline = offline  # external URLs answered locally (see bh.EXTERNAL_URL)
    yield pg
    report = getattr(request.node, "dq_report_call", None)
    if report is not None and report.failed:
        try:
            path = bh.screenshot(pg, tmp_path, "failure")
            print(f"\nscreenshot of the failed page: {path}")
            for server, _ in pg.dq_watched:
                print(f"\n{server.kind} server log tail:\n{server.log_tail(20)}")
        except Exception as e:  # noqa: BLE001 - best effort
            print(f"\n(no failure screenshot: {e})")
    context.close()
