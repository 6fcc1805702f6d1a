"""Planning and running a roll over a road at speed, Wang (2015) Ch. 5 (docs/model.md §0, §12).

This module turns a road speed into the numbers of a rolling run and refuses the runs that cannot mean
what they seem to: it is the API boundary between a user's speed and
:func:`ringtire.solvers.dynamic.solve_dynamic` / :func:`ringtire.solvers.modal.campbell`.

Speeds
    A tire rolling towards +x at road speed V > 0 turns at Ω = −V/r about +y (docs/model.md §0), with r the
    rolling radius. The default r is the loaded radius R_t − δ (tread surface radius less the axle
    deflection). :func:`ringtire.solvers.modal.critical_speed` is given the same r, so a critical road speed
    and the speed of a run are converted alike.

Critical speed
    At the nominal critical speed a space-fixed frequency of the rotating ring reaches zero (a standing wave,
    docs/model.md §12.4): beyond it no steady rolling solution exists, and a run there is refused. Above
    :data:`NEAR_CRITICAL` of it a :class:`~ringtire.ModelValidityWarning` says the response is dominated
    by the near-standing wave. It depends strongly on the centrifugal hoop tension (docs/model.md §12.3, §17).

Time step (:func:`time_step_rules`)
    * Accuracy (a warning): the road moves at most one grid-ray spacing at the road, R_t 2π/M, per step.
      The contact is solved on the M rays of the quadrature grid, so the ray spacing is the finest road
      detail the grid shows; a longer step loses in time what the grid resolves in space.
    * Accuracy (a warning): at least :data:`MIN_STEPS_ACROSS_FEATURE` steps across the road's shortest
      feature (a cleat's width, a sine road's wavelength), as the dynamics solver's 10 steps per pulse
      length or period of an excitation.
    * Error: fewer than :data:`NYQUIST_STEPS_ACROSS_FEATURE` steps across that feature; the sampled force
      history then cannot show the feature at all (Nyquist).

    The default step is the largest that meets both accuracy rules, capped at :data:`DEFAULT_STEP_CAP`.
    Newmark's average-acceleration scheme is unconditionally stable, so none of this is a stability limit.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import ConvergenceError, ModelValidityWarning, ParameterError
from .model.rotating import HOOP_TENSIONS, Rotation, hoop_tension, ring_speed
from .params import Tire
from .progress import progress_bar

__all__ = [
    "RollPlan",
    "plan_roll",
    "roll",
    "quasi_static_reference",
    "check_speed",
    "check_against_critical",
    "ray_spacing",
    "shortest_feature",
    "default_time_step",
    "time_step_rules",
    "default_start",
    "rolling_radius",
    "steady_rolling_arcs",
    "SpeedSweep",
    "campbell_sweep",
    "MIN_STEPS_ACROSS_FEATURE",
    "NYQUIST_STEPS_ACROSS_FEATURE",
    "MAX_RAYS_PER_STEP",
    "DEFAULT_STEP_CAP",
    "NEAR_CRITICAL",
    "MAX_ROLL_STEPS",
    "KM_H",
]

#: One km/h in m/s.
KM_H = 1 / 3.6
#: Steps across the road's shortest feature for an accurate force history (as solve_dynamic's 10 steps
#: per pulse length or period of an excitation).
MIN_STEPS_ACROSS_FEATURE = 10
#: Fewest steps across the road's shortest feature for the sampled history to show it at all (Nyquist).
NYQUIST_STEPS_ACROSS_FEATURE = 2
#: Largest road travel per step, in grid-ray spacings at the road R_t 2π/M.
MAX_RAYS_PER_STEP = 1.0
#: Largest default time step [s]: 10 steps per period up to 200 Hz, i.e. the flexural modes n <= 4 of the
#: documented rolling tire (examples/_rolling.py: 66, 119, 207 Hz); Newmark's period error is then
#: below 3 % there. (benchmarks/bench_rolling.py: dt = 4e-4 s gives the peak force at 60 km/h to 0.4 % of
#: dt = 5e-5 s.)
DEFAULT_STEP_CAP = 5e-4
#: Most time steps of a roll (each solves the contact; the history is held in memory).
MAX_ROLL_STEPS = 1_000_000
#: Fraction of the critical speed above which a run is warned about.
NEAR_CRITICAL = 0.9
#: Harmonics of the critical-speed search at least (the run's N if larger).
CRITICAL_HARMONICS = 30
#: Default distance of the obstacle ahead of the hub at t = 0, in half chords of the flat-road contact.
START_CHORDS = 1.25
#: Positions of the quasi-static reference pass at most.
QUASI_STATIC_POINTS = 61


def rolling_radius(tire: Tire, deflection: float | None = None) -> float:
    """The loaded radius R_t − δ [m] (R_t without a deflection): road speed V = |Ω| × this radius. A
    ParameterError refuses a deflection < 0, not finite or >= R_t (R_t − δ is then no loaded radius)."""
    radius = tire.outer_radius
    if deflection is not None and not (0 <= deflection < radius):
        raise ParameterError(
            f"deflection = {deflection!r} m: must be >= 0 and < the tread radius R_t = {radius:g} m "
            f"(rolling radius R_t − δ)"
        )
    return radius - (deflection or 0.0)


def ray_spacing(tire: Tire, grid_points: int) -> float:
    """Spacing R_t 2π/M [m] of the M quadrature-grid rays at the tread surface."""
    return tire.outer_radius * 2 * math.pi / grid_points


def shortest_feature(road: Any) -> tuple[float, str] | None:
    """The road's shortest feature length [m] and what it is, or None (flat, sampled roads, sharp steps).

    The road says it (:attr:`~ringtire.roads.Features.shortest_feature`): a cleat its width (a flank or a
    top for some shapes), a sine road its wavelength. Sampled roads (profile, CRG, ISO 8608) have no feature
    scale beyond their samples, nor has a road that does not say; the ray-spacing rule covers them.
    """
    from .roads import Features

    return road.shortest_feature if isinstance(road, Features) else None


def default_time_step(tire: Tire, road: Any, speed: float, grid_points: int) -> float:
    """The largest step [s] meeting the accuracy rules (module docstring), capped at DEFAULT_STEP_CAP."""
    limits = [DEFAULT_STEP_CAP, MAX_RAYS_PER_STEP * ray_spacing(tire, grid_points) / speed]
    feature = shortest_feature(road)
    if feature is not None:
        limits.append(feature[0] / (MIN_STEPS_ACROSS_FEATURE * speed))
    return float(min(limits))


def time_step_rules(tire: Tire, road: Any, speed: float, dt: float, grid_points: int) -> list[str]:
    """Check a time step against the rules of the module docstring; return the accuracy warnings' texts.

    Raises
    ------
    ParameterError
        Fewer than NYQUIST_STEPS_ACROSS_FEATURE steps across the road's shortest feature.
    """
    travel = speed * dt
    kmh = speed / KM_H
    notes = []
    spacing = ray_spacing(tire, grid_points)
    if travel > MAX_RAYS_PER_STEP * spacing * (1 + 1e-9):
        notes.append(
            f"dt = {dt:g} s at {kmh:.4g} km/h moves the road {travel * 1e3:.3g} mm per step, more than one "
            f"grid-ray spacing at the road (R_t 2π/M = {spacing * 1e3:.3g} mm, M = {grid_points}); accuracy "
            f"only: the force history is coarser in time than the contact grid in space "
            f"(dt <= {spacing / speed:.3g} s keeps them alike)"
        )
    feature = shortest_feature(road)
    if feature is not None:
        length, what = feature
        steps = length / travel
        if steps < NYQUIST_STEPS_ACROSS_FEATURE:
            raise ParameterError(
                f"dt = {dt:g} s at {kmh:.4g} km/h moves the road {travel * 1e3:.3g} mm per step: only {steps:.2g} "
                f"steps across the road's shortest feature ({what} {length * 1e3:.3g} mm); the force history "
                f"cannot show it with fewer than {NYQUIST_STEPS_ACROSS_FEATURE} (Nyquist): need dt <= "
                f"{length / (NYQUIST_STEPS_ACROSS_FEATURE * speed):.3g} s, and <= "
                f"{length / (MIN_STEPS_ACROSS_FEATURE * speed):.3g} s for {MIN_STEPS_ACROSS_FEATURE} steps across it"
            )
        if steps < MIN_STEPS_ACROSS_FEATURE * (1 - 1e-9):
            notes.append(
                f"dt = {dt:g} s at {kmh:.4g} km/h gives {steps:.3g} steps across the road's shortest feature "
                f"({what} {length * 1e3:.3g} mm); accuracy only: {MIN_STEPS_ACROSS_FEATURE} steps across it "
                f"need dt <= {length / (MIN_STEPS_ACROSS_FEATURE * speed):.3g} s"
            )
    return notes


def _require_density(tire: Tire) -> None:
    """Refuse a ring without a mass density, which a rotating ring needs (its inertia and centrifugal terms)."""
    if tire.ring.density is None:
        raise ParameterError(
            "Ring.density = None kg/m^3: a rotating ring needs its mass density (ρ, docs/model.md §12)"
        )


def check_speed(tire: Tire, speed: float, *, radius: float, hoop_tension_choice: str = "consistent") -> Any:
    """The critical speed of ``tire`` (CriticalSpeed or None) after checking the road speed ``speed`` [m/s].

    Raises
    ------
    ParameterError
        No density; the speed at or beyond the critical speed (no steady rolling solution), or, with the
        "consistent" hoop tension, beyond the speed at which the ring has no steady centrifugal expansion.

    Warns
    -----
    ModelValidityWarning
        Above NEAR_CRITICAL of the critical speed.
    """
    from .solvers.modal import critical_speed

    _require_density(tire)
    if hoop_tension_choice not in HOOP_TENSIONS:
        raise ParameterError(
            f"hoop_tension = {hoop_tension_choice!r}: must be one of {', '.join(map(repr, HOOP_TENSIONS))}"
        )
    omega = ring_speed(speed, radius)
    hoop_tension(tire, Rotation(speed=omega, hoop_tension=hoop_tension_choice))  # the breathing limit, if any
    crit = critical_speed(tire, hoop_tension=hoop_tension_choice, radius=radius)  # its own cut-off rule
    return check_against_critical(speed, radius, crit, hoop_tension_choice)


def check_against_critical(speed: float, radius: float, crit: Any, hoop_tension_choice: str) -> Any:
    """``crit`` (a CriticalSpeed at ``radius``, or None) after refusing the road speed ``speed`` [m/s] at or beyond
    it and warning above NEAR_CRITICAL of it (:func:`check_speed`, for a caller that has the critical speed)."""
    if crit is None:
        return None
    omega = ring_speed(speed, radius)
    text = (
        f"{speed / KM_H:.4g} km/h ({speed:.4g} m/s, Ω = {omega:.4g} rad/s at rolling radius {radius:.4g} m) vs the "
        f"critical speed {crit.speed / KM_H:.4g} km/h (n = {crit.n}, hoop_tension = {hoop_tension_choice!r}, same radius)"
    )
    if speed >= crit.speed:
        raise ParameterError(
            f"speed {text}: beyond the critical speed the steady rolling solution does not exist (a space-fixed "
            "frequency has passed zero: a standing wave, docs/model.md §12.4)"
        )
    if speed > NEAR_CRITICAL * crit.speed:
        warnings.warn(
            f"speed {text}: above {NEAR_CRITICAL:.0%} of it the response grows towards a standing wave and the "
            "linearised ring is at the edge of its validity",
            ModelValidityWarning,
            stacklevel=2,
        )
    return crit


def default_start(tire: Tire, road: Any, deflection: float) -> float:
    """Road shift at t = 0 [m]: the obstacle START_CHORDS half chords √(2R_tδ − δ²) ahead of the hub, plus
    half its base, so that the run starts from a contact the obstacle does not touch."""
    r_t = tire.outer_radius
    chord = math.sqrt(max(2 * r_t * deflection - deflection**2, 0.0))
    base = getattr(road, "base_width", 0.0) or 0.0
    return START_CHORDS * chord + 0.5 * base


@dataclass(frozen=True)
class RollPlan:
    """The numbers of a roll: speed, rolling radius, deflection, road start and travel, time step, checks.

    ``speed`` [m/s] > 0 towards +x; ``omega`` = −speed/rolling_radius [rad/s]; ``start`` [m] the road shift at
    t = 0 (an obstacle at road x = p is at hub x = p + start − V t); ``duration`` [s]; ``dt`` [s] and
    ``dt_source`` ("rule" or "given"); ``critical`` the CriticalSpeed (or None) at the same radius and
    hoop tension; ``notes`` the accuracy warnings given.
    """

    speed: float
    rolling_radius: float
    hoop_tension: str
    deflection: float
    start: float
    duration: float
    dt: float
    dt_source: str
    harmonics: int
    grid_points: int
    critical: Any
    notes: tuple[str, ...] = ()

    @property
    def omega(self) -> float:
        """Ring angular speed Ω = −V/r [rad/s] (rolling towards +x)."""
        return ring_speed(self.speed, self.rolling_radius)

    @property
    def rotation(self) -> Rotation:
        return Rotation(speed=self.omega, hoop_tension=self.hoop_tension)

    @property
    def distance(self) -> float:
        """Road travel V × duration [m]."""
        return self.speed * self.duration

    def road_shift(self, t: ArrayLike) -> NDArray[np.float64]:
        """Road shift start − V t [m] at times t [s] (the RoadContact convention)."""
        return self.start - self.speed * np.asarray(t, dtype=float)

    def speed_dict(self) -> dict[str, float]:
        return {
            "m_s": self.speed,
            "km_h": self.speed / KM_H,
            "omega_rad_s": self.omega,
            "rolling_radius_m": self.rolling_radius,
        }

    def solve_kwargs(self, road: Any) -> dict[str, Any]:
        """Keyword arguments of :func:`~ringtire.solvers.dynamic.solve_dynamic` besides tire and excitation."""
        from .solvers.dynamic import RoadContact

        return {
            "t_end": self.duration,
            "dt": self.dt,
            "harmonics": self.harmonics,
            "grid_points": self.grid_points,
            "initial": "static",
            "rotation": self.rotation,
            "contact": RoadContact(road=road, deflection=self.deflection, travel_speed=self.speed, start=self.start),
        }


def plan_roll(
    tire: Tire,
    road: Any,
    *,
    speed: float,
    deflection: float,
    harmonics: int = 64,
    grid_points: int | None = None,
    hoop_tension_choice: str = "consistent",
    dt: float | None = None,
    start: float | None = None,
    duration: float | None = None,
    distance: float | None = None,
    radius: float | None = None,
) -> RollPlan:
    """Check a roll and fill in its defaults (module docstring); warnings as ModelValidityWarning.

    Parameters
    ----------
    speed
        Road speed V [m/s] > 0 (towards +x).
    deflection
        Axle deflection δ [m] (fixed during the run).
    harmonics, grid_points
        Cut-off harmonic N and quadrature grid M (default 8 (N + 1)).
    hoop_tension_choice
        Centrifugal hoop tension, "none" | "free-ring" | "consistent" (docs/model.md §12.3).
    dt
        Time step [s]; default :func:`default_time_step`.
    start
        Road shift at t = 0 [m]; default :func:`default_start`.
    duration, distance
        Simulated time [s] or road travel [m] (at most one); default distance 2 × start (the obstacle from
        ahead of the contact to as far behind it).
    radius
        Rolling radius [m]; default R_t − δ.
    """
    from .solvers.static import harmonics_grid_size

    if tire.tread is None:
        raise ParameterError("a roll over a road needs the laminated ring: a tire with a tread (Ch. 4)")
    if not (isinstance(speed, (int, float)) and speed > 0 and math.isfinite(speed)):
        raise ParameterError(f"speed = {speed!r} m/s: a roll needs a finite road speed > 0 (rolling towards +x)")
    if duration is not None and distance is not None:
        raise ParameterError("give the duration (s) or the distance (m) of a roll, not both")
    m = harmonics_grid_size(int(harmonics), grid_points)
    r = rolling_radius(tire, deflection) if radius is None else float(radius)
    crit = check_speed(tire, speed, radius=r, hoop_tension_choice=hoop_tension_choice)
    x0 = default_start(tire, road, deflection) if start is None else float(start)
    if duration is None:
        travel = distance if distance is not None else 2 * abs(x0)
        if not (travel > 0):
            raise ParameterError(f"distance = {travel!r} m: a roll needs a road travel > 0 (give distance or start)")
        duration = travel / speed
    source = "given"
    if dt is None:
        dt, source = default_time_step(tire, road, speed, m), "rule"
    if not (dt > 0 and math.isfinite(dt)):
        raise ParameterError(f"dt = {dt!r} s: must be a finite time step > 0")
    if dt > duration:
        raise ParameterError(f"dt = {dt:g} s: longer than the run ({duration:g} s)")
    if duration / dt > MAX_ROLL_STEPS:
        raise ParameterError(f"dt = {dt:g} s over {duration:g} s: {duration / dt:.3g} steps, more than the "
                             f"{MAX_ROLL_STEPS} of a roll; give a shorter distance or duration, or a longer step")  # fmt: skip
    notes = tuple(time_step_rules(tire, road, speed, dt, m))
    for note in notes:
        warnings.warn(note, ModelValidityWarning, stacklevel=2)
    return RollPlan(
        speed=float(speed),
        rolling_radius=r,
        hoop_tension=hoop_tension_choice,
        deflection=float(deflection),
        start=x0,
        duration=float(duration),
        dt=float(dt),
        dt_source=source,
        harmonics=int(harmonics),
        grid_points=m,
        critical=crit,
        notes=notes,
    )


def roll(tire: Tire, road: Any, plan: RollPlan, *, progress: bool | None = None) -> Any:
    """Run the planned roll: :func:`~ringtire.solvers.dynamic.solve_dynamic` with the road contact, no loads."""
    from .excitations import Constant, Forcing
    from .solvers.dynamic import solve_dynamic

    return solve_dynamic(tire, Forcing((), Constant(value=0.0)), **plan.solve_kwargs(road), progress=progress)


def quasi_static_reference(
    tire: Tire, road: Any, plan: RollPlan, t: ArrayLike, *, points: int = QUASI_STATIC_POINTS
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The quasi-static pass (Ch. 4, no rotation) at the road shifts of the roll: (times, shifts, forces).

    At most ``points`` of the times ``t`` are used (evenly, both ends kept); ``forces`` (k, 2) are the road's
    (F_x, F_z) on the tire [N], which the hub carries in statics.
    """
    from .contact import cleat_pass

    tt = np.asarray(t, dtype=float)
    idx = np.unique(np.linspace(0, tt.size - 1, min(points, tt.size)).round().astype(int))
    shifts = plan.road_shift(tt[idx])
    if road is None:
        from .roads import Flat

        road = Flat()
    results = cleat_pass(
        tire, road, shifts, deflection=plan.deflection, harmonics=plan.harmonics, grid_points=plan.grid_points
    )
    return tt[idx], shifts, np.array([r.force for r in results], dtype=float)


def steady_rolling_arcs(
    tire: Tire,
    omegas: ArrayLike,
    *,
    deflection: float,
    hoop_tension_choice: str = "consistent",
    harmonics: int = 32,
    progress: bool | None = None,
) -> tuple[list[tuple[float, float] | None], NDArray[np.float64]]:
    """Collapsed arc [rad] and contact length [m] of the steady rolling contact on a flat road, per Ω.

    The input of the partial-foundation Campbell diagram (Fig. 26 → Fig. 27). One arc per speed (the
    first, if the contact collapses the foundation in several arcs); None where nothing collapses. Where
    the joint active set ("lcp") cycles, the P-controller ("feedback") is used, as the solver advises.
    """
    from .contact import solve_contact

    om = np.atleast_1d(np.asarray(omegas, dtype=float))
    bar = progress_bar(om.size, progress, unit="speed", desc="ringtire steady rolling", auto_from=20)
    arcs: list[tuple[float, float] | None] = []
    lengths = []
    try:
        for w in om:
            rot = None if w == 0 else Rotation(speed=float(w), hoop_tension=hoop_tension_choice)
            try:
                res = solve_contact(tire, deflection=deflection, harmonics=harmonics, rotation=rot)
            except ConvergenceError:  # the joint active set can cycle; the solver's advice is the P-controller
                res = solve_contact(tire, deflection=deflection, harmonics=harmonics, rotation=rot, method="feedback")
            arcs.append(tuple(res.collapsed_arcs[0]) if res.collapsed_arcs else None)
            lengths.append(res.contact_length)
            if bar is not None:
                bar.update()
    finally:
        if bar is not None:
            bar.close()
    return arcs, np.array(lengths)


# ------------------------------------------------------------------------------------ speed sweeps
#: Harmonics of the partial-foundation Campbell diagram by default: its companion eigenproblem has
#: 2 (3 + 6N) unknowns and couples every harmonic, so N = 8 keeps 60 speeds to a few seconds; the
#: flexural modes n <= 6 of interest below ~500 Hz are then represented (their coupling to n > 8 is lost).
PARTIAL_HARMONICS = 8
#: Harmonics of the steady rolling contacts that give the partial foundation's collapsed arc.
ARC_HARMONICS = 32
#: Highest frequency kept in the partial Campbell diagram [Hz].
PARTIAL_MAX_FREQUENCY = 500.0


@dataclass(frozen=True, eq=False)
class SpeedSweep:
    """Damped frequencies and critical speeds of a tire against road speed (``ringtire campbell``).

    ``speeds`` [m/s] (rolling towards +x, Ω = −V/``radius``); ``campbell`` the uniform-foundation diagram
    (:class:`~ringtire.solvers.modal.Campbell`); ``critical`` the critical speed with ``hoop_tension`` and
    ``critical_no_centrifugal`` with "none" (both at ``radius``, or None). With the partial foundation:
    ``partial`` (:class:`~ringtire.solvers.partial.PartialCampbell`), the steady-rolling ``arcs`` [rad] and
    ``contact_lengths`` [m] per speed, ``partial_critical`` (with the arc at the lowest speed,
    ``partial_arc``, searched up to ``partial_search`` rad/s) and ``excitable`` wave numbers per speed.
    """

    speeds: NDArray[np.float64]
    radius: float
    hoop_tension: str
    campbell: Any
    critical: Any
    critical_no_centrifugal: Any
    critical_harmonics: int
    partial: Any = None
    arcs: tuple[Any, ...] = ()
    contact_lengths: NDArray[np.float64] | None = None
    partial_critical: Any = None
    partial_arc: tuple[float, float] | None = None
    partial_search: float | None = None
    partial_harmonics: int | None = None
    excitable: tuple[NDArray[np.int_], ...] = ()

    @property
    def omegas(self) -> NDArray[np.float64]:
        return -self.speeds / self.radius

    def flexural_pairs(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Forward and backward wave of each (speed, n)'s lowest pair [Hz] (:meth:`Campbell.flexural_pairs`)."""
        return self.campbell.flexural_pairs()


def campbell_sweep(
    tire: Tire,
    speeds: ArrayLike,
    *,
    radius: float,
    hoop_tension_choice: str = "consistent",
    harmonics: int = 10,
    partial_deflection: float | None = None,
    partial_harmonics: int = PARTIAL_HARMONICS,
    arc_harmonics: int = ARC_HARMONICS,
    progress: bool | None = None,
) -> SpeedSweep:
    """The uniform-foundation Campbell diagram at road speeds ``speeds`` [m/s] and both critical speeds.

    With ``partial_deflection`` [m] (a unilateral foundation: collapsible, tensionless or bilinear, with a tread), also the partial,
    space-fixed foundation whose collapsed arc at each speed is that of the steady rolling contact on a flat
    road at this deflection (Fig. 26 → Figs. 27-29), its critical speed and the excitable modes
    (:func:`~ringtire.solvers.partial.excitable_modes`).
    """
    from .solvers.modal import campbell, critical_speed

    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    if not (np.all(np.isfinite(v)) and np.all(v >= 0)):
        raise ParameterError(f"speeds = {v.tolist()!r} m/s: must be finite and >= 0 (rolling towards +x)")
    _require_density(tire)
    om = ring_speed(v, radius)
    diagram = campbell(tire, om, harmonics=harmonics, hoop_tension=hoop_tension_choice)
    crit = critical_speed(tire, hoop_tension=hoop_tension_choice, radius=radius)  # the one cut-off rule
    crit_none = critical_speed(tire, hoop_tension="none", radius=radius)
    n_crit = crit.harmonics if crit is not None else CRITICAL_HARMONICS
    out = SpeedSweep(v, radius, hoop_tension_choice, diagram, crit, crit_none, n_crit)
    if partial_deflection is None:
        return out
    from dataclasses import replace

    from .solvers.partial import excitable_modes, partial_campbell, partial_critical_speed

    if not tire.foundation.unilateral:
        raise ParameterError(
            f"the partial foundation needs a unilateral foundation (collapsible, tensionless, or bilinear with "
            f"k_r_compression < k_r; Foundation.kind = {tire.foundation.kind!r}: nothing collapses under the contact)"
        )
    arcs, lengths = steady_rolling_arcs(
        tire,
        om,
        deflection=partial_deflection,
        hoop_tension_choice=hoop_tension_choice,
        harmonics=arc_harmonics,
        progress=progress,
    )
    part = partial_campbell(
        tire,
        om,
        arcs,
        harmonics=partial_harmonics,
        hoop_tension=hoop_tension_choice,
        max_frequency=PARTIAL_MAX_FREQUENCY,
    )
    search = 2 * float(np.abs(om).max()) if np.any(om) else 1.0
    if hoop_tension_choice == "consistent":
        from .model.ring import section_constants

        c = section_constants(tire.ring)
        search = min(search, 0.999 * math.sqrt((c.D_m / tire.ring.radius + tire.foundation.k_r) / c.m0))
    arc0 = arcs[int(np.argmin(v))]
    p_crit = partial_critical_speed(
        tire, arc0, harmonics=partial_harmonics, hoop_tension=hoop_tension_choice, max_speed=search, radius=radius
    )
    excitable = tuple(excitable_modes(part, lengths, radius=radius)) if np.all(lengths > 0) else ()
    return replace(
        out,
        partial=part,
        arcs=tuple(arcs),
        contact_lengths=lengths,
        partial_critical=p_crit,
        partial_arc=arc0,
        partial_search=search,
        partial_harmonics=int(partial_harmonics),
        excitable=excitable,
    )
