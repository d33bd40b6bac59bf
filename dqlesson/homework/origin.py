"""Answers produced by dqlesson's reference code, told apart by their **origin**, never by value.

A right answer equals the reference to rounding, so a check can never refuse by value. It
refuses an answer whose object, type or memory comes from the reference code:

- :func:`dqlesson_origin` — the dqlesson module a class, function, method, property or instance
  comes from (a class written in a notebook never counts, a subclass of dqlesson's class does
  through the methods it did not write);
- :func:`inherited_origin` — the reference class a class derives from (its own methods may
  call dqlesson's through ``super()``);
- :func:`reference_origin` — for an answer (an array, a list of rows, a run): the reference
  module it comes from, when the object itself is dqlesson's (a ``Trajectory``), or its memory is
  (a view of, or the very buffer of, an array a live run holds, e.g. ``run.theta`` or
  ``run.theta[:, :]``; the runs are dqlesson's registry, :func:`dqlesson.control_core.live_runs`,
  not a search of the collector's objects, which ``gc.freeze()`` would blind), or a list's rows are;
- :func:`holds_a_run` — for Parts 2–4's histories and norms: arrays of a run of
  :mod:`dqlesson.robotics` (its registry of the runs' arrays), in the answer or its entries;
- :func:`refusal` — the message: what was found and what to write instead.

``references`` is a homework's tuple of modules whose objects are refused as a student's answer
(Part 1's ``REFERENCES``); the class grader leaves only some of them out of its kernel.

>>> from dqlesson.planar import TwoDofPlanarRobot
>>> dqlesson_origin(TwoDofPlanarRobot), dqlesson_origin(TwoDofPlanarRobot(1, 1).fkm)
('dqlesson.planar', 'dqlesson.planar')
>>> class TwoDofPlanarRobot:
...     def fkm(self, theta):
...         return theta
>>> dqlesson_origin(TwoDofPlanarRobot), dqlesson_origin(TwoDofPlanarRobot().fkm), dqlesson_origin([1, 2])
(None, None, None)
"""
from __future__ import annotations

import os
import sys
import types

import numpy as np

from ..control_core import live_runs

__all__ = ["ReferenceAnswer", "dqlesson_origin", "inherited_origin", "holds_a_run", "in_modules", "reference_origin", "refusal", "MAX_SCANNED"]

#: dqlesson's folder: code in it is dqlesson's own.
_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Rows of a list looked at one by one for their origin.
MAX_SCANNED = 10_000


class ReferenceAnswer:
    """Stands, in the judge, for an answer the kernel found to come from dqlesson's reference code.

    Attributes
    ----------
    origin : str
        The module it came from.
    type_name : str
        Its type's name.
    """

    def __init__(self, origin, type_name):
        self.origin, self.type_name = origin, type_name


def dqlesson_origin(obj):
    """The dqlesson module ``obj`` (a class, function, method, property or instance) comes from, or None.

    A function counts as dqlesson's if its code lives in dqlesson's files; a class (or an
    instance's class) if dqlesson's module really holds it under its name — a class written
    in a notebook or a doctest never does.

    Parameters
    ----------
    obj : object

    Returns
    -------
    str or None
        The module's dotted name.
    """
    if isinstance(obj, ReferenceAnswer):
        return obj.origin
    target = getattr(obj, "__func__", obj)
    if isinstance(target, property):
        target = target.fget
    code = getattr(target, "__code__", None)
    if isinstance(code, types.CodeType):        # not the descriptor that the class of functions holds
        inside = os.path.abspath(code.co_filename).startswith(_PACKAGE + os.sep)
        return getattr(target, "__module__", None) if inside else None
    klass = target if isinstance(target, type) else type(target)
    name = getattr(klass, "__module__", "")
    if not (name == "dqlesson" or name.startswith("dqlesson.")) or name not in sys.modules:
        return None
    found = sys.modules[name]
    for part in klass.__qualname__.split("."):
        found = getattr(found, part, None)
    return name if found is klass else None


def inherited_origin(obj, references):
    """``(module, class name)`` of the first class of ``references`` that ``obj`` (a class, or an
    instance's class) derives from without being it, or None.

    A subclass's own methods may hand every call to dqlesson's (``super().fkm(theta)``), so a check
    judges nothing of such a class as the student's.

    >>> from dqlesson.planar import TwoDofPlanarRobot
    >>> class Mine(TwoDofPlanarRobot):
    ...     def fkm(self, theta):
    ...         return super().fkm(theta)
    >>> inherited_origin(Mine, ("dqlesson.planar",)), inherited_origin(Mine(1, 1), ("dqlesson.planar",))
    (('dqlesson.planar', 'TwoDofPlanarRobot'), ('dqlesson.planar', 'TwoDofPlanarRobot'))
    >>> inherited_origin(Mine, ("dqlesson.control",)), inherited_origin(dict, ("dqlesson.planar",))
    (None, None)
    """
    klass = obj if isinstance(obj, type) else type(obj)
    for base in getattr(klass, "__mro__", (klass,))[1:]:
        module = dqlesson_origin(base)
        if module and in_modules(module, references):
            return module, base.__qualname__
    return None


def in_modules(module, references):
    """Whether the dotted ``module`` is one of ``references`` or inside one of them.

    >>> in_modules("dqlesson.control", ("dqlesson.control",)), in_modules("dqlesson.dq", ("dqlesson.control",))
    (True, False)
    """
    return bool(module) and any(module == w or module.startswith(w + ".") for w in references)


def _span(array):
    """``(start, end)`` of the memory an array's elements span."""
    start = array.__array_interface__["data"][0]
    low = sum(min(0, (n - 1) * s) for n, s in zip(array.shape, array.strides))
    high = sum(max(0, (n - 1) * s) for n, s in zip(array.shape, array.strides))
    return start + low, start + high + array.itemsize


def _run_holding(arrays, references):
    """The reference module of a live run (:func:`dqlesson.control_core.live_runs`) that holds one of
    ``arrays`` as a field, or an array they share memory with (a view, a row, the same buffer read
    anew: numpy views need not say what they view), or None."""
    spans = [_span(a) for a in arrays]
    low, high = min(s for s, _ in spans), max(e for _, e in spans)
    for run in live_runs():
        module = dqlesson_origin(run)
        if not (module and in_modules(module, references)):
            continue
        for held in vars(run).values():
            if isinstance(held, np.ndarray) and held.size:
                start, end = _span(held)
                if low < end and start < high and any(s < end and start < e for s, e in spans):
                    return module
    return None


def reference_origin(answer, references):
    """The reference module ``answer`` comes from, by its object, its type or its memory; None if none does.

    Parameters
    ----------
    answer : object
        The student's answer: a run, an array, a list of rows, …
    references : tuple of str
        The modules whose results are refused (e.g. ``("dqlesson.control", "dqlesson.planar")``).

    Returns
    -------
    str or None
        The module's dotted name.

    >>> import numpy as np
    >>> from dqlesson.lessons import part1 as lesson
    >>> from dqlesson.control import closed_loop_position_control
    >>> from dqlesson.planar import TwoDofPlanarRobot
    >>> run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD)
    >>> reference_origin(run, ("dqlesson.control", "dqlesson.control_core"))
    'dqlesson.control_core'
    >>> reference_origin(run.theta[:10], ("dqlesson.control", "dqlesson.control_core"))
    'dqlesson.control_core'
    >>> reference_origin(np.array(run.theta.tolist()), ("dqlesson.control_core",)) is None   # typed out: no origin
    True
    """
    module = dqlesson_origin(answer)
    if module and in_modules(module, references):
        return module
    arrays = []
    if isinstance(answer, np.ndarray):
        arrays = [answer]
    elif isinstance(answer, (list, tuple)):
        arrays = [row for row in answer[:MAX_SCANNED] if isinstance(row, np.ndarray)]
        for row in answer[:MAX_SCANNED]:
            module = dqlesson_origin(row) if not isinstance(row, (np.ndarray, float, int)) else None
            if module and in_modules(module, references):
                return module
    arrays = [a for a in arrays if a.size and a.dtype != object]
    return _run_holding(arrays, references) if arrays else None


def holds_a_run(value):
    """Whether ``value`` is, views or holds (as a list's, tuple's or dict's entry, one level deep, the first
    :data:`MAX_SCANNED`) an array of one of dqlesson's runs of :mod:`dqlesson.robotics` (its registry,
    :func:`dqlesson.robotics.made_by_a_run`: by memory, never by value). False where no such run was
    made (robotics not even loaded, as in a grading kernel that withholds it).

    >>> from dqlesson.robotics import ControlObjective, pseudoinverse_control_run, planar_robot_dh
    >>> from dqlesson import i_, vec4
    >>> run = pseudoinverse_control_run(planar_robot_dh([1]), [0.1], vec4(0.5 * i_), ControlObjective.Translation,
    ...                                 gain=1.0, horizon=0.02)
    >>> holds_a_run(run.q[1:]), holds_a_run({"lambda=0": list(run.q)}), holds_a_run(run.q.tolist())
    (True, True, False)
    """
    robotics = sys.modules.get("dqlesson.robotics")
    if robotics is None:
        return False
    entries = [value]
    for entry in [value, *(value.values() if isinstance(value, dict) else ())][:MAX_SCANNED]:
        if isinstance(entry, dict):
            entries += list(entry.values())[:MAX_SCANNED]
        elif isinstance(entry, (list, tuple)):
            entries += list(entry[:MAX_SCANNED])
            entries += [item for row in entry[:MAX_SCANNED] if isinstance(row, (list, tuple)) for item in row[:MAX_SCANNED]]
    return any(isinstance(entry, np.ndarray) and robotics.made_by_a_run(entry) for entry in entries)


def refusal(what, module, instead):
    """The message for an answer of dqlesson's own: ``"<what> comes from dqlesson's own code (<module>), not
    yours: <instead>"``.

    >>> refusal("theta_history", "dqlesson.control", "store θ in your own loop")
    "theta_history comes from dqlesson's own code (dqlesson.control), not yours: store θ in your own loop"
    """
    return f"{what} comes from dqlesson's own code ({module}), not yours: {instead}"
