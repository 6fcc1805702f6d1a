"""Cross-model check: k_r and E_θ fitted to CalculiX data (a stiffness curve to 15 mm and the radial
frequencies n = 2..5) predict held-out CalculiX data (the force at 20 mm, the frequencies n = 6..8)."""

from __future__ import annotations

import functools
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from ringtire.fit import data_set, fit
from ringtire.fit.model import predict
from ringtire.io.case_reading import parse_case
from ringtire.params import Foundation, Ring, Tire, Tread
from ringtire.validation.calculix_contact import solve_contact_fe
from ringtire.validation.calculix_modal import natural_frequencies_fe

pytestmark = [pytest.mark.fe, pytest.mark.slow]

#: The issue's acceptance: held-out FE data predicted within 2 %.
HELD_OUT_TOLERANCE = 0.02
#: The FE tire: the thesis's Table 1 ring with density, K_r 1e5 N/m/rad, the 10 mm, 10 MPa tread.
RING = dict(radius=0.30, thickness=0.02, width=0.10, E_theta=2e9, G=7.7e8, density=1100.0)
FIT_DEFLECTIONS, HELD_DEFLECTION = (5e-3, 10e-3, 15e-3), 20e-3
FIT_N, HELD_N = np.arange(2, 6), np.arange(6, 9)


def fe_tire() -> Tire:
    return Tire(
        ring=Ring(**RING, section="exact"), foundation=Foundation(k_r=1e5), tread=Tread(thickness=0.01, modulus=1e7)
    )


@functools.cache
def fe_data() -> tuple[np.ndarray, np.ndarray]:
    """FE force at each deflection (fit ones, then the held-out one) and the FE radial frequencies n = 0..8."""
    tire = fe_tire()
    with ThreadPoolExecutor(max_workers=2) as pool:  # CalculiX runs single-threaded: one per core
        contacts = list(pool.map(lambda d: solve_contact_fe(tire, d), (*FIT_DEFLECTIONS, HELD_DEFLECTION)))
        modes = natural_frequencies_fe(tire)
    return np.array([c.force[1] for c in contacts]), modes.lowest("radial", int(HELD_N.max()))


def base_case():
    """The ring model started away from the FE tire: K_r 2e5 N/m/rad, E_θ 1 GPa (the FE has 1e5, 2 GPa)."""
    data = {"ring": {**RING, "E_theta": 1e9, "section": "exact"}, "foundation": {"k_r": 2e5},
            "tread": {"thickness": 0.01, "modulus": 1e7},
            "contact": {"deflection": 0.01, "harmonics": 128, "grid_points": 2048}}  # fmt: skip
    return parse_case(data, source="fe-fit")


def test_parameters_fitted_to_fe_data_predict_held_out_fe_data_within_2_percent():
    force, freq = fe_data()
    fitted = fit(base_case(), ["foundation.k_r", "ring.E_theta"], [
        {"kind": "stiffness", "deflection": np.array(FIT_DEFLECTIONS), "force": force[:3]},
        {"kind": "frequencies", "n": FIT_N, "frequency": freq[FIT_N], "kinds": ["radial"] * len(FIT_N)},
    ], starts=1)  # fmt: skip
    assert fitted.converged and fitted.undetermined == ()
    held = [data_set("stiffness", {"deflection": [HELD_DEFLECTION], "force": force[3:]}),
            data_set("frequencies", {"n": HELD_N, "frequency": freq[HELD_N]}, kinds=["radial"] * len(HELD_N))]  # fmt: skip
    f20, f_high = (p[0] for p in predict([fitted.case], held))
    assert f20[0] == pytest.approx(force[3], rel=HELD_OUT_TOLERANCE)
    assert f_high == pytest.approx(freq[HELD_N], rel=HELD_OUT_TOLERANCE)
    # the fitted values are the FE tire's to the accuracy of the ring model against the continuum
    assert fitted.values["foundation.k_r"] == pytest.approx(1e5, rel=0.05)
    assert fitted.values["ring.E_theta"] == pytest.approx(2e9, rel=0.05)
