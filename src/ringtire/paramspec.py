"""The metadata of a parameter field (:func:`spec`: unit, bounds, thesis symbol, reference) and the one check of
every field of a parameter object against it (:func:`validate`), so that a bad value always produces the same
kind of message::

    Ring.thickness = -0.01 m: must be > 0 (h, Sec. 2.3)

and the rule of two optional fields of which exactly one is given (:func:`check_one_of`).

Used by the parameter classes of :mod:`ringtire.params` (which re-exports them) and by every options class.
"""

from __future__ import annotations

import math
from dataclasses import fields
from functools import cache
from typing import Any

from .exceptions import ParameterError

__all__ = ["spec", "validate", "check_one_of"]


def spec(
    unit: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    lt: float | None = None,
    symbol: str = "",
    ref: str = "",
    choices: tuple[str, ...] | None = None,
    optional: bool = False,
) -> dict[str, Any]:
    """Metadata of a parameter field: unit, bounds, thesis symbol and reference."""
    return dict(unit=unit, gt=gt, ge=ge, le=le, lt=lt, symbol=symbol, ref=ref, choices=choices, optional=optional)


def _where(meta: dict[str, Any]) -> str:
    parts = [p for p in (meta["symbol"], meta["ref"]) if p]
    return f" ({', '.join(parts)})" if parts else ""


def validate(obj: Any) -> None:
    """Check every field of a parameter dataclass against its :func:`spec`.

    Raises
    ------
    ParameterError
        Naming the class, the field, the value with its unit, and the rule.
    """
    if _valid_floats_and_choices(type(obj))(obj):  # every field a float within its bounds, a choice or an allowed None
        return
    for name, meta, numeric, bounds in _spec_fields(type(obj)):
        value = getattr(obj, name)
        if numeric and type(value) is float and bounds(value):  # the common case, decided without the rules' texts
            continue
        rule = _broken_rule(value, meta)
        if rule is not None:  # the message is built only for a bad value (validation runs on every build)
            unit = meta["unit"]
            shown = f"{type(obj).__name__}.{name} = {value!r}" + (f" {unit}" if unit not in ("", "-") else "")
            raise ParameterError(f"{shown}: {rule}")


def check_one_of(obj: Any, first: str, second: str) -> None:
    """Refuse a parameter dataclass in which both or neither of the optional fields ``first`` and ``second``
    are given (not None), their units those of their :func:`spec`.

    Raises
    ------
    ParameterError
        ``Tread: give exactly one of modulus (Pa) or stiffness (N/m^3), got modulus = None, stiffness = None``.
    """
    a, b = getattr(obj, first), getattr(obj, second)
    if (a is None) == (b is None):
        units = {f.name: f.metadata["unit"] for f in fields(obj) if f.name in (first, second)}
        raise ParameterError(
            f"{type(obj).__name__}: give exactly one of {first} ({units[first]}) or {second} ({units[second]}), "
            f"got {first} = {a!r}, {second} = {b!r}"
        )


@cache
def _spec_fields(cls: type) -> tuple[tuple[str, Any, bool, Any], ...]:
    """(name, spec, whether it is a number field, the test that a float meets its bounds) of the fields of ``cls``
    that :func:`validate` checks; ``nested`` ones check themselves."""
    return tuple(
        (f.name, f.metadata, f.metadata["choices"] is None, _bounds_test(f.metadata))
        for f in fields(cls)
        if "unit" in f.metadata and not f.metadata.get("nested")
    )


@cache
def _valid_floats_and_choices(cls: type) -> Any:
    """A test that every field :func:`validate` checks of a ``cls`` object passes its rule in the common case, in one
    expression (a study builds a part per design): a float within its bounds (:func:`_bounds`), a choice of its own
    type, or None where optional. False sends the object to :func:`validate`'s field by field checks (another type,
    a broken rule: they name it)."""
    names: dict[str, Any] = {"_inf": math.inf}
    terms = []
    for k, (name, meta, numeric, _) in enumerate(_spec_fields(cls)):
        v = f"o.{name}"
        if numeric:
            lo, hi, open_lo, open_hi = _bounds(meta)
            names[f"_lo{k}"], names[f"_hi{k}"] = lo, hi
            term = (
                f"(type({v}) is float and -_inf < {v} < _inf and {v} {'>' if open_lo else '>='} _lo{k} "
                f"and {v} {'<' if open_hi else '<='} _hi{k})"
            )
        else:
            names[f"_type{k}"], names[f"_choices{k}"] = type(meta["choices"][0]), tuple(meta["choices"])
            term = f"(type({v}) is _type{k} and {v} in _choices{k})"
        terms.append(f"({v} is None or {term})" if meta["optional"] else term)
    return eval(f"lambda o: {' and '.join(terms) or 'True'}", names)  # noqa: S307 (built from the fields' specs only)


def _bounds(meta: Any) -> tuple[float, float, bool, bool]:
    """(lowest, highest, whether the lowest is excluded, whether the highest is) of the bounds of ``meta``."""
    gt, ge, le, lt = meta["gt"], meta["ge"], meta["le"], meta.get("lt")
    lo = -math.inf if gt is None and ge is None else max(x for x in (gt, ge) if x is not None)
    hi = math.inf if le is None and lt is None else min(x for x in (le, lt) if x is not None)
    return lo, hi, gt is not None and gt == lo, lt is not None and lt == hi


def _bounds_test(meta: Any) -> Any:
    """A test that a float is finite and within the bounds of ``meta`` (False sends it to :func:`_broken_rule`,
    which names the rule it breaks)."""
    lo, hi, open_lo, open_hi = _bounds(meta)

    def within(value: float) -> bool:
        if not math.isfinite(value):
            return False
        return (value > lo if open_lo else value >= lo) and (value < hi if open_hi else value <= hi)

    return within


def _broken_rule(value: Any, meta: Any) -> str | None:
    """The rule of ``meta`` that ``value`` breaks, as a message tail, or None."""
    if value is None:
        return None if meta["optional"] else f"is required{_where(meta)}"
    if meta["choices"] is not None:
        # bool is an int: True == 1, so compare types too for flag fields.
        if value not in meta["choices"] or type(value) is not type(meta["choices"][0]):
            return f"must be one of {', '.join(map(repr, meta['choices']))}"
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f"must be a real number in {meta['unit']}{_where(meta)}"
    # Written as `not (value > gt)` so that NaN fails every bound.
    if not math.isfinite(value):
        return f"must be finite{_where(meta)}"
    if meta["gt"] is not None and not (value > meta["gt"]):
        return f"must be > {meta['gt']:g}{_where(meta)}"
    if meta["ge"] is not None and not (value >= meta["ge"]):
        return f"must be >= {meta['ge']:g}{_where(meta)}"
    if meta["le"] is not None and not (value <= meta["le"]):
        return f"must be <= {meta['le']:g}{_where(meta)}"
    if meta.get("lt") is not None and not (value < meta["lt"]):
        return f"must be < {meta['lt']:g}{_where(meta)}"
    return None
