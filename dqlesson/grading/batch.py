r"""Grading a folder of submissions: one row per student, one feedback page per student.

:func:`grade_folder` finds the submissions (:func:`find_submissions`; links, FIFOs and devices
are named, never followed or read), runs each in a fresh kernel
(:func:`~dqlesson.grading.run.run_submission`), a few at a time, judges the answers it
recorded here with the homework's ``judge`` (:mod:`~dqlesson.grading.homeworks`) and turns them
into a :class:`Grade`: points per part (the homework's ``parts``), a status and the problems found. :func:`write_csv` and
:func:`feedback_page` write them out once every kernel is gone; the same input gives the same
bytes (rows sorted by student, no times, scratch paths and memory addresses masked; each
submission's joint values drawn from its own bytes, :func:`seed_of`). Names are made safe for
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
import os
import re
import shutil
import stat
import sys
import tempfile
import unicodedata
from pathlib import Path

import nbformat

from . import sandbox
from .homeworks import find_homework
from .review import flags
from .run import Kernels, Limits, run_submission

__all__ = ["STATUSES", "Submission", "Grade", "find_submissions", "grade_folder", "write_csv",
           "feedback_page", "write_feedback", "seed_of", "safe_text"]

#: The statuses a row can have, the most serious first; a row takes the first that applies.
STATUSES = ("no notebook", "several notebooks", "unreadable", "kernel died", "timed out", "not graded",
            "needs review", "refused", "output cut", "missing cells", "cell errors", "graded")

#: Bytes a notebook may have, and all the files of one submission together.
MAX_NOTEBOOK = 20_000_000
MAX_FOLDER = 100_000_000
#: Entries of a submission's folder looked at.
MAX_ENTRIES = 2000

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
    hidden entries passed over, at most :data:`MAX_ENTRIES`."""
    found = []
    for top, dirs, files in os.walk(folder, followlinks=False):
        for name in sorted(n for n in [*dirs, *files] if not n.startswith(".")):
            path = os.path.join(top, name)
            try:
                found.append((os.path.relpath(path, folder), os.lstat(path).st_mode))
            except OSError:     # gone meanwhile
                continue
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and not os.path.islink(os.path.join(top, d)))
        if len(found) > MAX_ENTRIES:
            break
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


def _judge_answers(homework, result, seed):
    """``(the Verdict on the recorded answers, None)``, or ``(None, why they could not be judged)``.

    Raises ValueError if the homework's judge gives points for other parts than its own, or
    more than a part is worth (a fault of the homework, not of the student)."""
    try:
        verdict = homework.judge({"main": result["answers"], "variations": []}, homework.questions(seed))
    except Exception as e:  # noqa: BLE001 - a forged or broken record costs only this row
        return None, f"its answers could not be read ({type(e).__name__}): nothing was graded"
    parts = homework.parts
    if set(verdict.points) != set(parts) or not all(0 <= verdict.points[p] <= parts[p] for p in parts):
        raise ValueError(f"homework {homework.key!r}: its judge gave the points {verdict.points}, "
                         f"not 0 to the most of each part of {dict(parts)}")
    return verdict, None


def _judge(submission, run, limits, scratch, parts, seed=0):
    """The Grade of a submission from its :class:`~dqlesson.grading.run.Run` (None: not run),
    its answers judged by the homework (whose ``parts`` these are) with ``seed``."""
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
        for line in run.review:
            problems.append(f"needs review: {line}")
            statuses.add("needs review")
    for report in reports:      # their messages quote the student's answers: made safe like the names
        report.title = safe_text(report.title, 200)
        report.rows[:] = [(safe_text(p, 60), safe_text(s, 20), safe_text(_clean(m, scratch))) for p, s, m in report.rows]
    status = next(s for s in STATUSES if s in statuses or s == "graded")
    return Grade(safe_text(submission.student, 120), safe_text(submission.relative, 200), points, status,
                 [safe_text(_clean(p, scratch)) for p in problems], reports, dict(parts))


def _prepare(submission, index, scratch, nb_bytes):
    """The scratch copy a submission runs in: ``(root, working folder, what was not copied)``.

    Only folders and regular files are copied (opened without following links or blocking,
    :data:`MAX_FOLDER` bytes in all); links, FIFOs and devices are named and left out."""
    root = scratch / f"{index:04d}"
    skipped = []
    if submission.folder is None:
        workdir = root / "work"
        workdir.mkdir(parents=True)
        (workdir / "homework.ipynb").write_bytes(nb_bytes)
        return root, workdir, skipped
    workdir = root / "work"
    workdir.mkdir(parents=True)
    budget = MAX_FOLDER
    for relative, mode in _walk(submission.folder):
        target = workdir / relative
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
    notebook = workdir / submission.notebook.relative_to(submission.folder)
    notebook.parent.mkdir(parents=True, exist_ok=True)
    notebook.write_bytes(nb_bytes)
    return root, notebook.parent, skipped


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


def seed_of(data):
    """The seed of the joint values a submission's methods are asked about: drawn from its bytes,
    so that each submission gets its own and the same folder gives the same grades."""
    return int.from_bytes(hashlib.sha256(b"dqlesson-grade\0" + data).digest()[:4], "big")


def _sources(nb):
    return [c["source"] for c in nb.get("cells", []) if c.get("cell_type") == "code" and isinstance(c.get("source"), str)
            and c["source"].strip()]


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


async def _grade_all(submissions, scratch, hidden, limits, jobs, progress, sandboxed, module, homework):
    kernels = Kernels(scratch, sandboxed, [*hidden, scratch])
    slots = asyncio.Semaphore(jobs)
    # the checks keep one time budget per process: answers are judged one submission at a time
    judging = concurrent.futures.ThreadPoolExecutor(1)

    async def one(index, submission):
        async with slots:
            run, seed = None, 0
            if submission.notebook is not None and submission.problem is None:
                nb, data, problem = _read(submission.notebook)
                if nb is None:
                    submission = dataclasses.replace(submission, problem=problem, status="unreadable")
                else:
                    seed = seed_of(data)
                    root, workdir, skipped = _prepare(submission, index, scratch, data)
                    try:
                        run = await asyncio.wait_for(
                            run_submission(nb, workdir, root, hidden, kernels, limits, seed, module),
                            limits.startup + limits.timeout + limits.grading_timeout + 60)
                        run.review, run.skipped = flags(_sources(nb)), skipped
                        if run.result is not None:      # in a thread, so that the other kernels' messages keep
                            run.judged, run.judge_problem = await asyncio.get_running_loop().run_in_executor(
                                judging, _judge_answers, homework, run.result, seed)   # flowing; one at a time
                    except asyncio.TimeoutError:
                        submission = dataclasses.replace(
                            submission, problem="the notebook could not be stopped within its time limit",
                            status="timed out")
                    finally:
                        shutil.rmtree(root, ignore_errors=True)
            grade = _judge(submission, run, limits, scratch, homework.parts, seed)
            if progress:
                progress.step(grade)
            return grade

    try:
        return await asyncio.gather(*(one(i, s) for i, s in enumerate(submissions)))
    finally:
        judging.shutdown()


def _course_files():
    """The repository's solutions and nbgrader course, if dqlesson runs from a checkout: hidden from kernels."""
    repository = Path(__file__).resolve().parents[2]
    return [p for p in (repository / "notebooks" / "solutions", repository / "course") if p.is_dir()]


def grade_folder(folder, *, homework="part1", jobs=None, limits=Limits(), progress=True, hidden=(), sandboxed=True):
    """Grade every submission in ``folder``.

    Parameters
    ----------
    folder : path
        The submissions (see :func:`find_submissions`).
    homework : str
        Which homework they are: a key of :data:`~dqlesson.grading.HOMEWORKS` or a module
        holding a ``HOMEWORK`` (:func:`~dqlesson.grading.find_homework`).
    jobs : int, optional
        How many notebooks run at once; the machine's cores by default.
    limits : Limits
        Time, output and resource limits per notebook.
    progress : bool
        Show a progress bar on stderr (once every kernel is gone).
    hidden : sequence of path
        More folders the notebooks may not read (``folder``, the repository's solutions and
        course always are).
    sandboxed : bool
        Run each kernel in bubblewrap (:mod:`~dqlesson.grading.sandbox`). False grades trusted
        work without it.

    Returns
    -------
    list of Grade
        One per submission, sorted by student.

    Raises
    ------
    RuntimeError
        If ``sandboxed`` and no bubblewrap sandbox can be made here (the message names the
        Debian package).
    ValueError
        If there is no such homework.
    """
    module, plugged = find_homework(homework)
    if sandboxed and sandbox.available():
        raise RuntimeError(sandbox.available())
    folder = Path(folder).resolve()
    submissions = find_submissions(folder)
    jobs = jobs or os.cpu_count() or 1
    with tempfile.TemporaryDirectory(prefix="dqlesson-grade-") as scratch:
        scratch = Path(scratch).resolve()
        bar = Progress(len(submissions)) if progress else None
        hidden = [folder, *(Path(h).resolve() for h in hidden), *_course_files()]
        work = _grade_all(submissions, scratch, hidden, limits, jobs, bar, sandboxed, module, plugged)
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


def feedback_page(grade):
    """The HTML page for one student: points per part, what went wrong, and the checks' reports
    exactly as the notebook shows them."""
    e = html.escape
    parts = "".join(f"<tr><td><code>{e(p)}</code></td><td>{grade.points[p]:g} / {worth:g}</td></tr>"
                    for p, worth in grade.parts.items())
    problems = ("<h2>What went wrong running the notebook</h2><ul>"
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


def _file_name(student):
    """The page's file name: the student's name in plain letters, digits and ._-, with a short
    hash of the whole name when that changed it (so that two names never share a page)."""
    plain = re.sub(r"[^A-Za-z0-9._-]+", "_", unicodedata.normalize("NFKD", student)).strip("._")[:80] or "student"
    if plain != student:
        plain += "-" + hashlib.sha256(student.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    return plain


def write_feedback(grades, folder):
    """Write one page per student into ``folder`` (``STUDENT.html``); returns their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths, used = [], set()
    for grade in grades:
        name = _file_name(grade.student)
        while name.lower() in used:
            name += "_"
        used.add(name.lower())
        path = folder / f"{name}.html"
        temporary = path.with_name(path.name + ".part")
        temporary.write_text(feedback_page(grade), encoding="utf-8")
        os.replace(temporary, path)
        paths.append(path)
    return paths
