"""The compiled steps of the contact's set iterations (:mod:`ringtire.engine.contact`, :mod:`ringtire.contact.carry`):
a symmetric operator's sets solved in its Fourier coordinates, the sets that a solution on them gives, the numbers of
a solved contact's checks and its road outputs.

Numba functions, imported where they are called (numba is kept out of ``import ringtire``); with
``NUMBA_DISABLE_JIT=1`` the same source runs interpreted. They change no input array.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit
from ..model.blocks import cholesky_solve
from .gridloops import nan_max, nan_min, reduced_into
from .kernels import apply

__all__ = ["fourier_sets_solve", "next_sets", "hessian_update", "window_numbers", "road_outputs"]


@njit(cache=True)
def fourier_sets_solve(c, root, harm, is_sin, norm, cidx, act, alpha, k_t, law_c, w_lin, rhs_i, rate):
    """(f, P, ∂f/∂δ, ∂P/∂δ) on the grid of the sets' equations (I − L Fᵀ D F L) z = L Fᵀ v from the Cholesky factor
    ``c`` (lower, Fortran order, of :meth:`~ringtire.engine.operator.GridOperator.set_factor`), L = ``root``,
    F the orthonormal Fourier columns on the grid of m = ``w_lin.size`` points (column q: ``norm[q]`` times the
    cosine, or the sine where ``is_sin[q]``, of harmonic ``harm[q]``): v = β + α w_lin on the collapsed points
    ``cidx`` (``law_c`` = β there) and −K_t (w_lin − g0) on the contact points ``act`` (``rhs_i`` = w_lin − g0
    there), added on a point of both; then w − w_lin = F L z and the laws f = α w + β on C, P = K_t (w − g0) on I.
    With a ``rate`` (∂g0/∂δ on ``act``; size 0 without) also the solution for v = K_t ``rate`` on I alone
    (w_lin = 0, β = 0), else two empty arrays. The products with F and Fᵀ are a real transform each: no table of F
    (m × k, half a megabyte at N = 64) is read."""
    m = w_lin.size
    k = harm.size
    nr = 2 if rate.size else 1
    v = np.zeros((nr, m))
    for a in range(cidx.size):
        j = cidx[a]
        v[0, j] = law_c[a] + alpha * w_lin[j]
    for a in range(act.size):
        j = act[a]
        v[0, j] -= k_t * rhs_i[a]
        if nr == 2:
            v[1, j] = k_t * rate[a]
    w = np.zeros((nr, m))  # w − w_lin
    y = np.zeros(k)
    for r in range(nr):
        spec = np.fft.rfft(v[r])  # Σ v_j e^{−2πi n j/m}: Fᵀ v = norm (Re, −Im)
        for q in range(k):
            value = -spec[harm[q]].imag if is_sin[q] else spec[harm[q]].real
            y[q] = value * norm[q] * root[q]
        cholesky_solve(c.T, y)
        out = np.zeros(m // 2 + 1, dtype=np.complex128)  # F u by the inverse transform: (m/2) (a_n − i b_n), m a_0
        for q in range(k):
            n = harm[q]
            scale = (m if n == 0 else 0.5 * m) * norm[q] * root[q] * y[q]
            out[n] += -1j * scale if is_sin[q] else scale
        w[r] = np.fft.irfft(out, m)
    f = np.zeros(m)
    p = np.zeros(m)
    df = np.zeros(m if nr == 2 else 0)
    dp = np.zeros(m if nr == 2 else 0)
    for a in range(cidx.size):
        j = cidx[a]
        f[j] = alpha * (w_lin[j] + w[0, j]) + law_c[a]
        if nr == 2:
            df[j] = alpha * w[1, j]
    for a in range(act.size):
        j = act[a]
        p[j] = k_t * (rhs_i[a] + w[0, j])
        if nr == 2:
            dp[j] = k_t * (w[1, j] - rate[a])
    return f, p, df, dp


@njit(cache=True)
def next_sets(f, df, p, dp, step, w_lin, transfer, m, side, u0, unilateral, chi, act, g0, window, k_t):
    """(collapsed set, contact set, the points whose state differs from ``chi`` and ``act``, w, g) of the solution on
    the sets moved by ``step`` along its rates: f + step ∂f/∂δ and P + step ∂P/∂δ (exact on the sets when only the
    gap moves, ``g0`` the gap there; step = 0 for the solution itself), w = w_lin + H (f − P) on the grid of
    ``m`` (the rfft-domain ``transfer`` of H), the collapsed set of w by the law's ``side`` and pre-deformation
    ``u0`` (``chi`` without a unilateral foundation), the gap g = g0 − w + P/K_t and the contact set where the
    point is in ``window``, g is finite and P/K_t − g > 0: the set update of the joint active set
    (:func:`ringtire.engine.contact.lcp`) and of a load search's prediction, numpy's operations on the grid element
    by element (the same roundings), in one call instead of a dozen on arrays of m points. At step = 0, w and g are
    :func:`ringtire.engine.contact.contact_state`'s and the contact driver's to the bit (f + 0 · f is f)."""
    n = f.size
    d = np.empty(n)
    for j in range(n):
        d[j] = (f[j] + step * df[j]) - (p[j] + step * dp[j])
    hd = apply(d, transfer, m)
    w = np.empty(n)
    for j in range(n):
        w[j] = w_lin[j] + hd[j]
    new_chi = np.empty(n, dtype=np.bool_)
    if unilateral:
        reduced_into(new_chi, side, w, u0)
    else:
        new_chi[:] = chi
    new_act = np.empty(n, dtype=np.bool_)
    g = np.empty(n)
    switched = 0
    for j in range(n):
        tread = (p[j] + step * dp[j]) / k_t
        gap = g0[j] - w[j] + tread
        g[j] = gap
        new_act[j] = window[j] and np.isfinite(gap) and tread - gap > 0
        switched += int(new_act[j] != act[j]) + int(new_chi[j] != chi[j])
    return new_chi, new_act, switched, w, g


@njit(cache=True)
def hessian_update(c, root, harm, is_sin, norm, chi, act, alpha, k_t, beta, w_lin, g0, transfer, side, u0, unilateral,
                   window):  # fmt: skip
    """One update of the joint active set (:func:`ringtire.engine.contact.lcp`) on sets solved in the Fourier
    coordinates of a symmetric operator, in one call: f and P on the collapsed set ``chi`` and the contact set
    ``act`` (grid masks) from their factor ``c`` (:func:`fourier_sets_solve`, β = ``beta`` on the collapsed points,
    w_lin − g0 on the contact points), then the sets, w and g of that solution (:func:`next_sets` at step 0).
    Returns (f, P, new collapsed set, new contact set, points switched, w, g)."""
    m = w_lin.size
    cidx = np.flatnonzero(chi) if unilateral else np.zeros(0, dtype=np.intp)
    aidx = np.flatnonzero(act)
    law_c = np.full(cidx.size, beta)
    rhs_i = np.empty(aidx.size)
    for a in range(aidx.size):
        rhs_i[a] = w_lin[aidx[a]] - g0[aidx[a]]
    f, p, _, _ = fourier_sets_solve(
        c, root, harm, is_sin, norm, cidx, aidx, alpha, k_t, law_c, w_lin, rhs_i, np.zeros(0)
    )
    new_chi, new_act, switched, w, g = next_sets(f, f, p, p, 0.0, w_lin, transfer, m, side, u0, unilateral, chi, act, g0,
                                                 window, k_t)  # fmt: skip
    return f, p, new_chi, new_act, switched, w, g


@njit(cache=True)
def window_numbers(g, p, w, window, tol, pressure_tol):
    """The numbers of a solved contact's checks (:func:`ringtire.contact.solver.solve_contact`) in one pass over the
    grid, numpy's reductions element by element (the same values, NaN propagated as numpy's min and max do): the gap
    on the ``window`` (inf off it: the result's), whether a point of the window penetrates by more than ``tol``, the
    points of the window that carry pressure across a gap above ``tol``, whether some P > 0, the window's least gap,
    min w and max w, and the points whose P < −``pressure_tol`` · max(max|P|, 1e-300) (they pull)."""
    n = g.size
    gap = np.empty(n)
    penetrates = False
    crossing = 0
    touching = False
    least = np.inf
    low = high = w[0]
    largest = 0.0
    for j in range(n):
        v = g[j] if window[j] else np.inf
        gap[j] = v
        if window[j]:
            penetrates = penetrates or v < -tol
            crossing += int(p[j] > 0 and abs(v) > tol)
        least = nan_min(least, v)
        touching = touching or p[j] > 0
        low, high = nan_min(low, w[j]), nan_max(high, w[j])
        largest = nan_max(largest, abs(p[j]))
    scale = nan_max(largest, 1e-300)  # (Python's max(largest, 1e-300), NaN kept)
    pulling = 0
    for j in range(n):
        pulling += int(p[j] < -pressure_tol * scale)
    return gap, penetrates, crossing, touching, least, low, high, pulling


@njit(cache=True)
def road_outputs(gap, force, k_t, x, z, width):
    """A solved contact's road outputs (:class:`~ringtire.solvers.contact_result.ContactResult`) from its ``gap`` on
    the grid (inf off the window), its contact force P and the rays' road points (``x``, ``z``), numpy's operations
    element by element: the window's road x and its pressure p = P / (b ds/dθ) in grid order (b = ``width``; ds/dθ
    by the central differences of the road points on the window, zero off it, one-sided at the grid's ends:
    np.gradient's), and the first and the last point where φ = P/K_t − g > 0 (−1 without contact)."""
    m = gap.size
    dth = 2 * np.pi / m
    idx = np.flatnonzero(np.isfinite(gap))
    xi = np.empty(idx.size)
    p = np.empty(idx.size)
    first = last = -1
    for a in range(idx.size):
        j = idx[a]
        before, after = max(j - 1, 0), min(j + 1, m - 1)
        step = 2.0 * dth if 0 < j < m - 1 else dth
        x_after = x[after] if np.isfinite(gap[after]) else 0.0
        x_before = x[before] if np.isfinite(gap[before]) else 0.0
        z_after = z[after] if np.isfinite(gap[after]) else 0.0
        z_before = z[before] if np.isfinite(gap[before]) else 0.0
        ds = np.hypot((x_after - x_before) / step, (z_after - z_before) / step)
        xi[a] = x[j]
        p[a] = force[j] / (width * ds) if ds > 0 else 0.0
        if force[j] / k_t - gap[j] > 0:
            last = j
            if first < 0:
                first = j
    return xi, p, first, last
