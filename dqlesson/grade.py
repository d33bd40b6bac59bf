"""``python -m dqlesson.grade``: the class grader's old command, kept as a thin entry.

The grader is a distribution of its own, ``dqgrade`` (``grader/`` in the course's repository),
installed for instructors and the tests and never into a student's environment. This entry runs
``python -m dqgrade`` with the same arguments when it is installed, and otherwise says how to
install it (exit 2). The import is made on call: nothing of the course imports the grader.
"""
from __future__ import annotations

import sys

__all__ = ["main"]

#: What this entry says when the grader is not installed.
NOT_INSTALLED = ("python -m dqlesson.grade: the class grader is its own package now, dqgrade, and it is not "
                 "installed here. From the course's folder: pip install -e ./grader (the tests' environment, "
                 "environment-test.txt, has it), then python -m dqgrade SUBMISSIONS --out grades.csv")


def main(argv=None):
    """Run ``dqgrade``'s command line with ``argv`` (default ``sys.argv[1:]``); its exit code, or 2."""
    try:
        from dqgrade.__main__ import main as grade  # the grader, a distribution above the course's
    except ModuleNotFoundError as e:
        if (e.name or "").split(".")[0] != "dqgrade":     # not a module the grader needs: its own fault
            raise
        print(NOT_INSTALLED, file=sys.stderr)
        return 2
    return grade(argv)


if __name__ == "__main__":
    sys.exit(main())
