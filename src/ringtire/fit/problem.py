"""The least-squares problem of a fit: scaled residuals of every data set, batched over parameter sets.

The residual of point i of data set k is relative, ``r_i = √w_k (model_i − measured_i) / measured_i``, with
``w_k`` the data set's relative weight: data in newtons and in hertz are counted alike, and a measurement
error proportional to the value (a constant relative noise, as of a load cell's or an analyser's accuracy
class) gives residuals of one variance, the assumption of the intervals (:mod:`ringtire.fit.uncertainty`).
The cleat test's forces, which cross zero, are divided by the range of their channel instead.

The residuals are a function of the scaled coordinates ``x`` of the parameters
(:class:`~ringtire.fit.model.Parameter`). :meth:`Problem.residuals` evaluates a stack of parameter sets at
once: the frequencies of the whole stack are one stacked eigenproblem, and so the finite-difference
Jacobian (:meth:`Problem.jacobian`) and the multi-start screening cost one batched call.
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

__all__ = ["Problem", "FORWARD_STEP", "CENTRAL_STEP", "FAILED_RESIDUAL"]

#: Forward-difference step in the scaled coordinates (a relative change 1e-6 of a log parameter) of the
#: Jacobian the iterations use: the contact solver's rtol 1e-10 is then a 1e-4 relative error of a column.
FORWARD_STEP = 1e-6
#: Central-difference step of the Jacobian at the optimum (the uncertainty): truncation O(h²) = 1e-8,
#: solver noise 1e-10 / h = 1e-6, both far below the 1e-3 relative accuracy the intervals need.
CENTRAL_STEP = 1e-4
#: Residual of a point whose model evaluation failed (an invalid parameter set, a contact the solver
#: refuses): a misfit 1000 times the data's size, so that the trust region rejects the step.
FAILED_RESIDUAL = 1e3


@dataclass
class Problem:
    """The case, the fitted parameters and the data; counts the model evaluations and their time."""

    case: Any
    parameters: Sequence[Parameter]
    data: Sequence[DataSet]
    evaluations: int = 0
    seconds: float = 0.0
    failures: int = 0
    _last: tuple[bytes, np.ndarray] | None = field(default=None, repr=False)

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

    @single_threaded
    def predictions(self, xs: Any) -> list[np.ndarray]:
        """Per data set, the model values (len(xs), points) at the scaled coordinates ``xs`` (k, p); NaN rows
        where a parameter set is invalid or its solution fails."""
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        start = time.perf_counter()
        cases: list[Any] = []
        ok = []
        for x in xs:
            try:
                cases.append(self.case_at(x))
                ok.append(True)
            except FAILURES:
                ok.append(False)
        good = cases  # the parameter sets that make a valid case, in order
        out = [np.full((len(xs), d.size), np.nan) for d in self.data]
        if good:
            try:
                got = self._predict(good)
            except FAILURES:
                got = [np.full((len(good), d.size), np.nan) for d in self.data]
            idx = np.flatnonzero(ok)
            for k in range(len(self.data)):
                out[k][idx] = got[k]
        self.evaluations += len(xs)
        self.seconds += time.perf_counter() - start
        return out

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
        """Residuals (m,) at one point (kept for the Jacobian at the same point)."""
        r = self.residuals(np.asarray(x, dtype=float)[None])[0]
        self._last = (np.asarray(x, dtype=float).tobytes(), r)
        return r

    def jacobian(self, x: Any, *, central: bool = False) -> np.ndarray:
        """∂r/∂x (m, p) by finite differences, every perturbed point in one batched evaluation; a forward
        step backs off where the upper bound is near (least_squares keeps x inside the bounds)."""
        x = np.asarray(x, dtype=float)
        p = len(x)
        h = CENTRAL_STEP if central else FORWARD_STEP
        upper = np.array([q.x_bounds[1] for q in self.parameters])
        if central:
            steps = np.concatenate([x + h * np.eye(p), x - h * np.eye(p)])
            r = self.residuals(steps)
            return ((r[:p] - r[p:]) / (2 * h)).T
        sign = np.where(x + h <= upper, 1.0, -1.0)
        r = self.residuals(x + np.diag(sign * h))
        if self._last is not None and self._last[0] == x.tobytes():
            r0 = self._last[1]
        else:
            r0 = self.residual(x)
        return ((r - r0) / (sign * h)[:, None]).T
