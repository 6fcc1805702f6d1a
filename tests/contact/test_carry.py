"""The load search's prediction: the contact sets and the deflection that carries the load, iterated together."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ringtire.contact import solve_contact
from ringtire.contact.carry import predict_deflection
from ringtire.io.config import default_contact_case
from ringtire.model.rotating import Rotation
from ringtire.resistance import LOAD_RTOL

SPEED = 60 / 3.6  # m/s
#: The prediction's load error at the demo tire's δ: the rotation's, below 1e-6 at 60 km/h (measured 1e-7).
PREDICTION_RTOL = 1e-6


def demo_tire(kind: str):
    tire = default_contact_case().tire
    return dataclasses.replace(tire, foundation=dataclasses.replace(tire.foundation, kind=kind, c_r=36.0))


def rotation_at(tire):
    return lambda delta: Rotation(speed=-SPEED / (tire.outer_radius - delta), hoop_tension="consistent")


@pytest.mark.parametrize("kind", ["collapsible", "linear"])
def test_the_prediction_carries_the_load_from_a_cold_start_and_leaves_its_sets(kind):
    tire = demo_tire(kind)
    warm: dict = {}
    kw = {"harmonics": 48, "grid_points": None, "limit": tire.outer_radius, "rotation_at": rotation_at(tire)}
    delta = predict_deflection(tire, None, 2000.0, start=0.02 * tire.outer_radius, warm=warm, **kw)
    assert delta is not None and warm["rate"] is None
    res = solve_contact(tire, deflection=delta, rotation=rotation_at(tire)(delta), harmonics=48, _warm=warm)
    assert res.force[1] == pytest.approx(2000.0, rel=PREDICTION_RTOL)
    # The contact solve at the prediction starts from its sets, which hold: one set solve.
    assert res.residual_history == (0.0,)
    # From those sets and δ, at another speed (a sweep's next point), the prediction takes the sets' rates again.
    faster = {
        **kw,
        "rotation_at": lambda d: Rotation(speed=-1.2 * SPEED / (tire.outer_radius - d), hoop_tension="consistent"),
    }
    again = predict_deflection(tire, None, 2000.0, start=delta, warm=warm, **faster)
    assert again == pytest.approx(delta, rel=1e-3)


def test_a_prediction_that_fails_gives_none_and_leaves_the_sets():
    tire = demo_tire("collapsible")
    warm: dict = {"chi": None}
    kw = {"harmonics": 32, "grid_points": None, "rotation_at": rotation_at(tire), "warm": warm}
    # A load beyond the deflection limit: the prediction leaves the range allowed.
    assert predict_deflection(tire, None, 2000.0, start=0.001, limit=0.005, **kw) is None
    assert warm == {"chi": None}
    # Bad options: refused by the contact solves that follow, with their own messages.
    assert predict_deflection(tire, None, 2000.0, start=0.001, limit=0.3, **{**kw, "grid_points": 7}) is None


def test_a_rolling_load_search_ends_with_one_contact_solve_from_the_prediction():
    from ringtire import resistance

    tire = demo_tire("collapsible")
    solves: list[float] = []
    steady = resistance._steady_contact

    def counted(*args):
        solves.append(args[1])
        return steady(*args)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(resistance, "_steady_contact", counted)
        rr = resistance.rolling_resistance(tire, speed=SPEED, load=2000.0, harmonics=48)
    assert rr.load == pytest.approx(2000.0, rel=LOAD_RTOL)
    assert solves == [rr.deflection]  # the search of contact solves alone took three


def _contact_cases():
    from ringtire.loads import PointLoad
    from ringtire.roads import Flat

    case = default_contact_case()
    rot = Rotation(speed=-40.0, hoop_tension="consistent")
    return {
        "flat": (case.tire, Flat(), 3000.0, {}),
        "light": (case.tire, Flat(), 300.0, {"harmonics": 32}),
        "linear": (demo_tire("linear"), Flat(), 3000.0, {}),
        "cleat": (case.tire, case.road, 1500.0, {}),
        "rolling": (case.tire, Flat(), 3000.0, {"rotation": rot}),
        "loads": (case.tire, Flat(), 3000.0, {"loads": (PointLoad(radial=-800.0, theta=1.0),)}),
        "rim": (case.tire, Flat(), 3000.0, {"rim_radius": 0.2}),
    }


@pytest.mark.parametrize("name", list(_contact_cases()))
def test_a_contact_at_a_load_ends_with_the_solve_at_the_prediction(name):
    """solve_contact(load=) predicts its first deflection (:func:`predict_deflection` with the contact's road,
    rotation and further loads): on a flat road, or on the cleat's planar pieces, the contact solve there carries
    the load to the search's tolerance at once (the search from a small indentation took 3-4 solves). Without the
    prediction (it fails) the search runs as before and finds the same deflection."""
    from ringtire.contact import solver
    from ringtire.contact.load import LOAD_RTOL as CONTACT_LOAD_RTOL

    tire, road, load, options = _contact_cases()[name]
    kw = {"harmonics": 64, **options}
    res = solve_contact(tire, road, load=load, **kw)
    assert res.force[1] == pytest.approx(load, rel=CONTACT_LOAD_RTOL)
    assert res.timings["contact_solves"] == 1 and res.iterations == 1  # one set solve, on the predicted sets
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(solver, "predict_deflection", lambda *args, **kw: None)
        alone = solve_contact(tire, road, load=load, **kw)
    assert alone.timings["contact_solves"] >= 3
    assert alone.force[1] == pytest.approx(load, rel=CONTACT_LOAD_RTOL)
    # Both carry the load to 1e-10; F_z grows about as δ^1.5 there, so their deflections agree to ~1e-10 too.
    assert res.deflection == pytest.approx(alone.deflection, rel=10 * CONTACT_LOAD_RTOL)
    np.testing.assert_allclose(res.pressure_force, alone.pressure_force, rtol=0, atol=1e-8 * res.pressure_force.max())


def test_the_p_controller_searches_its_load_without_the_prediction():
    """The P-controller's sets are not exact: no prediction (its search as it was), the load still carried."""
    from ringtire.contact import solver
    from ringtire.contact.load import LOAD_RTOL as CONTACT_LOAD_RTOL

    predicted: list[float] = []
    real = solver.predict_deflection

    def counted(*args, **kw):
        predicted.append(kw["start"])
        return real(*args, **kw)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(solver, "predict_deflection", counted)
        res = solve_contact(default_contact_case().tire, load=3000.0, harmonics=32, method="feedback", rtol=1e-10)
        lcp = solve_contact(default_contact_case().tire, load=3000.0, harmonics=32)
    assert len(predicted) == 1  # the complementarity solver's search alone
    assert res.force[1] == pytest.approx(3000.0, rel=CONTACT_LOAD_RTOL)
    assert res.deflection == pytest.approx(lcp.deflection, rel=1e-6)


def test_a_prediction_off_the_road_or_beyond_the_rim_fails():
    """The prediction's deflection must lie between the first touch and the limit: below the touch there is no
    contact, at the limit the ring bottoms on the rim."""
    tire = default_contact_case().tire
    kw = {"harmonics": 32, "grid_points": None, "rotation_at": lambda _d: None}
    assert predict_deflection(tire, None, 3000.0, start=0.01, touch=0.0, limit=0.02, warm={}, **kw) is None
    # A small load from deep in the road: the first linear step overshoots below the touch.
    assert predict_deflection(tire, None, 1e-3, start=0.05, touch=0.0499, limit=0.3, warm={}, **kw) is None
    assert predict_deflection(tire, None, 3000.0, start=0.01, touch=0.0, limit=0.3, warm={}, **kw) > 0
