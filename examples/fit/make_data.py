"""Write the synthetic measurements of the fit examples: ringtire's own predictions at known parameters,
with 1 % Gaussian noise (seeded), as CSV files with units in their headers.

    python examples/fit/make_data.py          # writes plate.csv, modes.csv, footprint.csv, npt_*.csv here
    ringtire fit examples/fit/known_tire.toml --json fit.json --plot fit.png --write-case fitted.toml
    ringtire fit examples/fit/plate_modes.toml       # the same without the footprint: the speed case
    ringtire fit examples/fit/npt.toml --plot npt_fit.png
    ringtire fit examples/fit/cleat.toml --json cleat_fit.json --plot cleat_fit.png

The known tire: k_r = 1e5 N/m/rad, k_θ = 3e4 N/m/rad, E_θ = 2 GPa, E_t = 10 MPa (tire.toml starts from other
values). The non-pneumatic tire: k_r = 1.5e5 N/m/rad, E_θ = 3 GPa, from a stiffness curve and three frequencies.
The cleat test: k_r = 1e5 N/m/rad, c_r = 36 N s/m/rad (cleat_tire.toml).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ringtire.fit import data_set
from ringtire.fit.model import make_parameter, predict, with_values
from ringtire.io.config import read_case

HERE = Path(__file__).parent
KNOWN = {"foundation.k_r": 1e5, "foundation.k_theta": 3e4, "ring.E_theta": 2e9, "tread.modulus": 1e7}
NPT = {"foundation.k_r": 1.5e5, "ring.E_theta": 3e9}
CLEAT = {"foundation.k_r": 1e5, "foundation.c_r": 36.0}
NOISE = 0.01


def measured(truth: dict[str, float], sets: list, seed: int) -> list[np.ndarray]:
    case = read_case(HERE / "tire.toml")
    params = [make_parameter(case, k, where="truth") for k in truth]
    model = [p[0] for p in predict([with_values(case, params, list(truth.values()))], sets)]
    rng = np.random.default_rng(seed)
    return [m * (1 + NOISE * rng.standard_normal(m.shape)) for m in model]


def write(name: str, header: str, columns: list[np.ndarray], fmt: str) -> None:
    rows = "\n".join(fmt.format(*r) for r in zip(*columns, strict=False))
    (HERE / name).write_text(f"# synthetic: make_data.py, {NOISE:.0%} noise\n{header}\n{rows}\n", encoding="utf-8")


def main() -> None:
    defl = np.linspace(0.002, 0.02, 10)
    n = np.arange(1, 7)
    loads = np.array([500.0, 1000.0, 1500.0, 2000.0])
    sets = [data_set("stiffness", {"deflection": defl, "force": defl}), data_set("frequencies", {"n": n, "frequency": n}),
            data_set("contact_length", {"load": loads, "length": loads})]  # fmt: skip
    force, freq, length = measured(KNOWN, sets, seed=1)
    write("plate.csv", "deflection (mm),force (kN)", [defl * 1e3, force * 1e-3], "{:.3f},{:.6f}")
    write("modes.csv", "n,frequency_hz", [n, freq], "{:d},{:.4f}")
    write("footprint.csv", "load (N),length (mm)", [loads, length * 1e3], "{:.1f},{:.4f}")
    force, freq = measured(NPT, sets[:2], seed=2)
    write("npt_plate.csv", "deflection (mm),force (N)", [defl * 1e3, force], "{:.3f},{:.3f}")
    write("npt_modes.csv", "n,frequency (Hz)", [n[1:4], freq[1:4]], "{:d},{:.4f}")
    write_cleat()


def write_cleat() -> None:
    """The axle forces of a roll over a 10 × 20 mm cleat at 30 km/h, with noise of 1 % of each channel's range."""
    t = np.linspace(0.001, 0.035, 60)
    opts = {"speed": 30 / 3.6, "deflection": 0.02, "start": 0.15,
            "cleat": {"shape": "rectangular", "height": 0.01, "width": 0.02}}  # fmt: skip
    skeleton = data_set("cleat", {"time": t, "force_x": t, "force_z": t}, options=opts)
    case = read_case(HERE / "cleat_tire.toml")
    params = [make_parameter(case, k, where="truth") for k in CLEAT]
    (y,) = predict([with_values(case, params, list(CLEAT.values()))], [skeleton])
    fx, fz = y[0, : t.size], y[0, t.size :]
    rng = np.random.default_rng(3)
    fx = fx + NOISE * np.ptp(fx) * rng.standard_normal(t.size)
    fz = fz + NOISE * np.ptp(fz) * rng.standard_normal(t.size)
    write("cleat_30kmh.csv", "time (ms),force_x (N),force_z (N)", [t * 1e3, fx, fz], "{:.4f},{:.3f},{:.3f}")


if __name__ == "__main__":
    main()
