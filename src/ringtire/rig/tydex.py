"""The rig results as TYDEX-style measurement files (:mod:`ringtire.io.tydex`).

Channels (SI): ``RUNTIME`` time [s], ``LONGVEL`` road speed [m/s], ``FX``/``FZ`` the road's (flat plate) or
the axle's (cleat) force [N], ``RL`` loaded radius R0 − δ [m], and ``DEFLECT`` the deflection δ [m] and
``CONTLEN`` the contact length 2a [m], which have no TYDEX standard name (ours). Constants: ``UNLOADED``
(UNLOADED_RADIUS, ours), ``NOMWIDTH`` and, for the cleat, ``FZNOM`` and the cleat's ``CLEATH``, ``CLEATW`` (ours).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..io.tydex import TydexChannel, write_tydex
from ..version import __version__
from .cleat import CleatTest
from .vertical import FootprintTest, VerticalTest

__all__ = ["write_rig_tydex"]

C = TydexChannel
R0 = C("UNLOADED", "unloaded radius", "m")
WIDTH = C("NOMWIDTH", "nominal width", "m")


def write_rig_tydex(result: Any, path: str | Path, *, source: str) -> Path:
    """Write a vertical, footprint or cleat test as a TYDEX file (a modal test has no sampled channels: refused
    with TypeError)."""
    header = {"RELEASE": "1.3", "MEASID": f"ringtire rig {type(result).__name__}", "SUPPLIER": f"ringtire {__version__}",
              "DATE": "-", "CLCKTIME": "-"}  # fmt: skip
    comments = [f"virtual rig test of {source} (the ring model, docs/model.md section 21)"]
    if isinstance(result, (VerticalTest, FootprintTest)):
        s = result.sweep
        tire = s.tire
        channels = [C("DEFLECT", "vertical deflection", "m"), C("RL", "loaded radius", "m"),
                    C("FZ", "vertical force", "N"), C("CONTLEN", "contact length", "m")]  # fmt: skip
        data = np.stack([s.deflection, tire.outer_radius - s.deflection, s.force, s.contact_length], axis=1)
        constants = [(R0, tire.outer_radius), (WIDTH, tire.ring.width)]
    elif isinstance(result, CleatTest):
        runs = result.runs
        channels = [C("RUNTIME", "time", "s"), C("LONGVEL", "road speed", "m/s"), C("FX", "axle force x", "N"),
                    C("FZ", "axle force z", "N")]  # fmt: skip
        data = np.concatenate([np.stack([r.t, np.full_like(r.t, r.speed), r.force_x, r.force_z], axis=1) for r in runs])
        road = result.road
        constants = [(C("FZNOM", "nominal load", "N"), result.load), (C("DEFLECT", "axle deflection", "m"), result.deflection),
                     (C("CLEATH", "cleat height", "m"), float(road.height)),
                     (C("CLEATW", "cleat width", "m"), float(road.width or 0.0))]  # fmt: skip
    else:
        raise TypeError(f"write_rig_tydex: no TYDEX channels for a {type(result).__name__}")
    return write_tydex(path, header=header, comments=comments, constants=constants, channels=channels, data=data)
