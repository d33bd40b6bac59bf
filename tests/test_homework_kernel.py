"""The judging kernel's pieces (dqlesson.homework.series, law, exercise, fault, origin), each once,
tried on the inputs every homework gives them."""
import math

import numpy as np
import pytest

from dqlesson.homework import exercise, fault, law, series


# ---------------------------------------------------------------------- the reader
@pytest.mark.parametrize("value", [
    [[0.0, 1.0], [0.1, 1.1], [0.2, 1.2]],
    np.array([[0.0, 1.0], [0.1, 1.1], [0.2, 1.2]]),
    np.array([[0.0, 0.1, 0.2], [1.0, 1.1, 1.2]]),                              # one column per step
    [np.array([0.0, 1.0]), np.array([[0.1], [1.1]]), (0.2, 1.2)],              # rows of mixed kinds
    np.array([[0.0, 1.0], [0.1, 1.1], [0.2, 1.2]])[:, :, None],                # (N, 2, 1)
])
def test_a_history_is_read_from_any_container_and_orientation(value):
    s = series.read_rows(value, 2)
    assert s.problem is None and np.array_equal(s.rows, [[0.0, 1.0], [0.1, 1.1], [0.2, 1.2]])


def test_the_reader_keeps_the_float_type_and_sees_one_array_appended():
    q = np.zeros(2, dtype=np.float32)
    s = series.read_rows([q, q + 1, q + 2], 2)
    assert s.dtype == np.float32 and not s.aliased
    assert series.read_rows([q, q, q], 2).aliased


@pytest.mark.parametrize("value,words", [(None, "not answered yet"), ("theta", "not numbers"),
                                         (np.zeros((4, 3)), "expected (N, 2)")])
def test_what_cannot_be_read_is_said(value, words):
    assert words in series.read_rows(value, 2, name="theta_history").problem


def test_unlabelled_series_are_matched_by_value_not_position():
    expected = {f"λ = {lam}": np.exp(-np.arange(50) * (1 + lam)) for lam in (0.0, 0.1, 0.5, 1.0)}
    shuffled = [expected[name] for name in reversed(list(expected))]
    found = series.read_series(np.array(shuffled).T, count=4)           # N×4: one column per controller
    assert found.labels is None and len(found.series) == 4
    assert series.match_series(found.series, expected) == {name: 3 - k for k, name in enumerate(expected)}


def test_a_pair_that_does_not_fit_is_never_matched():
    expected = {"slow": np.linspace(1, 0.5, 20), "fast": np.linspace(1, 0.1, 20)}
    found = [expected["fast"], expected["slow"] * 1.5]                  # the second fits nothing
    fits = lambda s, r: np.allclose(s, r)
    assert series.match_series(found, expected, fits=fits) == {"fast": 0}
    assert series.match_series(found, expected) == {"fast": 0, "slow": 1}


@pytest.mark.parametrize("value,words", [(None, "not answered yet"), ("0.1, 0.2", "is the text"),
                                         ([[1.0, 2.0], [[1.0], [2.0]], np.ones((2, 2, 2))], "its entry 3"),
                                         (np.zeros((30, 50)), "holds 30 entries: one for each of the 9 controllers")])
def test_what_cannot_be_read_as_series_is_said(value, words):
    with pytest.raises(ValueError, match=words):
        series.read_series(value, count=9, each="controller", limit=20)


def test_error_vectors_are_read_as_their_norms_and_keys_as_labels():
    vectors = np.arange(60.0).reshape(20, 3)
    read = series.read_series({"lambda = 0.5": vectors}, key=lambda k: float(k.split("=")[1]), vectors=(3, 4, 8))
    assert read.labels == [0.5] and read.vectors
    assert np.allclose(read.series[0], np.linalg.norm(vectors, axis=1))


# ---------------------------------------------------------------------- the law
def _run(gain, steps=30, slip=None):
    rows = [np.array([1.0, -0.5])]
    for _ in range(steps):
        step = -gain * rows[-1]
        rows.append(rows[-1] + (slip(step) if slip else step))
    return np.array(rows)


def test_a_run_of_the_law_follows_it_and_another_gain_is_named():
    stated = 0.2
    rows = _run(stated)
    assert np.all(law.law_gaps(rows, -stated * rows[:-1]) <= 1)
    factor, residual = law.fit_factor(np.diff(_run(0.02), axis=0), -stated * _run(0.02)[:-1])
    assert math.isclose(factor, 0.1, rel_tol=1e-9) and residual < 1e-12
    named = [(1.0, None), (0.1, "η is 10 times too small")]
    assert law.name_factor(factor, named, negative="a sign is flipped") == "η is 10 times too small"
    assert law.name_factor(-1.0, named, negative="a sign is flipped") == "a sign is flipped"


def test_float32_rows_get_float32_s_rounding_as_slack():
    rows = _run(0.2).astype(np.float32).astype(float)
    steps = -0.2 * rows[:-1]
    assert np.all(law.law_gaps(rows, steps, np.float32) <= 1)
    assert not np.all(law.law_gaps(rows, steps, np.float64, rtol=1e-9) <= 1)


def test_the_catalogue_names_the_first_candidate_that_explains_the_steps():
    rows = _run(0.2, slip=lambda s: s[::-1])
    delta, at = np.diff(rows, axis=0), rows[:-1]
    fits = lambda steps: bool(np.all(law.law_gaps(rows, steps, delta=delta) <= 1))
    called = []
    catalogue = [law.Candidate("sign", 0.2 * at, "the sign is flipped"),
                 law.Candidate("swapped", -0.2 * at[:, ::-1], "the joints are swapped"),
                 law.Candidate("later", lambda: called.append(1), "never reached")]
    found = law.diagnose(delta, catalogue, fits)
    assert (found.name, found.message, found.factor) == ("swapped", "the joints are swapped", 1.0)
    assert not called                                   # a later candidate's steps are never computed


def test_a_scaled_candidate_names_its_factor_and_may_refuse_it():
    rows = _run(0.02)
    delta, law_steps = np.diff(rows, axis=0), -0.2 * rows[:-1]
    fits = lambda steps: bool(np.all(law.law_gaps(rows, steps, delta=delta) <= 1))
    gain = law.Candidate("gain", law_steps, lambda c: f"gain × {c:.2g}", scaled=True)
    assert law.diagnose(delta, [gain], fits).message == "gain × 0.1"
    assert law.diagnose(delta, [law.Candidate("gain", -law_steps, lambda c: None if c < 0 else "x", scaled=True)],
                        fits) is None
    assert law.diagnose(delta, [law.Candidate("gain", law_steps, "unscaled")], fits) is None


def test_a_candidate_of_several_bases_fits_each_coefficient_and_skips_what_is_not_judged():
    """Part 1's form: Δθ_k = −g (θ_k − θ') with g and g θ' fitted; NaN rows of a basis are left out of the fit."""
    rows = _run(0.2)
    delta, at = np.diff(rows, axis=0), rows[:-1]
    aimed = delta + 0.2 * np.array([0.3, -0.1])               # the loop aims at θ' = (0.3, −0.1) instead of 0
    bases = [-at, np.tile([1.0, 0.0], (len(at), 1)), np.tile([0.0, 1.0], (len(at), 1))]
    fits = lambda steps: bool(np.allclose(steps[np.isfinite(steps[:, 0])], aimed[np.isfinite(steps[:, 0])]))
    found = law.diagnose(aimed, [law.Candidate("target", bases, lambda c: f"aims at {c[1] / c[0]:.2f}, {c[2] / c[0]:.2f}",
                                               scaled=True)], fits)
    assert found.message == "aims at 0.30, -0.10" and np.allclose(found.factor, [0.2, 0.06, -0.02])
    partial = [np.where(np.arange(len(at))[:, None] < 3, b, np.nan) for b in bases]     # only the first 3 steps judged
    assert law.diagnose(aimed, [law.Candidate("target", partial, "aims elsewhere", scaled=True)], fits).message \
        == "aims elsewhere"


def test_a_candidate_that_cannot_say_is_skipped():
    def infeasible():
        raise ValueError("no solution")
    rows = _run(0.2)
    delta = np.diff(rows, axis=0)
    fits = lambda steps: bool(np.all(law.law_gaps(rows, steps, delta=delta) <= 1))
    catalogue = [law.Candidate("qp", infeasible, "never"), law.Candidate("law", -0.2 * rows[:-1], "the law")]
    assert law.diagnose(delta, catalogue, fits, errors=(ValueError,)).name == "law"
    with pytest.raises(ValueError):
        law.diagnose(delta, catalogue, fits)


def test_rows_that_never_change_are_one_array_or_no_update():
    q = np.array([1.0, 2.0])
    at_start = lambda row: np.allclose(row, q)
    assert law.unchanging([q, q, q], at_start) == "not integrated"
    assert law.unchanging([q, q, q], at_start, aliased=True) == "aliased"
    assert law.unchanging([q + 1, q + 1], at_start) == "aliased"        # all the last q, not the start
    assert law.unchanging([q, q + 1, q + 1], at_start, aliased=True) == "aliased"     # [q.copy()], then q itself
    assert law.unchanging([q, q + 1, q + 2], at_start, aliased=True) is None
    assert law.unchanging([q, q + 0.1, q + 0.1], at_start) is None      # a repeated row is no frozen run
    assert law.unchanging([q], at_start) is None


# ---------------------------------------------------------------------- the exercise checker
@pytest.mark.parametrize("value,expected,options,ok,words", [
    (0.0911, 0.0911, {}, True, "right"),
    (0.09, 0.0911, {}, False, "give more digits"),
    (0.5 + 2 * math.pi, 0.5, {"angle": True}, True, "right"),
    (math.degrees(0.5), 0.5, {"angle": True}, False, "in degrees"),
    (0.6, 0.006, {"percent": True}, False, "as a percent"),
    (3.0, 0.5, {}, False, None),
])
def test_one_rule_for_every_exercise(value, expected, options, ok, words):
    passed, message = exercise.judge_value(value, expected, **options)
    assert passed == ok and (message is None if words is None else words in message)


def test_none_is_not_answered_yet():
    report = exercise.checkpoint_report("x", "a number", None, lambda v: exercise.judge_value(v, 1.0))
    assert not report.answered and not report.passed and "not answered yet" in str(report)


# ---------------------------------------------------------------------- calls and faults
def test_a_call_is_limited_in_cpu_time_not_wall_time(monkeypatch):
    import time
    monkeypatch.setattr(fault, "CALL_CPU_LIMIT", 0.2)
    assert fault.call(time.sleep, 0.4) == (True, None)              # waits: no CPU spent

    def spins():
        while True:
            pass

    ok, text = fault.call(spins)
    assert not ok and text.startswith("took more than 0.2 s of CPU") and "endless" not in text


def test_the_check_s_own_fault_has_one_wording():
    from dqlesson.homework.report import CheckReport
    report = CheckReport("Checking")
    with fault.fault_row(report):
        raise KeyError("x")
    assert report.status("check") == "failed" and "the check itself failed (KeyError" in report.message("check")


def _boom(*args):
    raise RuntimeError("a bug of the judge")


def test_every_homework_s_check_cell_shows_the_check_s_fault_in_the_one_wording(monkeypatch):
    """Parts 2 and 3's check cells go through Homework.reports: a bug of the judge is one row
    ``check`` in fault_text's wording, and the check returns False (never raises at the student)."""
    import dataclasses

    from dqlesson.homework import part2, part3
    for module in (part2, part3):
        monkeypatch.setattr(module, "HOMEWORK", dataclasses.replace(module.HOMEWORK, judge=_boom))
        found, = module.HOMEWORK.reports({}, [0], title="Checking")
        assert found.status("check") == "failed"
        assert found.message("check") == fault.fault_text(RuntimeError("a bug of the judge"))
    assert part2.check_n_dof_planar_robot_dh(object, show_report=False) is False
    assert part2.check_control("translation", [[0.0] * 7] * 3, show_report=False) is False
    assert part3.check_damping_comparison([[1.0] * 101] * 9, [[1.0] * 101] * 9, "regular", show_report=False) is False


def test_a_fault_the_student_s_kernel_recorded_reads_as_one_the_grader_met():
    assert fault.fault_text("KeyError: 'q'") == fault.fault_text(KeyError("q"))
    assert "tell your instructor" in fault.fault_text("KeyError: 'q'")


def test_a_check_that_needs_a_withheld_module_notes_it_and_any_other_fault_is_one():
    missing = "dqlesson.homework.references"

    def needs_it():
        raise ImportError(f"No module named '{missing}'")

    noted = fault.judged("Checking", needs_it, withheld=(missing,), note="the grader judges it outside")
    assert noted.status("check") == "note" and noted.message("check") == "the grader judges it outside"
    assert fault.judged("Checking", needs_it).status("check") == "failed"
    other = fault.judged("Checking", lambda: __import__("no_such_module"), withheld=(missing,), note="x")
    assert other.status("check") == "failed" and "no_such_module" in other.message("check")


# ---------------------------------------------------------------------- the re-runs with other given values
def test_a_re_run_row_per_variation_for_the_passed_reports_only():
    from dqlesson.homework.report import CheckReport
    from dqlesson.homework.spec import rerun_rows
    passed, failed = CheckReport("a"), CheckReport("b")
    passed.add("law", "passed", "ok")
    failed.add("law", "failed", "no")
    answers = {"main": {"a": 1}, "variations": [{"a": 2}, {}, {"a": 1}]}
    seen = []

    def rerun(key, variation, again):
        seen.append((key, variation["v"]))
        unanswered = CheckReport("again")
        unanswered.add_first(("law",), "not tested", "not answered yet", "")
        problem = None if again.get(key) == 2 else unanswered.problem
        return problem, again.get(key) == answers["main"][key]

    words = lambda key, variation: (f"followed {variation['v']}", "stayed", f"differs from {variation['v']}")
    rerun_rows([(passed, "a"), (failed, "b")], answers, [{"v": 1}, {"v": 2}, {"v": 3}], rerun, words)
    assert seen == [("a", 1), ("a", 2)]         # a failed report is not re-run: once a re-run fails, none more
    assert [(s, m) for p, s, m in passed.rows[1:]] == [("passed", "followed 1"),
                                                       ("failed", "differs from 2 — not answered yet")]
    assert len(failed.rows) == 1
    stayed = CheckReport("c")
    stayed.add("law", "passed", "ok")
    rerun_rows([(stayed, "a")], {"main": {"a": 1}, "variations": [{"a": 1}]}, [{"v": 1}], rerun, words)
    assert stayed.rows[-1][1:] == ("failed", "stayed")


def no_answers(namespace, questions):
    """A homework's kernel side that records nothing."""
    return {}


def test_a_fault_of_the_check_holds_the_row_for_review():
    """A part the check could not judge is never silently lost: the fault is a review reason, so the grader
    holds the row's points until the instructor has looked (and the student's page says to tell them)."""
    from dqlesson.homework.report import CheckReport
    from dqlesson.homework.spec import Homework, Verdict

    def judge(answers, asked):
        report = CheckReport("Checking the run")
        report.add("start", "passed", "q(0) is the start")
        with fault.fault_row(report):
            raise KeyError("q")
        return Verdict({"run": 0}, [report], [], ["copied from dqlesson"])

    homework = Homework(key="k", notebook="k.ipynb", parts={"run": 1}, questions=lambda secret: {},
                        answer=f"{__name__}:no_answers", judge=judge)
    verdict = homework.verdict({"main": {}, "variations": []}, {})
    assert verdict.review == ["copied from dqlesson", "Checking the run: the check itself failed (KeyError: 'q'); "
                                                      "your answer may be right — tell your instructor"]
    assert homework.check({}, questions={}).review == verdict.review          # the notebook's way alike
