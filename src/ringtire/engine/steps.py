"""Compiled Newmark steps with the unilateral foundation and with rolling contact (docs/model.md §6.5, §9).

A step maps the harmonic state s = (x, v, a) (N+1, 9) by the linear Newmark map and the loads at the new
time (:func:`linear_step`), then solves the grid problem of the step: the reduced springs' compensation
force f (and, rolling, the contact force P) with the compiled set solvers of :mod:`ringtire.engine.kernels`,
and commits the state. :func:`unilateral_steps` and :func:`contact_steps` run whole stretches of steps
(:func:`linear_steps` those of a linear foundation, which have no grid problem);
they return the first step they cannot finish (a set that cycles, an iteration that fails) with
:data:`NEEDS_PYTHON`, and the caller (:mod:`ringtire.solvers.steppers`) settles that one step with the
Python safeguard, or raises with the history, through the same functions :func:`step_inputs`,
:func:`settle` and :func:`commit_unilateral` (:func:`commit_contact`). A kernel changes its state buffers
only when a step is finished, so a step handed back restarts from the same state.

The fixed data come in three named tuples (:class:`Fixed`, :class:`Law`, :class:`Outputs`); the per-step
state is ``state`` (N+1, 9), ``grid`` (4, m): w, ẇ and the last two compensation forces (rolling: f and P;
unilateral (6, m): also the last two H f = w − w_lin, for :func:`first_product`), and the sets ``chi`` (reduced)
and ``act`` (contact).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from ..exceptions import ConvergenceError
from ..jit import njit
from . import kernels
from .foundation import CYCLE_TOL, threshold_system

__all__ = [
    "DONE",
    "NEEDS_PYTHON",
    "Fixed",
    "Law",
    "Outputs",
    "step_inputs",
    "settle",
    "settle_threshold",
    "THRESHOLD_PASSES",
    "FIRST_PRODUCT_POINTS",
    "first_product",
    "commit_unilateral",
    "commit_contact",
    "update_contact_sets",
    "unilateral_steps",
    "linear_steps",
    "contact_steps",
    "to_grid",
    "from_grid",
]

#: Kernel status: the steps up to ``stop`` are done.
DONE = 0
#: Kernel status: the returned step needs the Python path (safeguard, error reporting).
NEEDS_PYTHON = 1

#: Points of the guess that the first trial set's mask removes up to which :func:`first_product` sums them directly
#: (m multiplications each) rather than transforming the masked guess (a transform pair, ~3 us at m = 432).
FIRST_PRODUCT_POINTS = 6

#: Passes of :func:`settle_threshold` before it gives up (each pass moves at least one point between states).
THRESHOLD_PASSES = 100

#: The fixed arrays of a time loop: the Newmark map (N+1, 9, 9), the load gains (terms, N+1, 9) and the
#: time functions (steps+1, terms), the state gain per radial grid-force harmonic (N+1, 9), the Fourier
#: scales of the grid (:func:`ringtire.model.harmonics.spectral_scales`), the grid operator's spectra and
#: kernels, the rows sin θ, cos θ, and the output basis e^{inθ_out} (angles, N+1).
Fixed = namedtuple(
    "Fixed",
    "step_matrix load q_t comp_gain syn_scale dec_scale transfer slope_spectrum slope_kernel kernel trig basis_out",
)
#: The scalars of the foundation and of the solves: slopes α, γ, u0, the removed K_r and C_Er, Δt, the law's
#: side, the method flags, tolerances and limits; rolling: the tread's K_t, the grid weight and the sweeps'.
Law = namedtuple(
    "Law",
    "alpha gamma u0 k_r c_r dt side unilateral compensation direct symmetric rtol limit rho gain set_checks "
    "cycle_tol k_t wq sweep_rtol",
)
#: The output buffers: displacements at the output angles, the harmonic-1 state, the compensation
#: resultants, iterations, the reduced sets, the snapshot index and coefficients; rolling: the road force
#: and the pressure on the window.
Outputs = namedtuple(
    "Outputs", "displacements first comp iterations collapsed snap_index snap_coeffs road_force pressure"
)


@njit(cache=True, inline="always")
def to_grid(c, syn_scale, m):
    """Grid samples (m,) of the field with harmonics c (N+1,) (:func:`ringtire.model.harmonics.synthesize`)."""
    spectrum = np.zeros(m // 2 + 1, dtype=np.complex128)
    spectrum[: c.size] = c * syn_scale
    return np.fft.irfft(spectrum, m)


@njit(cache=True, inline="always")
def from_grid(f, dec_scale):
    """Harmonics (N+1,) of grid samples f (:func:`ringtire.model.harmonics.decompose`)."""
    return np.fft.rfft(f)[: dec_scale.size] * dec_scale


@njit(cache=True)
def grid_into(c, syn_scale, spec, out):
    """:func:`to_grid` into ``out`` (m,) through the work spectrum ``spec`` (m/2 + 1,): the same transform."""
    for k in range(c.size):
        spec[k] = c[k] * syn_scale[k]
    for k in range(c.size, spec.size):
        spec[k] = 0.0
    kernels.c2r(spec, out, kernels.AXIS, False, 1.0 / out.size, 1)
    return out


@njit(cache=True)
def harmonics_into(f, dec_scale, spec, out):
    """:func:`from_grid` into ``out`` (N+1,) through the work spectrum ``spec`` (m/2 + 1,): the same transform."""
    kernels.r2c(f, spec, kernels.AXIS, True, 1.0, 1)
    for k in range(out.size):
        out[k] = spec[k] * dec_scale[k]
    return out


@njit(cache=True, inline="always")
def linear_step(step_matrix, state, q, load, dt):
    """s1 = step_matrix · state + Σ_k q_k load_k per harmonic: the Newmark map of the linear ring.

    Only the displacement rows x1 (3 × 9 each) are multiplied out; v1 = (2/Δt)(x1 − x0) − v0 and
    a1 = (4/Δt²)(x1 − x0) − (4/Δt) v0 − a0 are the map's other six rows (:func:`ringtire.solvers.newmark.newmark_operator`),
    a third of the products.
    """
    s1 = np.empty_like(state)
    cv, ca = 2 / dt, 4 / dt**2
    for n in range(state.shape[0]):
        a0 = a1 = a2 = 0j  # the three rows' sums side by side, each in its order (their additions overlap)
        for j in range(9):
            a0 += step_matrix[n, 0, j] * state[n, j]
            a1 += step_matrix[n, 1, j] * state[n, j]
            a2 += step_matrix[n, 2, j] * state[n, j]
        for k in range(q.size):
            a0 += q[k] * load[k, n, 0]
            a1 += q[k] * load[k, n, 1]
            a2 += q[k] * load[k, n, 2]
        s1[n, 0], s1[n, 1], s1[n, 2] = a0, a1, a2
        for i in range(3):
            dx = s1[n, i] - state[n, i]
            s1[n, 3 + i] = cv * dx - state[n, 3 + i]
            s1[n, 6 + i] = ca * dx - (2 * cv) * state[n, 3 + i] - state[n, 6 + i]
    return s1


@njit(cache=True)
def step_inputs(step, state, grid, fx, law):
    """The linear map of a step and its grid problem's data: (s1, w_lin, β, the extrapolated guess of f).

    β = K_r u0 − C_Er ((2/Δt) w0 + ẇ0): the constant part of f = χ [K_r (w1 + u0) + C_Er ẇ1] with
    ẇ1 = (2/Δt)(w1 − w0) − ẇ0 (docs/model.md §6.5).
    """
    m = grid.shape[1]
    s1 = linear_step(fx.step_matrix, state, fx.q_t[step], fx.load, law.dt)
    beta, guess = np.empty(m), np.empty(m)
    k_u0, cv = law.k_r * law.u0, 2 / law.dt
    for j in range(m):  # the array expressions' operations in one pass
        beta[j] = k_u0 - law.c_r * (cv * grid[0, j] + grid[1, j])
        guess[j] = 2 * grid[2, j] - grid[3, j]
    w_lin = grid_into(s1[:, 0], fx.syn_scale, np.empty(m // 2 + 1, dtype=np.complex128), np.empty(m))
    return s1, w_lin, beta, guess


@njit(cache=True, inline="always")
def _add_grid_force(base, force, fx):
    """base + the state increment of the radial grid force ``force``, and the new w on the grid."""
    spec = np.empty(force.size // 2 + 1, dtype=np.complex128)
    fk = harmonics_into(force, fx.dec_scale, spec, np.empty(fx.dec_scale.size, dtype=np.complex128))
    s1 = np.empty_like(base)
    for n in range(base.shape[0]):
        for i in range(9):
            s1[n, i] = base[n, i] + fx.comp_gain[n, i] * fk[n]
    return s1, grid_into(s1[:, 0], fx.syn_scale, spec, np.empty(force.size))


@njit(cache=True)
def first_product(grid, chi, guess, kernel):
    """(H (χ guess), ok) for a step's first trial set χ without a transform: the guess 2 f_n − f_{n−1} has
    H guess = 2 H f_n − H f_{n−1}, kept on the grid (rows 4, 5: w − w_lin of the steps, the same product up to
    round-off), less the direct sums over the points where χ removes a non-zero guess. Not ok (then transform)
    when more than :data:`FIRST_PRODUCT_POINTS` points are removed."""
    m = chi.size
    removed = 0
    hf = np.empty(m)
    for j in range(m):
        hf[j] = 2 * grid[4, j] - grid[5, j]
        removed += not chi[j] and guess[j] != 0.0
    if removed > FIRST_PRODUCT_POINTS:
        return hf, False
    for j in range(m):
        if not chi[j] and guess[j] != 0.0:
            g = guess[j]
            for i in range(j):
                hf[i] -= kernel[i - j + m] * g
            for i in range(j, m):
                hf[i] -= kernel[i - j] * g
    return hf, True


@njit(cache=True)
def solve_set(w_lin, beta, chi, guess, fx, law, history, hf0, first):
    """The step's reduced set by the law's method (:func:`kernels.active_set_from` or :func:`kernels.compensation`);
    with ``first``, ``hf0`` is H (χ guess) (:func:`first_product`)."""
    m = w_lin.size
    if law.compensation:
        return kernels.compensation(
            w_lin, beta, guess, fx.transfer, fx.slope_spectrum, m, law.alpha, law.gamma, law.u0, law.side,
            law.rtol, law.limit, 0, history,
        )  # fmt: skip
    return kernels.active_set_from(
        w_lin, beta, chi, guess, fx.transfer, fx.slope_spectrum, fx.slope_kernel, m, law.alpha, law.gamma, law.u0,
        law.side, law.rtol, law.limit, law.rho, law.gain, law.direct, law.symmetric, np.inf, history, hf0, first,
    )  # fmt: skip


@njit(cache=True)
def _off_set(out, side, w, u0, chi):
    """out = (:func:`kernels.reduced_set` (side, w + u0) != chi) in two passes; whether any point is off."""
    limit = -kernels.THRESHOLD_RTOL * kernels.largest_abs(w, u0)
    any_off = False
    for j in range(w.size):
        out[j] = (side * (w[j] + u0) < limit) != chi[j]
        any_off = any_off or out[j]
    return any_off


@njit(cache=True)
def settle(s1, w_lin, beta, f, chi, its, fx, law):
    """Check a step's solved set against the exactly consistent w of its harmonic state, and settle it again
    where it moved within the inner tolerance (up to ``set_checks`` times).

    Returns (ok, s1, w1, f, chi, iterations, worst): not ok when the set does not settle: points stay off
    their set by more than ``cycle_tol`` (``worst``: max |w1 + u0| over them, relative to max|w1|).
    """
    worst = 0.0
    off = np.empty(chi.size, dtype=np.bool_)
    for attempt in range(law.set_checks):
        s_new, w1 = _add_grid_force(s1, f, fx)
        if law.compensation or not _off_set(off, law.side, w1, law.u0, chi):
            return True, s_new, w1, f, chi, its, 0.0
        worst = np.abs(w1[off] + law.u0).max() / max(np.abs(w1).max(), 1e-300)
        if attempt == law.set_checks - 1:
            break
        history = np.zeros(law.limit + 1)
        status, f_new, chi_new, _, n = solve_set(w_lin, beta, chi ^ off, f, fx, law, history, w_lin, False)
        its += n
        if status != kernels.OK:  # e.g. points held at d = 0 by the safeguard, off their set by round-off
            return worst <= law.cycle_tol, s_new, w1, f, chi, its, worst
        f, chi = f_new, chi_new
    return worst <= law.cycle_tol, s_new, w1, f, chi, its, worst


def settle_threshold(op, w_lin, beta, chi_a, chi_b, history):
    """Settle a reduced set that cycles between ``chi_a`` and ``chi_b``: points reduced, active or held at d = 0.

    With foundation damping the force of a reduced spring, f = (α + γ∂θ) w + β, does not vanish at the
    threshold d = w + u0 = 0 (β carries C_Er ẇ), so the law is a graph with a jump there: a point at d = 0
    may carry any force between 0 (active) and the reduced law's (the spoke just taut, its damper carrying
    part of its force). The first pass is the safeguard of :func:`ringtire.engine.foundation.settle_cycle`:
    every point that flips, Z = χ_a ⊕ χ_b, held at d = 0. That alone fails where the solution holds only
    some of them: w is a trigonometric polynomial of degree N sampled on M > 2N points, so neighbouring
    points have nearly equal columns of H, and holding two of them at d = 0 needs forces of opposite sign
    far outside their bounds, while the solution holds one and reduces (or releases) the other. Each
    further pass therefore moves the single worst point: a held point whose force leaves its bounds to the
    state of the bound it crossed (0: active; the reduced law: reduced), else a reduced or active point
    whose d has the wrong sign by more than ``CYCLE_TOL`` × max|w| to the held set; until nothing is off
    (pivoting one point at a time: moving all at once overshoots and cycles in the same way). At most
    ``THRESHOLD_PASSES`` passes; a repeated state is a failure.

    Returns (w, f, chi) with chi the reduced and held points; appends −|Z| to ``history`` per pass.

    Raises
    ------
    ConvergenceError
        The states repeat, the passes run out, or a set's threshold system is singular.
    """
    side = float(op.law.side)
    reduced, held = chi_a & chi_b, chi_a ^ chi_b
    scale = max(float(np.abs(w_lin).max()), abs(op.u0), 1e-300)
    seen = set()
    for _ in range(THRESHOLD_PASSES):
        try:
            f, _ = threshold_system(op, w_lin, beta, reduced, held)
        except np.linalg.LinAlgError:
            break
        w = w_lin + op.apply(f)
        history.append(-float(np.count_nonzero(held)))
        full = op.slope(w) + beta  # the force a reduced spring would have
        lo, hi = np.minimum(0.0, full), np.maximum(0.0, full)
        bound = np.abs(full) + (np.abs(f[held]).max() if held.any() else 0.0)
        # Relative excess of a held force over its bounds, and of a wrong-signed d (the safeguard's slacks).
        excess = np.where(held, np.maximum(lo - f, f - hi) / np.maximum(bound, 1e-300), -np.inf) - CYCLE_TOL
        d = side * (w + op.u0) / max(scale, float(np.abs(w).max()))
        wrong = np.where(held, -np.inf, np.where(reduced, d, -d)) - CYCLE_TOL
        if excess.max() <= 0 and wrong.max() <= 0:
            return w, f, reduced | held
        key = (reduced.tobytes(), held.tobytes())
        if key in seen:
            break
        seen.add(key)
        if excess.max() > 0:
            i = int(np.argmax(excess))
            held[i] = False
            reduced[i] = np.sign(f[i] - np.clip(f[i], lo[i], hi[i])) == np.sign(full[i])
        else:
            i = int(np.argmax(wrong))
            held[i], reduced[i] = True, False
    raise ConvergenceError(
        f"the collapsed set cycles: {int(np.count_nonzero(chi_a ^ chi_b))} grid points at the threshold cannot be "
        "settled as reduced, active or held at d = 0",
        history,
    )


@njit(cache=True, inline="always")
def _record(step, s1, state, fx, out):
    """Commit the finished step's harmonic state and record it (harmonic 1, the output angles, snapshots)."""
    state[:] = s1
    out.first[step] = s1[1]
    for a in range(fx.basis_out.shape[0]):
        for d in range(3):
            acc = 0j
            for n in range(s1.shape[0]):
                acc += fx.basis_out[a, n] * s1[n, d]
            out.displacements[step, a, d] = acc.real
    if out.snap_index[step] >= 0:
        out.snap_coeffs[out.snap_index[step]] = s1[:, :3]


@njit(cache=True, inline="always")
def _commit_foundation(step, w1, f, chi, grid, fx, law, out):
    """ẇ on the grid (Newmark), the resultants of the stiffness and damping parts of f, and the reduced set."""
    cv = 2 / law.dt
    f_k, f_c = np.empty(w1.size), np.empty(w1.size)
    for j in range(w1.size):  # the array expressions' operations in one pass
        grid[1, j] = cv * (w1[j] - grid[0, j]) - grid[1, j]
        f_k[j] = law.k_r * (w1[j] + law.u0) if chi[j] else 0.0
        f_c[j] = f[j] - f_k[j]
    for r in range(2):
        out.comp[step, 0, r] = fx.trig[r] @ f_k
        out.comp[step, 1, r] = fx.trig[r] @ f_c
    out.collapsed[step] = chi
    grid[0] = w1


@njit(cache=True)
def commit_unilateral(step, s1, w_lin, w1, f, chi, its, state, grid, sets, fx, law, out):
    """Commit a finished step on the unilateral foundation: state, grid rows, set, outputs."""
    for j in range(w1.size):
        grid[5, j] = grid[4, j]
        grid[4, j] = w1[j] - w_lin[j]  # H f (:func:`first_product`)
    _commit_foundation(step, w1, f, chi, grid, fx, law, out)
    grid[3] = grid[2]
    grid[2] = f
    sets[0] = chi
    out.iterations[step] = its
    _record(step, s1, state, fx, out)


@njit(cache=True)
def unilateral_steps(start, stop, state, grid, sets, fx, law, out):
    """Newmark steps ``start..stop`` on the unilateral foundation (no contact); ``sets[0]`` is the reduced set.

    Returns (step, status): (stop + 1, DONE), or the step that needs the Python path and NEEDS_PYTHON.
    """
    m = grid.shape[1]
    history = np.zeros(law.limit + 1)
    for step in range(start, stop + 1):
        s1, w_lin, beta, guess = step_inputs(step, state, grid, fx, law)
        chi = sets[0].copy()
        if not chi.any() and not kernels.reduced_set(law.side, w_lin + law.u0).any():
            # Nothing reduced before or now: the step is linear (no compensation, no transforms).
            commit_unilateral(step, s1, w_lin, w_lin, np.zeros(m), chi, 0, state, grid, sets, fx, law, out)
            continue
        hf0, first = first_product(grid, chi, guess, fx.kernel)
        status, f, chi, _, its = solve_set(w_lin, beta, chi, guess, fx, law, history, hf0, first)
        if status != kernels.OK:
            return step, NEEDS_PYTHON
        ok, s1, w1, f, chi, its, _ = settle(s1, w_lin, beta, f, chi, its, fx, law)
        if not ok:
            return step, NEEDS_PYTHON  # the set does not settle: Python raises with the detail
        commit_unilateral(step, s1, w_lin, w1, f, chi, its, state, grid, sets, fx, law, out)
    return stop + 1, DONE


@njit(cache=True)
def linear_steps(start, stop, state, dt, fx, out):
    """Newmark steps ``start..stop`` of the linear foundation: the Newmark map and the record of each step, nothing
    on the grid (``fx``'s grid arrays are not read). Returns (stop + 1, DONE)."""
    for step in range(start, stop + 1):
        _record(step, linear_step(fx.step_matrix, state, fx.q_t[step], fx.load, dt), state, fx, out)
    return stop + 1, DONE


@njit(cache=True, inline="always")
def update_contact_sets(w, p, g0, window, chi, law):
    """The next reduced and contact sets from the signs of d = w + u0 and of P/K_t − g (g = g0 − w + P/K_t)."""
    new_chi = kernels.reduced_set(law.side, w + law.u0) if law.unilateral else chi.copy()
    new_act = np.zeros(w.size, dtype=np.bool_)
    for r in range(window.size):
        i = window[r]
        new_act[i] = (p[i] / law.k_t - (g0[i] - w[i] + p[i] / law.k_t)) > 0
    return new_chi, new_act


@njit(cache=True)
def commit_contact(step, s1, f, p, chi, act, its, state, grid, sets, window, fx, law, out):
    """Commit a finished rolling step: the state with f − P applied, the road force, pressure and sets."""
    s1, w1 = _add_grid_force(s1, f - p, fx)
    out.road_force[step, 0] = -law.wq * (p @ fx.trig[0])
    out.road_force[step, 1] = law.wq * (p @ fx.trig[1])
    out.pressure[step] = p[window]
    if law.unilateral:
        _commit_foundation(step, w1, f, chi, grid, fx, law, out)
    grid[0] = w1
    grid[2] = f
    grid[3] = p
    sets[0] = chi
    sets[1] = act
    out.iterations[step] = its
    _record(step, s1, state, fx, out)


@njit(cache=True, inline="always")
def _contact_inverse(act, kernel, k_t):
    """H_II and (H_II + I/K_t)⁻¹ on the contact set."""
    iidx = np.flatnonzero(act)
    m = act.size
    h_ii = np.empty((iidx.size, iidx.size))
    for r in range(iidx.size):
        for c in range(iidx.size):
            h_ii[r, c] = kernel[(iidx[r] - iidx[c]) % m]
    if iidx.size == 0:
        return h_ii, h_ii.copy()
    a = h_ii.copy()
    for r in range(iidx.size):
        a[r, r] += 1.0 / k_t
    return h_ii, np.ascontiguousarray(np.linalg.inv(a))


@njit(cache=True)
def contact_steps(start, stop, state, grid, sets, gaps, window, fx, law, out):
    """Newmark steps ``start..stop`` rolling over a road: the contact and the foundation in every step.

    ``sets`` (2, m) holds the reduced and the contact set; ``gaps`` (stop − start + 1, window size) the
    undeformed gap g0 of the window's rays at each step. The sets are iterated until they repeat, each fixed
    pair solved by :func:`kernels.sweeps`. Returns (step, status) as :func:`unilateral_steps`.
    """
    m = grid.shape[1]
    window_mask = np.zeros(m, dtype=np.bool_)
    window_mask[window] = True
    slope_transfer = fx.slope_spectrum * fx.transfer
    seen_chi = np.empty((law.limit, m), dtype=np.bool_)
    seen_act = np.empty((law.limit, m), dtype=np.bool_)
    a_key = np.zeros(m, dtype=np.bool_)  # the contact set whose (H_II + I/K_t)⁻¹ is held
    h_ii, a_inv = _contact_inverse(a_key, fx.kernel, law.k_t)
    for step in range(start, stop + 1):
        s1, w_lin, beta, _ = step_inputs(step, state, grid, fx, law)
        if not law.unilateral:
            beta = np.zeros(m)
        slope_lin = kernels.slope(w_lin, law.alpha, law.gamma, fx.slope_spectrum, m)
        g0 = np.full(m, np.inf)
        g0[window] = gaps[step - start]
        chi = sets[0].copy() if law.unilateral else np.zeros(m, dtype=np.bool_)
        act = sets[1] & window_mask
        f = grid[2].copy()
        p = grid[3].copy()
        n_seen = 0
        its = 0
        settled = False
        for _ in range(law.limit):
            if not np.all(a_key == act):
                h_ii, a_inv = _contact_inverse(act, fx.kernel, law.k_t)
                a_key[:] = act
            ok, f, p, hw = kernels.sweeps(
                w_lin, slope_lin, g0, beta, chi, np.flatnonzero(act), f, p, a_inv, h_ii, fx.transfer,
                slope_transfer, fx.kernel, m, law.unilateral, law.rho, law.gain, law.sweep_rtol, 20 * law.limit,
            )  # fmt: skip
            if not ok:
                return step, NEEDS_PYTHON
            new_chi, new_act = update_contact_sets(w_lin + hw, p, g0, window, chi, law)
            its += 1
            if np.all(new_chi == chi) and np.all(new_act == act):
                settled = True
                break
            for k in range(n_seen):
                if np.all(seen_chi[k] == new_chi) and np.all(seen_act[k] == new_act):
                    return step, NEEDS_PYTHON  # the sets cycle: the threshold safeguard is Python's
            seen_chi[n_seen] = new_chi
            seen_act[n_seen] = new_act
            n_seen += 1
            chi = new_chi
            act = new_act
        if not settled or act[window[0]] or act[window[-1]]:
            return step, NEEDS_PYTHON  # no convergence, or contact at the window's edge: Python raises
        commit_contact(step, s1, f, p, chi, act, its, state, grid, sets, window, fx, law, out)
    return stop + 1, DONE
