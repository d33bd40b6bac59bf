r"""Grading a folder of submissions: one row per student, one feedback page per student.

:func:`grade_folder` finds the submissions (:func:`find_submissions`), runs each in a fresh
kernel (:func:`~dqlesson.grading.run.run_submission`), a few at a time, and turns what came
back into a :class:`Grade`: points per part (:data:`PARTS`), a status and the problems found.
:func:`write_csv` and :func:`feedback_page` write them out; the same input gives the same
bytes (rows sorted by student, no times, scratch paths and memory addresses masked).
"""
from __future__ import annotations

import asyncio
import concurrent.futures
import csv
import dataclasses
import html
import io
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

import nbformat

from ..homework.report import FAILED, PASSED, CheckReport
from .run import Kernels, Limits, run_submission

__all__ = ["PARTS", "STATUSES", "Submission", "Grade", "find_submissions", "grade_folder", "write_csv",
           "feedback_page", "write_feedback"]

#: The parts graded and their points: the rows of the class check, and the controller run
#: (all rows of its check passed). nbgrader's release notebook gives the same points.
PARTS = {"constructor": 1, "fkm": 3, "translation_jacobian": 3, "plot": 1, "controller": 2}

#: The statuses a row can have, the most serious first; a row takes the first that applies.
STATUSES = ("no notebook", "several notebooks", "unreadable", "kernel died", "timed out", "not graded",
            "refused", "output cut", "missing cells", "cell errors", "graded")

#: The report rows that give each part's points (the class check), and the report of each.
_ROBOT_PARTS = ("constructor", "fkm", "translation_jacobian", "plot")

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
    """One row of the grades: points per part, total, status, problems, and the reports."""

    student: str
    notebook: str
    points: dict
    status: str
    problems: list
    reports: list = dataclasses.field(default_factory=list)

    @property
    def total(self):
        return sum(self.points.values())


def find_submissions(folder):
    """The submissions in ``folder``, sorted by student.

    Parameters
    ----------
    folder : path
        Holds ``STUDENT.ipynb`` files, or ``STUDENT/`` folders with one notebook each (at any
        depth; ``.ipynb_checkpoints`` and hidden entries are passed over).

    Returns
    -------
    list of Submission
    """
    folder = Path(folder)
    found = []
    for entry in sorted(folder.iterdir()):
        if entry.name.startswith("."):
            continue
        if entry.is_file() and entry.suffix == ".ipynb":
            found.append(Submission(entry.stem, entry, None, entry.name))
        elif entry.is_dir():
            notebooks = sorted(p for p in entry.rglob("*.ipynb")
                               if not any(part.startswith(".") for part in p.relative_to(entry).parts))
            relative = entry.name + "/"
            if not notebooks:
                found.append(Submission(entry.name, None, entry, relative, "the folder holds no notebook",
                                        "no notebook"))
            elif len(notebooks) > 1:
                names = ", ".join(str(p.relative_to(entry)) for p in notebooks)
                found.append(Submission(entry.name, None, entry, relative,
                                        f"the folder holds several notebooks, so none was graded: {names}",
                                        "several notebooks"))
            else:
                found.append(Submission(entry.name, notebooks[0], entry, str(notebooks[0].relative_to(folder))))
    names = [s.student for s in found]
    return sorted((dataclasses.replace(s, student=s.relative) if names.count(s.student) > 1 else s for s in found),
                  key=lambda s: (s.student, s.relative))


def _clean(text, scratch):
    """A message made the same from run to run: no scratch folder, no memory address, one line."""
    text = str(text).replace(str(scratch), "<scratch>")
    text = _CELL_FILE.sub(r"(line \1)", _ADDRESS.sub("0x…", " ".join(text.split())))
    return text if len(text) <= PROBLEM_LENGTH else text[:PROBLEM_LENGTH - 1] + "…"


def _megabytes(size):
    return f"{size / 1e6:.3g} MB"


def _judge(submission, run, limits, scratch):
    """The Grade of a submission from its :class:`~dqlesson.grading.run.Run` (None: not run)."""
    points = dict.fromkeys(PARTS, 0)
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
        result = run.result
        if result is None:
            statuses.add("not graded")
        else:
            for what in result["violations"]:
                problems.append(f"refused: {what}")
                statuses.add("refused")
            for name in result["missing"]:
                problems.append(f"{name} is not defined: the cell that makes it is missing or failed")
                statuses.add("missing cells")
            robot = result["reports"].get("robot")
            if robot:
                report = CheckReport(robot["title"], [tuple(r) for r in robot["rows"]])
                reports.append(report)
                for part in _ROBOT_PARTS:
                    status = next((s for p, s, _ in report.rows if p == part), FAILED)
                    points[part] = PARTS[part] if status == PASSED else 0
            controller = result["reports"].get("controller")
            if controller:
                report = CheckReport(controller["title"], [tuple(r) for r in controller["rows"]])
                reports.append(report)
                points["controller"] = PARTS["controller"] if report.passed else 0
    for report in reports:
        report.rows[:] = [(p, s, _clean(m, scratch)) for p, s, m in report.rows]
    status = next(s for s in STATUSES if s in statuses or s == "graded")
    return Grade(submission.student, submission.relative, points, status,
                 [_clean(p, scratch) for p in problems], reports)


def _prepare(submission, index, scratch):
    """The scratch copy a submission runs in: ``(fence root, working folder)``."""
    root = scratch / f"{index:04d}"
    if submission.folder is not None:
        workdir = root / submission.folder.name
        shutil.copytree(submission.folder, workdir, symlinks=True)
    else:
        workdir = root / submission.notebook.stem
        workdir.mkdir(parents=True)
        shutil.copy2(submission.notebook, workdir / submission.notebook.name)
    return root, workdir


def _read(path):
    """The notebook at ``path`` (version 4), or ``(None, why not)``."""
    try:
        nb = nbformat.read(str(path), as_version=4)
    except Exception as e:  # noqa: BLE001 - anything wrong with the file is the row's problem
        return None, f"not a readable notebook: {type(e).__name__}: {e}"
    cells = nb.get("cells") if isinstance(nb, dict) else None
    if not isinstance(cells, list) or not all(isinstance(c, dict) for c in cells):
        return None, "not a readable notebook: it has no list of cells"
    return nb, None


class Progress:
    """A progress bar on ``stream``: redrawn in place on a terminal, a line per notebook elsewhere."""

    def __init__(self, total, stream=sys.stderr, width=30):
        self.total, self.done, self.stream, self.width = total, 0, stream, width
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def step(self, grade):
        self.done += 1
        filled = round(self.width * self.done / max(self.total, 1))
        bar = f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total}"
        line = f"{bar} {grade.student}: {grade.status}, {grade.total:g}/{sum(PARTS.values())}"
        if self.tty:
            self.stream.write("\r" + line[:120].ljust(120) + ("\n" if self.done == self.total else ""))
        else:
            self.stream.write(line + "\n")
        self.stream.flush()


async def _grade_all(submissions, scratch, hidden, limits, jobs, progress):
    kernels = Kernels(scratch)
    slots = asyncio.Semaphore(jobs)

    async def one(index, submission):
        async with slots:
            run = None
            if submission.notebook is not None and submission.problem is None:
                nb, problem = _read(submission.notebook)
                if nb is None:
                    submission = dataclasses.replace(submission, problem=problem, status="unreadable")
                else:
                    root, workdir = _prepare(submission, index, scratch)
                    try:
                        run = await asyncio.wait_for(
                            run_submission(nb, workdir, root, hidden, kernels, limits),
                            limits.startup + limits.timeout + limits.grading_timeout + 60)
                    except asyncio.TimeoutError:
                        submission = dataclasses.replace(
                            submission, problem="the notebook could not be stopped within its time limit",
                            status="timed out")
                    finally:
                        shutil.rmtree(root, ignore_errors=True)
            grade = _judge(submission, run, limits, scratch)
            if progress:
                progress.step(grade)
            return grade

    return await asyncio.gather(*(one(i, s) for i, s in enumerate(submissions)))


def grade_folder(folder, *, jobs=None, limits=Limits(), progress=True, hidden=()):
    """Grade every submission in ``folder``.

    Parameters
    ----------
    folder : path
        The submissions (see :func:`find_submissions`).
    jobs : int, optional
        How many notebooks run at once; the machine's cores by default.
    limits : Limits
        Time, output and resource limits per notebook.
    progress : bool
        Show a progress bar on stderr.
    hidden : sequence of path
        More folders the notebooks may not read (``folder`` always is one).

    Returns
    -------
    list of Grade
        One per submission, sorted by student.
    """
    folder = Path(folder).resolve()
    submissions = find_submissions(folder)
    jobs = jobs or os.cpu_count() or 1
    with tempfile.TemporaryDirectory(prefix="dqlesson-grade-") as scratch:
        scratch = Path(scratch).resolve()
        bar = Progress(len(submissions)) if progress else None
        hidden = [folder, *(Path(h).resolve() for h in hidden)]
        work = _grade_all(submissions, scratch, hidden, limits, jobs, bar)
        try:
            asyncio.get_running_loop()
        except RuntimeError:
            return asyncio.run(work)
        # called from a notebook, whose event loop is running: grade in a thread of its own
        with concurrent.futures.ThreadPoolExecutor(1) as thread:
            return thread.submit(asyncio.run, work).result()


def write_csv(grades, path):
    """Write the grades to ``path``: student, notebook, a column per part, total, status, problems.

    The file is written whole or not at all (a temporary file, then renamed).
    """
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["student", "notebook", *PARTS, "total", "status", "problems"])
    for g in grades:
        writer.writerow([g.student, g.notebook, *(f"{g.points[p]:g}" for p in PARTS), f"{g.total:g}", g.status,
                         "; ".join(g.problems)])
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(path.name + ".part")
    temporary.write_text(buffer.getvalue(), encoding="utf-8")
    os.replace(temporary, path)


def feedback_page(grade):
    """The HTML page for one student: points per part, what went wrong, and the checks' reports
    exactly as the notebook shows them."""
    e = html.escape
    parts = "".join(f"<tr><td><code>{e(p)}</code></td><td>{grade.points[p]:g} / {PARTS[p]:g}</td></tr>"
                    for p in PARTS)
    problems = ("<h2>What went wrong running the notebook</h2><ul>"
                + "".join(f"<li>{e(p)}</li>" for p in grade.problems) + "</ul>") if grade.problems else ""
    reports = "".join(report._repr_html_() for report in grade.reports) or "<p>No check could be run.</p>"
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<title>Homework feedback: {e(grade.student)}</title>"
            "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td,th{padding:.2em .6em}</style>"
            f"</head><body><h1>Homework feedback: {e(grade.student)}</h1>"
            f"<p>Notebook <code>{e(grade.notebook)}</code>: <b>{grade.total:g} / {sum(PARTS.values()):g}</b> "
            f"points ({e(grade.status)}).</p>"
            f"<table><thead><tr><th>part</th><th>points</th></tr></thead><tbody>{parts}</tbody></table>"
            f"{problems}<h2>The checks</h2>{reports}</body></html>\n")


def _file_name(student):
    return re.sub(r"[^A-Za-z0-9._-]+", "_", student).strip("._") or "student"


def write_feedback(grades, folder):
    """Write one page per student into ``folder`` (``STUDENT.html``); returns their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths, used = [], set()
    for grade in grades:
        name = _file_name(grade.student)
        while name in used:
            name += "_"
        used.add(name)
        path = folder / f"{name}.html"
        path.write_text(feedback_page(grade), encoding="utf-8")
        paths.append(path)
    return paths
