"""Dotted case keys (``"foundation.k_r"``, ``"contact.harmonics"``): the part of a case a key names, and a
case with some keys set to new values.

A key ``section.name`` names the field ``name`` of a part of the :class:`~ringtire.params.Tire` (a section
of :data:`TIRE_PARTS`) or of another table of the case (``contact``, ``road``, ...). Fits and design studies
vary such keys; both build their cases here, so that a varied value is validated as when it is read: each
replaced part checks itself (``dataclasses.replace`` runs its ``__post_init__``), then the tire, and a road
obstacle is checked against the new tire.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

__all__ = ["TIRE_PARTS", "split_key", "DottedKey", "case_part", "with_keys"]

#: The sections that are parts of the :class:`~ringtire.params.Tire` (the others are fields of the case).
TIRE_PARTS = ("ring", "foundation", "tread", "inflation")


def split_key(key: str) -> tuple[str, str]:
    """``"section.name"`` → (section, name); the caller has checked that the key holds one dot."""
    section, name = key.split(".", 1)
    return section, name


class DottedKey:
    """The section and field of a class's dotted ``key`` (fitted parameters, study axes)."""

    key: str

    @property
    def section(self) -> str:
        return split_key(self.key)[0]

    @property
    def name(self) -> str:
        return split_key(self.key)[1]


def case_part(case: Any, section: str) -> Any:
    """The object section ``section`` of ``case`` builds: a tire part or a table of the case (None if unset)."""
    return getattr(case.tire, section, None) if section in TIRE_PARTS else getattr(case, section, None)


def with_keys(case: Any, values: Mapping[str, Any]) -> Any:
    """``case`` with the fields named by the dotted keys of ``values`` replaced (values as the fields take
    them, SI): the tire's parts, then the case's tables; a road obstacle re-checked against the new tire.

    Raises
    ------
    ParameterError
        A value that breaks its field's rule, or a tire the road's obstacle no longer fits.
    """
    grouped: dict[str, dict[str, Any]] = {}
    for key, value in values.items():
        section, name = split_key(key)
        grouped.setdefault(section, {})[name] = value
    parts = {s: dataclasses.replace(case_part(case, s), **kw) for s, kw in grouped.items() if s in TIRE_PARTS}
    tire = dataclasses.replace(case.tire, **parts) if parts else case.tire
    others = {s: dataclasses.replace(case_part(case, s), **kw) for s, kw in grouped.items() if s not in TIRE_PARTS}
    new = dataclasses.replace(case, tire=tire, **others)
    if hasattr(new.road, "check_fits"):
        new.road.check_fits(tire.outer_radius)
    return new
