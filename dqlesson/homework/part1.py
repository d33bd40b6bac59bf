"""Part 1's homework for the class grader: the 2-DoF robot class and its position controller.

:data:`HOMEWORK` is what :mod:`dqlesson.grading` judges (:class:`~dqlesson.homework.spec.Homework`):
five parts (:data:`PARTS`), :func:`record` run in the student's kernel, :func:`judge` in the
grader.

Inside the kernel, :func:`record` runs the homework's report functions on a *recording*
stand-in for the student's class: every call into the student's code (building a robot,
``fkm``, ``translation_jacobian``, ``plot``) is made and its answer kept as plain data — the 8
coefficients of a dual quaternion, a float array, the lines and limits a plot drew, an
exception as its name and message, a time-out — together with the numbers the robot keeps and
the θ history.

In the grader, :func:`judge` runs the *same* report functions on a *replay* class that answers
every call from the record; a call that was not recorded gets no answer (``LookupError``), so
its check fails. What the student's code does to dqlesson, numpy, ``sys.modules`` or the checks
inside its kernel therefore changes nothing but the numbers it answers with; a malformed record
raises ``ValueError``, ``KeyError`` or ``TypeError`` (that student's row says so).
"""
from __future__ import annotations

import contextlib
import json
import math

import numpy as np

from .report import FAILED, PASSED
from .spec import Verdict, from_record

__all__ = ["PARTS", "HOMEWORK", "record", "judge", "controller_passed", "encode", "decode",
           "MAX_VALUES", "MAX_HISTORY", "MAX_CALLS"]

#: The parts graded and their points: the rows of the class check, and the controller run
#: (all rows of its check passed). nbgrader's release notebook gives the same points.
PARTS = {"constructor": 1, "fkm": 3, "translation_jacobian": 3, "plot": 1, "controller": 2}
#: The parts the class check's rows give.
ROBOT_PARTS = ("constructor", "fkm", "translation_jacobian", "plot")
#: Numbers one answer may hold (a larger answer is kept as its shape only).
MAX_VALUES = 4096
#: Rows of the θ history kept (longer ones are kept as their shape only).
MAX_HISTORY = 100_000
#: Calls recorded; beyond them the stand-in answers nothing.
MAX_CALLS = 2000
#: The names the homework asks for.
ROBOT_NAME, HISTORY_NAME = "TwoDofPlanarRobot", "theta_history"
#: Attribute names read from a robot (properties included), besides its ``__dict__`` and slots.
_LENGTH_NAMES = ("l1", "l2", "lengths")
_METHODS = ("fkm", "translation_jacobian", "plot")


def controller_passed(report):
    """Whether a controller report earns the controller's points: the report passed. The check
    itself judges every part of the run and never passes one it could not judge (a final θ alone,
    θ(0) alone: those parts are NOT TESTED), so its verdict is the points rule, here and in the
    nbgrader cells.

    Parameters
    ----------
    report : CheckReport
        What :func:`~dqlesson.homework.position_control_report` returned.

    Returns
    -------
    bool

    >>> import math
    >>> from dqlesson.homework import position_control_report
    >>> controller_passed(position_control_report(None, [math.pi / 2, 0.0]))     # the final angle typed in
    False
    """
    return report.passed


# ---------------------------------------------------------------------- values as plain data
def _floats(array):
    return [float(v) if math.isfinite(v) else repr(float(v)) for v in np.ravel(array)]


def _unfloats(values):
    return np.array([float(v) for v in values], dtype=float)


def encode(value):
    """A student's answer as JSON-able plain data (runs inside the kernel; never raises)."""
    from ..dq import DQ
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
    """A value that is no number (the replay of an answer that was not numbers)."""

    def __init__(self, type_name, text):
        self._text = text
        self.__class__ = type(type_name if type_name.isidentifier() else "object", (_Opaque,), {})

    def __repr__(self):
        return self._text


def decode(data):
    """The value a recorded answer stands for (in the grader)."""
    from ..dq import DQ
    kind = data["kind"]
    if kind == "none":
        return None
    if kind == "dq":
        return DQ(list(_unfloats(data["values"])))
    if kind == "array":
        shape = tuple(int(n) for n in data["shape"])
        values = _unfloats(data["values"])
        if math.prod(shape) != values.size:
            raise ValueError("an array whose shape does not match its values")
        return values.reshape(shape)
    if kind == "symbols":
        import sympy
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
    return {"kind": "drawing", "lines": lines, "views": [_floats(np.ravel(v)) for v in drawing.views[:MAX_LINES]]}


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
    views = [_unfloats(v) for v in data["views"][:MAX_LINES]]
    if any(v.size != 4 for v in views):
        raise ValueError("a plot's limits that are not 4 numbers")
    lines = [(_unfloats(line["points"][:2 * MAX_POINTS]).reshape(-1, 2), bool(line["line"]))
             for line in data["lines"][:MAX_LINES]]
    lines += [(np.zeros((0, 2)), False)] * max(0, len(views) - len(lines))
    return [_Line(points, line, _Axes(views[min(i, len(views) - 1)]) if views else None)
            for i, (points, line) in enumerate(lines)]


# ---------------------------------------------------------------------- the recording stand-in (in the kernel)
class _Keys:
    """The record's keys: a call's parts and how many times the same call came before."""

    def __init__(self):
        self.seen = {}

    def __call__(self, *parts):
        text = json.dumps([_floats(p) if isinstance(p, np.ndarray) else p for p in parts])
        self.seen[text] = self.seen.get(text, -1) + 1
        return f"{text}#{self.seen[text]}"


def _error(e):
    from .sandbox import TooSlow
    return {"kind": "error", "type": "TooSlow" if isinstance(e, TooSlow) else type(e).__name__[:60],
            "text": str(e)[:300]}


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
        try:
            value = getattr(robot, name)
        except Exception:  # noqa: BLE001 - not kept
            continue
        if not callable(value):
            data = encode(value)
            if data["kind"] in ("array", "dq"):
                found[name] = data
    return found


class _Recorder:
    def __init__(self):
        self.calls = {}
        self.robots = []
        self.key = _Keys()
        self.pending = None

    def keep(self, key, answer):
        if len(self.calls) < MAX_CALLS:
            self.calls[key] = answer
        return answer

    def build(self, target, args):
        """Call the student's class (or factory) with ``args``; a recording robot or the exception."""
        from .sandbox import dqlesson_origin
        key = self.key("new", list(args))
        try:
            robot = target(*args)
        except BaseException as e:
            self.keep(key, _error(e))
            raise
        index = len(self.robots)
        self.robots.append(robot)
        methods = {}
        for name in _METHODS:
            method = getattr(robot, name, None)
            if callable(method):
                methods[name] = dqlesson_origin(method) or ""
        attributes = _attributes(robot)
        self.keep(key, {"kind": "robot", "index": index, "attributes": attributes, "methods": methods})
        return _stand_in(self, index, methods, attributes)

    def method(self, index, name, theta):
        """Call the student's method; ``(the answer as data, what it returned)``. A plot's drawing
        is recorded when the check reads it (:meth:`drew`), from the check's own watch."""
        key = self.key("call", index, name, np.asarray(theta, dtype=float))
        method = getattr(self.robots[index], name)
        try:
            value = method(theta)
            answer = ({"kind": "error", "type": "LookupError", "text": "drew nothing the check could read"}
                      if name == "plot" else encode(value))
        except BaseException as e:
            self.keep(key, _error(e))
            raise
        answer["after"] = _floats(np.asarray(theta, dtype=float)) if isinstance(theta, np.ndarray) else None
        self.keep(key, answer)
        self.pending = answer if name == "plot" else None
        return answer, value

    def drew(self, drawing):
        """The drawing the check found for the plot call just made: kept as its answer."""
        if self.pending is not None:
            self.pending.update(_drawing_data(drawing))
            self.pending = None

    @contextlib.contextmanager
    def watching(self, watch_drawing):
        """``watch_drawing`` whose drawings are recorded as the plot's answers."""
        with watch_drawing() as watch:
            found = watch.drawing

            def drawing(returned=None):
                result = found(returned)
                self.drew(result)
                return result
            watch.drawing = drawing
            yield watch


# The stand-ins' code is compiled here under a name outside dqlesson's files, so that the
# checks see the student's methods in them, not dqlesson's own.
_STAND_IN_CODE = '''
def make_class(name, build, is_type):
    def __new__(cls, *args):
        return build(args)

    def factory(*args):
        return build(args)
    if is_type:
        return type(name, (), {"__new__": __new__})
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


def _stand_in(recorder, index, methods, attributes):
    def answer(name, theta):
        data, value = recorder.method(index, name, theta)
        return value if name == "plot" else _replay_answer(name, data, None)
    return _stand_ins["make_robot"]("Robot", list(methods), answer, {n: decode(v) for n, v in attributes.items()})


def _run_reports(cls, history, has_history, seed):
    """The homework's two reports on ``cls`` and ``history`` (inside: to make the calls; outside: the verdict)."""
    from . import position_control_report, two_dof_planar_robot_report
    reports = {}
    if cls is not None:
        reports["robot"] = two_dof_planar_robot_report(cls, seed=seed)
    if has_history:
        reports["controller"] = position_control_report(cls, history)
    return reports


def record(namespace, seed):
    """The student's answers as plain data (run in the kernel by the grader's last cell).

    Parameters
    ----------
    namespace : dict
        The kernel's user namespace after the student's cells.
    seed : int
        The joint values' seed the grader drew for this submission.

    Returns
    -------
    dict
        JSON-able: ``version``, ``seed``, ``missing`` (names not defined), ``class`` (what
        ``TwoDofPlanarRobot`` is), ``history`` (``theta_history`` as numbers) and ``calls``
        (every answer of the student's code, keyed by the call).
    """
    from .sandbox import dqlesson_origin
    recorder = _Recorder()
    data = {"version": 1, "seed": seed, "missing": [], "class": None, "history": None}
    target = namespace.get(ROBOT_NAME)
    if target is None:
        data["missing"].append(ROBOT_NAME)
        stand_in = None
    else:
        is_type = isinstance(target, type)
        data["class"] = {"type": is_type, "callable": callable(target), "origin": dqlesson_origin(target) or "",
                         "name": str(getattr(target, "__name__", type(target).__name__))[:60]}
        if not is_type and not callable(target):           # an instance: its class is judged
            target = type(target)
            data["class"]["type"] = True
        stand_in = _stand_ins["make_class"](data["class"]["name"], lambda args: recorder.build(target, args),
                                            isinstance(target, type))
    if HISTORY_NAME not in namespace:
        data["missing"].append(HISTORY_NAME)
    else:
        history = namespace[HISTORY_NAME]
        try:
            rows = np.asarray(history, dtype=float)
        except Exception:  # noqa: BLE001 - described by its type
            rows = None
        if rows is not None and rows.size > 2 * MAX_HISTORY:
            data["history"] = {"kind": "other", "type": "ndarray", "text": f"an array of shape {rows.shape}"}
        elif dqlesson_origin(history):
            data["history"] = {"kind": "dqlesson", "origin": dqlesson_origin(history)}
        else:
            data["history"] = encode(history) if rows is None else {
                "kind": "array", "shape": list(rows.shape), "values": _floats(rows)}
    if stand_in is not None and not data["class"]["origin"]:
        from . import robot_class
        watch_drawing = robot_class.watch_drawing    # the plot is judged by what the check's watch sees
        robot_class.watch_drawing = lambda: recorder.watching(watch_drawing)
        try:
            _run_reports(stand_in, namespace.get(HISTORY_NAME), data["history"] is not None, seed)
        finally:
            robot_class.watch_drawing = watch_drawing
    data["calls"] = recorder.calls
    return data


# ---------------------------------------------------------------------- the replay (in the grader)
class NoAnswer(LookupError):
    """The student's code gave no answer to this call in its kernel."""


def _raise(answer):
    from .sandbox import TooSlow
    if answer["type"] == "TooSlow":
        raise TooSlow(str(answer["text"]))
    name = str(answer["type"])
    raise type(name if name.isidentifier() else "Exception", (Exception,), {})(str(answer["text"]))


def _replay_answer(name, answer, theta):
    """What a method answered, from its record: its value, or its exception raised; ``theta``
    (the argument, None inside the kernel) changed as the method changed it."""
    if answer.get("after") is not None and isinstance(theta, np.ndarray):
        theta[...] = _unfloats(answer["after"]).reshape(theta.shape)
    if answer["kind"] == "error":
        _raise(answer)
    return _replay_drawing(answer) if name == "plot" else decode(answer)


def _replay_class(data, calls):
    """The stand-in that answers as the student's class did in its kernel (None if there was none)."""
    info = data["class"]
    if info is None:
        return None
    if info["origin"]:                      # dqlesson's own: the checks refuse it themselves
        from ..robots import TwoDofPlanarRobot
        return TwoDofPlanarRobot

    key = _Keys()

    def answer_for(key):
        if key not in calls:
            raise NoAnswer("gave no answer in its kernel (it stopped, or was never asked)")
        return calls[key]

    def build(args):
        answer = answer_for(key("new", list(args)))
        if answer["kind"] == "error":
            _raise(answer)
        methods = answer["methods"]
        index = int(answer["index"])

        def method(name, theta):
            return _replay_answer(name, answer_for(key("call", index, name, np.asarray(theta, dtype=float))), theta)

        own = {name for name, origin in methods.items() if not origin}
        robot = _stand_ins["make_robot"](info["name"], sorted(own), method,
                                         {n: decode(v) for n, v in answer["attributes"].items()})
        for name in set(methods) - own:     # dqlesson's own method: the checks refuse it
            from ..robots import TwoDofPlanarRobot
            robot.__dict__[name] = getattr(TwoDofPlanarRobot(1.0, 1.0), name)
        return robot

    return _stand_ins["make_class"](info["name"], build, bool(info["type"]))


def _replay_history(data):
    history = data["history"]
    if history["kind"] == "dqlesson":
        from ..control import Trajectory
        return Trajectory.__new__(Trajectory)
    return decode(history)


def _reports(data, seed):
    """``{"robot": CheckReport, "controller": CheckReport}`` (those judged) of a record."""
    if not (isinstance(data, dict) and isinstance(data.get("calls"), dict) and isinstance(data.get("missing"), list)
            and all(m in (ROBOT_NAME, HISTORY_NAME) for m in data["missing"])):
        raise ValueError("not a record of Part 1's homework")
    calls = data["calls"]
    cls = _replay_class(data, calls)
    has_history = data["history"] is not None
    history = _replay_history(data) if has_history else None
    return _run_reports(cls, history, has_history, seed)


def judge(data, seed):
    """The verdict on a record, computed here with the homework's checks.

    Parameters
    ----------
    data : dict
        What :func:`record` returned in the student's kernel.
    seed : int
        The joint values' seed of this submission (the one :func:`record` was given).

    Returns
    -------
    Verdict
        The points of :data:`PARTS` (each part of the class check passed, and the whole
        controller check: :func:`controller_passed`), the reports and the names missing.

    Raises
    ------
    ValueError, KeyError, TypeError
        For a record whose parts are malformed.
    """
    reports = _reports(data, seed)
    points = dict.fromkeys(PARTS, 0)
    robot, controller = reports.get("robot"), reports.get("controller")
    if robot:
        for part in ROBOT_PARTS:
            status = next((s for p, s, _ in robot.rows if p == part), FAILED)
            points[part] = PARTS[part] if status == PASSED else 0
    if controller:
        points["controller"] = PARTS["controller"] if controller_passed(controller) else 0
    return Verdict(points, [r for r in (robot, controller) if r], [str(m) for m in data["missing"]])


#: Part 1 for the class grader.
HOMEWORK = from_record("part1", "02_homework.ipynb", PARTS, __name__, record, judge)
