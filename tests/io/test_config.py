"""Case files: TOML → Case, units, and every error path (ringtire.io.config, ringtire.io.units)."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import pytest

import ringtire as rt
from ringtire.io.config import (
    SCHEMA,
    Case,
    StaticOptions,
    case_to_dict,
    default_case,
    default_case_text,
    field_specs,
    parse_case,
    read_case,
)

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "examples" / "cases"

#: Unit conversions through pint are exact up to a few ulps (e.g. 300 × 0.001).
UNIT_RTOL = 1e-14

#: The example case file of the issue, verbatim.
ISSUE_TOML = """\
[ring]
radius = 0.30        # m, centroid radius
thickness = 0.02     # m
width = 0.10         # m
E_theta = 2.0e9      # Pa
G = 7.7e8            # Pa
[foundation]
k_r = 1.0e5          # N/m per rad
k_theta = 0.0
kind = "collapsible"
[[loads]]
type = "gaussian"    # gaussian | point | distributed
radial = -1000.0     # N, negative = towards the centre
tangential = 0.0
theta = 0.0          # rad, 0 = bottom (road side), counter-clockwise positive
sigma = 0.02         # rad
[solver]
harmonics = 50
method = "active-set"
"""


def base() -> dict:
    """A minimal valid case as a dict (fresh copy for each test to modify)."""
    return {
        "ring": {"radius": 0.3, "thickness": 0.02, "width": 0.1, "E_theta": 2e9, "G": 7.7e8},
        "foundation": {"k_r": 1e5, "kind": "collapsible"},
        "loads": [{"type": "gaussian", "radial": -1000.0}],
    }


def write(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, text: str) -> str:
    """Write ``case.toml`` in tmp_path and chdir there, so that messages read ``case.toml: ...``."""
    (tmp_path / "case.toml").write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return "case.toml"


# ------------------------------------------------------------------------------------ the issue case
def test_issue_example_parses_to_si(tmp_path, monkeypatch):
    case = read_case(write(tmp_path, monkeypatch, ISSUE_TOML))
    assert isinstance(case, Case)
    assert case.source == "case.toml"
    assert case.tire == rt.Tire(
        ring=rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8),
        foundation=rt.Foundation(k_r=1.0e5, k_theta=0.0, kind="collapsible"),
    )
    assert case.loads == (rt.GaussianLoad(radial=-1000.0, tangential=0.0, theta=0.0, sigma=0.02),)
    assert case.solver == StaticOptions(harmonics=50, method="active-set")
    assert case.solver.kwargs() == dict(harmonics=50, method="active-set", grid_points=None, rtol=1e-10, max_iter=None)


def test_issue_example_is_shipped_verbatim():
    assert (CASES / "npt_collapsible.toml").read_text(encoding="utf-8") == ISSUE_TOML


#: Example cases with loads (modes.toml, for `ringtire modes`, and the contact cases have none).
LOADED_CASES = [p for p in sorted(CASES.glob("*.toml")) if "[[loads]]" in p.read_text(encoding="utf-8")]


@pytest.mark.parametrize("path", LOADED_CASES, ids=lambda p: p.name)
def test_example_cases_parse_and_solve(path):
    case = read_case(path)
    result = rt.solve_static(case.tire, case.loads, **case.solver.kwargs())
    assert result.u_r.min() < 0  # every example pushes the bottom inwards


def test_linear_example_with_units_equals_the_si_ring():
    si = read_case(CASES / "npt_collapsible.toml")
    units = read_case(CASES / "npt_linear.toml")
    for name in ("radius", "thickness", "width", "E_theta", "G"):
        assert getattr(units.tire.ring, name) == pytest.approx(getattr(si.tire.ring, name), rel=UNIT_RTOL)
    assert units.tire.ring.density == pytest.approx(1100.0, rel=UNIT_RTOL)
    assert units.tire.foundation.kind == "linear"
    assert units.tire.foundation.k_r == pytest.approx(1e5, rel=UNIT_RTOL)
    assert units.loads[0].radial == pytest.approx(-1000.0, rel=UNIT_RTOL)
    assert units.loads[0].sigma == pytest.approx(0.02, rel=UNIT_RTOL)


def test_distributed_example_samples_in_degrees():
    (load,) = read_case(CASES / "distributed.toml").loads
    assert isinstance(load, rt.DistributedLoad)
    assert load.theta[0] == pytest.approx(math.radians(-40), rel=UNIT_RTOL)
    assert load.theta[-1] == pytest.approx(math.radians(25), rel=UNIT_RTOL)
    assert len(load.radial) == len(load.tangential) == len(load.theta) == 8


# ------------------------------------------------------------------------------------------- units
@pytest.mark.parametrize(
    ("section", "key", "text", "si"),
    [
        ("ring", "thickness", "20 mm", 0.02),
        ("ring", "radius", "30 cm", 0.30),
        ("ring", "E_theta", "2 GPa", 2e9),
        ("ring", "G", "770 MPa", 7.7e8),
        ("ring", "density", "1.1 g/cm^3", 1100.0),
        ("ring", "shear_factor", "0.5", 0.5),
        ("foundation", "k_r", "1e5 N/m/rad", 1e5),
        ("foundation", "k_r", "100 kN/m", 1e5),  # a radian is dimensionless
        ("foundation", "pre_deformation", "-1.5 mm", -1.5e-3),
        ("loads", "theta", "5 deg", math.radians(5)),
        ("loads", "theta", "0.1 rad", 0.1),
        ("loads", "radial", "-1 kN", -1000.0),
        ("loads", "sigma", "2 deg", math.radians(2)),
    ],
)
def test_string_quantities_convert_to_si(section, key, text, si):
    data = base()
    table = data["loads"][0] if section == "loads" else data[section]
    table[key] = text
    case = parse_case(data)
    obj = case.loads[0] if section == "loads" else getattr(case.tire, section)
    assert getattr(obj, key) == pytest.approx(si, rel=UNIT_RTOL)


def test_plain_integers_are_si_floats():
    data = base()
    data["ring"]["density"] = 1100
    case = parse_case(data)
    assert case.tire.ring.density == 1100.0
    assert isinstance(case.tire.ring.density, float)


def test_pint_is_imported_only_for_string_quantities():
    code = (
        "import sys, ringtire\n"
        f"ringtire.read_case({str(CASES / 'npt_collapsible.toml')!r})\n"
        "assert 'pint' not in sys.modules, 'pint imported for a plain-number case'\n"
        "assert 'matplotlib' not in sys.modules\n"
        f"ringtire.read_case({str(CASES / 'npt_linear.toml')!r})\n"
        "assert 'pint' in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, env=_env())


def _env() -> dict:
    import os

    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    return env


# ------------------------------------------------------------------------------------ error paths
WRONG_DIMENSION = [
    ("ring", "thickness", "2 kg", "expected a length (m)"),
    ("ring", "E_theta", "2 m", "expected a pressure or modulus (Pa)"),
    ("ring", "density", "1100 kg", "expected a density (kg/m^3)"),
    ("ring", "shear_factor", "5 mm", "expected a dimensionless number (no unit)"),
    ("foundation", "k_r", "1e5 N/m^2", "expected a stiffness per radian (N/m/rad)"),
    ("loads", "theta", "5 s", "expected an angle (rad)"),
    ("loads", "radial", "5 kg", "expected a force (N)"),
]


@pytest.mark.parametrize(("section", "key", "text", "expected"), WRONG_DIMENSION)
def test_wrong_dimension_names_key_value_and_unit(tmp_path, monkeypatch, section, key, text, expected):
    header = {"ring": "[ring]", "foundation": "[foundation]", "loads": "[[loads]] #1 (gaussian)"}[section]
    data = base()
    table = data["loads"][0] if section == "loads" else data[section]
    table[key] = text
    with pytest.raises(rt.ParameterError) as err:
        parse_case(data, source="case.toml")
    assert str(err.value) == f'case.toml: {header} {key} = "{text}": {expected}'


def test_wrong_dimension_message_of_the_issue(tmp_path, monkeypatch):
    text = ISSUE_TOML.replace("thickness = 0.02     # m", 'thickness = "2 kg"')
    with pytest.raises(rt.ParameterError, match=r'^case\.toml: \[ring\] thickness = "2 kg": expected a length \(m\)$'):
        read_case(write(tmp_path, monkeypatch, text))


def test_error_is_a_value_error_too():
    data = base()
    data["ring"]["thickness"] = "2 kg"
    with pytest.raises(ValueError, match="<dict>: "):
        parse_case(data)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("20 blorps", r'thickness = "20 blorps": unknown unit'),
        ("20 mm (", r'thickness = "20 mm \(": cannot read it as a quantity; expected a length \(m\)'),
        ("nan mm", r'thickness = "nan mm": must be finite'),
    ],
)
def test_unreadable_quantities(text, match):
    data = base()
    data["ring"]["thickness"] = text
    with pytest.raises(rt.ParameterError, match=match):
        parse_case(data)


@pytest.mark.parametrize(
    ("value", "match"),
    [
        (True, r"\[ring\] thickness = True: expected a length \(m\), got a boolean"),
        ([0.02], r"\[ring\] thickness = \[0\.02\]: expected a length \(m\) as a number \(SI\) or a string with units"),
        ({"a": 1}, r"thickness = \{'a': 1\}: expected a length"),
    ],
)
def test_non_numbers(value, match):
    data = base()
    data["ring"]["thickness"] = value
    with pytest.raises(rt.ParameterError, match=match):
        parse_case(data)


def test_unknown_key_is_named_with_the_allowed_keys():
    data = base()
    data["ring"]["thicknes"] = 0.02
    with pytest.raises(rt.ParameterError) as err:
        parse_case(data, source="case.toml")
    msg = str(err.value)
    assert msg.startswith("case.toml: [ring]: unknown key 'thicknes' (allowed keys: radius, thickness, width,")
    for f in fields(rt.Ring):
        assert f.name in msg


def test_unknown_load_key_lists_that_load_types_keys():
    data = base()
    data["loads"][0]["sigma_deg"] = 2
    with pytest.raises(
        rt.ParameterError,
        match=r"\[\[loads\]\] #1 \(gaussian\): unknown key 'sigma_deg' "
        r"\(allowed keys: radial, tangential, theta, sigma, edge\)",
    ):
        parse_case(data)


def test_unknown_section_is_named_with_the_allowed_sections(tmp_path, monkeypatch):
    text = ISSUE_TOML + "\n[tyre]\nradius = 0.3\n"
    with pytest.raises(rt.ParameterError) as err:
        read_case(write(tmp_path, monkeypatch, text))
    assert str(err.value) == (
        "case.toml: unknown section [tyre] (allowed: [ring], [foundation], [[loads]], [solver], [time], [[excitation]], "
        "[tread], [road], [contact], [inflation], [damping], [rotation], [roll], [materials.NAME])"
    )


def test_top_level_key_is_an_unknown_section():
    data = base()
    data["title"] = "my tire"
    with pytest.raises(rt.ParameterError, match=r"unknown section \[title\]"):
        parse_case(data)


def test_missing_required_keys_are_named():
    data = base()
    del data["ring"]["thickness"]
    del data["ring"]["G"]
    with pytest.raises(
        rt.ParameterError, match=r"^<dict>: \[ring\]: missing required keys thickness, G \(allowed keys"
    ):
        parse_case(data)


def test_missing_required_section():
    data = base()
    del data["foundation"]
    with pytest.raises(rt.ParameterError, match=r"^<dict>: missing section \[foundation\]$"):
        parse_case(data)


def test_optional_sections_default():
    data = base()
    del data["loads"]
    case = parse_case(data)
    assert case.loads == ()
    assert case.solver == StaticOptions()


def test_loads_must_be_an_array_of_tables(tmp_path, monkeypatch):
    text = ISSUE_TOML.replace("[[loads]]", "[loads]")
    with pytest.raises(rt.ParameterError, match=r"\[\[loads\]\] must be an array of tables \(write \[\[loads\]\]"):
        read_case(write(tmp_path, monkeypatch, text))


def test_section_must_be_a_table():
    data = base()
    data["ring"] = 0.3
    with pytest.raises(rt.ParameterError, match=r"\[ring\] must be a table, got 0\.3"):
        parse_case(data)


def test_load_type_missing_or_unknown():
    data = base()
    del data["loads"][0]["type"]
    with pytest.raises(rt.ParameterError, match=r"\[\[loads\]\] #1: missing key 'type' \(one of 'gaussian', 'point'"):
        parse_case(data)
    data["loads"][0]["type"] = "parabolic"
    with pytest.raises(rt.ParameterError, match=r"#1: type = \"parabolic\": must be one of 'gaussian', 'point', "):
        parse_case(data)


def test_second_load_is_numbered():
    data = base()
    data["loads"].append({"type": "point", "radial": "1 kg"})
    with pytest.raises(rt.ParameterError, match=r'\[\[loads\]\] #2 \(point\) radial = "1 kg": expected a force'):
        parse_case(data)


def test_choice_errors_come_from_the_dataclass_with_the_location():
    data = base()
    data["foundation"]["kind"] = "rigid"
    with pytest.raises(rt.ParameterError, match=r"^<dict>: \[foundation\]: Foundation\.kind = 'rigid': must be one of"):
        parse_case(data)
    data["foundation"]["kind"] = 1
    with pytest.raises(rt.ParameterError, match=r"\[foundation\] kind = 1: must be one of 'linear', 'collapsible'"):
        parse_case(data)


def test_bound_errors_come_from_the_dataclass_with_the_location():
    data = base()
    data["ring"]["thickness"] = "-10 mm"
    with pytest.raises(rt.ParameterError, match=r"^<dict>: \[ring\]: Ring\.thickness = -0\.01 m: must be > 0 \(h"):
        parse_case(data)


def test_malformed_toml(tmp_path, monkeypatch):
    with pytest.raises(rt.ParameterError, match=r"^case\.toml: not valid TOML: "):
        read_case(write(tmp_path, monkeypatch, "[ring\nradius = 0.3\n"))


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_case(tmp_path / "nope.toml")


# ---------------------------------------------------------------------------------- distributed
def test_distributed_arrays_convert_elementwise():
    data = base()
    data["loads"] = [
        {"type": "distributed", "theta": ["-10 deg", 0.0, "10 deg"], "radial": [0, "-2 kN/rad", 0], "edge": "inner"}
    ]
    (load,) = parse_case(data).loads
    assert load.theta == pytest.approx((-math.radians(10), 0.0, math.radians(10)), rel=UNIT_RTOL)
    assert load.radial == (0.0, -2000.0, 0.0)
    assert load.tangential is None
    assert load.edge == "inner"


def test_distributed_array_element_error_is_indexed():
    data = base()
    data["loads"] = [{"type": "distributed", "theta": [-0.1, 0.0, 0.1], "radial": [0, "5 N/m", 0]}]
    with pytest.raises(
        rt.ParameterError,
        match=r'\(distributed\) radial\[1\] = "5 N/m": expected a force per radian '
        r"\(N/rad\)",
    ):
        parse_case(data)


def test_distributed_scalar_where_array_expected():
    data = base()
    data["loads"] = [{"type": "distributed", "theta": 0.1, "radial": [1.0]}]
    with pytest.raises(rt.ParameterError, match=r"\(distributed\) theta = 0\.1: expected a list of values in rad"):
        parse_case(data)


def test_distributed_shape_error_from_the_load():
    data = base()
    data["loads"] = [{"type": "distributed", "theta": [-0.1, 0.0, 0.1], "radial": [0.0, 1.0]}]
    with pytest.raises(rt.ParameterError, match=r"^<dict>: \[\[loads\]\] #1 \(distributed\): DistributedLoad\.radial"):
        parse_case(data)


# -------------------------------------------------------------------------------------- solver
def test_solver_options_are_validated():
    data = base()
    data["solver"] = {"harmonics": 50.5}
    with pytest.raises(rt.ParameterError, match=r"\[solver\] harmonics = 50\.5: expected an integer"):
        parse_case(data)
    data["solver"] = {"harmonics": 50, "grid_points": 64}
    with pytest.raises(rt.ParameterError, match=r"\[solver\]: grid_points = 64: must be even and > 2 × harmonics"):
        parse_case(data)
    data["solver"] = {"method": "newton"}
    with pytest.raises(rt.ParameterError, match=r"StaticOptions\.method = 'newton': must be one of 'active-set'"):
        parse_case(data)
    data["solver"] = {"rtol": 1.0}
    with pytest.raises(rt.ParameterError, match=r"StaticOptions\.rtol = 1\.0: must be in \(0, 1\)"):
        parse_case(data)
    data["solver"] = {"max_iter": 0}
    with pytest.raises(rt.ParameterError, match=r"StaticOptions\.max_iter = 0: must be >= 1"):
        parse_case(data)


def test_static_options_reject_non_integers_directly():
    with pytest.raises(rt.ParameterError, match=r"StaticOptions\.harmonics = 2\.0: must be an integer"):
        StaticOptions(harmonics=2.0)


def test_solver_options_reach_the_solver():
    data = base()
    data["solver"] = {"harmonics": 20, "method": "compensation", "grid_points": 256, "rtol": 1e-12, "max_iter": 500}
    case = parse_case(data)
    result = rt.solve_static(case.tire, case.loads, **case.solver.kwargs())
    assert result.harmonics == 20
    assert result.method == "compensation"
    assert result.theta.size == 256


# ---------------------------------------------------------------------------- schema and default
def test_every_section_key_is_a_dataclass_field_with_a_unit_or_choices():
    """The schema is read from the dataclasses: no section key is hand-written."""
    for section in SCHEMA:
        classes = section.classes.values() if isinstance(section.classes, dict) else [section.classes]
        for cls in classes:
            specs = field_specs(cls)
            assert list(specs) == [f.name for f in fields(cls) if f.init]
            for name, meta in specs.items():
                assert "unit" in meta or meta.get("choices"), f"{cls.__name__}.{name} has no spec"


def test_default_case_values():
    case = default_case()
    ring, fnd = case.tire.ring, case.tire.foundation
    assert (ring.radius, ring.thickness, ring.width) == (0.30, 0.02, 0.10)
    assert (ring.E_theta, ring.G, ring.density) == (2.0e9, 7.7e8, 1100.0)
    assert (fnd.k_r, fnd.k_theta, fnd.kind) == (1e5, 0.0, "collapsible")
    assert case.loads == (rt.GaussianLoad(radial=-1000.0, theta=0.0, sigma=0.02),)
    assert case.solver.harmonics == 50
    assert case.source == "ringtire/data/default.toml"


def test_default_case_is_the_package_file(tmp_path):
    path = tmp_path / "default.toml"
    path.write_text(default_case_text(), encoding="utf-8")
    copy = read_case(path)
    assert (copy.tire, copy.loads, copy.solver) == (default_case().tire, default_case().loads, default_case().solver)


def test_case_to_dict_round_trips():
    for path in sorted(CASES.glob("*.toml")):
        case = read_case(path)
        again = parse_case(case_to_dict(case), source=case.source)
        assert again == case


def test_case_to_dict_samples_callable_loads():
    case = Case(tire=default_case().tire, loads=(rt.DistributedLoad(radial=lambda th: -100.0 * (th == th)),))
    with pytest.raises(rt.ParameterError, match="give theta"):
        case_to_dict(case)
    d = case_to_dict(case, theta=[-1.0, 0.0, 1.0])
    assert d["loads"] == [
        {
            "type": "distributed",
            "theta": [-1.0, 0.0, 1.0],
            "radial": [-100.0] * 3,
            "tangential": [0.0] * 3,
            "edge": "outer",
        }
    ]
