r"""The one place where the panels depend on how ipykernel and ipywidgets work inside.

Public API only, but an API whose meaning a new release could change: the kernel's parent
message (:meth:`ipykernel.kernelbase.Kernel.get_parent`, public since ipykernel 6) tells which
request the kernel is handling — a notebook cell being executed (``execute_request``, with
the cell's id in its metadata: JupyterLab and Notebook 7 send it) or a message from a widget
in the browser (``comm_msg``: a click on a button). ``tests/test_widgets_compat.py`` fails
loudly when any of this disappears.

Outside a kernel (pytest, a script) there is no request:

>>> current_request() is None, current_cell() is None, from_browser()
(True, True, False)
"""
from __future__ import annotations

__all__ = ["current_request", "current_cell", "from_browser"]


def current_request():
    """The header, metadata and type of the message the kernel is handling now (a dict: the
    parent message), or None outside a kernel."""
    try:
        from IPython import get_ipython  # here: None outside IPython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return None
    kernel = getattr(get_ipython(), "kernel", None)
    if kernel is None or not callable(getattr(kernel, "get_parent", None)):
        return None
    return kernel.get_parent("shell") or None


def current_cell():
    """``(cell id, request id)`` of the notebook cell being executed, or None outside one."""
    parent = current_request()
    if parent is None or parent.get("header", {}).get("msg_type") != "execute_request":
        return None
    cell = (parent.get("metadata") or {}).get("cellId")
    return None if cell is None else (cell, parent["header"].get("msg_id"))


def from_browser():
    """True while the kernel handles a message a widget sent from the browser (a click), False
    in a cell, a test or a script (there ``button.click()`` is a call from code)."""
    parent = current_request()
    return parent is not None and parent.get("header", {}).get("msg_type") == "comm_msg"
