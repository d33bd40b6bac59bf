"""The private names of matplotlib that dqlesson.drawing reads, all in dqlesson/drawing/_compat.py:
a release that drops or changes one fails here, by name, not somewhere inside a panel."""
import ast
from pathlib import Path

import matplotlib
import pytest
from matplotlib.figure import Figure

from dqlesson.drawing import _compat

DRAWING = Path(_compat.__file__).parent


@pytest.mark.parametrize("loc, code", [("upper right", 1), ("upper left", 2), ("lower center", 8), ((0.1, 0.2), (0.1, 0.2))])
def test_legend_location_reads_where_the_legend_was_put(loc, code):
    ax = Figure().add_subplot()
    ax.plot([0, 1], label="a line")
    legend = ax.legend(loc=loc)
    assert hasattr(legend, "_loc"), f"matplotlib {matplotlib.__version__}: Legend._loc is gone; update _compat"
    assert _compat.legend_location(legend) == code


def test_the_grid_check_uses_public_tick_params():
    ax = Figure().add_subplot()
    assert ax.xaxis.get_tick_params("major").get("gridOn") is False
    ax.grid(True, which="both")
    assert all(axis.get_tick_params(kind)["gridOn"] for axis in (ax.xaxis, ax.yaxis) for kind in ("major", "minor"))


def private_attributes(path):
    """``obj._name`` attribute reads in a module, except on ``self``/``cls`` and the module's own."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return sorted({node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)
                   and node.attr.startswith("_") and not node.attr.startswith("__")
                   and not (isinstance(node.value, ast.Name) and node.value.id in {"self", "cls"})})


def test_no_other_drawing_module_reads_a_private_name_of_another_object():
    allowed = {"_compat", "_backgrounds", "_tiles", "_moving", "_updated", "_tiled", "_layout"}  # the view's own
    for path in sorted(DRAWING.glob("*.py")):
        if path.name == "_compat.py":
            continue
        reach = set(private_attributes(path)) - allowed
        assert not reach, f"{path.name} reads {sorted(reach)}: go through dqlesson/drawing/_compat.py"
