"""The compiled per-harmonic blocks: K(n)'s assembly, and their inverse against LAPACK's on well and ill-conditioned blocks."""

from __future__ import annotations

import numpy as np
import pytest

from ringtire.model.blocks import block_inverse, harmonic_blocks, shift_modes, unshift_modes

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


def test_harmonic_blocks_are_numpys_broadcast_expression_to_the_bit():
    """K(n) = A0 − n² A2 + i n A1 with the rounding of numpy's real and imaginary parts written apart."""
    a = np.random.default_rng(3).standard_normal((3, 3, 3)) * np.array([1e7, 1e5, 1e3])[:, None, None]
    n = np.arange(65, dtype=float)
    k = harmonic_blocks(a, n)
    nn = n[:, None, None]
    assert np.array_equal(k.real, a[0] - nn * nn * a[2])
    assert np.array_equal(k.imag, nn * a[1])


@pytest.mark.parametrize("zero_block", [False, True])
def test_shifted_inverse_of_blocks_with_a_null_vector_is_their_pseudo_inverse(zero_block):
    """(A + s zz*)⁻¹ − zz*/s on Hermitian blocks with a null vector z is numpy's Moore-Penrose inverse; a block
    that is 0 entirely (its only direction the mode: k = 1) takes the stack's scale."""
    rng = np.random.default_rng(5)
    count, k = 6, 1 if zero_block else 3
    at = np.array([1, 4], dtype=np.intp)
    a = np.empty((count, k, k), dtype=complex)
    zz = np.empty((2, k, k), dtype=complex)
    for b in range(count):
        m = rng.standard_normal((k, k)) + 1j * rng.standard_normal((k, k))
        a[b] = m @ m.conj().T + k * np.eye(k)
    for j, b in enumerate(at):
        z = rng.standard_normal(k) + 1j * rng.standard_normal(k)
        z /= np.linalg.norm(z)
        zz[j] = np.outer(z, z.conj())
        a[b] = (np.eye(k) - zz[j]) @ a[b] @ (np.eye(k) - zz[j])  # z is a null vector of the block
        if zero_block:
            a[b] = 0.0  # (k = 1: the projection leaves round-off)
    shifted = a.copy()
    scale = shift_modes(shifted, at, zz)
    expected = np.abs(a).max() if zero_block else np.abs(a[at]).max(axis=(1, 2))
    assert np.array_equal(scale, np.broadcast_to(expected, (2,)))
    inv, singular = block_inverse(shifted)
    assert singular == -1
    unshift_modes(inv, at, zz, scale)
    # Residual allowed: round-off of a well-conditioned 3 × 3 inverse (condition < 1e2 here) relative to |A⁻¹|.
    assert np.allclose(inv, np.linalg.pinv(a, hermitian=True), rtol=0, atol=1e-12 * np.abs(inv).max())


def _reference_compliance(tire, n_max):
    """K(n)⁻¹ by numpy: the operator matrices' broadcast K(n) (stiffness's expression), its n = 0 block real, and the
    Moore-Penrose inverse (np.linalg.pinv) per block, independent of the compiled path."""
    from ringtire.model.ring import operator_matrices

    a0, a1, a2 = operator_matrices(tire)
    n = np.arange(n_max + 1, dtype=float)[:, None, None]
    k = (a0 - n * n * a2) + 1j * (n * a1)
    k[0] = k[0].real
    return np.linalg.pinv(k, hermitian=True)


#: Agreement of the compiled compliance with the pseudo-inverse of numpy (another algorithm, an SVD) relative to each
#: block's largest entry: both are backward stable; the blocks' condition numbers here stay below 1e3.
PINV_RTOL = 1e-12


def _tires():
    import ringtire as rt

    rings = [
        rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8),
        rt.Ring(radius=0.5, thickness=0.03, width=0.2, E_theta=3.0e9, G=1e8, section="exact"),
    ]
    foundations = [
        rt.Foundation(k_r=1e5, kind="collapsible"),  # a free rigid rotation (K_θ = 0)
        rt.Foundation(k_r=1e5, k_theta=3e4),  # none
        rt.Foundation(k_r=0.0, k_theta=0.0),  # the rotation and the translation
    ]
    return [rt.Tire(ring=r, foundation=f) for r in rings for f in foundations]


@pytest.mark.parametrize("index", range(6))
def test_rest_compliance_is_the_pseudo_inverse_of_k(index):
    from ringtire.model.ring import compliance

    tire = _tires()[index]
    ours = compliance.__wrapped__(tire, 24)
    ref = _reference_compliance(tire, 24)
    scale = np.abs(ref).max(axis=(1, 2), keepdims=True)
    assert np.all(np.abs(ours - ref) <= PINV_RTOL * scale)


def test_rest_compliance_is_the_stacked_lapack_free_path_to_the_bit():
    """The one compiled call computes K(n) and its shifted inverse with the operations of stiffness() and
    reduced_inverse() (the path of constrained rings and rolling ones): the same bits, alone and stacked."""
    from ringtire.model.ring import compliance, compliance_stack, reduced_inverse, rigid_modes, stiffness

    tires = _tires()
    for tire in tires:
        k = stiffness(tire, np.arange(17))
        k[0] = k[0].real
        expected = reduced_inverse(k, None, rigid_modes(tire))
        assert np.array_equal(compliance.__wrapped__(tire, 16), expected)
        assert np.array_equal(compliance_stack([tire], 16)[0], expected)
    stacked = compliance_stack(tires, 16)
    assert all(np.array_equal(stacked[d], compliance.__wrapped__(t, 16)) for d, t in enumerate(tires))


#: Bounds for an order-n Cholesky of condition κ (Higham, Thms 10.3-10.4), largest entries: the factor's forward error
#: n ε κ against LAPACK's (measured <= 0.003 n ε κ here) and the solve's backward error ‖a x − b‖ / (‖a‖ ‖x‖) n ε
#: (measured <= 0.14 n ε).
EPS = 2.2e-16


@pytest.mark.parametrize("n", [1, 2, 5, 37, 64])
@pytest.mark.parametrize("condition", [1.0, 1e4, 1e8])
def test_cholesky_factor_is_lapacks_and_its_solve_is_backward_stable(n, condition):
    """The compiled factor and solve of the set solvers (statics' dense sets, the contact's Fourier sets) against
    LAPACK's factor, and the solve's backward error."""
    from ringtire.model.blocks import cholesky_factor, cholesky_solve

    rng = np.random.default_rng(n)
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    a = (q * np.geomspace(1.0, 1.0 / condition, n)) @ q.T
    a = 0.5 * (a + a.T)
    u = np.zeros((n, n))
    assert cholesky_factor(a, u)
    lapack = np.linalg.cholesky(a).T
    assert np.abs(u - lapack).max() <= n * EPS * condition * np.abs(lapack).max()
    b = rng.standard_normal(n)
    x = b.copy()
    cholesky_solve(u, x)
    assert np.abs(a @ x - b).max() <= n * EPS * np.abs(a).max() * np.abs(x).max()


def test_cholesky_factor_refuses_a_matrix_that_is_not_positive_definite():
    from ringtire.model.blocks import cholesky_factor

    a = np.diag([1.0, 2.0, -1e-12, 3.0])
    assert not cholesky_factor(a, np.zeros((4, 4)))
    assert not cholesky_factor(np.array([[1.0, 2.0], [2.0, 1.0]]), np.zeros((2, 2)))


def test_stacked_thin_sections_are_each_ring_s_own_to_the_bit():
    """compliance_stack takes the thin homogeneous sections' integrals over the stack's arrays (the laminated and
    exact ones per ring): each design's compliance is its own, also for radii and thicknesses whose square numpy's
    x·x and Python's pow round apart (picked here, so that the stack's squares are tested to be pow's)."""
    import ringtire as rt
    from ringtire.model import ring as ring_model
    from ringtire.model.ring import compliance, compliance_stack
    from ringtire.params import Material, Ply

    candidates = np.random.default_rng(3).uniform(0.2, 0.4, 20000).tolist()
    apart = [x for x in candidates if x * x != x**2][:4]
    assert len(apart) == 4  # (~0.1 % of numbers)
    rings = [rt.Ring(radius=R, thickness=R / 20, width=0.1, E_theta=2e9 * (1 + i), G=7e8) for i, R in enumerate(apart)]
    rings += [rt.Ring(radius=0.3, thickness=t / 50, width=0.12, E_theta=3e9, G=1e9) for t in apart]
    rings.append(rt.Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7e8, section="exact"))
    rings.append(rt.Ring.from_plies(plies=[Ply(material=Material(E=2e9, nu=0.3), thickness=0.01)] * 2,
                                    radius=0.3, width=0.1))  # fmt: skip
    tires = [rt.Tire(ring=r, foundation=rt.Foundation(k_r=1e5, k_theta=2e4 * (1 + i))) for i, r in enumerate(rings)]
    stacked = compliance_stack(tires, 12)
    assert all(np.array_equal(stacked[d], compliance.__wrapped__(t, 12)) for d, t in enumerate(tires))
    free = [rt.Tire(ring=r, foundation=rt.Foundation(k_r=1e5)) for r in rings[4:9]]  # R = 0.3, K_θ = 0: the same modes
    stacked = ring_model._rest_compliance(free, 12)  # (the compiled path itself: LAPACK's would hide wrong shifts)
    assert stacked is not None
    assert all(np.array_equal(stacked[d], compliance.__wrapped__(t, 12)) for d, t in enumerate(free))
