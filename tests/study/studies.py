"""Study files of the tests: a static base case (the NPT ring of examples/cases with a density) and the
flat-road contact tire of examples/studies, written into a temporary folder."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STATIC_BASE = """\
[ring]
radius = 0.30
thickness = 0.02
width = 0.10
E_theta = 2.0e9
G = 7.7e8
density = 1100.0
[foundation]
k_r = 1.0e5
kind = "collapsible"
[[loads]]
type = "gaussian"
radial = -1000.0
sigma = 0.02
[solver]
harmonics = 32
"""


def write_study(folder: Path, body: str, base: str = STATIC_BASE, name: str = "study.toml") -> Path:
    """A study file ``name`` in ``folder`` whose base is ``base`` (a case text, written as base.toml)."""
    (folder / "base.toml").write_text(base, encoding="utf-8")
    path = folder / name
    path.write_text('base = "base.toml"\n' + body, encoding="utf-8")
    return path


#: The flat-road contact tire of examples/studies (a [tread], flat road, 3 kN).
CONTACT_BASE = (ROOT / "examples" / "studies" / "npt_contact.toml").read_text(encoding="utf-8")
