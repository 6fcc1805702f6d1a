"""``ringtire fit`` end to end, the fit file and its CSV files, and its bad input (one line, exit 2)."""

from __future__ import annotations

import json
import shutil

import pytest

from ringtire.cli import main
from ringtire.fit.spec import read_fit
from ringtire.io.config import read_case

from .conftest import FIT_EXAMPLES

#: The NPT example's fit (make_data.py): k_r 1.5e5 N/m/rad, E_θ 3 GPa with 1 % noise.
NPT_TRUTH = {"foundation.k_r": 1.5e5, "ring.E_theta": 3e9}


@pytest.fixture
def folder(tmp_path):
    for f in FIT_EXAMPLES.iterdir():
        if f.suffix in (".toml", ".csv"):
            shutil.copy(f, tmp_path / f.name)
    return tmp_path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_cli_fits_the_npt_example_and_writes_json_plot_and_fitted_case(folder, capsys):
    out_json, plot, fitted = folder / "fit.json", folder / "fit.png", folder / "fitted.toml"
    code, out, err = run(capsys, "fit", folder / "npt.toml", "--json", out_json, "--plot", plot, "--write-case", fitted)
    assert code == 0, err
    doc = json.loads(out_json.read_text(), parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
    assert doc["converged"] and doc["starts_agree"] and doc["evaluations"] > 0
    for p in doc["parameters"]:
        assert p["determined"] and p["lower_95"] <= NPT_TRUTH[p["key"]] <= p["upper_95"]
        assert p["scale"] == "log"
    assert [d["kind"] for d in doc["data"]] == ["stiffness", "frequencies"]
    assert all(d["percent_of_range"] < 3 for d in doc["data"])  # 1 % noise
    assert doc["correlation"]["matrix"][0][0] == 1.0
    assert plot.stat().st_size > 10_000
    case = read_case(fitted)
    values = {p["key"]: p["value"] for p in doc["parameters"]}
    assert case.tire.foundation.k_r == values["foundation.k_r"]
    assert case.tire.ring.E_theta == values["ring.E_theta"]
    assert case.tire.tread.modulus == 2e7  # the rest is the base case's
    assert "foundation.k_r = 15" in out and f"wrote {fitted}" in out


def test_csv_units_in_the_header_are_converted(folder):
    spec = read_fit(folder / "known_tire.toml")
    plate, modes, footprint = spec.data
    raw = (folder / "plate.csv").read_text().splitlines()
    assert raw[1] == "deflection (mm),force (kN)"
    first = [float(v) for v in raw[2].split(",")]
    assert plate.x["deflection"][0] == pytest.approx(first[0] * 1e-3)
    assert plate.y[0] == pytest.approx(first[1] * 1e3)
    assert modes.x["n"].tolist() == [1, 2, 3, 4, 5, 6] and footprint.weight == 0.5
    assert "load" in footprint.x and footprint.y.max() < 0.1  # mm → m
    assert spec.bounds == {"foundation.k_r": (1e4, 1e7)}


def test_a_fit_that_does_not_converge_exits_1_and_still_writes_its_result(folder, capsys):
    text = (folder / "npt.toml").read_text().replace("[fit]\n", "[fit]\nmax_evaluations = 2\nstarts = 1\n")
    (folder / "npt.toml").write_text(text)
    code, out, err = run(capsys, "fit", folder / "npt.toml", "--json", folder / "x.json")
    assert code == 1
    assert err.count("\n") == 1 and "cost" in err and "gradient norm" in err
    assert json.loads((folder / "x.json").read_text())["converged"] is False


BAD = [
    ("parameters = [\"foundation.k_r\", \"ring.E_theta\"]", 'parameters = ["foundation.kind"]',
     "foundation.kind", "cannot vary"),
    ("parameters = [\"foundation.k_r\", \"ring.E_theta\"]", 'parameters = ["foundation.k_rr"]', "k_rr", "no such key"),
    ("[fit]\n", '[fit]\nbounds = { "foundation.k_r" = ["1e6", "1e7"] }\n', "foundation.k_r", "excludes the base"),
    ("[fit]\n", '[fit]\nbounds = { "foundation.k_r" = ["1e6", "1e5"] }\n', "foundation.k_r", "lower must be < upper"),
    ('kind = "frequencies"', 'kind = "cleat"', "cleat", "needs speed"),
    ('kind = "frequencies"', 'kind = "modes"', "modes", "must be one of"),
    ('kind = "frequencies"', 'kind = "frequencies"\nweight = -1', "weight = -1", "must be a number > 0"),
    ('kind = "frequencies"', 'kind = "frequencies"\nweight = nan', "weight = nan", "must be a number > 0"),
]  # fmt: skip


@pytest.mark.parametrize(("old", "new", "names", "rule"), BAD)
def test_bad_fit_files_are_one_line_and_exit_2(folder, capsys, old, new, names, rule):
    path = folder / "npt.toml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    code, out, err = run(capsys, "fit", path)
    assert code == 2 and err.count("\n") == 1 and names in err and rule in err, err


def test_bad_data_files_are_one_line_and_exit_2(folder, capsys):
    csv = folder / "npt_modes.csv"
    good = csv.read_text()
    cases = [
        (good.replace("3,", "3,abc", 1), "line 4", "not a number"),
        (good.replace("frequency (Hz)", "freq (Hz)"), "npt_modes.csv", "frequency"),
        (good.replace("frequency (Hz)", "frequency (kg)"), "column", "frequency"),
        ("n,frequency (Hz)\n2,81.7\n", "data points", "at least 3"),
    ]
    for text, names, rule in cases:
        csv.write_text(text)
        plate = folder / "npt_plate.csv"
        if "at least" in rule:  # too few points in all: one frequency and one plate point for 2 parameters
            plate.write_text("deflection (mm),force (N)\n2.0,400\n")
        code, out, err = run(capsys, "fit", folder / "npt.toml")
        assert code == 2 and err.count("\n") == 1 and names in err and rule in err, err


def test_a_contact_kind_on_a_case_without_tread_is_refused(folder, capsys):
    base = (folder / "tire.toml").read_text()
    base = base.split("[tread]")[0] + "[contact]" + base.split("[contact]")[1]
    (folder / "tire.toml").write_text(base)
    code, out, err = run(capsys, "fit", folder / "npt.toml")
    assert code == 2 and err.count("\n") == 1 and "stiffness" in err and "[tread]" in err, err


@pytest.mark.slow
def test_cli_identifies_stiffness_and_damping_from_a_cleat_test_within_a_minute(folder, capsys):
    import time

    start = time.perf_counter()
    code, out, err = run(capsys, "fit", folder / "cleat.toml", "--json", folder / "cleat.json")
    seconds = time.perf_counter() - start
    assert code == 0, err
    doc = json.loads((folder / "cleat.json").read_text())
    truth = {"foundation.k_r": 1e5, "foundation.c_r": 36.0}  # make_data.py (the base starts at 1.3e5, 20)
    for p in doc["parameters"]:
        assert p["determined"] and p["lower_95"] <= truth[p["key"]] <= p["upper_95"]
    (d,) = doc["data"]
    assert d["kind"] == "cleat" and d["points"] == 120 and d["percent_of_range"] < 1.5  # 1 % noise
    assert seconds < 60  # the bound for a cleat-history fit
