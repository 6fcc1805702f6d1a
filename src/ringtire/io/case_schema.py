"""The case-file schema as data: which sections exist, which dataclass each builds, the specs of its keys.

:data:`SCHEMA` maps each TOML section to the dataclass(es) it builds; the keys of a section are the
``init`` fields of its dataclass, and the SI unit of each key is the ``unit`` of the field's
:func:`ringtire.params.spec` metadata (or of :data:`EXTRA_SPECS` for classes that carry none).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

from ..excitations import TIME_FUNCTIONS, Forcing, Sampled
from ..loads import DistributedLoad, GaussianLoad, PointLoad
from ..params import Foundation, Inflation, Ring, Tread, spec
from ..roads import ROAD_TYPES, CRGRoad, Profile
from ..solvers.damping import DampingOptions
from ..solvers.options import ContactOptions, StaticOptions
from .case_options import RollOptions, RotationOptions, TimeOptions

__all__ = [
    "Section",
    "Link",
    "SCHEMA",
    "LOAD_TYPES",
    "EXTRA_SPECS",
    "field_specs",
    "section_label",
    "time_function_name",
]


@dataclass(frozen=True)
class Link:
    """A key of a section's tables that refers to entries of another section by 0-based index.

    Attributes
    ----------
    key
        The key in the table (``loads``); its value is an index or a list of indices, default all entries.
    target
        The section it indexes (``loads``).
    combine
        ``combine(built, referenced)`` → the section's final object, from the dataclass built from the
        other keys and the tuple of referenced entries.
    """

    key: str
    target: str
    combine: Callable[[Any, tuple[Any, ...]], Any]


@dataclass(frozen=True)
class Section:
    """One section of the case schema.

    Attributes
    ----------
    key
        The TOML key: ``[key]`` or, with ``many``, ``[[key]]``.
    classes
        The dataclass the section builds, or for a section with several variants a mapping from the
        value of its ``type`` key to the dataclass.
    many
        An array of tables (``[[loads]]``) rather than one table.
    required
        Whether the section must be present.
    single
        With ``many``: a single table (``[excitation]``) is also accepted, as one entry.
    link
        A key of the tables that refers to entries of another section (see :class:`Link`).
    """

    key: str
    classes: type | Mapping[str, type]
    many: bool = False
    required: bool = True
    single: bool = False
    link: Link | None = None


#: The ``type`` of a ``[[loads]]`` entry → load class.
LOAD_TYPES: dict[str, type] = {"gaussian": GaussianLoad, "point": PointLoad, "distributed": DistributedLoad}

#: Section → dataclass. A parsed section goes to the field of the same name of :class:`ringtire.Tire`
#: if there is one, else to the field of the same name of :class:`Case`.
SCHEMA: tuple[Section, ...] = (
    Section("ring", Ring),
    Section("foundation", Foundation),
    Section("loads", LOAD_TYPES, many=True, required=False),
    Section("solver", StaticOptions, required=False),
    Section("time", TimeOptions, required=False),
    Section(
        "excitation",
        TIME_FUNCTIONS,
        many=True,
        required=False,
        single=True,
        link=Link("loads", "loads", lambda q, loads: Forcing(loads, q)),
    ),
    Section("tread", Tread, required=False),
    Section("road", ROAD_TYPES, required=False),
    Section("contact", ContactOptions, required=False),
    Section("inflation", Inflation, required=False),
    Section("damping", DampingOptions, required=False),
    Section("rotation", RotationOptions, required=False),
    Section("roll", RollOptions, required=False),
)

#: Specs of fields whose dataclass carries none: the sampled arrays of a DistributedLoad
#: (angles of the samples, and the force densities at them). ``array`` marks a list of numbers.
EXTRA_SPECS: dict[type, dict[str, dict[str, Any]]] = {
    DistributedLoad: {
        "theta": {**spec("rad", symbol="θ"), "array": True},
        "radial": {**spec("N/rad", symbol="F_r"), "array": True},
        "tangential": {**spec("N/rad", symbol="F_θ"), "array": True},
    },
    TimeOptions: {
        "outputs": {**spec("rad", symbol="θ"), "array": True},
        "snapshots": {**spec("s", symbol="t"), "array": True},
    },
    Sampled: {
        "t": {**spec("s", symbol="t"), "array": True},
        "q": {**spec("-", symbol="q"), "array": True},
    },
    # Road fields that are not quantities: file names (``path``: relative to the case file's folder),
    # a delimiter (``text``) and flags.
    Profile: {
        "file": {**spec("", optional=True), "path": True},
        "delimiter": {**spec("", optional=True), "text": True},
    },
    CRGRoad: {
        "file": {**spec(""), "path": True},
        "apply_mods": spec("-", choices=(True, False)),
        "include_reference_line": spec("-", choices=(True, False)),
    },
}


def field_specs(cls: type) -> dict[str, dict[str, Any]]:
    """Spec metadata of every init field of a dataclass (from its metadata or :data:`EXTRA_SPECS`)."""
    extra = EXTRA_SPECS.get(cls, {})
    return {f.name: dict(extra.get(f.name, f.metadata)) for f in fields(cls) if f.init}


def section_label(section: Section) -> str:
    """How a message names a section: ``[ring]``, or ``[[loads]]`` for an array of tables."""
    return f"[[{section.key}]]" if section.many else f"[{section.key}]"


def time_function_name(q: Any) -> str:
    """The ``type`` of an ``[[excitation]]`` table for the time function ``q`` (its class name otherwise)."""
    return next((name for name, cls in TIME_FUNCTIONS.items() if type(q) is cls), type(q).__name__)
