r"""The homework checks: one judging kernel, and one place per part (``part1`` … ``part4``).

Part 1's checks (homework 02: a 2-DoF planar robot class and its position controller) are
re-exported here and in :mod:`dqlesson.checks`. A student calls one function after each part and
reads a short report::

    check_two_dof_planar_robot(TwoDofPlanarRobot)           # part 1: the class
    check_position_control(TwoDofPlanarRobot, theta_history) # part 2: the run of the loop

Each shows a table (HTML in a notebook, text elsewhere) with one row per part — passed, or the
input that exposed the fault, what came back and what was expected, and the usual mistake
behind it when one explains every answer — and returns ``True`` or ``False``. The
``*_report`` functions return the report object instead, for tests and for instructors.

Rules the checks keep:

- Fair to every correct answer: values are compared, not representations (a DQ or three
  numbers, rows or columns, sympy numbers, lengths behind properties or in a dataclass, the
  class or an instance), within tolerances that a numerical derivative meets.
- The judge is dqlesson's own :class:`~dqlesson.planar.TwoDofPlanarRobot`; the student's code
  is only ever the thing judged, never the reference. dqlesson's own robot class and its
  controller's ``Trajectory`` are refused as the student's work, with a message saying so.
- Inputs are seeded: several link lengths (always some with :math:`l_1 \ne l_2`, so that
  swapped lengths show) and several joint values — the same every run by default, drawn afresh
  from ``seed=n`` (the class grader draws one per submission); ``robot_class.inputs(seed)``
  lists them.
- Part 2 is judged by the law it follows: every step of the θ history against
  :math:`-\tau\eta J^+ \tilde t`, the stop at the first step that meets the rule, the arm at rest.
- A check never raises: every call into the student's code is wrapped and an exception
  becomes a line of the report ("fkm raised ZeroDivisionError: …"); a fault of the check
  itself becomes a row ``check``.
- A check is bounded in CPU time: a fixed number of calls, each within
  :data:`~dqlesson.homework.fault.CALL_CPU_LIMIT` seconds of CPU where signals can enforce it
  (the main thread on Unix — a notebook kernel; not Pyodide), all of them within
  :data:`~dqlesson.homework.fault.CHECK_CPU_LIMIT` (checked between calls, everywhere).
- The checks in the notebook are the class grader's: :mod:`~dqlesson.homework.part1`'s
  ``answer`` (sent through JSON) and ``judge``, with questions from a fixed seed.
- The student's figures are never touched: ``plot`` is watched on a figure of the check's own.

The judging kernel (every homework's pieces, each once): :mod:`~dqlesson.homework.series`
(the reader), :mod:`~dqlesson.homework.law` (the law check and its catalogue),
:mod:`~dqlesson.homework.exercise` (the exercise checker), :mod:`~dqlesson.homework.fault`
(calls under CPU-time limits, the check's own faults), :mod:`~dqlesson.homework.origin`
(answers of dqlesson's reference code, by origin), :mod:`~dqlesson.homework.report`.

Beside the kernel: :mod:`~dqlesson.homework.values` (what came back, read as values),
:mod:`~dqlesson.homework.figures` (what a plot drew, found without disturbing pyplot),
:mod:`~dqlesson.homework.spec` (what the class grader needs of a homework),
:mod:`~dqlesson.homework.checkpoints` (the lessons' short exercises), and
:mod:`~dqlesson.homework.references` (the reference runs the judges compare with; withheld from
the class grader's kernel). Each part's place:

- :mod:`~dqlesson.homework.part1` — homework 02's ``HOMEWORK``, and its folder:
  :mod:`~dqlesson.homework.part1.robot_class` (part 1, the class: constructor, ``fkm``,
  ``translation_jacobian``, ``plot``), :mod:`~dqlesson.homework.part1.history` (a run read from
  its θ history, and the law its steps follow), :mod:`~dqlesson.homework.part1.controller`
  (part 2, the run judged row by row), :mod:`~dqlesson.homework.part1.mistakes` (the catalogues of
  usual mistakes in fkm and the Jacobian), :mod:`~dqlesson.homework.part1.answers` (what the
  student's code answers, asked in the kernel, as plain data) and
  :mod:`~dqlesson.homework.part1.recorded` (those answers read by the checks, in the notebook and the grader);
- :mod:`~dqlesson.homework.part2`, :mod:`~dqlesson.homework.part3`, :mod:`~dqlesson.homework.part4`
  — homeworks 04b, 05b and 06b, and the exercises of notebooks 04a, 05a and 06a.

Each part's numbers (start, target, link lengths, η, τ, the stopping threshold) are its
:mod:`dqlesson.lessons` module's.
"""
import importlib

#: The public names and the module each lives in; imported when first used, so that importing the
#: package (or ``dqlesson.homework.values`` in a student's notebook) loads none of the homeworks'
#: checks, nor through them dqlesson's reference robots and controllers.
_NAMES = {"CheckReport": "report", "two_dof_planar_robot_report": "part1:robot_report",
          "check_two_dof_planar_robot": "part1", "position_control_report": "part1:controller_report",
          "check_position_control": "part1"}

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control"]


def __getattr__(name):
    if name not in _NAMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, _, attribute = _NAMES[name].partition(":")
    return getattr(importlib.import_module(f"{__name__}.{module}"), attribute or name)
