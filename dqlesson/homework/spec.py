"""What a homework gives the class grader and nbgrader: its parts, how its answers are recorded
in the student's kernel, and how they are judged outside it.

Each homework module exposes one :class:`Homework`. The grader runs the student's notebook in
a sandboxed kernel; the grading cell then calls ``homework.record(namespace, seed)``, which
reads the student's answers (calling the student's code where it must) and returns them as
plain JSON data. Once the kernel is gone, the grader calls ``homework.judge(data, seed)`` in
its own process and gets a :class:`Verdict`. Nothing the student's code does inside the kernel
reaches the verdict except the numbers it answered with.
"""
from __future__ import annotations

import dataclasses
from typing import Callable, Mapping

__all__ = ["Homework", "Verdict"]


@dataclasses.dataclass
class Verdict:
    """What the grader needs from a judged homework.

    Parameters
    ----------
    points : dict of str to float
        The points earned per part (the keys of :attr:`Homework.parts`, every one present).
    reports : list of CheckReport
        The check reports shown on the student's feedback page.
    missing : list of str
        Names the notebook should define and did not (status "missing cells").
    """

    points: dict
    reports: list
    missing: list = dataclasses.field(default_factory=list)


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
    record : callable ``(namespace: dict, seed: int) -> dict``
        Runs in the student's kernel: the student's answers as JSON-able plain data (numbers,
        lists, strings, dicts). It never raises: a failing call into the student's code is
        recorded as its exception's name and message.
    judge : callable ``(data: dict, seed: int) -> Verdict``
        Runs in the grader: the verdict on a record. It may raise ``ValueError``, ``KeyError``
        or ``TypeError`` for a malformed record (the grader then names that row's problem).
    """

    key: str
    notebook: str
    parts: Mapping[str, float]
    record: Callable[[dict, int], dict]
    judge: Callable[[dict, int], Verdict]
