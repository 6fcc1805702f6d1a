"""A case written back as tables: the inverse of reading, for result sidecars and ``case_to_dict``.

Every function returns plain Python (dicts, lists, SI numbers, strings) with the structure of a case
file, so that :func:`ringtire.io.config.parse_case` of the output gives the objects back.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import fields
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..excitations import TIME_FUNCTIONS, Forcing, Sampled
from ..loads import DistributedLoad
from ..params import Tire
from ..roads import ROAD_TYPES
from ..solvers.options import ContactOptions
from .case import Case
from .case_layup import ring_tables
from .case_options import TimeOptions
from .case_schema import LOAD_TYPES, time_function_name

__all__ = [
    "case_to_dict",
    "load_to_dict",
    "forcing_to_dict",
    "road_to_dict",
    "time_function_to_dict",
    "is_table_load",
]


def is_table_load(load: Any) -> bool:
    """Whether a load can be written as a ``[[loads]]`` table exactly (not a DistributedLoad of callables)."""
    if type(load) not in LOAD_TYPES.values():
        return False
    return not (type(load) is DistributedLoad and (callable(load.radial) or callable(load.tangential)))


def _floats(values: Any) -> list[float]:
    return [float(v) for v in np.asarray(values, dtype=float)]


def load_to_dict(load: Any, theta: Any = None) -> dict[str, Any]:
    """A load as a ``[[loads]]`` table (SI numbers), the inverse of parsing.

    A :class:`~ringtire.DistributedLoad` given by callables, or a load of another class, is stored as
    samples at the angles ``theta`` [rad] (required then, e.g. a result's grid).
    """
    if is_table_load(load):
        out: dict[str, Any] = {"type": next(k for k, cls in LOAD_TYPES.items() if type(load) is cls)}
        for f in fields(load):
            value = getattr(load, f.name)
            if value is not None:
                out[f.name] = value if f.name == "edge" or not isinstance(load, DistributedLoad) else _floats(value)
        return out
    if theta is None:
        raise ParameterError(f"load {load!r} is not a table load: give theta (rad) to store it as samples")
    th = np.asarray(theta, dtype=float)
    samples = np.asarray(load.sample(th), dtype=float)
    return {
        "type": "distributed",
        "theta": th.tolist(),
        "radial": samples[:, 0].tolist(),
        "tangential": samples[:, 1].tolist(),
        "edge": getattr(load, "edge", "outer"),
    }


def case_to_dict(case: Case, theta: Any = None) -> dict[str, Any]:
    """A case as a mapping with the TOML structure (SI numbers); ``parse_case`` of it gives the case back.

    ``theta`` [rad] are the angles at which loads without a table form are sampled (see :func:`load_to_dict`).
    """
    out: dict[str, Any] = {}
    for f in fields(Tire):
        part = getattr(case.tire, f.name)
        if f.name == "ring":
            tables = ring_tables(part)
            out.update({k: {n: v for n, v in t.items() if v is not None} for k, t in tables.items()})
        elif part is not None:  # an optional part of the tire that is absent
            out[f.name] = {k: v for k, v in dataclasses.asdict(part).items() if v is not None}
    out["loads"] = [load_to_dict(load, theta) for load in case.loads]
    out["solver"] = {k: v for k, v in case.solver.kwargs().items() if v is not None}
    if case.time is not None:
        out["time"] = {f.name: _plain(getattr(case.time, f.name)) for f in fields(TimeOptions)}
    if case.excitation:
        out["excitation"] = [forcing_to_dict(f, case.loads) for f in case.excitation]
    if case.road is not None:
        out["road"] = road_to_dict(case.road)
    if case.contact is not None:
        out["contact"] = {f.name: getattr(case.contact, f.name) for f in fields(ContactOptions)}
        out["contact"] = {k: v for k, v in out["contact"].items() if v is not None}
    for name in ("rotation", "roll"):
        part = getattr(case, name)
        if part is not None:
            out[name] = {k: v for k, v in dataclasses.asdict(part).items() if v is not None}
    return out


def road_to_dict(road: Any) -> dict[str, Any]:
    """A road as a ``[road]`` table (SI numbers; its ``describe()``), the inverse of parsing.

    Raises
    ------
    ParameterError
        The road is not one of :data:`ringtire.roads.ROAD_TYPES`.
    """
    if type(road) not in ROAD_TYPES.values() or not hasattr(road, "describe"):
        raise ParameterError(
            f"road_to_dict: {type(road).__name__} is not a road of a case file "
            f"(one of {', '.join(c.__name__ for c in ROAD_TYPES.values())})"
        )
    return dict(road.describe())


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def time_function_to_dict(q: Any, t: Any = None) -> dict[str, Any]:
    """A time function as an ``[[excitation]]`` table without its ``loads`` key (SI numbers).

    A time function of another class than those of :data:`~ringtire.excitations.TIME_FUNCTIONS` is stored
    as ``"sampled"`` at the times ``t`` [s] (required then, e.g. a result's time grid).
    """
    if type(q) in TIME_FUNCTIONS.values():
        out: dict[str, Any] = {"type": time_function_name(q)}
        for f in fields(q):
            out[f.name] = _floats(getattr(q, f.name)) if type(q) is Sampled else getattr(q, f.name)
        return out
    if t is None:
        raise ParameterError(
            f"time function {q!r} is not one of {', '.join(TIME_FUNCTIONS)}: give t (s) to store it as samples"
        )
    tt = np.asarray(t, dtype=float)
    return {"type": "sampled", "t": _floats(tt), "q": _floats(q(tt))}


def forcing_to_dict(forcing: Forcing, loads: Sequence[Any], t: Any = None) -> dict[str, Any]:
    """A :class:`~ringtire.excitations.Forcing` as an ``[[excitation]]`` table indexing ``loads``.

    ``loads`` are the case's loads; each load of the forcing must be one of them (the same object).
    ``t`` [s]: where a time function without a table form is sampled (see :func:`time_function_to_dict`).
    """
    indices = []
    for load in forcing.loads:
        found = [i for i, x in enumerate(loads) if x is load]
        if not found:
            raise ParameterError(f"forcing_to_dict: load {load!r} of the forcing is not among the case's loads")
        indices.append(found[0])
    return {**time_function_to_dict(forcing.q, t), "loads": indices}
