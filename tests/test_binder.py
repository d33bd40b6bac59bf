"""Binder: repo2docker reads binder/, and the environment its build script makes imports the course.

repo2docker itself (``--no-build --debug``, no Docker needed) says which files it read and
writes the build script; this test runs that script's pip steps the way the image build would
(a fresh environment of the Python the script names, from the repository's files, pip run from
the repository's root) and then imports the course there. Not done: the Docker build itself
(no Docker engine here), and repo2docker's base environment (its conda lock file: JupyterLab,
notebook), which environment.txt's pins then replace.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
INSTALL_TIMEOUT = 600   # seconds; measured here: about 45 s for all of environment.txt
#: The fresh environment's own: nothing of this session's PYTHONPATH or virtual env.
CLEAN_ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}


def pins(path):
    """``{name: version}`` of the ``name==version`` lines of a requirements file."""
    found = {}
    for line in Path(path).read_text().splitlines():
        line = line.split("#")[0].strip()
        if "==" in line:
            name, version = line.split("==")
            found[re.sub(r"[-_.]+", "-", name).lower()] = version
    return found


@pytest.fixture(scope="module")
def repository(tmp_path_factory):
    """The repository as Binder clones it: the files git tracks (and new ones not ignored)."""
    copy = tmp_path_factory.mktemp("binder") / "repo"
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"], cwd=REPO,
                           check=True, capture_output=True, text=True, timeout=60).stdout.split("\0")
    for name in filter(None, files):
        source = REPO / name
        if source.is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, copy / name)
    return copy


@pytest.fixture(scope="module")
def dockerfile(repository):
    done = subprocess.run([sys.executable, "-m", "repo2docker", "--no-build", "--no-run", "--debug", str(repository)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout + done.stderr


def test_repo2docker_reads_binder_folder(dockerfile):
    assert "Building conda environment for python=3.11" in dockerfile          # binder/runtime.txt
    assert 'pip install --no-cache-dir -r "binder/requirements.txt"' in dockerfile
    # one environment for the server and the kernel: the widgets' JupyterLab extension,
    # installed by environment.txt, is the one the server loads
    assert "ENV KERNEL_PYTHON_PREFIX=${NB_PYTHON_PREFIX}" in dockerfile


def test_binder_requirements_are_environment_txt():
    lines = [line for line in (REPO / "binder" / "requirements.txt").read_text().splitlines()
             if line.strip() and not line.startswith("#")]
    assert lines == ["-r ../environment.txt"]
    assert not (REPO / "binder" / "environment.yml").exists() and not (REPO / "binder" / "postBuild").exists()


def test_environment_built_like_repo2docker_imports_the_course(dockerfile, repository, tmp_path):
    steps = re.findall(r"^RUN \$\{KERNEL_PYTHON_PREFIX\}/bin/(pip install .*)$", dockerfile, flags=re.M)
    assert steps, "no pip step in repo2docker's build script"
    version = re.search(r"Building conda environment for python=(\d+\.\d+)", dockerfile).group(1)
    if f"{sys.version_info.major}.{sys.version_info.minor}" != version:
        pytest.skip(f"repo2docker builds Python {version}; this is Python {sys.version.split()[0]}")
    venv = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    for step in steps:
        # as in the image, from the repository's root; pip's cache kept (the image drops it)
        args = [a.strip('"') for a in step.split()[2:] if a != "--no-cache-dir"]
        subprocess.run([str(venv / "bin" / "pip"), "install", "--quiet", *args], cwd=repository, check=True,
                       timeout=INSTALL_TIMEOUT, env=CLEAN_ENV)
    python = str(venv / "bin" / "python")
    freeze = subprocess.run([python, "-m", "pip", "freeze"], check=True, capture_output=True, text=True,
                            timeout=60, env=CLEAN_ENV).stdout
    installed = {re.sub(r"[-_.]+", "-", n).lower(): v for n, v in (line.split("==") for line in freeze.splitlines()
                                                                    if "==" in line)}
    expected = pins(REPO / "environment.txt")
    assert {name: installed.get(name) for name in expected} == expected
    course = subprocess.run([python, "-c", (
        "import dqlesson, dqlesson.widgets, dqlesson.checks, math;"
        "from dqlesson.robots import TwoDofPlanarRobot;"
        "from dqlesson.control import closed_loop_position_control;"
        "run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), [0, math.pi / 2], 2 * dqlesson.j_);"
        "print(dqlesson.__file__, run.converged)")], cwd=tmp_path, check=True, capture_output=True, text=True,
        timeout=120, env=CLEAN_ENV).stdout.split()
    assert course == [str(repository / "dqlesson" / "__init__.py"), "True"]   # the repository's package, editable
    extensions = subprocess.run([str(venv / "bin" / "jupyter"), "labextension", "list"], capture_output=True,
                                text=True, timeout=120, env=CLEAN_ENV)
    assert re.search(r"@jupyter-widgets/jupyterlab-manager v\S+ .*enabled.*OK", extensions.stdout + extensions.stderr)
