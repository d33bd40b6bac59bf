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
  (a view of, or the very buffer of, an array a live reference object holds, e.g. ``run.theta``
  or ``run.theta[:, :]``), or a list's rows are;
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

import gc
import os
import sys
import types

import numpy as np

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


def _holders(array):
    """The objects that hold ``array`` as an attribute (through their ``__dict__``) or in a container.

    Two passes over the collector's objects, however many dicts hold ``array``: the holders of all
    those dicts are looked up at once (each pass costs as much as the process's heap)."""
    referrers = gc.get_referrers(array)
    dicts = {id(r): [] for r in referrers if isinstance(r, dict)}
    if dicts:
        for holder in gc.get_referrers(*(r for r in referrers if isinstance(r, dict))):
            own = getattr(holder, "__dict__", None)
            if isinstance(own, dict) and id(own) in dicts:  # the referrers keep those dicts alive: ids are theirs
                dicts[id(own)].append(holder)
    for referrer in referrers:
        if isinstance(referrer, dict):
            yield from dicts[id(referrer)]
        elif not isinstance(referrer, (list, tuple)) or len(referrer) < 64:
            yield referrer


def _held_by_reference(array, references):
    """The reference module whose live object holds ``array`` itself (as an attribute), or None."""
    for holder in _holders(array):
        module = dqlesson_origin(holder) if not isinstance(holder, types.FrameType) else None
        if module and in_modules(module, references):
            return module
    return None


def _span(array):
    """``(start, end)`` of the memory an array's elements span."""
    start = array.__array_interface__["data"][0]
    low = sum(min(0, (n - 1) * s) for n, s in zip(array.shape, array.strides))
    high = sum(max(0, (n - 1) * s) for n, s in zip(array.shape, array.strides))
    return start + low, start + high + array.itemsize


def _viewed_reference(views, references):
    """The reference module whose live object holds an array that ``views`` share memory with, or None.

    Looks through every live object (numpy views do not tell the collector what they view), so
    it is asked only for arrays that are views.
    """
    spans = [_span(v) for v in views]
    for obj in gc.get_objects():
        klass = type(obj)
        module = klass.__dict__.get("__module__") if isinstance(klass.__dict__, types.MappingProxyType) else None
        if not (isinstance(module, str) and module.startswith("dqlesson.") and in_modules(module, references)):
            continue
        held = [v for v in (vars(obj).values() if hasattr(obj, "__dict__") else ()) if isinstance(v, np.ndarray)]
        for array in held:
            start, end = _span(array) if array.size else (0, 0)
            if any(s < end and start < e for s, e in spans) and dqlesson_origin(obj):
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
    if isinstance(answer, np.ndarray) and answer.base is None and arrays:   # a list's own rows: its own arrays
        module = _held_by_reference(answer, references)
        if module:
            return module
    views = [a for a in arrays if a.base is not None]
    return _viewed_reference(views, references) if views else None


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
