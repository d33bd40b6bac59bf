r"""What the single and the batched controllers share: the law, the step row, the stopping rule,
where the kinematics come from, the input checks, the stability limit and the memory bound.

:mod:`dqlesson.control` (one run) and :mod:`dqlesson.control_batch` (many runs at once) both
build on this module and on nothing of each other's. A step of the loop computes one *row*
of numbers per run, laid out by :class:`RowLayout`::

    [t (3), t - t_d (3), theta_dot (n), J theta_dot (3), det (1, single runs only)]

The stopping rule's quantity is :func:`error_speed` (also used by the homework's check),
the stability limit of the linearised loop :func:`stability_limit`, and "out of reach" is
decided by :func:`out_of_reach` with the one tolerance :data:`REACH_TOLERANCE`.
"""
from __future__ import annotations

import array
import ast
import dataclasses
import functools
import inspect
import math
import textwrap
import warnings
import weakref

import numpy as np

from . import argcheck, symbolic
from .symbolic import sympy
from .dq import as_dq, pure_quaternion_xyz
from .kinematics import SINGULAR, derive, pseudo_inverse, stack
from .lessons import part1 as lesson
from .planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

__all__ = ["RowLayout", "row_layout", "RunSettings", "Trajectory", "StabilityWarning", "RobotMethodError",
           "task_velocity", "error_speed", "approach_rate", "stability_limit", "warn_if_unstable", "warn_unstable",
           "out_of_reach",
           "REACH_TOLERANCE", "robot_dof", "kinematics_source", "check_vector3", "run_samples",
           "check_max_iterations", "check_damping", "run_bytes", "check_record", "check_memory", "trajectory_columns",
           "MAX_SAMPLES", "MEMORY_LIMIT", "remember_run", "live_runs"]

#: Longest run a controller accepts, so that no input can make it loop for minutes.
MAX_SAMPLES = 1_000_000
#: The most memory [bytes] a controller may use to record its runs; a run (or a batch of runs)
#: that could need more is refused with a ValueError before it starts (or, for a batch whose
#: runs stop at different steps, as soon as what it recorded would pass the limit).
MEMORY_LIMIT = 512 * 2 ** 20

#: Damping λ [m] above which the closed form's λ⁴ may overflow: larger λ always take the SVD.
_LARGEST_CLOSED_FORM_DAMPING = 1e60

#: How near [m] the end effector must come to a point to be at it, relative to the reach for
#: robots longer than 1 m: the one tolerance of "out of reach" (:func:`out_of_reach`), of
#: "arrived" and of "at the nearest point" (:func:`dqlesson.control.closed_loop_outcome`).
REACH_TOLERANCE = 1e-3

#: The classes whose kinematics the compiled fast path reproduces exactly.
_OWN_ROBOTS = (PlanarRobot, OneDofPlanarRobot, TwoDofPlanarRobot)


@dataclasses.dataclass(frozen=True)
class RowLayout:
    """Where each quantity sits in a step row of an n-joint robot (named slices, one place).

    A row is ``[t (3), t - t_d (3), theta_dot (n), J theta_dot (3)]`` and, for single runs,
    the Gram determinant of the closed form (NaN where the SVD was used): ``width`` numbers
    with ``det``, ``batch_width`` (one fewer) without.

    >>> layout = row_layout(2)
    >>> layout.theta_dot, layout.t_dot, layout.width, layout.batch_width
    (slice(6, 8, None), slice(8, 11, None), 12, 11)
    """

    dof: int

    @property
    def t(self) -> slice:
        """The end-effector translation t (3,) [m]."""
        return slice(0, 3)

    @property
    def error(self) -> slice:
        """The error t − t_d (3,) [m]."""
        return slice(3, 6)

    @property
    def theta_dot(self) -> slice:
        """The commanded joint velocities θ̇ (n,) [rad/s]."""
        return slice(6, 6 + self.dof)

    @property
    def t_dot(self) -> slice:
        """The achieved task velocity J θ̇ (3,) [m/s]."""
        return slice(6 + self.dof, 9 + self.dof)

    @property
    def det(self) -> int:
        """The index of the Gram determinant (single runs only)."""
        return 9 + self.dof

    @property
    def batch_width(self) -> int:
        """Numbers in a batched row (no determinant): 9 + n."""
        return 9 + self.dof

    @property
    def width(self) -> int:
        """Numbers in a single run's row (with the determinant): 10 + n."""
        return 10 + self.dof


@functools.lru_cache(maxsize=None)
def row_layout(dof: int) -> RowLayout:
    """The :class:`RowLayout` of an n-joint robot (one instance per n)."""
    return RowLayout(dof)


class StabilityWarning(UserWarning):
    """The gain and the sampling time are beyond the stability limit of the linearised discrete loop."""


class RobotMethodError(ValueError):
    """A robot's own ``fkm`` or ``translation_jacobian`` raised or gave an unusable answer during a run."""


#: The runs of dqlesson's controllers that are still alive, held weakly: the homework checks refuse an
#: answer made of their arrays by its origin (:func:`dqlesson.homework.origin.reference_origin`), never by
#: its values. A registry, not a search of the collector's objects: nothing a notebook does to the
#: collector (``gc.freeze()``) hides a run from it, and asking costs nothing like a pass over the heap.
#: Keyed by ``id``: a run compares (and hashes) by its fields, arrays among them.
_LIVE_RUNS = weakref.WeakValueDictionary()


def remember_run(run):
    """Make :func:`live_runs` know ``run`` (a run's or a map's ``__post_init__`` calls it) while it lives."""
    _LIVE_RUNS[id(run)] = run


def live_runs():
    """The runs dqlesson's controllers made that are still alive (:class:`Trajectory`,
    :class:`~dqlesson.control_batch.BatchTrajectory`, notebook 03's maps, the runs of :mod:`dqlesson.robotics`).

    >>> from dqlesson.control import closed_loop_position_control
    >>> run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), [0.1, 0.2], [1.0, 1.0, 0.0])
    >>> any(r is run for r in live_runs())
    True
    """
    return list(_LIVE_RUNS.values())


@dataclasses.dataclass(frozen=True, kw_only=True)
class RunSettings:
    """What a run was asked to do; shared by :class:`Trajectory` (numbers) and
    :class:`~dqlesson.control_batch.BatchTrajectory` (one entry per run).

    Defaults are the lesson's (:mod:`dqlesson.lessons.part1`).

    Attributes
    ----------
    tau : sampling time [s]
    damping : the damping λ of the pseudo-inverse (0 = Moore–Penrose) [m]
    td : desired translation (3,) [m] (closed loop), else None
    td_dot : desired task velocity [m/s] (open loop), else None
    eta : gain [1/s] (closed loop), else None
    threshold : the stopping rule's bound [m/s] (closed loop), else None
    """

    tau: float = lesson.TAU
    damping: float = 0.0
    td: np.ndarray | None = None
    td_dot: np.ndarray | None = None
    eta: float | None = None
    threshold: float | None = None

    def __post_init__(self):
        remember_run(self)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Trajectory(RunSettings):
    """A recorded controller run: numpy arrays with one row per sample (step), and its :class:`RunSettings`.

    Attributes
    ----------
    time : (N,) sample times k·tau [s]
    theta : (N, n) joint values used in step k [rad]
    theta_dot : (N, n) joint velocities commanded in step k [rad/s]
    t : (N, 3) end-effector translation at theta[k] [m]
    t_dot : (N, 3) achieved task velocity J(theta[k]) theta_dot[k] [m/s]
    error : (N, 3) t[k] - td (closed loop), else None
    converged : the stopping rule was met (closed loop; always True for the open loop)
    iterations : number of steps N
    td_dot : (N, 3) here, the desired task velocity per sample (open loop)
    """

    time: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    t: np.ndarray
    t_dot: np.ndarray
    error: np.ndarray | None = None
    converged: bool = True
    iterations: int = 0

    @property
    def final_theta(self) -> np.ndarray:
        """Joint values after the last step, theta[-1] + tau·theta_dot[-1]: (n,) [rad]."""
        return self.theta[-1] + self.tau * self.theta_dot[-1]

    @property
    def error_norm(self) -> np.ndarray:
        """‖t[k] − td‖ per sample (closed loop): (N,) [m]."""
        if self.error is None:
            raise ValueError("error_norm is defined for closed-loop runs (an open-loop run has no target)")
        return np.linalg.norm(self.error, axis=1)

    @property
    def velocity_gap(self) -> np.ndarray:
        """‖td_dot[k] − t_dot[k]‖ per sample (open loop): what the robot could not follow, (N,) [m/s]."""
        if self.td_dot is None:
            raise ValueError("velocity_gap is defined for open-loop runs (a closed-loop run has no desired velocity)")
        return np.linalg.norm(self.td_dot - self.t_dot, axis=1)


# ---------------------------------------------------------------------- the law, once
def task_velocity(t, td, td_dot, eta):
    r"""The task velocity the controller asks for, :math:`\dot{\boldsymbol t}_d - \eta(\boldsymbol t - \boldsymbol t_d)`.

    Works on sympy matrices (the compiled path is derived from it) and on numpy arrays
    (shape (..., 3); ``eta`` a number or (..., 1)) alike.

    >>> task_velocity(np.array([1.0, 0.0, 0.5]), np.array([0.0, 1.0, 0.0]), np.zeros(3), 2.0)
    array([-2.,  2., -1.])
    """
    return td_dot - eta * (t - td)


def _law(t, J, td, td_dot, eta, damping):
    """One step for B runs from their FKM t (B, 3) and Jacobians J (B, 3, n): rows (B, 9 + n).

    Each row is ``[t, t - td, theta_dot, J theta_dot]`` (:class:`RowLayout` without ``det``),
    with the one pseudo-inverse.
    """
    v = task_velocity(t, td, td_dot, eta[:, None])
    theta_dot = (pseudo_inverse(J, damping) @ v[:, :, None])[:, :, 0]
    return np.concatenate([t, t - td, theta_dot, (J @ theta_dot[:, :, None])[:, :, 0]], axis=1)


@functools.lru_cache(maxsize=None)
def _compiled_step(dof: int, module: str, damped: bool):
    """The law with the closed-form pseudo-inverse, compiled: ``[t, t - td, theta_dot, J theta_dot, det]``.

    ``damped=False`` is the same expression with λ = 0 substituted before compiling (fewer
    operations per step for the common undamped run); its λ argument is then unused.
    """
    d = derive(dof)
    td = sympy.Matrix(sympy.symbols("td_x td_y td_z", real=True))
    td_dot = sympy.Matrix(sympy.symbols("td_dot_x td_dot_y td_dot_z", real=True))
    eta = sympy.Symbol("eta", nonnegative=True)
    J_pinv, gram_det = (d.J_pinv, d.gram_det) if damped else (d.J_pinv.subs(d.damping, 0), d.gram_det.subs(d.damping, 0))
    theta_dot = J_pinv * task_velocity(d.t, td, td_dot, eta)
    arguments = [*d.theta, *d.lengths, *td, *td_dot, eta, d.damping]
    return symbolic.lambdify(arguments, [*d.t, *(d.t - td), *theta_dot, *(d.J * theta_dot), gram_det], module)


def error_speed(now, before, tau, sqrt=np.sqrt, at=0):
    r"""The stopping rule's quantity :math:`\|(\tilde{\boldsymbol t}_k - \tilde{\boldsymbol t}_{k-1})/\tau\|` [m/s].

    Parameters
    ----------
    now, before : the errors :math:`\tilde{\boldsymbol t}_k` and :math:`\tilde{\boldsymbol t}_{k-1}` [m],
        components x, y, z at indices ``at``, ``at + 1``, ``at + 2`` of the first axis: three
        floats (or a step row with ``at=RowLayout.error.start``), or arrays indexed by
        component first (``rows.T``, ``errors.T``) for many runs or steps.
    tau : the sampling time [s], a number or an array broadcasting with the components.
    sqrt : ``math.sqrt`` for floats (the single loop), ``numpy.sqrt`` for arrays.
    at : int
        Where x sits on the first axis of ``now`` and ``before`` (y and z follow).

    Returns
    -------
    float or array
        One order of operations for single runs, batches and the homework check, so that
        all stop at the same step.

    >>> error_speed([0.3, 0.4, 0.0], [0.0, 0.0, 0.0], 0.1, math.sqrt)
    5.0
    """
    x, y, z = at, at + 1, at + 2
    dx, dy, dz = (now[x] - before[x]) / tau, (now[y] - before[y]) / tau, (now[z] - before[z]) / tau
    return sqrt(dx * dx + dy * dy + dz * dz)


# ---------------------------------------------------------------------- where the kinematics come from
def run_steps(evaluate, theta, tau, n_steps, dof, threshold=None):
    """The loop of a run: θ += τ θ̇ for at most ``n_steps`` steps, ``evaluate(theta, k)`` giving each step's row.

    Returns the rows and the thetas (flat ``array('d')``, rows of :class:`RowLayout` width and n
    numbers: 8 bytes per number, where lists of floats take 32) and whether the stopping rule
    (:func:`error_speed` ≤ ``threshold``; None: no rule) stopped it. A joint value that is no
    longer finite ends the run. The compiled path runs the same loop, generated with the step
    written inline (:func:`_compiled_loop`).
    """
    rows, thetas = array.array("d"), array.array("d")
    previous, sqrt, isfinite = None, math.sqrt, math.isfinite
    layout = row_layout(dof)
    speeds, at = layout.theta_dot, layout.error.start
    for k in range(n_steps):
        out = evaluate(theta, k)
        rows.extend(out)
        thetas.extend(theta)
        theta = [a + tau * b for a, b in zip(theta, out[speeds])]
        if threshold is not None and previous is not None and error_speed(out, previous, tau, sqrt, at) <= threshold:
            return rows, thetas, True
        previous = out
        if not all(map(isfinite, theta)):
            break
    return rows, thetas, False


#: The loop of :func:`run_steps` with the compiled step inline; ``{...}`` are filled per number of joints.
_LOOP_SOURCE = """
def _loop(_theta, _lengths, _td, _td_dot, _eta, _damping, _tau, _n_steps, _threshold, _singular, _fallback):
    _rows, _thetas = _array("d"), _array("d")
    _add_row, _add_theta = _rows.extend, _thetas.extend
    {joints}, = _theta
    {lengths}, = _lengths
    {td}, = _td
    {td_dot}, = _td_dot
    {eta} = _eta
    {damping} = _damping
    try:
{invariant}
    except ZeroDivisionError:
        return None
    _stops, _first = _threshold is not None, True
    _e0 = _e1 = _e2 = 0.0
    for _k in range(_n_steps):
        try:
{body}
            _closed = abs({det}) > _singular
        except ZeroDivisionError:  # exactly singular: the closed form divides by the Gram determinant
            _closed = False
        if not _closed:
            {row}, = _fallback(({joints},), _k)
        _add_row(({row},))
        _add_theta(({joints},))
{update}
        if _stops and not _first:
            _dx, _dy, _dz = ({e0} - _e0) / _tau, ({e1} - _e1) / _tau, ({e2} - _e2) / _tau
            if _sqrt(_dx * _dx + _dy * _dy + _dz * _dz) <= _threshold:
                return _rows, _thetas, True
        _first = False
        _e0, _e1, _e2 = {e0}, {e1}, {e2}
        if not ({finite}):
            break
    return _rows, _thetas, False
"""


def _names(node):
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}


@functools.lru_cache(maxsize=None)
def _compiled_loop(dof: int, damped: bool):
    """:func:`run_steps` for the compiled step of ``dof`` joints, with the step's statements written
    into the loop: the same expressions in the same order (the same numbers, bit for bit) without a
    call, a list and a slice per step; the statements that do not depend on the joints (``1/l1``,
    ``l1*l1``) are computed once, before the loop.

    The function is ``(theta, lengths, td, td_dot, eta, damping, tau, n_steps, threshold, singular,
    fallback) -> (rows, thetas, stopped)``, or None if a statement before the loop divides by zero
    (then :func:`run_steps` runs it): a step whose Gram determinant is at most ``singular`` (or
    zero) takes ``fallback(theta, k)``'s row instead.
    """
    step = _compiled_step(dof, "math", damped)
    function = ast.parse(textwrap.dedent(inspect.getsource(step))).body[0]
    *statements, result = function.body
    if not (isinstance(result, ast.Return) and isinstance(result.value, ast.List)
            and all(isinstance(s, ast.Assign) and len(s.targets) == 1 and isinstance(s.targets[0], ast.Name)
                    for s in statements)):
        raise RuntimeError("sympy's lambdify wrote the step in a form the loop cannot inline")
    names = [a.arg for a in function.args.args]
    joints, lengths = names[:dof], names[dof:2 * dof]
    td, td_dot, (eta, damping) = names[2 * dof:2 * dof + 3], names[2 * dof + 3:2 * dof + 6], names[2 * dof + 6:]
    varying, invariant, body = set(joints), [], []
    for statement in statements:
        if _names(statement.value) & varying:
            varying.add(statement.targets[0].id)
            body.append(statement)
        else:
            invariant.append(statement)
    outputs = [f"_o{i}" for i in range(len(result.value.elts))]
    body += [ast.parse(f"{o} = {ast.unparse(e)}").body[0] for o, e in zip(outputs, result.value.elts)]
    layout = row_layout(dof)
    e0, e1, e2 = outputs[layout.error]
    source = _LOOP_SOURCE.format(
        joints=", ".join(joints), lengths=", ".join(lengths), td=", ".join(td), td_dot=", ".join(td_dot),
        eta=eta, damping=damping, det=outputs[layout.det], row=", ".join(outputs), e0=e0, e1=e1, e2=e2,
        invariant="\n".join(" " * 8 + ast.unparse(s) for s in invariant) or " " * 8 + "pass",
        body="\n".join(" " * 12 + ast.unparse(s) for s in body),
        update="\n".join(f"        {q} = {q} + _tau * {outputs[layout.theta_dot][i]}" for i, q in enumerate(joints)),
        finite=" and ".join(f"_isfinite({q})" for q in joints))
    namespace = dict(step.__globals__, _array=array.array, _sqrt=math.sqrt, _isfinite=math.isfinite)
    exec(compile(source, f"<dqlesson compiled loop, {dof} joints{', damped' if damped else ''}>", "exec"), namespace)
    return namespace["_loop"]


class _FastPath:
    """The compiled law for one of dqlesson's own robots; SVD fallback near singularities."""

    def __init__(self, robot):
        self.chain = robot.chain
        self.dof = robot.dof
        self.singular = SINGULAR * sum(l * l for l in self.chain.lengths) ** 2

    def loop(self, theta, td, td_dot, eta, damping, tau, n_steps, threshold=None):
        """A whole run (:func:`run_steps`) from ``theta`` (n floats) with the compiled step written inline."""
        if damping >= _LARGEST_CLOSED_FORM_DAMPING:  # λ⁴ in the closed form would overflow: the SVD, always
            with np.errstate(all="ignore"):
                return run_steps(self.stepper(td, td_dot, eta, damping), theta, tau, n_steps, self.dof, threshold)
        inputs = []

        def fallback(theta, k):  # the SVD near a singularity (the speeds may overflow there: the run shows it)
            if not inputs:
                inputs.extend([np.array([td]), np.array([td_dot]), np.array([eta]), np.array([damping])])
            with np.errstate(all="ignore"):
                return [*self.fallback(np.array([theta]), *inputs)[0], math.nan]

        run = _compiled_loop(self.dof, damping > 0)(theta, self.chain.lengths, td, td_dot, eta, damping, tau,
                                                     n_steps, threshold, self.singular, fallback)
        if run is None:  # the closed form divides by zero whatever the joints: the step by step path
            with np.errstate(all="ignore"):
                return run_steps(self.stepper(td, td_dot, eta, damping), theta, tau, n_steps, self.dof, threshold)
        return run

    def stepper(self, td, td_dot, eta, damping):
        """``(theta, k) -> row``, a list ``[t, t - td, theta_dot, t_dot, det]`` (:class:`RowLayout`) for one run."""
        step, args = _compiled_step(self.dof, "math", damping > 0), (*self.chain.lengths, *td, *td_dot, eta, damping)
        inputs = [np.array([td]), np.array([td_dot]), np.array([eta]), np.array([damping])]
        singular, fallback, det = self.singular, self.fallback, row_layout(self.dof).det
        if damping >= _LARGEST_CLOSED_FORM_DAMPING:  # λ⁴ in the closed form would overflow: the SVD, always
            return lambda theta, k: [*fallback(np.array([theta]), *inputs)[0], math.nan]

        def evaluate(theta, k):
            try:
                out = step(*theta, *args)
                if abs(out[det]) > singular:
                    return out
            except ZeroDivisionError:  # exactly singular: the closed form divides by the Gram determinant
                pass
            return [*fallback(np.array([theta]), *inputs)[0], math.nan]

        return evaluate

    def fallback(self, theta, td, td_dot, eta, damping):
        """The law with the SVD pseudo-inverse for B runs: rows (B, 9 + n)."""
        return _law(*self.chain.fkm_jacobian(theta), td, td_dot, eta, damping)

    def batch_step(self, theta, td, td_dot, eta, damping, k=0):
        """Step ``k`` of B runs (arrays (B, ...)): rows (B, 9 + n), as the single path computes them."""
        layout = row_layout(self.dof)
        out = np.empty((len(theta), layout.width))
        for damped in (False, True):  # each run with the expression its single run uses
            runs = damping > 0 if damped else damping == 0
            if runs.any():
                with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                    step = _compiled_step(self.dof, "numpy", damped)
                    out[runs] = stack(step(*theta[runs].T, *self.chain.lengths, *td[runs].T, *td_dot[runs].T,
                                           eta[runs], damping[runs]), np.count_nonzero(runs))
        # NaN determinants (0/0 at an exact singularity) and huge damping take the SVD
        exact = ~((np.abs(out[:, layout.det]) > self.singular) & (damping < _LARGEST_CLOSED_FORM_DAMPING))
        rows = out[:, :layout.batch_width]
        if exact.any():
            rows[exact] = self.fallback(theta[exact], td[exact], td_dot[exact], eta[exact], damping[exact])
        return rows


class _RobotMethods:
    """The law with the robot's own ``fkm`` and ``translation_jacobian``, answers checked each step."""

    def __init__(self, robot, dof):
        self.robot, self.dof = robot, dof
        self.shapes = {"fkm": (3,), "translation_jacobian": (3, dof)}
        self.squeezed = {name: np.zeros(shape).squeeze().shape for name, shape in self.shapes.items()}

    def _call(self, name, theta, k):
        theta = [float(v) for v in theta]
        try:
            value = getattr(self.robot, name)(theta if self.dof > 1 else theta[0])
        except Exception as exc:  # noqa: BLE001 - re-raised with the method, the step and the input named
            raise RobotMethodError(f"{self._where(name, theta, k)} raised {type(exc).__name__}: {exc}") from exc
        shape = self.shapes[name]
        x = as_dq(value) if name == "fkm" else None
        if x is not None:
            xyz = None if x.is_symbolic else pure_quaternion_xyz(x)
            if xyz is None:
                raise RobotMethodError(f"{self._where(name, theta, k)} returned {x!r}: expected a pure quaternion "
                                       f"x î + y ĵ + z k̂ (the lesson's fkm is the translation; DQ Robotics' fkm "
                                       f"is the pose x, whose translation is translation(x))")
            value = xyz
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise RobotMethodError(f"{self._where(name, theta, k)} returned {value!r}: expected numbers of "
                                   f"shape {shape}") from None
        if array.shape != shape and (array.size != math.prod(shape) or array.squeeze().shape != self.squeezed[name]):
            raise RobotMethodError(f"{self._where(name, theta, k)} returned shape {array.shape}: expected {shape}")
        if not np.isfinite(array).all():
            raise RobotMethodError(f"{self._where(name, theta, k)} returned {value!r}, which is not finite")
        return array.reshape(shape)

    def _where(self, name, theta, k):
        return f"{type(self.robot).__name__}.{name}(theta) at step {k} (theta = {theta!r})"

    def rows(self, theta, td, td_dot, eta, damping, k=0):
        """One step of B runs (arrays (B, ...)) through the methods, at step ``k``."""
        t = np.array([self._call("fkm", th, k) for th in theta])
        J = np.array([self._call("translation_jacobian", th, k) for th in theta])
        return _law(t, J, td, td_dot, eta, damping)

    def stepper(self, td, td_dot, eta, damping):
        inputs = [np.array([td]), np.array([td_dot]), np.array([eta]), np.array([damping])]
        return lambda theta, k: [*self.rows(np.array([theta]), *inputs, k)[0], math.nan]

    def loop(self, theta, td, td_dot, eta, damping, tau, n_steps, threshold=None):
        """A whole run (:func:`run_steps`) through the robot's methods."""
        with np.errstate(all="ignore"):  # speeds that overflow show in the run
            return run_steps(self.stepper(td, td_dot, eta, damping), theta, tau, n_steps, self.dof, threshold)

    batch_step = rows


def robot_dof(robot, theta0):
    """The number of joints of ``robot``: its ``dof``, or the length of ``theta0`` for a robot without one.

    The robot must have the lesson's methods ``fkm(theta)`` (the translation, 3 numbers or a
    pure quaternion) and ``translation_jacobian(theta)`` (3×n); a TypeError says what is missing.
    """
    for name in ("fkm", "translation_jacobian"):
        if not callable(getattr(robot, name, None)):
            hint = (" (DQ Robotics' robots name the pose fkm and its 8×n Jacobian pose_jacobian: the lesson's "
                    "controllers need the translation and its 3×n Jacobian)"
                    if callable(getattr(robot, "pose_jacobian", None)) else "")
            raise TypeError(f"robot must have the methods fkm(theta) and translation_jacobian(theta); "
                            f"{robot!r} has no {name}{hint}")
    if type(robot) in _OWN_ROBOTS and robot.dof <= 64:  # one of ours: the methods are there, dof an int >= 1
        return robot.dof
    dof = getattr(robot, "dof", None)
    if dof is None:
        dof = np.size(theta0)
    return argcheck.check_count(dof, "the robot's number of joints", 1, 64)


#: The fast paths made so far, by robot class and lengths (a robot's lengths never change), and the
#: stability limits found so far, by robot class, lengths and target: a run costs them once, not per call.
_FAST_PATHS, _LIMITS = {}, {}
#: How many of each the caches above keep before they start again (memory stays bounded).
_CACHED = 4096


def _remember(cache, key, make):
    value = cache.get(key)
    if value is None:
        if len(cache) >= _CACHED:
            cache.clear()
        value = cache[key] = make()
    return value


def kinematics_source(robot, kinematics, dof):
    """Where a run's kinematics come from: the fast path for dqlesson's own robots, the robot's
    methods otherwise (or as ``kinematics`` asks: ``"auto"``, ``"compiled"``, ``"methods"``)."""
    if kinematics == "auto" and type(robot) in _OWN_ROBOTS:
        return _remember(_FAST_PATHS, (type(robot), robot.lengths), lambda: _checked_fast_path(robot))
    if isinstance(robot, PlanarRobot) and robot.is_symbolic:
        raise TypeError(f"{robot!r} has symbolic lengths; a controller needs numbers")
    if kinematics == "auto":
        return _FastPath(robot) if type(robot) in _OWN_ROBOTS else _RobotMethods(robot, dof)
    if kinematics == "compiled":
        if not isinstance(robot, PlanarRobot):
            raise ValueError(f"kinematics='compiled' needs a numeric dqlesson PlanarRobot, got {robot!r}")
        return _FastPath(robot)
    if kinematics == "methods":
        return _RobotMethods(robot, dof)
    raise ValueError(f"kinematics must be 'auto', 'compiled' or 'methods', got {kinematics!r}")


def _checked_fast_path(robot):
    if robot.is_symbolic:
        raise TypeError(f"{robot!r} has symbolic lengths; a controller needs numbers")
    return _FastPath(robot)


def joint_values(theta0, dof):
    """The start ``theta0`` of a run as a list of ``dof`` finite floats [rad] (a bare number for one
    joint), checked by :func:`dqlesson.argcheck.check_vector`; plain floats cost no numpy."""
    if dof == 1 and type(theta0) is float and math.isfinite(theta0):
        return [theta0]
    return list(argcheck.check_vector(theta0, dof, "theta0", " in radians"))


# ---------------------------------------------------------------------- input
_PLAIN = (float, int)  # numbers that need no numpy to check (bool is not one of them: type(True) is bool)


def check_vector3(value, name, unit):
    """Three finite floats from a pure quaternion (dqlesson's or DQ Robotics' ``DQ``) or three numbers.

    Returns the tuple (x, y, z); a TypeError for a symbolic DQ, a ValueError for a DQ that is no
    pure quaternion (:func:`dqlesson.dq.pure_quaternion_xyz`) or numbers of another shape.
    """
    if type(value) in (tuple, list) and len(value) == 3:  # the common case: three plain numbers, no DQ
        x, y, z = value
        if type(x) in _PLAIN and type(y) in _PLAIN and type(z) in _PLAIN and math.isfinite(x + y + z):
            return float(x), float(y), float(z)
    x = as_dq(value)
    if x is not None:
        if x.is_symbolic:
            raise TypeError(f"{name} must be numeric, got the symbolic {x!r}")
        xyz = pure_quaternion_xyz(x)
        if xyz is None:
            raise ValueError(f"{name} must be a pure quaternion x î + y ĵ + z k̂{unit}, got {x!r}")
        value = xyz
    return argcheck.check_vector(value, 3, name, unit)


def run_samples(t_final, tau):
    """How many samples k tau in [0, t_final] a run has (the lesson's 0:tau:t_final, counted by
    :func:`dqlesson.lessons.part1.sample_count`), with t_final checked and the count bounded by MAX_SAMPLES."""
    t_final = argcheck.check_nonnegative(t_final, "t_final", "final time in s")
    steps = t_final / tau
    if not steps < MAX_SAMPLES:
        raise ValueError(f"t_final / tau = {steps:.6g} steps; at most {MAX_SAMPLES} are allowed "
                         f"(t_final <= {MAX_SAMPLES * tau:g} s for tau = {tau:g} s)")
    return lesson.sample_count(t_final, tau)


def check_max_iterations(value):
    """``max_iterations`` as an int in [1, :data:`MAX_SAMPLES`]."""
    if type(value) is int and 1 <= value <= MAX_SAMPLES:
        return value
    return argcheck.check_count(value, "max_iterations", 1, MAX_SAMPLES)


def check_damping(value):
    """The damping λ ≥ 0 [m] as a float."""
    if type(value) is float and 0.0 <= value < math.inf:
        return value
    return argcheck.check_nonnegative(value, "damping", "λ of the damped pseudo-inverse, in m")


# ---------------------------------------------------------------------- reach and stability
def out_of_reach(robot, td, tolerance=REACH_TOLERANCE):
    """Whether ``td`` lies outside the workspace of ``robot``: farther than ``tolerance`` [m]
    (times the reach, for robots longer than 1 m) from its nearest reachable point.

    The one decision of "out of reach" for the messages (:func:`dqlesson.control.closed_loop_outcome`)
    and the plots. ``robot`` needs ``reach`` and ``nearest_reachable_point``.

    Returns
    -------
    (bool, numpy.ndarray (3,), float)
        Out of reach or not, the nearest reachable point [m] and its distance from td [m].

    >>> from dqlesson.planar import TwoDofPlanarRobot
    >>> out_of_reach(TwoDofPlanarRobot(1.0, 1.0), (0.0, 2.0005, 0.0))[0], out_of_reach(TwoDofPlanarRobot(1.0, 1.0), (0.0, 2.1, 0.0))[0]
    (False, True)
    """
    td = np.asarray(check_vector3(td, "td", " in m"))
    nearest = np.asarray(robot.nearest_reachable_point(td), dtype=float)
    gap = float(np.linalg.norm(nearest - td))
    return gap > tolerance * max(1.0, float(robot.reach)), nearest, gap


def _settling(robot, td):
    """``(factor, radius)``: near its end a run to ``td`` approaches at the rate factor·η, turning on a
    workspace boundary of radius [m] ``radius`` (None inside the workspace, where the factor is 1)."""
    if not callable(getattr(robot, "nearest_reachable_point", None)):
        return 1.0, None
    nearest = robot.nearest_reachable_point(td)
    distance, radius = float(np.hypot(*td[:2])), float(np.hypot(*nearest[:2]))
    if getattr(robot, "dof", None) != 1 and float(np.linalg.norm(nearest - np.asarray(td))) == 0.0:
        return 1.0, None
    return distance / radius, radius


def approach_rate(robot, td, eta):
    r"""The first-order rate [1/s] at which a closed-loop run approaches the reachable point
    nearest to ``td``, and the radius [m] of the workspace boundary it settles on (None inside).

    Inside the workspace :math:`J J^+ = I` in the plane and the error obeys
    :math:`\dot{\tilde t} = -\eta\tilde t`: the rate is η. On a circular boundary of radius r
    (the 1-DoF robot's circle r = l1, a stretched or folded chain) the arm turns as one link
    of length r, :math:`\dot\theta = (\eta\|t_d\|/r)\sin(\varphi_d - \theta)`, so near the end
    the rate is :math:`\eta\|t_d\|/r` (``robot`` needs ``nearest_reachable_point``; for
    any other robot the rate is η, which assumes :math:`JJ^+ = I`).

    >>> from dqlesson.planar import OneDofPlanarRobot
    >>> approach_rate(OneDofPlanarRobot(1.0), (0.6, 0.8, 0.0), 200.0)
    (200.0, 1.0)
    >>> approach_rate(OneDofPlanarRobot(2.0), (0.0, 1.0, 0.0), 200.0)
    (100.0, 2.0)
    """
    eta = argcheck.check_positive(eta, "eta", "control gain in 1/s")
    factor, radius = _settling(robot, np.asarray(check_vector3(td, "td", " in m")))
    return eta * factor, radius


def stability_limit(robot, td):
    r"""The largest ητ for which the linearised discrete closed loop of ``robot`` towards ``td`` is stable.

    The error obeys :math:`\tilde t_{k+1} \approx (1 - g)\tilde t_k` with the discrete gain
    :math:`g = \tau\cdot` :func:`approach_rate`, stable for :math:`0 < g < 2`:

    - the 1-DoF robot always turns on its circle, :math:`g = \eta\tau\|t_d\|/l_1` (the lesson's
      section 8): the limit is :math:`2 l_1/\|t_d\|` (infinite for the centre, where nothing moves);
    - a chain that can move in every direction of the plane (inside its workspace,
      :math:`JJ^+ = I`) has :math:`g = \eta\tau`: the limit is 2;
    - a chain sent beyond its reach first moves freely (g = ητ) and then turns stretched, as
      one link of length :math:`r = \sum l_i`, with :math:`g = \eta\tau\|t_d\|/r > \eta\tau`:
      the limit is :math:`2r/\|t_d\| < 2` (a target in the hole of the workspace, nearer than
      its inner radius, settles folded with a slower rate: the limit stays 2).

    Parameters
    ----------
    robot : a robot; without ``nearest_reachable_point`` the limit is 2 (:math:`JJ^+ = I` assumed).
    td : the target (3,) [m], or targets (B, 3).

    Returns
    -------
    float, or array (B,) for targets (B, 3)

    >>> from dqlesson.planar import OneDofPlanarRobot, TwoDofPlanarRobot
    >>> round(stability_limit(OneDofPlanarRobot(1.0), (2.0, 2.0, 0.0)), 4), stability_limit(TwoDofPlanarRobot(1, 1), (0.5, 0.5, 0))
    (0.7071, 2.0)
    >>> stability_limit(TwoDofPlanarRobot(1.0, 1.0), (0.0, 4.0, 0.0))
    1.0
    """
    if as_dq(td) is None and np.ndim(td) == 2:
        unique, inverse = np.unique(np.asarray(td, dtype=float), axis=0, return_inverse=True)
        return np.array([stability_limit(robot, row) for row in unique])[np.ravel(inverse)]
    factor, _ = _settling(robot, np.asarray(check_vector3(td, "td", " in m")))
    if getattr(robot, "dof", None) != 1:
        factor = max(1.0, factor)
    return 2.0 / factor if factor > 0 else math.inf


def warn_if_unstable(robot, td, eta, tau, stacklevel=3):
    r"""A :class:`StabilityWarning` if ητ reaches :func:`stability_limit` for some run; returns how many did.

    ``td`` (3,) or (B, 3) [m], ``eta`` [1/s] and ``tau`` [s] numbers or (B,). The message names
    the discrete gain that applies, e.g. "ητ‖t_d‖/l1 = 2.83 > 2" for the 1-DoF robot towards
    (2, 2) with η = 1000 1/s, τ = 1 ms.
    """
    if type(robot) in _OWN_ROBOTS and type(td) is tuple and type(eta) is float and type(tau) is float:
        limit = _remember(_LIMITS, (type(robot), robot.lengths, td), lambda: stability_limit(robot, td))
        if eta * tau < limit:  # one run, stable: the common case, without numpy
            return 0
    limit = np.atleast_1d(stability_limit(robot, td))
    eta_tau = np.atleast_1d(np.asarray(eta, dtype=float) * np.asarray(tau, dtype=float))
    limit, eta_tau = np.broadcast_arrays(limit, eta_tau)
    unstable = np.flatnonzero(eta_tau >= limit)
    if not unstable.size:
        return 0
    first = int(unstable[0])
    gain = 2.0 * eta_tau[first] / limit[first]
    targets = np.atleast_2d(np.asarray(check_vector3(td, "td", " in m")) if as_dq(td) is not None or np.ndim(td) < 2
                            else np.asarray(td, dtype=float))
    target = targets[min(first, len(targets) - 1)]
    distance, radius = float(np.hypot(*target[:2])), _settling(robot, target)[1]
    if limit[first] == 2.0:
        name, where = "ητ", "where J J⁺ = I (the arm can move in every direction of the plane)"
    elif getattr(robot, "dof", None) == 1:
        name, where = "ητ‖t_d‖/l1", (f"for the 1-DoF robot, which turns on its circle towards ‖t_d‖ = {distance:.3g} m "
                                     f"(the lesson's section 8)")
    else:
        name, where = "ητ‖t_d‖/r", (f"for a chain stretched towards a target beyond its reach "
                                    f"(‖t_d‖ = {distance:.3g} m, r = {radius:.3g} m)")
    warn_unstable(name, gain, where, limit[first], (unstable.size, eta_tau.size), stacklevel=stacklevel)
    return int(unstable.size)


def warn_unstable(name, gain, where, limit, runs=(1, 1), stacklevel=2):
    """The package's one :class:`StabilityWarning`: "{name} = {gain} > 2: the discrete closed loop is
    unstable to first order. The discrete gain must stay below 2, {where}; here that is ητ < {limit}",
    for ``runs`` = (unstable, all) runs. The planar loops (:func:`warn_if_unstable`) and the DH
    robots' runs (:func:`dqlesson.robotics.pseudoinverse_control_run`) both call it."""
    which = f"{name} = {gain:.3g} {'>' if gain > 2 else '='} 2"
    if runs[1] > 1:
        which = f"{runs[0]} of {runs[1]} runs are at or beyond the limit (the first: {which})"
    warnings.warn(f"{which}: the discrete closed loop is unstable to first order. The discrete gain must stay "
                  f"below 2, {where}; here that is ητ < {limit:.3g}", StabilityWarning, stacklevel=stacklevel + 1)


# ---------------------------------------------------------------------- memory and the record
def run_bytes(steps, dof, runs=1):
    """Memory [bytes] that recording ``runs`` runs of ``steps`` steps of an n-joint robot needs at most.

    A step records 10 + 2n numbers (a :class:`RowLayout` row and θ) of 8 bytes; while the
    record grows, the old and the new buffer exist at once, hence twice that.

    >>> run_bytes(10_000, 1)
    1920000
    """
    return 2 * 8 * (row_layout(dof).width + dof) * steps * runs


def check_record(needed, what, advice):
    """``needed`` [bytes], checked against :data:`MEMORY_LIMIT` before anything is allocated: a
    ValueError "{what} could need N MB to record, more than dqlesson.control_core.MEMORY_LIMIT = 512 MB:
    {advice}". The one memory rule of the package: the planar loops (:func:`check_memory`), the
    batches' histories and the DH robots' runs (:mod:`dqlesson.robotics`) all call it with their own
    count of the numbers they record (8 bytes each)."""
    if needed > MEMORY_LIMIT:
        raise ValueError(f"{what} could need {needed / 2 ** 20:.0f} MB to record, more than "
                         f"dqlesson.control_core.MEMORY_LIMIT = {MEMORY_LIMIT / 2 ** 20:.0f} MB: {advice}")
    return needed


def check_memory(steps, dof, runs=1, what="max_iterations"):
    """``steps``, checked: a ValueError naming ``what`` if :func:`run_bytes` exceeds :data:`MEMORY_LIMIT`
    (:func:`check_record`). Like every ``check_*`` of the package, it returns the value it checked or raises."""
    needed = run_bytes(steps, dof, runs)
    if needed > MEMORY_LIMIT:  # the message only then: every controller call passes here
        most = max(1, MEMORY_LIMIT // run_bytes(1, dof, runs))
        runs_text = f" for each of {runs} runs" if runs > 1 else ""
        check_record(needed, f"{what} = {steps} steps{runs_text} of a {dof}-joint robot",
                     f"use at most {most} steps" + (" or fewer runs at once" if runs > 1 else ""))
    return steps


def trajectory_columns(rows, thetas, dof):
    """The :class:`Trajectory` arrays from rows (K, ≥ 9 + n) and thetas (K, n), or their flat buffers."""
    width, t, error, theta_dot, t_dot = _columns(dof)
    if isinstance(rows, array.array):  # the flat records of the single loop
        data, theta = np.frombuffer(rows).reshape(-1, width), np.frombuffer(thetas).reshape(-1, dof)
    else:
        data, theta = np.asarray(rows, dtype=float), np.asarray(thetas, dtype=float)
        if data.ndim == 1:
            data, theta = data.reshape(-1, width), theta.reshape(-1, dof)
    return dict(theta=theta, t=data[:, t], error=data[:, error], theta_dot=data[:, theta_dot], t_dot=data[:, t_dot])


@functools.lru_cache(maxsize=None)
def _columns(dof):
    layout = row_layout(dof)
    return layout.width, layout.t, layout.error, layout.theta_dot, layout.t_dot
