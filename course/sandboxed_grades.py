"""Write the sandboxed grader's verdicts into nbgrader's gradebook, so that an nbgrader course can
grade untrusted work safely.

nbgrader's ``autograde`` runs the locked grading cells in the student's own kernel, as the
instructor, with the instructor's files in reach: the student's code can change what those
cells see (one line gives full marks) and write into the course (a classmate's notebook). Its
model trusts the submissions. For untrusted work, grade with ``python -m dqgrade`` (each
notebook in its own bubblewrap sandbox, the questions asked live, the verdict computed outside
it) and let this script put its points into the gradebook instead of running ``autograde``::

    .venv/bin/python -m dqgrade course/submitted-flat/ --homework part1 --out grades.csv
    .venv-nbgrader/bin/python course/sandboxed_grades.py grades.csv --assignment homework \\
        --gradebook course/gradebook.db
    nbgrader export                     # grades.csv of nbgrader, with the sandboxed points

The assignment must be in the gradebook already (``nbgrader generate_assignment ASSIGNMENT``
puts it there); each part of the homework is its grading cell ``test_PART``, and the points
become that cell's *manual* score (nbgrader takes a manual score over an automatic one). A row
held for review by the sandboxed grader carries 0 there too, until it is accepted
(``--accept STUDENT``) and this is run again. Students are added to the gradebook as needed.
"""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

__all__ = ["main", "read_grades", "write_gradebook"]

#: The columns of the sandboxed grader's CSV that are not parts.
FIXED = ("student", "notebook", "total", "status", "problems")


def read_grades(path):
    """``(parts, rows)`` of the sandboxed grader's CSV: the part columns, and each row as
    ``(student, {part: points})``.

    Raises
    ------
    ValueError
        If the file is no CSV of ``python -m dqgrade`` (its header names the columns).
    """
    with open(path, newline="", encoding="utf-8") as file:
        reader = csv.DictReader(file)
        header = reader.fieldnames or []
        if header[:2] != ["student", "notebook"] or header[-3:] != ["total", "status", "problems"]:
            raise ValueError(f"{path} is not a CSV of python -m dqgrade (its header is {header})")
        parts = header[2:-3]
        rows = []
        for row in reader:
            student = row["student"]
            if student.startswith("'"):          # the grader's guard against spreadsheet formulas
                student = student[1:]
            rows.append((student, {p: float(row[p]) for p in parts}))
    return parts, rows


def write_gradebook(gradebook, assignment, parts, rows, notebook=None):
    """Set each student's points as the manual scores of the assignment's grading cells.

    Parameters
    ----------
    gradebook : str
        nbgrader's database URL (``sqlite:///course/gradebook.db``).
    assignment : str
        The assignment's name in the gradebook.
    parts : list of str
        The homework's parts: each is the grading cell ``test_PART``.
    rows : list of (str, dict)
        ``(student, {part: points})``.
    notebook : str, optional
        The assignment's notebook; its only one by default.

    Returns
    -------
    int
        The students written.
    """
    from nbgrader.api import Gradebook

    with Gradebook(gradebook) as gb:
        source = gb.find_assignment(assignment)
        names = [nb.name for nb in source.notebooks]
        if notebook is None:
            if len(names) != 1:
                raise ValueError(f"assignment {assignment!r} has the notebooks {names}: name one with --notebook")
            notebook = names[0]
        cells = {cell.name for cell in gb.find_notebook(notebook, assignment).grade_cells}
        missing = [p for p in parts if f"test_{p}" not in cells]
        if missing:
            raise ValueError(f"the notebook {notebook!r} of {assignment!r} has no grading cell "
                             f"{', '.join('test_' + p for p in missing)} (it has {sorted(cells)})")
        for student, points in rows:
            gb.update_or_create_student(student)
            try:
                gb.find_submission(assignment, student)
            except Exception:  # noqa: BLE001 - nbgrader's MissingEntry: a new submission
                gb.add_submission(assignment, student)
            for part in parts:
                grade = gb.find_grade(f"test_{part}", notebook, assignment, student)
                grade.manual_score = points[part]
                grade.needs_manual_grade = False
            gb.db.commit()
    return len(rows)


def main(argv=None):
    """Run the command line; returns the exit code (2: bad arguments)."""
    parser = argparse.ArgumentParser(prog="course/sandboxed_grades.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("grades", type=Path, help="the CSV of python -m dqgrade")
    parser.add_argument("--assignment", required=True, help="the nbgrader assignment, e.g. homework")
    parser.add_argument("--gradebook", type=Path, default=Path("gradebook.db"), help="nbgrader's gradebook.db")
    parser.add_argument("--notebook", help="the assignment's notebook (default: its only one)")
    args = parser.parse_args(argv)
    try:
        parts, rows = read_grades(args.grades)
        written = write_gradebook(f"sqlite:///{args.gradebook.resolve()}", args.assignment, parts, rows,
                                  args.notebook)
    except (OSError, ValueError) as e:
        parser.error(str(e))
    print(f"{written} student(s) written into {args.gradebook} ({args.assignment})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
