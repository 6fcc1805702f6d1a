"""Reading a case: a TOML file or text, or a mapping of its structure → a validated :class:`Case`.

The file must be UTF-8 (a byte-order mark is accepted) and valid TOML, nested at most
:data:`MAX_NESTING` levels deep; then every section is built by :func:`ringtire.io.case_tables.build`
from the schema (:data:`ringtire.io.case_schema.SCHEMA`), and the sections are assembled into a tire
and a case, with the links between sections resolved. Whatever is wrong ends in one
:class:`ringtire.ParameterError` that starts with the file name.
"""

from __future__ import annotations

import codecs
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from ..exceptions import ParameterError
from ..params import Tire
from ..solvers.options import is_integer
from .case import Case
from .case_layup import MATERIALS, resolve_layup
from .case_schema import SCHEMA, Link, Section, section_label
from .case_tables import build
from .units import printable, show_section, show_value

__all__ = [
    "read_case",
    "parse_case",
    "default_case",
    "default_case_text",
    "default_contact_case",
    "default_contact_case_text",
    "DEFAULT_CASE",
    "DEFAULT_CONTACT_CASE",
    "MAX_NESTING",
]

#: Package resource holding the built-in case (users can copy it: ``ringtire demo --write-case``).
DEFAULT_CASE = "data/default.toml"
#: Package resource holding the built-in contact case (laminated ring, cleat road; ``ringtire demo``).
DEFAULT_CONTACT_CASE = "data/contact.toml"

#: Deepest nesting of tables and arrays in a case (the schema needs 4: ``[[loads]]`` → table → list).
MAX_NESTING = 16

#: A run of digits (TOML allows ``_`` between them): the longest names the line of an integer that Python
#: will not convert from text (more than ``sys.get_int_max_str_digits()`` digits).
_DIGITS = re.compile(r"[0-9][0-9_]*")


def read_case(path: str | Path, *, ring_only: bool = False) -> Case:
    """Read a TOML case file.

    With ``ring_only`` (``ringtire section``) a case without ``[foundation]`` is read as a free ring
    (K_r = K_θ = 0): what is asked for is the ring's section only.

    Raises
    ------
    ParameterError
        Not UTF-8, malformed TOML, nested too deeply, an unknown section or key, a missing key, a unit of
        the wrong dimension or a value the model rejects; the message starts with the file name.
    OSError
        The file cannot be read.
    """
    path = Path(path)
    source = printable(str(path))
    return _parse_text(_decode(path.read_bytes(), source), source, base=path.parent, ring_only=ring_only)


def _decode(raw: bytes, source: str) -> str:
    """The text of a case file: UTF-8, with or without a byte-order mark; no NUL characters."""
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        raise ParameterError(f"{source}: not a UTF-8 TOML file: it is UTF-16 (save it as UTF-8)")
    try:
        text = raw.removeprefix(codecs.BOM_UTF8).decode("utf-8")
    except UnicodeDecodeError as err:
        raise ParameterError(
            f"{source}: not a UTF-8 TOML file: byte {err.start} is 0x{raw[err.start]:02x} (a binary file, "
            "or a text in another encoding: save it as UTF-8)"
        ) from None
    if "\x00" in text:
        raise ParameterError(f"{source}: not a UTF-8 TOML file: it holds NUL bytes (a binary or UTF-16 file)")
    return text


def _parse_text(text: str, source: str, base: Path | None = None, ring_only: bool = False) -> Case:
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{source}: not valid TOML: {err}") from None
    except RecursionError:  # tomllib recurses into nested arrays and inline tables
        raise ParameterError(f"{source}: {_too_deep()}") from None
    except ValueError:  # tomllib lets int() raise on an integer of too many digits
        longest = max(_DIGITS.finditer(text), key=lambda m: m.end() - m.start(), default=None)
        line = "" if longest is None else f"line {text.count(chr(10), 0, longest.start()) + 1}: "
        raise ParameterError(f"{source}: {line}an integer with too many digits: out of range for any key") from None
    if ring_only and "foundation" not in data:
        data["foundation"] = {"k_r": 0.0}
    return parse_case(data, source=source, base=base)


def _too_deep() -> str:
    return f"tables and arrays are nested more than {MAX_NESTING} levels deep (the limit of a case)"


def _check_nesting(data: Any, source: str) -> None:
    """Refuse tables and arrays nested more than :data:`MAX_NESTING` deep (without recursion)."""
    stack = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, Mapping):
            children = list(value.values())
        elif isinstance(value, (list, tuple)):
            children = list(value)
        else:
            continue
        if depth >= MAX_NESTING:
            raise ParameterError(f"{source}: {_too_deep()}")
        stack.extend((child, depth + 1) for child in children)


def parse_case(data: Mapping[str, Any], source: str = "<dict>", *, base: str | Path | None = None) -> Case:
    """Build a :class:`Case` from a mapping with the TOML structure (see :mod:`ringtire.io.config`).

    ``base`` is the folder against which relative file names (``[road] file``) are resolved; default the
    current folder (the names are kept as written).
    """
    if not isinstance(data, Mapping):
        raise ParameterError(f"{source}: a case must be a table of sections, got {type(data).__name__}")
    _check_nesting(data, source)
    data = resolve_layup(data, source)
    known = {s.key: s for s in SCHEMA}
    unknown = [k for k in data if k not in known]
    if unknown:
        raise ParameterError(
            f"{source}: unknown section{'s' if len(unknown) > 1 else ''} {', '.join(map(show_section, unknown))} "
            f"(allowed: {', '.join(section_label(s) for s in SCHEMA)}, [{MATERIALS}.NAME])"
        )
    missing = [s for s in SCHEMA if s.required and s.key not in data]
    if missing:
        raise ParameterError(
            f"{source}: missing section{'s' if len(missing) > 1 else ''} {', '.join(section_label(s) for s in missing)}"
        )
    parsed: dict[str, Any] = {}
    folder = None if base is None else Path(base)
    for section in SCHEMA:
        if section.key in data:
            parsed[section.key] = _parse_section(section, data[section.key], source, folder)
    return _assemble(parsed, source)


@dataclass(frozen=True)
class _Linked:
    """A built table whose :class:`Link` key is not resolved yet."""

    value: Any
    indices: tuple[int, ...] | None
    where: str


def _assemble(parsed: dict[str, Any], source: str) -> Case:
    """Parsed sections → Tire and Case, by field name; links between sections resolved."""
    tire_parts = {f.name: parsed.pop(f.name) for f in fields(Tire) if f.name in parsed}
    try:
        tire = Tire(**tire_parts)
    except ParameterError as err:
        raise ParameterError(f"{source}: {err}") from None
    if "damping" in parsed:
        tire = _damped(tire, parsed.pop("damping"), source)
    for section in SCHEMA:
        if section.many and section.key in parsed:
            parsed[section.key] = tuple(parsed[section.key])
    for section in SCHEMA:
        if section.link is not None and section.key in parsed:
            parsed[section.key] = tuple(_resolve(section.link, e, parsed, source) for e in parsed[section.key])
    road = parsed.get("road")
    if hasattr(road, "check_fits"):  # a cleat larger than the tire is refused here, not in the solver
        try:
            road.check_fits(tire.outer_radius)
        except ParameterError as err:
            raise ParameterError(f"{source}: [road]: {err}") from None
    return Case(tire=tire, source=source, **parsed)


def _damped(tire: Tire, damping: Any, source: str) -> Tire:
    """``tire`` with the ``[damping]`` choice applied; refused where the file also gives the dampers themselves."""
    given = {
        "[ring] damping_r": tire.ring.damping_r,
        "[ring] damping_theta": tire.ring.damping_theta,
        "[foundation] c_r": tire.foundation.c_r,
        "[foundation] c_theta": tire.foundation.c_theta,
    }
    both = [f"{key} = {value!r}" for key, value in given.items() if value != 0]
    if both:
        raise ParameterError(
            f"{source}: [damping] and {both[0]} both set the damping: give the dampers or [damping], not both"
        )
    try:
        return damping.apply(tire)
    except ParameterError as err:
        raise ParameterError(f"{source}: [damping]: {err}") from None


def _resolve(link: Link, entry: Any, parsed: Mapping[str, Any], source: str) -> Any:
    targets = parsed.get(link.target, ())
    label = f"[[{link.target}]]"
    if not targets:
        raise ParameterError(f"{entry.where}: the case has no {label} for it to apply to")
    indices = entry.indices if entry.indices is not None else tuple(range(len(targets)))
    bad = [i for i in indices if not (0 <= i < len(targets))]
    if bad:
        raise ParameterError(
            f"{entry.where} {link.key} = {show_value(list(indices))}: no {label} entry {show_value(bad[0])} "
            f"(0-based: the case has {len(targets)}, indices 0..{len(targets) - 1})"
        )
    try:
        return link.combine(entry.value, tuple(targets[i] for i in indices))
    except ParameterError as err:
        raise ParameterError(f"{entry.where}: {err}") from None


def _link_indices(value: Any, link: Link, where: str) -> tuple[int, ...]:
    """The value of a link key: an index or a non-empty list of distinct indices (0-based)."""
    items = list(value) if isinstance(value, Sequence) and not isinstance(value, str) else [value]
    if not items or not all(is_integer(i) for i in items):
        raise ParameterError(
            f"{where} {link.key} = {show_value(value)}: expected an index or a list of indices into "
            f"[[{link.target}]] (0-based integers)"
        )
    if len(set(items)) != len(items):
        raise ParameterError(f"{where} {link.key} = {show_value(value)}: an index is repeated")
    return tuple(int(i) for i in items)


def _parse_section(section: Section, value: Any, source: str, base: Path | None = None) -> Any:
    label = section_label(section)
    if section.many and section.single and isinstance(value, Mapping):
        value = [value]
    if not section.many:
        if not isinstance(value, Mapping):
            raise ParameterError(f"{source}: {label} must be a table, got {show_value(value)}")
        return _build_entry(section, value, f"{source}: {label}", base)
    if not (isinstance(value, Sequence) and not isinstance(value, str)) or not all(
        isinstance(v, Mapping) for v in value
    ):
        raise ParameterError(f"{source}: {label} must be an array of tables (write [[{section.key}]] per entry)")
    return [_build_entry(section, entry, f"{source}: {label} #{i}", base) for i, entry in enumerate(value, start=1)]


def _build_entry(section: Section, entry: Mapping[str, Any], where: str, base: Path | None = None) -> Any:
    """One table of a section: pick the class (by ``type`` for a section with variants) and build it.

    With a :class:`Link`, its key is split off and the result is a :class:`_Linked` to resolve later.
    """
    link = section.link
    if link is not None:
        indices = None if entry.get(link.key) is None else _link_indices(entry[link.key], link, where)
        entry = {k: v for k, v in entry.items() if k != link.key}
    if isinstance(section.classes, type):
        value = build(section.classes, entry, where=where, base=base)
    else:
        choices = ", ".join(map(repr, section.classes))
        if "type" not in entry:
            raise ParameterError(f"{where}: missing key 'type' (one of {choices})")
        kind = entry["type"]
        if not isinstance(kind, str) or kind not in section.classes:
            raise ParameterError(f"{where}: type = {show_value(kind)}: must be one of {choices}")
        where = f"{where} ({kind})"
        value = build(section.classes[kind], {k: v for k, v in entry.items() if k != "type"}, where=where, base=base)
    return value if link is None else _Linked(value, indices, where)


# --------------------------------------------------------------------------------------------- default
def default_case_text() -> str:
    """The text of the built-in case file ``ringtire/data/default.toml``."""
    return resources.files("ringtire").joinpath(DEFAULT_CASE).read_text(encoding="utf-8")


@lru_cache(maxsize=1)
def default_case() -> Case:
    """The built-in case: a non-pneumatic-tire-like ring on a collapsible foundation (thesis Table 1).

    R = 0.30 m, h = 0.02 m, b = 0.10 m, E_θ = 2.0 GPa, G = 0.77 GPa, ρ = 1100 kg/m³; K_r = 1e5 N/m/rad,
    K_θ = 0; a Gaussian radial load of −1000 N at θ = 0 with σ = 0.02 rad (Sec. 2.5.1); N = 50 harmonics.
    Read from the package file ``ringtire/data/default.toml``.
    """
    return _parse_text(default_case_text(), f"ringtire/{DEFAULT_CASE}")


def default_contact_case_text() -> str:
    """The text of the built-in contact case file ``ringtire/data/contact.toml``."""
    return resources.files("ringtire").joinpath(DEFAULT_CONTACT_CASE).read_text(encoding="utf-8")


@lru_cache(maxsize=1)
def default_contact_case() -> Case:
    """The built-in contact case: the built-in ring with a tread, pressed onto a cleat (thesis Ch. 4).

    The Table 1 ring (R = 0.30 m, h = 0.02 m, b = 0.10 m, E_θ = 2.0 GPa, G = 0.77 GPa, κ_s = 5/6) on the
    collapsible foundation K_r = 1e5 N/m/rad; tread h_t = 0.01 m, E_t = 10 MPa; a rectangular cleat
    10 mm high and 20 mm wide under the axle; deflection 20 mm, N = 64. Read from ``ringtire/data/contact.toml``.
    """
    return _parse_text(default_contact_case_text(), f"ringtire/{DEFAULT_CONTACT_CASE}")
