"""Part 1's answers, asked in the student's kernel: what its class and loop give, as bounded JSON.

:func:`answer` builds the student's robots, calls ``fkm``, ``translation_jacobian`` and ``plot``
at the questions (and fkm and the Jacobian at every row of the θ history, up to
:data:`~dqlesson.homework.part1.controller.OWN_ROWS`, so that the loop is judged with the
student's own robot too) and reads ``theta_history`` with the kernel's reader (float type, rows
appended as one array, origin in dqlesson's code). Every value crosses as :func:`encode` writes
it and :func:`decode` reads it back; each call is kept under its :func:`call_key`. It imports
nothing of :data:`~dqlesson.homework.part1.WITHHELD`: the grading kernel lacks those modules.
"""
from __future__ import annotations

import json
import math

import numpy as np

from ...dq import DQ
from ...lessons import part1 as lesson
from ..fault import TooSlow, call, error_text, time_budget
from ..figures import watch_drawing
from ..origin import dqlesson_origin, inherited_origin, reference_origin
from .controller import OWN_ROWS
from .history import HISTORY_NAME, read_history
from .robot_class import REFERENCES

__all__ = ["answer", "encode", "decode", "call_key", "floats_from", "ROBOT_NAME", "MAX_VALUES", "MAX_HISTORY",
           "MAX_CALLS", "ANSWER_CPU", "MAX_LINES", "MAX_POINTS"]

#: Numbers one answer may hold (a larger answer is kept as its shape only).
MAX_VALUES = 4096
#: Rows of the θ history kept (longer ones are kept as their shape only: the lesson's loop stops
#: after at most MAX_ITERATIONS = 10 000 steps).
MAX_HISTORY = 20_001
#: Calls recorded; a question beyond them has no answer in the record, so its check fails.
MAX_CALLS = 6000
#: CPU seconds the kernel's answer may take in all (every call also within the call limit).
ANSWER_CPU = 120.0
#: The names the homework asks for.
ROBOT_NAME = "TwoDofPlanarRobot"
#: Attribute names read from a robot (properties included), besides its ``__dict__`` and slots.
_LENGTH_NAMES = ("l1", "l2", "lengths")
_METHODS = ("fkm", "translation_jacobian", "plot")


# ---------------------------------------------------------------------- values as plain data
def _floats(array):
    return [float(v) if math.isfinite(v) else repr(float(v)) for v in np.ravel(array)]


def floats_from(values):
    return np.array([float(v) for v in values], dtype=float)


def encode(value):
    """A student's answer as JSON-able plain data (runs inside the kernel; never raises)."""
    try:
        if value is None:
            return {"kind": "none"}
        is_dq = isinstance(value, DQ) or (callable(getattr(value, "vec8", None)) and "DQ" in type(value).__name__)
        numbers = value.vec8() if is_dq else value
        try:
            array = np.asarray(numbers, dtype=float)
        except Exception:  # noqa: BLE001 - not numbers: symbols, or something else
            array = None
        if array is not None and is_dq:
            return {"kind": "dq", "values": _floats(array.reshape(8))}
        if array is not None:
            if array.size > MAX_VALUES:
                return {"kind": "other", "type": "ndarray", "text": f"an array of shape {array.shape}"}
            return {"kind": "array", "shape": list(array.shape), "values": _floats(array)}
        objects = np.asarray(numbers, dtype=object)
        symbols = sorted({str(s) for v in objects.ravel() for s in getattr(v, "free_symbols", ())})[:8]
        if symbols:
            return {"kind": "symbols", "names": symbols, "dq": is_dq}
    except Exception:  # noqa: BLE001 - fall through: described by its type
        pass
    try:
        text = repr(value)[:60]
    except Exception:  # noqa: BLE001
        text = f"<{type(value).__name__}>"
    return {"kind": "other", "type": type(value).__name__[:60], "text": text}


class _Opaque:
    """A value that is no number (the judge's copy of an answer that was not numbers)."""

    def __init__(self, type_name, text):
        self._text = text
        self.__class__ = type(type_name if type_name.isidentifier() else "object", (_Opaque,), {})

    def __repr__(self):
        return self._text


def decode(data):
    """The value a recorded answer stands for (in the grader)."""
    kind = data["kind"]
    if kind == "none":
        return None
    if kind == "dq":
        return DQ(list(floats_from(data["values"])))
    if kind == "array":
        shape = tuple(int(n) for n in data["shape"])
        values = floats_from(data["values"])
        if math.prod(shape) != values.size:
            raise ValueError("an array whose shape does not match its values")
        return values.reshape(shape).copy()          # owns its memory: no view to trace
    if kind == "symbols":
        import sympy  # only for an answer recorded as symbols
        symbols = [sympy.Symbol(str(n)) for n in data["names"][:8]]
        if data.get("dq"):
            return DQ(symbols + [0] * (8 - len(symbols)))
        return np.array(symbols + [0] * max(0, 3 - len(symbols)), dtype=object)
    return _Opaque(str(data["type"]), str(data["text"]))


#: Lines, and points per line, kept of a drawing (what the checks look for is a few points).
MAX_LINES, MAX_POINTS = 50, 1024


def _drawing_data(drawing):
    lines = [{"points": _floats(np.asarray(m, dtype=float)[:MAX_POINTS]),
              "line": any(p is m for p in drawing.paths)} for m in drawing.marks[:MAX_LINES]]
    return {"kind": "drawing", "lines": lines, "views": [_floats(np.ravel(v)) for v in drawing.views[:MAX_LINES]],
            "hidden": int(getattr(drawing, "hidden", 0))}


# ---------------------------------------------------------------------- the answer (in the kernel)
def call_key(*parts):
    """A call's key in the record: its parts as JSON (the same call has the same key, asked once)."""
    return json.dumps([_floats(p) if isinstance(p, np.ndarray) else p for p in parts])


def _attributes(robot):
    """The numbers a robot keeps: ``__dict__``, slots and l1/l2/lengths, as plain data."""
    found = {}
    names = list(getattr(robot, "__dict__", {}) or {}) if isinstance(getattr(robot, "__dict__", None), dict) else []
    for klass in type(robot).__mro__:
        slots = getattr(klass, "__slots__", ())
        names += [slots] if isinstance(slots, str) else list(slots) if isinstance(slots, (tuple, list)) else []
    for name in [*names[:50], *_LENGTH_NAMES]:
        if not isinstance(name, str) or name in found or name.startswith("__"):
            continue
        ok, value = call(getattr, robot, name)
        if ok and not callable(value):
            data = encode(value)
            if data["kind"] in ("array", "dq"):
                found[name] = data
    return found


class _Asker:
    """Asks the student's code the questions and keeps every answer as plain data."""

    def __init__(self, target):
        self.target, self.calls, self.robots = target, {}, {}
        self.slow = {}              # method -> the answer that ran out of time: not asked again, answered so

    def keep(self, key, answer):
        if len(self.calls) < MAX_CALLS and key not in self.calls:
            self.calls[key] = answer
        return answer

    def robot(self, lengths):
        """The student's robot built with ``lengths`` (once), or None when building failed."""
        lengths = tuple(lengths) if lengths == ("instance",) else tuple(float(v) for v in lengths)
        if lengths in self.robots:
            return self.robots[lengths]
        key = call_key("new", list(lengths))
        ok, robot = call(self.target, *lengths)
        if not ok:
            self.keep(key, {"kind": "error", "type": "Error", "text": str(robot)[:300]})
            robot = None
        else:
            methods = {name: (dqlesson_origin(method) or "") for name in _METHODS
                       for ok, method in [call(getattr, robot, name, None)] if ok and callable(method)}
            self.keep(key, {"kind": "robot", "index": len(self.robots), "attributes": _attributes(robot),
                            "methods": methods, "none": robot is None})
        self.robots[lengths] = robot
        return robot

    def ask(self, lengths, name, theta, watch_plot=False):
        """The answer of ``robot.<name>(theta)`` recorded (its value, exception or drawing)."""
        robot = self.robot(lengths)
        index = list(self.robots).index(tuple(lengths) if tuple(lengths) == ("instance",)
                                        else tuple(float(v) for v in lengths))
        key = call_key("call", index, name, np.asarray(theta, dtype=float))
        if robot is None or key in self.calls:
            return
        if name in self.slow:       # its later calls get the same answer: the time ran out, not "never asked"
            self.keep(key, dict(self.slow[name], after=None))
            return
        ok, method = call(getattr, robot, name, None)
        if ok and not callable(method):      # no such method: the robot's record says which it has
            return
        argument = np.array(theta, dtype=float)
        if not ok:                           # e.g. the budget ran out just before: recorded like the call's own fault
            value = method
        elif watch_plot:
            with watch_drawing() as watch:
                ok, value = call(method, argument)
                answer = _drawing_data(watch.drawing(value)) if ok else None
                if ok and answer is None:
                    answer = {"kind": "error", "type": "LookupError", "text": "drew nothing the check could read"}
        else:
            ok, value = call(method, argument)
            answer = encode(value) if ok else None
        if not ok:
            slow = value.startswith(("took more than", "did not return", "was not called", "was stopped"))
            answer = {"kind": "error", "type": "TooSlow" if slow else "Error", "text": value}
            if slow:
                self.slow[name] = answer
        answer["after"] = _floats(argument) if not np.array_equal(argument, np.asarray(theta, dtype=float)) else None
        self.keep(key, answer)


def _class_info(target):
    is_type = isinstance(target, type)
    info = {"type": is_type, "origin": dqlesson_origin(target) or "",
            "name": str(getattr(target, "__name__", type(target).__name__))[:60]}
    if not is_type and not callable(target):           # an instance: its class is judged
        info["type"], info["instance"] = True, True
    if info["type"] and not info["origin"]:
        info["base"] = inherited_origin(target, REFERENCES)     # (module, class name) or None
    return info


def _history_data(history, references=REFERENCES):
    """``(data, rows)``: ``theta_history`` as plain data (its rows, float type, aliasing and origin),
    and the rows (n, 2) at which the student's own fkm and Jacobian are asked (none for dqlesson's run)."""
    none = np.zeros((0, 2))
    origin = reference_origin(history, references) or dqlesson_origin(history)
    if origin:
        return {"kind": "dqlesson", "origin": origin, "type": type(history).__name__[:60]}, none
    series, _ = read_history(history)
    if series.rows is not None and len(series.rows) > MAX_HISTORY:
        return {"kind": "other", "type": "ndarray", "text": f"an array of {len(series.rows)} rows"}, none
    if series.rows is None:
        data = encode(history)
        if data["kind"] != "array" or not data.get("shape"):
            return data, none
        if math.prod(data["shape"]) > 2 * MAX_HISTORY:
            return {"kind": "other", "type": "ndarray", "text": f"an array of shape {tuple(data['shape'])}"}, none
        values = floats_from(data["values"])
        return data, (values.reshape(-1, 2) if values.size % 2 == 0 else none)
    data = {"kind": "array", "shape": list(series.rows.shape), "values": _floats(series.rows),
            "dtype": str(series.dtype), "aliased": bool(series.aliased)}
    return data, np.asarray(series.rows, dtype=float).reshape(-1, 2)


def answer(namespace, questions):
    """The student's answers to ``questions`` as plain data (run in the kernel; never raises).

    Parameters
    ----------
    namespace : dict
        The kernel's user namespace after the student's cells.
    questions : dict
        What :func:`~dqlesson.homework.part1.questions` returned (with ``"variation"`` in a variation's run).

    Returns
    -------
    dict
        JSON-able: ``version``, ``missing`` (names not defined), ``class`` (what
        ``TwoDofPlanarRobot`` is), ``history`` (``theta_history`` as numbers) and ``calls``
        (every answer of the student's code, keyed by the call). The judge takes the task's given
        values from its own questions, never from the record.
    """
    try:
        with time_budget(ANSWER_CPU):
            return _answer(namespace, questions)
    except Exception as e:  # noqa: BLE001 — the answer never raises; the judge names the fault
        return {"version": 2, "missing": [], "class": None, "history": None, "calls": {}, "fault": error_text(e)}


def _answer(namespace, questions):
    variation = questions.get("variation")
    given = dict(questions["given"], **(variation or {}).get("given", {}))
    data = {"version": 2, "missing": [], "class": None, "history": None, "calls": {}}
    target = instance = namespace.get(ROBOT_NAME)
    if ROBOT_NAME not in namespace:
        data["missing"].append(ROBOT_NAME)
    elif target is not None:                        # None: defined, not answered yet (the judge says so)
        data["class"] = _class_info(target)
        if data["class"].get("instance"):
            target = type(target)
            data["class"]["attributes"] = _attributes(instance)
    rows = np.zeros((0, 2))
    if HISTORY_NAME not in namespace:
        data["missing"].append(HISTORY_NAME)
    else:
        data["history"], rows = _history_data(namespace[HISTORY_NAME])
    if target is None or data["class"]["origin"] or data["class"].get("base") or not callable(target):
        return data                                     # nothing of the student's to ask
    asker = _Asker(target)
    if data["class"].get("instance"):                  # the instance itself answers for the run
        asker.robots[("instance",)] = instance
        asker.keep(call_key("instance"), {"kind": "robot", "index": 0, "attributes": {}, "methods": {
            name: (dqlesson_origin(method) or "") for name in _METHODS
            for ok, method in [call(getattr, instance, name, None)] if ok and callable(method)}})
    if variation is None and questions.get("only") != "controller":
        for lengths in questions["lengths"]:            # every robot first: a slow method spends no constructor's time
            asker.robot(lengths)
        every = questions["configurations"] + questions["postures"] + [given["theta0"]]
        for lengths in questions["lengths"]:
            for name in ("fkm", "translation_jacobian"):
                for theta in every:
                    asker.ask(lengths, name, theta)
        for lengths, theta in questions["plots"]:
            asker.ask(lengths, "plot", theta, watch_plot=True)
    run_lengths = questions.get("run_lengths") or list(lesson.HOMEWORK_LENGTHS)
    history = data["history"]
    if history and history.get("kind") == "array" and history.get("shape"):
        for theta in [given["theta0"], questions["configurations"][0], *questions["postures"],
                      *rows[:questions.get("own_rows", OWN_ROWS)]]:
            if not np.all(np.isfinite(theta)):
                continue
            for name in ("fkm", "translation_jacobian"):
                asker.ask(("instance",) if data["class"].get("instance") else run_lengths, name, theta)
    asker.robot(run_lengths)
    data["calls"] = asker.calls
    return data
