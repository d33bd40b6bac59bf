"""Drive JupyterLab, Notebook 7 and Voilà in a real (headless) Chromium like a student would.

Plain functions, no pytest fixtures (those live in conftest.py). Every wait is bounded and
fails with something readable: the server's log tail, the kernel state, the error text.

Typical test (fixtures from conftest.py)::

    def test_lesson(lab_server, page, tmp_path):
        open_lab_notebook(page, lab_server, "notebooks/01_intro.ipynb")
        run_all_cells(page)
        img = page.locator(".widget-output img")
        before = wait_for_img(img)
        set_slider(page, "theta1", 0.5)
        wait_for_img_change(img, before)
        screenshot(page, tmp_path, "after-slider")
        assert_no_error_outputs(page)
"""

from __future__ import annotations

import json
import os
import re
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

DEFAULT_TIMEOUT = 60.0  # seconds on a quiet machine; no single wait in this harness is longer (before `patience`)
#: Seconds on a quiet machine for a notebook to open with an idle kernel (a kernel was seen to take 47 s to
#: start at load 25 on two cores).
KERNEL_TIMEOUT = 120.0
#: The most by which `patience` stretches a wait: a hang still ends, after at most this many times its bound.
MAX_PATIENCE = 10.0


def patience() -> float:
    """How many times a wait's bound is stretched on this machine now: the load average of the last
    minute per core this process may use, at least 1 and at most MAX_PATIENCE.

    The bounds in this harness only end hangs, they never measure speed: a loaded machine (a CI
    runner, a JupyterHub node, other tests beside these) gets proportionally longer, so a correct
    page never fails for being slow, while a hang still fails with a readable message."""
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):  # no load average on this platform
        return 1.0
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return min(MAX_PATIENCE, max(1.0, load / max(1, cores)))


def bound(seconds: float) -> float:
    """The bound in seconds for a wait of `seconds` on a quiet machine: `seconds` × `patience()`."""
    return seconds * patience()

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]

# --------------------------------------------------------------------------------------------
# Is a browser available?
# --------------------------------------------------------------------------------------------

INSTALL_HINT = (
    "install Debian's Chromium with `apt-get install -y chromium` (sudo if not root), "
    "or set DQLESSON_CHROMIUM to a Chromium/Chrome executable"
)


def chromium_path() -> str:
    return os.environ.get("DQLESSON_CHROMIUM") or "/usr/bin/chromium"


def browser_required() -> bool:
    """True on CI (env CI set) or with DQLESSON_REQUIRE_BROWSER=1: then a missing browser fails."""

    def truthy(name: str) -> bool:
        return os.environ.get(name, "").strip().lower() not in ("", "0", "false", "no")

    return truthy("CI") or truthy("DQLESSON_REQUIRE_BROWSER")


def browser_problem() -> str | None:
    """Why the browser tests cannot run here, or None if they can."""
    exe = chromium_path()
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        return f"Chromium not found at {exe}: {INSTALL_HINT}."
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Playwright for Python is not installed: pip install -r environment-test.txt."
    return None


# --------------------------------------------------------------------------------------------
# Servers
# --------------------------------------------------------------------------------------------


def free_port() -> int:
    """A loopback port that was free a moment ago (callers retry if someone else takes it)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# Runs at start-up of every kernel the servers launch (via the throwaway IPYTHONDIR): records
# every traceback the kernel shows, including those from widget callbacks, which JupyterLab
# only sends to its log console and Notebook 7 / Voilà do not show at all.
_TRACEBACK_RECORDER = '''\
import json, os
_path = os.environ.get("DQLESSON_TRACEBACK_LOG")
_ip = get_ipython()
if _path and _ip is not None:
    _orig = _ip._showtraceback
    def _showtraceback(etype, evalue, stb, _orig=_orig, _path=_path):
        try:
            with open(_path, "a") as f:
                f.write(json.dumps({"ename": getattr(etype, "__name__", str(etype)),
                                    "evalue": str(evalue), "traceback": stb}) + "\\n")
        except Exception:
            pass
        return _orig(etype, evalue, stb)
    _ip._showtraceback = _showtraceback
'''


def _prepare_dirs(base: Path) -> dict[str, str]:
    """Throwaway Jupyter/IPython dirs under base; returns the environment for the server."""
    dirs = {k: base / k for k in ("config", "data", "runtime", "ipython", "tmp")}
    for d in dirs.values():
        d.mkdir(parents=True, exist_ok=True)
    # What `jupyter labextension disable --level=user @jupyterlab/apputils-extension:announcements`
    # writes (the default level, sys_prefix, would edit the virtualenv instead).
    labconfig = dirs["config"] / "labconfig"
    labconfig.mkdir(exist_ok=True)
    (labconfig / "page_config.json").write_text(
        json.dumps({"disabledExtensions": {"@jupyterlab/apputils-extension:announcements": True}})
    )
    # User settings (default location under JUPYTER_CONFIG_DIR, shared by Lab and Notebook 7):
    # never autosave into the repository's notebooks; render every cell (no windowing) so
    # DOM checks see all outputs.
    settings = dirs["config"] / "lab" / "user-settings" / "@jupyterlab"
    for plugin, values in {
        "docmanager-extension/plugin": {"autosave": False},
        "notebook-extension/tracker": {"windowingMode": "none"},
    }.items():
        f = settings / f"{plugin}.jupyterlab-settings"
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(json.dumps(values))
    startup = dirs["ipython"] / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    (startup / "00-dqlesson-traceback-recorder.py").write_text(_TRACEBACK_RECORDER)

    env = dict(os.environ)
    for var in ("JUPYTERLAB_SETTINGS_DIR", "JUPYTERLAB_WORKSPACES_DIR", "MPLBACKEND"):
        env.pop(var, None)  # MPLBACKEND=Agg would make plt.show() draw nothing in the kernel
    env.update(
        JUPYTER_CONFIG_DIR=str(dirs["config"]),
        JUPYTER_DATA_DIR=str(dirs["data"]),
        JUPYTER_RUNTIME_DIR=str(dirs["runtime"]),
        IPYTHONDIR=str(dirs["ipython"]),
        TMPDIR=str(dirs["tmp"]),  # e.g. Voilà's connection files
        DQLESSON_TRACEBACK_LOG=str(base / "tracebacks.jsonl"),
        PYTHONUNBUFFERED="1",
    )
    return env


@dataclass
class Server:
    """A running Jupyter server (kind: "lab", "notebook" or "voila")."""

    kind: str
    port: int
    token: str
    root_dir: Path
    base: Path  # this server's temp folder
    proc: subprocess.Popen
    log_path: Path
    _log_file: object = field(repr=False, default=None)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def traceback_log(self) -> Path:
        return self.base / "tracebacks.jsonl"

    def url_for(self, path: str, extra_query: str = "") -> str:
        """URL of `path` (e.g. "lab/tree/notebooks/x.ipynb") with the token and extra query."""
        query = f"token={self.token}" + (f"&{extra_query}" if extra_query else "")
        return f"{self.url}/{urllib.parse.quote(path.lstrip('/'))}?{query}"

    def api(self, method: str, path: str, timeout: float = 10):
        req = urllib.request.Request(self.url_for(path), method=method)
        with urllib.request.urlopen(req, timeout=timeout) as r:
            body = r.read()
        return json.loads(body) if body else None

    def log_tail(self, lines: int = 40) -> str:
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return "(no log)"
        return "\n".join(text.splitlines()[-lines:])

    def shutdown_kernels(self) -> None:
        """Delete every session and kernel (a fresh start for the next test on this server)."""
        if self.proc.poll() is not None or self.kind == "voila":
            return
        try:
            for s in self.api("GET", "api/sessions"):
                self.api("DELETE", f"api/sessions/{s['id']}")
            for k in self.api("GET", "api/kernels"):
                self.api("DELETE", f"api/kernels/{k['id']}")
        except (OSError, ValueError):
            pass  # the server is going away anyway; stop() will end it

    def stop(self, grace: float = 10) -> None:
        """Terminate, then kill; safe to call twice."""
        if self.proc.poll() is None:
            self.shutdown_kernels()
            self.proc.terminate()  # SIGTERM: the server shuts its kernels down
            try:
                self.proc.wait(grace)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.proc.wait(grace)
        if self._log_file is not None:
            self._log_file.close()
            self._log_file = None


#: The folder of the course's Voilà configuration (tools/voila/voila.py).
VOILA_CONFIG = Path(__file__).resolve().parents[2] / "tools" / "voila"


def _command(kind: str, port: int, token: str, root_dir: Path, base: Path) -> list[str]:
    py = sys.executable
    if kind == "voila":  # root_dir is the notebook file here
        return [
            py, "-m", "voila", str(root_dir), "--no-browser",
            f"--port={port}", "--Voila.ip=127.0.0.1", "--Voila.port_retries=0",
            f"--Voila.token={token}", "--show_tracebacks=True",
            # the course's configuration, as the README's command uses it: cells tagged
            # voila-hide left out; Notebook 7's Lab extension (fails inside Voilà 0.5.13) not loaded
            f"--Voila.config_file_paths={VOILA_CONFIG}",
        ]  # fmt: skip
    app = {"lab": "LabApp", "notebook": "JupyterNotebookApp"}[kind]
    return [
        py, "-m", "jupyter", kind, "--no-browser", "--allow-root",
        "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root_dir}",
        f"--{app}.expose_app_in_browser=True", f"--{app}.workspaces_dir={base / 'workspaces'}",
    ]  # fmt: skip


def _is_up(server: Server) -> bool:
    try:
        if server.kind == "voila":  # no /api/status; any HTTP answer means it listens
            urllib.request.urlopen(f"{server.url}/voila/static/", timeout=2).close()
        else:
            server.api("GET", "api/status", timeout=2)
        return True
    except urllib.error.HTTPError:
        return server.kind == "voila"
    except (OSError, ValueError):
        return False


def start_server(
    kind: str, root_dir: Path, base: Path, timeout: float = DEFAULT_TIMEOUT, attempts: int = 3
) -> Server:
    """Start JupyterLab / Notebook 7 (root_dir = folder served) or Voilà (root_dir = notebook).

    base is a fresh temp folder for the config/data/runtime/IPython dirs and the log. Waits up
    to `timeout` s for the server to answer; fails with its log tail otherwise.
    """
    if kind not in ("lab", "notebook", "voila"):
        raise ValueError(f"unknown server kind {kind!r}")
    base.mkdir(parents=True, exist_ok=True)
    env = _prepare_dirs(base)
    cwd = root_dir.parent if kind == "voila" else root_dir
    for attempt in range(1, attempts + 1):
        port, token = free_port(), secrets.token_hex(16)
        log_path = base / f"server-{attempt}.log"
        log_file = open(log_path, "w")
        proc = subprocess.Popen(
            _command(kind, port, token, root_dir, base),
            cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=log_file,
            stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
        server = Server(kind, port, token, Path(root_dir), base, proc, log_path, log_file)
        limit = bound(timeout)
        deadline = time.monotonic() + limit
        while time.monotonic() < deadline and proc.poll() is None:
            if _is_up(server):
                return server
            time.sleep(0.2)
        alive = proc.poll() is None
        server.stop()
        port_taken = "already in use" in server.log_tail(200).lower()
        if not alive and port_taken and attempt < attempts:
            continue  # lost the race for the port: try another one
        why = f"did not answer within {limit:.0f} s" if alive else f"exited ({proc.returncode})"
        raise RuntimeError(
            f"{kind} server on port {port} {why}. Log tail ({log_path}):\n{server.log_tail()}"
        )
    raise AssertionError("unreachable")


# --------------------------------------------------------------------------------------------
# Browser pages
# --------------------------------------------------------------------------------------------


def watch_page(page) -> None:
    """Record console errors and uncaught page errors on page.dq_errors (a list of str)."""
    page.dq_errors = []
    page.dq_watched = []  # (server, traceback-log offset) pairs, see _watch_kernel
    page.on(
        "console",
        lambda msg: msg.type == "error"
        and page.dq_errors.append(f"console.error: {msg.text} ({msg.location.get('url', '')})"),
    )
    page.on("pageerror", lambda err: page.dq_errors.append(f"page error: {_describe(err)}"))


def _describe(err) -> str:
    """Message plus where it was thrown (first stack frame), to tell known upstream bugs apart."""
    frames = [ln.strip() for ln in (err.stack or "").splitlines() if ln.strip().startswith("at ")]
    return f"{err.name}: {err.message}" + (f" ({frames[0]})" if frames else "")


# Known, harmless upstream errors, accepted on pages that opened that kind of server. Keep
# each pattern narrow (message + file), note the versions, and delete it once fixed upstream.
KNOWN_UPSTREAM_ERRORS = {
    # Notebook 7.6.5 (shortcuts-extension in notebook_core) throws this at every start-up,
    # also with a pristine config; the page works.
    "notebook": [r"^page error: TypeError: Cannot read properties of undefined \(reading "
                 r"'schema'\) \(at \S+/static/notebook/notebook_core\.\w+\.js"],
}  # fmt: skip

# Requests that would leave the machine (e.g. Voilà's FontAwesome from cdn.jsdelivr.net) are
# answered locally with an empty 200, so tests behave the same with and without network.
EXTERNAL_URL = re.compile(r"^(?!https?://(127\.0\.0\.1|localhost)[:/])[a-z][a-z0-9+.-]*://")


def offline_routes(context) -> list:
    """Install the local answer for external requests on a browser context; returns the list
    the answered URLs are appended to."""
    answered = []

    def answer(route):
        answered.append(route.request.url)
        route.fulfill(status=200, body="")

    context.route(EXTERNAL_URL, answer)
    return answered


def _watch_kernel(page, server: Server) -> None:
    """From now on, tracebacks shown by this server's kernels count as errors of this page."""
    log = server.traceback_log
    offset = log.stat().st_size if log.exists() else 0
    if hasattr(page, "dq_watched"):
        page.dq_watched.append((server, offset))


def _ms(seconds: float) -> float:
    """Playwright's milliseconds for a wait of `seconds` on a quiet machine (stretched by `patience`)."""
    return bound(seconds) * 1000


_JS_KERNEL_IDLE = """(path) => {
  const app = window.jupyterapp;
  const w = app && app.shell && app.shell.currentWidget;
  if (!w || !w.context || w.context.path !== path || !w.sessionContext) return false;
  const sc = w.sessionContext;
  return !!(sc.isReady && sc.session && sc.session.kernel && sc.session.kernel.status === 'idle');
}"""

_JS_STATE = """() => {
  const app = window.jupyterapp;
  const w = app && app.shell && app.shell.currentWidget;
  const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
  const dialogs = [...document.querySelectorAll('.jp-Dialog')].map(d => d.innerText);
  return {app: !!app, widget: w ? (w.context ? w.context.path : w.constructor.name) : null,
          kernel: k ? k.status : null, dialogs};
}"""


def _app_state(page) -> str:
    try:
        return json.dumps(page.evaluate(_JS_STATE))
    except Exception as e:  # page crashed or navigated
        return f"(state unavailable: {e})"


def _open_app_notebook(page, server: Server, url: str, path: str, timeout: float) -> None:
    from playwright.sync_api import TimeoutError as PWTimeout

    _watch_kernel(page, server)
    page.goto(url, timeout=_ms(timeout))
    try:
        page.wait_for_function(_JS_KERNEL_IDLE, arg=path, timeout=_ms(timeout), polling=200)
    except PWTimeout:
        raise AssertionError(
            f"{path} did not open with an idle kernel within {bound(timeout):.0f} s; state: "
            f"{_app_state(page)}\nserver log tail:\n{server.log_tail()}"
        ) from None


def open_lab_notebook(page, server: Server, path: str, timeout: float = KERNEL_TIMEOUT) -> None:
    """Open `path` (relative to the server's root) in JupyterLab, wait for an idle kernel."""
    _open_app_notebook(page, server, server.url_for(f"lab/tree/{path}", "reset"), path, timeout)


def open_notebook7(page, server: Server, path: str, timeout: float = KERNEL_TIMEOUT) -> None:
    """Open `path` in Notebook 7 (/notebooks/...), wait for an idle kernel."""
    _open_app_notebook(page, server, server.url_for(f"notebooks/{path}"), path, timeout)


#: Seconds Voilà may show no cell before its page is loaded once more: here Voilà 0.5.13 was seen,
#: about one page load in five under load, to start the kernel and then run no cell at all (the
#: page blank, the log ending at "Kernel started", for 150 s), as in voila-dashboards/voila#1395
#: and #1428; a student reloads the page, and so does open_voila, up to twice: a clean clone's
#: `.ci/run` beside two busy loops once saw two loads in a row hang at "Executing 1 of 2" (a cell
#: that prints), each with a kernel of its own.
VOILA_HANG = 90.0
#: Page loads open_voila tries before it fails: each hang is a new kernel's, so one more load is the
#: student's remedy again, not a longer wait.
VOILA_LOADS = 3


def open_voila(page, server: Server, timeout: float = 150.0) -> None:
    """Load the Voilà app and wait until every cell ran and the outputs are shown.

    The bound is longer than the others: the first Voilà page of a fresh environment was seen
    to stay at "Running ..." for over 60 s on a busy two-core machine. A page that shows no cell
    within VOILA_HANG s is loaded once more (a new kernel), up to VOILA_LOADS loads in all; the last
    gets `timeout` s."""
    from playwright.sync_api import TimeoutError as PWTimeout

    _watch_kernel(page, server)
    cells = page.locator("#rendered_cells")
    for wait in (VOILA_HANG,) * (VOILA_LOADS - 1) + (timeout,):
        # Voila streams the page while the kernel runs the cells, so "load" can come late (or,
        # with a slow sub-resource, not at all); the rendered cells are what a student waits for.
        page.goto(server.url_for(""), timeout=_ms(timeout), wait_until="commit")
        try:
            cells.wait_for(state="visible", timeout=_ms(wait))
            return
        except PWTimeout:
            print(f"\nVoilà showed no cell within {bound(wait):.0f} s; server log tail:\n{server.log_tail(10)}")
    raise AssertionError(f"Voilà showed no cell in {VOILA_LOADS} page loads (within {bound(VOILA_HANG):.0f} s, the "
                         f"last within {bound(timeout):.0f} s); server log tail:\n{server.log_tail()}")


_JS_MAX_COUNT = """() => {
  const cells = window.jupyterapp.shell.currentWidget.content.model.cells;
  let m = 0;
  for (let i = 0; i < cells.length; i++) {
    const c = cells.get(i);
    if (c.type === 'code' && c.executionCount) m = Math.max(m, c.executionCount);
  }
  return m;
}"""

# Done when the kernel is idle, no prompt shows [*], and every non-empty code cell has an
# execution count newer than before the run -- or a cell run now produced an error (then the
# kernel skips the rest). Cells tagged raises-exception may raise (Lab then does not stop).
_JS_RUN_DONE = """(before) => {
  const w = window.jupyterapp.shell.currentWidget;
  const k = w.sessionContext.session && w.sessionContext.session.kernel;
  if (!k || k.status !== 'idle') return false;
  if ([...document.querySelectorAll('.jp-InputPrompt')].some(p => p.textContent.includes('*')))
    return false;
  const cells = w.content.model.cells;
  let pending = 0; const errors = [];
  for (let i = 0; i < cells.length; i++) {
    const c = cells.get(i);
    if (c.type !== 'code' || !c.sharedModel.getSource().trim()) continue;
    const n = c.executionCount;
    if (n === null || n <= before) { pending++; continue; }
    if ((c.getMetadata('tags') || []).includes('raises-exception')) continue;
    for (let j = 0; j < c.outputs.length; j++) {
      const o = c.outputs.get(j).toJSON();
      if (o.output_type === 'error') errors.push(`cell ${i + 1}: ${o.ename}: ${o.evalue}`);
    }
  }
  return (pending === 0 || errors.length) ? {pending, errors} : false;
}"""


def clear_all_outputs(page, timeout: float = DEFAULT_TIMEOUT) -> None:
    """Edit > Clear Outputs of All Cells, and wait until no code cell keeps an execution count.

    A committed notebook carries the counts of the run that saved it while a fresh kernel
    counts from 1 again; run_all_cells' 'every cell ran anew' check needs them cleared first.
    """
    page.evaluate("() => { window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs'); }")
    page.wait_for_function("""() => { const cells = window.jupyterapp.shell.currentWidget.content.model.cells;
        for (let i = 0; i < cells.length; i++) { const c = cells.get(i);
          if (c.type === 'code' && c.executionCount) return false; }
        return true; }""", polling=100, timeout=_ms(timeout))


def run_all_cells(page, timeout: float = DEFAULT_TIMEOUT, allow_errors: bool = False) -> list:
    """Run all cells (Lab or Notebook 7) and wait until they finished; returns the error texts.

    Raises AssertionError if a cell raised (unless allow_errors) or if it takes > timeout s.
    """
    from playwright.sync_api import TimeoutError as PWTimeout

    before = page.evaluate(_JS_MAX_COUNT)
    # Not awaited: the command's promise may never resolve inside evaluate().
    page.evaluate("() => { window.jupyterapp.commands.execute('notebook:run-all-cells'); }")
    try:
        handle = page.wait_for_function(_JS_RUN_DONE, arg=before, timeout=_ms(timeout), polling=200)
    except PWTimeout:
        raise AssertionError(
            f"run-all did not finish within {bound(timeout):.0f} s; state: {_app_state(page)}"
        ) from None
    result = handle.json_value()
    if result["errors"] and not allow_errors:
        raise AssertionError("cells raised:\n" + "\n".join(result["errors"]))
    return result["errors"]


def run_lab_notebook(page, server: Server, path: str, tmp_path: Path, timeout: float = DEFAULT_TIMEOUT) -> None:
    """What a student does first: open ``path`` in JupyterLab, clear the saved outputs, Run All (within
    ``timeout`` s, no cell raising), and a screenshot ``lab-0-after-run-all`` in ``tmp_path``."""
    open_lab_notebook(page, server, path)
    clear_all_outputs(page)
    run_all_cells(page, timeout=timeout)
    screenshot(page, tmp_path, "lab-0-after-run-all")


def _page_of(scope):
    return scope.page if hasattr(scope, "page") and not hasattr(scope, "goto") else scope


def _exact(text: str) -> re.Pattern:
    return re.compile(rf"^\s*{re.escape(text)}\s*$")


def slider(scope, description: str):
    """Locator of the ipywidgets slider whose description label is exactly `description`."""
    page = _page_of(scope)
    return scope.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=_exact(description))
    )


_JS_FOCUSED = "(el) => document.activeElement === el || el.contains(document.activeElement)"

# The readout shows `want` (to its own number of decimals); returns its text, or false.
_JS_READOUT_SHOWS = """([el, want]) => {
  const text = el.innerText.trim().replace('\u2212', '-');
  const decimals = text.includes('.') ? text.split('.')[1].length : 0;
  const value = Number(text);
  return text !== '' && !Number.isNaN(value) && Math.abs(value - want) <= 0.5 * 10 ** -decimals + 1e-12
    ? text : false;
}"""


def _type_into_slider(scope, description, value, timeout):
    """Click a slider's readout, wait until it has the focus, select all and type `value`
    (Enter not yet pressed); returns the readout's element handle."""
    page = _page_of(scope)
    readout = slider(scope, description).locator(".widget-readout").element_handle(timeout=_ms(timeout))
    readout.click(timeout=_ms(timeout))
    # keys typed before the click has focused the readout would go elsewhere (seen under load)
    page.wait_for_function(_JS_FOCUSED, arg=readout, timeout=_ms(timeout), polling=50)
    page.keyboard.press("ControlOrMeta+a")
    page.keyboard.type(str(value))
    return readout


def set_slider(scope, description: str, value: float, timeout: float = DEFAULT_TIMEOUT) -> str:
    """Type `value` into the slider's readout (click it, select all, type, Enter).

    scope: the page, or a locator to pick one of several same-named sliders. Returns the
    readout text afterwards; fails if it does not show `value` (e.g. clamped to min/max).
    """
    from playwright.sync_api import TimeoutError as PWTimeout

    page = _page_of(scope)
    readout = _type_into_slider(scope, description, value, timeout)
    page.keyboard.press("Enter")
    try:
        return page.wait_for_function(_JS_READOUT_SHOWS, arg=[readout, float(value)], timeout=_ms(timeout),
                                      polling=100).json_value()
    except PWTimeout:
        raise AssertionError(f"slider {description!r} shows {readout.inner_text()!r}, wanted {value!r}") from None


def click_button(scope, name: str, timeout: float = DEFAULT_TIMEOUT) -> None:
    """Click the button whose accessible name (its text) is exactly `name`."""
    scope.get_by_role("button", name=name, exact=True).click(timeout=_ms(timeout))


def wait_for_img(locator, timeout: float = DEFAULT_TIMEOUT) -> str:
    """Wait until `locator` (an <img>) is visible; return its src. While an Output widget
    swaps its picture the locator may match the old and the new one: the last one counts."""
    locator.last.wait_for(state="visible", timeout=_ms(timeout))
    return locator.last.get_attribute("src", timeout=_ms(timeout))


#: The bytes behind an <img>'s src (a blob: or data: URL), as base64: what the page shows.
_JS_IMG_BYTES = """async img => {
  const bytes = new Uint8Array(await (await fetch(img.src)).arrayBuffer());
  let text = "";
  for (const b of bytes) text += String.fromCharCode(b);
  return btoa(text);
}"""


def img_bytes(locator, timeout: float = DEFAULT_TIMEOUT) -> bytes:
    """The image file (a PNG) the <img> at `locator` shows in the page: the last one, as in `wait_for_img`."""
    import base64

    locator.last.wait_for(state="visible", timeout=_ms(timeout))
    return base64.b64decode(locator.last.evaluate(_JS_IMG_BYTES, timeout=_ms(timeout)))


def wait_for_img_change(locator, old_src: str, timeout: float = DEFAULT_TIMEOUT) -> str:
    """Wait until every <img> at `locator` shows a src other than old_src (at least one is
    there); return the new src.

    Tolerates the image being briefly absent or doubled (clear_output(wait=True) swaps the output).
    """
    limit = bound(timeout)
    deadline = time.monotonic() + limit
    while True:
        sources = locator.evaluate_all("els => els.map(e => e.getAttribute('src'))")
        if sources and all(src and src != old_src for src in sources):
            return sources[-1]
        if time.monotonic() > deadline:
            raise AssertionError(f"image src did not change within {limit:.0f} s ({str(old_src)[:60]}…)")
        time.sleep(0.1)


def wait_for_kernel_idle(page, path: str, timeout: float = DEFAULT_TIMEOUT) -> None:
    """Wait until the kernel of the open notebook `path` (JupyterLab or Notebook 7) is idle."""
    page.wait_for_function(_JS_KERNEL_IDLE, arg=path, timeout=_ms(timeout), polling=100)


# Times from an action to the new image, taken in the page (performance.now()), so that
# Playwright's own round trips are not in them: the kernel's work, the comm messages, the
# browser decoding the PNG.
_JS_CLICK_TO_IMAGE = """async ([button, image, timeout]) => {
  const before = image.getAttribute('src');
  const start = performance.now();
  return await new Promise((resolve, reject) => {
    const observer = new MutationObserver(() => {
      if (image.getAttribute('src') !== before) { observer.disconnect(); resolve(performance.now() - start); }
    });
    observer.observe(image, {attributes: true, attributeFilter: ['src']});
    setTimeout(() => { observer.disconnect(); reject(new Error('no new image after the click')); }, timeout);
    button.click();
  });
}"""

_JS_WATCH_IMAGE = """([image]) => {
  const before = image.getAttribute('src');
  window.__dqNewImage = new Promise(resolve => {
    const observer = new MutationObserver(() => {
      if (image.getAttribute('src') !== before) { observer.disconnect(); resolve(performance.now()); }
    });
    observer.observe(image, {attributes: true, attributeFilter: ['src']});
  });
  return performance.now();
}"""

_JS_CLICKS = """async ([button, clicks, gap, timeout]) => {
  // `clicks` clicks, `gap` ms apart; resolves when the button says Run controller again, with the
  // ms from the first click and whether it said Running… meanwhile
  let sawRunning = false;
  const label = () => button.innerText.trim();
  const start = performance.now();
  for (let i = 0; i < clicks; i++) {
    button.click();
    await new Promise(r => setTimeout(r, gap));
    if (label() !== 'Run controller') sawRunning = true;
  }
  while (label() !== 'Run controller') {
    sawRunning = true;
    if (performance.now() - start > timeout) throw new Error(`the button still says ${label()}`);
    await new Promise(r => setTimeout(r, 10));
  }
  return [performance.now() - start, sawRunning];
}"""


def click_to_image_ms(scope, name: str, image, timeout: float = DEFAULT_TIMEOUT) -> float:
    """Click the button `name` (in the page) and return the ms until `image` shows a new src."""
    button = scope.get_by_role("button", name=name, exact=True).element_handle(timeout=_ms(timeout))
    return _page_of(scope).evaluate(_JS_CLICK_TO_IMAGE, [button, image.element_handle(), _ms(timeout)])


def slider_to_image_ms(scope, description: str, value: float, image, timeout: float = DEFAULT_TIMEOUT) -> float:
    """Type `value` into a slider's readout and return the ms from pressing Enter until `image`
    shows a new src."""
    page = _page_of(scope)
    _type_into_slider(scope, description, value, timeout)
    start = page.evaluate(_JS_WATCH_IMAGE, [image.element_handle(timeout=_ms(timeout))])
    page.keyboard.press("Enter")
    return page.evaluate("""(timeout) => Promise.race([window.__dqNewImage, new Promise((_, reject) =>
        setTimeout(() => reject(new Error('no new image after the slider')), timeout))])""", _ms(timeout)) - start


def rapid_clicks(scope, name: str, clicks: int = 10, gap_ms: float = 20,
                 timeout: float = DEFAULT_TIMEOUT) -> tuple[float, bool]:
    """Click the button `name` `clicks` times, `gap_ms` apart; returns (ms until it says
    `name` again, whether it said something else meanwhile)."""
    button = scope.get_by_role("button", name=name, exact=True).element_handle()
    elapsed, saw_running = _page_of(scope).evaluate(_JS_CLICKS, [button, clicks, gap_ms, _ms(timeout)])
    return elapsed, saw_running


_JS_PAGE_ERRORS = """() => {
  const found = [];
  const show = el => (el.innerText || el.textContent || '').trim().slice(0, 500);
  const STDERR = '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]';
  const ERROR = '[data-mime-type="application/vnd.jupyter.error"], .jupyter-widgets-error-widget';
  for (const el of document.querySelectorAll(STDERR)) found.push('stderr output: ' + show(el));
  for (const el of document.querySelectorAll(ERROR)) found.push('error output: ' + show(el));
  // Visible text outside the outputs above (e.g. a traceback printed to stdout).
  let text = '';
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    const el = walker.currentNode.parentElement;
    if (el && !el.closest(`script, style, ${STDERR}, ${ERROR}`) && el.checkVisibility())
      text += walker.currentNode.nodeValue;
  }
  for (const phrase of ['Traceback (most recent call last)', 'Error displaying widget',
                        'There was an error when executing cell'])
    if (text.includes(phrase)) found.push(`page text contains "${phrase}"`);
  return found;
}"""


def kernel_tracebacks(page) -> list[str]:
    """Tracebacks shown by the kernels of the servers this page opened, since it opened them."""
    found = []
    for server, offset in getattr(page, "dq_watched", []):
        if not server.traceback_log.exists():
            continue
        with open(server.traceback_log) as f:
            f.seek(offset)
            for line in f:
                tb = json.loads(line)
                found.append(f"kernel traceback: {tb['ename']}: {tb['evalue']}")
    return found


def assert_no_error_outputs(page, ignore: tuple[str, ...] = ()) -> None:
    """Fail if the page shows stderr/error outputs, a traceback or a widget error, if the
    browser logged a console error or uncaught exception, or if a kernel showed a traceback
    (e.g. one swallowed from a button's on_click). `ignore`: regexes of problems to accept."""
    problems = page.evaluate(_JS_PAGE_ERRORS)
    problems += getattr(page, "dq_errors", [])
    problems += kernel_tracebacks(page)
    kinds = {server.kind for server, _ in getattr(page, "dq_watched", [])}
    ignore = tuple(ignore) + tuple(r for k in kinds for r in KNOWN_UPSTREAM_ERRORS.get(k, []))
    problems = [p for p in problems if not any(re.search(r, p) for r in ignore)]
    assert not problems, "errors on the page:\n" + "\n".join(f"- {p}" for p in problems)


def screenshot(page, tmp_path: Path, name: str, show=None) -> Path:
    """Save a PNG of the viewport as tmp_path/name.png (after scrolling the locator `show`, if
    given, into view); returns the path."""
    if show is not None:
        show.scroll_into_view_if_needed()
    path = Path(tmp_path) / f"{name}.png"
    page.screenshot(path=str(path))
    return path


__all__ = [
    "CHROMIUM_ARGS", "DEFAULT_TIMEOUT", "KERNEL_TIMEOUT", "MAX_PATIENCE", "Server", "assert_no_error_outputs", "browser_problem",
    "bound", "browser_required", "chromium_path", "clear_all_outputs", "click_button", "click_to_image_ms", "free_port",
    "kernel_tracebacks", "open_lab_notebook", "open_notebook7", "open_voila", "patience", "rapid_clicks", "run_all_cells",
    "screenshot", "set_slider", "slider", "slider_to_image_ms", "start_server", "wait_for_img",
    "wait_for_img_change", "wait_for_kernel_idle", "watch_page",
]  # fmt: skip
