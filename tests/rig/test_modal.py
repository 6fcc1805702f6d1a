"""The modal rig test against solvers.modal and rigid-belt closed forms; the reduction and the rigid-ring
model against the flexible ring they came from."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ringtire.exceptions import ParameterError
from ringtire.io.config import read_case
from ringtire.loads import PointLoad
from ringtire.rig import footprint_test, modal_test, reduce, vertical_test
from ringtire.solvers.modal import frequency_response, natural_frequencies

#: Belt-mode frequency of the damped eigenproblem against the undamped one of solvers.modal: damping ratios
#: of ~3 % shift |λ| by O(ζ² ω) only where the damping is not proportional; measured 5e-6.
DAMPED_RTOL = 1e-4
#: The near-rigid belt against the rigid-body closed forms (its bending ~1e-4 of its translation).
RIGID_RTOL = 1e-3


def test_belt_modes_are_those_of_solvers_modal(rigid_tire):
    test = modal_test(rigid_tire, 4)
    undamped = natural_frequencies(rigid_tire, 4)
    assert test.translation.frequency_hz == pytest.approx(undamped.lowest("translation")[1], rel=DAMPED_RTOL)
    assert test.rotation.frequency_hz == pytest.approx(undamped.lowest("torsional")[0], rel=DAMPED_RTOL)
    assert test.translation.rigidity > 0.999 and test.rotation.rigidity > 0.999
    bare = dataclasses.replace(rigid_tire, foundation=dataclasses.replace(rigid_tire.foundation, c_r=0.0, c_theta=0.0))
    free = modal_test(bare, 1)
    assert free.translation.damping_ratio == pytest.approx(0.0, abs=1e-10)  # eig round-off
    assert free.translation.frequency_hz == pytest.approx(
        undamped.lowest("translation")[1], rel=1e-6
    )  # two eigensolvers


def test_belt_modes_match_the_rigid_body_closed_forms(rigid_tire):
    """m_b x'' + π C_E x' + π K_E x = 0 (translation, K_E = K_r + K_θ) and I_b φ'' + 2π C_θ a² φ' + 2π K_θ a² φ
    = 0 (rotation, a = R − h/2: the foundation acts at the inner edge)."""
    test = modal_test(rigid_tire, 1)
    fnd, ring = rigid_tire.foundation, rigid_tire.ring
    m_b = ring.density * ring.area * 2 * np.pi * ring.radius
    assert test.belt_mass == pytest.approx(m_b, rel=1e-12)
    i_b = ring.density * ring.width * np.pi / 2 * (ring.outer_radius**4 - ring.inner_radius**4)  # thick annulus
    assert test.belt_inertia == pytest.approx(i_b, rel=ring.thickness**2 / ring.radius**2)  # thin-section inertia
    k, c = np.pi * (fnd.k_r + fnd.k_theta), np.pi * (fnd.c_r + fnd.c_theta)
    assert test.translation.omega == pytest.approx(np.sqrt(k / m_b), rel=RIGID_RTOL)
    assert test.translation.damping_ratio == pytest.approx(c / (2 * np.sqrt(k * m_b)), rel=RIGID_RTOL)
    a = ring.radius - ring.thickness / 2
    k0, c0 = 2 * np.pi * fnd.k_theta * a**2, 2 * np.pi * fnd.c_theta * a**2
    assert test.rotation.omega == pytest.approx(np.sqrt(k0 / test.belt_inertia), rel=RIGID_RTOL)
    assert test.rotation.damping_ratio == pytest.approx(c0 / (2 * np.sqrt(k0 * test.belt_inertia)), rel=RIGID_RTOL)


@pytest.fixture(scope="module")
def car():
    """The 205/55 R16 example's reduction at 4 kN (linear foundation, inflated)."""
    case = read_case("examples/cases/car_205_55R16.toml")
    vertical = vertical_test(case.tire, 8000.0, harmonics=64, nominal_load=4000.0)
    footprint = footprint_test(case.tire, 8000.0, fnomin=4000.0, vertical=vertical)
    return case, reduce(vertical, footprint, modal_test(case.tire), fnomin=4000.0)


def test_rigid_ring_reproduces_the_vertical_curve(car):
    """The belt spring in series with the residual spring gives the flexible ring's force within 1 % from a
    quarter of the maximum load up (the target; the quadratic's error there, measured 0.34 %)."""
    case, red = car
    sweep = red.vertical.sweep
    big = sweep.force > 0.25 * sweep.max_load
    model = np.array([red.model.static_force(d) for d in sweep.deflection[big]])
    np.testing.assert_allclose(model, sweep.force[big], rtol=0.01)
    # The residual stiffness in series with the belt's gives the tangent stiffness at the nominal load.
    series = 1 / (1 / red.model.belt_stiffness + 1 / red.residual_stiffness)
    assert series == pytest.approx(red.nominal_stiffness, rel=1e-10)
    # VERTICAL_STIFFNESS (the quadratic's tangent at FNOMIN) against the ring's own tangent there, by central
    # differences of two contacts 0.2 mm apart (error O(h^2) ~ 1e-5): the 1 % target (measured < 1e-4).
    from ringtire.contact import solve_contact

    d0 = solve_contact(case.tire, None, load=4000.0, harmonics=64).deflection
    force = [solve_contact(case.tire, None, deflection=d0 + h, harmonics=64).force[1] for h in (-1e-4, 1e-4)]
    assert red.nominal_stiffness == pytest.approx((force[1] - force[0]) / 2e-4, rel=0.01)


def test_rigid_ring_n1_response_matches_the_flexible_ring(car):
    """Hub force per unit radial point force on the unloaded tire: only harmonic n = 1 reaches the hub, and
    below the flexible ring's second n = 1 mode (the radial one, 753 Hz) the belt translation dominates.
    Bound: 2 % of the static value up to 1.5 × the belt frequency, except near the resonance peak itself,
    where the comparison is of the peak's height and frequency (each within 2 %)."""
    case, red = car
    f1 = red.modal.translation.frequency_hz
    freq = np.linspace(0.0, 1.5 * f1, 301)
    flexible = frequency_response(case.tire, [PointLoad(radial=-1.0)], freq, harmonics=8).hub_force[:, 1]
    rigid = red.model.hub_transmissibility(freq)
    assert abs(flexible[0]) == pytest.approx(1.0, rel=1e-6)  # statics: the hub carries the load
    away = np.abs(freq - f1) > 0.2 * f1
    np.testing.assert_allclose(np.abs(rigid[away]), np.abs(flexible[away]), rtol=0.02, atol=0.02)
    assert freq[np.argmax(np.abs(rigid))] == pytest.approx(freq[np.argmax(np.abs(flexible))], rel=0.02)
    assert np.abs(rigid).max() == pytest.approx(np.abs(flexible).max(), rel=0.02)


def test_reduction_refuses_what_it_cannot_reduce(car, table1_tire):
    _, red = car
    with pytest.raises(ParameterError, match="fnomin"):
        reduce(red.vertical, red.footprint, red.modal, fnomin=9000.0)
    free = dataclasses.replace(red.modal, rotation=dataclasses.replace(red.modal.rotation, frequency_hz=0.0))
    with pytest.raises(ParameterError, match="rotation"):
        reduce(red.vertical, red.footprint, free, fnomin=4000.0)
    with pytest.raises(ParameterError, match="density"):
        modal_test(dataclasses.replace(table1_tire, ring=dataclasses.replace(table1_tire.ring, density=None)))


def test_loaded_belt_modes_match_the_rigid_body_closed_form(rigid_tire):
    """On the plate the tread springs K_t hold the patch [θ_r, θ_f]: a rigid belt's vertical stiffness gains
    K_t ∫ cos²θ dθ, its fore/aft one K_t ∫ sin²θ dθ over the patch; the rotation none (radial springs). The
    patch's springs also couple n = 1 with the bending modes n >= 2, softening the mode by O((K_t Γ_12)²/(K_2
    k_1)): 0.4 % with the 10 MPa tread, so a 1 MPa tread here (1e-4 expected)."""
    from ringtire.params import Tread
    from ringtire.rig.loaded import loaded_modes

    rigid_tire = dataclasses.replace(rigid_tire, tread=Tread(thickness=0.01, modulus=1.0e6))
    lm = loaded_modes(rigid_tire, 1000.0, harmonics=16)
    fnd, kt = rigid_tire.foundation, rigid_tire.tread_stiffness
    a, b = lm.patch
    cos2 = 0.5 * (b - a) + 0.25 * (np.sin(2 * b) - np.sin(2 * a))
    sin2 = (b - a) - cos2
    test = modal_test(rigid_tire, 1)
    base = np.pi * (fnd.k_r + fnd.k_theta)
    assert lm.vertical.omega == pytest.approx(np.sqrt((base + kt * cos2) / test.belt_mass), rel=RIGID_RTOL)
    assert lm.fore_aft.omega == pytest.approx(np.sqrt((base + kt * sin2) / test.belt_mass), rel=RIGID_RTOL)
    assert lm.rotation.frequency_hz == pytest.approx(test.rotation.frequency_hz, rel=1e-6)  # two eigensolvers
    assert min(lm.vertical.rigidity, lm.fore_aft.rigidity) > 0.99


def test_damped_mode_is_the_state_space_eigenvalue():
    """The inverse iteration from each undamped mode lands on its own state-space eigenvalue of
    (λ²M + λC + K)x = 0 (a 6-DOF chain, non-proportional damping of a few %), to round-off."""
    from scipy.linalg import eigh

    from ringtire.rig.loaded import damped_mode

    rng = np.random.default_rng(14)
    n = 6
    k = np.diag(np.full(n, 2e5)) - np.diag(np.full(n - 1, 1e5), 1) - np.diag(np.full(n - 1, 1e5), -1)
    m = np.diag(rng.uniform(1.0, 3.0, n))
    c = np.diag(rng.uniform(5.0, 40.0, n))
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    exact = np.linalg.eigvals(state)
    exact = exact[exact.imag > 0]
    _, phi = eigh(k, m)
    found = set()
    for j in range(n):
        lam, shape = damped_mode(k, m, c, phi[:, j])
        assert np.min(np.abs(exact - lam)) <= 1e-10 * abs(lam)
        found.add(int(np.argmin(np.abs(exact - lam))))
        residual = (lam**2 * m + lam * c + k) @ shape
        assert np.linalg.norm(residual) <= 1e-9 * np.linalg.norm(k @ shape)
    assert len(found) == n  # each undamped mode leads to its own damped one
