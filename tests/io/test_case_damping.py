"""The ``[damping]`` section: Rayleigh and modal damping as a case file gives them, mapped onto the dampers."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from ringtire.cli import main
from ringtire.io.config import parse_case, read_case
from ringtire.solvers.damping import modal_damping, rayleigh_damping
from ringtire.solvers.modal import campbell

PULSE = Path(__file__).parents[2] / "examples" / "cases" / "pulse_collapsible.toml"
#: The mass-proportional form is classical damping: the damped eigenvalues give the ratio to round-off.
EXACT_RTOL = 1e-8


def undamped_data() -> dict:
    """The pulse example as a mapping, with its dampers removed."""
    case = read_case(PULSE)
    data = {  # (the dataclass fields: an object also keeps what it derives, e.g. the foundation's law)
        part: {f.name: getattr(obj, f.name) for f in fields(obj) if getattr(obj, f.name) is not None}
        for part, obj in (("ring", case.tire.ring), ("foundation", case.tire.foundation))
    }
    data["ring"].update(damping_r=0.0, damping_theta=0.0)
    data["foundation"].update(c_r=0.0, c_theta=0.0)
    return data


def test_rayleigh_keys_with_units_give_rayleigh_damping():
    data = undamped_data()
    base = parse_case(data).tire
    case = parse_case({**data, "damping": {"alpha": "20 1/s", "beta": "0.02 ms", "mode": 3}})
    assert case.tire == rayleigh_damping(base, 20.0, 2e-5, n=3)
    assert case.tire.foundation.c_r == pytest.approx(2e-5 * base.foundation.k_r)


def test_modal_ratio_is_the_damped_ratio_of_its_mode():
    case = parse_case({**undamped_data(), "damping": {"ratio": 0.04, "mode": 2}})
    assert case.tire == modal_damping(parse_case(undamped_data()).tire, 0.04, n=2)
    # The damped eigenvalues of the quadratic problem, not the mapping, give ζ = −Re λ/|λ|.
    res = campbell(case.tire, [0.0], harmonics=2)
    lam = res.decay[0, 2] + 2j * np.pi * res.frequency_hz[0, 2]
    lowest = lam[np.argmin(np.where(np.abs(lam) > 1.0, np.abs(lam), np.inf))]
    assert -lowest.real / abs(lowest) == pytest.approx(0.04, rel=EXACT_RTOL)


@pytest.mark.parametrize(
    "damping, message",
    [
        ({"ratio": 0.05, "alpha": 1.0}, "not both"),
        ({}, "give alpha"),
        ({"ratio": 1.0}, "critical"),
        ({"alpha": -1.0}, "alpha"),
        ({"ratio": 0.05, "mode": 1.5}, "mode"),
    ],
)
def test_bad_damping_tables_name_the_rule(damping, message):
    with pytest.raises(Exception, match=message) as err:
        parse_case({**undamped_data(), "damping": damping})
    assert type(err.value).__name__ == "ParameterError"


def test_damping_and_dampers_together_is_one_line_exit_2(tmp_path, capsys):
    text = PULSE.read_text(encoding="utf-8") + "\n[damping]\nratio = 0.05\n"
    path = tmp_path / "both.toml"
    path.write_text(text, encoding="utf-8")
    assert main(["dynamic", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "[damping] and [foundation] c_r = 36.0" in err[0]


def test_damping_needs_the_density():
    data = undamped_data()
    del data["ring"]["density"]
    with pytest.raises(Exception, match=r"\[damping\].*density"):
        parse_case({**data, "damping": {"ratio": 0.05}})
