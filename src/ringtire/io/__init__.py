"""Input and output: case files (TOML → :class:`Case`) and results (``.npz`` + JSON sidecar).

This is the only part of ringtire that handles strings and files; the models and solvers see SI numbers.

The names below are imported from their modules at their first use (``from ringtire.io import Case`` works as
ever): importing a submodule such as :mod:`ringtire.io.case` then does not import the results' modules too (the
explorer's start and every command's pay only for what they use).
"""

from __future__ import annotations

from importlib import import_module
from importlib.util import find_spec
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .config import Case, ContactOptions, StaticOptions, TimeOptions, default_case, parse_case, read_case
    from .results import (
        cleat_pass_to_json,
        contact_result_to_json,
        dynamic_result_to_json,
        load_result,
        modes_to_json,
        result_to_json,
        save_result,
        stiffness_to_json,
    )

__all__ = [
    "Case",
    "StaticOptions",
    "TimeOptions",
    "ContactOptions",
    "read_case",
    "parse_case",
    "default_case",
    "save_result",
    "load_result",
    "result_to_json",
    "dynamic_result_to_json",
    "modes_to_json",
    "contact_result_to_json",
    "stiffness_to_json",
    "cleat_pass_to_json",
]

#: Each public name's module: the results' (``*_result``, ``*_to_json``) or the case files'.
_HOME = {name: "results" if name.endswith(("_result", "_to_json")) else "config" for name in __all__}


def __getattr__(name: str) -> Any:
    """A name of :data:`__all__` from its module; a submodule by its name (``ringtire.io.results`` after ``import
    ringtire.io``, as when this package imported it)."""
    home = _HOME.get(name)
    if home is None:
        if name.startswith("_") or find_spec(f"{__name__}.{name}") is None:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
        return import_module(f"{__name__}.{name}")
    value = getattr(import_module(f"{__name__}.{home}"), name)
    globals()[name] = value  # once: the next use is a plain look-up
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
