"""Frictionless contact of the laminated ring (Ch. 4): limits, complementarity, methods, equilibrium."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq

import ringtire as rt
from ringtire.contact import solve_contact, stiffness_curve
from ringtire.params import Tread

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8)
TREAD = Tread(thickness=0.01, modulus=1.0e7)

#: Signorini residuals of the active-set solution: g = 0 on the contact set to round-off of the solves.
SIGNORINI_TOL = 1e-9
#: The P-controller stops at a relative pressure change of rtol = 1e-12 (rate ~0.997 per update).
FEEDBACK_AGREEMENT = 1e-7


def tire(kind: str = "linear", ring: rt.Ring = RING, **fnd) -> rt.Tire:
    return rt.Tire(ring=ring, foundation=rt.Foundation(k_r=1e5, kind=kind, **fnd), tread=TREAD)


@pytest.fixture(scope="module", params=["linear", "collapsible"])
def flat_20mm(request):
    return solve_contact(tire(request.param), deflection=0.02, harmonics=64)


def test_signorini_conditions(flat_20mm):
    res = flat_20mm
    p, g = res.pressure_force, res.gap
    window = np.isfinite(g)
    depth = 0.02
    assert np.all(p >= 0)
    assert np.all(g[window] >= -SIGNORINI_TOL * depth)
    assert np.all(np.abs(g[p > 0]) <= SIGNORINI_TOL * depth)  # contact: no gap
    assert np.all(p[window & (g > SIGNORINI_TOL * depth)] == 0)  # gap: no pressure
    assert res.in_contact.sum() >= 10


def test_road_force_equals_hub_force_and_is_vertical_on_a_flat_road(flat_20mm):
    fx, fz = flat_20mm.force
    hx, hz = flat_20mm.hub_force
    assert fz > 0
    assert hz == pytest.approx(fz, rel=1e-10)
    assert abs(fx) <= 1e-10 * fz and abs(hx) <= 1e-9 * fz


def test_flat_road_contact_is_symmetric(flat_20mm):
    p = flat_20mm.pressure_force
    m = p.size
    # The grid θ_j = −π + 2πj/m is mirror-symmetric about θ = 0 (index m/2): θ_{m−j} = −θ_j.
    mirror = p[(m - np.arange(m)) % m]
    assert np.abs(mirror - p).max() <= 1e-9 * p.max()
    a, b = flat_20mm.contact_edges
    assert a == pytest.approx(-b, rel=1e-9)


def test_very_stiff_ring_reduces_to_independent_tread_springs():
    """Rigid ring (E, G × 1e6): the ring translates by a, each tread fibre is a spring, closed form in a."""
    stiff = dataclasses.replace(RING, E_theta=RING.E_theta * 1e6, G=RING.G * 1e6)
    t = tire(ring=stiff)
    delta, r_t, k_t, k_r = 0.02, t.outer_radius, t.tread_stiffness, t.foundation.k_r
    res = solve_contact(t, deflection=delta, harmonics=128, grid_points=4096)

    # Tread fibre at θ: compression −(g0(θ) + a cos θ) with g0 = (R_t − δ)/cos θ − R_t; the rigid ring on the
    # foundation carries F = π K_r a. Force balance in a by quadrature on a fine θ grid (exact integrals).
    th = np.linspace(-np.pi / 2 + 1e-9, np.pi / 2 - 1e-9, 400_001)
    g0 = (r_t - delta) / np.cos(th) - r_t

    def balance(a: float) -> float:
        p = k_t * np.maximum(-(g0 + a * np.cos(th)), 0.0)
        return np.trapezoid(p * np.cos(th), th) - np.pi * k_r * a

    a = brentq(balance, 0.0, delta)
    force = np.pi * k_r * a
    # Edge: g0 + a cos θ = 0, i.e. a c² − R_t c + (R_t − δ) = 0 for c = cos θ (the root near 1).
    c = (r_t - np.sqrt(r_t**2 - 4 * a * (r_t - delta))) / (2 * a)
    x_edge = (r_t - delta) * np.tan(np.arccos(c))
    # The grid (0.09°) resolves the pressure kink at the edges: trapezoid error O(Δθ²) ≈ 1e-5.
    assert res.force[1] == pytest.approx(force, rel=2e-4)
    assert res.contact_edges[1] == pytest.approx(x_edge, rel=2e-3)


@pytest.mark.parametrize("kind", ["linear", "collapsible"])
def test_feedback_controller_equals_the_complementarity_solver(kind):
    t = tire(kind)
    lcp = solve_contact(t, deflection=0.015, harmonics=48)
    fb = solve_contact(t, deflection=0.015, harmonics=48, method="feedback", rtol=1e-12)
    assert fb.force[1] == pytest.approx(lcp.force[1], rel=FEEDBACK_AGREEMENT)
    assert np.abs(fb.pressure_force - lcp.pressure_force).max() <= FEEDBACK_AGREEMENT * lcp.pressure_force.max() * 10
    assert np.array_equal(fb.static.collapsed, lcp.static.collapsed)
    assert fb.iterations > 100 * lcp.iterations  # the P-controller is a first-order method


def test_collapsible_foundation_is_softer_and_complementary():
    lin = solve_contact(tire("linear"), deflection=0.02)
    col = solve_contact(tire("collapsible"), deflection=0.02)
    assert col.force[1] < 0.7 * lin.force[1]
    d = col.static.u_r + col.tire.foundation.pre_deformation
    assert np.all(d[col.static.collapsed] <= 0) and np.all(d[~col.static.collapsed] >= 0)
    assert col.collapsed_arcs and col.collapsed_arcs[0][0] < 0 < col.collapsed_arcs[0][1]


def test_prescribed_load_recovers_the_deflection():
    t = tire("collapsible", pre_deformation=1e-3)
    ref = solve_contact(t, deflection=0.018)
    res = solve_contact(t, load=ref.force[1])
    assert res.deflection == pytest.approx(0.018, rel=1e-8)
    assert res.force[1] == pytest.approx(ref.force[1], rel=1e-9)


def test_stiffness_curve_is_monotone_and_warm_start_changes_nothing():
    t = tire("collapsible")
    deflections = np.linspace(0.004, 0.024, 6)
    curve = stiffness_curve(t, None, deflections)
    forces = np.array([r.force[1] for r in curve])
    assert np.all(np.diff(forces) > 0)
    cold = solve_contact(t, deflection=deflections[3])
    assert forces[3] == pytest.approx(cold.force[1], rel=1e-12)


def test_force_converges_in_harmonics_and_grid():
    t = tire("collapsible")
    # In N on a fixed grid: the differences fall by more than 10 each doubling (measured 28, 75).
    f = np.array([solve_contact(t, deflection=0.02, harmonics=n, grid_points=1080).force[1] for n in (16, 32, 64, 128)])
    d = np.abs(np.diff(f))
    assert np.all(d[1:] < 0.1 * d[:-1])
    # In the grid at fixed N: the contact set's edges are resolved to the spacing; the force moves by ~1e-4.
    g = np.array([solve_contact(t, deflection=0.02, harmonics=64, grid_points=m).force[1] for m in (540, 2160)])
    assert np.abs(g - f[2]).max() < 2e-4 * f[2]


def test_bad_input():
    with pytest.raises(rt.ParameterError, match="Tire.tread = None"):
        solve_contact(rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5)), deflection=0.01)
    with pytest.raises(rt.ParameterError, match="lifts the tire off the road"):
        solve_contact(tire(), deflection=-0.001)
    with pytest.raises(rt.ParameterError, match="through the rim"):
        solve_contact(tire(), deflection=0.2, rim_radius=0.15)
    with pytest.raises(rt.ParameterError, match="exactly one of deflection"):
        solve_contact(tire(), deflection=0.01, load=100.0)
    with pytest.raises(rt.ParameterError, match="load = -5"):
        solve_contact(tire(), load=-5.0)
    with pytest.raises(rt.ParameterError, match="method = 'newton'"):
        solve_contact(tire(), deflection=0.01, method="newton")
    with pytest.raises(rt.ParameterError, match=r"Tread.thickness = 0.4 m: must be < Ring.radius"):
        rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5), tread=Tread(thickness=0.4, modulus=1e7))
    with pytest.raises(rt.ParameterError, match="exactly one of modulus"):
        Tread(thickness=0.01)


def test_pre_deformation_delays_the_collapse_and_keeps_equilibrium():
    """u0 > 0 (pre-tensioned spokes): a spring collapses only where w < −u0, so the arc shrinks and the
    road force stays equal to the hub force (the released pre-load K_r u0 is in the compensation force)."""
    base = solve_contact(tire("collapsible"), deflection=0.02)
    pre = solve_contact(tire("collapsible", pre_deformation=2e-3), deflection=0.02)
    d = pre.static.u_r + 2e-3
    assert np.all(d[pre.static.collapsed] <= 0) and np.all(d[~pre.static.collapsed] >= 0)
    assert pre.collapsed_arcs[0][1] < base.collapsed_arcs[0][1]
    assert pre.force[1] > base.force[1]
    assert pre.hub_force[1] == pytest.approx(pre.force[1], rel=1e-10)


def test_a_ring_its_foundation_barely_holds_meets_the_gap_checks():
    """K_r = 16 N/m/rad, no K_θ, pre-compressed (a random design, seed 8, that failed): the sets' solve has a
    condition number of ~1e8 and ended 1.1e-10 m off a 3.6e-13 m gap tolerance; one refinement step on the
    converged sets brings it to round-off."""
    ring = rt.Ring(radius=0.6894396975592628, thickness=0.006284023935981387, width=0.4427732630358594,
                   E_theta=5585754257.701836, G=23338133.05090429, section="thin")  # fmt: skip
    tire = rt.Tire(
        ring=ring,
        foundation=rt.Foundation(k_r=15.95364200340845, kind="collapsible", pre_deformation=-8.897810447573511e-05),
        tread=Tread(thickness=0.028725878118087477, modulus=3051356.809217516),
    )
    res = solve_contact(tire, deflection=0.00035901484047731204, harmonics=15)
    assert res.force[1] == pytest.approx(res.hub_force[1], rel=1e-8)
    in_contact = res.pressure_force > 0
    assert in_contact.any() and np.abs(res.gap[in_contact]).max() <= 1e-9 * res.deflection
