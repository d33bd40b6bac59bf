"""Part 1 of the homework check, tried as a class of students would: many right styles, all
accepted; many usual mistakes, each rejected in the method that has it and, where one known
mistake explains it, named.

The numbers the messages quote are derived from the check's own inputs
(``robot_class.LENGTH_PAIRS``, ``robot_class.CONFIGURATIONS``).
"""
import functools
import time

import matplotlib.pyplot as plt
import numpy as np
import pytest

from dqlesson import DQ, i_, translation, vec3
from dqlesson.homework import fault, part1, two_dof_planar_robot_report
from dqlesson.homework.part1 import answers as kernel_answers, robot_class
from dqlesson.planar import PlanarRobot
from dqlesson.planar import TwoDofPlanarRobot as Reference

from .students import *  # noqa: F401,F403 - the students (right styles, usual mistakes) and their inputs


def parts(report):
    """``{part: (status, message)}`` of a report."""
    return {part: (status, message) for part, status, message in report.rows}


@functools.lru_cache(maxsize=None)
def rows(cls):
    report = two_dof_planar_robot_report(cls)
    return report, parts(report)


@pytest.mark.parametrize("cls", RIGHT, ids=lambda c: c.__name__)
def test_every_right_style_passes(cls):
    """27 styles here, and two more below (drawing into the student's own axes; an instance)."""
    report, r = rows(cls)
    assert report.passed, str(report)
    assert [p for p, _, _ in report.rows] == ["constructor", "fkm", "translation_jacobian", "plot"]
    assert plt.get_fignums() == []          # the check closes the figures it made


def test_lengths_kept_under_other_names_are_read_from_the_fkm():
    _, r = rows(OddNames)
    assert r["constructor"][0] == "passed" and "as your fkm tells" in r["constructor"][1]


def test_an_instance_is_accepted_for_the_class():
    report = two_dof_planar_robot_report(Student(3.0, 4.0))
    assert report.passed and report.title == "Checking Student", str(report)


def test_plot_leaves_the_students_open_figure_alone():
    fig, ax = plt.subplots()
    ax.plot([5, 6], [7, 8], label="mine")
    ax.set_xlim(4, 9)
    try:
        report = two_dof_planar_robot_report(Student)
        assert report.passed, str(report)
        assert plt.get_fignums() == [fig.number] and plt.gcf() is fig      # still open, still current
        assert [line.get_label() for line in ax.get_lines()] == ["mine"]  # the test robot was not drawn in it
        assert ax.get_xlim() == (4, 9)
    finally:
        plt.close(fig)


def test_plot_into_the_students_own_axes_is_found_and_taken_out_again():
    fig, ax = plt.subplots()

    class IntoMyAxes(Student):
        def plot(self, theta):
            elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
            ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]])
            ax.set_xlim(-3, 3)
            ax.set_ylim(-3, 3)

    try:
        report = two_dof_planar_robot_report(IntoMyAxes)
        assert report.passed, str(report)
        assert ax.get_lines() == [] and plt.get_fignums() == [fig.number]
    finally:
        plt.close(fig)




@pytest.mark.parametrize("cls,part,words", MISTAKES, ids=[m[0].__name__ for m in MISTAKES])
def test_each_usual_mistake_is_named_in_its_method(cls, part, words):
    report, r = rows(cls)
    assert not report.passed
    status, message = r[part]
    assert status == "failed", str(report)
    for word in words:
        assert word in message, message
    failed = [p for p, (s, _) in r.items() if s == "failed"]
    assert failed == [part] + ALSO.get(cls, []), str(report)
    if r["fkm"][0] == "failed" and part != "plot":
        assert r["plot"][0] in ("passed", "not tested"), str(report)


def test_a_plot_drawn_with_a_wrong_fkm_waits_for_fkm():
    _, r = rows(SwappedInFkm)
    assert r["plot"] == ("not tested", r["plot"][1]) and "where your fkm puts it: fix fkm first" in r["plot"][1]


def test_numbers_that_print_alike_get_their_difference():
    _, r = rows(CoarseDifferences)
    message = r["translation_jacobian"][1]
    assert " gave J[" in message and "nearly right" in message and "h = 1e-6 rad" in message

    class Offset(Student):                 # 3 µm off in x: prints as the right number, fails the 1e-6 tolerance
        def fkm(self, theta):
            return super().fkm(theta) + 3e-6 * i_

    _, r = rows(Offset)
    assert "(they differ by 3.00e-06 in x)" in r["fkm"][1] and "nearly right" in r["fkm"][1]


def test_fkm_message_shows_what_came_back_and_what_was_expected():
    _, r = rows(SwappedInFkm)
    expected = Reference(L1, L2).fkm(list(THETA))
    got = translation(rot(THETA[0]) * link(L2) * rot(THETA[1]) * link(L1))
    message = r["fkm"][1]
    def written(t):
        return "(" + ", ".join(f"{v:.6g}" if abs(v) > 1e-12 else "0" for v in vec3(t)) + ")"

    assert f"gave {written(got)}, expected {written(expected)}" in message


def test_dqlesson_own_class_is_refused_kindly():
    for given in (Reference, Reference(1, 1), PlanarRobot):
        report = two_dof_planar_robot_report(given)
        r = parts(report)
        assert not report.passed
        assert r["constructor"][0] == "failed" and "dqlesson's own class (from dqlesson.planar)" in r["constructor"][1]
        assert "define class" in r["constructor"][1]
        assert all(r[p] == ("not tested", "needs your own class") for p in ("fkm", "translation_jacobian", "plot"))


def test_unfilled_skeleton_says_what_is_missing():
    report, r = rows(Skeleton)
    assert not report.passed
    assert r["constructor"][0] == "failed" and f"keeps no attribute equal to l1 = {L1:g}" in r["constructor"][1]
    for part in ("fkm", "translation_jacobian", "plot"):    # the skeleton's methods: not answered yet, not wrong
        assert r[part][0] == "not tested"
        assert f"raised NotImplementedError: {part} is not written yet" in r[part][1]


def test_broken_constructor_leaves_the_methods_untested():
    class NoArgs(Student):
        def __init__(self):
            pass

    report, r = rows(NoArgs)
    assert r["constructor"][0] == "failed" and f"NoArgs({L1:g}, {L2:g}) raised TypeError" in r["constructor"][1]
    assert all(r[p][0] == "not tested" for p in ("fkm", "translation_jacobian", "plot"))


def test_a_wrong_stored_length_is_named():
    class Rounded(Student):
        def __init__(self, l1, l2):
            super().__init__(round(l1 + 0.2, 1), l2)

    _, r = rows(Rounded)
    assert r["constructor"][0] == "failed" and f"expected {L1:g}, {L2:g}" in r["constructor"][1]


TWO_NUMBERS = [1.0, 2.0]            # an xy pair where xyz is asked
NOT_PURE = DQ([1, 2, 3, 4])          # a quaternion with a real part: no translation, no unit pose


@pytest.mark.parametrize("result,words", [
    (None, "returned None"), ("abc", "expected a pure quaternion (DQ) or 3 numbers"),
    (TWO_NUMBERS, f"returned {len(TWO_NUMBERS)} number(s)"), (NOT_PURE, "which is no translation"),
    ([np.nan, 0, 0], "not finite"),
])
def test_wrong_types_from_fkm_are_described(result, words):
    cls = type("Odd", (Student,), {"fkm": lambda self, theta: result})
    _, r = rows(cls)
    assert r["fkm"][0] == "failed" and words in r["fkm"][1], r["fkm"][1]


JACOBIAN_SHAPE = (3, 2)              # rows x, y, z; one column per joint


@pytest.mark.parametrize("shape,words", [
    (JACOBIAN_SHAPE[::-1], "transposed?"), ((2, JACOBIAN_SHAPE[1]), "keep the z row"),
    (JACOBIAN_SHAPE[:1], f"shape {JACOBIAN_SHAPE[:1]}"),
])
def test_wrong_jacobian_shapes_are_described(shape, words):
    cls = type("Odd", (Student,), {"translation_jacobian": lambda self, theta: np.ones(shape)})
    _, r = rows(cls)
    assert r["translation_jacobian"][0] == "failed" and words in r["translation_jacobian"][1]


def test_an_endless_method_is_stopped_and_the_others_judged(monkeypatch):
    class Endless(Student):
        def fkm(self, theta):
            while True:
                pass

    short = 0.2
    monkeypatch.setattr(fault, "CALL_CPU_LIMIT", short)
    r = parts(two_dof_planar_robot_report(Endless))
    assert r["fkm"][0] == "failed" and f"took more than {short:g} s of CPU" in r["fkm"][1]
    assert "endless" not in r["fkm"][1]
    assert r["translation_jacobian"][0] == "passed"


def test_a_slow_class_runs_out_of_the_checks_time_not_forever(monkeypatch):
    class Slow(Student):
        def fkm(self, theta):
            import time
            end = time.process_time() + 0.1           # CPU time: only that counts
            while time.process_time() < end:
                pass
            return super().fkm(theta)

    # five calls' worth, and large beside CPU the process may spend elsewhere meanwhile (e.g. numpy's BLAS
    # threads count in process_time too): 0.1 s once failed under two busy loops with xdist. The check's own
    # first use (the reference robot's kinematics, built and cached once per process) is made before the budget:
    # in a fresh worker under the stand-in CPU it alone could take the 0.5 s
    two_dof_planar_robot_report(Student)
    monkeypatch.setattr(kernel_answers, "ANSWER_CPU", 0.5)
    r = parts(two_dof_planar_robot_report(Slow))
    assert r["fkm"][0] == "failed" and "the check's CPU time for all calls ran out" in r["fkm"][1]


def test_a_budget_spent_between_two_calls_is_said_not_never_asked():
    """The budget can end between two calls (the last one returned just in time): the next call is then not made,
    and the record says so. Before, that call was left out of the record and read 'never asked' (the flaky
    failure of the test above under load, deterministic here)."""
    from dqlesson.homework import fault

    class SpendsTheRest(Student):
        def fkm(self, theta):
            fault._deadline[0] = time.process_time()     # the check's budget ends as this call returns
            return super().fkm(theta)

    r = parts(two_dof_planar_robot_report(SpendsTheRest))
    assert r["fkm"][0] == "failed" and "the check's CPU time for all calls ran out" in r["fkm"][1], r["fkm"]
    assert "never asked" not in r["fkm"][1]


def test_a_check_never_raises_even_on_hostile_answers():
    class Hostile:
        def __array__(self, *args, **kwargs):
            raise RuntimeError("no arrays here")

        def __repr__(self):
            raise RuntimeError("no repr either")

    class Weird(Student):
        def fkm(self, theta):
            return Hostile()

        def translation_jacobian(self, theta):
            return Hostile()

        @property
        def plot(self):
            raise RuntimeError("a property that fails")

    report, r = rows(Weird)
    assert [r[p][0] for p in ("fkm", "translation_jacobian", "plot")] == ["failed"] * 3, str(report)
    assert "not numbers" in r["fkm"][1] and "has no method plot" in r["plot"][1]


# ---------------------------------------------------------------------- messages a student can act on
#: About 200 characters: a row says what is wrong and what to do, in one reading.
MESSAGE_LENGTH = 200


@pytest.mark.parametrize("cls", [m[0] for m in MISTAKES], ids=[m[0].__name__ for m in MISTAKES])
def test_every_failing_row_is_short(cls):
    report, _ = rows(cls)
    for part, status, message in report.rows:
        if status != "passed":
            assert len(message) <= MESSAGE_LENGTH, (part, len(message), message)


def test_float32_lengths_are_as_exact_as_fkm():
    _, r = rows(Float32Lengths)
    assert r["constructor"][0] == "passed", r["constructor"]


# ---------------------------------------------------------------------- a function or an instance for the class
def test_a_factory_that_returns_nothing_is_told_so():
    def build(l1, l2):
        Student(l1, l2)                      # the return forgotten

    report, r = rows(build)
    assert report.title == "Checking build"
    assert r["constructor"] == ("failed", "build(1, 0.5) returned None: return the robot it builds")
    assert "check" not in r


def test_an_instance_of_an_unbuildable_type_is_told_what_to_pass():
    robot = make_robot(1.0, 1.0)             # a SimpleNamespace: SimpleNamespace(l1, l2) builds no robot
    report = two_dof_planar_robot_report(robot)
    r = parts(report)
    message = r["constructor"][1]
    assert r["constructor"][0] == "failed" and "check" not in r, str(report)
    assert message.startswith("your robot is a SimpleNamespace and SimpleNamespace(1, 0.5) raised TypeError")
    assert "pass the class (or the function) that builds your robot" in message
    assert all(r[p][0] == "not tested" for p in ("fkm", "translation_jacobian", "plot"))


def test_lengths_named_otherwise_with_a_wrong_fkm_blame_the_fkm():
    class A1A2Swapped(A1A2):
        def fkm(self, theta):
            return ClosedForm(self.a2, self.a1).fkm(theta)

    _, r = rows(A1A2Swapped)
    assert r["fkm"][0] == "failed" and "l1 and l2 are swapped" in r["fkm"][1]
    assert r["constructor"] == ("passed", "A1A2Swapped(l1, l2) keeps the lengths (as its attributes) for 3 pairs (l1, l2)")


def test_lengths_nowhere_to_be_seen_fail_the_constructor_once_fkm_fails():
    class Forgets(Student):
        def __init__(self, l1, l2):
            self.sizes = "l1, l2"

        def fkm(self, theta):
            return DQ([1.0, 0.0, 0.0])

    _, r = rows(Forgets)
    assert r["constructor"] == ("failed", "Forgets(1, 0.5) keeps no attribute equal to l1 = 1: store the lengths, "
                                          "e.g. self.l1 = l1")


def test_closing_all_figures_inside_plot_leaves_the_students_figures_open():
    fig, ax = plt.subplots()
    ax.plot([5, 6], [7, 8])
    try:
        report = two_dof_planar_robot_report(ClosesAllFirst)
        assert report.passed, str(report)
        assert plt.get_fignums() == [fig.number] and len(ax.get_lines()) == 1
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------- fresh joint values for a grader
class Spy(Student):
    """Right, and notes every joint value its fkm is asked at."""

    asked = []

    def fkm(self, theta):
        Spy.asked.append(tuple(float(v) for v in theta))
        return super().fkm(theta)


def asked_with(seed):
    Spy.asked = []
    report = two_dof_planar_robot_report(Spy, seed=seed)
    assert report.passed, str(report)
    return sorted(set(Spy.asked)), str(report)


def test_a_seed_draws_fresh_joint_values_and_keeps_the_fixed_postures():
    fixed, _ = asked_with(None)
    assert set(fixed) == set(robot_class.CONFIGURATIONS)
    one, text_one = asked_with(11)
    again, text_again = asked_with(11)
    other, _ = asked_with(12)
    assert one == again and text_one == text_again            # a function of the seed (and the answers)
    assert one != other and one != fixed
    assert set(robot_class.FIXED_CONFIGURATIONS) <= set(one) & set(other)
    assert robot_class.inputs(11).configurations == robot_class.inputs(11).configurations


def test_a_seeded_check_still_names_the_mistake():
    report = two_dof_planar_robot_report(SwappedInFkm, seed=3)
    assert "l1 and l2 are swapped" in parts(report)["fkm"][1]


@pytest.mark.parametrize("seed", [-1, 1.5, "7", True])
def test_a_bad_seed_is_the_callers_error(seed):
    with pytest.raises(ValueError, match=r"seed must be None \(the fixed inputs\) or an integer >= 0, got"):
        two_dof_planar_robot_report(Student, seed=seed)


def test_the_target_posture_reaches_the_homeworks_target():
    from dqlesson.lessons import part1 as lesson

    reached = Reference(*lesson.HOMEWORK_LENGTHS).fkm(list(robot_class.TARGET_POSTURE)).vec3()
    assert np.allclose(reached, lesson.HOMEWORK_TD, atol=1e-12)


# ---------------------------------------------------------------------- judged from recorded answers
def recorded(cls, seed):
    """Everything the check asks, answered by ``cls`` and kept as plain numbers, as a grader records them."""
    from dqlesson.homework.figures import watch_drawing

    asked = robot_class.inputs(seed)
    answers = {}
    for lengths in asked.lengths:
        robot = cls(*lengths)
        plots = {}
        for plot_lengths, theta in asked.plots:
            if plot_lengths == lengths:
                with watch_drawing() as watch:
                    drawn = watch.drawing(robot.plot(np.array(theta)))
                plots[theta] = ([p.tolist() for p in drawn.paths], [m.tolist() for m in drawn.marks], drawn.views[0])
        answers[lengths] = dict(l1=float(robot.l1), l2=float(robot.l2), plot=plots,
                                fkm={th: xyz(robot.fkm(np.array(th))).tolist() for th in asked.configurations},
                                J={th: np.asarray(robot.translation_jacobian(np.array(th)), dtype=float).tolist()
                                   for th in asked.configurations})
    return answers


def replay_of(name, answers):
    """A class that answers only from the record (a question not in it raises KeyError)."""
    def __init__(self, l1, l2):
        self.record = answers[l1, l2]
        self.l1, self.l2 = self.record["l1"], self.record["l2"]

    def plot(self, theta):
        paths, marks, (xlim, ylim) = self.record["plot"][tuple(theta)]
        for path in paths:
            plt.plot(*np.transpose(path), "-")
        for mark in marks:
            plt.plot(*np.transpose(mark), "o")
        plt.xlim(xlim)
        plt.ylim(ylim)

    return type(name, (), {"__init__": __init__, "plot": plot,
                           "fkm": lambda self, theta: self.record["fkm"][tuple(theta)],
                           "translation_jacobian": lambda self, theta: self.record["J"][tuple(theta)]})


@pytest.mark.parametrize("cls", [Student, SwappedInFkm, NoLimits, SignSlip], ids=lambda c: c.__name__)
def test_the_report_is_a_function_of_the_seed_and_the_answers(cls):
    seed = 5
    live = two_dof_planar_robot_report(cls, seed=seed)
    replayed = two_dof_planar_robot_report(replay_of(cls.__name__, recorded(cls, seed)), seed=seed)
    assert str(replayed) == str(live)


def test_a_dq_robotics_fkm_is_judged_as_the_controller_runs_it(user_robot):
    """One reader of a translation: what the class check accepts, the controller runs; what it refuses, too."""
    import dqrobotics

    from dqlesson.lessons import part1 as lesson
    from dqlesson.control import RobotMethodError, closed_loop_position_control

    cls = type(user_robot)
    _, r = rows(cls)
    assert r["fkm"][0] == "passed", r["fkm"]
    run = closed_loop_position_control(cls(*lesson.HOMEWORK_LENGTHS), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD)
    assert run.converged

    class PoseFkm(cls):
        """fkm returns a pose (DQ Robotics' fkm), not the translation: no pure quaternion."""

        def fkm(self, theta):
            return dqrobotics.DQ([1.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0])

    _, r = rows(PoseFkm)
    assert r["fkm"][0] == "failed" and "not the translation" in r["fkm"][1], r["fkm"]
    with pytest.raises(RobotMethodError, match="expected a pure quaternion"):
        closed_loop_position_control(PoseFkm(*lesson.HOMEWORK_LENGTHS), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD)


def test_calls_after_a_method_ran_out_of_time_say_so_not_never_asked():
    """Once a method ran out of the check's CPU time it is not asked again, and each later call of it is
    recorded with that same answer: the judge then says the time ran out whichever call it checks first,
    never "gave no answer in its kernel (it stopped, or was never asked)" (which it said now and then
    under load, when the first call it checked was one of the skipped ones)."""
    from dqlesson.homework.fault import time_budget

    class Slow(Student):
        def fkm(self, theta):
            import time
            end = time.process_time() + 0.2
            while time.process_time() < end:
                pass
            return super().fkm(theta)

    asker = kernel_answers._Asker(Slow)
    with time_budget(0.05):
        for theta in ([0.1, 0.2], [0.3, 0.4], [0.5, 0.6]):
            asker.ask((1.0, 0.5), "fkm", theta)
    import json

    answers = [answer for key, answer in asker.calls.items() if json.loads(key)[:3] == ["call", 0, "fkm"]]
    assert len(answers) == 3 and all(a["kind"] == "error" and a["type"] == "TooSlow" for a in answers)
    assert all("the check's CPU time for all calls ran out" in a["text"] for a in answers)
