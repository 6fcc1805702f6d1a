"""Finite-element cross-check of a laminated ring's section (docs/model.md §20), built and run here.

Each band is solved twice: by :func:`ringtire.solve_static` (harmonic Timoshenko ring whose section comes
from its plies: exact curvature weight, coupling D_mb, the layup's shear correction κ) and by
:func:`ringtire.validation.calculix_layup.solve_layup_fe` (2-D plane continuum in CalculiX, meshed ply by
ply, each ply orthotropic in r-θ). The bands are the issue's cord plies: a cross-ply [0/90] (D_mb ≠ 0,
E_θ of its plies 675:1) and an angle-ply [+25/-25], on the Table 1 foundation (K_r = 1e5, K_θ = 2.5e4
N/m/rad) under a radial load of −1000 N on the outer edge: the thesis's concentrated (Gaussian, σ = 0.02
rad) load and an ideal point load. Each FE case runs once per session.

Under the point load the cross-ply's peak is 2.7 % off, a limit of every single-rotation (first-order
shear) section that docs/model.md §20 shows quantitatively: there the tests compare what the ring does
model, its compliance harmonic by harmonic over the harmonics where a beam section holds (the beam range,
:func:`beam_range`), and guard the peak at the documented gap.

Run ``python tests/validation/test_fe_layup.py`` to print the agreement tables.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from ringtire import Foundation, GaussianLoad, PointLoad, Tire, solve_static
from ringtire.model.ring import ring_section
from ringtire.params import Material, Ply, Ring
from ringtire.validation import ccx
from ringtire.validation.calculix_layup import FELayupResult, layer_radii, solve_layup_fe, thickness_average

pytestmark = [pytest.mark.fe, pytest.mark.slow]

#: The issue's acceptance on the peak displacement (centroid row, θ = 0), relative.
PEAK_TOLERANCE = 0.02
#: The issue's 2 %, applied to the ring's compliance u_n / F_n of each harmonic in the beam range.
HARMONIC_TOLERANCE = 0.02
#: The cross-ply's point-load peak: the first-order-shear gap measured and explained in docs/model.md §20
#: (2.70 % with the converged series) with a margin of 0.3 %: a regression guard, not the acceptance.
CROSS_PLY_POINT_GUARD = 0.03
#: Beam range: a half wavelength πR/n of at least 5 thicknesses (the usual slenderness of beam theory) ...
SLENDERNESS = 5.0
#: ... and a shear flexibility at most the bending one, ψ(n) = n² EI / (R² κGA) ≤ 1 (beyond, the response is
#: shear dominated, where one section rotation for all plies stops being asymptotically exact).
SHEAR_DOMINANCE = 1.0
#: Mesh study under the point load (the more mesh-sensitive case): the default mesh (720 × h/8) against one
#: refined by REFINEMENT in both directions; the default's error, estimated from their difference for a
#: second-order element (Δ / (1 − REFINEMENT⁻²)), must be an order below the acceptance, so that the FE model
#: is a reference (observed 1.5e-4; 1440 × h/16 changes the peak by 8e-5).
MESH_TOLERANCE = 0.1 * PEAK_TOLERANCE
REFINEMENT = 1.25
#: FE hub force vs the applied load: CalculiX's equilibrium and its 7 printed digits (observed 1e-8).
EQUILIBRIUM_TOLERANCE = 1e-6
#: Harmonics of the ring model under the Gaussian load: its series has converged far below 1e-6 by then.
HARMONICS = 300
#: Under the point load the ring's series converges as 1/N (K(n) ~ n² D_s / R): the peak is extrapolated
#: from N and 2N (Richardson, 2 u(2N) − u(N); its own error is below 1e-4 of the peak at this N).
POINT_HARMONICS = 1600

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
#: Printed by the script, not tested: why the cross-ply's point-load peak is off (docs/model.md §20): its
#: 90° ply's G23 divided by 100 and times 10, and its 0° ply alone (on the same inner radius).
MECHANISM = {
    "90 G23/100": (((CORD, 0.003348, 0.0), (dataclasses.replace(CORD, G23=9.92e4), 0.003348, 90.0)), 0.3348, 0.168),
    "90 G23x10": (((CORD, 0.003348, 0.0), (dataclasses.replace(CORD, G23=9.92e7), 0.003348, 90.0)), 0.3348, 0.168),
    "0 alone": (((CORD, 0.003348, 0.0),), 0.3348 - 0.003348 / 2, 0.168),
}
FOUNDATION = Foundation(k_r=1e5, k_theta=2.5e4)
LOADS = {"gaussian": GaussianLoad(radial=-1000.0, sigma=0.02, edge="outer"), "point": PointLoad(radial=-1000.0,
                                                                                                  edge="outer")}  # fmt: skip


def tire(band: str, theory: str | None = None) -> Tire:
    layup, radius, width = {**BANDS, **SANDWICH, **MECHANISM}[band]
    plies = [Ply(material=m, thickness=t, angle=a) for m, t, a in layup]
    ring = Ring.from_plies(radius=radius, width=width, plies=plies, laminate_theory=theory)
    return Tire(ring=ring, foundation=FOUNDATION)


@functools.cache
def fe(band: str, load: str = "gaussian", n_circ: int = 720, fraction: float = 1 / 8) -> FELayupResult:
    t = tire(band)
    return solve_layup_fe(t, LOADS[load], n_circ=n_circ, layer=fraction * t.ring.thickness)


def ring_peak(band: str, load: str, theory: str | None = None) -> float:
    """u_r,ring at θ = 0, with the point-load series extrapolated (:data:`POINT_HARMONICS`)."""
    t = tire(band, theory)
    if load != "point":
        return float(solve_static(t, LOADS[load], harmonics=HARMONICS).displacement([0.0])[0, 0])
    u1, u2 = (solve_static(t, LOADS[load], harmonics=m * POINT_HARMONICS).displacement([0.0])[0, 0] for m in (1, 2))
    return float(2 * u2 - u1)


def peak_error(band: str, load: str = "gaussian", row: str = "centroid", theory: str | None = None) -> float:
    """(u_r,ring − u_r,FE)/u_r,FE at θ = 0 on the centroid row (the peak), or the thickness ``"average"``."""
    result = fe(band, load)
    fe_row = getattr(result, row)
    return ring_peak(band, load, theory) / float(fe_row.u_r[np.argmin(np.abs(fe_row.theta))]) - 1


def beam_range(band: str) -> int:
    """The largest harmonic with πR/n ≥ SLENDERNESS h and ψ(n) = n² EI / (R² κGA) ≤ SHEAR_DOMINANCE."""
    t = tire(band)
    section, R, h = ring_section(t), t.ring.radius, t.ring.thickness
    return int(min(np.pi * R / (SLENDERNESS * h), R * np.sqrt(SHEAR_DOMINANCE * section.kGA / section.EI)))


def harmonic_errors(band: str, load: str = "point") -> np.ndarray:
    """(C_n,ring − C_n,FE)/C_n,FE of the radial compliance of harmonics n = 0 .. (centroid row)."""
    row = fe(band, load).centroid
    ring = solve_static(tire(band), LOADS[load], harmonics=row.theta.size // 2 - 1).displacement(row.theta)[:, 0]
    # The same load on the same uniform grid: the ratio of the responses' Fourier coefficients is that of the
    # compliances (the point load's cos nθ coefficients are all F/π, none zero).
    return np.fft.rfft(ring).real / np.fft.rfft(row.u_r).real - 1


@pytest.mark.parametrize("band, load", [("cross-ply", "gaussian"), ("angle-ply", "gaussian"), ("angle-ply", "point")])
def test_peak_displacement_matches_the_layered_continuum(band, load):
    assert abs(peak_error(band, load)) <= PEAK_TOLERANCE


@pytest.mark.parametrize("band", BANDS)
def test_point_load_compliance_matches_harmonic_by_harmonic_in_the_beam_range(band):
    n = beam_range(band)
    assert n >= 7  # the beam range holds the harmonics that make most of the peak (81 % for the cross-ply)
    assert np.max(np.abs(harmonic_errors(band)[: n + 1])) <= HARMONIC_TOLERANCE


def test_cross_ply_point_load_peak_stays_at_the_documented_first_order_shear_gap():
    assert abs(peak_error("cross-ply", "point")) <= CROSS_PLY_POINT_GUARD


@pytest.mark.parametrize("band", [*BANDS, *SANDWICH])
@pytest.mark.parametrize("load", LOADS)
def test_layerwise_section_matches_the_layered_continuum(band, load):
    # u_θ resolved through the plies: the cross-ply's point load and the sandwich, which one section rotation
    # misses by 2.7 % and 5-8 % (docs/model.md §20), within the 2 % like the rest.
    assert abs(peak_error(band, load, theory="layerwise")) <= PEAK_TOLERANCE
    if band == "sandwich":
        assert peak_error(band, load) > 2 * PEAK_TOLERANCE


@pytest.mark.parametrize("band", BANDS)
def test_fe_hub_force_balances_the_load(band):
    result = fe(band, "point")
    assert np.allclose(result.hub_force, result.load_resultant, rtol=0, atol=EQUILIBRIUM_TOLERANCE * 1000.0)


def test_fe_mesh_is_converged():
    n_circ = int(round(720 * REFINEMENT))
    coarse, fine = fe("cross-ply", "point"), fe("cross-ply", "point", n_circ=n_circ, fraction=1 / (8 * REFINEMENT))
    change = fine.centroid.u_r.min() / coarse.centroid.u_r.min() - 1
    assert abs(change) / (1 - REFINEMENT**-2) <= MESH_TOLERANCE


def test_the_layup_is_meshed_ply_by_ply():
    result = fe("cross-ply")
    r = result.radii
    assert r[0] == pytest.approx(0.3348 - 0.003348) and r[-1] == pytest.approx(0.3348 + 0.003348)
    assert r[r.size // 2] == pytest.approx(0.3348, abs=1e-15)  # the centroid row at R
    assert list(result.ply_of_layer[: r.size // 2]) == [0] * (r.size // 2)


def test_the_thickness_average_is_exact_for_a_quadratic_profile():
    # Synthetic node values u_r = a + b s + c s², u_θ = 0 (s = r − R) on an uneven layered mesh: Simpson's
    # rule per element layer integrates them exactly; the mean is a + c h²/12.
    radii, _ = layer_radii(0.3, (-0.004, -0.001, 0.002, 0.004), 0.0015)
    mesh = ccx.layered_mesh(radii, np.linspace(0.0, np.pi, 5))
    i, j = np.nonzero(mesh.ids)
    s, theta = mesh.radii[i] - 0.3, mesh.theta[j]
    u_r = 1e-3 + 2e-2 * s + 5.0 * s**2
    xy = np.stack([u_r * np.sin(theta), -u_r * np.cos(theta)], axis=1)  # e_r = (sin θ, −cos θ)
    blocks = {
        ("displacements", "NRING"): {
            int(n): np.array([x, y, 0.0]) for n, (x, y) in zip(mesh.ids[i, j], xy, strict=True)
        }
    }
    average = thickness_average(blocks, mesh, 1.0)
    assert np.allclose(average.u_r, 1e-3 + 5.0 * 0.008**2 / 12, rtol=1e-13, atol=0)
    assert np.allclose(average.u_theta, 0.0, atol=1e-17)


if __name__ == "__main__":
    print(f"{'band':>10} {'load':>9} {'kappa':>7} {'u_FE mm':>9} {'error %':>8} {'vs avg %':>8} {'layerwise %':>11}")
    for band in {**BANDS, **SANDWICH, **MECHANISM}:
        for load in LOADS:
            u_fe = fe(band, load).centroid.u_r.min() * 1e3
            print(
                f"{band:>10} {load:>9} {tire(band).ring.shear_factor:>7.3f} {u_fe:>9.4f} "
                f"{100 * peak_error(band, load):>8.2f} {100 * peak_error(band, load, 'average'):>8.2f} "
                f"{100 * peak_error(band, load, theory='layerwise'):>11.2f}"
            )
    for band in BANDS:
        n, err = beam_range(band), harmonic_errors(band)
        shown = [k for k in (0, 1, 2, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96) if k < err.size]
        print(f"{band}: beam range n <= {n}, point-load compliance error per harmonic:")
        print("   " + "  ".join(f"n={k}: {100 * err[k]:+.2f}%" for k in shown))
