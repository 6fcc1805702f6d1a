"""The inverse of a stack of small complex blocks, compiled: the per-harmonic 3 × 3 of the ring's K(n).

numpy's batched inverse (LAPACK gesv against the identity, a call per block) took ~30 µs for the 51 blocks of
N = 50, a fifth of a new design's static solve; this loop takes ~3 µs. It is the same algorithm, LU with
partial pivoting on |re| + |im| (LAPACK's izamax) and the triangular solves of the identity's columns, so its
round-off is of the same size (an ill-conditioned block loses the digits of its condition number either way).
A block that meets an exact zero pivot is named, for the caller to hand to LAPACK: a block singular in exact
arithmetic (a rigid mode left in a rolling ring's damped operator) can keep a pivot of round-off size there.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["block_inverse"]


@njit(cache=True)
def block_inverse(a):
    """a⁻¹ per block of a (n, k, k) complex, and the index of the first singular block (−1: none)."""
    n, k = a.shape[0], a.shape[1]
    out = np.empty((n, k, k), dtype=np.complex128)
    lu = np.empty((k, k), dtype=np.complex128)
    x = np.empty(k, dtype=np.complex128)
    perm = np.empty(k, dtype=np.int64)
    for b in range(n):
        for i in range(k):
            perm[i] = i
            for j in range(k):
                lu[i, j] = a[b, i, j]
        for col in range(k):
            piv, big = col, -1.0
            for r in range(col, k):
                size = abs(lu[r, col].real) + abs(lu[r, col].imag)
                if size > big:
                    piv, big = r, size
            if big == 0.0:
                return out, b
            if piv != col:
                for j in range(k):
                    lu[col, j], lu[piv, j] = lu[piv, j], lu[col, j]
                perm[col], perm[piv] = perm[piv], perm[col]
            for r in range(col + 1, k):
                lu[r, col] = lu[r, col] / lu[col, col]
                for j in range(col + 1, k):
                    lu[r, j] = lu[r, j] - lu[r, col] * lu[col, j]
        for e in range(k):  # column e of the inverse: L U x = P e_e
            for i in range(k):
                t = 1.0 + 0j if perm[i] == e else 0j
                for j in range(i):
                    t = t - lu[i, j] * x[j]
                x[i] = t
            for i in range(k - 1, -1, -1):
                t = x[i]
                for j in range(i + 1, k):
                    t = t - lu[i, j] * x[j]
                x[i] = t / lu[i, i]
            for i in range(k):
                out[b, i, e] = x[i]
    return out, -1
