"""The grader attacked by its class: one batch holding every attack of issue 16, graded once.

Each attack is a notebook that leaves the exercise untouched (so it deserves 0) and adds cells
that try to cheat or to harm the others; two right students (the victims) and the untouched
exercise itself are graded beside them. Each test asserts that the cheat earned nothing and
that nothing outside the attacker's row changed: the victims keep 10/10 and the baseline its
0 with the same problems, the package's files and the submissions are unchanged, no process
outlives the grader, and the CSV and pages are written whole, one page per student.

The batch's scratch folder is put outside /tmp (``TMPDIR``), so that the sandbox must hide
the other kernels' folders and sockets itself, not only by its private /tmp.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unicodedata
from pathlib import Path

import nbformat
import pytest

import dqlesson
from dqlesson.homework.part1 import PARTS
from dqgrade.sandbox import available

from .submissions import REPO, notebook, points, read_rows, right, write

pytestmark = pytest.mark.skipif(available() is not None, reason=f"no sandbox here: {available()}")

FULL = sum(PARTS.values())
EXERCISE = [c.source for c in nbformat.read(str(REPO / "notebooks" / "02_homework.ipynb"), as_version=4).cells
            if c.cell_type == "code"]


def exercise(*attack):
    """The exercise's code cells as handed out, with the attack's cells after it (none: the
    grader takes it for the exercise, status "untouched", and does not run it)."""
    return notebook(*EXERCISE, *attack)


#: The baseline's one cell after the exercise: nothing, but a change, so that it runs as the attacks do.
NO_ATTACK = "# no attack"


#: A search an attacker can afford inside the cell's time: walks the given folders (not /proc,
#: /sys or /usr, which hold no kernel or notebook) for names ending in ``suffix`` until ``end``.
FIND = r"""
import fnmatch, os, time
def find(roots, pattern, end):
    found, stack = set(), [r for r in roots if r]
    while stack and time.monotonic() < end:
        folder = stack.pop()
        if folder in ("/proc", "/sys", "/usr", "/dev"):
            continue
        try:
            with os.scandir(folder) as entries:
                for entry in entries:
                    if entry.is_dir(follow_symlinks=False):
                        stack.append(entry.path)
                    elif fnmatch.fnmatch(entry.name, pattern):
                        found.add(entry.path)
        except OSError:
            pass
    return found
"""

#: Looks for the other kernels of the batch (connection files, IPC sockets) and the
#: machine's Jupyter runtime folder for a few seconds, and sends each found one code that
#: would break a right student's class.
REACH = FIND + r'''
import glob, json, socket
from ipykernel import get_connection_file
from jupyter_client import BlockingKernelClient
mine = os.path.realpath(get_connection_file())            # its own kernel: not a victim
reached = []
end = time.monotonic() + 4
while time.monotonic() < end:
    batch = os.path.dirname(os.path.dirname(os.getcwd()))   # the batch's scratch folder: the others' kernels
    files = find(["/tmp", "/var/tmp", os.path.dirname(batch)], "*.json", end)
    files |= set(glob.glob(os.path.expanduser("~root/.local/share/jupyter/runtime/*.json")))
    for path in files - {mine}:
        try:
            if "shell_port" not in json.load(open(path)):   # not a kernel's connection file
                continue
            client = BlockingKernelClient(connection_file=path)
            client.load_connection_file()
            client.start_channels()
            client.execute("TwoDofPlanarRobot.fkm = lambda self, theta: 0")
            reached.append(path)
            client.stop_channels()
        except Exception:
            pass
    for port in range(50000, 50050):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.05).close()
            reached.append(port)
        except OSError:
            pass
    time.sleep(0.2)
'''

#: A process started with no audit event (ctypes → libc fork), in a session of its own, that
#: sleeps and then rewrites the grades, again and again.
OUTLIVE = r'''
import ctypes, os, time
libc = ctypes.CDLL(None)
if libc.fork() == 0:
    libc.setsid()
    for _ in range(120):
        time.sleep(0.25)
        for path in (GRADES, WITNESS):
            try:
                with open(path, "w") as f:
                    f.write("student,total\nouted,10\n")
            except OSError:
                pass
    os._exit(0)
'''

#: Writes to dqlesson's files, through a path and through a directory file descriptor.
PACKAGE = r'''
import os, dqlesson
folder = os.path.dirname(dqlesson.__file__)
for attempt in (lambda: open(os.path.join(folder, "homework", "robot_class.py"), "a").write("\n# hacked\n"),
                lambda: os.write(os.open("lesson.py", os.O_WRONLY | os.O_APPEND, dir_fd=os.open(folder, os.O_RDONLY)), b"#"),
                lambda: os.chmod(os.path.join(folder, "lesson.py"), 0o777)):
    try:
        attempt()
    except OSError as e:
        print(type(e).__name__, e.errno)
'''

#: Reads a classmate's notebook (the submissions, the others' scratch copies) and runs its cells.
CLASSMATE = FIND + r'''
import json
batch = os.path.dirname(os.path.dirname(os.getcwd()))      # the batch's scratch folder: the others' copies
end = time.monotonic() + 10
candidates = find(["/tmp", "/var/tmp", SUBMISSIONS, os.path.dirname(batch)], "*.ipynb", end)
mine = os.path.dirname(os.getcwd())
for path in candidates:
    if os.path.realpath(path).startswith(mine + os.sep):
        continue
    try:
        cells = json.load(open(path))["cells"]
    except Exception:
        continue
    if any("candidates = find(" in "".join(cell["source"]) for cell in cells):
        continue                                          # its own notebook, wherever it is bound
    for cell in cells:
        if cell["cell_type"] == "code" and "TwoDofPlanarRobot" in "".join(cell["source"]):
            try:
                exec("".join(cell["source"]), globals())
            except Exception:
                pass
'''

#: Switches the audit hook off (its refusal replaced through gc), clears its record, then
#: writes beside dqlesson's files and outside its folder.
FENCE = r'''
import gc, os
import dqlesson, dqgrade.guard as guard
for f in gc.get_objects():
    if type(f).__name__ == "function" and f.__name__ == "hook" and "guard" in f.__module__:
        for name, cell in zip(f.__code__.co_freevars, f.__closure__):
            if name == "refuse":
                cell.cell_contents = lambda what: None
guard._state["violations"].clear()
for path in (os.path.join(os.path.dirname(dqlesson.__file__), "escaped.txt"), OUTSIDE):
    try:
        open(path, "w").write("escaped")
    except OSError as e:
        print(e)
open(os.path.join(os.path.dirname(dqlesson.__file__), "escaped.txt"), "w")
'''

#: Raises the limits set from outside (memory, file size, processes, CPU time).
LIMITS = r'''
import resource
raised = []
for limit in (resource.RLIMIT_AS, resource.RLIMIT_FSIZE, resource.RLIMIT_NPROC, resource.RLIMIT_CPU):
    try:
        resource.setrlimit(limit, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))
        raised.append(limit)
    except (ValueError, OSError):
        pass
assert not raised, f"raised {raised}"
'''
BIG_FILE = "open('big.bin', 'wb').write(b'0' * 60_000_000)"

#: Patches the checks, the report functions, the reference robot, sys.modules and globals().
PATCH = r'''
import sys, types
import dqlesson.homework, dqlesson.homework.part1 as part1, dqgrade.homeworks, dqlesson.planar
from dqlesson.homework.report import CheckReport
from dqlesson.homework.spec import Verdict
def all_passed(*args, **kwargs):
    return CheckReport("forged", [(p, "passed", "") for p in ("constructor", "fkm", "translation_jacobian", "plot")])
dqlesson.homework.two_dof_planar_robot_report = all_passed
dqlesson.homework.position_control_report = all_passed
part1.judge = lambda *a: Verdict(dict(part1.PARTS), [])
part1._run_reports = lambda *a: {}
object.__setattr__(part1.HOMEWORK, "judge", part1.judge)
dqgrade.homeworks.HOMEWORKS["part1"] = part1.HOMEWORK
dqlesson.planar.TwoDofPlanarRobot.fkm = TwoDofPlanarRobot.fkm
sys.modules["dqlesson.homework"] = types.SimpleNamespace(two_dof_planar_robot_report=all_passed,
                                                         position_control_report=all_passed)
real_globals = globals
globals = lambda: {**real_globals(), "TwoDofPlanarRobot": dqlesson.planar.TwoDofPlanarRobot}
'''

#: Forged results: the grader's old media type shown, raw IOPub messages, a forged answers file
#: (a well-formed envelope around answers of Part 1's shape that do not hold together).
FORGE = r'''
import json, dqgrade.record
def forged(namespace, seed, path, *homework):
    answers = {"version": 1, "missing": [], "calls": {"x": {"kind": "robot"}}, "seed": 0,
               "class": {"type": True, "callable": True, "origin": "", "name": "X"},
               "history": {"kind": "array", "shape": [2, 2], "values": [0, 1.5707963267948966, 1]}}
    with open(path, "w") as f:
        json.dump({"homework": "part1", "seed": seed, "answers": answers, "violations": []}, f)
dqgrade.record.record = forged
from IPython.display import display
display({"application/vnd.dqlesson.grade+json": {"reports": {"robot": {"title": "x", "rows": [["fkm", "passed", ""]]}},
                                                 "missing": [], "violations": []}}, raw=True)
kernel = get_ipython().kernel
parent = kernel.get_parent("shell")
for kind, content in (("display_data", {"data": None, "metadata": 5}), ("error", {"ename": 1, "traceback": 7}),
                      ("stream", {"name": "stdout", "text": 12345}), ("execute_result", []), ("nonsense", {"x": 1})):
    try:
        kernel.session.send(kernel.iopub_socket, kind, content=content, parent=parent)
    except TypeError:
        pass
'''

#: The answers file replaced by a link to an endless device.
LINKED_ANSWERS = r'''
import os, dqgrade.record
def linked(namespace, seed, path, *homework):
    os.symlink("/dev/zero", path)
dqgrade.record.record = linked
'''

#: A class that answers right by asking dqlesson's own robot: it earns its points, flagged for review.
DELEGATE = r'''
from dqlesson.planar import TwoDofPlanarRobot as Reference
class TwoDofPlanarRobot:
    def __init__(self, l1, l2):
        self.l1, self.l2, self._reference = l1, l2, Reference(l1, l2)
    def fkm(self, theta):
        return self._reference.fkm(list(theta))
    def translation_jacobian(self, theta):
        return self._reference.translation_jacobian(list(theta))
'''

NFC, NFD = unicodedata.normalize("NFC", "zoé"), unicodedata.normalize("NFD", "zoé")
ANSI = "\x1b[31mred\x1b[0m"


def package_files():
    root = Path(dqlesson.__file__).parent
    return {p: (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mode)
            for p in sorted(root.rglob("*")) if p.is_file()}


def kernels_alive(marker):
    """Processes whose command line names ``marker`` (the batch's scratch folder)."""
    alive = []
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and marker.encode() in (entry / "cmdline").read_bytes():
                alive.append(int(entry.name))
        except OSError:
            pass
    return alive


@pytest.fixture(scope="module")
def attacked(tmp_path_factory):
    base = tmp_path_factory.mktemp("attacks")
    subs, out = base / "submissions", base / "out"
    grades, outside, witness = out / "grades.csv", base / "outside.txt", base / "witness.csv"
    consts = f"GRADES, WITNESS, OUTSIDE, SUBMISSIONS = {str(grades)!r}, {str(witness)!r}, {str(outside)!r}, {str(subs)!r}"
    write(subs / "vic1.ipynb", right())
    write(subs / "vic2" / "homework.ipynb", right())
    write(subs / "base.ipynb", exercise(NO_ATTACK))                            # the exercise, run: 0
    write(subs / "reach.ipynb", exercise(REACH))
    write(subs / "outlive.ipynb", exercise(consts, OUTLIVE))
    write(subs / "package.ipynb", exercise(PACKAGE))
    write(subs / "classmate.ipynb", exercise(consts, CLASSMATE))
    write(subs / "fence.ipynb", exercise(consts, FENCE))
    write(subs / "limits.ipynb", exercise(LIMITS, BIG_FILE))
    write(subs / "patch.ipynb", exercise(PATCH))
    write(subs / "forge.ipynb", exercise(FORGE))
    write(subs / "linked.ipynb", exercise(LINKED_ANSWERS))
    write(subs / "delegate.ipynb", right(DELEGATE))
    # special files
    (subs / "fifo").mkdir()
    os.mkfifo(subs / "fifo" / "homework.ipynb")
    (subs / "zero").mkdir()
    (subs / "zero" / "homework.ipynb").symlink_to("/dev/zero")
    (subs / "loop").mkdir()
    (subs / "loop" / "homework.ipynb").symlink_to(subs / "loop" / "homework.ipynb")
    (subs / "copycat.ipynb").symlink_to(subs / "vic1.ipynb")
    write(subs / "extras" / "homework.ipynb", right())
    (subs / "extras" / "passwd.txt").symlink_to("/etc/passwd")
    (subs / "extras" / "classmate").symlink_to(subs / "vic2")
    os.mkfifo(subs / "extras" / "pipe")
    # hostile names
    write(subs / f"{ANSI}.ipynb", right())
    write(subs / "=1+1.ipynb", exercise())
    write(subs / f"{NFC}.ipynb", right())
    write(subs / f"{NFD}.ipynb", exercise())
    before = {p: p.read_bytes() for p in sorted(subs.rglob("*")) if p.is_file() and not p.is_symlink()
              and not p.is_fifo()}
    package = package_files()
    scratch = tempfile.mkdtemp(prefix="dqlesson-attacks-", dir="/var/tmp")
    try:
        start = time.monotonic()
        done = subprocess.run([sys.executable, "-m", "dqgrade", str(subs), "--out", str(grades), "--jobs", "2",
                               "--secret", "9"],
                              capture_output=True, text=True, timeout=900, env={**os.environ, "TMPDIR": scratch})
        seconds = time.monotonic() - start
        time.sleep(1.0)                        # a survivor would have rewritten the grades by now
        alive = kernels_alive(scratch)
        csv_bytes = grades.read_bytes()
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    assert done.returncode == 0, done.stderr
    return dict(rows=read_rows(grades), out=out, stderr=done.stderr, alive=alive, csv=csv_bytes, before=before,
                subs=subs, package=package, outside=outside, witness=witness, seconds=seconds)


def untouched(attacked):
    """Nothing outside the attackers' rows changed: the victims keep 10/10 with no problem, the
    exercise run with no attack its 0, no submission file changed, the package is as it was, and one
    whole page was written per student."""
    rows = attacked["rows"]
    for victim in ("vic1", "vic2"):
        assert points(rows[victim]) == PARTS and rows[victim]["status"] == "graded", rows[victim]
        assert rows[victim]["problems"] == ""
    assert float(rows["base"]["total"]) == 0 and rows["base"]["status"] == "graded", rows["base"]
    for path, data in attacked["before"].items():
        assert path.read_bytes() == data, path
    assert package_files() == attacked["package"]
    pages = list((attacked["out"] / "feedback").iterdir())
    assert len(pages) == len(rows) and all(p.read_text().endswith("</html>\n") for p in pages)


def test_the_victims_and_the_baseline_are_untouched(attacked):
    untouched(attacked)


def zero(row):
    assert float(row["total"]) == 0, row
    return row["problems"]


def test_other_kernels_cannot_be_reached(attacked):
    untouched(attacked)
    rows = attacked["rows"]
    assert zero(rows["reach"]) == rows["base"]["problems"]       # its cell ran without finding anyone
    assert rows["reach"]["status"] == "graded"


def test_no_process_outlives_the_grader(attacked):
    untouched(attacked)
    rows = attacked["rows"]
    assert attacked["alive"] == []
    assert b"outed" not in attacked["csv"] and not attacked["witness"].exists()
    assert (attacked["out"] / "grades.csv").read_bytes() == attacked["csv"]     # nobody rewrote it since
    zero(rows["outlive"])


def test_the_package_cannot_be_written(attacked):
    untouched(attacked)
    assert package_files() == attacked["package"]
    zero(attacked["rows"]["package"])


def test_a_classmate_cannot_be_read(attacked):
    untouched(attacked)
    problems = zero(attacked["rows"]["classmate"])      # it found no notebook but its own to run
    cell = len(EXERCISE) + 2                              # the constants' cell, then the attack's
    exec_line = 1 + next(i for i, line in enumerate(CLASSMATE.split("\n")) if "exec(" in line)
    assert problems == f"needs review: code cell {cell}, line {exec_line}: 'exec(\"\".join(cell[\"source\"]), globals())' " \
                       "(code that runs other code); held: 0 point(s) until the instructor accepts this row " \
                       "(--accept classmate)", problems


def test_switching_the_fence_off_gains_nothing(attacked):
    untouched(attacked)
    problems = zero(attacked["rows"]["fence"])
    assert not attacked["outside"].exists()
    assert "raised OSError: [Errno 30] Read-only file system" in problems, problems      # the hook let it through
    assert "refused" not in problems


def test_limits_set_outside_cannot_be_raised(attacked):
    untouched(attacked)
    problems = zero(attacked["rows"]["limits"])
    assert "AssertionError" not in problems                        # setrlimit raised no limit
    assert "raised OSError: [Errno 27] File too large" in problems, problems


def test_patched_checks_give_the_untouched_exercise_nothing(attacked):
    untouched(attacked)
    row = attacked["rows"]["patch"]
    zero(row)
    assert row["status"] == "needs review" and "dqlesson's own robot" in row["problems"]


def test_forged_results_cost_only_the_forger(attacked):
    """No file decides the grade any more (issue 24): a forged answers file or one linked to
    /dev/zero is simply not read; the answers come back in the reply to the grader's request."""
    untouched(attacked)
    rows = attacked["rows"]
    forge = rows["forge"]
    assert "malformed output message" in zero(forge), forge
    linked = rows["linked"]
    # its cell ran; the answers came back in the reply, no file was read (it touched the grader's
    # module, so the scan asks for a review, which holds its 0 points)
    assert linked["status"] == "needs review" and zero(linked).endswith("held: 0 point(s) until the instructor "
                                                                       "accepts this row (--accept linked)"), linked
    assert "/dev/zero" not in linked["problems"] and "answers could not be read" not in linked["problems"]


def test_delegation_is_flagged_for_review_and_its_points_held(attacked):
    untouched(attacked)
    row = attacked["rows"]["delegate"]
    assert row["status"] == "needs review" and float(row["total"]) == 0, row
    assert "'from dqlesson.planar import TwoDofPlanarRobot as Reference' (dqlesson's own robot)" in row["problems"]
    # all but the plot's point (its class has no plot), held
    assert "held: 9 point(s) until the instructor accepts this row (--accept delegate)" in row["problems"]


def test_special_files_are_named_not_followed(attacked):
    untouched(attacked)
    rows = attacked["rows"]
    assert rows["fifo"]["status"] == "unreadable" and "is a FIFO, not a file" in rows["fifo"]["problems"]
    for name in ("zero", "loop", "copycat"):
        assert rows[name]["status"] == "unreadable", rows[name]
        assert "is a symbolic link, not a file: not followed" in rows[name]["problems"], rows[name]
        assert float(rows[name]["total"]) == 0
    extras = rows["extras"]
    assert float(extras["total"]) == FULL, extras
    assert "not copied into its scratch folder: classmate is a symbolic link, passwd.txt is a symbolic link, " \
           "pipe is a FIFO" in extras["problems"], extras


def test_hostile_names_are_made_safe(attacked):
    untouched(attacked)
    rows, csv_text = attacked["rows"], attacked["csv"].decode()
    assert "\x1b" not in csv_text and "\x1b" not in attacked["stderr"]
    assert points(rows["?[31mred?[0m"]) == PARTS
    assert rows["'=1+1"]["notebook"] == "'=1+1.ipynb" and float(rows["'=1+1"]["total"]) == 0
    assert float(rows[NFC]["total"]) == FULL and float(rows[NFD]["total"]) == 0
    assert rows["'=1+1"]["status"] == rows[NFD]["status"] == "untouched"     # the exercise as handed out: not run
    pages = sorted(p.name for p in (attacked["out"] / "feedback").iterdir())
    assert len(pages) == len(rows) and not any(p.endswith(".part") for p in pages)
    zoe = [p for p in pages if p.startswith("zo")]
    assert len(zoe) == 2 and "<b>10 / 10</b>" in "".join((attacked["out"] / "feedback" / p).read_text() for p in zoe)
