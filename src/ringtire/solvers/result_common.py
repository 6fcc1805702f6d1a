"""What the result classes share: the names of their document entries, the edge levers and collapsed arcs.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..params import Tire

__all__ = [
    "XZ",
    "UVB",
    "THETA",
    "ARCS",
    "U_R",
    "U_THETA",
    "BETA",
    "SUMMARY",
    "edge_lever",
    "collapsed_arcs",
    "collapsed_arcs_stack",
    "collapsed_arcs_per_row",
    "as_tuple",
]

#: Component names of a force (x forward, z up) and of the centroid fields, in documents.
XZ = ("x", "z")
UVB = ("u_r", "u_theta", "beta")
#: Descriptions shared by the result documents.
THETA = "result grid, theta = 0 at the bottom (road side), counter-clockwise, in [-pi, pi)"
ARCS = "arcs [start, end] of the collapsed foundation, counter-clockwise (end may exceed pi)"
U_R = "radial displacement of the centroid line (outward positive)"
U_THETA = "tangential displacement of the centroid line (towards +theta)"
BETA = "cross-section rotation (counter-clockwise positive)"
SUMMARY = "SI (see the keys above)"


def edge_lever(tire: Tire) -> dict[str, float]:
    """Distance from the centroid to each edge where a load can act [m] (docs/model.md §3)."""
    h = tire.ring.thickness
    return {"outer": h / 2, "inner": -h / 2, "centroid": 0.0}


def collapsed_arcs(mask: NDArray[np.bool_], d: NDArray[np.float64], theta: NDArray[np.float64]) -> list[list[float]]:
    """Arcs [start, end] [rad] where ``mask`` holds, edges at the zero crossings of ``d``.

    ``d`` is the foundation deformation w + u0 on the uniform periodic grid ``theta``; each edge is placed
    by linear interpolation between the last point inside and the first point outside (Sec. 2.4.2). Arcs
    run counter-clockwise from start (in [−π, π)) to end = start + length, so an arc over the top
    (θ = ±π) has end > π. A foundation collapsed everywhere gives [[−π, π]]. The one row of
    :func:`collapsed_arcs_stack`.
    """
    _, starts, ends = collapsed_arcs_stack(mask[None], d[None], theta)
    return [[a, b] for a, b in zip(starts.tolist(), ends.tolist(), strict=True)]


def collapsed_arcs_stack(
    masks: NDArray[np.bool_], d: NDArray[np.float64], theta: NDArray[np.float64]
) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]]:
    """The arcs of :func:`collapsed_arcs` of every row of ``masks`` and ``d`` (rows, M) at once (a design study's
    states): (row, start, end) of each arc, sorted by row, then start, then end.

    The transitions of all rows are found at once; both kinds of edge are placed by linear interpolation of d
    between j and j + 1 (the midpoint where d is flat); each start is paired with the first end counter-clockwise
    from it in its row (the least (end − start) mod 2π; ends padded per row).
    """
    masks = np.asarray(masks, dtype=bool)
    rows, m = masks.shape
    row_s, col_s, row_e, col_e, full = _transitions(masks)
    row = np.concatenate([row_s, row_e])
    j = np.concatenate([col_s, col_e])
    d0, d1 = d[row, j], d[row, (j + 1) % m]
    flat = d0 == d1
    frac = np.where(flat, 0.5, d0 / np.where(flat, 1.0, d0 - d1))
    edge = theta[j] + np.minimum(np.maximum(frac, 0.0), 1.0) * (2 * np.pi / m)
    a = (edge[: row_s.size] + np.pi) % (2 * np.pi) - np.pi
    b = edge[row_s.size :]
    # Ends padded per row, in column order (past a row's last: no end): the first least distance wins, as argmin.
    count = np.bincount(row_e, minlength=rows)
    first = np.cumsum(count) - count
    padded = np.zeros((rows, int(count.max()) if rows else 0))
    padded[row_e, np.arange(row_e.size) - first[row_e]] = b
    ahead = padded[row_s]
    there = np.arange(padded.shape[1]) < count[row_s][:, None]
    distance = np.where(there, (ahead - a[:, None]) % (2 * np.pi), np.inf)
    e = ahead[np.arange(row_s.size), np.argmin(distance, axis=1)] if row_s.size else b
    end = a + (e - a) % (2 * np.pi)
    row_all = np.concatenate([row_s, full])
    start_all = np.concatenate([a, np.full(full.size, -np.pi)])
    end_all = np.concatenate([end, np.full(full.size, np.pi)])
    order = np.lexsort((end_all, start_all, row_all))
    return row_all[order], start_all[order], end_all[order]


def _transitions(masks: NDArray[np.bool_]) -> tuple[NDArray[np.intp], ...]:
    """The arcs' transitions in the rows of ``masks`` (rows, M), periodic: (row, j) of every start (j outside, j + 1
    inside) and of every end (j inside, j + 1 outside), row-major as np.nonzero orders them (a tenth of its time),
    and the rows inside everywhere."""
    m = masks.shape[1]
    after = np.roll(masks, -1, axis=1)  # mask[j + 1]
    row_s, col_s = np.divmod(np.flatnonzero(after > masks), m)
    row_e, col_e = np.divmod(np.flatnonzero(masks > after), m)
    return row_s, col_s, row_e, col_e, np.flatnonzero(masks.all(axis=1))


def collapsed_arcs_per_row(masks: NDArray[np.bool_], theta: NDArray[np.float64]) -> list[list[list[float]]]:
    """:func:`collapsed_arcs` of every row of ``masks`` (steps, M) with edges on grid midpoints, vectorised.

    The same arcs as ``collapsed_arcs(row, np.where(row, -1.0, 1.0), theta)`` row by row (a long run's JSON
    asks for 10^5 rows): the transitions of all rows are found at once and each start is paired with the next
    end counter-clockwise in its row by a search in the sorted (row, column) keys.
    """
    masks = np.asarray(masks, dtype=bool)
    rows, m = masks.shape
    out: list[list[list[float]]] = [[] for _ in range(rows)]
    row_s, col_s, row_e, col_e, full = _transitions(masks)
    for r in full:
        out[r] = [[-np.pi, np.pi]]
    if row_s.size == 0:
        return out
    key_e = row_e * m + col_e
    k = np.searchsorted(key_e, row_s * m + col_s)  # the first end after the start, in its row or a later one
    wrapped = (k >= key_e.size) | (row_e[np.minimum(k, key_e.size - 1)] != row_s)
    k = np.where(wrapped, np.searchsorted(key_e, row_s * m), k)  # else the row's first end
    half = np.pi / m  # edges on grid midpoints
    start = (theta[col_s] + half + np.pi) % (2 * np.pi) - np.pi
    end = start + (theta[col_e[k]] + half - start) % (2 * np.pi)
    order = np.lexsort((start, row_s))
    for r, a, b in zip(row_s[order].tolist(), start[order].tolist(), end[order].tolist(), strict=True):
        out[r].append([a, b])
    return out


def as_tuple(loads: Any) -> tuple[Any, ...]:
    """One load or a sequence of loads as a tuple of loads."""
    if isinstance(loads, Sequence) and not isinstance(loads, (str, bytes)):
        return tuple(loads)
    return (loads,)
