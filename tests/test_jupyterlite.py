"""JupyterLite: the documented build makes a static site that lists the course notebooks and
bundles the wheels of dqlesson, ipywidgets and comm (and ipywidgets' own two).

Not checked here: a kernel. The Pyodide kernel loads its runtime (and numpy, sympy,
matplotlib) from a CDN in the browser, which this machine cannot reach. What can be checked
without it is below: the site's files (every page checks that it can fetch that runtime:
tests/browser/test_jupyterlite_browser.py shows its banner), and that dqlesson imports and
checks homework where Pyodide's limits hold (no ``signal.setitimer``, no Jupyter server packages).
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
import zipfile

import pytest

from .lite_site import NOTEBOOKS, REPO, built_site
from .submissions import CONTROLLER, IMPORTS, ROBOT, SWAPPED_FKM

BUNDLED = {"dqlesson", "ipywidgets", "comm", "widgetsnbextension", "jupyterlab-widgets"}
#: Seconds the helper process may take before it counts as hung (it takes a few here): a bound for a hang only.
HANG = 600
#: What Pyodide itself provides of dqlesson's requirements (its package lock).
IN_PYODIDE = {"numpy", "sympy", "matplotlib"}


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return built_site(tmp_path_factory)


def listed(site, folder=""):
    index = json.loads((site / "api" / "contents" / folder / "all.json").read_text())
    return {entry["path"] for entry in index["content"]}


def test_site_lists_the_course_notebooks(site):
    assert {"01_robot_control_basics.ipynb", "02_homework.ipynb", "03_explorations.ipynb", "solutions"} <= listed(site)
    assert "solutions/02_homework_solution.ipynb" in listed(site, "solutions")
    for name in NOTEBOOKS:
        nb = json.loads((site / "files" / name).read_text())
        original = json.loads((REPO / "notebooks" / name).read_text())
        assert "".join(nb["cells"][0]["source"]) == "%pip install -q dqlesson ipywidgets"
        assert [c["source"] for c in nb["cells"][1:]] == [c["source"] for c in original["cells"]]


def test_site_bundles_the_wheels(site):
    index = json.loads((site / "pypi" / "all.json").read_text())
    assert set(index) == BUNDLED
    for name, entry in index.items():
        for release in entry["releases"].values():
            for file in release:
                assert (site / "pypi" / file["filename"]).is_file(), file["filename"]
    wheel = next((site / "pypi").glob("dqlesson-*.whl"))
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        metadata = z.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert {"dqlesson/__init__.py", "dqlesson/checks.py", "dqlesson/homework/__init__.py"} <= names
    requires = {re.split(r"[ ;<>=!~\[]", line.split(":", 1)[1].strip())[0].lower()
                for line in metadata.splitlines() if line.startswith("Requires-Dist:") and "extra ==" not in line
                and "sys_platform != \"emscripten\"" not in line}      # quadprog: never asked for in Pyodide
    assert requires <= IN_PYODIDE | BUNDLED, requires


def test_site_has_the_kernel_and_the_widgets_extension(site):
    config = json.loads((site / "jupyter-lite.json").read_text())["jupyter-config-data"]
    names = {e["name"] for e in config["federated_extensions"]}
    assert names == {"@jupyter-widgets/jupyterlab-manager", "@jupyterlite/pyodide-kernel-extension"}
    # The runtime is not in the site: the kernel fetches it from its CDN (so no kernel here).
    assert runtime_urls(site) and not list(site.rglob("pyodide.asm.wasm"))


def runtime_urls(site):
    """The Pyodide runtime URLs written in the site's kernel extension."""
    kernel_js = "".join(p.read_text(errors="ignore") for p in
                        (site / "extensions" / "@jupyterlite" / "pyodide-kernel-extension" / "static").glob("*.js"))
    return set(re.findall(r"https://[^\"' ]+/pyodide\.m?js", kernel_js))


def test_every_page_checks_that_it_can_fetch_the_runtime(site):
    (url,) = runtime_urls(site)
    pages = {p.parent.relative_to(site).as_posix(): p.read_text() for p in site.rglob("index.html")}
    apps = {name: html for name, html in pages.items() if "</body>" in html and 'id="jupyter-config-data"' in html}
    assert {"lab", "notebooks", "tree", "repl", "consoles", "edit"} <= set(apps)
    for name, html in apps.items():
        assert html.count('id="dqlesson-runtime-check"') == 1, name
        assert f"const url = {json.dumps(url)};" in html, name
        assert "This page needs internet to load its Python runtime (Pyodide from " in html, name


def test_dqlesson_works_within_pyodides_limits():
    """Without signal.setitimer and without the Jupyter server packages (both absent in
    Pyodide), the course imports and the homework checks run (with no time limit)."""
    script = "\n".join([
        "import signal, sys",
        "del signal.setitimer",
        "for name in ('nbclient', 'jupyter_client', 'jupyter_server', 'zmq', 'nbformat'):",
        "    sys.modules[name] = None",
        "import dqlesson.widgets",
        IMPORTS, ROBOT, CONTROLLER,
        "right = check_two_dof_planar_robot(TwoDofPlanarRobot), check_position_control(TwoDofPlanarRobot, theta_history)",
        SWAPPED_FKM,
        "print(*right, check_two_dof_planar_robot(TwoDofPlanarRobot))"])
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=HANG, cwd=REPO)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "True True False"
    assert "swapped" in done.stdout
