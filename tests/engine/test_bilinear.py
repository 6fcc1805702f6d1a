"""The bilinear radial foundation (docs/model.md §6.6): one law object, honoured by every solver.

* ``collapsible`` is ``bilinear`` with K_rc = 0: both paths give bit-identical results in statics (both
  unilateral methods), contact, Newmark dynamics, rolling, the Campbell diagrams and the modes.
* The limits: K_rc = K_r is the linear foundation exactly, and the results move continuously (to first
  order in the difference) towards the linear and the collapsible foundation.
* Checks the solver did not produce: the rigid-ring stiffness π ((K_r + K_rc)/2 + K_θ) in closed form, the
  uniform-pressure breathing on either side of the pre-deformation's threshold, the dense harmonic system
  on the solved set (not the engine's grid-space Schur route), the spring law of the solved state.

References
----------
.. [Wang2015] C. Wang, A laminated ring on elastic foundation model with application to analysis of
   tire-road contact, PhD diss., Clemson Univ., 2015.
"""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.contact import solve_contact
from ringtire.excitations import Constant, Forcing, HalfSine
from ringtire.model import harmonics
from ringtire.model.ring import UR, section_constants, stiffness
from ringtire.model.rotating import Rotation
from ringtire.params import Tread
from ringtire.roads import Cleat
from ringtire.solvers.dynamic import RoadContact, solve_dynamic
from ringtire.solvers.modal import campbell, natural_frequencies
from ringtire.solvers.partial import partial_campbell, partial_critical_speed

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8, density=1100.0)
TREAD = Tread(thickness=0.01, modulus=1.0e7)
LOAD = rt.GaussianLoad(radial=-1000.0, sigma=0.02)
PULSE = Forcing(rt.GaussianLoad(radial=-3000.0, sigma=0.02), HalfSine(duration=0.01))
K_R = 1e5  # N/m/rad, thesis Table 1

#: Static solutions against each other or a dense reference: the active set solves its sets exactly
#: (round-off of a Cholesky solve of ~100 unknowns, 1e-13 of the deflection).
EXACT_RTOL = 1e-10
#: Rigid-ring closed form: the ring's own flexibility, K_r R³/(E_θ I) ~ 1e-7 at E_θ = 2e16 Pa, and the
#: trapezoid rule over the kink of the law at θ = ±π/2 (where cos² θ has a double zero), 1e-7 at M = 1024.
RIGID_RTOL = 1e-5


def tire(tread: bool = False, **foundation: float | str) -> rt.Tire:
    return rt.Tire(ring=RING, foundation=rt.Foundation(k_r=K_R, **foundation), tread=TREAD if tread else None)


def bilinear(k_rc: float, tread: bool = False, **foundation: float) -> rt.Tire:
    return tire(tread, kind="bilinear", k_r_compression=k_rc, **foundation)


# ------------------------------------------------------------------------------------------- the law
def test_the_law_of_a_bilinear_foundation_retains_k_rc_over_k_r():
    law = bilinear(2.5e4).foundation.law
    assert (law.name, law.side, law.retained, law.removed) == ("bilinear", +1, 0.25, 0.75)
    np.testing.assert_array_equal(law.force(K_R, [-2e-3, 0.0, 3e-3]), [-0.25 * K_R * 2e-3, 0.0, K_R * 3e-3])
    zero, collapsible = bilinear(0.0).foundation.law, tire(kind="collapsible").foundation.law
    assert (zero.side, zero.retained, zero.removed) == (collapsible.side, collapsible.retained, collapsible.removed)
    full = bilinear(K_R).foundation
    assert full.law.removed == 0.0 and not full.unilateral  # K_rc = K_r: the linear foundation
    assert not rt.Foundation(k_r=0.0, kind="bilinear", k_r_compression=0.0).unilateral


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        (dict(k_r_compression=-1.0), r"Foundation\.k_r_compression = -1\.0 N/m/rad: must be >= 0 \(K_rc"),
        (dict(k_r_compression=2e5), r"Foundation\.k_r_compression = 200000\.0 N/m/rad: must be <= k_r = 100000\.0"),
        (dict(k_r_compression=float("nan")), r"Foundation\.k_r_compression = nan N/m/rad: must be finite"),
        (dict(), r"Foundation\.k_r_compression: is required for kind = 'bilinear'"),
    ],
)
def test_bad_compressed_side_stiffness_is_refused(kwargs, pattern):
    with pytest.raises(rt.ParameterError, match=pattern):
        rt.Foundation(k_r=K_R, kind="bilinear", **kwargs)


@pytest.mark.parametrize("kind", ["linear", "collapsible", "tensionless"])
def test_k_r_compression_belongs_to_the_bilinear_kind_only(kind):
    with pytest.raises(rt.ParameterError, match=rf"k_r_compression = 0\.0 N/m/rad: only for kind = 'bilinear', "
                       rf"not kind = '{kind}'"):  # fmt: skip
        rt.Foundation(k_r=K_R, kind=kind, k_r_compression=0.0)


# ------------------------------------------------------------------ collapsible = bilinear with zero
@pytest.mark.parametrize("method", ["active-set", "compensation"])
def test_static_collapsible_is_bilinear_with_zero(method):
    for extra in (dict(), dict(pre_deformation=2e-3, k_theta=3e4)):
        a = rt.solve_static(tire(kind="collapsible", **extra), LOAD, harmonics=50, method=method)
        b = rt.solve_static(bilinear(0.0, **extra), LOAD, harmonics=50, method=method)
        np.testing.assert_array_equal(a.coeffs, b.coeffs)
        np.testing.assert_array_equal(a.collapsed, b.collapsed)
        assert a.hub_force == b.hub_force and a.iterations == b.iterations


def test_contact_collapsible_is_bilinear_with_zero():
    a = solve_contact(tire(True, kind="collapsible", pre_deformation=1e-3), deflection=0.02, harmonics=32)
    b = solve_contact(bilinear(0.0, True, pre_deformation=1e-3), deflection=0.02, harmonics=32)
    np.testing.assert_array_equal(a.pressure_force, b.pressure_force)
    np.testing.assert_array_equal(a.static.coeffs, b.static.coeffs)
    assert a.force == b.force and a.collapsed_arcs == b.collapsed_arcs


@pytest.mark.parametrize("method", ["active-set", "compensation"])
def test_newmark_collapsible_is_bilinear_with_zero(method):
    runs = [
        solve_dynamic(t, PULSE, t_end=0.02, dt=2e-4, harmonics=16, method=method)
        for t in (tire(kind="collapsible", c_r=36.0), bilinear(0.0, c_r=36.0))
    ]
    for name in ("hub_force", "hub_force_damping", "displacements", "collapsed", "iterations"):
        np.testing.assert_array_equal(getattr(runs[0], name), getattr(runs[1], name), err_msg=name)


def roll(t: rt.Tire, speed: float = 60 / 3.6, deflection: float = 0.02):
    """A cleat pass at ``speed`` [m/s] in the space-fixed frame of the rolling ring."""
    return solve_dynamic(
        t,
        Forcing((), Constant(value=0.0)),
        t_end=0.02,
        dt=4e-4,
        harmonics=32,
        initial="static",
        rotation=Rotation(speed=-speed / (t.outer_radius - deflection)),
        contact=RoadContact(road=Cleat(shape="rectangular", height=0.01, width=0.02), deflection=deflection,
                            travel_speed=speed, start=0.15),
        outputs=[0.2],
    )  # fmt: skip


def test_rolling_collapsible_is_bilinear_with_zero():
    a, b = roll(tire(True, kind="collapsible", c_r=36.0)), roll(bilinear(0.0, True, c_r=36.0))
    for name in ("hub_force", "road_force", "contact_pressure", "displacements", "collapsed"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    steady = [
        rt.solve_static(t, LOAD, harmonics=24, rotation=Rotation(speed=-50.0))
        for t in (tire(kind="collapsible", c_r=30.0), bilinear(0.0, c_r=30.0))
    ]
    np.testing.assert_array_equal(steady[0].coeffs, steady[1].coeffs)


def test_modes_and_campbell_collapsible_are_bilinear_with_zero():
    a, b = tire(kind="collapsible"), bilinear(0.0)
    np.testing.assert_array_equal(natural_frequencies(a, 8).frequency_hz, natural_frequencies(b, 8).frequency_hz)
    np.testing.assert_array_equal(campbell(a, [0.0, -40.0]).frequency_hz, campbell(b, [0.0, -40.0]).frequency_hz)
    arc = (-0.5, 0.5)
    pa, pb = (partial_campbell(t, [0.0, -40.0], arc, harmonics=8) for t in (a, b))
    np.testing.assert_array_equal(pa.frequency_hz, pb.frequency_hz)


# ------------------------------------------------------------------------------------- the limits
def test_k_rc_equal_to_k_r_is_the_linear_foundation():
    lin, full = tire(pre_deformation=1e-3), bilinear(K_R, pre_deformation=1e-3)
    np.testing.assert_array_equal(
        rt.solve_static(lin, LOAD, harmonics=50).coeffs, rt.solve_static(full, LOAD, harmonics=50).coeffs
    )
    a, b = (
        solve_dynamic(t, PULSE, t_end=0.01, dt=2e-4, harmonics=16) for t in (tire(c_r=36.0), bilinear(K_R, c_r=36.0))
    )
    np.testing.assert_array_equal(a.hub_force, b.hub_force)


@pytest.mark.parametrize("method", ["active-set", "compensation"])
def test_results_tend_to_the_linear_and_the_collapsible_ones_at_first_order(method):
    """|u(K_rc) − u(limit)| / |K_rc − K_rc,limit| is bounded and tends to a constant (the derivative) in
    both limits: halving the distance to the limit halves the difference (rate 1 to within 5 %)."""

    def peak(k_rc: float) -> float:
        return rt.solve_static(bilinear(k_rc), LOAD, harmonics=50, method=method, rtol=1e-13).displacement([0.0])[0, 0]

    for limit in (0.0, K_R):
        ref = peak(limit)
        eps = np.array([1e-2, 5e-3, 2.5e-3]) * K_R
        diffs = np.array([abs(peak(limit + (e if limit == 0 else -e)) - ref) for e in eps])
        rates = np.log2(diffs[:-1] / diffs[1:])
        np.testing.assert_allclose(rates, 1.0, atol=0.05)
    assert peak(0.0) < peak(0.3 * K_R) < peak(K_R) < 0  # a stiffer compressed side deflects less


# ------------------------------------------------------------------------------ independent checks
def test_rigid_ring_stiffness_is_the_mean_of_the_two_sides():
    """A rigid ring translated up by δ compresses the springs of the lower half, d = −δ cos θ: the vertical
    stiffness is ∫ k(θ) cos² θ dθ + π K_θ = π ((K_r + K_rc)/2 + K_θ) (u0 = 0)."""
    rigid = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2e16, G=7.7e15)
    k_rc, k_theta = 2e4, 3e4  # K_θ >= 1e-10 E_θ b h / R, the least the solver resolves beside this ring
    t = rt.Tire(ring=rigid, foundation=rt.Foundation(k_r=K_R, kind="bilinear", k_r_compression=k_rc, k_theta=k_theta))
    res = rt.solve_static(t, rt.PointLoad(radial=-1000.0), harmonics=40, grid_points=1024)
    delta = -res.displacement([0.0])[0, UR]
    assert 1000.0 / delta == pytest.approx(np.pi * ((K_R + k_rc) / 2 + k_theta), rel=RIGID_RTOL)
    assert res.collapsed_arcs == [pytest.approx([-np.pi / 2, np.pi / 2], abs=1e-5)]


@pytest.mark.parametrize("u0", [0.0, 1e-4])
@pytest.mark.parametrize("pressure", [-1e4, -4e3, 2e3])
def test_breathing_under_uniform_pressure_on_either_side_of_the_threshold(u0, pressure):
    """A uniform radial load q [N/rad] gives w = q / (D_m/R + K_r) until w + u0 = 0, then the compressed
    slope: w = −u0 + (q − q*) / (D_m/R + K_rc) with q* = −u0 (D_m/R + K_r) (docs/model.md §6.6)."""
    k_rc = 3e4
    stiff = section_constants(RING).D_m / RING.radius
    t = bilinear(k_rc, pre_deformation=u0)
    load = rt.DistributedLoad(radial=lambda th: np.full_like(th, pressure))
    w = rt.solve_static(t, load, harmonics=4).u_r
    q_star = -u0 * (stiff + K_R)
    expected = pressure / (stiff + K_R) if pressure >= q_star else -u0 + (pressure - q_star) / (stiff + k_rc)
    np.testing.assert_allclose(w, expected, rtol=EXACT_RTOL)


def test_static_solution_solves_the_dense_harmonic_system_of_its_set():
    """On its final set χ the harmonic coefficients solve K(n) U_n = Q_n + F_n, F_n the coefficients of the
    compensation force (1 − K_rc/K_r) K_r χ (w + u0) (docs/model.md §6.1), assembled here from K(n) (the engine
    solves the Schur complement on the grid instead)."""
    k_rc, u0, n_max, m = 1.5e4, 1e-3, 24, 256
    t = bilinear(k_rc, pre_deformation=u0, k_theta=2e4)
    res = rt.solve_static(t, [LOAD, rt.PointLoad(radial=300.0, theta=1.0)], harmonics=n_max, grid_points=m)
    k_n = stiffness(t, np.arange(n_max + 1))  # (N+1, 3, 3)
    x = res.coeffs
    removed = 1 - k_rc / K_R
    d = res.u_r + u0
    chi = res.collapsed
    np.testing.assert_array_equal(chi, d < 0)  # the set is the law's
    f = removed * K_R * np.where(chi, d, 0.0)  # compensation force [N/rad] on the grid
    # Residual per harmonic: K(n) U_n − Q_n − F_n with F_n the harmonic coefficients of f (radial).
    f_n = harmonics.decompose(f, n_max)
    resid = np.einsum("nij,nj->ni", k_n, x) - res.load_coeffs
    resid[:, UR] -= f_n
    scale = np.abs(res.load_coeffs).max()
    assert np.abs(resid).max() <= EXACT_RTOL * scale
    # The springs obey the law: K_r d where stretched, K_rc d where compressed.
    np.testing.assert_allclose(res.spring_force()[:, 0], np.where(chi, k_rc, K_R) * d, rtol=1e-13, atol=1e-12)
    assert res.equilibrium_error <= 1e-12


#: Half-periods of the bilinear breathing oscillator by Newmark: its period error (ωΔt)²/12 = 1.2e-5 at
#: ωΔt = 0.012 (observed 1e-5), with a margin for the interpolated zero crossings. The alternatives the
#: damped case rules out are 7e-3 (damper removed where compressed) and 2e-2 (damper kept whole) away.
OSCILLATOR_RTOL = 1e-4


@pytest.mark.parametrize("c_r", [0.0, 160.0])
def test_newmark_breathing_is_the_bilinear_oscillator(c_r):
    """A uniform radial pulse sets the ring breathing about w = 0 (u0 = 0): a piecewise linear oscillator.
    Each half-cycle starts and ends at w = 0, so the compressed ones last π/ω_d,c and the stretched ones
    π/ω_d,s, whatever the amplitude: ω² = (D_m/R + K)/m0, ω_d = ω √(1 − ζ²), ζ = C/(2 m0 ω), with K, C =
    K_rc, (K_rc/K_r) C_Er compressed and K_r, C_Er stretched (docs/model.md §5, §6.6). With C_Er = 160 the
    stretched side has ζ = 0.2 and the compressed one 0.11: its damper kept at the fraction K_rc/K_r, not
    removed (ζ = 0) nor whole (ζ = 0.23), is what the half-periods show."""
    ring = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e7, G=7.7e6, density=1100.0)
    k_rc = 0.5 * K_R
    t = rt.Tire(ring=ring, foundation=rt.Foundation(k_r=K_R, kind="bilinear", k_r_compression=k_rc, c_r=c_r))
    pulse = Forcing(rt.DistributedLoad(radial=lambda th: np.full_like(th, -50.0)), HalfSine(duration=1e-3))
    res = solve_dynamic(t, pulse, t_end=0.05, dt=2e-5, harmonics=2)
    c = section_constants(ring)
    stiff, damp = np.array([k_rc, K_R]), np.array([k_rc / K_R, 1.0]) * c_r  # compressed, stretched
    omega = np.sqrt((c.D_m / ring.radius + stiff) / c.m0)
    zeta = damp / (2 * c.m0 * omega)
    half = np.pi / (omega * np.sqrt(1 - zeta**2))
    w, time = res.u_r_bottom, res.t
    after = time > 1e-3
    i = np.flatnonzero(after[1:] & (np.sign(w[1:]) != np.sign(w[:-1])))  # crossings in (i, i + 1]
    crossings = time[i] - w[i] * (time[i + 1] - time[i]) / (w[i + 1] - w[i])
    lobes = np.diff(crossings)
    compressed = w[(i[:-1] + i[1:]) // 2 + 1] < 0
    assert compressed.sum() >= 3 and (~compressed).sum() >= 3
    np.testing.assert_allclose(lobes[compressed], half[0], rtol=OSCILLATOR_RTOL)
    np.testing.assert_allclose(lobes[~compressed], half[1], rtol=OSCILLATOR_RTOL)
    assert res.collapsed[after].any() and not res.collapsed[after].all()


def test_a_whole_circle_arc_is_the_uniform_compressed_side():
    """The partial foundation with the arc over the whole circle keeps K_rc and the same fraction of C_Er
    everywhere: the uniform foundation of stiffness K_rc (docs/model.md §12.5, §6.6), at rest and rolling."""
    k_rc, c_r = 3e4, 40.0
    speeds = [0.0, -60.0]
    softened = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=k_rc, c_r=c_r * k_rc / K_R))
    # No centrifugal tension: the "consistent" one depends on K_r through the breathing (docs/model.md §12.3).
    part = partial_campbell(bilinear(k_rc, c_r=c_r), speeds, (-np.pi, np.pi), harmonics=6, hoop_tension="none")
    uniform = partial_campbell(softened, speeds, None, harmonics=6, hoop_tension="none")
    np.testing.assert_allclose(part.frequency_hz, uniform.frequency_hz, rtol=1e-9)
    # The decay rates, but of the two zero-frequency modes (the free spin with K_θ = 0: their order is a tie).
    # Absolute to 1e-9 of the largest rate: the eigensolver's round-off on the nearly undamped modes.
    np.testing.assert_allclose(
        part.decay[:, 2:], uniform.decay[:, 2:], rtol=1e-7, atol=1e-9 * np.abs(uniform.decay).max()
    )
    # A bilinear arc softens less than a collapsed one: the lowest frequency (after the free spin) lies between.
    arc = (-0.6, 0.6)
    lowest = [np.min(f[f > 1.0]) for f in (partial_campbell(t, [0.0], a, harmonics=8).frequency_hz[0]
                                            for t, a in ((tire(kind="collapsible"), arc), (bilinear(k_rc), arc),
                                                         (tire(), None)))]  # fmt: skip
    assert lowest[0] < lowest[1] < lowest[2]
    # And so does the nominal critical speed with the arc (docs/model.md §12.5): collapsed < bilinear < uniform.
    crit = [partial_critical_speed(t, a, harmonics=8, hoop_tension="none", max_speed=400.0).omega
            for t, a in ((tire(kind="collapsible"), arc), (bilinear(k_rc), arc), (tire(), None))]  # fmt: skip
    assert crit[0] < crit[1] < crit[2]


def test_contact_on_a_bilinear_foundation_balances_and_lies_between_the_limits():
    """At one axle deflection the road carries more the stiffer the compressed side; the road force equals
    the hub force (the springs on the compressed arc at K_rc (w + u0)), to the contact solver's tolerance."""
    loads = []
    for t in (tire(True, kind="collapsible"), bilinear(2e4, True), bilinear(6e4, True), tire(True)):
        res = solve_contact(t, deflection=0.02, harmonics=48)
        assert res.force[1] == pytest.approx(res.hub_force[1], rel=1e-8)
        loads.append(res.force[1])
        if t.foundation.kind == "bilinear":
            s = res.static
            d = s.u_r + t.foundation.pre_deformation
            kept = np.where(s.collapsed, t.foundation.k_r_compression, K_R)
            np.testing.assert_allclose(s.spring_force()[:, 0], kept * d, rtol=1e-13, atol=1e-12)
            assert s.collapsed.any()
    assert np.all(np.diff(loads) > 0), loads


def test_a_bilinear_result_saves_and_loads_exactly(tmp_path):
    from ringtire.io import load_result, save_result

    res = rt.solve_static(bilinear(1e4, pre_deformation=1e-3), LOAD, harmonics=24)
    save_result(res, tmp_path / "run")
    again = load_result(tmp_path / "run")
    assert again.tire == res.tire and again.tire.foundation.law == res.tire.foundation.law
    np.testing.assert_array_equal(again.coeffs, res.coeffs)
    np.testing.assert_array_equal(again.spring_force(), res.spring_force())
