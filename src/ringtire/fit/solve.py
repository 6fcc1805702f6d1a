"""Fit a tire's parameters to measured data: multi-start trust-region least squares (docs/model.md §21).

:func:`fit` screens a sample of starting points (a Latin hypercube, one batched evaluation), runs
``scipy.optimize.least_squares`` (trust-region reflective, within the bounds, in the parameters' scaled
coordinates) from the base case and from the best screened points, keeps the lowest cost, and computes
the uncertainty from a central-difference Jacobian at the optimum (:mod:`ringtire.fit.uncertainty`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..io.units import show_value
from ..study.evaluate import FAILURES
from .data import CLEAT_OPTIONS, DataSet, data_set
from .model import check_data_fits, make_parameter, predict
from .problem import Problem
from .result import Estimate, FitResult, Start, misfits
from .uncertainty import uncertainty

__all__ = ["fit", "DEFAULT_STARTS", "SCREEN_PER_START", "SCREEN_DECADES", "AGREE_RTOL", "MAX_EVALUATIONS", "TOL"]

#: Local fits of a multi-start without ``starts``: from the base case and from the two best screened points.
DEFAULT_STARTS = 3
#: Screened starting points per local fit.
SCREEN_PER_START = 8
#: Half-width of the screened box of a log parameter, in decades (clipped to the bounds): the starts sample
#: a factor 10 either way of the base value.
SCREEN_DECADES = 1.0
#: Relative cost within which a local fit ends "at the best minimum" (the starts agree).
AGREE_RTOL = 1e-3
#: Residual evaluations of one local fit without ``max_evaluations`` (a Jacobian is one more batched call).
MAX_EVALUATIONS = 100
#: ftol, xtol and gtol of least_squares: noise-free synthetic data are met to ~1e-8 relative.
TOL = 1e-10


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


def _screen(problem: Problem, starts: int, seed: int) -> list[np.ndarray]:
    """x = 0 (the base case) and the ``starts − 1`` lowest-cost points of a Latin hypercube sample of the box."""
    first = np.zeros(len(problem.parameters))
    if starts <= 1:
        return [first]
    from scipy.stats import qmc

    lo, hi = [], []
    for p in problem.parameters:
        a, b = p.x_bounds
        half = SCREEN_DECADES * math.log(10) if p.log else 0.5
        lo.append(max(a, -half))
        hi.append(min(b, half))
    count = SCREEN_PER_START * starts
    u = qmc.LatinHypercube(d=len(lo), rng=np.random.default_rng(seed)).random(count)
    xs = qmc.scale(u, lo, hi)  # lo < 0 < hi or lo = 0 < hi: the base value lies within its bounds
    cost = 0.5 * np.sum(problem.residuals(xs) ** 2, axis=1)
    best = np.argsort(cost)[: starts - 1]
    return [first, *[xs[i] for i in best]]


def _local(problem: Problem, x0: np.ndarray, max_evaluations: int) -> Any:
    from scipy.optimize import least_squares

    lo, hi = np.array([p.x_bounds for p in problem.parameters]).T
    x0 = np.clip(x0, lo + 1e-12 * (hi - lo), hi - 1e-12 * (hi - lo))
    return least_squares(problem.residual, x0, jac=problem.jacobian, bounds=(lo, hi), method="trf", x_scale=1.0,
                         ftol=TOL, xtol=TOL, gtol=TOL, max_nfev=max_evaluations)  # fmt: skip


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
        predict([case], sets)
    except FAILURES as err:
        raise ParameterError(f"{where}: the model fails at the base case: {' '.join(str(err).split())}") from None
    runs = [(x0, _local(problem, x0, max_evaluations)) for x0 in _screen(problem, starts, seed)]
    best = min(runs, key=lambda r: r[1].cost)[1]
    x = best.x
    jac = problem.jacobian(x, central=True)
    r = problem.residual(x)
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
    cost = float(0.5 * r @ r)
    ok = [run for _, run in runs if run.status > 0]
    agree = all(run.cost <= cost * (1 + AGREE_RTOL) + 1e-30 for run in ok) and len(ok) == len(runs)
    starts_out = tuple(
        Start(start=tuple(map(float, problem.values(x0))), end=tuple(map(float, problem.values(run.x))),
              cost=float(run.cost), converged=bool(run.status > 0))
        for x0, run in runs
    )  # fmt: skip
    return FitResult(
        estimates=tuple(estimates), uncertainty=u, data=tuple(sets), predictions=predictions,
        misfits=misfits(sets, predictions), case=problem.case_at(x), cost=cost,
        gradient_norm=float(np.max(np.abs(jac.T @ r))), converged=bool(best.status > 0), message=str(best.message),
        evaluations=problem.evaluations, seconds=problem.seconds,
        seconds_per_evaluation=problem.seconds / max(problem.evaluations, 1), starts=starts_out, starts_agree=agree,
    )  # fmt: skip
