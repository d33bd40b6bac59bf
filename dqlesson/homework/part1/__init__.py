"""Part 1's homework declared on the judging kernel: the 2-DoF robot class and its position controller.

:data:`HOMEWORK` (:class:`~dqlesson.homework.spec.Homework`, v2) is what the class grader and
nbgrader judge, and what the notebook's checks call, so the three never disagree:

- :func:`questions` — from the grader's secret: the link lengths and joint values the class is
  asked at (:func:`~dqlesson.homework.part1.robot_class.inputs`), the plots, the task's given values
  (θ(0), t_d) and the law (η, τ, λ, the stopping rule);
- :func:`answer` — in the student's kernel (it imports nothing of :data:`WITHHELD`): builds the
  student's robots, calls ``fkm``, ``translation_jacobian`` and ``plot`` at the questions (and
  fkm and the Jacobian at every row of the θ history, up to :data:`OWN_ROWS`, so that the loop is
  judged with the student's own robot too), and reads ``theta_history`` with the kernel's reader
  (float type, rows appended as one array, origin in dqlesson's code) — all as bounded JSON;
- :func:`judge` — outside: the homework's checks run on a *replay* class that answers every call
  from the record (a call not recorded gets no answer, so its check fails), then the variations'
  runs: each must start at its own θ(0) and follow the law toward its own t_d;
- :func:`variations` — another θ(0) and t_d within the robot's reach, drawn from the secret.

The notebook's ``check_two_dof_planar_robot`` / ``check_position_control`` and the report
functions of :mod:`dqlesson.homework` are :func:`robot_report` and :func:`controller_report`:
the same :func:`answer` (its output sent through JSON) and the same :func:`judge`, with
questions from a fixed seed and no variations.
"""
from __future__ import annotations

import json
import math

import numpy as np

from ...dq import DQ
from ...lessons import part1 as lesson
from ...planar import TwoDofPlanarRobot
from ..fault import TooSlow, call, error_text, fault_text, judged, time_budget
from ..figures import watch_drawing
from ..origin import ReferenceAnswer, dqlesson_origin, reference_origin
from ..report import FAILED, PASSED, CheckReport, number_text, show, theta_text
from ..series import AliasedRows
from ..spec import Homework, Verdict, rerun_rows
from ..values import LENGTH_POSTURES, dq_coefficients, float_array
from .controller import OWN_ROWS, REFERENCES, run_report
from .history import HISTORY_NAME, read_history
from .robot_class import _check_seed, inputs, class_report

__all__ = ["PARTS", "HOMEWORK", "REFERENCES", "WITHHELD", "questions", "answer", "judge", "variations", "robot_report",
           "controller_report", "check_two_dof_planar_robot", "check_position_control", "controller_passed",
           "encode", "decode", "MAX_VALUES", "MAX_HISTORY", "MAX_CALLS", "OWN_ROWS"]

#: The parts graded and their points: the rows of the class check, and the controller run
#: (all rows of its check passed, in the main run and every variation).
PARTS = {"constructor": 1, "fkm": 3, "translation_jacobian": 3, "plot": 1, "controller": 2}
#: The parts the class check's rows give.
ROBOT_PARTS = ("constructor", "fkm", "translation_jacobian", "plot")
#: The modules absent from the grading kernel: only those that neither the notebook's own check
#: cells nor the course's solution import. The checks judge a run with dqlesson's robot and
#: controller in the kernel too, and the solution imports dqlesson.widgets (and so the
#: explorations), so those stay importable; their results are refused by :data:`REFERENCES`.
WITHHELD = ("dqlesson.bench", "dqlesson.homework.references")
#: Numbers one answer may hold (a larger answer is kept as its shape only).
MAX_VALUES = 4096
#: Rows of the θ history kept (longer ones are kept as their shape only: the lesson's loop stops
#: after at most MAX_ITERATIONS = 10 000 steps).
MAX_HISTORY = 20_001
#: Calls recorded; beyond them the stand-in answers nothing.
MAX_CALLS = 6000
#: CPU seconds the kernel's answer may take in all (every call also within the call limit).
ANSWER_CPU = 120.0
#: The names the homework asks for.
ROBOT_NAME = "TwoDofPlanarRobot"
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


# ---------------------------------------------------------------------- the questions (in the grader)
def _law(eta=lesson.ETA, tau=lesson.TAU, damping=0.0, threshold=lesson.THRESHOLD,
         max_iterations=lesson.MAX_ITERATIONS, tolerance=None):
    law = {"eta": float(eta), "tau": float(tau), "damping": float(damping), "threshold": float(threshold),
           "max_iterations": int(max_iterations)}
    return law if tolerance is None else dict(law, tolerance=float(tolerance))


def questions(secret=None, *, given=None, law=None, lengths=None):
    """What the homework asks, as JSON-able data, drawn from ``secret``.

    Parameters
    ----------
    secret : int >= 0 or None
        The grader's secret (None: the notebook's fixed inputs).
    given : dict, optional
        The task's given values ``{"theta0": [θ1, θ2], "td": [x, y, z]}`` (default the homework's).
    law : dict, optional
        ``eta``, ``tau``, ``damping``, ``threshold``, ``max_iterations`` (and ``tolerance``) of the
        law the run must follow (default the lesson's).
    lengths : (l1, l2), optional
        The run's link lengths, when not the homework's l1 = l2 = 1 m.

    Returns
    -------
    dict
        ``seed``, ``lengths`` (the class is built with each pair), ``configurations`` (fkm and
        the Jacobian are asked at each, with every pair, and at the :data:`LENGTH_POSTURES`),
        ``plots``, ``given``, ``law``, ``run_lengths`` and ``own_rows``.

    >>> q = questions(7)
    >>> q["given"], q["run_lengths"], len(q["configurations"])
    ({'theta0': [0.0, 1.5707963267948966], 'td': [0.0, 2.0, 0.0]}, None, 9)
    """
    asked = inputs(secret)
    given = {"theta0": [float(v) for v in lesson.HOMEWORK_THETA0],
             "td": [float(v) for v in lesson.HOMEWORK_TD]} if given is None else given
    return {"homework": "part1", "seed": secret,
            "lengths": [list(pair) for pair in asked.lengths],
            "configurations": [list(theta) for theta in asked.configurations],
            "postures": [list(theta) for theta in LENGTH_POSTURES],
            "plots": [[list(pair), list(theta)] for pair, theta in asked.plots],
            "given": given, "law": law or _law(), "run_lengths": None if lengths is None else list(lengths),
            "own_rows": OWN_ROWS}


def variations(secret):
    """One re-run of the controller cells with another θ(0) and t_d, drawn from ``secret``.

    The target lies well inside the reach of the homework's robot (0.6 m to 1.7 m from the base),
    θ(0) away from the straight and folded postures (|θ2| in [0.5, 2.5] rad), and the straight line
    from the start's end effector to the target (the path of the lesson's loop, t̃ shrinking along
    it) keeps 0.3 m from the base, where the arm would fold. Pure arithmetic: no reference robot.

    >>> variations(3) == variations(3), variations(3) != variations(4)
    (True, True)
    """
    rng = np.random.default_rng([0 if secret is None else int(secret), 1])
    l1, l2 = lesson.HOMEWORK_LENGTHS
    for _ in range(100):
        radius, angle = rng.uniform(0.6, 1.7), rng.uniform(-math.pi, math.pi)
        td = np.array([round(float(radius * math.cos(angle)), 3), round(float(radius * math.sin(angle)), 3)])
        a = round(float(rng.uniform(-math.pi, math.pi)), 3)
        b = round(float(rng.choice([-1, 1]) * rng.uniform(0.5, 2.5)), 3)
        start = np.array([l1 * math.cos(a) + l2 * math.cos(a + b), l1 * math.sin(a) + l2 * math.sin(a + b)])
        line = td - start
        along = float(np.clip(-start @ line / (line @ line), 0, 1)) if line @ line > 0 else 0.0
        if np.linalg.norm(start + along * line) >= 0.3:
            return [{"given": {"theta0": [a, b], "td": [float(td[0]), float(td[1]), 0.0]}}]
    return [{"given": {"theta0": [0.3, 1.2], "td": [1.0, 0.8, 0.0]}}]


# ---------------------------------------------------------------------- the answer (in the kernel)
def _key(*parts):
    """A call's key in the record: its parts as JSON (the same call has the same key, asked once)."""
    return json.dumps([_floats(p) if isinstance(p, np.ndarray) else p for p in parts])


def _error(e):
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
        key = _key("new", list(lengths))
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
        key = _key("call", index, name, np.asarray(theta, dtype=float))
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
    info = {"type": is_type, "callable": callable(target), "origin": dqlesson_origin(target) or "",
            "name": str(getattr(target, "__name__", type(target).__name__))[:60]}
    if not is_type and not callable(target):           # an instance: its class is judged
        info["type"], info["instance"] = True, True
    return info


def _history_data(history, withheld=REFERENCES):
    """``theta_history`` as plain data: its rows, float type, aliasing and origin."""
    origin = reference_origin(history, withheld) or dqlesson_origin(history)
    if origin:
        return {"kind": "dqlesson", "origin": origin, "type": type(history).__name__[:60]}
    series, _ = read_history(history)
    if series.rows is not None and len(series.rows) > MAX_HISTORY:
        return {"kind": "other", "type": "ndarray", "text": f"an array of {len(series.rows)} rows"}
    if series.rows is None:
        data = encode(history)
        if data["kind"] == "array" and data.get("shape") and math.prod(data["shape"]) > 2 * MAX_HISTORY:
            data = {"kind": "other", "type": "ndarray", "text": f"an array of shape {tuple(data['shape'])}"}
        return data
    return {"kind": "array", "shape": list(series.rows.shape), "values": _floats(series.rows),
            "dtype": str(series.dtype), "aliased": bool(series.aliased), "transposed": bool(series.transposed)}


def answer(namespace, questions):
    """The student's answers to ``questions`` as plain data (run in the kernel; never raises).

    Parameters
    ----------
    namespace : dict
        The kernel's user namespace after the student's cells.
    questions : dict
        What :func:`questions` returned (with ``"variation"`` in a variation's run).

    Returns
    -------
    dict
        JSON-able: ``version``, ``missing`` (names not defined), ``class`` (what
        ``TwoDofPlanarRobot`` is), ``history`` (``theta_history`` as numbers), ``given`` (the
        given values the run used) and ``calls`` (every answer of the student's code, keyed by
        the call).
    """
    try:
        with time_budget(ANSWER_CPU):
            return _answer(namespace, questions)
    except Exception as e:  # noqa: BLE001 — the answer never raises; the judge names the fault
        return {"version": 2, "missing": [], "class": None, "history": None, "calls": {}, "fault": error_text(e)}


def _answer(namespace, questions):
    variation = questions.get("variation")
    given = dict(questions["given"], **(variation or {}).get("given", {}))
    data = {"version": 2, "missing": [], "class": None, "history": None, "calls": {}, "given": given}
    target = instance = namespace.get(ROBOT_NAME)
    if target is None:
        data["missing"].append(ROBOT_NAME)
    else:
        data["class"] = _class_info(target)
        if data["class"].get("instance"):
            target = type(target)
            data["class"]["attributes"] = _attributes(instance)
    if HISTORY_NAME not in namespace:
        data["missing"].append(HISTORY_NAME)
    else:
        data["history"] = _history_data(namespace[HISTORY_NAME])
    if target is None or data["class"]["origin"] or not callable(target):
        return data
    asker = _Asker(target)
    if data["class"].get("instance"):                  # the instance itself answers for the run
        asker.robots[("instance",)] = instance
        asker.keep(_key("instance"), {"kind": "robot", "index": 0, "attributes": {}, "methods": {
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
    history = data["history"]
    run_lengths = questions.get("run_lengths") or list(lesson.HOMEWORK_LENGTHS)
    if history and history.get("kind") == "array" and history.get("shape"):
        rows = np.array([float(v) for v in history["values"]]).reshape(-1, 2) if math.prod(
            history["shape"]) % 2 == 0 else np.zeros((0, 2))
        for theta in [given["theta0"], questions["configurations"][0], *questions["postures"],
                      *rows[:questions.get("own_rows", OWN_ROWS)]]:
            if not np.all(np.isfinite(theta)):
                continue
            for name in ("fkm", "translation_jacobian"):
                asker.ask(("instance",) if data["class"].get("instance") else run_lengths, name, theta)
    asker.robot(run_lengths)
    data["calls"] = asker.calls
    return data


# ---------------------------------------------------------------------- the replay (in the grader)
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
        theta[...] = _unfloats(answer["after"]).reshape(theta.shape)
    if answer["kind"] == "error":
        _raise(answer)
    return _replay_drawing(answer) if name == "plot" else decode(answer)


def _replay_class(data):
    """The stand-in that answers as the student's class did in its kernel (None if there was none)."""
    info, calls = data["class"], data["calls"]
    if info is None:
        return None
    if info["origin"]:                      # dqlesson's own: the checks refuse it themselves
        return TwoDofPlanarRobot

    def answer_for(key):
        if key not in calls:
            raise NoAnswer("gave no answer in its kernel (it stopped, or was never asked)")
        return calls[key]

    def build(args):
        answer = answer_for(_key("new", [float(a) for a in args]))
        if answer["kind"] == "error":
            _raise(answer)
        if answer.get("none"):
            return None
        methods, index = answer["methods"], int(answer["index"])

        def method(name, theta):
            return _replay_answer(name, answer_for(_key("call", index, name, np.asarray(theta, dtype=float))), theta)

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
        own = calls.get(_key("instance"), {"methods": {}})["methods"]
        for name in own:
            robot.__dict__[name] = (lambda name: lambda theta: _replay_answer(
                name, answer_for(_key("call", 0, name, np.asarray(theta, dtype=float))), theta))(name)
        return robot
    return replay


def _replay_history(data):
    history = data["history"]
    if history["kind"] == "dqlesson":
        return ReferenceAnswer(str(history["origin"]), str(history.get("type", "run")))
    value = decode(history)
    if history["kind"] == "array" and history.get("dtype", "float64") != "float64":
        value = value.astype(np.dtype(str(history["dtype"])))
    if history.get("aliased"):
        value = AliasedRows(value)
    return value


def _check_record(data):
    if not (isinstance(data, dict) and isinstance(data.get("calls"), dict) and isinstance(data.get("missing"), list)
            and all(m in (ROBOT_NAME, HISTORY_NAME) for m in data["missing"])):
        raise ValueError("not a record of Part 1's homework")


def _controller(cls, data, questions, given, title=None):
    law = dict(questions.get("law") or _law())
    lengths = questions.get("run_lengths") or (None, None)
    td = given["td"]
    if isinstance(td, list) and len(td) == 8:       # a dual quaternion that is no pure quaternion
        td = DQ([float(v) for v in td])
    report = run_report(cls, _replay_history(data), td=td, theta0=given["theta0"],
                                     l1=lengths[0], l2=lengths[1], **law)
    if title:
        report.title = title
    return report


def _reports(data, questions):
    """``{"robot": CheckReport, "controller": CheckReport}`` (those judged) of one answer."""
    _check_record(data)
    reports = {}
    if data.get("fault"):
        report = CheckReport("Checking Part 1")
        report.add("check", FAILED, fault_text(data["fault"]))
        return {"robot": report}
    cls = _replay_class(data)
    if cls is not None and questions.get("only") != "controller":
        reports["robot"] = class_report(cls, seed=questions.get("seed"))
    if data["history"] is not None:
        reports["controller"] = _controller(cls, data, questions, data.get("given") or questions["given"])
    return reports


def _rerun_rows(controller, answers, questions):
    """The controller report's ``re-run`` rows: each variation's run starts at its own θ(0) and follows the law
    toward its own t_d (the kernel's :func:`~dqlesson.homework.spec.rerun_rows`)."""
    main = answers["main"]

    def rerun(_, variation, data):
        _check_record(data)
        if data["history"] is None:
            return "theta_history is missing in the re-run", False
        report = _controller(_replay_class(data), data, questions, dict(questions["given"], **variation["given"]))
        return report.problem, main.get("history") == data["history"]

    def words(_, variation):
        given = dict(questions["given"], **variation["given"])
        where = f"θ(0) = {theta_text(given['theta0'])}, t_d = ({', '.join(number_text(v) for v in given['td'])})"
        return (f"re-run from {where}: your loop started there and followed the law",
                f"re-run from {where}, theta_history stayed the same: compute it with your loop from theta0 and td, "
                "not from numbers typed in",
                f"re-run from {where}, your run did not follow them: use theta0 and td, not their numbers")

    rerun_rows([(controller, "controller")], answers, questions.get("variations") or [], rerun, words)


def judge(answers, questions):
    """The verdict on the answers, computed here with the homework's checks.

    Parameters
    ----------
    answers : dict
        ``{"main": answer, "variations": [answer, …]}``, each what :func:`answer` returned.
    questions : dict
        What :func:`questions` returned.

    Returns
    -------
    Verdict
        The points of :data:`PARTS` (each part of the class check passed; the controller when the
        main run's check passed and so did its ``re-run`` row of every variation), the reports, the names missing, and a
        review reason when an answer came from dqlesson's own code (the refused parts earn nothing
        already; the grader holds the row's other points until the instructor accepts it).

    Raises
    ------
    ValueError, KeyError, TypeError
        For answers whose parts are malformed.
    """
    main = answers["main"]
    reports = _reports(main, questions)
    points = dict.fromkeys(PARTS, 0)
    robot, controller = reports.get("robot"), reports.get("controller")
    if robot:
        for part in ROBOT_PARTS:
            status = next((s for p, s, _ in robot.rows if p == part), FAILED)
            points[part] = PARTS[part] if status == PASSED else 0
    shown = [r for r in (robot, controller) if r]
    if controller:
        _rerun_rows(controller, answers, questions)
        points["controller"] = PARTS["controller"] if controller_passed(controller) else 0
    review = []
    if (main.get("class") or {}).get("origin"):
        review.append(f"{ROBOT_NAME} is dqlesson's own class ({main['class']['origin']})")
    if (main.get("history") or {}).get("kind") == "dqlesson":
        review.append(f"{HISTORY_NAME} comes from dqlesson's own code ({main['history']['origin']})")
    return Verdict(points, shown, [str(m) for m in main["missing"]], review)


def _questions_for_grader(secret):
    """:func:`questions` with the variations' given values (the judge judges each re-run by them)."""
    return dict(questions(secret), variations=variations(secret))


#: Part 1 for the class grader and nbgrader.
HOMEWORK = Homework(key="part1", notebook="02_homework.ipynb", parts=PARTS, questions=_questions_for_grader,
                    answer=f"{__name__}:answer", judge=judge, variations=variations, withheld=WITHHELD)


# ---------------------------------------------------------------------- the notebook's checks
def _in_notebook(namespace, asked):
    """The verdict on ``namespace`` the notebook's way: :func:`answer`, JSON, :func:`judge`."""
    return HOMEWORK.check(namespace, questions=asked)


def robot_report(cls, seed=None) -> CheckReport:
    """The report on the student's class, computed as the class grader computes it.

    Parameters
    ----------
    cls : type or callable
        The student's class (a function that builds the robot, or an instance, will do).
    seed : int >= 0 or None
        None: the fixed inputs; an integer: the random joint values drawn from it.

    Returns
    -------
    CheckReport
    """
    _check_seed(seed)
    return _judged_here(f"Checking {getattr(cls, '__name__', type(cls).__name__)}", "class",
                        lambda: _in_notebook({ROBOT_NAME: cls}, questions(seed)).reports[0])


def controller_report(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *, tolerance=None,
                      l1=None, l2=None, eta=lesson.ETA, tau=lesson.TAU, damping=0.0, threshold=lesson.THRESHOLD,
                      max_iterations=lesson.MAX_ITERATIONS) -> CheckReport:
    """The report on a run of the student's loop, computed as the class grader computes it.

    Parameters are those of :func:`~dqlesson.homework.part1.controller.run_report`; ``tolerance=None`` stands
    for its default, :data:`~dqlesson.homework.part1.controller.TOLERANCE`.
    """
    def judged():
        given = {"theta0": _plain(theta0), "td": _plain(td)}
        lengths = None if l1 is None and l2 is None else (l1 if l1 is not None else lesson.HOMEWORK_LENGTHS[0],
                                                          l2 if l2 is not None else lesson.HOMEWORK_LENGTHS[1])
        asked = dict(questions(None, given=given, lengths=lengths,
                               law=_law(eta, tau, damping, threshold, max_iterations, tolerance)), only="controller")
        namespace = {HISTORY_NAME: result} if robot is None else {ROBOT_NAME: robot, HISTORY_NAME: result}
        return _in_notebook(namespace, asked).reports[-1]

    return _judged_here("Checking the position-control run", "run", judged)


def _judged_here(title, what, compute):
    """``compute()``'s report; the check's own fault, or a kernel without dqlesson's reference robot
    (the grader's), is a row of a report titled ``title`` instead."""
    return judged(title, compute, withheld=WITHHELD,
                  note=f"dqlesson's reference robot is not in this kernel: the class grader judges your {what} outside it")


def _plain(value):
    """A given value (a DQ, numbers, a sympy number) as JSON numbers; anything else as it is."""
    coefficients, _ = dq_coefficients(value)
    if coefficients is not None:                    # not pure: all 8, so that the check names it
        pure = not np.any(coefficients[[0, 4, 5, 6, 7]])
        return [float(v) for v in (coefficients[1:4] if pure else coefficients)]
    array, problem = float_array(value)
    return [float(v) for v in np.ravel(array)] if problem is None else value


def check_two_dof_planar_robot(cls, seed=None) -> bool:
    """Show the report of :func:`robot_report` and return whether all passed.

    >>> class Robot:
    ...     pass
    >>> check_two_dof_planar_robot(Robot)
    Checking Robot: some checks failed
      constructor           FAILED      Robot(1, 0.5) raised TypeError: Robot() takes no arguments
      fkm                   NOT TESTED  needs a constructor that runs
      translation_jacobian  NOT TESTED  needs a constructor that runs
      plot                  NOT TESTED  needs a constructor that runs
    False
    """
    report = robot_report(cls, seed)
    show(report)
    return report.passed


def check_position_control(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, **options) -> bool:
    """Show the report of :func:`controller_report` and return whether all passed.

    ``options`` are ``tolerance``, ``l1``, ``l2``, ``eta``, ``tau``, ``damping``, ``threshold``,
    ``max_iterations`` (the task's, by default).
    """
    report = controller_report(robot, result, td, theta0, **options)
    show(report)
    return report.passed
