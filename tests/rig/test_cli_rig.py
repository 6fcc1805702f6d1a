"""``ringtire rig`` and ``ringtire export tir``: outputs, the .tir against the reduction, bad input (exit 2)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ringtire.cli import main
from ringtire.io.tir import read_tir

CASES = Path(__file__).parents[2] / "examples" / "cases"
BASE = Path(__file__).parents[1] / "data" / "tir" / "base_mf62.tir"
CAR = CASES / "car_205_55R16.toml"


@pytest.mark.parametrize("test", ["vertical", "footprint", "modal"])
def test_rig_writes_its_document_and_plot(tmp_path, capsys, test):
    pytest.importorskip("matplotlib")
    js, png = tmp_path / "r.json", tmp_path / "r.png"
    args = ["rig", test, str(CAR), "--json", str(js), "--plot", str(png), "--harmonics", "32", "--points", "6"]
    assert main(args) == 0
    doc = json.loads(js.read_text())
    assert png.stat().st_size > 0 and doc["test"] == test and doc["units"]["frequency_hz"] == "Hz"
    if test == "vertical":
        assert len(doc["force_z"]) == 6 and doc["force_z"][-1] == pytest.approx(8000.0, rel=1e-9)
        assert doc["speed"]["speed"][0] == 0.0 and doc["units"]["q_v2"] == "-"  # the case rotates: the speed terms
    elif test == "footprint":
        assert doc["contact_length"] == sorted(doc["contact_length"])
    else:
        assert doc["belt_translation"]["frequency_hz"] == pytest.approx(72.93, rel=1e-3)
    assert "rig " + test in capsys.readouterr().out


def test_export_tir_round_trip_against_the_reduction(tmp_path, capsys):
    """The written keys reproduce the rigid ring: C_z and Q_FZ2 give back c1 through MF's
    q_Fz1 = √((C_z R0/F_z0)² − 4 q_Fz2); BELT_MASS (2π FREQ_LONG)² is the belt stiffness."""
    tir_path, js = tmp_path / "car.tir", tmp_path / "red.json"
    assert main(["export", "tir", str(CAR), "--out", str(tir_path), "--json", str(js), "--harmonics", "32"]) == 0
    text = capsys.readouterr().out
    assert "not computed" in text and "LONGITUDINAL_STIFFNESS" in text
    tir, red = read_tir(tir_path), json.loads(js.read_text())
    r0, fz0 = tir.get("DIMENSION", "UNLOADED_RADIUS"), tir.get("VERTICAL", "FNOMIN")
    cz, q2 = tir.get("VERTICAL", "VERTICAL_STIFFNESS"), tir.get("VERTICAL", "Q_FZ2")
    q1 = math.sqrt((cz * r0 / fz0) ** 2 - 4 * q2)
    assert q1 * fz0 / r0 == pytest.approx(red["vertical_c1"], rel=1e-10)
    omega = 2 * math.pi * tir.get("STRUCTURAL", "FREQ_LONG")
    assert tir.get("INERTIA", "BELT_MASS") * omega**2 == pytest.approx(red["belt_stiffness"], rel=1e-12)
    assert "ringtire" in tir_path.read_text().split("[MODEL]")[1].split("[")[0]
    assert all(key not in tir.values.get("STRUCTURAL", {}) for key in ("LONGITUDINAL_STIFFNESS", "Q_BVX"))
    # The speed terms are for the LONGVL written beside them (the published files' 16.7 m/s without a base).
    assert tir.get("MODEL", "LONGVL") == 16.7 and tir.get("VERTICAL", "Q_RE0") == 1.0
    assert (tir.get("VERTICAL", "Q_V1"), tir.get("VERTICAL", "Q_V2")) == (red["q_v1"], red["q_v2"])
    assert tir_path.read_text().count("[MODEL]") == 1  # LONGVL under the one [MODEL] header


def test_export_onto_a_base_keeps_its_other_lines(tmp_path, capsys):
    tir_path = tmp_path / "car.tir"
    assert main(["export", "tir", str(CAR), "--out", str(tir_path), "--base", str(BASE), "--harmonics", "32"]) == 0
    printed = [line.split("]")[1].split("=")[0].strip() for line in capsys.readouterr().out.splitlines()
               if line.startswith("  [") and " = " in line]  # fmt: skip
    old, new = BASE.read_bytes().splitlines(keepends=True), tir_path.read_bytes().splitlines(keepends=True)
    changed = [line for line in new if line not in old]
    assert sorted(line.split(b"=")[0].strip().decode() for line in changed) == sorted(printed)
    base, out = read_tir(BASE), read_tir(tir_path)
    assert out.get("LONGITUDINAL_COEFFICIENTS", "PKX1") == base.get("LONGITUDINAL_COEFFICIENTS", "PKX1")
    assert out.get("STRUCTURAL", "LONGITUDINAL_STIFFNESS") == base.get("STRUCTURAL", "LONGITUDINAL_STIFFNESS")
    assert out.get("STRUCTURAL", "FREQ_LONG") != base.get("STRUCTURAL", "FREQ_LONG")
    assert out.get("MODEL", "LONGVL") == base.get("MODEL", "LONGVL")  # the base's reference speed is used, kept
    assert "Q_V2" in printed and "LONGVL" not in printed


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["rig", "modal", str(CASES / "contact_flat_linear.toml")], "density is missing"),
        (["rig", "vertical", str(CASES / "modes.toml"), "--load", "1000"], "[tread]"),
        (["rig", "vertical", str(CAR), "--max-load", "1e6", "--harmonics", "16"], "cannot carry it"),
        (["rig", "vertical", str(CASES / "roll_cleat.toml")], "give --load"),
        (["export", "tir", str(CAR), "--out", "x.tir", "--base", "BAD"], "line 2"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "BAD").write_text("[VERTICAL]\nFNOMIN 4000\n")
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and message in err[0]
    assert not (tmp_path / "x.tir").exists()


def test_rig_cleat_runs_both_models(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    js, png = tmp_path / "c.json", tmp_path / "c.png"
    args = ["rig", "cleat", str(CAR), "--speeds", "30", "--harmonics", "32", "--points", "6", "--json", str(js),
            "--plot", str(png)]  # fmt: skip
    assert main(args) == 0 and png.stat().st_size > 0
    run = json.loads(js.read_text())["runs"][0]
    assert run["speed_km_h"] == pytest.approx(30.0) and len(run["rigid"]["force_z"]) == len(run["force_z"])
    assert run["peaks"]["force_z_max"] > 4000.0 and "measured effective road" in capsys.readouterr().out
    assert len(run["rigid_measured_road"]["force_z"]) == len(run["force_z"])


def test_rig_tydex_file_reads_back(tmp_path):
    from ringtire.io.tydex import read_tydex

    tdx, js = tmp_path / "v.tdx", tmp_path / "v.json"
    args = ["rig", "vertical", str(CAR), "--harmonics", "32", "--points", "4", "--tydex", str(tdx), "--json", str(js)]
    assert main(args) == 0
    constants, channels = read_tydex(tdx)
    doc = json.loads(js.read_text())
    assert channels["FZ"].tolist() == doc["force_z"] and channels["DEFLECT"].tolist() == doc["deflection"]
    np.testing.assert_allclose(channels["RL"], constants["UNLOADED"] - channels["DEFLECT"], rtol=1e-15)
    assert main(["rig", "modal", str(CAR), "--tydex", str(tdx)]) == 2
