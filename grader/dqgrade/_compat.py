"""The one place the grader relies on nbclient beyond its documented options.

The grader keeps none of a student's output, only its size and the errors: it overrides
:meth:`nbclient.NotebookClient.output`, the method ``process_message`` hands every output
message to (``output(outs, msg, display_id, cell_index)``). That method has a public name but
is no documented extension point, so :class:`OutputCounter` is the only subclass that touches
it, and :func:`check` (run by :func:`dqgrade.batch.grade_folder` before any notebook, and by
``tests/test_grade_compat.py``) fails loudly, naming what is gone,
when nbclient no longer has it or no longer routes output messages through it — or drops one of
the documented options the grader sets (:data:`OPTIONS`). Everything else the grader does with
nbclient and jupyter_client goes through their public API: nbclient's
``async_start_new_kernel``, ``async_execute_cell`` and ``on_cell_executed`` hook, the kernel
manager's ``client``, ``is_alive``, ``shutdown_kernel`` and ``cleanup_resources``.

Tested with nbclient 0.11.0 and jupyter_client 8.10.0.
"""
from __future__ import annotations

import inspect

from nbclient import NotebookClient

__all__ = ["OPTIONS", "OutputCounter", "check"]

#: The documented options of :class:`nbclient.NotebookClient` the grader sets.
OPTIONS = ("allow_errors", "interrupt_on_timeout", "error_on_timeout", "raise_on_iopub_timeout", "iopub_timeout",
           "shutdown_kernel", "startup_timeout", "record_timing", "kernel_name", "timeout", "on_cell_executed")
#: The arguments nbclient passes to ``output``.
_OUTPUT_ARGUMENTS = ["self", "outs", "msg", "display_id", "cell_index"]


class OutputCounter(NotebookClient):
    """nbclient that hands each output message to :meth:`count` and keeps nothing of it."""

    def output(self, outs, msg, display_id, cell_index):
        """nbclient's handler of one output message: :meth:`count` it, store nothing."""
        self.count(msg, cell_index)
        return None

    def count(self, msg, cell_index):
        """One output message (``msg``, a kernel message as a dict) of code cell ``cell_index``."""
        raise NotImplementedError


def check():
    """Raise ``RuntimeError`` naming what the grader needs of nbclient and it no longer has.

    Returns
    -------
    None
        When :meth:`NotebookClient.output` still takes ``(outs, msg, display_id, cell_index)``,
        ``process_message`` still routes an output message to it, and every name of
        :data:`OPTIONS` is still an option of :class:`NotebookClient`.
    """
    import nbclient  # for its version in the message
    where = f"nbclient {nbclient.__version__}"
    missing = [name for name in OPTIONS if not NotebookClient.class_traits().get(name)]
    if missing:
        raise RuntimeError(f"{where} has no option {', '.join(missing)} (dqgrade._compat.OPTIONS)")
    output = getattr(NotebookClient, "output", None)
    if output is None or list(inspect.signature(output).parameters) != _OUTPUT_ARGUMENTS:
        raise RuntimeError(f"{where}: NotebookClient.output{inspect.signature(output) if output else ' is gone'}, "
                           f"expected ({', '.join(_OUTPUT_ARGUMENTS)}): see dqgrade._compat")
    seen = []

    class Probe(OutputCounter):
        def count(self, msg, cell_index):
            seen.append((msg["msg_type"], cell_index))

    from nbformat import v4  # only for this self-test of nbclient's routing
    cell = v4.new_code_cell("print('x')")
    message = {"msg_type": "stream", "content": {"name": "stdout", "text": "x"}, "parent_header": {"msg_id": "1"},
               "header": {"msg_type": "stream"}, "metadata": {}}
    Probe(v4.new_notebook(cells=[cell])).process_message(message, cell, 0)
    if seen != [("stream", 0)] or cell.outputs:
        raise RuntimeError(f"{where}: process_message no longer hands output messages to NotebookClient.output "
                           f"(saw {seen}, kept {len(cell.outputs)} output(s)): see dqgrade._compat")
