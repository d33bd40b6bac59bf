r"""DQ Robotics' quadratic-programming solver on ``quadprog``: ``DQ_QuadprogSolver``.

:meth:`DQ_QuadprogSolver.solve_quadratic_program` solves

.. math::
    \min_u\ \tfrac12 u^T H u + f^T u \quad\text{subject to}\quad A u \preceq b,\quad A_{eq} u = b_{eq},

with H (n, n) symmetric positive definite, as DQ Robotics' own Python solver does (the
Goldfarb–Idnani dual method of ``quadprog``). ``A``/``b`` and ``Aeq``/``beq`` may be empty
(``None``, or arrays with no rows). Where ``quadprog`` only says "constraints are
inconsistent", this module says which rows cannot hold: it solves the least-violation problem
(every row given a slack, the squared slacks minimised) and names the rows that stay violated.

``quadprog`` is imported when a problem is solved, not when this module is imported: the
course's other parts (and the JupyterLite site, whose Pyodide has no ``quadprog``) work without it.

>>> solver = DQ_QuadprogSolver()
>>> H, f = np.eye(2), np.array([-1.0, -1.0])            # minimiser (1, 1) without constraints
>>> solver.solve_quadratic_program(H, f, None, None, None, None)
array([1., 1.])
>>> solver.solve_quadratic_program(H, f, np.array([[1.0, 0.0]]), np.array([0.5]), None, None)
array([0.5, 1. ])
"""
from __future__ import annotations

import numpy as np

from . import argcheck

__all__ = ["DQ_QuadprogSolver", "InfeasibleProblemError", "VIOLATION_TOLERANCE", "check_constraints"]

#: A row whose least violation exceeds this (in the row's own units) is named as one that cannot hold.
VIOLATION_TOLERANCE = 1e-9


class InfeasibleProblemError(ValueError):
    """The constraints of a quadratic program cannot all hold; ``rows`` (inequality rows, 0-based) and
    ``equality_rows`` name those that stay violated at the point that violates them least."""

    def __init__(self, message, rows=(), equality_rows=()):
        super().__init__(message)
        self.rows = tuple(rows)
        self.equality_rows = tuple(equality_rows)


def _quadprog():
    try:
        import quadprog  # lazy: an optional native package (none in Pyodide); see the module docstring
    except ImportError:
        raise ImportError("DQ_QuadprogSolver needs the quadprog package: pip install quadprog (it is in "
                          "environment.txt)") from None
    return quadprog


def check_constraints(A, b, n, names=("A", "b")):
    """(A (p, n), b (p,)) as float arrays, p >= 0; None or no rows for none."""
    name_A, name_b = names
    empty_A = A is None or np.size(A) == 0
    empty_b = b is None or np.size(b) == 0
    if empty_A != empty_b:
        raise ValueError(f"{name_A} and {name_b} must both be given or both be empty (None), got {name_A} "
                         f"{'empty' if empty_A else 'with rows'} and {name_b} {'empty' if empty_b else 'with values'}")
    if empty_A:
        return np.zeros((0, n)), np.zeros(0)
    A = argcheck.check_real_array(A, name_A, "")
    if A.ndim == 1 and n == A.size:
        A = A[None, :]
    if A.ndim != 2 or A.shape[1] != n:
        raise ValueError(f"{name_A} must have shape (p, {n}) (one row per constraint, one column per decision "
                         f"variable), got shape {A.shape}")
    b = argcheck.check_real_array(b, name_b, "").reshape(-1)
    if b.size != A.shape[0]:
        raise ValueError(f"{name_b} must have one value per row of {name_A} ({A.shape[0]}), got {b.size}")
    for array, name in ((A, name_A), (b, name_b)):
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} must be finite (no NaN or infinity), got {array!r}")
    return A, b


class DQ_QuadprogSolver:
    r"""DQ Robotics' ``DQ_QuadprogSolver``: :math:`\min \tfrac12 u^THu + f^Tu` s.t. :math:`Au \preceq b`, :math:`A_{eq}u = b_{eq}`.

    An equality row is one equality for ``quadprog`` (its ``meq``) while the tolerance is 0 (the
    default); with :meth:`set_equality_constraints_tolerance` (δ > 0) it is the band
    :math:`|A_{eq}u - b_{eq}| \preceq \delta`, as in DQ Robotics.

    A controller keeps a reference to its solver here; DQ Robotics' C++ controller holds a raw
    pointer, so there the solver must outlive it (keep it in a variable).
    """

    def __init__(self):
        self._equality_tolerance = 0.0

    def set_equality_constraints_tolerance(self, tolerance):
        """The band δ ≥ 0 around each equality row (0: exact equalities)."""
        self._equality_tolerance = argcheck.check_nonnegative(tolerance, "tolerance",
                                                              "the band around each equality constraint")

    def get_equality_constraints_tolerance(self) -> float:
        """The band δ :meth:`set_equality_constraints_tolerance` set."""
        return self._equality_tolerance

    def solve_quadratic_program(self, H, f, A, b, Aeq, beq):
        r"""The minimiser u (n,) of :math:`\tfrac12 u^THu + f^Tu` subject to :math:`Au \preceq b` and :math:`A_{eq}u = b_{eq}`.

        Parameters
        ----------
        H : array (n, n)
            Symmetric positive definite (for the QP controller, :math:`J^TJ + \lambda^2 I` with λ > 0).
        f : array (n,)
        A : array (p, n) or None
        b : array (p,) or None
        Aeq : array (p_eq, n) or None
        beq : array (p_eq,) or None

        Raises
        ------
        InfeasibleProblemError
            (a ValueError) When the constraints cannot all hold: the message names the rows.
        ValueError, TypeError
            For shapes that do not fit, NaN, or an H that is not symmetric positive definite.
        """
        H = argcheck.check_real_array(H, "H", "")
        if H.ndim != 2 or H.shape[0] != H.shape[1] or H.shape[0] < 1:
            raise ValueError(f"H must be a square matrix (n, n) with n >= 1, got shape {H.shape}")
        n = H.shape[0]
        if not np.all(np.isfinite(H)):
            raise ValueError(f"H must be finite (no NaN or infinity), got {H!r}")
        if not np.allclose(H, H.T, rtol=1e-10, atol=1e-12 * max(1.0, np.abs(H).max())):
            raise ValueError(f"H must be symmetric; |H - H^T| reaches {np.abs(H - H.T).max():.3g}")
        smallest = float(np.linalg.eigvalsh(H).min())
        if not smallest > 0:
            raise ValueError(f"H must be positive definite; its smallest eigenvalue is {smallest:.3g} (for the QP "
                             "controller, H = J^T J + damping^2 I: set a damping > 0)")
        f = argcheck.check_real_array(f, "f", "").reshape(-1)
        if f.size != n:
            raise ValueError(f"f must have {n} values (one per decision variable, as H is {n}×{n}), got {f.size}")
        if not np.all(np.isfinite(f)):
            raise ValueError(f"f must be finite (no NaN or infinity), got {f!r}")
        A, b = check_constraints(A, b, n, ("A", "b"))
        Aeq, beq = check_constraints(Aeq, beq, n, ("Aeq", "beq"))
        delta = self._equality_tolerance
        if delta > 0 and Aeq.shape[0]:
            rows, bounds, meq = np.vstack([A, Aeq, -Aeq]), np.concatenate([b, beq + delta, -beq + delta]), 0
        else:
            rows, bounds, meq = np.vstack([Aeq, A]), np.concatenate([beq, b]), Aeq.shape[0]
        quadprog = _quadprog()
        try:
            if rows.shape[0] == 0:
                return quadprog.solve_qp(H, -f)[0]
            return quadprog.solve_qp(H, -f, np.ascontiguousarray(-rows.T), -bounds, meq)[0]
        except ValueError as error:
            if "inconsistent" not in str(error):
                raise
        raise _infeasible(A, b, Aeq, beq, delta)


def _infeasible(A, b, Aeq, beq, delta):
    """The error for constraints that cannot all hold, naming the rows the least-violation point still breaks.

    The least-violation problem: min ½‖s‖² + ½·1e-9‖u‖² over (u, s) with A u − b ≤ s, s ≥ 0 and
    |Aeq u − beq| − δ ≤ s_eq, which is always feasible.
    """
    quadprog = _quadprog()
    n, p, p_eq = A.shape[1], A.shape[0], Aeq.shape[0]
    m = p + p_eq
    size = n + m
    G = np.diag(np.concatenate([np.full(n, 1e-9), np.ones(m)]))
    blocks, bounds = [], []
    if p:
        blocks.append(np.hstack([A, -np.eye(p), np.zeros((p, p_eq))]))
        bounds.append(b)
    if p_eq:
        slack = np.hstack([np.zeros((p_eq, p)), -np.eye(p_eq)])
        blocks += [np.hstack([Aeq, slack]), np.hstack([-Aeq, slack])]
        bounds += [beq + delta, -beq + delta]
    blocks.append(np.hstack([np.zeros((m, n)), -np.eye(m)]))
    bounds.append(np.zeros(m))
    rows, upper = np.vstack(blocks), np.concatenate(bounds)
    solution = quadprog.solve_qp(G, np.zeros(size), np.ascontiguousarray(-rows.T), -upper)[0]
    u, slack = solution[:n], solution[n:]
    scale = np.maximum(1.0, np.abs(np.concatenate([b, beq])))
    broken = np.flatnonzero(slack > VIOLATION_TOLERANCE * scale)
    rows_bad = [int(i) for i in broken if i < p]
    eq_bad = [int(i - p) for i in broken if i >= p]
    parts = []
    if rows_bad:
        shown = ", ".join(f"{i} (A[{i}] u = {A[i] @ u:.4g} > b[{i}] = {b[i]:.4g})" for i in rows_bad[:8])
        parts.append(f"inequality row(s) {shown}{' …' if len(rows_bad) > 8 else ''}")
    if eq_bad:
        shown = ", ".join(f"{i} (Aeq[{i}] u = {Aeq[i] @ u:.4g} ≠ beq[{i}] = {beq[i]:.4g})" for i in eq_bad[:8])
        parts.append(f"equality row(s) {shown}{' …' if len(eq_bad) > 8 else ''}")
    where = " and ".join(parts) if parts else "rows that quadprog's rounding breaks (the least violation is below "\
                                             f"{VIOLATION_TOLERANCE:g})"
    return InfeasibleProblemError(
        f"the constraints cannot all hold (no u satisfies A u <= b and Aeq u = beq together): at the u that "
        f"violates them least, {where} stay violated (rows counted from 0). Loosen or drop one of them; for a "
        f"robot, check that it starts inside every constraint (joint limits, walls, safe zones).",
        rows_bad, eq_bad)
