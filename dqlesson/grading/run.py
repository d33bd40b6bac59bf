"""Running one submission: a fresh kernel in its sandbox, the student's cells, the recording cell.

:func:`run_submission` executes a notebook with nbclient the way the student would (cell by
cell, errors allowed, so that a broken cell costs only what depends on it), between two cells
of the grader's own: the audit hook first (:mod:`dqlesson.grading.guard`, for friendly
messages), the recording of the answers last (:func:`dqlesson.grading.record.record`). The
kernel (:class:`Kernels`) runs in bubblewrap (:mod:`~dqlesson.grading.sandbox`), reached
through IPC sockets in the submission's scratch folder. Its answers are read from that folder,
bounded in size, only once the kernel is gone. It keeps no output of the student's, only its
size and the errors, ignores malformed messages; what it returns (:class:`Run`) says what
happened, never raises for anything the notebook does.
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

from . import sandbox
from .record import load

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
    processes : int
        Processes and threads the kernel's user may have (in the sandbox).
    startup : float
        Seconds for the kernel to start.
    """

    timeout: float = 120.0
    grading_timeout: float = 60.0
    output: int = 1_000_000
    file_size: int = 50_000_000
    memory: int = 4 * 2**30
    processes: int = 256
    startup: float = 60.0


@dataclasses.dataclass
class Run:
    """What happened when one submission ran.

    Attributes
    ----------
    result : dict or None
        The student's answers (:func:`~dqlesson.grading.record.load`), or None if the grading
        cell never finished or left none that could be read.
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
    malformed : int
        Output messages that were not what a kernel sends (ignored).
    review : list of str
        Lines of the student's source that need an instructor's review (:mod:`~dqlesson.grading.review`).
    skipped : list of str
        Entries of the student's folder not copied (links, FIFOs, devices, too large).
    judged, judge_problem
        The reports judged from ``result`` (:func:`~dqlesson.grading.record.judge`), or why
        they could not be.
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
    malformed: int = 0
    review: list = dataclasses.field(default_factory=list)
    skipped: list = dataclasses.field(default_factory=list)
    judged: dict | None = None
    judge_problem: str | None = None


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
        try:
            self._count(msg["msg_type"], msg["content"], cell_index)
        except Exception:  # noqa: BLE001 - a malformed message (sent raw by the student's code)
            self.record.malformed += 1
        return None

    def _count(self, kind, content, cell_index):
        def text(key):
            return str(content.get(key, ""))[:300]

        if cell_index == self.grading_index:
            if kind == "error":
                self.record.grading_problem = f"the grading cell raised {text('ename')}: {text('evalue')}"
            return
        if cell_index == 0:   # the fence
            if kind == "error":
                self.record.grading_problem = f"the fence failed: {text('ename')}: {text('evalue')}"
            return
        self.record.output_bytes += _size(content)
        if kind == "error" and cell_index != self.record.timed_out and len(self.record.errors) < 50:
            self.record.errors.append((cell_index, text("ename"), text("evalue")))


class Kernels:
    """How the batch's kernels start: this interpreter's ipykernel, in a sandbox or not.

    Parameters
    ----------
    folder : pathlib.Path
        The batch's scratch folder (the matplotlib font list is made there once).
    sandboxed : bool
        Run each kernel in bubblewrap (:mod:`~dqlesson.grading.sandbox`); False grades trusted
        work without it (the audit hook of :mod:`~dqlesson.grading.guard` then names what it refuses).
    hidden : sequence of pathlib.Path
        Folders a kernel may not see (the submissions, the grader's output, the solutions).
    """

    def __init__(self, folder, sandboxed=True, hidden=()):
        self.matplotlib = Path(folder) / "matplotlib"
        self.sandboxed, self.hidden = sandboxed, [Path(h) for h in hidden]
        # matplotlib's font list, made once: each kernel gets a copy in its own home.
        subprocess.run([sys.executable, "-c", "import matplotlib.font_manager"], check=True, timeout=120,
                       env={**os.environ, "MPLCONFIGDIR": str(self.matplotlib)}, stdout=subprocess.DEVNULL)

    def manager(self, root, workdir, limits):
        """A new kernel manager for one submission whose scratch folder is ``root`` and working
        folder ``workdir``: its kernel spec, connection file and IPC sockets all in ``root``."""
        root = Path(root)
        home = root / "home"
        env = self.environment(home)
        argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
        cpu = limits.startup + limits.timeout + limits.grading_timeout + 30
        if self.sandboxed:
            argv = sandbox.command(argv, root, env, self.hidden, cwd=workdir, cpu=cpu, memory=limits.memory,
                                   file_size=limits.file_size, processes=limits.processes)
        spec = root / "kernels" / KERNEL_NAME
        spec.mkdir(parents=True, exist_ok=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": argv, "display_name": "dqlesson grader", "language": "python", "interrupt_mode": "message"}))
        manager = AsyncKernelManager(kernel_name=KERNEL_NAME,
                                     kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(spec.parent)]),
                                     transport="ipc", ip=str(root / "ipc"), connection_file=str(root / "kernel.json"))
        return manager, env

    def environment(self, home):
        """The kernel's environment: PATH, PYTHONPATH and the locale of this one (the whole of it
        without a sandbox), one thread for numpy, no bytecode written, IPython's, matplotlib's
        and the temporary files in ``home``."""
        home = Path(home)
        (home / "tmp").mkdir(parents=True, exist_ok=True)
        shutil.copytree(self.matplotlib, home / "matplotlib")
        if self.sandboxed:
            env = {name: os.environ[name] for name in ("PATH", "PYTHONPATH", "LANG") if name in os.environ}
        else:
            env = dict(os.environ)
            env.pop("JPY_PARENT_PID", None)
        env.update(HOME=str(home), PYTHONDONTWRITEBYTECODE="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                   MKL_NUM_THREADS="1", IPYTHONDIR=str(home / "ipython"), TMPDIR=str(home / "tmp"),
                   MPLCONFIGDIR=str(home / "matplotlib"), PYDEVD_DISABLE_FILE_VALIDATION="1",
                   JUPYTER_RUNTIME_DIR=str(home / "runtime"))
        return env


def _code(source):
    return v4.new_code_cell(source)


async def run_submission(nb, workdir, root, hidden, kernels, limits, seed):
    """Run a student's notebook in a fresh kernel and record its answers.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook (version 4).
    workdir : pathlib.Path
        The kernel's working folder (a scratch copy of the student's folder).
    root : pathlib.Path
        The submission's scratch folder (holds ``workdir``, the kernel's home, its connection
        file and sockets, and the answers); the only folder the kernel may change.
    hidden : sequence of pathlib.Path
        Folders the kernel may not read (told by the audit hook; hidden by the sandbox).
    kernels : Kernels
        How kernels start.
    limits : Limits
        The time, output and resource limits.
    seed : int
        The seed of the joint values the student's methods are asked about.

    Returns
    -------
    Run
    """
    root = Path(root)
    answers = root / "answers.json"
    code = [cell for cell in nb.get("cells", []) if cell.get("cell_type") == "code"
            and isinstance(cell.get("source"), str) and cell["source"].strip()]
    fence = _code(f"import dqlesson.grading.guard as _dqlesson_guard\n"
                  f"_dqlesson_guard.install({str(root)!r}, {[str(h) for h in hidden]!r}, "
                  f"file_size={limits.file_size}, memory={limits.memory})\ndel _dqlesson_guard")
    grading = _code(f"import dqlesson.grading.record\ndqlesson.grading.record.record(globals(), {int(seed)}, "
                    f"{str(answers)!r})")
    cells = [fence, *(_code(cell["source"]) for cell in code), grading]
    run_nb = v4.new_notebook(cells=cells)
    manager, env = kernels.manager(root, workdir, limits)
    client = _Client(run_nb, manager, grading_index=len(cells) - 1, allow_errors=True,
                     interrupt_on_timeout=False, shutdown_kernel="immediate", startup_timeout=int(limits.startup),
                     iopub_timeout=4, record_timing=False, kernel_name=KERNEL_NAME)
    record = client.record
    record.sources = {i: cell["source"].strip().splitlines()[0][:60] for i, cell in enumerate(code, start=1)}

    async def execute(index, seconds):
        client.timeout = max(1, math.ceil(seconds))
        await client.async_execute_cell(cells[index], index, store_history=index not in (0, len(cells) - 1))

    graded = False
    try:
        await client.async_start_new_kernel(cwd=str(workdir), env=env, stdout=subprocess.DEVNULL,
                                            stderr=subprocess.DEVNULL)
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
                except Exception:  # noqa: BLE001 - it did not end: the kernel stays busy, nothing more runs
                    client.output_task.cancel()
                    record.grading_problem = (f"the cell went on running {INTERRUPT_WAIT:g} s after it was "
                                              f"interrupted (does it catch KeyboardInterrupt?), so it could not be graded")
                    return record
                break
            except DeadKernelError:
                record.died = index
                return record
        try:
            await execute(len(cells) - 1, limits.grading_timeout)
            graded = True
        except CellTimeoutError:
            record.grading_problem = f"the grading cell ran past its {limits.grading_timeout:g} s"
        except DeadKernelError:
            record.died = -1
        return record
    except (RuntimeError, TimeoutError, asyncio.TimeoutError) as e:   # the kernel did not start
        record.grading_problem = f"the kernel did not start: {type(e).__name__}: {e}"
        return record
    except Exception as e:  # noqa: BLE001 - whatever the kernel sent, it costs only this row
        record.grading_problem = f"the kernel's messages could not be read ({type(e).__name__})"
        return record
    finally:
        try:
            await client._async_cleanup_kernel()
        except Exception:  # noqa: BLE001 - the kernel is gone already
            pass
        if graded and record.grading_problem is None:   # read only once the kernel is gone
            try:
                record.result, record.grading_problem = load(str(answers))
            except Exception as e:  # noqa: BLE001 - whatever the kernel left, it costs only this row
                record.grading_problem = f"its answers could not be read ({type(e).__name__})"
