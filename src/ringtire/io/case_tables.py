"""One table of a case file → one parameter dataclass, by the specs of its fields.

:func:`build` checks the keys of a table against the ``init`` fields of a dataclass, converts each value
by its field's spec (a quantity with units, an integer, a choice, a file name, a list of quantities) and
calls the dataclass, which validates the physics. Every error names the table, the key and the value.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import MISSING, fields
from pathlib import Path
from typing import Any

from ..exceptions import ParameterError
from ..solvers.options import is_integer
from .case_schema import field_specs
from .units import SHOWN_LENGTH, describe_unit, show_key, show_value, to_si

__all__ = ["build", "INTEGER_LIMIT"]

#: Largest magnitude of an integer key: 2^53, the integers a float holds exactly. It keeps the sizes that
#: the solvers derive from a count (the grid of 8 (N + 1) points) within the index range of numpy.
INTEGER_LIMIT = 2**53


def build(cls: type, table: Mapping[str, Any], *, where: str, base: str | Path | None = None) -> Any:
    """Instantiate the parameter dataclass ``cls`` from a table of (possibly unit-carrying) values.

    ``where`` prefixes every error (``"case.toml: [ring]"``). ``None`` values count as absent (JSON null).
    Relative file names (fields flagged ``path``) are resolved against the folder ``base`` if given.
    """
    specs = field_specs(cls)
    allowed = ", ".join(specs)
    unknown = [k for k in table if k not in specs]
    if unknown:
        raise ParameterError(
            f"{where}: unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(show_key, unknown))} "
            f"(allowed keys: {allowed})"
        )
    required = [f.name for f in fields(cls) if f.init and f.default is MISSING and f.default_factory is MISSING]
    missing = [k for k in required if table.get(k) is None]
    if missing:
        raise ParameterError(
            f"{where}: missing required key{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
            f"(allowed keys: {allowed})"
        )
    folder = None if base is None else Path(base)
    kwargs: dict[str, Any] = {}
    for key, value in table.items():
        if value is None:
            continue
        name, converted = _convert_either(key, value, specs[key], where=f"{where} {key}", base=folder)
        if name in kwargs:
            raise ParameterError(f"{where}: {key} = {show_value(value)} gives {name}, which is given too")
        kwargs[name] = converted
    try:
        return cls(**kwargs)
    except ParameterError as err:
        raise ParameterError(f"{where}: {err}") from None


def _convert_either(key: str, value: Any, meta: Mapping[str, Any], *, where: str, base: Path | None) -> tuple[str, Any]:
    """(field name, value): a key whose spec has ``or = (unit, field)`` takes a quantity of either unit; one
    of the other unit goes to that field (``[rotation] speed = "60 km/h"`` → ``road_speed``)."""
    alternative = meta.get("or")
    if alternative is None or not isinstance(value, str):
        return key, _convert(value, meta, where=where, base=base)
    unit, other = alternative
    try:
        return key, _convert(value, meta, where=where, base=base)
    except ParameterError:
        pass
    try:
        return other, to_si(value, unit, where=where)
    except ParameterError:
        raise ParameterError(
            f"{where} = {show_value(value)}: expected {describe_unit(meta['unit'])} or {describe_unit(unit)}"
        ) from None


def _convert(value: Any, meta: Mapping[str, Any], *, where: str, base: Path | None = None) -> Any:
    """One value of a table → the Python value of its field, by the field's spec."""
    if meta.get("nested"):  # objects built from their own tables (a ring's plies: ringtire.io.case_layup)
        return value
    if meta.get("path") or meta.get("text"):
        return _text(value, meta, where=where, base=base)
    choices = meta.get("choices")
    if choices is not None:
        # Strings for string choices, booleans for boolean ones (a TOML 1 is not true).
        # A short text that is not a choice is left to the dataclass, which words it with its own name.
        wrong_type = not any(type(value) is type(c) for c in choices)
        if wrong_type or (value not in choices and len(value) > SHOWN_LENGTH):
            shown = ", ".join(json.dumps(c) if isinstance(c, bool) else repr(c) for c in choices)
            raise ParameterError(f"{where} = {show_value(value)}: must be one of {shown}")
        return value
    if meta.get("integer"):
        if not is_integer(value):
            raise ParameterError(f"{where} = {show_value(value)}: expected an integer")
        if not (abs(value) <= INTEGER_LIMIT):
            raise ParameterError(f"{where} = {show_value(value)}: out of range for this key (|value| <= 2^53)")
        return value
    unit = meta.get("unit")
    if unit is None:
        return value
    if meta.get("array"):
        if not (isinstance(value, Sequence) and not isinstance(value, str)):
            raise ParameterError(f"{where} = {show_value(value)}: expected a list of values in {unit}")
        return tuple(to_si(v, unit, where=f"{where}[{i}]") for i, v in enumerate(value))
    return to_si(value, unit, where=where)


def _text(value: Any, meta: Mapping[str, Any], *, where: str, base: Path | None) -> str:
    """A string key: a file name (``path``: relative to ``base``; printable characters only) or a text."""
    is_path = bool(meta.get("path"))
    if not isinstance(value, str) or not value:
        raise ParameterError(f"{where} = {show_value(value)}: expected a {'file name' if is_path else 'string'}")
    if is_path and not value.isprintable():
        raise ParameterError(f"{where} = {show_value(value)}: expected a file name of printable characters")
    if is_path and base is not None and not Path(value).is_absolute():
        return str(base / value)
    return value
