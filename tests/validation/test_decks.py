"""The CalculiX decks the FE cross-checks write, without running CalculiX (fast; no ``ccx`` needed).

* The radial spring of any foundation law (:mod:`ringtire.engine.laws`) gets a force-elongation table
  of ``law.force`` shape: slope K on the full side of the threshold w + u0 = 0 and ``law.retained`` K on
  the reduced side, so that a new law (here one that keeps 10 % of K_r) needs no change in validation.
* The decks of the existing foundation kinds match those stored in ``tests/validation/decks/``, written
  before the deck writer consulted the law objects. Regenerate them (after a deliberate change of a deck)
  with ``PYTHONPATH=src python tests/validation/test_decks.py``.

References: [Wang2015]_, listed in :mod:`ringtire.validation`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ringtire import Foundation, GaussianLoad, PointLoad, Ring, Tire
from ringtire.engine import laws
from ringtire.engine.laws import FoundationLaw
from ringtire.excitations import Forcing, HalfSine
from ringtire.params import Tread
from ringtire.validation import ccx
from ringtire.validation.calculix import solve_static_fe
from ringtire.validation.calculix_contact import solve_contact_fe
from ringtire.validation.calculix_dynamic import solve_dynamic_fe
from ringtire.validation.calculix_modal import natural_frequencies_fe

DECKS = Path(__file__).with_name("decks")

#: Relative agreement of a number in a deck with the stored one: the decks print 13 significant digits
#: of sines and cosines whose last bit may differ between CPUs and libm builds (this machine: identical).
DECK_RTOL = 1e-12
#: Slopes of a spring table: its points are exact to a few ulps of K · span.
SLOPE_RTOL = 1e-9

#: Thesis Table 1 ring (as in the FE cross-checks), with a density for the dynamic models.
TABLE1 = dict(radius=0.30, thickness=0.02, width=0.10, E_theta=2e9, G=7.7e8, density=1200.0)
K_R = 1e5  # N/m/rad
#: A bilinear spring: reduced in compression to 10 % of K_r.
BILINEAR = FoundationLaw("test", +1, 0.1)


def tire(kind: str = "linear", *, tread: bool = False, **foundation: float) -> Tire:
    return Tire(
        ring=Ring(**TABLE1, section="exact"),
        foundation=Foundation(k_r=K_R, kind=kind, **foundation),
        tread=Tread(thickness=0.01, modulus=1e7) if tread else None,
    )


LOAD = GaussianLoad(radial=-1000.0, sigma=0.02, edge="outer")
PULSE = Forcing(GaussianLoad(radial=-1000.0, sigma=0.2), HalfSine(duration=0.01))
#: A coarse contact mesh: layers through ring and tread, element angles [rad] in and beyond the fine zone.
CONTACT_MESH = dict(
    n_layers=2, tread_layers=1, fine_angle=np.deg2rad(5.0), fine_zone=np.deg2rad(10.0), coarse_angle=np.deg2rad(10.0)
)

#: Small models of every kind and FE model: name -> a call that runs CalculiX with ``**run``.
CASES: dict[str, Callable[..., Any]] = {
    "static-linear": lambda **run: solve_static_fe(tire(k_theta=5e4), LOAD, n_circ=8, n_layers=2, **run),
    "static-collapsible-u0": lambda **run: solve_static_fe(
        tire("collapsible", k_theta=5e4, pre_deformation=2e-3),
        [LOAD, PointLoad(radial=10.0, theta=0.3)],
        n_circ=8,
        n_layers=2,
        **run,
    ),
    "static-tensionless-u0": lambda **run: solve_static_fe(
        tire("tensionless", pre_deformation=-1e-3), LOAD, n_circ=8, n_layers=2, n_springs=8, element="CPS8", **run
    ),
    "modal-linear": lambda **run: natural_frequencies_fe(tire(k_theta=5e4), n_modes=4, n_circ=8, n_layers=2, **run),
    "dynamic-linear-damped": lambda **run: solve_dynamic_fe(
        tire(c_r=5.0, c_theta=3.0), PULSE, t_end=3e-4, dt=1e-4, n_circ=8, **run
    ),
    "dynamic-collapsible": lambda **run: solve_dynamic_fe(
        tire("collapsible", c_theta=3.0, pre_deformation=1e-3), PULSE, t_end=3e-4, dt=1e-4, n_circ=8, **run
    ),
    "dynamic-tensionless": lambda **run: solve_dynamic_fe(
        tire("tensionless"), PULSE, t_end=3e-4, dt=1e-4, n_circ=8, **run
    ),
    "contact-collapsible": lambda **run: solve_contact_fe(tire("collapsible", tread=True), 0.01, **CONTACT_MESH, **run),
    "contact-linear-radial": lambda **run: solve_contact_fe(
        tire(tread=True, pre_deformation=1e-3), 0.01, contact="radial", tread="isotropic", **CONTACT_MESH, **run
    ),
}


class _Captured(Exception):
    """Raised by the stand-in for CalculiX once it has the deck."""


def deck_of(case: Callable[..., Any], monkeypatch: pytest.MonkeyPatch) -> str:
    """The deck ``case`` hands to CalculiX (the run is stopped there)."""
    decks: list[str] = []

    def capture(deck: str, **_: Any) -> ccx.Run:
        decks.append(deck)
        raise _Captured

    monkeypatch.setattr(ccx, "run_ccx", capture)
    with pytest.raises(_Captured):
        case()
    return decks[0]


def spring_tables(deck: str) -> list[np.ndarray]:
    """The (force, elongation) tables of the deck's ``*SPRING, NONLINEAR`` cards, each (points, 2)."""
    blocks = re.findall(r"^\*SPRING, ELSET=\w+, NONLINEAR\n\n((?:[^*\n][^\n]*\n)+)", deck, re.MULTILINE)
    return [np.array([[float(v) for v in row.split(",")] for row in block.splitlines()]) for block in blocks]


# ------------------------------------------------------------------------------------------- the law
@pytest.mark.parametrize("side", [+1, -1])
@pytest.mark.parametrize("u0", [0.0, 2e-3, -1.3e-3])
def test_spring_table_has_the_two_slopes_of_the_law(side: int, u0: float) -> None:
    law = FoundationLaw("test", side, 0.1)
    k, span = 3e9, 3.0
    (f0, e0), (f1, e1), (f2, e2) = ccx.spring_table(law, k, u0, span)
    assert (e0, e2) == (-span, span)
    assert e1 == pytest.approx(-u0, abs=1e-12)  # the kink at the threshold w + u0 = 0
    assert side * (e1 + u0) < 0  # moved a little towards the reduced side
    below, above = (f1 - f0) / (e1 - e0), (f2 - f1) / (e2 - e1)
    reduced, full = (below, above) if side > 0 else (above, below)
    assert reduced == pytest.approx(law.retained * k, rel=SLOPE_RTOL)
    assert full == pytest.approx(k, rel=SLOPE_RTOL)
    # The table is law.force about the reference state, whose spring force is K u0.
    ends = np.array([e0, e2])
    np.testing.assert_allclose([f0, f2], law.force(k, ends + u0) - k * u0, rtol=1e-14)


def test_a_new_law_reaches_the_deck_with_its_retained_slope(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(laws.LAWS, "collapsible", BILINEAR)
    fnd = tire("collapsible").foundation
    assert fnd.law is BILINEAR and fnd.unilateral
    deck = deck_of(CASES["static-collapsible-u0"], monkeypatch)
    tables = spring_tables(deck)
    assert len(tables) == 2  # the corner and mid-side weight groups
    for table in tables:
        slopes = np.diff(table[:, 0]) / np.diff(table[:, 1])  # below, above the kink
        assert slopes[0] == pytest.approx(BILINEAR.retained * slopes[1], rel=SLOPE_RTOL)
    # The spring stiffnesses are K_r w_s / DISPLACEMENT_SCALE for the weights Δ/3 and 2Δ/3 of 8 elements.
    full = sorted(np.diff(t[:, 0])[1] / np.diff(t[:, 1])[1] for t in tables)
    delta = 2 * np.pi / 8
    np.testing.assert_allclose(full, np.array([1, 2]) * K_R * delta / 3 / ccx.DISPLACEMENT_SCALE, rtol=SLOPE_RTOL)


def test_tension_reduced_laws_are_refused_by_the_contact_model() -> None:
    from ringtire.exceptions import ParameterError

    with pytest.raises(ParameterError, match=r"'tensionless' \(reduced where w \+ u0 > 0\)"):
        solve_contact_fe(tire("tensionless", tread=True), 0.01)
    with pytest.raises(ParameterError, match="unilateral law"):
        natural_frequencies_fe(tire("collapsible"))


# ------------------------------------------------------------------------------------------- decks
def _numbers_agree(a: str, b: str) -> bool:
    """Same cards and the same numbers to :data:`DECK_RTOL` (``a`` and ``b`` are decks)."""
    split = re.compile(r"([-+]?\d+\.\d*(?:e[-+]\d+)?)")
    pa, pb = split.split(a), split.split(b)
    if len(pa) != len(pb) or pa[0::2] != pb[0::2]:
        return False
    x, y = np.array(pa[1::2], dtype=float), np.array(pb[1::2], dtype=float)
    return bool(np.all(np.abs(x - y) <= DECK_RTOL * np.maximum(np.abs(x), np.abs(y))))


@pytest.mark.parametrize("name", CASES)
def test_deck_matches_the_stored_one(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    deck = deck_of(CASES[name], monkeypatch)
    stored = (DECKS / f"{name}.inp").read_text()
    assert deck == stored or _numbers_agree(deck, stored), f"{name}: the deck differs from decks/{name}.inp"


def main() -> None:
    """Write the decks of :data:`CASES` to ``tests/validation/decks/``."""
    DECKS.mkdir(exist_ok=True)
    with pytest.MonkeyPatch.context() as mp:
        for name, case in CASES.items():
            (DECKS / f"{name}.inp").write_text(deck_of(case, mp))
            print(f"decks/{name}.inp")


if __name__ == "__main__":
    main()


def test_bilinear_decks_have_the_two_slopes_and_meet_the_limits(monkeypatch: pytest.MonkeyPatch) -> None:
    """A bilinear foundation's deck has the slopes K_r and K_rc; with K_rc = 0 it is the collapsible deck, with
    K_rc = K_r the linear one (docs/model.md §6.6)."""

    def deck(kind: str, **fnd: float) -> str:
        t = tire(kind, k_theta=5e4, pre_deformation=2e-3, **fnd)
        text = deck_of(lambda: solve_static_fe(t, LOAD, n_circ=8, n_layers=2), monkeypatch)
        return text.split("\n", 2)[2]  # without the *HEADING card and its title (which names the kind)

    k_rc = 0.3 * K_R
    for table in spring_tables(deck("bilinear", k_r_compression=k_rc)):
        slopes = np.diff(table[:, 0]) / np.diff(table[:, 1])  # compressed (below the kink), stretched
        assert slopes[0] == pytest.approx(k_rc / K_R * slopes[1], rel=SLOPE_RTOL)
    assert deck("bilinear", k_r_compression=0.0) == deck("collapsible")
    assert deck("bilinear", k_r_compression=K_R) == deck("linear")
