"""What a homework gives the class grader and nbgrader: its parts, the questions it asks, how
the student's kernel answers them, and how the answers are judged outside it.

Each homework module exposes one :class:`Homework`. Grading one notebook goes:

1. The grader draws ``questions = homework.questions(secret)`` from a secret of its own (never
   derivable from the notebook): joint values to ask fkm and Jacobians at, and so on.
2. It runs the student's cells in a sandboxed kernel; the modules in ``homework.withheld`` (the
   ones that hold answers the homework's own checks do not need, e.g. the reference runs) are absent there.
3. After the student's cells it sends the questions over the kernel channel and calls
   ``homework.answer`` (a ``"module:function"`` path, imported in the kernel; it must import
   nothing of ``withheld``): ``answer(namespace, questions)`` reads the student's answers,
   calling the student's code where it must, and returns them as plain JSON data. The reply
   travels back over the same channel, bounded in size.
4. For each ``variation`` in ``homework.variations(secret)`` it runs the student's cells once
   more, with the task's given values replaced (``variation["given"]``: ``{name: value}``, JSON
   values the homework's given cell assigns), and asks ``answer(namespace, dict(questions,
   variation=variation))``: a run the student's own cells produce follows the new start toward
   the new target; pasted numbers do not change.
5. Once the kernels are gone, it calls ``homework.verdict(answers, questions)`` (the homework's
   ``judge``) in a bounded process of its own, with ``answers = {"main": …, "variations": [… one
   per variation …]}``, and gets a :class:`Verdict`. A fault of the check itself in a report is a
   review reason: the row's points are held until the instructor has looked.

In the notebook, the homework's ``check_*`` functions compute the same report from the same
answers (questions drawn from a seed, no variations), so the notebook and the grader never
disagree on the same notebook.
"""
from __future__ import annotations

import dataclasses
import importlib
import json
from typing import Callable, Mapping

from .fault import faults_in, judged
from .report import FAILED, PASSED, show

__all__ = ["Homework", "Verdict", "rerun_rows"]


@dataclasses.dataclass
class Verdict:
    """What the grader needs from a judged homework.

    Parameters
    ----------
    points : dict of str to float
        The points earned per part (the keys of ``Homework.parts``, every one present).
    reports : list of CheckReport
        The check reports shown on the student's feedback page.
    missing : list of str
        Names the notebook should define and did not (status "missing cells").
    review : list of str
        Why the row needs the instructor's review (e.g. an answer whose origin is dqlesson's
        reference code). A row with a review reason carries no points until accepted.
    """

    points: dict
    reports: list
    missing: list = dataclasses.field(default_factory=list)
    review: list = dataclasses.field(default_factory=list)


def _no_variations(secret):
    return []


@dataclasses.dataclass(frozen=True)
class Homework:
    """One homework the class grader can judge.

    Parameters
    ----------
    key : str
        A short name for the command line, e.g. ``"part1"``.
    notebook : str
        The exercise notebook's file name, e.g. ``"02_homework.ipynb"``.
    parts : mapping of str to float
        The points per part, in the order of the grades' CSV columns.
    questions : callable ``(secret: int) -> dict``
        Runs in the grader: what to ask, as JSON-able plain data, drawn from the grader's secret.
    answer : str
        ``"module:function"`` of ``answer(namespace: dict, questions: dict) -> dict``, run in the
        student's kernel: the answers as JSON-able plain data. It never raises: a failing call
        into the student's code is recorded as its exception's name and (cut) message.
    judge : callable ``(answers: dict, questions: dict) -> Verdict``
        Runs in the grader: the verdict. ``answers`` is ``{"main": answer, "variations": [answer,
        …]}``. It may raise ``ValueError``, ``KeyError`` or ``TypeError`` for malformed answers
        (the grader then names that row's problem).
    variations : callable ``(secret: int) -> list of dict``
        Runs in the grader: the re-runs of the student's cells, each ``{"given": {name: value}}``
        (the task's given values to replace). Default: none.
    withheld : tuple of str
        Modules absent from the grading kernel's copy of the package (dotted names; a package
        withholds its submodules).
    """

    key: str
    notebook: str
    parts: Mapping[str, float]
    questions: Callable[[int], dict]
    answer: str
    judge: Callable[[dict, dict], Verdict]
    variations: Callable[[int], list] = _no_variations
    withheld: tuple = ()

    def answer_function(self):
        """The callable that ``answer`` names (imported here)."""
        module, function = self.answer.split(":")
        return getattr(importlib.import_module(module), function)

    def verdict(self, answers, questions):
        """``judge(answers, questions)``, with every fault of the check itself in its reports
        (:func:`~dqlesson.homework.fault.faults_in`) added to the review reasons: a student never
        silently loses the points of a part the check could not judge."""
        verdict = self.judge(answers, questions)
        verdict.review = [*verdict.review, *faults_in(verdict.reports)]
        return verdict

    def check(self, namespace, secret=0, questions=None):
        """The verdict on a namespace judged in this process: no sandbox, no variations.

        What the notebook's check cells, nbgrader's grading cell and the tests use; the class
        grader asks the same questions in the sandboxed kernel and judges outside it. The answers
        pass through JSON as they do on the kernel channel, so both judge the same data.
        ``questions`` replaces ``self.questions(secret)`` (a check cell that asks its own).
        """
        questions = self.questions(secret) if questions is None else questions
        answered = json.loads(json.dumps(self.answer_function()(namespace, questions)))
        return self.verdict({"main": answered, "variations": []}, questions)

    def check_part(self, namespace, index, show_report=True):
        """A check cell's call: report ``index`` of :meth:`check` on ``namespace``, shown when
        ``show_report``; True when it passed."""
        report, = self.reports(namespace, [index])
        if show_report:
            show(report)
        return report.passed

    def reports(self, namespace, indices, *, title="Checking", secret=0):
        """The reports ``indices`` of :meth:`check`'s verdict: what a check cell shows. A fault of
        the check is one report ``title`` that says so (:func:`~dqlesson.homework.fault.judged`)."""
        found = judged(title, lambda: [self.check(namespace, secret).reports[i] for i in indices])
        return found if isinstance(found, list) else [found]


def rerun_rows(judged, answers, variations, rerun, words, *, row="re-run"):
    """Add to each passed report a row ``row`` per re-run of the student's cells with other given values.

    A run the student's loop computes follows the new values; numbers typed or pasted stay the
    same. A report that failed already (in the main run or an earlier re-run) gets no row: its points are gone.

    Parameters
    ----------
    judged : sequence of (CheckReport, key)
        The reports of the main answers, each with the key ``rerun`` and ``words`` know it by.
    answers : dict
        ``{"main": answer, "variations": [answer, …]}``.
    variations : list of dict
        The homework's variations, in the order of ``answers["variations"]``.
    rerun : callable ``(key, variation, again) -> (problem, same)``
        Judges ``key`` in the re-run's answer ``again``: ``problem`` is the first failing message
        (None: it passed), ``same`` whether the re-run's record is the main one's.
    words : callable ``(key, variation) -> (passed, same, differs)``
        The row's messages: the re-run passed; it stayed the same; it differs (``problem`` is
        appended, cut to 120 characters).
    row : str
        The rows' name in the reports.
    """
    for variation, again in zip(variations, answers.get("variations", [])):
        for report, key in judged:
            if not report.passed:
                continue
            problem, same = rerun(key, variation, again or {})
            passed, stayed, differs = words(key, variation)
            if problem is None:
                report.add(row, PASSED, passed)
            else:
                report.add(row, FAILED, stayed if same else f"{differs} — {problem[:120]}")

