"""Sensitivities through the study's own sampling, Dataset and analysis against the Ishigami function's known
indices; target search against a dense grid; the plots of a study."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("xarray")
pytest.importorskip("SALib")

from ringtire.cli import main  # noqa: E402
from ringtire.study import design_values, read_study, run  # noqa: E402
from ringtire.study.dataset import build_dataset  # noqa: E402
from ringtire.study.evaluate import Batch  # noqa: E402
from ringtire.study.outputs import batch_frequencies, ring_mass  # noqa: E402
from ringtire.study.search import FEASIBLE, pareto_front, search  # noqa: E402
from ringtire.study.sensitivity import analyze, sensitivity_study  # noqa: E402

from .studies import write_study  # noqa: E402

#: Ishigami (a = 7, b = 0.1) first-order and total indices (Ishigami & Homma 1990; Saltelli et al. 2008).
ISHIGAMI_S1 = (0.3139, 0.4424, 0.0)
ISHIGAMI_ST = (0.5576, 0.4424, 0.2437)

THREE_AXES = """\
[sample]
method = "sobol"
points = 2048
seed = 2
[vary]
"ring.thickness" = { from = "15 mm", to = "30 mm" }
"ring.width" = { from = "50 mm", to = "150 mm" }
"foundation.k_r" = { from = 5e4, to = 5e5 }
[outputs]
keys = ["mass"]
"""


def test_sobol_indices_of_ishigami_within_their_intervals(tmp_path):
    # The study's Saltelli designs, mapped through its axes; each axis back to [-π, π] gives the Ishigami
    # inputs. Its values go through a Batch, the Dataset and the analysis as a computed output would.
    study = sensitivity_study(read_study(write_study(tmp_path, THREE_AXES)), "sobol")
    assert study.size == 2048 * (3 + 2)
    values = design_values(study)
    x = [-np.pi + 2 * np.pi * (values[a.key] - a.low) / (a.high - a.low) for a in study.axes]
    y = np.sin(x[0]) + 7 * np.sin(x[1]) ** 2 + 0.1 * x[2] ** 4 * np.sin(x[0])
    ds = build_dataset(study, values, [Batch(np.arange(study.size), {"mass": y}, ("ok",) * study.size)])
    got = analyze(study, ds).sel(output="mass")
    for k in range(3):
        assert abs(float(got.S1[k]) - ISHIGAMI_S1[k]) <= float(got.S1_conf[k])
        assert abs(float(got.ST[k]) - ISHIGAMI_ST[k]) <= float(got.ST_conf[k])
    assert float(got.S1_conf.max()) < 0.06  # the stated sample size reaches intervals of about ±0.05


def test_morris_screening_runs_the_study(tmp_path, capsys):
    body = THREE_AXES.replace("points = 2048", "points = 8").replace(
        'keys = ["mass"]', 'keys = ["mass", "frequencies"]\nmodes = 2'
    )
    path = write_study(tmp_path, body)
    code = main(["study", str(path), "--out", str(tmp_path / "m.nc"), "--workers", "1", "--sensitivity", "morris",
                 "--plot-sensitivity", str(tmp_path / "m.png")])  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0 and (tmp_path / "m.png").stat().st_size > 0
    assert "mass / foundation.k_r: mu* = 0 ±" in out  # the mass does not depend on the foundation
    assert "32 designs" in out  # 8 trajectories of 3 + 1 points


def test_target_search_finds_the_dense_grid_optimum(tmp_path):
    # The lightest ring with f(n = 2) = 80 Hz over h ∈ [10, 30] mm, b ∈ [50, 150] mm: f falls with b and is
    # lowest at thin rings here, so the optimum is on h = 10 mm at the width where f = 80 Hz.
    body = """\
[sample]
method = "lhs"
points = 48
[vary]
"ring.thickness" = { from = "10 mm", to = "30 mm" }
"ring.width" = { from = "50 mm", to = "150 mm" }
[outputs]
keys = ["frequencies", "mass"]
modes = 2
[targets]
frequencies = { n = 2, equal = "80 Hz" }
mass = "min"
"""
    study = read_study(write_study(tmp_path, body))
    best = search(study, run(study, workers=1), starts=1).best[0]
    assert best.feasible and abs(best.misses["frequencies[n=2]"]) < FEASIBLE
    # the dense grid: 41 × 401 designs
    base = study.case({}).tire
    h, b = np.meshgrid(np.linspace(0.01, 0.03, 41), np.linspace(0.05, 0.15, 401), indexing="ij")
    tires = [dataclasses.replace(base, ring=dataclasses.replace(base.ring, thickness=x, width=y))
             for x, y in zip(h.ravel(), b.ravel(), strict=True)]  # fmt: skip
    f = batch_frequencies(tires, 2)[:, 2].reshape(h.shape)
    mass = np.array([ring_mass(t) for t in tires]).reshape(h.shape)
    near = np.abs(f / 80 - 1) < 2e-3  # on the grid's resolution of the constraint
    i, j = np.unravel_index(np.argmin(np.where(near, mass, np.inf)), h.shape)
    assert i == 0 and best.values["ring.thickness"] == pytest.approx(0.01, abs=1e-9)
    # the width where f = 80 Hz on h = 10 mm, interpolated on the dense grid (spacing 0.25 mm)
    width = np.interp(80.0, f[0, ::-1], b[0, ::-1])
    assert best.values["ring.width"] == pytest.approx(width, rel=1e-4)
    assert best.outputs["mass"] <= mass[i, j] * (1 + 3e-3)


def test_study_plots(tmp_path):
    pytest.importorskip("matplotlib")
    path = write_study(
        tmp_path,
        '[vary]\n"ring.thickness" = { from = "15 mm", to = "30 mm", points = 4 }\n'
        '"foundation.k_r" = { from = "5e4", to = "5e5", scale = "log", points = 3 }\n'
        '[outputs]\nkeys = ["frequencies", "mass"]\nmodes = 3\n',
    )
    assert (
        main(["study", str(path), "--out", str(tmp_path / "g.nc"), "--workers", "1", "--plot", str(tmp_path / "g.png")])
        == 0
    )
    assert (tmp_path / "g.png").read_bytes()[:4] == b"\x89PNG"
    line = write_study(tmp_path, '[vary]\n"foundation.kind" = ["linear", "collapsible"]\n"ring.thickness" = [0.02, 0.03]\n'
                       '[outputs]\nkeys = ["mass"]\n', name="l.toml")  # fmt: skip
    assert (
        main(["study", str(line), "--out", str(tmp_path / "l.nc"), "--workers", "1", "--plot", str(tmp_path / "l.png")])
        == 0
    )
    pareto = write_study(
        tmp_path,
        '[sample]\nmethod = "random"\npoints = 40\n[vary]\n"ring.thickness" = { from = "10 mm", to = "30 mm" }\n'
        '"ring.width" = { from = "50 mm", to = "150 mm" }\n[outputs]\nkeys = ["frequencies", "mass"]\nmodes = 3\n'
        '[targets]\nfrequencies = { n = 3, goal = "max" }\nmass = "min"\n',
        name="p.toml",
    )
    code = main(["study", str(pareto), "--out", str(tmp_path / "p.nc"), "--workers", "1",
                 "--plot", str(tmp_path / "s.png"), "--plot-pareto", str(tmp_path / "f.png")])  # fmt: skip
    assert code == 0 and (tmp_path / "s.png").exists() and (tmp_path / "f.png").exists()


def test_pareto_front_is_the_non_dominated_set():
    f = np.array([[1.0, 5.0], [2.0, 3.0], [3.0, 4.0], [4.0, 1.0], [2.5, 2.9], [5.0, 0.5], [1.5, 5.5]])
    assert list(pareto_front(f)) == [0, 1, 4, 3, 5]
