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
    units = mode_vecs.copy()
    scales = np.empty(mode_rows.size)
    # Plain loops and scalar arithmetic only: every numpy function used here costs seconds of first compile.
    for j in range(mode_rows.size):
        i = mode_rows[j]
        norm = 0.0
        for r in range(k):
            norm += units[j, r].real ** 2 + units[j, r].imag ** 2
        largest = 0.0
        for r in range(k):
            units[j, r] /= norm**0.5
            for c in range(k):
                largest = max(largest, abs(a[i, r, c]))
        if largest == 0.0:
            for b in range(n):
                for r in range(k):
                    for c in range(k):
                        largest = max(largest, abs(a[b, r, c]))
        scales[j] = largest
        for r in range(k):
            for c in range(k):
                a[i, r, c] += largest * units[j, r] * units[j, c].conjugate()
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
                out[i, r, c] -= units[j, r] * units[j, c].conjugate() / scales[j]
    return True, out
