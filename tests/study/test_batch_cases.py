"""A batch's cases are built once per batch of what the designs share (ringtire.io.case_keys.KeyedCases,
Study.case_maker): each equals the case that with_keys and Study.case build for the design alone, and a
design they refuse is refused with the same message; the probe designs that warm a worker take every list
value and both ends of every range."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from ringtire.exceptions import ModelValidityWarning, ParameterError
from ringtire.io.case_keys import KeyedCases, with_keys
from ringtire.io.case_reading import default_contact_case
from ringtire.study import design_values, read_study
from ringtire.study.sampling import PROBES, probe_designs

from .studies import write_study

KEYS = ("foundation.k_r", "ring.thickness", "contact.harmonics", "foundation.kind")
ROWS = [
    (1.5e5, 0.025, 48, "linear"),
    (2.0e5, 0.02, 32, "collapsible"),
    (-1.0, 0.025, 48, "linear"),  # K_r < 0
    (1.5e5, 0.10, 48, "linear"),  # h/R > 0.25: the thin-section warning
    (1.5e5, -0.01, 48, "nonsense"),  # the foundation's kind is checked first: the order of with_keys
]


def _outcome(build):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ModelValidityWarning)
        try:
            got = build()
        except ParameterError as err:
            return "error", str(err), []
    return got, None, [str(w.message) for w in caught]


def test_keyed_cases_equal_with_keys_design_by_design_errors_and_warnings_alike():
    case = default_contact_case()
    build = KeyedCases(case, KEYS)
    for row in ROWS:
        fast, fast_error, fast_warned = _outcome(lambda row=row: build(row))
        read, read_error, read_warned = _outcome(lambda row=row: with_keys(case, dict(zip(KEYS, row, strict=True))))
        assert fast_error == read_error and fast_warned == read_warned
        if read_error is None:
            assert fast == read and fast.tire.foundation.law == read.tire.foundation.law
            assert type(fast.contact.harmonics) is int and fast.road == case.road
            assert fast.tire.ring is not case.tire.ring  # a new part: its own cached properties
    assert build(ROWS[0]).tire.foundation.unilateral is False and build(ROWS[1]).tire.foundation.unilateral is True
    with pytest.raises(TypeError):  # a section the case does not have: with_keys's own error
        KeyedCases(case, ["rotation.speed"])([1.0])


SWEEP = """\
[sample]
method = "sobol"
points = 16
[vary]
"foundation.k_r" = { from = "5e4", to = "5e5", scale = "log" }
"ring.thickness" = { from = "15 mm", to = "90 mm" }
"solver.harmonics" = { from = 16, to = 40 }
"foundation.kind" = ["linear", "collapsible", "tensionless"]
[outputs]
keys = ["hub_deflection", "mass"]
load = "1 kN"
"""


def test_case_maker_is_study_case_of_each_design(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)  # the range's thick end
        study = read_study(write_study(tmp_path, SWEEP))
    values = design_values(study)
    values["ring.thickness"][3] = -0.01  # a design the model refuses
    make = study.case_maker(values)
    for i in range(study.size):
        one = {k: v[i] for k, v in values.items()}
        fast, fast_error, fast_warned = _outcome(lambda i=i: make(i))
        read, read_error, read_warned = _outcome(lambda one=one: study.case(one))
        assert fast_error == read_error and fast_warned == read_warned
        if read_error is None:
            assert fast.tire == read.tire and fast.solver == read.solver and fast.loads == read.loads
    assert "ring.thickness = -0.01" in _outcome(lambda: make(3))[1]


def test_probe_designs_take_every_list_value_and_both_range_ends(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        study = read_study(write_study(tmp_path, SWEEP))
    probes = probe_designs(study)
    assert set(probes["foundation.kind"]) == {"linear", "collapsible", "tensionless"}
    assert probes["foundation.kind"].dtype == object and len(probes["ring.thickness"]) == 3 <= PROBES
    np.testing.assert_allclose(sorted(set(probes["ring.thickness"])), [0.015, 0.09])
    assert sorted(set(probes["solver.harmonics"])) == [16, 40]
