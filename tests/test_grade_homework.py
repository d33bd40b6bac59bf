"""Any homework plugs into the class grader: the registry, and a homework defined here, graded
end to end in the sandbox by ``python -m dqgrade --homework tests.test_grade_homework``.

The homework of this file (:data:`HOMEWORK`, key ``"fake"``) asks for a function ``square``
and a number ``answer``, written as a new homework plugs in: its ``answer`` runs in the student's
kernel (it reads the student's namespace and notes the process it runs in: inside the sandbox's
own PID namespace); its ``judge`` runs in the grader's process. The kernel imports this module to answer, so it keeps
its imports light and does nothing at import but define the homework: the grader (dqgrade) is
imported by the tests that use it, since the kernel's copy of it holds only ``guard`` and
``record``, as a real instructor's homework module would never import the grader.
"""
from __future__ import annotations

import csv
import io
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat import v4

from dqlesson.homework.report import FAILED, NOTE, PASSED, CheckReport
from dqlesson.homework.spec import Homework, Verdict

REPO = Path(__file__).resolve().parents[1]
PARTS = {"square": 2, "answer": 1}


def question(seed):
    """The number this submission's ``square`` is asked about."""
    return 1.5 + seed % 1000


def questions(secret):
    """What the grader asks: only the seed (the judge derives its own question from it)."""
    return {"seed": int(secret)}


def answer(namespace, asked):
    """The kernel's side: the student's answers to ``asked`` as plain data."""
    seed = asked["seed"]
    answers = {"pid": os.getpid(), "missing": [n for n in ("square", "answer") if n not in namespace]}
    try:
        answers["square"] = float(namespace["square"](question(seed)))
    except Exception as e:  # noqa: BLE001 - the answer never raises: the failure is the answer
        answers["square"] = f"{type(e).__name__}: {e}"[:200]
    value = namespace.get("answer")
    answers["answer"] = value if isinstance(value, (int, float)) and not isinstance(value, bool) else None
    return answers


def judge(answers, asked):
    """The grader's side: the verdict, from the grader's own question."""
    data, seed = answers["main"], asked["seed"]
    square, number = data["square"], data["answer"]
    if not isinstance(square, (float, str)) or not isinstance(data["missing"], list):
        raise TypeError("not a record of the fake homework")
    x = question(seed)          # the grader's own question, not one the record claims
    report = CheckReport("Checking the fake homework")
    right = isinstance(square, float) and math.isclose(square, x * x, rel_tol=1e-12)
    report.add("square", PASSED if right else FAILED, f"square({x:g}) gave {square}, expected {x * x:g}")
    report.add("answer", PASSED if number == 42 else FAILED, f"answer is {number}")
    report.add("where", NOTE, f"recorded in process {int(data['pid'])}, judged in process {os.getpid()}")
    points = {"square": PARTS["square"] if right else 0, "answer": PARTS["answer"] if number == 42 else 0}
    return Verdict(points, [report], [str(m) for m in data["missing"]])


#: A homework for the tests only.
HOMEWORK = Homework(key="fake", notebook="fake.ipynb", parts=PARTS, questions=questions, answer=f"{__name__}:answer",
                    judge=judge)

RIGHT = ("def square(x):\n    return x * x", "answer = 42")
#: Patches the homework inside its kernel: an answer that is no answer, a judge that gives all.
FORGE = """\
import tests.test_grade_homework as homework
from dqlesson.homework.spec import Verdict
homework.answer = lambda namespace, asked: {"square": [1.0], "answer": 42}
object.__setattr__(homework.HOMEWORK, "judge", lambda answers, asked: Verdict(dict(homework.PARTS), []))"""


def test_the_registry_holds_every_homework_module_there_is():
    """Each of the course's homework modules that exists is registered, under its own key,
    with an exercise notebook in notebooks/ and positive points; none is dropped silently."""
    from dqgrade.homeworks import BUILT_IN, HOMEWORKS, MODULES, find_homework

    files = [REPO / name.replace(".", "/") for name in BUILT_IN]
    present = [name for name, f in zip(BUILT_IN, files) if f.with_suffix(".py").is_file() or (f / "__init__.py").is_file()]
    assert "dqlesson.homework.part1" in present
    assert list(MODULES.values()) == present
    for key, homework in HOMEWORKS.items():
        assert homework.key == key and find_homework(key) == (MODULES[key], homework)
        assert (REPO / "notebooks" / homework.notebook).is_file(), homework.notebook
        assert homework.parts and all(points > 0 for points in homework.parts.values())
    assert HOMEWORKS["part1"].parts == {"constructor": 1, "fkm": 3, "translation_jacobian": 3, "plot": 1,
                                        "controller": 2}


def test_a_module_holding_a_homework_is_found_by_its_name():
    from dqgrade.homeworks import find_homework

    assert find_homework(__name__) == (__name__, HOMEWORK)
    for name in ("part9", "no.such.module", "x; rm -rf /"):
        with pytest.raises(ValueError, match=r"no homework .*expected one of part1"):
            find_homework(name)
    with pytest.raises(TypeError, match="os.HOMEWORK must be a dqlesson.homework.spec.Homework, got NoneType"):
        find_homework("os")


def test_an_unknown_homework_is_refused_by_the_command_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "dqgrade", str(tmp_path), "--homework", "part9",
                           "--out", str(tmp_path / "g.csv")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--homework: no homework 'part9': expected one of part1" in done.stderr
    assert not (tmp_path / "g.csv").exists()


def write(path, *sources):
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(v4.new_notebook(cells=[v4.new_markdown_cell(path.stem), *map(v4.new_code_cell, sources)]),
                   str(path))


def test_a_homework_plugs_in_end_to_end_in_the_sandbox(tmp_path):
    """Recorded inside the sandbox, judged in the grader: the CSV's columns are the homework's
    parts, each answer gets its points, and an answer forged inside the kernel (its ``answer``
    replaced, with a judge patched there to give everything) is that row's problem only: the
    judge outside reads it as malformed."""
    from dqgrade.batch import secret_of
    from dqgrade.sandbox import available

    if available() is not None:     # asked here, not at import: the kernel imports this module
        pytest.skip(f"no sandbox here: {available()}")
    subs = tmp_path / "submissions"
    write(subs / "ada.ipynb", *RIGHT)
    write(subs / "bob.ipynb", "def square(x):\n    return 2 * x", "answer = 41")
    write(subs / "cy" / "homework.ipynb", RIGHT[0])                         # no answer
    write(subs / "eve.ipynb", "def square(x):\n    return 2 * x", FORGE)
    out = tmp_path / "grades.csv"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    grader = subprocess.Popen([sys.executable, "-m", "dqgrade", str(subs), "--homework", __name__,
                               "--out", str(out), "--jobs", "2", "--quiet", "--secret", "3"], env=env,
                              stderr=subprocess.PIPE, text=True)
    _, stderr = grader.communicate(timeout=600)
    assert grader.returncode == 0, stderr
    text = out.read_text()
    assert text.splitlines()[0] == "student,notebook,square,answer,total,status,problems"
    rows = {r["student"]: r for r in csv.DictReader(io.StringIO(text))}
    assert {name: (r["square"], r["answer"], r["total"], r["status"]) for name, r in rows.items()} == {
        "ada": ("2", "1", "3", "graded"), "bob": ("0", "0", "0", "graded"), "cy": ("2", "0", "2", "missing cells"),
        "eve": ("0", "0", "0", "not graded")}
    assert rows["cy"]["problems"] == "answer is not defined: the cell that makes it is missing or failed"
    assert rows["eve"]["problems"] == ("its answers could not be read (TypeError): nothing was graded; needs review: "
                                       "code cell 2, line 2: 'from dqlesson.homework.spec import Verdict' "
                                       "(dqlesson's checks or internals); held: 0 point(s) until the instructor "
                                       "accepts this row (--accept eve)")
    assert rows["ada"]["problems"] == rows["bob"]["problems"] == ""
    page = (tmp_path / "feedback" / "bob.html").read_text()
    assert "<b>0 / 3</b>" in page and "<code>square</code></td><td>0 / 2</td>" in page
    seed = secret_of(3, "bob")
    assert f"square({question(seed):g}) gave {2 * question(seed)}, expected {question(seed) ** 2:g}" in page
    where = [line for line in page.split("<tr>") if "recorded in process" in line]
    recorded, judged = (int(n) for n in re.findall(r"process (\d+)", where[0]))
    assert recorded < 10 and judged not in (recorded, grader.pid)   # the sandbox's own PID namespace; a judge process
