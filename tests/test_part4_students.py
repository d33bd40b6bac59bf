"""Homework 06b's class of students (tests/students_part4.py): every right style earns the points of its parts
and every usual mistake fails its part with its cause, judged the grader's way and by the notebook's checks
alike. Apart from test_part4_homework.py so that the two spread over pytest's workers (runs take seconds)."""
from __future__ import annotations

import pytest

from dqlesson.homework import part4 as check
from tests import students_part4 as cohort
from tests.test_part4_homework import _judged, _text


def _both_ways(student):
    """The grader's verdict and the notebook checks' booleans, per part."""
    names = cohort.namespace(student)
    verdict = _judged(names)
    cls = names.get(check.CLASS_NAME)
    notebook = {"robot": check.check_vs050_robot(cls, show_report=False),
                "cube_constraints": check.check_cube_constraints(names.get("cube_constraints"), cls,
                                                                 show_report=False),
                "sphere_constraint": check.check_sphere_constraint(names.get("sphere_constraint"), cls,
                                                                   show_report=False)}
    for kind, name in check.HISTORY_NAMES.items():
        notebook[f"{kind}_run"] = check.check_run(kind, names.get(name), names.get("eta"), names.get("damping"),
                                                  names.get("eta_d"), show_report=False)
    notebook["figures"] = check.check_figures(names.get(check.PLOT_NAME), *(names.get(n) for n in check.HISTORY_NAMES.values()),
                                              show_report=False)
    return verdict, notebook


def _parts(student):
    """The parts a student's cells answer (the runs it keeps, and the figures of both)."""
    figures = ("figures",) if len(student.runs) == len(check.HISTORY_NAMES) else ()
    return ("robot", "cube_constraints", "sphere_constraint", *(f"{kind}_run" for kind in student.runs), *figures)


def test_the_cohort_is_large_enough():
    assert len(cohort.RIGHT) >= 20 and len(cohort.MISTAKES) >= 40
    assert {s.part for s in cohort.MISTAKES} == set(check.PARTS)


@pytest.mark.parametrize("student", cohort.RIGHT, ids=lambda s: s.name)
def test_every_right_style_gets_the_points_of_its_parts_both_ways(student):
    verdict, notebook = _both_ways(student)
    parts = _parts(student)
    failed = {part: _text(r) for part, r in zip(check.PARTS, verdict.reports) if part in parts and not r.passed}
    assert not failed and not verdict.review
    assert all(verdict.points[p] == check.PARTS[p] for p in parts)
    assert all(notebook[p] for p in parts), notebook
    assert all(notebook[p] == (verdict.points[p] > 0) for p in check.PARTS)


@pytest.mark.parametrize("student", cohort.MISTAKES, ids=lambda s: s.name)
def test_every_mistake_fails_its_part_with_its_cause_both_ways(student):
    verdict, notebook = _both_ways(student)
    index = list(check.PARTS).index(student.part)
    text = _text(verdict.reports[index])
    assert verdict.points[student.part] == 0.0, text
    assert all(word in text for word in student.words), text
    assert len(max((m for _, _, m in verdict.reports[index].rows), key=len)) < 600
    assert all(notebook[p] == (verdict.points[p] > 0) for p in check.PARTS), (notebook, verdict.points)
