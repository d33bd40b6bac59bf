"""Part 1's answers read in the judge: what the student's class, robots and loop gave, as the record holds it.

:func:`~dqlesson.homework.part1.answers.answer` asks the student's code in its kernel and keeps every answer
as plain data. The checks (:mod:`.robot_class`, :mod:`.controller`) judge that record directly — in the
notebook and in the class grader alike — and never call the student's objects:

- :class:`Recorded` — what ``TwoDofPlanarRobot`` was: its name, whether a class, a function or an
  instance, its origin, and the robot it built with each pair of lengths (:meth:`Recorded.built`);
- :class:`RecordedRobot` — one robot: the numbers it keeps, where each of its methods comes from, and
  what a method answered at θ (:meth:`RecordedRobot.answer`: a value, a drawing, or what went
  wrong, in :func:`~dqlesson.homework.fault.call`'s words);
- :func:`recorded_history` — ``theta_history``'s rows, float type and aliasing, or dqlesson's own run.

A question the kernel did not answer gets no answer here either, so its check fails.
"""
from __future__ import annotations

import dataclasses
import types

import numpy as np

from ..fault import changed_argument
from ..figures import Drawing
from ..origin import ReferenceAnswer, in_modules
from ..series import AliasedRows
from .answers import MAX_LINES, MAX_POINTS, ROBOT_NAME, call_key, decode, floats_from
from .history import HISTORY_NAME
from .robot_class import REFERENCES

__all__ = ["Recorded", "RecordedRobot", "recorded_history", "check_answers", "NO_ANSWER"]

#: A question the record holds no answer to.
NO_ANSWER = "gave no answer in its kernel (it stopped, or was never asked)"


def _problem(answer):
    """What went wrong in a recorded call, as :func:`~dqlesson.homework.fault.call` writes it."""
    kind, text = str(answer.get("type", "Error")), str(answer.get("text", ""))
    if kind in ("Error", "TooSlow"):                    # the kernel's own call() text
        return text
    return f"raised {kind}: {text}" if text else f"raised {kind}"


def _drawing(data):
    """The :class:`~dqlesson.homework.figures.Drawing` a recorded plot made."""
    views = [floats_from(v) for v in data["views"][:MAX_LINES]]
    if any(v.size != 4 for v in views):
        raise ValueError("a plot's limits that are not 4 numbers")
    drawing = Drawing(views=[((v[0], v[1]), (v[2], v[3])) for v in views], hidden=int(data.get("hidden", 0)))
    for line in data["lines"][:MAX_LINES]:
        points = floats_from(line["points"][:2 * MAX_POINTS]).reshape(-1, 2)
        drawing.marks.append(points)
        if line["line"] and len(points) > 1:
            drawing.paths.append(points)
    return drawing


@dataclasses.dataclass(frozen=True)
class RecordedRobot:
    """One robot of the student's, as the record keeps it.

    Attributes
    ----------
    attributes : types.SimpleNamespace
        The numbers it keeps, by name (its ``__dict__``, slots and ``l1``/``l2``/``lengths``).
    methods : dict
        ``{name: ""}`` for a method of the student's, ``{name: module}`` for one of dqlesson's; a
        method it lacks is absent.
    index : object
        Its key in the record's calls.
    calls : dict
        The record's calls.
    """

    attributes: types.SimpleNamespace
    methods: dict
    index: object
    calls: dict

    def answer(self, name, theta):
        """``(True, value)`` — a number array, a DQ, or for ``plot`` a Drawing — or ``(False, problem)``:
        what ``robot.<name>(theta)`` gave in the kernel."""
        if name not in self.methods:
            return False, "is missing"
        answer = self.calls.get(call_key("call", self.index, name, np.asarray(theta, dtype=float)))
        if answer is None:
            return False, NO_ANSWER
        if answer.get("after") is not None:
            return False, changed_argument(floats_from(answer["after"]))
        if answer["kind"] == "error":
            return False, _problem(answer)
        return True, (_drawing(answer) if name == "plot" else decode(answer))


_NONE = RecordedRobot(types.SimpleNamespace(), {}, None, {})


class Recorded:
    """What ``TwoDofPlanarRobot`` was in the student's kernel, and what it built.

    Attributes
    ----------
    name : str
    origin : str
        The dqlesson module it is (""), when it is dqlesson's own class.
    base : tuple or None
        ``(module, class name)`` of dqlesson's class it derives from.
    instance, factory : bool
        An instance was given (its class is judged), or a function that builds the robot.
    """

    def __init__(self, data):
        info, self._calls = data["class"], data["calls"]
        self.name, self.origin = str(info["name"]), str(info["origin"])
        self.base = tuple(str(part) for part in info["base"]) if info.get("base") else None
        self.instance, self.factory = bool(info.get("instance")), not info["type"]
        self._attributes = info.get("attributes", {})

    def _robot(self, answer, attributes=None):
        values = {str(n): decode(v) for n, v in (answer["attributes"] if attributes is None else attributes).items()}
        return RecordedRobot(types.SimpleNamespace(**values), {str(n): str(o) for n, o in answer["methods"].items()},
                             int(answer["index"]), self._calls)

    def built(self, lengths):
        """``(robot, None)`` for the robot ``cls(l1, l2)`` built (an empty one if it was None), or
        ``(None, problem)``."""
        answer = self._calls.get(call_key("new", [float(v) for v in lengths]))
        if answer is None:
            return None, NO_ANSWER
        if answer["kind"] == "error":
            return None, _problem(answer)
        if answer.get("none"):
            return (None, "returned None: return the robot it builds") if self.factory else (_NONE, None)
        return self._robot(answer), None

    def given(self):
        """The instance the student gave (the run's robot), or None when a class or function was given."""
        answer = self._calls.get(call_key("instance"))
        return self._robot(answer, self._attributes) if self.instance and answer is not None else None


def recorded_history(data):
    """``theta_history`` as the kernel read it: its rows (in the student's float type, aliasing kept), or
    :class:`~dqlesson.homework.origin.ReferenceAnswer` for dqlesson's own run."""
    history = data["history"]
    if history["kind"] == "dqlesson":
        return ReferenceAnswer(str(history["origin"]), str(history.get("type", "run")))
    value = decode(history)
    dtype = str(history.get("dtype", "float64"))
    if history["kind"] == "array" and dtype not in _FLOATS:
        raise ValueError(f"not a record of Part 1's homework: rows of {dtype[:20]!r}")
    if history["kind"] == "array" and dtype != "float64":
        value = value.astype(np.dtype(dtype))
    if history.get("aliased"):
        value = AliasedRows(value)
    return value


#: The float types a history may have been computed in.
_FLOATS = ("float16", "float32", "float64")
#: The class record's fields and their types.
_CLASS_FIELDS = {"name": str, "origin": str, "type": bool}


def check_answers(data):
    """Refuse what is no record of Part 1's answers (a malformed reply, or a base class that is none of
    dqlesson's reference classes)."""
    if not (isinstance(data, dict) and isinstance(data.get("calls"), dict) and isinstance(data.get("missing"), list)
            and all(m in (ROBOT_NAME, HISTORY_NAME) for m in data["missing"])
            and isinstance(data.get("history"), (dict, type(None)))):
        raise ValueError("not a record of Part 1's homework")
    info = data.get("class")
    if info is not None and not (isinstance(info, dict) and all(isinstance(info.get(k), t) for k, t in _CLASS_FIELDS.items())
                                 and isinstance(info.get("attributes", {}), dict)):
        raise ValueError("not a record of Part 1's homework: a class record without its name, origin and kind")
    base = (data.get("class") or {}).get("base")
    if base and not (isinstance(base, list) and len(base) == 2 and in_modules(str(base[0]), REFERENCES)):
        raise ValueError("not a record of Part 1's homework: a base class outside dqlesson's reference modules")
