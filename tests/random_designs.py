"""Seeded generators of random valid designs for the static and contact solvers (used by test_random_designs).

A design is drawn from dimensionless groups over wide ranges, so that every regime a user can reach with a
valid parameter set is visited: slenderness R/h, the modulus ratio E_θ/G, the foundation-to-ring stiffness
k_r R³/(E_θ I), the tangential-to-radial foundation ratio, the pre-deformation relative to the load's
deflection, the four foundation laws and harmonics from 8 to 200. The load (static) or the deflection
(contact) is scaled to a target deflection of 1e-4 R to 3e-2 R of the linear model, the range of the
small-displacement model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import ringtire as rt
from ringtire.model.ring import UR, compliance
from ringtire.params import Tread

KINDS = ("linear", "collapsible", "tensionless", "bilinear")


@dataclass(frozen=True)
class Design:
    """One random case: the tire and the keyword arguments of its solver."""

    tire: rt.Tire
    kwargs: dict[str, Any]

    def describe(self) -> str:
        ring, fnd = self.tire.ring, self.tire.foundation
        tread = self.tire.tread
        extra = f", tread {tread.thickness:.4g} m of {tread.modulus:.4g} Pa" if tread else ""
        shown = {k: v for k, v in self.kwargs.items() if k != "loads"}
        return (
            f"Ring(R={ring.radius:.4g}, h={ring.thickness:.4g}, b={ring.width:.4g}, E={ring.E_theta:.4g}, "
            f"G={ring.G:.4g}, {ring.section}), Foundation(k_r={fnd.k_r:.4g}, k_theta={fnd.k_theta:.4g}, "
            f"{fnd.kind}, k_r_compression={fnd.k_r_compression}, u0={fnd.pre_deformation:.4g}){extra}, {shown}"
        )


def _log(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(10 ** rng.uniform(np.log10(lo), np.log10(hi)))


def random_ring_and_foundation(rng: np.random.Generator, kind: str | None = None) -> tuple[rt.Ring, dict[str, Any]]:
    """A ring and the foundation's keyword arguments (pre_deformation left to the caller)."""
    radius = _log(rng, 0.03, 1.0)
    thickness = radius / _log(rng, 5.0, 500.0)
    width = radius * _log(rng, 0.1, 1.0)
    e_theta = _log(rng, 1e6, 1e11)
    ring = rt.Ring(
        radius=radius,
        thickness=thickness,
        width=width,
        E_theta=e_theta,
        G=e_theta / _log(rng, 1.0, 1000.0),
        section=str(rng.choice(["thin", "exact"])),
    )
    k_r = _log(rng, 0.1, 1e9) * e_theta * ring.second_moment / radius**3
    k_theta = 0.0 if rng.random() < 0.3 else k_r * _log(rng, 1e-3, 1.0)
    kind = kind or str(rng.choice(KINDS))
    if kind == "bilinear":  # the compressed side keeps 0 to 100 % of K_r (0 and 1 included: the two limits)
        fraction = float(rng.choice([0.0, 1.0, rng.random()]))
        return ring, dict(k_r=k_r, k_theta=k_theta, kind=kind, k_r_compression=fraction * k_r)
    return ring, dict(k_r=k_r, k_theta=k_theta, kind=kind)


def random_harmonics(rng: np.random.Generator) -> int:
    return int(round(_log(rng, 8, 200)))


def _unit_deflection(tire: rt.Tire, n_max: int, sigma: float) -> float:
    """Linear-foundation radial displacement under a unit inward Gaussian load at θ = 0 [m/N]."""
    n = np.arange(n_max + 1)
    coeff = np.exp(-(n**2) * sigma**2 / 2) / np.pi
    coeff[0] /= 2
    c = compliance(tire, n_max)[:, UR, UR].real
    return float(abs(np.sum(c * coeff)))


def random_static(rng: np.random.Generator) -> Design:
    """A static design: a Gaussian radial load whose linear deflection is 1e-4 R to 3e-2 R."""
    ring, fnd = random_ring_and_foundation(rng)
    n_max = random_harmonics(rng)
    sigma = _log(rng, 0.01, 0.5)
    linear = rt.Tire(ring=ring, foundation=rt.Foundation(k_r=fnd["k_r"], k_theta=fnd["k_theta"]))
    target = ring.radius * _log(rng, 1e-4, 3e-2)
    u0 = 0.0 if rng.random() < 0.5 else float(rng.choice([-1, 1])) * target * _log(rng, 1e-3, 1.0)
    tire = rt.Tire(ring=ring, foundation=rt.Foundation(**fnd, pre_deformation=u0))
    load = rt.GaussianLoad(
        radial=-target / _unit_deflection(linear, n_max, sigma),
        sigma=sigma,
        theta=float(rng.uniform(-np.pi, np.pi)),
    )
    method = str(rng.choice(["active-set", "compensation"]))
    return Design(tire, dict(loads=[load], harmonics=n_max, method=method))


def random_contact(rng: np.random.Generator) -> Design:
    """A contact design on a flat road: deflection 1e-4 R_t to 3e-2 R_t."""
    ring, fnd = random_ring_and_foundation(rng)
    n_max = random_harmonics(rng)
    tread = Tread(thickness=ring.radius * _log(rng, 0.005, 0.2), modulus=_log(rng, 1e5, 1e8))
    tire0 = rt.Tire(ring=ring, foundation=rt.Foundation(**fnd), tread=tread)
    deflection = tire0.outer_radius * _log(rng, 1e-4, 3e-2)
    u0 = 0.0 if rng.random() < 0.5 else float(rng.choice([-1, 1])) * deflection * _log(rng, 1e-3, 1.0)
    tire = rt.Tire(ring=ring, foundation=rt.Foundation(**fnd, pre_deformation=u0), tread=tread)
    return Design(tire, dict(deflection=deflection, harmonics=n_max))
