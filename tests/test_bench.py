"""The benchmark's baseline is the same algorithm as the controller (else its ratio means nothing),
and its parts run (small sizes: the timings themselves are never tested)."""
import math
import time

import numpy as np
import pytest

from dqlesson import bench
from dqlesson.lessons import part1 as lesson
from dqlesson.control import closed_loop_position_control
from dqlesson.planar import OneDofPlanarRobot


def test_plain_float_baseline_takes_the_controllers_steps(lesson_robot, closed_run):
    lesson_run = bench.LESSON_CLOSED
    assert bench.plain_float_closed_loop(lesson_run["theta0"], lesson_run["td"]) == closed_run.iterations
    rng = np.random.default_rng(5)
    for theta0, tx, ty in zip(rng.uniform(-3, 3, 20), rng.uniform(-2, 2, 20), rng.uniform(-2, 2, 20)):
        run = closed_loop_position_control(lesson_robot, float(theta0), (tx, ty, 0.0))
        assert bench.plain_float_closed_loop(float(theta0), (tx, ty, 0.0)) == run.iterations


def test_a_timing_is_seconds_per_step():
    """_once divides the time of whole calls by the steps they report: a call of 10 steps that sleeps 20 ms."""
    per_step = bench._once(lambda: time.sleep(0.02), lambda _: 10, min_time=0.05)
    assert 0.002 <= per_step < 0.02     # at least the sleep; on a loaded machine less than a whole call per step


def test_controller_rows_time_each_case_against_the_same_baseline():
    rows = bench.controller_rows(rounds=1, min_time=0.001)
    names = [name for name, _, _ in rows]
    assert names[0].startswith("plain-float") and len(set(names)) == 6 and "wheel" in names[-1]
    assert {base for _, _, base in rows} == {rows[0][1]}


def test_batch_row_times_the_runs_it_batched():
    runs, sample = 20, 5
    _, _, batch = bench.batch_row(runs=runs, sample=sample)
    rng = np.random.default_rng(0)           # the row's own draw (seed 0): run b is the one-at-a-time run b
    theta0 = rng.uniform(-math.pi, math.pi, runs)
    td = np.c_[rng.uniform(-2, 2, (runs, 2)), np.zeros(runs)]
    robot = OneDofPlanarRobot(lesson.L1)
    assert batch.size == runs
    assert [closed_loop_position_control(robot, theta0[b], td[b]).iterations for b in range(runs)] == \
        batch.iterations.tolist()


def test_derivation_rows_derive_each_size():
    assert [n for n, _, _ in bench.derivation_rows(max_dof=2)] == [1, 2]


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


def test_the_wheels_loop_follows_the_same_law():
    """Its joint value after n steps is the compiled controller's (the same run, other arithmetic)."""
    pytest.importorskip("dqrobotics")
    robot, (theta0, td) = OneDofPlanarRobot(lesson.L1), bench.LESSON_CLOSED.values()
    run = closed_loop_position_control(robot, theta0, td, threshold=1e-300, max_iterations=40)
    assert bench.wheel_closed_loop(40, theta0, td, final=True) == pytest.approx(run.final_theta[0], rel=1e-9)


def test_per_call_rows_time_runs_of_1_10_and_100_steps(capsys):
    rows, fixed, float_step = bench.per_call_rows(rounds=1, min_time=0.001)
    assert [n for n, _, _ in rows] == [1, 10, 100] and all(s > 0 and b > 0 for _, s, b in rows)
    bench.print_per_call(rows, fixed, float_step)
    out = capsys.readouterr().out
    assert "fixed cost per call" in out and "float-loop steps" in out


def _bench_click():
    import importlib.util
    import sys
    from pathlib import Path

    if "bench_click" not in sys.modules:  # its dataclasses look their module up there
        path = Path(__file__).resolve().parents[1] / "tools" / "bench_click.py"
        spec = importlib.util.spec_from_file_location("bench_click", path)
        sys.modules["bench_click"] = module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return sys.modules["bench_click"]


def test_the_click_bench_drives_sliders_the_panels_have_with_values_they_take(capsys):
    """Without a browser: each case's slider exists under its description, every value it types is in
    range and differs from the one before (else no new picture would come and the bench would wait),
    and its notebook shows each panel beside its floor. The times themselves are never tested."""
    from dqlesson import widgets as P1  # noqa: F401 - the names the cases' calls use
    from dqlesson.widgets import part2 as P2, part3 as P3  # noqa: F401

    click = _bench_click()
    assert {c.key for c in click.CASES} == {"fkm", "ikm", "open", "closed", "p2fkm", "posture", "damping", "plotu"}
    for case in click.CASES:
        panel = eval(case.make)
        try:
            s = panel.sliders[case.name]
            assert s.description == case.slider and (panel.run_button is not None) == case.run
            low, high = (10 ** s.min, 10 ** s.max) if type(s).__name__ == "FloatLogSlider" else (s.min, s.max)
            values = (s.value, *case.values, case.values[0])  # given round and round
            assert all(low <= v <= high for v in case.values), case
            assert all(a != b for a, b in zip(values, values[1:])), case
        finally:
            panel.close()
    cells = click.notebook(click.CASES)["cells"]
    assert len(cells) == 1 + len(click.CASES)
    assert all(f"floor({c.key!r}" in cell["source"] and f"show({c.key!r}, {c.make})" in cell["source"]
               for c, cell in zip(click.CASES, cells[1:]))
    click.print_rows([click.Row("01 FKM", "slider", 40.0, 20.0, 2.0, 50.0, 5),
                      click.Row("01 closed loop", "Run controller", 150.0, 30.0, 5.0, 100.0, 5)])
    out = capsys.readouterr().out.splitlines()
    assert out[-2].split()[-2:] == ["met", "5"] and out[-1].split()[-2:] == ["MISSED", "5"]


def test_part4_bench_times_each_panel_s_run_against_its_plain_qp_run():
    pytest.importorskip("quadprog")
    lines = []
    found = bench.part4_bench(rounds=1, out=lines.append)
    assert list(found) == ["joint limits", "walls", "entry sphere"]
    for line, (name, (run, base)) in zip(lines[-3:], found.items()):
        assert run > 0 and base > 0
        met = "met" if run <= bench.PANEL_RUN_TARGET * base else "MISSED"
        assert line.split()[-4:] == [f"{run:.3f}", f"{base:.3f}", f"{run / base:.2f}", met] and line.startswith(name)


def test_the_qp_bench_times_lesson_8s_walls_run_against_the_wheels_same_run():
    pytest.importorskip("dqrobotics")
    lines = []
    ours, wheel = bench.qp_bench(rounds=1, out=lines.append)
    assert ours > 0 and wheel > 0 and "401 QP steps with 14 VFI rows" in lines[0]
    gap = float(lines[-1].split()[-1])
    assert gap < 1e-9                                  # the same run: both loops end at the same q
