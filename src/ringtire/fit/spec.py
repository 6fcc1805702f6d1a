"""A fit file (TOML): the base case, the parameters to fit and their bounds, and the data sets.

.. code-block:: toml

    base = "my_tire.toml"                     # a case file, relative to this file
    [fit]
    parameters = ["foundation.k_r", "foundation.k_theta", "ring.E_theta", "tread.modulus"]
    method = "least_squares"                  # scipy.optimize.least_squares, trust-region reflective
    starts = 3                                # local fits of the multi-start (1: from the base case only)
    max_evaluations = 100                     # residual evaluations per local fit
    seed = 0                                  # of the screened starting points
    [fit.bounds]                              # optional; defaults from each parameter's own rules
    "foundation.k_r" = ["1e4", "1e7"]         # numbers (SI) or strings with units
    [[data]]
    kind = "stiffness"                        # stiffness | frequencies | contact_length | cleat
    file = "plate.csv"                        # relative to this file; units in the header allowed
    weight = 1.0                              # relative weight of this data set
    [[data]]
    kind = "cleat"                            # a rolling cleat test: columns time (s), force_x, force_z (N)
    file = "cleat_30kmh.csv"
    speed = "30 km/h"                         # the roll: speed, deflection, the cleat; optional start
    deflection = "20 mm"                      # (the road shift at t = 0, default: the roll's), step (s),
    cleat = { shape = "rectangular", height = "10 mm", width = "20 mm" }   # harmonics (default 32)

Every error is one :class:`~ringtire.ParameterError` line naming the file and the key.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..exceptions import ParameterError
from ..io.case_reading import parse_case
from ..io.units import show_key, show_value, to_si
from .data import DATA_KINDS, DataSet, check_weight, read_table
from .model import make_parameter
from .solve import DEFAULT_STARTS, MAX_EVALUATIONS

__all__ = ["FitSpec", "read_fit", "METHODS", "PLANNED_KINDS"]

#: Fitting methods: scipy.optimize.least_squares with the trust-region reflective algorithm.
METHODS = ("least_squares",)
#: Data kinds of the issue that this version does not fit yet (refused with a one-line message).
PLANNED_KINDS: tuple[str, ...] = ()
_TOP_KEYS = ("base", "fit", "data")
_FIT_KEYS = ("parameters", "method", "bounds", "starts", "max_evaluations", "seed")
_DATA_KEYS = ("kind", "file", "weight", "label")
#: The keys of a cleat test's [[data]] table, with their SI units ("" for the cleat's table, "int" harmonics).
_CLEAT_KEYS = {"speed": "m/s", "deflection": "m", "cleat": "", "start": "m", "step": "s", "harmonics": "int"}
_CLEAT_FIELDS = {"height": "m", "width": "m", "bevel": "m", "position": "m"}


@dataclass(frozen=True, eq=False)
class FitSpec:
    """A checked fit file: its source, the base case (its path, TOML structure and Case), the parameters,
    their bounds (SI), the data sets and the options of :func:`~ringtire.fit.fit`."""

    source: str
    base: str
    base_data: Mapping[str, Any]
    case: Any
    parameters: tuple[str, ...]
    bounds: Mapping[str, tuple[float, float]]
    data: tuple[DataSet, ...]
    starts: int = DEFAULT_STARTS
    max_evaluations: int = MAX_EVALUATIONS
    seed: int = 0

    def run(self) -> Any:
        """Fit it: :func:`~ringtire.fit.fit` with this file's parameters, bounds, data and options."""
        from .solve import fit

        return fit(self.case, self.parameters, self.data, bounds=self.bounds, starts=self.starts,
                   max_evaluations=self.max_evaluations, seed=self.seed, where=self.source)  # fmt: skip


def _toml(path: Path, what: str) -> tuple[str, dict[str, Any]]:
    if not path.is_file():
        raise ParameterError(f"{path}: no such file ({what})")
    try:
        text = path.read_bytes().decode("utf-8-sig")
        return text, tomllib.loads(text)
    except UnicodeDecodeError:
        raise ParameterError(f"{path}: not a UTF-8 TOML file ({what})") from None
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{path}: not valid TOML: {err}") from None


def _unknown(table: Mapping[str, Any], allowed: tuple[str, ...], where: str) -> None:
    bad = [k for k in table if k not in allowed]
    if bad:
        raise ParameterError(f"{where}: unknown key {show_key(bad[0])} (allowed: {', '.join(allowed)})")


def _integer(table: Mapping[str, Any], key: str, default: int, low: int, where: str) -> int:
    value = table.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ParameterError(f"{where}: [fit] {key} = {show_value(value)}: must be an integer >= {low}")
    return int(value)


def _bound(value: Any, unit: str, where: str) -> float:
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            pass
    return to_si(value, unit, where=where)


def read_fit(path: str | Path) -> FitSpec:
    """Read and check a fit file, its base case and its data files (see the module docstring).

    Raises
    ------
    ParameterError
        Anything wrong in the fit file, its base case or a data file: one line naming the file and the key.
    """
    path = Path(path)
    source = str(path)
    _, data = _toml(path, "a fit file")
    _unknown(data, _TOP_KEYS, source)
    base = data.get("base")
    if not isinstance(base, str) or not base:
        raise ParameterError(f'{source}: base = {show_value(base)}: expected the file name of a case, e.g. "tire.toml"')
    base_path = path.parent / base
    _, base_data = _toml(base_path, f"the base case of {source}")
    case = parse_case(base_data, source=str(base_path), base=base_path.parent)
    table = data.get("fit")
    if not isinstance(table, Mapping):
        raise ParameterError(f"{source}: [fit] is missing: give [fit] parameters = [...] (dotted case keys)")
    _unknown(table, _FIT_KEYS, f"{source}: [fit]")
    method = table.get("method", METHODS[0])
    if method not in METHODS:
        raise ParameterError(f"{source}: [fit] method = {show_value(method)}: must be one of {', '.join(METHODS)}")
    keys = table.get("parameters")
    if not isinstance(keys, list) or not keys or not all(isinstance(k, str) for k in keys):
        raise ParameterError(f"{source}: [fit] parameters = {show_value(keys)}: expected a list of dotted case keys")
    raw_bounds = table.get("bounds", {})
    if not isinstance(raw_bounds, Mapping):
        raise ParameterError(
            f"{source}: [fit] bounds = {show_value(raw_bounds)}: expected a table key = [lower, upper]"
        )
    bounds = {}
    for key, pair in raw_bounds.items():
        where = f"{source}: [fit.bounds] {show_key(key)}"
        if key not in keys:
            raise ParameterError(f"{where}: not among [fit] parameters ({', '.join(keys)})")
        if not isinstance(pair, list) or len(pair) != 2:
            raise ParameterError(f"{where} = {show_value(pair)}: expected [lower, upper]")
        unit = make_parameter(case, key, where=f"{source}: [fit] parameters").unit
        bounds[key] = (_bound(pair[0], unit, where), _bound(pair[1], unit, where))
    items = data.get("data")
    if not isinstance(items, list) or not items or not all(isinstance(d, Mapping) for d in items):
        raise ParameterError(f'{source}: [[data]] is missing: give at least one [[data]] kind = "...", file = "..."')
    sets = tuple(_data_set(d, i, path.parent, source) for i, d in enumerate(items))
    return FitSpec(
        source=source, base=str(base_path), base_data=base_data, case=case, parameters=tuple(keys), bounds=bounds,
        data=sets, starts=_integer(table, "starts", DEFAULT_STARTS, 1, source),
        max_evaluations=_integer(table, "max_evaluations", MAX_EVALUATIONS, 1, source),
        seed=_integer(table, "seed", 0, 0, source),
    )  # fmt: skip


def _data_set(item: Mapping[str, Any], i: int, folder: Path, source: str) -> DataSet:
    where = f"{source}: [[data]] {i + 1}"
    kind = item.get("kind")
    _unknown(item, _DATA_KEYS + (tuple(_CLEAT_KEYS) if kind == "cleat" else ()), where)
    if kind in PLANNED_KINDS:
        raise ParameterError(
            f"{where}: kind = {kind!r}: not fitted by this version of ringtire (kinds: {', '.join(DATA_KINDS)})"
        )
    if kind not in DATA_KINDS:
        raise ParameterError(f"{where}: kind = {show_value(kind)}: must be one of {', '.join(DATA_KINDS)}")
    file = item.get("file")
    if not isinstance(file, str) or not file:
        raise ParameterError(f'{where}: file = {show_value(file)}: expected a CSV file name, e.g. "plate.csv"')
    if not (folder / file).is_file():
        raise ParameterError(f"{where}: file = {show_value(file)}: no such file ({folder / file})")
    options = _cleat_options(item, where) if kind == "cleat" else {}
    table = read_table(folder / file, kind, where=where, options=options)
    weight = check_weight(item.get("weight", 1.0), where)
    label = item.get("label", table.label)
    return replace(table, weight=weight, label=str(label))


def _cleat_options(item: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The roll of a cleat test: speed, deflection and cleat (required), start, step, harmonics (SI)."""
    from ..roads import CLEAT_SHAPES, Cleat

    for key in ("speed", "deflection", "cleat"):
        if key not in item:
            raise ParameterError(f'{where}: kind = "cleat" needs {key} ({_CLEAT_KEYS[key] or "a table"})'
                                 ' e.g. speed = "30 km/h", deflection = "20 mm", cleat = { shape = "rectangular", '
                                 'height = "10 mm", width = "20 mm" }')  # fmt: skip
    out: dict[str, Any] = {}
    for key, unit in _CLEAT_KEYS.items():
        if key not in item:
            continue
        value = item[key]
        if unit == "int":
            if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 1000:
                raise ParameterError(f"{where}: {key} = {show_value(value)}: must be an integer in 1..1000")
            out[key] = value
        elif unit:
            out[key] = to_si(value, unit, where=f"{where}: {key}")
    table = item["cleat"]
    if not isinstance(table, Mapping) or table.get("shape") not in CLEAT_SHAPES:
        raise ParameterError(f"{where}: cleat = {show_value(table)}: expected a table with shape (one of "
                             f"{', '.join(CLEAT_SHAPES)}), height, width (m)")  # fmt: skip
    _unknown(table, ("shape", *_CLEAT_FIELDS), f"{where}: cleat")
    cleat = {"shape": table["shape"], **{k: to_si(v, _CLEAT_FIELDS[k], where=f"{where}: cleat {k}")
                                        for k, v in table.items() if k != "shape"}}  # fmt: skip
    Cleat(**cleat)  # checked as a road's cleat is
    out["cleat"] = cleat
    if not out["speed"] > 0 or not out["deflection"] > 0:
        raise ParameterError(f"{where}: speed and deflection must be > 0")
    return out
