"""JSON documents of results, generic over their declared outputs (:mod:`ringtire.schema`).

:func:`document` walks the outputs of an object's class (its fields' ``output`` metadata and its
``OUTPUTS``) and writes each key's value with its unit and description; :func:`document_units` gives
the same units without an object. Non-finite floats become ``null`` (:func:`jsonable`), everywhere.
Case-file sections (``tire``, ``loads``, ``excitation``, ``road``) are written as the case parser reads
them, so that a saved result's sidecar is a case.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..excitations import TIME_FUNCTIONS
from ..params import Material, Ply, Tire
from ..schema import Output, field_type, outputs, stored_fields
from ..version import __version__
from .case_layup import MATERIALS, ring_tables
from .config import field_specs, forcing_to_dict, is_table_load, load_to_dict, road_to_dict

__all__ = ["jsonable", "document", "document_units", "section_entries", "tire_tables", "version", "SECTION_KEYS"]

#: Keys of every document besides its result's: the version that wrote it, and the case (command line).
COMMON = {
    "ringtire_version": ("", "the ringtire version that wrote the document"),
    "case": ("", "the case file (written by the command line)"),
}
#: The document keys of each case-file section (with their units and descriptions); the sidecar of a
#: saved result also lists which loads and excitation terms were stored as samples.
SECTIONS = {
    "tire": ("SI (units per part under units['tire'])", "the tire's parameters, as case-file tables"),
    "loads": ("SI ([[loads]] tables of the case file)", "the applied loads as [[loads]] tables"),
    "loads_sampled": ("-", "indices of the loads stored as samples on the result grid (callables)"),
    "excitation": ("SI ([[excitation]] tables of the case file; loads index the loads above)",
                   "the excitation terms q(t) F(theta) as [[excitation]] tables"),
    "excitation_sampled": ("-", "indices of the excitation terms stored as samples at the result's times"),
    "road": ("SI (the [road] table of the case file)", "the road, as a [road] table"),
}  # fmt: skip
#: The keys each section store writes into a document (a sidecar: also the ``*_sampled`` lists).
SECTION_KEYS = {
    "tire": ("tire",),
    "loads": ("loads",),
    "forcings": ("loads", "loads_sampled", "excitation", "excitation_sampled"),
    "road": ("road",),
}


#: Lists at least this long are converted through numpy when they are rectangular numbers.
FAST_LIST = 64


def version() -> str:
    return __version__


def jsonable(value: Any) -> Any:
    """``value`` as JSON types: arrays and tuples as lists, numpy scalars as numbers, NaN and ±inf as None."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "c":
            raise ParameterError(f"cannot write a complex array {value.shape} as JSON")
        if value.dtype.kind in "biu" or (value.dtype.kind == "f" and np.isfinite(value).all()):
            return value.tolist()
        return jsonable(value.tolist())
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        if len(value) >= FAST_LIST:  # a long history: numpy converts it at once when it is rectangular numbers
            try:
                arr = np.asarray(value)
            except ValueError:  # ragged
                arr = None
            if arr is not None and (arr.dtype.kind in "biu" or (arr.dtype.kind == "f" and np.isfinite(arr).all())):
                return arr.tolist()
        return [jsonable(v) for v in value]
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def split(value: Any, form: tuple[str, ...] | None) -> Any:
    """``value`` with its last axis split into the named parts of ``form`` (as is without one)."""
    if form is None or value is None:
        return value
    arr = np.asarray(value)
    return {name: arr[..., j] for j, name in enumerate(form)}


# ---------------------------------------------------------------------------------- case sections
def _tire_parts(tire: Tire) -> dict[str, Any]:
    """The parts of a tire by field name (ring, foundation, ...), absent optional parts left out."""
    return {f.name: getattr(tire, f.name) for f in dataclasses.fields(Tire) if getattr(tire, f.name) is not None}


def tire_tables(tire: Tire) -> dict[str, Any]:
    """The parts of a tire as case-file tables (``[ring]``, ``[foundation]``, ..., and a laminated ring's
    ``[materials]``)."""
    out = {name: dataclasses.asdict(part) for name, part in _tire_parts(tire).items() if name != "ring"}
    return {**ring_tables(tire.ring), **out}


def tire_units(tire: Tire) -> dict[str, dict[str, str]]:
    """The units of :func:`tire_tables`, per part and parameter."""
    units = {}
    for name, part in _tire_parts(tire).items():
        units[name] = {key: meta.get("unit", "") for key, meta in field_specs(type(part)).items()}
    units["ring"] = {key: units["ring"][key] for key in ring_tables(tire.ring)["ring"]}
    if tire.ring.plies is not None:
        units[MATERIALS] = {key: meta.get("unit", "") for key, meta in field_specs(Material).items() if key != "name"}
        units["ring"]["plies"] = {key: meta.get("unit", "") for key, meta in field_specs(Ply).items()}
    return units


def road_table(road: Any) -> dict[str, Any] | None:
    return None if road is None else road_to_dict(road)


def _excitation_tables(result: Any) -> dict[str, Any]:
    """The forcings of a time response as ``loads`` and ``excitation`` tables, with their sampled entries."""
    forcings = [f for f in result.forcings if f.loads]  # a load-less forcing (a roll's) adds nothing
    loads: list[Any] = []
    for forcing in forcings:
        for load in forcing.loads:
            if not any(load is x for x in loads):
                loads.append(load)
    tabled = tuple(TIME_FUNCTIONS.values())
    return {
        "loads": [load_to_dict(x, result.theta) for x in loads],
        "loads_sampled": [i for i, x in enumerate(loads) if not is_table_load(x)],
        "excitation": [forcing_to_dict(f, loads, result.t) for f in forcings],
        "excitation_sampled": [i for i, f in enumerate(forcings) if type(f.q) not in tabled],
    }


def section_entries(store: str, owner: Any, value: Any, *, sidecar: bool) -> dict[str, Any]:
    """The entries a case-file section ``store`` writes for ``value`` (a field of ``owner``)."""
    if store == "tire":
        return {"tire": tire_tables(value)}
    if store == "road":
        return {"road": road_table(value)}
    if store == "loads":
        entries: dict[str, Any] = {"loads": [load_to_dict(x, owner.theta) for x in value]}
        if sidecar:
            entries["loads_sampled"] = [i for i, x in enumerate(value) if not is_table_load(x)]
        return entries
    if store == "forcings":
        return _excitation_tables(owner)
    raise ValueError(f"unknown section store {store!r}")


# ----------------------------------------------------------------------------------------- documents
def _sections(obj: Any) -> list[tuple[str, Any, Any]]:
    """(store, owner, value) of the case sections of ``obj`` and of the results nested in it."""
    out = []
    for entry in outputs(type(obj)).values():
        if entry.store in SECTION_KEYS:
            out.append((entry.store, obj, entry.value(obj)))
    if dataclasses.is_dataclass(obj):
        for f, meta in stored_fields(type(obj)):
            if meta["store"] == "result":
                out.extend(_sections(getattr(obj, f.name)))
    return out


def document(obj: Any) -> dict[str, Any]:
    """The JSON document of ``obj``: every declared output of its class with ``units`` and ``descriptions``.

    A nested result (``store="result"``) adds its case sections (tire, loads); ``units["tire"]`` holds the
    units of every tire parameter.
    """
    doc: dict[str, Any] = {"ringtire_version": version()}
    units = {k: unit for k, (unit, _) in COMMON.items()}
    descriptions = {k: text for k, (_, text) in COMMON.items()}
    for key, entry in outputs(type(obj)).items():
        if entry.store in SECTION_KEYS:
            continue
        value = entry.value(obj)
        units[key], descriptions[key] = entry.unit, entry.description  # also of a key left out: the kind's keys
        if value is not None or not entry.omit_none:
            doc[key] = jsonable(split(value, entry.form))
    for store, owner, value in _sections(obj):
        doc.update(section_entries(store, owner, value, sidecar=False))
        for key in SECTION_KEYS[store]:
            units[key], descriptions[key] = SECTIONS[key]
        if store == "tire":
            units["tire"] = tire_units(value)  # type: ignore[assignment]
    doc["units"], doc["descriptions"] = units, descriptions
    return doc


def document_units(cls: type, extra: dict[str, Output] | None = None) -> dict[str, Any]:
    """The ``units`` of the documents of ``cls`` (without the per-parameter units of the tire)."""
    units = {k: unit for k, (unit, _) in COMMON.items()}
    for key, entry in {**outputs(cls), **(extra or {})}.items():
        if entry.store in SECTION_KEYS:
            units.update({k: SECTIONS[k][0] for k in SECTION_KEYS[entry.store]})
        else:
            units[key] = entry.unit
    for f, meta in stored_fields(cls) if dataclasses.is_dataclass(cls) else ():
        if meta["store"] == "result":
            nested = document_units(field_type(cls, f.name))
            units.update({k: v for k, v in nested.items() if k in SECTIONS})
    return units
