"""The compiled steps of a static solve (ringtire.engine.statics) against the numpy expressions they replace.

They must agree to the bit where a result computes the same quantity itself (its grid values, the foundation's
forces, the hub force): a result read back from a file recomputes them, and its summary must not change.
"""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.engine import statics
from ringtire.model import harmonics
from ringtire.model.ring import compliance

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8)
SIZES = (0, 1, 7, 8, 9, 64, 127, 128, 129, 136, 257, 432, 1000, 1536, 4096, 65537)


@pytest.mark.parametrize("size", SIZES)
def test_trapezoid_adds_in_numpys_pairwise_order(size):
    rng = np.random.default_rng(size)
    for _ in range(5):
        a = rng.standard_normal(size) * 10.0 ** rng.integers(-6, 6, size)  # terms of many magnitudes
        assert statics.trapezoid(a) == np.sum(a)


def test_hub_forces_are_numpys_trapezoid_rule():
    rng = np.random.default_rng(1)
    for m in (64, 432, 1000):
        f = rng.standard_normal((3, m, 2)) * 1e3
        s, c = harmonics.grid_trig(m)
        got = statics.hub_forces(f, s, c)
        wq = 2 * np.pi / m
        fx = wq * np.sum(f[..., 0] * s + f[..., 1] * c, axis=-1)
        fz = wq * np.sum(f[..., 1] * s - f[..., 0] * c, axis=-1)
        assert np.array_equal(got[:, 0], fx) and np.array_equal(got[:, 1], fz)


def test_spring_rows_are_the_law_with_numpys_operations():
    rng = np.random.default_rng(2)
    m = 432
    u, du = rng.standard_normal((2, 1, m, 3)) * 1e-3
    reduced = rng.random((1, m)) < 0.3
    k_r, k_t, u0, h, kept, c_r, c_t = 1e5, 2e4, 1e-3, 0.02, 0.1, 3.0, 4.0
    got = statics.spring_stack(u, reduced, np.array([[k_r, k_t, u0, h, kept, c_r, c_t]]), du)[0]
    tension = (u[0, :, 0] + u0) * k_r + c_r * du[0, :, 0]
    tension = np.where(reduced[0], tension * kept, tension)
    shear = (u[0, :, 2] * (-h / 2) + u[0, :, 1]) * k_t + c_t * (du[0, :, 1] - h / 2 * du[0, :, 2])
    assert np.array_equal(got[:, 0], tension) and np.array_equal(got[:, 1], shear)


def test_the_solved_grid_is_the_synthesis_of_the_solved_harmonics():
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="bilinear", k_r_compression=1e4))
    res = rt.solve_static(tire, rt.GaussianLoad(radial=-1000.0, sigma=0.02), harmonics=50)
    m = res.theta.size
    grid = harmonics.synthesize(np.concatenate([res.coeffs, res.load_coeffs[:, :2]], axis=1), m)
    assert np.array_equal(res.grid_fields(), grid[:, :3]) and np.array_equal(res.load_density(), grid[:, 3:])
    # The linear response: the per-harmonic products, to round-off.
    c = compliance(tire, 50)
    x, w_lin, chi, size = statics.linear_state(c, res.load_coeffs, harmonics.spectral_scales(50, m)[0], m, 1.0, 0.0)
    assert np.allclose(x, np.einsum("nij,nj->ni", c, res.load_coeffs), rtol=1e-14, atol=0)
    assert np.array_equal(w_lin, harmonics.synthesize(x[:, 0], m))
    assert np.array_equal(chi, tire.foundation.law.reduced(w_lin, np.abs(w_lin).max()))  # the law's own rule
    assert size == pytest.approx(np.abs(res.load_coeffs[:, :2]).max(), rel=1e-15)


@pytest.mark.parametrize("kind", ["linear", "collapsible", "bilinear"])
def test_a_solved_result_equals_the_same_result_computing_its_own_grid_values(kind):
    """The solver's grid step seeds the result's caches; a result built from the same harmonics alone (as one
    read back from a file) computes the same arrays and forces to the bit."""
    foundation = rt.Foundation(k_r=1e5, k_theta=2e4, kind=kind, k_r_compression=1e4 if kind == "bilinear" else None)
    res = rt.solve_static(rt.Tire(ring=RING, foundation=foundation), rt.GaussianLoad(radial=-1000.0, sigma=0.02))
    bare = rt.StaticResult(
        tire=res.tire, loads=res.loads, coeffs=res.coeffs, load_coeffs=res.load_coeffs, theta=res.theta,
        collapsed=res.collapsed, method=res.method,
    )  # fmt: skip
    for name in ("grid_fields", "load_density", "spring_force"):
        assert np.array_equal(getattr(res, name)(), getattr(bare, name)()), name
    assert res.hub_force == bare.hub_force


def test_the_operators_compiled_product_spectra_and_set_are_numpys():
    """GridOperator's compiled pieces against the numpy expressions they replaced: H f and the spectra to the bit
    at rest (a real transfer), to round-off rolling; the reduced set is the law's own rule."""
    from ringtire.engine.laws import LAWS
    from ringtire.engine.operator import GridOperator

    rng = np.random.default_rng(5)
    m = 432
    for gamma, imag in ((0.0, 0.0), (3.5, 1.0)):
        transfer = np.zeros(m // 2 + 1, dtype=complex)
        transfer[:51] = rng.random(51) + 1j * imag * rng.random(51)
        op = GridOperator(transfer=transfer, alpha=9e4, law=LAWS["collapsible"], u0=-2e-4, gamma=gamma)
        f, w = rng.standard_normal((2, m))
        exact = gamma == 0.0
        same = np.array_equal if exact else lambda a, b: np.allclose(a, b, rtol=1e-13, atol=1e-13 * np.abs(b).max())
        assert same(op.apply(f), np.fft.irfft(np.fft.rfft(f) * transfer, m))
        slope = 9e4 + 1j * gamma * np.r_[np.arange(m // 2), 0.0]
        kernel = 9e4 * np.fft.irfft(transfer, m) if exact else np.fft.irfft(slope * transfer, m)  # (ĥ = α h at rest)
        assert same(op.slope_kernel, kernel)
        assert op.gain == pytest.approx(np.abs(transfer).max(), rel=1e-15)
        assert op.symmetric == exact
        w *= 1e-3
        assert np.array_equal(op.reduced(w), op.law.reduced(w + op.u0, max(np.abs(w).max(), abs(op.u0))))
