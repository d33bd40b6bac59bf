"""Grading the homework for a whole class: ``python -m dqlesson.grade SUBMISSIONS --out grades.csv``.

Each student's notebook runs in a fresh kernel (nbclient), a few at a time, fenced into a
scratch copy of its own folder and bounded in time and output; the homework's own checks then
judge what its cells left behind, with the task's numbers. The result is one CSV row per
student (a column per part, the total, a status and the problems found) and one HTML feedback
page per student holding the same reports the notebook shows.

- :mod:`~dqlesson.grading.guard` — what runs inside the kernel: the fence and the grading cell;
- :mod:`~dqlesson.grading.run` — one submission in one kernel;
- :mod:`~dqlesson.grading.batch` — the folder, the points, the CSV and the feedback pages;
- :mod:`dqlesson.grade` — the command line.

This package imports nbclient and jupyter_client (they come with JupyterLab); nothing below it
imports this package, and ``import dqlesson`` does not load it.
"""
from .batch import PARTS, STATUSES, Grade, feedback_page, find_submissions, grade_folder, write_csv, write_feedback
from .run import Limits

__all__ = ["PARTS", "STATUSES", "Grade", "Limits", "find_submissions", "grade_folder", "write_csv",
           "feedback_page", "write_feedback"]
