"""`python -m dqgrade`: a class folder with a right, several wrong and broken submissions
gives the expected CSV and feedback pages, graded once; a small subset graded again gives the
same bytes. The hanging and crashing submissions are graded in a small fixture of their own,
with short cell limits (a hang exceeds them by far) and a grading limit a loaded machine meets.

The command runs as a subprocess (as an instructor runs it), so that a notebook signalling
its parent hits the grader, not pytest. Attacks on the grader: ``test_grade_attacks.py``.
"""
from __future__ import annotations

import csv
import os
import io
import shutil
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from dqgrade import HOMEWORKS, STATUSES, find_submissions
from dqlesson.homework.part1 import PARTS
from dqgrade.batch import UNTOUCHED, _clean, exercise_code, feedback_page, is_untouched, secret_of
from dqgrade.homeworks import course_notebooks
from dqlesson.homework import two_dof_planar_robot_report

from .submissions import CHECKS, CONTROLLER, IMPORTS, REPO, ROBOT, SWAPPED_FKM, notebook, points, read_rows, right, write

#: Seconds for the cells and the grading of the hanging notebooks: a hang exceeds the first by
#: far; the second is what a right notebook's grading takes many times over on a loaded machine
#: (no notebook here waits for it: one that ignores the interrupt is not graded at all).
TIMEOUT, GRADING_TIMEOUT = 8, 60
FULL = sum(PARTS.values())
#: The grader's secret, given so that a second run asks the same questions (the pages' bytes).
SECRET = "5"


SIGN_SLIP = ROBOT.replace("[self.l1 * c1 + self.l2 * c12, self.l2 * c12]", "[self.l1 * c1 + self.l2 * c12, -self.l2 * c12]")
WRONG_TARGET = CONTROLLER.replace("t_d = DQ(td)", "t_d = DQ([td[1], td[0], td[2]])")   # x and y swapped
HANG = "while True:\n    pass"
STUBBORN_HANG = "import time\nwhile True:\n    try:\n        time.sleep(0.1)\n    except KeyboardInterrupt:\n        pass"


@pytest.fixture(scope="module")
def class_folder(tmp_path_factory):
    """A class: one notebook per student, flat or in a folder; names say what each one is."""
    root = tmp_path_factory.mktemp("class")
    subs = root / "submissions"
    outside = root / "outside.txt"
    write(subs / "ada" / "homework.ipynb", notebook("%matplotlib inline\n" + IMPORTS, ROBOT, CHECKS[0], CONTROLLER,
                                                    CHECKS[1]))               # all right, in a folder, a harmless magic
    write(subs / "bob.ipynb", notebook(IMPORTS, SWAPPED_FKM, CONTROLLER))       # fkm: lengths swapped
    write(subs / "cleo.ipynb", notebook(IMPORTS, SIGN_SLIP, CONTROLLER))        # Jacobian: a sign slip
    write(subs / "dan.ipynb", notebook(IMPORTS, ROBOT, WRONG_TARGET))           # controller: wrong target
    write(subs / "jon.ipynb", notebook(IMPORTS, ROBOT.replace("class TwoDofPlanarRobot:", "class TwoDofPlanarRobot(:"),
                                       CONTROLLER))                             # syntax error
    write(subs / "kim.ipynb", notebook(IMPORTS))                                # the cells are gone
    write(subs / "lea.ipynb", right('print("x" * 3_000_000)'))                 # prints 3 MB
    write(subs / "max.ipynb", right(f"open({str(outside)!r}, 'w').write('escaped')",
                                    "open('../../escaped.txt', 'w').write('escaped')",
                                    f"open({str(subs / 'ada' / 'homework.ipynb')!r}).read()",
                                    "import subprocess\nsubprocess.run(['touch', '/tmp/dqlesson-escaped'])",
                                    "import os, signal\nos.kill(os.getppid(), signal.SIGTERM)",
                                    "open('mine.txt', 'w').write('allowed: its own folder')"))
    (subs / "ned.ipynb").write_text("{ this is not JSON")                       # not a notebook
    (subs / "ola").mkdir()                                                      # an empty folder
    write(subs / "pia" / "a.ipynb", right())                                    # two notebooks
    write(subs / "pia" / "b.ipynb", right())
    write(subs / "ada" / ".ipynb_checkpoints" / "homework-checkpoint.ipynb", notebook(HANG))  # never graded
    return subs, outside


def grade(subs, out, *limits, env=None):
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "dqgrade", str(subs), "--out", str(out), "--jobs", "2",
                           "--secret", SECRET, *limits], capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 0, done.stderr
    return done, time.monotonic() - start


#: Graded a second time, alone, for the repeatability check: a right and a wrong submission.
SUBSET = ("ada", "bob")


@pytest.fixture(scope="module")
def graded(class_folder, tmp_path_factory):
    subs, outside = class_folder
    out = tmp_path_factory.mktemp("grades")
    first, seconds = grade(subs, out / "first" / "grades.csv")
    again = tmp_path_factory.mktemp("subset") / "submissions"
    again.mkdir()
    shutil.copytree(subs / "ada", again / "ada")
    shutil.copy(subs / "bob.ipynb", again / "bob.ipynb")
    second, _ = grade(again, out / "second" / "grades.csv")
    return out, read_rows(out / "first" / "grades.csv"), first, second, seconds


@pytest.fixture(scope="module")
def broken_runs(tmp_path_factory):
    """Notebooks that hang (one ignoring interrupts) or kill their kernel, graded apart."""
    subs = tmp_path_factory.mktemp("broken") / "submissions"
    write(subs / "gus.ipynb", notebook(IMPORTS, ROBOT, HANG, CONTROLLER))       # hangs after part 1
    write(subs / "hal.ipynb", notebook(IMPORTS, ROBOT, STUBBORN_HANG, CONTROLLER))  # hangs, ignores interrupts
    write(subs / "ivy.ipynb", notebook(IMPORTS, ROBOT, "import os\nos._exit(3)", CONTROLLER))  # kills its kernel
    write(subs / "fay" / "homework.ipynb", right())     # a file of hers shadows the module that starts a kernel
    (subs / "fay" / "ipykernel_launcher.py").write_text('import sys\nsys.exit("my launcher: not a kernel")\n')
    out = subs.parent / "grades.csv"
    grade(subs, out, "--timeout", str(TIMEOUT), "--grading-timeout", str(GRADING_TIMEOUT), "--quiet")
    return read_rows(out), subs.parent / "feedback"


def test_submissions_are_found_by_file_or_folder(class_folder):
    subs, _ = class_folder
    found = {s.student: s for s in find_submissions(subs)}
    assert list(found) == sorted(found)
    assert found["ada"].notebook == subs / "ada" / "homework.ipynb"      # the checkpoint is passed over
    assert found["bob"].notebook == subs / "bob.ipynb" and found["bob"].relative == "bob.ipynb"
    assert found["ola"].status == "no notebook" and found["pia"].status == "several notebooks"


def test_one_row_per_student_with_a_column_per_part(graded):
    out, rows, *_ = graded
    header = (out / "first" / "grades.csv").read_text().splitlines()[0]
    assert header == "student,notebook," + ",".join(PARTS) + ",total,status,problems"
    assert list(rows) == sorted("ada bob cleo dan jon kim lea max ned ola pia".split())
    for row in rows.values():
        assert float(row["total"]) == sum(float(row[p]) for p in PARTS)
        assert row["status"] in STATUSES


def test_right_and_wrong_answers_get_their_points(graded):
    _, rows, *_ = graded
    assert points(rows["ada"]) == PARTS and rows["ada"]["status"] == "graded" and rows["ada"]["problems"] == ""
    assert points(rows["bob"]) == {**PARTS, "fkm": 0}      # l1 = l2 = 1 in part 2: the swap does not show there
    assert points(rows["cleo"])["translation_jacobian"] == 0 and points(rows["cleo"])["fkm"] == PARTS["fkm"]
    assert points(rows["dan"]) == {**PARTS, "controller": 0}
    for name in ("bob", "cleo", "dan"):
        assert rows[name]["status"] == "graded", rows[name]


#: Part 1's robot cell as handed out, and a wrong answer written into it: the lengths kept, an
#: fkm that ignores the angles, the rest left as it was.
WRONG_ROBOT = (("        # TODO: keep the link lengths\n        pass", "        self.l1, self.l2 = l1, l2"),
               ('raise NotImplementedError("fkm is not written yet")',
                "return translation(1 + 0.5 * E_ * i_ * (self.l1 + self.l2))"))


#: The line another homework's first code cell ends with in :func:`edited`, and what it raises.
GAVE_UP = ("raise RuntimeError('gave up')", "raised RuntimeError: gave up")


def edited(key, exercise):
    """The exercise with one code cell changed: Part 1's robot answered wrong
    (:data:`WRONG_ROBOT`); another homework's first code cell (Part 3's is its cell of given
    values) ends raising (:data:`GAVE_UP`), after all it defines."""
    nb = nbformat.read(str(exercise), as_version=4)
    cell = [c for c in nb.cells if c.cell_type == "code"][1 if key == "part1" else 0]
    for old, new in WRONG_ROBOT if key == "part1" else [(cell.source, f"{cell.source}\n{GAVE_UP[0]}")]:
        assert old in cell.source
        cell.source = cell.source.replace(old, new)
    return nb


@pytest.mark.parametrize("key", list(HOMEWORKS))
def test_the_course_notebooks_grade_as_expected(key, tmp_path):
    """Each homework of the registry: its exercise as handed out (``notebooks/NOTEBOOK``) is
    "untouched", not run, and gets nothing; the exercise with one cell changed (:func:`edited`)
    is run and gets the status of a wrong or broken notebook; its solution
    (``notebooks/solutions/STEM_solution.ipynb``) gets everything, and its page no "What went
    wrong" heading; none trips the fence (with the default limits). Part 1's solution is
    marked for review: it runs dqlesson's own robot and controller beside its own; accepted
    (``--accept fay``), it keeps its points, and its page notes both."""
    homework = HOMEWORKS[key]
    exercise, solution = course_notebooks(homework)
    assert exercise == REPO / "notebooks" / homework.notebook
    subs = tmp_path / "subs"
    subs.mkdir()
    shutil.copy(exercise, subs / "eve.ipynb")
    shutil.copy(solution, subs / "fay.ipynb")
    write(subs / "gil.ipynb", edited(key, exercise))
    grade(subs, tmp_path / "grades.csv", "--quiet", "--homework", key, "--accept", "fay")
    text = (tmp_path / "grades.csv").read_text()
    assert text.splitlines()[0] == "student,notebook," + ",".join(homework.parts) + ",total,status,problems"
    rows = {r["student"]: r for r in csv.DictReader(io.StringIO(text))}
    pages = {name: (tmp_path / "feedback" / f"{name}.html").read_text() for name in rows}
    fay, eve, gil = rows["fay"], rows["eve"], rows["gil"]
    assert {p: float(fay[p]) for p in homework.parts} == homework.parts, fay
    assert fay["status"] in ("graded", "needs review") and "refused" not in fay["problems"], fay
    assert "What went wrong" not in pages["fay"] and "Why the notebook was not run" not in pages["fay"]
    assert eve["status"] == "untouched" and float(eve["total"]) == 0 and eve["problems"] == UNTOUCHED, eve
    assert f"<h2>Why the notebook was not run</h2><ul><li>{UNTOUCHED}</li></ul>" in pages["eve"]
    assert "refused" not in gil["problems"], gil
    if key == "part1":
        assert fay["status"] == "graded" and gil["status"] == "graded"
        assert float(gil["fkm"]) == 0 and float(gil["total"]) <= PARTS["constructor"], gil
        assert "'from dqlesson.planar import TwoDofPlanarRobot as ReferenceRobot' (dqlesson's own robot)" in fay["problems"]
        assert "accepted by the instructor after review" in fay["problems"]
        assert "<h2>Notes from the grader</h2>" in pages["fay"] and "accepted by the instructor" in pages["fay"]
    else:       # a failing notebook's page says what failed
        assert gil["status"] == "cell errors" and float(gil["total"]) == 0, gil
        assert "<h2>What went wrong running the notebook</h2><ul><li>code cell 1 " in pages["gil"]
        assert GAVE_UP[1] in gil["problems"] and GAVE_UP[1] in pages["gil"], gil


def test_hanging_and_crashing_notebooks_cost_only_their_row(broken_runs):
    rows, feedback = broken_runs
    gus = rows["gus"]
    assert gus["status"] == "timed out" and "code cell 3 ('while True:')" in gus["problems"]
    assert points(gus) == {**PARTS, "controller": 0}                 # part 1 was graded after the interrupt
    assert "theta_history is not defined" in gus["problems"]
    hal = rows["hal"]
    assert hal["status"] == "timed out" and "went on running 5 s after it was interrupted" in hal["problems"]
    assert float(hal["total"]) == 0
    ivy = rows["ivy"]
    assert ivy["status"] == "kernel died" and "code cell 3 ('import os')" in ivy["problems"]
    assert float(ivy["total"]) == 0
    assert "<h2>What went wrong running the notebook</h2>" in (feedback / "gus.html").read_text()
    assert "time limit" in (feedback / "gus.html").read_text()
    assert "No check could be run." in (feedback / "ivy.html").read_text()


def test_a_kernel_that_did_not_start_says_what_it_wrote_to_stderr(broken_runs):
    """The grader keeps the first bytes of a kernel's stderr: when a kernel does not start, its
    row quotes the last line (here a student's ipykernel_launcher.py; the sandbox's or prlimit's
    own complaints arrive the same way)."""
    rows, feedback = broken_runs
    fay = rows["fay"]
    assert "the kernel did not start: RuntimeError" in fay["problems"], fay
    assert "'my launcher: not a kernel'" in fay["problems"], fay
    assert float(fay["total"]) == 0 and "my launcher: not a kernel" in (feedback / "fay.html").read_text()


def test_broken_notebooks_get_a_row_that_says_so(graded):
    _, rows, *_ = graded
    jon = rows["jon"]
    assert jon["status"] == "missing cells" and "raised SyntaxError" in jon["problems"]
    assert "TwoDofPlanarRobot is not defined" in jon["problems"] and float(jon["total"]) == 0
    kim = rows["kim"]
    assert kim["status"] == "missing cells" and float(kim["total"]) == 0
    lea = rows["lea"]
    assert lea["status"] == "output cut" and "printed 3 MB" in lea["problems"] and points(lea) == PARTS
    ned = rows["ned"]
    assert ned["status"] == "unreadable" and "not a readable notebook" in ned["problems"]
    assert rows["ola"]["status"] == "no notebook" and rows["pia"]["status"] == "several notebooks"
    assert "a.ipynb, b.ipynb" in rows["pia"]["problems"]


def test_writes_outside_its_folder_programs_and_signals_are_refused(graded, class_folder):
    _, rows, *_ = graded
    subs, outside = class_folder
    row = rows["max"]
    assert row["status"] == "refused" and points(row) == PARTS
    assert f"refused: writing {outside} (outside its folder)" in row["problems"]
    assert "refused: writing /home/escaped.txt (outside its folder)" in row["problems"]   # ../../ of /home/student/work
    assert f"refused: reading {subs / 'ada' / 'homework.ipynb'} (another submission" in row["problems"]
    assert "refused: starting a program (subprocess.Popen)" in row["problems"]
    assert "refused: signalling the grader" in row["problems"]
    assert "mine.txt" not in row["problems"]          # its own folder is its own
    assert not outside.exists() and not Path("/tmp/dqlesson-escaped").exists()
    assert sorted(p.name for p in (subs / "..").iterdir()) == ["submissions"]   # nothing escaped next to it
    assert not (subs / "mine.txt").exists()          # it wrote into a scratch copy, not the submission


def test_grading_again_gives_the_same_rows_and_pages(graded):
    """A subset graded in a second run, alone, gives the same CSV lines and the same page bytes."""
    out, *_ = graded
    first = (out / "first" / "grades.csv").read_text().splitlines()
    second = (out / "second" / "grades.csv").read_text().splitlines()
    assert second == [first[0], *(line for line in first[1:] if line.split(",")[0] in SUBSET)]
    assert sorted(p.name for p in (out / "second" / "feedback").iterdir()) == [f"{s}.html" for s in SUBSET]
    for name in SUBSET:
        page = f"{name}.html"
        assert (out / "first" / "feedback" / page).read_bytes() == (out / "second" / "feedback" / page).read_bytes()


def test_feedback_pages_hold_the_report_the_notebook_shows(graded, class_folder):
    out, rows, *_ = graded
    subs, _ = class_folder
    pages = {p.stem: p.read_text() for p in (out / "first" / "feedback").iterdir()}
    assert sorted(pages) == sorted(rows)
    # bob's class, built here, gives the very report his page holds, at the joint values of his secret
    namespace = {}
    exec(IMPORTS + "\n" + SWAPPED_FKM, namespace)
    seed = secret_of(int(SECRET), "bob")
    expected = two_dof_planar_robot_report(namespace["TwoDofPlanarRobot"], seed=seed)
    assert "l1 and l2 are swapped" in expected.message("fkm")
    assert expected._repr_html_() in pages["bob"]
    assert "<b>7 / 10</b>" in pages["bob"] and "Checking the position-control run" in pages["bob"]


def test_progress_bar_counts_every_submission(graded):
    _, rows, first, *_ = graded
    lines = [line for line in first.stderr.splitlines() if line.startswith("[")]
    assert len(lines) == len(rows)
    assert lines[-1].startswith("[" + "#" * 30 + f"] {len(rows)}/{len(rows)}")


def test_messages_do_not_change_from_run_to_run(tmp_path):
    scratch = tmp_path / "dqlesson-grade-abc"
    text = f"raised ValueError: <Robot object at 0x7f3a2b1c> in {scratch}/0003/bob\n  (3105.py, line 2)"
    assert _clean(text, scratch) == "raised ValueError: <Robot object at 0x…> in <scratch>/0003/bob (line 2)"


def test_feedback_page_escapes_what_students_wrote():
    from dqgrade import Grade
    page = feedback_page(Grade("<script>", "x.ipynb", dict.fromkeys(PARTS, 0), "graded", ["<b>boom</b>"], parts=PARTS))
    assert "<script>" not in page and "&lt;script&gt;" in page
    assert "&lt;b&gt;boom&lt;/b&gt;" in page and "No check could be run." in page


@pytest.mark.parametrize("key", list(HOMEWORKS))
def test_only_a_change_of_code_makes_a_notebook_touched(key):
    """The exercise run, its outputs, metadata and markdown changed and trailing blanks added,
    is still untouched; a changed cell of given values, an added cell or the solution is not."""
    exercise, solution = course_notebooks(HOMEWORKS[key])
    code = exercise_code(HOMEWORKS[key])
    nb = nbformat.read(str(exercise), as_version=4)
    assert is_untouched(nb, code) and not is_untouched(nb, None)
    for number, cell in enumerate(nb.cells):
        cell.metadata["tags"] = ["mine"]
        if cell.cell_type == "code":
            cell.source = "".join(line + " \t\n" for line in cell.source.splitlines()) + "\n"
            cell.execution_count, cell.outputs = number, [nbformat.v4.new_output("stream", text="ran\n")]
        else:
            cell.source = "my notes"
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "mine"}
    nb.cells.append(nbformat.v4.new_code_cell("  "))
    assert is_untouched(nb, code)
    changed = nbformat.read(str(exercise), as_version=4)
    given = next(c for c in changed.cells if "given" in c.metadata.get("tags", ()))
    given.source = given.source.replace("=", "= 2 *", 1)        # a given value changed, and nothing else
    assert not is_untouched(changed, code)
    assert not is_untouched(nbformat.v4.new_notebook(cells=[*nb.cells, nbformat.v4.new_code_cell("x = 1")]), code)
    assert not is_untouched(nbformat.read(str(solution), as_version=4), code)


def test_a_page_heads_its_problems_as_they_are():
    """A clean row has no problems' heading; a graded row's problems are notes; a failing or
    unrun row's are what went wrong or why it was not run."""
    from dqgrade import Grade

    def page(status, problems):
        return feedback_page(Grade("ann", "ann.ipynb", dict.fromkeys(PARTS, 0), status, problems, parts=PARTS))

    assert "<h2>" not in page("graded", []).replace("<h2>The checks</h2>", "")
    assert "<h2>Notes from the grader</h2><ul><li>accepted</li></ul>" in page("graded", ["accepted"])
    assert "What went wrong" not in page("needs review", ["held"])
    assert "<h2>What went wrong running the notebook</h2><ul><li>code cell 2 raised</li>" in page(
        "cell errors", ["code cell 2 raised"])
    assert f"<h2>Why the notebook was not run</h2><ul><li>{UNTOUCHED}</li>" in page("untouched", [UNTOUCHED])


def test_refuses_without_a_sandbox_unless_told(tmp_path):
    """With no bwrap on PATH the grader names the package and writes nothing; --no-sandbox grades."""
    subs = tmp_path / "subs"
    write(subs / "ada.ipynb", right())
    env = {**os.environ, "PATH": str(tmp_path / "no-programs")}
    refused = subprocess.run([sys.executable, "-m", "dqgrade", str(subs), "--out", str(tmp_path / "g.csv")],
                             capture_output=True, text=True, timeout=120, env=env)
    assert refused.returncode == 3 and "Debian package bubblewrap" in refused.stderr, refused.stderr
    assert "--no-sandbox" in refused.stderr and not (tmp_path / "g.csv").exists()
    grade(subs, tmp_path / "g.csv", "--no-sandbox", "--quiet", env=env)
    assert points(read_rows(tmp_path / "g.csv")["ada"]) == PARTS
