"""An in-plane rigid-ring tire (the MF-Swift structure), docs/model.md §22.4.

The belt is a rigid ring of mass m_b and spin inertia I_b on springs and dampers to the rim: translation
(c_b, k_b, the same fore/aft and vertically) and rotation (c_bθ, k_bθ). Between the belt and the road a
massless **residual spring** carries the contact force; it is nonlinear, chosen so that the belt spring and
the residual spring in series give the total load-deflection curve F(δ) = c1 δ + c2 δ² of the vertical rig
test (the Magic Formula's vertical form, as MF-Swift does), and it is tensionless (the tire lifts off).

The hub is fixed (the rig's constant axle height, or a clamped hub). The belt's vertical displacement z_b
(up) relative to the rim, the road height w under the contact and the axle deflection δ0 give the residual
deflection ρ_r = δ0 + w − z_b, the contact force F_r(ρ_r) ≥ 0 on the belt, and

    m_b z̈_b + k_b ż_b + c_b z_b = F_r(ρ_r),       axle force F_z = c_b z_b + k_b ż_b.

The contact is frictionless (as the ring model's): no tangential force, so the rotation mode and the
fore/aft translation are not excited by a flat or vertical road input.

The time loop (:func:`newmark_steps`) and the residual spring (:func:`residual_scalar`) are numba functions;
with ``NUMBA_DISABLE_JIT=1`` (or their ``py_func``) the same source runs interpreted, the tests' reference.

References
----------
.. [Pacejka2012] H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012, Ch. 9
   (the rigid-ring model, MF-Swift) and Sec. 4.3 (the Magic Formula's vertical force).
.. [Zegelaar1998] P. W. A. Zegelaar, The dynamic response of tyres to brake torque variations and road
   unevennesses, PhD diss., TU Delft, 1998 (the rigid-ring parameters from modal tests).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import ParameterError
from .jit import njit
from .params import spec, validate

__all__ = ["RigidRing", "RigidRingHistory", "newmark_steps", "residual_scalar"]

#: Newton iterations of a time step on the residual spring, and their tolerance relative to the deflection
#: (the residual force is smooth: 2-3 iterations reach it; 1e-11 δ is far below any force's resolution).
MAX_NEWTON, NEWTON_TOL = 30, 1e-11


@dataclass(frozen=True, kw_only=True)
class RigidRing:
    """The rigid-ring parameters (SI), docs/model.md §22.3. ``vertical_c1``, ``vertical_c2`` are the total
    vertical curve F = c1 δ + c2 δ²; the residual stiffness follows from it and ``belt_stiffness``."""

    unloaded_radius: float = field(metadata=spec("m", gt=0, symbol="R0"))
    belt_mass: float = field(metadata=spec("kg", gt=0, symbol="m_b"))
    belt_inertia: float = field(metadata=spec("kg m^2", gt=0, symbol="I_b"))
    belt_stiffness: float = field(metadata=spec("N/m", gt=0, symbol="c_b"))
    belt_damping: float = field(metadata=spec("N s/m", ge=0, symbol="k_b"))
    rotation_stiffness: float = field(metadata=spec("N m/rad", ge=0, symbol="c_bθ"))
    rotation_damping: float = field(metadata=spec("N m s/rad", ge=0, symbol="k_bθ"))
    vertical_c1: float = field(metadata=spec("N/m", gt=0, symbol="c1"))
    vertical_c2: float = field(metadata=spec("N/m^2", symbol="c2"))

    def __post_init__(self) -> None:
        validate(self)

    # ------------------------------------------------------------------------------- vertical statics
    def total_force(self, deflection: ArrayLike) -> NDArray[np.float64]:
        """The total vertical curve F(δ) = c1 δ + c2 δ² [N], 0 for δ <= 0."""
        d = np.maximum(np.asarray(deflection, dtype=float), 0.0)
        return self.vertical_c1 * d + self.vertical_c2 * d**2

    def residual_force(self, rho: ArrayLike) -> NDArray[np.float64]:
        """Residual spring force F_r(ρ_r) [N] with δ(F) − F/c_b = ρ_r (series with the belt spring): the root
        of (c2/c_b²) F² + (c1/c_b + 2 c2 ρ/c_b − 1) F + c1 ρ + c2 ρ² = 0 that vanishes with ρ; 0 for ρ <= 0.

        Raises
        ------
        ParameterError
            If the total curve is not softer than the belt spring (c1 >= c_b: no residual spring in series).
        """
        c1, c2, cb = self.vertical_c1, self.vertical_c2, self.belt_stiffness
        if not c1 < cb:
            raise ParameterError(
                f"vertical stiffness c1 = {c1:.6g} N/m >= the belt's translation stiffness c_b = {cb:.6g} N/m: "
                "no residual spring in series (docs/model.md §22.3)"
            )
        r = np.maximum(np.asarray(rho, dtype=float), 0.0)
        a = c2 / cb**2
        b = c1 / cb + 2 * c2 * r / cb - 1.0
        c = c1 * r + c2 * r**2
        disc = np.sqrt(np.maximum(b * b - 4 * a * c, 0.0))
        return np.where(a == 0, c / -b, 2 * c / (-b + disc))  # the small root, stable as a → 0

    def residual_stiffness(self, load: float) -> float:
        """Tangent residual stiffness dF_r/dρ_r [N/m] at ``load`` [N]: 1/(1/C_z − 1/c_b), C_z = c1 + 2 c2 δ."""
        delta = self.deflection_at(load)
        cz = self.vertical_c1 + 2 * self.vertical_c2 * delta
        return 1.0 / (1.0 / cz - 1.0 / self.belt_stiffness)

    def deflection_at(self, load: float) -> float:
        """Axle deflection δ [m] of the total curve carrying ``load`` [N]."""
        c1, c2 = self.vertical_c1, self.vertical_c2
        return load / c1 if c2 == 0 else (-c1 + math.sqrt(c1 * c1 + 4 * c2 * load)) / (2 * c2)

    def static_force(self, deflection: float) -> float:
        """Axle force [N] at axle deflection δ [m], solved through the two springs (z_b with c_b z_b = F_r)."""
        from scipy.optimize import brentq

        if deflection <= 0:
            return 0.0
        c1, c2, cb = self.vertical_c1, self.vertical_c2, self.belt_stiffness
        z = brentq(lambda zb: cb * zb - residual_scalar(deflection - zb, c1, c2, cb)[0], 0.0, deflection, xtol=1e-15)
        return cb * z

    # ------------------------------------------------------------------------------------ dynamics
    @property
    def translation_frequency(self) -> float:
        """Undamped frequency of the belt translation on a clamped hub, √(c_b/m_b)/2π [Hz]."""
        return math.sqrt(self.belt_stiffness / self.belt_mass) / (2 * math.pi)

    @property
    def rotation_frequency(self) -> float:
        """Undamped frequency of the belt rotation on a clamped hub, √(c_bθ/I_b)/2π [Hz]."""
        return math.sqrt(self.rotation_stiffness / self.belt_inertia) / (2 * math.pi)

    def hub_transmissibility(self, frequency: ArrayLike) -> NDArray[np.complex128]:
        """Axle force per unit force on the free belt (unloaded, clamped hub) at ``frequency`` [Hz] [-]:
        (c_b + iω k_b)/(c_b + iω k_b − ω² m_b)."""
        om = 2 * np.pi * np.asarray(frequency, dtype=float)
        spring = self.belt_stiffness + 1j * om * self.belt_damping
        return spring / (spring - om**2 * self.belt_mass)

    def simulate(
        self, t: ArrayLike, road_height: ArrayLike, *, deflection: float, road_slope: ArrayLike | None = None
    ) -> RigidRingHistory:
        """The constant-axle-height test: effective road height w(t) [m] and slope β(t) [-] under the contact
        at times t [s] (uniform), axle deflection δ0 [m]; the belt starts at rest in its static position on
        w(t0). The contact force F_r acts normal to the effective road: F_r on z_b and −β F_r on x_b (the
        small-slope form; the road pushes back where it rises ahead).

        Integration: the average-acceleration Newmark rule with a Newton iteration on the residual spring per
        step (unconditionally stable; second order in dt); x_b is linear and driven by −β F_r. The time loop
        is the compiled :func:`newmark_steps` over the pre-sampled road.
        """
        tt, w = np.asarray(t, dtype=float), np.asarray(road_height, dtype=float)
        beta = np.zeros_like(tt) if road_slope is None else np.asarray(road_slope, dtype=float)
        self.residual_force(0.0)  # refuses a curve stiffer than the belt
        if tt.ndim != 1 or tt.size < 2 or w.shape != tt.shape or beta.shape != tt.shape or not np.all(np.diff(tt) > 0):
            raise ParameterError("t, road_height, road_slope: need equal-length 1-D arrays, t increasing, >= 2 samples")
        f0 = self.static_force(deflection + float(w[0]))
        z, vz, x, vx = newmark_steps(
            float(tt[1] - tt[0]), self.belt_mass, self.belt_damping, self.belt_stiffness, self.vertical_c1,
            self.vertical_c2, float(deflection), np.ascontiguousarray(w), np.ascontiguousarray(beta), f0,
        )  # fmt: skip
        c, k = self.belt_stiffness, self.belt_damping
        return RigidRingHistory(t=tt, belt_z=z, belt_x=x, force_z=c * z + k * vz, force_x=c * x + k * vx)

    def residual_scalar(self, rho: float) -> tuple[float, float]:
        """(F_r, dF_r/dρ_r) at one residual deflection ρ [m] (:func:`residual_scalar`)."""
        return residual_scalar(float(rho), self.vertical_c1, self.vertical_c2, self.belt_stiffness)

    def to_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True, eq=False)
class RigidRingHistory:
    """A rigid-ring run: times ``t`` [s], the belt's ``belt_z`` (up) and ``belt_x`` (forward) [m] relative to
    the rim, and the axle force ``force_z``, ``force_x`` [N] (the belt's springs and dampers on the rim)."""

    t: NDArray[np.float64]
    belt_z: NDArray[np.float64]
    belt_x: NDArray[np.float64]
    force_z: NDArray[np.float64]
    force_x: NDArray[np.float64]


@njit(cache=True)
def residual_scalar(rho: float, c1: float, c2: float, cb: float) -> tuple[float, float]:
    """(F_r, dF_r/dρ_r) of the residual spring at ρ [m] for the total curve (c1, c2) in series with c_b: the
    root of :meth:`RigidRing.residual_force` and its implicit derivative −(∂G/∂ρ)/(∂G/∂F); (0, 0) for ρ <= 0."""
    if rho <= 0:
        return 0.0, 0.0
    a = c2 / (cb * cb)
    b = c1 / cb + 2 * c2 * rho / cb - 1.0
    c = c1 * rho + c2 * rho * rho
    f = c / -b if a == 0 else 2 * c / (-b + math.sqrt(max(b * b - 4 * a * c, 0.0)))
    return f, -(2 * c2 * f / cb + c1 + 2 * c2 * rho) / (2 * a * f + b)


@njit(cache=True)
def newmark_steps(dt, m, k, c, c1, c2, deflection, w, beta, f0):
    """Belt (z, ż, x, ẋ) [m, m/s] at the samples of w, β (module docstring, :meth:`RigidRing.simulate`):
    average-acceleration Newmark from the static state z = f0/c_b, x = −β0 f0/c_b, a Newton iteration on
    the residual spring per step (to :data:`NEWTON_TOL` of the deflection, at most :data:`MAX_NEWTON`)."""
    n = w.size
    z, vz, x, vx = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    z[0], x[0] = f0 / c, -beta[0] * f0 / c
    c4 = 4.0 / (dt * dt)
    lead = m * c4 + 2 * k / dt + c  # the step's effective stiffness without the residual spring
    az = ax = 0.0
    for i in range(1, n):
        z_p, vz_p = z[i - 1] + dt * vz[i - 1] + dt * dt / 4 * az, vz[i - 1] + dt / 2 * az
        zi = z[i - 1]
        for _ in range(MAX_NEWTON):
            fr, kr = residual_scalar(deflection + w[i] - zi, c1, c2, c)
            a_i = (zi - z_p) * c4
            dz = -(m * a_i + k * (vz_p + dt / 2 * a_i) + c * zi - fr) / (lead + kr)
            zi += dz
            if abs(dz) <= NEWTON_TOL * max(abs(zi), deflection):
                break
        az = (zi - z_p) * c4
        z[i], vz[i] = zi, vz_p + dt / 2 * az
        fx = -beta[i] * residual_scalar(deflection + w[i] - zi, c1, c2, c)[0]
        x_p, vx_p = x[i - 1] + dt * vx[i - 1] + dt * dt / 4 * ax, vx[i - 1] + dt / 2 * ax
        xi = (fx + m * c4 * x_p - k * (vx_p - 2 / dt * x_p)) / lead
        ax = (xi - x_p) * c4
        x[i], vx[i] = xi, vx_p + dt / 2 * ax
    return z, vz, x, vx
