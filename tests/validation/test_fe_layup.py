"""Finite-element cross-check of a laminated ring's section (docs/model.md §20), built and run here.

Each band is solved twice: by :func:`ringtire.solve_static` (harmonic Timoshenko ring whose section comes
from its plies: exact curvature weight, coupling D_mb, the layup's shear correction κ) and by
:func:`ringtire.validation.calculix_layup.solve_layup_fe` (2-D plane continuum in CalculiX, meshed ply by
ply, each ply orthotropic in r-θ). The bands are the issue's cord plies: a cross-ply [0/90] (D_mb ≠ 0,
E_θ of its plies 675:1) and an angle-ply [+25/-25], on the Table 1 foundation (K_r = 1e5, K_θ = 2.5e4
N/m/rad) under the thesis's concentrated (Gaussian, σ = 0.02 rad) radial load of −1000 N on the outer
edge. Each FE case runs once per session.

Run ``python tests/validation/test_fe_layup.py`` to print the agreement table (with an ideal point load too).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from ringtire import Foundation, GaussianLoad, PointLoad, Tire, solve_static
from ringtire.params import Material, Ply, Ring
from ringtire.validation.calculix_layup import FELayupResult, solve_layup_fe

pytestmark = [pytest.mark.fe, pytest.mark.slow]

#: The issue's acceptance on the peak displacement (centroid row, θ = 0), relative.
PEAK_TOLERANCE = 0.02
#: Peak change between the default mesh (720 × h/8) and the finer one (1440 × h/16): an order below the
#: acceptance, so that the FE model is a reference (observed 1e-4).
MESH_TOLERANCE = 0.1 * PEAK_TOLERANCE
#: FE hub force vs the applied load: CalculiX's equilibrium and its 7 printed digits (observed 1e-8).
EQUILIBRIUM_TOLERANCE = 1e-6
#: Harmonics of the ring model: the Gaussian load's series has converged far below 1e-6 by then.
HARMONICS = 300

CORD = Material(
    name="cord", E1=20.4e9, E2=30.2e6, E3=30.2e6, nu12=0.39, nu13=0.39, nu23=0.52,
    G12=10.2e6, G13=10.2e6, G23=9.92e6, density=1150.0,
)  # fmt: skip
RUBBER = Material(name="rubber", E=4.8e6, nu=0.45, density=1100.0)
#: The bands as (material, thickness [m], angle [deg]) per ply, innermost first; R [m], b [m].
BANDS = {
    "cross-ply": (((CORD, 0.003348, 0.0), (CORD, 0.003348, 90.0)), 0.3348, 0.168),
    "angle-ply": (((CORD, 0.003348, 25.0), (CORD, 0.003348, -25.0)), 0.3348, 0.168),
}
#: Printed by the script, not tested: a sandwich shear band (0° cord faces on a rubber core), where one
#: section rotation for all plies is 5 % too soft (docs/model.md §20).
SANDWICH = {"sandwich": (((CORD, 1e-3, 0.0), (RUBBER, 0.01, 0.0), (CORD, 1e-3, 0.0)), 0.30, 0.18)}
FOUNDATION = Foundation(k_r=1e5, k_theta=2.5e4)
LOADS = {"gaussian": GaussianLoad(radial=-1000.0, sigma=0.02, edge="outer"), "point": PointLoad(radial=-1000.0,
                                                                                                  edge="outer")}  # fmt: skip


def tire(band: str) -> Tire:
    layup, radius, width = {**BANDS, **SANDWICH}[band]
    plies = [Ply(material=m, thickness=t, angle=a) for m, t, a in layup]
    return Tire(ring=Ring.from_plies(radius=radius, width=width, plies=plies), foundation=FOUNDATION)


@functools.cache
def fe(band: str, load: str = "gaussian", n_circ: int = 720, fraction: float = 1 / 8) -> FELayupResult:
    t = tire(band)
    return solve_layup_fe(t, LOADS[load], n_circ=n_circ, layer=fraction * t.ring.thickness)


def peak_error(band: str, load: str = "gaussian", harmonics: int = HARMONICS) -> float:
    """(u_r,ring − u_r,FE)/u_r,FE at θ = 0 on the centroid row (the peak)."""
    result = fe(band, load)
    u_fe = result.centroid.u_r[np.argmin(np.abs(result.theta))]
    u = solve_static(tire(band), LOADS[load], harmonics=harmonics).displacement([0.0])[0, 0]
    return float(u / u_fe - 1)


@pytest.mark.parametrize("band", BANDS)
def test_peak_displacement_matches_the_layered_continuum(band):
    assert abs(peak_error(band)) <= PEAK_TOLERANCE


@pytest.mark.parametrize("band", BANDS)
def test_fe_hub_force_balances_the_load(band):
    result = fe(band)
    assert np.allclose(result.hub_force, result.load_resultant, rtol=0, atol=EQUILIBRIUM_TOLERANCE * 1000.0)


def test_fe_mesh_is_converged():
    coarse, fine = fe("cross-ply"), fe("cross-ply", n_circ=1440, fraction=1 / 16)
    assert abs(fine.centroid.u_r.min() / coarse.centroid.u_r.min() - 1) <= MESH_TOLERANCE


def test_the_layup_is_meshed_ply_by_ply():
    result = fe("cross-ply")
    r = result.radii
    assert r[0] == pytest.approx(0.3348 - 0.003348) and r[-1] == pytest.approx(0.3348 + 0.003348)
    assert r[r.size // 2] == pytest.approx(0.3348, abs=1e-15)  # the centroid row at R
    assert list(result.ply_of_layer[: r.size // 2]) == [0] * (r.size // 2)


if __name__ == "__main__":
    print(f"{'band':>10} {'load':>9} {'kappa':>7} {'u_FE mm':>9} {'error %':>8}")
    for band in {**BANDS, **SANDWICH}:
        for load in LOADS:
            u_fe = fe(band, load).centroid.u_r.min() * 1e3
            n = 800 if load == "point" else HARMONICS
            print(
                f"{band:>10} {load:>9} {tire(band).ring.shear_factor:>7.3f} {u_fe:>9.4f} {100 * peak_error(band, load, n):>8.2f}"
            )
