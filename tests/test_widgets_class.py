"""What a class meets (issue 26): panels that say what went wrong and what to change, typed values
put on the slider's grid, a Run that changes nothing still answering, progress for long runs,
and the projector scale reaching the widgets' layout."""
import math

import pytest

from dqlesson import drawing, widgets
from dqlesson.lessons.part1 import Slider
from dqlesson.widgets import part2, part3
from dqlesson.widgets.panel import Panel, Readout, panel_css, slider

NOTES = ("Out of reach", "Singular start", "Speeds blown up", "The long way round", "Unstable loop")


def _notes(panel):
    return [name for name in NOTES if f"<b>{name}</b>" in panel.message.value]


@pytest.mark.parametrize("objective, settings, expected", [
    ("translation", {}, []),                                           # the lesson's run: nothing to say
    ("pose", {}, []),
    ("translation", {"tx": 3.0, "ty": 3.0}, ["Out of reach", "Speeds blown up"]),
    ("translation", {"q2": 0.0, "q3": 0.0}, ["Singular start", "Speeds blown up"]),
    ("rotation", {"gamma": -3.14}, ["The long way round"]),
])
def test_part2_control_panel_says_what_went_wrong(objective, settings, expected):
    panel = part2.pose_control_panel(objective)
    try:
        for name, value in settings.items():
            panel.sliders[name].value = value
        panel.run_button.click()
        assert panel.error is None, panel.error
        found = _notes(panel)
        assert [n for n in expected if n not in found] == [], panel.message.value
        if not expected:
            assert found == [], panel.message.value
    finally:
        panel.close()


def test_part3_damping_panel_explains_the_singular_start():
    panel = part3.damping_panel()           # θᵢ(0) = 0, λ = 1: the lesson's run
    try:
        assert "Singular start" in _notes(panel) and "Speeds blown up" not in _notes(panel)
        assert "Damping costs accuracy" in panel.message.value
        panel.sliders["start"].value = math.pi / 12
        panel.sliders["damping"].value = 0.01
        panel.run_button.click()
        assert "Singular start" not in _notes(panel), panel.message.value
    finally:
        panel.close()


def test_a_typed_value_is_put_on_the_grid():
    s = slider(Slider(0.0, 20.0, 0.1, 5.0), "η")
    s.value = 13.88                         # typed into the readout
    assert s.value == pytest.approx(13.9, abs=1e-12)
    s.value = 13.9
    assert s.value == pytest.approx(13.9, abs=1e-12)


def test_a_live_panel_computes_with_the_snapped_value_once():
    seen = []
    gain = slider(Slider(1.0, 3.0, 0.5, 2.0), "gain")
    panel = Panel("demo", "demo", {"gain": gain}, [drawing.FigureView(figsize=(1, 1))], live=True,
                  compute=lambda v: seen.append(v["gain"]) or Readout([f"{v['gain']:g}"]), draw=lambda r: None)
    try:
        seen.clear()
        gain.value = 2.4
        assert seen == [2.5] and panel.message.value == "2.5"
    finally:
        panel.close()


def test_run_with_unchanged_settings_says_so():
    panel = widgets.closed_loop_panel()
    try:
        first = panel.message.value
        panel.run_button.click()
        assert "the same settings" in panel.message.value and panel.message.value.startswith(first)
        panel.sliders["eta"].value = panel.sliders["eta"].max
        panel.run_button.click()
        assert "the same settings" not in panel.message.value
    finally:
        panel.close()


def test_a_long_run_reports_its_progress():
    heard = []
    gain = slider(Slider(1.0, 3.0, 0.5, 2.0), "gain")

    def compute(values, progress):
        shown = progress.__self__           # the panel's report_progress: its bar and label
        for i in range(1, 4):
            progress(i / 3, f"{i} of 3")
            heard.append((shown.progress.value, shown.progress_label.value, shown.progress.layout.display))
        return Readout(["done"])

    panel = Panel("demo", "demo", {"gain": gain}, [drawing.FigureView(figsize=(1, 1))], compute=compute,
                  draw=lambda r: None)
    try:
        assert heard[0][:2] == (pytest.approx(1 / 3), "1 of 3") and heard[-1][:2] == (1.0, "3 of 3")
        assert {display for *_, display in heard} == {""}          # shown while the run goes
        assert panel.progress.layout.display == "none"             # and hidden after it
    finally:
        panel.close()


@pytest.mark.parametrize("scale, text", [(1.0, "14px"), (1.5, "21px")])
def test_the_scale_reaches_text_sliders_and_pictures(scale, text):
    previous = widgets.set_scale(scale)
    try:
        panel = widgets.closed_loop_panel()
        try:
            assert f"--jp-widgets-font-size: {text}" in panel_css(scale)
            assert f"dq-scale-{round(100 * scale)}" in panel.widget._dom_classes
            width = panel.figure.get_size_inches()[0] * panel.views[0].dpi
            assert panel.images[0].layout.width == f"{round(width)}px"
            assert next(iter(panel.sliders.values())).layout.width == f"{round(440 * scale)}px"
        finally:
            panel.close()
    finally:
        widgets.set_scale(previous)
