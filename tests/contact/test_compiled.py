"""The compiled set update (:func:`ringtire.engine.setsolve.next_sets`: a load search's prediction and the joint active
set) gives the sets, w and gap of numpy's operations on the grid, to the bit; so does the fused step on Fourier-coordinate
sets (:func:`ringtire.engine.setsolve.hessian_update`)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ringtire.contact import solve_contact
from ringtire.contact.carry import grid_distance
from ringtire.engine.contact import ContactProblem, contact_state, set_entry, solve_sets
from ringtire.engine.operator import static_operator
from ringtire.engine.setsolve import hessian_update, next_sets, window_numbers
from ringtire.io.config import default_contact_case
from ringtire.roads import Cleat
from ringtire.solvers.options import harmonics_grid_size


def numpy_sets(pb, f, df, p, dp, step, rho, r_t, chi, window):
    """The step as the prediction and the active set took it on numpy's arrays: the sets, w and the gap."""
    f, p = f + step * df, p + step * dp
    w = contact_state(pb, f, p)
    new_chi = pb.op.reduced(w) if pb.unilateral else chi
    gap = rho - r_t - w + p / pb.k_t
    return new_chi, window & np.isfinite(gap) & (p / pb.k_t - gap > 0), w, gap


def problem(kind, w_amplitude=1e-4):
    """The default contact tire on a ``kind`` foundation at N = 32 and 20 mm, with further loads' w_lin."""
    base = default_contact_case().tire
    tire = dataclasses.replace(base, foundation=dataclasses.replace(base.foundation, kind=kind))
    n, m = 32, harmonics_grid_size(32, None)
    r_t, delta = tire.outer_radius, 0.02
    op = static_operator(tire, n, m)
    theta = np.linspace(-np.pi, np.pi, m, endpoint=False)
    w_lin = w_amplitude * np.cos(2 * theta)  # further loads' displacement, so that their term is exercised too
    rho = grid_distance(None, m, r_t - delta)
    pb = ContactProblem(op, tire.tread_stiffness, w_lin, rho - r_t, op.alpha * op.u0, tire.foundation.unilateral)
    return pb, theta, r_t, delta


@pytest.mark.parametrize("kind", ["collapsible", "linear"])
@pytest.mark.parametrize("step", [0.0, 2e-3, -1e-3])
@pytest.mark.parametrize("windowed", [False, True])
def test_the_compiled_step_has_numpys_sets(kind, step, windowed):
    pb, theta, r_t, delta = problem(kind)
    op, m, w_lin = pb.op, pb.m, pb.w_lin
    chi = op.reduced(w_lin) if pb.unilateral else np.zeros(m, bool)
    act = pb.g0 < 0
    f, p, df, dp = solve_sets(pb, chi, np.flatnonzero(act), -1 / np.cos(theta[act]))
    moved = grid_distance(None, m, r_t - delta - step)
    args = (f, df, p, dp, step, w_lin, op.transfer, m, float(op.law.side), float(op.u0), pb.unilateral, chi, act)
    # The active set's window, here narrower than the contact: it cuts the contact set.
    window = np.abs(theta) < 0.1 if windowed else np.ones(m, bool)
    new_chi, new_act, switched, w, gap = next_sets(*args, moved - r_t, window, pb.k_t)
    want_chi, want_act, want_w, want_gap = numpy_sets(pb, f, df, p, dp, step, moved, r_t, chi, window)
    np.testing.assert_array_equal(new_chi, want_chi)
    np.testing.assert_array_equal(new_act, want_act)
    np.testing.assert_array_equal(w, want_w)  # (to the bit: the contact driver takes them for its own)
    np.testing.assert_array_equal(gap, want_gap)
    assert switched == np.count_nonzero(want_chi != chi) + np.count_nonzero(want_act != act)
    held = switched == 0
    assert want_act.any() and (step == 0.0 or not held)  # the steps move the contact's edge: the sets change
    outside = numpy_sets(pb, f, df, p, dp, step, moved, r_t, chi, ~window)[1]
    assert not windowed or not (want_act & ~window).any() and outside.any()  # the window cut points off the set


@pytest.mark.parametrize("kind", ["collapsible", "linear"])
@pytest.mark.parametrize("w_amplitude", [0.0, 1e-4])
def test_the_fused_update_is_the_set_solve_and_its_sets(kind, w_amplitude):
    """:func:`~ringtire.engine.setsolve.hessian_update`, the joint active set's step on Fourier-coordinate sets, gives
    what :func:`~ringtire.engine.contact.solve_sets` and :func:`~ringtire.engine.setsolve.next_sets` give, to the bit."""
    pb, theta, _, _ = problem(kind, w_amplitude)
    op, m = pb.op, pb.m
    # A trial contact set wider than the contact and a collapsed arc under it: more points than the k = 65 Fourier
    # columns, whose sets are solved in those coordinates.
    act = np.abs(theta) < 0.9
    chi = np.abs(theta) < 0.6 if pb.unilateral else np.zeros(m, bool)
    assert set_entry(pb, chi, np.flatnonzero(act))[0] == "hessian"  # (the sets are solved in Fourier coordinates)
    window = np.abs(theta) < 0.5
    consts = (pb.w_lin, op.transfer, m, float(op.law.side), float(op.u0), pb.unilateral)
    f, p = solve_sets(pb, chi, np.flatnonzero(act))
    want = (f, p, *next_sets(f, f, p, p, 0.0, *consts, chi, act, pb.g0, window, float(pb.k_t)))
    got = hessian_update(
        set_entry(pb, chi, np.flatnonzero(act))[1], op.spectral_root(), *op.columns(), chi, act, float(op.alpha),
        float(pb.k_t), float(pb.beta), pb.w_lin, pb.g0, op.transfer, float(op.law.side), float(op.u0), pb.unilateral,
        window,
    )  # fmt: skip
    assert got[4] == want[4] > 0  # the sets change
    for a, b in zip(got, want, strict=True):
        np.testing.assert_array_equal(a, b)


def numpy_numbers(g, p, w, window, tol, pressure_tol):
    """The solved contact's checks as the driver took them on numpy's arrays (:func:`window_numbers`)."""
    in_window = np.where(window, g, 0.0)
    scale = max(float(np.abs(p).max()), 1e-300)
    return (
        np.where(window, g, np.inf), bool(np.any(in_window < -tol)),
        int(np.count_nonzero(window & (p > 0) & (np.abs(in_window) > tol))), bool(np.any(p > 0)),
        float(np.min(np.where(window, g, np.inf))), float(w.min()), float(w.max()),
        int(np.count_nonzero(p < -pressure_tol * scale)),
    )  # fmt: skip


@pytest.mark.parametrize("spoil", ["none", "nan gap", "nan off the window", "nan w", "nan p", "no pressure"])
def test_the_compiled_checks_have_numpys_numbers(spoil):
    rng = np.random.default_rng(3)
    m = 200
    g = rng.normal(0.0, 1e-9, m)
    g[:40] = np.inf  # rays that miss the road
    p = np.where(rng.random(m) < 0.3, rng.random(m), 0.0) - 1e-6 * (rng.random(m) < 0.05)  # a few pull
    w = rng.normal(0.0, 1e-3, m)
    window = np.zeros(m, bool)
    window[60:160] = True
    if spoil == "nan gap":
        g[100] = np.nan
    elif spoil == "nan off the window":
        g[10] = np.nan
    elif spoil == "nan w":
        w[5] = np.nan
    elif spoil == "nan p":
        p[7] = np.nan
    elif spoil == "no pressure":
        p[:] = 0.0
    got = window_numbers(g, p, w, window, 1e-9, 1e-9)
    want = numpy_numbers(g, p, w, window, 1e-9, 1e-9)
    np.testing.assert_array_equal(got[0], want[0])
    assert got[1:] == pytest.approx(want[1:], rel=0, abs=0, nan_ok=True)
    assert spoil != "none" or (want[1] and want[2] and want[7])  # the case exercises every count


def numpy_pressure(res):
    """The pressure along the road as numpy's operations on the result's arrays gave it: (x, p) in order of x."""
    window = np.isfinite(res.gap)
    idx = np.flatnonzero(window)
    x, z = res.contact_points()
    m, dth = res.theta.size, 2 * np.pi / res.theta.size
    before, after = np.maximum(idx - 1, 0), np.minimum(idx + 1, m - 1)
    step = np.where((idx > 0) & (idx < m - 1), 2.0 * dth, dth)
    xw, zw = np.where(window, x, 0.0), np.where(window, z, 0.0)
    ds = np.hypot((xw[after] - xw[before]) / step, (zw[after] - zw[before]) / step)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(ds > 0, res.pressure_force[idx] / (res.tire.ring.width * ds), 0.0)
    order = np.argsort(x[idx])
    return x[idx][order], p[order]


@pytest.mark.parametrize("road", [None, Cleat(shape="rectangular", height=0.01, width=0.03)])
def test_the_compiled_road_outputs_have_numpys_pressure_and_edges(road):
    """:func:`~ringtire.engine.setsolve.road_outputs` behind the result's pressure and contact edges: numpy's pressure
    to the bit, the edges at the first and the last point where φ = P/K_t − g > 0."""
    res = solve_contact(default_contact_case().tire, road, deflection=0.02, harmonics=32)
    x, p = res.pressure()
    want_x, want_p = numpy_pressure(res)
    np.testing.assert_array_equal(x, want_x)
    np.testing.assert_array_equal(p, want_p)
    phi = res.pressure_force / res.tire.tread_stiffness - res.gap
    inside = np.flatnonzero(np.isfinite(res.gap) & (phi > 0))
    x_grid = res.contact_points()[0]
    rear, front = res.contact_edges
    assert x_grid[inside[0] - 1] < rear <= x_grid[inside[0]] < x_grid[inside[-1]] <= front < x_grid[inside[-1] + 1]
    assert res.peak_pressure == want_p.max() > 0
