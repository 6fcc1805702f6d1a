"""Target search: the designs within the varied ranges that meet a study's ``[targets]``.

The sampled (or grid) designs of the study are scored first: a design is *feasible* when its equality
targets are met to :data:`FEASIBLE` (relative) and its bounds hold; the feasible designs are ranked by the
objective, the others by their violation (the sum of squared relative misses). From the best
:data:`STARTS` of them a constrained optimiser (scipy's SLSQP) moves the continuous range axes (in the
unit coordinates of each range, linear or logarithmic; lists and integer keys stay at the start design's
value): it minimises the objective subject to the targets, or without an objective the squared misses of
the equalities subject to the bounds. Its gradients are forward differences of :data:`STEP` in the unit
coordinates, the points of one gradient solved as one batch (:func:`~ringtire.study.evaluate.evaluate_batch`).
With two objectives the result is their Pareto front among the feasible sampled designs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .evaluate import evaluate_batch
from .spec import Study
from .targets import Target

__all__ = ["SearchResult", "Candidate", "search", "pareto_front", "FEASIBLE", "STARTS", "STEP"]

#: Relative miss at which an equality target counts as met (and a bound's relative violation).
FEASIBLE = 1e-6
#: Designs the optimiser starts from.
STARTS = 3
#: Forward-difference step in the unit coordinates of a range (1e-6 of it: the outputs are smooth to ~1e-12).
STEP = 1e-6
#: SLSQP iterations per start.
MAX_ITER = 60


@dataclass(frozen=True)
class Candidate:
    """A design found: its varied values, its outputs at the targets, how far each target is met."""

    values: dict[str, Any]
    outputs: dict[str, float]
    misses: dict[str, float]  # per target label: equality: relative error; bound: relative violation (0 met)
    objective: float
    feasible: bool


@dataclass(frozen=True)
class SearchResult:
    """The best designs (best first), and with two objectives the Pareto front of the sampled designs
    (``front``: indices into the designs, ``front_values``: (points, 2) objective values)."""

    best: tuple[Candidate, ...]
    objectives: tuple[str, ...] = ()
    front: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    front_values: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    def lines(self) -> list[str]:
        """The result as text lines."""
        lines = []
        for rank, c in enumerate(self.best, start=1):
            where = ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in c.values.items())
            met = "; ".join(f"{k}: {v:+.2e}" for k, v in c.misses.items())
            lines.append(f"#{rank} {'feasible' if c.feasible else 'NOT feasible'}: {where}")
            lines.append(f"   targets (relative miss, 0 = met): {met}")
            lines.append("   " + ", ".join(f"{k} = {v:.6g}" for k, v in c.outputs.items()))
        if self.objectives:
            lines.append(f"Pareto front of {' and '.join(self.objectives)}: {len(self.front)} sampled designs")
        return lines


def _value(t: Target, values: dict[str, np.ndarray]) -> np.ndarray:
    v = values[t.output]
    return v[:, t.n] if t.n is not None else v


def _scores(
    targets: Sequence[Target], values: dict[str, np.ndarray]
) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """(violation, objective, misses per target) of every design; NaN outputs are infinitely violating."""
    size = len(next(iter(values.values())))
    violation, objective, misses = np.zeros(size), np.zeros(size), {}
    for t in targets:
        y = _value(t, values)
        if t.is_objective:
            objective = objective + (y if t.objective == "min" else -y)
            continue
        if t.equal is not None:
            miss = (y - t.equal) / (abs(t.equal) or 1.0)
            misses[t.label] = miss
            violation = violation + np.where(np.abs(miss) > FEASIBLE, miss**2, 0.0)
        else:
            below = np.where(y < t.low, (t.low - y) / (abs(t.low) or 1.0), 0.0) if math.isfinite(t.low) else 0 * y
            above = np.where(y > t.high, (y - t.high) / (abs(t.high) or 1.0), 0.0) if math.isfinite(t.high) else 0 * y
            misses[t.label] = below + above
            violation = violation + (below + above) ** 2
    bad = ~np.isfinite(violation) | ~np.isfinite(objective)
    return np.where(bad, np.inf, violation), np.where(bad, np.inf, objective), misses


def pareto_front(f: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated rows of ``f`` (points, 2), both minimised, sorted by the first."""
    order = np.lexsort((f[:, 1], f[:, 0]))
    front, best = [], np.inf
    for i in order:
        if f[i, 1] < best:
            front.append(i)
            best = f[i, 1]
    return np.array(front, dtype=int)


class _Problem:
    """The outputs at points of the unit cube of the continuous axes, around one start design."""

    def __init__(self, study: Study, start: dict[str, Any]) -> None:
        self.study, self.start = study, start
        self.free = [a for a in study.axes if a.is_range and not a.integer and a.high > a.low]
        self.cache: dict[bytes, dict[str, np.ndarray]] = {}

    def designs(self, u: np.ndarray) -> dict[str, np.ndarray]:
        d = {
            k: np.repeat(np.asarray([v], dtype=object if isinstance(v, str) else float), len(u))
            for k, v in self.start.items()
        }
        for j, a in enumerate(self.free):
            d[a.key] = a.from_unit(np.clip(u[:, j], 0.0, 1.0))
        return d

    def outputs(self, u: np.ndarray) -> dict[str, np.ndarray]:
        """Outputs at the rows of ``u`` (one batch), cached by point."""
        missing = [row for row in u if row.tobytes() not in self.cache]
        if missing:
            pts = np.array(missing)
            batch = evaluate_batch(self.study, self.designs(pts), np.arange(len(pts)))
            for i, row in enumerate(pts):
                self.cache[row.tobytes()] = {k: v[i] for k, v in batch.values.items()}
        rows = [self.cache[row.tobytes()] for row in u]
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def _optimise(study: Study, start: dict[str, Any], u0: np.ndarray) -> np.ndarray:
    """SLSQP from ``u0`` (unit coordinates of the free axes) → the final point."""
    from scipy.optimize import minimize

    problem = _Problem(study, start)
    d = len(problem.free)
    if d == 0:
        return u0
    stencil = np.vstack([np.zeros(d), STEP * np.eye(d)])
    targets = study.targets
    objective = [t for t in targets if t.is_objective]
    y0 = problem.outputs(u0[None])
    scale = {t.label: abs(float(_value(t, y0)[0])) or 1.0 for t in objective}

    def parts(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(objective, equality residuals, inequality margins) at u and its stencil: rows 0 (u), 1.. (u + h e_j)."""
        pts = np.clip(u[None] + stencil, 0.0, 1.0 + STEP)
        v = problem.outputs(pts)
        f = np.zeros(len(pts))
        eq, ineq = [], []
        for t in targets:
            y = _value(t, v)
            if t.is_objective:
                f = f + (y if t.objective == "min" else -y) / scale[t.label]
            elif t.equal is not None:
                eq.append((y - t.equal) / (abs(t.equal) or 1.0))
            else:
                if math.isfinite(t.low):
                    ineq.append((y - t.low) / (abs(t.low) or 1.0))
                if math.isfinite(t.high):
                    ineq.append((t.high - y) / (abs(t.high) or 1.0))
        eq_a = np.array(eq).reshape(-1, len(pts))
        if not objective:  # no objective: the squared misses of the equalities, subject to the bounds
            f, eq_a = (eq_a**2).sum(axis=0), np.zeros((0, len(pts)))
        return f, eq_a, np.array(ineq).reshape(-1, len(pts))

    def value(i: int) -> Any:
        return lambda u: parts(u)[i][..., 0]

    def grad(i: int) -> Any:
        def g(u: np.ndarray) -> np.ndarray:
            p = parts(u)[i]
            return (p[..., 1:] - p[..., :1]) / STEP

        return g

    f0, eq0, in0 = parts(u0)
    constraints = []
    if len(eq0):
        constraints.append({"type": "eq", "fun": value(1), "jac": grad(1)})
    if len(in0):
        constraints.append({"type": "ineq", "fun": value(2), "jac": grad(2)})
    res = minimize(
        value(0), u0, jac=grad(0), method="SLSQP", bounds=[(0.0, 1.0)] * d, constraints=constraints,
        options={"maxiter": MAX_ITER, "ftol": 1e-12},
    )  # fmt: skip
    return np.clip(res.x, 0.0, 1.0)


def _unit(axis: Any, value: float) -> float:
    if axis.scale == "log":
        return (math.log(value) - math.log(axis.low)) / (math.log(axis.high) - math.log(axis.low))
    return (value - axis.low) / (axis.high - axis.low)


def search(study: Study, ds: Any, *, starts: int = STARTS) -> SearchResult:
    """Find the designs that meet ``study.targets`` (see the module docstring), from the study's results ``ds``."""
    from .sampling import design_values

    designs = design_values(study)
    values = {k: np.asarray(ds[k].values).reshape(study.size, *ds[k].shape[len(study.shape) :]) for k in study.outputs}
    violation, objective, _ = _scores(study.targets, values)
    feasible = violation <= FEASIBLE**2
    order = np.lexsort((np.where(feasible, objective, violation), ~feasible))  # feasible by objective, then the rest
    found = []
    for i in order[:starts]:
        start = {k: v[i] for k, v in designs.items()}
        free = [a for a in study.axes if a.is_range and not a.integer and a.high > a.low]
        u0 = np.array([_unit(a, float(start[a.key])) for a in free])
        u = _optimise(study, start, u0)
        point = dict(start)
        for j, a in enumerate(free):
            point[a.key] = float(a.from_unit(np.array([u[j]]))[0])
        found.append(_candidate(study, point))
    found.sort(key=lambda c: (not c.feasible, c.objective if c.feasible else sum(m**2 for m in c.misses.values())))
    obj = [t for t in study.targets if t.is_objective]
    if len(obj) == 2:
        f = np.column_stack([(_value(t, values) if t.objective == "min" else -_value(t, values)) for t in obj])
        ok = np.flatnonzero(feasible & np.all(np.isfinite(f), axis=1))
        front = ok[pareto_front(f[ok])] if ok.size else np.zeros(0, dtype=int)
        return SearchResult(
            tuple(found), tuple(t.label for t in obj), front, np.column_stack([_value(t, values)[front] for t in obj])
        )
    return SearchResult(tuple(found))


def _candidate(study: Study, point: dict[str, Any]) -> Candidate:
    batch = evaluate_batch(study, {k: np.array([v]) for k, v in point.items()}, np.arange(1))
    violation, objective, misses = _scores(study.targets, batch.values)
    outputs = {t.label: float(_value(t, batch.values)[0]) for t in study.targets}
    return Candidate(
        values={k: (v.item() if isinstance(v, np.generic) else v) for k, v in point.items()},
        outputs=outputs, misses={k: float(v[0]) for k, v in misses.items()}, objective=float(objective[0]),
        feasible=bool(violation[0] <= FEASIBLE**2),
    )  # fmt: skip
