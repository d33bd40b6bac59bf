"""Click → new pixels: the lesson's panels in JupyterLab in a headless Chromium, end to end.

``python tools/bench_click.py`` (from the repository's root; ``--repeat N``, ``--panels fkm ikm ...``)
starts JupyterLab on a throwaway notebook that shows the lesson's panels (the calls of the notebooks:
notebook 01's FKM, IKM, open- and closed-loop panels, Part 2's FKM, Part 3's posture, damping and
plot_u panels) and, beside each, its *floor*: Image widgets of the same sizes that receive PNGs encoded
beforehand (the panel's own pictures at two settings), driven by the same kind of input. For each
panel action it times, in the page (``performance.now()``), from the input event (the Enter that
commits a slider's new value, or the click on Run controller) until every image of the panel shows
a new picture and ``img.decode()`` has decoded it: the kernel's work, the comm messages both ways,
the widget's update and the browser's decoding. The floor is the same path without the kernel's
work (a comm round trip, the image's transfer and decoding).

It prints, per action, the medians over the repeats (the first action of each panel, which draws
new backgrounds, is left out), the ratio to the floor measured in alternation in the same run (a
loaded machine slows both), and the targets of issue 27 (slider ≤ 50 ms, Run controller ≤ 100 ms).
The server runs with the course's configuration (``tools/jupyter``, as the README's command starts
it; ``--server default`` leaves it out, to compare with jupyter_server's defaults: its kernel
websocket then holds small messages back for Nagle's algorithm, about 30 ms per action here).
It asserts no time: a benchmark, never a test. The JupyterLab + Playwright helpers are those of the
browser tests (``tests/browser/browser_harness.py``).
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO), str(REPO / "tests" / "browser")]

import browser_harness as bh  # noqa: E402
from dqlesson.widgets.panel import RUN  # noqa: E402

#: Targets [ms] from the input event to the new pixels.
TARGETS = {"slider": 50.0, "Run controller": 100.0}
#: The most actions timed per panel (its values given round and round).
MAX_REPEAT = 40


@dataclasses.dataclass(frozen=True)
class Case:
    """One panel of the lesson and how a student drives it: ``make`` (the call that builds it, in the
    kernel), the slider moved (its description in the page, its name in ``panel.sliders``), the values
    it is given one after the other, and whether a click on Run controller follows (else a live panel)."""

    key: str
    title: str
    make: str
    slider: str
    name: str
    values: tuple
    run: bool


CASES = [
    Case("fkm", "01 FKM", "P1.fkm_panel()", "θ1 [rad]", "theta1",
         (0.5, -0.5, 1.0, -1.0, 1.5, -1.5, 2.0, -2.0, 2.5), False),
    Case("ikm", "01 IKM", "P1.ikm_panel()", "tx [m]", "tx", (0.3, -0.3, 0.5, -0.5, 0.1, -0.1, 0.4, -0.4, 0.2), False),
    Case("open", "01 open loop", "P1.open_loop_panel()", "θ1 [rad]", "theta1",
         (0.5, -0.5, 1.0, -1.0, 1.5, -1.5, 2.0, -2.0, 2.5), True),
    Case("closed", "01 closed loop", "P1.closed_loop_panel()", "tx [m]", "tx",
         (0.5, -0.5, 0.3, -0.3, 0.7, -0.7, 0.2, -0.2, 0.6), True),
    Case("p2fkm", "Part 2 FKM", "P2.dh_fkm_panel()", "θ1 [rad]", "theta1",
         (0.5, -0.5, 1.0, -1.0, 1.5, -1.5, 2.0, -2.0, 2.5), False),
    Case("posture", "Part 3 posture", "P3.posture_panel()", "θ [rad]", "theta",
         (0.5, 0.1, 0.02, 0.3, 0.05, 0.8, 0.2, 0.01, 1.0), False),
    Case("damping", "Part 3 damping", "P3.damping_panel()", "damping λ", "damping",
         (0.5, 0.2, 0.1, 0.05, 0.3, 0.02, 0.4, 0.15, 0.25), True),
    Case("plotu", "Part 3 plot_u", "P3.plot_u_panel()", "shown [%]", "percentage",
         (40, 50, 60, 70, 80, 90, 45, 55, 65), False),
]

SETUP = '''\
import ipywidgets as W
from IPython.display import display
from dqlesson import widgets as P1
from dqlesson.widgets import part2 as P2, part3 as P3


def floor(key, make, name, values):
    """The floor of a panel: its images' PNGs at two settings, encoded now, shown in Image widgets of
    the same layout by a slider and a button whose callbacks only swap the pictures."""
    twin, sets = make(), []
    for value in values:
        twin.sliders[name].value = value
        if twin.run_button is not None:
            twin.run_button.click()
        sets.append([bytes(image.value) for image in twin.images])
    images = [W.Image(value=picture, format="png", layout=W.Layout(max_width=image.layout.max_width))
              for picture, image in zip(sets[0], twin.images)]
    twin.close()
    shown = [0]

    def swap(*_):
        shown[0] = 1 - shown[0]
        for image, picture in zip(images, sets[shown[0]]):
            image.value = picture

    slider = W.FloatSlider(value=0, min=-1000, max=1000, step=1, description="floor", continuous_update=True)
    slider.observe(swap, names="value")
    button = W.Button(description="floor run")
    button.on_click(swap)
    box = W.VBox([slider, button, W.HBox(images)])
    box.add_class(f"bench-floor-{key}")
    return box


def show(key, panel):
    panel.widget.add_class(f"bench-{key}")
    return panel.widget
'''

# In the page: arm a watch on every image of a box; window.__dqDone resolves with the ms from the input
# event (the next Enter, or the click __dqClick makes) until all of them show a new src, decoded.
JS_ARM = """(box) => {
  const images = Array.from(box.querySelectorAll('img'));
  const before = images.map(image => image.getAttribute('src'));
  window.__dqT0 = null;
  const onKey = (event) => { if (event.key === 'Enter' && window.__dqT0 === null) window.__dqT0 = performance.now(); };
  document.addEventListener('keydown', onKey, {capture: true});
  window.__dqDone = Promise.all(images.map((image, k) => new Promise(resolve => {
    const observer = new MutationObserver(async () => {
      if (image.getAttribute('src') === before[k]) return;
      observer.disconnect();
      try { await image.decode(); } catch (error) { /* a picture replaced before it decoded: the next one counts */ }
      resolve(performance.now());
    });
    observer.observe(image, {attributes: true, attributeFilter: ['src']});
  }))).then(times => {
    document.removeEventListener('keydown', onKey, {capture: true});
    return Math.max(...times) - window.__dqT0;
  });
  return images.length;
}"""

JS_CLICK = "(button) => { window.__dqT0 = performance.now(); button.click(); }"

JS_WAIT = """(timeout) => Promise.race([window.__dqDone, new Promise((_, reject) =>
    setTimeout(() => reject(new Error('no new image within ' + timeout + ' ms')), timeout))])"""


def notebook(cases) -> dict:
    import nbformat

    cells = [nbformat.v4.new_code_cell(SETUP)]
    for case in cases:
        first = case.values[:2]
        cells.append(nbformat.v4.new_code_cell(
            f"display(floor({case.key!r}, lambda: {case.make}, {case.name!r}, {first!r}))\n"
            f"display(show({case.key!r}, {case.make}))"))
    return nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                                                          "language": "python"}})


def _typed(page, box, description, value, timeout):
    """Type ``value`` into the slider's readout (Enter not pressed yet)."""
    readout = bh.slider(box, description).locator(".widget-readout").element_handle(timeout=bh._ms(timeout))
    readout.click(timeout=bh._ms(timeout))
    page.wait_for_function("(el) => document.activeElement === el || el.contains(document.activeElement)",
                           arg=readout, timeout=bh._ms(timeout), polling=50)
    page.keyboard.press("ControlOrMeta+a")
    page.keyboard.type(str(value))


def timed_slider(page, box, images, description, value, timeout=60.0) -> float:
    """ms from the Enter that commits ``value`` until every image of ``images`` (a box) shows a new picture."""
    _typed(page, box, description, value, timeout)
    page.evaluate(JS_ARM, images.element_handle())
    page.keyboard.press("Enter")
    return page.evaluate(JS_WAIT, bh._ms(timeout))


def timed_click(page, box, images, name, timeout=60.0) -> float:
    """ms from a click on the button ``name`` until every image of ``images`` shows a new picture."""
    button = box.get_by_role("button", name=name, exact=True).element_handle(timeout=bh._ms(timeout))
    page.evaluate(JS_ARM, images.element_handle())
    page.evaluate(JS_CLICK, button)
    return page.evaluate(JS_WAIT, bh._ms(timeout))


@dataclasses.dataclass(frozen=True)
class Row:
    """One panel action: medians [ms] of its times and of its floor's, the median of their ratios (each
    action against the floor action right before it), the target [ms], how many actions were timed."""

    title: str
    action: str
    ms: float
    floor_ms: float
    ratio: float
    target: float
    n: int


def measure(page, case, repeat) -> Row:
    box = page.locator(f".bench-{case.key}")
    floor = page.locator(f".bench-floor-{case.key}")
    box.scroll_into_view_if_needed()
    panel_images, floor_images = box.locator(".widget-hbox").last, floor.locator(".widget-hbox").last
    times, floors = [], []
    values = [case.values[i % len(case.values)] for i in range(repeat + 1)]  # round and round
    for i, value in enumerate(values):
        if case.run:
            floor_ms = timed_click(page, floor, floor_images, "floor run")
            bh.set_slider(box, case.slider, value)
            ms = timed_click(page, box, panel_images, RUN)
        else:
            floor_ms = timed_slider(page, floor, floor_images, "floor", i + 1)
            ms = timed_slider(page, box, panel_images, case.slider, value)
        if i:  # the first action draws backgrounds the panel had not shown yet
            times.append(ms)
            floors.append(floor_ms)
    action = "Run controller" if case.run else "slider"
    return Row(case.title, action, statistics.median(times), statistics.median(floors),
               statistics.median(t / f for t, f in zip(times, floors)), TARGETS[action], len(times))


def print_rows(rows, out=print, server="course"):
    out(f"Click -> new pixels in JupyterLab ({server} configuration) in Chromium (input event until every image of the panel shows its new")
    out("picture, decoded), medians; floor: Image widgets of the same sizes receiving PNGs encoded beforehand,")
    out("by the same input, measured in alternation in the same run; ratio: median of time / floor.")
    out(f"{'panel':16s} {'action':15s} {'ms':>7s} {'floor ms':>9s} {'ratio':>6s} {'target ms':>10s} {'n':>3s}")
    for r in rows:
        met = "met" if r.ms <= r.target else "MISSED"
        out(f"{r.title:16s} {r.action:15s} {r.ms:7.1f} {r.floor_ms:9.1f} {r.ratio:6.2f} {r.target:7.0f} {met:>6s} "
            f"{r.n:3d}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=MAX_REPEAT // 2,
                        help=f"timed actions per panel (after one untimed; at most {MAX_REPEAT}): the times of a "
                             "run scatter by ±10 ms")
    parser.add_argument("--panels", nargs="*", choices=[c.key for c in CASES], help="the panels to time (all)")
    parser.add_argument("--package", type=Path, default=REPO,
                        help="the folder whose dqlesson the kernel imports (this repository; another checkout "
                             "to compare with)")
    parser.add_argument("--server", choices=("course", "default"), default="course",
                        help="JupyterLab with the course's configuration (tools/jupyter, as the README starts it) "
                             "or with jupyter_server's defaults")
    args = parser.parse_args(argv)
    if not 1 <= args.repeat <= MAX_REPEAT:
        parser.error(f"--repeat must be in [1, {MAX_REPEAT}], got {args.repeat}")
    cases = [c for c in CASES if not args.panels or c.key in args.panels]
    problem = bh.browser_problem()
    if problem:
        sys.exit(f"no browser: {problem}")
    import nbformat
    from playwright.sync_api import sync_playwright

    path = [str(args.package.resolve()), os.environ.get("PYTHONPATH")]
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, path))
    if args.server == "course":
        config = [str(REPO / "tools" / "jupyter"), os.environ.get("JUPYTER_CONFIG_PATH")]
        os.environ["JUPYTER_CONFIG_PATH"] = os.pathsep.join(filter(None, config))
    with tempfile.TemporaryDirectory(prefix="dqlesson-bench-click-") as tmp:
        root, base = Path(tmp) / "root", Path(tmp) / "server"
        root.mkdir()
        nbformat.write(nbformat.from_dict(notebook(cases)), root / "bench.ipynb")
        server = bh.start_server("lab", root, base)
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=bh.chromium_path(), headless=True, args=bh.CHROMIUM_ARGS)
                context = browser.new_context(viewport={"width": 1280, "height": 900})
                bh.offline_routes(context)
                page = context.new_page()
                bh.watch_page(page)
                bh.open_lab_notebook(page, server, "bench.ipynb", timeout=120)
                bh.run_all_cells(page, timeout=600)
                rows = [measure(page, case, args.repeat) for case in cases]
                browser.close()
        finally:
            server.stop()
    print_rows(rows, server=args.server)
    return rows


if __name__ == "__main__":
    main()
