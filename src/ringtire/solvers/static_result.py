"""The static result: a ring on its foundation under loads, Sec. 2.4.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..loads import resultant
from ..model import harmonics
from ..model.ring import PHI, UR, UT
from ..params import Tire
from ..schema import Output, derived, output
from .result_common import ARCS, BETA, SUMMARY, THETA, U_R, U_THETA, XZ, collapsed_arcs, edge_lever

__all__ = ["StaticResult", "spring_forces", "hub_resultant"]


def spring_forces(
    u: NDArray[np.float64],
    reduced: NDArray[np.bool_],
    k_r: Any,
    k_theta: Any,
    u0: Any,
    thickness: Any,
    retained: Any,
    rates: tuple[NDArray[np.float64], float, float] | None = None,
) -> NDArray[np.float64]:
    """The foundation's (tension, shear) [N/rad] on the grid from the fields u (..., M, 3) and the reduced set
    (..., M): K_r (w + u0), the law's ``retained`` part where reduced, and K_θ u_θ(R − h/2); with ``rates`` =
    (∂u/∂θ, C_Er Ω, C_Eθ Ω) a steadily rolling ring's damper forces too (:meth:`StaticResult.spring_force`).

    The constants are numbers, or arrays (..., 1) per leading index: a stack of designs at once. Compiled
    (:func:`ringtire.engine.statics.spring_rows`, which the static solver's own grid step uses).
    """
    from ..engine import statics  # compiled; importing numba is kept out of `import ringtire`

    lead, m = u.shape[:-2], u.shape[-2]
    designs = int(np.prod(lead))
    du, c_r, c_theta = (np.zeros((designs, m, 0)), 0.0, 0.0) if rates is None else rates
    constants = np.empty((7, designs))  # the constants' rows, each broadcast from a number or a (..., 1) array
    for row, value in enumerate((k_r, k_theta, u0, thickness, retained, c_r, c_theta)):
        constants[row] = np.ravel(value)
    out = statics.spring_stack(
        statics.read_only(np.reshape(u[..., :3], (designs, m, 3))), statics.read_only(np.reshape(reduced, (designs, m))),
        statics.read_only(constants.T), statics.read_only(np.reshape(du[..., :3], (designs, m, du.shape[-1]))),
    )  # fmt: skip
    return out.reshape(*lead, m, 2)


def hub_resultant(f: NDArray[np.float64]) -> tuple[Any, Any]:
    """(F_x, F_z) [N] on the hub of force densities f (..., M, 2) = (f_r, f_θ) [N/rad] on the grid, F = ∫ (f_r e_r +
    f_θ e_θ) dθ by the trapezoid rule (docs/model.md §7); over the leading axes of a stack of designs. Compiled
    (:func:`ringtire.engine.statics.hub_forces`), with numpy's pairwise sums."""
    from ..engine import statics

    lead, m = f.shape[:-2], f.shape[-2]
    s, c = harmonics.grid_trig(m)
    out = statics.hub_forces(statics.read_only(np.reshape(f, (-1, m, 2)).astype(float, copy=False)), s, c)
    if not lead:
        return out[0, 0], out[0, 1]
    return out[:, 0].reshape(lead), out[:, 1].reshape(lead)


@dataclass(frozen=True, eq=False)
class StaticResult:
    """Static response of a ring on an elastic foundation, Sec. 2.4.

    Attributes
    ----------
    tire
        The model that was solved.
    loads
        The applied loads.
    coeffs
        Complex harmonic coefficients (N+1, 3) of the centroid fields (w, v, β) = (u_r, u_θ, β),
        u(θ) = Re Σ U_n e^{inθ} [m, m, rad].
    load_coeffs
        Generalised force per harmonic (N+1, 3) on (w, v, β) [N/rad, N/rad, N].
    theta
        The quadrature grid (M,) [rad] on which the foundation state is resolved.
    collapsed
        (M,) True where the radial foundation carries no force (collapsed or slack).
    method
        ``"linear"``, ``"compensation"`` or ``"active-set"``.
    iterations
        Iterations of the unilateral method (0 for a linear foundation).
    residual_history
        Per iteration, the largest change of w on the grid relative to max|w| (compensation), or the
        number of grid points whose state switched (active set).
    converged
        Always True: a solver that does not converge raises instead of returning.
    """

    tire: Tire = field(metadata=output("", "the model that was solved", store="tire"))
    loads: tuple[Any, ...] = field(metadata=output("", "the applied loads", store="loads"))
    coeffs: NDArray[np.complex128] = field(
        metadata=output("m, m, rad", "harmonics U_n of (u_r, u_theta, beta) at the centroid", store="array",
                        dtype="complex", shape=("N+1", 3), document=False)
    )  # fmt: skip
    load_coeffs: NDArray[np.complex128] = field(
        metadata=output("N/rad, N/rad, N", "generalised force harmonics on (u_r, u_theta, beta)", store="array",
                        dtype="complex", shape=("N+1", 3), document=False)
    )  # fmt: skip
    theta: NDArray[np.float64] = field(metadata=output("rad", THETA, store="array", dtype="float", shape=("M",)))
    collapsed: NDArray[np.bool_] = field(
        metadata=output("", "true where the radial foundation carries no force", store="array", dtype="bool",
                        shape=("M",))
    )  # fmt: skip
    method: str = field(metadata=output("", "solution method: linear, compensation or active-set", kind="text"))
    iterations: int = field(default=0, metadata=output("-", "iterations of the unilateral method", kind="count"))
    residual_history: tuple[float, ...] = field(
        default=(),
        metadata=output("-", "per iteration: relative change of u_r (compensation) or switched points (active set)",
                        kind="numbers"),
    )  # fmt: skip
    converged: bool = field(default=True, metadata=output("", "whether the solver converged", kind="bool"))
    timings: dict[str, float] = field(
        default_factory=dict, metadata=output("s", "wall-clock time of the solution's stages", kind="seconds")
    )
    rotation: Any = None

    #: The derived keys of the result's documents.
    OUTPUTS: ClassVar[dict[str, Output]] = {
        "harmonics": derived("-", "cut-off harmonic N", sidecar=True, dim="N+1", offset=1),
        "grid_points": derived("-", "points M of the result grid", lambda r: int(r.theta.size), sidecar=True,
                               dim="M"),
        "hub_force": derived("N", "force of the foundation on the hub, {x: forward, z: up}", form=XZ),
        "hub_torque": derived("N m", "torque of the tangential foundation on the hub (counter-clockwise positive)"),
        "load_resultant": derived("N", "resultant of the applied loads, {x, z}", form=XZ),
        "equilibrium_error": derived("-", "|hub force - load resultant| relative to the larger of the two"),
        "collapsed_arcs": derived("rad", ARCS),
        "summary": derived(SUMMARY, "key numbers of the result", sidecar=True),
        "u_r": derived("m", U_R),
        "u_theta": derived("m", U_THETA),
        "beta": derived("rad", BETA),
        "u_r_inner": derived("m", "radial displacement of the inner surface (= u_r: no through-thickness strain)",
                             lambda r: r.u_r),
        "u_r_outer": derived("m", "radial displacement of the outer surface (= u_r)", lambda r: r.u_r),
        "u_theta_inner": derived("m", "tangential displacement of the inner surface, u_theta - (h/2) beta",
                                 lambda r: r.u_theta + edge_lever(r.tire)["inner"] * r.beta),
        "u_theta_outer": derived("m", "tangential displacement of the outer surface, u_theta + (h/2) beta",
                                 lambda r: r.u_theta + edge_lever(r.tire)["outer"] * r.beta),
        "spring_force_r": derived("N/rad", "radial spring tension K_r (u_r + u0) where active (positive pulls the "
                                  "ring to the hub)", lambda r: r.spring_force()[:, 0]),
        "spring_force_theta": derived("N/rad", "tangential spring force K_theta u_theta(inner)",
                                      lambda r: r.spring_force()[:, 1]),
        "load_r": derived("N/rad", "applied radial force density as the truncated Fourier series the model sees",
                          lambda r: r.load_density()[:, 0]),
        "load_theta": derived("N/rad", "applied tangential force density as the truncated Fourier series the "
                              "model sees", lambda r: r.load_density()[:, 1]),
    }  # fmt: skip

    # ---------------------------------------------------------------- fields
    @property
    def harmonics(self) -> int:
        """Cut-off harmonic N."""
        return self.coeffs.shape[0] - 1

    def displacement(self, theta: ArrayLike, where: str | float = "centroid") -> NDArray[np.float64]:
        """(u_r, u_θ, β) at angles ``theta``, shape (len(theta), 3) [m, m, rad].

        ``where`` is ``"centroid"``, ``"inner"``, ``"outer"`` or a radius r [m]; u_θ(r) = v + (r − R)β
        (Eq. (2.1)), u_r is uniform through the thickness.
        """
        u = harmonics.evaluate(self.coeffs, theta)
        offset = self._offset(where)
        if offset:
            u[:, UT] += offset * u[:, PHI]
        return u

    def _offset(self, where: str | float) -> float:
        ring = self.tire.ring
        if isinstance(where, str):
            levers = edge_lever(self.tire)
            if where not in levers:
                raise ValueError(f"where = {where!r}: must be 'centroid', 'inner', 'outer' or a radius in m")
            return levers[where]
        return float(where) - ring.radius

    def _once(self, name: str, compute: Any) -> NDArray[np.float64]:
        """``compute()`` the first time, kept read-only on the (immutable) result and returned after."""
        value = self.__dict__.get(name)
        if value is None:
            value = compute()
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        return value

    def keep_grid(self, grid: NDArray[np.float64], springs: NDArray[np.float64] | None = None) -> None:
        """Keep the solver's grid values of this result, which it would compute the same to the bit
        (:mod:`ringtire.engine.statics`): (u_r, u_θ, β, load_r, load_θ) (M, 5) and, unless None, the foundation's
        forces (M, 2) of :meth:`spring_force`."""
        for name, value in (("_grid_all", grid), ("_springs", springs)):
            if value is not None and self.__dict__.get(name) is None:  # (as :meth:`_once` keeps a value)
                value.flags.writeable = False
                object.__setattr__(self, name, value)

    def grid_fields(self) -> NDArray[np.float64]:
        """(u_r, u_θ, β) on :attr:`theta`, (M, 3); computed once, read-only."""
        return self._once("_fields", lambda: self._grid()[:, :3])

    def _grid(self) -> NDArray[np.float64]:
        """(u_r, u_θ, β, load_r, load_θ) on :attr:`theta` by one transform, (M, 5): the fields and the load."""
        return self._once(
            "_grid_all",
            lambda: harmonics.synthesize(
                np.concatenate([self.coeffs, self.load_coeffs[:, :2]], axis=1), self.theta.size
            ),
        )

    @property
    def u_r(self) -> NDArray[np.float64]:
        """Centroid radial displacement on :attr:`theta` [m]."""
        return self.grid_fields()[:, UR]

    @property
    def u_theta(self) -> NDArray[np.float64]:
        """Centroid tangential displacement on :attr:`theta` [m]."""
        return self.grid_fields()[:, UT]

    @property
    def beta(self) -> NDArray[np.float64]:
        """Section rotation on :attr:`theta` [rad]."""
        return self.grid_fields()[:, PHI]

    # ---------------------------------------------------------- foundation
    @property
    def collapsed_arcs(self) -> list[list[float]]:
        """Arcs [start, end] [rad] of the collapsed (or slack) foundation; see :func:`collapsed_arcs`."""
        if not self.tire.foundation.unilateral:
            return []
        return collapsed_arcs(self.collapsed, self.u_r + self.tire.foundation.pre_deformation, self.theta)

    def spring_force(self) -> NDArray[np.float64]:
        """Total force per radian in the foundation on :attr:`theta`, (M, 2) [N/rad]; computed once, read-only.

        Column 0: radial spring tension K_r (w + u0) where active, the law's retained part where reduced (positive: the
        spring pulls the ring towards the hub). Column 1: tangential K_θ u_θ(R − h/2). Rolling steadily
        at Ω (:attr:`rotation`), the foundation's dampers add C_Er Ω ∂w/∂θ and C_Eθ Ω ∂u_θ/∂θ (material rates
        of the steady field, docs/model.md §12.1).
        """
        return self._once("_springs", self._spring_force)

    def _spring_force(self) -> NDArray[np.float64]:
        fnd = self.tire.foundation
        h = self.tire.ring.thickness
        u = self.grid_fields()
        omega = 0.0 if self.rotation is None else float(self.rotation.speed)
        rates = None
        if omega and (fnd.c_r or fnd.c_theta):
            n = np.arange(self.coeffs.shape[0])
            du = harmonics.synthesize(1j * n[:, None] * self.coeffs, self.theta.size)  # ∂/∂θ of (w, v, β)
            rates = (du, fnd.c_r * omega, fnd.c_theta * omega)
        return spring_forces(u, self.collapsed, fnd.k_r, fnd.k_theta, fnd.pre_deformation, h, fnd.law.retained, rates)

    def load_density(self) -> NDArray[np.float64]:
        """Applied (radial, tangential) force density on :attr:`theta` as the truncated series, (M, 2) [N/rad]."""
        return self._once("_loads", lambda: self._grid()[:, 3:])

    def ring_damping_force(self) -> NDArray[np.float64]:
        """Reaction of the ring's own dampers C_Rr, C_Rθ on :attr:`theta`, (M, 2) [N/rad] (radial, tangential).

        They act on material rates relative to the hub's rotating frame (docs/model.md §12.1), so in steady
        rolling at Ω their forces c_r0 Ω ∂w/∂θ and c_t0 Ω ∂v/∂θ + c_t1 Ω ∂β/∂θ react on the hub; zero at rest.
        """
        ring = self.tire.ring
        omega = 0.0 if self.rotation is None else float(self.rotation.speed)
        out = np.zeros((self.theta.size, 2))
        if omega and (ring.damping_r or ring.damping_theta):
            n = np.arange(self.coeffs.shape[0])
            du = harmonics.synthesize(1j * n[:, None] * self.coeffs, self.theta.size)  # ∂/∂θ of (w, v, β)
            c_t1 = ring.damping_theta * ring.second_moment if ring.section == "exact" else 0.0
            out[:, 0] = ring.damping_r * ring.area * ring.radius * omega * du[:, UR]
            out[:, 1] = omega * (ring.damping_theta * ring.area * ring.radius * du[:, UT] + c_t1 * du[:, PHI])
        return out

    @property
    def hub_force(self) -> tuple[float, float]:
        """Force (F_x, F_z) [N] the foundation exerts on the hub, Sec. 3.4.3 (docs/model.md §7).

        F = ∫ (f_r e_r + f_θ e_θ) dθ with f the spring forces, by the grid's trapezoid rule (exact for the
        discrete problem). It balances the applied load: :attr:`load_resultant`. Rolling, the reaction of
        the ring's own dampers is included (:meth:`ring_damping_force`).
        """
        f = self.spring_force()
        if self.rotation is not None:
            f = f + self.ring_damping_force()
        fx, fz = hub_resultant(f)
        return float(fx), float(fz)

    @property
    def hub_torque(self) -> float:
        """Torque M_y [N m] the tangential foundation exerts on the hub (counter-clockwise positive)."""
        f = self.spring_force()
        return float(self.tire.ring.inner_radius * 2 * np.pi * np.mean(f[:, 1]))

    @property
    def load_resultant(self) -> tuple[float, float]:
        """Resultant (F_x, F_z) [N] of the applied loads (exact, from their n = 1 harmonics)."""
        return resultant(self.load_coeffs)

    @property
    def equilibrium_error(self) -> float:
        """|hub force − load resultant| / max(|load resultant|, |hub force|, tiny) (dimensionless)."""
        h, q = np.array(self.hub_force), np.array(self.load_resultant)
        scale = max(np.linalg.norm(q), np.linalg.norm(h), 1e-300)
        return float(np.linalg.norm(h - q) / scale)

    # ------------------------------------------------------------- summary
    def summary(self) -> dict[str, Any]:
        """Key numbers, JSON-ready."""
        u0 = self.displacement([0.0, np.pi])
        fx, fz = self.hub_force
        return {
            "method": self.method,
            "harmonics": self.harmonics,
            "grid_points": int(self.theta.size),
            "iterations": self.iterations,
            "converged": self.converged,
            "u_r_bottom": float(u0[0, UR]),
            "u_r_top": float(u0[1, UR]),
            "u_r_min": float(self.u_r.min()),
            "u_r_max": float(self.u_r.max()),
            "hub_force": {"x": fx, "z": fz},
            "collapsed_arcs": self.collapsed_arcs,
        }
