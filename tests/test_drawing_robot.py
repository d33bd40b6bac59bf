"""dqlesson.drawing.robot: robot lines end at the FKM, arrows equal J θ̇, IK pictures show both
solutions. Expected values come from the lesson's formulas, not from the code."""
import math

import numpy as np
import pytest
from matplotlib.figure import Figure

from dqlesson import drawing
from dqlesson.lessons import part1 as lesson
from dqlesson.planar import OneDofPlanarRobot, TwoDofPlanarRobot

pytestmark = pytest.mark.usefixtures("close_figures")


def test_robot_line_ends_at_the_end_effector():
    ax = drawing.plot_robot(TwoDofPlanarRobot(1.0, 0.5), [0.3, 0.4])
    x, y = ax.lines[0].get_data()
    assert x[-1] == pytest.approx(math.cos(0.3) + 0.5 * math.cos(0.7))
    assert y[-1] == pytest.approx(math.sin(0.3) + 0.5 * math.sin(0.7))
    assert ax.get_xlim() == (-lesson.PLOT_LIMITS, lesson.PLOT_LIMITS)


def test_robot_artist_moves_the_drawing(lesson_robot):
    ax = Figure().add_subplot()
    artist = drawing.RobotArtist(lesson_robot, 0.0, ax)
    n = len(ax.lines)
    artist.set_theta(2.0)
    assert len(ax.lines) == n  # moved, not drawn again
    assert artist.links.get_xydata()[-1] == pytest.approx([math.cos(2.0), math.sin(2.0)])
    assert artist.end_effector.get_xydata()[0] == pytest.approx([math.cos(2.0), math.sin(2.0)])


def test_velocity_arrow_is_jacobian_times_theta_dot_and_moves():
    robot, theta1, theta1_dot = OneDofPlanarRobot(1.5), lesson.DKM_THETA_SLIDER.value, lesson.DKM_THETA_DOT_SLIDER.value
    arrow = drawing.plot_velocity_arrow(robot, theta1, robot.translation_jacobian(theta1) @ [theta1_dot])
    start, tip = np.array(arrow.xyann), np.array(arrow.xy)
    assert start == pytest.approx([1.5 * math.cos(theta1), 1.5 * math.sin(theta1)])
    assert tip - start == pytest.approx([-1.5 * math.sin(theta1) * theta1_dot, 1.5 * math.cos(theta1) * theta1_dot])
    assert drawing.move_arrow(arrow, (1.0, 2.0, 0.0), (0.5, -1.0, 9.0)) is arrow  # z is not drawn
    assert (arrow.xyann, arrow.xy) == ((1.0, 2.0), (1.5, 1.0))
    with pytest.raises(ValueError, match="3 components"):
        drawing.plot_velocity_arrow(robot, theta1, [1, 2])


def test_problem_definition_labels_every_joint_and_link():
    ax = drawing.plot_problem_definition(TwoDofPlanarRobot(1.0, 0.7), (0.5, 0.6))
    texts = {t.get_text() for t in ax.texts}
    assert {r"$\theta_1$", r"$\theta_2$", r"$l_1$", r"$l_2$", r"$\mathcal{F}_W$", "end effector"} <= texts


def test_ikm_picture_shows_the_solution_solid_and_the_other_faint(lesson_robot):
    ax = drawing.plot_ikm(lesson_robot, "tx", 0.5, math.pi / 3, -math.pi / 3, Figure().add_subplot())
    (faint,) = [line for line in ax.lines if line.get_label() == "other solution"]
    (solid,) = [line for line in ax.lines if line.get_label() == "solution"]
    assert faint.get_alpha() == 0.25 and faint.get_xydata()[-1] == pytest.approx([0.5, -math.sqrt(0.75)])
    assert solid.get_alpha() is None and solid.get_xydata()[-1] == pytest.approx([0.5, math.sqrt(0.75)])
    assert ax.lines[0].get_xdata() == pytest.approx([0.5, 0.5])  # the chosen coordinate, a vertical line
    assert "arccos" in ax.get_title()


def test_ikm_picture_beyond_the_reach_has_a_note_and_no_robot(lesson_robot):
    ax = drawing.plot_ikm(lesson_robot, "ty", 1.2, None, None, Figure().add_subplot())
    assert ax.get_title() == "by ty: no solution"
    assert "out of reach" in ax.texts[0].get_text()
    assert len(ax.lines) == 2  # the dotted ty line and the base


def test_a_short_arrow_keeps_a_head_shorter_than_itself():
    ax = Figure(dpi=100).add_subplot()
    ax.set_xlim(-2, 2), ax.set_ylim(-2, 2)
    robot = OneDofPlanarRobot(1.0)
    long_arrow = drawing.plot_velocity_arrow(robot, 0.0, [0.0, 1.0, 0.0], ax)
    short = drawing.plot_velocity_arrow(robot, 0.0, [0.0, 0.05, 0.0], ax)
    start, tip = ax.transData.transform([short.xyann, short.xy])
    length_pt = np.hypot(*(tip - start)) * 72 / ax.figure.dpi
    # each draw sets the patch's scale anew (as every panel's render does): a head as long as the arrow
    # drawn with it turned inside out, pointing back (the IDKM panel's realised J J⁺ v was so)
    ax.figure.draw_without_rendering()
    assert short.arrow_patch.get_mutation_scale() <= length_pt / 1.5 + 1e-9  # the head a third of it at most
    assert long_arrow.arrow_patch.get_mutation_scale() == drawing.robot.ARROW_HEAD  # a long one keeps its head
    drawing.move_arrow(short, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert short.arrow_patch.get_mutation_scale() == drawing.robot.ARROW_HEAD


def test_robot_artist_owns_its_lines():
    ax = Figure().add_subplot()
    ax.plot([0, 1], [5, 5])  # something drawn before: the artist does not count lines
    artist = drawing.RobotArtist(TwoDofPlanarRobot(1.0, 0.5), [0.0, 0.0], ax)
    assert artist.links.get_xydata()[-1] == pytest.approx([1.5, 0.0])
    assert artist.joints.get_xydata().tolist() == [[1.0, 0.0]] and artist.base.get_xydata().tolist() == [[0.0, 0.0]]
    assert set(artist.artists) == {artist.links, artist.joints, artist.base, artist.end_effector}
