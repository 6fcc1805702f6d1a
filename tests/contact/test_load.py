"""The one load search: the deflection that carries a vertical load, in a few solves."""

from __future__ import annotations

import warnings
from types import SimpleNamespace

import numpy as np
import pytest

from ringtire.contact import solve_contact
from ringtire.contact.load import LOAD_RTOL, deflection_for_load
from ringtire.exceptions import ParameterError
from ringtire.io.config import default_contact_case
from ringtire.roads import Flat

#: A power law is the search's own model: it must land in a handful of solves (a secant on log F, log x).
FEW_SOLVES = 8
#: With the slope of each solution (a contact on its sets): the first trial, the power law's step with the
#: local exponent, and Newton's on the sets' linear piece (the demo tire took 6, 5, 5, 7 solves by secants
#: on the loads below, 3, 3, 3, 4 with the slope; measured 2026-12-17).
FEW_SOLVES_WITH_SLOPE = 4


def power_law(a: float, p: float, touch: float, calls: list[float]):
    def solve(delta: float):
        calls.append(delta)
        return SimpleNamespace(force=(0.0, a * max(delta - touch, 0.0) ** p), deflection=delta)

    return solve


@pytest.mark.parametrize("p", [1.0, 1.5, 2.0, 3.0])
def test_a_power_law_is_solved_in_a_few_steps(p):
    calls: list[float] = []
    res = deflection_for_load(power_law(2e6, p, 0.003, calls), 1500.0, touch=0.003, limit=0.3, scale=0.3)
    assert res.force[1] == pytest.approx(1500.0, rel=LOAD_RTOL)
    assert res.deflection == pytest.approx(0.003 + (1500.0 / 2e6) ** (1 / p), rel=1e-9)
    assert len(calls) <= FEW_SOLVES


@pytest.mark.parametrize("p", [1.0, 1.5, 2.0, 3.0])
def test_a_power_law_with_its_slope_is_solved_by_the_first_step(p):
    """The local exponent x F'/F of a power law is its own: the step from the first trial lands on the load."""
    calls: list[float] = []
    solve = power_law(2e6, p, 0.003, calls)
    slope = lambda res: 2e6 * p * (res.deflection - 0.003) ** (p - 1)  # noqa: E731
    res = deflection_for_load(solve, 1500.0, touch=0.003, limit=0.3, scale=0.3, slope=slope)
    assert res.force[1] == pytest.approx(1500.0, rel=LOAD_RTOL)
    assert len(calls) <= 3  # the first trial, the power-law step, and a Newton step for the last digits


def test_a_load_beyond_the_limit_is_refused_and_bad_loads_too():
    calls: list[float] = []
    with pytest.raises(ParameterError, match="bottoms on the rim"):
        deflection_for_load(power_law(1.0, 1.0, 0.0, calls), 1e9, touch=0.0, limit=0.1, scale=0.3)
    for bad in (0.0, -5.0, float("nan"), float("inf")):
        with pytest.raises(ParameterError, match="load"):
            deflection_for_load(power_law(1.0, 1.0, 0.0, calls), bad, touch=0.0, limit=0.1, scale=0.3)


def test_only_the_solutions_warnings_reach_the_caller():
    def solve(delta: float):
        if delta > 0.01:
            warnings.warn(f"trial at {delta}", UserWarning, stacklevel=1)
        return SimpleNamespace(force=(0.0, 1e5 * delta), deflection=delta)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = deflection_for_load(solve, 500.0, touch=0.0, limit=0.3, scale=0.3)  # first trial 6 mm: no warning
    assert res.deflection == pytest.approx(5e-3) and not caught


def test_a_contact_at_a_load_takes_a_few_contact_solves():
    """The demo tire on a flat road and over its cleat: the bracketing search it replaced took 28-151 solves."""
    case = default_contact_case()
    for road, load in ((Flat(), 3000.0), (case.road, 1500.0), (Flat(), 500.0)):
        res = solve_contact(case.tire, road, load=load, harmonics=64)
        assert res.force[1] == pytest.approx(load, rel=LOAD_RTOL)
        assert res.timings["contact_solves"] <= FEW_SOLVES_WITH_SLOPE


@pytest.mark.parametrize("rolling", [False, True], ids=["static", "rolling"])
@pytest.mark.parametrize("road", ["flat", "cleat"])
def test_the_contacts_load_slope_is_the_derivative_of_its_force_on_its_sets(road, rolling):
    """F_z is piecewise linear in δ (linear while the sets hold): the slope a contact reports equals the difference
    quotient of its force on the side where the sets do not change (a step of 1e-9 m: 1e-7 of the deflection)."""
    from ringtire.model.rotating import Rotation

    case = default_contact_case()
    rd = Flat() if road == "flat" else case.road
    rot = Rotation(speed=-40.0, hoop_tension="consistent") if rolling else None
    warm: dict = {"rates": True}  # as a load search asks
    delta, h = 0.02, 1e-9
    f0 = solve_contact(case.tire, rd, deflection=delta, harmonics=64, rotation=rot, _warm=warm).force[1]
    slope = warm["slope"]
    quotients = [(solve_contact(case.tire, rd, deflection=delta + s * h, harmonics=64, rotation=rot).force[1] - f0) / (s * h)
                 for s in (1, -1)]  # fmt: skip
    assert slope > 0
    assert min(abs(q / slope - 1) for q in quotients) < 1e-5  # the FD's round-off: 1e-13 F / 1e-9 m over F'


def test_a_ring_that_contracts_off_the_road_is_refused_and_a_load_still_found():
    """Spokes pre-compressed by 1 mm on a ring in the balancing hoop tension: collapsed, they let the ring contract
    by K_r u0 R/(E_θ A) = 7.5 µm (K_r per radian). At a 5 µm deflection the tread does not touch the road once the ring has
    deformed (refused: no contact force, was a 'solution' of zero force); a load is found beyond it."""
    from ringtire.exceptions import NoContactError
    from ringtire.params import Foundation, Ring, Tire, Tread

    ring = Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8)
    fnd = Foundation(k_r=1e5, k_theta=1e4, kind="collapsible", pre_deformation=-1e-3)
    tire = Tire(ring=ring, foundation=fnd, tread=Tread(thickness=0.01, modulus=1e7))
    contraction = fnd.k_r * abs(fnd.pre_deformation) * ring.radius / (ring.E_theta * ring.area)
    assert contraction == pytest.approx(7.5e-6, rel=1e-3)
    with pytest.raises(NoContactError, match="does not touch the road"):
        solve_contact(tire, Flat(), deflection=5e-6, harmonics=32)
    res = solve_contact(tire, Flat(), load=50.0, harmonics=32)
    assert res.force[1] == pytest.approx(50.0, rel=LOAD_RTOL) and res.deflection > contraction


def test_a_predicted_first_deflection_replaces_the_first_trial_and_a_failed_one_is_ignored():
    """``predict`` turns the first trial into its own: near the root the search ends with its first solve; None or
    a deflection outside (touch, limit) leaves the first trial as it was."""
    root = 0.003 + (1500.0 / 2e6) ** (1 / 1.5)
    kw = {"touch": 0.003, "limit": 0.3, "scale": 0.3}
    starts: list[float] = []

    def predict(value):
        def given(start: float) -> float | None:
            starts.append(start)
            return value

        return given

    calls: list[float] = []
    res = deflection_for_load(power_law(2e6, 1.5, 0.003, calls), 1500.0, predict=predict(root), **kw)
    assert calls == [root] and res.force[1] == pytest.approx(1500.0, rel=LOAD_RTOL)
    assert starts == [pytest.approx(0.003 + 0.02 * 0.3)]  # from the trial it replaces
    alone: list[float] = []
    deflection_for_load(power_law(2e6, 1.5, 0.003, alone), 1500.0, **kw)
    for failed in (None, 0.002, 0.3, 0.5):
        calls.clear()
        res = deflection_for_load(power_law(2e6, 1.5, 0.003, calls), 1500.0, predict=predict(failed), **kw)
        assert calls == alone and res.force[1] == pytest.approx(1500.0, rel=LOAD_RTOL)


def test_a_load_searchs_rates_wait_until_asked_and_are_the_same():
    """A load search asks the rates of its solves only to step on from them: computed when asked, they are those
    computed at once (and the next solve starts from them)."""
    from ringtire.contact.solver import _asked_rates

    case = default_contact_case()
    at_once: dict = {"rates": True}
    asked: dict = {"rates": "when asked"}
    for warm in (at_once, asked):
        solve_contact(case.tire, case.road, deflection=0.02, harmonics=64, _warm=warm)
    assert asked["slope"] is None and "asked" in asked
    assert _asked_rates(asked) == at_once["slope"] and "asked" not in asked
    for got, want in zip(asked["rate"], at_once["rate"], strict=True):
        np.testing.assert_array_equal(got, want)
    nxt = [solve_contact(case.tire, case.road, deflection=0.021, harmonics=64, _warm=w) for w in (at_once, asked)]
    assert nxt[0].iterations == nxt[1].iterations and nxt[0].force[1] == nxt[1].force[1]
