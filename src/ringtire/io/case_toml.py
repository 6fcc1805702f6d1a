"""A case as TOML text: :func:`case_to_toml`, the inverse of :func:`~ringtire.io.case_reading.read_case`.

The tables are those of :func:`~ringtire.io.case_writing.case_to_dict` (SI numbers), written in the case
file's layout: one ``[section]`` per table, ``[[section]]`` per entry of a list of tables (``[[loads]]``,
``[[excitation]]``, ``[[ring.plies]]``) and ``[materials.NAME]`` for the ply materials. Floats are written
with ``repr`` (the shortest text that reads back to the same double), so reading the text gives the same
case bit for bit.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

from ..exceptions import ParameterError
from .case import Case
from .case_writing import case_to_dict

__all__ = ["case_to_toml", "tables_to_toml", "toml_value"]

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(name: str) -> str:
    return name if _BARE_KEY.match(name) else '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def toml_value(value: Any, where: str = "value") -> str:
    """One TOML value: a bool, integer, float (``repr``), string or (nested) list of them, or an inline table.

    Raises
    ------
    ParameterError
        A NaN or infinite float (TOML case files refuse them), or a value of another type.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"{where} = {value}: a case file holds finite numbers only")
        return repr(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
        return f'"{escaped}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v, where) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{_key(k)} = {toml_value(v, where)}" for k, v in value.items()) + "}"
    if hasattr(value, "item"):  # a numpy scalar
        return toml_value(value.item(), where)
    raise ParameterError(f"{where}: {type(value).__name__} cannot be written to a case file")


def _is_table_list(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, Mapping) for v in value)


def _table(name: str, table: Mapping[str, Any], lines: list[str], header: str) -> None:
    """``table`` under ``header`` (``[name]`` or ``[[name]]``), its sub-tables and lists of tables after it."""
    lines.append(header)
    nested = []
    for k, v in table.items():
        if isinstance(v, Mapping) or _is_table_list(v):
            nested.append((k, v))
        elif not (isinstance(v, list) and not v and k in ("loads", "excitation")):
            lines.append(f"{_key(k)} = {toml_value(v, f'[{name}] {k}')}")
    lines.append("")
    for k, v in nested:
        sub = f"{name}.{_key(k)}"
        if isinstance(v, Mapping):
            _table(sub, v, lines, f"[{sub}]")
        else:
            for entry in v:
                _table(sub, entry, lines, f"[[{sub}]]")


def case_to_toml(case: Case, theta: Any = None) -> str:
    """The case as the text of a TOML case file (SI numbers); ``read_case`` of it gives the same case.

    ``theta`` [rad]: where loads without a table form are sampled (see
    :func:`~ringtire.io.case_writing.load_to_dict`).
    """
    return tables_to_toml(case_to_dict(case, theta), "ringtire case file (SI units), written by ringtire")


def tables_to_toml(tables: Mapping[str, Any], header: str = "") -> str:
    """The text of a case file with the sections ``tables`` (a mapping with the TOML structure, as
    :func:`~ringtire.io.case_writing.case_to_dict` gives or a case file holds); ``header`` as comment lines."""
    lines = [f"# {line}" for line in header.splitlines()] + ([""] if header else [])
    for name, value in tables.items():
        if isinstance(value, Mapping):
            if name == "materials":  # [materials.NAME]: one table per material, no [materials] of its own
                for material, table in value.items():
                    _table(f"materials.{_key(material)}", table, lines, f"[materials.{_key(material)}]")
            else:
                _table(name, value, lines, f"[{name}]")
        elif _is_table_list(value):
            for entry in value:
                _table(name, entry, lines, f"[[{name}]]")
    return "\n".join(lines).rstrip("\n") + "\n"
