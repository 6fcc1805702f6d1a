"""Validation of the parameter dataclasses (ringtire.params; STYLE.md §2.3, §2.8)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from ringtire import Foundation, ModelValidityWarning, ParameterError, Ring, Tire
from ringtire.params import THIN_SECTION_LIMIT

VALID_RING = dict(radius=0.30, thickness=0.02, width=0.10, E_theta=2e9, G=7.7e8)


def test_valid_ring_and_derived_quantities(table1_ring):
    r = table1_ring
    assert r.area == pytest.approx(0.1 * 0.02)
    assert r.second_moment == pytest.approx(0.1 * 0.02**3 / 12)
    assert r.inner_radius == pytest.approx(0.29) and r.outer_radius == pytest.approx(0.31)
    assert Ring(**VALID_RING).shear_factor == pytest.approx(5 / 6) and Ring(**VALID_RING).section == "thin"
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.radius = 1.0  # type: ignore[misc]
    assert issubclass(ParameterError, ValueError)


@pytest.mark.parametrize(
    "field, unit, symbol",
    [
        ("radius", "m", "R"),
        ("thickness", "m", "h"),
        ("width", "m", "b"),
        ("E_theta", "Pa", "E_θ"),
        ("G", "Pa", "G"),
        ("E_r", "Pa", "E_r"),
        ("density", "kg/m^3", "ρ"),
    ],
)
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_ring_positive_fields(field, unit, symbol, bad):
    """Zero, negative, NaN and infinite values are rejected with class.field = value unit: rule (symbol)."""
    with pytest.raises(ParameterError) as info:
        Ring(**{**VALID_RING, field: bad})
    msg = str(info.value)
    assert msg.startswith(f"Ring.{field} = {bad!r} {unit}: must be ")
    assert ("must be finite" in msg) if not math.isfinite(bad) else ("must be > 0" in msg)
    assert f"({symbol}" in msg


@pytest.mark.parametrize("bad, rule", [(0.0, "> 0"), (1.6, "<= 1.5"), (math.nan, "finite")])
def test_shear_factor_bounds(bad, rule):
    with pytest.raises(ParameterError, match=rf"Ring\.shear_factor = {bad!r}: must be {rule}.*κ_s"):
        Ring(**VALID_RING, shear_factor=bad)


@pytest.mark.parametrize("bad", ["0.3", True, None, [0.3]])
def test_ring_non_numbers(bad):
    with pytest.raises(ParameterError, match=r"Ring\.radius = .* m: (must be a real number in m|is required)"):
        Ring(**{**VALID_RING, "radius": bad})


def test_section_choice():
    with pytest.raises(ParameterError, match=r"Ring\.section = 'thick': must be one of 'thin', 'exact'"):
        Ring(**VALID_RING, section="thick")


@pytest.mark.parametrize("h", [0.6, 0.8])
def test_thickness_at_least_twice_radius(h):
    """h ≥ 2R leaves no inner radius R − h/2 > 0."""
    with pytest.raises(ParameterError, match=rf"Ring\.thickness = {h} m: must be < 2 × radius = 0\.6 m.*R − h/2"):
        Ring(**{**VALID_RING, "thickness": h}, section="exact")


def test_thick_ring_warns_with_thin_section():
    h = 1.01 * THIN_SECTION_LIMIT * 0.3
    with pytest.warns(ModelValidityWarning, match=r"thickness/radius = 0\.25\d > 0\.25.*section='exact'"):
        Ring(**{**VALID_RING, "thickness": h})
    Ring(**{**VALID_RING, "thickness": h}, section="exact")  # no warning (filterwarnings = error)
    Ring(**{**VALID_RING, "thickness": 0.99 * THIN_SECTION_LIMIT * 0.3})


def test_replace_revalidates(table1_ring):
    with pytest.raises(ParameterError, match=r"Ring\.G = -5\.0 Pa"):
        dataclasses.replace(table1_ring, G=-5.0)


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        (dict(k_r=-1.0), r"Foundation\.k_r = -1\.0 N/m/rad: must be >= 0 \(K_r, Eq\. \(2\.5\)\)"),
        (dict(k_r=math.nan), r"Foundation\.k_r = nan N/m/rad: must be finite"),
        (dict(k_r=1e5, k_theta=-2.0), r"Foundation\.k_theta = -2\.0 N/m/rad: must be >= 0 \(K_θ"),
        (dict(k_r=1e5, k_theta=math.inf), r"Foundation\.k_theta = inf N/m/rad: must be finite"),
        (dict(k_r=1e5, kind="bistable"), r"Foundation\.kind = 'bistable': must be one of 'linear', 'collapsible'"),
        (dict(k_r=1e5, kind="bilinear"), r"Foundation\.k_r_compression: is required for kind = 'bilinear'"),
        (
            dict(k_r=1e5, kind="bilinear", k_r_compression=-1.0),
            r"Foundation\.k_r_compression = -1\.0 N/m/rad: must be >= 0",
        ),
        (dict(k_r=1e5, pre_deformation=math.nan), r"Foundation\.pre_deformation = nan m: must be finite \(u0"),
        (dict(), r"missing 1 required keyword-only argument: 'k_r'"),
    ],
)
def test_foundation_bad_input(kwargs, pattern):
    err = TypeError if not kwargs else ParameterError
    with pytest.raises(err, match=pattern):
        Foundation(**kwargs)


def test_foundation_unilateral_flag():
    assert not Foundation(k_r=1e5).unilateral
    assert Foundation(k_r=1e5, kind="collapsible").unilateral
    assert Foundation(k_r=1e5, kind="tensionless", pre_deformation=-1e-3).unilateral
    assert not Foundation(k_r=0.0, kind="collapsible").unilateral  # no radial springs: nothing to collapse
    assert Foundation(k_r=1e5, kind="bilinear", k_r_compression=1e4).unilateral
    assert not Foundation(k_r=1e5, kind="bilinear", k_r_compression=1e5).unilateral  # K_rc = K_r: linear


def test_tire_types(table1_ring, table1_foundation):
    Tire(ring=table1_ring, foundation=table1_foundation)
    with pytest.raises(ParameterError, match=r"Tire\.foundation must be a Foundation, got Ring"):
        Tire(ring=table1_ring, foundation=table1_ring)
    with pytest.raises(ParameterError, match=r"Tire\.ring must be a Ring, got dict"):
        Tire(ring=dict(VALID_RING), foundation=table1_foundation)
    # immutable values are hashable: the per-tire compliance cache relies on it
    assert hash(Tire(ring=table1_ring, foundation=table1_foundation)) == hash(
        Tire(ring=Ring(**VALID_RING, density=1100.0, shear_factor=1.0), foundation=Foundation(k_r=1e5))
    )


@pytest.mark.parametrize(
    "name, value", [("radius", 1e300), ("width", 1e300), ("thickness", 2e3), ("E_theta", 1e300), ("G", 1e19)]
)
def test_absurd_magnitudes_are_refused_by_name(name, value):
    """Values the fuzzer found to overflow or make the compliance singular: one message naming the field and rule."""
    base = dict(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7.7e8)
    with pytest.raises(ParameterError, match=rf"Ring\.{name} = .*: must be <= "):
        Ring(**{**base, name: value})


def test_absurd_harmonics_are_refused():
    from ringtire.solvers.options import StaticOptions

    with pytest.raises(ParameterError, match=r"StaticOptions\.harmonics = 10+: must be <= 100000"):
        StaticOptions(harmonics=10**30)


def test_checked_options_are_cached_by_type_as_well_as_value():
    """The solvers validate options once per distinct set; 1 and True are equal keys but only 1 is valid."""
    from ringtire.solvers.options import StaticOptions, checked

    assert checked(StaticOptions, harmonics=1) is checked(StaticOptions, harmonics=1)
    with pytest.raises(ParameterError, match=r"StaticOptions\.harmonics = True"):
        checked(StaticOptions, harmonics=True)
    with pytest.raises(ParameterError, match=r"StaticOptions\.harmonics = \[1\]"):
        checked(StaticOptions, harmonics=[1])  # unhashable: validated directly, same message


def test_the_fast_bounds_test_accepts_exactly_the_floats_the_rules_accept():
    """validate decides an in-range float without the rules' texts (paramspec._spec_fields' bounds test): for every
    number field of every parameter class, floats at, just inside and just outside its bounds, and NaN and inf,
    are accepted by that test exactly when _broken_rule finds no rule broken."""
    from ringtire import params
    from ringtire.paramspec import _broken_rule, _spec_fields

    classes = [c for c in vars(params).values() if isinstance(c, type) and dataclasses.is_dataclass(c)]
    checked = 0
    for cls in classes:
        for _name, meta, numeric, bounds in _spec_fields(cls):
            if not numeric:
                continue
            edges = [b for b in (meta["gt"], meta["ge"], meta["le"], meta.get("lt")) if b is not None]
            values = [0.0, 1.0, -1.0, 1e300, -1e300, math.nan, math.inf, -math.inf]
            for b in edges:
                values += [float(b), math.nextafter(b, math.inf), math.nextafter(b, -math.inf)]
            for value in values:
                assert bounds(value) == (_broken_rule(value, meta) is None), (cls.__name__, _name, value)
                checked += 1
    assert checked > 100


def test_the_whole_object_test_accepts_only_what_the_rules_accept():
    """validate first tests all the fields of an object in one expression (paramspec._valid_floats_and_choices): for
    every field of every parameter class, with the other fields valid, a float at, inside or outside its bounds, NaN,
    inf, None, a choice and a choice of another type are accepted by it only when _broken_rule finds no rule broken,
    and floats, None and choices exactly then (other types go to the field by field checks)."""
    from types import SimpleNamespace

    from ringtire import params
    from ringtire.paramspec import _broken_rule, _spec_fields, _valid_floats_and_choices

    classes = [c for c in vars(params).values() if isinstance(c, type) and dataclasses.is_dataclass(c)]
    checked = 0
    for cls in classes:
        fields = _spec_fields(cls)
        valid = {}
        for name, meta, numeric, _ in fields:
            candidates = [1.0, 0.5, 1e-3, 0.0, -1.0, 100.0] if numeric else list(meta["choices"])
            valid[name] = next(v for v in candidates if _broken_rule(v, meta) is None)
        test = _valid_floats_and_choices(cls)
        assert test(SimpleNamespace(**valid)), cls.__name__
        for name, meta, numeric, _ in fields:
            edges = [b for b in (meta["gt"], meta["ge"], meta["le"], meta.get("lt")) if b is not None]
            values = [0.0, 1.0, -1.0, 1e300, math.nan, math.inf, -math.inf, None, 1, True, "thin", 1 + 0j]
            values += [float(x) for b in edges for x in (b, math.nextafter(b, math.inf), math.nextafter(b, -math.inf))]
            values += list(meta["choices"] or ())
            for value in values:
                accepted, ok = test(SimpleNamespace(**{**valid, name: value})), _broken_rule(value, meta) is None
                exact = (
                    value is None or type(value) is float or (not numeric and type(value) is type(meta["choices"][0]))
                )
                assert accepted == ok if exact else not accepted or ok, (cls.__name__, name, value)
                checked += 1
    assert checked > 300
