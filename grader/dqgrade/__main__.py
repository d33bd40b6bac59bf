"""Grade a folder of homework notebooks: ``python -m dqgrade SUBMISSIONS [--homework part2] --out grades.csv``.

SUBMISSIONS holds one notebook per student, as ``STUDENT.ipynb`` or in a folder ``STUDENT/``;
``--homework`` says which homework (a key of :data:`dqgrade.HOMEWORKS`, ``part1`` by
default, or a module holding a ``HOMEWORK``). Writes the CSV (one row per student, sorted, a
column per part of the homework) and a feedback page per student
(``FEEDBACK/STUDENT.html``, by default a folder ``feedback`` beside the CSV), shows a progress
bar on stderr, and exits 0 when every notebook was run, whatever the grades (see
:mod:`dqgrade`). Each notebook runs in a bubblewrap sandbox; where none can be made
(no Debian package ``bubblewrap``), it refuses and exits 3, unless ``--no-sandbox`` is given;
when its own ``ulimit`` is below a kernel's limits, it refuses and exits 4, naming the limit.
A row that needs review holds its points until the instructor names its student with
``--accept STUDENT`` (or in the file ``--accepted FILE``).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .batch import grade_folder, write_csv, write_feedback
from .homeworks import HOMEWORKS, find_homework
from .run import Limits
from .sandbox import available

__all__ = ["main"]


def _positive(kind):
    def parse(text):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
        return value
    return parse


def main(argv=None):
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0 done, 2 bad arguments (argparse exits with it), 3 no sandbox, 4 this
        process's own limits (``ulimit``) cannot hold the kernels'.
    """
    defaults = Limits()
    parser = argparse.ArgumentParser(prog="python -m dqgrade", description=__doc__.split("\n\n")[0])
    parser.add_argument("submissions", type=Path, help="folder with one notebook per student")
    parser.add_argument("--out", type=Path, required=True, help="the CSV to write")
    parser.add_argument("--homework", default="part1",
                        help=f"which homework: {', '.join(HOMEWORKS)}, or a module holding a HOMEWORK (default part1)")
    parser.add_argument("--feedback", type=Path, help="folder for the HTML pages (default: feedback/ beside --out)")
    parser.add_argument("--jobs", type=_positive(int), help="notebooks run at once (default: the machine's cores)")
    parser.add_argument("--timeout", type=_positive(float), default=defaults.timeout,
                        help=f"seconds for all the student's cells of one notebook (default {defaults.timeout:g})")
    parser.add_argument("--grading-timeout", type=_positive(float), default=defaults.grading_timeout,
                        help=f"seconds for the checks of one notebook (default {defaults.grading_timeout:g})")
    parser.add_argument("--max-output", type=_positive(int), default=defaults.output,
                        help=f"bytes of output one notebook may print (default {defaults.output})")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--accept", action="append", default=[], metavar="STUDENT",
                        help="a student whose row needing review the instructor accepted: its points are not held "
                             "(repeat for several)")
    parser.add_argument("--accepted", type=Path, metavar="FILE",
                        help="a file of accepted students, one a line (kept by the instructor, outside SUBMISSIONS)")
    parser.add_argument("--secret", type=int, help=argparse.SUPPRESS)   # reproducible questions, for tests only
    parser.add_argument("--no-sandbox", action="store_true",
                        help="grade trusted work without bubblewrap (each kernel then runs as you, with no fence: "
                             "only the audit hook's friendly refusals)")
    args = parser.parse_args(argv)
    if not args.submissions.is_dir():
        parser.error(f"SUBMISSIONS must be a folder, got {args.submissions}")
    try:
        _, homework = find_homework(args.homework)
    except (ValueError, TypeError) as e:
        parser.error(f"--homework: {e}")
    if not args.no_sandbox and available():
        print(f"python -m dqgrade: refusing to grade: {available()}. Each submission runs in a bubblewrap "
              f"sandbox; to grade trusted work without one, pass --no-sandbox.", file=sys.stderr)
        return 3
    feedback = args.feedback or args.out.resolve().parent / "feedback"
    accepted = set(args.accept)
    if args.accepted is not None:
        if args.accepted.resolve().is_relative_to(args.submissions.resolve()):
            parser.error("--accepted: the file of accepted students must lie outside SUBMISSIONS")
        try:
            accepted |= {line.strip() for line in args.accepted.read_text(encoding="utf-8").splitlines() if line.strip()}
        except (OSError, UnicodeError) as e:
            parser.error(f"--accepted: cannot read {args.accepted}: {e}")
    limits = Limits(timeout=args.timeout, grading_timeout=args.grading_timeout, output=args.max_output)
    try:
        grades = grade_folder(args.submissions, homework=args.homework, jobs=args.jobs, limits=limits,
                              progress=not args.quiet, hidden=[args.out.resolve(), feedback.resolve()],
                              sandboxed=not args.no_sandbox, secret=args.secret, accepted=accepted)
    except RuntimeError as e:
        if "refusing to grade" not in str(e):
            raise
        print(f"python -m dqgrade: {e}", file=sys.stderr)
        return 4
    write_csv(grades, args.out, homework.parts)
    write_feedback(grades, feedback)
    print(f"{len(grades)} submission(s) graded: {args.out}, feedback pages in {feedback}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
