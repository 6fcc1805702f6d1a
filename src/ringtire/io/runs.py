"""The JSON documents of runs: a stiffness curve, a cleat pass, a roll, a speed sweep, a mode table.

Each run's document is that of a small record (:class:`CurveRun`, :class:`RollRun`, :class:`SweepRun`,
:class:`ModesRun`) whose ``OUTPUTS`` declare every key once, with its unit and description, as the result
classes do (:mod:`ringtire.schema`); :func:`~ringtire.io.documents.document` writes them. The per-point
columns of the contact documents take their units from :class:`~ringtire.solvers.results.ContactResult`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..exceptions import ParameterError
from ..resistance import RESISTANCE_DESCRIPTION, RESISTANCE_UNITS
from ..schema import Output, derived, outputs
from ..solvers.results import ContactResult

__all__ = ["CurveRun", "RollRun", "ResistanceRun", "SweepRun", "ModesRun", "CRITICAL_SPEED_UNITS", "CURVE_COLUMNS"]

#: Units of a critical speed's dictionary (:meth:`~ringtire.solvers.modal.CriticalSpeed.to_dict`).
CRITICAL_SPEED_UNITS = {"omega_rad_s": "rad/s", "m_s": "m/s", "km_h": "km/h", "n": "-", "radius_m": "m"}
#: The per-point columns of a stiffness curve or a cleat pass: outputs of a ContactResult.
CURVE_COLUMNS = ("force", "hub_force", "contact_length", "contact_edges", "peak_pressure", "collapsed_arcs",
                 "iterations")  # fmt: skip
POSITION = (
    "road shift x of the obstacle (road.shifted(x)): a [road] cleat with position = 0 has its centre at x; the hub "
    "is at x = 0, the tire rolls towards +x, so the cleat passes from +x to -x"
)


def _columns() -> dict[str, Output]:
    """One output per point of each of :data:`CURVE_COLUMNS`, a pair (force) as its _x and _z columns."""
    contact = outputs(ContactResult)
    out: dict[str, Output] = {}
    for key in CURVE_COLUMNS:
        entry = contact[key]
        if entry.form is None:
            out[key] = derived(entry.unit, f"per point: {entry.description}",
                               lambda run, e=entry: [e.value(r) for r in run.results])  # fmt: skip
            continue
        for j, part in enumerate(entry.form):
            out[f"{key}_{part}"] = derived(entry.unit, f"per point, {part} of: {entry.description}",
                                           lambda run, e=entry, j=j: [e.value(r)[j] for r in run.results])  # fmt: skip
    return out


@dataclass(frozen=True, eq=False)
class CurveRun:
    """Contact results at several deflections (a stiffness curve) or road positions (a cleat pass)."""

    results: tuple[Any, ...]
    positions: Any = None
    road: Any = None

    OUTPUTS: ClassVar[dict[str, Output]] = {
        "method": derived("", "contact method: lcp or feedback", lambda run: run.results[0].method),
        "harmonics": derived("-", "cut-off harmonic N", lambda run: run.results[0].static.harmonics),
        "grid_points": derived("-", "points M of the quadrature grid", lambda run: int(run.results[0].theta.size)),
        "deflection": derived("m", "axle deflection (a list for the stiffness curve, one value for a cleat pass)",
                              lambda run: run.deflection()),
        "position": derived("m", POSITION, lambda run: run.positions, omit_none=True),
        **_columns(),
        "wall_time": derived("s", "wall-clock time of all points",
                             lambda run: float(sum(r.timings.get("total", 0.0) for r in run.results))),
        "road": derived("", "", lambda run: run.road, store="road"),
        "tire": derived("", "", lambda run: run.results[0].tire, store="tire"),
    }  # fmt: skip

    def __post_init__(self) -> None:
        if not self.results:
            raise ParameterError("no contact results to write (an empty list of deflections or positions)")

    def deflection(self) -> Any:
        if self.positions is not None:
            return float(self.results[0].deflection)
        return [float(r.deflection) for r in self.results]


def _obstacle_x(road: Any) -> float:
    return float(getattr(road, "position", 0.0) or 0.0) if road is not None else 0.0


def _quasi(run: Any) -> dict[str, Any] | None:
    if run.quasi is None:
        return None
    tq, sq, fq = (np.asarray(x) for x in run.quasi)
    return {"t": tq, "position": sq + _obstacle_x(run.road), "force_x": fq[:, 0], "force_z": fq[:, 1]}


def _road_force(run: Any, j: int) -> Any:
    return None if run.result.road_force is None else run.result.road_force[:, j]


@dataclass(frozen=True, eq=False)
class RollRun:
    """A roll (:func:`ringtire.rolling.roll`): the time response, its plan, the road, the quasi-static pass."""

    result: Any
    plan: Any
    road: Any = None
    quasi: Any = None
    resistance: Any = None

    OUTPUTS: ClassVar[dict[str, Output]] = {
        "t": derived("s", "time of each step [s], t[i] = i dt", lambda run: run.result.t),
        "position": derived("m", "hub-frame x of the road's obstacle per step (road x of the obstacle + start - V "
                            "t; the hub at x = 0, rolling towards +x: the obstacle moves from + to -); for a road "
                            "without one, the road shift",
                            lambda run: run.plan.road_shift(run.result.t) + _obstacle_x(run.road)),
        "road_shift": derived("m", "start - V t: the shift of the road at each step (RoadContact convention)",
                              lambda run: run.plan.road_shift(run.result.t)),
        "force_x": derived("N", "axle (hub) force F_x per step: the foundation's force on the hub, forward "
                           "positive; < 0 resists rolling", lambda run: run.result.hub_force[:, 0]),
        "force_z": derived("N", "axle (hub) force F_z per step, up positive", lambda run: run.result.hub_force[:, 1]),
        "road_force_x": derived("N", "road force on the tire per step, F_x (differs from the hub force by the "
                                "ring's inertia and damping)", lambda run: _road_force(run, 0)),
        "road_force_z": derived("N", "road force on the tire per step, F_z", lambda run: _road_force(run, 1)),
        "speed": derived({"m_s": "m/s", "km_h": "km/h", "omega_rad_s": "rad/s", "rolling_radius_m": "m"},
                         "road speed V (m_s, km_h) and ring angular speed omega = -V / rolling_radius (about +y)",
                         lambda run: run.plan.speed_dict()),
        "hoop_tension": derived("", "centrifugal hoop tension: none, free-ring or consistent",
                                lambda run: run.plan.hoop_tension),
        "critical_speed": derived(CRITICAL_SPEED_UNITS, "nominal critical speed of the ring on its uniform "
                                  "foundation with this hoop_tension, converted to road speed with the same rolling "
                                  "radius (null: none below the breathing limit)",
                                  lambda run: None if run.plan.critical is None else run.plan.critical.to_dict()),
        "deflection": derived("m", "axle deflection (fixed during the roll)", lambda run: run.plan.deflection),
        "start": derived("m", "road shift at t = 0", lambda run: run.plan.start),
        "distance": derived("m", "road travel V x duration", lambda run: run.plan.distance),
        "duration": derived("s", "simulated time", lambda run: run.plan.duration),
        "dt": derived("s", "time step", lambda run: run.plan.dt),
        "steps": derived("-", "number of time steps", lambda run: int(run.result.t.size - 1)),
        "time_step": derived("", "how dt was chosen (rule or given) and the accuracy notes given",
                             lambda run: {"source": run.plan.dt_source, "notes": list(run.plan.notes)}),
        "harmonics": derived("-", "cut-off harmonic N", lambda run: run.plan.harmonics),
        "grid_points": derived("-", "points M of the quadrature grid", lambda run: run.plan.grid_points),
        "method": derived("", "unilateral method inside each step", lambda run: run.result.method),
        "collapsed_fraction": derived("-", "fraction of the grid where the foundation is collapsed, per step (null: "
                                      "linear foundation)", lambda run: outputs(type(run.result))[
                                          "collapsed_fraction"].value(run.result)),
        "contact_pressure_max": derived("N/rad", "largest contact pressure force P per step",
                                        lambda run: None if run.result.contact_pressure is None
                                        else run.result.contact_pressure.max(axis=1)),
        "iterations": derived("-", "unilateral iterations per step", lambda run: run.result.iterations),
        "wall_time": derived("s", "wall-clock time of the run", lambda run: float(run.result.wall_time)),
        "summary": derived("SI", "key numbers of the time response", lambda run: run.result.summary()),
        "road": derived("", "", lambda run: run.road, store="road"),
        "tire": derived("", "", lambda run: run.result.tire, store="tire"),
        "quasi_static": derived({"t": "s", "position": "m", "force_x": "N", "force_z": "N"}, "the quasi-static "
                                "pass (Ch. 4, no rotation) at a subset of the same road positions", _quasi,
                                omit_none=True),
        "rolling_resistance": derived(RESISTANCE_UNITS, RESISTANCE_DESCRIPTION, lambda run: None
                                      if run.resistance is None else run.resistance.to_dict(), omit_none=True),
    }  # fmt: skip


@dataclass(frozen=True, eq=False)
class ResistanceRun:
    """A rolling-resistance sweep (:func:`ringtire.resistance.resistance_sweep`) over speeds × loads."""

    sweep: Any

    OUTPUTS: ClassVar[dict[str, Output]] = {
        "speed": derived("km/h", "road speeds", lambda run: run.sweep.speeds * 3.6),
        "speed_m_s": derived("m/s", "road speeds", lambda run: run.sweep.speeds),
        "loads": derived("N", "vertical loads F_z carried", lambda run: run.sweep.loads),
        "force": derived("N", "rolling-resistance force [speed][load]: dissipation rate / V (docs/model.md §18)",
                         lambda run: run.sweep.grid("force")),
        "coefficient": derived("-", "rolling-resistance coefficient [speed][load]: force / F_z",
                               lambda run: run.sweep.grid("coefficient")),
        "power": derived("W", "dissipation rate [speed][load]", lambda run: run.sweep.grid("power")),
        "road_force_x": derived("N", "the road's horizontal force on the tire [speed][load] (-F_x = force to "
                                "O(contact half-angle^2))", lambda run: run.sweep.grid("road_force_x")),
        "deflection": derived("m", "axle deflection carrying the load [speed][load]",
                              lambda run: run.sweep.grid("deflection")),
        "rolling_radius_m": derived("m", "rolling radius R_t - deflection [speed][load] (omega = -V / radius)",
                                    lambda run: run.sweep.grid("rolling_radius")),
        "dissipation": derived({k: "W" for k in RESISTANCE_UNITS["dissipation"]}, "dissipation rate by source "
                               "[speed][load]", lambda run: {k: [[p.parts.to_dict()[k] for p in row]
                                                                 for row in run.sweep.points]
                                                             for k in RESISTANCE_UNITS["dissipation"]}),
        "hoop_tension": derived("", "centrifugal hoop tension: none, free-ring or consistent",
                                lambda run: run.sweep.points[0][0].hoop_tension),
        "harmonics": derived("-", "cut-off harmonic N", lambda run: run.sweep.points[0][0].contact.static.harmonics),
        "grid_points": derived("-", "points M of the quadrature grid",
                               lambda run: int(run.sweep.points[0][0].contact.theta.size)),
        "tire": derived("", "", lambda run: run.sweep.points[0][0].contact.tire, store="tire"),
    }  # fmt: skip


def _degrees(pair: Any) -> list[float] | None:
    return None if pair is None else [math.degrees(pair[0]), math.degrees(pair[1])]


def _modes(run: Any) -> list[dict[str, Any]]:
    c = run.sweep.campbell
    fw, bw = run.sweep.flexural_pairs()
    return [{"n": int(n), "forward_hz": fw[:, j], "backward_hz": bw[:, j], "all_hz": c.frequency_hz[:, j]}
            for j, n in enumerate(c.n)]  # fmt: skip


def _critical(value: Any) -> dict[str, Any] | None:
    return None if value is None else value.to_dict()


def _partial(run: Any) -> dict[str, Any] | None:
    s = run.sweep
    p = s.partial
    if p is None:
        return None
    return {
        "harmonics": s.partial_harmonics,
        "max_frequency_hz": float(np.nanmax(p.frequency_hz)) if p.frequency_hz.size else None,
        "frequency_hz": p.frequency_hz,
        "dominant_n": p.dominant_n,
        "arcs_deg": [_degrees(a) for a in s.arcs],
        "contact_length": s.contact_lengths,
        "critical_speed": _critical(s.partial_critical),
        "critical_arc_deg": _degrees(s.partial_arc),
        "search_up_to_rad_s": s.partial_search,
        "excitable_n": list(s.excitable),
    }


@dataclass(frozen=True, eq=False)
class SweepRun:
    """A speed sweep (:func:`ringtire.rolling.campbell_sweep`): Campbell diagram and critical speeds."""

    sweep: Any

    OUTPUTS: ClassVar[dict[str, Output]] = {
        "speed": derived("km/h", "road speeds (rolling towards +x); omega_rad_s = -speed / rolling_radius_m",
                         lambda run: run.sweep.speeds * 3.6),
        "speed_m_s": derived("m/s", "road speeds", lambda run: run.sweep.speeds),
        "omega_rad_s": derived("rad/s", "ring angular speeds", lambda run: run.sweep.omegas),
        "rolling_radius_m": derived("m", "rolling radius converting road and ring speeds", lambda run: run.sweep.radius),
        "radius_note": derived("", "how the radius is used", lambda run: "road speed V = |Ω| × rolling_radius_m; the "
                               "critical speeds use the same radius"),
        "hoop_tension": derived("", "centrifugal hoop tension: none, free-ring or consistent",
                                lambda run: run.sweep.hoop_tension),
        "harmonics": derived("-", "highest wave number n", lambda run: int(run.sweep.campbell.n[-1])),
        "modes": derived({"n": "-", "forward_hz": "Hz", "backward_hz": "Hz", "all_hz": "Hz"}, "per wave number n: "
                         "forward_hz / backward_hz = the lowest forward / backward wave per speed (the flexural pair "
                         "for n >= 2; at rest both are the same mode), all_hz[speed] = all damped frequencies of n",
                         _modes),
        "critical_speed": derived(CRITICAL_SPEED_UNITS, "nominal critical speed (a space-fixed frequency reaches "
                                  "zero) on the uniform foundation with this hoop_tension; road speed = |omega| x "
                                  "radius_m (the same rolling radius); null: none below the breathing limit "
                                  "(consistent) or the search range", lambda run: _critical(run.sweep.critical)),
        "critical_speed_no_centrifugal_tension": derived(CRITICAL_SPEED_UNITS, "the same with hoop_tension = 'none' "
                                                         "(no centrifugal pre-tension), for reference",
                                                         lambda run: _critical(run.sweep.critical_no_centrifugal)),
        "critical_speed_harmonics": derived("-", "harmonics of the critical-speed search",
                                            lambda run: run.sweep.critical_harmonics),
        "tire": derived("", "", lambda run: run.sweep.campbell.tire, store="tire"),
        "partial": derived({"frequency_hz": "Hz", "dominant_n": "-", "arcs_deg": "deg", "contact_length": "m",
                            "excitable_n": "-", "critical_speed": "as critical_speed", "search_up_to_rad_s": "rad/s"},
                           "the partial, space-fixed foundation: collapsed arc of the steady rolling contact on a "
                           "flat road at each speed; frequencies below max_frequency_hz with the dominant n of each "
                           "mode; its critical speed with the arc at the lowest speed; excitable_n: the dominant n of "
                           "the modes below the footprint passing frequency V / contact_length", _partial,
                           omit_none=True),
    }  # fmt: skip


@dataclass(frozen=True, eq=False)
class ModesRun:
    """Natural frequencies by wave number (:class:`~ringtire.solvers.modal.Modes`)."""

    modes: Any

    OUTPUTS: ClassVar[dict[str, Output]] = {
        "harmonics": derived("-", "highest wave number n", lambda run: int(run.modes.n[-1])),
        "foundation_kind": derived("", "the foundation's kind (the modes take it as fully supported)",
                                   lambda run: run.modes.tire.foundation.kind),
        "modes": derived({"n": "-", "frequency_hz": "Hz", "kind": ""}, "natural frequencies of the ring on the "
                         "linear (fully supported) foundation, per circumferential wave number n; kind = the dominant "
                         "motion (breathing, torsional, translation, radial, tangential, rotation)",
                         lambda run: run.modes.table()),
        "lowest": derived("Hz", "per kind, its lowest frequency for n = 0..harmonics (null where n has none)",
                          lambda run: {k: run.modes.lowest(k) for k in sorted({k for row in run.modes.kinds
                                                                               for k in row})}),
        "tire": derived("", "", lambda run: run.modes.tire, store="tire"),
    }  # fmt: skip
