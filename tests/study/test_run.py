"""Running studies: every output equals a direct single solve of the same design, failed designs are NaN with
their message, the results file describes itself, and an interrupted run resumed equals an uninterrupted one."""

from __future__ import annotations

import math

import numpy as np
import pytest

xr = pytest.importorskip("xarray")

from ringtire.cli import main  # noqa: E402
from ringtire.contact import solve_contact  # noqa: E402
from ringtire.exceptions import ParameterError  # noqa: E402
from ringtire.solvers.modal import critical_speed, natural_frequencies  # noqa: E402
from ringtire.solvers.static import solve_static  # noqa: E402
from ringtire.study import read_study, run  # noqa: E402
from ringtire.study.outputs import scaled_loads  # noqa: E402
from ringtire.study.sampling import design, design_values  # noqa: E402

from .studies import CONTACT_BASE, write_study  # noqa: E402

#: Agreement of a study's output with the direct solve of the same design: the same floating-point
#: operations, up to the order of the stacked LAPACK calls (measured: 0 or a few ulp).
SAME = 1e-12
#: The load outputs of a contact study come from the root δ of F_z(δ) = load, found to 1e-13 R_t; the direct
#: solve at that δ carries the load to this fraction.
LOAD_MATCH = 1e-9

STATIC_STUDY = """\
[sample]
method = "lhs"
points = 200
seed = 7
[vary]
"foundation.k_r" = { from = "5e4", to = "5e5", scale = "log" }
"ring.thickness" = { from = "15 mm", to = "30 mm" }
"foundation.kind" = ["linear", "collapsible"]
[outputs]
keys = ["vertical_stiffness", "collapsed_arc", "hub_deflection", "frequencies", "mass"]
load = "1.5 kN"
modes = 5
"""


@pytest.fixture(scope="module")
def static_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("static")
    study = read_study(write_study(folder, STATIC_STUDY))
    ds = run(study, out=folder / "r.nc", workers=1, batch_size=64)
    return study, ds, folder


def test_200_designs_equal_direct_single_solves(static_run):
    study, ds, _ = static_run
    assert ds.sizes["design"] == 200 and ds.attrs["failed"] == 0
    values = design_values(study)
    for i in np.random.default_rng(0).choice(200, size=12, replace=False):
        case = study.parse(design(values, i))  # read as a case file, not by the study's replacing
        res = solve_static(case.tire, scaled_loads(case.loads, study.load_scale), **case.solver.kwargs())
        assert res.load_resultant[1] == pytest.approx(1500.0, rel=1e-12)
        delta = -res.displacement([0.0])[0][0]
        row = ds.isel(design=i)
        assert float(row.hub_deflection) == pytest.approx(delta, rel=SAME)
        assert float(row.vertical_stiffness) == pytest.approx(1500.0 / delta, rel=SAME)
        arcs = sum(b - a for a, b in res.collapsed_arcs)
        assert float(row.collapsed_arc) == pytest.approx(arcs, rel=SAME, abs=1e-15)
        modes = natural_frequencies(case.tire, 5)
        np.testing.assert_allclose(row.frequencies.values, modes.frequency_hz.min(axis=1), rtol=SAME, atol=0)
        ring = case.tire.ring
        assert float(row.mass) == pytest.approx(ring.density * ring.width * ring.thickness * 2 * math.pi * ring.radius)


def test_results_file_is_self_describing(static_run):
    study, ds, folder = static_run
    back = xr.load_dataset(folder / "r.nc")
    assert back.identical(ds)
    assert not (folder / "r.nc.parts").exists()
    assert back.attrs["study"] == study.text and back.attrs["base_case"] == study.base_text
    for name in [*study.outputs, "foundation.k_r", "ring.thickness"]:
        assert back[name].attrs["units"] and back[name].attrs["long_name"]
    assert back.frequencies.dims == ("design", "n")
    assert set(back["foundation.kind"].values) == {"linear", "collapsible"}
    # the linear foundation never collapses; the collapsible one does under 1.5 kN
    kind = back["foundation.kind"].values
    assert np.all(back.collapsed_arc.values[kind == "linear"] == 0)
    assert np.all(back.collapsed_arc.values[kind == "collapsible"] > 0)


def test_grid_dimensions_and_a_failed_design(tmp_path, capsys):
    # K_r = 0 with a linear foundation leaves the ring free: that design fails and is kept as NaN
    path = write_study(
        tmp_path,
        '[vary]\n"foundation.k_r" = [0.0, 1e5]\n"ring.thickness" = { from = "15 mm", to = "30 mm", points = 3 }\n'
        '"foundation.kind" = ["linear"]\n[outputs]\nkeys = ["hub_deflection", "mass"]\nload = "1 kN"\n',
    )
    assert main(["study", str(path), "--out", str(tmp_path / "g.nc"), "--workers", "1"]) == 0
    text = capsys.readouterr().out
    ds = xr.load_dataset(tmp_path / "g.nc")
    assert ds.hub_deflection.dims == ("foundation.k_r", "ring.thickness", "foundation.kind")
    assert ds.attrs["failed"] == 3 and "3 failed" in text
    failed = ds.sel({"foundation.k_r": 0.0})
    assert np.isnan(failed.hub_deflection.values).all() and np.isnan(failed.mass.values).all()
    assert all(str(s).startswith("error: ") for s in failed.status.values.ravel())
    assert np.isfinite(ds.sel({"foundation.k_r": 1e5}).hub_deflection.values).all()
    # an existing results file is never overwritten without --force
    assert main(["study", str(path), "--out", str(tmp_path / "g.nc"), "--workers", "1"]) == 2
    assert "--force" in capsys.readouterr().err
    zarr = tmp_path / "g.zarr"
    assert (
        main(["study", str(path), "--out", str(tmp_path / "g.nc"), "--workers", "1", "--force", "--zarr", str(zarr)])
        == 0
    )
    stored = xr.open_zarr(zarr, consolidated=False).load()
    assert stored.identical(xr.load_dataset(tmp_path / "g.nc"))


def test_contact_outputs_equal_a_direct_contact_solve(tmp_path):
    path = write_study(
        tmp_path,
        '[vary]\n"foundation.k_r" = [6e4, 2e5]\n"foundation.kind" = ["linear", "collapsible"]\n'
        '[outputs]\nkeys = ["vertical_stiffness", "contact_length", "peak_pressure", "collapsed_arc", '
        '"hub_deflection", "critical_speed"]\nload = "3 kN"\n',
        base=CONTACT_BASE,
    )
    study = read_study(path)
    ds = run(study, workers=1)
    values = design_values(study)
    for i in (0, 3):
        case = study.parse(design(values, i))
        row = ds.isel({"foundation.k_r": i // 2, "foundation.kind": i % 2})
        delta = float(row.hub_deflection)
        res = solve_contact(case.tire, case.road, deflection=delta, **case.contact_options().solver_kwargs())
        assert res.force[1] == pytest.approx(3000.0, rel=LOAD_MATCH)
        assert float(row.vertical_stiffness) == pytest.approx(3000.0 / delta, rel=SAME)
        assert float(row.contact_length) == pytest.approx(res.contact_length, rel=SAME)
        assert float(row.peak_pressure) == pytest.approx(res.peak_pressure, rel=SAME)
        assert float(row.collapsed_arc) == pytest.approx(sum(b - a for a, b in res.collapsed_arcs), abs=1e-15)
        speed = critical_speed(case.tire, hoop_tension=case.hoop_tension, radius=case.rolling_radius()).speed
        assert float(row.critical_speed) == speed


def test_interrupted_run_resumed_equals_uninterrupted(tmp_path):
    path = write_study(tmp_path, STATIC_STUDY.replace("points = 200", "points = 60"))
    study = read_study(path)
    whole = run(study, workers=1, batch_size=16)

    class Stop(KeyboardInterrupt):
        pass

    def stop_after_two(k, batch):
        if len(list((tmp_path / "r.nc.parts").glob("batch_*.npz"))) == 2:
            raise Stop

    with pytest.raises(Stop):
        run(study, out=tmp_path / "r.nc", workers=1, batch_size=16, on_batch=stop_after_two)
    assert not (tmp_path / "r.nc").exists() and len(list((tmp_path / "r.nc.parts").glob("batch_*"))) == 2
    # a new run without --resume or --force refuses to discard them; a different study refuses to resume
    with pytest.raises(ParameterError, match="--resume to finish it"):
        run(study, out=tmp_path / "r.nc", workers=1, batch_size=16)
    other = read_study(write_study(tmp_path, STATIC_STUDY.replace("points = 200", "points = 61"), name="o.toml"))
    with pytest.raises(ParameterError, match="made by a different study: the study file differs"):
        run(other, out=tmp_path / "r.nc", workers=1, batch_size=16, resume=True)
    with pytest.raises(ParameterError, match="batch size 16 vs 8"):
        run(study, out=tmp_path / "r.nc", workers=1, batch_size=8, resume=True)
    with pytest.raises(ParameterError, match="designs by lhs vs sensitivity-morris"):
        run(study, out=tmp_path / "r.nc", workers=1, batch_size=16, resume=True, sensitivity="morris")
    computed = []
    resumed = run(study, out=tmp_path / "r.nc", workers=1, batch_size=16, resume=True,
                  on_batch=lambda k, b: computed.append(k))  # fmt: skip
    assert sorted(computed) == [2, 3]  # only the missing batches
    for name in ("wall_time_s",):
        whole.attrs.pop(name), resumed.attrs.pop(name)
    assert resumed.identical(whole)


#: The batch whose worker process is killed in :func:`test_a_killed_worker_resumed_equals_uninterrupted`.
KILLED_BATCH = 2


def _dying_evaluate(study, designs, index):
    """evaluate_batch, except that the worker process running batch KILLED_BATCH (of 16) dies at once."""
    import os

    from ringtire.study.evaluate import evaluate_batch

    if index[0] == 16 * KILLED_BATCH:
        os._exit(9)
    return evaluate_batch(study, designs, index)


@pytest.mark.skipif(__import__("multiprocessing").get_start_method() != "fork", reason="needs forked workers")
def test_a_killed_worker_resumed_equals_uninterrupted(tmp_path, monkeypatch, capsys):
    from ringtire.study import runner

    path = write_study(tmp_path, STATIC_STUDY.replace("points = 200", "points = 64"))
    study = read_study(path)
    whole = run(study, workers=1, batch_size=16)
    monkeypatch.setattr(runner, "evaluate_batch", _dying_evaluate)  # the forked workers inherit it
    with pytest.raises(runner.WorkerLost, match="--resume"):
        run(study, out=tmp_path / "r.nc", workers=2, batch_size=16)
    monkeypatch.undo()
    kept = sorted(int(p.stem[6:]) for p in (tmp_path / "r.nc.parts").glob("batch_*.npz"))
    assert KILLED_BATCH not in kept
    code = main(
        ["study", str(path), "--out", str(tmp_path / "r.nc"), "--workers", "2", "--batch-size", "16", "--resume"]
    )
    assert code == 0
    resumed = xr.load_dataset(tmp_path / "r.nc")
    whole.attrs.pop("wall_time_s"), resumed.attrs.pop("wall_time_s")
    assert resumed.identical(whole)


def test_a_small_study_is_cut_for_every_core_the_same_way_on_any_workers(static_run):
    """The default batch size depends on the study's size only: a 200-design study makes MIN_BATCHES batches (it
    was one, run by one worker), and its Dataset is that of any other cut up to the stacked solves' round-off
    (SAME; for one cut, every way of running it gives the same Dataset bit for bit: test_cluster, the resume tests)."""
    from ringtire.study import runner

    study, ds, _ = static_run
    size = runner.default_batch_size(study.size)
    assert len(runner.batches_of(study.size, size)) == runner.MIN_BATCHES
    assert runner.default_batch_size(10_000) == runner.BATCH_SIZE
    assert runner.default_batch_size(3) == runner.MIN_BATCH
    default = run(study, workers=1)
    assert default.attrs["fingerprint"] == ds.attrs["fingerprint"]
    xr.testing.assert_allclose(default, ds, rtol=SAME, atol=0)
    assert (default["status"] == ds["status"]).all()
