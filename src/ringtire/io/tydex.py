"""TYDEX-style measurement files (``.tdx``) of the rig tests, so that a tire-fitting tool can read them.

The layout of the TYDEX format (TYDEX Workgroup, *TYDEX-Format, Description and Reference Manual*, Release
1.3, 1997): ``**HEADER``, ``**COMMENTS``, ``**CONSTANTS`` (name, description, unit, value), ``**MEASURCHANNELS``
(name, description, unit, factor, measurement offset, physical offset) and ``**MEASURDATA`` (one row of numbers
per sample, one column per channel), closed by ``**END``. Names are at most 10 characters, descriptions 30;
ringtire writes SI units, factor 1 and offsets 0. The channel names it uses are listed where each file is
written (:func:`ringtire.rig.tydex_tables`); those without a TYDEX standard name are marked there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ParameterError

__all__ = ["TydexChannel", "write_tydex", "read_tydex"]


@dataclass(frozen=True)
class TydexChannel:
    """A constant or channel: ``name`` (<= 10 characters), ``description`` (<= 30) and ``unit``."""

    name: str
    description: str
    unit: str

    def __post_init__(self) -> None:
        if not (0 < len(self.name) <= 10 and " " not in self.name) or len(self.description) > 30:
            raise ParameterError(f"TYDEX name {self.name!r} / description {self.description!r}: at most 10 / 30 "
                                 "characters, the name without spaces")  # fmt: skip

    def row(self) -> str:
        return f"{self.name:<10} {self.description:<30} {self.unit:<10}"


def write_tydex(
    path: str | Path,
    *,
    header: dict[str, str],
    comments: Sequence[str],
    constants: Sequence[tuple[TydexChannel, float]],
    channels: Sequence[TydexChannel],
    data: ArrayLike,
) -> Path:
    """Write a TYDEX file: ``data`` (samples, channels) [SI]; no NaN or inf (refused)."""
    rows = np.atleast_2d(np.asarray(data, dtype=float))
    if rows.shape[1] != len(channels):
        raise ParameterError(f"TYDEX data: {rows.shape[1]} columns for {len(channels)} channels")
    if not np.all(np.isfinite(rows)) or not all(math.isfinite(v) for _, v in constants):
        raise ParameterError("TYDEX data: a value is NaN or infinite")
    out = ["**HEADER", *(f"{k:<10} {v}" for k, v in header.items()), "**COMMENTS", *comments, "**CONSTANTS"]
    out += [f"{c.row()} {float(v)!r}" for c, v in constants]
    out += ["**MEASURCHANNELS", *(f"{c.row()} 1 0 0" for c in channels), "**MEASURDATA"]
    out += [" ".join(repr(float(v)) for v in row) for row in rows]
    out.append("**END")
    p = Path(path)
    p.write_text("\n".join(out) + "\n", encoding="ascii", errors="replace")
    return p


def read_tydex(path: str | Path) -> tuple[dict[str, float], dict[str, NDArray[np.float64]]]:
    """(constants, channels) of a TYDEX file written by :func:`write_tydex` (or laid out alike): name → value,
    name → column (factor and offsets applied: physical = factor × (value − measurement offset) + physical
    offset)."""
    section, constants, names, scale, rows = "", {}, [], [], []
    for number, raw in enumerate(Path(path).read_text(encoding="latin-1").splitlines(), start=1):
        line = raw.strip()
        if line.startswith("**"):
            section = line[2:].upper()
            continue
        if not line or line.startswith("!"):
            continue
        parts = line.split()
        try:
            if section == "CONSTANTS":
                constants[parts[0]] = float(parts[-1])
            elif section == "MEASURCHANNELS":
                names.append(parts[0])
                scale.append(tuple(float(v) for v in parts[-3:]))
            elif section == "MEASURDATA":
                rows.append([float(v) for v in parts])
        except (ValueError, IndexError):
            raise ParameterError(f"{path}, line {number}: {line[:60]!r} does not parse in **{section}") from None
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    factor, m_off, p_off = (np.array(c) for c in zip(*scale, strict=True)) if scale else ([], [], [])
    return constants, {n: factor[i] * (data[:, i] - m_off[i]) + p_off[i] for i, n in enumerate(names)}
