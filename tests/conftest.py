"""Unit tests draw off-screen: the Agg backend, set in this process only (the notebooks'
kernels under nbval and the browser tests' servers keep their own backend).

Shared fixtures: the lesson's robot and its two runs (open and closed loop, the lesson's
defaults from :mod:`dqlesson.lessons.part1`), ``close_figures`` for tests that let ``plot_*`` make
pyplot figures, and ``ok`` for panel tests (a panel that caught an exception fails the test).
"""
import matplotlib
import pytest

matplotlib.use("Agg")

from dqlesson.lessons import part1 as lesson  # noqa: E402  (after the backend is chosen)

#: The lesson's closed-loop target (tx, ty, 0) [m] and open-loop velocity (vx, vy, vz) [m/s].
_TD = lesson.CLOSED_LOOP_TD
_TD_DOT = lesson.OPEN_LOOP_VELOCITY


@pytest.fixture(scope="session")
def lesson_robot():
    """The lesson's 1-DoF robot, l1 = lesson.L1."""
    from dqlesson.planar import OneDofPlanarRobot

    return OneDofPlanarRobot(lesson.L1)


@pytest.fixture(scope="session")
def closed_run(lesson_robot):
    """The lesson's closed-loop run: θ(0) = 1.38841 rad to t_d = (0.16, −0.78, 0) m, η = 200 1/s."""
    from dqlesson.control import closed_loop_position_control

    return closed_loop_position_control(lesson_robot, lesson.CLOSED_LOOP_THETA0_SLIDER.value, _TD)


@pytest.fixture(scope="session")
def open_run(lesson_robot):
    """The lesson's open-loop run: θ(0) = −3.58 rad, ṫ_d = (3.29, 3.7, 3.5) m/s for 0.25 s."""
    from dqlesson.control import open_loop_velocity_control

    return open_loop_velocity_control(lesson_robot, lesson.OPEN_LOOP_THETA0_SLIDER.value, _TD_DOT)


@pytest.fixture
def close_figures():
    """Close the pyplot figures a test made (``plot_*`` with ``ax=None``)."""
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


def _shows_no_error(panel):
    """The panel caught no exception (a swallowed or displayed one fails the test); returns it."""
    assert panel.error is None, panel.error
    assert "Error" not in panel.message.value, panel.message.value
    return panel


@pytest.fixture
def ok():
    """``ok(panel)``: assert that the panel shows no error, return the panel."""
    return _shows_no_error


def _drive(panel, **values):
    """Move the panel's sliders to ``values`` (name=value), press Run controller if it has one,
    and check that it shows no error; returns the panel."""
    for name, value in values.items():
        panel.sliders[name].value = value
    if panel.run_button is not None:
        panel.run_button.click()
    return _shows_no_error(panel)


@pytest.fixture
def drive():
    """``drive(panel, name=value, ...)``: what a student does: sliders, then Run controller."""
    return _drive


# ---------------------------------------------------------------------- controller runs
import math  # noqa: E402

import numpy as np  # noqa: E402

#: The arrays of a Trajectory that ``same_run`` compares (None where a loop has no such field).
_RUN_ARRAYS = ("time", "theta", "theta_dot", "t", "t_dot", "td_dot", "td", "error", "final_theta")


def _assert_same_run(run, expected, atol=0.0):
    """``run`` is the run ``expected``: the same steps, stop and parameters, and every array
    bitwise equal (``atol=0``) or within ``atol``."""
    assert (run.iterations, run.converged) == (expected.iterations, expected.converged)
    assert (run.tau, run.eta, run.threshold, run.damping) == (expected.tau, expected.eta, expected.threshold,
                                                              expected.damping)
    for field in _RUN_ARRAYS:
        actual, wanted = getattr(run, field), getattr(expected, field)
        if wanted is None:
            assert actual is None, field
        elif atol:
            np.testing.assert_allclose(actual, wanted, rtol=0, atol=atol, err_msg=field)
        else:
            np.testing.assert_array_equal(actual, wanted, err_msg=field)


@pytest.fixture
def same_run():
    """``same_run(run, expected, atol=0)``: assert that two Trajectory objects are the same run."""
    return _assert_same_run


class _UserTwoLink:
    """A 2-link robot as a user writes it: no dqlesson base class and no ``dof``; ``fkm`` gives a
    numpy array (3,), ``translation_jacobian`` a list of lists (3 × 2)."""

    def __init__(self, l1, l2):
        self.l1, self.l2 = l1, l2

    def fkm(self, theta):
        a, b = theta
        return np.array([self.l1 * math.cos(a) + self.l2 * math.cos(a + b),
                         self.l1 * math.sin(a) + self.l2 * math.sin(a + b), 0.0])

    def translation_jacobian(self, theta):
        a, b = theta
        s, c = self.l2 * math.sin(a + b), self.l2 * math.cos(a + b)
        return [[-self.l1 * math.sin(a) - s, -s], [self.l1 * math.cos(a) + c, c], [0.0, 0.0]]


class _UserTwoLinkDQ(_UserTwoLink):
    """The same robot with ``fkm`` giving the translation as a pure quaternion, as the lesson does."""

    def fkm(self, theta):
        from dqlesson import i_, j_, k_

        x, y, z = super().fkm(theta)
        return x * i_ + y * j_ + z * k_


class _UserTwoLinkDQRobotics(_UserTwoLink):
    """The same robot with ``fkm`` giving the translation as a DQ Robotics ``DQ`` (pure quaternion)."""

    def fkm(self, theta):
        import dqrobotics

        x, y, z = super().fkm(theta)
        return dqrobotics.DQ([0.0, x, y, z])


@pytest.fixture(params=[_UserTwoLink, _UserTwoLinkDQ, _UserTwoLinkDQRobotics],
                ids=["fkm-array", "fkm-DQ", "fkm-dqrobotics-DQ"])
def user_robot(request):
    """A duck-typed 2-link robot with the homework's lengths (its ``fkm`` an array, a DQ or DQ Robotics' DQ)."""
    if request.param is _UserTwoLinkDQRobotics:
        pytest.importorskip("dqrobotics")
    return request.param(*lesson.HOMEWORK_LENGTHS)


class _FaultyRobot:
    """The homework's robot, except that ``method`` answers ``value`` from its call ``at`` on
    (each method is called once per step, so from step ``at``)."""

    def __init__(self, method, value, at):
        from dqlesson.planar import TwoDofPlanarRobot

        self.robot, self.method, self.value, self.at, self.calls = (
            TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS), method, value, at, 0)

    def _answer(self, name, theta):
        if name == self.method:
            self.calls += 1
            if self.calls > self.at:
                return self.value
        return getattr(self.robot, name)(theta)

    def fkm(self, theta):
        return self._answer("fkm", theta)

    def translation_jacobian(self, theta):
        return self._answer("translation_jacobian", theta)


@pytest.fixture
def faulty_robot():
    """``faulty_robot(method, value, at)``: the homework's robot whose ``method`` returns ``value``
    from step ``at`` on."""
    return _FaultyRobot


#: What starts a Jupyter kernel, a Jupyter server, a browser or a sandbox, or builds an environment (a venv,
#: the JupyterLite site): marked ``integration``, so that ``pytest -m "not integration"`` runs the rest alone.
#: A folder ("notebooks/": every notebook under nbval), a whole file, or one test of a file ("file::name",
#: every parametrization of it).
INTEGRATION = (
    "notebooks/", "tests/browser/", "tests/test_grade.py", "tests/test_grade_attacks.py", "tests/test_nbgrader.py",
    "tests/test_homework_notebook.py", "tests/test_jupyterlite.py", "tests/test_binder.py",
    "tests/test_grade_homework.py::test_a_homework_plugs_in_end_to_end_in_the_sandbox",
    "tests/test_part2_notebooks.py::test_a_student_works_the_homework_in_the_exercise_notebook",
    "tests/test_part3_notebooks.py::test_the_exercise_worked_from_the_solution_earns_every_point",
    "tests/test_part3_notebooks.py::test_the_unworked_exercise_earns_nothing_and_says_why",
    "tests/test_part3_notebooks.py::test_the_lessons_exercises_answered_in_the_notebook_pass",
    "tests/test_part3_homework.py::test_grader_records_in_the_kernel_and_judges_outside",
    "tests/test_widgets_memory.py::test_re_executing_the_cell_in_a_real_kernel",
)


#: What no CPU's float arithmetic can change (the sandbox and its limits, what the browser lays out, the
#: packaging): marked ``cpu_independent``. ``.ci/run`` runs the rest a second time under the stand-in CPU
#: (``-m "not cpu_independent"``): every unit test, every judge and every notebook's committed outputs
#: under nbval, which compute the numbers these tests only carry, grade or show.
CPU_INDEPENDENT = ("tests/browser/", "tests/test_grade.py", "tests/test_grade_attacks.py", "tests/test_grade_fence.py",
                   "tests/test_nbgrader.py", "tests/test_jupyterlite.py", "tests/test_binder.py",
                   "tests/test_widgets_memory.py::test_re_executing_the_cell_in_a_real_kernel")


def _covering(nodeid, entries):
    """The entry of ``entries`` (INTEGRATION's form) that covers the test ``nodeid``, or None."""
    path, _, name = nodeid.partition("::")
    name = name.split("[")[0]
    for entry in entries:
        file, _, test = entry.partition("::")
        if (path.startswith(file) if file.endswith("/") else path == file) and test in ("", name):
            return entry
    return None


#: The files that take longest, longest first (measured with ``--durations``): handed to the two
#: xdist workers first, alternately, so that neither ends the run with a long file of its own.
SLOW_FIRST = ("tests/test_grade_attacks.py", "tests/test_grade.py", "tests/browser/test_lesson_browser.py",
              "tests/test_nbgrader.py", "tests/browser/test_harness.py", "tests/test_widgets_memory.py",
              "notebooks/01_robot_control_basics.ipynb", "tests/browser/test_homework_browser.py",
              "notebooks/03_explorations.ipynb", "notebooks/solutions/02_homework_solution.ipynb",
              "tests/test_grade_record.py", "tests/test_jupyterlite.py", "tests/browser/test_jupyterlite_browser.py",
              "tests/browser/test_part3_browser.py", "tests/browser/test_part2_browser.py",
              "tests/browser/test_part4_browser.py", "tests/test_grade_homework.py",
              "tests/test_part3_notebooks.py", "tests/test_part2_notebooks.py",
              # each 3-8 min of one worker in a run at load 11-21 (tools/test_times.py), not listed before
              "tests/test_part3_homework.py", "tests/test_drawing_views.py", "tests/test_homework_controller.py",
              "tests/test_binder.py", "tests/test_homework_mistakes.py", "tests/test_part3_widgets.py",
              "tests/test_widgets_explorations.py",
              # about 100 s of one worker unloaded: nine constrained runs of 401 QP steps (the walls' ≈ 10 s each)
              "tests/test_part4_widgets.py",
              # homework 06b's class of students and its notebooks: runs of 1600 QP steps, about 5 s each
              "tests/test_part4_students.py", "notebooks/solutions/06b_homework_solution.ipynb")


@pytest.hookimpl(tryfirst=True)  # before -m and -k deselect
def pytest_collection_modifyitems(config, items):
    """Mark the tests INTEGRATION names (an entry naming a test its module does not define stops the
    run); slow files first (a stable sort: the order inside each file, which nbval needs, stays)."""
    modules = {}
    for item in items:
        if _covering(item.nodeid, INTEGRATION) is not None:
            item.add_marker(pytest.mark.integration)
        if _covering(item.nodeid, CPU_INDEPENDENT) is not None:
            item.add_marker(pytest.mark.cpu_independent)
        if getattr(item, "module", None) is not None:
            modules[item.nodeid.split("::")[0]] = item.module
    stale = [entry for entry in INTEGRATION + CPU_INDEPENDENT if "::" in entry and entry.split("::")[0] in modules
             and not hasattr(modules[entry.split("::")[0]], entry.split("::")[1])]
    if stale:
        raise pytest.UsageError(f"tests/conftest.py: INTEGRATION or CPU_INDEPENDENT names tests that do not exist: "
                               f"{stale}")
    rank = {path: i for i, path in enumerate(SLOW_FIRST)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(SLOW_FIRST)))
