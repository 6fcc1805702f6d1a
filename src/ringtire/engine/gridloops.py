"""Single passes over the quadrature grid that the compiled set solvers share (:mod:`ringtire.engine.kernels`).

Loops rather than numpy's functions where numba's are slower than the loop (fancy indexing costs seconds to
compile per use; ``np.all(a == b)`` and a maximum's one dependent chain cost ~0.5 us at m = 432), with the
same result bit for bit (a maximum is exact in any order).
"""

from __future__ import annotations

import numpy as np

from ..jit import njit
from .laws import THRESHOLD_RTOL

__all__ = ["gather", "scatter", "nan_max", "nan_min", "largest_abs", "same_set", "switched_into", "reduced_into"]


@njit(cache=True)
def gather(x, idx):
    """x[idx] for an index array, as a loop: numba's fancy indexing costs seconds to compile per use."""
    out = np.empty(idx.size, dtype=x.dtype)
    for k in range(idx.size):
        out[k] = x[idx[k]]
    return out


@njit(cache=True)
def scatter(out, idx, values):
    """out[idx] = values, as a loop (see :func:`gather`); returns ``out``."""
    for k in range(idx.size):
        out[idx[k]] = values[k]
    return out


@njit(cache=True)
def nan_max(a, b):
    """max(a, b) that keeps a NaN, as numpy's max does (a diverging iteration must not look converged)."""
    return b if b > a or b != b else a


@njit(cache=True)
def nan_min(a, b):
    """min(a, b) that keeps a NaN, as numpy's min does (see :func:`nan_max`)."""
    return b if b < a or b != b else a


@njit(cache=True)
def switched_into(out, side, w, u0, chi):
    """:func:`reduced_into`, and the number of points where ``out`` differs from ``chi`` (``out`` itself: none)."""
    limit = -THRESHOLD_RTOL * max(largest_abs(w, 0.0), abs(u0))
    switched = 0
    for j in range(w.size):
        out[j] = side * (w[j] + u0) < limit
        switched += out[j] != chi[j]
    return switched


@njit(cache=True)
def reduced_into(out, side, w, u0):
    """out = :func:`reduced_set` (side, w + u0, max(max|w|, |u0|)) in place: one pass for the scale, one for the set."""
    switched_into(out, side, w, u0, out)
    return out


@njit(cache=True)
def largest_abs(x, shift):
    """max |x + shift| with numpy's NaN (:func:`nan_max`), four partial maxima side by side (the same value: a maximum
    is exact; one chain of dependent comparisons took four times as long)."""
    a = b = c = d = 0.0
    n4 = x.size - x.size % 4
    for j in range(0, n4, 4):
        a, b = nan_max(a, abs(x[j] + shift)), nan_max(b, abs(x[j + 1] + shift))
        c, d = nan_max(c, abs(x[j + 2] + shift)), nan_max(d, abs(x[j + 3] + shift))
    for j in range(n4, x.size):
        a = nan_max(a, abs(x[j] + shift))
    return nan_max(nan_max(a, b), nan_max(c, d))


@njit(cache=True)
def same_set(a, b):
    """np.all(a == b) for two sets, stopping at the first difference."""
    for j in range(a.size):
        if a[j] != b[j]:
            return False
    return True
