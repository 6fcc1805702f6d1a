"""The unilateral radial foundation on the quadrature grid: one solver for statics, contact and dynamics.

Sec. 2.4.2 (static) and Sec. 3.4.2 (inside each Newmark step). On the grid the radial displacement is
w = w_lin + H f with the compensation force f = χ [(α + γ∂θ) w + β] on the reduced set χ
(:mod:`ringtire.engine.operator`). Two methods solve this discrete problem, both compiled
(:mod:`ringtire.engine.kernels`):

* ``"compensation"`` — the thesis's fixed point f ← χ(w)(α w + β), w ← w_lin + H f, Eqs. (2.21)-(2.27)
  and (3.35)-(3.40);
* ``"active-set"`` — semi-smooth Newton: on a trial set C solve (I − Ĥ_CC) f_C = (Ĥ-law of w_lin)_C + β_C,
  then update C from the sign of d, until C repeats (docs/model.md §6.3, in Schur form on the reduced
  points).

What stays in Python is what is genuinely bookkeeping: the threshold safeguard (points that flip state at
every iteration are held at d = 0 with a partial force) and the errors with their residual histories.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ConvergenceError, EquilibriumError
from ..model.harmonics import grid_trig
from . import energy
from .operator import GridOperator

__all__ = [
    "METHODS",
    "solve_foundation",
    "threshold_system",
    "settle_cycle",
    "check_support",
    "off_threshold",
    "CYCLE_TOL",
    "DIRECT_SOLVE_CONTRACTION",
    "DEFAULT_LIMITS",
    "active_set_budget",
]

METHODS = ("active-set", "compensation")

#: Contraction ‖Ĥ‖ above which the active set solves each set exactly instead of iterating (iterating costs
#: one FFT pair per digit/log10(1/contraction); an exact solve, a factorisation or CG, once).
DIRECT_SOLVE_CONTRACTION = 0.05
#: Relative tolerance of the threshold safeguard (points that flip state at every iteration are held at
#: d = 0 with a partial force; round-off of the dense solve, 1e-6 of the deflection at most).
CYCLE_TOL = 1e-6
#: Translation stiffness of the active foundation, relative to the fully supported K_r π, below which
#: the supported region no longer restrains a rigid translation (no unique equilibrium).
SUPPORT_TOL = 1e-9
#: Work of the active set's conjugate gradients, over all its sets, after which a static solve (an energy
#: minimisation, default iteration limit) hands over to the energy descent: the larger of ACTIVE_SET_BUDGET
#: descent steps (a (2N + 1)² Cholesky, k³/3 flops) and ACTIVE_SET_FLOOR flops, a product counted as
#: PRODUCT_FLOPS M log2 M flops: a product (an FFT pair and the set's gather and scatter) took 16 µs at M = 1536,
#: as long as 15 M log2 M flops of the Cholesky (1.3 ms for k = 377, 14 Gflop/s). On foundations 10^7-10^8 times
#: the ring's bending the sets of ~800 of 1600 points keep changing and each takes ~1600 products (1/(1 − ρ) ~
#: 1e7): 100 iterations took 3 s (seed 11, #265). Counted at 5 M log2 M, the budget of 40 steps let the active
#: set spend 0.1-0.17 s, ~3 times the 40 steps' time, on the 18 slowest designs of seeds 7 and 11; at 15 M log2 M
#: their sum fell from 4.2 to 3.0 s (the floor, ~0.1 s at small N, unchanged).
ACTIVE_SET_BUDGET, ACTIVE_SET_FLOOR, PRODUCT_FLOPS = 40, 6e8, 15
#: Iterations over which a static compensation iteration (an energy minimisation, default limit) measures the
#: decay of its change, to hand over to the energy descent as soon as that decay cannot reach rtol within the
#: limit (:func:`ringtire.engine.kernels.compensation`). A foundation 10^7-10^8 times the ring's bending has
#: ρ = 1 to round-off; its changes decayed like 1/iteration and were 1e-4..1e-9 short of rtol after the 10,000
#: iterations (0.2-0.35 s; 6 of 3,000 random static designs, seeds 7 and 11).
COMPENSATION_WINDOW = 500
#: Default iteration limits per method.
DEFAULT_LIMITS = {"active-set": 100, "compensation": 10_000}


def solve_foundation(
    op: GridOperator,
    w_lin: NDArray[np.float64],
    beta: float | NDArray[np.float64],
    *,
    method: str,
    chi0: NDArray[np.bool_] | None = None,
    f0: NDArray[np.float64] | None = None,
    rtol: float = 1e-10,
    max_iter: int | None = None,
    want_w: bool = True,
) -> tuple[NDArray[np.float64] | None, NDArray[np.float64], NDArray[np.bool_], list[float]]:
    """Solve w = w_lin + H f, f = χ(w + u0) ((α + γ∂θ) w + β) on the grid.

    Parameters
    ----------
    op
        Grid operator and spring law.
    w_lin
        Radial displacement with the linear foundation (m,) [m].
    beta
        Constant part of the compensation force [N/rad], scalar or (m,).
    method
        ``"active-set"`` or ``"compensation"``.
    chi0
        Initial reduced set for the active set (default: the set of w_lin); a Newmark step passes the
        previous step's.
    f0
        Initial guess of the compensation force (default 0); a Newmark step extrapolates it in time.
    rtol
        Stop when the relative change of w is <= rtol (compensation), or when the next iterate of the
        iterative solve on a set would change w by less than rtol · max|w| (active set).
    max_iter
        Iteration limit (default 100 for the active set, 10000 for the compensation).
    want_w
        False skips the final w = w_lin + H f (returned as None; a caller that needs only f saves an FFT pair).

    Returns
    -------
    w, f, chi, history
        Displacement w = w_lin + H f and compensation force, reduced set, and per iteration the relative
        change of w (compensation) or the number of grid points that switched state (active set; a
        negative entry counts the points held at the threshold by the safeguard).

    Raises
    ------
    ConvergenceError
        No convergence within ``max_iter``, or a cycle the safeguard cannot settle (with the history).
    EquilibriumError
        The trial set leaves the ring unsupported (I − Ĥ_CC not positive definite).
    """
    from . import kernels  # compiled on first use; importing numba is kept out of `import ringtire`

    limit = int(max_iter or DEFAULT_LIMITS[method])
    if np.ndim(beta):
        beta_arr = np.ascontiguousarray(beta, dtype=float)
    else:
        beta_arr = np.full(w_lin.shape, float(beta))
    w_lin = np.ascontiguousarray(w_lin, dtype=float)
    f = np.zeros_like(w_lin) if f0 is None else np.ascontiguousarray(f0, dtype=float)
    hist = np.zeros(limit + 1)
    side = float(op.law.side)
    hopeless = _compensation_hopeless(op, rtol, limit) if method == "compensation" else None
    # A static solve on the default limit has the energy descent to fall back on: its set methods may stop early.
    fallback = max_iter is None and energy.applies(op, beta)
    if hopeless is not None and fallback:
        return _descend(op, w_lin, float(beta_arr[0]), hopeless)  # its iterations could not reach rtol
    if method == "compensation":
        window = COMPENSATION_WINDOW if fallback else 0
        status, f, chi, other, n = kernels.compensation(
            w_lin, beta_arr, f, op.transfer, op.slope_spectrum, op.m, op.alpha, op.gamma, op.u0, side, rtol,
            limit, window, hist,
        )  # fmt: skip
    else:
        chi = op.reduced(w_lin) if chi0 is None else np.ascontiguousarray(chi0, dtype=bool)
        budget = active_set_budget(op.unknowns, op.m) if fallback else np.inf
        status, f, chi, other, n = kernels.active_set(
            w_lin, beta_arr, chi, f, op.transfer, op.slope_spectrum, op.slope_kernel, op.m, op.alpha, op.gamma,
            op.u0, side, rtol, limit, op.contraction, op.gain, op.contraction > DIRECT_SOLVE_CONTRACTION,
            op.symmetric, budget, hist,
        )  # fmt: skip
    history = hist[: n + (status in (kernels.INNER_FAIL, kernels.UNSUPPORTED))].tolist()
    if status == kernels.OK:
        return (w_lin + op.apply(f) if want_w else None), f, chi, history
    if status == kernels.CYCLE:
        try:
            w, f, chi = settle_cycle(op, w_lin, beta_arr, chi, other, history)
            return w, f, chi, history
        except ConvergenceError as exc:
            failure = exc
    else:
        failure = _failure(method, status, int(np.count_nonzero(chi)), op.m, limit, rtol, history)
    if not fallback:
        raise failure  # an explicit limit is the caller's; a damped step has no energy to descend
    return _descend(op, w_lin, float(beta_arr[0]), failure)


def active_set_budget(unknowns: int, m: int) -> float:
    """Conjugate-gradient products the active set on m grid points may spend before the energy descent (``unknowns``
    k: :attr:`GridOperator.unknowns`) takes over."""
    k = float(unknowns)
    return max(ACTIVE_SET_BUDGET * k**3 / 3, ACTIVE_SET_FLOOR) / (PRODUCT_FLOPS * m * math.log2(m))


def _compensation_hopeless(op: GridOperator, rtol: float, limit: int) -> ConvergenceError | None:
    """The error of a compensation iteration that cannot converge in ``limit`` iterations, else None.

    The iteration contracts by at most ρ = ‖Ĥ‖ (``op.contraction``) a step, so reaching ``rtol`` takes about
    log(rtol)/log(ρ) iterations; with ρ within ~1e-3 of 1 (a foundation much stiffer than the ring's
    bending) that exceeds the limit, and the solver goes to its fallback without spending them.
    """
    rho = op.contraction
    if not 0 < rho < 1:
        return None
    needed = np.log(rtol) / np.log(rho)
    if needed <= limit:
        return None
    return ConvergenceError(
        f"compensation iteration: its contraction factor {rho:.9g} needs ~{needed:.2g} iterations to reach rtol "
        f"{rtol:.1e} (limit {limit}) — try method='active-set'",
        [],
    )


def _descend(
    op: GridOperator, w_lin: NDArray[np.float64], beta: float, failure: ConvergenceError
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_], list[float]]:
    """The energy descent after a failed kernel method; its unboundedness is the physical refusal."""
    history = list(failure.history)
    try:
        f, _, chi, _, history = energy.descend(op, w_lin, beta, history=history)
    except EquilibriumError as exc:
        raise EquilibriumError(f"{failure.message}; the energy descent finds no equilibrium either", history) from exc
    except ConvergenceError:
        raise ConvergenceError(f"{failure.message}; the energy descent did not converge either", history) from None
    return w_lin + op.apply(f), f, chi, history


def check_support(foundation: object, reduced: NDArray[np.bool_]) -> None:
    """Raise if the active radial springs (plus K_θ) of ``foundation`` no longer restrain a rigid translation.

    ``reduced`` marks the reduced springs on the quadrature grid (:func:`ringtire.model.harmonics.grid`).
    """
    from .kernels import unsupported

    k_r, k_theta = float(foundation.k_r), float(foundation.k_theta)  # type: ignore[attr-defined]
    retained = float(foundation.law.retained)  # type: ignore[attr-defined]  # a reduced spring keeps this fraction
    reduced = np.array(reduced, dtype=np.bool_, order="C")  # (the compiled check's one signature)
    if unsupported(reduced, k_r, k_theta, retained, *grid_trig(reduced.size), SUPPORT_TOL):
        active = ~reduced
        m = reduced.size
        raise EquilibriumError(
            f"the supported region cannot hold the ring: {int(active.sum())} of {m} radial springs "
            f"are active ({foundation.kind} foundation, k_theta = 0) and they do not restrain a rigid translation, "  # type: ignore[attr-defined]
            "so there is no unique equilibrium"
        )


def _failure(
    method: str, status: int, n_set: int, m: int, limit: int, rtol: float, history: list[float]
) -> ConvergenceError:
    """The error of a failed kernel status, with the history."""
    from . import kernels

    if status == kernels.UNSUPPORTED:
        return EquilibriumError(
            f"active set: the {n_set} collapsed of {m} grid points leave the ring unsupported "
            "(I − α H_CC is not positive definite): no unique equilibrium on this set; try method='compensation'",
            history,
        )
    if status == kernels.INNER_FAIL:
        last = history[-1] if history else float("nan")
        return ConvergenceError(
            f"active set: the solve on a set of {n_set} collapsed points did not converge (relative residual {last:.2e})",
            history,
        )
    if method == "compensation":
        last = history[-1] if history else float("nan")
        return ConvergenceError(
            f"compensation iteration: no convergence in {limit} iterations (last change {last:.2e} > rtol {rtol:.1e}); the "
            "contraction factor is close to 1 — try method='active-set'",
            history,
        )
    return ConvergenceError(f"active set: no convergence in {limit} iterations", history)


def settle_cycle(
    op: GridOperator,
    w_lin: NDArray[np.float64],
    beta: NDArray[np.float64],
    chi_a: NDArray[np.bool_],
    chi_b: NDArray[np.bool_],
    history: list[float],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Settle points that flip state at every iteration by holding them at the threshold, d = 0.

    With foundation damping the compensation force jumps by C_Er ẇ where a spring collapses, so a point
    with d ≈ 0 can have no consistent state: collapsed, the released damper force pushes it to d > 0;
    active, it pulls it to d < 0. The solution then sits at d = 0 with a partial force (the spoke just
    taut, its damper carrying part of its force). Those points Z get the unknown force that keeps
    w + u0 = 0; the points reduced in both states keep their law. The partial force must lie between
    the two states' (0 and the reduced law's): otherwise the cycle is a genuine failure.
    """
    z = chi_a ^ chi_b
    both = chi_a & chi_b
    try:
        f, _ = threshold_system(op, w_lin, beta, both, z)
    except np.linalg.LinAlgError:
        raise ConvergenceError("the collapsed set cycles and its threshold points cannot be settled", history) from None
    w = w_lin + op.apply(f)
    history.append(-float(np.count_nonzero(z)))  # negative: points held at the threshold by the safeguard
    full = op.slope(w) + beta  # the force a reduced spring would have there
    fz, lim = f[z], full[z]
    slack = CYCLE_TOL * (np.abs(lim) + np.abs(fz).max())
    inside = (fz >= np.minimum(0.0, lim) - slack) & (fz <= np.maximum(0.0, lim) + slack)
    worst = off_threshold(op, w, both, z, max(float(np.abs(w).max()), float(np.abs(w_lin).max())))
    if not inside.all() or worst > CYCLE_TOL:
        raise ConvergenceError(
            f"the collapsed set cycles: {int(z.sum())} grid points at the threshold cannot be settled "
            f"(force within the two states' bounds: {bool(inside.all())}; other points off by {worst:.1e} × max|w|)",
            history,
        )
    return w, f, both | z


def off_threshold(
    op: GridOperator, w: NDArray[np.float64], both: NDArray[np.bool_], z: NDArray[np.bool_], scale: float
) -> float:
    """The largest |w + u0| of the points outside Z whose state differs from the set ``both``, relative to
    ``scale`` (max|w|, or |u0| if larger): 0 when the safeguard's solution is consistent."""
    d = w + op.u0
    others = ~z & (op.law.reduced(d) != both)
    return float(np.abs(d[others]).max()) / max(scale, abs(op.u0), 1e-300) if others.any() else 0.0


def threshold_system(
    op: GridOperator,
    w_lin: NDArray[np.float64],
    beta: NDArray[np.float64],
    both: NDArray[np.bool_],
    z: NDArray[np.bool_],
    act: NDArray[np.bool_] | None = None,
    g0: NDArray[np.float64] | None = None,
    k_t: float = np.inf,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """One dense solve with reduced points C (``both``), threshold points Z and, optionally, contact points I.

    Rows: C: f − Ĥ(f − P) = law(w_lin) + β; Z: H(f − P) = −u0 − w_lin (held at d = 0, force free);
    I: −H f + (H + I/K_t) P = w_lin − g0 (contact with the tread). Returns f and P on the grid.
    """
    fidx = np.flatnonzero(both | z)
    iidx = np.flatnonzero(act) if act is not None else np.zeros(0, dtype=np.intp)
    rows_c, rows_z = np.flatnonzero(both[fidx]), np.flatnonzero(z[fidx])
    nf = fidx.size
    a = np.zeros((nf + iidx.size, nf + iidx.size))
    rhs = np.zeros(nf + iidx.size)
    if rows_c.size:
        rc = fidx[rows_c]
        a[rows_c, :nf] = -op.block(rc, fidx, slope=True)
        a[rows_c, rows_c] += 1.0
        a[rows_c, nf:] = op.block(rc, iidx, slope=True)
        rhs[rows_c] = op.slope(w_lin)[rc] + beta[rc]
    if rows_z.size:
        rz = fidx[rows_z]
        a[rows_z, :nf] = op.block(rz, fidx)
        a[rows_z, nf:] = -op.block(rz, iidx)
        rhs[rows_z] = -op.u0 - w_lin[rz]
    if iidx.size:
        a[nf:, :nf] = -op.block(iidx, fidx)
        a[nf:, nf:] = op.block(iidx, iidx) + np.eye(iidx.size) / k_t
        rhs[nf:] = w_lin[iidx] - g0[iidx]
    sol = np.linalg.solve(a, rhs)
    f = np.zeros_like(w_lin)
    p = np.zeros_like(w_lin)
    f[fidx] = sol[:nf]
    p[iidx] = sol[nf:]
    return f, p
