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
