"""The contact's set solve (:func:`ringtire.engine.contact.solve_sets`) on a rolling ring's non-symmetric operator.

On a collapsed set of more points than the operator's k Fourier columns the contact set's Schur complement is
formed in the Fourier coordinates of the set's factorisation (:func:`~ringtire.engine.contact.solve_sets`); it must
give the solution of the set equations, as the dense Schur complement on the grid points does.
"""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.engine import operator
from ringtire.engine.contact import ContactProblem, contact_state, solve_sets
from ringtire.engine.operator import static_operator
from ringtire.model.rotating import Rotation

#: The two forms differ by the round-off of a well-conditioned solve (measured ~1e-15).
SOLVE_RTOL = 1e-12

TIRE = rt.Tire(
    ring=rt.Ring(radius=0.3, thickness=0.01, width=0.2, E_theta=1e9, G=1e7, density=1100.0, damping_r=2e3),
    foundation=rt.Foundation(k_r=2e5, k_theta=5e4, kind="collapsible", c_r=36.0, pre_deformation=0.002),
)


def _problem(op, rng):
    w_lin = 1e-3 * rng.standard_normal(op.m)
    return ContactProblem(op=op, k_t=3e7, w_lin=w_lin, g0=1e-3 * rng.standard_normal(op.m), beta=op.alpha * op.u0)


@pytest.mark.parametrize("contact_points", [0, 9, 30])
def test_the_fourier_set_solve_solves_the_set_equations(contact_points, monkeypatch):
    op = static_operator(TIRE, 32, 264, Rotation(speed=-50.0, hoop_tension="consistent"))
    assert not op.symmetric
    rng = np.random.default_rng(5)
    pb = _problem(op, rng)
    chi = np.zeros(op.m, bool)
    chi[40:140] = True  # 100 points > FOURIER_SET_RATIO k (k = 65): the Fourier form
    act = np.sort(rng.choice(np.arange(30, 150), contact_points, replace=False))
    f, p = solve_sets(pb, chi, act)
    assert op.factors.get(chi.tobytes())[0] == "fourier-lu"
    w = contact_state(pb, f, p)
    scale = np.abs(op.slope(w)).max() + abs(op.alpha * op.u0)
    np.testing.assert_allclose(f[chi], (op.slope(w) + pb.beta)[chi], rtol=0, atol=SOLVE_RTOL * scale)
    assert not f[~chi].any() and not np.delete(p, act).any()
    gap = pb.g0 - w + p / pb.k_t
    np.testing.assert_allclose(gap[act], 0.0, rtol=0, atol=SOLVE_RTOL * np.abs(pb.g0).max())
    # The dense Schur complement on a fresh operator (no Fourier form) gives the same forces.
    monkeypatch.setattr(operator, "FOURIER_SET_RATIO", 1e9)
    dense = static_operator.__wrapped__(TIRE, 32, 264, Rotation(speed=-50.0, hoop_tension="consistent"))
    f_dense, p_dense = solve_sets(
        ContactProblem(op=dense, k_t=pb.k_t, w_lin=pb.w_lin, g0=pb.g0, beta=pb.beta), chi, act
    )
    assert dense.factors.get(chi.tobytes())[0] == "lu"
    np.testing.assert_allclose(f, f_dense, rtol=0, atol=SOLVE_RTOL * np.abs(f).max())
    np.testing.assert_allclose(p, p_dense, rtol=0, atol=SOLVE_RTOL * max(np.abs(p).max(), 1.0))


STATIC_TIRE = rt.Tire(
    ring=rt.Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7.7e8),
    foundation=rt.Foundation(k_r=1e5, kind="collapsible", pre_deformation=0.001),
)


@pytest.mark.parametrize("beta_on_grid", [False, True])
def test_the_compiled_fourier_solve_of_a_symmetric_operator_solves_the_set_equations(beta_on_grid, monkeypatch):
    """Sets of more points than the k Fourier columns of a symmetric operator are solved in those columns by the
    compiled solve (:func:`ringtire.engine.setsolve.fourier_sets_solve`): the laws hold on the sets, the gap closes on
    the contact points, and the dense Schur complement on the grid points gives the same forces and rates. The sets
    wrap around the grid's ends (runs at both) and overlap (points both collapsed and in contact)."""
    op = static_operator(STATIC_TIRE, 16, 136)
    assert op.symmetric and op.unknowns == 33
    rng = np.random.default_rng(7)
    pb = _problem(op, rng)
    if beta_on_grid:  # a Newmark step's compensation constant: a grid array
        pb = ContactProblem(op=op, k_t=pb.k_t, w_lin=pb.w_lin, g0=pb.g0, beta=op.alpha * op.u0 * rng.random(op.m))
    chi = np.zeros(op.m, bool)
    chi[np.r_[0:20, 110:136]] = True
    act = np.r_[15:25, 120:130]  # 46 + 20 points > k = 33: the Fourier form
    rate = -1.0 - rng.random(act.size)
    f, p, df, dp = solve_sets(pb, chi, act, rate)
    assert op.schur.get(chi.tobytes() + b"|" + act.tobytes())[0] == "hessian"
    w = contact_state(pb, f, p)
    beta = np.broadcast_to(pb.beta, (op.m,))
    scale = np.abs(op.slope(w)).max() + np.abs(beta).max()
    np.testing.assert_allclose(f[chi], (op.slope(w) + beta)[chi], rtol=0, atol=SOLVE_RTOL * scale)
    assert not f[~chi].any() and not np.delete(p, act).any() and not df[~chi].any() and not np.delete(dp, act).any()
    gap = pb.g0 - w + p / pb.k_t
    np.testing.assert_allclose(gap[act], 0.0, rtol=0, atol=SOLVE_RTOL * np.abs(pb.g0).max())
    monkeypatch.setattr("ringtire.engine.contact.HESSIAN_SET_RATIO", 1e9)
    dense = static_operator.__wrapped__(STATIC_TIRE, 16, 136)
    ref = solve_sets(ContactProblem(op=dense, k_t=pb.k_t, w_lin=pb.w_lin, g0=pb.g0, beta=pb.beta), chi, act, rate)
    assert dense.schur.get(chi.tobytes() + b"|" + act.tobytes())[0] != "hessian"
    for name, x, y in zip(("f", "P", "df", "dP"), (f, p, df, dp), ref, strict=True):
        np.testing.assert_allclose(x, y, rtol=0, atol=SOLVE_RTOL * np.abs(y).max(), err_msg=name)
