"""What the panels take from ipykernel and ipywidgets, all in dqlesson/widgets/_compat.py: a
release that changes it fails here by name. No private name of ipywidgets is used anywhere."""
import ast
import types
from pathlib import Path
from unittest import mock

import ipykernel.kernelbase
import ipywidgets

from dqlesson.widgets import _compat
from dqlesson.widgets.panel import RunButton

WIDGETS = Path(_compat.__file__).parent


def test_the_kernel_still_has_a_public_parent_message():
    assert callable(getattr(ipykernel.kernelbase.Kernel, "get_parent", None)), "Kernel.get_parent is gone"
    assert callable(getattr(ipykernel.kernelbase.Kernel, "set_parent", None))


def kernel_handling(msg_type, metadata=None):
    parent = {"header": {"msg_type": msg_type, "msg_id": "r-1"}, "metadata": metadata or {}}
    kernel = types.SimpleNamespace(get_parent=lambda channel=None: parent)
    return mock.patch("IPython.get_ipython", lambda: types.SimpleNamespace(kernel=kernel))


def test_a_cell_and_a_click_are_told_apart_by_the_parent_message():
    with kernel_handling("execute_request", {"cellId": "c-7"}):
        assert _compat.current_cell() == ("c-7", "r-1") and not _compat.from_browser()
    with kernel_handling("comm_msg"):
        assert _compat.current_cell() is None and _compat.from_browser()
    assert _compat.current_request() is None  # no kernel: pytest


def test_the_run_button_overrides_nothing_of_ipywidgets():
    overridden = {name for name, value in vars(RunButton).items() if callable(value) and hasattr(ipywidgets.Button, name)
                  and not name.startswith("__")}
    assert overridden == set() and "_handle_button_msg" not in vars(RunButton)


def test_no_widgets_module_reads_a_private_name_of_another_library():
    for path in sorted(WIDGETS.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        names = {node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)
                 and node.attr.startswith("_") and not node.attr.startswith("__")
                 and isinstance(node.value, ast.Name) and node.value.id in {"widgets", "ipywidgets", "warnings"}}
        assert not names, f"{path.name} reads {sorted(names)} of a library"
