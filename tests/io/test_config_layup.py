"""Laminated rings in case files and on the command line: ``[materials.NAME]``, ``[[ring.plies]]``,
``ringtire section`` (docs/model.md §20), and the bad input the issue names, one line each, exit 2."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import ringtire as rt
from ringtire.cli import main
from ringtire.io.config import case_to_dict, parse_case, read_case
from ringtire.io.results import load_result, save_result
from ringtire.model.ring import section_constants
from ringtire.params import Material, Ply, Ring

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "cases" / "layup_cross_ply.toml"

#: The issue's layup keys exactly as written there.
ISSUE_TOML = """
[materials.cord]
E1 = 20.4e9
E2 = 30.2e6
E3 = 30.2e6
nu12 = 0.39
nu13 = 0.39
nu23 = 0.52
G12 = 10.2e6
G13 = 10.2e6
G23 = 9.92e6
density = 1150.0
[materials.rubber]
E = 4.8e6
nu = 0.45
[ring]
radius = 0.3348
width = 0.168
[[ring.plies]]
material = "cord"
thickness = 0.003348
angle = 0.0
[[ring.plies]]
material = "cord"
thickness = 0.003348
angle = 90.0
[foundation]
k_r = 1e5
k_theta = 2.5e4
[[loads]]
type = "gaussian"
radial = -1000.0
sigma = 0.02
"""


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


def _write(text: str) -> Path:
    path = Path("case.toml")
    path.write_text(text, encoding="utf-8")
    return path


def test_issue_keys_build_the_layup_ring():
    case = read_case(_write(ISSUE_TOML))
    ring = case.tire.ring
    cord = Material(name="cord", E1=20.4e9, E2=30.2e6, E3=30.2e6, nu12=0.39, nu13=0.39, nu23=0.52,
                    G12=10.2e6, G13=10.2e6, G23=9.92e6, density=1150.0)  # fmt: skip
    plies = [Ply(material=cord, thickness=0.003348, angle=a) for a in (0.0, 90.0)]
    assert ring == Ring.from_plies(radius=0.3348, width=0.168, plies=plies)
    assert ring.thickness == pytest.approx(2 * 0.003348, rel=1e-15)
    assert ring.density == 1150.0 and ring.section == "exact"
    assert section_constants(ring).D_mb < 0  # the stiff 0° ply inside


def test_case_round_trips_through_tables_and_result_files(tmp_path):
    case = read_case(_write(ISSUE_TOML))
    tables = case_to_dict(case)
    assert tables["ring"]["plies"][1] == {"material": "cord", "thickness": 0.003348, "angle": 90.0}
    assert "E_theta" not in tables["ring"] and set(tables["materials"]) == {"cord"}
    assert parse_case(tables).tire == case.tire
    result = rt.solve_static(case.tire, case.loads, harmonics=40)
    save_result(result, tmp_path / "run")
    assert load_result(tmp_path / "run").tire == case.tire


def _replace(old: str, new: str) -> str:
    assert old in ISSUE_TOML
    return ISSUE_TOML.replace(old, new, 1)


BAD = {
    "unknown material": (_replace('material = "cord"\nthickness = 0.003348\nangle = 90.0',
                                  'material = "kevlar"\nthickness = 0.003348\nangle = 90.0'),
                         r'\[\[ring.plies\]\] #2 material = "kevlar": no \[materials.NAME\] of that name'),
    "zero thickness": (_replace("thickness = 0.003348\nangle = 0.0", "thickness = 0.0\nangle = 0.0"),
                       r"\[\[ring.plies\]\] #1: Ply.thickness = 0.0 m: must be > 0"),
    "negative thickness": (_replace("thickness = 0.003348\nangle = 90.0", "thickness = -1e-3\nangle = 90.0"),
                           r"\[\[ring.plies\]\] #2: Ply.thickness = -0.001 m: must be > 0"),
    "angle not a number": (_replace("angle = 90.0", 'angle = "steep"'), r"\[\[ring.plies\]\] #2 angle = \"steep\""),
    "angle nan": (_replace("angle = 90.0", "angle = nan"), r"#2 angle = nan: must be finite, an angle \(deg\)"),
    "poisson orthotropic": (_replace("nu23 = 0.52", "nu23 = 1.2"),
                            r"\[materials.cord\]: Material 'cord': nu12 = 0.39, nu13 = 0.39, nu23 = 1.2: the stiffness "
                            r"is not positive definite: 1 - nu12 nu21 - nu13 nu31 - nu23 nu32 - 2 nu12 nu23 nu31 = "),
    "poisson isotropic": (_replace("nu = 0.45", "nu = 0.5"),
                          r"Material 'rubber': nu = 0.5: the stiffness is not positive definite: must be -1 < nu < 0.5"),
    "plies and E_theta": (_replace("width = 0.168", "width = 0.168\nE_theta = 2e9"),
                          r"\[ring\]: plies and E_theta both given: with \[\[ring.plies\]\], thickness, E_theta, G, "
                          r"density come from the layup"),
    "plies and thickness, G": (_replace("width = 0.168", "width = 0.168\nthickness = 0.01\nG = 1e7"),
                               r"\[ring\]: plies and thickness, G both given"),
    "materials without plies": ("[materials.x]\nE = 1e6\nnu = 0.3\n[ring]\nradius = 0.3\nthickness = 0.01\n"
                                "width = 0.1\nE_theta = 1e9\nG = 1e7\n[foundation]\nk_r = 1e5\n",
                                r"\[materials\] is given but \[ring\] has no \[\[ring.plies\]\]"),
    "mixed material": (_replace("E = 4.8e6", "E = 4.8e6\nE1 = 1e9"),
                       r"Material 'rubber': E, nu and E1 both given"),
    "incomplete orthotropic": (_replace("G23 = 9.92e6\n", ""), r"Material 'cord': missing G23"),
    "unknown ply key": (_replace("angle = 0.0", "angle = 0.0\northo = 1"), r"#1: unknown key 'ortho'"),
    "bad reduction": (_replace("width = 0.168", 'width = 0.168\nply_reduction = "plane"'),
                      r"Ring.ply_reduction = 'plane': must be one of 'plane-stress', 'plane-strain'"),
}  # fmt: skip


@pytest.mark.parametrize("name", BAD)
def test_bad_layup_is_one_line_exit_2(name, capsys):
    text, pattern = BAD[name]
    path = _write(text)
    with pytest.raises(rt.ParameterError, match=pattern):
        read_case(path)
    assert main(["section", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: case.toml: "), err


def test_python_api_refuses_plies_with_their_derived_keys():
    cord = Material(name="c", E=1e9, nu=0.3)
    plies = [Ply(material=cord, thickness=0.01)]
    with pytest.raises(rt.ParameterError, match=r"Ring: plies and E_theta both given"):
        Ring.from_plies(radius=0.3, width=0.1, plies=plies, E_theta=1e9)
    ring = Ring.from_plies(radius=0.3, width=0.1, plies=plies)
    same = {f: getattr(ring, f) for f in ("radius", "width", "thickness", "E_theta", "G", "plies", "shear_factor",
                                          "section")}  # fmt: skip
    with pytest.raises(rt.ParameterError, match=r"Ring.thickness = 0.02 m and plies both given"):
        Ring(**{**same, "thickness": 0.02})
    assert Ring(**same) == ring
    assert dataclasses.replace(ring, radius=0.4).laminate is ring.laminate  # a variant shares the layup
    with pytest.raises(rt.ParameterError, match=r"Ply.material must be a Material, got str"):
        Ply(material="cord", thickness=0.01)


def test_section_command_prints_and_writes_the_section(capsys):
    assert main(["section", str(EXAMPLE), "--json", "section.json"]) == 0
    out = capsys.readouterr().out
    assert "EA" in out and "neutral radius" in out and "equivalent homogeneous ring" in out
    doc = json.loads(Path("section.json").read_text(encoding="utf-8"))
    c = section_constants(read_case(EXAMPLE).tire.ring)
    assert doc["EA"] == c.D_m and doc["coupling"] == c.D_mb and doc["kGA"] == c.D_s
    assert doc["EI"] == pytest.approx(c.D_b - c.D_mb**2 / c.D_m, rel=1e-14)
    for key in ("EA", "EI", "coupling", "kGA", "mass_per_length", "neutral_radius", "E_theta", "G", "h"):
        assert doc["units"][key] and doc["descriptions"][key]
    assert doc["units"]["EI"] == "N m^2" and doc["units"]["mass_per_length"] == "kg/m"
    # the homogeneous ring with the equivalent (E_theta, G, h) has the same EA, EI, kGA
    eq = Ring(radius=doc["radius"], width=doc["tire"]["ring"]["width"], thickness=doc["h"], E_theta=doc["E_theta"],
              G=doc["G"], shear_factor=doc["shear_factor"])  # fmt: skip
    ce = section_constants(eq)
    assert (ce.D_m, ce.D_b, ce.D_s) == pytest.approx((doc["EA"], doc["EI"], doc["kGA"]), rel=1e-12)


def test_layup_case_runs_through_static_and_modes_from_the_command_line(capsys):
    assert main(["static", str(EXAMPLE), "--json", "static.json"]) == 0
    doc = json.loads(Path("static.json").read_text(encoding="utf-8"))
    assert doc["tire"]["ring"]["plies"][2]["material"] == "rubber"
    assert doc["hub_force"]["z"] == pytest.approx(1000.0, rel=1e-9)
    assert main(["modes", str(EXAMPLE), "--json", "modes.json", "--harmonics", "4"]) == 0
    modes = json.loads(Path("modes.json").read_text(encoding="utf-8"))["modes"]
    assert len(modes) == 15 and all(m["frequency_hz"] > 0 for m in modes)


def test_layup_runs_through_contact_and_dynamics():
    """The other solvers take a layup ring as it is: a cleat contact and a short collapsible pulse."""
    import tomllib

    from ringtire.contact import solve_contact

    cases = ROOT / "examples" / "cases"
    layup = tomllib.loads(EXAMPLE.read_text(encoding="utf-8"))
    for name in ("contact_cleat.toml", "pulse_collapsible.toml"):
        data = tomllib.loads((cases / name).read_text(encoding="utf-8"))
        ring = {k: v for k, v in data["ring"].items() if k not in ("thickness", "E_theta", "G", "density", "E_r")}
        data["ring"] = {**ring, "radius": 0.3348, "width": 0.168, "plies": layup["ring"]["plies"]}
        data["materials"] = layup["materials"]
        case = parse_case(data, source=name)
        if case.road is not None:
            result = solve_contact(case.tire, case.road, **case.contact_kwargs())
            assert result.force[1] > 0
        else:
            result = rt.solve_dynamic(case.tire, case.excitation, **case.dynamic_kwargs())
            assert np.all(np.isfinite(result.u_r_bottom)) and result.u_r_bottom.min() < 0


def test_section_needs_only_the_ring(capsys):
    """The issue's snippet alone (materials and ring, no [foundation]) is enough for ``ringtire section``."""
    text = ISSUE_TOML[: ISSUE_TOML.index("[foundation]")]
    assert main(["section", str(_write(text)), "--json", "s.json"]) == 0
    doc = json.loads(Path("s.json").read_text(encoding="utf-8"))
    assert doc["EA"] == section_constants(read_case(_write(ISSUE_TOML)).tire.ring).D_m
    _write(text)
    assert main(["static", "case.toml"]) == 2  # the other commands still need [foundation]
    assert "missing section [foundation]" in capsys.readouterr().err
