"""Grading a homework for a whole class: ``python -m dqlesson.grade SUBMISSIONS [--homework KEY] --out grades.csv``.

Each student's notebook runs in fresh kernels (nbclient), a few at a time, each in a
bubblewrap sandbox that denies by default (only the system's libraries, the interpreter, the
venv, a grading copy of the package without the homework's withheld modules, the submission's
files and sized tmpfs), bounded in time, output, memory, file size and processes. The kernel
only answers questions: after the student's cells the grader sends the homework's questions
(drawn from a secret of its own) over the kernel channel, the homework's ``answer`` turns the
student's answers into plain data in the reply, each variation re-runs the cells with the
task's given values replaced, and the homework's ``judge(answers, questions)`` gives the
verdict in a bounded process of the grader's (:class:`~dqlesson.homework.spec.Homework`). The
result is one CSV row per student (a column per part of the homework, the total, a status and
the problems found; points held while the row needs review) and one HTML feedback page per
student holding the same reports the notebook shows. A notebook whose code cells are the
exercise's as handed out is not run: its row is "untouched", with no points.

- :mod:`~dqlesson.grading.homeworks` — the homeworks it can judge (:data:`HOMEWORKS`, by key);
- :mod:`~dqlesson.grading.sandbox` — bubblewrap and prlimit around each kernel, and the grading copy;
- :mod:`~dqlesson.grading.record` — the questions' request and the answers read from its reply;
- :mod:`~dqlesson.grading.review` — the student's source read for delegation to dqlesson;
- :mod:`~dqlesson.grading.guard` — the audit hook in the kernel: friendly messages, no fence;
- :mod:`~dqlesson.grading.run` — one submission in one kernel;
- :mod:`~dqlesson.grading._compat` — the one reliance on nbclient beyond its documented options;
- :mod:`~dqlesson.grading.batch` — the folder, the points, the CSV and the feedback pages;
- :mod:`dqlesson.grade` — the command line.

``PARTS`` and ``controller_passed`` are Part 1's (:mod:`dqlesson.homework.part1`), kept here for
the notebooks and nbgrader cells that use them.

This package imports nbclient and jupyter_client (they come with JupyterLab); nothing below it
imports this package, and ``import dqlesson`` does not load it.
"""
__all__ = ["HOMEWORKS", "PARTS", "STATUSES", "Grade", "Limits", "controller_passed", "find_homework",
           "find_submissions", "grade_folder", "write_csv", "feedback_page", "write_feedback"]

#: Where each public name lives. They are imported on first use (PEP 562), not here: the grader's
#: request inside the student's kernel imports ``guard`` and ``record``, and importing this
#: package must not then load the homeworks (and the modules a homework withholds from that kernel).
_HOMES = {"PARTS": "..homework.part1", "controller_passed": "..homework.part1", "HOMEWORKS": ".homeworks",
          "find_homework": ".homeworks", "Limits": ".run", **dict.fromkeys(
              ("STATUSES", "Grade", "feedback_page", "find_submissions", "grade_folder", "write_csv",
               "write_feedback"), ".batch")}


def __getattr__(name):
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib  # the lazy attribute access of the package's old names
    return getattr(importlib.import_module(_HOMES[name], __name__), name)
