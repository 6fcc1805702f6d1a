"""Results on disk: ``.npz`` arrays plus a JSON sidecar, and the JSON documents of the command line.

Every result declares its outputs once, on its fields and in its ``OUTPUTS`` (:mod:`ringtire.schema`);
this module is the public face of the generic machinery that walks them:

- :func:`save_result` writes ``PATH.npz`` (every array, exactly) and ``PATH.json`` (the tire, the loads or
  excitation, the road, the iteration record, the ringtire version) of a
  :class:`~ringtire.StaticResult`, :class:`~ringtire.solvers.results.DynamicResult` or
  :class:`~ringtire.contact.ContactResult`; :func:`load_result` validates the files and rebuilds the
  result bit for bit (:mod:`ringtire.io.store`).
- :func:`result_to_json`, :func:`dynamic_result_to_json` and :func:`contact_result_to_json` are the
  self-describing documents of ``ringtire static|dynamic|contact --json``: every output in SI units, with
  ``units`` and ``descriptions`` (:mod:`ringtire.io.documents`); :func:`modes_to_json`,
  :func:`stiffness_to_json`, :func:`cleat_pass_to_json`, :func:`roll_to_json` and :func:`campbell_to_json`
  those of ``modes``, ``stiffness``, ``cleat``, ``roll`` and ``campbell`` (:mod:`ringtire.io.runs`).
- The ``*_summary_lines`` are the short text the command line prints (:mod:`ringtire.io.text`).

Non-finite numbers are written as ``null`` in every JSON file.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..solvers.results import ContactResult, DynamicResult, StaticResult
from . import store
from .documents import document, document_units, jsonable
from .runs import CurveRun, ModesRun, ResistanceRun, RollRun, SweepRun
from .text import (
    campbell_summary_lines,
    cleat_summary_lines,
    comparison_lines,
    contact_summary_lines,
    dynamic_summary_lines,
    modes_summary_lines,
    resistance_summary_lines,
    roll_summary_lines,
    section_summary_lines,
    stiffness_summary_lines,
    summary_lines,
)

__all__ = [
    "save_result",
    "load_result",
    "result_to_json",
    "dynamic_result_to_json",
    "modes_to_json",
    "section_to_json",
    "section_summary_lines",
    "contact_result_to_json",
    "stiffness_to_json",
    "cleat_pass_to_json",
    "contact_summary_lines",
    "stiffness_summary_lines",
    "cleat_summary_lines",
    "write_json",
    "summary_lines",
    "comparison_lines",
    "dynamic_summary",
    "dynamic_summary_lines",
    "modes_summary_lines",
    "FORMAT",
    "FORMAT_VERSION",
    "DYNAMIC_FORMAT",
    "DYNAMIC_FORMAT_VERSION",
    "JSON_UNITS",
    "DYNAMIC_JSON_UNITS",
    "MODES_JSON_UNITS",
    "CONTACT_FORMAT",
    "CONTACT_FORMAT_VERSION",
    "CONTACT_JSON_UNITS",
    "SWEEP_JSON_UNITS",
    "roll_to_json",
    "roll_summary_lines",
    "resistance_to_json",
    "resistance_summary_lines",
    "RESISTANCE_JSON_UNITS",
    "campbell_to_json",
    "campbell_summary_lines",
    "ROLL_JSON_UNITS",
    "CAMPBELL_JSON_UNITS",
]

#: The sidecar's ``format`` of each saved result, and the version of the layout (the same for all).
FORMAT = store.format_name(StaticResult)
DYNAMIC_FORMAT = store.format_name(DynamicResult)
CONTACT_FORMAT = store.format_name(ContactResult)
FORMAT_VERSION = DYNAMIC_FORMAT_VERSION = CONTACT_FORMAT_VERSION = store.FORMAT_VERSION

#: Unit of every key of each document ("-" = dimensionless, "" = not a quantity), from the declarations.
JSON_UNITS = document_units(StaticResult)
DYNAMIC_JSON_UNITS = document_units(DynamicResult)
CONTACT_JSON_UNITS = document_units(ContactResult)
MODES_JSON_UNITS = document_units(ModesRun)
SWEEP_JSON_UNITS = document_units(CurveRun)
ROLL_JSON_UNITS = document_units(RollRun)
CAMPBELL_JSON_UNITS = document_units(SweepRun)
RESISTANCE_JSON_UNITS = document_units(ResistanceRun)
#: Suffixes of the two files of a saved result (either names the pair).
SUFFIXES = (".npz", ".json")


def _base(path: str | Path) -> Path:
    p = Path(path)
    return p.with_suffix("") if p.suffix in SUFFIXES else p


# ------------------------------------------------------------------------------------------ save/load
def save_result(result: StaticResult | DynamicResult | ContactResult, path: str | Path) -> tuple[Path, Path]:
    """Write ``path.npz`` (arrays) and ``path.json`` (everything else); return both paths.

    A suffix ``.npz`` or ``.json`` on ``path`` is dropped. Loads that are not tables (a
    :class:`~ringtire.DistributedLoad` of callables) are stored as samples on the result grid and listed
    under ``loads_sampled`` (time functions that are not tables likewise, at the result's times); the load
    harmonics themselves are stored exactly, so :func:`load_result` reproduces every result array. A
    contact's road is a ``[road]`` table: a road read from a file needs that file when it is loaded again.

    Raises
    ------
    ParameterError
        ``result`` is not a result, or holds NaN (or inf where it must be finite): it could not be read back.
    """
    if not store.is_saved(result):
        raise ParameterError(
            f"save_result: expected a StaticResult, DynamicResult or ContactResult, got {type(result).__name__}"
        )
    if isinstance(result, ContactResult) and result.static.rotation is not None:
        raise ParameterError("save_result: a rolling contact result (rotation) cannot be saved yet; use the JSON")
    return store.save(result, _base(path))


def load_result(path: str | Path) -> StaticResult | DynamicResult | ContactResult:
    """Read a result written by :func:`save_result` (``path``, ``path.npz`` or ``path.json``).

    Returns a :class:`~ringtire.StaticResult`, a :class:`~ringtire.solvers.results.DynamicResult` or a
    :class:`~ringtire.contact.ContactResult`, as the sidecar's ``format`` says. Everything read is checked
    against the result's declared fields (presence, types, array shapes and dtypes, finite values).

    Raises
    ------
    ParameterError
        The files are not a saved result, or are inconsistent; the message names the file and the field.
    OSError
        A file cannot be read.
    """
    p = Path(path)
    if p.suffix not in SUFFIXES and p.is_file():
        raise ParameterError(
            f"{p}: not a saved result: give the base name, PATH.npz or PATH.json of the pair save_result writes"
        )
    base = _base(p)
    sidecar = base.with_name(base.name + ".json")
    meta = store.read_sidecar(sidecar)
    fmt = meta.get("format")
    cls = store.result_classes().get(fmt) if isinstance(fmt, str) else None
    if cls is None:
        raise ParameterError(
            f"{sidecar}: not a saved StaticResult, DynamicResult or ContactResult (format must be {FORMAT!r}, "
            f"{DYNAMIC_FORMAT!r} or {CONTACT_FORMAT!r})"
        )
    return store.load(cls, meta, base, sidecar)


# ------------------------------------------------------------------------------------------------ JSON
#: A top-level value of a document whose compact JSON is longer than this [characters] is written on one
#: line (a long history); shorter ones are indented for reading.
INDENT_BELOW = 4000


def _compact(value: Any) -> str:
    """``value`` as compact strict JSON: directly when it holds JSON types only (a document's lists), else
    through :func:`~ringtire.io.documents.jsonable` (numpy types, NaN and ±inf)."""
    try:
        return json.dumps(value, allow_nan=False, separators=(",", ":"))
    except (TypeError, ValueError):
        return json.dumps(jsonable(value), allow_nan=False, separators=(",", ":"))


def write_json(data: Any, path: str | Path) -> Path:
    """Write ``data`` as strict JSON (numpy types converted, NaN and ±inf as null); return the path.

    A dict is written one top-level key per line: short values indented, long ones (the histories of a
    dynamic run or a roll) compact on one line. Each key is converted and encoded in turn, so that
    python's C encoder does the work (``indent`` would make it fall back to pure Python, ~10x slower) and
    only one key's text is held at a time.
    """
    path = Path(path)
    with path.open("w", encoding="utf-8") as fh:
        if not isinstance(data, dict):
            fh.write(_compact(data) + "\n")
            return path
        fh.write("{")
        for i, (key, value) in enumerate(data.items()):
            text = _compact(value)
            if len(text) < INDENT_BELOW:
                text = json.dumps(json.loads(text), allow_nan=False, indent=1).replace("\n", "\n ")
            fh.write(f"{',' if i else ''}\n {json.dumps(str(key))}: {text}")
        fh.write("\n}\n")
    return path


def result_to_json(result: StaticResult) -> dict[str, Any]:
    """A JSON-ready document of a static result: fields on the result grid (SI), key numbers, parameters.

    Keys: see :data:`JSON_UNITS` (the document repeats it under ``units``, and the model parameters with
    their units under ``tire`` and ``units["tire"]``).
    """
    return document(result)


def dynamic_result_to_json(result: DynamicResult) -> dict[str, Any]:
    """A JSON-ready document of a time response (SI units; keys in :data:`DYNAMIC_JSON_UNITS`).

    Histories are per step (``t``, ``hub_force`` {x, z} with its ``_stiffness`` and ``_damping`` parts,
    ``u_r_bottom``, ``displacements`` at ``output_angles``, ``collapsed_fraction``, ``collapsed_arcs``,
    ``iterations``, ``energy``); ``snapshots`` hold the deformed ring on the quadrature grid at the snapshot
    times. The document repeats its units under ``units`` and explains its keys under ``descriptions``.
    """
    return document(result)


def dynamic_summary(result: DynamicResult) -> dict[str, Any]:
    """Key numbers of a time response, JSON-ready (:meth:`~ringtire.solvers.results.DynamicResult.summary`)."""
    return result.summary()


def contact_result_to_json(result: ContactResult) -> dict[str, Any]:
    """A JSON-ready document of a :class:`~ringtire.contact.ContactResult` (SI units; keys in
    :data:`CONTACT_JSON_UNITS`).

    The key numbers (``deflection``, ``force`` {x, z} of the road on the tire, ``hub_force``,
    ``contact_length``, ``contact_edges``, ``peak_pressure``, ``collapsed_arcs``), the pressure along the
    road (``pressure`` {x, p}), the fields on the quadrature grid (``theta``, ``pressure_force``, ``gap``,
    centroid ``u_r``, ``u_theta``, ``beta``, ``tread_displacement``), the ``road``, ``tire`` and ``loads``
    as case-file tables, and ``units`` and ``descriptions``.
    """
    return document(result)


def modes_to_json(modes: Any) -> dict[str, Any]:
    """A JSON-ready document of :func:`~ringtire.solvers.modal.natural_frequencies`.

    ``modes`` is the list of {``n``, ``frequency_hz``, ``kind``} (three per wave number n, ascending);
    ``lowest`` maps each kind to its lowest frequency per n (null where n has no mode of that kind).
    """
    return document(ModesRun(modes))


def section_to_json(section: Any) -> dict[str, Any]:
    """A JSON-ready document of a ring's section (:func:`~ringtire.model.ring.ring_section`, ``ringtire
    section``): EA, EI, coupling, kGA, mass per length, neutral radius, the equivalent (E_theta, G, h)."""
    return document(section)


def stiffness_to_json(results: list[Any]) -> dict[str, Any]:
    """A JSON-ready document of a force-deflection curve (:func:`~ringtire.contact.stiffness_curve`,
    thesis Table 4): lists ``deflection`` and ``force_z`` (and ``force_x``, ``hub_force_*``,
    ``contact_length``, ``contact_edges``, ``peak_pressure``, ``collapsed_arcs``, ``iterations``), one entry
    per deflection; keys in :data:`SWEEP_JSON_UNITS`.
    """
    results = tuple(results)
    return document(CurveRun(results, road=results[0].road if results else None))


def cleat_pass_to_json(positions: Any, results: list[Any], *, road: Any = None) -> dict[str, Any]:
    """A JSON-ready document of a quasi-static cleat pass (:func:`~ringtire.contact.cleat_pass`, Figs. 17-18).

    Lists ``position`` (the road shifts), ``force_x``, ``force_z`` (the road's reaction on the tire) and
    ``hub_force_*``, ``contact_length``, ``contact_edges``, ``peak_pressure``, ``collapsed_arcs``,
    ``iterations`` per position; ``deflection`` (one value) and the ``road`` before shifting (``road``, or
    the first result's road shifted back).
    """
    results = tuple(results)
    pos = np.atleast_1d(np.asarray(positions, dtype=float))
    if pos.size != len(results):
        raise ParameterError(f"cleat_pass_to_json: {pos.size} positions but {len(results)} results")
    if road is None and results:
        road = results[0].road.shifted(-float(pos[0]))
    return document(CurveRun(results, positions=pos, road=road))


def roll_to_json(
    result: DynamicResult, plan: Any, *, road: Any = None, quasi: Any = None, resistance: Any = None
) -> dict[str, Any]:
    """A JSON-ready document of a roll (:func:`ringtire.rolling.roll`): axle and road forces against time and
    obstacle position, the speed in all its forms, the critical speed and the time-step rule.

    ``quasi`` is the (times, shifts, forces) of :func:`ringtire.rolling.quasi_static_reference`, or None;
    ``resistance`` the :class:`~ringtire.resistance.RollingResistance` at the roll's speed, or None.
    """
    return document(RollRun(result, plan, road=road, quasi=quasi, resistance=resistance))


def resistance_to_json(sweep: Any) -> dict[str, Any]:
    """A JSON-ready document of :func:`ringtire.resistance.resistance_sweep` (speeds × loads)."""
    return document(ResistanceRun(sweep))


def campbell_to_json(sweep: Any) -> dict[str, Any]:
    """A JSON-ready document of :func:`ringtire.rolling.campbell_sweep` (keys in :data:`CAMPBELL_JSON_UNITS`)."""
    return document(SweepRun(sweep))
