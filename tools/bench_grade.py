"""Benchmark the class grader: ``python tools/bench_grade.py [N] [--jobs J] [--homework KEY]``.

Grades N submissions of a homework (``part1`` by default; 50 submissions by default: the
course's solution and the exercise, half each, every copy made distinct by a code cell holding a
comment, so that none is taken for the exercise as handed out and skipped, status "untouched")
twice in the same run — each kernel in bubblewrap, then without the sandbox — and prints the
seconds of each and their ratio. Not a timed test: the figures depend on the machine and its load.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import nbformat

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPOSITORY), str(REPOSITORY / "grader")]   # dqlesson and dqgrade from this checkout

from dqgrade import find_homework, grade_folder  # noqa: E402
from dqgrade.homeworks import course_notebooks  # noqa: E402
from dqgrade.sandbox import available  # noqa: E402


def make_class(folder, count, homework):
    """``count`` submissions of ``homework`` in ``folder``, alternately the solution and the exercise."""
    notebooks = [nbformat.read(str(path), as_version=4) for path in reversed(course_notebooks(homework))]
    for i in range(count):
        nb = notebooks[i % 2]
        nb.cells.insert(0, nbformat.v4.new_code_cell(f"# Student {i:03d}"))
        nbformat.write(nb, str(Path(folder) / f"student{i:03d}.ipynb"))
        nb.cells.pop(0)


def main(argv=None):
    """Print the seconds to grade the class with and without the sandbox, and their ratio."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("count", type=int, nargs="?", default=50)
    parser.add_argument("--jobs", type=int, default=None)
    parser.add_argument("--homework", default="part1")
    args = parser.parse_args(argv)
    _, homework = find_homework(args.homework)
    with tempfile.TemporaryDirectory() as folder:
        make_class(folder, args.count, homework)
        seconds = {}
        for sandboxed in ((True, False) if available() is None else (False,)):
            start = time.perf_counter()
            # the course's solutions compare themselves with dqlesson (needing review): accepted here
            grades = grade_folder(folder, homework=args.homework, jobs=args.jobs, progress=False, sandboxed=sandboxed,
                                  accepted={f"student{i:03d}" for i in range(args.count)})
            seconds[sandboxed] = time.perf_counter() - start
            totals = sorted({g.total for g in grades})
            print(f"{'bubblewrap' if sandboxed else 'no sandbox'}: {args.count} submissions in "
                  f"{seconds[sandboxed]:.1f} s (totals {totals})")
    if len(seconds) == 2:
        print(f"sandbox / no sandbox: {seconds[True] / seconds[False]:.2f}")
    else:
        print(f"no sandbox here: {available()}")


if __name__ == "__main__":
    main()
