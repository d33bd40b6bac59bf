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
from .maps import (plot_final_point_map, plot_gain_sampling_map, plot_joint_paths, plot_manipulability_map,
                   update_final_point_map)
from .robot import (DISCARDED_COLOR, IKM_FORMULA, REALISED_COLOR, REQUESTED_COLOR, RUN_COLORS, TARGET_COLOR,
                    RobotArtist, move_arrow, plot_ikm, plot_problem_definition, plot_robot, plot_velocity_arrow,
                    run_color)
from .runs import (TrajectoryAnimation, decades, frame_indices, plot_damping_comparison, plot_error, plot_error_norm,
                   plot_joint_motion, plot_joint_offset, plot_posture_runs, plot_run_summary, plot_trajectory_frame,
                   plot_velocities, sample_title, time_limit)
from .views import FigureView, encode_png, get_scale, new_axes, panel_dpi, set_scale, side_by_side, with_caption

__all__ = ["plot_robot", "plot_velocity_arrow", "plot_velocities", "plot_error",
           "plot_trajectory_frame", "plot_problem_definition", "plot_ikm", "plot_run_summary",
           "frame_indices", "FigureView", "RobotArtist", "TrajectoryAnimation",
           "plot_gain_sampling_map", "plot_error_norm", "plot_final_point_map", "update_final_point_map", "plot_manipulability_map",
           "plot_damping_comparison", "plot_joint_motion", "plot_joint_paths", "plot_joint_offset", "plot_posture_runs",
           "move_arrow", "new_axes", "encode_png", "side_by_side", "with_caption", "sample_title", "decades", "time_limit",
           "REQUESTED_COLOR", "REALISED_COLOR", "DISCARDED_COLOR", "TARGET_COLOR", "IKM_FORMULA", "RUN_COLORS",
           "run_color",
           "set_scale", "get_scale", "panel_dpi"]
