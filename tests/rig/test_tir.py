"""The .tir reader, writer and updater: round trips, a base file kept byte for byte, bad files named by line."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ringtire.exceptions import ParameterError
from ringtire.io.tir import TirEntry, parse_tir, read_tir, render_tir, update_tir

BASE = Path(__file__).parents[1] / "data" / "tir" / "base_mf62.tir"
ENTRIES = [
    TirEntry("DIMENSION", "UNLOADED_RADIUS", 0.316, "m", "free tyre radius"),
    TirEntry("VERTICAL", "VERTICAL_STIFFNESS", 294074.6799806585, "N/m", "tyre vertical stiffness"),
    TirEntry("VERTICAL", "Q_FZ2", 1 / 3, "-", "quadratic term"),
    TirEntry("STRUCTURAL", "FREQ_LONG", 72.92785365381756, "Hz", "fore/aft and vertical mode"),
    TirEntry("STRUCTURAL", "FREQ_WINDUP", 41.9, "Hz", "wind-up mode"),
    TirEntry("STRUCTURAL", "DAMP_RESIDUAL", 0.0, "s", "residual damping"),
    TirEntry("CONTACT_PATCH", "Q_RA1", 0.57, "-", "square root term in the contact length"),
    TirEntry("INERTIA", "BELT_IYY", 0.41, "kg m^2", "belt polar inertia"),
    TirEntry("ENVELOPE_TEST", "NEW_KEY", 2.5, "-", "a key of a section the base lacks"),
]


def test_written_file_parses_back_exactly_with_units():
    text = render_tir(ENTRIES, comments=["ringtire test"], provenance="ringtire")
    tir = parse_tir(text)
    for e in ENTRIES:
        assert tir.get(e.section, e.key) == e.value  # the exact float: values are written as their repr
        line = text.splitlines()[tir.lines[(e.section, e.key)] - 1]
        assert f"[{e.unit}]" in line and e.definition in line
    assert tir.values["UNITS"] == {"LENGTH": "meter", "FORCE": "newton", "ANGLE": "radians", "MASS": "kg",
                                   "TIME": "second"}  # fmt: skip
    assert "ringtire test" in text.split("[MODEL]")[1].split("[")[0]


@pytest.mark.parametrize("eol", ["\n", "\r\n"])
def test_update_changes_only_the_written_keys(eol):
    base = BASE.read_text().replace("\n", eol)
    new = update_tir(base, ENTRIES, provenance="ringtire")
    old_lines, new_lines = base.splitlines(keepends=True), new.splitlines(keepends=True)
    old_tir, new_tir = parse_tir(base), parse_tir(new)
    written = {(e.section, e.key) for e in ENTRIES}
    # Every line of the base that holds no written key is in the new file, byte for byte and in order.
    kept = [line for i, line in enumerate(old_lines, 1) if i not in {old_tir.lines.get(k) for k in written}]
    it = iter(new_lines)
    assert all(any(line == other for other in it) for line in kept)
    # The new file has exactly the written keys' lines more or changed, each ending as the base's lines do.
    changed = [line for line in new_lines if line not in old_lines]
    assert len(changed) == len(ENTRIES) + 1  # + the new [ENVELOPE_TEST] header
    assert all(line.endswith(eol) for line in changed)
    for e in ENTRIES:
        assert new_tir.get(e.section, e.key) == e.value
    for section, keys in old_tir.values.items():
        for key, value in keys.items():
            if (section, key) not in written:
                assert new_tir.get(section, key) == value
    # A key missing from its section lands in that section, before the next one.
    assert new_tir.lines[("CONTACT_PATCH", "Q_RA1")] < new_tir.lines[("LONGITUDINAL_COEFFICIENTS", "PCX1")]
    assert new_tir.lines[("CONTACT_PATCH", "Q_RA1")] > new_tir.lines[("CONTACT_PATCH", "ELLIPS_SHIFT")]


def test_bad_files_are_named_by_line(tmp_path):
    with pytest.raises(ParameterError, match=r"line 3: .*not a \[SECTION\]"):
        parse_tir("[UNITS]\nLENGTH = 'meter'\nthis is not a tir line\n")
    with pytest.raises(ParameterError, match="line 2: .*neither a number"):
        parse_tir("[VERTICAL]\nFNOMIN = 4 kN\n")
    with pytest.raises(ParameterError, match="line 3: .*given twice"):
        parse_tir("[VERTICAL]\nFNOMIN = 4\nFNOMIN = 5\n")
    with pytest.raises(ParameterError, match="line 1: .*before any"):
        parse_tir("FNOMIN = 4\n")
    with pytest.raises(ParameterError, match="LENGTH = 'mm': ringtire reads and writes SI"):
        parse_tir("[UNITS]\nLENGTH = 'mm'\n")
    bad = tmp_path / "bad.tir"
    bad.write_text(BASE.read_text().replace("PKX1 ", "PKX1 21.6 "))
    with pytest.raises(ParameterError, match=f"{bad}, line 73"):
        read_tir(bad)
    with pytest.raises(ParameterError, match="finite"):
        TirEntry("VERTICAL", "FNOMIN", math.nan, "N", "x").line("p")
