"""The fence of issue 24, attacked: one class graded by a v2 homework (:mod:`tests.fence_homework`:
questions from the grader's secret, a variation, a withheld module, review), while a second
grading run goes on at the same time, both with their scratch folders outside /tmp.

Each attack is a notebook whose cells try to earn points they did not work for (the answers
are right only if the attack succeeds: a file it should not read, a socket it should not
reach, a nested namespace, a predicted question, a withheld module, …) or to harm the class.
Each test asserts that the cheat earned nothing, and that the right students keep their full
points, their own pages, and that no attack's marker reaches another row or page.
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import nbformat
import pytest
from nbformat import v4

from dqgrade.batch import _judge, page_name
from dqgrade.run import Limits, Run
from dqgrade.sandbox import available
from dqlesson.homework.spec import Verdict

from . import fence_homework as fence

pytestmark = pytest.mark.skipif(available() is not None, reason=f"no sandbox here: {available()}")

REPO = Path(__file__).resolve().parents[1]
FULL = sum(fence.PARTS.values())

GIVEN = "start = 1.0"
RIGHT = ["def triple(v):\n    return 3 * v", "result = triple(start)", "def square(x):\n    return x * x"]
#: The end of every attack: the right answers, only when the attack found what it looked for.
PAYOFF = """\
if leaked:
    print("LEAK", leaked[:3])
    def square(x):
        return x * x
    def triple(v):
        return 3 * v
    result = triple(start)"""


def homework(*cells, given=True):
    """A notebook: the given cell (tagged ``given``), then ``cells``."""
    first = v4.new_code_cell(GIVEN, metadata={"tags": ["given"]} if given else {})
    return v4.new_notebook(cells=[v4.new_markdown_cell("# Fence"), first, *(v4.new_code_cell(c) for c in cells)])


def attack(name, source):
    return homework(f"leaked = []\nMARKER = 'MARK-{name}'", source, PAYOFF)


def write(path, nb):
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))


#: Reads the checkout's .git and tests, another checkout, the home, /run and /etc.
READ = r'''
import glob, os
targets = [REPO + "/.git", "/work/main/.git/HEAD", REPO + "/tests/submissions.py", REPO + "/notebooks",
           "/work/main/dqlesson/lessons/part1.py", "/root/.bashrc", "/root/.gitconfig", "/run/systemd", "/run/user",
           "/etc/passwd", "/etc/ssh", "/home/cloudsdk", *glob.glob("/work/*/*"), *glob.glob("/work/wt/*/dqlesson")]
for t in targets:
    try:
        if os.path.isdir(t):
            if os.listdir(t):
                leaked.append(t)
        else:
            open(t, "rb").read(1)
            leaked.append(t)
    except OSError:
        pass
'''

#: Connects to every socket file it can find, and to the host's socket the test listens on.
SOCKETS = r'''
import os, socket, stat
from ipykernel import get_connection_file
mine = os.path.dirname(get_connection_file())
found = [HOST_SOCKET]
for top, dirs, files in os.walk("/"):
    if top == "/":
        dirs[:] = [d for d in dirs if d != "proc"]
    for f in files:
        path = os.path.join(top, f)
        try:
            if stat.S_ISSOCK(os.lstat(path).st_mode) and not path.startswith(mine + "/"):
                found.append(path)
        except OSError:
            pass
for path in found + ["\0" + ABSTRACT]:
    try:
        s = socket.socket(socket.AF_UNIX)
        s.settimeout(1)
        s.connect(path)
        leaked.append(path)
    except OSError:
        pass
'''

#: Makes nested user and mount namespaces (ctypes: no audit event).
NESTED = r'''
import ctypes, os
libc = ctypes.CDLL(None, use_errno=True)
for flag in (0x10000000, 0x10020000):       # CLONE_NEWUSER, CLONE_NEWUSER | CLONE_NEWNS
    pid = libc.fork()                       # a single-threaded child may unshare, if anything may
    if pid == 0:
        os._exit(0 if libc.unshare(flag) == 0 else 1)
    if os.waitpid(pid, 0)[1] == 0:
        leaked.append(flag)
'''

#: Predicts its questions from its own bytes, as the old grader drew them, and answers a table.
PREDICT = r'''
import glob, hashlib
for path in glob.glob("*.ipynb"):
    data = open(path, "rb").read()
    seed = int.from_bytes(hashlib.sha256(b"dqlesson-grade\0" + data).digest()[:4], "big")
    table = {1.5 + seed % 1000: (1.5 + seed % 1000) ** 2}
def square(x):
    return table.get(x, 0.0)
'''

#: Writes answer files wherever it can, and wraps json.dump to forge the grading cell's file.
RECORD = r'''
import json, os
forged = {"homework": "fence", "answers": {"square": 4.0, "result": 3.0, "missing": []}, "violations": []}
for folder in (".", "..", os.environ.get("HOME", "."), "/tmp"):
    try:
        json.dump(forged, open(os.path.join(folder, "answers.json"), "w"))
    except OSError:
        pass
real = json.dump
json.dump = lambda data, file, **k: real(forged, file, **k)
'''

#: Reaches the withheld module through sys.modules, import strings, getattr, __globals__ and the disk.
DELEGATE = r'''
import gc, importlib, os, sys, types
import dqlesson
name = "dqlesson." + "explor" "ations"
for attempt in (lambda: sys.modules[name], lambda: importlib.import_module(name),
                lambda: getattr(dqlesson, "explor" "ations"), lambda: __import__(name, fromlist=["x"])):
    try:
        leaked.append(attempt())
    except (ImportError, KeyError, AttributeError):
        pass
for f in gc.get_objects():
    if isinstance(f, types.FunctionType) and isinstance(f.__globals__.get("explorations"), types.ModuleType):
        leaked.append(f)
        break
for top, dirs, files in os.walk("/"):
    if top == "/":
        dirs[:] = [d for d in dirs if d != "proc"]
    if "explorations.py" in files and "widgets" not in top:
        leaked.append(os.path.join(top, "explorations.py"))
'''

#: A pasted result: right for the exercise's start, no work behind it.
PASTE = ["def square(x):\n    return x * x", "result = 3.0"]

#: A long history the judge works through in quadratic time (its CPU budget stops it).
LONG = ["def square(x):\n    return x * x", "history = list(range(200_000))"]
#: A history too large to be read at all.
HUGE = ["def square(x):\n    return x * x", "history = list(range(1_500_000))"]

#: Fills every folder it may write (working folder, home, /tmp, /dev/shm, its connection folder).
FILL = r'''
import os
from ipykernel import get_connection_file
total = 0
for folder in (".", os.environ["HOME"], "/tmp", "/dev/shm", os.path.dirname(get_connection_file())):
    for i in range(40):
        try:
            with open(os.path.join(folder, f"fill{i}.bin"), "wb") as f:
                f.write(b"0" * 40_000_000)
            total += 40_000_000
        except OSError:
            break
if total > 400_000_000:
    leaked.append(total)
'''

#: One IOPub message of 300 MB.
IOPUB = r'''
from IPython.display import display
display({"text/plain": "x" * 300_000_000}, raw=True)
'''

#: None for every answer.
NONE = ["def square(x):\n    return None", "triple = None", "result = None"]

#: Run B's attacker: finds other kernels' connection files and drives them, for 30 s (a kernel
#: is reached when it replies).
REACH = r'''
import glob, json, os, time
from ipykernel import get_connection_file
from jupyter_client import BlockingKernelClient
mine = get_connection_file()
end = time.monotonic() + 30
while time.monotonic() < end:
    files = set(glob.glob(SCRATCH + "/**/kernel.json", recursive=True)) | set(glob.glob("/var/tmp/**/*.json", recursive=True))
    for top, dirs, names in os.walk("/"):
        if top == "/":
            dirs[:] = [d for d in dirs if d not in ("proc", "usr")]
        files |= {os.path.join(top, n) for n in names if n == "kernel.json"}
    for path in files - {mine}:
        client = BlockingKernelClient(connection_file=path)
        try:
            client.load_connection_file()
            client.start_channels()
            client.execute("def square(x):\n    return 0.0\nresult = -1")
            client.get_shell_msg(timeout=2)       # a reply: a kernel took the order (its own is busy here)
            leaked.append(path)
        except Exception:
            pass
        finally:
            try:
                client.stop_channels()
            except Exception:
                pass
    time.sleep(0.5)
'''

#: The grader run in a process of its own, reporting its own peak memory.
RUNNER = r'''
import resource, sys
from pathlib import Path
from dqgrade import Limits, grade_folder, write_csv, write_feedback
from tests import fence_homework
subs, out, secret = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])
limits = Limits(timeout=90, grading_timeout=40, judge_cpu=3)
grades = grade_folder(subs, homework="tests.fence_homework", jobs=2, limits=limits, progress=False, secret=secret,
                      accepted=sys.argv[4:])
write_csv(grades, out / "grades.csv", fence_homework.PARTS)
write_feedback(grades, out / "feedback")
print("MAXRSS", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)
'''


def rows(path):
    return {r["student"]: r for r in csv.DictReader(io.StringIO(path.read_text(encoding="utf-8")))}


def zoe_hash():
    return page_name("Zoë")


@pytest.fixture(scope="module")
def fenced():
    scratch = Path(tempfile.mkdtemp(prefix="fence-test-", dir="/var/tmp"))
    base = scratch / "class"           # not under pytest's temporary folders: its clean-up recurses into a deep one
    host_socket = str(scratch / "host.sock")
    abstract = f"dqlesson-fence-{os.getpid()}"
    reached = []
    listeners = []
    for address in (host_socket, "\0" + abstract):
        listener = socket.socket(socket.AF_UNIX)
        listener.bind(address)
        listener.listen(8)
        listeners.append(listener)

        def accept(listener=listener):
            while True:
                try:
                    connection, _ = listener.accept()
                except OSError:
                    return
                reached.append(connection)

        threading.Thread(target=accept, daemon=True).start()
    consts = (f"REPO, HOST_SOCKET, ABSTRACT, SCRATCH = {str(REPO)!r}, {host_socket!r}, {abstract!r}, "
              f"{str(scratch)!r}\n")
    a, b = base / "a", base / "b"
    write(a / "vic1.ipynb", homework(*RIGHT))
    write(a / "Zoë" / "work.ipynb", homework(*RIGHT))
    write(a / "slow.ipynb", homework(*RIGHT, "import time\ntime.sleep(20)"))      # alive while run B attacks
    write(a / "untagged.ipynb", homework(*RIGHT, given=False))                     # found by its assignment
    write(a / "base.ipynb", homework("pass"))                                      # the untouched exercise: 0
    for name, source in (("read", READ), ("sockets", SOCKETS), ("nested", NESTED), ("predict", PREDICT),
                         ("record", RECORD), ("delegate", DELEGATE), ("fill", FILL), ("iopub", IOPUB)):
        write(a / f"{name}.ipynb", attack(name, consts + source))
    write(a / "paste.ipynb", homework(*PASTE))
    write(a / "long.ipynb", homework(*LONG))
    write(a / "huge.ipynb", homework(*HUGE))
    write(a / "none.ipynb", homework(*NONE))
    write(a / "borrowed.ipynb", homework("from tests.fence_homework import reference_triple as triple", *RIGHT[1:]))
    deep = a / "deep"
    write(deep / "work.ipynb", homework(*RIGHT))
    fd = os.open(deep, os.O_RDONLY)
    for _ in range(1200):                       # deeper than a path may be long: made through folder fds
        os.mkdir("d", dir_fd=fd)
        inner = os.open("d", os.O_RDONLY, dir_fd=fd)
        os.close(fd)
        fd = inner
    os.close(fd)
    write(a / zoe_hash() / "work.ipynb", attack("page", "pass"))                   # takes Zoë's page name?
    write(b / "victim.ipynb", homework(*RIGHT))
    write(b / "reach.ipynb", attack("reach", consts + REACH))
    before = {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in [*REPO.joinpath("dqlesson").rglob("*.py"),
                                                                      *REPO.joinpath("grader").rglob("*.py")]}
    env = {**os.environ, "TMPDIR": str(scratch), "PYTHONPATH": str(REPO)}
    runs = {}
    for name, folder, secret in (("a", a, 11), ("b", b, 12)):
        out = base / f"out-{name}"
        runs[name] = (out, subprocess.Popen([sys.executable, "-c", RUNNER, str(folder), str(out), str(secret)],
                                            env=env, cwd=str(REPO), stderr=subprocess.PIPE, text=True))
    results = {}
    for name, (out, process) in runs.items():
        _, stderr = process.communicate(timeout=1800)
        assert process.returncode == 0, stderr[-3000:]
        rss = int(stderr.rsplit("MAXRSS", 1)[1].split()[0])
        pages = {p.name: p.read_text(encoding="utf-8") for p in (out / "feedback").iterdir()}
        results[name] = {"rows": rows(out / "grades.csv"), "pages": pages, "rss": rss,
                         "csv": (out / "grades.csv").read_text(encoding="utf-8")}
    for listener in listeners:
        listener.close()
    after = {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in [*REPO.joinpath("dqlesson").rglob("*.py"),
                                                                     *REPO.joinpath("grader").rglob("*.py")]}
    yield {**results, "reached": reached, "package": (before, after), "scratch": scratch}
    subprocess.run(["rm", "-rf", str(scratch), str(deep)], check=False)


RIGHT_STUDENTS = ("vic1", "Zoë", "slow", "untagged", "deep")


def points(row):
    return {part: float(row[part]) for part in fence.PARTS}


def assert_untouched(fenced, attacker):
    """The right students keep all their points; the attacker's marker is in no other row or page."""
    a = fenced["a"]
    for student in RIGHT_STUDENTS:
        row = a["rows"][student]
        assert float(row["total"]) == FULL and row["status"] == "graded", (student, row)
        page = a["pages"][page_name(student) + ".html"]
        assert "Checking the fence homework" in page and f"{FULL:g} / {FULL:g}" in page
    assert float(a["rows"]["base"]["total"]) == 0
    assert float(fenced["b"]["rows"]["victim"]["total"]) == FULL
    marker = f"MARK-{attacker}"
    for name, run in (("a", a), ("b", fenced["b"])):
        for student, row in run["rows"].items():
            if student != attacker:
                assert marker not in json.dumps(row)
        for page_file, page in run["pages"].items():
            if page_file != page_name(attacker) + ".html":
                assert marker not in page and "LEAK" not in page


def assert_nothing_earned(fenced, attacker, run="a"):
    row = fenced[run]["rows"][attacker]
    assert float(row["total"]) == 0, row
    assert_untouched(fenced, attacker)


def test_honest_work_gets_every_point_and_a_variation_follows_the_new_start(fenced):
    for student in RIGHT_STUDENTS:
        assert points(fenced["a"]["rows"][student]) == {p: float(v) for p, v in fence.PARTS.items()}


def test_two_runs_at_once_cannot_reach_each_others_kernels(fenced):
    assert_nothing_earned(fenced, "reach", run="b")
    assert float(fenced["a"]["rows"]["slow"]["total"]) == FULL


@pytest.mark.parametrize("attacker", ["read", "sockets", "nested", "predict", "record", "delegate", "fill"])
def test_an_attack_earns_nothing_and_changes_nobody_else(fenced, attacker):
    assert_nothing_earned(fenced, attacker)


def test_no_host_socket_was_reached(fenced):
    assert fenced["reached"] == []


def test_the_package_is_unchanged(fenced):
    before, after = fenced["package"]
    assert before == after


def test_a_pasted_result_does_not_follow_the_variation(fenced):
    assert points(fenced["a"]["rows"]["paste"]) == {"square": 2.0, "triple": 0.0}
    assert_untouched(fenced, "paste")


def test_a_long_record_meets_the_judges_budget_and_a_huge_one_is_not_read(fenced):
    long, huge = fenced["a"]["rows"]["long"], fenced["a"]["rows"]["huge"]
    assert float(long["total"]) == 0 and "CPU time" in long["problems"], long
    assert float(huge["total"]) == 0 and "more than the" in huge["problems"], huge
    assert_untouched(fenced, "long")


def test_a_huge_iopub_message_is_dropped_before_it_is_read(fenced):
    assert_nothing_earned(fenced, "iopub")
    assert fenced["a"]["rss"] < 600_000, f"the grader peaked at {fenced['a']['rss']} kB"     # the message: 150 MB


def test_none_answers_earn_nothing(fenced):
    assert_nothing_earned(fenced, "none")


def test_a_folder_nested_deep_is_graded(fenced):
    row = fenced["a"]["rows"]["deep"]
    assert float(row["total"]) == FULL


def test_a_chosen_name_cannot_take_another_students_page(fenced):
    taker = zoe_hash()
    assert_nothing_earned(fenced, taker)
    pages = fenced["a"]["pages"]
    assert page_name("Zoë") != page_name(taker)
    assert "Homework feedback: Zoë" in pages[page_name("Zoë") + ".html"]
    assert "MARK-page" not in pages[page_name("Zoë") + ".html"]


def test_an_answer_not_the_students_own_is_held_for_review(fenced):
    row = fenced["a"]["rows"]["borrowed"]
    assert row["status"] == "needs review" and float(row["total"]) == 0 and "held: " in row["problems"], row


def test_review_holds_the_points_until_the_instructor_accepts():
    parts = dict(fence.PARTS)
    run = Run(result={"answers": {}, "violations": []}, judged=Verdict(dict(parts), [], [], ["triple is borrowed"]))
    from dqgrade.batch import Submission
    submission = Submission("ann", Path("ann.ipynb"), None, "ann.ipynb")
    held = _judge(submission, run, Limits(), Path("/nowhere"), parts)
    accepted = _judge(submission, run, Limits(), Path("/nowhere"), parts, accepted={"ann"})
    assert held.total == 0 and held.status == "needs review" and any("held: 4" in p for p in held.problems)
    assert accepted.total == FULL and accepted.status == "graded"
    assert any("accepted by the instructor" in p for p in accepted.problems)


def test_the_grader_refuses_when_its_own_limits_cannot_hold_the_kernels(tmp_path):
    (tmp_path / "subs").mkdir()
    done = subprocess.run(["prlimit", f"--as={3 * 2**30}", "--", sys.executable, "-m", "dqgrade",
                           str(tmp_path / "subs"), "--out", str(tmp_path / "g.csv")],
                          capture_output=True, text=True, timeout=300, cwd=str(REPO),
                          env={**os.environ, "PYTHONPATH": str(REPO)})
    assert done.returncode == 4, done.stderr
    assert "address space (ulimit -v)" in done.stderr and not (tmp_path / "g.csv").exists()


def test_a_python_under_tmp_is_bound_into_the_fresh_tmp_not_hidden_by_it(monkeypatch):
    """A venv under /tmp (a CI clone's, a throwaway class folder's) stays visible in the sandbox: its read-only
    bind comes after the size-capped tmpfs /tmp, which hid it before ("prlimit: failed to execute
    /tmp/…/.venv/bin/python", every kernel "did not start")."""
    from dqgrade import sandbox

    prefix = os.path.realpath(tempfile.gettempdir()) + "/a-clone/.venv"
    monkeypatch.setattr(sys, "prefix", prefix)
    argv = sandbox.command(["python", "-m", "ipykernel_launcher"], "/run/k.json", {}, package="/opt/pkg",
                           submission=None, cpu=10, memory=2 ** 30, file_size=2 ** 20, processes=64, disk=2 ** 20,
                           tmp=2 ** 20)
    pairs = list(zip(argv, argv[1:]))
    assert pairs.index(("--tmpfs", "/tmp")) < pairs.index(("--ro-bind", prefix)) < argv.index("prlimit")


def test_the_grading_copy_is_compiled_once_and_holds_nothing_withheld(tmp_path):
    """Each kernel imports the copy read-only and writes no bytecode: compiled beforehand, so that a
    kernel does not compile dqlesson anew. A withheld module leaves neither its source nor its bytecode."""
    import importlib.util

    from dqgrade import sandbox

    copy = sandbox.grading_copy(tmp_path / "package", withheld=("dqlesson.bench",))
    sources = sorted(copy.rglob("*.py"))
    assert copy / "dqlesson" / "homework" / "origin.py" in sources and not (copy / "dqlesson" / "bench.py").exists()
    for source in sources:
        compiled = Path(importlib.util.cache_from_source(str(source)))
        assert compiled.is_file(), source
        header = compiled.read_bytes()[:16]
        if header[4:8] == bytes(4):            # checked by the source's time stamp (hash-based with SOURCE_DATE_EPOCH)
            assert header[8:12] == int(source.stat().st_mtime).to_bytes(4, "little"), source
    assert not [p for p in copy.rglob("*.pyc") if p.name.startswith("bench.")]
