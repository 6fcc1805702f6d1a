"""The two-cam effective road against its closed forms, the rigid ring's time stepping against the damped
oscillator, and the envelope and cleat rig tests against the flexible ring."""

from __future__ import annotations

import numpy as np
import pytest

from ringtire.enveloping import TwoCam
from ringtire.exceptions import ParameterError
from ringtire.io.config import read_case
from ringtire.rig import cleat_test, envelope_test, footprint_test, modal_test, reduce, vertical_test
from ringtire.rig.cleat import spectrum
from ringtire.rigidring import RigidRing
from ringtire.roads import Cleat, Flat

CAMS = TwoCam(half_length=0.3, height=0.25, order=1.8, spacing=0.06)
CLEAT = Cleat(shape="rectangular", height=0.01, width=0.02)


def test_cam_heights_closed_form():
    """A cam beside a rectangular cleat rests on its near corner: z = h − lift(|x_c| − w/2), lift the contour's
    rise b_e (1 − (1 − (u/a_e)^c_e)^(1/c_e)); on top of it z = h; exact (the corners are breakpoints)."""
    xc = np.array([-0.2, -0.05, 0.0, 0.004, 0.03, 0.12, 0.4])
    u = np.abs(xc) - 0.01
    lift = CAMS.height * (1 - (1 - np.clip(u / CAMS.half_length, 0, 1) ** CAMS.order) ** (1 / CAMS.order))
    expected = np.where(u <= 0, 0.01, np.where(u < CAMS.half_length, np.maximum(0.01 - lift, 0.0), 0.0))
    np.testing.assert_allclose(CAMS.cam_heights(CLEAT, xc, samples=21), expected, rtol=0, atol=1e-12)
    w, beta = CAMS.effective(Flat(), np.linspace(-1, 1, 5))
    assert np.all(w == 0) and np.all(beta == 0)
    w, beta = CAMS.effective(Cleat(shape="step-up", height=0.01), np.array([-1.0, 1.0, 0.0]))
    assert w[:2] == pytest.approx([0.0, 0.01], abs=1e-15) and beta[:2] == pytest.approx([0.0, 0.0], abs=1e-15)
    assert beta[2] > 0  # the front cam climbs first


def test_rigid_ring_time_stepping_is_the_damped_oscillator():
    """A linear residual spring (c2 = 0) and a step of the road by s: m z'' + k z' + (c_b + c_r) z = c_r (δ0 + s),
    whose closed form is the damped step response. The sampled step rises between t_0 and t_1, which the
    trapezoidal rule of Newmark's average acceleration sees as a step at dt/2; its error is O((ω dt)²)."""
    model = RigidRing(unloaded_radius=0.3, belt_mass=4.5, belt_inertia=0.4, belt_stiffness=9e5, belt_damping=120.0,
                      rotation_stiffness=3e4, rotation_damping=5.0, vertical_c1=2e5, vertical_c2=0.0)  # fmt: skip
    cr = 1 / (1 / 2e5 - 1 / 9e5)
    omega = np.sqrt((9e5 + cr) / 4.5)
    zeta = 120.0 / (2 * np.sqrt((9e5 + cr) * 4.5))
    t = np.arange(0, 0.05, 2 * np.pi / omega / 400)
    step = np.where(t > 0, 0.002, 0.0)
    hist = model.simulate(t, step, deflection=0.01)
    z0, z1 = cr * 0.01 / (9e5 + cr), cr * 0.012 / (9e5 + cr)
    wd = omega * np.sqrt(1 - zeta**2)
    tau = np.maximum(t - 0.5 * (t[1] - t[0]), 0.0)
    exact = z1 - (z1 - z0) * np.exp(-zeta * omega * tau) * (
        np.cos(wd * tau) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * tau)
    )
    np.testing.assert_allclose(hist.belt_z, exact, rtol=0, atol=1e-3 * (z1 - z0))
    assert hist.force_z[0] == pytest.approx(2e5 * 0.01, rel=1e-12)  # starts static on the total curve
    assert np.all(hist.force_x == 0)


def test_spectrum_of_a_sine():
    t = np.arange(0, 1.0, 1e-3)
    f = 1000.0 + 50.0 * np.sin(2 * np.pi * 40.0 * t)
    freq, mag = spectrum(t, f)
    assert freq[np.argmax(mag)] == pytest.approx(40.0) and mag.max() == pytest.approx(25.0, rel=1e-9)  # A T / 2


@pytest.fixture(scope="module")
def car_rigs():
    case = read_case("examples/cases/car_205_55R16.toml")
    vertical = vertical_test(case.tire, 8000.0, points=8, harmonics=32)
    footprint = footprint_test(case.tire, 8000.0, fnomin=4000.0, vertical=vertical)
    red = reduce(vertical, footprint, modal_test(case.tire), fnomin=4000.0)
    env = envelope_test(case.tire, [2000.0, 4000.0], footprint=footprint, c1=vertical.c1, c2=vertical.c2,
                        harmonics=32, points=41)  # fmt: skip
    return case, red, env


def test_envelope_reproduces_the_quasi_static_passes(car_rigs):
    """The target: the fitted two-cam model within 5 % RMS of the peak of each pass (measured 1.3-3.3 %)."""
    _, _, env = car_rigs
    assert len(env.passes) == 4
    assert max(env.rms(p) for p in env.passes) < 0.05
    pytest.importorskip("matplotlib")
    from ringtire import plotting

    axes = plotting.plot_rig(env)
    assert len(axes) == 2 and len(axes[0].lines) == 4  # two loads, ring and model, per obstacle
    with pytest.raises(ParameterError, match="loads"):
        envelope_test(car_rigs[0].tire, [], footprint=car_rigs[1].footprint, c1=1.0, c2=0.0)


def test_cleat_rigid_ring_against_the_flexible_ring(car_rigs):
    """At 20 km/h the rigid ring's peak F_z is within the 10 % target of the ring's (measured +4 %); both start
    static at the load carried (to the vertical fit's 0.2 %)."""
    case, red, env = car_rigs
    test = cleat_test(case.tire, CLEAT, load=4000.0, speeds=[20 / 3.6], harmonics=32, hoop_tension=case.hoop_tension,
                      rigid=red.model, envelope=env, half_length=float(red.footprint.half_length(4000.0)))  # fmt: skip
    run = test.runs[0]
    assert run.force_z[0] == pytest.approx(4000.0, rel=1e-3)
    assert run.rigid_force_z[0] == pytest.approx(4000.0, rel=5e-3)
    peaks = run.peaks()
    assert peaks["rigid_force_z_max"] == pytest.approx(peaks["force_z_max"], rel=0.10)
    assert peaks["force_z_max"] > 4500.0  # the cleat is felt
    with pytest.raises(ParameterError, match="envelope"):
        cleat_test(case.tire, CLEAT, load=4000.0, rigid=red.model)
