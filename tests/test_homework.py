"""The homework checks' machinery: the report, calling student code, reading values, watching a
plot, the package's names. The checks tried on students' answers are in
``test_homework_robot_class.py`` (part 1), ``test_homework_controller.py`` (part 2) and
``test_homework_notebook.py`` (through the exercise notebook)."""
import signal
from pathlib import Path
import subprocess
import sys

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy

from dqlesson import DQ, i_, j_, vec3
from dqlesson import checks, homework
from dqlesson.homework import fault, figures, origin, report, values



# ---------------------------------------------------------------------- the report
def test_report_text_and_html():
    r = report.CheckReport("Checking a hand-made report")
    r.add("fkm", report.PASSED, "right")
    r.add("plot", report.NOT_TESTED, "needs <fkm>")
    assert not r.passed and r.status("plot") == "not tested" and r.message("fkm") == "right"
    assert str(r).splitlines()[0] == "Checking a hand-made report: some checks failed"
    html = r._repr_html_()
    assert "<table>" in html and "needs &lt;fkm&gt;" in html and "– not tested" in html


def test_showing_a_report_never_raises(monkeypatch, capsys):
    import IPython.display

    def broken(*args, **kwargs):
        raise RuntimeError("no display here")

    monkeypatch.setattr(IPython.display, "display", broken)
    r = report.CheckReport("Checking")
    r.add("part", report.PASSED, "fine")
    report.show(r)
    assert "Checking: all checks passed" in capsys.readouterr().out


def test_numbers_are_written_with_six_digits_and_zero_for_noise():
    assert report.number_text(1e-17) == "0" and report.number_text(2.96e-5) == "2.96e-05"
    assert report.matrix_text([[1, 2], [3, 4]]) == "[1, 2; 3, 4]" and report.vector_text([[1], [2]]) == "(1, 2)"


# ---------------------------------------------------------------------- calling student code
def test_call_turns_exceptions_and_exits_into_text():
    assert fault.call(int, "12") == (True, 12)
    assert fault.call(sys.exit, 3) == (False, "raised SystemExit: 3")
    ok, text = fault.call(lambda: 1 / 0)
    assert not ok and text == "raised ZeroDivisionError: division by zero"
    ok, text = fault.call(lambda: (_ for _ in ()).throw(ValueError("x" * 500)))
    assert len(text) < 200 and text.endswith("...")


def test_without_setitimer_the_time_limit_lets_the_call_run(monkeypatch):
    monkeypatch.delattr(signal, "setitimer")          # as in Pyodide / JupyterLite
    assert fault.call(lambda: sum(range(1000))) == (True, 499500)


def test_the_time_budget_stops_calling_once_spent():
    with fault.time_budget(0.0):
        ok, text = fault.call(int, "1")
    assert not ok and text.startswith("was not called")
    with fault.time_budget(10.0):
        assert fault.call(int, "1") == (True, 1)
    assert fault._deadline[0] is None


def test_dqlesson_objects_are_told_apart():
    from dqlesson.control import closed_loop_position_control
    from dqlesson.planar import TwoDofPlanarRobot

    run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), [0, 1.5], [0, 1.9, 0], max_iterations=3)
    assert origin.dqlesson_origin(run) == "dqlesson.control_core"   # Trajectory lives below both controllers
    assert origin.dqlesson_origin(TwoDofPlanarRobot.l1) == "dqlesson.planar"
    assert origin.dqlesson_origin(np.zeros(2)) is None and origin.dqlesson_origin(3) is None


# ---------------------------------------------------------------------- values, not representations
@pytest.mark.parametrize("value", [[1.0, 2.0, 0.0], np.array([[1.0], [2.0], [0.0]]), (1, 2, 0),
                                   sympy.Matrix([1, 2, 0]), i_ + 2 * j_, [sympy.Float(1), sympy.Integer(2), 0],
                                   DQ([0, sympy.Float(1.0), 2, 0])])
def test_a_translation_is_read_from_any_form(value):
    t, problem = values.read_translation(value)
    assert problem is None and np.array_equal(t, [1.0, 2.0, 0.0])


def test_the_dq_robotics_dq_is_read_too():
    dqrobotics = pytest.importorskip("dqrobotics")
    t, problem = values.read_translation(dqrobotics.DQ([0, 1, 2, 0]))
    assert problem is None and np.array_equal(t, [1, 2, 0])


def test_symbols_are_named_not_taken_for_numbers():
    theta = sympy.Symbol("theta1")
    _, problem = values.read_translation([sympy.cos(theta), 0, 0])
    assert "holds symbols (theta1)" in problem
    _, problem = values.read_translation(DQ([0, sympy.cos(theta), 0, 0]))
    assert problem.startswith("returned a dual quaternion that holds symbols (theta1)")


def test_jacobians_are_read_from_any_form_and_a_transpose_is_named():
    J = np.arange(6.0).reshape(3, 2)
    for value in (J.tolist(), J.reshape(1, 3, 2), sympy.Matrix(J)):
        got, problem = values.jacobian_of(value)
        assert problem is None and np.array_equal(got, J)
    assert "the transpose" in values.jacobian_of(J.T, J)[1]
    assert "transposed?" in values.jacobian_of(J.T, J + 1)[1]


def test_stored_lengths_through_attributes_properties_or_lengths():
    class P:
        l1 = property(lambda self: 2.0)
        l2 = property(lambda self: np.float64(3.0))

    class L:
        lengths = (sympy.Float(2.0), 3)

    assert values.stored_lengths(P()) == (2.0, 3.0, "l1, l2")
    assert values.stored_lengths(L()) == (2.0, 3.0, "lengths")
    assert values.stored_lengths(object()) is None


# ---------------------------------------------------------------------- watching a plot
def test_watch_finds_segments_in_the_fresh_figure_and_closes_it():
    with figures.watch_drawing() as watch:
        plt.plot([0, 1, 1], [0, 0, 1])
        drawing = watch.drawing()
    assert plt.get_fignums() == []
    assert drawing.has_segment((0, 0), (1, 0), 1e-9) and drawing.has_segment((1, 1), (1, 0), 1e-9)
    assert not drawing.has_segment((0, 0), (1, 1), 1e-9)          # the line goes round, not straight there
    assert drawing.visible((1, 1), 1e-9) and not drawing.visible((5, 5), 1e-9)


def test_watch_reads_returned_figures_built_without_pyplot():
    fig = matplotlib.figure.Figure()
    fig.add_subplot().scatter([0.5], [0.25])
    with figures.watch_drawing() as watch:
        drawing = watch.drawing(fig)
    assert drawing.has_point((0.5, 0.25), 1e-9) and not drawing.paths


# ---------------------------------------------------------------------- the package
def test_old_module_name_gives_the_same_checks():
    for name in homework.__all__:
        assert getattr(checks, name) is getattr(homework, name)


def test_importing_the_checks_loads_no_matplotlib():
    code = "import sys, dqlesson.checks; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


# ---------------------------------------------------------------------- one contract between part 1 and part 2
EXERCISE = Path(__file__).resolve().parents[1] / "notebooks" / "02_homework.ipynb"

#: The skeleton's TODOs, filled as the exercise asks (in terms of the lines written for the student).
FILLED = {"error = ...": "error = t - t_d",
          "theta_dot = ...": "theta_dot = -eta * np.linalg.pinv(J) @ vec3(error)",
          "# TODO 3": "if previous_error is not None and np.linalg.norm(vec3(error - previous_error)) / tau <= threshold:\n"
                      "        break"}


def skeleton_filled():
    """The exercise's part 2 cell with its TODOs written and its `break` removed."""
    import nbformat

    cells = nbformat.read(EXERCISE, as_version=4).cells
    cell = next(c for c in cells if c.cell_type == "code" and "theta_history = [theta]" in c.source)
    given = next(c for c in cells if "given" in c.metadata.get("tags", []))       # theta0, td: the task's values
    lines = given.source.splitlines()
    for line in cell.source.splitlines():
        body = line.strip()
        if body.startswith("break"):
            continue
        start = next((todo for todo in FILLED if body.startswith(todo)), None)
        lines.append(line if start is None else line[:len(line) - len(line.lstrip())] + FILLED[start])
    return "\n".join(lines)


def translation_forms():
    """What fkm may return, as part 1 accepts it: ``name -> (t as a DQ) -> the student's form``."""
    forms = {"DQ": lambda t: t, "list": lambda t: list(vec3(t)), "tuple": lambda t: tuple(vec3(t)),
             "numpy row": lambda t: vec3(t), "numpy column": lambda t: vec3(t).reshape(3, 1),
             "numpy (1, 3)": lambda t: vec3(t).reshape(1, 3), "sympy column": lambda t: sympy.Matrix(vec3(t)),
             "sympy row": lambda t: sympy.Matrix(vec3(t)).T}
    try:
        from dqrobotics import DQ as RoboticsDQ
        forms["DQ Robotics"] = lambda t: RoboticsDQ(list(t.vec8()))
    except ImportError:
        pass
    return forms


JACOBIAN_FORMS = {"numpy": lambda J: J, "lists": lambda J: J.tolist(), "(1, 3, 2)": lambda J: J.reshape(1, 3, 2),
                  "sympy": lambda J: sympy.Matrix(J)}


@pytest.mark.parametrize("jacobian_form", JACOBIAN_FORMS)
@pytest.mark.parametrize("fkm_form", translation_forms())
def test_every_form_part_1_accepts_runs_in_the_part_2_skeleton(fkm_form, jacobian_form):
    from dqlesson.lessons import part1 as lesson
    from dqlesson.homework import two_dof_planar_robot_report

    from .students import Student

    class Robot(Student):
        def fkm(self, theta):
            return translation_forms()[fkm_form](super().fkm(theta))

        def translation_jacobian(self, theta):
            return JACOBIAN_FORMS[jacobian_form](super().translation_jacobian(theta))

    if jacobian_form == "numpy" or fkm_form == "DQ":       # part 1 once for each form of either method
        report = two_dof_planar_robot_report(Robot)
        assert report.status("fkm") == report.status("translation_jacobian") == "passed", str(report)
    namespace = {"TwoDofPlanarRobot": Robot}
    exec("import math\nimport numpy as np\nfrom dqlesson import DQ, E_, i_, j_, k_, translation, vec3\n"
         "from dqlesson.homework.values import as_jacobian, as_translation", namespace)
    exec(skeleton_filled(), namespace)
    history = namespace["theta_history"]
    reached = Student(*lesson.HOMEWORK_LENGTHS).fkm(history[-1]).vec3()
    assert 10 < len(history) < 10_000 and np.linalg.norm(reached - np.array(lesson.HOMEWORK_TD)) < 1e-3


def test_the_readers_say_what_is_wrong_as_part_1_does():
    with pytest.raises(ValueError, match=r"fkm returned None \(is the `return` still missing\?\)"):
        values.as_translation(None)
    with pytest.raises(ValueError, match=r"translation_jacobian returned shape \(2, 3\): transposed\?"):
        values.as_jacobian(np.zeros((2, 3)))


def test_while_a_plot_is_watched_a_kernel_displays_nothing(monkeypatch):
    import IPython

    class Publisher:
        shown = []

        def publish(self, data, **kwargs):
            self.shown.append(data)

    shell = type("Shell", (), {"display_pub": Publisher()})()
    monkeypatch.setattr(IPython, "get_ipython", lambda: shell)
    with figures.watch_drawing():
        shell.display_pub.publish({"image/png": "the check's robot"})
    shell.display_pub.publish({"text/plain": "the student's own output"})
    assert Publisher.shown == [{"text/plain": "the student's own output"}]


def test_a_figure_shown_then_closed_counts_one_closed_unshown_not_and_the_students_figure_stays():
    mine = plt.figure()
    try:
        with figures.watch_drawing() as watch:
            plt.plot([0, 1], [0, 2])
            plt.show()
            plt.close()
            plt.close(mine.number)                     # the student's own figure: left open
            fig, ax = plt.subplots()
            ax.plot([3], [4], "o")
            plt.close(fig)                               # closed unshown: a notebook never shows it
            drawing = watch.drawing()
        assert drawing.has_segment((0, 0), (1, 2), 1e-9) and not drawing.has_point((3, 4), 1e-9)
        assert drawing.hidden == 1
        assert plt.get_fignums() == [mine.number]
    finally:
        plt.close(mine)


def _names(module):
    """The names a homework reads in the student's namespace (those that count as missing when undefined)."""
    from dqlesson.homework import part1, part2, part3, part4
    return {part1: [part1.ROBOT_NAME, part1.HISTORY_NAME],
            part2: [part2.CLASS_NAME, *part2.HISTORY_NAMES.values()],
            part3: [n[k] for n in part3.NAMES.values() for k in ("error", "control")] + [part3.PLOT_NAME],
            part4: [part4.CLASS_NAME, *part4.GAIN_NAMES, *part4.FUNCTION_NAMES, *part4.HISTORY_NAMES.values(),
                    part4.PLOT_NAME]}[module]


@pytest.mark.parametrize("key", ["part1", "part2", "part3", "part4"])
def test_none_is_not_answered_and_a_name_left_out_is_missing_in_every_homework(key):
    """The same skeleton reads alike in every homework: a name the skeleton sets to None is "not answered yet"
    (not tested: no points, never a failure, not "missing cells"); a name not defined at all is missing."""
    import importlib
    module = importlib.import_module(f"dqlesson.homework.{key}")
    names = _names(module)
    unanswered = module.HOMEWORK.check(dict.fromkeys(names), 0)
    assert unanswered.missing == [] and sum(unanswered.points.values()) == 0
    statuses = {status for r in unanswered.reports for _, status, _ in r.rows}
    assert report.FAILED not in statuses and report.NOT_TESTED in statuses, [str(r) for r in unanswered.reports]
    left_out = module.HOMEWORK.check({}, 0)
    assert sorted(left_out.missing) == sorted(names) and sum(left_out.points.values()) == 0
