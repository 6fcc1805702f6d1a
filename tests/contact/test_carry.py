"""The load search's prediction: the contact sets and the deflection that carries the load, iterated together."""

from __future__ import annotations

import dataclasses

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
