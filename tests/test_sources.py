"""The project's own sources hold no control characters: a TAB or VT in a docstring is almost
always a ``\\t`` or ``\\v`` that a non-raw string expanded (``\\theta`` became TAB + "heta")."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Every control character but LF (CR is allowed only before LF, in files checked out on Windows).
CONTROL = re.compile(r"[\x00-\x09\x0b\x0c\x0e-\x1f\x7f]|\r(?!\n)")
SOURCES = sorted(p for folder in ("dqlesson", "grader", "tests", "tools", ".ci") for p in (ROOT / folder).rglob("*")
                 if p.is_file() and (p.suffix in (".py", ".cfg", ".md") or p.name == "run"))


def control_characters(text):
    """``(line number, repr of the line)`` of each line of ``text`` holding a control character."""
    return [(n, repr(line)) for n, line in enumerate(text.split("\n"), start=1) if CONTROL.search(line)]


def test_the_check_sees_an_expanded_escape():
    assert control_characters('r"""ok"""\n"""\\tilde"""') == []
    assert control_characters('"""\tilde t and \varphi"""') == [(1, repr('"""\tilde t and \varphi"""'))]


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_control_characters_in_sources(path):
    assert control_characters(path.read_text(encoding="utf-8")) == []


def _docstrings(module):
    """``(qualified name, docstring)`` of a module, its classes, their methods and its functions."""
    import inspect

    found = [(module.__name__, module.__doc__)]
    for name, value in vars(module).items():
        if getattr(value, "__module__", None) != module.__name__:
            continue
        if inspect.isclass(value):
            found.append((f"{module.__name__}.{name}", value.__doc__))
            found += [(f"{module.__name__}.{name}.{m}", getattr(f, "__doc__", None))
                      for m, f in vars(value).items() if inspect.isfunction(f)]
        elif inspect.isfunction(value):
            found.append((f"{module.__name__}.{name}", value.__doc__))
    return found


@pytest.mark.parametrize("package", ["dqlesson", "dqgrade"])
def test_no_docstring_holds_an_expanded_escape(package):
    """What the source check cannot see: a non-raw docstring's ``\\tilde`` is TAB + "ilde" once compiled."""
    import importlib
    import pkgutil

    root = importlib.import_module(package)
    names = [package] + [m.name for m in pkgutil.walk_packages(root.__path__, f"{package}.")
                         if m.name.split(".")[-1] not in ("__main__", "grade")]
    bad = [(where, repr(doc)[:80]) for name in names for where, doc in _docstrings(importlib.import_module(name))
           if doc and CONTROL.search(doc)]
    assert bad == []
