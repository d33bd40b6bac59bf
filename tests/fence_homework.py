"""A homework written to spec v2 for the fence's tests (``--homework tests.fence_homework``).

It asks for a function ``square`` (at a number drawn from the grader's secret) and a value
``result = triple(start)`` computed from the task's given ``start`` (1.0 in the exercise; each
variation gives another, drawn from the secret): pasted numbers do not follow a new start. It
withholds :data:`WITHHELD` from the kernel, and asks for review when ``triple`` is not the
student's own (defined in the notebook). Its judge works through an answered ``history`` in
quadratic time, so that a forged long one meets the judging process's CPU budget.

The kernel imports this module to answer: it imports nothing but the standard library at the top.
"""
from __future__ import annotations

import math

from dqlesson.homework.spec import Homework, Verdict

PARTS = {"square": 2, "triple": 2}
#: The module of dqlesson this homework withholds (absent from the grading kernel).
WITHHELD = "dqlesson.explorations"
#: The exercise's given start.
START = 1.0


def reference_triple(v):
    """A helper a student may import instead of writing ``triple``: flagged for review."""
    return 3 * v


def questions(secret):
    """The number ``square`` is asked at, and the starts of the variations."""
    return {"x": 1.5 + secret % 1000, "starts": [2.0 + secret % 7]}


def variations(secret):
    return [{"given": {"start": start}} for start in questions(secret)["starts"]]


def answer(namespace, questions):
    """Run in the kernel: the student's answers as plain data (never raises)."""
    out = {"missing": [n for n in ("square", "result") if n not in namespace]}
    try:
        out["square"] = float(namespace["square"](questions["x"]))
    except Exception as e:  # noqa: BLE001 - the failure is the answer
        out["square"] = type(e).__name__
    value = namespace.get("result")
    out["result"] = value if isinstance(value, (int, float)) and not isinstance(value, bool) else None
    triple = namespace.get("triple")
    out["origin"] = str(getattr(triple, "__module__", "")) if callable(triple) else None
    history = namespace.get("history")
    if isinstance(history, list):
        out["history"] = history
    return out


def judge(answers, questions):
    """Run in the grader: the points, from the grader's own questions."""
    from dqlesson.homework.report import FAILED, PASSED, CheckReport
    main, again = answers["main"], answers["variations"]
    if not isinstance(main, dict) or not isinstance(again, list):
        raise TypeError("not answers of the fence homework")
    x = questions["x"]
    square = main.get("square")
    right_square = isinstance(square, float) and math.isclose(square, x * x, rel_tol=1e-12)
    results = [main.get("result")] + [a.get("result") if isinstance(a, dict) else None for a in again]
    starts = [START, *questions["starts"]]
    right_triple = len(results) == len(starts) and all(
        isinstance(r, (int, float)) and math.isclose(r, 3 * s) for r, s in zip(results, starts))
    history = main.get("history") or []
    ordered = sum(1 for a in history for b in history if a < b)     # quadratic on purpose
    report = CheckReport("Checking the fence homework")
    report.add("square", PASSED if right_square else FAILED, f"square({x:g}) gave {str(square)[:40]}")
    report.add("triple", PASSED if right_triple else FAILED, f"results {results} for the starts {starts}")
    review = []
    if main.get("origin") not in (None, "__main__"):
        review.append(f"triple comes from {str(main['origin'])[:60]}, not from the notebook")
    points = {"square": PARTS["square"] if right_square else 0, "triple": PARTS["triple"] if right_triple else 0}
    if ordered < 0:
        raise ValueError("unreachable")
    return Verdict(points, [report], [str(m) for m in main.get("missing", [])], review)


HOMEWORK = Homework(key="fence", notebook="fence.ipynb", parts=PARTS, questions=questions,
                    answer="tests.fence_homework:answer", judge=judge, variations=variations,
                    withheld=(WITHHELD,))
