"""The grid operator's set factorisations: on its points (dense) and in its Fourier basis (Woodbury), the same.

A set of more grid points than the k Fourier columns its operator carries is factorised as a k × k system
(:meth:`GridOperator.factor`); both forms must solve I − Ĥ_CC to round-off and refuse the same sets. Checked
on the static (symmetric) operator and on the steady-rolling one of a damped rotating ring (complex transfer:
B has the cross terms ±t_i).
"""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.engine.laws import law_named
from ringtire.engine.operator import FOURIER_SET_RATIO, GridOperator, static_operator
from ringtire.model.rotating import Rotation

#: The two forms differ by the round-off of a well-conditioned solve (measured 2-4e-16).
SOLVE_RTOL = 1e-12

TIRE = rt.Tire(
    ring=rt.Ring(radius=0.3, thickness=0.01, width=0.2, E_theta=1e9, G=1e7, density=1100.0, damping_r=2e3),
    foundation=rt.Foundation(k_r=2e5, k_theta=5e4, kind="collapsible", c_r=36.0),
)


@pytest.mark.parametrize("rolling", [False, True], ids=["static", "rolling"])
def test_the_fourier_factorisation_solves_the_dense_system(rolling):
    rotation = Rotation(speed=-50.0, hoop_tension="consistent") if rolling else None
    op = static_operator(TIRE, 32, 264, rotation)
    assert op.symmetric is not rolling
    rng = np.random.default_rng(3)
    for size in (40, 120, 200):
        idx = np.sort(rng.choice(op.m, size, replace=False))
        dense, fourier = op._dense_factor(idx), op._fourier_factor(idx)
        assert fourier[0] == ("fourier-lu" if rolling else "fourier-cholesky")
        a = op.block(idx, idx, slope=True)
        s = np.eye(size) - a
        for rhs in (rng.standard_normal(size), rng.standard_normal((size, 4))):
            x = op.solve(fourier, rhs)
            np.testing.assert_allclose(x, op.solve(dense, rhs), rtol=0, atol=SOLVE_RTOL * np.abs(x).max())
            np.testing.assert_allclose(s @ x, rhs, rtol=0, atol=SOLVE_RTOL * np.abs(rhs).max())


def test_factor_takes_the_fourier_form_on_large_sets_and_caches_it():
    op = static_operator(TIRE, 32, 264)
    k = op.unknowns
    small = np.arange(0, int(k * FOURIER_SET_RATIO) - 1)
    large = np.arange(0, int(k * FOURIER_SET_RATIO) + 20)
    for idx, kind in ((small, "cholesky"), (large, "fourier-cholesky")):
        chi = np.zeros(op.m, bool)
        chi[idx] = True
        fac = op.factor(chi, idx)
        assert fac[0] == kind and op.factor(chi, idx) is fac


@pytest.mark.parametrize("symmetric", [True, False])
def test_both_forms_refuse_a_set_that_does_not_hold_the_ring(symmetric):
    """On the whole grid I − Ĥ has the eigenvalues 1 − α t̂_n: with α T_3 = 2 it is indefinite (symmetric), with
    α T_3 = 1 singular (a complex T_5 makes the operator non-symmetric); neither form may factor it."""
    m = 64
    transfer = np.zeros(m // 2 + 1, dtype=complex)
    transfer[:9] = 1e-7 / (1 + np.arange(9.0)) ** 2
    transfer[3] = 2e-6 if symmetric else 1e-6
    if not symmetric:
        transfer[5] = 1e-8 * (1 + 0.5j)
    op = GridOperator(transfer=transfer, alpha=1e6, law=law_named("collapsible"), u0=0.0)
    assert op.symmetric is symmetric
    idx = np.arange(m)
    assert op._dense_factor(idx) is None and op._fourier_factor(idx) is None


def test_a_slope_spectrum_with_a_zero_factorises_a_large_set_on_its_points():
    """Without radial springs (α = 0) the rolling ring's slope spectrum iγn vanishes at n = 0: B has no inverse, and
    a set of more points than the Fourier columns is factorised as the dense system, which solves I − Ĥ_CC."""
    op = static_operator(TIRE, 32, 264, Rotation(speed=-50.0, hoop_tension="consistent"))
    bare = GridOperator(transfer=op.transfer, alpha=0.0, law=op.law, u0=0.0, gamma=op.gamma)
    idx = np.arange(0, int(bare.unknowns * FOURIER_SET_RATIO) + 20)
    chi = np.zeros(bare.m, bool)
    chi[idx] = True
    fac = bare.factor(chi, idx)
    assert fac[0] == "lu"
    rhs = np.random.default_rng(4).standard_normal(idx.size)
    x = bare.solve(fac, rhs)
    np.testing.assert_allclose(
        x - bare.block(idx, idx, slope=True) @ x, rhs, rtol=0, atol=SOLVE_RTOL * np.abs(rhs).max()
    )


@pytest.mark.parametrize("size", [10, 200])
def test_a_block_and_its_transpose_are_the_circulant_on_the_rows_and_columns(size):
    """Small blocks are gathered through an array of indices, large ones from the circulant's strided view."""
    op = static_operator(TIRE, 32, 264, Rotation(speed=-50.0, hoop_tension="consistent"))
    full = np.fft.irfft(
        np.fft.rfft(np.eye(op.m), axis=0) * op.slope_spectrum[:, None] * op.transfer[:, None], op.m, axis=0
    )
    rng = np.random.default_rng(6)
    rows, cols = rng.choice(op.m, size, replace=False), rng.choice(op.m, size + 3, replace=False)
    scale = np.abs(full).max()
    np.testing.assert_allclose(op.block(rows, cols, slope=True), full[np.ix_(rows, cols)], rtol=0, atol=1e-14 * scale)
    np.testing.assert_allclose(
        op.block(rows, cols, slope=True, transposed=True), full[np.ix_(rows, cols)].T, rtol=0, atol=1e-14 * scale
    )
