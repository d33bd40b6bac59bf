"""Build the course as a static JupyterLite site: the notebooks, the Pyodide kernel, and the
wheels of dqlesson, ipywidgets and what ipywidgets needs, bundled.

    .venv/bin/python tools/build_lite.py                  # -> build/lite
    .venv/bin/python -m http.server -d build/lite 8000    # then open http://127.0.0.1:8000/lab/

Run it with the course's venv (the one ``pip install -r environment.txt`` made). Steps:

1. the build tools (environment-lite.txt: jupyterlite-core, jupyterlite-pyodide-kernel) go
   into an overlay of that venv, ``build/lite-env`` (tools/overlay_venv.py), never into the
   venv itself: the Pyodide kernel's JupyterLab extension breaks a plain JupyterLab;
2. the wheels: dqlesson built from this folder, ipywidgets, comm, widgetsnbextension and
   jupyterlab_widgets at the versions the venv has (``pip download``);
3. the notebooks are copied with one cell put first, ``%pip install dqlesson ipywidgets`` (in
   JupyterLite that installs the bundled wheels; numpy, sympy and matplotlib come with
   Pyodide), and ``jupyter lite build`` makes the site, with the widgets' JupyterLab extension
   from the venv.

The Pyodide runtime itself is not in the site: the kernel loads it from its CDN when a notebook
starts, so the site needs that network access in the student's browser. Each page of the site
checks that it can fetch the runtime and, if it cannot, says so in a banner at the top (else
every cell would wait at ``[*]`` with nothing to say why).
"""
from __future__ import annotations

import argparse
import importlib.metadata
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
from jupyter_core.paths import jupyter_path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from overlay_venv import make_overlay  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
#: The packages bundled beside dqlesson, at the versions this environment has.
BUNDLED = ("ipywidgets", "comm", "widgetsnbextension", "jupyterlab_widgets")
#: The JupyterLab extension of the widgets (from jupyterlab_widgets, in this environment).
WIDGETS_EXTENSION = "@jupyter-widgets/jupyterlab-manager"
#: The cell each notebook gets first in the site.
INSTALL_CELL = "%pip install -q dqlesson ipywidgets"
#: Seconds each step may take.
STEP_TIMEOUT = 600
#: A fixed time for the files the build writes (reproducible output).
SOURCE_DATE_EPOCH = 1_700_000_000
#: The Pyodide kernel's settings in jupyter-lite.json, and its extension's files in the site.
KERNEL_PLUGIN = "@jupyterlite/pyodide-kernel-extension:kernel"
KERNEL_EXTENSION = Path("extensions") / "@jupyterlite" / "pyodide-kernel-extension" / "static"
#: Seconds a page waits for the runtime's answer before it says that it cannot load it.
RUNTIME_CHECK_SECONDS = 20
#: Put into every page of the site: fetch the runtime's first file; on no answer, a banner.
#: ``data-dqlesson-runtime`` on <html> says the outcome ("reachable" or "unreachable").
RUNTIME_CHECK = """<script id="dqlesson-runtime-check">
(function () {
  const url = __URL__;
  const seconds = __SECONDS__;
  const done = (outcome) => { document.documentElement.dataset.dqlessonRuntime = outcome; };
  const banner = () => {
    const div = document.createElement("div");
    div.id = "dqlesson-runtime-banner";
    div.setAttribute("role", "alert");
    div.textContent = "This page needs internet to load its Python runtime (Pyodide from " + url + "), " +
      "and it could not be fetched: no notebook cell can run here. Connect to the internet and reload the page.";
    div.style.cssText = "position:fixed;top:0;left:0;right:0;z-index:100000;padding:10px 16px;" +
      "background:#fde2e1;color:#611a15;border-bottom:2px solid #c62828;font:15px/1.4 sans-serif";
    document.body.prepend(div);
    done("unreachable");
  };
  const controller = new AbortController();
  const timer = setTimeout(() => controller.abort(), seconds * 1000);
  fetch(url, {method: "HEAD", cache: "no-store", signal: controller.signal})
    .then((response) => (response.ok ? done("reachable") : banner()), banner)
    .finally(() => clearTimeout(timer));
})();
</script>
"""


def build_wheels(folder):
    """dqlesson's wheel and the bundled packages' wheels in ``folder``; returns their paths."""
    folder = Path(folder)
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "-w", str(folder), str(REPO)],
                   check=True, timeout=STEP_TIMEOUT)
    pins = [f"{name}=={importlib.metadata.version(name)}" for name in BUNDLED]
    subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--no-deps", "--only-binary", ":all:",
                    "-d", str(folder), *pins], check=True, timeout=STEP_TIMEOUT)
    return sorted(folder.glob("*.whl"))


def copy_notebooks(source, target):
    """The course notebooks (``source``, with sub-folders) in ``target``, each with
    :data:`INSTALL_CELL` first; returns their paths relative to ``target``."""
    source, target = Path(source), Path(target)
    shutil.rmtree(target, ignore_errors=True)
    copied = []
    for path in sorted(source.rglob("*.ipynb")):
        relative = path.relative_to(source)
        if any(part.startswith(".") for part in relative.parts):
            continue
        nb = nbformat.read(str(path), as_version=4)
        cell = nbformat.v4.new_code_cell(INSTALL_CELL)
        cell.id = "jupyterlite-install"
        nb.cells.insert(0, cell)
        (target / relative).parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, str(target / relative))
        copied.append(relative)
    return copied


def widgets_extension():
    """The folder of the widgets' JupyterLab extension in this environment."""
    for folder in jupyter_path("labextensions"):
        candidate = Path(folder) / WIDGETS_EXTENSION
        if (candidate / "package.json").exists():
            return candidate
    raise FileNotFoundError(f"{WIDGETS_EXTENSION} is not installed here: pip install -r environment.txt")


def pyodide_url(site):
    """The URL the site's Pyodide kernel loads its runtime from: the kernel's ``pyodideUrl``
    setting in jupyter-lite.json, else the default written in the kernel extension."""
    site = Path(site)
    config = json.loads((site / "jupyter-lite.json").read_text())["jupyter-config-data"]
    url = config.get("litePluginSettings", {}).get(KERNEL_PLUGIN, {}).get("pyodideUrl")
    if url:
        return url
    found = {m for js in (site / KERNEL_EXTENSION).glob("*.js")
             for m in re.findall(r"https://[^\"' ]+/pyodide\.m?js", js.read_text(errors="ignore"))}
    if len(found) != 1:
        raise RuntimeError(f"expected one Pyodide URL in {site / KERNEL_EXTENSION}, found {sorted(found) or 'none'}")
    return found.pop()


def add_runtime_check(site):
    """Put :data:`RUNTIME_CHECK` (with the runtime's URL) into every page of ``site`` (the
    ``index.html`` files that load a JupyterLite app; the root one only redirects to one of
    them); returns those pages."""
    site = Path(site)
    script = (RUNTIME_CHECK.replace("__URL__", json.dumps(pyodide_url(site)))
              .replace("__SECONDS__", str(RUNTIME_CHECK_SECONDS)))
    pages = []
    for page in sorted(site.rglob("index.html")):
        html = page.read_text()
        if 'id="jupyter-config-data"' not in html or "</body>" not in html or 'id="dqlesson-runtime-check"' in html:
            continue
        page.write_text(html.replace("</body>", script + "</body>", 1))
        pages.append(page)
    return pages


def build(output, work, notebooks=REPO / "notebooks"):
    """Build the site into ``output``, with ``work`` for the build's own files; returns ``output``."""
    output, work = Path(output).resolve(), Path(work).resolve()
    python = make_overlay(work / "lite-env", [REPO / "environment-lite.txt"], timeout=STEP_TIMEOUT)
    wheels = build_wheels(work / "lite-wheels")
    lite_dir = work / "lite-src"
    copy_notebooks(notebooks, lite_dir / "contents")
    shutil.rmtree(output, ignore_errors=True)
    command = [str(Path(python).parent / "jupyter-lite"), "build", "--lite-dir", str(lite_dir),
               "--contents", str(lite_dir / "contents"), "--output-dir", str(output),
               f"--LiteBuildConfig.federated_extensions={widgets_extension()}", "--no-libarchive",
               "--source-date-epoch", str(SOURCE_DATE_EPOCH)]
    for wheel in wheels:
        command.append(f"--piplite-wheels={wheel}")
    subprocess.run(command, check=True, timeout=STEP_TIMEOUT, cwd=lite_dir)
    add_runtime_check(output)
    return output


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", type=Path, default=REPO / "build" / "lite", help="the site (default build/lite)")
    parser.add_argument("--work", type=Path, default=REPO / "build",
                        help="the build's own files: lite-env, lite-wheels, lite-src (default build/)")
    args = parser.parse_args(argv)
    print(build(args.output, args.work))


if __name__ == "__main__":
    main()
