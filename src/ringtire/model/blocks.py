"""The per-harmonic 3 × 3 blocks of the ring's K(n), compiled: their assembly and the inverse of a stack of them.

:func:`harmonic_blocks` assembles K(n) = A0 + (in) A1 + (in)² A2 for every wave number in one pass (numpy's
broadcast expressions took ~9 µs for N = 50, a loop of the same operations ~1 µs). :func:`shift_modes` and
:func:`unshift_modes` turn the inverse of the blocks with a rigid mode into their Moore-Penrose inverse.

numpy's batched inverse (LAPACK gesv against the identity, a call per block) took ~30 µs for the 51 blocks of
N = 50, a fifth of a new design's static solve; this loop takes ~3 µs. It is the same algorithm, LU with
partial pivoting on |re| + |im| (LAPACK's izamax) and the triangular solves of the identity's columns, so its
round-off is of the same size (an ill-conditioned block loses the digits of its condition number either way).
A block that meets an exact zero pivot is named, for the caller to hand to LAPACK: a block singular in exact
arithmetic (a rigid mode left in a rolling ring's damped operator) can keep a pivot of round-off size there.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit

__all__ = [
    "harmonic_blocks",
    "block_inverse",
    "shift_modes",
    "unshift_modes",
    "lu_factor",
    "lu_solve",
    "cholesky_factor",
    "cholesky_solve",
    "rest_compliance",
]


@njit(cache=True)
def harmonic_blocks(a, n):
    """K(n) = A0 − n² A2 + i n A1, (len(n), 3, 3) complex, from a = (A0, A1, A2) (3, 3, 3) and the wave numbers n:
    the real part A0 − (n n) A2 and the imaginary part n A1, as numpy's broadcast expressions round them."""
    out = np.empty((n.size, 3, 3), dtype=np.complex128)
    _blocks_into(out, a, n)
    return out


@njit(cache=True, inline="always")
def _blocks_into(out, a, n):
    """:func:`harmonic_blocks` into ``out`` (len(n), 3, 3)."""
    for h in range(n.size):
        wave = n[h]
        square = wave * wave
        for i in range(3):
            for j in range(3):
                out[h, i, j] = complex(a[0, i, j] - square * a[2, i, j], wave * a[1, i, j])


@njit(cache=True, inline="always")
def lu_factor(lu, perm, tiny):
    """LU factorisation with partial pivoting of the square ``lu`` in place (real or complex): U on and above its
    diagonal, L's multipliers below, the rows' order in ``perm``. The pivot of a column is its largest entry by
    |re| + |im| (LAPACK's izamax; |x| for a real matrix); False where it is not above ``tiny``."""
    k = lu.shape[0]
    for i in range(k):
        perm[i] = i
    for col in range(k):
        piv, big = col, -1.0
        for r in range(col, k):
            size = abs(lu[r, col].real) + abs(lu[r, col].imag)
            if size > big:
                piv, big = r, size
        if not big > tiny:
            return False
        if piv != col:
            for j in range(k):
                lu[col, j], lu[piv, j] = lu[piv, j], lu[col, j]
            perm[col], perm[piv] = perm[piv], perm[col]
        for r in range(col + 1, k):
            lu[r, col] = lu[r, col] / lu[col, col]
            for j in range(col + 1, k):
                lu[r, j] = lu[r, j] - lu[r, col] * lu[col, j]
    return True


@njit(cache=True, inline="always")
def lu_solve(lu, perm, b, x):
    """x = A⁻¹ b into ``x`` from :func:`lu_factor`'s factors of A (b and x of its size, not the same array)."""
    k = lu.shape[0]
    for i in range(k):  # L y = P b
        t = b[perm[i]]
        for j in range(i):
            t = t - lu[i, j] * x[j]
        x[i] = t
    for i in range(k - 1, -1, -1):  # U x = y
        t = x[i]
        for j in range(i + 1, k):
            t = t - lu[i, j] * x[j]
        x[i] = t / lu[i, i]


@njit(cache=True, inline="always")
def cholesky_factor(a, u):
    """The upper triangular u (C order) of a = uᵀ u into ``u`` for a symmetric a (its lower triangle read); False
    (u partly written) where a is not positive definite."""
    n = a.shape[0]
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= u[k, j] * u[k, j]
        if not s > 0:
            return False
        u[j, j] = np.sqrt(s)
        for i in range(j + 1, n):
            t = a[i, j]
            for k in range(j):
                t -= u[k, i] * u[k, j]
            u[j, i] = t / u[j, j]
    return True


@njit(cache=True, inline="always")
def cholesky_solve(u, x):
    """x ← (uᵀ u)⁻¹ x in place from the upper triangular factor ``u`` (C order; the transpose of a lower Fortran-order
    factor such as LAPACK's): uᵀ y = x by the rows of u, then u z = y by the rows of u, both contiguous."""
    k = x.size
    for q in range(k):
        x[q] /= u[q, q]
        t = x[q]
        for i in range(q + 1, k):
            x[i] -= t * u[q, i]
    for q in range(k - 1, -1, -1):  # (four partial sums: one running sum waits on each addition)
        s0 = s1 = s2 = s3 = 0.0
        i = q + 1
        while i + 4 <= k:
            s0 += u[q, i] * x[i]
            s1 += u[q, i + 1] * x[i + 1]
            s2 += u[q, i + 2] * x[i + 2]
            s3 += u[q, i + 3] * x[i + 3]
            i += 4
        while i < k:
            s0 += u[q, i] * x[i]
            i += 1
        x[q] = (x[q] - ((s0 + s1) + (s2 + s3))) / u[q, q]


@njit(cache=True)
def block_inverse(a):
    """a⁻¹ per block of a (n, k, k) complex, and the index of the first block with an exact zero pivot (−1: none)."""
    out = np.empty(a.shape, dtype=np.complex128)
    return out, _inverse_into(out, a, a.shape[1])


@njit(cache=True, inline="always")
def _inverse_into(out, a, k):
    """:func:`block_inverse` into ``out`` (n, k, k); returns the index of the first block with an exact zero pivot
    (−1: none), the blocks from it on left unset. A literal k (3) lets the compiler unroll the loops over a block."""
    n = a.shape[0]
    lu = np.empty((k, k), dtype=np.complex128)
    unit = np.zeros(k, dtype=np.complex128)
    x = np.empty(k, dtype=np.complex128)
    perm = np.empty(k, dtype=np.int64)
    for b in range(n):
        for i in range(k):
            for j in range(k):
                lu[i, j] = a[b, i, j]
        if not lu_factor(lu, perm, 0.0):
            return b
        for e in range(k):  # column e of the inverse: A x = e_e
            unit[e] = 1.0
            lu_solve(lu, perm, unit, x)
            unit[e] = 0.0
            for i in range(k):
                out[b, i, e] = x[i]
    return -1


@njit(cache=True)
def shift_modes(a, at, zz):
    """a[at[j]] += s_j zz[j] in place for the blocks ``at`` with a null vector u_j and the projectors zz[j] = u_j u_j*
    onto it; returns the scales s_j, each its block's largest |entry| (the whole stack's where the block is 0).

    A u = 0 and A is Hermitian, so (A + s z z*)⁻¹ − z z*/s is the Moore-Penrose inverse of A (:func:`unshift_modes`)
    for any s > 0.
    """
    return _shift_into(a, at, zz)


@njit(cache=True, inline="always")
def _shift_into(a, at, zz):
    """:func:`shift_modes`."""
    scale = np.empty(at.size)
    largest = -1.0
    for j in range(at.size):
        block = a[at[j]]
        s = 0.0
        for i in range(block.shape[0]):
            for k in range(block.shape[1]):
                s = max(s, abs(block[i, k]))
        if s == 0.0:
            if largest < 0.0:
                largest = 0.0
                for value in a.ravel():
                    largest = max(largest, abs(value))
            s = largest
        scale[j] = s
    for j in range(at.size):
        a[at[j]] += scale[j] * zz[j]
    return scale


@njit(cache=True)
def unshift_modes(inv, at, zz, scale):
    """inv[at[j]] −= zz[j] / s_j in place: the inverse of :func:`shift_modes`'s blocks made their Moore-Penrose inverse."""
    _unshift_into(inv, at, zz, scale)


@njit(cache=True, inline="always")
def _unshift_into(inv, at, zz, scale):
    """:func:`unshift_modes`."""
    for j in range(at.size):
        inv[at[j]] -= zz[j] / scale[j]


@njit(cache=True)
def rest_compliance(operators, n, at, zz):
    """K(n)⁻¹ (D, len(n), 3, 3) of D unconstrained rings at rest without hoop tension, from their operators (A0, A1,
    A2) (D, 3, 3, 3) (:func:`ringtire.model.ring.operator_matrices`): their blocks (:func:`harmonic_blocks`) with the
    n = 0 block real (n[0] = 0), the blocks ``at`` of the flattened stack with a rigid mode shifted by their
    projectors ``zz`` (:func:`shift_modes`), inverted (:func:`block_inverse`) and unshifted (:func:`unshift_modes`):
    the same operations as those calls in turn. Also returns the index of the first block of the stack with an exact
    zero pivot (−1: none; then the inverse is not complete, and the caller inverts the stack by LAPACK)."""
    designs, per = operators.shape[0], n.size
    k = np.empty((designs * per, 3, 3), dtype=np.complex128)
    for d in range(designs):
        block = k[d * per : (d + 1) * per]
        _blocks_into(block, operators[d], n)
        for i in range(3):
            for j in range(3):
                block[0, i, j] = complex(block[0, i, j].real, 0.0)
    scale = _shift_into(k, at, zz)
    out = np.empty(k.shape, dtype=np.complex128)
    singular = _inverse_into(out, k, 3)
    if singular < 0:
        _unshift_into(out, at, zz, scale)
    return out.reshape((designs, per, 3, 3)), singular
