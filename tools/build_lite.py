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
starts, so the site needs that network access in the student's browser.
"""
from __future__ import annotations

import argparse
import importlib.metadata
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
