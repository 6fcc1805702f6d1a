"""The fitted case as a TOML file: the base case's tables with the fitted keys set (SI numbers).

Only what a case file holds is written: tables of numbers, strings, booleans and lists of them, and arrays
of tables (``[[loads]]``), so that :func:`~ringtire.io.config.read_case` of the file gives the fitted case.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Mapping
from typing import Any

from ..exceptions import ParameterError

__all__ = ["fitted_case_text"]


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"fitted case: {value} cannot be written to a case file")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_value(v)}" for k, v in value.items()) + " }"
    raise ParameterError(f"fitted case: a {type(value).__name__} cannot be written to a case file")


def _table(name: str, table: Mapping[str, Any], lines: list[str], many: bool = False) -> None:
    lines.append(f"[[{name}]]" if many else f"[{name}]")
    nested = []
    for k, v in table.items():
        if isinstance(v, Mapping):
            nested.append((k, v))
        else:
            lines.append(f"{json.dumps(k)} = {_value(v)}")
    for k, v in nested:
        _table(f"{name}.{json.dumps(k)}", v, lines)
    lines.append("")


def fitted_case_text(base_data: Mapping[str, Any], values: Mapping[str, float], *, header: str = "") -> str:
    """TOML text of the base case ``base_data`` with the dotted keys of ``values`` set (SI)."""
    data = copy.deepcopy(dict(base_data))
    for key, v in values.items():
        section, name = key.split(".", 1)
        data.setdefault(section, {})[name] = float(v)
    lines = [f"# {line}" for line in header.splitlines()] + ([""] if header else [])
    for k, v in data.items():
        if not isinstance(v, (Mapping, list)) or (isinstance(v, list) and not all(isinstance(e, Mapping) for e in v)):
            lines.insert(len(lines), f"{json.dumps(k)} = {_value(v)}")
    for k, v in data.items():
        if isinstance(v, Mapping):
            _table(json.dumps(k) if not k.isidentifier() else k, v, lines)
        elif isinstance(v, list) and v and all(isinstance(e, Mapping) for e in v):
            for entry in v:
                _table(k, entry, lines, many=True)
    return "\n".join(lines) + "\n"
