"""Make a virtual environment on top of this one: it sees this environment's packages and adds its own.

    python tools/overlay_venv.py DIR -r environment-lite.txt

The tools that stay out of the course's own venv live in such an overlay: nbgrader and the
JupyterLite build bring JupyterLab extensions (``@jupyter/nbgrader``,
``@jupyterlite/pyodide-kernel-extension``) that break a plain JupyterLab, Notebook 7 and Voilà
("Shared module … doesn't exist in shared scope"). The overlay installs only what this
environment lacks (seconds, not minutes), and nothing it installs reaches this environment.

How: ``python -m venv --without-pip DIR``, then a ``.pth`` file in DIR's site-packages that
adds this environment's site-packages after DIR's own (with their ``.pth`` files, so an
editable ``dqlesson`` is found too), then this environment's pip installs into DIR.
"""
from __future__ import annotations

import argparse
import hashlib
import site
import subprocess
import sys
from pathlib import Path

__all__ = ["make_overlay"]

STAMP = "overlay-requirements.sha256"


def _digest(requirements):
    h = hashlib.sha256()
    for path in requirements:
        h.update(Path(path).read_bytes())
    return h.hexdigest()


def make_overlay(target, requirements, timeout=600):
    """Make (or reuse) the overlay environment ``target`` with ``requirements`` installed.

    Parameters
    ----------
    target : path
        The folder of the new environment. Reused as it is if it was made from the same
        requirements files (same bytes).
    requirements : sequence of path
        Requirements files for ``pip install -r``.
    timeout : float
        Seconds the install may take.

    Returns
    -------
    pathlib.Path
        The overlay's Python interpreter.
    """
    target = Path(target).resolve()
    python = target / "bin" / "python"
    digest = _digest(requirements)
    stamp = target / STAMP
    if python.exists() and stamp.exists() and stamp.read_text() == digest:
        return python
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", "--clear", str(target)], check=True, timeout=120)
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             check=True, capture_output=True, text=True, timeout=60).stdout.strip()
    base = [p for p in site.getsitepackages() if Path(p).is_dir()]
    lines = "".join(f"import site; site.addsitedir({p!r})\n" for p in base)
    (Path(purelib) / "_overlay_base.pth").write_text(lines)
    command = [sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet"]
    for path in requirements:
        command += ["-r", str(path)]
    subprocess.run(command, check=True, timeout=timeout)
    stamp.write_text(digest)
    return python


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("target", type=Path)
    parser.add_argument("-r", "--requirement", action="append", required=True, type=Path)
    args = parser.parse_args(argv)
    print(make_overlay(args.target, args.requirement))


if __name__ == "__main__":
    main()
