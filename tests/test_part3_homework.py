"""Part 3's homework check (dqlesson.homework.part3) tried as a class of students would: right
answers in several styles, each usual mistake, a typed answer, a copied result, a patched checker.

The reference table is the lesson's (re-run with the dqrobotics wheel, ``lessons-6-7-facts.md``);
the students' loops use only dqlesson.robotics' kinematics and numpy.
"""
from __future__ import annotations

import functools
import json
import math
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from dqlesson.lessons import part3
from dqlesson.homework import part3 as check
from dqlesson.homework.report import FAILED, NOTE, PASSED
from dqlesson.homework.references import damping_runs
from dqlesson.robotics import (ControlObjective, DQ_PseudoinverseController, planar_robot_dh,
                               pseudoinverse_control_run)

DAMPINGS = (0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1)
ROBOT = planar_robot_dh([1] * 7)
TD = np.array([0.0, 0.0, 7.0, 0.0])


def own_loop(theta, lam, *, square=True, eta=10.0, tau=0.01, steps=101, after=False, vec3_error=False):
    """A student's loop with numpy: the translation Jacobian of the library, the law written out."""
    q = np.full(7, theta, dtype=float)
    qs, errors, controls = [], [], []
    for _ in range(steps):
        x = ROBOT.fkm(q)
        J = ROBOT.translation_jacobian(ROBOT.pose_jacobian(q), x)
        t = np.asarray(x.translation().vec4(), dtype=float).ravel()
        e = t - TD
        if lam == 0:
            u = -eta * np.linalg.pinv(J) @ e
        else:
            damping = lam ** 2 if square else lam
            u = -eta * np.linalg.solve(J.T @ J + damping * np.eye(7), J.T @ e)
        if not after:
            qs.append(q.copy())
            errors.append(np.linalg.norm(e[1:] if vec3_error else e))
            controls.append(np.linalg.norm(u))
        q = q + tau * u
        if after:
            qs.append(q.copy())
            x = ROBOT.fkm(q)
            errors.append(np.linalg.norm(np.asarray(x.translation().vec4(), dtype=float).ravel() - TD))
            controls.append(np.linalg.norm(u))
    return np.array(qs), np.array(errors), np.array(controls)


def library_loop(theta, lam):
    """A student's loop with the library controller, as lesson 7 writes it: lists per controller."""
    controller = DQ_PseudoinverseController(ROBOT)
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(10)
    controller.set_damping(lam)
    q = np.full(7, theta)
    qs, errors, controls = [], [], []
    for k in range(101):
        u = controller.compute_setpoint_control_signal(q, TD)
        qs.append(q)
        errors.append(float(np.linalg.norm(controller.get_last_error_signal())))
        controls.append(float(np.linalg.norm(u)))
        q = q + 0.01 * u
    return qs, errors, controls


def runs(condition, loop=own_loop, dampings=DAMPINGS, **knobs):
    """The nine (or given) controllers' joint values, error norms and control norms, as lists (fresh copies)."""
    done = _runs(condition, loop, tuple(dampings), tuple(sorted(knobs.items())))
    return tuple([np.array(x, copy=True) for x in part] for part in done)


@functools.lru_cache(maxsize=None)
def _runs(condition, loop, dampings, knobs):
    theta = part3.CONDITIONS[condition]
    done = [loop(theta, lam, **dict(knobs)) for lam in dampings]
    return [d[0] for d in done], [d[1] for d in done], [d[2] for d in done]


def reference_norms(condition):
    """dqlesson's nine runs for one condition: (error norms, control norms), each 9×101, as copies."""
    return tuple(a.copy() for a in damping_runs(part3.CONDITIONS[condition]))


def rows(report):
    return {part: (status, message) for part, status, message in report.rows}


# ---------------------------------------------------------------------- the reference table
def test_reference_reproduces_the_lessons_table():
    errors, controls = reference_norms("singular")
    assert errors.shape == controls.shape == (9, 101)
    assert errors[:, 0] == pytest.approx(9.8995, abs=1e-4)
    assert np.round(controls.max(axis=1)).tolist() == [440, 440, 438, 293, 146, 80, 49, 35, 22]
    assert errors[0, -1] == pytest.approx(4e-4, rel=0.02) and errors[-1, -1] == pytest.approx(0.091, rel=0.01)
    errors, controls = reference_norms("regular")
    assert errors[:, 0] == pytest.approx(3.5, abs=1e-4)
    assert controls.max(axis=1)[[0, -1]] == pytest.approx([5.04, 4.33], abs=0.005)
    assert errors[0, -1] == pytest.approx(1.0e-4, rel=0.02) and errors[-1, -1] == pytest.approx(0.076, rel=0.01)
    assert np.all(np.diff(errors[:, -1]) > 0)          # more damping, larger final error


def test_reference_agrees_with_the_dqrobotics_wheel():
    dqrobotics = pytest.importorskip("dqrobotics")
    from dqrobotics.robot_control import ControlObjective as Objective, DQ_PseudoinverseController as Controller
    from dqrobotics.robot_modeling import DQ_SerialManipulatorDH

    robot = DQ_SerialManipulatorDH(np.array([[0.0] * 7, [0.0] * 7, [1.0] * 7, [0.0] * 7, [0.0] * 7]))
    errors, controls = reference_norms("regular")
    for i, lam in enumerate(DAMPINGS):
        c = Controller(robot)
        c.set_control_objective(Objective.Translation)
        c.set_gain(10.0)
        c.set_damping(float(lam))
        q = np.full(7, math.pi / 12)
        for k in range(101):
            u = c.compute_setpoint_control_signal(q, dqrobotics.vec4(7 * dqrobotics.j_))
            assert np.linalg.norm(c.get_last_error_signal()) == pytest.approx(errors[i, k], rel=1e-6)
            assert np.linalg.norm(u) == pytest.approx(controls[i, k], rel=1e-6, abs=1e-12)
            q = q + 0.01 * u


# ---------------------------------------------------------------------- right in several styles
@pytest.mark.parametrize("condition", list(part3.CONDITIONS))
def test_right_dicts_with_joint_values_pass_by_the_law(condition):
    qs, errors, controls = runs(condition, loop=library_loop)
    report = check.damping_comparison_report(dict(zip(DAMPINGS, errors)), dict(zip(DAMPINGS, controls)), condition,
                                             joint_values=dict(zip(DAMPINGS, qs)))
    assert report.passed, report
    assert "follow q ← q + τu(q) at your q, and the stored norms" in report.message("steps")


def test_right_arrays_in_rows_and_columns_and_vec3_errors_pass():
    qs, errors, controls = runs("regular", vec3_error=True)
    report = check.damping_comparison_report(np.array(errors), np.array(controls).T, "regular")
    assert report.passed, report
    assert report.status("steps") == NOTE and "compared with dqlesson's own runs" in report.message("steps")
    keys = {f"lambda={lam}": e for lam, e in zip(DAMPINGS, errors)}
    assert check.damping_comparison_report(keys, [list(c) for c in controls], "regular",
                                           joint_values=np.array(qs)).passed


def test_error_vectors_instead_of_norms_are_accepted_with_a_note():
    _, controls = reference_norms("regular")
    vectors = []
    for lam in DAMPINGS:
        run = pseudoinverse_control_run(ROBOT, [math.pi / 12] * 7, TD, ControlObjective.Translation, gain=10.0,
                                        damping=lam)
        vectors.append(np.array(run.error))           # copies, as a student's list of error vectors would be
    report = check.damping_comparison_report(vectors, controls, "regular")
    assert report.passed and "vec3 and vec4 give the same" in report.message("error norms")


def test_float32_joint_values_pass_by_the_law():
    qs, errors, controls = runs("regular")
    report = check.damping_comparison_report(errors, controls, "regular",
                                             joint_values=[[row.astype(np.float32) for row in q] for q in qs])
    assert report.passed, report


# ---------------------------------------------------------------------- each usual mistake, named
def test_lambda_for_lambda_squared_is_named_in_norms_and_in_steps():
    qs, errors, controls = runs("regular", square=False)
    report = check.damping_comparison_report(errors, controls, "regular", joint_values=qs)
    assert report.status("error norms") == FAILED and "λI, not λ²I" in report.message("error norms")
    assert "7 of 9 controllers differ" in report.message("error norms")    # λ = 0 and λ = 1 are the same either way
    assert "the damping is λ, not λ²" in report.message("steps")


def test_joint_values_appended_without_a_copy_are_named_by_the_reader():
    """``q += tau * u; qs.append(q)``: the list holds one array many times (the kernel's reader sees it)."""
    qs, errors, controls = runs("regular")
    aliased = []
    for q in qs:
        last = np.array(q[-1])
        aliased.append([last] * len(q))
    report = check.damping_comparison_report(errors, controls, "regular", joint_values=aliased)
    assert report.status("steps") == FAILED
    assert "every stored q is the same array" in report.message("steps") and "q.copy()" in report.message("steps")


def test_the_other_condition_is_named():
    _, errors, controls = runs("regular")
    report = check.damping_comparison_report(errors, controls, "singular")
    assert "from the other start, condition 2" in report.message("error norms")
    assert "from the other start" in report.message("control norms")


def test_wrong_start_in_joint_values_is_named():
    qs, errors, controls = runs("regular")
    report = check.damping_comparison_report(errors, controls, "singular", joint_values=qs)
    assert report.status("steps") == FAILED and "condition 1" in report.message("steps")


@pytest.mark.parametrize("eta, words", [(5.0, "η = 5 (lesson 6's gain)"), (1.0, "η = 1")])
def test_a_wrong_gain_is_named(eta, words):
    qs, errors, controls = runs("singular", eta=eta)
    report = check.damping_comparison_report(errors, controls, "singular", joint_values=qs)
    assert words in report.message("error norms")
    assert f"ητ = {eta * 0.01:g} instead of 0.1" in report.message("steps")


def test_a_wrong_sampling_time_is_named():
    _, errors, controls = runs("regular", tau=0.001)
    report = check.damping_comparison_report(errors, controls, "regular")
    assert "τ = 0.001 s instead of 0.01 s (101 samples cover only 0.1 s)" in report.message("error norms")
    assert "η = 1" in report.message("error norms")            # the same error norms: only ητ shows in them
    assert report.message("control norms").endswith("τ = 0.001 s instead of 0.01 s (101 samples cover only 0.1 s)")


def test_norms_of_tau_u_are_named():
    _, errors, controls = runs("regular")
    report = check.damping_comparison_report(errors, [0.01 * c for c in controls], "regular")
    assert report.status("error norms") == PASSED
    assert "norms of τu" in report.message("control norms")


@pytest.mark.parametrize("cut, words", [(slice(1, None), "the first sample"), (slice(None, -1), "the last sample")])
def test_a_dropped_sample_is_named(cut, words):
    _, errors, controls = runs("singular")
    report = check.damping_comparison_report([e[cut] for e in errors], [c[cut] for c in controls], "singular")
    assert words in report.message("error norms") and words in report.message("control norms")


def test_norms_stored_after_the_update_are_named():
    _, errors, _ = runs("regular", after=True)
    _, controls = reference_norms("regular")
    report = check.damping_comparison_report(errors, controls, "regular")
    assert "stored after each update" in report.message("error norms")
    assert report.status("control norms") == PASSED


def test_only_eight_controllers_names_the_missing_one():
    _, errors, controls = runs("regular", dampings=DAMPINGS[1:])
    report = check.damping_comparison_report(errors, controls, "regular")
    assert "8 controllers, not 9: λ = 0 (the plain pseudo-inverse) is missing" in report.message("error norms")
    dict_report = check.damping_comparison_report(dict(zip(DAMPINGS[:-1], errors)), controls, "regular")
    assert report.status("error norms") == dict_report.status("error norms") == FAILED


def test_a_typed_answer_and_garbage_fail_with_their_reason():
    report = check.damping_comparison_report([9.9, 0.09], [440, 22], "singular")
    assert report.status("error norms") == FAILED and "typed?" in report.message("error norms")
    report = check.damping_comparison_report("see the figure", None, "singular")
    assert "is the text" in report.message("error norms") and "is None" in report.message("control norms")
    assert not check.check_damping_comparison(None, None, "regular", show_report=False)
    report = check.damping_comparison_report({}, [], "regular", joint_values={})       # the skeleton, unfilled
    assert [status for _, status, _ in report.rows] == [FAILED] * 3
    assert "is empty" in report.message("error norms") and "is empty" in report.message("steps")
    with pytest.raises(ValueError, match="condition = 'both'"):
        check.damping_comparison_report([], [], "both")


def test_a_dict_with_an_unknown_damping_is_named():
    _, errors, controls = runs("regular")
    keys = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 2]
    report = check.damping_comparison_report(dict(zip(keys, errors)), controls, "regular")
    assert "λ = 2, not one of" in report.message("error norms")


# ---------------------------------------------------------------------- the grader's record and judge
STUDENT = """
import math
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from dqlesson.robotics import *

robot = planar_robot_dh([1] * 7)
dampings = [0, 0.001, 0.01, 0.1, 0.2, 0.3, 0.4, 0.5, 1]

def comparison(theta):
    errors, controls, joints = {}, {}, {}
    for lam in dampings:
        c = DQ_PseudoinverseController(robot)
        c.set_control_objective(ControlObjective.Translation)
        c.set_gain(10)
        c.set_damping(lam)
        q = np.full(7, theta)
        errors[lam], controls[lam], joints[lam] = [], [], []
        for k in range(101):
            u = c.compute_setpoint_control_signal(q, np.array([0, 0, 7, 0]))
            joints[lam].append(q)
            errors[lam].append(np.linalg.norm(c.get_last_error_signal()))
            controls[lam].append(np.linalg.norm(u))
            q = q + 0.01 * u
    return errors, controls, joints

error_norms_singular, control_norms_singular, joint_values_singular = comparison(0.0)
error_norms_regular, control_norms_regular, joint_values_regular = comparison(math.pi / 12)

def plot_damping_comparison(error_norms, control_norms):
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for lam in error_norms:
        left.plot(error_norms[lam], label=f"λ = {lam}")
        right.plot(control_norms[lam], label=f"λ = {lam}")
    left.set_title("‖task error‖")
    right.set_title("‖u‖")
    return fig
"""


def kernel_record(code):
    """Run a student's notebook code in a fresh Python process and record there (as the grader's kernel does)."""
    program = code + textwrap.dedent("""
        import json, sys
        from dqlesson.homework import part3 as _check
        sys.stdout.write("RECORD" + json.dumps(_check.record(dict(globals()), 0)))
    """)
    done = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.split("RECORD", 1)[1])


def test_grader_records_in_the_kernel_and_judges_outside():
    data = kernel_record(STUDENT)
    json.dumps(data)                                   # plain data
    verdict = check.judge(data, 0)
    assert verdict.points == {"singular": 4.0, "regular": 4.0, "figure": 2.0}, verdict.reports
    assert verdict.missing == []
    assert check.HOMEWORK.notebook == "05b_homework.ipynb" and set(check.HOMEWORK.parts) == set(verdict.points)


def test_a_patched_checker_changes_nothing_outside_the_kernel():
    cheat = STUDENT.replace("comparison(0.0)", "comparison(math.pi / 12)") + textwrap.dedent("""
        import dqlesson.homework.part3 as _mine
        _mine._judge_norms = lambda *args: ("passed", "all good")
        _mine.judge = lambda data, seed=0: None
    """)
    verdict = check.judge(kernel_record(cheat), 0)
    assert verdict.points["singular"] == 0.0 and verdict.points["regular"] == 4.0
    assert "from the other start" in verdict.reports[0].message("error norms")


def test_a_copied_run_of_dqlesson_is_refused():
    copied = textwrap.dedent("""
        run = pseudoinverse_control_run(robot, [0.0] * 7, np.array([0, 0, 7, 0]), ControlObjective.Translation,
                                        gain=10, damping=np.array(dampings, dtype=float))
        first = run.run(0)
        error_norms_singular = [first.error_norm] + [run.run(b).error_norm for b in range(1, 9)]
    """)
    namespace = dict(student_namespace())                # the student's notebook, then one more cell
    exec(compile(copied, "student", "exec"), namespace)
    single = [name for name, v in namespace.items() if hasattr(v, "error_norm")]
    assert single                                       # the student keeps a run of dqlesson's
    data = check.record(namespace, 0)
    verdict = check.judge(data, 0)
    assert verdict.points["singular"] == 0.0
    assert "dqlesson's own run" in verdict.reports[0].message("error norms") and verdict.review


def test_record_never_raises_and_stays_small():
    class Hostile:
        def __iter__(self):
            raise RuntimeError("no")

        def __array__(self, *args, **kwargs):
            raise RuntimeError("no")

    data = check.record({"error_norms_singular": Hostile(), "control_norms_singular": np.zeros((9, 10**5)),
                         "error_norms_regular": {0: "abc"}, "plot_damping_comparison": 1}, 0)
    json.dumps(data)
    assert "could not be read" in data["singular"]["error"]["problem"] or "cannot be read" in data["singular"]["error"]["problem"]
    assert "100000 samples" in data["singular"]["control"]["problem"]
    verdict = check.judge(data, 0)
    assert sum(verdict.points.values()) == 0 and "plot_damping_comparison" not in verdict.missing   # defined
    assert verdict.reports[2].rows == [("figure", FAILED, "plot_damping_comparison = 1 is no function: define it "
                                                          "with def plot_damping_comparison(error_norms, control_norms)")]


def test_missing_names_are_listed():
    verdict = check.judge(check.record({"error_norms_regular": []}, 0), 0)
    assert set(verdict.missing) == {"error_norms_singular", "control_norms_singular", "control_norms_regular",
                                    "plot_damping_comparison"}
    assert sum(verdict.points.values()) == 0


# ---------------------------------------------------------------------- the figure
@functools.lru_cache(maxsize=None)
def student_namespace():
    namespace = {}
    exec(compile(STUDENT, "student", "exec"), namespace)
    return namespace


def figure_of(plot):
    namespace = dict(student_namespace())
    namespace["plot_damping_comparison"] = plot
    return check.figure_report(check.record(namespace, 0)["plot"])


def test_figure_styles_pass_and_mistakes_are_named():
    import matplotlib.pyplot as plt

    def pyplot_style(errors, controls):
        plt.figure()
        for name, norms in ((1, errors), (2, controls)):
            plt.subplot(1, 2, name)
            for lam, values in norms.items():
                plt.semilogy(values, label=str(lam))
        plt.show()

    def swapped(errors, controls):
        fig, axes = plt.subplots(1, 2)
        for lam in errors:
            axes[0].plot(controls[lam])
            axes[1].plot(errors[lam])
        return fig

    def one_axes(errors, controls):
        for lam in errors:
            plt.plot(errors[lam])
            plt.plot(controls[lam])

    def eight(errors, controls):
        fig, axes = plt.subplots(1, 2)
        for lam in list(errors)[1:]:
            axes[0].plot(errors[lam])
            axes[1].plot(controls[lam])

    mine = plt.figure()
    mine_lines = len(mine.gca().lines)
    assert figure_of(pyplot_style).passed
    assert "swapped" in figure_of(swapped).message("figure")
    assert "1 axes with lines" in figure_of(one_axes).message("figure")
    assert "8 and 8 lines" in figure_of(eight).message("figure")
    assert "raised ZeroDivisionError" in figure_of(lambda e, c: 1 / 0).message("figure")
    assert len(mine.gca().lines) == mine_lines and plt.gcf() is mine      # the student's figure untouched
    plt.close(mine)


def test_a_check_is_bounded_in_time():
    qs, errors, controls = runs("singular")
    start = time.process_time()                                    # CPU time: a loaded machine does not count
    assert check.damping_comparison_report(errors, controls, "singular", joint_values=qs).passed
    assert time.process_time() - start < 15


def test_the_judge_stops_at_its_cpu_budget_with_a_row_that_says_so(monkeypatch):
    """A record that takes too long to judge costs its own row, never the class's time: past the budget, each
    condition left is a failed row ``check`` and no re-run is judged."""
    right = cohort.RIGHT[0]
    asked = check.HOMEWORK.questions(0)
    answered = as_the_grader_reads(check.HOMEWORK.answer_function()(cohort.namespace(right), asked))
    assert check.HOMEWORK.judge({"main": answered, "variations": []}, asked).points == check.PARTS
    monkeypatch.setattr(check, "CPU_BUDGET", -1.0)
    verdict = check.HOMEWORK.judge({"main": answered, "variations": []}, asked)
    for report in verdict.reports[:len(part3.CONDITIONS)]:
        assert report.rows == [("check", FAILED, "judging took more than -1 s of CPU: the record is too large")]
    assert verdict.points == dict(check.PARTS, **dict.fromkeys(part3.CONDITIONS, 0))


# ---------------------------------------------------------------------- the class of students (tests/students_part3.py)
from tests import students_part3 as cohort  # noqa: E402
from tests.submissions import as_the_grader_reads  # noqa: E402


def _both_ways(student):
    """The judge's verdict on the answer as the class grader reads it back (its reply envelope), and the
    notebook checks' booleans, per part."""
    names = cohort.namespace(student)
    asked = check.HOMEWORK.questions(0)
    answered = as_the_grader_reads(check.HOMEWORK.answer_function()(names, asked))
    verdict = check.HOMEWORK.judge({"main": answered, "variations": []}, asked)
    notebook = {}
    for condition in part3.CONDITIONS:
        n = check.NAMES[condition]
        notebook[condition] = check.check_damping_comparison(names.get(n["error"]), names.get(n["control"]), condition,
                                                             joint_values=names.get(n["joints"]), show_report=False)
    n = check.NAMES["singular"]
    plot = names.get(check.PLOT_NAME)
    both = check.check_damping_comparison(names.get(n["error"]), names.get(n["control"]), "singular",
                                          joint_values=names.get(n["joints"]), plot=plot if plot else "missing",
                                          show_report=False)
    notebook["figure"] = both if notebook["singular"] else None
    return verdict, notebook


def _text(report):
    return " ".join(message for _, _, message in report.rows)


def test_the_cohort_is_large_enough():
    assert len(cohort.RIGHT) >= 20 and len(cohort.MISTAKES) >= 40


@pytest.mark.parametrize("student", cohort.RIGHT, ids=lambda s: s.name)
def test_every_right_style_of_the_cohort_gets_every_point_both_ways(student):
    verdict, notebook = _both_ways(student)
    failed = {part: _text(r) for part, r in zip(check.PARTS, verdict.reports) if not r.passed}
    assert not failed and verdict.points == check.PARTS and not verdict.review
    assert all(notebook.values()), notebook


@pytest.mark.parametrize("student", cohort.MISTAKES, ids=lambda s: s.name)
def test_every_mistake_of_the_cohort_fails_its_part_with_its_cause_both_ways(student):
    verdict, notebook = _both_ways(student)
    index = list(check.PARTS).index(student.part)
    text = _text(verdict.reports[index])
    assert verdict.points[student.part] == 0.0, text
    assert all(word in text for word in student.words), text
    for condition in part3.CONDITIONS:
        assert notebook[condition] == (verdict.points[condition] > 0)
    if notebook["figure"] is not None:
        assert notebook["figure"] == (verdict.points["figure"] > 0)


# ---------------------------------------------------------------------- the grader's re-run with other given values
def _rerun(student, given):
    """The student's cells as the class grader re-runs them: the given values replaced (grading.run.with_given)."""
    import dataclasses

    from dqgrade.run import with_given
    return dataclasses.replace(student, given=with_given(student.given, given, tagged=True),
                               runs=with_given(student.runs, given), calls=with_given(student.calls, given),
                               plot=with_given(student.plot, given))


def _graded(student, secret=4):
    """The grader's verdict: the main run and the re-run of :func:`check.variations`, each through JSON."""
    asked = check.HOMEWORK.questions(secret)
    answer = check.HOMEWORK.answer_function()
    main = json.loads(json.dumps(answer(cohort.namespace(student), asked)))
    again = [json.loads(json.dumps(answer(cohort.namespace(_rerun(student, v["given"])), dict(asked, variation=v))))
             for v in check.HOMEWORK.variations(secret)]
    assert again and all(a["plot"] is None for a in again)          # a re-run records no figure
    return check.HOMEWORK.judge({"main": main, "variations": again}, asked)


def _pasted(student):
    """A calls cell that assigns ``student``'s norms as literal numbers (a pasted printout), no joint values."""
    names = cohort.namespace(student)
    lines = []
    for condition in part3.CONDITIONS:
        for kind in ("error", "control"):
            name = check.NAMES[condition][kind]
            lines.append(f"{name} = {{{', '.join(f'{lam!r}: {[float(v) for v in norms]!r}' for lam, norms in names[name].items())}}}")
        lines.append(f"{check.NAMES[condition]['joints']} = None")
    return cohort.Student("pasted norms", calls="\n".join(lines) + "\n")


def test_the_grader_s_re_run_follows_a_right_loop_and_refuses_pasted_norms():
    """The solution follows another η and start (every point, a passed row ``re-run``); the same norms
    frozen as numbers (what a pasted printout is) pass the notebook's check but not the re-run."""
    right = _graded(cohort.RIGHT[0])
    assert right.points == check.PARTS, right.reports
    for report in right.reports[:2]:
        assert report.status("re-run") == PASSED and "your runs followed them" in report.message("re-run")
    given = check.variations(4)[0]["given"]
    assert 6.5 <= given["eta"] <= 9.0 and 0.3 <= given["theta0_regular"] <= 0.45

    frozen = _graded(_pasted(cohort.RIGHT[0]))
    assert frozen.points["singular"] == frozen.points["regular"] == 0.0
    for report in frozen.reports[:2]:
        assert report.status("error norms") == PASSED                      # right numbers, in the notebook too
        assert report.status("re-run") == FAILED and "stayed the same" in report.message("re-run")


def test_a_gain_typed_as_a_number_is_named_by_the_re_run():
    typed = cohort.Student("set_gain(10)", runs=cohort.edit(cohort.RUNS, "controller.set_gain(eta)", "controller.set_gain(10)"))
    verdict = _graded(typed)
    assert verdict.points["singular"] == verdict.points["regular"] == 0.0 and verdict.points["figure"] == 2.0
    singular, regular = (report.message("re-run") for report in verdict.reports[:2])
    assert "stayed the same" in singular and "set_gain(10)" in singular       # the singular start is not varied
    assert "did not follow" in regular and "(eta, theta0_regular)" in regular


def test_the_check_cell_shows_the_student_s_own_figure_below_its_report(monkeypatch):
    """The check judges the plot on a figure of its own and closes it; with the report shown, it calls the
    student's plot once more and leaves that figure open, for the notebook to show (issue 26)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown, drawn = [], []
    monkeypatch.setattr(check, "show", shown.append)

    def plot(error_norms, control_norms):
        fig, (left, right) = plt.subplots(1, 2)
        for lam in error_norms:
            left.semilogy(error_norms[lam])
            right.semilogy(control_norms[lam])
        drawn.append(fig)
        return fig

    plt.close("all")
    _, errors, controls = runs("singular")
    passed = check.check_damping_comparison(dict(zip(DAMPINGS, errors)), dict(zip(DAMPINGS, controls)), "singular",
                                            plot=plot)
    assert passed and len(shown) == 2
    assert plt.get_fignums() == [drawn[-1].number]         # the check's figures closed, the student's left open
    plt.close("all")
    check.check_damping_comparison(dict(zip(DAMPINGS, errors)), dict(zip(DAMPINGS, controls)), "singular",
                                   plot=plot, show_report=False)
    assert plt.get_fignums() == []                          # no report shown: nothing left for the notebook
