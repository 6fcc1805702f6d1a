"""The designs of a study: a full factorial grid, or a sample of the varied ranges (scipy.stats.qmc).

A grid's designs are numbered in C order over its axes (the last axis fastest), so that design ``i`` is
``np.unravel_index(i, study.shape)``; a sampled study draws ``points`` points of the unit cube, one
dimension per axis (Latin hypercube, scrambled Sobol' or plain uniform, seeded), and maps each through its
axis (:meth:`~ringtire.study.spec.Axis.from_unit`).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from .spec import Study

__all__ = ["unit_sample", "design_values", "design", "probe_designs", "PROBES"]


#: Most designs of :func:`probe_designs`.
PROBES = 8


def unit_sample(method: str, points: int, dims: int, seed: int) -> np.ndarray:
    """``points`` points of the unit cube [0, 1)^dims by ``method`` (``lhs``, ``sobol``, ``random``), seeded.

    Sobol' is scrambled; a number of points that is not a power of 2 loses its balance properties, which
    scipy warns about: the warning is not repeated here (the study's summary states the method and points).
    """
    from scipy.stats import qmc

    if method == "random":
        return np.random.default_rng(seed).random((points, dims))
    if method == "lhs":
        return qmc.LatinHypercube(d=dims, rng=np.random.default_rng(seed)).random(points)
    sampler = qmc.Sobol(d=dims, scramble=True, rng=np.random.default_rng(seed))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return sampler.random(points)


def design_values(study: Study) -> dict[str, np.ndarray]:
    """The value of every varied key in every design, each an array of ``study.size`` (designs in order)."""
    if study.method.startswith("sensitivity-"):
        from .sensitivity import unit_points

        u = unit_points(study)
        return {a.key: a.from_unit(u[:, j]) for j, a in enumerate(study.axes)}
    if study.sampled:
        u = unit_sample(study.method, study.points, len(study.axes), study.seed)
        return {a.key: a.from_unit(u[:, j]) for j, a in enumerate(study.axes)}
    grids = [a.grid_values() for a in study.axes]
    index = np.indices(study.shape).reshape(len(grids), -1)
    return {a.key: g[index[j]] for j, (a, g) in enumerate(zip(study.axes, grids, strict=True))}


def design(values: dict[str, np.ndarray], i: int) -> dict[str, Any]:
    """The varied keys of design ``i``: ``{"ring.thickness": 0.02, ...}``."""
    return {k: v[i] for k, v in values.items()}


def probe_designs(study: Study) -> dict[str, np.ndarray]:
    """A few designs (PROBES at most) that together take each list value and both ends of each range (of the first
    list values, if there are more), as arrays like :func:`design_values`' (without sampling them): a batch of
    them meets the code paths that the study's designs take (a foundation kind, a beam), so that a process
    that evaluates it has loaded their kernels and modules."""
    counts = [len(a.values) if a.values is not None else 2 for a in study.axes]
    rows = np.arange(min(max(counts, default=1), PROBES))
    return {a.key: a.from_unit((rows % n + 0.5) / n if a.values is not None else (rows % n).astype(float))
            for a, n in zip(study.axes, counts, strict=True)}  # fmt: skip
