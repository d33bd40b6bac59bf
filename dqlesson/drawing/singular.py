r"""Lesson 7's figures: the norms of several controllers overlaid, the singular values of a
uniform posture, and the joint velocities of the first part of a run (the lesson's ``plot_u``).
(The adapters that let :class:`~dqlesson.drawing.TrajectoryAnimation` play a run of a
:class:`~dqlesson.robotics.DQ_SerialManipulatorDH` are :mod:`dqlesson.drawing.serial`'s.)

Every ``plot_*`` takes its data first, ``ax=None`` (one axes or a sequence of them; a new pyplot figure
when None), and returns what it drew. Nothing here computes kinematics or runs a controller: positions come
from :func:`dqlesson.robotics.frame_translations`, runs from
:func:`dqlesson.robotics.pseudoinverse_control_run`.

"""
from __future__ import annotations


import numpy as np

from ..lessons.part3 import shown_samples
from .runs import on_log_axis, decades
from .views import grid, new_axes

__all__ = ["plot_norms", "plot_singular_values", "plot_u"]


def plot_norms(time, error_norms, control_norms, ax=None, *, labels=None, ylims=(None, None), title=None):
    """Error norms (left) and control-signal norms (right) of several controllers, overlaid on log axes.

    Parameters
    ----------
    time : array (N,)
        The samples' times [s].
    error_norms, control_norms : array (B, N)
        ‖ỹ_k‖ [m] and ‖u_k‖ [rad/s] of B controllers (or (N,) for one).
    ax : two matplotlib Axes, optional
        Where to draw (a new 1×2 pyplot figure when None).
    labels : sequence of B str, optional
        The legend's entries (e.g. "λ = 0.1").
    ylims : pair of (low, high) or None
        The log axes' limits (default: whole decades around the values).
    title : str, optional
        A title over the left plot (e.g. the condition).

    Returns
    -------
    list of two Axes
    """
    axes = new_axes(ax, ncols=2, figsize=(10, 3.6))
    errors, controls = np.atleast_2d(error_norms), np.atleast_2d(control_norms)
    labels = [None] * len(errors) if labels is None else list(labels)
    colors = [f"C{i % 10}" for i in range(len(errors))]
    for ax, values, ylabel, ylim in ((axes[0], errors, r"task error $\|\tilde y\|$ [m]", ylims[0]),
                                     (axes[1], controls, r"control signal $\|u\|$ [rad/s]", ylims[1])):
        for row, label, color in zip(values, labels, colors):
            ax.semilogy(time, on_log_axis(row), color=color, lw=1.4, label=label)
        ax.set(xlabel="time [s]", ylabel=ylabel, ylim=ylim or decades(values), xlim=(time[0], time[-1]))
        grid(ax, "major")
    if title:
        axes[0].set_title(title, fontsize="medium")
    if labels[0] is not None:
        axes[1].legend(ncol=2 if len(labels) > 4 else 1, loc="upper right")
    return axes


def plot_singular_values(thetas, sigmas, ax=None, *, mark=None):
    """σ₁ and σ₂ of J_t at uniform postures θᵢ = θ, against θ, on log–log axes.

    Parameters
    ----------
    thetas : array (M,)
        The postures [rad] (positive).
    sigmas : array (M, 2)
        σ₁ and σ₂ at each.
    ax : Axes, optional
    mark : (θ, σ₁, σ₂), optional
        A chosen posture, drawn as two dots.

    Returns
    -------
    Axes
    """
    (ax,) = new_axes(ax, figsize=(5, 3.6))
    sigmas = np.asarray(sigmas, dtype=float)
    ax.loglog(thetas, sigmas[:, 0], color="C0", label=r"$\sigma_1$")
    ax.loglog(thetas, on_log_axis(sigmas[:, 1]), color="C3", label=r"$\sigma_2$")
    if mark is not None:
        ax.loglog([mark[0], mark[0]], on_log_axis(np.array(mark[1:])), "o", color="black", ms=6, label="chosen θ",
                  clip_on=False)                  # whole at the ends of the θ range too
    ax.set(xlabel=r"uniform posture $\theta_i = \theta$ [rad]", ylabel="singular values of $J_t$",
           xlim=(thetas[0], thetas[-1]), ylim=(1e-9, 1e2))
    grid(ax, "major")
    ax.legend(loc="lower right")
    return ax


def plot_u(time, u, ax=None, *, percentage=10.0, ylim=None):
    """The joint velocities u_i(t) of the first ``percentage`` % of a run, one line per joint
    (the lesson's ``plot_u``, for any number of joints).

    Parameters
    ----------
    time : array (N,)
        The samples' times [s].
    u : array (N, n)
        The control signal of every sample [rad/s].
    ax : Axes, optional
    percentage : float
        The share of the samples shown, in (0, 100] (default the lesson's 10: t = 0 … 0.09 s).
    ylim : (low, high), optional

    Returns
    -------
    Axes
    """
    (ax,) = new_axes(ax, figsize=(5.5, 3.6))
    u = np.asarray(u, dtype=float)
    k = shown_samples(len(time), percentage)
    for j in range(u.shape[1]):  # joint j in colour Cj at every redraw: the legend's palette
        ax.plot(time[:k], u[:k, j], "o-" if k < 30 else "-", color=f"C{j % 10}", ms=3, lw=1.2,
                label=f"$u_{j + 1}$")
    if ylim is None:  # the limits of the data shown (not of an earlier run drawn on these axes)
        ylim = _padded(u[:k])
    ax.set(xlabel="time [s]", ylabel="joint velocity [rad/s]", ylim=ylim, xlim=_padded(time[:k], 0.02),
           title=f"joint velocities, first {percentage:g} % ({k} samples)")
    grid(ax)
    # beside the plot, not on the curves: "best" would move it from redraw to redraw
    ax.legend(ncol=1, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return ax


def _padded(values, margin=0.05):
    """(low, high) around the finite ``values`` with ``margin`` of their span each side (±1 for none)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return (-1.0, 1.0)
    low, high = float(values.min()), float(values.max())
    pad = margin * (high - low) if high > low else max(abs(high), 1.0) * margin
    return (low - pad, high + pad)
