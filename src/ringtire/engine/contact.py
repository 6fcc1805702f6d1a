"""The contact set solver: the tread's Signorini contact and the reduced foundation on fixed and updated sets.

The unknowns on the grid are the compensation force f of the reduced springs (set C) and the contact force
P ≥ 0 of the tread (set I, inside a window): w = w_lin + H (f − P), g = g0 − w + P/K_t (docs/model.md §8).
On fixed sets the equations are linear and solved exactly by a Schur complement whose factorisation is
cached per set pair on the operator (:func:`solve_sets`), or by compiled sweeps inside a Newmark step
(:func:`ringtire.engine.kernels.sweeps`); the sets are updated from the signs of d = w + u0 and of
P/K_t − g until they repeat (:func:`lcp`), with the threshold safeguard (:func:`threshold_sets`) and a
projected fixed point (:func:`projected`) when they cycle. :func:`feedback` is the thesis's P-controller.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ConvergenceError, EquilibriumError
from . import energy
from .foundation import CYCLE_TOL, off_threshold, solve_foundation, threshold_system
from .operator import GridOperator

#: Set updates of the joint active set after which a static problem goes to the energy descent, or earlier, from
#: DESCENT_MIN updates on, once the set factorisations, Σ (|C| + |I|)³ with the next update's, would exceed
#: DESCENT_BUDGET descent steps (k³, k = 2N + 1 its unknowns) and DESCENT_FLOOR (~40 ms of factorisations): on a
#: foundation 10^6-10^8 times the ring's bending the sets swing by hundreds of points an update, each a new
#: factorisation of up to ~1000 points with its Schur solves (~40-90 ms), where a descent step costs one k × k
#: Cholesky. Of 600 random contact designs (seed 8) ~90 % end within 10 updates, none of them near the floor;
#: from the first update (DESCENT_MIN = 0, not 5) the slowest of seeds 8 and 12 took 0.44 s instead of 0.69 s and
#: the 13 slowest 3.5 s of CPU instead of 5.7 s, with the same outcomes.
DESCENT_AFTER, DESCENT_MIN, DESCENT_BUDGET, DESCENT_FLOOR = 20, 0, 40, 1e9
#: Newton steps of that early descent: where it fails (a ring whose translation the foundation barely
#: restrains, too ill-conditioned for the displacement form), the set updates go on after ~0.1 s, not 1 s.
EARLY_DESCENT_LIMIT = 50

#: Sets of more points (collapsed and contact) than HESSIAN_SET_RATIO times the k Fourier columns of a symmetric
#: operator are solved as one k × k system in those columns (:func:`_hessian_sets`), not by the Schur complement
#: on their points.
HESSIAN_SET_RATIO = 1.0

#: What the joint solvers return: the compensation force f and the contact force P on the grid, the reduced set χ,
#: the contact set I and the history of the solve.
Solution = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], list[float]]

__all__ = [
    "ContactProblem",
    "solve_sets",
    "set_entry",
    "lcp",
    "threshold_sets",
    "projected",
    "feedback",
    "contact_state",
    "refine",
]


@dataclass
class ContactProblem:
    """Everything fixed during one contact solve: operators, the gap of the undeformed ring, the loads."""

    op: GridOperator
    k_t: float  # tread stiffness per radian [N/m/rad]
    w_lin: NDArray[np.float64]
    g0: NDArray[np.float64]  # inf where the ray misses the road
    beta: Any = 0.0  # constant part of the compensation force: K_r u0 (statics) or a grid array (Newmark)
    unilateral: bool = True  # whether the foundation has reduced springs

    @property
    def m(self) -> int:
        return self.op.m


def solve_sets(
    pb: ContactProblem, chi: NDArray[np.bool_], act: NDArray[np.intp], rate: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.float64], ...]:
    """f and P on fixed collapsed set ``chi`` and contact set ``act`` (grid indices), by the Schur complement.

    With ``rate`` (∂g0/∂δ on ``act``) also (∂f/∂δ, ∂P/∂δ): the same sets' solution for w_lin = 0, β = 0 and the gap
    ``rate`` (:func:`ringtire.contact.carry.sets_rate`), from the same factorisation, in one solve of two
    right-hand sides where the sets are solved in Fourier coordinates (:func:`_hessian_sets`)."""
    cidx = chi.nonzero()[0] if pb.unilateral else np.zeros(0, dtype=np.intp)
    rhs_i = pb.w_lin[act] - pb.g0[act]
    entry = set_entry(pb, chi, act, cidx)
    if entry[0] == "hessian":  # the sets in the Fourier coordinates of a symmetric operator (:func:`_hessian_sets`)
        return _hessian_solve(pb, entry[1], cidx, act, rhs_i, rate)
    f, p = _schur_solve(pb, entry, cidx, act, rhs_i, pb.w_lin, pb.beta)
    if rate is None:
        return f, p
    return f, p, *_schur_solve(pb, entry, cidx, act, -rate, np.zeros(pb.m), 0.0)  # w_lin = 0, β = 0, g0 = rate on I


def set_entry(
    pb: ContactProblem, chi: NDArray[np.bool_], act: NDArray[np.intp], cidx: NDArray[np.intp] | None = None,
    collapsed: bool | None = None,
) -> tuple[Any, ...]:  # fmt: skip
    """The factors of :func:`solve_sets` for the collapsed set ``chi`` (its points ``cidx``, found here when not
    given; ``collapsed``: whether it has any on a unilateral foundation, when known) and the contact points ``act``.
    Everything that depends on the sets only is cached on the operator: a rolling run (or a stiffness curve, a load
    search's prediction and its solve) revisits the same sets."""
    if collapsed is None:
        collapsed = cidx.size > 0 if cidx is not None else bool(pb.unilateral) and bool(chi.any())
    key = (chi.tobytes() if collapsed else b"") + b"|" + act.tobytes()
    entry = pb.op.schur.get(key)
    if entry is None:
        if cidx is None:
            cidx = chi.nonzero()[0] if pb.unilateral else np.zeros(0, dtype=np.intp)
        entry = pb.op.schur.put(key, _set_factors(pb, chi, cidx, act))
    return entry


def _schur_solve(
    pb: ContactProblem,
    entry: tuple[Any, ...],
    cidx: NDArray[np.intp],
    act: NDArray[np.intp],
    rhs_i: NDArray[np.float64],
    w_lin: NDArray[np.float64],
    beta: Any,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """f and P of :func:`solve_sets` by the Schur complement of the sets' cached ``entry`` (``rhs_i`` = w_lin − g0 on
    I), for the displacement ``w_lin`` and constant ``beta`` of the compensation force given (``pb``'s, or 0 for the
    gap's rate)."""
    from scipy.linalg.lapack import dgetrs

    m = pb.m
    op = pb.op
    f = np.zeros(m)
    p = np.zeros(m)
    fac, y, h_ic, a_fac = entry
    if cidx.size:
        beta_c = beta[cidx] if np.ndim(beta) else beta
        # (α + γ∂θ) w_lin + β on C; without other loads w_lin = 0 and its transform pair is saved.
        r_c = (op.slope(w_lin)[cidx] if w_lin.any() else np.zeros(cidx.size)) + beta_c
        if fac[0] == "fourier-lu":  # in the Fourier coordinates of the factorisation (:func:`_fourier_sets`)
            lu, piv, _, fourier = fac[1]
            f[cidx] = r_c
            z = dgetrs(lu, piv, fourier.T @ f)[0]  # Q⁻¹ Fᵀ_C r_C: all of F on the grid, no gather of its rows
            if act.size:
                p[act] = p_i = _solve_factored(a_fac, rhs_i + h_ic @ z)
                z -= y @ p_i
            f[cidx] += (fourier @ z)[cidx]
            return f, p
        s_rhs = op.solve(fac, r_c)
        if act.size:
            p_i = _solve_factored(a_fac, rhs_i + h_ic @ s_rhs)
            p[act] = p_i
            f[cidx] = s_rhs - y @ p_i
        else:
            f[cidx] = s_rhs
    elif act.size:
        p[act] = _solve_factored(a_fac, rhs_i)
    return f, p


def _set_factors(
    pb: ContactProblem, chi: NDArray[np.bool_], cidx: NDArray[np.intp], act: NDArray[np.intp]
) -> tuple[Any, ...]:
    """(factorisation of S = I − Ĥ_CC, Y, H_IC, factorisation of the contact set's matrix) of :func:`solve_sets`."""
    op = pb.op
    if op.symmetric and HESSIAN_SET_RATIO * op.unknowns < cidx.size + act.size and op.spectral_root() is not None:
        return _hessian_sets(pb, cidx, act)
    if not cidx.size:
        a_ii = op.block(act, act)
        a_ii.flat[:: act.size + 1] += 1.0 / pb.k_t
        return None, None, None, (_factor_block(a_ii, op.symmetric) if act.size else None)
    # Eq. C: (I − Ĥ_CC) f_C + Ĥ_CI P_I = law(w_lin)_C + β; Eq. I: −H_IC f_C + (H_II + I/K_t) P_I = w_lin,I − g0_I.
    fac = op.factor(chi, cidx)
    if fac is None:
        raise EquilibriumError(
            f"contact: the {cidx.size} collapsed grid points leave the ring unsupported "
            "(I − K_r H_CC is not positive definite)"
        )
    if fac[0] == "fourier-lu":
        return _fourier_sets(op, fac, act, pb.k_t)
    y = h_ic = None
    a_ii = op.block(act, act)
    a_ii.flat[:: act.size + 1] += 1.0 / pb.k_t
    if act.size:
        y = op.solve(fac, op.block(cidx, act, slope=True))  # S⁻¹ Ĥ_CI
        h_ic = op.block(act, cidx)
        a_ii = a_ii + h_ic @ y
    return fac, y, h_ic, (_factor_block(a_ii, op.symmetric) if act.size else None)


def _hessian_sets(pb: ContactProblem, cidx: NDArray[np.intp], act: NDArray[np.intp]) -> tuple[Any, ...]:
    """The sets of a symmetric operator as one k × k system in the Fourier coordinates of H = F Λ Fᵀ.

    On the sets the net force r = f − P is linear in w: r = d w + b with d = α on C, −K_t on I (both on a point of
    both) and b = β on C, K_t g0 on I; with w = w_lin + F L z (L = Λ^½) the equations are (I − L Fᵀ D F L) z =
    L Fᵀ (D w_lin + b), the energy's Hessian on the sets scaled (:meth:`~ringtire.engine.operator.GridOperator.
    set_factor`: one Gram matrix and a k × k Cholesky, no block of the grid), and f and P are the sets' laws at
    that w. Returns ("hessian", Cholesky factor, None, None)."""
    op = pb.op
    d = np.zeros(pb.m)
    d[cidx] = op.alpha
    d[act] -= pb.k_t
    c = op.set_factor(d)
    if c is None:
        raise EquilibriumError(
            f"contact: the {cidx.size} collapsed and {act.size} contact grid points leave the ring unsupported "
            "(their equations' matrix is not positive definite)"
        )
    return "hessian", c, None, None


def _hessian_solve(
    pb: ContactProblem,
    c: NDArray[np.float64],
    cidx: NDArray[np.intp],
    act: NDArray[np.intp],
    rhs_i: NDArray[np.float64],
    rate: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], ...]:
    """f and P on the sets of :func:`_hessian_sets` from its factor ``c`` (``rhs_i`` = w_lin − g0 on I), and with
    ``rate`` those of the gap ``rate`` alone (:func:`solve_sets`): compiled (:func:`ringtire.engine.setsolve.
    fourier_sets_solve`), one call for the two dozen array operations and BLAS calls of its steps."""
    from .setsolve import fourier_sets_solve  # compiled; importing numba is kept out of `import ringtire`

    op = pb.op
    law_c = pb.beta[cidx] if np.ndim(pb.beta) else np.full(cidx.size, float(pb.beta))
    # (law_c and rhs_i are new arrays of a gather: contiguous floats already)
    f, p, df, dp = fourier_sets_solve(
        c, op.spectral_root(), *op.columns(), cidx, act, float(op.alpha), float(pb.k_t), law_c,
        np.ascontiguousarray(pb.w_lin, dtype=float), rhs_i,
        _NO_RATE if rate is None else np.ascontiguousarray(rate, dtype=float),
    )  # fmt: skip
    return (f, p) if rate is None else (f, p, df, dp)


#: The rate of :func:`_hessian_solve` when none is asked for (the compiled solve's empty array).
_NO_RATE = np.zeros(0)


def _fourier_sets(op: GridOperator, fac: tuple[str, Any], act: NDArray[np.intp], k_t: float) -> tuple[Any, ...]:
    """The contact set's part of :func:`solve_sets` in the Fourier coordinates of a non-symmetric set's factorisation.

    With Ĥ = F B Fᵀ, H = F T Fᵀ (T B⁻¹ = D, the blocks of 1/(α + iγn)) and Q = B⁻¹ − G (G = Fᵀ_C F_C, ``fac``
    holds Q's LU: S⁻¹ = I + F_C Q⁻¹ Fᵀ_C), the push-through identities S⁻¹ F_C B = F_C Q⁻¹ and Fᵀ_C S⁻¹ = B Q⁻¹ Fᵀ_C
    turn the Schur complement into H_II + I/K_t + H_IC S⁻¹ Ĥ_CI = I/K_t + F_I D Q⁻¹ Fᵀ_I and the solve into
    k-vectors: with z = Q⁻¹ Fᵀ_C r_C, P_I = A⁻¹ (r_I + F_I D z) and f_C = r_C + F_C (z − Q⁻¹ Fᵀ_I P_I). No |C| × |I|
    block nor its solve with S: O(k² |I|) per set pair instead of O(|C| k |I|) and their gathers. Returns (fac,
    Q⁻¹ Fᵀ_I, F_I D, LU of A).
    """
    from scipy.linalg.lapack import dgetrs

    if not act.size:
        return fac, None, None, None
    lu, piv, _, fourier = fac[1]
    f_i = fourier[act]
    d_i = op.times_blocks(f_i, "inverse slope")  # F_I D = F_I T B⁻¹
    y = dgetrs(lu, piv, f_i.T)[0]  # Q⁻¹ Fᵀ_I
    a_ii = d_i @ y
    a_ii.flat[:: act.size + 1] += 1.0 / k_t
    return fac, y, d_i, _factor_block(a_ii, False)


def _factor_block(a: NDArray[np.float64], symmetric: bool) -> tuple[str, Any]:
    """Factorisation of the contact set's matrix: Cholesky when symmetric (undamped), LU otherwise."""
    from scipy.linalg.lapack import dgetrf, dpotrf

    if symmetric:
        c, info = dpotrf(a, lower=True, clean=False)
        fac = ("cholesky", c)
    else:
        lu, piv, info = dgetrf(a)  # info > 0: an exactly zero pivot of U
        fac = ("lu", (lu, piv))
    if info != 0:
        raise EquilibriumError(
            f"contact: the {a.shape[0]} contact points' matrix (H_II + I/K_t + coupling) is not positive definite: "
            "the reduced foundation and the contact set do not hold the ring"
        )
    return fac


def _solve_factored(fac: tuple[str, Any], b: NDArray[np.float64]) -> NDArray[np.float64]:
    from scipy.linalg.lapack import dgetrs, dpotrs

    kind, data = fac
    x, _ = dpotrs(data, b, lower=True) if kind == "cholesky" else dgetrs(*data, b)
    return x


def refine(
    pb: ContactProblem, f: NDArray[np.float64], p: NDArray[np.float64], chi: NDArray[np.bool_], act: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """f and P after one step of iterative refinement on their sets (the sets' cached factorisation).

    The residuals of the solved sets, the law's (α + γ∂θ) w + β − f on C and the gap g on I, are solved for
    again as the right-hand side of the same equations (w_lin = 0, β = the law's residual, g0 = g) and the
    correction added: a ring whose translation the foundation barely restrains (a condition number of ~1e8)
    leaves its sets' solve ~1e-7 of the deflection off the gap, which one step brings to round-off.
    """
    w = contact_state(pb, f, p)
    beta = np.broadcast_to(pb.beta, (pb.m,))
    law = np.where(chi, pb.op.slope(w) + beta - f, 0.0) if pb.unilateral else np.zeros(pb.m)
    gap = pb.g0 - w + p / pb.k_t
    correction = dataclasses.replace(pb, w_lin=np.zeros(pb.m), g0=np.where(act, gap, 0.0), beta=law)
    df, dp = solve_sets(correction, chi, np.flatnonzero(act))
    return f + df, p + dp


def contact_state(pb: ContactProblem, f: NDArray[np.float64], p: NDArray[np.float64]) -> NDArray[np.float64]:
    """Radial displacement w = w_lin + H (f − P) on the grid."""
    return pb.w_lin + pb.op.apply(f - p)


def lcp(
    pb: ContactProblem, window: NDArray[np.intp], chi: NDArray[np.bool_], act: NDArray[np.bool_], max_iter: int,
    state: dict[str, Any] | None = None,
) -> Solution:  # fmt: skip
    """Joint primal-dual active set over the collapsed set and the contact set; where the set updates end on the
    solution returned, its w and gap g on the grid (those of :func:`contact_state`, to the bit) go to ``state``.

    Where the problem is an energy minimisation (statics: :func:`ringtire.engine.energy.applies`), a cycle,
    a trial set that does not hold the ring or the iteration limit hand over to the energy descent, which
    converges whenever an equilibrium exists; otherwise (damped or rolling) the threshold safeguard settles a
    cycle. Sets that keep changing (:data:`DESCENT_AFTER`, :data:`DESCENT_BUDGET`) are handed over early; if that
    descent fails (a ring whose translation the foundation barely restrains is too ill-conditioned for it), the
    set updates go on.
    """
    from .setsolve import hessian_update, next_sets  # compiled; importing numba is kept out of `import ringtire`

    history: list[float] = []
    seen: set[bytes] = set()
    scalar_beta = np.ndim(pb.beta) == 0
    fourier: tuple[Any, ...] = ()  # (root, columns, α, β) of the Fourier coordinates, once a set is solved in them
    descent = energy.applies(pb.op, pb.beta)
    op, k_t, side, u0 = pb.op, float(pb.k_t), float(pb.op.law.side), float(pb.op.u0)
    w_lin, g0 = np.ascontiguousarray(pb.w_lin, dtype=float), np.ascontiguousarray(pb.g0, dtype=float)
    in_window = np.zeros(pb.m, dtype=bool)
    in_window[window] = True
    chi, act, unilateral = np.array(chi, dtype=bool), np.array(act, dtype=bool), bool(pb.unilateral)
    step_cost = float(pb.op.unknowns) ** 3 if descent else 0.0  # a descent step's Cholesky
    spent, early = 0.0, descent
    for it in range(max_iter):
        collapsed = np.count_nonzero(chi) if unilateral else 0
        spent += float(collapsed + np.count_nonzero(act)) ** 3  # with this update's
        if early and (
            it == DESCENT_AFTER or (it >= DESCENT_MIN and spent > max(DESCENT_BUDGET * step_cost, DESCENT_FLOOR))
        ):
            early = False
            try:
                return _descend(pb, window, list(history), EARLY_DESCENT_LIMIT)
            except ConvergenceError:  # (EquilibriumError included: the set updates have the last word)
                pass
        try:
            entry = set_entry(pb, chi, act.nonzero()[0], collapsed=collapsed > 0)
        except EquilibriumError:
            if not descent:
                raise
            return _descend(pb, window, history)
        if entry[0] == "hessian" and scalar_beta:  # the set solve and the next sets in one compiled call
            if not fourier:
                fourier = (op.spectral_root(), *op.columns(), float(op.alpha), float(pb.beta))
            root, harm, is_sin, norm, alpha, beta = fourier
            f, p, new_chi, new_act, switched, w, g = hessian_update(
                entry[1], root, harm, is_sin, norm, chi, act, alpha, k_t, beta, w_lin, g0, op.transfer, side, u0,
                unilateral, in_window,
            )  # fmt: skip
        else:
            f, p = solve_sets(pb, chi, act.nonzero()[0])
            # The sets of w = w_lin + H (f − P) and of the gap g0 − w + P/K_t on the window, compiled.
            new_chi, new_act, switched, w, g = next_sets(
                f, f, p, p, 0.0, w_lin, op.transfer, pb.m, side, u0, unilateral, chi, act, g0, in_window, k_t
            )
        history.append(float(switched))
        if switched == 0:
            if state is not None:
                state.update(w=w, g=g)
            return f, p, chi, act, history
        key = new_chi.tobytes() + new_act.tobytes()
        if key in seen and descent:
            return _descend(pb, window, history)
        if key in seen:
            # Safeguard: a spring at the threshold whose damper force jumps (rolling: C_Er Ω w') flips state at
            # every update. Hold such points at d = 0 with a partial force; history marks it with −1.
            history.append(-1.0)
            return threshold_sets(pb, window, chi, new_chi, act | new_act, history)
        seen.add(key)
        chi, act = new_chi, new_act
    if descent:
        return _descend(pb, window, history)
    raise ConvergenceError(f"contact (lcp): no convergence in {max_iter} set updates", history)


def _descend(
    pb: ContactProblem, window: NDArray[np.intp], history: list[float], max_iter: int = energy.DESCENT_LIMIT
) -> Solution:
    """The joint problem by the energy descent (history: a 0 marks the hand-over, then its residuals)."""
    g = np.full(pb.m, np.inf)
    g[window] = pb.g0[window]
    history.append(0.0)
    try:
        f, p, chi, act, history = energy.descend(
            pb.op, pb.w_lin, float(pb.beta), k_t=pb.k_t, g=g, unilateral=pb.unilateral, history=history,
            max_iter=max_iter,
        )  # fmt: skip
    except EquilibriumError as exc:
        raise EquilibriumError(f"contact: {exc.message}", history) from None
    except ConvergenceError as exc:
        raise ConvergenceError(f"contact (lcp): {exc.message}", history) from None
    return f, p, chi, act, history


def threshold_sets(
    pb: ContactProblem,
    window: NDArray[np.intp],
    chi_a: NDArray[np.bool_],
    chi_b: NDArray[np.bool_],
    act: NDArray[np.bool_],
    history: list[float],
) -> Solution:
    """Collapsed set C (in both states), threshold points Z (flipping: w + u0 = 0 with a free force), contact I.

    One dense solve of the joint equations: C rows f − Ĥ(f − P) = law(w_lin) + β; Z rows H(f − P) = −u0 − w_lin;
    I rows −H f + (H + I/K_t) P = w_lin − g0. Contact points that come out with P < 0 leave I (repeat).
    """
    op = pb.op
    both, z = chi_a & chi_b, chi_a ^ chi_b
    beta = pb.beta if np.ndim(pb.beta) else np.full(pb.m, float(pb.beta))
    for _ in range(window.size + 1):
        f, p = threshold_system(op, pb.w_lin, beta, both, z, act, pb.g0, pb.k_t)
        negative = act & (p < 0)
        if not negative.any():
            break
        act = act & ~negative
    w = pb.w_lin + op.apply(f - p)
    g = pb.g0 - w + p / pb.k_t
    scale = max(float(np.abs(w).max()), abs(op.u0), 1e-300)
    bad_gap = np.isfinite(g) & (g < -1e-9 * max(float(np.abs(pb.g0[np.isfinite(pb.g0)]).min()), scale))
    if off_threshold(op, w, both, z, scale) > CYCLE_TOL or bad_gap.any():
        return projected(pb, window, both | z, f, p, 1e-12, 200_000, history)
    return f, p, both | z, act, history


def projected(
    pb: ContactProblem,
    window: NDArray[np.intp],
    chi: NDArray[np.bool_],
    f: NDArray[np.float64],
    p: NDArray[np.float64],
    rtol: float,
    max_iter: int,
    history: list[float],
) -> Solution:
    """Joint projected fixed point for the contact and the foundation (no sets to cycle):

    w = w_lin + H (f − P);  f ← χ(w) ((α + γ∂θ) w + β);  P ← max(0, P − k g),  k = 1/(1/K_t + ‖H_WW‖),

    a projected Richardson step on the contact (rate 1 − k/K_t) and the compensation iteration on the
    foundation. Used when the active sets cycle.
    """
    op = pb.op
    a_win = op.block(window, window)
    k = 1.0 / (1.0 / pb.k_t + np.linalg.norm(a_win, 2))
    beta = pb.beta if np.ndim(pb.beta) else np.full(pb.m, float(pb.beta))
    for _ in range(max_iter):
        w = pb.w_lin + op.apply(f - p)
        if pb.unilateral:
            chi = op.reduced(w)
            f_new = np.where(chi, op.slope(w) + beta, 0.0)
        else:
            f_new = f
        g = pb.g0[window] - w[window] + p[window] / pb.k_t
        p_w = np.maximum(0.0, p[window] - k * g)
        change = max(
            float(np.abs(p_w - p[window]).max()) / max(float(p_w.max()), 1e-300),
            float(np.abs(f_new - f).max()) / max(float(np.abs(f_new).max()), float(p_w.max()), 1e-300),
        )
        p = p.copy()
        p[window] = p_w
        f = f_new
        if change <= rtol:
            history.append(change)
            return f, p, chi, p > 0, history
    raise ConvergenceError(
        f"contact: the projected iteration did not converge in {max_iter} steps (last change {change:.2e})", history
    )


def feedback(
    pb: ContactProblem,
    window: NDArray[np.intp],
    chi: NDArray[np.bool_],
    rtol: float,
    max_iter: int,
    foundation_method: str,
) -> Solution:
    """The thesis's P-controller: P ← max(0, P − k_p g), with the foundation solved after each update."""
    a_win = pb.op.block(window, window)
    a_win[np.diag_indices_from(a_win)] += 1.0 / pb.k_t
    gain = 1.0 / np.linalg.norm(a_win, 2)  # k_p = 1/λ_max of the linear contact compliance
    p = np.zeros(pb.m)
    f = np.zeros(pb.m)
    history: list[float] = []
    worse = 0
    last_pen = math.inf
    for _ in range(max_iter):
        if pb.unilateral:
            w, f, chi, _ = solve_foundation(
                pb.op, pb.w_lin - pb.op.apply(p), pb.beta, method=foundation_method, chi0=chi, f0=f
            )
        else:
            w = pb.w_lin - pb.op.apply(p)
        g = pb.g0[window] - w[window] + p[window] / pb.k_t
        p_new = np.maximum(0.0, p[window] - gain * g)
        pen = float(np.maximum(-g, 0.0).max())
        worse = worse + 1 if pen > last_pen else 0
        last_pen = pen
        if worse >= 3:  # the unilateral foundation made the compliance larger: halve the gain
            gain, worse = gain / 2, 0
        change = float(np.abs(p_new - p[window]).max()) / max(float(p_new.max()), 1e-300)
        history.append(change)
        p[window] = p_new
        if change <= rtol and p_new.max() > 0:
            if pb.unilateral:
                w, f, chi, inner = solve_foundation(
                    pb.op, pb.w_lin - pb.op.apply(p), pb.beta, method=foundation_method, chi0=chi, f0=f
                )
                if any(h < 0 for h in inner):
                    history.append(-1.0)  # the foundation's threshold safeguard held points at d = 0
            return f, p, chi, p > 0, history
    raise ConvergenceError(
        f"contact (feedback): no convergence in {max_iter} pressure updates (last change {history[-1]:.2e} > "
        f"rtol {rtol:.1e}); try method='lcp'",
        history,
    )
