"""dqgrade, the class grader of dqlesson's homeworks: ``python -m dqgrade SUBMISSIONS [--homework KEY] --out grades.csv``.

A distribution of its own (``grader/`` in the course's repository: ``pip install -e ./grader``),
installed for instructors and the tests, never into a student's environment: the course package
``dqlesson`` holds the homeworks' checks (``dqlesson.homework``), which the notebooks and this
grader share; this package runs the class's notebooks and writes the grades.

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

- :mod:`~dqgrade.homeworks` — the homeworks it can judge (:data:`HOMEWORKS`, by key);
- :mod:`~dqgrade.sandbox` — bubblewrap and prlimit around each kernel, and the grading copy;
- :mod:`~dqgrade.record` — the questions' request and the answers read from its reply;
- :mod:`~dqgrade.review` — the student's source read for delegation to dqlesson;
- :mod:`~dqgrade.guard` — the audit hook in the kernel: friendly messages, no fence;
- :mod:`~dqgrade.run` — one submission in one kernel;
- :mod:`~dqgrade._compat` — the one reliance on nbclient beyond its documented options;
- :mod:`~dqgrade.batch` — the folder, the points, the CSV and the feedback pages;
- :mod:`dqgrade.__main__` — the command line.

It imports nbclient and jupyter_client (they come with JupyterLab) and dqlesson; dqlesson never
imports it (``python -m dqlesson.grade`` is a thin entry that runs it when it is installed).
Inside a student's kernel only :mod:`~dqgrade.guard` and :mod:`~dqgrade.record` are imported
(the grading copy holds those two files, :func:`~dqgrade.sandbox.grading_copy`).
"""
__all__ = ["HOMEWORKS", "STATUSES", "Grade", "Limits", "find_homework", "find_submissions", "grade_folder",
           "write_csv", "feedback_page", "write_feedback"]

#: Where each public name lives. They are imported on first use (PEP 562), not here: the grader's
#: request inside the student's kernel imports ``guard`` and ``record``, and importing this
#: package must not then load the homeworks (and the modules a homework withholds from that kernel).
_HOMES = {"HOMEWORKS": ".homeworks",
          "find_homework": ".homeworks", "Limits": ".run", **dict.fromkeys(
              ("STATUSES", "Grade", "feedback_page", "find_submissions", "grade_folder", "write_csv",
               "write_feedback"), ".batch")}


def __getattr__(name):
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib  # the lazy attribute access of the package's old names
    return getattr(importlib.import_module(_HOMES[name], __name__), name)
