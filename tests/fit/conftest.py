from pathlib import Path

import matplotlib

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[2]
FIT_EXAMPLES = ROOT / "examples" / "fit"
#: The base case of the fit examples (k_r 2e5 N/m/rad, E_θ 1 GPa, E_t 20 MPa, with a density and a tread).
BASE = FIT_EXAMPLES / "tire.toml"
