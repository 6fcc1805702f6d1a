"""Finite-element cross-check of the laminated ring's road contact, Wang (2015) Ch. 4 (docs/model.md §8).

Each case is solved by :func:`ringtire.contact.solve_contact` (harmonic Timoshenko ring + radial-spring
tread, active-set contact) and by :func:`ringtire.validation.calculix_contact.solve_contact_fe`
(plane-stress CalculiX continuum: ring, bonded tread annulus, rigid flat road through gap elements; see
``tests/data/fe/contact/README.md``). The FE runs take ~3-5 s each and are built and run here (no stored
results); all of them start at once in a thread pool, once per module.

Without ``ccx`` on PATH the tests skip, except on CI (environment variable ``CI`` set), where they fail.
Run ``python tests/validation/test_fe_contact.py`` to print the agreement table of the README.

References
----------
.. [Wang2015] C. Wang, A laminated ring on elastic foundation model with application to analysis of
   tire-road contact, PhD diss., Clemson Univ., 2015.
"""

from __future__ import annotations

import functools
import os
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import pytest

from ringtire import Foundation, Ring, Tire
from ringtire.contact import ContactResult, solve_contact
from ringtire.params import Tread
from ringtire.validation.calculix import CalculixError
from ringtire.validation.calculix_contact import FEContactResult, contact_agreement, solve_contact_fe

pytestmark = pytest.mark.fe

#: Acceptance (issue 4): |F_z,ring − F_z,FE| ≤ 3 % of F_z,FE. The FE discretisation error is ~1e-5 and
#: the tread-softness error ~2e-4 of F_z (mesh and sensitivity studies), so this measures the ring model.
FORCE_TOLERANCE = 0.03
#: Contact length, relative: 3 %. The ring model's patch is 1-2 % shorter; the rest of the budget covers
#: the FE's edge layer of the soft tread shear (h_t √(G_t/E_t) ≈ 0.3 mm, ~1 % at 5 mm) and the node
#: spacings (0.35 mm FE, ~1 mm ring grid, edges interpolated).
LENGTH_TOLERANCE = 0.03
#: RMS pressure difference over the patch relative to the FE peak: 3 %. Observed ≤ 1.4 %; what remains
#: is the edge shift (a steep pressure drop moved by ~0.2 mm) and the FE's nodal pressure recovery.
PRESSURE_RMS_TOLERANCE = 0.03
#: Road force vs hub force in the FE model: residual controls 1e-8, 7 printed digits (observed ≤ 5e-8).
EQUILIBRIUM_TOLERANCE = 1e-6
#: FE gaps relative to δ: the gaps are recomputed from displacements printed to 7 digits (~1e-6 of δ)
#: and closed gaps penetrate by F/k, 1e-6 of the tread compression (PENALTY_RATIO).
GAP_TOLERANCE = 1e-5
#: FE mesh study (element angle in the patch halved): F_z must move by < 0.1 × FORCE_TOLERANCE and the
#: contact length by < 1 % (≈ one FE node spacing at 5 mm), so that the FE is a reference.
MESH_FORCE_TOLERANCE = 0.1 * FORCE_TOLERANCE
MESH_LENGTH_TOLERANCE = 0.01
#: Tread softness 1e-3 → 1e-4 (hoop and shear moduli / E_t): F_z within 0.1 % (the brief's insensitivity
#: level); observed 2.4e-4.
SOFTNESS_TOLERANCE = 1e-3
#: FE with the ring model's own contact kinematics (gap along the undeformed ray, radial pressure) vs the
#: ring model: only the continuum vs Timoshenko ring differ, which the static FE check puts at < 0.02 %;
#: 0.2 % leaves a margin (observed ≤ 0.03 %).
RAY_FORCE_TOLERANCE = 0.002

#: Ring-model resolution: N = 128 harmonics, M = 2048 grid points (0.18°, ~1 mm at the tread surface).
HARMONICS = 128
GRID_POINTS = 2048

#: Thesis Table 1 ring, K_r of Table 1, K_θ = 0; the issue's tread (h_t = 10 mm, E_t = 10 MPa).
RING = dict(radius=0.30, thickness=0.02, width=0.10, E_theta=2e9, G=7.7e8)
K_R = 1e5  # N/m/rad
TREAD = dict(thickness=0.01, modulus=1e7)
DEFLECTIONS = (5e-3, 10e-3, 20e-3)  # m
FOUNDATIONS = ("linear", "collapsible")
#: Variants run beside the acceptance set: (foundation, δ, FE options).
STUDY: dict[str, tuple[str, float, tuple[tuple[str, Any], ...]]] = {
    "mesh-fine": ("collapsible", 5e-3, (("fine_angle", np.deg2rad(0.0625)),)),
    "soft-1e-4": ("linear", 20e-3, (("tread_softness", 1e-4),)),
    "ray-collapsible": ("collapsible", 20e-3, (("contact", "radial"),)),
    "ray-linear": ("linear", 20e-3, (("contact", "radial"),)),
    "ray-bilinear": ("bilinear", 20e-3, (("contact", "radial"),)),
}
#: The bilinear foundation (docs/model.md §6.6) at one deflection: spokes keeping a fifth of K_r in compression.
CASES = [(kind, d) for kind in FOUNDATIONS for d in DEFLECTIONS] + [("bilinear", 10e-3)]
K_R_COMPRESSION = 2e4  # N/m/rad


def tire(kind: str) -> Tire:
    k_rc = K_R_COMPRESSION if kind == "bilinear" else None
    return Tire(
        ring=Ring(**RING, section="exact"),
        foundation=Foundation(k_r=K_R, kind=kind, k_r_compression=k_rc),
        tread=Tread(**TREAD),
    )


@functools.cache
def fe_runs() -> dict[Any, FEContactResult]:
    """All FE runs of the module, started at once (CalculiX runs single-threaded; one per core)."""
    jobs: dict[Any, tuple[str, float, dict[str, Any]]] = {case: (*case, {}) for case in CASES}
    jobs.update({name: (kind, d, dict(opts)) for name, (kind, d, opts) in STUDY.items()})
    with ThreadPoolExecutor(max_workers=max(1, min(4, os.cpu_count() or 1))) as pool:
        futures = {key: pool.submit(solve_contact_fe, tire(kind), d, **opts) for key, (kind, d, opts) in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


def fe(key: Any) -> FEContactResult:
    return fe_runs()[key]


@functools.cache
def ring(kind: str, deflection: float) -> ContactResult:
    return solve_contact(tire(kind), deflection=deflection, harmonics=HARMONICS, grid_points=GRID_POINTS)


@functools.cache
def agreement(kind: str, deflection: float) -> dict[str, float]:
    return contact_agreement(fe((kind, deflection)), ring(kind, deflection))


@pytest.mark.parametrize(("kind", "deflection"), CASES)
def test_vertical_force_matches_ring_model(kind: str, deflection: float) -> None:
    assert abs(agreement(kind, deflection)["force_error"]) <= FORCE_TOLERANCE


@pytest.mark.parametrize(("kind", "deflection"), CASES)
def test_contact_length_and_pressure_match_ring_model(kind: str, deflection: float) -> None:
    numbers = agreement(kind, deflection)
    assert abs(numbers["length_error"]) <= LENGTH_TOLERANCE
    assert numbers["pressure_rms"] <= PRESSURE_RMS_TOLERANCE


@pytest.mark.parametrize(("kind", "deflection"), CASES)
def test_fe_road_force_balances_hub_force(kind: str, deflection: float) -> None:
    result = fe((kind, deflection))
    assert result.equilibrium_error <= EQUILIBRIUM_TOLERANCE
    assert result.force[1] > 0 and abs(result.force[0]) <= EQUILIBRIUM_TOLERANCE * result.force[1]
    # Signorini on the FE nodes: gap ≈ 0 where the road pushes, no penetration anywhere
    tol = GAP_TOLERANCE * deflection
    closed = result.normal_force > 0
    assert np.all(np.abs(result.gap[closed]) <= tol) and np.all(result.gap >= -tol)


def test_fe_collapsible_foundation_collapses_below_the_hub() -> None:
    """The collapsed arc of the FE springs matches the ring model's (it is the foundation's ±62° arc)."""
    for d in DEFLECTIONS:
        arcs_fe, arcs_ring = (
            np.array(fe(("collapsible", d)).collapsed_arcs),
            np.array(ring("collapsible", d).collapsed_arcs),
        )
        assert arcs_fe.shape == arcs_ring.shape == (1, 2)
        assert arcs_fe == pytest.approx(arcs_ring, abs=np.deg2rad(0.1))


def test_fe_mesh_refinement_changes_little() -> None:
    base, fine = fe(("collapsible", 5e-3)), fe("mesh-fine")
    assert abs(fine.force[1] - base.force[1]) <= MESH_FORCE_TOLERANCE * fine.force[1]
    assert abs(fine.contact_length - base.contact_length) <= MESH_LENGTH_TOLERANCE * fine.contact_length


def test_fe_insensitive_to_tread_softness() -> None:
    base, soft = fe(("linear", 20e-3)), fe("soft-1e-4")
    assert abs(soft.force[1] - base.force[1]) <= SOFTNESS_TOLERANCE * base.force[1]


@pytest.mark.parametrize("kind", [*FOUNDATIONS, "bilinear"])
def test_ray_contact_fe_reproduces_ring_model_force(kind: str) -> None:
    """With the ring model's own contact kinematics the FE force agrees to the static check's level."""
    result = fe(f"ray-{kind}")
    assert result.force[1] == pytest.approx(ring(kind, 20e-3).force[1], rel=RAY_FORCE_TOLERANCE)


def test_missing_ccx_is_a_clear_error() -> None:
    with pytest.raises(CalculixError, match="not found"):
        solve_contact_fe(tire("linear"), 5e-3, ccx="no-such-ccx-binary")


def report() -> None:
    """Print the agreement, mesh, sensitivity and timing tables of ``tests/data/fe/contact/README.md``."""
    print(f"ccx {fe(CASES[0]).ccx_version}; ring model N = {HARMONICS}, M = {GRID_POINTS}")
    print(
        "| foundation | δ [mm] | F_z FE [N] | F_z ring [N] | force err | L FE [mm] | L ring [mm] | L err | "
        "p RMS / peak | peak err | equilibrium | ccx [s] | Newton it. |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for kind, d in CASES:
        f, r, a = fe((kind, d)), ring(kind, d), agreement(kind, d)
        print(
            f"| {kind} | {d * 1e3:g} | {f.force[1]:.2f} | {r.force[1]:.2f} | {a['force_error']:+.3%} | "
            f"{f.contact_length * 1e3:.2f} | {r.contact_length * 1e3:.2f} | {a['length_error']:+.2%} | "
            f"{a['pressure_rms']:.2%} | {a['peak_error']:+.2%} | {f.equilibrium_error:.1e} | {f.wall_time:.1f} | "
            f"{f.iterations} |"
        )
    for name, (kind, d, _) in STUDY.items():
        f, r = fe(name), ring(kind, d)
        base = fe((kind, d))
        print(
            f"{name}: F_z = {f.force[1]:.3f} N (base {base.force[1]:.3f}, ring {r.force[1]:.3f}), "
            f"L = {f.contact_length * 1e3:.3f} mm (base {base.contact_length * 1e3:.3f}, ring "
            f"{r.contact_length * 1e3:.3f})"
        )
    t = tire("collapsible")
    solve_contact(t, deflection=20e-3, harmonics=64)  # warm-up (imports, caches)
    start = time.perf_counter()
    repeats = 20
    for _ in range(repeats):
        solve_contact(t, deflection=20e-3, harmonics=64)
    t_ring = (time.perf_counter() - start) / repeats
    t_fe = fe(("collapsible", 20e-3)).wall_time
    print(f"collapsible 20 mm: ccx {t_fe:.2f} s, ringtire N=64 {t_ring * 1e3:.2f} ms, ratio {t_fe / t_ring:.0f}")


if __name__ == "__main__":
    report()
