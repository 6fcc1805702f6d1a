"""From case file to .tir: the virtual rig tests and the rigid-ring (MF-Swift style) reduction of a pneumatic
tire (examples/cases/car_205_55R16.toml) and a non-pneumatic one (npt_shear_band.toml), docs/model.md §22.

For each tire: the flat-plate vertical and footprint tests to 2 × FNOMIN, the modal test on a fixed hub, the
envelope passes (a step and a cleat at 0.5, 1, 1.5 × FNOMIN), the reduction, and the .tir file with the keys
computed; the rigid ring's vertical curve and belt frequencies are compared with the ring's.

Run: python examples/rig_to_tir.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

from ringtire.io.config import read_case
from ringtire.io.tir import read_tir, render_tir
from ringtire.rig import run_rigs
from ringtire.rig.export import tir_entries
from ringtire.version import __version__

CASES = Path(__file__).parent / "cases"
TIRES = ("car_205_55R16", "npt_shear_band")
FNOMIN = 4000.0  # N: both cases' [contact] load


def main(n_max: int = 64, out: str | None = None) -> dict[str, dict[str, float]]:
    """Per tire: the .tir's VERTICAL_STIFFNESS, FREQ_LONG, FREQ_WINDUP, Q_RA1, ELLIPS_SHIFT and the rigid ring's
    static force at the ring's deflection under FNOMIN relative to FNOMIN."""
    folder = Path(out or ".")
    numbers = {}
    for name in TIRES:
        case = read_case(CASES / f"{name}.toml")
        red, envelope = run_rigs(case.tire, fnomin=FNOMIN, max_load=2 * FNOMIN, harmonics=n_max,
                                 hoop_tension=case.hoop_tension)  # fmt: skip
        text = render_tir(tir_entries(red, envelope), provenance=f"ringtire {__version__}",
                          comments=[f"ringtire {__version__}: examples/rig_to_tir.py, case {name}.toml"])  # fmt: skip
        path = folder / f"{name}.tir"
        path.write_text(text)
        tir = read_tir(path)
        delta = red.vertical.deflection_at(FNOMIN)
        numbers[name] = {
            "VERTICAL_STIFFNESS": float(tir.get("VERTICAL", "VERTICAL_STIFFNESS")),
            "FREQ_LONG": float(tir.get("STRUCTURAL", "FREQ_LONG")),
            "FREQ_WINDUP": float(tir.get("STRUCTURAL", "FREQ_WINDUP")),
            "Q_RA1": float(tir.get("CONTACT_PATCH", "Q_RA1")),
            "ELLIPS_SHIFT": float(tir.get("CONTACT_PATCH", "ELLIPS_SHIFT")),
            "static_force_ratio": red.model.static_force(delta) / FNOMIN,
        }
        print(f"{path}: " + ", ".join(f"{k} = {v:.5g}" for k, v in numbers[name].items()))
    return numbers


if __name__ == "__main__":
    main(out=sys.argv[1] if len(sys.argv) > 1 else None)
