"""pyproject.toml's dependencies: each bounded above, each admitting the version the tests ran with.

The exact versions tested are the pins of environment.txt and environment-test.txt (and, for
what those pins bring along, such as nbclient and nbformat with JupyterLab, the version
installed in this venv); pyproject must admit them and may not admit an untested major or minor.
"""
import importlib.metadata
import re
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

REPO = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
REQUIREMENTS = [Requirement(r) for r in PROJECT["dependencies"]] + \
    [Requirement(r) for extra in PROJECT["optional-dependencies"].values() for r in extra]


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


def test_the_grading_extra_declares_what_the_grader_imports():
    grading = {_canonical(Requirement(r).name) for r in PROJECT["optional-dependencies"]["grading"]}
    sources = "\n".join(p.read_text() for p in (REPO / "dqlesson" / "grading").glob("*.py"))
    imported = {_canonical(m) for m in re.findall(r"^\s*(?:import|from) (nb\w+)", sources, re.M)}
    assert imported and imported <= grading, f"dqlesson.grading imports {sorted(imported)}; [grading] declares {sorted(grading)}"
