"""The compiled set update (:func:`ringtire.engine.setsolve.next_sets`: a load search's prediction and the joint active
set) gives the sets of numpy's operations on the grid, to the bit."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ringtire.contact.carry import grid_distance
from ringtire.engine.contact import ContactProblem, contact_state, solve_sets
from ringtire.engine.operator import static_operator
from ringtire.engine.setsolve import next_sets
from ringtire.io.config import default_contact_case
from ringtire.solvers.options import harmonics_grid_size


def numpy_sets(pb, f, df, p, dp, step, rho, r_t, chi, window):
    """The step as the prediction and the active set took it on numpy's arrays."""
    f, p = f + step * df, p + step * dp
    w = contact_state(pb, f, p)
    new_chi = pb.op.reduced(w) if pb.unilateral else chi
    gap = rho - r_t - w + p / pb.k_t
    return new_chi, window & np.isfinite(gap) & (p / pb.k_t - gap > 0)


@pytest.mark.parametrize("kind", ["collapsible", "linear"])
@pytest.mark.parametrize("step", [0.0, 2e-3, -1e-3])
@pytest.mark.parametrize("windowed", [False, True])
def test_the_compiled_step_has_numpys_sets(kind, step, windowed):
    base = default_contact_case().tire
    tire = dataclasses.replace(base, foundation=dataclasses.replace(base.foundation, kind=kind))
    n, m = 32, harmonics_grid_size(32, None)
    r_t, delta = tire.outer_radius, 0.02
    op = static_operator(tire, n, m)
    theta = np.linspace(-np.pi, np.pi, m, endpoint=False)
    w_lin = 1e-4 * np.cos(2 * theta)  # further loads' displacement, so that their term is exercised too
    rho = grid_distance(None, m, r_t - delta)
    pb = ContactProblem(op, tire.tread_stiffness, w_lin, rho - r_t, op.alpha * op.u0, tire.foundation.unilateral)
    chi = op.reduced(w_lin) if pb.unilateral else np.zeros(m, bool)
    act = pb.g0 < 0
    f, p, df, dp = solve_sets(pb, chi, np.flatnonzero(act), -1 / np.cos(theta[act]))
    moved = grid_distance(None, m, r_t - delta - step)
    args = (f, df, p, dp, step, w_lin, op.transfer, m, float(op.law.side), float(op.u0), pb.unilateral, chi, act)
    # The active set's window, here narrower than the contact: it cuts the contact set.
    window = np.abs(theta) < 0.1 if windowed else np.ones(m, bool)
    new_chi, new_act, switched = next_sets(*args, moved - r_t, window, pb.k_t)
    want_chi, want_act = numpy_sets(pb, f, df, p, dp, step, moved, r_t, chi, window)
    np.testing.assert_array_equal(new_chi, want_chi)
    np.testing.assert_array_equal(new_act, want_act)
    assert switched == np.count_nonzero(want_chi != chi) + np.count_nonzero(want_act != act)
    held = switched == 0
    assert want_act.any() and (step == 0.0 or not held)  # the steps move the contact's edge: the sets change
    outside = numpy_sets(pb, f, df, p, dp, step, moved, r_t, chi, ~window)[1]
    assert not windowed or not (want_act & ~window).any() and outside.any()  # the window cut points off the set
