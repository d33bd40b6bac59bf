"""The lesson's numbers: the seed's facts, written out once more as a table, and the sliders' ranges.

A change to ``dqlesson/lessons/part1.py`` that breaks a fact of the original lesson (a default, a
range, a parameter of the loops) fails here; the table is deliberately not computed from
the module it checks.
"""
import dataclasses
import math

import pytest

from dqlesson.lessons import part1 as lesson

#: The seed's sliders: (name in lesson, low, high, default). Ranges the seed does not state are None.
SLIDER_FACTS = [
    ("FKM_THETA_SLIDER", -8, 8, -2.28),
    ("IKM_TX_SLIDER", -1, 1, 0.02),
    ("IKM_TY_SLIDER", -1, 1, -0.16),
    ("DKM_THETA_SLIDER", None, None, -3.15),
    ("DKM_THETA_DOT_SLIDER", None, None, 0.36),
    ("IDKM_THETA_SLIDER", None, None, -1.06),
    ("IDKM_VELOCITY_SLIDER[0]", None, None, -0.19),
    ("IDKM_VELOCITY_SLIDER[1]", None, None, 0.74),
    ("IDKM_VELOCITY_SLIDER[2]", None, None, -0.71),
    ("OPEN_LOOP_THETA0_SLIDER", -8, 8, -3.58),
    ("OPEN_LOOP_TD_DOT_SLIDER[0]", -5, 5, 3.29),
    ("OPEN_LOOP_TD_DOT_SLIDER[1]", -5, 5, 3.7),
    ("OPEN_LOOP_TD_DOT_SLIDER[2]", -5, 5, 3.5),
    ("CLOSED_LOOP_THETA0_SLIDER", -math.pi, math.pi, 1.38841),
    ("CLOSED_LOOP_TD_SLIDER[0]", -2, 2, 0.16),
    ("CLOSED_LOOP_TD_SLIDER[1]", -2, 2, -0.78),
]

#: The seed's fixed parameters: (name in lesson, value).
PARAMETER_FACTS = [
    ("L1", 1.0),
    ("TAU", 0.001),
    ("T_FINAL", 0.25),
    ("ETA", 200.0),
    ("THRESHOLD", 0.01),
    ("HOMEWORK_LENGTHS", (1.0, 1.0)),
    ("HOMEWORK_THETA0", (0.0, math.pi / 2)),
    ("HOMEWORK_TD", (0.0, 2.0, 0.0)),
]


def lookup(name):
    """``lesson.NAME`` or ``lesson.NAME[i]``."""
    base, _, index = name.partition("[")
    value = getattr(lesson, base)
    return value[int(index.rstrip("]"))] if index else value


def all_sliders():
    """Every Slider of Part 1's numbers (lessons.part1), alone or in a tuple, with its name."""
    for name in lesson.__all__:
        value = getattr(lesson, name)
        items = value if isinstance(value, tuple) else (value,)
        for i, item in enumerate(items):
            if isinstance(item, lesson.Slider):
                yield (f"{name}[{i}]" if isinstance(value, tuple) else name), item


@pytest.mark.parametrize("name,low,high,value", SLIDER_FACTS, ids=[f[0] for f in SLIDER_FACTS])
def test_sliders_keep_the_seeds_defaults_and_ranges(name, low, high, value):
    slider = lookup(name)
    assert slider.value == value
    if low is not None:
        assert slider.range == (low, high)


@pytest.mark.parametrize("name,value", PARAMETER_FACTS, ids=[f[0] for f in PARAMETER_FACTS])
def test_parameters_are_the_seeds(name, value):
    assert lookup(name) == value


def test_every_sliders_default_lies_in_its_range():
    sliders = dict(all_sliders())
    assert {f[0] for f in SLIDER_FACTS} <= set(sliders)
    for name, s in sliders.items():
        assert s.low <= s.value <= s.high and s.step > 0, name


def test_a_slider_refuses_a_default_outside_its_range_or_a_step_that_is_not_positive():
    with pytest.raises(ValueError, match="default must lie in its range"):
        lesson.Slider(-1.0, 1.0, 0.01, 1.5)
    with pytest.raises(ValueError, match="step be positive"):
        lesson.Slider(-1.0, 1.0, 0.0, 0.5)


def test_sliders_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        lesson.CLOSED_LOOP_THETA0_SLIDER.value = 0.0
