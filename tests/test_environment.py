"""The Python versions the course supports: what the pins of environment.txt and
environment-test.txt install on, pyproject's ``requires-python`` and what the README says.

The oldest Python each pin has a build for was looked up on PyPI (2026-12-16), pin by pin:

    pip download --no-deps --only-binary=:all: --python-version 3.10 -d "$(mktemp -d)" numpy==2.4.6

fails ("No matching distribution found") for numpy, matplotlib, ipykernel (and the ipython 9
it requires) and hypothesis, and succeeds for every other pin; and the whole set resolves to
wheels for Python 3.11, 3.12, 3.13 and 3.14:

    pip install --dry-run --ignore-installed --only-binary=:all: --python-version 3.11 \
        --target "$(mktemp -d)" -r PINS    # PINS: the name==version lines of both files

Change a pin and this test asks for the look-up again: the table is keyed by version.
"""
from __future__ import annotations

import importlib.metadata
import re
import tomllib
from pathlib import Path

from packaging.specifiers import SpecifierSet

from .pins import pins

REPO = Path(__file__).resolve().parents[1]
#: The oldest Python (major, minor) each pin installs on, of 3.10 and 3.11 (older ones were not
#: looked up: the course never claimed them).
OLDEST_PYTHON = {
    "numpy==2.4.6": (3, 11), "sympy==1.14.0": (3, 10), "mpmath==1.3.0": (3, 10), "matplotlib==3.11.2": (3, 11),
    "ipywidgets==8.1.9": (3, 10), "widgetsnbextension==4.0.16": (3, 10), "jupyterlab-widgets==3.0.17": (3, 10),
    "jupyterlab==4.6.7": (3, 10), "notebook==7.6.5": (3, 10), "ipykernel==7.4.0": (3, 11),
    "matplotlib-inline==0.2.2": (3, 10), "voila==0.5.13": (3, 10), "pytest==9.2.0": (3, 10), "pytest-xdist==3.9.0": (3, 10), "execnet==2.1.2": (3, 8),
    "nbval==0.11.0": (3, 10), "hypothesis==6.170.40": (3, 11), "playwright==1.65.3": (3, 10),
    "dqrobotics==26.4.0a7": (3, 10), "jupyter-repo2docker==2026.4.0": (3, 10),
    "quadprog==0.1.14": (3, 11),  # looked up 2026-12-23: no build for 3.10; wheels for 3.11 to 3.14
    "jsonschema==4.24.1": (3, 10),  # looked up 2026-12-25: one wheel for all, Requires-Python >=3.9
}


def all_pins():
    """``name==version`` of every pin the README's two install commands use."""
    found = {**pins(REPO / "environment.txt"), **pins(REPO / "environment-test.txt")}
    return {f"{name}=={version}" for name, version in found.items()}


def oldest_supported():
    return max(OLDEST_PYTHON[pin] for pin in all_pins())


def requires_python():
    return SpecifierSet(tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["requires-python"])


def test_every_pin_was_looked_up():
    assert all_pins() == set(OLDEST_PYTHON), "a pin changed: look up its oldest Python (see the docstring)"


def test_the_installed_pins_say_the_same():
    """The table agrees with each pin's own Requires-Python, as installed in this venv."""
    for pin, (major, minor) in OLDEST_PYTHON.items():
        name, version = pin.split("==")
        assert importlib.metadata.version(name) == version, f"this venv does not have {pin}: pip install -r ..."
        declared = SpecifierSet(importlib.metadata.metadata(name).get("Requires-Python") or "")
        assert f"{major}.{minor}.0" in declared, (pin, str(declared))
        if (major, minor) > (3, 10):
            assert f"{major}.{minor - 1}.99" not in declared, (pin, str(declared))


def test_jupyter_and_nbformat_import_no_grammar_builder():
    """Why jsonschema is pinned (environment.txt): its format checkers, imported by Jupyter's server
    and by nbformat, leave rfc3987-syntax out (from jsonschema 4.25 on they import it, and it builds
    a grammar with lark at import: 1.2 s of CPU in every Jupyter process)."""
    import sys

    import jsonschema._format  # noqa: F401 - what jupyter_events and nbformat.validator import
    import jupyter_server.serverapp  # noqa: F401
    import nbformat.validator  # noqa: F401

    assert not {"rfc3987_syntax", "lark"} & set(sys.modules), "a jsonschema that imports rfc3987-syntax"


def test_requires_python_starts_where_the_pins_do():
    major, minor = oldest_supported()
    spec = requires_python()
    assert f"{major}.{minor}.0" in spec
    assert f"{major}.{minor - 1}.99" not in spec and "3.10.0" not in spec and "2.7" not in spec
    assert str(spec) == f">={major}.{minor}"


def test_readme_and_binder_say_that_version():
    major, minor = oldest_supported()
    readme = (REPO / "README.md").read_text()
    stated = re.findall(r"Python (3\.\d+)(?:\+| or newer)", readme)
    assert stated and set(stated) == {f"{major}.{minor}"}, stated
    runtime = (REPO / "binder" / "runtime.txt").read_text().strip()
    assert tuple(map(int, runtime.removeprefix("python-").split("."))) >= (major, minor), runtime


def readme_test_command():
    """The one line of the code block under the README's "Set up and run all tests" heading."""
    section = (REPO / "README.md").read_text().split("\n## Set up and run all tests\n", 1)[1]
    block = section.split("```\n", 2)[1]
    return block.splitlines()


def test_ci_runs_the_readmes_test_command_character_for_character():
    (command,) = readme_test_command()
    lines = (REPO / ".ci" / "run").read_text().splitlines()
    assert lines.count(command) == 1, f".ci/run does not run the README's test command {command!r} once"
    assert command.endswith("-m pytest"), command   # the configuration in pyproject.toml, nothing added


def test_ci_runs_every_test_the_cpu_can_change_again_under_the_stand_in_cpu():
    from tests.conftest import CPU_INDEPENDENT
    lines = [line for line in (REPO / ".ci" / "run").read_text().splitlines()
             if "OPENBLAS_CORETYPE" in line and not line.startswith("#")]
    assert lines == ['OPENBLAS_CORETYPE=Prescott NPY_DISABLE_CPU_FEATURES=X86_V3 .venv/bin/python -m pytest '
                     '-p no:cacheprovider -m "not cpu_independent"'], lines
    for entry in CPU_INDEPENDENT:
        assert (REPO / entry.split("::")[0]).exists(), entry
    # the committed outputs, the judges and the algebra are judged on both CPUs
    assert not any(entry.startswith(("notebooks", "tests/test_part", "tests/test_homework", "tests/test_dq"))
                   for entry in CPU_INDEPENDENT)
