"""The deflection that carries a vertical load: one root search for every load-controlled contact.

The road force F_z(δ) of a contact grows with the deflection δ from the first touch δ_0, about as a power
of the indentation x = δ − δ_0 (Hertz-like, F ∝ x^p with p between 1 and 2 for a ring on a foundation with
a tread). :func:`deflection_for_load` takes steps in that power law, kept inside the bracket the evaluations
build (bisection where a step leaves it), until |F_z − W| <= ``rtol`` W: a few contact solves, where a
bracketing search to a tight tolerance on δ needs tens (the set changes make F_z only piecewise smooth).
Where the solve also gives the slope dF_z/dδ of its solution (a contact on its sets: linear in δ there), the
exponent is the local one, p = x F'/F, and near the load the step is Newton's, exact while the sets hold;
otherwise p comes from the secant of the last two points. A caller that can update the contact sets and δ
together (:func:`ringtire.contact.carry.predict_deflection`) predicts the first deflection (``predict``): the first
solve then mostly carries the load, where the steps from a small indentation took three. It is generic in the
force: :func:`~ringtire.contact.solve_contact` with ``load=``, the design studies and the rig tests through it,
and the rolling resistance (whose rotation follows δ) all call it.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

from ..exceptions import ConvergenceError, NoContactError, ParameterError

__all__ = ["deflection_for_load", "LOAD_RTOL", "MAX_LOAD_SOLVES", "FIRST_INDENTATION"]

#: Relative tolerance on the carried load, |F_z − W| <= LOAD_RTOL · W (the round-off of F_z is ~1e-13 of it).
LOAD_RTOL = 1e-10
#: Contact solves of one search at most.
MAX_LOAD_SOLVES = 60
#: The first indentation tried without a guess, relative to the tread radius R_t.
FIRST_INDENTATION = 0.02
#: Exponent of the power law assumed while only one point is known (between a line load's 1 and 2).
FIRST_EXPONENT = 1.5
#: Relative load error below which a step with the solution's slope is Newton's (the sets' linear piece) rather
#: than the power law's: F_z is linear in δ while the sets hold, so the step lands on the load unless they change.
NEWTON_RANGE = 0.1


def deflection_for_load(
    solve: Callable[[float], Any],
    load: float,
    *,
    touch: float,
    limit: float,
    scale: float,
    guess: float | None = None,
    rtol: float = LOAD_RTOL,
    slope: Callable[[Any], float | None] | None = None,
    predict: Callable[[float], float | None] | None = None,
) -> Any:
    """The result of ``solve(δ)`` whose ``force[1]`` (F_z [N]) carries ``load`` [N].

    ``touch`` is the deflection of the first contact [m] (F_z = 0 there), ``limit`` the largest allowed
    (bottoming on the rim) [m], ``scale`` the tread radius [m] for the first step, ``guess`` a first
    deflection (e.g. a neighbouring load's), ``slope`` gives dF_z/dδ [N/m] of a solution (or None).
    ``predict(δ)`` turns the first deflection into a better one, or None to keep it: the contact's sets and δ
    updated together (:func:`ringtire.contact.carry.predict_deflection`), after which the first solve mostly
    carries the load. Only the solution's warnings are issued: a trial far beyond the root may leave the
    small-displacement range where the solution does not.

    Raises
    ------
    ParameterError
        The load is not a finite number > 0, or is not carried before ``limit``.
    ConvergenceError
        No deflection within MAX_LOAD_SOLVES solves (with the load errors as the history).
    """
    if not (isinstance(load, (int, float)) and math.isfinite(load) and load > 0):
        raise ParameterError(f"load = {load!r} N: must be a finite vertical load > 0")
    lo, hi = 0.0, limit - touch  # indentations with F_z(lo) < W (none at 0), F_z(hi) > W if reached
    points: list[tuple[float, float, float | None]] = []  # (x, F_z, dF_z/dδ or None)
    x = guess - touch if guess is not None and touch < guess < limit else FIRST_INDENTATION * scale
    x = min(x, 0.5 * hi)
    predicted = None if predict is None else predict(touch + x)
    if predicted is not None and touch < predicted < limit:
        x = predicted - touch
    for _ in range(MAX_LOAD_SOLVES):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                res = solve(touch + x)
                fz = float(res.force[1])
            except NoContactError:  # the ring moves away from the road at this deflection: no force
                res, fz = None, 0.0
        if abs(fz - load) <= rtol * load:
            for w in caught:
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
            return res
        if fz < load:
            lo = x
        else:
            hi = x
        points.append((x, fz, None if res is None or slope is None else slope(res)))
        x = _next_indentation(points, load, lo, hi, limit - touch)
        if x is None:
            raise ParameterError(
                f"load = {load:g} N cannot be carried before the tire bottoms on the rim (deflection limit "
                f"{limit:g} m; {points[-1][1]:.6g} N at {touch + points[-1][0]:.6g} m)"
            )
    raise ConvergenceError(
        f"load search: no deflection carries {load:g} N within {rtol:g} after {MAX_LOAD_SOLVES} contact solves "
        f"(deflection bracket {touch + lo:.9g} .. {touch + hi:.9g} m)",
        [f - load for _, f, _ in points],
    )


def _next_indentation(
    points: list[tuple[float, float, float | None]], load: float, lo: float, hi: float, most: float
) -> float | None:
    """The next indentation from the last point: Newton's step near the load when its slope is known, else the
    power-law step (the exponent local from the slope, from the secant of the last two points, or
    :data:`FIRST_EXPONENT`); bisection where it leaves the bracket (lo, hi); None when the bracket has closed
    at the limit without the load."""
    x1, f1, k1 = points[-1]
    p = FIRST_EXPONENT
    if k1 is not None and k1 > 0 and f1 > 0:
        p = min(max(x1 * k1 / f1, 0.25), 8.0)
    elif len(points) >= 2:
        x0, f0, _ = points[-2]
        if f0 > 0 and f1 > 0 and f0 != f1 and x0 != x1:
            p = min(max(math.log(f1 / f0) / math.log(x1 / x0), 0.25), 8.0)
    if k1 is not None and k1 > 0 and abs(load - f1) <= NEWTON_RANGE * f1:
        step = x1 + (load - f1) / k1
    else:
        step = x1 * (load / f1) ** (1 / p) if f1 > 0 else 2 * x1  # no force yet: go deeper
    if lo < step < hi:
        return step
    if hi >= most and lo >= most * (1 - 1e-6):
        return None
    return 0.5 * (lo + hi) if hi < most else min(2 * max(lo, x1), 0.5 * (lo + most))
