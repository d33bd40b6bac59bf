"""The Part 2 homework check (dqlesson.homework.part2), tried as a class of students would.

Every student is code: a class whose kinematics builds a robot (with dqlesson's or DQ Robotics'
DQ_SerialManipulatorDH), and control loops run with a controller (dqlesson's, DQ Robotics', or
the law written out with numpy's pinv). Right styles must pass; each usual mistake must fail
with its cause named. The task's numbers come from dqlesson.lessons.part2; the expected final
errors are the lesson facts' re-run values (0.035 / 0.015 / 0.017), reproduced here with the
DQ Robotics wheel.
"""
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

dqrobotics = pytest.importorskip("dqrobotics")
from dqrobotics.robot_control import ControlObjective as WheelObjective  # noqa: E402
from dqrobotics.robot_control import DQ_PseudoinverseController as WheelController  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH  # noqa: E402
from dqrobotics.robot_modeling import DQ_SerialManipulatorMDH as WheelMDH  # noqa: E402

from dqlesson import robotics  # noqa: E402
from dqlesson.homework import part2  # noqa: E402
from dqlesson.homework.fault import CALL_CPU_LIMIT  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
N = 7
ETA, TAU, T = 5.0, 0.01, 1.0


def record(namespace, seed=0):
    """The kernel's answers to the questions of ``seed`` (the notebook's draw is 0)."""
    return part2.answer(namespace, part2.questions(seed))


def table(n, *, theta=0.0, d=0.0, a=1.0, alpha=0.0, kind=0.0):
    return np.array([[theta] * n, [d] * n, [a] * n, [alpha] * n, [kind] * n], dtype=float)


# ---------------------------------------------------------------------- classes students write
class StaticWheel:
    @staticmethod
    def kinematics(n):
        dh = np.zeros((5, n))
        dh[2, :] = 1
        return WheelDH(dh)


class ClassMethodRows:
    @classmethod
    def kinematics(cls, n):
        rows = [[0] * n, [0] * n, [1] * n, [0] * n, [0] * n]      # a list of lists, ints
        return robotics.DQ_SerialManipulatorDH(rows)


class InstanceJointRows:
    """One row per joint, transposed into the library's layout (right)."""

    def __init__(self):
        self.length = 1.0

    def kinematics(self, n):
        joints = np.array([[0.0, 0.0, self.length, 0.0, 0.0] for _ in range(n)])
        return robotics.DQ_SerialManipulatorDH(joints.T)


class NeedsN:
    def __init__(self, n):
        self.n = n

    def kinematics(self, n):
        return WheelDH(np.vstack([np.zeros(n), np.zeros(n), np.ones(n), np.zeros(n), np.zeros(n)]))


def wrong_class(**entries):
    class Wrong:
        @staticmethod
        def kinematics(n):
            return WheelDH(table(n, **entries))
    return Wrong


class Transposed:
    @staticmethod
    def kinematics(n):
        return WheelDH(table(n).T)


class NoType:
    @staticmethod
    def kinematics(n):
        return WheelDH(table(n)[:4])


class IgnoresN:
    @staticmethod
    def kinematics(n):
        return WheelDH(table(7))


class Modified:
    @staticmethod
    def kinematics(n):
        return WheelMDH(table(n))


class LengthsOneToN:
    @staticmethod
    def kinematics(n):
        dh = table(n)
        dh[2] = np.arange(1, n + 1)
        return WheelDH(dh)


class ReturnsNone:
    @staticmethod
    def kinematics(n):
        return None


class Raises:
    @staticmethod
    def kinematics(n):
        return {}["dh"]


class Hangs:
    @staticmethod
    def kinematics(n):
        while True:
            pass


RIGHT_CLASSES = [StaticWheel, ClassMethodRows, InstanceJointRows, InstanceJointRows(), NeedsN]
WRONG_CLASSES = [
    ("a and α swapped", wrong_class(a=0.0, alpha=1.0), ["a and α swapped"]),
    ("lengths in d", wrong_class(d=1.0, a=0.0), ["d row"]),
    ("links of 2 m", wrong_class(a=2.0), ["links of 2 m"]),
    ("θ row π/8", wrong_class(theta=math.pi / 8), ["θ row holds π/8"]),
    ("prismatic", wrong_class(kind=1.0), ["prismatic"]),
    ("transposed", Transposed, ["transposed"]),
    ("type row missing", NoType, ["5 × n", "row missing"]),
    ("n ignored", IgnoresN, ["7 joints", "use n"]),
    ("modified DH", Modified, ["modified DH"]),
    ("lengths 1..n", LengthsOneToN, ["1, 2, …, n"]),
    ("returns None", ReturnsNone, ["returned None", "no fkm"]),
    ("raises", Raises, ["raised KeyError"]),
]


@pytest.mark.parametrize("cls", RIGHT_CLASSES, ids=lambda c: getattr(c, "__name__", type(c).__name__ + "()"))
def test_every_right_class_style_passes(cls):
    report = part2.robot_report(record({"NDofPlanarRobotDH": cls}, 3)["robot"], 3)
    assert report.passed, str(report)


@pytest.mark.parametrize("name, cls, words", WRONG_CLASSES, ids=[w[0] for w in WRONG_CLASSES])
def test_each_class_mistake_is_named(name, cls, words):
    report = part2.robot_report(record({"NDofPlanarRobotDH": cls}, 3)["robot"], 3)
    assert not report.passed
    text = str(report)
    for word in words:
        assert word in text, text


def test_a_hanging_kinematics_is_stopped_once():
    start = time.process_time()
    report = part2.robot_report(record({"NDofPlanarRobotDH": Hangs}, 0)["robot"], 0)
    assert "s of CPU" in str(report) and "endless loop" not in str(report)
    assert time.process_time() - start < 3 * CALL_CPU_LIMIT     # one call's CPU limit, not one per question


def test_dqlessons_own_robot_is_refused():
    report = part2.robot_report(record({"NDofPlanarRobotDH": robotics.DQ_SerialManipulatorDH}, 0)["robot"])
    assert not report.passed and "dqlesson's own" in str(report)


def test_the_class_is_asked_fresh_joint_values_per_seed():
    assert part2.inputs(1) != part2.inputs(2)
    assert part2.inputs(None) == part2.inputs(0)


# ---------------------------------------------------------------------- loops students write
TD = 5 * dqrobotics.i_ + 2 * dqrobotics.j_
RD = math.cos(-math.pi / 8) + dqrobotics.k_ * math.sin(-math.pi / 8)
XD = RD + 0.5 * dqrobotics.E_ * TD * RD
WHEEL = {"translation": (WheelObjective.Translation, dqrobotics.vec4(TD)),
         "rotation": (WheelObjective.Rotation, dqrobotics.vec4(RD)),
         "pose": (WheelObjective.Pose, dqrobotics.vec8(XD))}


def wheel_loop(objective, reference=None, *, eta=ETA, tau=TAU, times=None, update=lambda q, u, tau: q + tau * u,
               q0=math.pi / 8, append_final=False):
    """The homework's loop with DQ Robotics' controller (the way the lesson writes it)."""
    kind, ref = WHEEL[objective] if reference is None else reference
    controller = WheelController(StaticWheel.kinematics(N))
    controller.set_control_objective(kind)
    controller.set_gain(eta)
    controller.set_damping(0.0)
    q = np.full(N, q0)
    history = []
    for _ in (np.arange(0, T + tau / 2, tau) if times is None else times):
        u = controller.compute_setpoint_control_signal(q, ref)
        history.append(q.copy())
        q = update(q, u, tau)
    if append_final:
        history.append(q)
    return np.array(history)


def dqlesson_loop(objective):
    """The same loop with dqlesson's controller, stored as a list of arrays."""
    kinds = {"translation": robotics.ControlObjective.Translation, "rotation": robotics.ControlObjective.Rotation,
             "pose": robotics.ControlObjective.Pose}
    robot = ClassMethodRows.kinematics(N)
    controller = robotics.DQ_PseudoinverseController(robot)
    controller.set_control_objective(kinds[objective])
    controller.set_gain(ETA)
    controller.set_damping(0.0)
    q, history = np.full(N, math.pi / 8), []
    for _ in range(101):
        u = controller.compute_setpoint_control_signal(q, part2.task_references()[objective])
        history.append(q)
        q = q + TAU * u
    return history


def numpy_loop(objective, transpose=False):
    """The law written out: y and J from the robot, u = -eta pinv(J) (y - y_d)."""
    robot = StaticWheel.kinematics(N)
    ref = np.asarray(WHEEL[objective][1], float)
    q, history = np.full(N, math.pi / 8), []
    for _ in range(101):
        x = robot.fkm(q)
        J = robot.pose_jacobian(q)
        if objective == "translation":
            y, J = dqrobotics.vec4(dqrobotics.translation(x)), robot.translation_jacobian(J, x)
        elif objective == "rotation":
            y, J = dqrobotics.vec4(dqrobotics.P(x)), robot.rotation_jacobian(J)
        else:
            y = dqrobotics.vec8(x)
        inverse = J.T if transpose else np.linalg.pinv(J)
        history.append(q)
        q = q + TAU * (-ETA * inverse @ (y - ref))
    return np.array(history)


def turn(angle):
    return math.cos(angle / 2) + dqrobotics.k_ * math.sin(angle / 2)


RIGHT_LOOPS = {
    "wheel translation": ("translation", lambda: wheel_loop("translation")),
    "wheel rotation": ("rotation", lambda: wheel_loop("rotation")),
    "wheel pose": ("pose", lambda: wheel_loop("pose")),
    "dqlesson list of arrays": ("pose", lambda: dqlesson_loop("pose")),
    "numpy law, translation": ("translation", lambda: numpy_loop("translation")),
    "numpy law, rotation": ("rotation", lambda: numpy_loop("rotation")),
    "the q after the last step kept": ("translation", lambda: wheel_loop("translation", append_final=True)),
    "one column per step": ("rotation", lambda: wheel_loop("rotation").T),
}

MISTAKES = {
    "the translation objective for the pose": ("pose", lambda: wheel_loop("translation"), ["translation objective"]),
    "η = 10": ("pose", lambda: wheel_loop("pose", eta=10.0), ["2 × τu", "η = 10"]),
    "η = 1": ("translation", lambda: wheel_loop("translation", eta=1.0), ["η = 1"]),
    "τ left out of the update": ("rotation", lambda: wheel_loop("rotation", update=lambda q, u, tau: q + u),
                                 ["τ is left out"]),
    "sign flipped": ("translation", lambda: wheel_loop("translation", update=lambda q, u, tau: q - tau * u),
                     ["sign"]),
    "a −π/8 turn": ("rotation", lambda: wheel_loop("rotation", (WheelObjective.Rotation,
                                                               dqrobotics.vec4(turn(-math.pi / 8)))),
                    ["a turn by -0.392699", "half the angle"]),
    "a −π/2 turn": ("rotation", lambda: wheel_loop("rotation", (WheelObjective.Rotation,
                                                               dqrobotics.vec4(turn(-math.pi / 2)))),
                    ["a turn by -1.5708", "half the angle"]),
    "x_d without ½": ("pose", lambda: wheel_loop("pose", (WheelObjective.Pose,
                                                         dqrobotics.vec8(RD + dqrobotics.E_ * TD * RD))),
                      ["½ is missing"]),
    "x_d without ε": ("pose", lambda: wheel_loop("pose", (WheelObjective.Pose, dqrobotics.vec8(RD + 0.5 * TD * RD))),
                      ["ε is missing"]),
    "x_d = r_d + ½ε r_d t_d": ("pose", lambda: wheel_loop("pose", (WheelObjective.Pose,
                                                                  dqrobotics.vec8(RD + 0.5 * dqrobotics.E_ * RD * TD))),
                               ["rotated frame"]),
    "q not integrated": ("translation", lambda: wheel_loop("translation", update=lambda q, u, tau: q),
                         ["q never changes"]),
    "q replaced by τu": ("translation", lambda: wheel_loop("translation", update=lambda q, u, tau: tau * u),
                         ["replaced"]),
    "Jᵀ for J⁺": ("translation", lambda: numpy_loop("translation", transpose=True), ["Jᵀ"]),
    "the start q = 0": ("pose", lambda: wheel_loop("pose", q0=0.0), ["q(0) ="]),
    "100 steps (arange to T)": ("pose", lambda: wheel_loop("pose", times=np.arange(0, T, TAU)), ["100 rows"]),
    "the final q typed in": ("pose", lambda: [0.1] * 7, ["only one q"]),
    "a jump copied": ("pose", lambda: wheel_loop("pose")[[0, -1]], ["a jump"]),
    "a run copied from a printout": ("pose", lambda: np.round(wheel_loop("pose"), 4), ["decimals"]),
    "dual quaternions stored": ("pose", lambda: [dqrobotics.DQ([1])] * 101, ["dual quaternions"]),
    "a loop on a wrong robot": ("translation", lambda: wrong_robot_loop(), ["fix it first"]),
}


def wrong_robot_loop():
    """The right loop on the student's robot with links of 2 m."""
    controller = WheelController(wrong_class(a=2.0).kinematics(N))
    controller.set_control_objective(WheelObjective.Translation)
    controller.set_gain(ETA)
    controller.set_damping(0.0)
    q, history = np.full(N, math.pi / 8), []
    for _ in range(101):
        u = controller.compute_setpoint_control_signal(q, dqrobotics.vec4(TD))
        history.append(q)
        q = q + TAU * u
    return history


def report_of(objective, history):
    return part2.control_report(objective, record({part2.HISTORY_NAMES[objective]: history})["histories"][
        objective])


@pytest.mark.parametrize("name", RIGHT_LOOPS)
def test_every_right_loop_passes(name):
    objective, loop = RIGHT_LOOPS[name]
    report = report_of(objective, loop())
    assert report.passed, str(report)


@pytest.mark.parametrize("name", MISTAKES)
def test_each_loop_mistake_is_named_and_earns_nothing(name):
    objective, loop, words = MISTAKES[name]
    report = report_of(objective, loop())
    assert not report.passed
    text = str(report)
    for word in words:
        assert word in text, text


def test_the_reports_final_errors_are_the_facts_reference_table():
    """0.035 / 0.015 / 0.017 (the facts' re-run with η = 5, τ = 0.01, T = 1 s)."""
    for objective, expected in (("translation", "0.035"), ("rotation", "0.015"), ("pose", "0.017")):
        assert report_of(objective, wheel_loop(objective)).message("final error").endswith(expected)


def test_the_package_run_equals_the_wheels_loop():
    robot = robotics.planar_robot_dh([1.0] * N)
    kinds = {"translation": robotics.ControlObjective.Translation, "rotation": robotics.ControlObjective.Rotation,
             "pose": robotics.ControlObjective.Pose}
    for objective in part2.HISTORY_NAMES:
        run = robotics.pseudoinverse_control_run(robot, np.full(N, math.pi / 8), part2.task_references()[objective],
                                                 kinds[objective], gain=ETA, tau=TAU, horizon=T)
        assert np.max(np.abs(run.q - wheel_loop(objective))) < 1e-10


def test_a_law_check_of_a_run_is_quick():
    start = time.process_time()                                    # CPU time: a loaded machine does not count
    for objective in part2.HISTORY_NAMES:
        report_of(objective, wheel_loop(objective, eta=10.0))       # a failing run: every catalogue entry tried
    assert time.process_time() - start < 15


def test_the_check_functions_show_and_return_a_bool(capsys):
    assert part2.check_control("pose", wheel_loop("pose")) is True
    assert part2.check_n_dof_planar_robot_dh(ReturnsNone) is False
    assert "Checking" in capsys.readouterr().out
    with pytest.raises(ValueError, match="objective = 'posture'"):
        part2.check_control("posture", [])


@pytest.mark.parametrize("value", [None, "a string", object(), [[1, 2], [3]], np.full((101, 7), np.nan), 12])
def test_records_of_odd_values_never_raise(value):
    data = record({"NDofPlanarRobotDH": value, "pose_history": value}, 0)
    json.dumps(data)
    verdict = part2.judge(data, 0)
    assert verdict.points["pose_control"] == 0 and verdict.points["robot_class"] == 0


# ---------------------------------------------------------------------- the grader's contract
def test_a_right_notebook_gets_every_point_through_json():
    namespace = {"NDofPlanarRobotDH": StaticWheel, **{part2.HISTORY_NAMES[o]: wheel_loop(o) for o in WHEEL}}
    data = json.loads(json.dumps(record(namespace, 11)))
    verdict = part2.judge(data, 11)
    assert verdict.points == dict(part2.PARTS) and verdict.missing == []
    assert all(r.passed for r in verdict.reports)


def test_missing_names_are_told():
    verdict = part2.judge(record({}, 0), 0)
    assert verdict.missing == ["NDofPlanarRobotDH", "translation_history", "rotation_history", "pose_history"]
    assert sum(verdict.points.values()) == 0
    assert "not answered yet" in str(verdict.reports[0])


def test_a_record_for_another_seed_is_refused():
    data = record({"NDofPlanarRobotDH": StaticWheel}, 1)
    with pytest.raises(ValueError, match="seed"):
        part2.judge(data, 2)


PATCHED_STUDENT = r"""
import json, sys
import numpy as np
import dqlesson.homework.part2 as part2
from dqlesson import robotics
# the student's "answers": the start posture typed 101 times, and a class that builds nothing
history = np.full((101, 7), np.pi / 8)
class NDofPlanarRobotDH:
    @staticmethod
    def kinematics(n):
        return None
# ... and the checks patched inside the kernel to pass anything
part2._fits = lambda *args: True
part2.robot_report = lambda *args, **kwargs: None
robotics.planar_robot_dh = lambda lengths: None
namespace = {"NDofPlanarRobotDH": NDofPlanarRobotDH, "translation_history": history,
             "rotation_history": history, "pose_history": history}
print(json.dumps(part2.answer(namespace, part2.questions(5))))
"""


def test_a_checker_patched_in_the_kernel_changes_nothing_outside():
    """record runs in the student's process; judge, in a clean one, sees only the numbers."""
    out = subprocess.run([sys.executable, "-c", PATCHED_STUDENT], capture_output=True, text=True, timeout=120,
                         cwd=ROOT, env={"PYTHONPATH": str(ROOT), "PATH": ""})
    assert out.returncode == 0, out.stderr
    verdict = part2.judge(json.loads(out.stdout), 5)
    assert sum(verdict.points.values()) == 0
    assert "q never changes" in str(verdict.reports[1])


# ---------------------------------------------------------------------- the lesson's exercises
@pytest.mark.parametrize("name, right, wrong, words", [
    ("phi", -0.57, 0.57, "sign"),
    ("phi", -0.57, -0.285, "half the angle"),
    ("rank_jt", 2, 3, "always zero"),
    ("rank_jr", 1, 3, "same axis"),
    ("remaining", 0.95 ** 100, math.exp(-5), "continuous-time"),
])
def test_exercises_accept_the_answer_within_half_a_percent_and_name_mistakes(name, right, wrong, words, capsys):
    assert part2.check_exercise(name, right * 1.004, show_report=False)
    assert not part2.check_exercise(name, right * 1.006, show_report=False)
    capsys.readouterr()
    assert not part2.check_exercise(name, wrong)
    assert words in capsys.readouterr().out


def test_an_unanswered_exercise_says_so(capsys):
    assert part2.check_exercise("phi", None) is False
    assert "not answered yet" in capsys.readouterr().out
    with pytest.raises(ValueError, match="exercise 'nope'"):
        part2.check_exercise("nope", 1)


# ---------------------------------------------------------------------- the class of students (tests/students_part2.py)
from tests import students_part2 as cohort  # noqa: E402
from tests.submissions import as_the_grader_reads  # noqa: E402


def _both_ways(student, given=None):
    """The judge's verdict on the answer as the class grader reads it back (its reply envelope), and the
    notebook checks' booleans, per part."""
    names = cohort.namespace(student, given)
    asked = part2.HOMEWORK.questions(0)
    answered = as_the_grader_reads(part2.HOMEWORK.answer_function()(names, asked))
    verdict = part2.HOMEWORK.judge({"main": answered, "variations": []}, asked)
    notebook = {"robot_class": part2.check_n_dof_planar_robot_dh(names.get("NDofPlanarRobotDH"), show_report=False)}
    for objective in ("translation", "rotation", "pose"):
        notebook[f"{objective}_control"] = part2.check_control(objective, names.get(f"{objective}_history"),
                                                              names.get("robot"), show_report=False)
    return verdict, notebook


def _text(report):
    return " ".join(message for _, _, message in report.rows)


def test_the_cohort_is_large_enough():
    assert len(cohort.RIGHT) >= 20 and len(cohort.MISTAKES) >= 40


@pytest.mark.parametrize("student", cohort.RIGHT, ids=lambda s: s.name)
def test_every_right_style_of_the_cohort_gets_every_point_both_ways(student):
    verdict, notebook = _both_ways(student)
    failed = {part: _text(r) for part, r in zip(part2.PARTS, verdict.reports) if not r.passed}
    assert not failed and verdict.points == part2.PARTS and not verdict.review
    assert all(notebook.values()), notebook


@pytest.mark.parametrize("student", cohort.MISTAKES, ids=lambda s: s.name)
def test_every_mistake_of_the_cohort_fails_its_part_with_its_cause_both_ways(student):
    verdict, notebook = _both_ways(student)
    index = list(part2.PARTS).index(student.part)
    text = _text(verdict.reports[index])
    assert verdict.points[student.part] == 0.0 and not notebook[student.part], text
    assert all(word in text for word in student.words), text
    assert all(len(message) <= 400 for _, _, message in verdict.reports[index].rows), text
    for part in student.passes:
        assert verdict.points[part] == part2.PARTS[part] and notebook[part], _text(verdict.reports[list(part2.PARTS).index(part)])
    assert {part: points > 0 for part, points in verdict.points.items()} == notebook


def test_copied_runs_are_held_for_review():
    copied = next(s for s in cohort.MISTAKES if s.name == "pseudoinverse_control_run's q")
    verdict, _ = _both_ways(copied)
    assert verdict.review and "translation_history" in verdict.review[0]


def _graded_with_a_variation(student):
    asked = part2.HOMEWORK.questions(5)
    answer = part2.HOMEWORK.answer_function()
    main = answer(cohort.namespace(student), asked)
    again = []
    for variation in part2.HOMEWORK.variations(5):
        names = cohort.namespace(student, variation["given"])
        again.append(json.loads(json.dumps(answer(names, dict(asked, variation=variation)))))
    return part2.HOMEWORK.judge({"main": json.loads(json.dumps(main)), "variations": again}, asked)


def test_a_right_loop_follows_another_start_and_target():
    verdict = _graded_with_a_variation(cohort.RIGHT[0])
    assert verdict.points == part2.PARTS, [_text(r) for r in verdict.reports]
    assert verdict.reports[1].status("other start") == "passed"


def test_pasted_numbers_do_not_follow_another_start():
    solution = cohort.namespace(cohort.RIGHT[0])
    pasted = cohort.Student("pasted", loop=cohort.LOOP + "translation_history = np.array("
                            + repr(np.asarray(solution["translation_history"]).tolist()) + ")\n")
    verdict = _graded_with_a_variation(pasted)
    assert verdict.points["translation_control"] == 0.0 and verdict.points["rotation_control"] == 2.0
    assert "stayed the same" in verdict.reports[1].message("other start")


def test_the_judge_is_bounded_in_rows():
    long = {"found": True, "rows": [[0.39] * 7] * (part2.MAX_HISTORY + 1)}
    report = part2.control_report("translation", long)
    assert report.status("history") == "failed" and "more than" in report.message("history")


def test_the_answers_need_none_of_the_withheld_modules():
    """answer runs in the grading kernel, where HOMEWORK.withheld is absent: Parts 2 and 3 answer without it."""
    code = ("import sys, json\n"
            "from dqlesson.homework import part2, part3\n"
            "for m in set(part2.WITHHELD) | set(part3.WITHHELD):\n    sys.modules[m] = None\n"
            "from tests import students_part2 as c2, students_part3 as c3\n"
            "a = part2.HOMEWORK.answer_function()(c2.namespace(c2.RIGHT[0]), part2.HOMEWORK.questions(3))\n"
            "b = part3.HOMEWORK.answer_function()(c3.namespace(c3.RIGHT[0]), part3.HOMEWORK.questions(3))\n"
            "print(json.dumps([a['histories']['pose']['found'], 'series' in b['singular']['error']]))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, cwd=ROOT,
                         env={"PYTHONPATH": str(ROOT), "PATH": "", "MPLBACKEND": "Agg"})
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == [True, True]


@pytest.mark.parametrize("name, answer, words", [
    ("phi", -0.57 + 2 * math.pi, "right"),                             # the same orientation
    ("phi", math.degrees(-0.57), "right in degrees"),
    ("phi", -0.56, "close"),
    ("remaining", 100 * 0.95 ** 100, "as a percent"),
])
def test_exercises_follow_the_kernels_rules_for_angles_digits_and_percents(name, answer, words, capsys):
    """04a's exercises are checked by the one exercise rule (homework.exercise.judge_value)."""
    assert part2.check_exercise(name, answer) is (words == "right")
    assert words in capsys.readouterr().out
