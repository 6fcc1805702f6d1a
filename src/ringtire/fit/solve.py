"""Fit a tire's parameters to measured data: multi-start trust-region least squares (docs/model.md §21).

:func:`fit` screens the base case and a sample of starting points (a Latin hypercube, one batched
evaluation), runs ``scipy.optimize.least_squares`` (trust-region reflective, within the bounds, in the
parameters' scaled coordinates) from the lowest-cost ones, keeps the lowest cost, and takes the uncertainty
from a central-difference Jacobian at the optimum (:mod:`ringtire.fit.uncertainty`).

Far from a minimum the iterations use Broyden Jacobians (:class:`_Secant`: one evaluation an iteration
instead of p + 1), near one finite differences. Two rules end a local fit before scipy's own tolerances do:

* **converged** (read at each finite-difference Jacobian): every parameter is determined and the
  Gauss–Newton step −J⁺r, which stays within the bounds, is at most :data:`CONVERGED_STEP` of its standard
  error: what is left to move is negligible against what the data fix;
* **reached the best fit** (the later starts only, read at each residual evaluation): the point lies in
  the best converged fit's 95 % likelihood-ratio confidence region and the best fit's linear model puts
  the minimum within :data:`AGREE_ERRORS` standard errors of it: the start is in the best fit's basin and
  would end there. It counts as agreeing, and its :class:`~ringtire.fit.result.Start` says so.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..io.units import show_value
from ..study.evaluate import FAILURES
from .data import CLEAT_OPTIONS, DataSet, data_set
from .model import check_data_fits, make_parameter
from .problem import Problem
from .result import Estimate, FitResult, Start, misfits
from .uncertainty import LEVEL, uncertainty

__all__ = [
    "fit", "latin_hypercube", "DEFAULT_STARTS", "SCREEN_PER_START", "SCREEN_DECADES", "AGREE_RTOL", "MAX_EVALUATIONS", "TOL",
    "CONVERGED_STEP", "ROUNDOFF", "BASIN_ERRORS", "AGREE_ERRORS", "SECANT_MISS", "SECANT_UPDATES",
]  # fmt: skip

#: Local fits of a multi-start without ``starts``: from the lowest-cost of the base case and the screened points.
DEFAULT_STARTS = 3
#: Screened starting points per local fit (besides the base case).
SCREEN_PER_START = 2
#: Half-width of the screened box of a log parameter, in decades (clipped to the bounds): the starts sample
#: a factor 10 either way of the base value.
SCREEN_DECADES = 1.0
#: Relative cost within which a local fit ends "at the best minimum" (the starts agree).
AGREE_RTOL = 1e-3
#: Residual evaluations of one local fit without ``max_evaluations`` (a Jacobian is one more batched call).
MAX_EVALUATIONS = 100
#: ftol, xtol and gtol of least_squares: noise-free synthetic data are met to ~1e-8 relative.
TOL = 1e-10
#: Gauss–Newton step, in standard errors of each parameter, below which a local fit has converged: the
#: estimates then lie within 5 % of their standard errors of the stationary point (to first order), a shift
#: that moves a 95 % interval's coverage by < 0.1 %; 0.01 cost one more Jacobian a fit (4-parameter example).
CONVERGED_STEP = 0.05
#: Gauss–Newton step, in standard errors of each parameter, within which x is near a minimum: the
#: iterations use finite-difference Jacobians there (a secant one would bias the stationary point).
BASIN_ERRORS = 1.0
#: RMS scaled residual below which data are met to the model's own round-off (its contact solutions to a
#: relative 1e-10, noise-free synthetic data): the Gauss–Newton step and σ are round-off there, and
#: least_squares' own tolerances end the fit instead of :data:`CONVERGED_STEP`.
ROUNDOFF = 1e-8
#: Distance from the best fit, in its standard errors, of the minimum the best fit's linear model predicts
#: from a later start's residuals, for it to have reached the best fit. The contact's grid makes the cost
#: slightly bumpy: the four-parameter example has local minima 0.1-0.25 standard error apart in the tread
#: modulus, at costs within 1e-5 of each other (one minimum, seen through the discretisation).
AGREE_ERRORS = 0.25
#: A Broyden Jacobian is replaced by finite differences where it predicted the residuals' change along the
#: accepted step with an error larger than this multiple of the change.
SECANT_MISS = 2.0
#: ... and after this many Broyden Jacobians in a row per parameter.
SECANT_UPDATES = 2


@dataclass(frozen=True)
class _Run:
    """A local fit: where it ended, its residuals and forward Jacobian there, whether it converged, and the
    cost of the best fit it reached (None: it ran to its own end)."""

    x: np.ndarray
    residuals: np.ndarray
    jac: np.ndarray | None
    converged: bool
    message: str
    reached: float | None = None

    @property
    def cost(self) -> float:
        return float(0.5 * self.residuals @ self.residuals)


@dataclass(frozen=True)
class _Best:
    """The best converged fit so far: x, its standard errors (scaled coordinates; None: a parameter is
    undetermined, and no start stops on reaching it), its residuals and the pseudo-inverse J⁺ of its Jacobian."""

    x: np.ndarray
    errors: np.ndarray | None
    residuals: np.ndarray
    pinv: np.ndarray

    @property
    def cost(self) -> float:
        return float(0.5 * self.residuals @ self.residuals)

    def reached(self, x: np.ndarray, r: np.ndarray) -> bool:
        """Whether x (residuals r) lies in the best fit's 95 % likelihood-ratio confidence region,
        (|r|² − |r̂|²)/σ² <= χ²_p(0.95) with σ² = |r̂|²/(m − p), and the best fit's linear model puts the
        minimum (x − J⁺r, its Gauss–Newton step from x) within :data:`AGREE_ERRORS` standard errors of it."""
        from scipy.special import chdtri

        if self.errors is None:
            return False
        m, p = self.pinv.shape[1], self.pinv.shape[0]
        rr = float(self.residuals @ self.residuals)
        if not float(r @ r) - rr <= chdtri(p, 1 - LEVEL) * rr / (m - p):
            return False
        return bool(np.all(np.abs(x - self.pinv @ r - self.x) <= AGREE_ERRORS * self.errors))


class _Stop(Exception):
    """Ends a local fit from inside least_squares, carrying the run."""

    def __init__(self, run: _Run) -> None:
        super().__init__(run.message)
        self.run = run


def _data(items: Sequence[Any]) -> list[DataSet]:
    out = []
    for i, item in enumerate(items):
        if isinstance(item, DataSet):
            out.append(item)
            continue
        if not isinstance(item, Mapping) or "kind" not in item:
            raise ParameterError(f"data[{i}] = {show_value(item)}: expected a DataSet or a mapping with a kind")
        roll = CLEAT_OPTIONS if item["kind"] == "cleat" else ()
        extra = {k: v for k, v in item.items() if k not in ("kind", "weight", "label", "kinds", *roll)}
        options = {k: item[k] for k in roll if k in item}
        out.append(data_set(item["kind"], extra, weight=item.get("weight", 1.0), label=item.get("label", ""),
                            kinds=item.get("kinds", ()), options=options, where=f"data[{i}]"))  # fmt: skip
    return out


def latin_hypercube(count: int, dims: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` points of a Latin hypercube in the unit cube [0, 1)^dims: one in each of ``count`` equal
    slices of every coordinate, at a random place in it."""
    slices = np.stack([rng.permutation(count) for _ in range(dims)], axis=1)
    return (slices + rng.random((count, dims))) / count


def _screen(problem: Problem, starts: int, seed: int) -> list[np.ndarray]:
    """The base case (x = 0) alone for one start; else the ``starts`` lowest-cost of the base case and
    :data:`SCREEN_PER_START` · ``starts`` Latin hypercube points of the screened box, lowest cost first."""
    first = np.zeros(len(problem.parameters))
    if starts <= 1:
        return [first]
    lo, hi = [], []
    for p in problem.parameters:
        a, b = p.x_bounds
        half = SCREEN_DECADES * math.log(10) if p.log else 0.5
        lo.append(max(a, -half))
        hi.append(min(b, half))
    u = latin_hypercube(SCREEN_PER_START * starts, len(lo), np.random.default_rng(seed))
    xs = np.concatenate([first[None], np.array(lo) + u * (np.array(hi) - np.array(lo))])  # the base lies in the box
    cost = 0.5 * np.sum(problem.residuals(xs) ** 2, axis=1)
    return [xs[i] for i in np.argsort(cost, kind="stable")[:starts]]


def _errors(jac: np.ndarray, r: np.ndarray, problem: Problem) -> np.ndarray | None:
    """Standard errors of the scaled coordinates at (J, r); None where a parameter is undetermined."""
    errors = uncertainty(jac, r, problem.parameters).x_error
    return None if any(e is None for e in errors) else np.array(errors, dtype=float)


def _check_converged(problem: Problem, x: np.ndarray, jac: np.ndarray, bounds: tuple[Any, Any]) -> None:
    """Raise :class:`_Stop` where the Gauss–Newton step at x is below :data:`CONVERGED_STEP` standard errors."""
    r = problem.residual(x)  # kept: the point least_squares has just evaluated
    errors = _errors(jac, r, problem)
    if errors is None or np.sqrt(np.mean(r**2)) < ROUNDOFF:
        return
    step = np.linalg.lstsq(jac, -r, rcond=None)[0]
    inside = np.all(bounds[0] <= x + step) and np.all(x + step <= bounds[1])
    if inside and np.all(np.abs(step) <= CONVERGED_STEP * errors):
        text = f"the Gauss–Newton step is below {CONVERGED_STEP:g} of every standard error"
        raise _Stop(_Run(x=x.copy(), residuals=r, jac=jac, converged=True, message=text))


def _in_basin(problem: Problem, x: np.ndarray, jac: np.ndarray) -> bool:
    """Whether (by ``jac``) every parameter is determined and the Gauss–Newton step is within
    :data:`BASIN_ERRORS` standard errors: x is near a minimum."""
    r = problem.residual(x)
    errors = _errors(jac, r, problem)
    return errors is not None and bool(np.all(np.abs(np.linalg.lstsq(jac, -r, rcond=None)[0]) <= BASIN_ERRORS * errors))


class _Secant:
    """Broyden's rank-one updates of the last Jacobian along every step tried from its point (the residuals
    least_squares evaluates anyway): a Jacobian for one residual evaluation instead of p + 1."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.x: np.ndarray | None = None
        self.r = self.jac = np.zeros(0)
        self.tried: list[tuple[np.ndarray, np.ndarray]] = []
        self.updates = 0  # Broyden Jacobians since the last finite differences

    def residual(self, x: np.ndarray) -> np.ndarray:
        r = self.problem.residual(x)
        self.tried.append((np.array(x), r))
        return r

    def update(self, x: np.ndarray) -> np.ndarray | None:
        """The updated Jacobian for the accepted point x; None without one, or where the secant of the step to
        x misses the residuals' change by more than the change itself (then finite differences again)."""
        if self.x is None:
            return None
        if self.updates >= SECANT_UPDATES * len(x):
            return None
        jac = self.jac.copy()
        for xt, rt in self.tried:
            s, y = xt - self.x, rt - self.r
            if not s.any():
                continue
            miss = y - jac @ s
            if np.array_equal(xt, x) and np.linalg.norm(miss) > SECANT_MISS * np.linalg.norm(y):
                return None
            jac += np.outer(miss, s) / (s @ s)
        return jac

    def keep(self, x: np.ndarray, jac: np.ndarray, exact: bool) -> None:
        self.x, self.r, self.jac, self.tried = x.copy(), self.problem.residual(x), jac, []
        self.updates = 0 if exact else self.updates + 1


def _local(problem: Problem, x0: np.ndarray, max_evaluations: int, best: _Best | None, secant: bool = True) -> _Run:
    """A local fit from x0. A later start (``best`` with standard errors) uses Broyden Jacobians (:class:`_Secant`)
    while it is outside the best fit's basin, finite differences inside it, and ends with finite differences."""
    from scipy.optimize import least_squares

    lo, hi = np.array([p.x_bounds for p in problem.parameters]).T
    x0 = np.clip(x0, lo + 1e-12 * (hi - lo), hi - 1e-12 * (hi - lo))
    broyden = _Secant(problem) if secant else None
    last: dict[str, Any] = {}

    def residual(x: np.ndarray) -> np.ndarray:
        r = problem.residual(x) if broyden is None else broyden.residual(x)
        if best is not None and best.reached(x, r):
            text = (f"reached the best fit: in its {LEVEL:.0%} confidence region, where its linear model puts the "
                    f"minimum within {AGREE_ERRORS:g} standard error of it")  # fmt: skip
            raise _Stop(_Run(x=np.array(x), residuals=r, jac=None, converged=True, message=text, reached=best.cost))
        return r

    def jacobian(x: np.ndarray) -> np.ndarray:
        jac = None if broyden is None else broyden.update(x)
        if jac is not None and _in_basin(problem, x, jac):
            jac = None  # near a minimum: finite differences from here on
        exact = jac is None
        jac = problem.jacobian(x) if jac is None else jac
        if broyden is not None:
            broyden.keep(x, jac, exact)
        last.update(x=x.copy(), jac=jac, exact=exact)
        if exact:
            _check_converged(problem, x, jac, (lo, hi))
        return jac

    try:
        res = least_squares(residual, x0, jac=jacobian, bounds=(lo, hi), method="trf", x_scale=1.0, ftol=TOL,
                            xtol=TOL, gtol=TOL, max_nfev=max_evaluations)  # fmt: skip
    except _Stop as stop:
        return stop.run
    if broyden is not None and not (last["exact"] and np.array_equal(last["x"], res.x)):
        return _local(problem, res.x, max(max_evaluations - res.nfev, 1), best, secant=False)  # end with differences
    # least_squares ends with the Jacobian of its last accepted point, x
    jac = last["jac"] if np.array_equal(last["x"], res.x) else problem.jacobian(res.x)
    return _Run(x=res.x, residuals=problem.residual(res.x), jac=jac, converged=bool(res.status > 0),
                message=str(res.message))  # fmt: skip


def _multi_start(problem: Problem, starts: int, max_evaluations: int, seed: int) -> tuple[_Run, list[tuple]]:
    """The best local fit and every (start, run): the later starts stop where they reach the best so far."""
    runs = []
    best: _Best | None = None
    for x0 in _screen(problem, starts, seed):
        run = _local(problem, x0, max_evaluations, best)
        runs.append((x0, run))
        if run.converged and run.reached is None and (best is None or run.cost < best.cost):
            errors = _errors(run.jac, run.residuals, problem)
            best = _Best(x=run.x, errors=errors, residuals=run.residuals, pinv=np.linalg.pinv(run.jac))
    full = [run for _, run in runs if run.reached is None]  # the first start always runs to its end
    return min([r for r in full if r.converged] or full, key=lambda r: r.cost), runs


def fit(
    case: Any,
    parameters: Sequence[str],
    data: Sequence[Any],
    *,
    bounds: Mapping[str, Sequence[float]] | None = None,
    starts: int = DEFAULT_STARTS,
    max_evaluations: int = MAX_EVALUATIONS,
    seed: int = 0,
    where: str = "fit",
) -> FitResult:
    """Fit the ``parameters`` (dotted case keys) of ``case`` (a Case or a case file) to ``data``.

    ``data``: :class:`~ringtire.fit.DataSet` objects or mappings such as ``{"kind": "stiffness",
    "deflection": [...], "force": [...], "weight": 1}`` (SI arrays). ``bounds``: key → (lower, upper) [SI];
    the others default from each parameter's rule. ``starts`` local fits (1: from the base case only),
    ``max_evaluations`` residual evaluations each, ``seed`` of the screening sample.

    Raises
    ------
    ParameterError
        A parameter that does not exist or cannot vary, bad bounds, data the case cannot predict, fewer
        data points than parameters + 1, ``starts`` or ``max_evaluations`` not an integer >= 1.
    """
    if isinstance(case, (str, Path)):
        from ..io.config import read_case

        case = read_case(case)
    for name, value in (("starts", starts), ("max_evaluations", max_evaluations)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ParameterError(f"{where}: {name} = {show_value(value)}: must be an integer >= 1")
    if isinstance(parameters, str) or not parameters:
        raise ParameterError(f"{where}: parameters = {show_value(parameters)}: expected a list of dotted case keys")
    if len(set(parameters)) != len(parameters):
        raise ParameterError(f"{where}: parameters = {show_value(list(parameters))}: a key appears twice")
    bounds = dict(bounds or {})
    unknown = [k for k in bounds if k not in parameters]
    if unknown:
        raise ParameterError(f"{where}: bounds for {show_value(unknown[0])}, which is not among the parameters")
    params = [make_parameter(case, k, bounds.get(k), where=f"{where}: parameter") for k in parameters]
    sets = _data(data)
    check_data_fits(case, sets, params, where=where)
    problem = Problem(case=case, parameters=params, data=sets)
    try:  # the base case's own error, not a failed evaluation among many
        problem.evaluate_base()
    except FAILURES as err:
        raise ParameterError(f"{where}: the model fails at the base case: {' '.join(str(err).split())}") from None
    best, runs = _multi_start(problem, starts, max_evaluations, seed)
    x, r = best.x, best.residuals
    jac = problem.central_jacobian(x, best.jac)
    u = uncertainty(jac, r, params)
    values = problem.values(x)
    estimates = []
    for j, p in enumerate(params):
        err = u.x_error[j]
        if err is None:
            estimates.append(Estimate(parameter=p, value=float(values[j]), standard_error=None, lower=None, upper=None))
            continue
        lo, hi = p.to_value(x[j] - u.t * err), p.to_value(x[j] + u.t * err)
        se = values[j] * err if p.log else p.width * err
        estimates.append(Estimate(parameter=p, value=float(values[j]), standard_error=float(se), lower=float(lo),
                                  upper=float(hi)))  # fmt: skip
    predictions = tuple(p[0] for p in problem.predictions(x[None]))
    cost = best.cost
    ends = [run.cost if run.reached is None else run.reached for _, run in runs]  # a reached start: the best's cost
    agree = all(run.converged for _, run in runs) and all(c <= cost * (1 + AGREE_RTOL) + 1e-30 for c in ends)
    starts_out = tuple(
        Start(start=tuple(map(float, problem.values(x0))), end=tuple(map(float, problem.values(run.x))),
              cost=run.cost, converged=run.converged, reached_best=run.reached is not None)
        for x0, run in runs
    )  # fmt: skip
    return FitResult(
        estimates=tuple(estimates), uncertainty=u, data=tuple(sets), predictions=predictions,
        misfits=misfits(sets, predictions), case=problem.case_at(x), cost=cost,
        gradient_norm=float(np.max(np.abs(jac.T @ r))), converged=best.converged, message=best.message,
        evaluations=problem.evaluations, seconds=problem.seconds,
        seconds_per_evaluation=problem.seconds / max(problem.evaluations, 1), starts=starts_out, starts_agree=agree,
    )  # fmt: skip
