r"""A serial DH manipulator seen from above: links, joints, the effector frame and a target frame.

Positions come from :func:`dqlesson.robotics.frame_translations` and poses from the robot's
``fkm``; a frame's axes are its rotation applied to î and ĵ. :func:`plot_serial_arm` returns
a :class:`SerialArmArtist`, which moves the drawing to new joint values in place (for animations).

>>> from matplotlib.figure import Figure
>>> from dqlesson.robotics import planar_robot_dh, i_, j_
>>> arm = plot_serial_arm(planar_robot_dh([1, 1, 1]), [0.0, 0.0, 0.0], Figure().add_subplot(), target=1.25 * i_ + 1.25 * j_)
>>> arm.links.get_xydata().tolist()      # from the base to the end effector
[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]
>>> arm.target[0].get_xydata()[0].tolist()   # the target frame's x axis starts at t_d
[1.25, 1.25]
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..dq import DQ, E_, Ad, i_, is_pure_quaternion, is_unit, j_, rotation, translation
from ..robotics import frame_translations, link_end_translations
from .views import grid, new_axes

__all__ = ["plot_serial_arm", "SerialArmArtist", "frame_axes", "AXIS_COLORS", "SerialArm", "ArmRun", "arm_run",
           "planar_angle"]

#: The colours of a frame's x and y axes.
AXIS_COLORS = ("tab:red", "tab:green")


def _as_pose(x, name):
    """A unit DQ from a pose (a unit DQ or its vec8) or a translation (a pure quaternion or its vec4)."""
    if not isinstance(x, DQ):
        values = np.asarray(x, dtype=float).ravel()
        if values.size not in (4, 8):
            raise ValueError(f"{name} must be a pose (a unit DQ or vec8 of one) or a translation (a pure quaternion "
                             f"or vec4 of one), got {x!r}")
        x = DQ(values)
    if is_pure_quaternion(x):
        return 1 + E_ * x / 2
    if not is_unit(x):
        raise ValueError(f"{name} must be a unit dual quaternion (a pose) or a pure quaternion (a translation), "
                         f"got {x!r}")
    return x


def frame_axes(x, length):
    """The origin (2,) and the tips (2, 2) of a frame's x and y axes of ``length`` [m], seen from above.

    >>> from dqlesson.dq import k_
    >>> origin, tips = frame_axes(k_, 1.0)          # a half turn about z
    >>> origin.tolist(), tips.round(12).tolist()
    ([0.0, 0.0], [[-1.0, 0.0], [0.0, -1.0]])
    """
    r = rotation(x)
    origin = translation(x).vec3()[:2]
    tips = np.array([origin + length * Ad(r, axis).vec3()[:2] for axis in (i_, j_)])
    return origin, tips


def _reach(robot):
    """An upper bound of how far the arm reaches from its base [m] (prismatic joints counted at their d)."""
    return float(np.sum(np.abs(robot.get_as())) + np.sum(np.abs(robot.get_ds())))


def _set_limits(ax, limits, reach):
    if limits is None:
        limits = 1.1 * reach if reach > 0 else 1.0
    if np.ndim(limits) == 0:
        (x0, x1), (y0, y1) = (-limits, limits), (-limits, limits)
    else:
        (x0, x1), (y0, y1) = limits
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    grid(ax)
    return max(x1 - x0, y1 - y0)


class SerialArmArtist:
    """What :func:`plot_serial_arm` drew: ``ax``; ``links`` (one line through the base, every joint and the
    end effector), ``joints`` (the joint markers), ``base``; ``effector`` and ``target`` (each the lines of a
    frame's x and y axes; ``target`` is () without one); ``artists``, all of them; ``positions`` (n + 1, 3).
    :meth:`set_q` moves the arm and its effector frame in place."""

    def __init__(self, robot, ax, links, joints, base, effector, target, axis_length):
        self.robot, self.ax, self.links, self.joints, self.base = robot, ax, links, joints, base
        self.effector, self.target, self.axis_length = tuple(effector), tuple(target), axis_length
        self.artists = (links, joints, base, *self.effector, *self.target)
        self.positions = None

    def set_q(self, q):
        """Move the drawing to joint values ``q`` (n,); returns the frame positions (n + 1, 3) [m]."""
        p = self.positions = frame_translations(self.robot, q)
        self.links.set_data(p[:, 0], p[:, 1])
        self.joints.set_data(p[:-1, 0], p[:-1, 1])
        origin, tips = frame_axes(self.robot.fkm(q), self.axis_length)
        for line, tip in zip(self.effector, tips):
            line.set_data([origin[0], tip[0]], [origin[1], tip[1]])
        return p


def _draw_frame(ax, x, length, **style):
    origin, tips = frame_axes(x, length)
    return [ax.plot([origin[0], tip[0]], [origin[1], tip[1]], color=color, solid_capstyle="round", **style)[0]
            for tip, color in zip(tips, AXIS_COLORS)]


def plot_serial_arm(robot, q, ax=None, *, target=None, limits=None, color="tab:gray", title=None):
    """Draw a DH manipulator from above (its xy-plane): links, joints, the effector frame, a target frame.

    Parameters
    ----------
    robot : dqlesson.robotics.DQ_SerialManipulatorDH
        With a numeric DH table.
    q : sequence of n floats
        Joint values [rad or m].
    ax : matplotlib Axes, optional
        Where to draw (a new pyplot figure when None).
    target : DQ or array, optional
        A pose x_d (a unit DQ, or its vec8), drawn as a dashed frame; a translation t_d (a pure
        quaternion, or its vec4) is drawn as the frame 1 + ½ε t_d.
    limits : float or ((x0, x1), (y0, y1)), optional
        The view [m]: [−limits, limits] on both axes, or the two ranges (default: 1.1 times the reach).
    color : matplotlib colour
        Of the links.
    title : str, optional
        The axes' title (default "n-joint arm, top view").

    Returns
    -------
    SerialArmArtist
        The lines drawn (links, joints, base, the frames' axes), movable with ``set_q``.

    Raises
    ------
    ValueError
        For a target that is neither a pose nor a translation (and the robot's own checks of ``q``).
    """
    (ax,) = new_axes(ax)
    target_pose = None if target is None else _as_pose(target, "target")
    span = _set_limits(ax, limits, _reach(robot))
    axis_length = 0.08 * span
    links = ax.plot([], [], "-", color=color, lw=4, solid_capstyle="round", zorder=2)[0]
    joints = ax.plot([], [], "o", color="black", ms=6, mfc="white", zorder=3)[0]
    base = ax.plot([0], [0], "s", color="black", ms=9, zorder=4)[0]
    effector = _draw_frame(ax, DQ(1), axis_length, lw=2.5, zorder=5)
    drawn_target = () if target_pose is None else _draw_frame(ax, target_pose, axis_length * 1.4, lw=1.5, ls="--",
                                                               zorder=1)
    artist = SerialArmArtist(robot, ax, links, joints, base, effector, drawn_target, axis_length)
    artist.set_q(q)
    ax.set_title(title if title is not None else f"{robot.get_dim_configuration_space()}-joint arm, top view")
    return artist


# ---------------------------------------------------------------------- a DH arm in the planar drawings
class SerialArm:
    """A serial manipulator as the planar drawings see it: ``dof``, ``reach`` and
    ``joint_positions(q)`` (the base and every frame's translation, (n + 1, 3) [m]).

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
    reach : float
        The distance the drawings must show [m] (for lesson 7's arm, 7).
    effector : bool
        True: the drawings end at the robot's end effector (a tool set with ``set_effector``, lesson 8's
        shaft), one point after the last link's frame; False (default): at the last link's frame.
    """

    def __init__(self, robot, reach, *, effector=False):
        self.robot, self.reach, self.effector = robot, float(reach), bool(effector)
        self.dof = robot.get_dim_configuration_space()

    def joint_positions(self, q):
        """(n + 1, 3): the base and each link frame's translation at ``q`` [m]; with ``effector``,
        (n + 2, 3): the end effector's translation after them."""
        frames = frame_translations(self.robot, q)
        if not self.effector:
            return frames
        return np.vstack([frames, translation(self.robot.fkm(q)).vec3()])


@dataclasses.dataclass(frozen=True)
class ArmRun:
    """A run of a serial arm in the form the course's animations read: ``theta`` (N, n) the
    joint values, ``t`` (N, 3) the end effector, ``time`` (N,), ``td`` (3,) the target (or None);
    ``run`` the :class:`~dqlesson.robotics.PseudoinverseRun` it came from; ``phi`` (N,) the end
    effector's rotation angle about z [rad] when asked for (:func:`arm_run`), else None."""

    theta: np.ndarray
    t: np.ndarray
    time: np.ndarray
    td: np.ndarray
    run: object
    phi: np.ndarray = None

    @property
    def iterations(self):
        """The number of samples N."""
        return len(self.time)


def arm_run(arm, run, td=None, *, angles=False):
    """An :class:`ArmRun` of a single (not batched) run of ``arm`` (a :class:`SerialArm`) towards
    ``td`` (x, y[, z]) [m] or None; with ``angles``, the end effector's angle about z at every sample
    (a planar arm's, from its pose)."""
    Q = np.asarray(run.q, dtype=float)
    t = (link_end_translations(arm.robot, Q)[0][:, -1, 1:] if arm.effector else frame_translations(arm.robot, Q)[:, -1])
    phi = np.array([planar_angle(arm.robot.fkm(q)) for q in run.q]) if angles else None
    return ArmRun(theta=np.asarray(run.q), t=t, time=np.asarray(run.time),
                  td=None if td is None else np.asarray(td, dtype=float), run=run, phi=phi)


def planar_angle(x):
    """The rotation angle about z [rad], in (−π, π], of a planar pose ``x`` (a unit DQ whose rotation is about z).

    ``r = cos(φ/2) + k̂ sin(φ/2)`` and ``−r`` are the same rotation: the angle is read from the one whose real
    part is ≥ 0, so that φ/2 is in [−π/2, π/2].

    >>> from dqlesson.robotics import planar_robot_dh
    >>> [round(planar_angle(planar_robot_dh([1, 1]).fkm([a, a])), 6) for a in (0.5, 2.0, 3.5)]
    [1.0, -2.283185, 0.716815]
    """
    w, z = float(rotation(x).q[0]), float(rotation(x).q[3])
    if w < 0 or (w == 0 and z < 0):          # −r: the same rotation, its half angle in (−π/2, π/2]
        w, z = -w, -z
    return 2 * math.atan2(z, w)
