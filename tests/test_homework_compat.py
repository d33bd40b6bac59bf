"""The private name of matplotlib the homework checks read, all in dqlesson/homework/_compat.py: a
release that drops or changes it fails here, by name, not inside a student's check."""
import ast
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt

from dqlesson.homework import _compat

HOMEWORK = Path(_compat.__file__).parent


def test_pyplot_keeps_its_figures_where_the_checks_read_them():
    from matplotlib import _pylab_helpers
    assert hasattr(_pylab_helpers, "Gcf") and hasattr(_pylab_helpers.Gcf, "figs"), \
        f"matplotlib {matplotlib.__version__}: _pylab_helpers.Gcf.figs is gone; update dqlesson/homework/_compat.py"
    plt.close("all")
    assert _compat.active_figure_number() is None and plt.get_fignums() == []     # none made by asking
    first, second = plt.figure(), plt.figure()
    try:
        assert _compat.active_figure_number() == second.number
        assert _compat.pyplot_figure(first.number) is first
        assert _compat.active_figure_number() == second.number                   # reading did not make it current
    finally:
        plt.close("all")


def test_no_other_homework_module_reads_matplotlib_privates():
    for path in sorted(HOMEWORK.glob("*.py")):
        if path.name == "_compat.py":
            continue
        names = {node.value for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
                 if isinstance(node, ast.Constant) and isinstance(node.value, str) and "matplotlib._" in node.value}
        assert not names, f"{path.name} names {sorted(names)}: go through dqlesson/homework/_compat.py"
