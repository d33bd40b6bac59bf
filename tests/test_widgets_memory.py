"""Bounded memory: re-executing a panel's cell frees the panel that cell made before, measured
the way a notebook holds on to it (IPython's ``Out`` keeps every value a cell showed) — in this
process, and in a real kernel that gets the cell id from the request as JupyterLab sends it.

A leaked panel is megabytes (the closed-loop one about 3.5 MB of Python and numpy memory, 10 MB
resident; the IK one 0.9 and 3 MB), so a few re-runs after a warm-up show one: the warm-up fills
the caches that are meant to stay (compiled steps, fonts, the allocator's first arenas). The
leak is measured with tracemalloc (Python and numpy memory: deterministic, the sharp bound) and
with the resident set size (matplotlib's Agg buffers are C++ memory that tracemalloc does not
see; the resident size moves with the allocator, so its bound is generous). Leaked widgets and
figures are counted exactly.
"""
import ctypes
import gc
import json
import os
import sys
import textwrap
import tracemalloc

import pytest
from ipywidgets.widgets.widget import _instances

from dqlesson import widgets
from dqlesson.widgets import panel as panel_module

MIB = 2 ** 20
#: The most a re-run may leave behind in Python and numpy memory (tracemalloc) [bytes].
LEAK_PER_RERUN = 0.5 * MIB
#: The most a re-run may add to the resident set size [bytes]: seen here 0–0.1 MB per re-run
#: without a leak (one new arena now and then), 3–10 MB with a leaked panel.
RESIDENT_PER_RERUN = 2 * MIB
#: Re-runs before measuring (after the first one), and measured re-runs.
WARM_UP, RERUNS = 2, 3
#: Measured re-runs under tracemalloc (each one about ten times slower there), after one traced
#: warm-up re-run that makes the panel alive at the start a traced one (what tracemalloc counts
#: is the same in every re-run, give or take some 30 KB: two re-runs are enough).
TRACED_RERUNS = 2


def rss():
    """Resident set size of this process [bytes] (Linux), after handing freed memory back to the
    system (glibc keeps freed blocks mapped; without the trim one new arena would read as a leak)."""
    gc.collect()
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):  # not glibc: the plain resident size
        pass
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def live_figures():
    from matplotlib.figure import Figure

    return sum(isinstance(o, Figure) for o in gc.get_objects())


@pytest.fixture
def one_cell(monkeypatch):
    """Every panel made from now on comes from one notebook cell, executed anew each time."""
    executions = iter(range(10 ** 9))
    monkeypatch.setattr(panel_module._compat, "current_cell", lambda: ("cell-1", f"request-{next(executions)}"))


def test_re_executing_a_cell_closes_the_panel_it_made_before(one_cell):
    first = widgets.closed_loop_panel()
    second = widgets.closed_loop_panel()
    assert first.closed and not second.closed
    assert first.figure is None and first.trajectory is None and first.widget is None
    first.run()  # a closed panel ignores what still reaches it
    first._browser_click()
    assert first.error is None and first.trajectory is None


def test_two_panels_of_one_execution_both_stay(monkeypatch):
    monkeypatch.setattr(panel_module._compat, "current_cell", lambda: ("cell-1", "request-1"))
    a, b = widgets.fkm_panel(), widgets.dkm_panel()
    assert not a.closed and not b.closed


def test_outside_a_notebook_cell_nothing_is_closed_for_you():
    a, b = widgets.fkm_panel(), widgets.fkm_panel()
    assert not a.closed and not b.closed
    views = a.views
    a.close()
    assert a.closed and a.figure is None and views[0].figure is None
    a.close()  # twice is fine


def per_rerun(rerun, measure, reruns, warm_up):
    """Growth of ``measure()`` per call of ``rerun()``, over ``reruns`` calls after ``warm_up``
    ones; one panel is alive at both ends (the cell's latest)."""
    for _ in range(warm_up):
        rerun()
    gc.collect()
    before = measure()
    for _ in range(reruns):
        rerun()
    gc.collect()
    return (measure() - before) / reruns


@pytest.mark.parametrize("make", [widgets.closed_loop_panel, widgets.idkm_panel], ids=["closed-loop", "idkm"])
def test_leak_per_re_run_of_a_panels_cell(one_cell, make):
    shown = []  # what IPython's Out keeps

    def rerun():
        panel = make()
        panel._repr_mimebundle_()  # what displaying it does (the static picture too)
        if panel.run_button is not None:
            panel.run_button.click()
        shown.append(panel)

    rerun()
    gc.collect()
    widgets_before, figures_before = len(_instances), live_figures()
    resident = per_rerun(rerun, rss, RERUNS, WARM_UP)
    tracemalloc.start()
    try:
        traced = per_rerun(rerun, lambda: tracemalloc.get_traced_memory()[0], TRACED_RERUNS, warm_up=1)
    finally:
        tracemalloc.stop()
    assert traced <= LEAK_PER_RERUN, f"{make.__name__}: {traced / 1024:.1f} KiB traced per re-run"
    assert resident <= RESIDENT_PER_RERUN, f"{make.__name__}: {resident / 1024:.1f} KiB resident per re-run"
    assert len(_instances) == widgets_before  # each re-run closed as many widgets as it made
    assert live_figures() == figures_before
    assert all(p.closed for p in shown[:-1]) and not shown[-1].closed


#: Seconds the kernel may take to start or to answer before it counts as hung: a bound for a hang only (a
#: kernel was seen to take 47 s to start at load 25 on two cores).
HANG = 600
KERNEL_CELL = textwrap.dedent("""
    from dqlesson import widgets
    widgets.closed_loop_panel()
""")
KERNEL_PROBE = textwrap.dedent("""
    import ctypes, gc, os, json
    from ipywidgets.widgets.widget import _instances
    gc.collect()
    ctypes.CDLL("libc.so.6").malloc_trim(0)
    with open("/proc/self/statm") as f:
        rss = int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    print(json.dumps({"widgets": len(_instances), "rss": rss}))
""")


def test_re_executing_the_cell_in_a_real_kernel(tmp_path):
    """The same cell (one cell id, as JupyterLab sends it) executed again and again in an
    ipykernel: the widgets stay as many as one panel has, the memory flat."""
    jupyter_client = pytest.importorskip("jupyter_client")
    manager = jupyter_client.KernelManager(kernel_name="python3")
    manager.kernel_cmd = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    manager.start_kernel(cwd=str(tmp_path), env={**os.environ, "MPLBACKEND": "Agg"})
    client = manager.client()
    client.start_channels()
    try:
        client.wait_for_ready(timeout=HANG)

        def execute(code, cell_id):
            message = client.session.msg("execute_request", {"code": code, "silent": False, "store_history": True,
                                                              "user_expressions": {}, "allow_stdin": False},
                                         metadata={"cellId": cell_id})
            client.shell_channel.send(message)
            out = []
            while True:
                reply = client.get_iopub_msg(timeout=HANG)
                if reply["parent_header"].get("msg_id") != message["header"]["msg_id"]:
                    continue
                if reply["msg_type"] == "stream":
                    out.append(reply["content"]["text"])
                elif reply["msg_type"] == "error":
                    raise AssertionError("\n".join(reply["content"]["traceback"]))
                elif reply["msg_type"] == "status" and reply["content"]["execution_state"] == "idle":
                    return "".join(out)

        def probe():
            return json.loads(execute(KERNEL_PROBE, "probe").strip().splitlines()[-1])

        for _ in range(1 + WARM_UP):  # as in this process: the first execution, then the warm-up
            execute(KERNEL_CELL, "panel-cell")
        before = probe()
        for _ in range(RERUNS):
            execute(KERNEL_CELL, "panel-cell")
        after = probe()
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)
    growth = (after["rss"] - before["rss"]) / RERUNS
    assert before["widgets"] > 0 and after["widgets"] == before["widgets"], (before, after)  # one panel's, alive
    assert growth <= RESIDENT_PER_RERUN, f"{growth / 1024:.1f} KiB resident per re-run"
