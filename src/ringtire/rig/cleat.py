"""The ``cleat`` rig test (SAE J2730 style): the axle held at constant height, a cleat rolled over at several
speeds, the axle force histories and their spectra; and the same run by the rigid ring, docs/model.md §22.7.

The flexible ring rolls with :func:`ringtire.rolling.roll` (its checks and time-step rule) at the deflection
that carries ``load`` on the flat road. The rigid ring (:class:`~ringtire.rigidring.RigidRing`) rolls on the
effective road of the two-cam model (:mod:`ringtire.enveloping`) at the same times and deflection, and, when
the envelope test passed the same obstacle at the same load, also on the **measured** effective road of that
pass: w(x) = δ(F_z,qs(x)) − δ0 (δ(F) the inverse of the rigid ring's vertical curve) and β(x) = −F_x,qs/F_z,qs,
the road on which the rigid ring reproduces the ring's quasi-static pass exactly. The difference between the
two rigid-ring runs is the two-cam model's error; the rest, against the ring, is what the reduction drops
(the flexural modes, the rotation's terms, a nonlinear foundation's change of stiffness). The
spectra are |F(f)| = |Σ (F(t_j) − F(t_0)) e^{−2πi f t_j}| Δt [N s] (the force change's Fourier transform
over the run, no window: the run starts and ends at rest on the flat road).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..contact import solve_contact
from ..exceptions import ParameterError
from ..params import Tire
from ..rigidring import RigidRing
from ..rolling import KM_H, plan_roll, roll
from .envelope import EnvelopeTest

__all__ = ["CleatRun", "CleatTest", "cleat_test", "spectrum", "DEFAULT_SPEEDS_KMH"]

#: Speeds of the test by default [km/h].
DEFAULT_SPEEDS_KMH = (20.0, 40.0, 60.0)
#: Points across a cam for the rigid ring's effective road (a cleat's corners are breakpoints, so a rectangular
#: or triangular cleat is exact on any grid; a round cleat's top is met to ~0.3 % of its height on 41).
CAM_SAMPLES = 41


def spectrum(t: NDArray[np.float64], f: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(frequency [Hz], |F(f)| [N s]) of the change f − f[0] of a uniformly sampled history."""
    dt = float(t[1] - t[0])
    return np.fft.rfftfreq(t.size, dt), np.abs(np.fft.rfft(f - f[0])) * dt


@dataclass(frozen=True, eq=False)
class CleatRun:
    """One speed [m/s]: times [s], obstacle positions in the hub frame [m], the ring's axle F_x, F_z [N] and,
    when reduced, the rigid ring's; the wall-clock seconds of each run."""

    speed: float
    t: NDArray[np.float64]
    position: NDArray[np.float64]
    force_x: NDArray[np.float64]
    force_z: NDArray[np.float64]
    rigid_force_x: NDArray[np.float64] | None
    rigid_force_z: NDArray[np.float64] | None
    seconds: float
    rigid_seconds: float | None
    measured_road_force_x: NDArray[np.float64] | None = None
    measured_road_force_z: NDArray[np.float64] | None = None

    def peaks(self) -> dict[str, float]:
        """Peak axle forces [N]: max F_z, min F_x (the backward peak), max F_x; the rigid ring's on the two-cam
        road (``rigid_*``) and on the measured effective road (``measured_road_*``) when run."""
        out = {}
        for prefix, fx, fz in (("", self.force_x, self.force_z), ("rigid_", self.rigid_force_x, self.rigid_force_z),
                               ("measured_road_", self.measured_road_force_x, self.measured_road_force_z)):  # fmt: skip
            if fx is not None and fz is not None:
                out |= {f"{prefix}force_z_max": float(fz.max()), f"{prefix}force_x_min": float(fx.min()),
                        f"{prefix}force_x_max": float(fx.max())}  # fmt: skip
        return out

    def to_dict(self) -> dict[str, Any]:
        freq, fz = spectrum(self.t, self.force_z)
        doc: dict[str, Any] = {
            "speed_km_h": self.speed / KM_H, "t": self.t.tolist(), "position": self.position.tolist(),
            "force_x": self.force_x.tolist(), "force_z": self.force_z.tolist(), "peaks": self.peaks(),
            "spectrum": {"frequency_hz": freq.tolist(), "force_z": fz.tolist(),
                         "force_x": spectrum(self.t, self.force_x)[1].tolist()},
            "seconds": self.seconds,
        }  # fmt: skip
        if self.rigid_force_z is not None and self.rigid_force_x is not None:
            doc["rigid"] = {"force_x": self.rigid_force_x.tolist(), "force_z": self.rigid_force_z.tolist(),
                            "spectrum_force_z": spectrum(self.t, self.rigid_force_z)[1].tolist(),
                            "seconds": self.rigid_seconds}  # fmt: skip
        if self.measured_road_force_z is not None and self.measured_road_force_x is not None:
            doc["rigid_measured_road"] = {"force_x": self.measured_road_force_x.tolist(),
                                          "force_z": self.measured_road_force_z.tolist()}  # fmt: skip
        return doc


@dataclass(frozen=True, eq=False)
class CleatTest:
    """The runs, the load [N] and the deflection [m] it was carried at, and the cleat."""

    road: Any
    load: float
    deflection: float
    runs: tuple[CleatRun, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"load": self.load, "deflection": self.deflection, "road": getattr(self.road, "label", str(self.road)),
                "runs": [r.to_dict() for r in self.runs]}  # fmt: skip


def rigid_run(
    model: RigidRing, cams: Any, road: Any, t: NDArray[np.float64], shift: NDArray[np.float64], deflection: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rigid ring's axle (F_x, F_z) [N] at times t with the road shifted by ``shift`` [m] (hub at x = 0)."""
    w, beta = cams.effective(road, -shift, samples=CAM_SAMPLES)
    hist = model.simulate(t, w, deflection=deflection, road_slope=beta)
    return hist.force_x, hist.force_z


def measured_effective_road(
    model: RigidRing, quasi_static: Any, shift: NDArray[np.float64], deflection: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(w, β) [m, -] of the measured effective road of an envelope pass ``quasi_static`` at road shifts ``shift``
    [m] for the rigid ring at axle deflection δ0 = ``deflection`` [m]: w = δ(F_z,qs) − δ0, β = −F_x,qs/F_z,qs
    (the pass interpolated linearly; flat beyond its ends)."""
    fz = np.interp(shift, quasi_static.position, quasi_static.force_z)
    beta = -np.interp(shift, quasi_static.position, quasi_static.force_x) / fz
    return np.array([model.deflection_at(float(f)) for f in fz]) - deflection, beta


def measured_road_run(
    model: RigidRing, quasi_static: Any, t: NDArray[np.float64], shift: NDArray[np.float64], deflection: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rigid ring's axle (F_x, F_z) [N] on :func:`measured_effective_road` at times t [s]."""
    w, beta = measured_effective_road(model, quasi_static, shift, deflection)
    hist = model.simulate(t, w, deflection=deflection, road_slope=beta)
    return hist.force_x, hist.force_z


def cleat_test(
    tire: Tire,
    road: Any,
    *,
    load: float,
    speeds: Any = tuple(v * KM_H for v in DEFAULT_SPEEDS_KMH),
    harmonics: int = 32,
    grid_points: int | None = None,
    hoop_tension: str = "consistent",
    rigid: RigidRing | None = None,
    envelope: EnvelopeTest | None = None,
    half_length: float | None = None,
) -> CleatTest:
    """Roll over ``road`` at each speed [m/s] at the deflection carrying ``load`` [N].

    With ``rigid``, ``envelope`` and ``half_length`` (the contact half length a [m] at the load, which scales
    the cams' spacing) the rigid ring runs the same test on the two-cam road, and on the measured effective
    road when the envelope test has a pass over ``road`` at ``load``.

    Raises
    ------
    ParameterError
        As :func:`~ringtire.rolling.plan_roll` (no tread or density, a speed beyond the critical one) and
        :func:`~ringtire.contact.solve_contact`; a rigid ring without its envelope and half length.
    """
    if rigid is not None and (envelope is None or half_length is None):
        raise ParameterError("cleat_test: the rigid ring needs the envelope test and the half contact length")
    delta = solve_contact(tire, None, load=float(load), harmonics=harmonics, grid_points=grid_points).deflection
    runs = []
    for v in np.atleast_1d(np.asarray(speeds, dtype=float)):
        plan = plan_roll(tire, road, speed=float(v), deflection=delta, harmonics=harmonics, grid_points=grid_points,
                         hoop_tension_choice=hoop_tension)  # fmt: skip
        start = time.perf_counter()
        res = roll(tire, road, plan, progress=False)
        seconds = time.perf_counter() - start
        hub = res.hub_force
        fx = fz = rigid_seconds = mx = mz = None
        if rigid is not None:
            pae, pbe, ce, pls = envelope.parameters  # type: ignore[union-attr]
            r0 = rigid.unloaded_radius
            from ..enveloping import TwoCam

            cams = TwoCam(half_length=pae * r0, height=pbe * r0, order=ce, spacing=pls * half_length)  # type: ignore[operator]
            start = time.perf_counter()
            fx, fz = rigid_run(rigid, cams, road, res.t, plan.road_shift(res.t), delta)
            rigid_seconds = time.perf_counter() - start
            measured = envelope.find(road, float(load))  # type: ignore[union-attr]
            if measured is not None:
                mx, mz = measured_road_run(rigid, measured, res.t, plan.road_shift(res.t), delta)
        runs.append(CleatRun(speed=float(v), t=res.t, position=plan.road_shift(res.t), force_x=hub[:, 0],
                             force_z=hub[:, 1], rigid_force_x=fx, rigid_force_z=fz, seconds=seconds,
                             rigid_seconds=rigid_seconds, measured_road_force_x=mx,
                             measured_road_force_z=mz))  # fmt: skip
    return CleatTest(road=road, load=float(load), deflection=delta, runs=tuple(runs))
