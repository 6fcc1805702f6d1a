"""The contact result: the laminated ring pressed onto a road at one axle deflection, Ch. 4.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..model import harmonics
from ..params import Tire
from ..schema import Output, derived, output
from .result_common import ARCS, BETA, SUMMARY, THETA, U_R, U_THETA, XZ
from .static_result import StaticResult

__all__ = ["ContactResult"]


def _per_ray(unit: str, description: str, **meta: Any) -> dict[str, Any]:
    """The :func:`~ringtire.schema.output` metadata of a float array with one value per radial ray, i.e. per
    point of the quadrature grid θ (shape ``("M",)``)."""
    return output(unit, description, store="array", dtype="float", shape=("M",), **meta)


@dataclass(frozen=True, eq=False)
class ContactResult:
    """Contact of the laminated ring with a road at one axle deflection, Ch. 4.

    Attributes
    ----------
    static
        The ring's static solution under the contact pressure (:class:`~ringtire.solvers.results.StaticResult`):
        displacements, the foundation state, the hub force.
    road
        The road.
    deflection
        Axle deflection δ [m]: the road's nominal plane lies at z = −(R_t − δ).
    pressure_force
        Contact force per radian P [N/rad] on :attr:`theta` (compressive positive; 0 off the contact).
    gap
        Gap g [m] on :attr:`theta` (inf outside the contact window).
    road_distance
        ρ_road, the distance from the hub to the road along each ray [m] (inf where the ray misses it).
    method
        ``"lcp"`` or ``"feedback"``.
    iterations
        Set updates (lcp) or pressure updates (feedback).
    residual_history
        Per iteration: switched grid points (lcp) or the relative pressure change (feedback).
    """

    static: StaticResult = field(metadata=output("", "the ring's static solution", store="result", document=False))
    road: Any = field(metadata=output("SI (the [road] table of the case file)", "the road, as a [road] table",
                                      store="road"))  # fmt: skip
    deflection: float = field(
        metadata=output("m", "axle deflection: the road's nominal plane lies at z = -(R_t - deflection), R_t the "
                        "tread radius", kind="real")
    )  # fmt: skip
    pressure_force: NDArray[np.float64] = field(
        metadata=_per_ray("N/rad", "contact force per radian P on theta (radial, compressive positive)")
    )
    gap: NDArray[np.float64] = field(
        metadata=_per_ray("m", "gap between the tread surface and the road along each ray; null outside the contact "
                          "window", finite=False)
    )  # fmt: skip
    road_distance: NDArray[np.float64] = field(
        metadata=_per_ray("m", "distance hub-road along each radial ray (inf where the ray misses it)", finite=False,
                          document=False)
    )  # fmt: skip
    method: str = field(metadata=output("", "contact method: lcp or feedback", kind="text"))
    iterations: int = field(metadata=output("-", "set updates (lcp) or pressure updates (feedback)", kind="count"))
    residual_history: tuple[float, ...] = field(
        default=(),
        metadata=output("-", "per iteration: switched grid points (lcp) or relative pressure change (feedback)",
                        kind="numbers"),
    )  # fmt: skip
    timings: dict[str, float] = field(
        default_factory=dict, metadata=output("s", "wall-clock time of the solution's stages", kind="seconds")
    )

    #: The derived keys of the result's documents.
    OUTPUTS: ClassVar[dict[str, Output]] = {
        "harmonics": derived("-", "cut-off harmonic N", lambda r: r.static.harmonics, sidecar=True, dim="N+1",
                             offset=1),
        "grid_points": derived("-", "points M of the quadrature grid", lambda r: int(r.theta.size), sidecar=True,
                               dim="M"),
        "summary": derived(SUMMARY, "key numbers of the contact", sidecar=True),
        "force": derived("N", "reaction of the road on the tire {x: forward, z: up}; z > 0 is the vertical load "
                         "carried", form=XZ),
        "hub_force": derived("N", "force of the foundation on the hub {x, z}; equals force in statics", form=XZ),
        "contact_length": derived("m", "length of the contact patch along the road, between its outermost edges"),
        "contact_edges": derived("m", "road x of the rear and the front edge of the contact patch"),
        "peak_pressure": derived("Pa", "largest contact pressure"),
        "collapsed_arcs": derived("rad", ARCS),
        "pressure": derived({"x": "m", "p": "Pa"}, "contact pressure along the road: road coordinate x (hub at "
                            "x = 0, forward) and p, over the contact window in order of x (0 outside the contact)",
                            lambda r: dict(zip(("x", "p"), r.pressure(), strict=True))),
        "theta": derived("rad", "quadrature grid, " + THETA.removeprefix("result grid, ")),
        "u_r": derived("m", U_R, lambda r: r.static.u_r),
        "u_theta": derived("m", U_THETA, lambda r: r.static.u_theta),
        "beta": derived("rad", BETA, lambda r: r.static.beta),
        "tread_displacement": derived("m", "radial displacement of the tread surface, u_r - P/K_t"),
    }  # fmt: skip

    @property
    def tire(self) -> Tire:
        return self.static.tire

    @property
    def theta(self) -> NDArray[np.float64]:
        """The quadrature grid [rad]."""
        return self.static.theta

    @property
    def in_contact(self) -> NDArray[np.bool_]:
        """Grid points that carry pressure."""
        return self.pressure_force > 0

    @property
    def force(self) -> tuple[float, float]:
        """(F_x, F_z) [N]: the road's reaction on the tire (F_z > 0 is the vertical load carried).

        ∫ P (−e_r) dθ with e_r = (sin θ, −cos θ): F_x = −∫ P sin θ dθ, F_z = ∫ P cos θ dθ (docs/model.md §8).
        """
        p = self.pressure_force
        s, c = harmonics.grid_trig(p.size)
        wq = 2 * np.pi / p.size
        return float(-wq * np.sum(p * s)), float(wq * np.sum(p * c))

    @property
    def hub_force(self) -> tuple[float, float]:
        """Force (F_x, F_z) [N] of the foundation on the hub; equals :attr:`force` in statics."""
        return self.static.hub_force

    @property
    def collapsed_arcs(self) -> list[list[float]]:
        """Collapsed arcs of a unilateral foundation [rad]."""
        return self.static.collapsed_arcs

    def contact_points(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Road coordinates (x, z) [m] of the rays' road points, hub frame (x forward, z up)."""
        x, z = self._road_points()
        return x.copy(), z.copy()

    def _road_points(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """:meth:`contact_points`, computed once and kept read-only (the pressure and the edges read them)."""
        return self._once("_points", self._compute_points)

    def _compute_points(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        rho = np.where(np.isfinite(self.road_distance), self.road_distance, np.nan)
        theta = self.theta
        m = theta.size
        # On the quadrature grid (every solve's), its cached sines and cosines: np.sin and np.cos of the same values.
        s, c = harmonics.grid_trig(m) if np.array_equal(theta, harmonics.grid(m)) else (np.sin(theta), np.cos(theta))
        return rho * s, -rho * c

    def _once(self, name: str, compute: Any) -> Any:
        """``compute()`` the first time (a tuple), its arrays kept read-only on the (immutable) result and returned
        after."""
        value = self.__dict__.get(name)
        if value is None:
            value = compute()
            for a in value:
                if isinstance(a, np.ndarray):
                    a.flags.writeable = False
            object.__setattr__(self, name, value)
        return value

    def pressure(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Contact pressure along the road: road coordinate x [m] and p [Pa] over the contact window.

        p = P / (b ds/dθ), with s the arc length of the road traced by the rays; the window's points are
        returned in order of x (zeros outside the contact).
        """
        x, p = self._pressure()
        return x.copy(), p.copy()

    def _pressure(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """:meth:`pressure`, computed once and kept read-only (:attr:`peak_pressure` reads it too)."""
        return self._once("_pressure_along", self._compute_pressure)

    def _compute_pressure(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        # ds/dθ by central differences of the road points along the grid (zero outside the window; one-sided at the
        # grid's ends), on the window's points alone: np.gradient's differences, to the bit (compiled).
        x, p = self._road_outputs()[:2]
        order = np.argsort(x)
        return x[order], p[order]

    def _road_outputs(self) -> tuple[Any, ...]:
        """(the window's road x, its pressure in grid order, the first and the last grid point in contact or −1) of
        :func:`ringtire.engine.setsolve.road_outputs`, computed once (the pressure and the edges read them)."""
        return self._once("_outputs", self._compute_road_outputs)

    def _compute_road_outputs(self) -> tuple[Any, ...]:
        from ..engine.setsolve import road_outputs  # compiled; importing numba is kept out of `import ringtire`

        x, z = self._road_points()
        gap, force, x, z = (np.array(a, dtype=float, order="C") for a in (self.gap, self.pressure_force, x, z))
        return road_outputs(gap, force, float(self.tire.tread_stiffness), x, z, float(self.tire.ring.width))

    @property
    def contact_edges(self) -> tuple[float, float]:
        """Road coordinates (x_rear, x_front) [m] of the contact's outer edges.

        Placed at the zero crossings of φ = P/K_t − g (positive in contact, negative in the gap), linearly
        interpolated between grid points.
        """
        gap, force, k_t = self.gap, self.pressure_force, self.tire.tread_stiffness
        first, last = self._road_outputs()[2:]
        if first < 0:
            return (math.nan, math.nan)
        m = self.theta.size
        x, _ = self._road_points()

        def phi(j: int) -> Any:
            return force[j] / k_t - gap[j] if np.isfinite(gap[j]) else -np.inf

        def crossing(j_in: int, j_out: int) -> float:
            a, b = phi(j_in), phi(j_out % m)
            if not np.isfinite(b):
                return float(x[j_in])
            t = a / (a - b)
            return float(x[j_in] + t * (x[j_out % m] - x[j_in]))

        return crossing(first, first - 1), crossing(last, last + 1)

    @property
    def peak_pressure(self) -> float:
        """Largest contact pressure p [Pa] (0 without contact)."""
        p = self._pressure()[1]
        return float(p.max()) if p.size else 0.0

    @property
    def contact_length(self) -> float:
        """Length of the contact patch along the road [m] (between its outermost edges)."""
        a, b = self.contact_edges
        return float(abs(b - a))

    def tread_displacement(self) -> NDArray[np.float64]:
        """Radial displacement of the tread surface w − P/K_t on :attr:`theta` [m]."""
        return self.static.u_r - self.pressure_force / self.tire.tread_stiffness

    def summary(self) -> dict[str, Any]:
        """Key numbers, JSON-ready."""
        fx, fz = self.force
        hx, hz = self.hub_force
        a, b = self.contact_edges
        return {
            "deflection": self.deflection,
            "force": {"x": fx, "z": fz},
            "hub_force": {"x": hx, "z": hz},
            "contact_length": self.contact_length,
            "contact_edges": [a, b],
            "peak_pressure": self.peak_pressure,
            "collapsed_arcs": self.collapsed_arcs,
            "method": self.method,
            "iterations": self.iterations,
        }
