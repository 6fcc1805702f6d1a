"""Study files: what they accept and, one line each, what they refuse (before any design is solved)."""

from __future__ import annotations

import numpy as np
import pytest

from ringtire.cli import main
from ringtire.exceptions import ParameterError
from ringtire.study import read_study
from ringtire.study.sampling import design_values

from .studies import STATIC_BASE, write_study

GOOD_OUTPUTS = '[outputs]\nkeys = ["hub_deflection", "frequencies", "mass"]\nload = "2 kN"\n'


def test_issue_keys_are_read_with_units(tmp_path):
    s = read_study(
        write_study(
            tmp_path,
            '[sample]\nmethod = "grid"\npoints = 4096\n[vary]\n'
            '"foundation.k_r" = { from = "5e4", to = "5e5", scale = "log", points = 4 }\n'
            '"ring.thickness" = { from = "15 mm", to = "30 mm", points = 3 }\n'
            '"foundation.kind" = ["linear", "collapsible"]\n' + GOOD_OUTPUTS,
        )
    )
    assert s.shape == (4, 3, 2) and s.size == 24
    k_r, h = s.axes[0].grid_values(), s.axes[1].grid_values()
    np.testing.assert_allclose(k_r, [5e4, 5e4 * 10 ** (1 / 3), 5e4 * 10 ** (2 / 3), 5e5], rtol=1e-14)
    np.testing.assert_allclose(h, [0.015, 0.0225, 0.03], rtol=1e-14)
    # The Gaussian's 1000 N scaled to the 2 kN load: its resultant in N = 32 harmonics is 999.8 N (the series
    # of a σ = 0.02 rad Gaussian truncated at n = 32 loses 2e-4 of it), which the factor makes up.
    assert s.load == 2000.0
    assert s.load_scale == pytest.approx(2.0, rel=3e-4) and s.load_scale > 2.0
    values = design_values(s)
    # C order: the last axis fastest
    assert list(values["foundation.kind"][:2]) == ["linear", "collapsible"]
    assert values["ring.thickness"][2] == h[1] and values["foundation.k_r"][6] == k_r[1]


@pytest.mark.parametrize("method", ["lhs", "sobol", "random"])
def test_sampled_designs_lie_in_their_ranges_and_repeat_with_the_seed(tmp_path, method):
    body = (
        f'[sample]\nmethod = "{method}"\npoints = 64\nseed = 3\n[vary]\n'
        '"foundation.k_r" = { from = "5e4", to = "5e5", scale = "log" }\n'
        '"ring.thickness" = { from = "15 mm", to = "30 mm" }\n"foundation.kind" = ["linear", "collapsible"]\n'
    )
    s = read_study(write_study(tmp_path, body + GOOD_OUTPUTS))
    a, b = design_values(s), design_values(read_study(tmp_path / "study.toml"))
    assert s.shape == (64,)
    for k in a:
        assert np.array_equal(a[k], b[k])
    assert a["foundation.k_r"].min() >= 5e4 and a["foundation.k_r"].max() <= 5e5
    assert a["ring.thickness"].min() >= 0.015 and a["ring.thickness"].max() <= 0.03
    assert set(a["foundation.kind"]) == {"linear", "collapsible"}
    if method == "lhs":  # one point in each of the 64 strata of every axis
        u = (a["ring.thickness"] - 0.015) / 0.015
        assert sorted(np.floor(u * 64).astype(int)) == list(range(64))
    other = write_study(tmp_path, body.replace("seed = 3", "seed = 4") + GOOD_OUTPUTS, name="other.toml")
    assert not np.array_equal(design_values(read_study(other))["ring.thickness"], a["ring.thickness"])


BAD = [
    ('[vary]\n"ring.thicknes" = [0.02]\n', "unknown key 'thicknes' of [ring]"),
    ('[vary]\n"rim.thickness" = [0.02]\n', "unknown section 'rim'"),
    ('[vary]\n"ring.thickness" = { from = "15 kg", to = "30 mm", points = 3 }\n', "expected a length (m)"),
    ('[vary]\n"ring.thickness" = { from = "30 mm", to = "15 mm", points = 3 }\n', "from must be <= to"),
    ('[vary]\n"ring.thickness" = { from = "15 mm", to = "30 mm", points = 0 }\n', "points = 0: must be >= 1"),
    ('[vary]\n"ring.thickness" = []\n', "zero points"),
    (
        '[vary]\n"ring.thickness" = { from = "15 mm", to = "30 mm" }\n',
        "points is missing: give the grid points of this axis",
    ),
    (
        '[sample]\nmethod = "lhs"\npoints = 0\n[vary]\n"ring.thickness" = { from = "1 mm", to = "3 mm" }\n',
        "must be >= 1",
    ),
    (
        '[vary]\n"ring.thickness" = { from = "-1 mm", to = "3 mm", points = 2 }\n',
        "Ring.thickness = -0.001 m: must be > 0",
    ),
    ('[vary]\n"foundation.kind" = ["linear", "springy"]\n', "must be one of"),
    ('[vary]\n"foundation.kind" = { from = 1, to = 2, points = 2 }\n', "give a list, not a range"),
    ('[vary]\n"ring.thickness" = [0.02]\n[vary2]\n', "unknown key 'vary2'"),
    ('[sample]\nmethod = "halton"\n[vary]\n"ring.thickness" = [0.02]\n', 'method = "halton": must be one of'),
]


@pytest.mark.parametrize(("body", "message"), BAD)
def test_bad_study_is_one_line_exit_2(tmp_path, capsys, body, message):
    path = write_study(tmp_path, body + GOOD_OUTPUTS)
    with pytest.raises(ParameterError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        read_study(path)
    assert main(["study", str(path), "--out", str(tmp_path / "r.nc")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0]
    assert not (tmp_path / "r.nc").exists()


BAD_OUTPUTS = [
    ('[outputs]\nkeys = ["stiffness"]\n', 'unknown output "stiffness"'),
    ('[outputs]\nkeys = ["mass"]\n[targets]\nhub_deflection = "20 mm"\n', "does not compute"),
    ('[outputs]\nkeys = ["mass"]\n[targets]\nmass = "2 m"\n', "expected a quantity (kg)"),
    ('[outputs]\nkeys = ["hub_deflection"]\n', "load is missing"),
    ('[outputs]\nkeys = ["contact_length"]\nload = "1 kN"\n', "needs a road contact"),
    ('[outputs]\nkeys = ["mass"]\n[targets]\nmass = { min = "3 kg", max = "2 kg" }\n', "min = 3 kg > max = 2 kg"),
]


@pytest.mark.parametrize(("outputs", "message"), BAD_OUTPUTS)
def test_bad_outputs_and_targets(tmp_path, capsys, outputs, message):
    path = write_study(tmp_path, '[vary]\n"ring.thickness" = [0.02]\n' + outputs)
    assert main(["study", str(path), "--out", str(tmp_path / "r.nc")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_density_outputs_need_a_density(tmp_path):
    base = "\n".join(line for line in STATIC_BASE.splitlines() if "density" not in line)
    path = write_study(tmp_path, '[vary]\n"ring.thickness" = [0.02]\n[outputs]\nkeys = ["mass"]\n', base=base)
    with pytest.raises(ParameterError, match=r"mass needs \[ring\] density"):
        read_study(path)


def test_a_design_replaced_into_the_base_case_equals_the_case_read_from_its_tables(tmp_path):
    path = write_study(
        tmp_path,
        '[vary]\n"ring.thickness" = [0.02, 0.025]\n"foundation.kind" = ["linear", "tensionless"]\n'
        '"solver.harmonics" = [16, 24]\n' + GOOD_OUTPUTS,
    )
    s = read_study(path)
    assert s.replaceable
    values = design_values(s)
    for i in range(s.size):
        v = {k: a[i] for k, a in values.items()}
        fast, read = s.case(v), s.parse(v)
        assert fast.tire == read.tire and fast.solver == read.solver and fast.loads == read.loads
        assert isinstance(fast.solver.harmonics, int)
    # a value the model refuses names the design, on one line, as when it is read
    with pytest.raises(
        ParameterError, match=r"base.toml \(ring.thickness = -0.01\): Ring.thickness = -0.01 m: must be > 0"
    ):
        s.case({"ring.thickness": -0.01})


def test_files_that_are_no_study(tmp_path, capsys):
    (tmp_path / "s.toml").write_text('base = "nowhere.toml"\n[vary]\n"ring.thickness" = [0.02]\n', encoding="utf-8")
    for argv in (["/dev/zero"], [str(tmp_path / "s.toml")], [str(tmp_path / "missing.toml")]):
        assert main(["study", *argv, "--out", str(tmp_path / "r.nc")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ")
