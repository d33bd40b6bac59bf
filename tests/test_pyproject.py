"""pyproject.toml's dependencies: each bounded above, each admitting the version the tests ran with.

The exact versions tested are the pins of environment.txt and environment-test.txt (and, for
what those pins bring along, such as nbclient and nbformat with JupyterLab, the version
installed in this venv); pyproject must admit them and may not admit an untested major or minor.
"""
import importlib.metadata
import re
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

REPO = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
#: The class grader's own distribution (grader/pyproject.toml).
GRADER = tomllib.loads((REPO / "grader" / "pyproject.toml").read_text())["project"]
REQUIREMENTS = [Requirement(r) for r in PROJECT["dependencies"]] + \
    [Requirement(r) for extra in PROJECT["optional-dependencies"].values() for r in extra] + \
    [Requirement(r) for r in GRADER["dependencies"]]


def _canonical(name):
    return re.sub(r"[-_.]+", "-", name).lower()


def pinned():
    """``{name: version}`` of the ``name==version`` lines of every environment*.txt."""
    found = {}
    for path in REPO.glob("environment*.txt"):
        for line in path.read_text().splitlines():
            match = re.match(r"^([A-Za-z0-9_.-]+)==(\S+)", line.strip())
            if match:
                found[_canonical(match[1])] = match[2]
    return found


@pytest.mark.parametrize("requirement", REQUIREMENTS, ids=str)
def test_every_dependency_is_bounded_above(requirement):
    assert any(spec.operator in ("<", "<=", "==", "~=") for spec in requirement.specifier), \
        f"{requirement} has no upper bound: bound it by the newest version tested"


@pytest.mark.parametrize("requirement", REQUIREMENTS, ids=str)
def test_the_tested_version_is_admitted(requirement):
    name = _canonical(requirement.name)
    version = pinned().get(name) or importlib.metadata.version(requirement.name)
    assert requirement.specifier.contains(Version(version), prereleases=True), \
        f"{requirement} does not admit the tested {name}=={version}"


def test_the_grader_declares_what_it_imports_and_the_course_never_imports_it():
    declared = {_canonical(Requirement(r).name) for r in GRADER["dependencies"]}
    sources = "\n".join(p.read_text() for p in (REPO / "grader" / "dqgrade").glob("*.py"))
    imported = {_canonical(m) for m in re.findall(r"^\s*(?:import|from) (nb\w+|jupyter_client|zmq|dqlesson)\b",
                                                  sources, re.M)}
    imported = {"pyzmq" if name == "zmq" else name for name in imported}
    assert {"nbclient", "nbformat", "jupyter-client", "pyzmq", "dqlesson"} <= imported <= declared, \
        f"dqgrade imports {sorted(imported)}; grader/pyproject.toml declares {sorted(declared)}"
    # the course's package (what students install) imports the grader only in its thin entry, on call
    for path in (REPO / "dqlesson").rglob("*.py"):
        lines = [line for line in path.read_text().splitlines() if re.match(r"^\s*(import|from) dqgrade\b", line)]
        assert not lines or path.name == "grade.py", f"{path.relative_to(REPO)} imports the grader: {lines}"
    assert "grading" not in PROJECT["optional-dependencies"]


def test_the_old_command_runs_the_grader_or_says_how_to_install_it(monkeypatch, capsys):
    from dqlesson import grade

    with pytest.raises(SystemExit) as done:          # installed (the tests' environment): dqgrade's own command line
        grade.main(["--help"])
    assert done.value.code == 0 and "usage: python -m dqgrade" in capsys.readouterr().out
    for name in [name for name in sys.modules if name.startswith("dqgrade.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "dqgrade", None)     # as in a student's environment: no grader
    assert grade.main(["submissions", "--out", "grades.csv"]) == 2
    said = capsys.readouterr().err
    assert "pip install -e ./grader" in said and "python -m dqgrade SUBMISSIONS" in said
