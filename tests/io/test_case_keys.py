"""ringtire.io.case_keys: a case with dotted keys set equals the case read with those values, and a value
that breaks its field's rule is refused as when it is read."""

from __future__ import annotations

import tomllib

import pytest

from ringtire.exceptions import ParameterError
from ringtire.io.case_keys import case_part, split_key, with_keys
from ringtire.io.case_reading import default_contact_case, default_contact_case_text, parse_case


def test_keys_of_tire_parts_and_case_tables_are_set_as_the_case_file_would_set_them():
    case = default_contact_case()
    new = with_keys(case, {"foundation.k_r": 1.5e5, "ring.thickness": 0.025, "contact.harmonics": 48})
    read = parse_case(tomllib.loads(_set(default_contact_case_text())), source="read")
    assert new.tire == read.tire and new.contact.harmonics == 48 == read.contact.harmonics
    assert case_part(new, "foundation").k_r == 1.5e5 and case_part(case, "foundation").k_r != 1.5e5
    assert split_key("ring.E_theta") == ("ring", "E_theta")


def _set(text):
    """The default contact case's text with k_r, the ring thickness and the harmonics replaced."""
    out, section = [], ""
    for line in text.splitlines():
        if line.startswith("["):
            section = line.strip("[] ")
        key = line.split("=")[0].strip()
        new = {("foundation", "k_r"): "1.5e5", ("ring", "thickness"): "0.025", ("contact", "harmonics"): "48"}
        out.append(f"{key} = {new[section, key]}" if (section, key) in new else line)
    return "\n".join(out) + "\n"


def test_a_value_that_breaks_its_rule_is_refused_naming_the_field():
    with pytest.raises(ParameterError, match="thickness") as err:
        with_keys(default_contact_case(), {"ring.thickness": -0.01})
    assert "\n" not in str(err.value)
