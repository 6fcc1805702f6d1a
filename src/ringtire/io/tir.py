"""MF-Tyre/MF-Swift property files (``.tir``): read them, write the keys ringtire computes, and update an
existing file in place, docs/model.md §22.5.

The format (MSC ADAMS "TeimOrbit" property files, as MF-Tyre/MF-Swift 6.x uses them): ``[SECTION]`` lines,
``KEY = value`` lines (a number or a quoted string), ``$`` starting a comment (a whole line or after a value)
and ``!`` a comment line. Key names and sections follow the MF-Tyre/MF-Swift 6.2 property file
([TNO2013], the sections ``[DIMENSION]``, ``[INERTIA]``, ``[VERTICAL]``, ``[STRUCTURAL]``, ``[CONTACT_PATCH]``;
[Pacejka2012] App. 3 lists the same keys).

Updating a ``base`` file replaces the value of each written key on its own line (the rest of the line after
the value becomes our ``$`` comment), appends a missing key at the end of its section and a missing section at
the end of the file: every other line is kept byte for byte, line endings included.

References
----------
.. [TNO2013] MF-Tyre/MF-Swift 6.2 Equation Manual and Help Manual, TNO Automotive / TASS, Helmond, 2013.
.. [Pacejka2012] H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import ParameterError

__all__ = ["TirEntry", "TirFile", "read_tir", "parse_tir", "render_tir", "update_tir", "SI_UNITS"]

#: The [UNITS] of a .tir file ringtire reads and writes (SI), with the spellings it accepts for each.
SI_UNITS = {
    "LENGTH": ("meter", "metre", "m"),
    "FORCE": ("newton", "n"),
    "ANGLE": ("radians", "radian", "rad"),
    "MASS": ("kg", "kilogram"),
    "TIME": ("second", "sec", "s"),
}
_SECTION = re.compile(r"^\s*\[([A-Za-z0-9_]+)\]\s*(?:\$.*)?$")
_ASSIGN = re.compile(r"^(\s*)([A-Za-z_][A-Za-z0-9_]*)(\s*=\s*)(.*?)\s*$")
#: Column of the ``=`` in the lines ringtire writes (the layout of the published example files).
KEY_WIDTH = 25


@dataclass(frozen=True)
class TirEntry:
    """One key ringtire writes: its ``section``, ``key``, ``value`` (SI), ``unit`` and ``definition``."""

    section: str
    key: str
    value: float
    unit: str
    definition: str

    def line(self, provenance: str) -> str:
        """``KEY = value $definition [unit] (provenance)``, the value as its shortest exact repr (it reads back
        to the same float)."""
        if not math.isfinite(self.value):
            raise ParameterError(f"{self.section}.{self.key} = {self.value!r}: a .tir value must be finite")
        return f"{self.key:<{KEY_WIDTH}}= {float(self.value)!r:<22} ${self.definition} [{self.unit}] ({provenance})"


@dataclass(frozen=True)
class TirFile:
    """A parsed .tir file: ``values[section][key]`` (float or str) and, per key, its 1-based line number."""

    source: str
    values: dict[str, dict[str, float | str]]
    lines: dict[tuple[str, str], int]

    def get(self, section: str, key: str) -> float | str:
        """The value of ``section``.``key`` (KeyError naming both if absent)."""
        try:
            return self.values[section][key]
        except KeyError:
            raise KeyError(f"{self.source}: no {key} in [{section}]") from None


def _value(text: str, where: str) -> float | str:
    body = text.split("$", 1)[0].strip() if not text.lstrip().startswith("'") else text.strip()
    if body.startswith("'"):
        end = body.find("'", 1)
        if end < 0:
            raise ParameterError(f"{where}: unterminated quoted string {body!r}")
        return body[1:end]
    try:
        return float(body)
    except ValueError:
        raise ParameterError(f"{where}: value {body!r} is neither a number nor a quoted string") from None


def parse_tir(text: str, source: str = "<tir>") -> TirFile:
    """Parse the text of a .tir file.

    Raises
    ------
    ParameterError
        A line that is not blank, a comment, a ``[SECTION]`` or a ``KEY = value`` (naming its line), a key
        before any section or twice in one section, or [UNITS] that are not SI.
    """
    values: dict[str, dict[str, float | str]] = {}
    lines: dict[tuple[str, str], int] = {}
    section = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        where = f"{source}, line {number}"
        if not line or line[0] in "$!":
            continue
        head = _SECTION.match(line)
        if head:
            section = head.group(1).upper()
            values.setdefault(section, {})
            continue
        match = _ASSIGN.match(raw)
        if match is None:
            raise ParameterError(f"{where}: {line[:60]!r} is not a [SECTION], KEY = value or comment line")
        if section is None:
            raise ParameterError(f"{where}: key {match.group(2)} before any [SECTION]")
        key = match.group(2).upper()
        if key in values[section]:
            raise ParameterError(f"{where}: [{section}] {key} given twice (also line {lines[(section, key)]})")
        values[section][key] = _value(match.group(4), where)
        lines[(section, key)] = number
    tir = TirFile(source=source, values=values, lines=lines)
    _check_units(tir)
    return tir


def _check_units(tir: TirFile) -> None:
    for key, allowed in SI_UNITS.items():
        value = tir.values.get("UNITS", {}).get(key)
        if value is not None and str(value).strip().lower() not in allowed:
            raise ParameterError(
                f"{tir.source}, line {tir.lines[('UNITS', key)]}: [UNITS] {key} = {value!r}: ringtire reads and "
                f"writes SI .tir files only ({allowed[0]!r})"
            )


def read_tir(path: str | Path) -> TirFile:
    """Read and parse a .tir file (latin-1, so any byte reads). Raises ParameterError as :func:`parse_tir`."""
    p = Path(path)
    return parse_tir(p.read_bytes().decode("latin-1"), str(p))


HEADER = """[MDI_HEADER]
FILE_TYPE                = 'tir'
FILE_VERSION             = 3.0
FILE_FORMAT              = 'ASCII'
$--------------------------------------------------------------------------units
[UNITS]
LENGTH                   = 'meter'
FORCE                    = 'newton'
ANGLE                    = 'radians'
MASS                     = 'kg'
TIME                     = 'second'
"""


def render_tir(entries: Iterable[TirEntry], *, comments: Iterable[str], provenance: str) -> str:
    """A new .tir file: the MDI header, SI [UNITS], a [MODEL] section holding ``comments`` (``$`` lines) and the
    [MODEL] entries, and the other entries by section in the order given."""
    out = [HEADER, "$" + "-" * 74 + "model\n[MODEL]\n"]
    out += [f"$ {c}\n" for c in comments]
    by_section: dict[str, list[TirEntry]] = {"MODEL": []}
    for e in entries:
        by_section.setdefault(e.section, []).append(e)
    out += [e.line(provenance) + "\n" for e in by_section.pop("MODEL")]  # under the [MODEL] header above
    for section, items in by_section.items():
        out.append("$" + "-" * max(1, 79 - len(section)) + section.lower() + f"\n[{section}]\n")
        out += [e.line(provenance) + "\n" for e in items]
    return "".join(out)


def update_tir(base: str, entries: Iterable[TirEntry], *, provenance: str, source: str = "<base>") -> str:
    """``base`` (the text of a .tir file) with the entries' values written in (module docstring); parses it
    first, so a base that does not parse is refused with its line."""
    tir = parse_tir(base, source)
    raw = base.splitlines(keepends=True)
    eol = "\r\n" if raw and raw[0].endswith("\r\n") else "\n"
    if raw and not raw[-1].endswith(("\n", "\r")):
        raw[-1] += eol
    pending: dict[str, list[TirEntry]] = {}
    for e in entries:
        number = tir.lines.get((e.section, e.key))
        if number is None:
            pending.setdefault(e.section, []).append(e)
            continue
        old = raw[number - 1]
        ending = old[len(old.rstrip("\r\n")) :]
        indent = _ASSIGN.match(old.rstrip("\r\n")).group(1)  # type: ignore[union-attr]
        raw[number - 1] = indent + e.line(provenance) + ending
    # Missing keys: after the last line of their section (before the next [SECTION] or the end).
    section_end: dict[str, int] = {}
    current = None
    for i, line in enumerate(raw):
        head = _SECTION.match(line.strip())
        if head:
            current = head.group(1).upper()
        if current is not None and line.strip() and not line.strip().startswith(("$", "!")):
            section_end[current] = i
    inserts = sorted(((section_end[s], s) for s in pending if s in section_end), reverse=True)
    for index, s in inserts:
        raw[index + 1 : index + 1] = [e.line(provenance) + eol for e in pending.pop(s)]
    for s, items in pending.items():
        raw.append(f"[{s}]{eol}")
        raw += [e.line(provenance) + eol for e in items]
    return "".join(raw)
