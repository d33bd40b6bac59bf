"""Binder: repo2docker reads binder/, and the environment its build script makes runs the course.

repo2docker itself (``--no-build --debug``, no Docker needed) says which files it read and
writes the build script. Its pip steps are then checked without a second install of the ~100
packages the test venv already holds (that install took 40-55 s here):

- pip itself, asked what those steps would install here (``--dry-run --no-deps``, from the
  repository's root as in the image), answers only the course package, editable, from the
  repository: every pin the image installs is the version this venv has;
- the course (imports, a controller run, a panel drawn, the kernel's package) then runs in this
  venv with every package refused that environment.txt does not bring (its pins and what
  they require, read from the installed packages' metadata): a course import that only the
  test requirements satisfy fails here as it would on Binder;
- the widgets' JupyterLab extension comes with a pin (jupyterlab_widgets) into the environment's
  prefix, where the server of that one environment loads it.

What the README's own ``pip install -r environment-test.txt`` (a superset) already proves is
not done again: that the pins resolve and install from the index. Not done at all: the Docker
build (no Docker engine here), and repo2docker's base environment (its conda lock file:
JupyterLab, notebook), which environment.txt's pins then replace.
"""
from __future__ import annotations

import importlib.metadata
import json
import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from .pins import canonical, pins

REPO = Path(__file__).resolve().parents[1]
INSTALL_TIMEOUT = 600   # seconds, for pip's dry run; measured here: about 5 s
#: Seconds a helper process may take before it counts as hung: a bound for a hang only, far above the
#: few seconds each takes here, so that a loaded machine (load 25 on two cores) never meets it.
HANG = 600
#: A process as Binder's environment starts it: nothing of this session's PYTHONPATH or virtual env.
CLEAN_ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}


@pytest.fixture(scope="module")
def repository(tmp_path_factory):
    """The repository as Binder clones it: the files git tracks (and new ones not ignored)."""
    copy = tmp_path_factory.mktemp("binder") / "repo"
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"], cwd=REPO,
                           check=True, capture_output=True, text=True, timeout=HANG).stdout.split("\0")
    for name in filter(None, files):
        source = REPO / name
        if source.is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, copy / name)
    return copy


@pytest.fixture(scope="module")
def dockerfile(repository):
    done = subprocess.run([sys.executable, "-m", "repo2docker", "--no-build", "--no-run", "--debug", str(repository)],
                          capture_output=True, text=True, timeout=HANG)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout + done.stderr


def test_repo2docker_reads_binder_folder(dockerfile):
    assert "Building conda environment for python=3.11" in dockerfile          # binder/runtime.txt
    assert 'pip install --no-cache-dir -r "binder/requirements.txt"' in dockerfile
    # one environment for the server and the kernel: the widgets' JupyterLab extension,
    # installed by environment.txt, is the one the server loads
    assert "ENV KERNEL_PYTHON_PREFIX=${NB_PYTHON_PREFIX}" in dockerfile


def test_binder_starts_the_server_with_the_course_configuration(dockerfile, repository):
    """repo2docker's entrypoint runs binder/start before the server; the script hands it the course's
    Jupyter configuration (tools/jupyter of the repository's copy), as the README's command does."""
    assert 'ENV R2D_ENTRYPOINT="${REPO_DIR}/binder/start"' in dockerfile
    env = {k: v for k, v in CLEAN_ENV.items() if k != "JUPYTER_CONFIG_PATH"} | {"REPO_DIR": str(repository)}
    done = subprocess.run([str(repository / "binder" / "start"), sys.executable, "-m", "jupyter", "--paths", "--json"],
                          env=env, capture_output=True, text=True, timeout=HANG)
    assert done.returncode == 0, done.stderr[-3000:]
    course = str(repository / "tools" / "jupyter")
    assert course in json.loads(done.stdout)["config"]
    assert (Path(course) / "jupyter_server_config.py").is_file() and (Path(course) / "prompt_messages.py").is_file()


def test_binder_requirements_are_environment_txt():
    lines = [line for line in (REPO / "binder" / "requirements.txt").read_text().splitlines()
             if line.strip() and not line.startswith("#")]
    assert lines == ["-r ../environment.txt"]
    assert not (REPO / "binder" / "environment.yml").exists() and not (REPO / "binder" / "postBuild").exists()
    assert os.access(REPO / "binder" / "start", os.X_OK)


def binder_distributions():
    """The distributions ``pip install -r environment.txt`` brings: its pins, the course
    package's dependencies (pyproject.toml) and, transitively, what those require (the installed
    versions' ``Requires-Dist``, with the markers for this Python and the extras asked for)."""
    from packaging.requirements import Requirement

    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    lines = [line.split("#")[0].strip() for line in (REPO / "environment.txt").read_text().splitlines()]
    assert "-e ." in lines, "environment.txt does not install the course package"
    todo = [Requirement(r) for r in [*(line for line in lines if line and line != "-e ."), *project["dependencies"]]]
    extras_of = {"dqlesson": set()}
    while todo:
        requirement = todo.pop()
        name, extras = canonical(requirement.name), set(requirement.extras)
        if name in extras_of and extras <= extras_of[name]:
            continue
        extras_of[name] = extras_of.get(name, set()) | extras
        for line in importlib.metadata.distribution(name).requires or ():
            needed = Requirement(line)
            if needed.marker is None or any(needed.marker.evaluate({"extra": e}) for e in extras_of[name] | {""}):
                todo.append(needed)
    return set(extras_of)


#: Run first in the interpreter that stands in for Binder's: every top-level module of an
#: installed distribution outside ``sys.argv[1]`` (comma-separated names) cannot be imported.
ONLY_BINDERS_PACKAGES = """
import importlib.abc, importlib.metadata, re, sys
allowed = set(sys.argv[1].split(","))
owners = {top: {re.sub(r"[-_.]+", "-", d).lower() for d in dists}
          for top, dists in importlib.metadata.packages_distributions().items()}
class OnlyBinders(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        top = name.partition(".")[0]
        if owners.get(top) and not owners[top] & allowed:
            raise ModuleNotFoundError(f"No module named {top!r} on Binder ({', '.join(sorted(owners[top]))} is "
                                      "not in environment.txt nor required by what it installs)", name=top)
sys.meta_path.insert(0, OnlyBinders())
"""

COURSE = """
import math, dqlesson, dqlesson.widgets, dqlesson.checks, dqlesson.explorations
from dqlesson.planar import TwoDofPlanarRobot
from dqlesson.control import closed_loop_position_control
import ipykernel, ipywidgets
run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), [0, math.pi / 2], 2 * dqlesson.j_)
panel = dqlesson.widgets.closed_loop_panel()
print(dqlesson.__file__, run.converged, panel.error, len(panel.static_png()) > 0)
"""


def test_refusing_a_package_outside_binder_works():
    """The stand-in is not vacuous: a package only the tests install (hypothesis) is refused."""
    allowed = binder_distributions()
    assert "hypothesis" not in allowed and {"numpy", "ipykernel", "jupyterlab-widgets", "traitlets"} <= allowed
    done = subprocess.run([sys.executable, "-c", ONLY_BINDERS_PACKAGES + "import hypothesis", ",".join(allowed)],
                          capture_output=True, text=True, timeout=HANG, env=CLEAN_ENV)
    assert done.returncode != 0 and "No module named 'hypothesis' on Binder" in done.stderr, done.stderr


def test_environment_built_like_repo2docker_runs_the_course(dockerfile, repository, tmp_path):
    steps = re.findall(r"^RUN \$\{KERNEL_PYTHON_PREFIX\}/bin/(pip install .*)$", dockerfile, flags=re.M)
    assert steps, "no pip step in repo2docker's build script"
    version = re.search(r"Building conda environment for python=(\d+\.\d+)", dockerfile).group(1)
    if f"{sys.version_info.major}.{sys.version_info.minor}" != version:
        pytest.skip(f"repo2docker builds Python {version}; this is Python {sys.version.split()[0]}")
    would_install = []
    for number, step in enumerate(steps):
        # as in the image, from the repository's root
        args = [a.strip('"') for a in step.split()[2:] if a != "--no-cache-dir"]
        report = tmp_path / f"step-{number}.json"
        subprocess.run([sys.executable, "-m", "pip", "install", "--dry-run", "--no-deps", "--quiet", "--report",
                        str(report), *args], cwd=repository, check=True, timeout=INSTALL_TIMEOUT, env=CLEAN_ENV)
        would_install += json.loads(report.read_text())["install"]
    assert [(i["metadata"]["name"], i["download_info"]) for i in would_install] == [
        ("dqlesson", {"url": repository.as_uri(), "dir_info": {"editable": True}})]
    expected = pins(REPO / "environment.txt")
    assert {name: importlib.metadata.version(name) for name in expected} == expected

    # the editable install puts the repository on the path: here, PYTHONPATH does
    course = subprocess.run([sys.executable, "-c", ONLY_BINDERS_PACKAGES + COURSE, ",".join(binder_distributions())],
                            cwd=tmp_path, capture_output=True, text=True, timeout=HANG,
                            env={**CLEAN_ENV, "PYTHONPATH": str(repository), "MPLBACKEND": "Agg"})
    assert course.returncode == 0, course.stderr[-3000:]
    assert course.stdout.split() == [str(repository / "dqlesson" / "__init__.py"), "True", "None", "True"]
    # the widgets' JupyterLab extension comes with a pin, into the environment's prefix, where the
    # server of that one environment finds it (the browser tests see JupyterLab here load it)
    extension = "share/jupyter/labextensions/@jupyter-widgets/jupyterlab-manager/package.json"
    widgets = importlib.metadata.distribution("jupyterlab_widgets")
    assert any(str(f).endswith(extension) for f in widgets.files) and (Path(sys.prefix) / extension).is_file()
