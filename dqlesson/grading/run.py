"""Running one submission: a fresh kernel, the fence, the student's cells, the grading cell.

:func:`run_submission` executes a notebook with nbclient the way the student would (cell by
cell, errors allowed, so that a broken cell costs only what depends on it), between two cells
of the grader's own (:mod:`dqlesson.grading.guard`): the fence first, the grading last. It
keeps no output of the student's, only its size and the errors; what it returns
(:class:`Run`) says what happened, never raises for anything the notebook does.
"""
from __future__ import annotations

import asyncio
import dataclasses
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import AsyncKernelManager
from nbclient import NotebookClient
from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbformat import v4

from .guard import MEDIA_TYPE

__all__ = ["Limits", "Run", "Kernels", "run_submission"]

#: The name of the kernel spec the grader writes: this interpreter, ipykernel.
KERNEL_NAME = "dqlesson-grader"
#: Seconds an interrupted cell gets to end.
INTERRUPT_WAIT = 5.0


@dataclasses.dataclass(frozen=True)
class Limits:
    """What one submission may take.

    Attributes
    ----------
    timeout : float
        Seconds for all of the student's cells together.
    grading_timeout : float
        Seconds for the grading cell (the checks bound each call into the student's code by
        themselves, :data:`~dqlesson.homework.CALL_TIME_LIMIT`).
    output : int
        Bytes of output (text, images, errors) the student's cells may print; beyond it the
        output is dropped and the row says so.
    file_size, memory : int
        Bytes: the largest file the kernel may write, and its address space.
    startup : float
        Seconds for the kernel to start.
    """

    timeout: float = 120.0
    grading_timeout: float = 60.0
    output: int = 1_000_000
    file_size: int = 50_000_000
    memory: int = 4 * 2**30
    startup: float = 60.0


@dataclasses.dataclass
class Run:
    """What happened when one submission ran.

    Attributes
    ----------
    result : dict or None
        What :func:`~dqlesson.grading.guard.collect` showed (reports, missing names,
        violations), or None if the grading cell never finished.
    errors : list of (int, str, str)
        ``(code cell number, exception name, message)`` of each student cell that raised.
    output_bytes : int
        The size of everything the student's cells printed or showed.
    timed_out : int or None
        The code cell number that ran past the time limit.
    died : int or None
        The code cell number during which the kernel died (0: before the student's cells,
        -1: in the grading cell).
    grading_problem : str or None
        Why the grading cell gave no result, if it did not.
    sources : dict
        ``{code cell number: its first line}``, to name the cells in messages.
    """

    result: dict | None = None
    errors: list = dataclasses.field(default_factory=list)
    output_bytes: int = 0
    timed_out: int | None = None
    died: int | None = None
    grading_problem: str | None = None
    sources: dict = dataclasses.field(default_factory=dict)


def _size(content):
    """The size in characters of what an output message carries."""
    if "text" in content:
        return len(content["text"])
    if "traceback" in content:
        return sum(len(line) for line in content["traceback"])
    data = content.get("data", {})
    return sum(len(v) if isinstance(v, str) else len(json.dumps(v)) for v in data.values())


class _Client(NotebookClient):
    """nbclient that keeps no student output: it counts it and records the errors."""

    def __init__(self, nb, km, grading_index, **kwargs):
        super().__init__(nb, km=km, **kwargs)
        self.grading_index = grading_index
        self.record = Run()

    async def _async_poll_output_msg(self, parent_msg_id, cell, cell_index):
        # Kept so that after a timeout this reader of the kernel's output can be awaited or
        # stopped: left running, it would take the next cell's messages for itself.
        self.output_task = asyncio.current_task()
        return await super()._async_poll_output_msg(parent_msg_id, cell, cell_index)

    def output(self, outs, msg, display_id, cell_index):
        content = msg["content"]
        if cell_index == self.grading_index:
            if msg["msg_type"] == "display_data" and MEDIA_TYPE in content.get("data", {}):
                self.record.result = content["data"][MEDIA_TYPE]
            elif msg["msg_type"] == "error":
                self.record.grading_problem = f"the grading cell raised {content.get('ename')}: {content.get('evalue')}"
            return None
        if cell_index == 0:   # the fence
            if msg["msg_type"] == "error":
                self.record.grading_problem = f"the fence failed: {content.get('ename')}: {content.get('evalue')}"
            return None
        self.record.output_bytes += _size(content)
        if msg["msg_type"] == "error" and cell_index != self.record.timed_out:   # cell i: student's code cell i
            self.record.errors.append((cell_index, content.get("ename", ""), content.get("evalue", "")))
        return None


class Kernels:
    """A kernel spec for this interpreter in a folder of its own, and the kernels' environment.

    Parameters
    ----------
    folder : pathlib.Path
        Where the spec is written (the batch's scratch folder).
    """

    def __init__(self, folder):
        self.matplotlib = Path(folder) / "matplotlib"
        # matplotlib's font list, made once: each kernel gets a copy in its own home.
        subprocess.run([sys.executable, "-c", "import matplotlib.font_manager"], check=True, timeout=120,
                       env={**os.environ, "MPLCONFIGDIR": str(self.matplotlib)}, stdout=subprocess.DEVNULL)
        spec = Path(folder) / "kernels" / KERNEL_NAME
        spec.mkdir(parents=True, exist_ok=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
            "display_name": "dqlesson grader", "language": "python"}))
        self.spec_manager = KernelSpecManager(kernel_dirs=[str(spec.parent)])

    def manager(self):
        """A new kernel manager for one submission."""
        return AsyncKernelManager(kernel_name=KERNEL_NAME, kernel_spec_manager=self.spec_manager)

    def environment(self, home):
        """The kernel's environment: this one, one thread for numpy, no bytecode written,
        IPython's, matplotlib's and the temporary files in ``home`` (inside the fence)."""
        home = Path(home)
        (home / "tmp").mkdir(parents=True, exist_ok=True)
        shutil.copytree(self.matplotlib, home / "matplotlib")
        env = dict(os.environ)
        env.update(PYTHONDONTWRITEBYTECODE="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                   MKL_NUM_THREADS="1", IPYTHONDIR=str(home / "ipython"), TMPDIR=str(home / "tmp"),
                   MPLCONFIGDIR=str(home / "matplotlib"), PYDEVD_DISABLE_FILE_VALIDATION="1")
        env.pop("JPY_PARENT_PID", None)
        return env


def _code(source):
    return v4.new_code_cell(source)


async def run_submission(nb, workdir, fence_root, hidden, kernels, limits):
    """Run a student's notebook in a fresh kernel and grade it.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook (version 4).
    workdir : pathlib.Path
        The kernel's working folder (a scratch copy of the student's folder).
    fence_root : pathlib.Path
        The folder the kernel may change files in (holds ``workdir`` and its home).
    hidden : sequence of pathlib.Path
        Folders the kernel may not read.
    kernels : Kernels
        The kernel spec and environment.
    limits : Limits
        The time, output and resource limits.

    Returns
    -------
    Run
    """
    home = Path(fence_root) / "home"
    code = [cell for cell in nb.get("cells", []) if cell.get("cell_type") == "code"
            and isinstance(cell.get("source"), str) and cell["source"].strip()]
    fence = _code(f"import dqlesson.grading.guard as _dqlesson_guard\n"
                  f"_dqlesson_guard.install({str(fence_root)!r}, {[str(h) for h in hidden]!r}, "
                  f"file_size={limits.file_size}, memory={limits.memory})\ndel _dqlesson_guard")
    grading = _code("import dqlesson.grading.guard\ndqlesson.grading.guard.collect(globals())")
    cells = [fence, *(_code(cell["source"]) for cell in code), grading]
    run_nb = v4.new_notebook(cells=cells)
    client = _Client(run_nb, kernels.manager(), grading_index=len(cells) - 1, allow_errors=True,
                     interrupt_on_timeout=False, shutdown_kernel="immediate", startup_timeout=int(limits.startup),
                     iopub_timeout=4, record_timing=False, kernel_name=KERNEL_NAME)
    record = client.record
    record.sources = {i: cell["source"].strip().splitlines()[0][:60] for i, cell in enumerate(code, start=1)}

    async def execute(index, seconds):
        client.timeout = max(1, math.ceil(seconds))
        await client.async_execute_cell(cells[index], index, store_history=index not in (0, len(cells) - 1))

    try:
        await client.async_start_new_kernel(cwd=str(workdir), env=kernels.environment(home),
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        await client.async_start_new_kernel_client()
        try:
            await execute(0, limits.startup)
        except DeadKernelError:
            record.died = 0
            return record
        deadline = time.monotonic() + limits.timeout
        for index in range(1, len(cells) - 1):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                record.timed_out = index
                break
            try:
                await execute(index, remaining)
            except CellTimeoutError:
                record.timed_out = index
                await client.km.interrupt_kernel()
                try:   # the interrupted cell ends with KeyboardInterrupt, unless it catches it
                    await asyncio.wait_for(asyncio.shield(client.output_task), INTERRUPT_WAIT)
                except Exception:  # noqa: BLE001 - it did not end: the grading cell will wait in vain
                    client.output_task.cancel()
                break
            except DeadKernelError:
                record.died = index
                return record
        try:
            await execute(len(cells) - 1, limits.grading_timeout)
        except CellTimeoutError:
            record.grading_problem = f"the grading cell ran past its {limits.grading_timeout:g} s"
        except DeadKernelError:
            record.died = -1
        if record.result is None and record.grading_problem is None and record.died is None:
            record.grading_problem = "the grading cell showed no result"
        return record
    except (RuntimeError, TimeoutError, asyncio.TimeoutError) as e:   # the kernel did not start
        record.grading_problem = f"the kernel did not start: {type(e).__name__}: {e}"
        return record
    finally:
        try:
            await client._async_cleanup_kernel()
        except Exception:  # noqa: BLE001 - the kernel is gone already
            pass
