"""solve_static_many: each design as solve_static solves it alone, its result or its error, for every kind of
design the stacked path meets (linear and unilateral laws, a free rigid mode, a constrained beam variant, an
invalid design among valid ones)."""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.exceptions import ParameterError, RingtireError
from ringtire.model.ring import compliance, compliance_stack
from ringtire.solvers.static import solve_static
from ringtire.solvers.static_many import solve_static_many

LOAD = rt.GaussianLoad(radial=-1000.0, sigma=0.02)
PULL = rt.GaussianLoad(radial=-800.0, tangential=150.0, sigma=0.05, edge="outer")


def _designs() -> list[rt.Tire]:
    rng = np.random.default_rng(3)
    tires = []
    for i in range(24):
        kind = ("linear", "collapsible", "tensionless", "bilinear")[i % 4]
        k_r = 10 ** rng.uniform(4.3, 5.7)
        ring = rt.Ring(radius=0.3, thickness=rng.uniform(0.01, 0.03), width=0.1, E_theta=2e9, G=7.7e8,
                       beam="euler-bernoulli" if i % 7 == 3 else "timoshenko")  # fmt: skip
        fnd = rt.Foundation(k_r=k_r, k_theta=(0.0, 2e4)[i % 2], kind=kind, pre_deformation=(0.0, -1e-4, 2e-4)[i % 3],
                            k_r_compression=0.1 * k_r if kind == "bilinear" else None)  # fmt: skip
        tires.append(rt.Tire(ring=ring, foundation=fnd))
    return tires


def test_each_design_is_its_single_solve_bit_for_bit():
    tires = _designs()
    loads = [(LOAD, PULL) if i % 5 else LOAD for i in range(len(tires))]
    for method in ("active-set", "compensation"):
        many = solve_static_many(tires, loads, harmonics=40, method=method)
        for tire, load, got in zip(tires, loads, many, strict=True):
            try:
                want = solve_static(tire, load, harmonics=40, method=method)
            except RingtireError as err:
                assert type(got) is type(err) and str(got) == str(err)
                continue
            assert np.array_equal(got.coeffs, want.coeffs) and np.array_equal(got.collapsed, want.collapsed)
            assert got.residual_history == want.residual_history and got.method == want.method


def test_a_failing_design_keeps_its_own_error_and_spares_the_others():
    good = _designs()[:3]
    free = rt.Tire(
        ring=good[0].ring, foundation=rt.Foundation(k_r=0.0, k_theta=0.0)
    )  # no equilibrium under a net force
    many = solve_static_many([good[0], free, good[1]], [LOAD] * 3)
    with pytest.raises(ParameterError) as alone:
        solve_static(free, LOAD)
    assert isinstance(many[1], ParameterError) and str(many[1]) == str(alone.value)
    assert np.array_equal(many[2].coeffs, solve_static(good[1], LOAD).coeffs)


def test_stacked_compliance_is_each_design_s_own():
    tires = [t for t in _designs() if t.ring.beam == "timoshenko"]
    stack = compliance_stack(tires, 30)
    for tire, c in zip(tires, stack, strict=True):
        assert np.array_equal(c, compliance(tire, 30))  # the pseudo-inverse blocks of a free rotation included


def test_one_load_set_per_tire_is_asked():
    with pytest.raises(ParameterError, match="one per tire"):
        solve_static_many(_designs()[:2], [LOAD])


def test_the_states_of_the_lean_path_are_those_the_results_hold():
    """static_states_many (a study's path): per design the state its solve_static_many result holds (the same
    harmonics, set and grid u_r, bit for bit), a result of a design solved alone, or the same error; the collapsed
    arcs of all the states at once are each result's collapsed_arcs."""
    from ringtire.model.harmonics import grid
    from ringtire.solvers.result_common import collapsed_arcs_stack
    from ringtire.solvers.static import StaticState
    from ringtire.solvers.static_many import static_states_many

    tires = _designs()
    loads = [(LOAD, PULL) if i % 5 else LOAD for i in range(len(tires))]
    states = static_states_many(tires, loads, harmonics=40)
    results = solve_static_many(tires, loads, harmonics=40)
    stacked = []
    for tire, state, res in zip(tires, states, results, strict=True):
        if isinstance(res, RingtireError):
            assert type(state) is type(res) and str(state) == str(res)
            continue
        if not isinstance(state, StaticState):  # solved alone: its result
            assert np.array_equal(state.coeffs, res.coeffs)
            continue
        assert np.array_equal(state.coeffs, res.coeffs) and np.array_equal(state.reduced, res.collapsed)
        assert np.array_equal(state.grid[:, 0], res.u_r)
        if tire.foundation.unilateral:
            stacked.append((state, tire.foundation.pre_deformation, res.collapsed_arcs))
    assert len(stacked) > 5
    masks = np.stack([s.reduced for s, _, _ in stacked])
    d = np.stack([s.grid[:, 0] + u0 for s, u0, _ in stacked])
    rows, starts, ends = collapsed_arcs_stack(masks, d, grid(masks.shape[1]))
    for r, (_, _, arcs) in enumerate(stacked):
        assert [[a, b] for a, b in zip(starts[rows == r].tolist(), ends[rows == r].tolist(), strict=True)] == arcs
