"""Compiled time-stepping kernels: the Newmark loop with the unilateral foundation inside each step.

The Python loop of :func:`ringtire.solvers.dynamic.solve_dynamic` is the reference; these kernels run the
same arithmetic, step for step, without the interpreter (numba, with numpy's FFT inside compiled code from
rocket-fft). A step costs a few small FFTs (~1 µs each) where the interpreter spent ~100 µs on calls.

Each kernel runs steps ``start..stop`` and returns the first step it could not finish by the cheap path,
with a status: a set that cycles (the threshold safeguard), a step whose iteration does not converge, or a
set that does not settle. The caller repeats that one step by the Python path (which settles it or raises
the error with its history) and calls the kernel again from the next step. A kernel changes its state
buffers only when a step is finished, so the Python path restarts the step from the same state.

Both kernels mirror the Python code line by line; tests run every case both ways and compare.
"""

from __future__ import annotations

import numpy as np
from numba import njit

try:  # rocket-fft registers numpy.fft for numba when imported (it is also found by numba's entry points)
    import rocket_fft  # noqa: F401
except ImportError:  # pragma: no cover - a dependency; numba then refuses np.fft with a clear typing error
    pass

__all__ = ["DONE", "NEEDS_PYTHON", "contact_steps", "unilateral_steps"]

#: Kernel status: the steps up to ``stop`` are done.
DONE = 0
#: Kernel status: the returned step needs the Python path (safeguard, error reporting).
NEEDS_PYTHON = 1


@njit(cache=True)
def _mask(collapsible: bool, d: np.ndarray) -> np.ndarray:
    """:func:`ringtire.solvers.unilateral.collapsed_mask`."""
    return d < 0 if collapsible else d > 0


@njit(cache=True)
def _apply(f: np.ndarray, transfer: np.ndarray, m: int) -> np.ndarray:
    """H f (:meth:`GridOperator.apply`)."""
    return np.fft.irfft(np.fft.rfft(f) * transfer, m)


@njit(cache=True)
def _law(w: np.ndarray, alpha: float, gamma: float, law_spec: np.ndarray, m: int) -> np.ndarray:
    """(α + γ∂θ) w (:meth:`GridOperator.law`)."""
    if gamma == 0.0:
        return alpha * w
    return np.fft.irfft(np.fft.rfft(w) * law_spec, m)


@njit(cache=True)
def _active_set(w_lin, beta, chi0, f0, transfer, law_spec, m, alpha, gamma, u0, collapsible, rtol, limit, rho, gain):
    """:func:`ringtire.solvers.unilateral.solve_grid`, method 'active-set', fixed point on the set
    (the Newmark regime, contraction <= DIRECT_SOLVE_CONTRACTION), consistent=False.

    Returns (ok, f, chi, iterations); not ok: a cycle or no convergence (the caller hands over to Python).
    """
    chi = chi0.copy()
    f = f0.copy()
    seen = np.empty((limit + 1, m), dtype=np.bool_)
    seen[0] = chi
    n_seen = 1
    scale = max(np.abs(w_lin).max(), abs(u0), 1e-300)
    tol = (rtol * scale * (1 - rho) / (rho * gain)) ** 2
    for it in range(limit):
        if not chi.any():
            w = w_lin.copy()
            f = np.zeros(m)
        else:
            f = np.where(chi, f, 0.0)
            ok = False
            for _ in range(10 * limit):
                w = w_lin + _apply(f, transfer, m)
                f_new = np.where(chi, _law(w, alpha, gamma, law_spec, m) + beta, 0.0)
                delta = f_new - f
                f = f_new
                if delta @ delta <= tol:
                    ok = True
                    break
            if not ok:
                return False, f, chi, it + 1
        new = _mask(collapsible, w + u0)
        if not np.any(new != chi):
            return True, f, chi, it + 1
        for k in range(n_seen):
            if np.all(seen[k] == new):
                return False, f, chi, it + 1  # a cycle: the threshold safeguard is Python's
        seen[n_seen] = new
        n_seen += 1
        chi = new
    return False, f, chi, limit


@njit(cache=True)
def _compensation(w_lin, beta, f0, transfer, law_spec, m, alpha, gamma, u0, collapsible, rtol, limit):
    """The thesis's compensation iteration (:func:`ringtire.solvers.unilateral._fixed_point`)."""
    f = f0.copy()
    w = w_lin + _apply(f, transfer, m) if f.any() else w_lin.copy()
    chi_old = np.zeros(m, dtype=np.bool_)
    chi_older = np.zeros(m, dtype=np.bool_)
    for it in range(limit):
        chi = _mask(collapsible, w + u0)
        if it >= 2 and np.all(chi == chi_older) and np.any(chi != chi_old):
            return False, f, chi, it  # a cycle of two sets: the threshold safeguard is Python's
        f = np.where(chi, _law(w, alpha, gamma, law_spec, m) + beta, 0.0)
        w_new = w_lin + _apply(f, transfer, m)
        change = np.abs(w_new - w).max() / max(np.abs(w_new).max(), 1e-300)
        w = w_new
        chi_older = chi_old
        chi_old = chi
        if change <= rtol:
            return True, f, _mask(collapsible, w + u0), it + 1
    return False, f, chi_old, limit


@njit(cache=True)
def _to_grid(c, syn_scale, spectrum, m):
    n1 = c.size
    spectrum[:n1] = c * syn_scale
    return np.fft.irfft(spectrum, m)


@njit(cache=True)
def _linear_step(step_matrix, state, q, load, s1):
    """s1 = step_matrix · state + Σ_k q_k load_k per harmonic: the Newmark map of the linear ring (9 × 9 each)."""
    for n in range(state.shape[0]):
        for i in range(9):
            acc = 0j
            for j in range(9):
                acc += step_matrix[n, i, j] * state[n, j]
            for k in range(q.size):
                acc += q[k] * load[k, n, i]
            s1[n, i] = acc


@njit(cache=True)
def _record(step, s1, state, first, displacements, basis_out, snap_index, snap_coeffs):
    """Commit the finished step's harmonic state and record it (harmonic 1, the output angles, snapshots)."""
    state[:] = s1
    first[step] = s1[1]
    for a in range(basis_out.shape[0]):
        for d in range(3):
            acc = 0j
            for n in range(s1.shape[0]):
                acc += basis_out[a, n] * s1[n, d]
            displacements[step, a, d] = acc.real
    if snap_index[step] >= 0:
        snap_coeffs[snap_index[step]] = s1[:, :3]


@njit(cache=True)
def _add_grid_force(base, force, comp_gain, dec_scale, syn_scale, spectrum, s1):
    """s1 = base + the state increment of the radial grid force ``force``; returns the new w on the grid."""
    n1 = base.shape[0]
    fk = np.fft.rfft(force)[:n1] * dec_scale
    for n in range(n1):
        for i in range(9):
            s1[n, i] = base[n, i] + comp_gain[n, i] * fk[n]
    return _to_grid(s1[:, 0].copy(), syn_scale, spectrum, spectrum.size * 2 - 2)


@njit(cache=True)
def _commit_foundation(step, w1, f, chi_new, grid, k_r, u0, dt, trig, comp, collapsed, chi):
    """A finished step's foundation: ẇ on the grid (Newmark, from grid rows w0 and ẇ0), the resultants of the
    stiffness and damping parts of the compensation force, and the collapsed set."""
    grid[1] = (2 / dt) * (w1 - grid[0]) - grid[1]
    f_k = np.where(chi_new, k_r * (w1 + u0), 0.0)
    for r in range(2):
        comp[step, 0, r] = trig[r] @ f_k
        comp[step, 1, r] = trig[r] @ (f - f_k)
    collapsed[step] = chi_new
    chi[:] = chi_new


@njit(cache=True)
def unilateral_steps(
    start,
    stop,
    state,
    grid,
    chi,
    step_matrix,
    load,
    q_t,
    comp_gain,
    syn_scale,
    dec_scale,
    transfer,
    law_spec,
    trig,
    basis_out,
    alpha,
    gamma,
    u0,
    k_r,
    c_r,
    dt,
    collapsible,
    compensation,
    rtol,
    limit,
    rho,
    gain,
    set_checks,
    cycle_tol,
    displacements,
    first,
    comp,
    iterations,
    collapsed,
    snap_index,
    snap_coeffs,
):
    """Newmark steps ``start..stop`` on the unilateral foundation without contact (the loop of solve_dynamic).

    ``state`` (N+1, 9) is the harmonic state (x, v, a); ``grid`` (4, m) holds w, ẇ and the last two
    compensation forces on the grid; ``chi`` the collapsed set. All three are updated in place after each
    finished step, as are the outputs. Returns (step, status): (stop + 1, DONE), or (step, NEEDS_PYTHON).
    """
    m = chi.size
    spectrum = np.zeros(m // 2 + 1, dtype=np.complex128)
    s1 = np.empty_like(state)
    for step in range(start, stop + 1):
        _linear_step(step_matrix, state, q_t[step], load, s1)  # the linear map, and the loads at the new time
        w_g = grid[0]
        wd_g = grid[1]
        beta = k_r * u0 - c_r * ((2 / dt) * w_g + wd_g)
        w_lin = _to_grid(s1[:, 0].copy(), syn_scale, spectrum, m)
        base = s1.copy()
        guess = 2 * grid[2] - grid[3]
        chi_cur = chi.copy()
        its = 0
        if not chi.any() and not _mask(collapsible, w_lin + u0).any():
            f = np.zeros(m)
            w1 = w_lin
        else:
            for attempt in range(set_checks):
                if compensation:
                    ok, f, chi_new, nh = _compensation(
                        w_lin, beta, guess, transfer, law_spec, m, alpha, gamma, u0, collapsible, rtol, limit
                    )
                else:
                    ok, f, chi_new, nh = _active_set(
                        w_lin, beta, chi_cur, guess, transfer, law_spec, m, alpha, gamma, u0, collapsible,
                        rtol, limit, rho, gain,
                    )  # fmt: skip
                if not ok:
                    return step, NEEDS_PYTHON
                chi_cur = chi_new
                its += nh
                w1 = _add_grid_force(base, f, comp_gain, dec_scale, syn_scale, spectrum, s1)
                off = _mask(collapsible, w1 + u0) != chi_cur
                if compensation or not off.any():
                    break
                worst = np.abs(w1[off] + u0).max() / max(np.abs(w1).max(), 1e-300)
                if attempt == set_checks - 1 and worst > cycle_tol:
                    return step, NEEDS_PYTHON  # the set does not settle: Python raises with the detail
                chi_cur = chi_cur ^ off
                guess = f
        # the step is finished: commit the state and the outputs
        _commit_foundation(step, w1, f, chi_cur, grid, k_r, u0, dt, trig, comp, collapsed, chi)
        grid[0] = w1
        grid[3] = grid[2]
        grid[2] = f
        iterations[step] = its
        _record(step, s1, state, first, displacements, basis_out, snap_index, snap_coeffs)
    return stop + 1, DONE


@njit(cache=True)
def _sweeps(w_lin, dw_lin, g0, beta, chi, iidx, f, p, a_inv, h_ii, transfer, law_transfer, kernel, m, unilateral,
            rho, gain, sweep_rtol, limit):  # fmt: skip
    """:func:`ringtire.solvers.dynamic._sweeps` with (H_II + I/K_t)⁻¹ given, in two FFTs a sweep.

    A sweep needs (H(f − P))_I, on the few contact points, and ((α + γ∂θ) H(f − P))_C on the collapsed set:
    the first as a direct sum over the support C ∪ I of f − P, the second by one transform pair with the
    law folded into the transfer function. The stopping bound's scale max|w| is taken at the start
    (it changes by the sweeps' own tolerance). ``dw_lin`` is (α + γ∂θ) w_lin. Returns (ok, f, P, H(f − P)).
    """
    f = np.where(chi, f, 0.0) if unilateral else np.zeros(m)
    p_old = p
    p = np.zeros(m)
    ni = iidx.size
    for r in range(ni):
        p[iidx[r]] = p_old[iidx[r]]
    rho = min(rho, 0.5)
    spectrum = np.fft.rfft(f - p)
    if not unilateral and ni == 0:
        return True, f, p, np.fft.irfft(spectrum * transfer, m)
    hw = np.fft.irfft(spectrum * transfer, m)
    wmax = max(np.abs(hw + w_lin).max(), 1e-300)
    law_hw = np.fft.irfft(spectrum * law_transfer, m) if unilateral else hw
    in_support = chi.copy()  # f − P lives on C ∪ I
    in_support[iidx] = True
    support = np.flatnonzero(in_support)
    k_is = np.empty((ni, support.size))
    for r in range(ni):
        for c in range(support.size):
            k_is[r, c] = kernel[(iidx[r] - support[c]) % m]
    hw_i = np.empty(ni)
    for r in range(ni):
        hw_i[r] = hw[iidx[r]]
    rhs = np.empty(ni)
    p_i = np.empty(ni)
    step = np.zeros(m)
    for _ in range(limit):
        # P_I exactly from (H_II + I/K_t) P_I = w_lin,I + (H f)_I − g0_I, with (H f)_I = (H(f − P))_I + H_II P_I
        for r in range(ni):
            i = iidx[r]
            acc = w_lin[i] + hw_i[r] - g0[i]
            for c in range(ni):
                acc += h_ii[r, c] * p[iidx[c]]
            rhs[r] = acc
        for r in range(ni):
            acc = 0.0
            for c in range(ni):
                acc += a_inv[r, c] * rhs[c]
            p_i[r] = acc
        # f = χ((α + γ∂θ) w + β) on the collapsed set; the step (Δf − ΔP) for the stopping bound
        if unilateral:
            for i in range(m):
                if chi[i]:
                    fn = dw_lin[i] + law_hw[i] + beta[i]
                    step[i] = fn - f[i]
                    f[i] = fn
                else:
                    step[i] = 0.0
        for r in range(ni):
            i = iidx[r]
            step[i] -= p_i[r] - p[i]
            p[i] = p_i[r]
        if not unilateral:
            return True, f, p, np.fft.irfft(np.fft.rfft(f - p) * transfer, m)  # P_I is exact in one solve
        spectrum = np.fft.rfft(f - p)
        if gain * rho / (1 - rho) * np.sqrt(step @ step) <= sweep_rtol * wmax:
            return True, f, p, np.fft.irfft(spectrum * transfer, m)
        law_hw = np.fft.irfft(spectrum * law_transfer, m)
        for r in range(ni):
            acc = 0.0
            for c in range(support.size):
                acc += k_is[r, c] * (f[support[c]] - p[support[c]])
            hw_i[r] = acc
    return False, f, p, np.fft.irfft(spectrum * transfer, m)


@njit(cache=True)
def contact_steps(
    start,
    stop,
    state,
    grid,
    chi,
    act,
    gaps,
    window,
    step_matrix,
    load,
    q_t,
    comp_gain,
    syn_scale,
    dec_scale,
    transfer,
    kernel,
    law,
    trig,
    basis_out,
    alpha,
    gamma,
    u0,
    k_r,
    c_r,
    k_t,
    dt,
    wq,
    unilateral,
    collapsible,
    limit,
    rho,
    gain,
    sweep_rtol,
    displacements,
    first,
    comp,
    iterations,
    collapsed,
    snap_index,
    snap_coeffs,
    road_force,
    pressure,
):
    """Newmark steps ``start..stop`` rolling over a road (the contact branch of solve_dynamic's loop).

    ``grid`` (4, m) holds w, ẇ and the last step's f and P on the grid; ``chi``, ``act`` the collapsed and
    contact sets; ``gaps`` (stop − start + 1, n_window) the undeformed gap g0 of the window's rays at each
    step. The sets are iterated as in :func:`ringtire.solvers.dynamic._contact_step`, each fixed pair solved
    by the sweeps (the Python path also uses cached exact Schur solves on recurring pairs; both are exact to
    the sweep tolerance). Returns (step, status) as :func:`unilateral_steps`.
    """
    m = chi.size
    nw = window.size
    spectrum = np.zeros(m // 2 + 1, dtype=np.complex128)
    s1 = np.empty_like(state)
    window_mask = np.zeros(m, dtype=np.bool_)
    window_mask[window] = True
    law_transfer = law * transfer
    seen_chi = np.empty((limit, m), dtype=np.bool_)
    seen_act = np.empty((limit, m), dtype=np.bool_)
    a_key = np.zeros(m, dtype=np.bool_)  # the contact set whose (H_II + I/K_t)⁻¹ is held
    a_inv = np.zeros((0, 0))
    h_ii = np.zeros((0, 0))
    have_inv = False
    for step in range(start, stop + 1):
        _linear_step(step_matrix, state, q_t[step], load, s1)
        w_g = grid[0]
        wd_g = grid[1]
        if unilateral:
            beta = k_r * u0 - c_r * ((2 / dt) * w_g + wd_g)
        else:
            beta = np.zeros(m)
        w_lin = _to_grid(s1[:, 0].copy(), syn_scale, spectrum, m)
        law_lin = np.fft.irfft(np.fft.rfft(w_lin) * law, m) if gamma != 0.0 else alpha * w_lin
        g0 = np.full(m, np.inf)
        g0[window] = gaps[step - start]
        chi_cur = chi.copy() if unilateral else np.zeros(m, dtype=np.bool_)
        act_cur = act & window_mask
        f = grid[2].copy()
        p = grid[3].copy()
        n_seen = 0
        its = 0
        settled = False
        for _ in range(limit):
            iidx = np.flatnonzero(act_cur)
            if iidx.size and not (have_inv and np.all(a_key == act_cur)):
                h_ii = np.empty((iidx.size, iidx.size))
                for r in range(iidx.size):
                    for c in range(iidx.size):
                        h_ii[r, c] = kernel[(iidx[r] - iidx[c]) % m]
                a = h_ii.copy()
                for r in range(iidx.size):
                    a[r, r] += 1.0 / k_t
                a_inv = np.ascontiguousarray(np.linalg.inv(a))
                a_key[:] = act_cur
                have_inv = True
            ok, f, p, hw = _sweeps(
                w_lin, law_lin, g0, beta, chi_cur, iidx, f, p, a_inv, h_ii, transfer, law_transfer, kernel, m,
                unilateral, rho, gain, sweep_rtol, 20 * limit,
            )  # fmt: skip
            if not ok:
                return step, NEEDS_PYTHON
            w = w_lin + hw
            new_chi = _mask(collapsible, w + u0) if unilateral else chi_cur
            new_act = np.zeros(m, dtype=np.bool_)
            for r in range(nw):
                i = window[r]
                new_act[i] = (p[i] / k_t - (g0[i] - w[i] + p[i] / k_t)) > 0
            its += 1
            if np.all(new_chi == chi_cur) and np.all(new_act == act_cur):
                settled = True
                break
            for k in range(n_seen):
                if np.all(seen_chi[k] == new_chi) and np.all(seen_act[k] == new_act):
                    return step, NEEDS_PYTHON  # the sets cycle: the threshold safeguard is Python's
            seen_chi[n_seen] = new_chi
            seen_act[n_seen] = new_act
            n_seen += 1
            chi_cur = new_chi
            act_cur = new_act
        if not settled or act_cur[window[0]] or act_cur[window[-1]]:
            return step, NEEDS_PYTHON  # no convergence, or contact at the window's edge: Python raises
        # the step is finished: commit the state and the outputs
        w1 = _add_grid_force(s1, f - p, comp_gain, dec_scale, syn_scale, spectrum, s1)
        road_force[step, 0] = -wq * (p @ trig[0])
        road_force[step, 1] = wq * (p @ trig[1])
        pressure[step] = p[window]
        if unilateral:
            _commit_foundation(step, w1, f, chi_cur, grid, k_r, u0, dt, trig, comp, collapsed, chi)
        grid[0] = w1
        grid[2] = f
        grid[3] = p
        act[:] = act_cur
        iterations[step] = its
        _record(step, s1, state, first, displacements, basis_out, snap_index, snap_coeffs)
    return stop + 1, DONE
