"""Grading the homework for a whole class: ``python -m dqlesson.grade SUBMISSIONS --out grades.csv``.

Each student's notebook runs in a fresh kernel (nbclient), a few at a time, each in a
bubblewrap sandbox with a scratch copy of its own folder, bounded in time, output, memory,
file size and processes. The kernel only answers questions: its answers (fkm and Jacobian
values at joint values drawn for this submission, what plot drew, the θ history) are recorded
as plain data, and the homework's own checks judge them in the grader's process, with the
task's numbers. The result is one CSV row per student (a column per part, the total, a status
and the problems found) and one HTML feedback page per student holding the same reports the
notebook shows.

- :mod:`~dqlesson.grading.sandbox` — bubblewrap and prlimit around each kernel;
- :mod:`~dqlesson.grading.record` — the answers recorded in the kernel, replayed in the grader;
- :mod:`~dqlesson.grading.review` — the student's source read for delegation to dqlesson;
- :mod:`~dqlesson.grading.guard` — the audit hook in the kernel: friendly messages, no fence;
- :mod:`~dqlesson.grading.run` — one submission in one kernel;
- :mod:`~dqlesson.grading.batch` — the folder, the points, the CSV and the feedback pages;
- :mod:`dqlesson.grade` — the command line.

This package imports nbclient and jupyter_client (they come with JupyterLab); nothing below it
imports this package, and ``import dqlesson`` does not load it.
"""
from .batch import (PARTS, STATUSES, Grade, controller_passed, feedback_page, find_submissions, grade_folder, write_csv,
                    write_feedback)
from .run import Limits

__all__ = ["PARTS", "STATUSES", "Grade", "Limits", "controller_passed", "find_submissions", "grade_folder", "write_csv",
           "feedback_page", "write_feedback"]
