"""The fitted case as a TOML file: the base case's tables with the fitted keys set (SI numbers).

The tables are written by :func:`ringtire.io.case_toml.tables_to_toml`, the case files' own writer, so that
:func:`~ringtire.io.config.read_case` of the file gives the fitted case.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from ..io.case_toml import tables_to_toml

__all__ = ["fitted_case_text"]


def fitted_case_text(base_data: Mapping[str, Any], values: Mapping[str, float], *, header: str = "") -> str:
    """TOML text of the base case ``base_data`` with the dotted keys of ``values`` set (SI)."""
    data = copy.deepcopy(dict(base_data))
    for key, v in values.items():
        section, name = key.split(".", 1)
        data.setdefault(section, {})[name] = float(v)
    return tables_to_toml(data, header)
