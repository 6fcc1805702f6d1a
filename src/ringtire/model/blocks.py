"""The small dense per-harmonic systems of every solver, compiled: inverses of stacks of k × k blocks.

A static solve inverts N + 1 blocks of 3 × 3 (:func:`ringtire.model.ring.reduced_inverse`); numpy's batched
inverse spends most of its time per call, not per block. This numba routine is the one implementation (with
``NUMBA_DISABLE_JIT=1`` the same source runs interpreted).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["inverse_blocks"]


@njit(cache=True)
def inverse_blocks(a, mode_rows, mode_vecs):
    """Inverses of the blocks a (n, k, k) [complex] by Gauss-Jordan elimination with partial pivoting.

    Block ``mode_rows[j]`` has the null vector ``mode_vecs[j]`` (k,) (a rigid mode): for Hermitian A with
    A u = 0, (A + s ẑ ẑᴴ)⁻¹ − ẑ ẑᴴ / s (ẑ = u/|u|, any s > 0: the block's largest entry, or the stack's when
    the block is zero) is its Moore-Penrose inverse. Returns (ok, inverses): ok is False when a block is
    exactly singular (a zero pivot); the inverses are then incomplete. Partial pivoting on |re| + |im|
    (LAPACK's choice) keeps the forward error that of a pivoted LU.
    """
    n, k = a.shape[0], a.shape[1]
    a = a.copy()
    units = np.empty_like(mode_vecs)
    scales = np.empty(mode_rows.size)
    for j in range(mode_rows.size):
        i = mode_rows[j]
        units[j] = mode_vecs[j] / np.sqrt(np.sum(np.abs(mode_vecs[j]) ** 2))
        s = np.abs(a[i]).max()
        scales[j] = s if s > 0 else np.abs(a).max()
        for r in range(k):
            for c in range(k):
                a[i, r, c] += scales[j] * units[j, r] * np.conj(units[j, c])
    out = np.empty_like(a)
    work = np.empty((k, 2 * k), dtype=np.complex128)
    for b in range(n):
        for i in range(k):
            for j in range(k):
                work[i, j] = a[b, i, j]
                work[i, k + j] = 1.0 if i == j else 0.0
        for col in range(k):
            piv = col
            best = abs(work[col, col].real) + abs(work[col, col].imag)
            for r in range(col + 1, k):
                size = abs(work[r, col].real) + abs(work[r, col].imag)
                if size > best:
                    best, piv = size, r
            if best == 0.0:
                return False, out
            if piv != col:
                for j in range(2 * k):
                    work[col, j], work[piv, j] = work[piv, j], work[col, j]
            scale = 1.0 / work[col, col]
            for j in range(2 * k):
                work[col, j] *= scale
            for r in range(k):
                factor = work[r, col]
                if r != col and factor != 0.0:
                    for j in range(2 * k):
                        work[r, j] -= factor * work[col, j]
        for i in range(k):
            for j in range(k):
                out[b, i, j] = work[i, k + j]
    for j in range(mode_rows.size):
        i = mode_rows[j]
        for r in range(k):
            for c in range(k):
                out[i, r, c] -= units[j, r] * np.conj(units[j, c]) / scales[j]
    return True, out
