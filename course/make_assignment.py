"""Make an nbgrader source assignment from any homework's solution notebook.

    python course/make_assignment.py KEY SOLUTION.ipynb NAME     # -> course/source/NAME/NAME.ipynb

KEY is a homework of :data:`dqlesson.grading.HOMEWORKS` (``part2``, say). SOLUTION is the
homework's solution notebook with what the students write between nbgrader's markers
``### BEGIN SOLUTION`` and ``### END SOLUTION`` (inside a cell; a cell may hold several). The
assignment keeps every cell: a code cell holding markers becomes a solution cell (nbgrader
cuts the marked lines out of the release version), every other cell is locked. After them come
the locked grading cells: one that judges the notebook with the homework's own checks
(``HOMEWORK.judge(HOMEWORK.record(globals(), 0), 0)``, :class:`~dqlesson.homework.spec.Homework`)
and one per part, worth that part's points, that asserts the part earned all of them, with
the checks' reports as its message. nbgrader then gives the same points as the class grader
(``python -m dqlesson.grade --homework KEY``) for honest notebooks; it runs those cells in the
student's own kernel, so use it with trusted submissions only.
"""
from __future__ import annotations

import argparse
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


def make_assignment(key, solution):
    """The nbgrader source notebook of homework ``key`` made from its solution notebook.

    Parameters
    ----------
    key : str
        A key of :data:`dqlesson.grading.HOMEWORKS`.
    solution : nbformat.NotebookNode
        The solution notebook (version 4), the students' part between the markers.

    Returns
    -------
    nbformat.NotebookNode
        Every cell of ``solution`` (outputs cleared) with nbgrader's metadata, then the grading
        cells; the notebook's metadata says ``{"dqlesson": {"homework": key}}``.

    Raises
    ------
    ValueError
        If ``key`` is no homework, or no code cell holds a solution region, or a region is
        not closed.
    """
    from dqlesson.grading.homeworks import HOMEWORKS, MODULES
    if key not in HOMEWORKS:
        raise ValueError(f"no homework {key!r}: expected one of {', '.join(HOMEWORKS)}")
    homework = HOMEWORKS[key]
    cells = []
    for index, cell in enumerate(solution.cells):
        source = cell.source
        marked = cell.cell_type == "code" and BEGIN in source
        if marked and source.count(BEGIN) != source.count(END):
            raise ValueError(f"cell {index} opens {source.count(BEGIN)} solution region(s) and closes "
                             f"{source.count(END)}")
        made = v4.new_code_cell(source) if cell.cell_type == "code" else v4.new_markdown_cell(source)
        made.metadata.update({k: v for k, v in cell.metadata.items() if k == "tags"})
        made.metadata.update(_metadata(f"{'solution' if marked else 'cell'}_{index:02d}", solution=marked))
        cells.append(made)
    if not any(c.metadata["nbgrader"]["solution"] for c in cells):
        raise ValueError(f"no code cell holds a solution region ({BEGIN} … {END})")
    intro = v4.new_markdown_cell(f"## Grading\n\nThe next cells grade the homework with its own checks "
                                 f"(`{MODULES[key]}`), one cell per part; leave them as they are.")
    intro.metadata.update(_metadata("grading_intro"))
    verdict = v4.new_code_cell(
        f"from {MODULES[key]} import HOMEWORK as _homework\n\n"
        f"_verdict = _homework.judge(_homework.record(globals(), 0), 0)\n"
        f"_why = \"\\n\\n\".join([*(f\"{{name}} is not defined\" for name in _verdict.missing), "
        f"*map(str, _verdict.reports)])")
    verdict.metadata.update(_metadata("grading_verdict"))
    cells += [intro, verdict]
    for part, points in homework.parts.items():
        test = v4.new_code_cell(f"assert _verdict.points[{part!r}] == _homework.parts[{part!r}], _why")
        test.metadata.update(_metadata(f"test_{part}", points=points))
        cells.append(test)
    made = v4.new_notebook(cells=cells, metadata={k: v for k, v in solution.metadata.items()
                                                  if k in ("kernelspec", "language_info")})
    made.metadata["dqlesson"] = {"homework": key}
    return made


def main(argv=None):
    """The command line: write ``course/source/NAME/NAME.ipynb`` (or under ``--course``)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("key", help="the homework, e.g. part2")
    parser.add_argument("solution", type=Path, help="its solution notebook, with solution regions marked")
    parser.add_argument("name", help="the assignment's name, e.g. homework2")
    parser.add_argument("--course", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    try:
        made = make_assignment(args.key, nbformat.read(str(args.solution), as_version=4))
    except ValueError as e:
        parser.error(str(e))
    target = args.course / "source" / args.name / f"{args.name}.ipynb"
    target.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(made, str(target))
    print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
