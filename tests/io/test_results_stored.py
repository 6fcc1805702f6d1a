"""Result files written by earlier versions still load, and hold what a fresh solve computes.

``tests/data/results`` holds one small saved result of each kind (static on a linear, a collapsible and a
pre-deformed tensionless foundation; dynamic linear, unilateral and rolling over a cleat; contact on a cleat),
written by ``make_results.py`` there. Each is loaded and compared with a fresh solve of the same problem.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from ringtire.contact import ContactResult
from ringtire.io.config import load_to_dict
from ringtire.io.results import load_result, save_result
from ringtire.solvers.results import DynamicResult, StaticResult

DATA = Path(__file__).parent.parent / "data" / "results"
#: A fresh solve repeats the stored one up to round-off (other BLAS, compiled or interpreted kernels):
#: relative to the largest value of each array.
FRESH_RTOL = 1e-9


def _generator():
    spec = importlib.util.spec_from_file_location("make_results", DATA / "make_results.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


CASES = _generator().cases()


def assert_close(stored, fresh, name):
    stored, fresh = np.asarray(stored), np.asarray(fresh)
    assert stored.dtype == fresh.dtype and stored.shape == fresh.shape, name
    if stored.dtype == bool or stored.dtype.kind in "iu":
        assert np.array_equal(stored, fresh), name
        return
    finite = np.isfinite(fresh)
    assert np.array_equal(np.isfinite(stored), finite), name
    scale = float(np.max(np.abs(fresh[finite]), initial=0.0)) or 1.0
    np.testing.assert_allclose(stored[finite], fresh[finite], rtol=0, atol=FRESH_RTOL * scale, err_msg=name)


def assert_static(stored: StaticResult, fresh: StaticResult) -> None:
    for name in ("coeffs", "load_coeffs", "theta", "collapsed", "u_r", "u_theta", "beta"):
        assert_close(getattr(stored, name), getattr(fresh, name), name)
    assert_close(stored.spring_force(), fresh.spring_force(), "spring_force")
    assert_close(stored.hub_force, fresh.hub_force, "hub_force")
    assert stored.tire == fresh.tire
    assert (stored.method, stored.iterations, stored.converged) == (fresh.method, fresh.iterations, fresh.converged)
    assert len(stored.residual_history) == len(fresh.residual_history)
    assert len(stored.collapsed_arcs) == len(fresh.collapsed_arcs)
    assert_close(np.ravel(stored.collapsed_arcs), np.ravel(fresh.collapsed_arcs), "collapsed_arcs")
    assert [load_to_dict(x, fresh.theta) for x in stored.loads] == [load_to_dict(x, fresh.theta) for x in fresh.loads]


def assert_dynamic(stored: DynamicResult, fresh: DynamicResult) -> None:
    for name in ("t", "theta", "output_angles", "displacements", "hub_force_stiffness", "hub_force_damping",
                 "iterations", "snapshot_times", "snapshot_coeffs", "collapsed", "road_force", "contact_theta",
                 "contact_pressure"):  # fmt: skip
        a, b = getattr(stored, name), getattr(fresh, name)
        assert (a is None) == (b is None), name
        if a is not None:
            assert_close(a, b, name)
    assert (stored.energy is None) == (fresh.energy is None)
    for k in fresh.energy or {}:
        assert_close(stored.energy[k], fresh.energy[k], f"energy {k}")
    assert len(stored.final_state) == len(fresh.final_state) == 3
    for i, (a, b) in enumerate(zip(stored.final_state, fresh.final_state, strict=True)):
        assert_close(a, b, f"final_state[{i}]")
    assert (stored.tire, stored.dt, stored.method, stored.harmonics, stored.converged) == (
        fresh.tire, fresh.dt, fresh.method, fresh.harmonics, fresh.converged
    )  # fmt: skip
    assert len(stored.forcings) == len([f for f in fresh.forcings if f.loads])


def assert_contact(stored: ContactResult, fresh: ContactResult) -> None:
    assert_static(stored.static, fresh.static)
    for name in ("pressure_force", "gap", "road_distance"):
        assert_close(getattr(stored, name), getattr(fresh, name), name)
    assert stored.road == fresh.road and stored.deflection == fresh.deflection
    assert (stored.method, stored.iterations) == (fresh.method, fresh.iterations)
    assert_close(stored.force, fresh.force, "force")
    assert_close(stored.contact_edges, fresh.contact_edges, "contact_edges")


def assert_keeps(old, new, where: str) -> None:
    """``new`` has every entry of ``old`` with the same value; tables (dicts) may have more keys, unused (null)."""
    if isinstance(old, dict) and isinstance(new, dict):
        for key in old:
            assert key in new, f"{where}.{key}"
            assert_keeps(old[key], new[key], f"{where}.{key}")
        for key in set(new) - set(old):
            assert new[key] is None, f"{where}.{key}: a new entry must be unused (null) in an old result"
    else:
        assert new == old, where


CHECKS = {StaticResult: assert_static, DynamicResult: assert_dynamic, ContactResult: assert_contact}


@pytest.fixture(scope="module", params=sorted(CASES))
def pair(request):
    """(name, stored result, fresh solve)."""
    return request.param, load_result(DATA / request.param), CASES[request.param]()


def test_every_stored_file_is_there():
    assert {p.stem for p in DATA.glob("*.json") if p.stem != "document_units"} == set(CASES)
    assert {p.stem for p in DATA.glob("*.npz")} == set(CASES)


def test_stored_result_matches_a_fresh_solve(pair):
    name, stored, fresh = pair
    assert type(stored) is type(fresh), name
    CHECKS[type(fresh)](stored, fresh)


def test_stored_result_saves_again_exactly(pair, tmp_path):
    name, stored, _ = pair
    save_result(stored, tmp_path / name)
    again = load_result(tmp_path / name)
    CHECKS[type(stored)](again, stored)
    old = json.loads((DATA / f"{name}.json").read_text(encoding="utf-8"))
    new = json.loads((tmp_path / f"{name}.json").read_text(encoding="utf-8"))
    # The sidecar keeps every entry it had, with the same values (what it says about itself aside; a
    # sampled load comes back as the table of its samples, no longer sampled). A table may gain keys
    # (a parameter added since, such as Foundation.k_r_compression, written as null when unused).
    for key in set(old) - {"ringtire_version", "arrays", "loads_sampled", "excitation_sampled"}:
        assert_keeps(old[key], new[key], key)
    with np.load(DATA / f"{name}.npz", allow_pickle=False) as a, np.load(tmp_path / f"{name}.npz") as b:
        assert set(a.files) == set(b.files)
        for k in a.files:
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]), k
