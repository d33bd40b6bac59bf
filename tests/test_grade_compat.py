"""The grader's one reliance on nbclient beyond its documented options (dqgrade._compat)
holds for the installed nbclient, and its check fails loudly, naming what is gone, when it no
longer would; no other module of the grader touches a private name of nbclient or jupyter_client."""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from nbclient import NotebookClient

from dqgrade import _compat

GRADING = Path(_compat.__file__).parent


def test_the_installed_nbclient_has_what_the_grader_needs():
    _compat.check()


def test_a_renamed_output_handler_fails_loudly(monkeypatch):
    monkeypatch.delattr(NotebookClient, "output")
    with pytest.raises(RuntimeError, match=r"NotebookClient.output is gone, expected \(self, outs, msg, display_id"):
        _compat.check()


def test_output_no_longer_routed_through_the_handler_fails_loudly(monkeypatch):
    monkeypatch.setattr(NotebookClient, "process_message", lambda self, msg, cell, index: None)
    with pytest.raises(RuntimeError, match="process_message no longer hands output messages to NotebookClient.output"):
        _compat.check()


def test_a_dropped_option_fails_loudly(monkeypatch):
    monkeypatch.setattr(_compat, "OPTIONS", (*_compat.OPTIONS, "interrupt_on_timeout_gone"))
    with pytest.raises(RuntimeError, match="has no option interrupt_on_timeout_gone"):
        _compat.check()


def test_no_other_grading_module_reaches_into_nbclient_privates():
    """Outside the adapter, nothing calls or overrides ``_async_*`` or another private name of
    a client, kernel manager or nbclient (``client._x``, ``km._x``, ``def _async_…``)."""
    private = re.compile(r"\b(client|kc|km|manager|self)\._(async|cleanup|poll|handle|check|kernel)\w*"
                         r"|def _async_\w+|\bnbclient\.\w+\._")
    found = [f"{path.name}: {line.strip()}" for path in sorted(GRADING.glob("*.py")) if path.name != "_compat.py"
             for line in path.read_text().splitlines() if private.search(line)]
    assert found == []
