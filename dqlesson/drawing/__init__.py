r"""Drawing: robots, velocity arrows, runs, the explorations' maps, off-screen figure views.

The only part of the package that draws with matplotlib, and it imports matplotlib only when
something is drawn (importing :mod:`dqlesson.drawing` imports no matplotlib; the one other importer
is :mod:`dqlesson.homework.figures`, which loads pyplot to watch what a student's ``plot`` draws).
Every ``plot_*`` function is ``plot_*(data, ax=None, *, options)`` — ``ax`` one axes or, for a
figure of several plots, a sequence of them (None: a new pyplot figure) — and returns what it drew:
the axes for a figure of plots, the artist (or artists) for one mark drawn into given axes, as
each docstring says (``plot_run_summary`` draws into a figure, or a new off-screen view).
Positions come from ``robot.joint_positions`` and velocities from the controllers' runs: nothing
here computes kinematics.

* :mod:`~dqlesson.drawing.robot` — the robot, its velocity arrows, the problem definition, IK solutions;
* :mod:`~dqlesson.drawing.runs` — a run's velocities, error, frames, animation, joint motion, batches;
* :mod:`~dqlesson.drawing.maps` — the gain–sampling, final-point and manipulability maps;
* :mod:`~dqlesson.drawing.views` — :class:`FigureView`, one off-screen figure rendered to PNG bytes;
* :mod:`~dqlesson.drawing.serial` — a DH arm from above, and the arm an animation plays;
* :mod:`~dqlesson.drawing.singular` — Part 3's norms, singular values and joint velocities;
* :mod:`~dqlesson.drawing.qp` — Part 4's joint histories, distances, points, lines, planes and spheres.

Colours: one palette, :data:`RUN_COLORS` (run b of a figure in ``run_color(b)``) beside the
meanings ``REQUESTED_COLOR``, ``REALISED_COLOR``, ``DISCARDED_COLOR`` and ``TARGET_COLOR``. Size: the
panels' figures render at :func:`panel_dpi`, which :func:`set_scale` (or ``DQLESSON_SCALE``) raises
for a lecture.

For the interactive panels, :class:`RobotArtist` and :class:`TrajectoryAnimation` move the
artists of an existing drawing instead of drawing it again, and a :class:`FigureView` draws
only what moves over a cached background (axis tiles for a time axis that follows each run):
a new frame or a new run costs little more than encoding its PNG (:func:`encode_png`).
"""
import importlib

#: The submodules, and the names of :data:`__all__` each holds. A submodule loads when it or one of
#: its names is first used (PEP 562), so that ``import dqlesson.drawing.robot`` — as a robot's
#: ``plot`` does — loads only the robot's drawing, not the runs' (which import the controllers,
#: which import the robots): no import circle.
_NAMES = {
    "robot": ("plot_robot", "plot_velocity_arrow", "plot_problem_definition", "plot_ikm", "RobotArtist",
              "move_arrow", "REQUESTED_COLOR", "REALISED_COLOR", "DISCARDED_COLOR", "TARGET_COLOR", "IKM_FORMULA",
              "RUN_COLORS", "run_color"),
    "runs": ("plot_velocities", "plot_error", "plot_trajectory_frame", "plot_run_summary", "frame_indices",
             "TrajectoryAnimation", "plot_error_norm", "plot_damping_comparison", "plot_joint_motion",
             "plot_joint_offset", "plot_posture_runs", "sample_title", "decades", "time_limit"),
    "maps": ("plot_gain_sampling_map", "plot_final_point_map", "update_final_point_map",
             "plot_manipulability_map", "plot_joint_paths"),
    "views": ("FigureView", "new_axes", "encode_png", "side_by_side", "with_caption", "set_scale", "get_scale",
              "panel_dpi"),
}
_SUBMODULES = ("robot", "runs", "maps", "views", "serial", "singular", "qp")
_WHERE = {name: module for module, names in _NAMES.items() for name in names}
__all__ = list(_WHERE)


def __getattr__(name):
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *_WHERE, *_SUBMODULES})
