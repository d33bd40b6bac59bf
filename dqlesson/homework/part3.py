r"""The check of Part 3's homework: nine translation controllers of the 7-DoF planar arm
(λ = 0, the plain pseudo-inverse, and λ = 0.001 … 1, damped) from two starts, compared by
their task-error and control-signal norms, and the 1×2 figure that overlays them.

The student's notebook (``05b_homework.ipynb``) keeps, per condition (``singular``: θᵢ(0) = 0;
``regular``: θᵢ(0) = π/12):

- ``error_norms_<condition>`` and ``control_norms_<condition>``: the norms ‖ỹ_k‖ and ‖u_k‖ at
  every step k = 0 … 100 of each controller, in any common form — a dict {λ: norms}, a list of
  nine lists or arrays, a 9×N or N×9 array (rows or columns), error vectors instead of norms;
- optionally ``joint_values_<condition>``: the joint values q_k of every step (same forms, each
  N×7); then steps are judged by the law, q_{k+1} = q_k + τ u(q_k), with dqlesson's controller at
  the student's own q_k, and the norms at those q_k (the first steps, the last, and some drawn
  with the seed: a fixed cost);
- ``plot_damping_comparison(error_norms, control_norms)``: draws the 1×2 figure.

Without joint values, the norms are compared with dqlesson's own runs. Either way a mismatch
is explained by the usual mistake when one fits (λ for λ² in the damping, the other start, η or
τ, norms of τu, a sample dropped or shifted, a controller missing).

A direct call (:func:`check_damping_comparison`) and the class grader (:data:`HOMEWORK`) give the
same verdict: both first :func:`answer` the questions with plain data (in the student's kernel), then
:func:`judge` them (in the grader, outside the kernel). The grader also re-runs the student's cells
once with another η and another start of condition 2 (:func:`variations`): a condition's points
need its runs to follow them (a row ``re-run``), so typed or pasted norms earn none.

>>> import numpy as np
>>> from dqlesson.lessons.part3 import HOMEWORK_DAMPINGS
>>> from dqlesson.homework.references import damping_runs
>>> from dqlesson.lessons.part3 import CONDITIONS
>>> errors, controls = (a.copy() for a in damping_runs(CONDITIONS["regular"]))   # copies: not dqlesson's by origin
>>> report = damping_comparison_report(errors.tolist(), {lam: c for lam, c in zip(HOMEWORK_DAMPINGS, controls)},
...                                    "regular")
>>> report.status("error norms"), report.status("control norms")
('passed', 'passed')
>>> wrong = damping_comparison_report(errors[:, 1:], controls[:, 1:], "regular")
>>> print(wrong.message("error norms"))
every controller's norms have 100 samples, and they are dqlesson's from sample 2 on: the first sample (k = 0, t = 0, before any step) is missing — store the norms before each update, for k = 0 … 100
"""
from __future__ import annotations

import math
import time

import numpy as np

from ..lessons import part3 as task
from .figures import record_axes
from .checkpoints import Exercise, number_exercise_checker
from .origin import holds_a_run
from .report import FAILED, NOTE, PASSED, CheckReport, number_text, show, texts_apart
from .fault import call, fault_row, time_budget
from .spec import Homework, Verdict, rerun_rows
from .law import Candidate, diagnose, law_gaps, unchanging
from .series import UNANSWERED, match_series, problem_status, read_series
from .values import float_array, short_repr
from ..robotics import (ControlObjective, DQ_PseudoinverseController, control_signal, planar_robot_dh,
                        translation_jacobian)

__all__ = ["NAMES", "PLOT_NAME", "record", "judge", "damping_comparison_report",
           "check_damping_comparison", "figure_report", "questions", "answer", "variations", "WITHHELD", "HOMEWORK",
           "EXERCISES", "check_exercise"]

#: The notebook's names, per condition.
NAMES = {condition: {"error": f"error_norms_{condition}", "control": f"control_norms_{condition}",
                     "joints": f"joint_values_{condition}"} for condition in task.CONDITIONS}
#: The student's plotting function.
PLOT_NAME = "plot_damping_comparison"
#: Norms match when they differ by at most this share of the larger, plus ABSOLUTE.
RELATIVE, ABSOLUTE = 1e-3, 1e-7
#: The law judges the first LAW_FIRST steps of each controller, its last and LAW_DRAWN drawn with the
#: seed (the other samples' norms are compared with dqlesson's runs): a fixed cost a notebook.
LAW_FIRST, LAW_DRAWN = 3, 12
#: A record keeps at most this many controllers and samples each (a bounded file for the grader).
MAX_CONTROLLERS, MAX_KEPT_SAMPLES = 20, 20 * task.SAMPLES
#: The judging of one submission stops after this many seconds of CPU time.
CPU_BUDGET = 20.0
#: Points per part of the class grader.
PARTS = {"singular": 4.0, "regular": 4.0, "figure": 2.0}
#: The given cell's names a re-run of the grader changes (:func:`variations`): the gain and condition 2's
#: start (condition 1 keeps the singular start θᵢ(0) = 0, the point of the task).
VARIED_GAIN, VARIED_START = "eta", "theta0_regular"
#: The task's numbers, as a message writes them.
TASK = (f"η = {task.ETA:g}, τ = {task.TAU:g} s, T = {task.HORIZON:g} s ({task.SAMPLES} samples), "
        f"t_d = {task.TARGET[1]:g}ĵ")


# ---------------------------------------------------------------------- dqlesson's own runs
def _robot():
    return planar_robot_dh(task.LENGTHS)


def _reference_runs(condition, gain=task.ETA, tau=task.TAU, horizon=task.HORIZON, dampings=task.HOMEWORK_DAMPINGS,
          given=None):
    """dqlesson's nine runs (judges only: :mod:`~dqlesson.homework.references` is withheld from the kernel);
    ``given``: a variation's given values (:func:`variations`), instead of the task's η and start."""
    from .references import damping_runs  # here: withheld from the grading kernel (WITHHELD)
    start = task.CONDITIONS[condition]
    if given is not None:
        gain = float(given[VARIED_GAIN])
        start = float(given[VARIED_START]) if condition == task.CONDITION_REGULAR else start
    return damping_runs(start, gain, tau, horizon, tuple(dampings))


def _controller(damping):
    controller = DQ_PseudoinverseController(_robot())
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(task.ETA)
    controller.set_damping(float(damping))
    return controller


# ---------------------------------------------------------------------- recording (in the student's kernel)
def _number(key):
    """A dict key as a damping: a number, or a text such as "0.1" or "lambda=0.1"; None otherwise."""
    if isinstance(key, (bool, np.bool_)):
        return None
    if isinstance(key, str):
        text = key.strip().split("=")[-1].strip()
        try:
            return float(text)
        except ValueError:
            return None
    value, _ = float_array(key)
    return float(value) if value is not None and value.size == 1 and np.isfinite(value).all() else None


def _read(value, width=None):
    """The student's storage of nine controllers as plain data (never raises): the kernel's reader
    (:func:`~dqlesson.homework.series.read_series`), keys read as dampings, error vectors as their norms."""
    try:
        read = read_series(value, key=_number, count=len(task.HOMEWORK_DAMPINGS), width=width,
                           vectors=() if width else (3, 4, 8), each="controller", limit=MAX_CONTROLLERS,
                           rows=MAX_KEPT_SAMPLES)
    except ValueError as problem:
        return {"problem": str(problem)}
    return {"dampings": read.labels, "series": [s.tolist() for s in read.series], "vectors": read.vectors,
            "aliased": read.aliased, "dtype": str(read.dtype)}


def _shares_dqlesson_run(namespace, value):
    """Words naming dqlesson's run that ``value`` holds arrays of (by origin, never by value), or None."""
    return "dqlesson's own run (pseudoinverse_control_run)" if holds_a_run(value) else None


def _record_plot(function, errors, controls):
    """What the student's plot draws on their own norms (:func:`~dqlesson.homework.figures.record_axes`)."""
    return record_axes(function, (errors, controls), PLOT_NAME, f"{PLOT_NAME}(error_norms_singular, control_norms_singular)")


def record(namespace, seed=0, plot=True):
    """The homework's answers in ``namespace`` as plain data (runs in the student's kernel).

    Parameters
    ----------
    namespace : dict
        The notebook's globals.
    seed : int, optional
        Unused here: the task has no drawn inputs (:func:`judge` draws the steps the law judges).
    plot : bool, optional
        Record the figure too (a variation's re-run records only the norms and joint values).

    Returns
    -------
    dict
        Per condition the norms (and joint values) read as lists, and the figure's lines per axes.
    """
    data = {"missing": []}
    with time_budget():
        for condition, names in NAMES.items():
            entry = {}
            for kind, name in names.items():
                if name not in namespace or (kind == "joints" and namespace[name] is None):
                    entry[kind] = None          # joint values not kept (None): judged by the norms alone
                    if kind != "joints":
                        data["missing"].append(name)
                    continue
                if namespace[name] is None:      # defined, not answered yet
                    entry[kind] = {"problem": UNANSWERED}
                    continue
                ok, read = call(_read, namespace[name], task.DOF if kind == "joints" else None)
                entry[kind] = read if ok else {"problem": f"could not be read: it {read}"}
                if kind != "joints":
                    copied = call(_shares_dqlesson_run, namespace, namespace[name])
                    if copied[0] and copied[1]:
                        entry[kind] = {"problem": f"holds the arrays of {copied[1]}: write your own loop "
                                                  "(a controller per λ, q ← q + τu) and store its norms",
                                       "own": True}
            data[condition] = entry
        function = namespace.get(PLOT_NAME)
        if not plot:
            data["plot"] = None
        elif PLOT_NAME not in namespace:
            data["plot"] = None
            data["missing"].append(PLOT_NAME)
        elif not callable(function):
            data["plot"] = {"problem": f"{PLOT_NAME} {UNANSWERED}" if function is None else
                            f"{PLOT_NAME} = {short_repr(function)} is no function: define it with def {PLOT_NAME}"
                            f"(error_norms, control_norms)"}
        else:
            first = NAMES[task.CONDITION_SINGULAR]
            data["plot"] = _record_plot(function, namespace.get(first["error"]), namespace.get(first["control"]))
    return data


# ---------------------------------------------------------------------- judging (in the grader)
def _close(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= RELATIVE * np.maximum(np.abs(a), np.abs(b)) + ABSOLUTE))


def _label(damping):
    return f"λ = {damping:g}" + (" (the plain pseudo-inverse)" if damping == 0 else "")


def _mistakes(condition, kind):
    """(description, reference rows 9×N) of the usual mistakes, for one condition and kind of norm."""
    index = 0 if kind == "error" else 1
    other = next(c for c in task.CONDITIONS if c != condition)
    roots = tuple(math.sqrt(d) for d in task.HOMEWORK_DAMPINGS)
    found = [
        ("the damping term is λI, not λ²I: u = −η(JᵀJ + λ²I)⁻¹Jᵀỹ (set_damping(λ) squares λ itself)",
         _reference_runs(condition, dampings=roots)[index]),
        ("set_damping(λ²): the controller squares λ itself — pass λ, set_damping(λ)",
         _reference_runs(condition, dampings=tuple(d * d for d in task.HOMEWORK_DAMPINGS))[index]),
        (f"these are the runs from the other start, {task.CONDITION_LABELS[other]}", _reference_runs(other)[index]),
        ("ητ = 0.05 instead of 0.1: η = 5 (lesson 6's gain) instead of 10"
         + (", or τ = 0.005 s" if kind == "error" else ""), _reference_runs(condition, gain=5.0)[index]),
        ("ητ = 0.01 instead of 0.1: η = 1 (set_gain missing?) instead of 10"
         + (", or τ = 0.001 s instead of 0.01 s (101 samples cover only 0.1 s)" if kind == "error" else ""),
         _reference_runs(condition, gain=1.0)[index]),
        ("τ = 0.001 s instead of 0.01 s (and T = 1 s)", _reference_runs(condition, tau=0.001)[index]),
        ("τ = 0.001 s instead of 0.01 s (101 samples cover only 0.1 s)",
         _reference_runs(condition, tau=0.001, horizon=0.1)[index]),
    ]
    if kind == "control":
        found.append(("these are the norms of τu, the joint step, not of the control signal u",
                      task.TAU * _reference_runs(condition)[1]))
    return found


def _alignment(mine, reference):
    """How a series lines up with a reference run of N samples: a description, or None if it does not."""
    n, m = len(reference), len(mine)
    if m == n and _close(mine, reference):
        return "same"
    if m == n - 1 and _close(mine, reference[1:]):
        return "first"
    if m == n - 1 and _close(mine, reference[:-1]):
        return "last"
    if m == n and _close(mine[:-1], reference[1:]):
        return "shifted"
    return None


SAMPLE_MISTAKES = {
    "first": "the first sample (k = 0, t = 0, before any step) is missing — store the norms before each update, "
             "for k = 0 … 100",
    "last": f"the last sample (t = {task.HORIZON:g} s) is missing: the loop runs for t = 0, τ, …, T, "
            f"{task.SAMPLES} samples",
    "shifted": "they are stored after each update (the norm of step k is step k + 1's): store them before "
               "q ← q + τu",
}


def _intended(read, reference):
    """The damping each of the student's series is meant for (None where it matches no controller)."""
    series = read["series"]
    if read["dampings"] is not None:
        return list(read["dampings"])
    # unlabelled series: matched to their controllers by value, not position (the kernel's matcher)
    pairs = match_series(series, dict(zip(task.HOMEWORK_DAMPINGS, reference)),
                         fits=lambda s, r: _alignment(s, r) is not None)
    of = {label: damping for damping, label in pairs.items()}
    found = [of.get(i) for i in range(len(series))]
    if len(series) == len(task.HOMEWORK_DAMPINGS) and None in found:
        return list(task.HOMEWORK_DAMPINGS)   # wrong norms: judged in the task's order
    return found


def _judge_norms(read, condition, kind, given=None):
    """(status, message) for one kind of norms of one condition, compared with dqlesson's runs (those of a
    variation's ``given`` values, without the catalogue of mistakes, if given)."""
    what = "error norms ‖ỹ‖" if kind == "error" else "control norms ‖u‖"
    if read is None:
        return FAILED, f"{NAMES[condition][kind]} is not defined: store the {what} of every step of the nine controllers"
    if "problem" in read:
        return problem_status(read["problem"]), f"{NAMES[condition][kind]} {read['problem']}"
    reference = _reference_runs(condition, given=given)[0 if kind == "error" else 1]
    if not read["series"]:
        return FAILED, f"{NAMES[condition][kind]} is empty: store the {what} of every step of the nine controllers"
    series, dampings = read["series"], _intended(read, reference)
    lengths = sorted({len(s) for s in series})
    if lengths[-1] < 10:
        return FAILED, (f"holds {len(series)} × {lengths[-1]} numbers (typed?): it needs the norms at every step, "
                        f"{task.SAMPLES} samples for each of the {len(task.HOMEWORK_DAMPINGS)} controllers")
    unknown = [d for d in dampings if d is not None and not any(math.isclose(d, h) for h in task.HOMEWORK_DAMPINGS)]
    if unknown:
        return FAILED, f"has a controller with λ = {number_text(unknown[0])}, not one of {list(task.HOMEWORK_DAMPINGS)}"
    rows = {h: r for h, r in zip(task.HOMEWORK_DAMPINGS, reference)}
    index = {h: i for i, h in enumerate(task.HOMEWORK_DAMPINGS)}
    results = {}
    for s, d in zip(series, dampings):
        if d is not None:
            d = min(task.HOMEWORK_DAMPINGS, key=lambda h: abs(h - d))
            results[d] = (s, _alignment(s, rows[d]))
    present = set(results)
    absent = [h for h in task.HOMEWORK_DAMPINGS if h not in present]
    wrong = {d: s for d, (s, how) in results.items() if how is None}
    hows = {how for _, how in results.values() if how is not None}
    if not wrong and hows == {"same"} and not absent and len(series) == len(task.HOMEWORK_DAMPINGS):
        extra = " (norms of your error vectors: vec3 and vec4 give the same)" if read.get("vectors") else ""
        return PASSED, (f"all {len(series)} controllers match dqlesson's runs at all {task.SAMPLES} samples "
                        f"(within {RELATIVE:g} of each value){extra}")
    if not wrong and hows and hows != {"same"} and len(hows) == 1:
        how = hows.pop()
        return FAILED, (f"every controller's norms have {len(series[0])} samples, and they are dqlesson's"
                        f"{' from sample 2 on' if how in ('first', 'shifted') else ''}: {SAMPLE_MISTAKES[how]}")
    if absent and not wrong:
        names = ", ".join(_label(h) for h in absent)
        return FAILED, (f"{len(series)} controllers, not {len(task.HOMEWORK_DAMPINGS)}: {names} "
                        f"{'is' if len(absent) == 1 else 'are'} missing (the rest match)")
    if len(series) != len(task.HOMEWORK_DAMPINGS) and read["dampings"] is None and None in dampings:
        return FAILED, (f"{len(series)} controllers, not {len(task.HOMEWORK_DAMPINGS)}, and some match none of "
                        f"dqlesson's runs ({TASK})")
    # which usual mistake explains every wrong controller?
    for description, rows_of in (_mistakes(condition, kind) if given is None else ()):
        if all(_alignment(s, rows_of[index[d]]) is not None for d, s in wrong.items()):
            fine = len(results) - len(wrong)
            return FAILED, (f"{len(wrong)} of {len(results)} controllers differ from dqlesson's runs, as they "
                            f"would with this mistake: {description}" + (f" ({fine} match anyway)" if fine else ""))
    d, s = next(iter(wrong.items()))
    r = rows[d]
    if len(s) != len(r):
        return FAILED, f"{_label(d)}: {len(s)} samples; a run of {TASK} has {len(r)}"
    k = int(np.argmax(np.abs(np.asarray(s) - r) - RELATIVE * np.abs(r)))
    mine, theirs = texts_apart(s[k], r[k])
    return FAILED, (f"{_label(d)}: at sample {k + 1} (t = {k * task.TAU:.2f} s) your {what.split()[0]} norm is "
                    f"{mine}, dqlesson's run gives {theirs} ({TASK}); "
                    f"{len(wrong)} of {len(results)} controllers differ")


def _checked_steps(samples, seed):
    """The samples whose step the law judges: the first few, the last and some drawn with ``seed``."""
    drawn = np.random.default_rng(seed).choice(samples, size=min(samples, LAW_DRAWN), replace=False)
    return sorted({*range(min(samples, LAW_FIRST)), samples - 1, *drawn.tolist()})


def _batched_law(Q, damping, target):
    """The controller's u and error ỹ at the joint values Q (K, 7) at once, as DQ_PseudoinverseController gives them."""
    return control_signal(ControlObjective.Translation, _robot(), np.asarray(Q, dtype=float), target, task.ETA,
                           np.full(len(Q), float(damping)))


def _law(read, condition, errors, controls, seed=0):
    """(status, message): stored steps against q_{k+1} = q_k + τ u(q_k), with dqlesson's controller
    at the student's q_k, and the stored norms against the norms there (at :func:`_checked_steps`)."""
    if read is None:
        return NOTE, (f"{NAMES[condition]['joints']} not stored: the norms were compared with dqlesson's own "
                      "runs (store q at every step, and each step is judged by the law at your own q)")
    if "problem" in read:
        return FAILED, f"{NAMES[condition]['joints']} {read['problem']}"
    if not read["series"]:
        return FAILED, f"{NAMES[condition]['joints']} is empty: store q at every step (or leave it out)"
    q0 = np.full(task.DOF, task.CONDITIONS[condition])
    target = np.array([0.0, *task.TARGET])
    norms_known = all(x is not None and "series" in x and x.get("dampings") == read.get("dampings")
                      and len(x["series"]) == len(read["series"]) for x in (errors, controls))
    dampings = read["dampings"] or list(task.HOMEWORK_DAMPINGS)[:len(read["series"])]
    if read["dampings"] is None and errors is not None and "series" in errors \
            and len(errors["series"]) == len(read["series"]):      # unlabelled: the norms' matching by value
        matched = _intended(errors, _reference_runs(condition)[0])
        dampings = matched if None not in matched else dampings
    dtype = np.float32 if read.get("dtype") == "float32" else np.float64      # as the student computed
    for i, (d, q) in enumerate(zip(dampings, read["series"])):
        q = np.asarray(q, dtype=float)
        if unchanging(q, lambda row: np.allclose(row, q0, atol=1e-9), aliased=i in read.get("aliased", ())) == "aliased":
            return FAILED, (f"{_label(d)}: every stored q is the same array, the last one — q += τu changes the array "
                            "the list already holds: store q.copy(), or write q = q + τu")
        if np.allclose(q[0], np.degrees(q0), atol=1e-6) and not np.allclose(q[0], q0, atol=1e-9):
            return FAILED, f"{_label(d)}: the joint values are in degrees (q(0) = {number_text(q[0][0])}): store radians"
        if not np.allclose(q[0], q0, atol=1e-9):
            return FAILED, (f"{_label(d)} starts from q = {np.round(q[0], 4).tolist()}; "
                            f"{task.CONDITION_LABELS[condition]} starts from θᵢ = {number_text(q0[0])}")
        checked = _checked_steps(len(q), seed)
        laws, error_signals = _batched_law(q[checked], d, target)
        signals = {k: (float(np.linalg.norm(e)), float(np.linalg.norm(u)))
                   for k, u, e in zip(checked, laws, error_signals)}
        stepped = [j for j, k in enumerate(checked) if k + 1 < len(q)]
        ks = np.array([checked[j] for j in stepped], dtype=int)
        delta, expected = q[ks + 1] - q[ks], task.TAU * laws[stepped]
        off = np.nonzero(~(law_gaps(q, expected, dtype, RELATIVE, delta=delta) <= 1))[0]   # NaN is off too
        if off.size:
            j = off[0]
            return FAILED, _step_text(d, q, int(ks[j]), delta[j], expected[j], target, dtype)
        if not norms_known:
            continue
        for k, (e, u) in signals.items():
            if k >= min(len(errors["series"][i]), len(controls["series"][i])):
                break
            e_mine, u_mine = errors["series"][i][k], controls["series"][i][k]
            if not (_close(e_mine, e) and _close(u_mine, u)):
                return FAILED, (f"{_label(d)}, sample {k + 1}: your steps follow the law, but at your q_k the error "
                                f"norm is {number_text(e)} and ‖u‖ = {number_text(u)}; you stored "
                                f"{number_text(e_mine)} and {number_text(u_mine)}")
    checked = ", and the stored norms are those at your q" if norms_known else " (norms not compared: stored apart)"
    return PASSED, (f"the steps checked ({LAW_FIRST} first, the last, {LAW_DRAWN} drawn) of all "
                    f"{len(read['series'])} controllers follow q ← q + τu(q) at your q{checked}")


def _step_text(damping, q, k, step, expected, target, dtype):
    """Why step ``k`` is not q_k + τu(q_k): the law's kernel tries λ for λ², then a gain factor."""
    catalogue = [Candidate("damping", lambda: task.TAU * _batched_law(q[k:k + 1], math.sqrt(damping), target)[0][0],
                           "the damping is λ, not λ² (JᵀJ + λI instead of JᵀJ + λ²I)"),
                 Candidate("gain", expected, lambda c: f"your step is {number_text(c)} × τu: ητ = "
                                                       f"{number_text(c * task.ETA * task.TAU)} instead of "
                                                       f"{task.ETA * task.TAU:g} (η = {task.ETA:g}, τ = "
                                                       f"{task.TAU:g} s)", scaled=True)]
    fits = lambda law: bool(law_gaps(q, law[None], dtype, RELATIVE, delta=step[None])[0] <= 1)
    found = diagnose(step[None], catalogue, fits)
    why = found.message if found else "it is not q_k + τu(q_k)"
    return (f"{_label(damping)}, step {k + 1}: q went from {np.round(q[k], 4).tolist()} to "
            f"{np.round(q[k + 1], 4).tolist()}; the law q + τu gives {np.round(q[k] + expected, 4).tolist()}: {why}")


def _condition_report(data, condition, seed=0):
    report = CheckReport(f"Checking the damping comparison, {task.CONDITION_LABELS[condition]}")
    with fault_row(report):
        for kind in ("error", "control"):
            report.add(f"{kind} norms", *_judge_norms(data.get(kind), condition, kind))
        report.add("steps", *_law(data.get("joints"), condition, data.get("error"), data.get("control"), seed))
    return report


def figure_report(plot, errors=None, controls=None):
    """The report on what ``plot_damping_comparison`` drew (an answer's ``"plot"`` entry).

    The figure is judged as a figure: two axes side by side, the left one overlaying the nine
    series it was given as error norms, the right one the nine control norms — whatever those
    numbers are (wrong numbers lose their own points, not the figure's).

    Parameters
    ----------
    plot : dict or None
        ``{"axes": [{"at": [x0, y0], "lines": [y-data, …]}, …]}``.
    errors, controls : dict, optional
        The student's norms the plot was called with, as read (``{"series": [...]}``).

    Returns
    -------
    CheckReport
    """
    report = CheckReport("Checking the figure of the damping comparison")
    if plot is None:
        report.add("figure", FAILED, f"{PLOT_NAME} is not defined: write it, drawing a 1×2 figure")
        return report
    if "problem" in plot:
        report.add("figure", problem_status(plot["problem"]), plot["problem"])
        return report
    n = len(task.HOMEWORK_DAMPINGS)
    axes = plot["axes"]
    if len(axes) != 2:
        report.add("figure", FAILED, f"{len(axes)} axes with lines; the figure has two, side by side (1×2)")
        return report
    (x0, y0), (x1, y1) = axes[0]["at"], axes[1]["at"]
    if abs(x0 - x1) < 0.05 and abs(y0 - y1) >= 0.05:
        report.add("figure", FAILED, "the two plots are one above the other (2×1): the task's figure is 1×2, "
                                     "side by side — plt.subplots(1, 2)")
        return report
    left, right = sorted(axes, key=lambda ax: ax["at"][0])
    given = [x.get("series") if isinstance(x, dict) else None for x in (errors, controls)]
    if any(g is None for g in given):
        given = [list(r) for r in _reference_runs(task.CONDITION_SINGULAR)]     # the plot was given no readable norms

    def matches(lines, rows):
        return sum(any(len(line) == len(r) and _close(line, r) for r in rows) for line in lines)

    mine = [matches(left["lines"], given[0]), matches(right["lines"], given[1])]
    if len(left["lines"]) < n or len(right["lines"]) < n:
        report.add("figure", FAILED, f"{len(left['lines'])} and {len(right['lines'])} lines; each side overlays all "
                                     f"{n} controllers")
    elif matches(left["lines"], given[1]) >= n and matches(right["lines"], given[0]) >= n:
        report.add("figure", FAILED, "the sides are swapped: error norms on the left, control norms on the right")
    elif mine[0] < n or mine[1] < n:
        report.add("figure", FAILED, f"of {n} lines each, {mine[0]} (left) and {mine[1]} (right) are the norms the "
                                     "plot was given: draw error_norms on the left and control_norms on the right, "
                                     "one line per controller")
    else:
        report.add("figure", PASSED, f"1×2: the {n} error norms on the left, the {n} control norms on the right")
    return report


def questions(secret=0):
    """What the check asks, from ``secret``: the seed that draws the steps the law judges."""
    return {"seed": int(secret)}


def answer(namespace, questions_):
    """The student's answers as plain JSON data (runs in the student's kernel; never raises): :func:`record`
    (without the figure in a variation's re-run)."""
    return record(namespace, int(questions_.get("seed", 0)), plot="variation" not in questions_)


def variations(secret=0):
    """One re-run with another gain and another start of condition 2, drawn from ``secret``.

    Returns
    -------
    list of dict
        ``[{"given": {"eta": float, "theta0_regular": float}}]``: η in [6.5, 9] (neither the task's 10
        nor lesson 6's 5), θᵢ(0) in [0.3, 0.45] rad (not π/12 ≈ 0.26).

    >>> variations(1) == variations(1), sorted(variations(1)[0]["given"])
    (True, ['eta', 'theta0_regular'])
    """
    rng = np.random.default_rng([int(secret), 3])
    return [{"given": {VARIED_GAIN: round(float(rng.uniform(6.5, 9.0)), 6),
                       VARIED_START: round(float(rng.uniform(0.3, 0.45)), 6)}}]


def _variation_rows(reports, answers, seed):
    """Each passed condition must pass again in each re-run with other given values (a row ``re-run``):
    norms computed by the student's loop follow η and the start; typed or pasted numbers do not."""
    def rerun(condition, variation, again):
        mine = again.get(condition) or {}
        failed = [message for kind in ("error", "control") for status, message in
                  [_judge_norms(mine.get(kind), condition, kind, variation["given"])] if status == FAILED]
        return (failed[0] if failed else None), mine.get("error") == (answers["main"].get(condition) or {}).get("error")

    def words(condition, variation):
        given, regular = variation["given"], condition == task.CONDITION_REGULAR
        values = f"η = {given[VARIED_GAIN]:g}" + (f" and θᵢ(0) = {given[VARIED_START]:g}" if regular else "")
        names = VARIED_GAIN + (f", {VARIED_START}" if regular else "")
        return (f"re-run with {values}: your runs followed them",
                f"re-run with {values}, the norms stayed the same: your loop must use the given names ({names}); "
                f"pasted norms, or a number typed for one (set_gain(10)), do not follow them",
                f"re-run with {values}, your runs did not follow them: use the given names ({names}), not their "
                f"numbers")

    rerun_rows(list(zip(reports, task.CONDITIONS)), answers, variations(seed), rerun, words)


def judge(answers, questions_=None):
    """The verdict on :func:`answer`'s answers (runs in the grader).

    Parameters
    ----------
    answers : dict
        ``{"main": answer, "variations": [answer, …]}`` (a bare answer counts as ``main``): each
        variation's answer is the re-run with :func:`variations`' given values.
    questions_ : dict or int, optional
        :func:`questions`' (or the seed): draws the steps the law judges.

    Returns
    -------
    Verdict
        4 points per condition when its rows pass (its three, and ``re-run`` for each variation), 2 for
        the figure; answers by dqlesson's own
        runs are review reasons.
    """
    data = answers["main"] if isinstance(answers, dict) and "main" in answers else answers
    seed = int(questions_.get("seed", 0)) if isinstance(questions_, dict) else int(questions_ or 0)
    started = time.process_time()
    reports = []
    for condition in task.CONDITIONS:
        if time.process_time() - started > CPU_BUDGET:
            report = CheckReport(f"Checking the damping comparison, {task.CONDITION_LABELS[condition]}")
            report.add("check", FAILED, f"judging took more than {CPU_BUDGET:g} s of CPU: the record is too large")
            reports.append(report)
            continue
        reports.append(_condition_report(data.get(condition) or {}, condition, seed))
    if time.process_time() - started < CPU_BUDGET and isinstance(answers, dict) and "main" in answers:
        _variation_rows(reports, answers, seed)
    first = data.get(task.CONDITION_SINGULAR) or {}
    reports.append(figure_report(data.get("plot"), first.get("error"), first.get("control")))
    points = {part: PARTS[part] * report.passed for part, report in zip(PARTS, reports)}
    review = [f"{NAMES[c][k]} holds dqlesson's own run" for c in task.CONDITIONS for k in ("error", "control")
              if isinstance((data.get(c) or {}).get(k), dict) and data[c][k].get("own")]
    return Verdict(points=points, reports=reports, missing=list(data.get("missing", [])), review=review)


def damping_comparison_report(error_norms, control_norms, condition, *, joint_values=None, seed=0) -> CheckReport:
    """The report on one condition's norms (and joint values), as the grader judges them.

    Parameters
    ----------
    error_norms, control_norms : dict, sequence or array
        The nine controllers' norms at every step (see the module's forms).
    condition : str
        ``"singular"`` or ``"regular"``.
    joint_values : dict, sequence or array, optional
        The nine controllers' joint values at every step (each N×7): their steps are then judged by
        the law. None: not kept (the norms alone are judged, as in the grader).
    seed : int, optional
        Draws the steps the law judges (besides the first ones and the last).

    Returns
    -------
    CheckReport
    """
    if condition not in task.CONDITIONS:
        raise ValueError(f"condition = {condition!r}: it is one of {sorted(task.CONDITIONS)}")
    names = NAMES[condition]
    namespace = {names["error"]: error_norms, names["control"]: control_norms, names["joints"]: joint_values}
    return HOMEWORK.check(namespace, seed).reports[list(task.CONDITIONS).index(condition)]


def check_damping_comparison(error_norms, control_norms, condition, *, joint_values=None, plot=None,
                             show_report=True) -> bool:
    """Check one condition of the homework (and, with ``plot``, the figure); show the report(s).

    The same :func:`answer` and :func:`judge` as the class grader's, on the names given here.

    Parameters
    ----------
    error_norms, control_norms, condition, joint_values
        As :func:`damping_comparison_report`.
    plot : callable, optional
        ``plot_damping_comparison``: called on ``error_norms, control_norms`` on a figure of the
        check's own (give it with condition ``"singular"``, whose norms the grader plots).
    show_report : bool, optional
        Show the report(s) (default True), and with ``plot`` the student's figure below them: the
        check judged it on a figure of its own, so ``plot`` is called once more, for the notebook
        to show what it draws.

    Returns
    -------
    bool
        True when every row passed.
    """
    if condition not in task.CONDITIONS:
        raise ValueError(f"condition = {condition!r}: it is one of {sorted(task.CONDITIONS)}")
    conditions = list(task.CONDITIONS)
    names = NAMES[condition]
    singular = NAMES[task.CONDITION_SINGULAR]
    namespace = {names["error"]: error_norms, names["control"]: control_norms, names["joints"]: joint_values}
    indices = [conditions.index(condition)]
    if plot is not None:
        namespace.update({singular["error"]: error_norms, singular["control"]: control_norms, PLOT_NAME: plot})
        indices.append(len(conditions))
    reports = HOMEWORK.reports(namespace, indices)
    if show_report:
        for report in reports:
            show(report)
        if callable(plot):
            call(plot, error_norms, control_norms)    # the notebook shows the figure at the cell's end
    return all(report.passed for report in reports)


# ---------------------------------------------------------------------- the lesson's exercises (notebook 05a)


def _rank_b():
    return float(np.linalg.matrix_rank(np.array(task.B_RANK_DEFICIENT)))


def _rank_at_zero():
    robot, q = _robot(), np.zeros(task.DOF)
    return float(np.linalg.matrix_rank(np.asarray(translation_jacobian(robot.pose_jacobian(q), robot.fkm(q)))))


def _one_step_u():
    controller, q = _controller(0.0), np.full(task.DOF, math.pi / 2)
    return np.asarray(controller.compute_setpoint_control_signal(q, np.array([0.0, *task.TARGET])), dtype=float)


#: name -> its :class:`~dqlesson.homework.checkpoints.Exercise` (answers computed when asked).
EXERCISES = {
    "rank_B": Exercise("the rank of B", _rank_b,
                       lambda: [(1.0, "1 is the rank of the Python port's B, typed as one 1×12 row; B is 3×4"),
                                (3.0, "rows 1 and 3 of B are equal: only two are independent")]),
    "rank_at_zero": Exercise("the rank of J_t at q = 0", _rank_at_zero,
                             lambda: [(2.0, "at q = 0 every column of J_t points along ĵ: they span one direction")]),
    "max_abs_u": Exercise("max|u| of one step at θᵢ = π/2", lambda: float(np.abs(_one_step_u()).max()),
                          lambda: [(float(_one_step_u().max()), "that is max(u), the largest signed entry: the "
                                                                 "question asks for the largest magnitude, max|u|")]),
    "final_error_damped": Exercise(
        "the final ‖e‖ of the λ = 1 run from q = 0", lambda: float(_reference_runs("singular")[0][-1, -1]),
        lambda: [(float(_reference_runs("singular")[0][0, -1]), "that is the plain pseudo-inverse's (λ = 0)"),
                 (float(_reference_runs("singular")[0][-1, 0]), "that is ‖e(0)‖, before the first step")]),
}


#: Check one of notebook 05a's exercises (see :data:`EXERCISES`); show a one-row report.
check_exercise = number_exercise_checker(EXERCISES, "05a")


#: Part 3's homework for the class grader (:mod:`dqlesson.homework.spec`).
#: The modules that hold answers (dqlesson's reference and batch runs): absent in the grading kernel.
WITHHELD = ("dqlesson.homework.references", "dqlesson.control_batch", "dqlesson.explorations", "dqlesson.bench")

HOMEWORK = Homework(key="part3", notebook="05b_homework.ipynb", parts=PARTS, questions=questions,
                    answer=f"{__name__}:answer", judge=judge, variations=variations, withheld=WITHHELD)
