"""Roads defined by samples: piecewise-linear heights through (x, z) points, docs/model.md §8-§9.

:class:`Profile` takes the samples themselves or a delimited text file (:func:`read_profile_csv`);
:class:`SampledRoad` is the behaviour it shares with the generated (:class:`~ringtire.roads.ISO8608Road`)
and the OpenCRG (:class:`~ringtire.roads.CRGRoad`) roads. Between samples such a road is a straight line,
so the ray search of :mod:`~ringtire.roads.geometry` finds its hits exactly.
"""

from __future__ import annotations

import copy
import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ParameterError
from ..params import spec
from .files import MAX_ROWS, check_bounds, read_road_text
from .profiles import PiecewiseLinear, as_floats, check_integer, check_shift, describe_fields, validate_fields

__all__ = ["Profile", "SampledRoad", "Samples", "check_samples", "read_profile_csv", "LENGTH_UNITS"]

FloatArray = NDArray[np.float64]

#: Length units accepted for the columns of a CSV profile, in metres.
LENGTH_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "in": 0.0254, "ft": 0.3048}


def _moved(obj: Any, name: str, value: float) -> Any:
    """A copy of a validated road with one scalar field changed, without re-reading or regenerating its data."""
    new = copy.copy(obj)
    object.__setattr__(new, name, value)
    return new


class Samples:
    """A piecewise-linear profile through (x, z) samples, held at the end values outside (or periodic)."""

    __slots__ = ("x", "z", "period", "_xc", "_zc")

    def __init__(self, x: FloatArray, z: FloatArray, period: float | None = None) -> None:
        self.x, self.z, self.period = x, z, period
        for a in (x, z):
            a.flags.writeable = False
        if period is not None:  # one period closed by the first sample again (np.interp(period=) re-sorts per call)
            self._xc, self._zc = np.append(x, x[0] + period), np.append(z, z[0])

    def elevation(self, x: FloatArray) -> FloatArray:
        if self.period is None:
            return np.interp(x, self.x, self.z)
        return np.interp(self.x[0] + np.mod(x - self.x[0], self.period), self._xc, self._zc)

    def breakpoints(self, lo: float, hi: float) -> FloatArray:
        if self.period is None:
            return self.x[np.searchsorted(self.x, lo, "left") : np.searchsorted(self.x, hi, "right")]
        # periodic: the samples repeat every period
        k0, k1 = math.floor((lo - self.x[0]) / self.period), math.floor((hi - self.x[0]) / self.period)
        xs = (np.arange(k0, k1 + 1)[:, None] * self.period + self.x[None, :]).ravel()
        return xs[(xs >= lo) & (xs <= hi)]


def check_samples(x: Any, z: Any, where: str) -> tuple[FloatArray, FloatArray]:
    """x, z as float arrays: 1-D, equal length >= 2, finite, within the bounds of :mod:`~ringtire.roads.files`
    (|z| <= 10 m), x strictly increasing."""
    try:
        xa, za = np.array(x, dtype=float), np.array(z, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{where}: x and z must be sequences of numbers (m)") from None
    if xa.ndim != 1 or xa.shape != za.shape or xa.size < 2:
        raise ParameterError(
            f"{where}: x and z (m) need equal 1-D shapes with >= 2 samples, got {xa.shape}, {za.shape}"
        )
    for name, a in (("x", xa), ("z", za)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise ParameterError(f"{where}.{name}[{bad[0]}] = {float(a[bad[0]])!r} m: must be finite")
    check_bounds(xa, za, where)
    dec = np.flatnonzero(np.diff(xa) <= 0)
    if dec.size:
        i = dec[0] + 1
        raise ParameterError(
            f"{where}.x[{i}] = {float(xa[i])!r} m: must be > x[{i - 1}] = {float(xa[i - 1])!r} m "
            "(x must increase strictly)"
        )
    return xa, za


_SPLIT = re.compile(r"\s*[,;\t]\s*|\s+")


def _tokens(line: str, delimiter: str | None) -> list[str]:
    text = line.strip()
    if delimiter is None:
        return _SPLIT.split(text)
    return [t.strip() for t in text.split(delimiter)]


def _number(token: str) -> float | None:
    try:
        return float(token)
    except ValueError:
        return None


def read_profile_csv(
    path: str | os.PathLike[str],
    *,
    x_column: int = 0,
    z_column: int = 1,
    delimiter: str | None = None,
    skip_header: int | None = None,
    unit: str = "m",
) -> tuple[FloatArray, FloatArray]:
    """Samples (x, z) [m] of a road profile from a delimited text file.

    Columns count from 0, and x and z are two different columns. Blank lines and lines starting with ``#``
    are ignored. The file is bounded (:mod:`~ringtire.roads.files`): at most 64 MiB and 1,000,000 data
    lines, heights within ±10 m of the road plane. ``delimiter=None``
    splits on commas, semicolons, tabs or runs of spaces. ``skip_header=None`` skips leading lines in which
    no field is a number (column titles); an integer skips that many lines at the top of the file.

    Raises
    ------
    ParameterError
        Naming the file and the line, for a file that cannot be read or is too large, one column for both
        x and z, a field that is not a number, a line with too few columns, a non-finite value, a height
        beyond ±10 m, x that does not increase strictly, too many or fewer than two samples.
    """
    name = os.fspath(path)
    if unit not in LENGTH_UNITS:
        raise ParameterError(f"{name}: unit = {unit!r}: must be one of {', '.join(map(repr, LENGTH_UNITS))}")
    scale = LENGTH_UNITS[unit]
    if x_column == z_column:
        raise ParameterError(
            f"{name}: x_column = z_column = {x_column}: a road profile needs two columns, x and z (columns count from 0)"
        )
    lines = read_road_text(name, "road profile").splitlines()
    need = max(x_column, z_column) + 1
    xs: list[float] = []
    zs: list[float] = []
    rows: list[int] = []
    start = skip_header or 0
    in_header = skip_header is None
    for number, line in enumerate(lines[start:], start=start + 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        tokens = _tokens(text, delimiter)
        if in_header:
            if all(_number(t) is None for t in tokens):
                continue
            in_header = False
        where = f"{name} line {number}"
        if len(tokens) < need:
            raise ParameterError(
                f"{where}: {len(tokens)} field(s) {text!r}; x_column = {x_column}, z_column = {z_column} need "
                f"at least {need} (columns count from 0)"
            )
        values = []
        for label, col in (("x", x_column), ("z", z_column)):
            v = _number(tokens[col])
            if v is None:
                raise ParameterError(f"{where}: {label} = {tokens[col]!r} (column {col}) is not a number")
            if not math.isfinite(v):
                raise ParameterError(f"{where}: {label} = {tokens[col]!r} (column {col}) must be finite")
            values.append(v * scale)
        if xs and not (values[0] > xs[-1]):
            raise ParameterError(
                f"{where}: x = {tokens[x_column]} {unit} is not greater than x = {xs[-1] / scale!r} {unit} on line "
                f"{rows[-1]} (x must increase strictly)"
            )
        xs.append(values[0])
        zs.append(values[1])
        rows.append(number)
        if len(xs) > MAX_ROWS:
            raise ParameterError(f"{where}: more than {MAX_ROWS} data lines: road profiles are limited to {MAX_ROWS}")
    if len(xs) < 2:
        raise ParameterError(f"{name}: found {len(xs)} data line(s); a road profile needs at least 2 samples (x, z)")
    xa, za = np.array(xs), np.array(zs)
    try:
        check_bounds(xa, za, name)
    except ParameterError as err:  # name the line of the sample
        i = int(str(err).split("sample ", 1)[1].split(":", 1)[0])
        raise ParameterError(str(err).replace(f"{name}: sample {i}", f"{name} line {rows[i]}")) from None
    return xa, za


class SampledRoad(PiecewiseLinear):
    """Behaviour shared by roads defined by samples (``_samples``: a :class:`Samples`) and an offset field.

    Profile, OpenCRG and ISO 8608 roads are piecewise linear between their samples; ``_offset_field`` names
    the dataclass field that places the samples along x (η(x) = η_samples(x − offset)).
    """

    _offset_field: ClassVar[str] = "position"
    #: The road's ``type`` name (as in :meth:`describe` and case files).
    _kind: ClassVar[str]
    _samples: Samples

    @property
    def _shift(self) -> float:
        return float(getattr(self, self._offset_field))

    @property
    def samples(self) -> tuple[FloatArray, FloatArray]:
        """The samples (x, z) [m] as read-only arrays, before the offset."""
        return self._samples.x, self._samples.z

    def elevation(self, x: ArrayLike) -> FloatArray:
        return self._samples.elevation(as_floats(x) - self._shift)

    @property
    def max_height(self) -> float:
        return float(self._samples.z.max())

    @property
    def min_height(self) -> float:
        return float(self._samples.z.min())

    def shifted(self, dx: float) -> Any:
        return _moved(self, self._offset_field, self._shift + check_shift(dx))

    def breakpoints(self, lo: float, hi: float) -> FloatArray:
        return self._samples.breakpoints(lo - self._shift, hi - self._shift) + self._shift

    @property
    def label(self) -> str:
        return f"{self._kind} road"


@dataclass(frozen=True, kw_only=True)
class Profile(SampledRoad):
    """A road from sampled heights: linear interpolation, held at the end heights outside the samples.

    Give either the samples ``x``, ``z`` [m] (x strictly increasing) or a ``file`` with the CSV options of
    :meth:`from_csv` (then :meth:`describe` stores the file, not the samples). ``offset`` moves the
    samples forward: η(x) = z(x − offset). Outside [x_0, x_{n−1}] (shifted by ``offset``) the road is flat at
    z_0 before and z_{n−1} after.
    """

    x: tuple[float, ...] | None = field(default=None, metadata={**spec("m", optional=True), "array": True})
    z: tuple[float, ...] | None = field(default=None, metadata={**spec("m", optional=True), "array": True})
    file: str | None = field(default=None)
    x_column: int = field(default=0, metadata={**spec("-", ge=0), "integer": True})
    z_column: int = field(default=1, metadata={**spec("-", ge=0), "integer": True})
    delimiter: str | None = field(default=None)
    skip_header: int | None = field(default=None, metadata={**spec("-", ge=0, optional=True), "integer": True})
    unit: str = field(default="m", metadata=spec("-", choices=tuple(LENGTH_UNITS)))
    offset: float = field(default=0.0, metadata=spec("m"))
    _samples: Samples = field(init=False, repr=False, compare=False)
    _offset_field: ClassVar[str] = "offset"
    _kind: ClassVar[str] = "profile"

    def __post_init__(self) -> None:
        validate_fields(self)
        for name in ("x_column", "z_column", "skip_header"):
            check_integer(self, name)
        if self.file is not None:
            if self.x is not None or self.z is not None:
                raise ParameterError("Profile: give either the samples x, z (m) or a file, not both")
            if not isinstance(self.file, (str, os.PathLike)):
                raise ParameterError(f"Profile.file = {self.file!r}: must be a file name")
            object.__setattr__(self, "file", os.fspath(self.file))
            if self.delimiter is not None and not (isinstance(self.delimiter, str) and self.delimiter):
                raise ParameterError(f"Profile.delimiter = {self.delimiter!r}: must be a non-empty string or None")
            xa, za = read_profile_csv(
                self.file,
                x_column=self.x_column,
                z_column=self.z_column,
                delimiter=self.delimiter,
                skip_header=self.skip_header,
                unit=self.unit,
            )
        else:
            if self.x is None or self.z is None:
                raise ParameterError("Profile: give the samples x and z (m), or a file")
            xa, za = check_samples(self.x, self.z, "Profile")
            object.__setattr__(self, "x", tuple(xa.tolist()))
            object.__setattr__(self, "z", tuple(za.tolist()))
        object.__setattr__(self, "_samples", Samples(xa, za))

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], **options: Any) -> Profile:
        """A profile read from a delimited text file: ``Profile(file=path, **options)``, ``options`` being its
        CSV fields (``x_column``, ``z_column``, ``delimiter``, ``skip_header``, ``unit``, with their defaults)
        and ``offset`` (see :func:`read_profile_csv` for the format and errors)."""
        return cls(file=os.fspath(path), **options)

    def describe(self) -> dict[str, Any]:
        out = describe_fields(self, self._kind)
        if self.file is None:  # the CSV options mean nothing without a file
            for key in ("x_column", "z_column", "skip_header", "unit", "delimiter"):
                out.pop(key, None)
        return out
