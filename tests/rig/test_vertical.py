"""The flat-plate rig tests against a rigid-belt closed form and against solve_contact itself."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from ringtire.contact import solve_contact
from ringtire.exceptions import ParameterError
from ringtire.rig import footprint_test, vertical_test

#: Force of the sweep against the rigid-belt closed form: the belt's flexibility (~1e-4) and the contact
#: grid's quadrature (measured 7e-4 at N = 64, 8e-4 at N = 128: not a truncation error).
FORCE_RTOL = 2e-3
#: Contact length against the closed form, in grid-ray spacings 2πR_t/M (3.6 mm at N = 64): the two patch
#: edges are interpolated linearly between rays (measured 0.07 spacings on the shortest patch).
LENGTH_SPACINGS = 0.15
HARMONICS = 64


def rigid_belt_contact(tire, deflection: float) -> tuple[float, float]:
    """(F_z, 2a) of a rigid belt translating by u = F/(π(K_r + K_θ)) on its foundation, pressed on a flat
    plate through radial tread springs K_t: P(θ) = K_t (R_t − u cos θ − (R_t − δ)/cos θ)⁺, F = ∫ P cos θ dθ,
    the patch edge where P = 0, at road x = (R_t − δ) tan θ_c."""
    kt, rt = tire.tread_stiffness, tire.outer_radius
    kb = np.pi * (tire.foundation.k_r + tire.foundation.k_theta)

    def pressure(theta: float, u: float) -> float:
        return kt * (rt - u * np.cos(theta) - (rt - deflection) / np.cos(theta))

    def edge(u: float) -> float:
        return brentq(lambda th: pressure(th, u), 0.0, 1.0) if pressure(0.0, u) > 0 else 0.0

    def force(u: float) -> float:
        th = edge(u)
        return quad(lambda x: pressure(x, u) * np.cos(x), -th, th)[0]

    u = brentq(lambda v: force(v) - kb * v, 0.0, deflection)
    return force(u), 2 * (rt - deflection) * np.tan(edge(u))


@pytest.fixture(scope="module")
def vertical(rigid_tire):
    return vertical_test(rigid_tire, 6000.0, points=6, harmonics=HARMONICS)


def test_vertical_matches_the_rigid_belt_closed_form(rigid_tire, vertical):
    expected = np.array([rigid_belt_contact(rigid_tire, d) for d in vertical.sweep.deflection])
    np.testing.assert_allclose(vertical.sweep.force, expected[:, 0], rtol=FORCE_RTOL)
    assert vertical.sweep.force[-1] == pytest.approx(6000.0, rel=1e-9)  # the top point carries the maximum load


def test_vertical_points_are_the_contact_solutions(rigid_tire, vertical):
    d = vertical.sweep.deflection[2]
    direct = solve_contact(rigid_tire, None, deflection=float(d), harmonics=HARMONICS)
    assert vertical.sweep.force[2] == pytest.approx(direct.force[1], rel=1e-10)


def test_stiffnesses_and_fit(vertical):
    d, f = vertical.sweep.deflection, vertical.sweep.force
    np.testing.assert_allclose(vertical.secant, f / d)
    # The fit's tangent against the data's (second-order differences): the curve is smooth and close to
    # quadratic (fit RMS below 0.5 % of the maximum load), so they agree to the fit's residual slope.
    assert vertical.fit_rms < 5e-3
    fit_tangent = vertical.c1 + 2 * vertical.c2 * d
    np.testing.assert_allclose(vertical.tangent[1:-1], fit_tangent[1:-1], rtol=0.03)
    assert vertical.deflection_at(float(vertical.fitted(0.02))) == pytest.approx(0.02, rel=1e-12)


def test_footprint_matches_the_closed_form_and_its_fit(rigid_tire, vertical):
    fp = footprint_test(rigid_tire, 6000.0, fnomin=3000.0, vertical=vertical)
    expected = np.array([rigid_belt_contact(rigid_tire, d)[1] for d in vertical.sweep.deflection])
    spacing = 2 * np.pi * rigid_tire.outer_radius / fp.sweep.contacts[0].theta.size
    np.testing.assert_allclose(fp.sweep.contact_length, expected, rtol=0, atol=LENGTH_SPACINGS * spacing)
    # A Hertz-like patch: the length grows as about the root of the load, so the √ρ term dominates; the
    # two-term form misses the rigid belt's curve by 1.2 % RMS of the longest patch (measured).
    assert fp.q_ra1 > 0 and fp.fit_rms < 0.02
    rms = np.sqrt(np.mean((2 * fp.half_length(fp.sweep.force) - fp.sweep.contact_length) ** 2))
    assert rms == pytest.approx(fp.fit_rms * fp.sweep.contact_length.max(), rel=1e-12)


def test_bad_input(rigid_tire, table1_tire):
    with pytest.raises(ParameterError, match="tread"):
        vertical_test(table1_tire, 1000.0)
    with pytest.raises(ParameterError, match="max_load"):
        vertical_test(rigid_tire, -1.0)
    with pytest.raises(ParameterError, match="max_load = 100000 N: the tire cannot carry it"):
        vertical_test(rigid_tire, 1e5, harmonics=16, rim_radius=0.285)


#: The speed terms' fit against the ring's F_z(V): the Magic Formula's two terms (linear and quadratic in Ω)
#: leave 0.4 % (car) and 3.4 % (non-pneumatic) of the largest change over 0..120 km/h (measured, N = 64).
SPEED_FIT_RTOL = 0.05


@pytest.mark.parametrize("name", ["car_205_55R16", "npt_shear_band"])
def test_speed_terms_reproduce_the_rolling_contact(name):
    """Q_V1, Q_V2 fitted to the steady rolling contact at FNOMIN's deflection give back its F_z(V) through the
    Magic Formula's (1 + Q_V2 s) F(δ + R0 Q_V1 s²), s = |Ω| R0/V0 (relative to each one's F_z at rest), and
    scale with V0 as the form says (s ∝ 1/V0)."""
    from ringtire.io.config import read_case
    from ringtire.rig.vertical import LONGVL, speed_test

    case = read_case(f"examples/cases/{name}.toml")
    vertical = vertical_test(case.tire, 8000.0, points=8, harmonics=32)
    d = vertical.deflection_at(4000.0)
    test = speed_test(case.tire, d, tangent_stiffness=vertical.stiffness_at(4000.0), hoop_tension=case.hoop_tension,
                      harmonics=32)  # fmt: skip
    assert test.force_z[0] == pytest.approx(float(vertical.fitted(d)), rel=0.03)  # at rest: the flat-plate test
    change = test.force_z / test.force_z[0] - 1
    mf = test.mf_force(vertical.c1, vertical.c2)
    assert np.abs(change).max() > 1e-4  # the ring softens slightly with speed (0.2 % and 0.8 % at 120 km/h)
    np.testing.assert_allclose(mf / mf[0] - 1, change, rtol=0, atol=SPEED_FIT_RTOL * np.abs(change).max())
    q_v1, q_v2 = test.coefficients(2 * LONGVL)
    assert (q_v1, q_v2) == pytest.approx((4 * test.q_v1, 2 * test.q_v2), rel=1e-12)
    with pytest.raises(ParameterError, match="speeds"):
        speed_test(case.tire, d, tangent_stiffness=1e5, speeds=[10.0, 20.0, 30.0])
