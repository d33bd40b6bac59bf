"""Running one submission: fresh kernels in their sandboxes, the student's cells, the questions.

:func:`run_submission` executes a notebook with nbclient the way the student would (cell by
cell, errors allowed, so that a broken cell costs only what depends on it), after one cell of
the grader's own (the audit hook, :mod:`dqgrade.guard`, for friendly messages). Then
it asks the homework's questions: its own execute request (:func:`dqgrade.record.ask_code`)
carries them into the kernel and the reply carries the answers back, bounded in size. For each
of the homework's variations it runs the student's cells once more, in a fresh kernel, with the
task's given values replaced (:func:`with_given`), and asks again with the variation. A cell
past its time limit is interrupted by nbclient (``interrupt_on_timeout``) and given
INTERRUPT_WAIT seconds to end.

Each kernel (:class:`Kernels`) runs in bubblewrap (:mod:`~dqgrade.sandbox`), reached
through IPC sockets in a connection folder only its namespace sees; the grader's sockets take
no message larger than :attr:`Limits.message` (zmq's ``MAXMSGSIZE``: a larger one is dropped
before it is read) and queue few (``RCVHWM``). It keeps no output of the student's, only its
size and the errors (their exception's name and a short message), ignores malformed messages;
what it returns (:class:`Run`) says what happened, never raises for anything the notebook does.
"""
from __future__ import annotations

import ast
import asyncio
import dataclasses
import json
import math
import os
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import zmq
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import AsyncKernelManager
from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbformat import v4

from . import sandbox
from ._compat import OutputCounter
from .record import REPLY_NAME, ask_code, parse

__all__ = ["Limits", "Run", "Kernels", "run_submission", "with_given"]

#: The name of the kernel spec the grader writes: this interpreter, ipykernel.
KERNEL_NAME = "dqlesson-grader"
#: Seconds an interrupted cell gets to end (and any cell, to send its last output after its reply).
INTERRUPT_WAIT = 5
#: Messages queued per socket of the grader's (zmq ``RCVHWM``).
QUEUED = 64
#: Characters kept of a cell's exception name and of its message.
ERROR_NAME, ERROR_MESSAGE = 60, 80
#: The exception name of the reply nbclient gives for a cell interrupted at its time limit.
TIMED_OUT = "dqlesson-grader: past its time limit"
#: Bytes kept of what a kernel writes to its standard error (the rest is read and dropped).
STDERR_KEPT = 4096


class _StderrHead:
    """A pipe for a kernel's standard error, drained by a thread that keeps its first
    :data:`STDERR_KEPT` bytes: what the sandbox, prlimit or Python said when a kernel did not start
    (the kernel's own output goes to the notebook's messages; this is what comes before them)."""

    def __init__(self):
        self.fd, write = os.pipe()
        self.write = write
        self.kept = bytearray()
        self.thread = threading.Thread(target=self._drain, daemon=True)
        self.thread.start()

    def _drain(self):
        with open(self.fd, "rb", buffering=0) as pipe:
            while chunk := pipe.read(65536):
                if len(self.kept) < STDERR_KEPT:
                    self.kept += chunk[:STDERR_KEPT - len(self.kept)]

    def started(self):
        """Close the grader's copy of the write end (the kernel holds its own)."""
        if self.write is not None:
            os.close(self.write)
            self.write = None

    def last_line(self, wait=1.0):
        """The last non-empty line written so far (after up to ``wait`` s for the pipe to close), or ''."""
        self.started()
        self.thread.join(wait)
        lines = [line.strip() for line in bytes(self.kept).decode("utf-8", "replace").splitlines() if line.strip()]
        return lines[-1][:200] if lines else ""


@dataclasses.dataclass(frozen=True)
class Limits:
    """What one submission may take.

    Attributes
    ----------
    timeout : float
        Seconds for all of the student's cells together.
    grading_timeout : float
        Seconds for the grading cell (the checks bound each call into the student's code by
        themselves, :data:`~dqlesson.homework.fault.CALL_CPU_LIMIT`).
    output : int
        Bytes of output (text, images, errors) the student's cells may print; beyond it the
        output is dropped and the row says so.
    file_size, memory : int
        Bytes: the largest file the kernel may write, and its address space.
    processes : int
        Processes and threads the kernel's user may have (in the sandbox).
    startup : float
        Seconds for the kernel to start.
    disk, tmp : int
        Bytes of the kernel's home and working folder, and of its ``/tmp`` (size-capped tmpfs
        in the sandbox: memory of the machine's, so one submission holds at most
        ``memory + disk + tmp`` and 1 MiB of ``/dev/shm``).
    message : int
        Bytes of one message part the grader takes from a kernel (larger ones are dropped
        unread), and :data:`QUEUED` messages at most are queued per socket.
    judge_cpu, judge_memory : float, int
        CPU seconds and bytes of address space of the process that judges one submission.
    """

    timeout: float = 120.0
    grading_timeout: float = 60.0
    output: int = 1_000_000
    file_size: int = 50_000_000
    memory: int = 4 * 2**30
    processes: int = 256
    startup: float = 60.0
    disk: int = 200_000_000
    tmp: int = 64_000_000
    message: int = 20_000_000
    judge_cpu: float = 60.0
    judge_memory: int = 2 * 2**30


@dataclasses.dataclass
class Run:
    """What happened when one submission ran.

    Attributes
    ----------
    result : dict or None
        The student's answers (read by :func:`~dqgrade.record.parse`), or None if the grading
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
        Lines of the student's source that need an instructor's review (:mod:`~dqgrade.review`).
    skipped : list of str
        Entries of the student's folder not copied (links, FIFOs, devices, too large).
    variations : list
        The answers of each variation's run (None where that run gave none).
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
    variations: list = dataclasses.field(default_factory=list)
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

    def __init__(self, nb, km, record, grading_index=-1, **kwargs):
        super().__init__(nb, km=km, on_cell_executed=self._executed, interrupt_on_timeout=True,
                         error_on_timeout={"ename": TIMED_OUT, "evalue": "", "traceback": []},
                         raise_on_iopub_timeout=True, iopub_timeout=INTERRUPT_WAIT, **kwargs)
        self.grading_index = grading_index
        self.record = record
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
        def text(key, length=300):
            return str(content.get(key, ""))[:length]

        if cell_index == self.grading_index:
            if kind == "error":
                self.record.grading_problem = f"the grading cell raised {text('ename')}: {text('evalue')}"
            return
        if cell_index == 0:   # the guard
            if kind == "error":
                self.record.grading_problem = f"the guard cell failed: {text('ename')}: {text('evalue')}"
            return
        self.record.output_bytes += _size(content)
        if kind == "error" and len(self.record.errors) < 50:
            name = "".join(c for c in text("ename", ERROR_NAME) if c.isidentifier() or c in ".0123456789")
            self.record.errors.append((cell_index, name or "an exception", text("evalue", ERROR_MESSAGE)))




class Kernels:
    """How the batch's kernels start: this interpreter's ipykernel, in a sandbox or not.

    Parameters
    ----------
    folder : pathlib.Path
        The batch's private scratch folder (the matplotlib font list and the grading copy of the
        package are made there once).
    sandboxed : bool
        Run each kernel in bubblewrap (:mod:`~dqgrade.sandbox`); False grades trusted
        work without it (the audit hook of :mod:`~dqgrade.guard` then names what it refuses).
    hidden : sequence of pathlib.Path
        Folders the audit hook refuses to read (told without a sandbox; in it they are absent).
    withheld : sequence of str
        dqlesson's modules left out of the grading copy (the homework's ``withheld``).
    modules : sequence of str
        Modules outside dqlesson the kernel imports (an instructor's own homework), copied too.
    """

    def __init__(self, folder, sandboxed=True, hidden=(), withheld=(), modules=()):
        folder = Path(folder)
        self.matplotlib = folder / "matplotlib"
        self.sandboxed, self.hidden = sandboxed, [Path(h) for h in hidden]
        # matplotlib's font list, made once: each kernel gets a copy in its own home.
        subprocess.run([sys.executable, "-c", "import matplotlib.font_manager"], check=True, timeout=120,
                       env={**os.environ, "MPLCONFIGDIR": str(self.matplotlib)}, stdout=subprocess.DEVNULL)
        self.package = None
        if sandboxed:
            self.package = sandbox.grading_copy(folder / "package", withheld, modules)
            shutil.copytree(self.matplotlib, self.package / "_matplotlib_fonts")   # not a package name

    def manager(self, connection, submission, limits, home=None):
        """A new kernel manager whose connection file and IPC sockets are in the folder
        ``connection`` (the only folder of the grader's the kernel sees); ``submission`` holds
        the student's files (copied into the kernel's working folder before it starts).
        Without a sandbox, ``home`` is the kernel's home and ``submission`` its working folder."""
        connection = Path(connection)
        connection.mkdir(mode=0o700, parents=True, exist_ok=True)
        cpu = limits.startup + limits.timeout + limits.grading_timeout + 30
        if self.sandboxed:
            home = Path(sandbox.HOME)
            env = self.environment(home)
            boot = ("import os, shutil, sys\n"
                    f"shutil.copytree({sandbox.PACKAGE_DIR + '/_matplotlib_fonts'!r}, {str(home / 'matplotlib')!r})\n"
                    f"os.makedirs({str(home / 'tmp')!r})\n"
                    f"if os.path.isdir({sandbox.SUBMISSION_DIR!r}):\n"
                    f"    shutil.copytree({sandbox.SUBMISSION_DIR!r}, '.', dirs_exist_ok=True)\n"
                    "os.execv(sys.executable, [sys.executable, '-m', 'ipykernel_launcher', '-f', sys.argv[1]])\n")
            argv = sandbox.command([sys.executable, "-c", boot, "{connection_file}"], connection, env,
                                   package=self.package, submission=submission, cpu=cpu, memory=limits.memory,
                                   file_size=limits.file_size, processes=limits.processes, disk=limits.disk,
                                   tmp=limits.tmp)
            cwd = connection
        else:
            env = self.environment(Path(home))
            (Path(home) / "tmp").mkdir(parents=True, exist_ok=True)
            shutil.copytree(self.matplotlib, Path(home) / "matplotlib", dirs_exist_ok=True)
            argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
            cwd = submission
        spec = connection.parent / f"{connection.name}-spec" / KERNEL_NAME
        spec.mkdir(parents=True, exist_ok=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": argv, "display_name": "dqlesson grader", "language": "python", "interrupt_mode": "message"}))
        manager = AsyncKernelManager(kernel_name=KERNEL_NAME,
                                     kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(spec.parent)]),
                                     transport="ipc", ip=str(connection / "ipc"),
                                     connection_file=str(connection / "kernel.json"))
        return manager, env, cwd

    def environment(self, home):
        """The kernel's environment: PATH and the locale of this one (the whole of it without a
        sandbox), PYTHONPATH the grading copy, one thread for numpy, no bytecode written,
        IPython's, matplotlib's and the temporary files in ``home``."""
        home = Path(home)
        if self.sandboxed:
            env = {name: os.environ[name] for name in ("PATH", "LANG") if name in os.environ}
            env["PYTHONPATH"] = sandbox.PACKAGE_DIR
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


def _given_names(node):
    """The plain names a top-level statement assigns."""
    targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(
        node, (ast.AnnAssign, ast.AugAssign)) else []
    names, stack = set(), list(targets)
    while stack:
        target = stack.pop()
        if isinstance(target, ast.Name):
            names.add(target.id)
        elif isinstance(target, (ast.Tuple, ast.List)):
            stack.extend(target.elts)
    return names


def with_given(source, given, tagged=False):
    """A code cell's ``source`` with the task's given values replaced.

    The values are set right after each top-level statement of the cell that assigns one of
    the given names (so that what the cell computes from them afterwards uses the new ones),
    and at the end of a cell tagged ``given`` (whatever else it does). A cell that does not
    parse, or assigns none of them, is left as it is.

    Parameters
    ----------
    source : str
        The cell's code.
    given : dict
        ``{name: JSON value}``.
    tagged : bool
        Whether the cell carries the tag ``given``.

    Returns
    -------
    str

    >>> print(with_given("q0 = [0, 1]\\nq1 = 2 * q0[1]", {"q0": [3, 4]}))
    q0 = [0, 1]
    q0 = __import__('json').loads('[3, 4]')
    q1 = 2 * q0[1]
    """
    def assignment(names):
        return "\n".join(f"{name} = __import__('json').loads({json.dumps(given[name])!r})" for name in sorted(names))

    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return source
    lines = source.splitlines()
    inserts = {}
    for node in tree.body:
        names = _given_names(node) & set(given)
        if names:
            inserts[node.end_lineno] = inserts.get(node.end_lineno, set()) | names
    if not inserts and not tagged:
        return source
    out = []
    for number, line in enumerate(lines, start=1):
        out.append(line)
        if number in inserts:
            out.append(assignment(inserts[number]))
    if tagged:
        out.append(assignment(given))
    return "\n".join(out)


async def _shut_down(client, manager):
    """Stop the client's channels and the kernel, with jupyter_client's public API."""
    if client.kc is not None:
        client.kc.stop_channels()
    try:
        if await manager.is_alive():
            await manager.shutdown_kernel(now=True)
    finally:
        await manager.cleanup_resources()


def _lock(connection):
    """The connection folder made unwritable for the kernel once its sockets are bound: as root,
    the folder and the connection file belong to nobody (the kernel, root mapped into its
    namespace, owns nothing there and cannot change that)."""
    if os.geteuid() == 0:
        for path in (connection / "kernel.json", connection):
            os.chown(path, 65534, 65534)
    os.chmod(connection / "kernel.json", 0o444)
    os.chmod(connection, 0o555)


def _unlock(connection):
    if os.geteuid() == 0 and connection.exists():
        os.chown(connection, 0, 0)
    if connection.exists():
        os.chmod(connection, 0o700)


async def _ask(client, code, limits):
    """Send ``code`` as the grader's own execute request, and read the answers from its reply."""
    kc = client.kc
    msg_id = kc.execute(code, silent=False, store_history=False, user_expressions={"answer": REPLY_NAME},
                        allow_stdin=False, stop_on_error=False)
    deadline = time.monotonic() + limits.grading_timeout
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return None, (f"the questions were not answered within {limits.grading_timeout:g} s (or the answers "
                          f"were larger than the {limits.message} bytes a message may have)")
        try:
            reply = await kc.shell_channel.get_msg(timeout=remaining)
        except Exception:  # noqa: BLE001 - queue.Empty or a malformed message: wait on
            continue
        if not isinstance(reply, dict) or reply.get("parent_header", {}).get("msg_id") != msg_id:
            continue
        content = reply.get("content") or {}
        if content.get("status") != "ok":
            name = "".join(c for c in str(content.get("ename", ""))[:ERROR_NAME] if c.isidentifier())
            return None, f"answering the questions raised {name or 'an exception'}"
        expression = (content.get("user_expressions") or {}).get("answer") or {}
        if expression.get("status") != "ok":
            name = "".join(c for c in str(expression.get("ename", ""))[:ERROR_NAME] if c.isidentifier())
            return None, f"the answers could not be read ({name or 'none given'})"
        return parse((expression.get("data") or {}).get("text/plain"))


async def _run_kernel(cells, connection, submission, kernels, limits, record, question_code, home=None,
                      own=None):
    """Run the grader's guard and the student's ``cells`` in a fresh kernel, then ask.

    ``own`` is the folder the audit hook lets it change (the kernel's home in the sandbox).
    Returns the envelope of answers or None (``record`` then says why)."""
    guard = _code(f"import dqgrade.guard as _dqlesson_guard\n"
                  f"_dqlesson_guard.install({str(own or sandbox.HOME)!r}, "
                  f"{[str(h) for h in kernels.hidden]!r}, file_size={limits.file_size}, memory={limits.memory})\n"
                  f"del _dqlesson_guard")
    cells = [guard, *cells]
    manager, env, cwd = kernels.manager(connection, submission, limits, home=home)
    context = zmq.asyncio.Context()
    context.setsockopt(zmq.MAXMSGSIZE, int(limits.message))
    context.setsockopt(zmq.RCVHWM, QUEUED)
    client = _Client(v4.new_notebook(cells=cells), manager, record, allow_errors=True,
                     shutdown_kernel="immediate", startup_timeout=int(limits.startup), record_timing=False,
                     kernel_name=KERNEL_NAME)

    async def execute(index, seconds):
        """Run cell ``index`` within ``seconds``: False if nbclient interrupted it at that limit
        (it then ended), CellTimeoutError if it did not end :data:`INTERRUPT_WAIT` s after that."""
        client.timeout = max(1, math.ceil(seconds))
        start = time.monotonic()
        try:
            await client.async_execute_cell(cells[index], index, store_history=index != 0)
        except CellTimeoutError:
            if time.monotonic() - start >= client.timeout:
                raise
            return True          # its last output came late: it ended, its output count may be short
        return index not in client.interrupted

    stderr = _StderrHead()
    try:
        await client.async_start_new_kernel(cwd=str(cwd), env=env, stdout=subprocess.DEVNULL, stderr=stderr.write)
        stderr.started()
        client.kc = manager.client(context=context)      # a context of our own: its sockets' limits
        client.kc.start_channels()
        await client.kc.wait_for_ready(timeout=limits.startup)
        client.kc.allow_stdin = False
        if kernels.sandboxed:
            _lock(Path(connection))
        try:
            if not await execute(0, limits.startup):
                record.grading_problem = f"the guard cell did not run within {limits.startup:g} s"
                return None
        except CellTimeoutError:
            record.grading_problem = f"the guard cell did not run within {limits.startup:g} s"
            return None
        except DeadKernelError:
            record.died = 0
            return None
        deadline = time.monotonic() + limits.timeout
        for index in range(1, len(cells)):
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
                return None
            except DeadKernelError:
                record.died = index
                return None
        if not await manager.is_alive():
            record.died = -1
            return None
        answers, problem = await _ask(client, question_code, limits)
        if problem:
            record.grading_problem = problem
            if not await manager.is_alive():
                record.died = -1
        return answers
    except (RuntimeError, TimeoutError, asyncio.TimeoutError) as e:   # the kernel did not start
        said = stderr.last_line()
        record.grading_problem = f"the kernel did not start: {type(e).__name__}" + (
            f" (the last line on its stderr: {said!r})" if said else "")
        return None
    except Exception as e:  # noqa: BLE001 - whatever the kernel sent, it costs only this row
        record.grading_problem = f"the kernel's messages could not be read ({type(e).__name__})"
        return None
    finally:
        try:
            await _shut_down(client, manager)
        except Exception:  # noqa: BLE001 - the kernel is gone already
            pass
        context.destroy(linger=0)
        stderr.started()
        _unlock(Path(connection))


async def run_submission(nb, submission, root, kernels, limits, homework, questions, variations=()):
    """Run a student's notebook in fresh kernels and ask its homework's questions.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook (version 4).
    submission : pathlib.Path
        The scratch copy of the student's folder (the kernel's working folder is made from it).
    root : pathlib.Path
        The submission's own private folder of the grader's (connection folders, and the home
        of a kernel without a sandbox).
    kernels : Kernels
        How kernels start.
    limits : Limits
        The time, output and resource limits.
    homework : Homework
        Its ``answer`` is asked in the kernel.
    questions : dict
        The questions (drawn from the grader's secret).
    variations : sequence of dict
        The homework's variations (``{"given": {name: value}}``): a run of the student's cells each.

    Returns
    -------
    Run
        ``result`` the main run's envelope (or None), ``variations`` the answers of each
        variation's run (None where it gave none).
    """
    root = Path(root)
    code = [cell for cell in nb.get("cells", []) if cell.get("cell_type") == "code"
            and isinstance(cell.get("source"), str) and cell["source"].strip()]
    record = Run()
    record.sources = {i: cell["source"].strip().splitlines()[0][:60] for i, cell in enumerate(code, start=1)}
    sandboxed = kernels.sandboxed
    home = None if sandboxed else root / "home"
    work = submission
    cells = [_code(cell["source"]) for cell in code]
    record.result = await _run_kernel(cells, root / "k0", submission, kernels, limits, record,
                                      ask_code(homework.answer, questions), home=home, own=None if sandboxed else root)
    for number, variation in enumerate(variations, start=1):
        given = (variation or {}).get("given") or {}
        changed = [_code(with_given(cell["source"], given, "given" in (cell.get("metadata", {}).get("tags") or [])))
                   for cell in code]
        if not sandboxed:
            work = root / f"work{number}"
            shutil.copytree(submission, work)
        again = Run()
        envelope = await _run_kernel(changed, root / f"k{number}", work, kernels, limits, again,
                                     ask_code(homework.answer, dict(questions, variation=variation)), home=home,
                                     own=None if sandboxed else root)
        record.variations.append(None if envelope is None else envelope["answers"])
    return record
