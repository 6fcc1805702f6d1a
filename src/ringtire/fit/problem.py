"""The least-squares problem of a fit: scaled residuals of every data set, batched over parameter sets.

The residual of point i of data set k is relative, ``r_i = √w_k (model_i − measured_i) / measured_i``, with
``w_k`` the data set's relative weight: data in newtons and in hertz are counted alike, and a measurement
error proportional to the value (a constant relative noise, as of a load cell's or an analyser's accuracy
class) gives residuals of one variance, the assumption of the intervals (:mod:`ringtire.fit.uncertainty`).
The cleat test's forces, which cross zero, are divided by the range of their channel instead.

The residuals are a function of the scaled coordinates ``x`` of the parameters
(:class:`~ringtire.fit.model.Parameter`). :meth:`Problem.residuals` evaluates a stack of parameter sets at
once: the frequencies of the whole stack are one stacked eigenproblem, and so the finite-difference
Jacobian (:meth:`Problem.jacobian`) and the multi-start screening cost one batched call. The model values of
the last :data:`CACHE_SIZE` parameter sets are kept, so that a point the optimiser, the Jacobian and the
result each ask for is solved once (and counted once in :attr:`Problem.evaluations`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..engine.threads import single_threaded
from ..study.evaluate import FAILURES
from .data import DataSet
from .model import Parameter, predict, with_values

__all__ = ["Problem", "FORWARD_STEP", "FAILED_RESIDUAL", "CACHE_SIZE"]

#: Forward-difference step in the scaled coordinates (a relative change 1e-5 of a log parameter) of the
#: Jacobian of the iterations, and the step of the central one for the uncertainty at the optimum. Against
#: a central difference (h = 1e-4) on the four-parameter example fit, its columns differ by <= 1e-5
#: relative, where h = 1e-6 differs by up to 7e-4 (the contact solutions' round-off, ~1e-11 in a residual,
#: divided by h) and h = 1e-4 by 5e-5 (truncation, O(h)); the intervals need 1e-3.
FORWARD_STEP = 1e-5
#: Residual of a point whose model evaluation failed (an invalid parameter set, a contact the solver
#: refuses): a misfit 1000 times the data's size, so that the trust region rejects the step.
FAILED_RESIDUAL = 1e3
#: Parameter sets whose model values are kept (the optimiser's point, its Jacobian's points, the base case).
CACHE_SIZE = 16


@dataclass
class Problem:
    """The case, the fitted parameters and the data; counts the model evaluations and their time."""

    case: Any
    parameters: Sequence[Parameter]
    data: Sequence[DataSet]
    evaluations: int = 0
    seconds: float = 0.0
    failures: int = 0
    _cache: dict[bytes, list[np.ndarray]] = field(default_factory=dict, repr=False)

    @property
    def size(self) -> int:
        return sum(d.size for d in self.data)

    def values(self, x: Any) -> np.ndarray:
        """SI values of the parameters at scaled coordinates ``x`` (..., p)."""
        x = np.asarray(x, dtype=float)
        return np.stack([p.to_value(x[..., j]) for j, p in enumerate(self.parameters)], axis=-1)

    def case_at(self, x: Any) -> Any:
        return with_values(self.case, self.parameters, self.values(x))

    def _predict(self, cases: list[Any]) -> list[np.ndarray]:
        try:
            return predict(cases, self.data)
        except FAILURES:
            if len(cases) == 1:
                raise
        rows = []  # a stack failed: redo case by case so that only the failing rows fail
        for c in cases:
            try:
                rows.append(predict([c], self.data))
            except FAILURES:
                rows.append(None)
        return [np.concatenate([r[k] if r is not None else np.full((1, d.size), np.nan) for r in rows])
                for k, d in enumerate(self.data)]  # fmt: skip

    def evaluate_base(self) -> None:
        """Solve the base case (x = 0), raising the model's own error where it fails (kept in the cache)."""
        start = time.perf_counter()
        got = predict([self.case], self.data)
        self.evaluations += 1
        self.seconds += time.perf_counter() - start
        self._keep(np.zeros(len(self.parameters)), [g[0] for g in got])

    def _keep(self, x: np.ndarray, values: list[np.ndarray]) -> None:
        if len(self._cache) >= CACHE_SIZE:
            del self._cache[next(iter(self._cache))]  # the oldest
        self._cache[np.asarray(x, dtype=float).tobytes()] = values

    @single_threaded
    def predictions(self, xs: Any) -> list[np.ndarray]:
        """Per data set, the model values (len(xs), points) at the scaled coordinates ``xs`` (k, p); NaN rows
        where a parameter set is invalid or its solution fails. Kept points are not solved again."""
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        found = {x.tobytes(): self._cache[x.tobytes()] for x in xs if x.tobytes() in self._cache}
        new = [i for i, x in enumerate(xs) if x.tobytes() not in found]
        if new:
            for i, values in zip(new, self._solve(xs[new]), strict=True):
                found[xs[i].tobytes()] = values
                self._keep(xs[i], values)
        rows = [found[x.tobytes()] for x in xs]
        return [np.stack([row[k] for row in rows]) for k in range(len(self.data))]

    def _solve(self, xs: np.ndarray) -> list[list[np.ndarray]]:
        """Per parameter set of ``xs``, the model values of each data set (NaN where it fails)."""
        start = time.perf_counter()
        cases: list[Any] = []
        ok = []
        for x in xs:
            try:
                cases.append(self.case_at(x))
                ok.append(True)
            except FAILURES:
                ok.append(False)
        out = [np.full((len(xs), d.size), np.nan) for d in self.data]
        if cases:
            try:
                got = self._predict(cases)
            except FAILURES:
                got = [np.full((len(cases), d.size), np.nan) for d in self.data]
            idx = np.flatnonzero(ok)
            for k in range(len(self.data)):
                out[k][idx] = got[k]
        self.evaluations += len(xs)
        self.seconds += time.perf_counter() - start
        return [[o[i] for o in out] for i in range(len(xs))]

    def scale(self, predictions: list[np.ndarray]) -> np.ndarray:
        """Residuals (k, m) of predictions; a failed row's residuals are :data:`FAILED_RESIDUAL`."""
        parts = [np.sqrt(d.weight) * (p - d.y) / d.denominator for d, p in zip(self.data, predictions, strict=False)]
        r = np.concatenate(parts, axis=1)
        bad = ~np.all(np.isfinite(r), axis=1)
        self.failures += int(bad.sum())
        r[bad] = FAILED_RESIDUAL
        return r

    def residuals(self, xs: Any) -> np.ndarray:
        """Residuals (k, m) at the scaled coordinates ``xs`` (k, p)."""
        return self.scale(self.predictions(xs))

    def residual(self, x: Any) -> np.ndarray:
        """Residuals (m,) at one point."""
        return self.residuals(np.asarray(x, dtype=float)[None])[0]

    def _steps(self, x: np.ndarray) -> np.ndarray:
        """The forward steps (p,): +h, or −h where the upper bound is within h."""
        upper = np.array([q.x_bounds[1] for q in self.parameters])
        return np.where(x + FORWARD_STEP <= upper, 1.0, -1.0) * FORWARD_STEP

    def jacobian(self, x: Any) -> np.ndarray:
        """∂r/∂x (m, p) by forward differences (:data:`FORWARD_STEP`), every perturbed point in one batched
        evaluation; the step backs off where the upper bound is near (least_squares keeps x inside the bounds)."""
        x = np.asarray(x, dtype=float)
        h = self._steps(x)
        r = self.residuals(np.concatenate([x[None], x + np.diag(h)]))
        return ((r[1:] - r[0]) / h[:, None]).T

    def central_jacobian(self, x: Any, forward: np.ndarray) -> np.ndarray:
        """∂r/∂x (m, p) by central differences at ``x``, from its :meth:`jacobian` ``forward`` and the mirrored
        steps (p more points): where the residuals have a kink at x (the contact set, or a roll's, changes
        there), the mean of the two one-sided slopes, which the forward one alone can miss by 15 %."""
        x = np.asarray(x, dtype=float)
        h = self._steps(x)
        r = self.residuals(np.concatenate([x[None], x - np.diag(h)]))
        return 0.5 * (forward + ((r[0] - r[1:]) / h[:, None]).T)
