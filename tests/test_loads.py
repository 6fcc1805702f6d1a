"""Loads of ringtire.loads against quadrature and closed forms (Eqs. (2.28)-(2.31), docs/model.md §0, §4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from ringtire import DistributedLoad, GaussianLoad, ParameterError, PointLoad
from ringtire.loads import Load, fourier_sum, resultant, shared_fourier_sum
from ringtire.model import harmonics

#: Adaptive quadrature of a smooth (or resolved-peak) integrand of size ~P/σ: requested epsabs 1e-12·P.
QUAD_RTOL = 1e-9
#: Trapezoid sums of band-limited or analytic periodic functions on ≥ 16(N+1) points: round-off only.
TRAPZ_ATOL = 1e-11
#: Gaussian images kept by the reference periodisation: exp(−(2πk−π)²/(2σ²)) < 1e-30 for σ ≤ π, |k| ≥ 7.
N_IMAGES = 7

RNG_SEED = 2828


def periodised_gaussian(theta, theta0: float, sigma: float) -> np.ndarray:
    """Σ_k exp(−(θ − θ0 + 2πk)²/(2σ²)) / (√(2π) σ): the 2π-periodic Gaussian of unit integral."""
    t = np.asarray(theta, dtype=float)
    k = np.arange(-N_IMAGES, N_IMAGES + 1)
    d = np.subtract.outer(t - theta0, -2 * np.pi * k)
    return np.exp(-0.5 * (d / sigma) ** 2).sum(axis=-1) / (math.sqrt(2 * np.pi) * sigma)


def _quad(f, points=None) -> float:
    return quad(f, -np.pi, np.pi, points=points, limit=400, epsabs=1e-12, epsrel=1e-12)[0]


# --------------------------------------------------------------------------------------------- Gaussian
@pytest.mark.parametrize("sigma", [0.02, 0.3, 1.0, 2.0, math.pi])
@pytest.mark.parametrize("theta0", [0.0, 0.7, -2.5])
def test_gaussian_coefficients_vs_quadrature(sigma, theta0):
    """F_0 = P/2π, F_n = (P/π) e^{−n²σ²/2} e^{−inθ0}: exact for the periodised Gaussian, by quadrature."""
    p_r, p_t = -1000.0, 350.0
    load = GaussianLoad(radial=p_r, tangential=p_t, theta=theta0, sigma=sigma)
    n_max = 12
    f = load.fourier(n_max)
    peak = [((theta0 + np.pi) % (2 * np.pi)) - np.pi]
    for n in range(n_max + 1):
        c = _quad(lambda t, n=n: periodised_gaussian(t, theta0, sigma) * np.cos(n * t), peak)
        s = _quad(lambda t, n=n: periodised_gaussian(t, theta0, sigma) * np.sin(n * t), peak)
        unit = c / (2 * np.pi) if n == 0 else (c - 1j * s) / np.pi
        np.testing.assert_allclose(f[n], unit * np.array([p_r, p_t]), rtol=0, atol=QUAD_RTOL * abs(p_r))


@pytest.mark.parametrize("sigma", [0.02, 0.3, 1.0, 2.0, math.pi])
def test_gaussian_sample_is_periodised_gaussian_of_integral_P(sigma):
    """sample() is the periodised Gaussian (all σ ≤ π allowed), so ∫F dθ = P, Eq. (2.29)."""
    load = GaussianLoad(radial=-1000.0, tangential=200.0, theta=2.9, sigma=sigma)
    th = np.linspace(-np.pi, np.pi, 2001)
    ref = periodised_gaussian(th, 2.9, sigma)
    np.testing.assert_allclose(load.sample(th)[:, 0], -1000.0 * ref, rtol=1e-12, atol=0)
    integral = _quad(lambda t: load.sample(np.array([t]))[0, 0], [2.9 - 2 * np.pi])
    assert integral == pytest.approx(-1000.0, rel=QUAD_RTOL)
    # sample and fourier describe the same field (trapezoid on a grid resolving the peak)
    m = max(64, int(40 / sigma))
    coeffs = harmonics.decompose(load.sample(harmonics.grid(m)), 10)
    np.testing.assert_allclose(coeffs, load.fourier(10), rtol=0, atol=TRAPZ_ATOL * 1000 / sigma)


def test_point_load_is_gaussian_limit():
    """|F_n(Gauss) − F_n(point)| = (P/π)(1 − e^{−n²σ²/2}) ≤ P n²σ²/(2π): the error vanishes like σ²."""
    p = 1000.0
    n_max = 50
    point = PointLoad(radial=p, tangential=-0.5 * p, theta=0.4).fourier(n_max)
    n = np.arange(n_max + 1)
    errs = []
    for sigma in (4e-3, 2e-3, 1e-3, 5e-4):
        gauss = GaussianLoad(radial=p, tangential=-0.5 * p, theta=0.4, sigma=sigma).fourier(n_max)
        err = np.abs(gauss - point).max(axis=1)
        assert np.all(err <= p * n**2 * sigma**2 / (2 * np.pi) + 1e-12)
        errs.append(err.max())
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.01)  # σ² convergence; (1−e^{−x})/x deviates by x/2 ≤ 1 % at nσ = 0.2


def test_point_load_coefficients_and_samples():
    load = PointLoad(radial=-300.0, tangential=40.0, theta=-1.1)
    f = load.fourier(5)
    n = np.arange(6)
    expected = np.exp(-1j * n * -1.1)[:, None] / np.pi * np.array([-300.0, 40.0])
    expected[0] = np.array([-300.0, 40.0]) / (2 * np.pi)
    np.testing.assert_allclose(f, expected, rtol=1e-14)
    np.testing.assert_array_equal(load.sample(np.linspace(-1, 1, 7)), np.zeros((7, 2)))


# ------------------------------------------------------------------------------------------ distributed
def _f_r(t):
    return 300.0 + 200.0 * np.cos(t - 0.3) + 150.0 * np.sin(3 * t)


def _f_t(t):
    return -80.0 * np.sin(t) + 60.0 * np.cos(2 * t + 1.0)


def test_distributed_callable_exact_coefficients():
    """A band-limited callable load: the 16(N+1)-point trapezoid gives its coefficients exactly."""
    f = DistributedLoad(radial=_f_r, tangential=_f_t).fourier(6)
    expected = np.zeros((7, 2), dtype=complex)
    expected[0, 0] = 300.0
    expected[1, 0] = 200.0 * np.exp(-0.3j)
    expected[3, 0] = -150.0j
    expected[1, 1] = 80.0j
    expected[2, 1] = 60.0 * np.exp(1.0j)
    np.testing.assert_allclose(f, expected, rtol=0, atol=TRAPZ_ATOL * 300)


@pytest.mark.parametrize("start", [0.0, -np.pi, 1.234])
def test_distributed_samples_vs_callable(start):
    """Samples over any 2π window, periodic linear interpolation: coefficients within the interpolation bound."""
    m = 720
    th = start + 2 * np.pi * np.arange(m) / m
    sampled = DistributedLoad(radial=_f_r(th), tangential=_f_t(th), theta=th).fourier(8)
    exact = DistributedLoad(radial=_f_r, tangential=_f_t).fourier(8)
    # |interpolation error| ≤ Δθ²/8 max|f''|, and |ΔF_n| ≤ (1/π)∫|error| ≤ 2 max|error|
    bound = 2 * (2 * np.pi / m) ** 2 / 8 * (200 + 150 * 9 + 80 + 60 * 4)
    assert np.abs(sampled - exact).max() <= bound
    assert np.abs(sampled - exact).max() > 0  # it is an approximation, not the same path


def test_distributed_sampled_random_angles():
    rng = np.random.default_rng(RNG_SEED)
    th = np.sort(rng.uniform(-np.pi, np.pi, 3000))
    load = DistributedLoad(radial=_f_r(th), theta=th)
    gaps = np.diff(np.r_[th, th[0] + 2 * np.pi])
    bound = 2 * gaps.max() ** 2 / 8 * (200 + 150 * 9)
    exact = DistributedLoad(radial=_f_r).fourier(5)
    assert np.abs(load.fourier(5) - exact).max() <= bound
    np.testing.assert_array_equal(load.sample(th)[:, 1], 0.0)


def test_resultant_vs_direct_quadrature():
    """resultant() == ∫(F_r e_r + F_θ e_θ) dθ with e_r = (sin, −cos), e_θ = (cos, sin) (docs/model.md §0)."""
    load = DistributedLoad(radial=_f_r, tangential=_f_t)
    fx = _quad(lambda t: _f_r(t) * np.sin(t) + _f_t(t) * np.cos(t))
    fz = _quad(lambda t: -_f_r(t) * np.cos(t) + _f_t(t) * np.sin(t))
    rx, rz = resultant(load.fourier(4))
    assert (rx, rz) == pytest.approx((fx, fz), abs=QUAD_RTOL * 300)
    # a Gaussian: the resultant of the periodised density, by quadrature of the density itself
    g = GaussianLoad(radial=-1000.0, tangential=250.0, theta=0.5, sigma=0.7)
    gx = _quad(lambda t: g.sample(np.array([t]))[0] @ np.array([np.sin(t), np.cos(t)]), [0.5])
    gz = _quad(lambda t: g.sample(np.array([t]))[0] @ np.array([-np.cos(t), np.sin(t)]), [0.5])
    assert resultant(g.fourier(3)) == pytest.approx((gx, gz), abs=QUAD_RTOL * 1000)
    # a point load: exactly P_r e_r(θ0) + P_θ e_θ(θ0); an inward load at the bottom pushes up (+z)
    assert resultant(PointLoad(radial=-1000.0).fourier(1)) == pytest.approx((0.0, 1000.0), abs=1e-12)
    t0 = 2.0
    px, pz = resultant(PointLoad(radial=3.0, tangential=4.0, theta=t0).fourier(1))
    assert (px, pz) == pytest.approx((3 * np.sin(t0) + 4 * np.cos(t0), -3 * np.cos(t0) + 4 * np.sin(t0)), abs=1e-13)


def test_fourier_sum_levers_and_superposition():
    """β column = lever × F_θ (outer +h/2, inner −h/2, centroid 0); several loads superpose."""
    lever = {"outer": 0.01, "inner": -0.01, "centroid": 0.0}
    loads = [
        GaussianLoad(radial=-100.0, tangential=50.0, edge="outer"),
        PointLoad(tangential=30.0, theta=1.0, edge="inner"),
        DistributedLoad(tangential=_f_t, edge="centroid"),
    ]
    q = fourier_sum(loads, 9, lever)
    parts = [ld.fourier(9) for ld in loads]
    np.testing.assert_allclose(q[:, 0], sum(p[:, 0] for p in parts), rtol=1e-14)
    np.testing.assert_allclose(q[:, 1], sum(p[:, 1] for p in parts), rtol=1e-14)
    np.testing.assert_allclose(q[:, 2], 0.01 * parts[0][:, 1] - 0.01 * parts[1][:, 1], rtol=1e-14, atol=1e-15)
    for ld in loads:
        assert isinstance(ld, Load)
    with pytest.raises(ParameterError, match="not a load"):
        fourier_sum([(1.0, 2.0)], 3, lever)


def test_fourier_sum_of_radial_loads_is_shared_across_thicknesses_and_a_tangential_ones_is_not():
    """Only the levers of edges with a tangential load enter the sum: designs of other thicknesses (a study)
    share the radial loads' sum, the same bits as the sum with their own levers; a tangential load's β column
    follows its lever."""
    radial = (GaussianLoad(radial=-100.0, edge="outer"), PointLoad(radial=-20.0, theta=0.5, edge="inner"))
    thin, thick = ({"outer": h / 2, "inner": -h / 2, "centroid": 0.0} for h in (0.01, 0.03))
    assert fourier_sum(radial, 9, thin) is fourier_sum(radial, 9, thick)
    parts = [ld.fourier(9) for ld in radial]
    q = fourier_sum(radial, 9, thick)
    assert np.array_equal(q[:, :2], (0 + parts[0][:, :2]) + parts[1][:, :2]) and not q[:, 2].any()
    pulled = (*radial, GaussianLoad(tangential=40.0, edge="outer"))
    q_thin, q_thick = fourier_sum(pulled, 9, thin), fourier_sum(pulled, 9, thick)
    np.testing.assert_allclose(q_thick[:, 2], 3 * q_thin[:, 2], rtol=1e-14)
    assert np.any(q_thin[:, 2])


# ------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        (dict(sigma=0.0), r"GaussianLoad\.sigma = 0\.0 rad: must be > 0"),
        (dict(sigma=-0.1), r"GaussianLoad\.sigma = -0\.1 rad: must be > 0"),
        (dict(sigma=4.0), r"GaussianLoad\.sigma = 4\.0 rad: must be <= 3\.14"),
        (dict(sigma=float("nan")), r"GaussianLoad\.sigma = nan rad: must be finite"),
        (dict(radial=float("inf")), r"GaussianLoad\.radial = inf N: must be finite"),
        (dict(tangential="10"), r"GaussianLoad\.tangential = '10' N: must be a real number in N"),
        (dict(theta=None), r"GaussianLoad\.theta = None rad: is required"),
        (dict(edge="top"), r"GaussianLoad\.edge = 'top': must be one of 'outer', 'inner', 'centroid'"),
    ],
)
def test_gaussian_bad_input(kwargs, pattern):
    with pytest.raises(ParameterError, match=pattern):
        GaussianLoad(**{"radial": -1000.0, **kwargs})


def test_point_load_bad_input():
    with pytest.raises(ParameterError, match=r"PointLoad\.radial = nan N: must be finite"):
        PointLoad(radial=float("nan"))
    with pytest.raises(ParameterError, match=r"PointLoad\.theta = True rad: must be a real number"):
        PointLoad(radial=1.0, theta=True)


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        (dict(), r"give radial and/or tangential.*N/rad"),
        (dict(radial=[1.0, 2.0]), r"DistributedLoad\.theta: .*angles \(rad\)"),
        (dict(radial=[1.0, 2.0, 3.0], theta=[0.0, 1.0]), r"DistributedLoad\.radial: need 2 finite samples \(N/rad\)"),
        (dict(radial=[1.0, np.nan], theta=[0.0, 1.0]), r"DistributedLoad\.radial: need 2 finite samples"),
        (dict(tangential=[1.0, 2.0], theta=[1.0, 0.0]), r"increase strictly.*span"),
        (dict(radial=[1.0, 2.0], theta=[0.0, 2 * np.pi]), r"span less than 2π rad \(got span 6\.283 rad\)"),
        (dict(radial=[1.0], theta=[0.0]), r">= 2 angles \(rad\)"),
        (dict(radial=lambda t: t, edge="left"), r"DistributedLoad\.edge = 'left'"),
    ],
)
def test_distributed_bad_input(kwargs, pattern):
    with pytest.raises(ParameterError, match=pattern):
        DistributedLoad(**kwargs)


def test_distributed_nonfinite_callable():
    load = DistributedLoad(radial=lambda t: 1.0 / (t - t))
    with pytest.raises(ParameterError, match=r"non-finite values \(N/rad\)"), np.errstate(all="ignore"):
        load.fourier(4)


def test_a_stack_shares_the_harmonics_of_its_loads_only_where_they_are_the_same():
    """shared_fourier_sum (a design study's batch): every design gets fourier_sum's array bit for bit; designs of
    other thicknesses share a radial load's array, a tangential one at an edge gets its own per lever, and loads
    that fourier_sum does not cache (sampled arrays) are summed per design."""
    radial = (GaussianLoad(radial=-1000.0, theta=0.0, sigma=0.1),)
    turning = (PointLoad(radial=-300.0, tangential=40.0, theta=-1.1, edge="outer"),)
    theta = np.linspace(-np.pi, np.pi, 64, endpoint=False)
    sampled = (DistributedLoad(theta=theta, radial=-(np.cos(theta) ** 2)),)
    levers = [{"outer": h / 2, "inner": -h / 2, "centroid": 0.0} for h in (0.01, 0.02, 0.01)]
    shared = shared_fourier_sum()
    for loads in (radial, turning, sampled):
        got = [shared(loads, 20, lever) for lever in levers]
        for q, lever in zip(got, levers, strict=True):
            assert np.array_equal(q, fourier_sum(loads, 20, lever))
        if loads is radial:
            assert got[0] is got[1] is got[2]
        elif loads is turning:
            assert got[0] is got[2] and got[0] is not got[1] and not np.array_equal(got[0], got[1])
        else:
            assert got[0] is not got[2]
