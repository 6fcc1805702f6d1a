"""ringtire.fit: synthetic data made by the model at known parameters are recovered, exactly without noise
and within the reported 95 % intervals with 1 % noise (a coverage check over seeds); parameters the data
do not determine are reported, with their combination."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ringtire.fit import data_set, fit
from ringtire.fit.model import make_parameter, predict, with_values
from ringtire.fit.solve import AGREE_RTOL, CONVERGED_STEP, latin_hypercube
from ringtire.io.config import read_case

from .conftest import BASE, FIT_EXAMPLES

TRUTH = {"foundation.k_r": 1e5, "ring.E_theta": 2e9}
DEFLECTIONS = np.linspace(0.002, 0.02, 10)
N = np.arange(1, 9)
#: Relative error of a noise-free recovery: least_squares stops at ftol = xtol = 1e-10 on the scaled
#: residuals, the contact solver's rtol is 1e-10; 1e-6 leaves a wide margin over both.
EXACT_RTOL = 1e-6
#: Coverage of the 95 % intervals required over the seeded trials (the issue: 90 of 100).
COVERAGE = 0.90


def model_data(truth, kinds=("stiffness", "frequencies"), n=N, deflections=DEFLECTIONS):
    """The model's own stiffness curve and frequencies at ``truth`` (SI arrays)."""
    case = read_case(BASE)
    params = [make_parameter(case, k, where="truth") for k in truth]
    skeleton = {"stiffness": data_set("stiffness", {"deflection": deflections, "force": deflections}),
                "frequencies": data_set("frequencies", {"n": n, "frequency": n + 1.0})}  # fmt: skip
    got = predict([with_values(case, params, list(truth.values()))], [skeleton[k] for k in kinds])
    return {k: g[0] for k, g in zip(kinds, got, strict=False)}


def items(values, noise=0.0, seed=0, n=N, deflections=DEFLECTIONS):
    rng = np.random.default_rng(seed)
    out = []
    for kind, y in values.items():
        y = y * (1 + noise * rng.standard_normal(y.shape))
        out.append({"kind": kind, "deflection": deflections, "force": y} if kind == "stiffness"
                   else {"kind": kind, "n": n, "frequency": y})  # fmt: skip
    return out


def test_noise_free_data_are_recovered_exactly():
    truth = {**TRUTH, "tread.modulus": 1e7}  # the base case starts at k_r 2e5, E_θ 1e9, E_t 2e7
    result = fit(BASE, list(truth), items(model_data(truth)), starts=1)
    assert result.converged
    for e, value in zip(result.estimates, truth.values(), strict=False):
        assert e.value == pytest.approx(value, rel=EXACT_RTOL)
        # determined, to round-off: the residuals left are the model's round-off (σ ~ 1e-12), not noise, so the
        # interval's width says "exact" but its coverage has no meaning (the truth may lie a few of them away)
        assert e.determined and e.upper - e.lower < EXACT_RTOL * value
    assert all(m.percent_of_range < 1e-6 for m in result.misfits)
    text = json.dumps(result.to_dict(), allow_nan=False)  # never NaN in a result
    assert '"converged": true' in text


#: The combined (contact and modal) data of the coverage test: a stiffness curve of three deflections and
#: three frequencies, the fewest points that determine k_r and E_θ (3 degrees of freedom left per fit): ~13
#: evaluations of ~3 ms a fit, so that the issue's full 100 trials take a few seconds.
COVERAGE_DEFLECTIONS = np.linspace(0.005, 0.02, 3)
COVERAGE_N = np.arange(1, 4)


def _coverage(truth, values, trials, **kw):
    hits = np.zeros(len(truth))
    determined = np.zeros(len(truth))
    case = read_case(BASE)
    for seed in range(trials):
        result = fit(case, list(truth), items(values, noise=0.01, seed=seed), starts=1, **kw)
        determined += [e.determined for e in result.estimates]
        hits += [e.contains(v) for e, v in zip(result.estimates, truth.values(), strict=False)]
    return hits / np.maximum(determined, 1), determined


def test_intervals_cover_the_truth_in_90_of_100_noisy_frequency_fits():
    truth = TRUTH
    coverage, determined = _coverage(truth, model_data(truth, ("frequencies",)), 100)
    assert np.all(determined == 100)
    assert np.all(coverage >= COVERAGE), coverage


def test_intervals_cover_the_truth_in_90_of_100_fits_to_a_stiffness_curve_and_three_frequencies():
    truth, d, n = TRUTH, COVERAGE_DEFLECTIONS, COVERAGE_N
    values = model_data(truth, ("stiffness", "frequencies"), n=n, deflections=d)
    case = read_case(BASE)
    hits = np.zeros(2)
    for seed in range(100):
        result = fit(case, list(truth), items(values, noise=0.01, seed=seed, n=n, deflections=d), starts=1)
        assert all(e.determined for e in result.estimates)
        hits += [e.contains(v) for e, v in zip(result.estimates, truth.values(), strict=False)]
    assert np.all(hits >= 100 * COVERAGE), hits


def test_a_stiffness_curve_alone_does_not_determine_k_r_and_E_theta_frequencies_do():
    values = model_data(TRUTH)
    alone = fit(BASE, list(TRUTH), items({"stiffness": values["stiffness"]}, noise=0.01, seed=3), starts=1)
    assert alone.undetermined == tuple(TRUTH)
    (d,) = alone.uncertainty.undetermined
    assert set(d.keys) == set(TRUTH) and "K_r and E_θ only as" in d.text
    # the combination named is the one the data fix: along the undetermined direction both move together
    assert d.direction[0] * d.direction[1] < 0 and d.singular_value < 0.05
    freqs = {"frequencies": values["frequencies"][:3]}
    both = fit(BASE, list(TRUTH), items({"stiffness": values["stiffness"]}, noise=0.01, seed=3)
               + items(freqs, noise=0.01, seed=3, n=N[:3]), starts=1)  # fmt: skip
    assert both.undetermined == ()
    assert all(e.contains(v) for e, v in zip(both.estimates, TRUTH.values(), strict=False))


def test_a_parameter_the_data_do_not_depend_on_is_structurally_undetermined():
    # the tread is massless and not part of the modes' stiffness: frequencies do not depend on its modulus
    values = model_data({"foundation.k_r": 1e5}, ("frequencies",))
    result = fit(BASE, ["foundation.k_r", "tread.modulus"], items(values), starts=1)
    (d,) = result.uncertainty.undetermined
    assert d.keys == ("tread.modulus",) and d.text == "E_t is not determined by the data"
    assert math.isinf(d.spread) and d.singular_value <= 1e-4
    assert result.estimates[0].determined and result.estimates[0].value == pytest.approx(1e5, rel=EXACT_RTOL)
    assert result.to_dict()["correlation"]["matrix"] == [[1.0, None], [None, None]]


def test_the_starts_of_a_multi_start_agree_on_a_well_posed_fit():
    values = model_data(TRUTH, ("frequencies",))
    result = fit(BASE, list(TRUTH), items(values, noise=0.01, seed=1), starts=3, seed=2)
    assert len(result.starts) == 3 and result.starts_agree
    # the first start runs to its end; the later ones end at the best fit or stop in its confidence region
    first, *later = result.starts
    assert not first.reached_best and first.cost == result.cost
    half = {k: (e.upper - e.lower) / 2 for k, e in zip(TRUTH, result.estimates, strict=False)}
    for s in later:
        assert s.converged and (s.reached_best or s.cost <= result.cost * (1 + AGREE_RTOL))
        for k, end, e in zip(TRUTH, s.end, result.estimates, strict=False):
            assert abs(end - e.value) < half[k]  # within the 95 % interval of the best fit
    # one batched screening (2 per start and the base case) and the local fits: counted, and timed
    assert result.evaluations > 7 and 0 < result.seconds_per_evaluation < 1


@pytest.mark.parametrize(
    ("parameters", "data", "kw", "message"),
    [
        (["foundation.k_r", "foundation.k_r"], None, {}, "a key appears twice"),
        (["foundation.k_r"], None, {"bounds": {"ring.G": (1, 2)}}, "not among the parameters"),
        (["ring.section"], None, {}, "cannot vary"),
        (["foundation.k_r_compression"], None, {}, "not set in the base case"),
        (["foundation.pre_deformation"], None, {}, "give [fit.bounds]"),
        (["foundation.k_r"], [{"kind": "frequencies", "n": [1, 2], "frequency": [50.0, -1.0]}], {}, "must be > 0"),
        (["foundation.k_r"], [{"kind": "frequencies", "n": [1.5, 2], "frequency": [50.0, 60.0]}], {}, "integers"),
        (["foundation.k_r"], [{"kind": "stiffness", "deflection": [0.01], "force": [1.0, 2.0]}], {}, "must be equal"),
        (["foundation.k_r"], [{"kind": "cleat", "time": [0.0, 0.01], "force_x": [0, 1], "force_z": [1, 2]}], {},
         "needs its roll's speed"),
        (["foundation.k_r"], [{"kind": "plate"}], {}, "unknown"),
        (["foundation.k_r"], [{"kind": "frequencies", "n": [1], "frequency": [50.0], "weight": 0.0}], {},
         "weight = 0.0: must be a number > 0"),
        (["foundation.k_r"], [{"kind": "frequencies", "n": [1], "frequency": [50.0], "weight": math.inf}], {},
         "weight = inf: must be a number > 0"),
        (["foundation.k_r"], [{"kind": "frequencies", "n": [1], "frequency": [50.0], "weight": True}], {},
         "weight = True: must be a number > 0"),
        (["foundation.k_r"], None, {"starts": 0}, "starts = 0"),
    ],
)  # fmt: skip
def test_bad_python_input_is_one_parameter_error_naming_it(parameters, data, kw, message):
    from ringtire.exceptions import ParameterError

    data = data or [{"kind": "frequencies", "n": [1, 2, 3], "frequency": [50.0, 70.0, 120.0]}]
    with pytest.raises(ParameterError, match=None) as err:
        fit(BASE, parameters, data, **kw)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_latin_hypercube_has_one_point_in_each_slice_of_every_coordinate():
    u = latin_hypercube(7, 3, np.random.default_rng(4))
    assert u.shape == (7, 3) and np.all((u >= 0) & (u < 1))
    for j in range(3):
        assert sorted(np.floor(7 * u[:, j]).astype(int)) == list(range(7))


def test_a_fit_ends_where_plain_trust_region_least_squares_does():
    # the secant phase and the Gauss-Newton stopping rule against scipy's trf on finite differences alone,
    # run to its tolerances: the same point to the rule's 5 % of a standard error (first order: 2x)
    from scipy.optimize import least_squares

    from ringtire.fit.problem import Problem

    case = read_case(BASE)
    data = items(model_data(TRUTH, ("frequencies",)), noise=0.01, seed=5)
    result = fit(case, list(TRUTH), data, starts=1)
    assert result.message.startswith("the Gauss–Newton step")  # ended by the rule, not by scipy's tolerances
    params = [e.parameter for e in result.estimates]
    problem = Problem(case=case, parameters=params, data=result.data)
    lo, hi = np.array([p.x_bounds for p in params]).T
    ref = least_squares(problem.residual, np.zeros(2), jac=problem.jacobian, bounds=(lo, hi), method="trf",
                        ftol=1e-12, xtol=1e-12, gtol=1e-12)  # fmt: skip
    for e, x in zip(result.estimates, ref.x, strict=True):
        assert abs(e.parameter.to_x(e.value) - x) <= 2 * CONVERGED_STEP * e.standard_error / e.value


def test_the_four_parameter_example_fit_takes_about_a_third_of_the_evaluations_it_did():
    # examples/fit/plate_modes.toml (10-point stiffness curve, 6 frequencies, 3 starts): 252 evaluations
    # before the secant phase, the stopping rules and the reached-best starts; 70 now (70-110 over seeds)
    from ringtire.fit.spec import read_fit

    result = read_fit(FIT_EXAMPLES / "plate_modes.toml").run()
    assert result.converged and result.starts_agree and result.evaluations <= 120
    assert any(s.reached_best for s in result.starts)
    known = {"foundation.k_r": 1e5, "foundation.k_theta": 3e4, "ring.E_theta": 2e9, "tread.modulus": 1e7}
    assert all(e.contains(known[e.parameter.key]) for e in result.estimates)  # make_data.py's truth
