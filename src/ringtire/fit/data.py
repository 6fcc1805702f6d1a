"""Measured data sets of a fit: their kinds, their columns with units, and reading them from CSV files.

A data set is one kind of measurement (:data:`DATA_KINDS`): the inputs of the model (the ``x`` columns:
a deflection, a load, a wave number n) and the measured values (the ``y`` column). A CSV file has a header
row naming its columns, each optionally with its unit in parentheses or brackets (``deflection (mm)``,
``force [kN]``) or as a suffix (``frequency_hz``); a column without a unit is in the kind's SI unit. Numbers
are read as floats; an empty line or a line starting with ``#`` is skipped. Every error is one
:class:`~ringtire.ParameterError` line naming the file and the line or the column.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..io.units import show_key, show_value, to_si

__all__ = ["Kind", "DATA_KINDS", "CLEAT_OPTIONS", "DataSet", "read_table", "data_set", "MAX_DATA_BYTES"]


@dataclass(frozen=True)
class Kind:
    """A kind of measurement: its ``x`` columns (name → SI unit; one of them when ``one_of``), its measured
    column ``y`` and unit, an optional text column, whether it needs a tread (a road contact) or a density.

    A kind with ``channels`` measures several columns over the same ``x`` (the cleat test's F_x and F_z
    over time): ``y`` holds them one after the other and ``kinds`` names the channel of each point. Its
    residuals are counted in units of each channel's range (``relative = False``: forces that cross zero);
    the other kinds' relative to each measured value."""

    name: str
    x: Mapping[str, str]
    y: tuple[str, str]
    description: str
    one_of: bool = False
    text: str | None = None
    contact: bool = False
    density: bool = False
    channels: tuple[str, ...] = ()
    relative: bool = True


DATA_KINDS: dict[str, Kind] = {
    k.name: k
    for k in (
        Kind("stiffness", {"deflection": "m"}, ("force", "N"), "flat-plate force-deflection: F_z at each δ",
             contact=True),
        Kind("frequencies", {"n": "-"}, ("frequency", "Hz"),
             "natural frequency at wave number n (the lowest, or the lowest of the mode kind given)",
             text="kind", density=True),
        Kind("contact_length", {"load": "N", "deflection": "m"}, ("length", "m"),
             "contact patch length on a flat road at a load or a deflection", one_of=True, contact=True),
        Kind("cleat", {"time": "s"}, ("force", "N"),
             "axle forces F_x, F_z of a roll over a cleat at a speed and a deflection, over time",
             contact=True, density=True, channels=("force_x", "force_z"), relative=False),
    )
}  # fmt: skip

#: Column names with their unit as a suffix, as the issue's example writes them.
_SUFFIXED = {"frequency_hz": ("frequency", "Hz"), "length_m": ("length", "m"), "force_n": ("force", "N")}
_HEADER = re.compile(r"\s*(?P<name>[^([]+?)\s*(?:[(\[](?P<unit>[^)\]]*)[)\]])?\s*")
#: The options of a cleat test's roll (SI): speed (m/s), deflection (m), cleat (the fields of a
#: :class:`~ringtire.roads.Cleat`) required; start (m), step (s), harmonics optional.
CLEAT_OPTIONS = ("speed", "deflection", "cleat", "start", "step", "harmonics")
#: Largest data file read [bytes]: a measurement table of ~10^5 rows.
MAX_DATA_BYTES = 16 * 2**20


@dataclass(frozen=True, eq=False)
class DataSet:
    """One data set: its ``kind``, the model inputs ``x`` (column → SI array), the measured ``y`` (SI), a
    text column per point (the mode ``kinds`` of frequencies, or empty), its relative ``weight`` and a
    ``label`` naming it in messages and outputs."""

    kind: str
    x: Mapping[str, np.ndarray]
    y: np.ndarray
    weight: float = 1.0
    label: str = ""
    kinds: tuple[str, ...] = ()
    options: Mapping[str, Any] = field(default_factory=dict)

    @property
    def size(self) -> int:
        return len(self.y)

    @property
    def scale(self) -> float:
        """The RMS of the measured values: the unit in which this set's residuals are counted (> 0)."""
        rms = float(np.sqrt(np.mean(self.y**2)))
        return rms if rms > 0 else 1.0

    @property
    def span(self) -> float:
        """The range of the measured values (max − min; the RMS where all are equal)."""
        span = float(np.ptp(self.y))
        return span if span > 0 else self.scale

    @property
    def denominator(self) -> np.ndarray:
        """Per point, what its residual is divided by: the measured value (a relative kind), or the range of
        the point's channel."""
        if DATA_KINDS[self.kind].relative:
            return self.y
        out = np.empty_like(self.y)
        for channel in set(self.kinds):
            mask = np.array([k == channel for k in self.kinds])
            span = float(np.ptp(self.y[mask]))
            out[mask] = span if span > 0 else max(float(np.max(np.abs(self.y[mask]))), 1.0)
        return out

    @property
    def x_name(self) -> str:
        return next(iter(self.x))


def _unit_factor(unit: str, si: str, where: str) -> float:
    if not unit or unit.strip() in ("-", ""):
        return 1.0
    return to_si(f"1 {unit.strip()}", si, where=where)


def read_table(path: str | Path, kind: str, *, where: str, options: Mapping[str, Any] | None = None) -> DataSet:
    """Read the CSV file of a data set of ``kind`` → :class:`DataSet` (weight 1, labelled by the file name;
    ``options``: a cleat test's roll, see :data:`CLEAT_OPTIONS`).

    Raises
    ------
    ParameterError
        The file is too large, not UTF-8, has no header, lacks a column of the kind, has a unit that does
        not fit its column, or a line whose field is not a number (naming the line).
    OSError
        The file cannot be read.
    """
    path = Path(path)
    if path.stat().st_size > MAX_DATA_BYTES:
        raise ParameterError(f"{where}: {path}: larger than the {MAX_DATA_BYTES // 2**20} MiB a data file may be")
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ParameterError(f"{where}: {path}: not a UTF-8 text (CSV) file") from None
    rows = [(i, r) for i, r in enumerate(csv.reader(io.StringIO(text)), 1) if r and not r[0].lstrip().startswith("#")]
    rows = [(i, r) for i, r in rows if any(c.strip() for c in r)]
    if not rows:
        raise ParameterError(f"{where}: {path}: empty (expected a header row and data rows)")
    spec = DATA_KINDS[kind]
    header_line, header = rows[0]
    names, units = [], []
    for cell in header:
        m = _HEADER.fullmatch(cell)
        name, unit = (m["name"], m["unit"] or "") if m else (cell.strip(), "")
        name = name.strip().lower()
        if name in _SUFFIXED and not unit:
            name, unit = _SUFFIXED[name]
        names.append(name)
        units.append(unit)
    columns: dict[str, np.ndarray] = {}
    wanted = {**spec.x, spec.y[0]: spec.y[1], **{c: spec.y[1] for c in spec.channels}}
    for name, si in wanted.items():
        if name not in names:
            continue
        j = names.index(name)
        factor = _unit_factor(units[j], si, f"{where}: {path} line {header_line} column {show_key(header[j])}")
        columns[name] = factor * np.array([_number(r, j, path, i, name) for i, r in rows[1:]], dtype=float)
    kinds: tuple[str, ...] = ()
    if spec.text is not None and spec.text in names:
        j = names.index(spec.text)
        kinds = tuple((r[j].strip() if j < len(r) else "") for _, r in rows[1:])
    y = None if spec.channels else columns.get(spec.y[0])
    return data_set(kind, columns, y=y, label=path.name, kinds=kinds, options=options, where=f"{where}: {path}")


def _number(row: Sequence[str], j: int, path: Path, line: int, name: str) -> float:
    if j >= len(row) or not row[j].strip():
        raise ParameterError(f"{path} line {line}: no value in column {name}")
    try:
        value = float(row[j])
    except ValueError:
        raise ParameterError(
            f"{path} line {line}: {show_value(row[j].strip())} is not a number (column {name})"
        ) from None
    if not math.isfinite(value):
        raise ParameterError(f"{path} line {line}: {row[j].strip()} in column {name}: must be finite")
    return value


def _channels(spec: Kind, columns: Mapping[str, Any], where: str) -> tuple[dict[str, Any], Any, tuple[str, ...]]:
    """The columns of a kind with channels as one ``y`` (the channels one after the other), ``x`` repeated."""
    missing = [c for c in (*spec.x, *spec.channels) if columns.get(c) is None]
    if missing:
        need = ", ".join([f"{c} ({u})" for c, u in spec.x.items()] + [f"{c} ({spec.y[1]})" for c in spec.channels])
        raise ParameterError(f"{where}: no column {missing[0]} (a {spec.name} data set needs {need})")
    try:
        parts = [np.asarray(columns[c], dtype=float).reshape(-1) for c in (*spec.x, *spec.channels)]
    except (TypeError, ValueError):
        raise ParameterError(f"{where}: {spec.name} columns must be numbers") from None
    x, rest = parts[0], parts[1:]
    for c, v in zip(spec.channels, rest, strict=True):
        if len(v) != len(x):
            raise ParameterError(
                f"{where}: column {c} has {len(v)} values, {next(iter(spec.x))} {len(x)}: must be equal"
            )
    kinds = tuple(c for c in spec.channels for _ in range(len(x)))
    return {next(iter(spec.x)): np.tile(x, len(rest))}, np.concatenate(rest), kinds


def data_set(
    kind: str,
    columns: Mapping[str, Any],
    *,
    y: Any = None,
    weight: float = 1.0,
    label: str = "",
    kinds: Sequence[str] = (),
    options: Mapping[str, Any] | None = None,
    where: str = "data",
) -> DataSet:
    """A checked :class:`DataSet` of ``kind`` from SI arrays: ``columns`` holds the kind's ``x`` column(s)
    and, unless ``y`` is given, its measured column (e.g. ``{"deflection": [...], "force": [...]}``).

    Raises
    ------
    ParameterError
        An unknown kind, a missing or extra column, columns of different lengths, no points, a value that is
        not finite, a wave number that is not an integer >= 0, or a weight that is not > 0.
    """
    if kind not in DATA_KINDS:
        raise ParameterError(f"{where}: kind = {show_value(kind)}: unknown (kinds: {', '.join(DATA_KINDS)})")
    spec = DATA_KINDS[kind]
    yname, yunit = spec.y
    if spec.channels:
        columns, y, kinds = _channels(spec, columns, where)
    y = columns.get(yname) if y is None else y
    if y is None:
        raise ParameterError(f"{where}: no column {yname} ({yunit}) (a {kind} data set needs it)")
    present = [c for c in spec.x if c in columns and columns[c] is not None]
    if not present or (len(present) > 1 and spec.one_of) or (not spec.one_of and len(present) < len(spec.x)):
        need = " or ".join if spec.one_of else ", ".join
        units = need([f"{c} ({u})" for c, u in spec.x.items()])
        raise ParameterError(f"{where}: {kind} needs the column{'s' if not spec.one_of else ''} {units} and {yname}")
    try:
        x = {c: np.asarray(columns[c], dtype=float).reshape(-1) for c in present}
        yv = np.asarray(y, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ParameterError(f"{where}: {kind} columns must be numbers") from None
    for name, v in {**x, yname: yv}.items():
        if len(v) != len(yv):
            raise ParameterError(f"{where}: column {name} has {len(v)} values, {yname} {len(yv)}: must be equal")
        if not np.all(np.isfinite(v)):
            raise ParameterError(f"{where}: column {name} has a value that is not finite")
    if len(yv) == 0:
        raise ParameterError(f"{where}: no data points")
    if spec.relative and not np.all(yv > 0):
        bad = float(yv[np.argmax(~(yv > 0))])
        raise ParameterError(
            f"{where}: {yname} = {bad:g} {yunit}: measured values must be > 0 (residuals are relative)"
        )
    if "n" in x and not (np.all(x["n"] >= 0) and np.all(x["n"] == np.round(x["n"]))):
        raise ParameterError(f"{where}: column n = {show_value(x['n'].tolist())}: wave numbers must be integers >= 0")
    if "time" in x and not (
        np.all(x["time"] >= 0) and np.all(np.diff(x["time"][: len(yv) // max(len(spec.channels), 1)]) > 0)
    ):
        raise ParameterError(f"{where}: column time must be >= 0 and increasing (s from the start of the roll)")
    for name in ("deflection", "load"):
        if name in x and not np.all(x[name] > 0):
            raise ParameterError(f"{where}: column {name} has a value <= 0: deflections and loads must be > 0")
    weight = check_weight(weight, where)
    if kind == "cleat":
        missing = [k for k in CLEAT_OPTIONS[:3] if k not in (options or {})]
        if missing:
            raise ParameterError(
                f"{where}: a cleat data set needs its roll's {missing[0]} (speed m/s, deflection m, cleat)"
            )
    kinds = tuple(kinds)
    if kinds and len(kinds) != len(yv):
        raise ParameterError(f"{where}: column kind has {len(kinds)} values, {yname} {len(yv)}: must be equal")
    return DataSet(kind=kind, x=x, y=yv, weight=weight, label=label or kind, kinds=kinds,
                   options=dict(options or {}))  # fmt: skip


def check_weight(weight: Any, where: str) -> float:
    """A data set's ``weight`` as a float, or the error naming it: it must be a number (not a bool), > 0 and
    finite."""
    if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not 0 < weight < math.inf:
        raise ParameterError(f"{where}: weight = {show_value(weight)}: must be a number > 0")
    return float(weight)
