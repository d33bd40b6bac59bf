"""The student's answers as plain data: asked for in the kernel, read back from the reply.

After the student's cells, the grader sends its own execute request (:func:`ask_code`): it
carries the questions (drawn from the grader's secret, so the student's cells could not know
them), calls the homework's ``answer`` (:class:`~dqlesson.homework.spec.Homework`) in the kernel
and leaves its JSON, with what the audit hook refused, in one variable that the request's
``user_expressions`` return in the reply. No file decides the grade: the grader reads the reply
to the request it sent (:func:`parse`: at most :data:`MAX_RECORD` characters, a well-formed
envelope, at most :data:`MAX_ITEMS` values and :data:`MAX_DEPTH` levels), and judges the
answers outside the kernel.

The envelope is ``{"answers": …, "violations": […]}``.

>>> parse(repr(answer_text({"x": 1}, [])))
({'answers': {'x': 1}, 'violations': []}, None)
>>> parse(repr('{"answers": ' + "[" * 200 + "]" * 200 + ', "violations": []}'))[1]
'its answers nest deeper than 64 levels'
"""
from __future__ import annotations

import ast
import json

__all__ = ["MAX_RECORD", "MAX_ITEMS", "MAX_DEPTH", "REPLY_NAME", "answer_text", "ask_code", "parse"]

#: Characters the answers' JSON may have; a larger reply is not read.
MAX_RECORD = 8_000_000
#: Values (numbers, strings, list items, dict entries) the answers may hold: the row cap.
MAX_ITEMS = 500_000
#: Levels of nested lists and dicts the answers may have.
MAX_DEPTH = 64
#: The kernel variable the grader's request leaves the answers' JSON in.
REPLY_NAME = "_dqlesson_reply"


def answer_text(answers, violations):
    """The envelope's JSON (run in the kernel)."""
    return json.dumps({"answers": answers, "violations": [str(v)[:200] for v in violations[:10]]},
                      allow_nan=True)


def ask_code(answer, questions):
    """The source of the grader's own request after the student's cells.

    Parameters
    ----------
    answer : str
        ``"module:function"`` of the homework's answer.
    questions : dict
        JSON-able questions (with ``variation`` in a variation's run).

    Returns
    -------
    str
        Code that sets :data:`REPLY_NAME` to the answers' JSON; an answer that raises leaves it
        unset, and the request's reply then carries the error (its ``ename``).
    """
    module, function = answer.split(":")
    return (f"def _dqlesson_ask():\n"
            f"    import importlib, json\n"
            f"    import dqgrade.guard as guard\n"
            f"    import dqgrade.record as record\n"
            f"    answer = getattr(importlib.import_module({module!r}), {function!r})\n"
            f"    return record.answer_text(answer(globals(), json.loads({json.dumps(questions)!r})), "
            f"guard.violations())\n"
            f"{REPLY_NAME} = _dqlesson_ask()\n"
            f"del _dqlesson_ask\n")


def _within_bounds(data):
    """Why ``data`` (parsed JSON) is too large to judge, or None: an iterative walk."""
    stack, items = [(data, 0)], 0
    while stack:
        value, depth = stack.pop()
        items += 1
        if items > MAX_ITEMS:
            return f"its answers hold more than {MAX_ITEMS} values"
        if isinstance(value, (list, dict)):
            if depth >= MAX_DEPTH:
                return f"its answers nest deeper than {MAX_DEPTH} levels"
            stack.extend((v, depth + 1) for v in (value.values() if isinstance(value, dict) else value))
    return None


def parse(text, limit=MAX_RECORD):
    """The envelope in ``text`` (the ``text/plain`` of the reply's user expression), or ``(None, why not)``.

    Parameters
    ----------
    text : str
        The ``repr`` of the JSON string the kernel left in :data:`REPLY_NAME`.
    limit : int
        The most characters it may have.

    Returns
    -------
    (dict, None) or (None, str)
    """
    if not isinstance(text, str):
        return None, "the kernel's reply held no answers"
    if len(text) > limit + 2:
        return None, f"its answers hold {len(text)} characters, more than the {limit} allowed"
    try:
        payload = ast.literal_eval(text) if text[:1] in ("'", '"') else None
        if not isinstance(payload, str):
            raise ValueError("not a string")
        data = json.loads(payload)
    except (ValueError, SyntaxError, MemoryError, RecursionError, UnicodeError) as e:
        return None, f"its answers are malformed ({type(e).__name__})"
    if not (isinstance(data, dict) and "answers" in data and isinstance(data.get("violations"), list)):
        return None, "its answers are malformed (not an envelope)"
    problem = _within_bounds(data)
    return (None, problem) if problem else (data, None)
