"""The foundation's set solvers on hard inputs: the threshold tolerance, the fallbacks, the histories."""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.contact import solve_contact
from ringtire.engine import foundation
from ringtire.engine.laws import THRESHOLD_RTOL, law_named
from ringtire.params import Tread

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8)
LOAD = rt.GaussianLoad(radial=-1000.0, sigma=0.05)


def test_a_spring_at_its_threshold_within_round_off_is_not_reduced():
    law = law_named("collapsible")
    d = np.array([1e-3, -1e-16, 0.0, -2e-3])
    assert law.reduced(d, 1e-3).tolist() == [False, False, False, True]
    assert THRESHOLD_RTOL <= 1e-10


def test_a_load_that_barely_touches_the_threshold_collapses_nothing():
    """u0 = −min(w_lin): the deepest spring sits at d = 0 up to round-off; the linear solution is the answer."""
    linear = rt.solve_static(rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5)), LOAD, harmonics=40)
    u0 = -float(linear.u_r.min())
    tire = rt.Tire(
        ring=RING, foundation=rt.Foundation(k_r=1e5, kind="tensionless", pre_deformation=-float(linear.u_r.max()))
    )
    for t in (tire, rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible", pre_deformation=u0))):
        for method in ("active-set", "compensation"):
            res = rt.solve_static(t, LOAD, harmonics=40, method=method)
            assert not res.collapsed.any()
            np.testing.assert_allclose(res.u_r, linear.u_r, rtol=0, atol=1e-12 * np.abs(linear.u_r).max())


UNDER_RESOLVED = rt.Tire(
    ring=rt.Ring(radius=0.05294, thickness=3.084e-4, width=0.09185, E_theta=2.152e8, G=1.742e8, section="exact"),
    foundation=rt.Foundation(k_r=6.201e8, k_theta=13840, kind="collapsible", pre_deformation=1.851e-7),
    tread=Tread(thickness=9.774e-4, modulus=2.699e6),
)


@pytest.mark.parametrize("harmonics", [8, 16, 32])
def test_a_cycling_contact_returns_a_balanced_state(harmonics):
    """The LCP cycles on this coarse series; the returned road force equals the hub force."""
    res = solve_contact(UNDER_RESOLVED, deflection=0.000540713, harmonics=harmonics)
    assert res.hub_force[1] == pytest.approx(res.force[1], rel=1e-8)


def test_every_engine_convergence_error_carries_a_history():
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible"))
    for method in ("active-set", "compensation"):
        with pytest.raises(rt.ConvergenceError) as info:
            rt.solve_static(tire, LOAD, harmonics=40, method=method, max_iter=1)
        assert info.value.history


def test_a_failed_set_solve_reports_its_residual():
    err = foundation._failure("active-set", 3, 10, 64, 100, 1e-10, [2.0, 1e-3])
    assert err.history and "relative residual 1.00e-03" in str(err)


def test_the_ring_through_its_axle_is_refused():
    t = rt.Tire(
        ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible"), tread=Tread(thickness=0.01, modulus=1e7)
    )
    with pytest.raises(rt.ParameterError, match="through its own axle"):
        solve_contact(t, deflection=0.31999999, harmonics=64)
    with pytest.warns(rt.ModelValidityWarning, match="small-displacement"):
        solve_contact(t, deflection=0.1, harmonics=64)


@pytest.mark.parametrize(
    "ring, fnd, load, match",
    [
        # within the parameters' own bounds (1e300 is refused when the Ring is made: tests/test_params.py)
        ({"E_theta": 1e18}, {}, -1e3, "G / E_θ"),
        ({"width": 1e3, "E_theta": 1e18, "G": 1e18}, {}, -1e3, "k_r \\+ k_theta"),
        ({"G": 1e18}, {}, -1e3, "G / E_θ"),
        ({}, {"k_r": 1e-300}, -1e3, "k_r \\+ k_theta"),
        ({}, {"k_r": 1e300}, -1e3, "k_r R³"),
        ({}, {}, -1e300, "loads"),
    ],
)
def test_absurd_magnitudes_are_refused_with_the_rule(ring, fnd, load, match):
    import dataclasses

    tire = rt.Tire(
        ring=dataclasses.replace(RING, **ring), foundation=rt.Foundation(**{"k_r": 1e5, "kind": "collapsible", **fnd})
    )
    with pytest.raises(rt.ParameterError, match=match):
        rt.solve_static(tire, rt.GaussianLoad(radial=load))


def test_a_compensation_that_cannot_converge_goes_straight_to_its_fallback(monkeypatch):
    """A foundation 10^8 times stiffer than the ring's bending: the thesis's iteration contracts by 1 − O(1e-7)
    and would need ~10^8 iterations; the solver does not spend its 10^4 but descends the energy at once, to the
    active set's solution."""
    from ringtire.engine import kernels
    from ringtire.engine.operator import static_operator

    stiff = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e12, k_theta=1e9, kind="tensionless"))
    op = static_operator(stiff, 40, 128, None)
    assert np.log(1e-10) / np.log(op.contraction) > foundation.DEFAULT_LIMITS["compensation"]
    by_active_set = rt.solve_static(stiff, LOAD, harmonics=40, grid_points=128)

    def refuse(*args):
        raise AssertionError("the hopeless iteration ran")

    monkeypatch.setattr(kernels, "compensation", refuse)
    by_fallback = rt.solve_static(stiff, LOAD, harmonics=40, grid_points=128, method="compensation")
    scale = np.abs(by_active_set.u_r).max()
    np.testing.assert_allclose(by_fallback.u_r, by_active_set.u_r, rtol=0, atol=1e-6 * scale)
    assert np.array_equal(by_fallback.collapsed, by_active_set.collapsed)


def test_an_energy_descent_at_its_round_off_floor_hands_the_state_to_the_checks():
    """A foundation 10^9 times the ring's bending, pre-compressed so that every spring collapses under the road:
    the descent's residual settles at ~1e-9 (sets flipping at round-off) instead of repeating its sets; it
    stops there, and the support check refuses the state with the physical reason instead of a ConvergenceError
    after 300 Newton steps."""
    from ringtire.exceptions import EquilibriumError

    ring = rt.Ring(radius=0.3399587811795209, thickness=0.013361349584340224, width=0.21968087468966638,
                   E_theta=63812093375.77688, G=707647056.786511, section="thin")  # fmt: skip
    fnd = rt.Foundation(k_r=3632394867097.755, kind="collapsible", pre_deformation=-3.4398690720636664e-05)
    tire = rt.Tire(ring=ring, foundation=fnd, tread=Tread(thickness=0.0019596197479120514, modulus=617703.4405599484))
    with pytest.raises(EquilibriumError, match="no unique equilibrium"):
        solve_contact(tire, deflection=0.0013711680865784914, harmonics=81)
