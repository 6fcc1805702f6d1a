"""A load search's first deflection: the contact sets and the deflection that carries the load, iterated together.

On fixed contact and collapsed sets the contact is linear in the axle deflection δ, which enters through the
road's gap g0(δ) alone (affine on a flat road): each update of the sets can also solve for the δ whose F_z is
the load, with one more solve on the sets' cached factorisation (the rates of the contact driver's warm start).
Updating the sets and δ together reaches the load's sets and deflection in about the updates one contact solve
at a fixed deflection takes: the demo tire rolling at 60 km/h under 2000 N in 4 from 0.02 R_t, where the search
of contact solves took three of 5, 3 and 1 updates. A rolling ring's rotation follows δ (Ω = V/(R_t − δ)): its
operator is rebuilt when R_t − δ has moved by more than :data:`RADIUS_RTOL`, so the prediction's load error from
the rotation is far below a load search's tolerance. A rotation that does not follow δ (none, or a contact's
own) keeps the operator: on a flat road the prediction is then exact on its sets, the contact solve at it
carries the load to round-off (~1e-13), within :data:`ringtire.contact.load.LOAD_RTOL`.

It is a prediction, the first step of every load search (``predict`` of
:func:`~ringtire.contact.load.deflection_for_load`: :func:`~ringtire.contact.solve_contact` with ``load=``, and so
the design studies and the rig tests, and the rolling resistance): the search solves the contact there, from
the predicted sets, and takes its own steps from it; None where the prediction fails (its sets do not hold the
ring, a deflection out of range, no convergence), and the search starts as it would without it.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..engine.contact import ContactProblem, solve_sets
from ..engine.operator import static_operator
from ..engine.threads import single_threaded
from ..exceptions import RingtireError
from ..model import harmonics as fourier
from ..params import Tire
from ..roads.geometry import is_plane, road_distance
from ..solvers.options import harmonics_grid_size

__all__ = [
    "predict_deflection",
    "gap_rate",
    "sets_rate",
    "grid_distance",
    "touch_gap",
    "PREDICTION_UPDATES",
    "RADIUS_RTOL",
    "SLOPE_STEP",
]

#: Set updates of a prediction at most (the demo tire's take 4 from a cold start, 1-2 from a neighbour's sets).
PREDICTION_UPDATES = 12
#: Relative change of the rolling radius R_t − δ after which the prediction rebuilds the rotating operator: the
#: load at fixed δ changes by ~1.3e-4 per unit of relative change of Ω at 60 km/h (the demo tire, ∝ V²), so
#: the prediction's own is ~1e-7 at 60 and ~1e-6 at 200 km/h, against a load tolerance of 1e-5.
RADIUS_RTOL = 1e-3
#: Relative step of δ below which δ has settled and the rotating operator follows it (where R_t − δ has moved).
SETTLED = 0.1
#: Step of the road height, relative to it, by which the road's gap is differentiated in δ off the road plane
#: (:func:`gap_rate`; the plane's rate is exact).
SLOPE_STEP = 1e-7


@single_threaded
def predict_deflection(
    tire: Tire, road: Any, load: float, *, rotation_at: Callable[[float], Any], harmonics: int, grid_points: int | None,
    start: float, limit: float, warm: dict[str, Any], touch: float = 0.0, w_lin: NDArray[np.float64] | None = None,
) -> float | None:  # fmt: skip
    """The deflection δ [m] at which the contact carries ``load`` [N] on the sets it then has, from ``start`` [m]
    (and ``warm``'s contact and collapsed sets where it has them, a sweep's), with the ring rotating at
    ``rotation_at(δ)`` (a Rotation or None); None where the prediction fails. On success the sets are left in
    ``warm`` for the contact solve at δ to start from; δ must lie between ``touch`` (the first contact's
    deflection) and ``limit`` (the largest allowed) [m]. ``w_lin`` is the ring's radial displacement under
    further loads on the grid (zero without). Bad options and tires give None: the contact solves that follow
    refuse them with their own messages."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the solves at the prediction issue what is to be said
        try:
            m = harmonics_grid_size(harmonics, grid_points)
            w0 = np.zeros(m) if w_lin is None else w_lin
            found = _iterate(tire, road, float(load), rotation_at, harmonics, m, (start, touch, limit), warm, w0)
        except (RingtireError, np.linalg.LinAlgError):
            return None
    if found is None:
        return None
    delta, chi, act = found
    warm.update(chi=chi, act=act, rate=None)
    return delta


def _iterate(
    tire: Tire, road: Any, load: float, rotation_at: Callable[[float], Any], harmonics: int, m: int,
    bounds: tuple[float, float, float], warm: dict[str, Any], w_lin: NDArray[np.float64],
) -> tuple[float, NDArray[np.bool_], NDArray[np.bool_]] | None:  # fmt: skip
    """The joint iteration of :func:`predict_deflection` from ``bounds`` = (start, touch, limit): (δ, collapsed set,
    contact set) or None."""
    from ..engine.setsolve import next_sets  # compiled; importing numba is kept out of `import ringtire`

    theta = fourier.grid(m)
    r_t, k_t, unilateral = tire.outer_radius, tire.tread_stiffness, tire.foundation.unilateral
    w_lin = np.ascontiguousarray(w_lin, dtype=float)
    delta, touch, limit = map(float, bounds)
    radius, rotation = r_t - delta, rotation_at(delta)  # the operator's rotation and the rolling radius it is at
    op = static_operator(tire, harmonics, m, rotation)
    distance = _distance_of(road, theta)
    rho = distance(r_t - delta)
    pb = ContactProblem(op=op, k_t=k_t, w_lin=w_lin, g0=rho - r_t, beta=op.alpha * op.u0, unilateral=unilateral)
    chi, act = warm.get("chi"), warm.get("act")
    everywhere = np.ones(m, dtype=bool)  # the contact set's window: the whole grid (where the gap is finite)
    if chi is None or chi.size != m or act is None or act.size != m:
        chi, act = (pb.op.reduced(w_lin) if unilateral else np.zeros(m, bool)), pb.g0 < 0
    cos, weight = fourier.grid_trig(m)[1], 2 * np.pi / m
    side, u0, k_t, unilateral = float(op.law.side), float(op.u0), float(k_t), bool(unilateral)
    for _ in range(PREDICTION_UPDATES):
        idx = act.nonzero()[0]
        if not idx.size:
            return None
        f, p, df, dp = solve_sets(pb, chi, idx, gap_rate(road, theta[idx], r_t - delta, rho[idx]))
        cos_idx = cos[idx]  # (one gather for both forces, as _vertical_force reads them)
        slope = float(weight * (dp[idx] @ cos_idx))
        if not slope > 0:
            return None
        step = (load - float(weight * (p[idx] @ cos_idx))) / slope
        delta += step
        if not (touch < delta < limit):
            return None
        rho = distance(r_t - delta)
        g0 = np.ascontiguousarray(rho - r_t, dtype=float)
        # The sets of f + step ∂f/∂δ, P + step ∂P/∂δ (exact on the sets at the new δ): their w and gap, compiled.
        new_chi, new_act, switched, _, _ = next_sets(
            f, df, p, dp, step, w_lin, op.transfer, m, side, u0, unilateral, chi, act, g0, everywhere, k_t
        )
        held = switched == 0
        # The rotation follows δ once δ settles: while it moves by more, the sets are far from the load's. A
        # rotation that does not follow δ (none, or a contact's own) leaves the operator as it is.
        moved = abs(r_t - delta - radius) > RADIUS_RTOL * radius and (held or abs(step) < SETTLED * (delta - touch))
        turned = rotation_at(delta) if moved else rotation
        turn = turned != rotation
        if held and not turn:
            return delta, chi, act
        chi, act = new_chi, new_act
        if turn:
            radius, rotation = r_t - delta, turned
            op = static_operator(tire, harmonics, m, rotation)
            side, u0 = float(op.law.side), float(op.u0)
        pb = ContactProblem(op=op, k_t=k_t, w_lin=w_lin, g0=g0, beta=op.alpha * op.u0, unilateral=unilateral)
    return None


def sets_rate(
    pb: ContactProblem, chi: NDArray[np.bool_], idx: NDArray[np.intp], rate: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """(∂f/∂δ, ∂P/∂δ, dF_z/dδ [N/m]) of the contact on fixed sets (collapsed ``chi``, contact points ``idx``) whose
    gap changes by ``rate`` = ∂g0/∂δ on ``idx`` (:func:`gap_rate`): the equations are linear in δ there, so one
    more solve with the sets' cached factorisation (the prediction's steps and a solved contact's rates)."""
    g0 = np.zeros(pb.m)
    g0[idx] = rate
    df, dp = solve_sets(dataclasses.replace(pb, w_lin=np.zeros(pb.m), g0=g0, beta=0.0), chi, idx)
    return df, dp, _vertical_force(dp, idx, pb.m)


def gap_rate(road: Any, theta: NDArray[np.float64], z0: float, rho: NDArray[np.float64]) -> NDArray[np.float64]:
    """∂g0/∂δ = −∂ρ_road/∂z0 at the angles ``theta`` of contact points, where ρ_road is ``rho`` at the road height
    ``z0`` [m]: −1/cos θ on the road plane (ρ = z0 / cos θ, exact), else by a difference of :data:`SLOPE_STEP` · z0
    (the slope of the road's piece)."""
    if is_plane(road):
        return -1 / np.cos(theta)
    h = SLOPE_STEP * z0
    return (road_distance(road, theta, z0 - h) - rho) / h


def _vertical_force(p: NDArray[np.float64], idx: NDArray[np.intp], m: int) -> float:
    """F_z = ∫ P cos θ dθ [N] of a contact force P on its points ``idx`` of the grid of m, as ContactResult.force."""
    return float(2 * np.pi / m * (p[idx] @ fourier.grid_trig(m)[1][idx]))


def touch_gap(road: Any, m: int, r_t: float) -> float:
    """The least gap [m] on the grid of m points between the undeformed tread of radius ``r_t`` and the road at δ = 0,
    min(ρ_road(R_t) − R_t): on the road plane from the grid's least secant (ρ − R_t = R_t sec θ − R_t is monotone in
    sec θ, and so is its rounding: the same value as the minimum over the grid), else over the grid."""
    if is_plane(road):
        return float(r_t * _least_secant(m) - r_t)
    return float(np.min(grid_distance(road, m, r_t) - r_t))


@lru_cache(maxsize=16)
def _least_secant(m: int) -> float:
    return float(_secant(m).min())


def grid_distance(road: Any, m: int, z0: float) -> NDArray[np.float64]:
    """ρ_road on the quadrature grid of m points at the road height ``z0`` [m]: for the road plane in closed form
    (z0 / cos θ from the grid's cached secant, inf where the ray misses it), else :func:`~ringtire.roads.geometry.
    road_distance`."""
    return z0 * _secant(m) if is_plane(road) else road_distance(road, fourier.grid(m), z0)


@lru_cache(maxsize=16)
def _secant(m: int) -> NDArray[np.float64]:
    """1 / cos θ on the grid of m points, inf where cos θ <= 0 (the rays that miss the road plane); read-only."""
    c = np.cos(fourier.grid(m))
    secant = np.where(c > 0, 1 / np.where(c > 0, c, 1.0), np.inf)
    secant.flags.writeable = False
    return secant


def _distance_of(road: Any, theta: NDArray[np.float64]) -> Callable[[float], NDArray[np.float64]]:
    """ρ_road on the grid ``theta`` at a road height z0: for the road plane in closed form (z0 / cos θ, inf where the
    ray misses it: no road call per update), else by the road."""
    if is_plane(road):
        secant = _secant(theta.size)
        return lambda z0: z0 * secant
    return lambda z0: road_distance(road, theta, z0)
