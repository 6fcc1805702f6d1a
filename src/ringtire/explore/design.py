"""The design being explored: a validated case, its inputs and their validation by the case reader.

A :class:`Design` holds the last good :class:`~ringtire.io.case.Case`. Every change of an input is written
into the case's tables (:func:`~ringtire.io.case_writing.case_to_dict`) and read back by
:func:`~ringtire.io.case_reading.parse_case`, so an input is checked by exactly the rules of a case file (the
parameter specs of :mod:`ringtire.params`, a cleat that must fit the tire, ...) and may be a number in SI
units or a string with a unit (``"20 mm"``, ``"2 GPa"``). A change the reader refuses leaves the case as it
was and returns the library's one-line message.

The inputs (:data:`INPUTS`) are addressed by their case-file key, ``"ring.radius"``, ``"foundation.k_r"``,
``"contact.deflection"``, ...; their unit is the one of the parameter's spec. A ring given by a ply layup
(``[[ring.plies]]``) has, in place of the homogeneous ring's thickness, moduli and density, the thickness,
angle and material of each ply, ``"ring.plies.0.angle"`` (innermost first): :attr:`Design.inputs`.
"""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..exceptions import ParameterError
from ..io.case import Case
from ..io.case_reading import default_contact_case, parse_case, read_case
from ..io.case_toml import case_to_toml
from ..io.case_writing import case_to_dict
from ..model.laminate import THEORIES
from ..params import FOUNDATION_KINDS, Foundation, Ply, Ring, Tread
from ..roads import Cleat

__all__ = [
    "Input",
    "INPUTS",
    "LAYUP_REPLACES",
    "ply_inputs",
    "Design",
    "parse_upload",
    "ROADS",
    "OPERATING_MODES",
    "HOOP_TENSIONS",
    "DEMO_SOURCE",
]

#: The source name of the built-in demo tire (the contact case of ``ringtire demo``).
DEMO_SOURCE = "demo tire"
#: The roads the explorer offers.
ROADS = ("flat", "cleat")
#: How the operating point is given: an axle deflection (m) or a vertical load (N).
OPERATING_MODES = ("deflection", "load")
#: The centrifugal hoop-tension choices of ``[rotation] hoop_tension``.
HOOP_TENSIONS = ("consistent", "none", "free-ring")
#: The cleat a flat road becomes when "cleat" is chosen (the demo tire's).
_DEFAULT_CLEAT = {"type": "cleat", "shape": "rectangular", "height": 0.01, "width": 0.02, "position": 0.0}


def _unit(cls: type, name: str) -> str:
    return next(f.metadata["unit"] for f in dataclasses.fields(cls) if f.name == name)


@dataclass(frozen=True)
class Input:
    """One input of the page: its case-file key, label, SI unit and slider range (start, end, step).

    ``choices`` makes it a selection instead of a number.
    """

    key: str
    label: str
    unit: str
    start: float = 0.0
    end: float = 1.0
    step: float = 0.1
    choices: tuple[str, ...] | None = None

    @property
    def section(self) -> str:
        return self.key.split(".")[0]

    @property
    def name(self) -> str:
        return self.key.split(".", 1)[1]


def _number(cls: type, key: str, label: str, start: float, end: float, step: float) -> Input:
    return Input(key, label, _unit(cls, key.split(".")[-1]), start, end, step)


#: Every input of the page, in its order.
INPUTS: tuple[Input, ...] = (
    _number(Ring, "ring.radius", "ring radius R", 0.15, 0.5, 0.005),
    _number(Ring, "ring.thickness", "ring thickness h", 0.004, 0.05, 0.001),
    _number(Ring, "ring.width", "ring width b", 0.04, 0.3, 0.005),
    _number(Ring, "ring.E_theta", "modulus E_θ", 0.2e9, 10e9, 0.1e9),
    _number(Ring, "ring.G", "shear modulus G", 0.05e9, 4e9, 0.01e9),
    _number(Ring, "ring.density", "density ρ", 500.0, 8000.0, 50.0),
    Input("foundation.kind", "foundation kind", "-", choices=FOUNDATION_KINDS),
    _number(Foundation, "foundation.k_r", "radial stiffness K_r", 0.0, 5e5, 5e3),
    _number(Foundation, "foundation.k_theta", "tangential stiffness K_θ", 0.0, 5e5, 5e3),
    _number(Foundation, "foundation.k_r_compression", "compressed K_rc (bilinear)", 0.0, 5e5, 5e3),
    _number(Foundation, "foundation.pre_deformation", "pre-deformation u0", -0.01, 0.01, 0.0005),
    _number(Foundation, "foundation.c_r", "radial damping C_Er", 0.0, 200.0, 1.0),
    _number(Tread, "tread.thickness", "tread thickness h_t", 0.002, 0.03, 0.001),
    _number(Tread, "tread.modulus", "tread modulus E_t", 1e6, 1e8, 1e6),
    Input("contact.mode", "operating point", "-", choices=OPERATING_MODES),
    Input("contact.deflection", "deflection δ", "m", 0.001, 0.04, 0.0005),
    Input("contact.load", "load F_z", "N", 100.0, 6000.0, 50.0),
    Input("roll.speed", "speed V", "m/s", 0.0, 80.0, 1.0),
    Input("rotation.hoop_tension", "hoop tension", "-", choices=HOOP_TENSIONS),
    Input("road.type", "road", "-", choices=ROADS),
    _number(Cleat, "road.height", "cleat height", 0.002, 0.03, 0.001),
    _number(Cleat, "road.width", "cleat width", 0.005, 0.1, 0.001),
)
#: The homogeneous ring's inputs that a ply layup replaces (the section comes from the plies).
LAYUP_REPLACES = ("ring.thickness", "ring.E_theta", "ring.G", "ring.density")
#: A layup's section theory (docs/model.md §20), after its plies' inputs: the layerwise one for a sandwich band.
THEORY_INPUT = Input("ring.laminate_theory", "laminate theory", "-", choices=THEORIES)


def ply_inputs(index: int, materials: tuple[str, ...]) -> tuple[Input, ...]:
    """The inputs of ply ``index`` (0 = innermost) of a layup whose materials are ``materials``."""
    where = f"ring.plies.{index}"
    label = f"ply {index + 1}"
    return (
        Input(f"{where}.material", f"{label} material", "-", choices=materials),
        _number(Ply, f"{where}.thickness", f"{label} thickness t", 0.0005, 0.02, 0.0005),
        _number(Ply, f"{where}.angle", f"{label} fibre angle α", -90.0, 90.0, 5.0),
    )


def _ply_key(key: str) -> tuple[int, str] | None:
    """(ply index, field) of a ply input's key ``ring.plies.<i>.<field>``, else None."""
    parts = key.split(".")
    if len(parts) == 4 and parts[:2] == ["ring", "plies"] and parts[2].isdigit():
        return int(parts[2]), parts[3]
    return None


def _value(text: Any) -> Any:
    """An input's value for the case reader: a number as a float, text with a unit as it is."""
    if isinstance(text, str):
        stripped = text.strip()
        try:
            return float(stripped)
        except ValueError:
            return stripped
    return text


def _completed(case: Case) -> dict[str, Any]:
    """The case's tables with what the explorer needs and the case lacks taken from the demo tire: a tread,
    a flat road and a ``[contact]`` operating point; of ``[roll]`` only the speed (none: at rest), of
    ``[rotation]`` only the hoop tension, and no ``[[loads]]``."""
    data = case_to_dict(case)
    demo = case_to_dict(default_contact_case())
    data.setdefault("tread", demo["tread"])
    data.setdefault("road", {"type": "flat"})
    data.setdefault("contact", demo["contact"])
    roll = {k: v for k, v in data.pop("roll", {}).items() if k == "speed"}
    if roll:
        data["roll"] = roll
    if "rotation" in data:  # the speed is the roll's (a road speed), the rotation keeps its hoop tension only
        data["rotation"] = {k: v for k, v in data["rotation"].items() if k == "hoop_tension"}
    data.pop("loads", None)
    return data


class Design:
    """The design being explored: its last good case (:attr:`case`) and the refusals of the last changes.

    Not thread-safe: one session changes its design from one thread.
    """

    def __init__(self, case: Case | None = None) -> None:
        self._set_case(case if case is not None else parse_case(_completed(default_contact_case()), DEMO_SOURCE))
        #: The library's message per input key whose last value was refused (cleared by a good value).
        self.errors: dict[str, str] = {}

    @classmethod
    def of(cls, case: Case) -> Design:
        """The design of ``case`` (a case file's, an upload's), with the demo tire's tread, road and operating
        point where it has none, as :meth:`from_file` reads one."""
        return cls(parse_case(_completed(case), case.source))

    @classmethod
    def from_file(cls, path: str | Path | None) -> tuple[Design, str | None]:
        """The design of a case file, or the demo tire and the reason the file did not load."""
        if path is None:
            return cls(), None
        try:
            if Path(path).exists() and not Path(path).is_file():
                raise ParameterError("not a regular file (a case file must be a TOML file)")
            return cls(parse_case(_completed(read_case(path)), str(path), base=Path(path).parent)), None
        except (ParameterError, OSError) as err:
            return cls(), f"{path}: could not be loaded, the demo tire is shown instead: {err}"

    def _set_case(self, case: Case, *, keep_materials: bool = True) -> None:
        """``case`` as the design; a layup keeps every material it had (a case file lists only those its plies
        use, and a ply may be switched back to a material no other ply uses)."""
        self.case = case
        kept = getattr(self, "_data", {}).get("materials", {}) if keep_materials else {}
        self._data = _completed(case)
        plies = self._data["ring"].get("plies")
        if plies is None:
            self.inputs = INPUTS
        else:
            self._data["materials"] = {**kept, **self._data.get("materials", {})}
            layup = [spec for k in range(len(plies)) for spec in ply_inputs(k, tuple(self._data["materials"]))]
            layup.append(THEORY_INPUT)
            inputs: list[Input] = []
            for spec in INPUTS:  # the plies' inputs after the ring's width, in place of those the layup gives
                if spec.key not in LAYUP_REPLACES:
                    inputs += [spec, *layup] if spec.key == "ring.width" else [spec]
            self.inputs = tuple(inputs)
        self._by_key = {spec.key: spec for spec in self.inputs}

    @property
    def source(self) -> str:
        return self.case.source

    def value(self, key: str) -> Any:
        """The current value of input ``key`` (SI; None where the case has none, e.g. the load in deflection mode)."""
        ply = _ply_key(key)
        if ply is not None:
            return self._data["ring"]["plies"][ply[0]].get(ply[1], 0.0 if ply[1] == "angle" else None)
        section, name = key.split(".", 1)
        if key == "contact.mode":
            return "load" if self._data["contact"].get("load") is not None else "deflection"
        if key == "roll.speed":
            return self._data.get("roll", {}).get("speed", 0.0)
        if key == "rotation.hoop_tension":
            return self.case.hoop_tension
        if key == THEORY_INPUT.key:
            return self.case.tire.ring.laminate_theory or THEORIES[0]
        return self._data.get(section, {}).get(name)

    def tables(self) -> dict[str, Any]:
        """A copy of the case's tables (SI numbers)."""
        return copy.deepcopy(self._data)

    def candidate(self, key: str, value: Any) -> Case:
        """The case with input ``key`` set to ``value``, validated, without keeping it.

        Raises
        ------
        ParameterError
            The case reader's message for the value (an unknown key too).
        """
        if key not in self._by_key:
            raise ParameterError(f"{key}: not an input of this design (inputs: {', '.join(self._by_key)})")
        data = self.tables()
        section, name = key.split(".", 1)
        value = _value(value)
        ply = _ply_key(key)
        if ply is not None:
            data["ring"]["plies"][ply[0]][ply[1]] = value
        elif key == "contact.mode":
            if value not in OPERATING_MODES:
                raise ParameterError(f"operating point = {value!r}: must be one of {', '.join(OPERATING_MODES)}")
            if value != self.value(key):  # switch at the present deflection or load
                kept = self._operating_point()
                data["contact"].pop("load", None)
                data["contact"].pop("deflection", None)
                data["contact"][value] = kept[value]
        elif key in ("contact.deflection", "contact.load"):
            data["contact"].pop("load", None)
            data["contact"].pop("deflection", None)
            data["contact"][name] = value
        elif key == "road.type":
            if value == "flat":
                data["road"] = {"type": "flat"}
            elif value == "cleat" and data["road"].get("type") != "cleat":
                data["road"] = dict(_DEFAULT_CLEAT)
            else:
                data["road"]["type"] = value
        elif key == "roll.speed" and value in (0, 0.0, "0"):  # at rest: no rolling numbers
            data.pop("roll", None)
        elif key == "rotation.hoop_tension":
            data.setdefault("rotation", {})["hoop_tension"] = value
        elif key == "foundation.kind" and value == "bilinear" and data["foundation"].get("k_r_compression") is None:
            data["foundation"]["kind"] = value
            data["foundation"]["k_r_compression"] = 0.5 * float(data["foundation"]["k_r"])
        elif key == "foundation.kind" and value != "bilinear":
            data["foundation"]["kind"] = value
            data["foundation"].pop("k_r_compression", None)
        else:
            data.setdefault(section, {})[name] = value
        return parse_case(data, self.source)

    def _operating_point(self) -> dict[str, float]:
        """The present deflection and load: the one given, the other from the contact of the case."""
        contact = self._data["contact"]
        if contact.get("deflection") is not None and contact.get("load") is not None:  # pragma: no cover - never both
            return {"deflection": contact["deflection"], "load": contact["load"]}
        from ..contact import solve_contact

        res = solve_contact(self.case.tire, self.case.road, **self.case.contact_kwargs())
        return {"deflection": float(res.deflection), "load": float(res.force[1])}

    def accept(self, key: str, case: Case) -> None:
        """Keep ``case`` (a :meth:`candidate` that also solved) as the design; clears ``key``'s error."""
        self._set_case(case)
        self.errors.pop(key, None)

    def refuse(self, key: str, message: str) -> None:
        """Record the refusal of a value of ``key``: the case stays as it was."""
        self.errors[key] = " ".join(message.split())

    def replace(self, other: Design) -> None:
        """``other``'s design in place of this one (an uploaded case, :meth:`of`): every refusal is forgotten."""
        self._set_case(other.case, keep_materials=False)
        self.errors.clear()

    def to_toml(self) -> str:
        """The design as the text of a case file (``read_case`` of it gives the same tire, road and contact)."""
        return case_to_toml(self.case)


def parse_upload(content: bytes, name: str) -> Case:
    """An uploaded case file (its bytes and file name) as a case, read as :func:`read_case` reads a file.

    Raises
    ------
    ParameterError
        Not UTF-8, not TOML, or a case the reader refuses (the message starts with the file name).
    """
    try:
        text = content.removeprefix(b"\xef\xbb\xbf").decode("utf-8")
    except UnicodeDecodeError as err:
        raise ParameterError(f"{name}: not a UTF-8 TOML file ({err.reason} at byte {err.start})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{name}: not valid TOML: {err}") from None
    if not isinstance(data, Mapping):  # pragma: no cover - tomllib always gives a table
        raise ParameterError(f"{name}: not a TOML table")
    return parse_case(data, name)
