"""Part 1's answer and judge (dqlesson.homework.part1, spec v2): the verdict computed outside the
kernel equals the one computed inside — every right style and every usual mistake of the homework's
class checks, recorded as plain data, sent back in the kernel's reply and read as the grader does,
and judged from that record, gets the very report the notebook's check gives; a broken, oversized or too
deeply nested reply is refused, and a malformed record raises for its row.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from dqgrade import record
from dqlesson.homework import part1, position_control_report, two_dof_planar_robot_report

from .students import MISTAKES, RIGHT, Student

SEED = 7
HISTORY = np.array([[0.0, np.pi / 2], [0.1, 1.4], [0.1, 1.4]])


def recorded(namespace, tmp_path):
    """The answers as the grader reads them back from the reply to its request (the ``repr``
    of the JSON string the kernel's request left)."""
    questions = part1.HOMEWORK.questions(SEED)
    text = record.answer_text(part1.HOMEWORK.answer_function()(namespace, questions), ["a refusal"])
    data, problem = record.parse(repr(text))
    assert problem is None and data["violations"] == ["a refusal"]
    return data["answers"]


def judged(answer):
    return part1.judge({"main": answer, "variations": []}, part1.HOMEWORK.questions(SEED))


def judged_as_graded(namespace, tmp_path):
    return judged(recorded(namespace, tmp_path))


@pytest.mark.parametrize("cls", RIGHT + [m[0] for m in MISTAKES], ids=lambda c: c.__name__)
def test_the_class_judged_from_its_record_gets_the_notebook_s_report(cls, tmp_path):
    verdict = judged_as_graded({"TwoDofPlanarRobot": cls, "theta_history": HISTORY}, tmp_path)
    robot, controller = verdict.reports
    direct = two_dof_planar_robot_report(cls, seed=SEED)
    assert robot.rows == direct.rows
    assert controller.rows == position_control_report(cls, HISTORY).rows
    assert verdict.missing == []
    assert verdict.points == {part: (worth if direct.status(part) == "passed" else 0)
                              for part, worth in part1.PARTS.items() if part != "controller"} | {"controller": 0}


def test_missing_names_are_told_and_nothing_is_judged(tmp_path):
    verdict = judged_as_graded({}, tmp_path)
    assert verdict.reports == [] and verdict.missing == ["TwoDofPlanarRobot", "theta_history"]
    assert verdict.points == dict.fromkeys(part1.PARTS, 0)


def test_a_method_that_changes_its_answers_after_the_record_gains_nothing(tmp_path):
    """The grader asks nothing new: a call the kernel did not answer fails its check."""
    data = recorded({"TwoDofPlanarRobot": Student}, tmp_path)
    data["calls"] = {k: v for k, v in data["calls"].items() if '"fkm"' not in k}
    verdict = judged(data)
    report, = verdict.reports
    assert report.status("fkm") == "failed" and "gave no answer in its kernel" in report.message("fkm")
    assert report.status("translation_jacobian") == "passed"
    assert verdict.points["fkm"] == 0 and verdict.points["translation_jacobian"] == part1.PARTS["translation_jacobian"]


@pytest.mark.parametrize("answers", [{"calls": []}, {"calls": {}, "missing": ["os"]}, []])
def test_a_malformed_record_raises_for_its_row(answers):
    with pytest.raises(ValueError, match="not a record of Part 1"):
        judged(answers)


@pytest.mark.parametrize("content,words", [
    ("{ not json", "malformed"),
    (json.dumps({"answers": {}, "violations": "none"}), "malformed"),
    (json.dumps({"calls": {}, "missing": []}), "malformed"),       # Part 1's answers with no envelope
    (" " * (record.MAX_RECORD + 1), "more than the"),
    (json.dumps({"answers": [0] * (record.MAX_ITEMS + 1), "violations": []}), "more than"),
    ('{"answers": ' + "[" * 100 + "]" * 100 + ', "violations": []}', "deeper than"),
    ('{"answers": ' + "[" * 100_000 + "]" * 100_000 + ', "violations": []}', "malformed"),
])
def test_a_bad_reply_is_refused_with_a_reason(content, words):
    data, problem = record.parse(repr(content))
    assert data is None and words in problem


@pytest.mark.parametrize("text", [None, 42, "not a literal", "b'bytes'", "['a list']"])
def test_a_reply_that_is_no_string_is_refused(text):
    data, problem = record.parse(text)
    assert data is None and problem


def test_a_malformed_answer_inside_a_record_raises_for_the_row(tmp_path):
    data = recorded({"TwoDofPlanarRobot": Student, "theta_history": HISTORY}, tmp_path)
    data["history"] = {"kind": "array", "shape": [5, 2], "values": [0.0]}
    with pytest.raises(ValueError, match="shape does not match"):
        judged(data)


def test_controller_points_need_every_part_of_the_run_judged_and_passed():
    """The final angle typed in (every run part only noted) earns nothing; a real run earns its points."""
    from dqlesson.control import closed_loop_position_control
    from dqlesson.homework.part1 import controller_passed
    from dqlesson.planar import TwoDofPlanarRobot

    final_only = position_control_report(None, [np.pi / 2, 0.0])
    assert not controller_passed(final_only)       # whether its rows are notes or untested: no points
    run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), [0, np.pi / 2], [0.0, 2.0, 0.0])
    history = np.vstack([run.theta, run.final_theta])
    assert controller_passed(position_control_report(None, history))
