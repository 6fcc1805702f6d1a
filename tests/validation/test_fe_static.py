"""Finite-element cross-check of the static solver, Wang (2015) Sec. 2.4-2.5, built and run here.

Each case is solved twice: by :func:`ringtire.solve_static` (harmonic Timoshenko ring, exact section,
κ_s = 5/6) and by :func:`ringtire.validation.calculix.solve_static_fe` (2-D plane-stress continuum in
CalculiX, see ``tests/data/fe/README.md``). Each FE case runs once per session (``functools.cache``).

Without ``ccx`` on PATH the tests skip, except on CI (environment variable ``CI`` set), where they fail.
Run ``python tests/validation/test_fe_static.py`` to print the agreement table of the README.

References
----------
.. [Wang2015] C. Wang, A laminated ring on elastic foundation model with application to analysis of
   tire-road contact, PhD diss., Clemson Univ., 2015.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pytest

from ringtire import DistributedLoad, Foundation, GaussianLoad, Ring, Tire, solve_static
from ringtire.solvers.results import StaticResult
from ringtire.validation.calculix import CalculixError, FEStaticResult, solve_static_fe

pytestmark = pytest.mark.fe

#: Acceptance: max |u_r − u_r,FE| over the FE centroid nodes, relative to the peak |u_r,FE| (the brief's
#: 2 %; the FE discretisation error is < 0.01 % of it, so what is measured is the ring model's error).
U_R_TOLERANCE = 0.02
#: Collapsed-arc edges [rad]: 2°, against a resolution of 0.25° (FE springs) and 0.15° (ring grid).
ARC_EDGE_TOLERANCE = np.deg2rad(2.0)
#: FE hub force vs applied load resultant, relative: CalculiX's residual controls are 1e-8 and the .dat
#: file prints 7 significant digits, so 1e-6 leaves a margin of ~10 over what is observed (≤ 6e-8).
EQUILIBRIUM_TOLERANCE = 1e-6
#: Collapsed springs' tension, and active springs' departure from K_r (w + u0) w_s, relative to the
#: largest tension: limited by the 7 printed digits of the displacements (observed ≤ 3e-6).
COMPLEMENTARITY_TOLERANCE = 1e-5
#: Peak-displacement change between the two finest meshes: an order below U_R_TOLERANCE, so that the
#: FE model is a reference and not a second approximation (observed 7e-5).
MESH_TOLERANCE = 0.1 * U_R_TOLERANCE
#: Uniform-pressure breathing of a hoop-stiff, radially soft ring vs the ring model (which has E_θ only):
#: the FE's radial squeeze of the section costs ~2 %; swapped material axes would be off by ~100×.
ORTHOTROPY_TOLERANCE = 0.03
#: Rigid rotation u_θ = F_θ/K_θ under a uniform tangential inner-edge load (exact; 7 printed digits).
ROTATION_TOLERANCE = 1e-6

#: Ring-model resolution: harmonics N and grid M = 16 (N + 1), i.e. collapsed-arc edges to 0.15°.
HARMONICS = 150
GRID_POINTS = 16 * (HARMONICS + 1)

#: Thesis Table 1 demo ring, exact section constants, κ_s = 5/6 (library default).
TABLE1 = dict(radius=0.30, thickness=0.02, width=0.10, E_theta=2e9, G=7.7e8)
#: Strongly orthotropic, shear-soft ring: E_θ/E_r = 10, E_θ/G = 200.
SHEAR_SOFT = dict(TABLE1, E_r=2e8, G=1e7)
K_R = 1e5  # N/m/rad, Table 1
K_THETA = 5e4  # N/m/rad, Sec. 2.5.2 (Figs. 5-6)
LOAD = 1000.0  # N
SIGMA = 0.02  # rad
PRELOAD = 2e-3  # m, spoke pre-stretch u0 (docs/model.md §6.4): about a third of the peak deflection
K_R_COMPRESSION = 2e4  # N/m/rad, a bilinear foundation's compressed side (docs/model.md §6.6)


@dataclass(frozen=True)
class Case:
    """One cross-check: ring parameters, foundation and the radial Gaussian load at θ = 0, outer edge."""

    ring: tuple[tuple[str, float], ...]
    foundation: Foundation
    load: float

    @property
    def tire(self) -> Tire:
        return Tire(ring=Ring(**dict(self.ring), section="exact"), foundation=self.foundation)

    @property
    def loads(self) -> GaussianLoad:
        return GaussianLoad(radial=self.load, sigma=SIGMA, edge="outer")


def _case(ring: dict[str, float], load: float, **foundation: float | str) -> Case:
    return Case(ring=tuple(ring.items()), foundation=Foundation(**foundation), load=load)


CASES = {
    "linear-inward": _case(TABLE1, -LOAD, k_r=K_R),
    "linear-outward": _case(TABLE1, +LOAD, k_r=K_R),
    "collapsible-inward": _case(TABLE1, -LOAD, k_r=K_R, kind="collapsible"),
    "collapsible-outward": _case(TABLE1, +LOAD, k_r=K_R, kind="collapsible"),
    "collapsible-preload": _case(TABLE1, -LOAD, k_r=K_R, kind="collapsible", pre_deformation=PRELOAD),
    "tensionless-inward": _case(TABLE1, -LOAD, k_r=K_R, kind="tensionless"),
    "shear-soft-linear-ktheta": _case(SHEAR_SOFT, -LOAD, k_r=K_R, k_theta=K_THETA),
    "shear-soft-collapsible": _case(SHEAR_SOFT, -LOAD, k_r=K_R, kind="collapsible"),
    # Spokes that keep a fifth of K_r in compression: the FE spring tables have the two slopes.
    "bilinear-inward": _case(TABLE1, -LOAD, k_r=K_R, kind="bilinear", k_r_compression=K_R_COMPRESSION),
    "bilinear-preload": _case(
        TABLE1, -LOAD, k_r=K_R, kind="bilinear", k_r_compression=K_R_COMPRESSION, pre_deformation=PRELOAD
    ),
}
UNILATERAL = [name for name, case in CASES.items() if case.foundation.unilateral]
#: Meshes (n_circ, n_layers) of the refinement study, halving the element size; the middle one is the default.
MESHES = ((180, 2), (360, 4), (720, 8))
STUDY_CASE = "shear-soft-linear-ktheta"  # the hardest to resolve through the thickness


@functools.cache
def fe(name: str, n_circ: int = 360, n_layers: int = 4) -> FEStaticResult:
    """FE solution of a case, once per session and mesh."""
    case = CASES[name]
    return solve_static_fe(case.tire, case.loads, n_circ=n_circ, n_layers=n_layers)


@functools.cache
def ring(name: str) -> StaticResult:
    """Ring-model solution of a case."""
    case = CASES[name]
    return solve_static(case.tire, case.loads, harmonics=HARMONICS, grid_points=GRID_POINTS)


def u_r_error(name: str) -> float:
    """max |u_r − u_r,FE| over the FE centroid nodes / peak |u_r,FE|."""
    result = fe(name)
    u = ring(name).displacement(result.theta)[:, 0]
    return float(np.max(np.abs(u - result.centroid.u_r)) / np.max(np.abs(result.centroid.u_r)))


def arc_edge_error(name: str) -> float:
    """Largest distance [rad] between matching collapsed-arc edges (inf if the arc counts differ)."""
    a, b = np.array(fe(name).collapsed_arcs), np.array(ring(name).collapsed_arcs)
    if a.shape != b.shape:
        return float("inf")
    return float(np.max(np.abs(a - b))) if a.size else 0.0


@pytest.mark.parametrize("name", CASES)
def test_radial_displacement_matches_ring_model(name: str) -> None:
    assert u_r_error(name) <= U_R_TOLERANCE


@pytest.mark.parametrize("name", UNILATERAL)
def test_collapsed_arc_edges_match_ring_model(name: str) -> None:
    assert fe(name).collapsed_arcs, "the load should collapse part of the foundation"
    assert arc_edge_error(name) <= ARC_EDGE_TOLERANCE


@pytest.mark.parametrize("name", CASES)
def test_fe_hub_force_balances_load(name: str) -> None:
    result = fe(name)
    assert result.equilibrium_error <= EQUILIBRIUM_TOLERANCE
    # A ring pushed up at θ = 0 (F_r < 0) loads the hub upwards (docs/model.md §7).
    assert np.sign(result.hub_force[1]) == -np.sign(CASES[name].load)


@pytest.mark.parametrize("name", UNILATERAL)
def test_fe_springs_obey_the_unilateral_law(name: str) -> None:
    """CalculiX's converged spring forces follow the foundation law: K_r (w + u0) w_s where full, the law's
    retained fraction of it (none for collapsible and tensionless, K_rc/K_r for bilinear) where reduced."""
    result = fe(name)
    fnd = CASES[name].foundation
    scale = np.max(np.abs(result.spring_tension))
    law = fnd.law.force(fnd.k_r * result.spring_weight, result.deformation)
    assert result.complementarity_error <= COMPLEMENTARITY_TOLERANCE
    assert np.max(np.abs(result.spring_tension - law)) <= COMPLEMENTARITY_TOLERANCE * scale
    assert result.iterations > 1  # Newton really iterated on the spring states


def test_mesh_refinement_changes_peak_far_below_tolerance() -> None:
    peaks = [np.max(np.abs(fe(STUDY_CASE, *mesh).centroid.u_r)) for mesh in MESHES]
    assert abs(peaks[-1] - peaks[-2]) <= MESH_TOLERANCE * peaks[-1]


def test_cylindrical_orthotropy_axes() -> None:
    """Hoop-stiff, radially soft ring (E_θ/E_r = 100) under uniform pressure breathes as E_θ dictates."""
    tire = Tire(ring=Ring(**dict(TABLE1, E_r=2e7), section="exact"), foundation=Foundation(k_r=K_R))
    load = DistributedLoad(radial=lambda th: np.full_like(th, -LOAD / (2 * np.pi)))
    result = solve_static_fe(tire, load, n_circ=90, n_layers=2)
    expected = solve_static(tire, load, harmonics=8).displacement([0.0])[0, 0]
    assert np.mean(result.centroid.u_r) == pytest.approx(expected, rel=ORTHOTROPY_TOLERANCE)
    # The soft radial direction shows as a through-thickness squeeze: the outer edge moves in further.
    assert np.mean(result.outer.u_r) < np.mean(result.inner.u_r) < 0


def test_tangential_springs_act_in_the_hoop_direction() -> None:
    """A uniform tangential load at the inner edge turns the ring rigidly by u_θ = F_θ/K_θ."""
    tire = Tire(ring=Ring(**TABLE1, section="exact"), foundation=Foundation(k_r=K_R, k_theta=K_THETA))
    force = 100.0  # N/rad
    load = DistributedLoad(tangential=lambda th: np.full_like(th, force), edge="inner")
    result = solve_static_fe(tire, load, n_circ=90, n_layers=2)
    rotation = np.full(result.inner.theta.size, force / K_THETA)
    assert result.inner.u_theta == pytest.approx(rotation, rel=ROTATION_TOLERANCE)
    assert np.max(np.abs(result.inner.u_r)) <= ROTATION_TOLERANCE * force / K_THETA


def test_missing_or_failing_ccx_is_a_clear_error(tmp_path) -> None:
    case = CASES["linear-inward"]
    with pytest.raises(CalculixError, match="not found"):
        solve_static_fe(case.tire, case.loads, n_circ=16, n_layers=2, ccx="no-such-ccx-binary")
    with pytest.raises(CalculixError, match="exit code 1"):
        solve_static_fe(case.tire, case.loads, n_circ=16, n_layers=2, ccx="false", workdir=tmp_path)


def report() -> None:
    """Print the agreement table of ``tests/data/fe/README.md``."""
    print(f"ccx {fe('linear-inward').ccx_version}; ring model N = {HARMONICS}, M = {GRID_POINTS}")
    columns = ("case", "peak u_r FE [mm]", "max err / peak", "arc edges FE [deg]", "arc error [deg]")
    print("| " + " | ".join((*columns, "equilibrium", "ccx [s]", "Newton it.")) + " |")
    print("|---|---|---|---|---|---|---|---|")
    for name in CASES:
        r = fe(name)
        peak = r.centroid.u_r[np.argmax(np.abs(r.centroid.u_r))]
        arcs = "; ".join(f"[{np.degrees(a):.2f}, {np.degrees(b):.2f}]" for a, b in r.collapsed_arcs) or "-"
        arc_err = f"{np.degrees(arc_edge_error(name)):.3f}" if r.collapsed_arcs else "-"
        print(
            f"| {name} | {peak * 1e3:.4f} | {u_r_error(name):.3%} | {arcs} | {arc_err} | "
            f"{r.equilibrium_error:.1e} | {r.wall_time:.1f} | {r.iterations} |"
        )
    print("\nmesh study,", STUDY_CASE)
    for mesh in MESHES:
        r = fe(STUDY_CASE, *mesh)
        print(f"| {mesh[0]} x {mesh[1]} | {np.max(np.abs(r.centroid.u_r)) * 1e3:.6f} mm | {r.wall_time:.1f} s |")


if __name__ == "__main__":
    report()
