"""Make an nbgrader source assignment for any homework from its exercise and solution notebooks.

    python course/make_assignment.py KEY NAME       # e.g. part2 homework2 -> course/source/homework2/homework2.ipynb

KEY is a homework of :data:`dqgrade.HOMEWORKS`; its notebooks are the repository's
``notebooks/NOTEBOOK`` (the exercise) and ``notebooks/solutions/STEM_solution.ipynb``
(:func:`dqgrade.homeworks.course_notebooks`). The assignment is the exercise, cell for
cell, with each code cell the student fills in (one whose solution counterpart — the solution's
code cell with the same first line — differs) replaced by the solution's, the lines the student
writes between nbgrader's markers ``### BEGIN SOLUTION`` / ``### END SOLUTION`` (the lines of the
solution that differ from the exercise's: nbgrader cuts them out of the release version); every
other cell is locked. The solution's extra cells (figures, comparisons with dqlesson) are left
out. After them come the locked grading cells: one that judges the notebook with the homework's
own checks (``HOMEWORK.check(globals())``,
:class:`~dqlesson.homework.spec.Homework`) and one per part, worth that part's points, that
asserts the part earned all of them, with the checks' reports as its message. nbgrader then
gives the class grader's points (``python -m dqgrade --homework KEY``) for honest
notebooks; it runs those cells in the student's own kernel, so use it with trusted work only.
"""
from __future__ import annotations

import argparse
import difflib
import sys
from pathlib import Path

import nbformat
from nbformat import v4

BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"


def _metadata(grade_id, *, solution=False, points=None):
    data = {"grade": points is not None, "grade_id": grade_id, "locked": not solution, "schema_version": 3,
            "solution": solution, "task": False}
    if points is not None:
        data["points"] = points
    return {"nbgrader": data}


def _first_line(source):
    return next((line.strip() for line in source.splitlines() if line.strip()), "")


def marked(exercise, solution):
    """The solution's code with the lines that differ from the exercise's between the markers.

    Parameters
    ----------
    exercise, solution : str
        One code cell's source in the exercise and in the solution.

    Returns
    -------
    str
        ``solution`` with each run of lines that replaces or adds to the exercise's lines
        wrapped in ``### BEGIN SOLUTION`` / ``### END SOLUTION`` at that run's indentation
        (lines only the exercise has — its TODOs — are dropped).

    >>> print(marked("def f(x):\\n    # TODO: square x\\n    return None", "def f(x):\\n    return x * x"))
    def f(x):
        ### BEGIN SOLUTION
        return x * x
        ### END SOLUTION
    """
    old, new = exercise.splitlines(), solution.splitlines()
    lines = []
    for tag, _, _, j1, j2 in difflib.SequenceMatcher(None, old, new, autojunk=False).get_opcodes():
        block = new[j1:j2]
        if tag in ("replace", "insert") and any(line.strip() for line in block):
            first = next(line for line in block if line.strip())
            indent = first[:len(first) - len(first.lstrip())]
            lines += [indent + BEGIN, *block, indent + END]
        elif tag == "equal":
            lines += block
    return "\n".join(lines)


def make_assignment(key, exercise, solution):
    """The nbgrader source notebook of homework ``key``.

    Parameters
    ----------
    key : str
        A key of :data:`dqgrade.HOMEWORKS`.
    exercise, solution : nbformat.NotebookNode
        Its exercise and solution notebooks (version 4).

    Returns
    -------
    nbformat.NotebookNode
        The exercise's cells (outputs cleared) with nbgrader's metadata, the student's cells
        holding the solution with its lines marked (:func:`marked`), then the grading cells;
        the notebook's metadata says ``{"dqlesson": {"homework": key}}``.

    Raises
    ------
    ValueError
        If ``key`` is no homework, or no exercise cell differs from its solution.
    """
    from dqgrade.homeworks import HOMEWORKS, MODULES
    if key not in HOMEWORKS:
        raise ValueError(f"no homework {key!r}: expected one of {', '.join(HOMEWORKS)}")
    homework = HOMEWORKS[key]
    answers = {}
    for cell in solution.cells:
        if cell.cell_type == "code":
            answers.setdefault(_first_line(cell.source), cell.source)
    cells = []
    for index, cell in enumerate(exercise.cells):
        answer = answers.get(_first_line(cell.source)) if cell.cell_type == "code" else None
        student = answer is not None and answer.strip() != cell.source.strip()
        source = marked(cell.source, answer) if student else cell.source
        made = v4.new_code_cell(source) if cell.cell_type == "code" else v4.new_markdown_cell(source)
        made.metadata.update({k: v for k, v in cell.metadata.items() if k == "tags"})
        made.metadata.update(_metadata(f"{'solution' if student else 'cell'}_{index:02d}", solution=student))
        cells.append(made)
    if not any(c.metadata["nbgrader"]["solution"] for c in cells):
        raise ValueError("no cell of the exercise differs from its solution: nothing for the students to write")
    intro = v4.new_markdown_cell(f"## Grading\n\nThe next cells grade the homework with its own checks "
                                 f"(`{MODULES[key]}`), one cell per part; leave them as they are.")
    intro.metadata.update(_metadata("grading_intro"))
    verdict = v4.new_code_cell(
        f"from {MODULES[key]} import HOMEWORK as _homework\n\n"
        f"_verdict = _homework.check(globals())\n"
        f"_why = \"\\n\\n\".join([*(f\"{{name}} is not defined\" for name in _verdict.missing), "
        f"*map(str, _verdict.reports)])")
    verdict.metadata.update(_metadata("grading_verdict"))
    cells += [intro, verdict]
    for part, points in homework.parts.items():
        test = v4.new_code_cell(f"assert _verdict.points[{part!r}] == _homework.parts[{part!r}], _why")
        test.metadata.update(_metadata(f"test_{part}", points=points))
        cells.append(test)
    for number, cell in enumerate(cells):       # ids from the position: the same notebooks make the same bytes
        cell.id = f"{key}-{number:03d}"
    made = v4.new_notebook(cells=cells, metadata={k: v for k, v in exercise.metadata.items()
                                                  if k in ("kernelspec", "language_info")})
    made.metadata["dqlesson"] = {"homework": key}
    return made


def main(argv=None):
    """The command line: write ``course/source/NAME/NAME.ipynb`` (or under ``--course``)."""
    from dqgrade.homeworks import HOMEWORKS, course_notebooks
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("key", help=f"the homework: {', '.join(HOMEWORKS)}")
    parser.add_argument("name", help="the assignment's name, e.g. homework2")
    parser.add_argument("--course", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    if args.key not in HOMEWORKS:
        parser.error(f"no homework {args.key!r}: expected one of {', '.join(HOMEWORKS)}")
    exercise, solution = (nbformat.read(str(p), as_version=4) for p in course_notebooks(HOMEWORKS[args.key]))
    try:
        made = make_assignment(args.key, exercise, solution)
    except ValueError as e:
        parser.error(str(e))
    target = args.course / "source" / args.name / f"{args.name}.ipynb"
    target.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(made, str(target))
    print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
