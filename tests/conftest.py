"""Unit tests draw off-screen: the Agg backend, set in this process only (the notebooks'
kernels under nbval and the browser tests' servers keep their own backend).

Shared fixtures: the lesson's robot and its two runs (open and closed loop, the lesson's
defaults from :mod:`dqlesson.lesson`), ``close_figures`` for tests that let ``plot_*`` make
pyplot figures, and ``ok`` for panel tests (a panel that caught an exception fails the test).
"""
import matplotlib
import pytest

matplotlib.use("Agg")

from dqlesson import lesson  # noqa: E402  (after the backend is chosen)

#: The lesson's closed-loop target (tx, ty, 0) [m] and open-loop velocity (vx, vy, vz) [m/s].
_TD = (*(s.value for s in lesson.CLOSED_LOOP_TD), 0.0)
_TD_DOT = tuple(s.value for s in lesson.OPEN_LOOP_TD_DOT)


@pytest.fixture(scope="session")
def lesson_robot():
    """The lesson's 1-DoF robot, l1 = lesson.L1."""
    from dqlesson.robots import OneDofPlanarRobot

    return OneDofPlanarRobot(lesson.L1)


@pytest.fixture(scope="session")
def closed_run(lesson_robot):
    """The lesson's closed-loop run: θ(0) = 1.38841 rad to t_d = (0.16, −0.78, 0) m, η = 200 1/s."""
    from dqlesson.control import closed_loop_position_control

    return closed_loop_position_control(lesson_robot, lesson.CLOSED_LOOP_THETA0.value, _TD)


@pytest.fixture(scope="session")
def open_run(lesson_robot):
    """The lesson's open-loop run: θ(0) = −3.58 rad, ṫ_d = (3.29, 3.7, 3.5) m/s for 0.25 s."""
    from dqlesson.control import open_loop_velocity_control

    return open_loop_velocity_control(lesson_robot, lesson.OPEN_LOOP_THETA0.value, _TD_DOT)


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
