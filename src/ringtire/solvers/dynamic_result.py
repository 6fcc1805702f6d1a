"""The dynamic result: the time response of the ring, Ch. 3.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model import harmonics
from ..model.ring import UR
from ..params import Tire
from ..schema import Output, derived, output
from .result_common import SUMMARY, UVB, XZ, collapsed_arcs, collapsed_arcs_per_row

__all__ = ["DynamicResult"]


def _per_step(
    unit: Any, description: str, *trailing: str | int, dtype: str = "float", store: str = "array", **meta: Any
) -> dict[str, Any]:
    """The :func:`~ringtire.schema.output` metadata of a record of the run, one row per time step: an array
    (``store``, default ``"array"``) of ``dtype`` and shape ``("steps+1", *trailing)``."""
    return output(unit, description, store=store, dtype=dtype, shape=("steps+1", *trailing), **meta)


@dataclass(frozen=True, eq=False)
class DynamicResult:
    """Time response of the ring, Ch. 3.

    Attributes
    ----------
    t
        Times (steps+1,) [s].
    output_angles
        Angles (n_out,) [rad] of the recorded displacements; θ = 0 is always among them.
    displacements
        Centroid (u_r, u_θ, β) at the output angles, (steps+1, n_out, 3) [m, m, rad].
    hub_force_stiffness, hub_force_damping
        Force (F_x, F_z) on the hub from the foundation's springs and dampers, (steps+1, 2) [N].
    collapsed
        Collapsed set on :attr:`theta` per step, (steps+1, M), or None for a linear foundation.
    iterations
        Unilateral iterations per step (0 for a linear foundation).
    energy
        Linear foundation only: ``kinetic``, ``strain`` (ring + foundation), ``work`` (of the loads) and
        ``dissipated`` [J], with kinetic + strain + dissipated = work (the scheme conserves it exactly).
    snapshot_times, snapshot_coeffs
        Harmonic state (k, N+1, 3) at the requested snapshot times.
    road_force
        With road contact: (F_x, F_z) of the road on the tire per step [N] (differs from the hub force by
        the ring's inertia and damping).
    contact_theta, contact_pressure
        With road contact: the contact window's angles [rad] and P there per step, (steps+1, n_window) [N/rad].
    """

    tire: Tire = field(metadata=output("", "the model that was solved", store="tire"))
    forcings: tuple[Any, ...] = field(metadata=output("", "the excitation terms q(t) F(theta)", store="forcings"))
    t: NDArray[np.float64] = field(metadata=_per_step("s", "time of each step, t[i] = i dt"))
    dt: float = field(metadata=output("s", "time step", kind="positive"))
    theta: NDArray[np.float64] = field(
        metadata=output("rad", "quadrature grid of the foundation state", store="array", dtype="float", shape=("M",),
                        document=False)
    )  # fmt: skip
    output_angles: NDArray[np.float64] = field(
        metadata=output("rad", "angles of the recorded displacements (theta = 0 always included)", store="array",
                        dtype="float", shape=("n_out",))
    )  # fmt: skip
    displacements: NDArray[np.float64] = field(
        metadata=_per_step({"u_r": "m", "u_theta": "m", "beta": "rad"}, "centroid u_r, u_theta, beta per step and "
                          "output angle: displacements[name][step][k] at output_angles[k]", "n_out", 3, form=UVB)
    )  # fmt: skip
    hub_force_stiffness: NDArray[np.float64] = field(
        metadata=_per_step("N", "part of hub_force from the foundation springs K_r, K_theta", 2, form=XZ)
    )
    hub_force_damping: NDArray[np.float64] = field(
        metadata=_per_step("N", "part of hub_force from the foundation dampers C_Er, C_Etheta", 2, form=XZ)
    )
    collapsed: NDArray[np.bool_] | None = field(
        metadata=_per_step("", "collapsed set per step (unilateral foundation only)", "M", dtype="bool",
                          optional=True, document=False)
    )  # fmt: skip
    iterations: NDArray[np.int32] = field(
        metadata=_per_step("-", "unilateral iterations per step (0 for a linear foundation)", dtype="int")
    )
    method: str = field(metadata=output("", "unilateral method inside each step", kind="text"))
    harmonics: int = field(metadata=output("-", "cut-off harmonic N", kind="count"))
    energy: dict[str, NDArray[np.float64]] | None = field(
        default=None,
        metadata=_per_step("J", "linear foundation: kinetic, strain, work (of the loads), dissipated per step; "
                          "kinetic + strain - their values at t = 0 + dissipated = work (null for a unilateral "
                          "foundation)", store="arrays", optional=True),
    )  # fmt: skip
    snapshot_times: NDArray[np.float64] = field(
        default_factory=lambda: np.zeros(0),
        metadata=output("s", "snapshot times", store="array", dtype="float", shape=("k",), document=False),
    )
    snapshot_coeffs: NDArray[np.complex128] = field(
        default_factory=lambda: np.zeros((0, 1, 3), complex),
        metadata=output("m, m, rad", "harmonics of (u_r, u_theta, beta) at the snapshots", store="array",
                        dtype="complex", shape=("k", "N+1", 3), document=False),
    )  # fmt: skip
    final_state: tuple[Any, ...] = field(
        default=(),
        metadata=output("m, m/s, m/s^2", "final displacement, velocity and acceleration harmonics", store="tuple",
                        dtype="complex", shape=("N+1", 3), parts=("final_x", "final_v", "final_a"), document=False),
    )  # fmt: skip
    wall_time: float = field(default=0.0, metadata=output("s", "wall-clock time of the run", kind="nonnegative"))
    converged: bool = field(default=True, metadata=output("", "whether every step converged", kind="bool"))
    road_force: NDArray[np.float64] | None = field(
        default=None,
        metadata=_per_step("N", "(F_x, F_z) of the road on the tire per step (rolling over a road only)", 2,
                          optional=True, document=False),
    )  # fmt: skip
    contact_theta: NDArray[np.float64] | None = field(
        default=None,
        metadata=output("rad", "angles of the contact window (rolling over a road only)", store="array",
                        dtype="float", shape=("n_window",), optional=True, document=False),
    )  # fmt: skip
    contact_pressure: NDArray[np.float64] | None = field(
        default=None,
        metadata=_per_step("N/rad", "contact pressure force P per step on contact_theta (rolling over a road only)",
                          "n_window", optional=True, document=False),
    )  # fmt: skip

    #: The derived keys of the result's documents.
    OUTPUTS: ClassVar[dict[str, Output]] = {
        "steps": derived("-", "number of time steps", lambda r: int(r.t.size - 1), sidecar=True, dim="steps+1",
                         offset=1),
        "grid_points": derived("-", "points M of the quadrature grid", lambda r: int(r.theta.size), sidecar=True,
                               dim="M"),
        "summary": derived(SUMMARY, "peaks and their times, the largest collapse, mean iterations, the energy "
                           "balance error", sidecar=True),
        "hub_force": derived("N", "total force of the foundation on the hub per step, {x: forward, z: up} = "
                             "stiffness + damping", form=XZ),
        "u_r_bottom": derived("m", "radial displacement of the centroid at theta = 0 (the road side) per step, "
                              "outward positive"),
        "collapsed_fraction": derived("-", "fraction of the quadrature grid where the radial foundation carries no "
                                      "force, per step (null for a linear foundation)",
                                      lambda r: None if r.collapsed is None else r.collapsed.mean(axis=1)),
        "collapsed_arcs": derived("rad", "per step, the arcs [start, end] of the collapsed foundation (edges on "
                                  "grid midpoints, counter-clockwise, end may exceed pi); [] where none",
                                  lambda r: r.collapsed_arcs_history()),
        "snapshots": derived({"t": "s", "theta": "rad", "u_r": "m", "u_theta": "m", "beta": "rad",
                              "collapsed_arcs": "rad"}, "deformed ring at the snapshot times: u_r[k][j] etc. at "
                             "theta[j], collapsed_arcs[k]", lambda r: r.snapshot_fields()),
    }  # fmt: skip

    @property
    def hub_force(self) -> NDArray[np.float64]:
        """Total force (F_x, F_z) on the hub, (steps+1, 2) [N]."""
        return self.hub_force_stiffness + self.hub_force_damping

    def displacement_at(self, theta: float) -> NDArray[np.float64]:
        """Recorded (u_r, u_θ, β) history at the output angle nearest ``theta``, (steps+1, 3)."""
        i = int(np.argmin(np.abs(np.angle(np.exp(1j * (self.output_angles - theta))))))
        return self.displacements[:, i]

    @property
    def u_r_bottom(self) -> NDArray[np.float64]:
        """Centroid radial displacement at θ = 0 (the road side) [m]."""
        return self.displacement_at(0.0)[:, UR]

    def collapsed_arcs(self, step: int) -> list[list[float]]:
        """Collapsed arcs [rad] at a step (edges on grid midpoints: only the set is stored)."""
        if self.collapsed is None:
            return []
        mask = self.collapsed[step]
        return collapsed_arcs(mask, np.where(mask, -1.0, 1.0), self.theta)

    def collapsed_arcs_history(self) -> list[list[list[float]]]:
        """:meth:`collapsed_arcs` of every step, computed at once (a long run has 10^5 steps)."""
        if self.collapsed is None:
            return [[] for _ in range(self.t.size)]
        return collapsed_arcs_per_row(self.collapsed, self.theta)

    def snapshot(self, i: int, theta: ArrayLike) -> NDArray[np.float64]:
        """(u_r, u_θ, β) at ``theta`` of snapshot ``i``, (len(theta), 3)."""
        return harmonics.evaluate(self.snapshot_coeffs[i], theta)

    def snapshot_fields(self) -> dict[str, Any]:
        """The snapshots on :attr:`theta`: ``t``, ``theta``, ``u_r``, ``u_theta``, ``beta`` as (k, M), and the
        collapsed arcs of each."""
        k, m = self.snapshot_times.size, self.theta.size
        snap = np.stack([self.snapshot(i, self.theta) for i in range(k)]) if k else np.zeros((0, m, 3))
        return {
            "t": self.snapshot_times,
            "theta": self.theta,
            **{name: snap[:, :, j] for j, name in enumerate(UVB)},
            "collapsed_arcs": [self.collapsed_arcs(int(round(ts / self.dt))) for ts in self.snapshot_times],
        }

    def summary(self) -> dict[str, Any]:
        """Key numbers, JSON-ready: peaks with their times, collapse, iterations, energy balance."""
        t, w, hub = self.t, self.u_r_bottom, self.hub_force
        i_in, i_out = int(np.argmin(w)), int(np.argmax(w))
        i_zmax, i_zmin = int(np.argmax(hub[:, 1])), int(np.argmin(hub[:, 1]))
        out: dict[str, Any] = {
            "steps": int(t.size - 1),
            "dt": self.dt,
            "t_end": float(t[-1]),
            "method": self.method,
            "harmonics": self.harmonics,
            "u_r_bottom_min": float(w[i_in]),
            "t_u_r_bottom_min": float(t[i_in]),
            "u_r_bottom_max": float(w[i_out]),
            "t_u_r_bottom_max": float(t[i_out]),
            "hub_force_z_max": float(hub[i_zmax, 1]),
            "t_hub_force_z_max": float(t[i_zmax]),
            "hub_force_z_min": float(hub[i_zmin, 1]),
            "t_hub_force_z_min": float(t[i_zmin]),
            "hub_force_x_abs_max": float(np.abs(hub[:, 0]).max()),
            "hub_force_damping_abs_max": float(np.abs(self.hub_force_damping).max()),
            "iterations_mean": float(self.iterations[1:].mean()) if t.size > 1 else 0.0,
            "iterations_max": int(self.iterations.max()),
            "wall_time": float(self.wall_time),
        }
        if self.collapsed is not None:
            fraction = self.collapsed.mean(axis=1)
            k = int(np.argmax(fraction))
            out["collapsed_fraction_max"] = float(fraction[k])
            out["t_collapsed_fraction_max"] = float(t[k])
            out["collapsed_arcs_at_max"] = self.collapsed_arcs(k)
        if self.energy is not None:
            e = self.energy
            stored = e["kinetic"] + e["strain"]
            balance = stored - stored[0] + e["dissipated"] - e["work"]  # from the initial state (rest or static)
            scale = max(float(np.abs(e["work"]).max()), float(np.abs(e["strain"]).max()), 1e-300)
            out["energy_balance_error"] = float(np.abs(balance).max() / scale)
            out["energy_dissipated"] = float(e["dissipated"][-1])
        return out
