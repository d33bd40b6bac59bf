"""The verdict computed outside the kernel equals the one computed inside: every right style and
every usual mistake of the homework's class checks, recorded as plain data and replayed, gets
the very report it gets when judged directly; a broken, oversized or linked record is refused.
"""
from __future__ import annotations

import json
import os

import numpy as np
import pytest

from dqlesson.grading import record
from dqlesson.homework import position_control_report, two_dof_planar_robot_report

from .test_homework_robot_class import MISTAKES, RIGHT, Student

SEED = 7
HISTORY = np.array([[0.0, np.pi / 2], [0.1, 1.4], [0.1, 1.4]])


def replayed(namespace, tmp_path):
    path = str(tmp_path / "answers.json")
    record.record(namespace, SEED, path)
    data, problem = record.load(path)
    assert problem is None
    return record.judge(data, SEED)


@pytest.mark.parametrize("cls", RIGHT + [m[0] for m in MISTAKES], ids=lambda c: c.__name__)
def test_the_replayed_class_gets_the_report_of_the_class_itself(cls, tmp_path):
    judged = replayed({"TwoDofPlanarRobot": cls, "theta_history": HISTORY}, tmp_path)
    direct = two_dof_planar_robot_report(cls, seed=SEED)
    assert judged["reports"]["robot"].rows == direct.rows
    assert judged["reports"]["controller"].rows == position_control_report(cls, HISTORY).rows
    assert judged["missing"] == []


def test_missing_names_are_told_and_nothing_is_judged(tmp_path):
    assert replayed({}, tmp_path) == {"reports": {}, "missing": ["TwoDofPlanarRobot", "theta_history"]}


def test_a_method_that_changes_its_answers_after_the_record_gains_nothing(tmp_path):
    """The grader asks nothing new: a call the kernel did not answer fails its check."""
    path = str(tmp_path / "answers.json")
    record.record({"TwoDofPlanarRobot": Student}, SEED, path)
    data, _ = record.load(path)
    data["calls"] = {k: v for k, v in data["calls"].items() if '"fkm"' not in k}
    report = record.judge(data, SEED)["reports"]["robot"]
    assert report.status("fkm") == "failed" and "gave no answer in its kernel" in report.message("fkm")
    assert report.status("translation_jacobian") == "passed"


@pytest.mark.parametrize("content,words", [
    (b"{ not json", "malformed"),
    (json.dumps({"calls": []}).encode(), "malformed"),
    (json.dumps({"calls": {}, "missing": ["os"]}).encode(), "malformed"),
    (b" " * (record.MAX_RECORD + 1), "more than the"),
])
def test_a_bad_record_is_refused_with_a_reason(content, words, tmp_path):
    path = tmp_path / "answers.json"
    path.write_bytes(content)
    data, problem = record.load(str(path))
    assert data is None and words in problem


def test_a_linked_or_special_record_is_not_followed(tmp_path):
    link, fifo = tmp_path / "link.json", tmp_path / "fifo.json"
    link.symlink_to("/dev/zero")
    os.mkfifo(fifo)
    assert record.load(str(link)) == (None, "the grading cell left no answers (Too many levels of symbolic links)")
    assert record.load(str(fifo)) == (None, "the answers file is not a regular file")
    assert record.load(str(tmp_path / "none.json"))[1] == "the grading cell left no answers (No such file or directory)"


def test_a_malformed_answer_inside_a_record_raises_for_the_row(tmp_path):
    path = str(tmp_path / "answers.json")
    record.record({"TwoDofPlanarRobot": Student, "theta_history": HISTORY}, SEED, path)
    data, _ = record.load(path)
    data["history"] = {"kind": "array", "shape": [5, 2], "values": [0.0]}
    with pytest.raises(ValueError, match="shape does not match"):
        record.judge(data, SEED)


def test_controller_points_need_every_part_of_the_run_judged_and_passed():
    """The final angle typed in (every run part only noted) earns nothing; a real run earns its points."""
    from dqlesson.control import closed_loop_position_control
    from dqlesson.grading import controller_passed
    from dqlesson.robots import TwoDofPlanarRobot

    final_only = position_control_report(None, [np.pi / 2, 0.0])
    assert not controller_passed(final_only)       # whether its rows are notes or untested: no points
    run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), [0, np.pi / 2], [0.0, 2.0, 0.0])
    history = np.vstack([run.theta, run.final_theta])
    assert controller_passed(position_control_report(None, history))
