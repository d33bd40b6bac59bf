"""nbgrader 0.9 round trip of the course's assignments (course/): generate_assignment ->
submitted notebooks (each assignment's solution and its release as handed out; a wrong Part 1)
-> autograde -> export, one round for all of them; every assignment, and one made by
course/make_assignment.py from a homework's solution notebook (any Homework: here Part 1's),
gives the homework's points: all for the solution, none for the release as handed out.

nbgrader runs from an overlay of this venv (tools/overlay_venv.py, environment-nbgrader.txt):
installed into the course's venv, its JupyterLab extension breaks Voilà and Notebook 7.
"""
from __future__ import annotations

import csv
import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from dqgrade import HOMEWORKS
from dqlesson.homework.part1 import PARTS

REPO = Path(__file__).resolve().parents[1]
SOURCE = REPO / "course" / "source" / "homework" / "homework.ipynb"
STEP_TIMEOUT = 300   # seconds for one nbgrader command
_spec = importlib.util.spec_from_file_location("make_assignment", REPO / "course" / "make_assignment.py")
maker = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(maker)


def nbgrader_cells(nb, **wanted):
    """The cells whose nbgrader metadata has all of ``wanted``, by grade_id."""
    return {c.metadata["nbgrader"]["grade_id"]: c for c in nb.cells
            if all(c.metadata.get("nbgrader", {}).get(k) == v for k, v in wanted.items())}


def without_markers(source):
    return "\n".join(line for line in source.splitlines() if "### BEGIN SOLUTION" not in line
                     and "### END SOLUTION" not in line)


@pytest.mark.parametrize("path", sorted((REPO / "course" / "source").glob("*/*.ipynb")),
                         ids=lambda p: p.parent.name)
def test_points_per_part_are_the_batch_graders(path):
    """Every assignment of the course: the hand-made Part 1 (``homework``) and those made by
    make_assignment.py (their metadata names the homework) give the class grader's points."""
    nb = nbformat.read(str(path), as_version=4)
    key = nb.metadata.get("dqlesson", {}).get("homework", "part1" if path == SOURCE else None)
    tests = nbgrader_cells(nb, grade=True)
    assert {grade_id.removeprefix("test_"): c.metadata["nbgrader"]["points"] for grade_id, c in tests.items()} == \
        HOMEWORKS[key].parts
    for cell in tests.values():
        assert cell.metadata["nbgrader"]["locked"] and ("_report" in cell.source or "_verdict" in cell.source)


@pytest.mark.parametrize("path", [p for p in sorted((REPO / "course" / "source").glob("*/*.ipynb")) if p != SOURCE],
                         ids=lambda p: p.parent.name)
def test_made_assignments_are_what_make_assignment_makes_from_the_notebooks_now(path):
    """A committed assignment made by make_assignment.py is not stale: made again from today's exercise and
    solution notebooks it is the same, byte for byte (so re-run it after changing either)."""
    from dqgrade.homeworks import course_notebooks
    key = nbformat.read(str(path), as_version=4).metadata["dqlesson"]["homework"]
    exercise, solution = (nbformat.read(str(p), as_version=4) for p in course_notebooks(HOMEWORKS[key]))
    assert nbformat.writes(maker.make_assignment(key, exercise, solution)) + "\n" == path.read_text(encoding="utf-8"), \
        f"{path.relative_to(REPO)} is stale: python course/make_assignment.py {key} {path.parent.name}"


def test_source_solutions_pass_every_grading_cell():
    """The instructor's version itself, run top to bottom here: every assert holds."""
    nb = nbformat.read(str(SOURCE), as_version=4)
    namespace = {}
    for cell in nb.cells:
        if cell.cell_type == "code" and not cell.source.startswith("check_"):
            exec(compile(without_markers(cell.source), cell.metadata["nbgrader"]["grade_id"], "exec"), namespace)
    assert namespace["robot_report"].passed and namespace["controller_report"].passed


@pytest.fixture(scope="module")
def nbgrader(tmp_path_factory):
    """run(*args): ``python -m nbgrader ARGS`` in a copy of course/, from the overlay venv."""
    base = tmp_path_factory.mktemp("nbgrader")
    python = subprocess.run([sys.executable, str(REPO / "tools" / "overlay_venv.py"), str(base / "venv"),
                             "-r", str(REPO / "environment-nbgrader.txt")],
                            check=True, capture_output=True, text=True, timeout=STEP_TIMEOUT).stdout.strip()
    course = base / "course"
    shutil.copytree(REPO / "course", course, ignore=shutil.ignore_patterns("release", "submitted", "autograded",
                                                                           "feedback", "gradebook.db", "*.csv"))
    env = {**os.environ, "PATH": f"{Path(python).parent}{os.pathsep}{os.environ['PATH']}"}  # nbgrader runs `alembic`

    def run(*args):
        done = subprocess.run([python, "-m", "nbgrader", *args], cwd=course, env=env, capture_output=True, text=True,
                              timeout=STEP_TIMEOUT)
        assert done.returncode == 0, done.stdout + done.stderr
        return done

    run.course, run.python, run.env = course, python, env
    return run


#: The link lengths swapped in Part 1's fkm: its plot draws the end effector where fkm puts it, so
#: plot fails too; l1 = l2 = 1 in part 2, so the controller keeps its points.
SWAP = ("link(self.l1) * rotation(theta[1]) * link(self.l2)", "link(self.l2) * rotation(theta[1]) * link(self.l1)")


def submit(course, name, student, sources=None, change=None):
    """Hand in assignment ``name``'s release as ``student``, its solution cells replaced by
    ``sources`` (by grade_id; with ``change`` replaced in them), or untouched without."""
    nb = nbformat.read(str(course / "release" / name / f"{name}.ipynb"), as_version=4)
    for grade_id, cell in nbgrader_cells(nb, solution=True).items():
        if sources is not None:
            cell.source = sources[grade_id].replace(*change) if change else sources[grade_id]
    folder = course / "submitted" / student / name
    folder.mkdir(parents=True)
    nbformat.write(nb, str(folder / f"{name}.ipynb"))


@pytest.fixture(scope="module")
def autograded(nbgrader):
    """One nbgrader round for every assignment at once (generate_assignment, autograde and export
    each run once, on the glob ``*``: an nbgrader command costs about 5 s before it does anything).

    The assignments: those of course/source, and ``made``, made by make_assignment.py from Part 1's
    exercise and solution. Handed in for each: ``NAME_solution`` (the source's solution cells)
    and ``NAME_release`` (the release as handed out); for ``homework`` also ``wrong`` (fkm's link
    lengths swapped). Returns the export's rows by (assignment, student)."""
    course = nbgrader.course
    (course / "source" / "made").mkdir()
    nbformat.write(maker.make_assignment("part1", *part1_pair()), str(course / "source" / "made" / "made.ipynb"))
    nbgrader("generate_assignment", "*", "--force")
    for source in sorted((course / "source").glob("*/*.ipynb")):
        name = source.parent.name
        solutions = {k: without_markers(c.source) for k, c in
                     nbgrader_cells(nbformat.read(str(source), as_version=4), solution=True).items()}
        submit(course, name, f"{name}_solution", solutions)
        submit(course, name, f"{name}_release")
        if name == "homework":
            assert SWAP[0] in solutions["robot_class"]
            submit(course, name, "wrong", solutions, SWAP)
    nbgrader("autograde", "*", "--create", "--force")
    nbgrader("export")
    return {(r["assignment"], r["student_id"]): r for r in csv.DictReader((course / "grades.csv").open())}


def test_release_autograde_export(nbgrader, autograded):
    course = nbgrader.course
    release = nbformat.read(str(course / "release" / "homework" / "homework.ipynb"), as_version=4)
    released = "\n".join(c.source for c in release.cells)
    assert "BEGIN SOLUTION" not in released and "pinv" not in released and "YOUR CODE HERE" in released
    assert nbgrader_cells(release, grade=True).keys() == {f"test_{p}" for p in PARTS}

    # a student with the instructor's answers, one with the link lengths swapped in fkm
    full = sum(PARTS.values())
    right, wrong = autograded["homework", "homework_solution"], autograded["homework", "wrong"]
    assert float(right["score"]) == full and float(right["max_score"]) == full
    assert float(wrong["score"]) == full - PARTS["fkm"] - PARTS["plot"]

    # The wrong fkm's cell shows the check's diagnosis.
    graded = nbformat.read(str(course / "autograded" / "wrong" / "homework" / "homework.ipynb"), as_version=4)
    fkm = nbgrader_cells(graded, grade_id="test_fkm")["test_fkm"]
    error = next(o for o in fkm.outputs if o.output_type == "error")
    assert error.ename == "AssertionError" and re.search(r"l1 and l2 are swapped", error.evalue)


def part1_pair():
    """Part 1's source assignment as an exercise and a solution notebook: the solution its
    cells without markers, the exercise the same with each solution region a TODO."""
    nb = nbformat.read(str(SOURCE), as_version=4)
    nb.cells = [c for c in nb.cells if not c.metadata["nbgrader"]["grade"]]
    for cell in nb.cells:
        del cell.metadata["nbgrader"]
    solution, exercise = nbformat.from_dict(nb), nbformat.from_dict(nb)
    region = re.compile(r"( *)### BEGIN SOLUTION\n.*?### END SOLUTION", re.S)
    for mine, theirs in zip(exercise.cells, solution.cells):
        mine.source = region.sub(r"\1# TODO\n\1raise NotImplementedError()", mine.source)
        theirs.source = without_markers(theirs.source)
    return exercise, solution


def test_marked_lines_are_those_the_solution_adds():
    exercise = "def f(x):\n    y = 0\n    for k in range(3):\n        pass  # TODO\n    return y"
    solution = "def f(x):\n    y = 0\n    for k in range(3):\n        y += k * x\n    return y"
    assert maker.marked(exercise, solution).splitlines() == [
        "def f(x):", "    y = 0", "    for k in range(3):", "        ### BEGIN SOLUTION", "        y += k * x",
        "        ### END SOLUTION", "    return y"]


def test_an_assignment_needs_a_homework_and_something_to_write():
    exercise, solution = part1_pair()
    with pytest.raises(ValueError, match="no homework 'part9': expected one of part1"):
        maker.make_assignment("part9", exercise, solution)
    with pytest.raises(ValueError, match="no cell of the exercise differs from its solution"):
        maker.make_assignment("part1", solution, solution)


def test_an_assignment_made_from_a_homework_gives_its_points(autograded):
    """Made by make_assignment.py from an exercise and its solution (Part 1's): the solution
    gets every point of the homework, the release as handed out none."""
    made = maker.make_assignment("part1", *part1_pair())
    assert made.metadata["dqlesson"] == {"homework": "part1"}
    assert [c.metadata["nbgrader"]["grade_id"] for c in made.cells if c.metadata["nbgrader"]["solution"]] == \
        ["solution_03", "solution_07"]          # the class and the controller loop
    assert scores(autograded, "made") == (sum(PARTS.values()), 0)


def scores(autograded, name):
    """``(score of the source's solution, score of the release as handed out)`` of assignment ``name``."""
    solution, release = autograded[name, f"{name}_solution"], autograded[name, f"{name}_release"]
    assert float(solution["max_score"]) == float(release["max_score"])
    return float(solution["score"]), float(release["score"])


@pytest.mark.parametrize("name", sorted(p.name for p in (REPO / "course" / "source").iterdir() if p.is_dir()))
def test_every_assignment_gives_its_solution_all_points_and_the_release_none(nbgrader, autograded, name):
    """Each assignment of course/source (Part 1's hand-made one, and those made by
    make_assignment.py): the source's solution gets the homework's points, the release none."""
    nb = nbformat.read(str(REPO / "course" / "source" / name / f"{name}.ipynb"), as_version=4)
    key = nb.metadata.get("dqlesson", {}).get("homework", "part1")
    release = nbformat.read(str(nbgrader.course / "release" / name / f"{name}.ipynb"), as_version=4)
    assert "BEGIN SOLUTION" not in "\n".join(c.source for c in release.cells)
    assert scores(autograded, name) == (sum(HOMEWORKS[key].parts.values()), 0)


def test_the_sandboxed_graders_points_go_into_the_gradebook(nbgrader, autograded, tmp_path):
    """course/sandboxed_grades.py puts the CSV of ``python -m dqgrade`` (here one written by
    hand in its format: a right student, a wrong one, and one held for review at 0) into
    nbgrader's gradebook as the grading cells' manual scores; nbgrader's export then gives them,
    with no ``autograde`` (no student code run as the instructor)."""
    course = nbgrader.course                                    # `autograded` put the assignment into the gradebook
    grades = tmp_path / "grades.csv"
    header = ["student", "notebook", *PARTS, "total", "status", "problems"]
    wrong = dict(PARTS, fkm=0, plot=0)
    lines = [header,
             ["sandbox_right", "sandbox_right.ipynb", *(f"{v:g}" for v in PARTS.values()), "10", "graded", ""],
             ["sandbox_wrong", "sandbox_wrong.ipynb", *(f"{v:g}" for v in wrong.values()), "6", "graded", ""],
             ["sandbox_held", "sandbox_held.ipynb", *("0" for _ in PARTS), "0", "needs review", "held: 10 point(s)"]]
    with grades.open("w", newline="") as file:
        csv.writer(file).writerows(lines)
    python = nbgrader.python
    done = subprocess.run([str(python), str(REPO / "course" / "sandboxed_grades.py"), str(grades),
                           "--assignment", "homework", "--gradebook", str(course / "gradebook.db")],
                          capture_output=True, text=True, timeout=STEP_TIMEOUT, cwd=course, env=nbgrader.env)
    assert done.returncode == 0, done.stderr
    nbgrader("export")
    rows = {r["student_id"]: r for r in csv.DictReader((course / "grades.csv").open()) if r["assignment"] == "homework"}
    full = sum(PARTS.values())
    assert float(rows["sandbox_right"]["score"]) == full
    assert float(rows["sandbox_wrong"]["score"]) == full - PARTS["fkm"] - PARTS["plot"]
    assert float(rows["sandbox_held"]["score"]) == 0 and float(rows["sandbox_held"]["max_score"]) == full
    refused = subprocess.run([str(python), str(REPO / "course" / "sandboxed_grades.py"), str(course / "nbgrader_config.py"),
                              "--assignment", "homework", "--gradebook", str(course / "gradebook.db")],
                             capture_output=True, text=True, timeout=STEP_TIMEOUT, cwd=course, env=nbgrader.env)
    assert refused.returncode == 2 and "is not a CSV of python -m dqgrade" in refused.stderr
