"""Compiled inner routines of the foundation's set solvers, written once and called by every driver.

The static solver, the contact solvers and the Newmark loops all solve the same discrete problem on
the quadrature grid (docs/model.md §6): w = w_lin + H f, f = χ [(α + γ∂θ) w + β] on the reduced set χ
(the law's ``side`` decides it from d = w + u0). These are numba functions; with the environment
variable ``NUMBA_DISABLE_JIT=1`` the same source runs interpreted, which is the reference the tests
compare against. Nothing here raises for a failed iteration: each routine returns a status, and the
Python caller (:mod:`ringtire.engine.foundation`) raises with the history or applies the threshold
safeguard. A routine changes no input array.

Statuses: :data:`OK`; :data:`CYCLE` (a set repeats: the safeguard's business); :data:`NO_CONVERGENCE`
(the outer iteration limit); :data:`INNER_FAIL` (the solve on a set did not converge);
:data:`UNSUPPORTED` (the set's matrix is not positive definite: it does not hold the ring).
"""

from __future__ import annotations

import numpy as np
from numba.core import config as numba_config

from ..jit import njit
from ..model.blocks import cholesky_factor, cholesky_solve, lu_factor, lu_solve
from .gridloops import gather, largest_abs, nan_max, reduced_into, same_set, scatter, switched_into
from .laws import THRESHOLD_RTOL

try:  # rocket-fft registers numpy.fft for numba when imported (it is also found by numba's entry points)
    from rocket_fft import c2r, r2c
except ImportError:  # pragma: no cover - a dependency; numba then refuses np.fft with a clear typing error
    pass
if numba_config.DISABLE_JIT:  # rocket-fft's transforms into given arrays exist only compiled: numpy's, interpreted

    def r2c(ain, aout, axes, forward, fct, nthreads):  # forward, fct = 1 (the only use here)
        aout[:] = np.fft.rfft(ain)

    def c2r(ain, aout, axes, forward, fct, nthreads):  # backward, fct = 1/m (numpy's irfft; the only use here)
        aout[:] = np.fft.irfft(ain, aout.size)


__all__ = [
    "OK",
    "CYCLE",
    "NO_CONVERGENCE",
    "INNER_FAIL",
    "UNSUPPORTED",
    "DENSE_MAX_POINTS",
    "CG_RTOL",
    "reduced_set",
    "reduced_into",
    "spectra",
    "product",
    "reduced_of",
    "gather",
    "scatter",
    "active_set",
    "active_set_from",
    "compensation",
    "sweeps",
    "gram",
    "apply_into",
    "nan_max",
    "AXIS",
    "THRESHOLD_RTOL",
]

OK = 0
CYCLE = 1
NO_CONVERGENCE = 2
INNER_FAIL = 3
UNSUPPORTED = 4

#: Reduced points up to which a set's (symmetric) system is factorised densely; above, conjugate gradients
#: with two FFTs a product (their cost does not grow with the set).
DENSE_MAX_POINTS = 64
#: Relative residual of the conjugate-gradient solve on a set (round-off level of the FFT products).
CG_RTOL = 1e-13


@njit(cache=True, inline="always")
def reduced_set(side, d, scale=-1.0):
    """Where a spring with deformation d is reduced: side · d < −THRESHOLD_RTOL · scale
    (:meth:`FoundationLaw.reduced`); ``scale`` is the solution's max(|w|, |u0|), by default max|d|."""
    if scale < 0.0:
        scale = np.abs(d).max()
    return side * d < -THRESHOLD_RTOL * scale


#: The axis argument of rocket-fft's transforms into given arrays (:func:`apply_into`).
AXIS = np.zeros(1, dtype=np.int64)


@njit(cache=True, inline="always")
def apply(f, transfer, m):
    """H f on the grid."""
    return np.fft.irfft(np.fft.rfft(f) * transfer, m)


@njit(cache=True)
def apply_into(f, transfer, spec, out):
    """out = H f by :func:`apply`'s transforms (bit for bit) into the work arrays ``spec`` (m/2 + 1,) and ``out`` (m,)."""
    r2c(f, spec, AXIS, True, 1.0, 1)
    for k in range(spec.size):
        spec[k] = spec[k] * transfer[k]
    c2r(spec, out, AXIS, False, 1.0 / out.size, 1)
    return out


@njit(cache=True)
def reduced_of(side, w, u0):
    """The set a law of ``side`` reduces at the displacement w (m,) and pre-deformation u0 (:func:`reduced_into`):
    the set solvers' next trial set, and from Python :meth:`ringtire.engine.operator.GridOperator.reduced`."""
    return reduced_into(np.empty(w.size, dtype=np.bool_), side, w, u0)


@njit(cache=True)
def product(f, transfer, m):
    """H f on the grid, from Python (:meth:`ringtire.engine.operator.GridOperator.apply`): one call for numpy's
    three (the same pocketfft transforms)."""
    return apply(f, transfer, m)


@njit(cache=True, inline="always")
def slope(w, alpha, gamma, slope_spectrum, m):
    """(α + γ∂θ) w on the grid."""
    if gamma == 0.0:
        return alpha * w
    return np.fft.irfft(np.fft.rfft(w) * slope_spectrum, m)


@njit(cache=True)
def spectra(transfer, alpha, gamma, wave):
    """The grid operator's spectra from its rfft-domain transfer function (length m/2 + 1) and wave numbers ``wave``
    (the Nyquist term's 0): (slope spectrum α + iγk, kernel h, slope kernel ĥ, gain ‖H‖, contraction ‖Ĥ‖,
    symmetric), h and ĥ the first columns of the circulants H and Ĥ = (α + γ∂θ)H, H[i, j] = h[(i − j) mod m].
    Without γ (every static and Newmark operator) ĥ = α h and ‖Ĥ‖ = |α| ‖H‖: one transform and one norm."""
    size = transfer.size
    m = 2 * (size - 1)
    kernel = np.fft.irfft(transfer, m)
    gain = 0.0
    symmetric = True
    for k in range(size):
        gain = nan_max(gain, abs(transfer[k]))
        symmetric = symmetric and transfer[k].imag == 0.0
    slope_spectrum = np.empty(size, dtype=np.complex128)
    if gamma == 0.0:
        slope_kernel = np.empty(m)
        for k in range(size):
            slope_spectrum[k] = alpha + 0j
        for j in range(m):
            slope_kernel[j] = alpha * kernel[j]
        return slope_spectrum, kernel, slope_kernel, gain, abs(alpha) * gain, symmetric
    slope_transfer = np.empty(size, dtype=np.complex128)
    contraction = 0.0
    for k in range(size):
        slope_spectrum[k] = alpha + 1j * gamma * wave[k]
        slope_transfer[k] = slope_spectrum[k] * transfer[k]
        contraction = nan_max(contraction, abs(slope_transfer[k]))
    return slope_spectrum, kernel, np.fft.irfft(slope_transfer, m), gain, contraction, False


@njit(cache=True, inline="always")
def _fixed_point_on_set(w_lin, beta, chi, f, transfer, slope_spectrum, m, alpha, gamma, tol, max_iter, hf0, first):
    """f ← χ((α + γ∂θ)(w_lin + H f) + β) on a fixed set, a contraction by ρ = ‖Ĥ‖ (a Newmark step), until ‖Δf‖² <= tol
    (the bound that keeps w within rtol · max|w|, :func:`active_set`). Returns (ok, f, w), w that of the previous
    iterate. An iteration is one transform pair (with ``first`` the first none: H f is ``hf0``) and one pass."""
    f, w, delta, work, spec = (
        f.copy(),
        w_lin.copy(),
        np.empty(m),
        np.empty(m),
        np.empty(m // 2 + 1, dtype=np.complex128),
    )
    for j in range(m):  # np.where(chi, f, 0.0) (a loop: ~0.1 against 0.5 us)
        f[j] = f[j] if chi[j] else 0.0
    for it in range(max_iter):
        hf = hf0 if it == 0 and first else apply_into(f, transfer, spec, work)
        for j in range(m if gamma != 0.0 else 0):
            w[j] = w_lin[j] + hf[j]
        dw = w if gamma == 0.0 else slope(w, alpha, gamma, slope_spectrum, m)
        for j in range(m):  # without γ one pass: w, then the force (its ∂θ w needs the whole w first)
            if gamma == 0.0:
                w[j] = w_lin[j] + hf[j]
            f_new = ((alpha * w[j] if gamma == 0.0 else dw[j]) + beta[j]) if chi[j] else 0.0
            delta[j] = f_new - f[j]
            f[j] = f_new
        if delta @ delta <= tol:
            return True, f, w
    return False, f, w


@njit(cache=True, inline="always")
def _set_product(p, idx, slope_transfer, m):
    """(I − Ĥ_CC) p by two FFTs."""
    full = np.zeros(m)
    scatter(full, idx, p)
    h = np.fft.irfft(np.fft.rfft(full) * slope_transfer, m)
    out = np.empty(idx.size)
    for k in range(idx.size):
        out[k] = p[k] - h[idx[k]]
    return out


@njit(cache=True, inline="always")
def _conjugate_gradients(idx, rhs, x, slope_transfer, m):
    """Solve (I − Ĥ_CC) x = rhs matrix-free (symmetric Ĥ); its condition number is at most 1/(1 − ρ).

    Returns (status, x, relative residual, products): UNSUPPORTED when a curvature is not positive (the set
    does not hold the ring); ``products`` counts the matrix-vector products (two FFTs each). The vector
    updates are single passes (the same operations as the array expressions, without their temporaries).
    """
    n = idx.size
    x = x.copy()
    r = rhs - _set_product(x, idx, slope_transfer, m)
    p = r.copy()
    rr = r @ r
    norm = max(rhs @ rhs, 1e-300)
    stop = CG_RTOL**2 * norm
    for k in range(max(50, 2 * n)):
        if rr <= stop:
            return OK, x, np.sqrt(rr / norm), k + 1
        ap = _set_product(p, idx, slope_transfer, m)
        curvature = p @ ap
        if not curvature > 0:
            return UNSUPPORTED, x, np.sqrt(rr / norm), k + 2
        step = rr / curvature
        for j in range(n):
            x[j] = x[j] + step * p[j]
            r[j] = r[j] - step * ap[j]
        rr_new = r @ r
        ratio = rr_new / rr
        for j in range(n):
            p[j] = r[j] + ratio * p[j]
        rr = rr_new
    return INNER_FAIL, x, np.sqrt(rr / norm), max(50, 2 * n) + 1


@njit(cache=True, inline="always")
def _set_matrix(idx, slope_kernel, m):
    """I − Ĥ_CC, dense."""
    n = idx.size
    a = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            a[i, j] = -slope_kernel[(idx[i] - idx[j]) % m]
        a[i, i] += 1.0
    return a


@njit(cache=True, inline="always")
def _cholesky_solve(a, b):
    """Solve a x = b for a symmetric a by Cholesky (:func:`ringtire.model.blocks.cholesky_factor`); (False, b) when a
    is not positive definite."""
    u = np.zeros(a.shape)
    if not cholesky_factor(a, u):
        return False, b
    x = b.copy()
    cholesky_solve(u, x)
    return True, x


@njit(cache=True, inline="always")
def _lu_solve(a, b):
    """Solve a x = b by Gaussian elimination with partial pivoting (a is overwritten); (False, b) if a pivot is below
    1e-13 of a's largest entry. Written out (:func:`ringtire.model.blocks.lu_factor`) rather than np.linalg.solve,
    whose LAPACK binding costs seconds to compile."""
    n = b.size
    scale = np.abs(a).max() if n else 1.0
    perm = np.empty(n, dtype=np.int64)
    if not lu_factor(a, perm, 1e-13 * scale):
        return False, b
    x = np.empty(n)
    lu_solve(a, perm, b, x)
    return True, x


@njit(cache=True, inline="always")
def _direct_on_set(w_lin, beta, chi, f, transfer, slope_spectrum, slope_kernel, m, alpha, gamma, symmetric):
    """(I − Ĥ_CC) f_C = ((α + γ∂θ) w_lin + β)_C exactly (statics: ‖Ĥ‖ close to 1).

    Returns (status, f, w, residual, products): the conjugate gradients' relative residual (inf where a
    factorisation finds the set's matrix not positive definite, 0 for an exact solve) and their products.
    """
    idx = np.flatnonzero(chi)
    rhs = gather(slope(w_lin, alpha, gamma, slope_spectrum, m), idx) + gather(beta, idx)
    products = 0
    if symmetric and idx.size > DENSE_MAX_POINTS:
        status, f_c, residual, products = _conjugate_gradients(idx, rhs, gather(f, idx), slope_spectrum * transfer, m)
    elif symmetric:
        ok, f_c = _cholesky_solve(_set_matrix(idx, slope_kernel, m), rhs)
        status = OK if ok else UNSUPPORTED
        residual = 0.0 if ok else np.inf
    else:
        ok, f_c = _lu_solve(_set_matrix(idx, slope_kernel, m), rhs)
        status = OK if ok and np.all(np.isfinite(f_c)) else UNSUPPORTED
        residual = 0.0 if status == OK else np.inf
    f = np.zeros(m)
    scatter(f, idx, f_c)
    return status, f, w_lin + apply(f, transfer, m), residual, products


@njit(cache=True)
def active_set(w_lin, beta, chi0, f0, transfer, slope_spectrum, slope_kernel, m, alpha, gamma, u0, side, rtol,
               limit, rho, gain, direct, symmetric, budget, history):  # fmt: skip
    """:func:`active_set_from` without a known first product."""
    return active_set_from(
        w_lin, beta, chi0, f0, transfer, slope_spectrum, slope_kernel, m, alpha, gamma, u0, side, rtol, limit, rho,
        gain, direct, symmetric, budget, history, w_lin, False,
    )  # fmt: skip


@njit(cache=True, inline="always")
def active_set_from(w_lin, beta, chi0, f0, transfer, slope_spectrum, slope_kernel, m, alpha, gamma, u0, side, rtol,
                    limit, rho, gain, direct, symmetric, budget, history, hf0, first):  # fmt: skip
    """Semi-smooth Newton on the reduced set (docs/model.md §6.3): solve on a trial set C, update C from the
    sign of d = w + u0, until C repeats.

    ``direct``: solve each set exactly (:func:`_direct_on_set`, statics); else by the fixed point (a Newmark
    step, ρ = ‖Ĥ‖ small), stopped where the next iterate would change w by less than rtol · max|w|: the
    iterate is within ρ/(1 − ρ) ‖Δf‖₂ of the fixed point and its w within ‖H‖₂ times that.
    ``history`` (>= limit) receives the points switched per iteration and, where the solve on a set fails,
    its residual in the entry of that iteration. ``budget`` bounds the conjugate gradients' products over all
    sets (inf: none): past it the iteration stops with NO_CONVERGENCE (the caller's energy descent is cheaper).

    With ``first``, ``hf0`` is H (χ0 f0), the fixed point's first product (:func:`ringtire.engine.steps.first_product`).

    Returns (status, f, chi, new, iterations): on CYCLE, ``chi`` and ``new`` are the two sets that alternate.
    """
    chi = chi0.copy()
    f = f0.copy()
    seen = np.empty((limit + 1, m), dtype=np.bool_)
    seen[0] = chi
    n_seen = 1
    scale = max(largest_abs(w_lin, 0.0), abs(u0), 1e-300)
    tol = (rtol * scale * (1 - rho) / (rho * gain)) ** 2 if rho > 0 else np.inf
    spent = 0.0
    new = np.empty(m, dtype=np.bool_)
    for it in range(limit):
        if spent > budget:
            return NO_CONVERGENCE, f, chi, chi, it
        if not chi.any():
            f = np.zeros(m)
            w = w_lin.copy()
        elif direct:
            status, f, w, residual, products = _direct_on_set(
                w_lin, beta, chi, f, transfer, slope_spectrum, slope_kernel, m, alpha, gamma, symmetric
            )
            spent += products
            if status != OK:
                history[it] = residual  # the set solve's relative residual
                return status, f, chi, chi, it
        else:
            ok, f, w = _fixed_point_on_set(
                w_lin, beta, chi, f, transfer, slope_spectrum, m, alpha, gamma, tol, 10 * limit, hf0, first and it == 0
            )
            if not ok:
                history[it] = np.inf  # the fixed point on the set did not contract to its tolerance
                return INNER_FAIL, f, chi, chi, it
        switched = switched_into(new, side, w, u0, chi)
        history[it] = switched
        if switched == 0:
            return OK, f, chi, new, it + 1
        for k in range(n_seen):
            if same_set(seen[k], new):
                return CYCLE, f, chi, new, it + 1
        seen[n_seen] = new
        n_seen += 1
        chi = new.copy()
    return NO_CONVERGENCE, f, chi, chi, limit


@njit(cache=True)
def compensation(w_lin, beta, f0, transfer, slope_spectrum, m, alpha, gamma, u0, side, rtol, limit, window, history):
    """The thesis's compensation iteration, Eqs. (2.21)-(2.27): f ← χ(w)((α + γ∂θ) w + β), w ← w_lin + H f.

    ``history`` (>= limit) receives the largest change of w relative to max|w| per iteration.
    ``window`` > 0: every ``window`` iterations from the second window on, the change's decay over the last
    window predicts the iterations left to rtol; when that exceeds ``limit`` (or the change stopped
    decreasing) the iteration ends at once with NO_CONVERGENCE (a caller with a fallback; 0 never predicts).
    Returns (status, f, chi, other, iterations): on CYCLE (two sets alternate), ``chi`` and ``other``.

    An iteration is one transform pair; the set, the force and the change are each one pass over the grid
    (the same operations as the array expressions, without their temporaries: ~45 % of a static iteration).
    """
    f = f0.copy()
    w = w_lin + apply(f, transfer, m) if f.any() else w_lin.copy()
    chi = np.zeros(m, dtype=np.bool_)
    chi_old = np.zeros(m, dtype=np.bool_)
    chi_older = np.zeros(m, dtype=np.bool_)
    for it in range(limit):
        reduced_into(chi, side, w, u0)
        if it >= 2 and np.all(chi == chi_older) and np.any(chi != chi_old):
            return CYCLE, f, chi, chi_old, it
        if gamma == 0.0:
            for j in range(m):
                f[j] = alpha * w[j] + beta[j] if chi[j] else 0.0
        else:
            dw = slope(w, alpha, gamma, slope_spectrum, m)
            for j in range(m):
                f[j] = dw[j] + beta[j] if chi[j] else 0.0
        hf = apply(f, transfer, m)
        change = 0.0
        largest = 0.0
        for j in range(m):
            w_new = w_lin[j] + hf[j]
            change = nan_max(change, abs(w_new - w[j]))
            largest = nan_max(largest, abs(w_new))
            w[j] = w_new
        change = change / max(largest, 1e-300)
        history[it] = change
        chi_older, chi_old, chi = chi_old, chi, chi_older  # (the oldest buffer takes the next set)
        if change <= rtol:
            return OK, f, reduced_of(side, w, u0), chi_old, it + 1
        if window > 0 and it >= 2 * window and it % window == 0:
            past = history[it - window]
            if not change < past or it + window * np.log(rtol / change) / np.log(change / past) > limit:
                return NO_CONVERGENCE, f, chi_old, chi_old, it + 1
    return NO_CONVERGENCE, f, chi_old, chi_old, limit


@njit(cache=True)
def sweeps(w_lin, dw_lin, g0, beta, chi, iidx, f, p, a_inv, h_ii, transfer, slope_transfer, kernel, m, unilateral,
           rho, gain, sweep_rtol, limit):  # fmt: skip
    """f and P on fixed reduced and contact sets by block Jacobi sweeps, two FFTs a sweep (docs/model.md §9).

    P_I exactly from (H_II + I/K_t) P_I = w_lin,I + (H f)_I − g0_I (``a_inv`` its inverse), then
    f = χ((α + γ∂θ) w + β). A sweep needs (H(f − P))_I on the few contact points, as a direct sum over the
    support C ∪ I of f − P, and ((α + γ∂θ) H(f − P))_C on the reduced set by one transform pair with the
    slope folded into the transfer function. The sweep contracts by ~‖Ĥ‖ (small in a Newmark step); it stops
    when the next would change w by less than ``sweep_rtol`` · max|w| (the scale taken at the start).
    ``dw_lin`` is (α + γ∂θ) w_lin. Returns (ok, f, P, H(f − P)).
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
    slope_hw = np.fft.irfft(spectrum * slope_transfer, m) if unilateral else hw
    in_support = chi.copy()  # f − P lives on C ∪ I
    for r in range(ni):
        in_support[iidx[r]] = True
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
        for r in range(ni):  # (H f)_I = (H(f − P))_I + H_II P_I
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
        if unilateral:
            for i in range(m):
                if chi[i]:
                    fn = dw_lin[i] + slope_hw[i] + beta[i]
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
        slope_hw = np.fft.irfft(spectrum * slope_transfer, m)
        for r in range(ni):
            acc = 0.0
            for c in range(support.size):
                acc += k_is[r, c] * (f[support[c]] - p[support[c]])
            hw_i[r] = acc
    return False, f, p, np.fft.irfft(spectrum * transfer, m)


@njit(cache=True, inline="always")
def unsupported(reduced, k_r, k_theta, retained, s, c, support_tol):
    """Whether the springs of a reduced set no longer hold the ring against a rigid translation: without K_θ and with
    a reduced spring keeping less than ``support_tol`` of its stiffness, the smaller eigenvalue of the translation
    stiffness K_r Δθ Σ_j w_j [[s_j², −s_j c_j], [−s_j c_j, c_j²]] (w_j = 1 where active, ``retained`` where
    ``reduced``; sin θ_j, cos θ_j ``s``, ``c`` on the grid) below ``support_tol`` K_r π (π K_r is a full foundation's).
    The one rule of the support check: the static pass and :func:`ringtire.engine.foundation.check_support` call it."""
    if k_theta > 0 or retained >= support_tol:  # every spring then keeps >= retained of the full K_r π
        return False
    a = b = d = 0.0
    for j in range(reduced.size):
        weight = retained if reduced[j] else 1.0
        a += s[j] * s[j] * weight
        b += s[j] * c[j] * weight
        d += c[j] * c[j] * weight
    lowest = k_r * (2 * np.pi / reduced.size) * (0.5 * (a + d) - np.hypot(0.5 * (a - d), b))
    return lowest < support_tol * k_r * np.pi


@njit(cache=True)
def gram(d, harm, is_sin, norm):
    """Fᵀ diag(d) F (k, k) in a real Fourier basis from one FFT of d (:meth:`GridOperator.gram` documents it).

    Column c is norm[c] cos(2π harm[c] j/m), or sin where ``is_sin[c]``. With A(p) − i B(p) = Σ_j d_j
    e^{−2πi p j/m}: Σ d cos_k cos_l = (A(k−l) + A(k+l))/2, Σ d sin_k sin_l = (A(k−l) − A(k+l))/2 and
    Σ d sin_k cos_l = (sgn(k−l) B(|k−l|) + B(k+l))/2.
    """
    m = d.size
    spec = np.fft.fft(d)
    k = harm.size
    # The spectrum's parts as contiguous real arrays, the lower triangle filled by rows and mirrored after: the
    # complex loads and the transposed writes in the loop took half of its time (k = 129: 77 -> 32 us).
    ar = np.empty(m)
    ai = np.empty(m)
    for j in range(m):
        ar[j] = spec[j].real
        ai[j] = spec[j].imag
    out = np.empty((k, k))
    for r in range(k):
        hr = harm[r]
        sr = is_sin[r]
        nr = 0.5 * norm[r]
        for c in range(r + 1):
            hc = harm[c]
            diff = hr - hc if hr >= hc else hc - hr
            total = (hr + hc) % m
            scale = nr * norm[c]
            if sr == is_sin[c]:
                value = scale * (ar[diff] - ar[total] if sr else ar[diff] + ar[total])
            else:
                sign = 0.0 if hr == hc else (1.0 if hr > hc else -1.0)
                if is_sin[c]:
                    sign = -sign  # the sine is the column: swap the roles of k and l
                value = scale * (-sign * ai[diff] - ai[total])
            out[r, c] = value
    for r in range(k):
        for c in range(r + 1, k):
            out[r, c] = out[c, r]
    return out
