"""Frictionless contact of the laminated ring with a road, Wang (2015) Ch. 4 (docs/model.md §8-§9).

The tread is a massless layer of independent radial springs K_t per radian (:class:`ringtire.params.Tread`).
A contact pressure P(θ) ≥ 0 [N/rad] on the tread surface loads the ring's outer edge radially inward
(F_r = −P) and compresses the tread by P/K_t. Along the radial ray e_r(θ) the gap to the road is

    g(θ) = ρ_road(θ) − R_t − w(θ) + P(θ)/K_t,        P ≥ 0,  g ≥ 0,  P g = 0   (Signorini),

with ρ_road the distance from the hub to the road along the ray (:func:`ringtire.roads.ray_distance`),
R_t the tread radius and w the ring's radial displacement. On the quadrature grid,
w = w_lin + H f − H P, where H is the circulant radial compliance of the ring and f the compensation
force of a unilateral foundation (:mod:`ringtire.engine.foundation`). Two methods:

* ``"lcp"`` (default): a joint primal-dual active set over the contact set I and the collapsed set C.
  On fixed sets the equations are linear: with S = I − K_r H_CC (SPD) the contact pressure solves the SPD
  system (H_II + I/K_t + K_r H_IC S⁻¹ H_CI) P_I = w_lin,I − g0_I + H_IC S⁻¹ (K_r w_lin + K_r u0)_C. The sets
  are updated from the signs of d = w + u0 and of P/K_t − g until they repeat (finite termination).
* ``"feedback"``: the thesis's P-controller, P ← max(0, P − k_p g) (a pressure increment proportional
  to the penetration −g), with the ring's response — and, for a unilateral foundation, its compensation
  iteration — recomputed after each update; k_p = 1/λ_max of the linear contact compliance, halved when
  the penetration grows.

Both solve the same discrete problem. A prescribed vertical load is met by a bracketed root search on
the axle deflection δ, whose first deflection the contact sets predict (:mod:`ringtire.contact.carry`).

Notes
-----
Deviation from thesis: chapter 4's text is lost; the tread and gap model follow docs/model.md §8 (radial
pressure, gap along the undeformed radial ray), and the complementarity solver is ours. The pressure is
radial, so on a cleat its resultant has a horizontal part; for small contact angles radial ≈ road-normal.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine.contact import ContactProblem, contact_state, feedback, lcp, refine
from ..engine.foundation import check_support
from ..engine.operator import static_operator
from ..engine.threads import single_threaded
from ..exceptions import ConvergenceError, ModelValidityWarning, NoContactError, ParameterError
from ..loads import fourier_sum
from ..model import harmonics as fourier
from ..model.ring import UR, compliance
from ..params import Tire
from ..solvers.options import CONTACT_METHODS, ContactOptions, checked, harmonics_grid_size
from ..solvers.results import ContactResult, StaticResult, edge_lever
from ..solvers.static import check_resolvable, check_solution, solved_state, static_result
from .carry import gap_rate, grid_distance, predict_deflection, sets_rate, touch_gap
from .load import deflection_for_load

__all__ = ["ContactResult", "solve_contact", "stiffness_curve", "cleat_pass", "CONTACT_METHODS"]


#: Grid points with a road gap below this fraction of R_t (plus the deepest penetration) form the contact
#: window; the window grows by itself when the contact reaches its edge.
WINDOW_GAP = 0.05
#: Largest negative gap accepted at a converged contact, relative to the deepest initial penetration
#: (round-off of the solves; the active-set solution has g = 0 to ~1e-15 on the contact set).
GAP_TOL = 1e-9
#: Set-dependent factorisations kept per operator (rolling runs and stiffness curves revisit sets).
CONTACT_CACHE_SIZE = 64
#: Window enlargements before giving up.
MAX_WINDOW_GROWTH = 6
#: Largest negative contact force accepted, relative to the peak (round-off of the exact set solves).
PRESSURE_TOL = 1e-9
#: Shortest wavelengths 2π/N of the series a contact patch must span to be resolved (below, the truncated
#: compliance's oscillating kernel makes the discrete contact ill-posed: forces that do not balance).
PATCH_WAVELENGTHS = 2
#: max|u_r| / R beyond which the small-displacement model is far outside its range: it neglects terms of relative
#: order |u|/R, a quarter here (the thesis's own contact examples reach 0.13 at 30 mm on its 0.3 m ring).
SMALL_DISPLACEMENT_LIMIT = 0.25


# ------------------------------------------------------------------------------------------------ driver
def check_tire(tire: Tire) -> None:
    if not isinstance(tire, Tire):
        raise ParameterError(f"tire must be a ringtire.Tire, got {type(tire).__name__}")
    if tire.tread is None:
        raise ParameterError(
            "Tire.tread = None: road contact needs the laminated ring's tread layer (Tread(thickness, modulus))"
        )


def _rim_limit(tire: Tire, rim_radius: float | None) -> float:
    r_rim = 0.0 if rim_radius is None else float(rim_radius)
    if not (0 <= r_rim < tire.ring.inner_radius):
        raise ParameterError(
            f"rim_radius = {rim_radius!r} m: must be >= 0 and < the ring's inner radius {tire.ring.inner_radius:g} m"
        )
    return r_rim


@single_threaded
def solve_contact(
    tire: Tire,
    road: Any = None,
    *,
    deflection: float | None = None,
    load: float | None = None,
    harmonics: int = ContactOptions.harmonics,
    method: str = ContactOptions.method,
    grid_points: int | None = None,
    loads: Sequence[Any] = (),
    foundation_method: str = ContactOptions.foundation_method,
    rim_radius: float | None = None,
    rotation: Any = None,
    rtol: float = ContactOptions.rtol,
    max_iter: int | None = None,
    _warm: dict[str, Any] | None = None,
) -> ContactResult:
    """Contact of the laminated ring with ``road`` at an axle deflection or a vertical load, Ch. 4.

    Parameters
    ----------
    tire
        Ring, foundation (linear or unilateral, with pre-deformation) and tread.
    road
        A road of :mod:`ringtire.roads` (default: flat).
    deflection
        Axle deflection δ [m]: the road's nominal plane is raised to z = −(R_t − δ).
    load
        Vertical load F_z [N] to carry instead: δ is found by a bracketed root search.
    harmonics
        Cut-off harmonic N.
    method
        ``"lcp"`` (joint active set, default) or ``"feedback"`` (the thesis's P-controller).
    grid_points
        Quadrature grid M (default >= 8 (N + 1)); it resolves the contact patch and the collapsed arcs.
    loads
        Further loads on the ring (superposed), e.g. a tangential traction.
    foundation_method
        Unilateral method inside the feedback iteration.
    rim_radius
        Radius of the rim/hub [m]: the deformed ring's inner surface must stay outside it (default 0).
    rotation
        A :class:`~ringtire.model.rotating.Rotation`: steady rolling at Ω on the road (thesis Figs. 21,
        26): the space-fixed frame's (K(Ω) + C_Ω) replaces K; the contact and the collapsed arc stay under
        the axle. Rolling towards +x is Ω < 0.
    rtol, max_iter
        Tolerance of the feedback iteration; iteration limits.

    Raises
    ------
    ParameterError
        No tread, both or neither of deflection/load, a deflection that lifts the tire off the road or
        pushes the ring through the rim, bad options.
    ConvergenceError
        The contact iteration did not converge (with its residual history).
    """
    t_start = time.perf_counter()
    check_tire(tire)
    checked(
        ContactOptions,
        deflection=deflection, load=load, method=method, harmonics=harmonics, grid_points=grid_points,
        rim_radius=rim_radius, foundation_method=foundation_method, rtol=rtol, max_iter=max_iter,
    )  # fmt: skip
    if load is not None:
        return _solve_for_load(
            tire,
            road,
            float(load),
            harmonics=harmonics,
            method=method,
            grid_points=grid_points,
            loads=loads,
            foundation_method=foundation_method,
            rim_radius=rim_radius,
            rotation=rotation,
            rtol=rtol,
            max_iter=max_iter,
        )
    return _solve_at(
        tire, road, float(deflection), harmonics=harmonics, method=method, grid_points=grid_points, loads=loads,
        foundation_method=foundation_method, rim_radius=rim_radius, rotation=rotation, rtol=rtol, max_iter=max_iter,
        warm=_warm, t_start=t_start, stacklevel=5,
    )  # fmt: skip


def _solve_at(
    tire: Tire, road: Any, delta: float, *, harmonics: int, method: str, grid_points: int | None, loads: Sequence[Any],
    foundation_method: str, rim_radius: float | None, rotation: Any, rtol: float, max_iter: int | None,
    warm: dict[str, Any] | None, t_start: float, stacklevel: int,
) -> ContactResult:  # fmt: skip
    """:func:`solve_contact` at the deflection ``delta`` [m], the tire and the options checked (by it, or by the load
    search's own call of it: its deflections are finite by construction); ``stacklevel`` is that of the warning
    beyond small displacements, which names the caller of :func:`solve_contact` (of the search's ``solve``)."""
    r_rim = _check_deflection(tire, delta, rim_radius)
    n_max = int(harmonics)
    m = harmonics_grid_size(n_max, grid_points)
    rho = grid_distance(road, m, tire.outer_radius - delta)
    check_resolvable(tire)
    g0, r_t = rho - tire.outer_radius, tire.outer_radius
    least = float(g0.min())
    pb, linear = _contact_problem(tire, g0, n_max, m, tuple(loads), rotation, delta, least)
    depth = -least
    f, p, chi, act, window_mask, history, w, g = _solve_in_window(
        pb, r_t, method, warm or {}, max_iter, rtol, foundation_method, delta, depth
    )
    tol = GAP_TOL * max(depth, 1e-12) if method == "lcp" else 1e3 * rtol * max(depth, 1e-12)
    if pb.unilateral:
        check_support(tire.foundation, chi)  # first, before refining on its sets: an unsupported state means nothing
    # The gap on the window (inf off it), whether it penetrates by more than tol, the points where it carries pressure
    # across a gap above tol and the other numbers of the checks below, in one compiled pass.
    numbers = _window_numbers(g, p, w, window_mask, tol)
    if method == "lcp" and (numbers[1] or numbers[2]):
        f, p, w, g = _refined(pb, f, p, chi, act)
        numbers = _window_numbers(g, p, w, window_mask, tol)
    gap, penetrates, crossing, touching, least, low, high, pulling = numbers
    _check_touches(tire, touching, least, delta)
    if penetrates and least < -tol:  # (tol > 0: only then can the window's least gap be below −tol)
        raise ConvergenceError(f"contact ({method}): penetration {-least:.3e} m remains (> {tol:.1e} m)", history)
    _check_ring_position(tire, w, (low, high), delta, r_rim, stacklevel)
    _check_complementarity(pulling, crossing, method, tol, history)
    static, found = _ring_solution(tire, pb, linear, f, p, chi, tuple(loads), foundation_method, history, rotation)
    try:
        check_solution(static, rtol, found)
    except ConvergenceError as exc:
        raise ConvergenceError(f"contact ({method}): {exc.message}{_resolution(pb.g0, n_max)}", exc.history) from None
    if warm is not None:  # the next solve of a sweep or a load search starts here
        _keep_warm(warm, pb, chi, act, road, (r_t - delta, rho), method, (delta, f, p))
    return ContactResult(
        static=static,
        road=road,
        deflection=delta,
        pressure_force=p,
        gap=gap,
        road_distance=rho,
        method=method,
        iterations=len(history),
        residual_history=tuple(history),
        timings={"total": time.perf_counter() - t_start},
    )


def _keep_warm(
    warm: dict[str, Any], pb: ContactProblem, chi: NDArray[np.bool_], act: NDArray[np.bool_], road: Any,
    height: tuple[float, NDArray[np.float64]], method: str, state: tuple[float, NDArray[np.float64], NDArray[np.float64]],
) -> None:  # fmt: skip
    """Keep the solved sets for the next solve of a sweep, and their :func:`_rates` where the sweep asks for them
    (``warm["rates"]``: a load search, whose steps need the slope; ``height`` is (z0, ρ_road at z0)). With
    ``"when asked"`` the rates wait for :func:`_asked_rates` (the slope's callback or the next solve): a search
    that ends with this solve (the predicted deflection's) does not pay their extra solve. A stiffness curve's or
    cleat pass's next solve starts from the sets as they are: the rates' extra solve cost more there than their
    prediction saved (the demo tire's 20-point curve: 23 set updates instead of 29, but 18 ms instead of 15)."""
    warm.update(chi=chi.copy(), act=act.copy())
    rates = warm.get("rates", False)
    if rates == "when asked":
        warm.update(slope=None, rate=None, asked=(pb, warm["chi"], warm["act"], road, height, method, state))
    elif rates:
        warm.update(_rates(pb, chi, act, road, height, method, state))


def _asked_rates(warm: dict[str, Any]) -> float | None:
    """The slope dF_z/dδ [N/m] of the last solve kept in ``warm``, its :func:`_rates` computed now where they
    were left for when asked (and kept: the next solve's start uses them)."""
    asked = warm.pop("asked", None)
    if asked is not None:
        warm.update(_rates(*asked))
    return warm.get("slope")


def _rates(
    pb: ContactProblem, chi: NDArray[np.bool_], act: NDArray[np.bool_], road: Any,
    height: tuple[float, NDArray[np.float64]], method: str, state: tuple[float, NDArray[np.float64], NDArray[np.float64]],
) -> dict[str, Any]:  # fmt: skip
    """The solved contact's rates in δ with its sets held: ``slope`` dF_z/dδ [N/m] for a load search's step and
    ``rate`` (δ, f, P, ∂f/∂δ, ∂P/∂δ), from which the next solve predicts its starting sets (:func:`_start_sets`);
    None without contact or for the P-controller, whose sets are not exact. On fixed sets the equations are
    linear in δ, which enters through the gap g0(δ) = ρ_road(z0 = R_t − δ) − R_t alone: one more solve with the
    sets' cached factorisation (:func:`ringtire.contact.carry.sets_rate`, the gap's rate by
    :func:`~ringtire.contact.carry.gap_rate`). ``height`` is (z0, ρ_road on the grid at z0), the solve's own."""
    z0, rho = height
    idx = np.flatnonzero(act)
    if method != "lcp" or not idx.size:
        return {"slope": None, "rate": None}
    df, dp, slope = sets_rate(pb, chi, idx, gap_rate(road, fourier.grid(pb.m)[idx], z0, rho[idx]))
    return {"slope": slope, "rate": (*state, df, dp)}


def _start_sets(pb: ContactProblem, warm: dict[str, Any], delta: float) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """The collapsed and contact sets a solve starts from: the last solve's (a sweep, a load search), moved to
    this δ along its rate when it has one (f, P extrapolated on its sets, the sets read off the predicted w and
    gap), else those of w_lin and of the undeformed ring's overlap."""
    m = pb.m
    _asked_rates(warm)
    chi, act, rate = warm.get("chi"), warm.get("act"), warm.get("rate")
    if chi is None or chi.size != m or act is None:
        chi = pb.op.reduced(pb.w_lin) if pb.unilateral else np.zeros(m, bool)
        return chi, pb.g0 < 0
    if rate is None or rate[0] == delta:
        return chi, act
    delta0, f, p, df, dp = rate
    f, p = f + (delta - delta0) * df, np.maximum(p + (delta - delta0) * dp, 0.0)
    w = contact_state(pb, f, p)
    return (pb.op.reduced(w) if pb.unilateral else chi), (p > 0) | (pb.g0 - w + p / pb.k_t < 0)


def _check_deflection(tire: Tire, delta: float, rim_radius: float | None) -> float:
    """The rim radius [m] (0 without a rim), after checking that δ is finite and keeps the tread outside it."""
    r_t = tire.outer_radius
    r_rim = _rim_limit(tire, rim_radius)
    if not math.isfinite(delta):
        raise ParameterError(f"deflection = {delta!r} m: must be finite")
    if not (delta < r_t - r_rim):
        raise ParameterError(
            f"deflection = {delta:g} m pushes the tire through the rim: it must be < R_t − rim radius = "
            f"{r_t - r_rim:g} m"
        )
    return r_rim


def _contact_problem(
    tire: Tire, g0: NDArray[np.float64], n_max: int, m: int, loads: tuple[Any, ...], rotation: Any, delta: float,
    least: float,
) -> tuple[ContactProblem, tuple[NDArray[np.complex128], ...]]:  # fmt: skip
    """The grid problem of the contact: operator, w_lin of the other loads, g0 (``least`` its minimum); and (the
    compliance, those loads' harmonics, the response to them) of :func:`_linear_part`."""
    if not (least < 0 or np.any(g0 < 0)):  # (a least value below 0 is a point below 0; a NaN one says nothing)
        raise NoContactError(
            f"deflection = {delta:g} m lifts the tire off the road: the closest road point is {float(np.min(g0)):.4g} m "
            "below the tread (no contact); increase the deflection"
        )
    c, q_ext, x_lin, w_lin = _linear_part(tire, n_max, m, loads, rotation)
    fnd = tire.foundation
    op = static_operator(tire, n_max, m, rotation)
    pb = ContactProblem(
        op=op, k_t=tire.tread_stiffness, w_lin=w_lin, g0=g0, beta=op.alpha * op.u0, unilateral=fnd.unilateral
    )
    return pb, (c, q_ext, x_lin)


def _linear_part(
    tire: Tire, n_max: int, m: int, loads: tuple[Any, ...], rotation: Any
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64]]:
    """The ring's compliance and the further loads' harmonics (read-only), the response x (N+1, 3) to those loads and
    the radial displacement w_lin it gives on the grid (:func:`ringtire.engine.statics.linear_state`)."""
    from ..engine import statics  # compiled; importing numba is kept out of `import ringtire`

    c = statics.read_only(compliance(tire, n_max, rotation))
    q_ext = statics.read_only(fourier_sum(loads, n_max, edge_lever(tire)))
    if not loads:
        return c, q_ext, np.zeros((n_max + 1, 3), dtype=complex), np.zeros(m)
    x, w_lin, _, _ = statics.linear_state(c, q_ext, fourier.spectral_scales(n_max, m)[0], m, 0.0, 0.0)
    return c, q_ext, x, w_lin


def _solve_in_window(
    pb: ContactProblem, r_t: float, method: str, warm: dict[str, Any], max_iter: int | None, rtol: float,
    foundation_method: str, delta: float, depth: float,
) -> tuple[Any, ...]:  # fmt: skip
    """The contact sets on the window of rays near the road, the window grown where the contact leaves it; ``depth`` is
    the deepest initial penetration −min g0 [m].

    Returns f, P, the reduced and contact sets, the window mask, the history, and w and the gap g on the grid.
    """
    window_mask = np.isfinite(pb.g0) & (pb.g0 < WINDOW_GAP * r_t + 2 * depth)
    chi, act = _start_sets(pb, warm, delta)
    history: list[float] = []
    for _growth in range(MAX_WINDOW_GROWTH):
        window = window_mask.nonzero()[0]
        act = act & window_mask
        state: dict[str, Any] = {}  # w and g where the set updates leave them (those computed here, to the bit)
        if method == "lcp":
            f, p, chi, act, hist = lcp(pb, window, chi, act, max_iter or 100, state)
        else:
            f, p, chi, act, hist = feedback(pb, window, chi, rtol, max_iter or 200_000, foundation_method)
        history += hist
        w = state["w"] if state else contact_state(pb, f, p)
        g = state["g"] if state else pb.g0 - w + p / pb.k_t
        outside = np.isfinite(g) & ~window_mask & (g < 0)
        if not outside.any():
            return f, p, chi, act, window_mask, history, w, g
        window_mask = window_mask | outside | np.roll(outside, 1) | np.roll(outside, -1)
    raise ConvergenceError("contact: the contact window kept growing", history)


def _check_touches(tire: Tire, touching: bool, clearance: float, delta: float) -> None:
    """Some contact pressure (``touching``: some P > 0): else the deformed ring does not touch the road
    (NoContactError, with the ``clearance``, the least gap on the window)."""
    if not touching:
        fnd = tire.foundation
        raise NoContactError(
            f"deflection = {delta:g} m: the deformed ring does not touch the road (no contact pressure; the tread "
            f"clears it by {clearance:.4g} m): the ring moves away from the road by more than the deflection (e.g. "
            f"a {fnd.kind} foundation reduced under its pre-deformation {fnd.pre_deformation:g} m lets the ring "
            "contract); increase the deflection"
        )


def _window_numbers(g: Any, p: Any, w: Any, window: NDArray[np.bool_], tol: float) -> tuple[Any, ...]:
    """:func:`ringtire.engine.setsolve.window_numbers` of the solution (compiled; its arrays contiguous floats)."""
    from ..engine.setsolve import window_numbers  # compiled; importing numba is kept out of `import ringtire`

    floats = [np.ascontiguousarray(a, dtype=float) for a in (g, p, w)]
    return window_numbers(*floats, np.ascontiguousarray(window, dtype=bool), float(tol), PRESSURE_TOL)


def _check_ring_position(
    tire: Tire, w: NDArray[np.float64], extremes: tuple[float, float], delta: float, r_rim: float, stacklevel: int
) -> None:
    """The ring's inner surface stays outside the rim and the centre; a warning beyond small displacements.
    ``extremes`` are (min w, max w)."""
    low, high = map(float, extremes)
    if not (math.isfinite(low) and math.isfinite(high)):
        _check_inner_surface(tire, tire.ring.inner_radius + w, w, delta, r_rim)
        return
    # From the extremes of w: R − h/2 + w is monotone in w (so is its rounding), its least value R − h/2 + min w.
    _check_inner_surface(tire, tire.ring.inner_radius + low, low, delta, r_rim)
    largest = max(high, -low)  # max |w|
    if largest > SMALL_DISPLACEMENT_LIMIT * tire.ring.radius:
        warnings.warn(
            f"deflection = {delta:g} m: max|u_r| / R = {largest / tire.ring.radius:.3g} > "
            f"{SMALL_DISPLACEMENT_LIMIT}: the small-displacement model neglects terms of relative order |u|/R "
            f"(the rotation of the section, the change of geometry under the road), more than {SMALL_DISPLACEMENT_LIMIT:.0%} here",
            ModelValidityWarning,
            stacklevel=stacklevel,
        )


def _check_inner_surface(tire: Tire, inner: Any, w: Any, delta: float, r_rim: float) -> None:
    """The inner surface's radii ``inner`` (R − h/2 + w, arrays, or their least values) outside the rim and the
    centre."""
    if r_rim > 0 and np.any(inner <= r_rim):
        raise ParameterError(
            f"deflection = {delta:g} m pushes the ring through the rim: its inner surface reaches "
            f"{np.min(inner):.4g} m < rim_radius = {r_rim:g} m"
        )
    if not np.all(inner > 0):
        raise ParameterError(
            f"deflection = {delta:g} m pushes the ring through its own axle: u_r = {np.min(w):.4g} m moves the inner "
            f"surface past the centre (R − h/2 = {tire.ring.inner_radius:.4g} m); reduce the deflection"
        )


def _ring_solution(
    tire: Tire, pb: ContactProblem, linear: tuple[Any, ...], f: Any, p: Any, chi: Any, loads: tuple[Any, ...],
    foundation_method: str, history: list[float], rotation: Any,
) -> tuple[StaticResult, NDArray[np.float64] | None]:  # fmt: skip
    """The ring's static solution under the loads and the contact pressure (a radial load −P at the outer edge), from
    ``linear`` = (compliance, the loads' harmonics, their response) of :func:`_linear_part`, and the numbers of its
    checks (:func:`~ringtire.solvers.static.solved_state`; None rolling)."""
    from ..engine import statics  # compiled; importing numba is kept out of `import ringtire`

    c, q_ext, x_lin = linear

    q_contact = q_ext.copy()
    q_contact[:, UR] -= fourier.decompose(p, q_ext.shape[0] - 1)
    reduced = np.array(chi, dtype=bool) if pb.unilateral else np.zeros(pb.m, bool)
    state = solved_state(tire, c, x_lin, f - p, statics.read_only(q_contact), reduced, history, rotation)
    res = static_result(tire, loads, state, q_contact, foundation_method if pb.unilateral else "linear", rotation)
    return res, state.numbers


def _refined(pb: ContactProblem, f: Any, p: Any, chi: Any, act: Any) -> tuple[Any, Any, Any, Any]:
    """(f, P, w, g), refined once on the converged sets, where a point of the window penetrates by more than the gap
    tolerance or carries pressure across a gap above it: an ill-conditioned ring (a nearly free translation)."""
    f, p = refine(pb, f, p, chi, act)
    w = contact_state(pb, f, p)
    return f, p, w, pb.g0 - w + p / pb.k_t


def _check_complementarity(pulling: int, crossing: int, method: str, tol: float, history: list[float]) -> None:
    """P >= 0 everywhere and no gap where P > 0 (Signorini), to the method's gap tolerance ``tol`` [m]: ``pulling``
    points have P < −PRESSURE_TOL · max|P|, ``crossing`` points of the window carry pressure across a gap above tol."""
    if pulling or (method == "lcp" and crossing):
        raise ConvergenceError(
            f"contact ({method}): the Signorini conditions fail: {pulling} points pull (P < 0), "
            f"{crossing} carry pressure across a gap > {tol:.1e} m",
            history or [float(pulling + crossing)],
        )


def _resolution(g0: np.ndarray, n_max: int) -> str:
    """A hint when the series is too coarse for the contact patch: its angular width against 2π/N."""
    m = g0.size
    width = 2 * np.pi / m * max(int(np.count_nonzero(g0 < 0)), 1)
    needed = math.ceil(PATCH_WAVELENGTHS * 2 * np.pi / width)
    if n_max >= needed:
        return ""
    return (
        f"; the contact patch spans {width:.3g} rad, less than {PATCH_WAVELENGTHS} of the series' shortest "
        f"wavelength 2π/N = {2 * np.pi / n_max:.3g} rad: use harmonics >= {needed}"
    )


def _solve_for_load(tire: Tire, road: Any, load: float, **kw: Any) -> ContactResult:
    """δ with F_z(δ) = load (:func:`ringtire.contact.load.deflection_for_load`), each solve warm-started.

    The search's first deflection is predicted with the contact sets (:func:`ringtire.contact.carry.predict_deflection`:
    on fixed sets F_z is linear in δ, so the sets and the δ that carries the load are updated together): the
    contact solve there, from the predicted sets, carries the load within the search's tolerance on a flat road
    and the search ends with it, where it took three solves from a small indentation. The P-controller's sets
    are not exact: its search starts as it would without the prediction, as it does where the prediction fails.
    """
    if not (isinstance(load, (int, float)) and math.isfinite(load) and load > 0):
        raise ParameterError(f"load = {load!r} N: must be a finite vertical load > 0")
    warm: dict[str, Any] = {"rates": "when asked"}  # the search's next steps need them, its last solve does not
    solved: list[ContactResult] = []

    def solve(delta: float) -> ContactResult:
        solved.append(_solve_at(tire, road, delta, warm=warm, t_start=time.perf_counter(), stacklevel=3, **kw))
        return solved[-1]

    # The lowest deflection with contact: the road's highest point touches the undeformed tread.
    n_max, m = int(kw["harmonics"]), harmonics_grid_size(int(kw["harmonics"]), kw.get("grid_points"))
    r_t = tire.outer_radius
    touch = touch_gap(road, m, r_t)  # gap at δ = 0
    limit = r_t - _rim_limit(tire, kw.get("rim_radius"))
    rotation, loads = kw.get("rotation"), tuple(kw.get("loads", ()))

    def predict(start: float) -> float | None:
        if kw.get("method", "lcp") != "lcp":
            return None
        w_lin = _linear_part(tire, n_max, m, loads, rotation)[3] if loads else None
        return predict_deflection(
            tire, road, load, rotation_at=lambda _delta: rotation, harmonics=n_max, grid_points=kw.get("grid_points"),
            start=start, touch=touch, limit=limit, warm=warm, w_lin=w_lin,
        )  # fmt: skip

    res = deflection_for_load(
        solve, load, touch=touch, limit=limit, scale=r_t, slope=lambda _res: _asked_rates(warm), predict=predict
    )
    # Report the whole root search, not only its last (warm-started) contact solve.
    return dataclasses.replace(
        res,
        iterations=sum(r.iterations for r in solved),
        timings={**res.timings, "total": sum(r.timings.get("total", 0.0) for r in solved),
                 "contact_solves": float(len(solved))},
    )  # fmt: skip


@single_threaded
def stiffness_curve(tire: Tire, road: Any = None, deflections: ArrayLike = (), **kw: Any) -> list[ContactResult]:
    """Contact at a sequence of deflections (thesis Table 4), each warm-started from the last."""
    warm: dict[str, Any] = {}
    return [solve_contact(tire, road, deflection=float(d), _warm=warm, **kw) for d in np.atleast_1d(deflections)]


@single_threaded
def cleat_pass(tire: Tire, road: Any, positions: ArrayLike, *, deflection: float, **kw: Any) -> list[ContactResult]:
    """Quasi-static rolling over an obstacle (docs/model.md §9, Figs. 17-18): the road shifted to each position.

    ``road.shifted(x)`` places the obstacle's reference at road coordinate x (hub at x = 0); each contact
    is warm-started from the previous position.
    """
    warm: dict[str, Any] = {}
    return [
        solve_contact(tire, road.shifted(float(x)), deflection=deflection, _warm=warm, **kw)
        for x in np.atleast_1d(positions)
    ]
