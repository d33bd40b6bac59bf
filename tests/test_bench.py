"""The benchmark's baseline is the same algorithm as the controller (else its ratio means nothing),
and its parts run (small sizes: the timings themselves are never tested)."""
import numpy as np
import pytest

from dqlesson import bench, lesson
from dqlesson.control import closed_loop_position_control


def test_the_benchmark_runs_the_lessons_inputs():
    assert bench.LESSON_CLOSED == dict(theta0=lesson.CLOSED_LOOP_THETA0.value,
                                       td=lesson.CLOSED_LOOP_TARGET)
    assert bench.LESSON_OPEN == dict(theta0=lesson.OPEN_LOOP_THETA0.value,
                                     td_dot=lesson.OPEN_LOOP_VELOCITY)
    assert bench.HOMEWORK == dict(theta0=lesson.HOMEWORK_THETA0, td=lesson.HOMEWORK_TD)


def test_plain_float_baseline_takes_the_controllers_steps(lesson_robot, closed_run):
    lesson_run = bench.LESSON_CLOSED
    assert bench.plain_float_closed_loop(lesson_run["theta0"], lesson_run["td"]) == closed_run.iterations
    rng = np.random.default_rng(5)
    for theta0, tx, ty in zip(rng.uniform(-3, 3, 20), rng.uniform(-2, 2, 20), rng.uniform(-2, 2, 20)):
        run = closed_loop_position_control(lesson_robot, float(theta0), (tx, ty, 0.0))
        assert bench.plain_float_closed_loop(float(theta0), (tx, ty, 0.0)) == run.iterations


def test_controller_rows_run():
    rows = bench.controller_rows(rounds=1, min_time=0.001)
    assert rows[0][0].startswith("plain-float") and len(rows) == 5
    assert all(seconds > 0 and base == rows[0][1] for _, seconds, base in rows)


def test_batch_row_times_the_batch_and_the_runs_one_at_a_time():
    runs, sample = 20, 5
    batched, single, batch = bench.batch_row(runs=runs, sample=sample)
    assert batched > 0 and single > 0 and batch.size == runs


def test_derivation_rows_run():
    ((n, fkm_jacobian, derive),) = bench.derivation_rows(max_dof=1)
    assert n == 1 and fkm_jacobian > 0 and derive > 0


def test_panel_rows_measure_each_action_against_its_floor():
    rows = bench.panel_rows(repeat=3, only={"FKM", "open loop"})
    assert [(r.panel, r.action) for r in rows] == [("FKM", "slider theta1"), ("open loop", "Run controller"),
                                                    ("open loop", "frame slider")]
    for row in rows:
        assert 0 < row.floor and 0 < row.latency and row.ratio <= row.worst and row.target in (3, 4)
        assert row.new_backgrounds <= row.n
    bench.print_panel_rows(rows)  # the table prints
    with pytest.raises(ValueError, match="no such panel"):
        bench.panel_rows(only={"nope"})
