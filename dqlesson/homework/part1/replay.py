"""Part 1's answers replayed in the grader: stand-ins that answer every call as the student's code did.

The homework's checks (:func:`~dqlesson.homework.part1.robot_class.class_report`,
:func:`~dqlesson.homework.part1.controller.run_report`) call a robot class and read a θ history.
Outside the kernel they get :func:`replay_class` — a class (or factory, or instance) whose
methods answer from the record :func:`~dqlesson.homework.part1.answers.answer` made, a call not
recorded raising :class:`NoAnswer`, so that its check fails — and :func:`replay_history`; a
replayed ``plot`` gives lines that :mod:`~dqlesson.homework.figures` reads like a figure's.
"""
from __future__ import annotations

import importlib

import numpy as np

from ...planar import TwoDofPlanarRobot
from ..fault import TooSlow
from ..origin import ReferenceAnswer, in_modules
from ..series import AliasedRows
from .answers import MAX_LINES, MAX_POINTS, ROBOT_NAME, call_key, decode, floats_from
from .history import HISTORY_NAME
from .robot_class import REFERENCES

__all__ = ["replay_class", "replay_history", "check_answers", "NoAnswer"]


class _Axes:
    """Stands for the axes a replayed line was drawn in: only its limits are known."""

    collections = ()

    def __init__(self, view):
        self._view = view

    def get_lines(self):
        return []

    def get_xlim(self):
        return tuple(self._view[:2])

    def get_ylim(self):
        return tuple(self._view[2:])


class _Line:
    """A line (or markers) a replayed plot drew, read by :mod:`~dqlesson.homework.figures` like a Line2D."""

    def __init__(self, points, line, axes):
        self._points, self._line, self.axes = points, line, axes

    def get_visible(self):
        return True

    def get_xydata(self):
        return self._points

    def get_linestyle(self):
        return "-" if self._line else "None"


def _replay_drawing(data):
    views = [floats_from(v) for v in data["views"][:MAX_LINES]]
    if any(v.size != 4 for v in views):
        raise ValueError("a plot's limits that are not 4 numbers")
    lines = [(floats_from(line["points"][:2 * MAX_POINTS]).reshape(-1, 2), bool(line["line"]))
             for line in data["lines"][:MAX_LINES]]
    lines += [(np.zeros((0, 2)), False)] * max(0, len(views) - len(lines))
    drawn = _Drawn(_Line(points, line, _Axes(views[min(i, len(views) - 1)]) if views else None)
                   for i, (points, line) in enumerate(lines))
    drawn.hidden_figures = int(data.get("hidden", 0))
    return drawn


class _Drawn(list):
    """The lines a replayed plot drew, and how many figures it closed without showing them."""

    hidden_figures = 0


# The stand-ins' code is compiled here under a name outside dqlesson's files, so that the
# checks see the student's methods in them, not dqlesson's own.
_STAND_IN_CODE = '''
def make_class(name, build, is_type, bases=()):
    def __new__(cls, *args):
        return build(args)

    def factory(*args):
        return build(args)
    if is_type:
        return type(name, bases, {"__new__": __new__})
    factory.__name__ = factory.__qualname__ = name
    return factory

def make_robot(name, methods, answer, attributes):
    def method(method_name):
        def call(self, theta):
            return answer(method_name, theta)
        call.__name__ = method_name
        return call
    namespace = {m: method(m) for m in methods}
    robot = object.__new__(type(name, (), namespace))
    robot.__dict__.update(attributes)
    return robot
'''
_stand_ins = {"__name__": "student"}
exec(compile(_STAND_IN_CODE, "<the student's code>", "exec"), _stand_ins)  # noqa: S102 - our own constant code


class NoAnswer(LookupError):
    """The student's code gave no answer to this call in its kernel."""


def _raise(answer):
    if answer["type"] == "TooSlow":
        raise TooSlow(str(answer["text"]))
    name = str(answer["type"])
    text = str(answer["text"])
    if name == "Error" and text.startswith("raised "):           # the kernel's call() text: "raised KeyError: …"
        head, _, rest = text[len("raised "):].partition(": ")
        name, text = (head, rest) if head.isidentifier() else ("Exception", text)
    raise type(name if name.isidentifier() else "Exception", (Exception,), {})(text)


def _replay_answer(name, answer, theta):
    """What a method answered, from its record: its value, or its exception raised; ``theta``
    changed as the method changed it."""
    if answer.get("after") is not None and isinstance(theta, np.ndarray):
        theta[...] = floats_from(answer["after"]).reshape(theta.shape)
    if answer["kind"] == "error":
        _raise(answer)
    return _replay_drawing(answer) if name == "plot" else decode(answer)


def _reference_class(base):
    """dqlesson's class ``[module, name]`` that the student's class derives from (only of :data:`REFERENCES`)."""
    module, name = (str(part) for part in base)
    klass = getattr(importlib.import_module(module), name, None) if in_modules(module, REFERENCES) else None
    if not isinstance(klass, type) or not name.isidentifier():
        raise ValueError("a base class that is not one of dqlesson's reference classes")
    return klass


def replay_class(data):
    """The stand-in that answers as the student's class did in its kernel (None if there was none)."""
    info, calls = data["class"], data["calls"]
    if info is None:
        return None
    if info["origin"]:                      # dqlesson's own: the checks refuse it themselves
        return TwoDofPlanarRobot
    if info.get("base"):                    # a subclass of dqlesson's: the checks refuse it, asking nothing
        return _stand_ins["make_class"](info["name"], None, True, (_reference_class(info["base"]),))

    def answer_for(key):
        if key not in calls:
            raise NoAnswer("gave no answer in its kernel (it stopped, or was never asked)")
        return calls[key]

    def build(args):
        answer = answer_for(call_key("new", [float(a) for a in args]))
        if answer["kind"] == "error":
            _raise(answer)
        if answer.get("none"):
            return None
        methods, index = answer["methods"], int(answer["index"])

        def method(name, theta):
            return _replay_answer(name, answer_for(call_key("call", index, name, np.asarray(theta, dtype=float))), theta)

        own = {name for name, origin in methods.items() if not origin}
        robot = _stand_ins["make_robot"](info["name"], sorted(own), method,
                                         {n: decode(v) for n, v in answer["attributes"].items()})
        for name in set(methods) - own:     # dqlesson's own method: the checks refuse it
            robot.__dict__[name] = getattr(TwoDofPlanarRobot(1.0, 1.0), name)
        return robot

    replay = _stand_ins["make_class"](info["name"], build, bool(info["type"]))
    if info.get("instance") and isinstance(replay, type):     # an instance was given: it answers as it did
        robot = object.__new__(replay)
        robot.__dict__.update({n: decode(v) for n, v in info.get("attributes", {}).items()})
        own = calls.get(call_key("instance"), {"methods": {}})["methods"]
        for name in own:
            robot.__dict__[name] = (lambda name: lambda theta: _replay_answer(
                name, answer_for(call_key("call", 0, name, np.asarray(theta, dtype=float))), theta))(name)
        return robot
    return replay


def replay_history(data):
    history = data["history"]
    if history["kind"] == "dqlesson":
        return ReferenceAnswer(str(history["origin"]), str(history.get("type", "run")))
    value = decode(history)
    if history["kind"] == "array" and history.get("dtype", "float64") != "float64":
        value = value.astype(np.dtype(str(history["dtype"])))
    if history.get("aliased"):
        value = AliasedRows(value)
    return value


def check_answers(data):
    if not (isinstance(data, dict) and isinstance(data.get("calls"), dict) and isinstance(data.get("missing"), list)
            and all(m in (ROBOT_NAME, HISTORY_NAME) for m in data["missing"])):
        raise ValueError("not a record of Part 1's homework")
