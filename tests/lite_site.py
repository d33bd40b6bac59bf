"""The JupyterLite site, built once per test session with the documented command
(``python tools/build_lite.py``) for tests/test_jupyterlite.py and the browser test.

Once per session, not once per worker: under pytest-xdist the first worker that asks builds it in
the session's shared temporary folder (the parent of every worker's own), holding a lock, and the
others wait for that lock and read the same site. The tests only read it."""
from __future__ import annotations

import fcntl
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BUILD_TIMEOUT = 900   # seconds, a bound for a hang only; measured here: about 15 s (overlay install included)
#: The course notebooks the site must list, relative to notebooks/.
NOTEBOOKS = ("01_robot_control_basics.ipynb", "02_homework.ipynb", "03_explorations.ipynb",
             "solutions/02_homework_solution.ipynb")


def _shared_folder(tmp_path_factory) -> Path:
    """The folder every worker of this session sees: xdist's workers each get a basetemp below it."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if base.name.startswith("popen-gw") else base


def built_site(tmp_path_factory) -> Path:
    """The folder of the built site (built on the first call of the session, by any worker)."""
    work = _shared_folder(tmp_path_factory) / "lite"
    work.mkdir(exist_ok=True)
    site, done = work / "site", work / "built"
    with open(work / "lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)   # released when the file closes, also if the build fails
        if not done.exists():
            subprocess.run([sys.executable, str(REPO / "tools" / "build_lite.py"), "--output", str(site),
                            "--work", str(work / "build")], check=True, timeout=BUILD_TIMEOUT, cwd=REPO)
            done.touch()
    return site
