"""Running one submission: a fresh kernel in its sandbox, the student's cells, the recording cell.

:func:`run_submission` executes a notebook with nbclient the way the student would (cell by
cell, errors allowed, so that a broken cell costs only what depends on it), between two cells
of the grader's own: the audit hook first (:mod:`dqlesson.grading.guard`, for friendly
messages), the recording of the answers last (:func:`dqlesson.grading.record.record`, which
calls the homework's ``record``). A cell past its time limit is interrupted by nbclient
(``interrupt_on_timeout``) and given INTERRUPT_WAIT seconds to end. The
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
from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbformat import v4

from . import sandbox
from ._compat import OutputCounter
from .record import load

__all__ = ["Limits", "Run", "Kernels", "run_submission"]

#: The name of the kernel spec the grader writes: this interpreter, ipykernel.
KERNEL_NAME = "dqlesson-grader"
#: Seconds an interrupted cell gets to end (and any cell, to send its last output after its reply).
INTERRUPT_WAIT = 5
#: The exception name of the reply nbclient gives for a cell interrupted at its time limit.
TIMED_OUT = "dqlesson-grader: past its time limit"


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
        The :class:`~dqlesson.homework.spec.Verdict` the homework's ``judge`` gave on ``result``
        (in the grader), or why it could not be judged.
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
    judged: object | None = None            # a Verdict
    judge_problem: str | None = None


def _size(content):
    """The size in characters of what an output message carries."""
    if "text" in content:
        return len(content["text"])
    if "traceback" in content:
        return sum(len(line) for line in content["traceback"])
    data = content.get("data", {})
    return sum(len(v) if isinstance(v, str) else len(json.dumps(v)) for v in data.values())


class _Client(OutputCounter):
    """nbclient that keeps no student output: it counts it and records the errors, and notes
    the cells nbclient interrupted at their time limit (:data:`TIMED_OUT` replies)."""

    def __init__(self, nb, km, grading_index, **kwargs):
        super().__init__(nb, km=km, on_cell_executed=self._executed, interrupt_on_timeout=True,
                         error_on_timeout={"ename": TIMED_OUT, "evalue": "", "traceback": []},
                         raise_on_iopub_timeout=True, iopub_timeout=INTERRUPT_WAIT, **kwargs)
        self.grading_index = grading_index
        self.record = Run()
        self.interrupted = set()

    def _executed(self, cell, cell_index, execute_reply):
        if (execute_reply or {}).get("content", {}).get("ename") == TIMED_OUT:
            self.interrupted.add(cell_index)      # its KeyboardInterrupt is no error of the student's
            self.record.errors[:] = [e for e in self.record.errors if e[0] != cell_index]

    def count(self, msg, cell_index):
        try:
            self._count(msg["msg_type"], msg["content"], cell_index)
        except Exception:  # noqa: BLE001 - a malformed message (sent raw by the student's code)
            self.record.malformed += 1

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
        if kind == "error" and len(self.record.errors) < 50:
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


async def _shut_down(client, manager):
    """Stop the client's channels and the kernel, with jupyter_client's public API."""
    if client.kc is not None:
        client.kc.stop_channels()
    try:
        if await manager.is_alive():
            await manager.shutdown_kernel(now=True)
    finally:
        await manager.cleanup_resources()


async def run_submission(nb, workdir, root, hidden, kernels, limits, seed, homework="dqlesson.homework.part1"):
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
        The seed of the questions the student's code is asked (joint values, say).
    homework : str
        The module whose ``HOMEWORK`` records the answers in the kernel.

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
                    f"{str(answers)!r}, {str(homework)!r})")
    cells = [fence, *(_code(cell["source"]) for cell in code), grading]
    run_nb = v4.new_notebook(cells=cells)
    manager, env = kernels.manager(root, workdir, limits)
    client = _Client(run_nb, manager, grading_index=len(cells) - 1, allow_errors=True, shutdown_kernel="immediate",
                     startup_timeout=int(limits.startup), record_timing=False, kernel_name=KERNEL_NAME)
    record = client.record
    record.sources = {i: cell["source"].strip().splitlines()[0][:60] for i, cell in enumerate(code, start=1)}

    async def execute(index, seconds):
        """Run cell ``index`` within ``seconds``: False if nbclient interrupted it at that limit
        (it then ended), CellTimeoutError if it did not end :data:`INTERRUPT_WAIT` s after that."""
        client.timeout = max(1, math.ceil(seconds))
        start = time.monotonic()
        try:
            await client.async_execute_cell(cells[index], index, store_history=index not in (0, len(cells) - 1))
        except CellTimeoutError:
            if time.monotonic() - start >= client.timeout:
                raise
            return True          # its last output came late: it ended, its output count may be short
        return index not in client.interrupted

    graded = False
    try:
        await client.async_start_new_kernel(cwd=str(workdir), env=env, stdout=subprocess.DEVNULL,
                                            stderr=subprocess.DEVNULL)
        await client.async_start_new_kernel_client()
        try:
            if not await execute(0, limits.startup):
                record.grading_problem = f"the fence did not run within {limits.startup:g} s"
                return record
        except CellTimeoutError:
            record.grading_problem = f"the fence did not run within {limits.startup:g} s"
            return record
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
                if not await execute(index, remaining):   # interrupted at the limit; it ended with KeyboardInterrupt
                    record.timed_out = index
                    break
            except CellTimeoutError:     # it caught the KeyboardInterrupt: the kernel stays busy, nothing more runs
                record.timed_out = index
                record.grading_problem = (f"the cell went on running {INTERRUPT_WAIT:g} s after it was "
                                          f"interrupted (does it catch KeyboardInterrupt?), so it could not be graded")
                return record
            except DeadKernelError:
                record.died = index
                return record
        try:
            graded = await execute(len(cells) - 1, limits.grading_timeout)
        except CellTimeoutError:
            pass
        except DeadKernelError:
            record.died = -1
        if not graded and record.died is None:
            record.grading_problem = f"the grading cell ran past its {limits.grading_timeout:g} s"
        return record
    except (RuntimeError, TimeoutError, asyncio.TimeoutError) as e:   # the kernel did not start
        record.grading_problem = f"the kernel did not start: {type(e).__name__}: {e}"
        return record
    except Exception as e:  # noqa: BLE001 - whatever the kernel sent, it costs only this row
        record.grading_problem = f"the kernel's messages could not be read ({type(e).__name__})"
        return record
    finally:
        try:
            await _shut_down(client, manager)
        except Exception:  # noqa: BLE001 - the kernel is gone already
            pass
        if graded and record.grading_problem is None:   # read only once the kernel is gone
            try:
                record.result, record.grading_problem = load(str(answers))
            except Exception as e:  # noqa: BLE001 - whatever the kernel left, it costs only this row
                record.grading_problem = f"its answers could not be read ({type(e).__name__})"
