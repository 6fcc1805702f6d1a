"""The compiled inverse of the per-harmonic blocks against LAPACK's, on well and ill-conditioned blocks."""

from __future__ import annotations

import numpy as np
import pytest

from ringtire.model.blocks import block_inverse

#: Residual ||A X − I||_max allowed per unit condition number: double precision's 2.2e-16 times a factor of
#: ten for the few operations of a 3 × 3 elimination (LAPACK's inverse measured 3.0e-13 at condition 1e4).
RESIDUAL_PER_CONDITION = 2.2e-15


def _blocks(rng: np.random.Generator, k: int, condition: float, count: int) -> np.ndarray:
    """Random complex k × k blocks U diag(1 .. condition) V with unitary U, V."""
    out = np.empty((count, k, k), dtype=complex)
    for b in range(count):
        u, _ = np.linalg.qr(rng.standard_normal((k, k)) + 1j * rng.standard_normal((k, k)))
        v, _ = np.linalg.qr(rng.standard_normal((k, k)) + 1j * rng.standard_normal((k, k)))
        out[b] = u @ np.diag(np.geomspace(1.0, condition, k)) @ v
    return out


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("condition", [1.0, 1e4, 1e8, 1e12])
def test_inverse_residual_is_that_of_lapack(k, condition):
    a = _blocks(np.random.default_rng(k), k, condition, 100)
    inv, singular = block_inverse(a)
    assert singular == -1
    eye = np.eye(k)
    ours = np.abs(a @ inv - eye).max(axis=(1, 2))
    lapack = np.abs(a @ np.linalg.inv(a) - eye).max(axis=(1, 2))
    assert ours.max() <= RESIDUAL_PER_CONDITION * condition
    assert np.median(ours) <= 3 * np.median(lapack) + 1e-15  # no worse than LAPACK's in the typical case


def test_a_singular_block_is_named():
    a = _blocks(np.random.default_rng(0), 3, 10.0, 4)
    a[2] = 0.0
    assert block_inverse(a)[1] == 2
