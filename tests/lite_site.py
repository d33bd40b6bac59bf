"""The JupyterLite site, built once per test session with the documented command
(``python tools/build_lite.py``) for tests/test_jupyterlite.py and the browser test."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BUILD_TIMEOUT = 900   # seconds; measured here: about 15 s (overlay install included)
#: The course notebooks the site must list, relative to notebooks/.
NOTEBOOKS = ("01_robot_control_basics.ipynb", "02_homework.ipynb", "03_explorations.ipynb",
             "solutions/02_homework_solution.ipynb")

_built = {}


def built_site(tmp_path_factory):
    """The folder of the built site (built on the first call of the session)."""
    if "site" not in _built:
        work = tmp_path_factory.mktemp("lite")
        subprocess.run([sys.executable, str(REPO / "tools" / "build_lite.py"), "--output", str(work / "site"),
                        "--work", str(work)], check=True, timeout=BUILD_TIMEOUT, cwd=REPO)
        _built["site"] = work / "site"
    return _built["site"]
