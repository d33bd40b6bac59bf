r"""Grading a folder of submissions: one row per student, one feedback page per student.

:func:`grade_folder` finds the submissions (:func:`find_submissions`; links, FIFOs and devices
are named, never followed or read), runs each in a fresh kernel
(:func:`~dqgrade.run.run_submission`), a few at a time, judges the answers it
recorded here with the homework's ``judge`` (:mod:`~dqgrade.homeworks`) and turns them
into a :class:`Grade`: points per part (the homework's ``parts``), a status and the problems found. A
notebook whose code is the homework's exercise as handed out (:func:`is_untouched`) is not
run: its row has the status ``"untouched"`` and no points. :func:`write_csv` and
:func:`feedback_page` write them out once every kernel is gone; the same input gives the same
bytes (rows sorted by student, no times, scratch paths and memory addresses masked; each
submission's questions drawn from a secret of the grader's, :func:`secret_of`, fixed only when
the grader is given one). Names are made safe for
a terminal and a spreadsheet (:func:`safe_text`; a leading ``= + - @`` gets a ``'``).
"""
from __future__ import annotations

import asyncio
import concurrent.futures
import csv
import dataclasses
import hashlib
import html
import io
import multiprocessing
import os
import re
import secrets
import shutil
import stat
import sys
import tempfile
import unicodedata
from pathlib import Path

import nbformat

from . import _compat, sandbox
from .homeworks import course_notebooks, find_homework
from .review import flags
from .run import Kernels, Limits, run_submission

__all__ = ["STATUSES", "Submission", "Grade", "find_submissions", "grade_folder", "write_csv",
           "feedback_page", "write_feedback", "secret_of", "safe_text", "page_name", "page_names",
           "UNTOUCHED", "exercise_code", "is_untouched"]

#: The statuses a row can have, the most serious first; a row takes the first that applies.
STATUSES = ("no notebook", "several notebooks", "unreadable", "untouched", "kernel died", "timed out",
            "not graded", "needs review", "refused", "output cut", "missing cells", "cell errors", "graded")
#: The rows of these statuses were never run: their notebook is missing, unreadable or untouched.
_NOT_RUN = STATUSES[:STATUSES.index("kernel died")]

#: The problem of an untouched notebook (:func:`is_untouched`).
UNTOUCHED = ("the notebook is the homework as handed out: no code cell was changed, so it was not run "
             "and earns no points")

#: Bytes a notebook may have, and all the files of one submission together.
MAX_NOTEBOOK = 20_000_000
MAX_FOLDER = 100_000_000
#: Entries of a submission's folder looked at, and the deepest folder level.
MAX_ENTRIES = 2000
MAX_FOLDER_DEPTH = 32

#: A problem text is cut to this many characters.
PROBLEM_LENGTH = 240

_ADDRESS = re.compile(r"0x[0-9a-fA-F]{4,}")
#: IPython names a cell's code after a hash: "(4047176709.py, line 1)" says only the line.
_CELL_FILE = re.compile(r"\(\d+\.py, line (\d+)\)")


@dataclasses.dataclass(frozen=True)
class Submission:
    """One student's submission: ``student`` (a folder's or a file's name), the notebook
    (None if there is none, or not just one), the folder it runs in, and what is wrong."""

    student: str
    notebook: Path | None
    folder: Path | None
    relative: str
    problem: str | None = None
    status: str | None = None


@dataclasses.dataclass
class Grade:
    """One row of the grades: points per part, total, status, problems, the reports, and the
    homework's parts (``{part: points it is worth}``, the keys of ``points``)."""

    student: str
    notebook: str
    points: dict
    status: str
    problems: list
    reports: list = dataclasses.field(default_factory=list)
    parts: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        if set(self.parts) != set(self.points):
            raise ValueError(f"the points {self.points} are not for the parts {self.parts}")

    @property
    def total(self):
        return sum(self.points.values())


def _kind(mode):
    """What a file that is not a regular file or folder is, in words."""
    return ("a symbolic link" if stat.S_ISLNK(mode) else "a FIFO" if stat.S_ISFIFO(mode) else
            "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a socket" if stat.S_ISSOCK(mode) else
            "not a regular file")


def _walk(folder):
    """``(relative path, lstat mode)`` of the entries under ``folder``, links never followed,
    hidden entries passed over, at most :data:`MAX_ENTRIES`, at most :data:`MAX_FOLDER_DEPTH` levels
    deep (an iterative walk: no recursion for a folder nested a thousand deep)."""
    found, stack = [], [("", 0)]
    while stack and len(found) < MAX_ENTRIES:
        relative, depth = stack.pop()
        try:
            with os.scandir(os.path.join(folder, relative)) as entries:
                names = sorted(e.name for e in entries if not e.name.startswith("."))
        except OSError:     # gone meanwhile, or not readable
            continue
        folders = []
        for name in names:
            path = os.path.join(relative, name)
            try:
                mode = os.lstat(os.path.join(folder, path)).st_mode
            except OSError:
                continue
            found.append((path, mode))
            if stat.S_ISDIR(mode) and depth + 1 < MAX_FOLDER_DEPTH:
                folders.append((path, depth + 1))
        stack.extend(reversed(folders))
    return found[:MAX_ENTRIES]


def find_submissions(folder):
    """The submissions in ``folder``, sorted by student.

    Parameters
    ----------
    folder : path
        Holds ``STUDENT.ipynb`` files, or ``STUDENT/`` folders with one notebook each (at any
        depth; ``.ipynb_checkpoints`` and hidden entries are passed over). Nothing is followed
        or opened here: symbolic links, FIFOs and devices are named and refused.

    Returns
    -------
    list of Submission
    """
    folder = Path(folder)
    found = []
    for entry in sorted(folder.iterdir()):
        if entry.name.startswith("."):
            continue
        mode = os.lstat(entry).st_mode
        if stat.S_ISDIR(mode):
            entries = _walk(entry)
            notebooks = [relative for relative, m in entries if relative.endswith(".ipynb") and not stat.S_ISDIR(m)]
            relative = entry.name + "/"
            if not notebooks:
                found.append(Submission(entry.name, None, entry, relative, "the folder holds no notebook",
                                        "no notebook"))
            elif len(notebooks) > 1:
                found.append(Submission(entry.name, None, entry, relative,
                                        f"the folder holds several notebooks, so none was graded: {', '.join(notebooks)}",
                                        "several notebooks"))
            else:
                found.append(Submission(entry.name, entry / notebooks[0], entry, f"{entry.name}/{notebooks[0]}"))
        elif entry.suffix == ".ipynb" or stat.S_ISLNK(mode):
            found.append(Submission(entry.stem if entry.suffix == ".ipynb" else entry.name, entry, None, entry.name))
    names = [s.student for s in found]
    return sorted((dataclasses.replace(s, student=s.relative) if names.count(s.student) > 1 else s for s in found),
                  key=lambda s: (s.student, s.relative))


def _read_bytes(path, limit):
    """The bytes of the regular file ``path`` (opened without following a link or blocking), or
    ``(None, why not)`` for anything else or a file larger than ``limit``."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError as e:
        mode = os.lstat(path).st_mode if os.path.lexists(path) else None
        return None, (f"is {_kind(mode)}, not a file: not followed" if mode is not None and not stat.S_ISREG(mode)
                      else f"cannot be opened ({e.strerror})")
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            return None, f"is {_kind(info.st_mode)}, not a file: not read"
        if info.st_size > limit:
            return None, f"holds {info.st_size / 1e6:.3g} MB, more than the {limit / 1e6:.3g} MB allowed"
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            return None, f"holds more than the {limit / 1e6:.3g} MB allowed"
        return b"".join(chunks), None
    finally:
        os.close(fd)


def safe_text(text, length=None):
    """``text`` with no control characters (ANSI escapes, newlines, bidirectional marks) and at
    most ``length`` characters: safe to print on a terminal and to put into a CSV cell."""
    text = "".join(c if unicodedata.category(c)[0] != "C" else "?" for c in str(text))
    return text if length is None or len(text) <= length else text[:length - 1] + "…"


def _cell(text):
    """A CSV cell a spreadsheet shows as text: a leading = + - @ gets a ' (no formula)."""
    text = safe_text(text)
    return "'" + text if text[:1] in ("=", "+", "-", "@") else text


def _clean(text, scratch):
    """A message made the same from run to run: no scratch folder, no memory address, one line."""
    text = str(text).replace(str(scratch), "<scratch>")
    text = _CELL_FILE.sub(r"(line \1)", _ADDRESS.sub("0x…", " ".join(text.split())))
    return text if len(text) <= PROBLEM_LENGTH else text[:PROBLEM_LENGTH - 1] + "…"


def _megabytes(size):
    return f"{size / 1e6:.3g} MB"


def _judge_in_child(module, answers, questions, cpu, memory, pipe):
    """The judging process: its own CPU and memory limits, the verdict sent back pickled."""
    import resource  # POSIX only, as the sandbox the judge runs beside
    try:
        resource.setrlimit(resource.RLIMIT_CPU, (int(cpu), int(cpu) + 1))
        resource.setrlimit(resource.RLIMIT_AS, (int(memory), int(memory)))
        verdict = find_homework(module)[1].verdict(answers, questions)
        pipe.send(("verdict", verdict))
    except MemoryError:
        pipe.send(("problem", f"judging its answers took more than the {memory / 2**20:.0f} MiB allowed"))
    except (ValueError, KeyError, TypeError) as e:      # the homework's word for a malformed record
        pipe.send(("problem", f"its answers could not be read ({type(e).__name__}): nothing was graded"))
    except BaseException as e:  # noqa: BLE001 - a fault of the judge, or a record it did not foresee: this row only
        pipe.send(("problem", f"the judge failed on its answers ({type(e).__name__}): nothing was graded — a fault "
                              f"of the check or a forged record; look at the notebook"))
    finally:
        pipe.close()


def _context():
    """The processes that judge: forked from the grader, which has the homework loaded already
    (a spawned or forkserver process would import the caller's ``__main__`` again)."""
    return multiprocessing.get_context("fork")


def _judge_answers(module, homework, answers, questions, limits):
    """``(the Verdict on the answers, None)``, or ``(None, why they could not be judged)``, the
    homework's ``judge`` run in a process of its own with :attr:`Limits.judge_cpu` seconds of CPU
    time and :attr:`Limits.judge_memory` bytes (a forged long record stalls nobody else).

    Raises ValueError if the homework's judge gives points for other parts than its own, or
    more than a part is worth (a fault of the homework, not of the student)."""
    context = _context()
    receiver, sender = context.Pipe(duplex=False)
    process = context.Process(target=_judge_in_child, daemon=True,
                              args=(module, answers, questions, limits.judge_cpu, limits.judge_memory, sender))
    process.start()
    sender.close()
    try:
        # CPU time is the budget; the wall-clock wait only catches a process that sleeps
        if receiver.poll(4 * limits.judge_cpu + 30):
            kind, value = receiver.recv()
        else:
            kind, value = "problem", f"judging its answers took longer than {limits.judge_cpu:g} s of CPU time"
    except (EOFError, OSError):
        kind, value = "problem", (f"judging its answers took more than its {limits.judge_cpu:g} s of CPU time or "
                                  f"{limits.judge_memory / 2**20:.0f} MiB of memory")
    finally:
        receiver.close()
        process.kill()
        process.join(10)
    if kind != "verdict":
        return None, str(value)
    verdict, parts = value, homework.parts
    if set(verdict.points) != set(parts) or not all(0 <= verdict.points[p] <= parts[p] for p in parts):
        raise ValueError(f"homework {homework.key!r}: its judge gave the points {verdict.points}, "
                         f"not 0 to the most of each part of {dict(parts)}")
    return verdict, None


def _judge(submission, run, limits, scratch, parts, accepted=frozenset()):
    """The Grade of a submission from its :class:`~dqgrade.run.Run` (None: not run),
    its answers judged by the homework (whose ``parts`` these are). A row that needs review
    carries no points unless its student is one of ``accepted``."""
    points = dict.fromkeys(parts, 0)
    problems = [] if submission.problem is None else [submission.problem]
    statuses = set() if submission.status is None else {submission.status}
    reports = []
    if run is not None:
        def cell(number):
            return f"code cell {number} ({run.sources.get(number, '')!r})"

        if run.died is not None:
            where = ("before the first cell" if run.died == 0 else "in the grading cell" if run.died == -1
                     else f"in {cell(run.died)}")
            problems.append(f"the kernel died {where} (os._exit, a crash in C code, or out of memory); "
                            f"nothing could be graded after that")
            statuses.add("kernel died")
        if run.timed_out is not None:
            problems.append(f"{cell(run.timed_out)} ran past the time limit ({limits.timeout:g} s for all cells) "
                            f"and was interrupted; the cells after it did not run")
            statuses.add("timed out")
        for number, name, message in run.errors:
            problems.append(f"{cell(number)} raised {name}: {message}")
            statuses.add("cell errors")
        if run.output_bytes > limits.output:
            problems.append(f"printed {_megabytes(run.output_bytes)}, more than the {_megabytes(limits.output)} "
                            f"allowed (the output is not kept)")
            statuses.add("output cut")
        if run.grading_problem:
            problems.append(run.grading_problem)
        if run.malformed:
            problems.append(f"its kernel sent {run.malformed} malformed output message(s), ignored")
        result, judged = run.result, run.judged
        if run.judge_problem:
            problems.append(run.judge_problem)
        if judged is None:
            statuses.add("not graded")
        else:
            violations = result.get("violations", [])
            for what in violations[:10] if isinstance(violations, list) else []:
                problems.append(f"refused: {str(what)[:200]}")
                statuses.add("refused")
            for name in judged.missing:
                problems.append(f"{name} is not defined: the cell that makes it is missing or failed")
                statuses.add("missing cells")
            points.update(judged.points)
            reports = list(judged.reports)
        if run.skipped:
            problems.append(f"not copied into its scratch folder: {', '.join(run.skipped[:5])}")
        reasons = [*run.review, *(judged.review if judged is not None else [])]
        for line in reasons[:10]:
            problems.append(f"needs review: {line}")
        if reasons and submission.student in accepted:
            problems.append("accepted by the instructor after review")
        elif reasons:
            held = sum(points.values())
            points = dict.fromkeys(parts, 0)
            problems.append(f"held: {held:g} point(s) until the instructor accepts this row "
                            f"(--accept {submission.student})")
            statuses.add("needs review")
    for report in reports:      # their messages quote the student's answers: made safe like the names
        report.title = safe_text(report.title, 200)
        report.rows[:] = [(safe_text(p, 60), safe_text(s, 20), safe_text(_clean(m, scratch))) for p, s, m in report.rows]
    status = next(s for s in STATUSES if s in statuses or s == "graded")
    return Grade(safe_text(submission.student, 120), safe_text(submission.relative, 200), points, status,
                 [safe_text(_clean(p, scratch)) for p in problems], reports, dict(parts))


def _prepare(submission, root, nb_bytes):
    """The scratch copy of a submission's files, in ``root / "files"``: ``(that folder, the
    folder of its notebook, what was not copied)``.

    Only folders and regular files are copied (opened without following links or blocking,
    :data:`MAX_FOLDER` bytes in all); links, FIFOs and devices are named and left out."""
    files = root / "files"
    skipped = []
    files.mkdir(parents=True)
    if submission.folder is None:
        (files / "homework.ipynb").write_bytes(nb_bytes)
        return files, files, skipped
    budget = MAX_FOLDER
    for relative, mode in _walk(submission.folder):
        target = files / relative
        if stat.S_ISDIR(mode):
            target.mkdir(parents=True, exist_ok=True)
            continue
        data, problem = (None, f"is {_kind(mode)}") if not stat.S_ISREG(mode) else _read_bytes(
            submission.folder / relative, budget)
        if data is None:
            skipped.append(f"{relative} {problem.split(':')[0]}")
            continue
        budget -= len(data)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)
    notebook = files / submission.notebook.relative_to(submission.folder)
    notebook.parent.mkdir(parents=True, exist_ok=True)
    notebook.write_bytes(nb_bytes)
    return files, notebook.parent, skipped


def _read(path):
    """``(notebook (version 4), its bytes, None)``, or ``(None, None, why not)``."""
    data, problem = _read_bytes(path, MAX_NOTEBOOK)
    if data is None:
        return None, None, f"not a readable notebook: it {problem}"
    try:
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
    except Exception as e:  # noqa: BLE001 - anything wrong with the file is the row's problem
        return None, None, f"not a readable notebook: {type(e).__name__}: {e}"
    cells = nb.get("cells") if isinstance(nb, dict) else None
    if not isinstance(cells, list) or not all(isinstance(c, dict) for c in cells):
        return None, None, "not a readable notebook: it has no list of cells"
    return nb, data, None


def secret_of(secret, student):
    """The secret of one submission's questions: drawn fresh (:mod:`secrets`) when ``secret``
    is None, else derived from ``secret`` and the student's name (reproducible grading, for
    tests): never from the notebook's bytes, which its own code can read.

    >>> secret_of(7, "ann") == secret_of(7, "ann") != secret_of(7, "bob")
    True
    """
    if secret is None:
        return secrets.randbits(32)
    digest = hashlib.sha256(f"dqlesson-grade\0{int(secret)}\0{student}".encode("utf-8", "surrogatepass")).digest()
    return int.from_bytes(digest[:4], "big")


def _sources(nb):
    return [c["source"] for c in nb.get("cells", []) if c.get("cell_type") == "code" and isinstance(c.get("source"), str)
            and c["source"].strip()]


def _code(nb):
    """The sources of ``nb``'s non-blank code cells, each line without its trailing whitespace
    and no blank lines at the end."""
    return ["\n".join(line.rstrip() for line in source.rstrip().splitlines()) for source in _sources(nb)]


def exercise_code(homework):
    """The code of ``homework``'s exercise as handed out, ``notebooks/NOTEBOOK``
    (:func:`~dqgrade.homeworks.course_notebooks`), as :func:`is_untouched` compares it;
    None where that notebook is absent or unreadable (outside a checkout, or a homework plugged
    in from elsewhere): then no submission is found untouched."""
    nb = _read(course_notebooks(homework)[0])[0]
    return None if nb is None else _code(nb)


def is_untouched(nb, exercise):
    """Whether the notebook ``nb`` is the homework as handed out.

    Only the code counts: the non-blank code cells' sources, in order, each line's trailing
    whitespace and the blank lines at a cell's end left out. Outputs, execution counts,
    metadata (tags included), markdown and raw cells, and blank code cells never count as a
    change. Every other change does, in any code cell: a notebook whose only change is to a
    cell of given values (tagged ``given``), or a cell added, removed or moved, is run and
    graded as usual. The given cells count because a student may write code there too, and an
    untouched row is not run: a change taken for none would cost its points.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The submission, read as version 4.
    exercise : list of str or None
        The exercise's code, :func:`exercise_code`; None: no notebook is untouched.

    Returns
    -------
    bool

    Examples
    --------
    >>> from nbformat import v4
    >>> exercise = _code(v4.new_notebook(cells=[v4.new_code_cell("x = 1"), v4.new_code_cell("pass")]))
    >>> ran = v4.new_code_cell("x = 1  \\n", execution_count=3, outputs=[v4.new_output("stream", text="1")])
    >>> cells = [ran, v4.new_markdown_cell("mine"), v4.new_code_cell("pass")]
    >>> is_untouched(v4.new_notebook(cells=cells), exercise), is_untouched(v4.new_notebook(cells=cells[:2]), exercise)
    (True, False)
    """
    return exercise is not None and _code(nb) == exercise


class Progress:
    """A progress bar on ``stream``: redrawn in place on a terminal, a line per notebook elsewhere."""

    def __init__(self, total, stream=sys.stderr, width=30):
        self.total, self.done, self.stream, self.width = total, 0, stream, width
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def step(self, grade):
        self.done += 1
        filled = round(self.width * self.done / max(self.total, 1))
        bar = f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total}"
        line = f"{bar} {grade.student}: {grade.status}, {grade.total:g}/{sum(grade.parts.values()):g}"
        if self.tty:
            self.stream.write("\r" + line[:120].ljust(120) + ("\n" if self.done == self.total else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()


async def _grade_all(submissions, scratch, hidden, limits, jobs, progress, sandboxed, module, homework, secret,
                     accepted):
    modules = sorted({module, homework.answer.split(":")[0]})
    kernels = Kernels(scratch, sandboxed, [*hidden, scratch], homework.withheld, modules)
    exercise = exercise_code(homework)
    slots = asyncio.Semaphore(jobs)
    judging = concurrent.futures.ThreadPoolExecutor(jobs)
    loop = asyncio.get_running_loop()

    async def one(index, submission):
        async with slots:
            run = None
            root = scratch / f"{index:04d}"
            try:
                if submission.notebook is not None and submission.problem is None:
                    nb, data, problem = _read(submission.notebook)
                    if nb is None:
                        submission = dataclasses.replace(submission, problem=problem, status="unreadable")
                    elif is_untouched(nb, exercise):     # it earns nothing: not run, its row and page made
                        submission = dataclasses.replace(submission, problem=UNTOUCHED, status="untouched")
                    else:
                        root.mkdir(mode=0o700)
                        files, workdir, skipped = _prepare(submission, root, data)
                        if not sandboxed:
                            files = workdir
                        mine = secret_of(secret, submission.student)
                        questions = homework.questions(mine)
                        variations = list(homework.variations(mine))
                        run = await asyncio.wait_for(
                            run_submission(nb, files, root, kernels, limits, homework, questions, variations),
                            (1 + len(variations)) * (limits.startup + limits.timeout + limits.grading_timeout + 60))
                        run.review, run.skipped = flags(_sources(nb)), skipped
                        if run.result is not None:      # in a process of its own, bounded; in a thread here
                            answers = {"main": run.result["answers"], "variations": run.variations}
                            run.judged, run.judge_problem = await loop.run_in_executor(
                                judging, _judge_answers, module, homework, answers, questions, limits)
            except asyncio.TimeoutError:
                submission = dataclasses.replace(
                    submission, problem="the notebook could not be stopped within its time limit", status="timed out")
                run = None
            except ValueError as e:
                if "its judge gave the points" in str(e):   # the homework's fault: stop, naming it
                    raise
                submission = dataclasses.replace(submission, problem=f"it could not be graded ({type(e).__name__})",
                                                 status="not graded")
                run = None
            except Exception as e:  # noqa: BLE001 - every step for one submission fails inside its row
                submission = dataclasses.replace(submission, problem=f"it could not be graded ({type(e).__name__})",
                                                 status="not graded")
                run = None
            finally:
                _remove(root)
            try:
                grade = _judge(submission, run, limits, scratch, homework.parts, accepted)
            except Exception as e:  # noqa: BLE001 - a report that cannot be shown costs only its row
                grade = _judge(dataclasses.replace(submission, problem=f"its report could not be made "
                                                   f"({type(e).__name__})", status="not graded"),
                               None, limits, scratch, homework.parts, accepted)
            if progress:
                progress.step(grade)
            return grade

    try:
        return await asyncio.gather(*(one(i, s) for i, s in enumerate(submissions)))
    finally:
        judging.shutdown()


def _remove(root):
    """Remove a submission's scratch folder, whatever its kernel left in it."""
    if not os.path.lexists(root):
        return
    for top, dirs, _ in os.walk(root):
        for name in dirs:
            try:
                os.chmod(os.path.join(top, name), 0o700, follow_symlinks=False)
            except (OSError, NotImplementedError):
                pass
    shutil.rmtree(root, ignore_errors=True)


def _course_files():
    """The repository's solutions and nbgrader course, if dqlesson runs from a checkout: refused
    by the audit hook without a sandbox (in one they are absent anyway)."""
    repository = Path(__file__).resolve().parents[2]
    return [p for p in (repository / "notebooks" / "solutions", repository / "course") if p.is_dir()]


def grade_folder(folder, *, homework="part1", jobs=None, limits=Limits(), progress=True, hidden=(), sandboxed=True,
                 secret=None, accepted=()):
    """Grade every submission in ``folder``.

    Parameters
    ----------
    folder : path
        The submissions (see :func:`find_submissions`).
    homework : str
        Which homework they are: a key of :data:`~dqgrade.HOMEWORKS` or a module
        holding a ``HOMEWORK`` (:func:`~dqgrade.find_homework`).
    jobs : int, optional
        How many notebooks run at once; the machine's cores by default.
    limits : Limits
        Time, output and resource limits per notebook.
    progress : bool
        Show a progress bar on stderr (once every kernel is gone).
    hidden : sequence of path
        More folders the audit hook refuses to read without a sandbox (``folder``, the
        repository's solutions and course always are; in the sandbox nothing but what it
        names is there).
    sandboxed : bool
        Run each kernel in bubblewrap (:mod:`~dqgrade.sandbox`). False grades trusted
        work without it.
    secret : int, optional
        Makes the questions reproducible (:func:`secret_of`); by default each submission's
        secret is drawn fresh.
    accepted : collection of str
        Students whose rows the instructor reviewed and accepted: their points are not held.

    Returns
    -------
    list of Grade
        One per submission, sorted by student.

    Raises
    ------
    RuntimeError
        If ``sandboxed`` and no bubblewrap sandbox can be made here (the message names the
        Debian package), or this process's own limits cannot hold the kernels' (it names the limit),
        or the installed nbclient lacks what the grader relies on (:func:`dqgrade._compat.check`).
    ValueError
        If there is no such homework.
    """
    module, plugged = find_homework(homework)
    _compat.check()             # an nbclient that changed what the grader relies on stops here, saying what
    if sandboxed and sandbox.available():
        raise RuntimeError(sandbox.available())
    if sandboxed:
        sandbox.check_limits(limits.memory, limits.file_size, limits.processes,
                             limits.startup + limits.timeout + limits.grading_timeout + 30)
    folder = Path(folder).resolve()
    submissions = find_submissions(folder)
    jobs = jobs or os.cpu_count() or 1
    with tempfile.TemporaryDirectory(prefix="dqlesson-grade-") as scratch:
        scratch = Path(scratch).resolve()
        os.chmod(scratch, 0o700)
        bar = Progress(len(submissions)) if progress else None
        hidden = [folder, *(Path(h).resolve() for h in hidden), *_course_files()]
        work = _grade_all(submissions, scratch, hidden, limits, jobs, bar, sandboxed, module, plugged, secret,
                          frozenset(accepted))
        try:
            asyncio.get_running_loop()
        except RuntimeError:
            return asyncio.run(work)
        # called from a notebook, whose event loop is running: grade in a thread of its own
        with concurrent.futures.ThreadPoolExecutor(1) as thread:
            return thread.submit(asyncio.run, work).result()


def write_csv(grades, path, parts=None):
    """Write the grades to ``path``: student, notebook, a column per part, total, status, problems.

    Parameters
    ----------
    grades : list of Grade
        The rows, all of one homework.
    path : path
        The CSV file; written whole or not at all (a temporary file, then renamed).
    parts : mapping, optional
        The homework's parts (the columns); by default those of the grades.

    Raises
    ------
    ValueError
        If a grade is for other parts.
    """
    parts = list(parts if parts is not None else grades[0].parts if grades else ())
    for g in grades:
        if list(g.parts) != parts:
            raise ValueError(f"the grade of {g.student} is for the parts {list(g.parts)}, not {parts}")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["student", "notebook", *parts, "total", "status", "problems"])
    for g in grades:
        writer.writerow([_cell(g.student), _cell(g.notebook), *(f"{g.points[p]:g}" for p in parts), f"{g.total:g}",
                         g.status, _cell("; ".join(g.problems))])
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(path.name + ".part")
    temporary.write_text(buffer.getvalue(), encoding="utf-8")
    os.replace(temporary, path)


def _heading(status):
    """The heading of a feedback page's problems, for a row of ``status``: a graded row's (or
    one held for review) are notes, not faults."""
    return ("Notes from the grader" if status in ("graded", "needs review") else
            "Why the notebook was not run" if status in _NOT_RUN else "What went wrong running the notebook")


def feedback_page(grade):
    """The HTML page for one student: points per part, the problems found (if any, under a
    heading that fits the status, :func:`_heading`), and the checks' reports exactly as the
    notebook shows them."""
    e = html.escape
    parts = "".join(f"<tr><td><code>{e(p)}</code></td><td>{grade.points[p]:g} / {worth:g}</td></tr>"
                    for p, worth in grade.parts.items())
    problems = (f"<h2>{_heading(grade.status)}</h2><ul>"
                + "".join(f"<li>{e(p)}</li>" for p in grade.problems) + "</ul>") if grade.problems else ""
    reports = "".join(report._repr_html_() for report in grade.reports) or "<p>No check could be run.</p>"
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<title>Homework feedback: {e(grade.student)}</title>"
            "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td,th{padding:.2em .6em}</style>"
            f"</head><body><h1>Homework feedback: {e(grade.student)}</h1>"
            f"<p>Notebook <code>{e(grade.notebook)}</code>: <b>{grade.total:g} / {sum(grade.parts.values()):g}</b> "
            f"points ({e(grade.status)}).</p>"
            f"<table><thead><tr><th>part</th><th>points</th></tr></thead><tbody>{parts}</tbody></table>"
            f"{problems}<h2>The checks</h2>{reports}</body></html>\n")


_HASHED = re.compile(r"-[0-9a-f]{10}$")


def _plain(student):
    return re.sub(r"[^A-Za-z0-9._-]+", "_", unicodedata.normalize("NFKD", student)).strip("._")[:80] or "student"


def _hashed(student):
    return _plain(student) + "-" + hashlib.sha256(student.encode("utf-8", "surrogatepass")).hexdigest()[:10]


def page_name(student):
    """The page file name (without ``.html``) of a student, whatever the other students are called.

    A name in lower-case letters, digits and ``._-`` is its own page's name, unless it looks
    like a hashed name; every other name is made plain and gets a short hash of the whole name
    (``Bob`` and ``bob`` get two files even on a case-blind disk). No chosen name can take
    another student's page, and no student's page depends on the others' names.

    >>> page_name("ann"), page_name("Bob") == page_name("bob"), page_name(page_name("zoé")) == page_name("zoé")
    ('ann', False, False)
    """
    plain = _plain(student)
    return plain if plain == student == student.lower() and not _HASHED.search(student) else _hashed(student)


def page_names(students):
    """``{student: page_name(student)}``; raises ``ValueError`` should two hashed names meet
    (never seen: 40 bits of SHA-256)."""
    names = {student: page_name(student) for student in students}
    taken = [n.lower() for n in names.values()]
    if len(set(taken)) != len(taken):
        raise ValueError("two students' page names meet: " + ", ".join(sorted(n for n in taken if taken.count(n) > 1)))
    return names


def write_feedback(grades, folder):
    """Write one page per student into ``folder`` (``NAME.html``, :func:`page_names`); returns their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    names = page_names(g.student for g in grades)
    paths = []
    for grade in grades:
        path = folder / f"{names[grade.student]}.html"
        temporary = path.with_name(path.name + ".part")
        temporary.write_text(feedback_page(grade), encoding="utf-8")
        os.replace(temporary, path)
        paths.append(path)
    return paths
