"""A study file (TOML): the base case, what varies and how, which outputs to keep, and targets.

.. code-block:: toml

    base = "../cases/contact_flat_collapsible.toml"   # a case file, relative to this file
    [sample]
    method = "grid"            # grid | lhs | sobol | random
    points = 4096              # designs of a sampled study (lhs, sobol, random)
    seed = 1                   # of the sampled methods
    [vary]                     # dotted case keys: a list of values, or a range with units
    "foundation.k_r" = { from = "5e4", to = "5e5", scale = "log", points = 64 }   # points: grid only
    "ring.thickness" = { from = "15 mm", to = "30 mm", points = 32 }
    "foundation.kind" = ["linear", "collapsible"]
    [outputs]
    keys = ["vertical_stiffness", "contact_length", "frequencies", "mass"]
    load = "3 kN"              # the operating point of the load outputs
    modes = 6                  # frequencies: the lowest natural frequency at each n = 0..modes
    [targets]                  # optional: see ringtire.study.targets
    vertical_stiffness = "200 kN/m"
    peak_pressure = { max = "250 kPa" }
    mass = "min"

:func:`read_study` checks everything before a design is solved: an unknown dotted key, a range whose units
do not fit the key, ``from > to``, zero points, an unknown output, a target on an output not computed, and
the range ends and list values themselves (each is put into the base case and read as a case). Every error
is one :class:`~ringtire.ParameterError` line naming the file, the key, the value and the rule.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import math
import stat
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..io.case_keys import DottedKey, KeyedCases, case_part, split_key
from ..io.case_reading import parse_case
from ..io.case_schema import SCHEMA, field_specs
from ..io.units import show_key, show_value, to_si
from .outputs import OUTPUTS, check_outputs_fit
from .targets import Target, parse_targets

__all__ = ["Axis", "Study", "read_study", "parse_study", "METHODS", "SCALES", "DEFAULT_MODES", "DEFAULT_SEED"]

#: Sampling methods: a full factorial grid, or sampled designs (scipy.stats.qmc).
METHODS = ("grid", "lhs", "sobol", "random")
#: How a range is spaced: evenly, or evenly in its logarithm.
SCALES = ("linear", "log")
#: Highest wave number n of the ``frequencies`` output without ``[outputs] modes``.
DEFAULT_MODES = 6
#: Seed of the sampled methods without ``[sample] seed``.
DEFAULT_SEED = 1
#: Most designs of one study (a 10^7-design study of 8 outputs is ~1 GB of results).
MAX_DESIGNS = 10_000_000

_TOP_KEYS = ("base", "sample", "vary", "outputs", "targets")
_SAMPLE_KEYS = ("method", "points", "seed")
_RANGE_KEYS = ("from", "to", "scale", "points")
_OUTPUT_KEYS = ("keys", "load", "modes")


@dataclass(frozen=True)
class Axis(DottedKey):
    """One varied case key.

    ``key`` is dotted (``"ring.thickness"``); ``unit`` its SI unit (``""`` for a choice). A list axis has
    ``values`` (SI numbers or choices); a range axis has ``low``, ``high`` (SI), ``scale`` and, for a grid,
    ``points``. ``integer`` keys (``solver.harmonics``) take rounded values.
    """

    key: str
    unit: str
    values: tuple[Any, ...] | None = None
    low: float = math.nan
    high: float = math.nan
    scale: str = "linear"
    points: int | None = None
    integer: bool = False

    @property
    def is_range(self) -> bool:
        return self.values is None

    @property
    def numeric(self) -> bool:
        """A range, or a list of numbers (not of choices)."""
        return self.values is None or all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in self.values)

    def grid_values(self) -> np.ndarray:
        """The values of this axis in a grid study (a list axis: its values, in order)."""
        if self.values is not None:
            return np.array(self.values, dtype=object if not self.numeric else float)
        n = int(self.points or 0)
        values = np.geomspace(self.low, self.high, n) if self.scale == "log" else np.linspace(self.low, self.high, n)
        return np.round(values) if self.integer else values

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Values for points ``u`` of the unit interval (a sampled study): a range mapped linearly (or in its
        logarithm), a list by equal shares."""
        if self.values is not None:
            idx = np.minimum((u * len(self.values)).astype(int), len(self.values) - 1)
            return np.array(self.values, dtype=object if not self.numeric else float)[idx]
        if self.scale == "log":
            values = np.exp(np.log(self.low) + u * (np.log(self.high) - np.log(self.low)))
        else:
            values = self.low + u * (self.high - self.low)
        return np.round(values) if self.integer else values


@dataclass(frozen=True)
class Study:
    """A validated study: the base case (its TOML structure and text), the axes, the sampling, the outputs.

    ``source`` names the study file in messages; ``text`` is its TOML text and ``base_text`` the base case's
    (both are stored in the results). ``load`` [N] is the operating point of the load outputs, ``modes`` the
    highest n of ``frequencies``, ``load_scale`` the factor applied to the base case's ``[[loads]]`` for the
    static load outputs (a case without ``[tread]``; 1 otherwise).
    """

    source: str
    text: str
    base: str
    base_text: str
    base_data: Mapping[str, Any]
    base_folder: str
    method: str
    points: int
    seed: int
    axes: tuple[Axis, ...]
    outputs: tuple[str, ...]
    load: float | None = None
    modes: int = DEFAULT_MODES
    targets: tuple[Target, ...] = ()
    contact: bool = False
    load_scale: float = 1.0

    @property
    def sampled(self) -> bool:
        return self.method != "grid"

    @property
    def shape(self) -> tuple[int, ...]:
        """Designs per axis of a grid; ``(points,)`` for a sampled study."""
        if self.sampled:
            return (self.points,)
        return tuple(len(a.grid_values()) for a in self.axes)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape)) if self.shape else 1

    def fingerprint(self) -> str:
        """A digest of what decides the results (the study's and the base case's text, the outputs): a resumed
        store must have the same."""
        payload = json.dumps(
            {"study": self.text, "base": self.base_text, "outputs": list(self.outputs), "method": self.method,
             "points": self.points}
        )  # fmt: skip
        return hashlib.sha256(payload.encode()).hexdigest()[:16]

    def case_data(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The base case's TOML structure with the varied keys set to ``values`` (SI numbers or choices)."""
        data = copy.deepcopy(dict(self.base_data))
        integers = {a.key for a in self.axes if a.integer}
        for key, value in values.items():
            section, name = split_key(key)
            value = _plain(value)
            data.setdefault(section, {})
            data[section][name] = int(value) if key in integers else value
        return data

    def case(self, values: Mapping[str, Any]) -> Any:
        """The :class:`~ringtire.io.config.Case` of one design.

        The base case is read once; a design replaces the varied fields of its parts (``dataclasses.replace``:
        each part validates itself as when it is read, and so does the tire; a cleat is checked against the
        new tire). Keys that a case file converts by more than their unit (file names, lists, alternatives)
        and sections the base case lacks go through :func:`~ringtire.io.case_reading.parse_case` with the
        values put into the base case's tables, as :meth:`parse` does.
        """
        return self.case_maker({k: [v] for k, v in values.items()})(0)

    def case_maker(self, designs: Mapping[str, np.ndarray]) -> Callable[[int], Any]:
        """``make(i)``: the case of design ``i`` of ``designs`` (the varied values by key, sequences), that is
        ``self.case({k: v[i] for k, v in designs.items()})``, with what all the designs share done once: their
        values read as the fields take them (Python numbers, integers for an integer axis), the base case's
        fields looked up (:class:`~ringtire.io.case_keys.KeyedCases`). A design's error names the study's base
        case and the design's values."""
        keys = list(designs)
        if not self.replaceable:
            return lambda i: self.parse({k: designs[k][i] for k in keys})
        integers = {a.key for a in self.axes if a.integer}
        plain = [[_plain(v) for v in np.asarray(designs[k]).tolist()] for k in keys]
        given = [[int(v) for v in col] if k in integers else col for k, col in zip(keys, plain, strict=True)]
        rows = list(zip(*given, strict=True))  # each design's values, in the order of keys
        build = KeyedCases(self.base_case, keys)

        def make(i: int) -> Any:
            try:
                return build(rows[i] if given else ())
            except ParameterError as err:
                label = self.label({k: col[i] for k, col in zip(keys, plain, strict=True)})
                raise ParameterError(f"{self.base} ({label}): {err}") from None

        return make

    def parse(self, values: Mapping[str, Any]) -> Any:
        """The case of one design read from the base case's tables with the varied keys set (as a file)."""
        return parse_case(self.case_data(values), source=f"{self.base} ({self.label(values)})", base=self.base_folder)

    @staticmethod
    def label(values: Mapping[str, Any]) -> str:
        return ", ".join(f"{k} = {show_value(_plain(v))}" for k, v in values.items())

    @functools.cached_property
    def base_case(self) -> Any:
        """The base case, read once."""
        return parse_case(self.base_data, source=self.base, base=self.base_folder)

    @functools.cached_property
    def replaceable(self) -> bool:
        """Whether every varied key is a plain field of a part the base case has (see :meth:`case`)."""
        case = self.base_case
        for a in self.axes:
            part = case_part(case, a.section)
            if part is None or not hasattr(part, "__dataclass_fields__") or a.name not in part.__dataclass_fields__:
                return False
            meta = field_specs(type(part)).get(a.name, {})
            if meta.get("or") or meta.get("path") or meta.get("array") or meta.get("text") or meta.get("defaults"):
                return False  # converted by more than a unit, or setting another field's default: read as a file
        return True


def _plain(value: Any) -> Any:
    """A numpy scalar as the Python value a case file holds."""
    return value.item() if isinstance(value, np.generic) else value


def read_study(path: str | Path) -> Study:
    """Read and check a study file (see the module docstring).

    Raises
    ------
    ParameterError
        Anything wrong in the study file or its base case, one line naming the file and the key.
    OSError
        The study file or its base case cannot be read.
    """
    path = Path(path)
    text = _read_text(path, "a study file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{path}: not valid TOML: {err}") from None
    return parse_study(data, source=str(path), folder=path.parent, text=text)


#: Largest study or base case file read [bytes] (the largest example case is ~2 KB).
MAX_FILE_BYTES = 16 * 2**20


def _read_text(path: Path, what: str) -> str:
    """The UTF-8 text of a study or base case file; a folder, device or pipe, or a file beyond
    :data:`MAX_FILE_BYTES`, is refused before it is read (OSError for a missing file)."""
    info = path.stat()
    if not stat.S_ISREG(info.st_mode):
        raise ParameterError(f"{path}: not a regular file ({what} must be a TOML file)")
    if info.st_size > MAX_FILE_BYTES:
        raise ParameterError(
            f"{path}: {info.st_size / 2**20:.0f} MiB: {what} is limited to {MAX_FILE_BYTES // 2**20} MiB"
        )
    try:
        return path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ParameterError(f"{path}: not a UTF-8 TOML file ({what})") from None


def _table(data: Mapping[str, Any], key: str, where: str, allowed: Sequence[str]) -> Mapping[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, Mapping):
        raise ParameterError(f"{where}: [{key}] must be a table, got {show_value(value)}")
    unknown = [k for k in value if k not in allowed]
    if unknown and allowed:
        raise ParameterError(
            f"{where}: [{key}] unknown key {show_key(unknown[0])} (allowed keys: {', '.join(allowed)})"
        )
    return value


def parse_study(data: Mapping[str, Any], *, source: str, folder: str | Path, text: str = "") -> Study:
    """Check a study's TOML structure (``folder``: where its base case is looked up) → :class:`Study`."""
    unknown = [k for k in data if k not in _TOP_KEYS]
    if unknown:
        raise ParameterError(f"{source}: unknown key {show_key(unknown[0])} (allowed: {', '.join(_TOP_KEYS)})")
    base = data.get("base")
    if not isinstance(base, str) or not base:
        raise ParameterError(f'{source}: base = {show_value(base)}: expected the file name of a case, e.g. "case.toml"')
    base_path = Path(folder) / base
    if not base_path.exists():
        raise ParameterError(f"{source}: base = {show_value(base)}: no such file ({base_path})")
    base_text = _read_text(base_path, "the base case")
    try:
        base_data = tomllib.loads(base_text)
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{base_path}: not valid TOML: {err}") from None
    base_case = parse_case(base_data, source=str(base_path), base=base_path.parent)

    sample = _table(data, "sample", source, _SAMPLE_KEYS)
    method = sample.get("method", "grid")
    if method not in METHODS:
        raise ParameterError(f"{source}: [sample] method = {show_value(method)}: must be one of {', '.join(METHODS)}")
    seed = sample.get("seed", DEFAULT_SEED)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError(f"{source}: [sample] seed = {show_value(seed)}: must be an integer >= 0")
    points = sample.get("points")
    if method != "grid":
        points = _count(points, f"{source}: [sample] points", f"the number of designs of a {method} study")

    vary = _table(data, "vary", source, ())
    if not vary:
        raise ParameterError(f"{source}: [vary] is empty: give at least one dotted case key to vary")
    axes = tuple(_axis(key, spec, base_data, source, method) for key, spec in vary.items())
    study = Study(
        source=source, text=text, base=str(base_path), base_text=base_text, base_data=base_data,
        base_folder=str(base_path.parent), method=method, points=int(points or 0), seed=int(seed), axes=axes,
        outputs=(),
    )  # fmt: skip
    if study.size > MAX_DESIGNS:
        raise ParameterError(f"{source}: {study.size} designs: more than the {MAX_DESIGNS} a study holds")
    for axis in axes:  # each range end and list value must make a valid case
        for value in axis.values if axis.values is not None else (axis.low, axis.high):
            study.case({axis.key: value})

    outputs = _table(data, "outputs", source, _OUTPUT_KEYS)
    keys = outputs.get("keys", list(OUTPUTS))
    if not isinstance(keys, list) or not keys or not all(isinstance(k, str) for k in keys):
        raise ParameterError(f"{source}: [outputs] keys = {show_value(keys)}: expected a list of output names")
    bad = [k for k in keys if k not in OUTPUTS]
    if bad:
        raise ParameterError(
            f"{source}: [outputs] keys: unknown output {show_value(bad[0])} (known: {', '.join(OUTPUTS)})"
        )
    load = outputs.get("load")
    load = None if load is None else to_si(load, "N", where=f"{source}: [outputs] load")
    if load is not None and not load > 0:
        raise ParameterError(f"{source}: [outputs] load = {load:g} N: must be > 0 (a vertical load carried)")
    modes = outputs.get("modes", DEFAULT_MODES)
    if isinstance(modes, bool) or not isinstance(modes, int) or not 1 <= modes <= 1000:
        raise ParameterError(f"{source}: [outputs] modes = {show_value(modes)}: must be an integer in 1..1000")
    keys = tuple(dict.fromkeys(keys))
    contact, scale = check_outputs_fit(
        keys, base_case, load, varied={a.key for a in axes}, where=f"{source}: [outputs]"
    )
    targets = parse_targets(_table(data, "targets", source, ()), keys, where=f"{source}: [targets]")
    return Study(
        source=source, text=text, base=str(base_path), base_text=base_text, base_data=base_data,
        base_folder=str(base_path.parent), method=method, points=int(points or 0), seed=int(seed), axes=axes,
        outputs=keys, load=load, modes=modes, targets=targets, contact=contact, load_scale=scale,
    )  # fmt: skip


def _quantity(value: Any, unit: str, *, where: str) -> float:
    """A number of a study file in ``unit``: a number or a string with units, as in a case file, and also a
    number written as a string without a unit (``"5e4"``), taken as SI like a plain number."""
    if isinstance(value, str):
        try:
            return to_si(float(value), unit, where=where)
        except ValueError:
            pass
    return to_si(value, unit, where=where)


def _count(value: Any, where: str, what: str) -> int:
    if value is None:
        raise ParameterError(f"{where} is missing: give {what}")
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParameterError(f"{where} = {show_value(value)}: expected an integer, {what}")
    if value < 1:
        raise ParameterError(f"{where} = {value}: must be >= 1 ({what})")
    return int(value)


def _section_class(section: str, base_data: Mapping[str, Any], where: str) -> type:
    """The dataclass a section of the base case builds (a section with variants: by the base's ``type``)."""
    known = {s.key: s for s in SCHEMA if not s.many}
    if section not in known:
        raise ParameterError(f"{where}: unknown section {show_key(section)} (varied sections: {', '.join(known)})")
    classes = known[section].classes
    if isinstance(classes, type):
        return classes
    kind = base_data.get(section, {}).get("type") if isinstance(base_data.get(section), Mapping) else None
    if kind not in classes:
        raise ParameterError(f"{where}: the base case has no [{section}] type to vary a key of")
    return classes[kind]


def _axis(key: Any, spec: Any, base_data: Mapping[str, Any], source: str, method: str) -> Axis:
    """One ``[vary]`` entry → :class:`Axis`, its key and units checked against the case schema."""
    where = f"{source}: [vary] {show_key(key)}"
    if not isinstance(key, str) or key.count(".") != 1:
        raise ParameterError(f'{where}: expected a dotted case key "section.key", e.g. "ring.thickness"')
    section, name = key.split(".")
    specs = field_specs(_section_class(section, base_data, where))
    if section == "tread" and "tread" not in base_data:
        raise ParameterError(f"{where}: the base case has no [tread] section to vary")
    if name not in specs or name == "type":
        raise ParameterError(f"{where}: unknown key {show_key(name)} of [{section}] (keys: {', '.join(specs)})")
    meta = specs[name]
    unit, integer, choices = meta.get("unit") or "", bool(meta.get("integer")), meta.get("choices")
    if choices is not None:
        unit = ""
    if isinstance(spec, list):
        if not spec:
            raise ParameterError(f"{where} = []: zero points (give at least one value)")
        values = tuple(
            v if (choices is not None or isinstance(v, bool)) else _quantity(v, unit, where=where) for v in spec
        )
        if integer and not all(float(v).is_integer() for v in values):
            raise ParameterError(f"{where} = {show_value(spec)}: expected integers")
        return Axis(key=key, unit=unit, values=tuple(int(v) if integer else v for v in values), integer=integer)
    if not isinstance(spec, Mapping):
        raise ParameterError(f"{where} = {show_value(spec)}: expected a list or a range {{ from = ..., to = ... }}")
    if choices is not None:
        raise ParameterError(f"{where}: a choice ({', '.join(map(repr, choices))}): give a list, not a range")
    bad = [k for k in spec if k not in _RANGE_KEYS]
    if bad:
        raise ParameterError(f"{where}: unknown key {show_key(bad[0])} of a range (keys: {', '.join(_RANGE_KEYS)})")
    for k in ("from", "to"):
        if k not in spec:
            raise ParameterError(f"{where}: a range needs {k} (in {unit or 'no unit'})")
    low = _quantity(spec["from"], unit, where=f"{where} from")
    high = _quantity(spec["to"], unit, where=f"{where} to")
    if low > high:
        raise ParameterError(f"{where}: from = {low:g} {unit} > to = {high:g} {unit}: from must be <= to")
    scale = spec.get("scale", "linear")
    if scale not in SCALES:
        raise ParameterError(f"{where} scale = {show_value(scale)}: must be one of {', '.join(SCALES)}")
    if scale == "log" and not low > 0:
        raise ParameterError(f'{where}: scale = "log" needs from > 0, got {low:g} {unit}')
    points = spec.get("points")
    if method == "grid" or points is not None:
        points = _count(points, f"{where} points", "the grid points of this axis")
    return Axis(key=key, unit=unit, low=low, high=high, scale=scale, points=points, integer=integer)
