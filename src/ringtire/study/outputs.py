"""The outputs of a design study: their units and definitions, and how a batch of designs computes them.

Three groups:

* the **load outputs** ``vertical_stiffness``, ``contact_length``, ``peak_pressure``, ``collapsed_arc`` and
  ``hub_deflection`` come from one solve at the operating load ``[outputs] load``. A base case with a
  ``[tread]`` is pressed onto its road (flat without ``[road]``) until the road carries the load (the
  contact of Ch. 4, :func:`contact_at_load`); a base case without one is solved statically under its
  ``[[loads]]`` scaled so that their vertical resultant is the load (contact length and peak pressure need
  the tread and the road, and are refused there). One solve per design, in a loop: the unilateral
  foundation's and the contact's set solvers are per design.
* ``frequencies`` and ``mass`` are **vectorised** across the designs of a batch: the per-harmonic
  eigenproblems of every design of the batch are one stacked Cholesky and ``eigh`` call
  (:func:`batch_frequencies`, the computation of :func:`ringtire.solvers.modal.natural_frequencies` on a
  stack of designs).
* ``critical_speed`` loops (:func:`ringtire.solvers.modal.critical_speed`: a root search per design).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..model import harmonics
from ..model.ring import UR, constraint_basis, mass_matrix, stiffness
from ..params import Tire

__all__ = [
    "Output",
    "OUTPUTS",
    "LOAD_OUTPUTS",
    "CONTACT_ONLY",
    "check_outputs_fit",
    "batch_frequencies",
    "contact_at_load",
    "load_outputs",
    "static_load_outputs",
    "ring_mass",
    "scaled_loads",
    "critical_road_speed",
]


@dataclass(frozen=True)
class Output:
    """An output of a study: its name, SI unit, long name (the ``long_name`` attribute) and definition."""

    name: str
    unit: str
    long_name: str
    definition: str
    modal: bool = False  # one value per wave number n (the ``n`` dimension)


OUTPUTS: dict[str, Output] = {
    o.name: o
    for o in (
        Output(
            "vertical_stiffness", "N/m", "vertical stiffness (secant) at the load",
            "load / hub_deflection: the secant stiffness of the axle at the operating load",
        ),
        Output(
            "contact_length", "m", "contact patch length at the load",
            "the length along the road between the contact patch's edges (interpolated), at the load",
        ),
        Output("peak_pressure", "Pa", "peak contact pressure at the load", "the largest road pressure, at the load"),
        Output(
            "collapsed_arc", "rad", "collapsed foundation arc at the load",
            "the total angle over which the unilateral foundation has given way (0 for a linear one), at the load",
        ),
        Output(
            "hub_deflection", "m", "hub deflection at the load",
            "with a tread: the axle deflection δ at which the road carries the load; without: −u_r at θ = 0 "
            "(the ring's centroid under the load, towards the hub) under the case's loads scaled to the load",
        ),
        Output(
            "frequencies", "Hz", "lowest natural frequency at wave number n",
            "per n = 0..modes, the lowest undamped natural frequency of the ring on its foundation taken as "
            "linear (fully supported), as ringtire modes",
            modal=True,
        ),
        Output(
            "critical_speed", "m/s", "nominal critical road speed",
            "the lowest road speed |Ω| r at which a standing wave appears (the case's hoop tension, r the "
            "rolling radius of the case); inf where none lies below the search bound",
        ),
        Output("mass", "kg", "ring mass", "ρ b h 2πR: the ring's mass (the tread and the foundation are massless)"),
    )
}  # fmt: skip

#: The outputs of the one solve at the operating load.
LOAD_OUTPUTS = ("vertical_stiffness", "contact_length", "peak_pressure", "collapsed_arc", "hub_deflection")
#: Load outputs that need the road contact (a ``[tread]``).
CONTACT_ONLY = ("contact_length", "peak_pressure")
#: Outputs that need the ring's mass density.
_DENSITY = ("frequencies", "critical_speed", "mass")


def check_outputs_fit(
    keys: Sequence[str], case: Any, load: float | None, *, varied: Iterable[str], where: str
) -> tuple[bool, float]:
    """Check that the base case can compute ``keys``: (whether the load outputs are a road contact, the factor
    on the base case's ``[[loads]]`` for the static ones).

    Raises
    ------
    ParameterError
        A load output without ``[outputs] load`` (or, without a tread, without ``[[loads]]``); contact length
        or peak pressure without a ``[tread]``; a density output without ``[ring] density`` (nor varied).
    """
    varied = set(varied)
    wanted = [k for k in keys if k in LOAD_OUTPUTS]
    contact = case.tire.tread is not None
    if case.tire.ring.density is None and "ring.density" not in varied:
        need = [k for k in keys if k in _DENSITY]
        if need:
            raise ParameterError(f"{where} keys: {need[0]} needs [ring] density (kg/m^3) in the base case")
    if not wanted:
        return contact, 1.0
    if not contact:
        bad = [k for k in wanted if k in CONTACT_ONLY]
        if bad:
            raise ParameterError(
                f"{where} keys: {bad[0]} needs a road contact: the base case has no [tread] (thickness, modulus)"
            )
    if load is None:
        raise ParameterError(f'{where}: load is missing: {wanted[0]} is taken at a vertical load, e.g. load = "3 kN"')
    if contact:
        return True, 1.0
    if not case.loads:
        raise ParameterError(f"{where} keys: {wanted[0]} without a [tread] needs [[loads]] in the base case to scale")
    from ..solvers.static import solve_static

    fz = solve_static(case.tire, case.loads, **case.solver.kwargs()).load_resultant[1]
    if not abs(fz) > 0:
        raise ParameterError(f"{where}: the base case's [[loads]] have no vertical resultant to scale to the load")
    return False, load / abs(fz)


def ring_mass(tire: Tire) -> float:
    """ρ A 2πR [kg] (NaN without a density)."""
    ring = tire.ring
    return math.nan if ring.density is None else ring.density * ring.area * 2 * math.pi * ring.radius


def batch_frequencies(tires: Sequence[Tire], n_max: int) -> np.ndarray:
    """The lowest natural frequency [Hz] at each n = 0..n_max of every tire, shape (len(tires), n_max + 1).

    The computation of :func:`~ringtire.solvers.modal.natural_frequencies` (the same reduced matrices, the
    Cholesky factor of the mass, one Hermitian eigenproblem per n) with every design's matrices stacked, so
    that the factorisations and eigenproblems of a whole batch are one LAPACK loop. Designs of the same beam
    variant share a stack (the constrained variants have fewer degrees of freedom per n); for the
    unconstrained ring (T = I) the products with T are left out, which changes no bit of the result.
    """
    out = np.full((len(tires), n_max + 1), math.nan)
    n = np.arange(n_max + 1)
    groups: dict[tuple[str, bool], list[int]] = {}
    for i, tire in enumerate(tires):
        groups.setdefault((tire.ring.beam, tire.ring.extensible), []).append(i)
    for members in groups.values():
        k = np.stack([stiffness(tires[i], n) for i in members])  # (designs, n, 3, 3)
        k[:, 0] = k[:, 0].real
        mass = np.stack([mass_matrix(tires[i].ring) for i in members])[:, None]
        t = constraint_basis(tires[members[0]].ring, n)
        if np.array_equal(t, np.broadcast_to(np.eye(3), t.shape)):  # the unconstrained ring: T = I for every design
            m_red, k_red = mass, k
        else:
            t = np.stack([constraint_basis(tires[i].ring, n) for i in members])
            th = np.conj(np.swapaxes(t, -1, -2))
            m_red, k_red = th @ mass @ t, th @ k @ t
        chol_inv = np.linalg.inv(np.linalg.cholesky(m_red))
        a = chol_inv @ k_red @ np.conj(np.swapaxes(chol_inv, -1, -2))
        lam = np.linalg.eigh(0.5 * (a + np.conj(np.swapaxes(a, -1, -2))))[0]  # as natural_frequencies: same LAPACK path
        out[members] = np.sqrt(np.clip(lam[..., 0], 0.0, None)) / (2 * math.pi)
    return out


def scaled_loads(loads: Sequence[Any], factor: float) -> tuple[Any, ...]:
    """The loads with their forces multiplied by ``factor`` (radial and tangential, numbers or samples)."""
    if factor == 1.0:
        return tuple(loads)
    scaled = []
    for load in loads:
        changes = {}
        for name in ("radial", "tangential"):
            value = getattr(load, name, None)
            if callable(value):
                raise ParameterError(f"{type(load).__name__}.{name}: a function of θ cannot be scaled to the load")
            if value is not None:
                changes[name] = value * factor if np.isscalar(value) else tuple(factor * np.asarray(value, float))
        scaled.append(dataclasses.replace(load, **changes))
    return tuple(scaled)


def contact_at_load(tire: Tire, road: Any, load: float, **options: Any) -> Any:
    """The road contact in which the road carries ``load`` [N]: :func:`~ringtire.contact.solve_contact` with
    ``load=`` (its deflection search, :func:`ringtire.contact.load.deflection_for_load`)."""
    from ..contact import solve_contact

    return solve_contact(tire, road, load=load, **{k: v for k, v in options.items() if k != "deflection"})


def load_outputs(case: Any, load: float, contact: bool, load_scale: float) -> dict[str, float]:
    """The load outputs of one design (see the module docstring)."""
    if contact:
        options = case.contact_options(load=load).solver_kwargs()
        res = contact_at_load(case.tire, case.road, load, **options)
        delta = res.deflection
        return {
            "vertical_stiffness": load / delta,
            "contact_length": res.contact_length,
            "peak_pressure": res.peak_pressure,
            "collapsed_arc": _arc(res.collapsed_arcs),
            "hub_deflection": delta,
        }
    from ..solvers.static import solve_static

    res = solve_static(case.tire, scaled_loads(case.loads, load_scale), **case.solver.kwargs())
    return _static_values(load, -float(res.displacement([0.0])[0][0]), _arc(res.collapsed_arcs))


def static_load_outputs(
    cases: Sequence[Any], load: float, load_scale: float
) -> tuple[dict[str, np.ndarray], list[Exception | None]]:
    """:func:`load_outputs` of static designs (no tread) that share their solver options, solved together by
    :func:`~ringtire.solvers.static_many.static_states_many` (the per-harmonic inverses stacked across the designs):
    each load output as an array over the designs (NaN where a design failed), and per design None or the library
    error that its loads or its solve raise. The hub deflections and the collapsed arcs of all the solved designs
    are evaluated at once from their states."""
    from ..solvers.static_many import static_states_many

    errors: list[Exception | None] = [None] * len(cases)
    members, loads, scaled = [], [], {}
    for i, case in enumerate(cases):
        try:
            key = id(case.loads)  # designs that do not vary the loads share the base case's tuple
            if key not in scaled:
                scaled[key] = (case.loads, scaled_loads(case.loads, load_scale))
            loads.append(scaled[key][1])
            members.append(i)
        except ParameterError as err:
            errors[i] = err
    delta, arc = np.full(len(cases), math.nan), np.full(len(cases), math.nan)
    if members:
        tires = [cases[i].tire for i in members]
        solved = static_states_many(tires, loads, **cases[members[0]].solver.kwargs())
        good = []
        for k, res in enumerate(solved):
            if isinstance(res, Exception):
                errors[members[k]] = res
            else:
                good.append(k)
        if good:  # −u_r at θ = 0 of every solved design, one evaluation of the stacked harmonics
            at = [members[k] for k in good]
            delta[at] = -harmonics.evaluate(np.stack([solved[k].coeffs[:, UR] for k in good], axis=1), [0.0])[0]
            arc[at] = _arc_lengths([tires[k] for k in good], [solved[k] for k in good])
    return _static_values(load, delta, arc), errors


def _arc_lengths(tires: Sequence[Tire], solved: Sequence[Any]) -> np.ndarray:
    """The total collapsed arc [rad] of each solved design (a state of the stack or a result alone): the arcs of
    :attr:`StaticResult.collapsed_arcs <ringtire.solvers.static_result.StaticResult.collapsed_arcs>` of all the
    unilateral designs at once (:func:`~ringtire.solvers.result_common.collapsed_arcs_stack`), summed as
    :func:`_arc` sums them; 0 for a linear foundation."""
    from ..solvers.result_common import collapsed_arcs_stack

    total = np.zeros(len(tires))
    at = [k for k, tire in enumerate(tires) if tire.foundation.unilateral]
    if not at:
        return total
    masks, w = [], []
    for k in at:
        res = solved[k]
        if hasattr(res, "grid"):  # a state: its grid's u_r, the result's u_r to the bit
            masks.append(res.reduced)
            w.append(res.grid[:, UR])
        else:
            masks.append(res.collapsed)
            w.append(res.u_r)
    d = np.stack(w) + np.array([tires[k].foundation.pre_deformation for k in at])[:, None]  # w + u0
    rows, starts, ends = collapsed_arcs_stack(np.stack(masks), d, harmonics.grid(len(masks[0])))
    total[at] = np.bincount(rows, weights=ends - starts, minlength=len(at))  # in each row's order, as _arc's sum
    return total


def _static_values(load: float, delta: Any, arc: Any) -> dict[str, Any]:
    """The static designs' load outputs from their hub deflections −u_r(0) and total collapsed arcs (numbers, or
    arrays over the designs)."""
    nan = np.full(np.shape(delta), math.nan) if np.ndim(delta) else math.nan
    with np.errstate(divide="raise"):  # a zero deflection: an error, as a number's division raises it
        stiffness = load / delta
    return {
        "vertical_stiffness": stiffness,
        "contact_length": nan,
        "peak_pressure": nan,
        "collapsed_arc": arc,
        "hub_deflection": delta,
    }


def _arc(arcs: Sequence[Sequence[float]]) -> float:
    return float(sum(b - a for a, b in arcs))


def critical_road_speed(case: Any) -> float:
    """The critical road speed [m/s] of :func:`~ringtire.solvers.modal.critical_speed` at the case's hoop
    tension and rolling radius; inf where none lies below the search bound."""
    from ..solvers.modal import critical_speed

    found = critical_speed(case.tire, hoop_tension=case.hoop_tension, radius=case.rolling_radius())
    return math.inf if found is None else found.speed
