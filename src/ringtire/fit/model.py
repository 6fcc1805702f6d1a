"""The fitted parameters (their scaling and bounds) and the model's predictions of each kind of data set.

A fitted parameter is a numeric field of a part of the tire (``ring``, ``foundation``, ``tread``,
``inflation``) that the base case sets. It is varied in a scaled coordinate ``x``: ``x = ln(v / v0)`` for a
parameter whose rule keeps it positive (moduli, stiffnesses, thicknesses: they span decades), ``x = (v − v0)
/ s`` with ``s = max(|v0|, (upper − lower) / 2)`` otherwise; ``v0`` is the base case's value, so x = 0 at the
start. Default bounds come from the parameter's own rule (:func:`ringtire.params.spec`): a positive
parameter may move by :data:`DEFAULT_DECADES` decades either way, clipped to its rule; a parameter without a
finite rule on both sides needs ``[fit.bounds]``.

The predictions: ``stiffness`` the vertical force F_z [N] of the road contact on a flat road at each
deflection (:func:`~ringtire.contact.stiffness_curve`); ``cleat`` the axle forces of a roll over a cleat
(:func:`~ringtire.rolling.roll`, one Newmark run per parameter set); ``contact_length`` the contact length [m] at each load
or deflection; ``frequencies`` the lowest natural frequency [Hz] at each n (of the mode kind given, where
the data name one): one stacked eigenproblem for a whole batch of parameter sets
(:func:`~ringtire.study.outputs.batch_frequencies`). The contact kinds solve per parameter set.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ModelValidityWarning, ParameterError
from ..io.case_keys import TIRE_PARTS, DottedKey, case_part, split_key, with_keys
from ..io.case_schema import field_specs
from ..io.units import show_key, show_value
from .data import DATA_KINDS, DataSet

__all__ = ["Parameter", "make_parameter", "with_values", "predict", "check_data_fits", "DEFAULT_DECADES", "PARTS"]

#: Decades a positive parameter may move either way from its base value without ``[fit.bounds]``.
DEFAULT_DECADES = 3.0
#: The parts of the tire whose fields may be fitted.
PARTS = TIRE_PARTS


@dataclass(frozen=True)
class Parameter(DottedKey):
    """A fitted parameter: its dotted ``key``, SI ``unit``, thesis ``symbol``, base value, bounds (SI) and
    whether it is fitted in its logarithm."""

    key: str
    unit: str
    symbol: str
    base: float
    lower: float
    upper: float
    log: bool

    @property
    def width(self) -> float:
        """The unit of the linear scaled coordinate."""
        return max(abs(self.base), 0.5 * (self.upper - self.lower))

    def to_x(self, value: Any) -> Any:
        v = np.asarray(value, dtype=float)
        return np.log(v / self.base) if self.log else (v - self.base) / self.width

    def to_value(self, x: Any) -> Any:
        xv = np.asarray(x, dtype=float)
        return self.base * np.exp(xv) if self.log else self.base + self.width * xv

    @property
    def x_bounds(self) -> tuple[float, float]:
        return float(self.to_x(self.lower)), float(self.to_x(self.upper))


def _rule_bounds(meta: Mapping[str, Any]) -> tuple[float, float, bool]:
    """(lower, upper, positive) of a field's rule; ±inf where the rule sets none."""
    lo = max([b for b in (meta.get("gt"), meta.get("ge")) if b is not None], default=-math.inf)
    hi = min([b for b in (meta.get("lt"), meta.get("le")) if b is not None], default=math.inf)
    return float(lo), float(hi), lo >= 0


def make_parameter(case: Any, key: Any, bounds: tuple[float, float] | None = None, *, where: str) -> Parameter:
    """The :class:`Parameter` of dotted ``key`` in ``case``, with ``bounds`` (SI) or the default ones.

    Raises
    ------
    ParameterError
        The key does not exist, is not a number that can vary (a choice, a flag, an unset optional key), the
        base case lacks its section, or the bounds have lower >= upper, exclude the base value or break the
        parameter's rule.
    """
    if not isinstance(key, str) or key.count(".") != 1 or key.split(".")[0] not in PARTS:
        raise ParameterError(
            f'{where} {show_value(key)}: expected a dotted key of {", ".join(PARTS)}, e.g. "foundation.k_r"'
        )
    section, name = split_key(key)
    part = case_part(case, section)
    if part is None:
        raise ParameterError(f"{where} {show_key(key)}: the base case has no [{section}] section")
    specs = field_specs(type(part))
    if name not in specs:
        raise ParameterError(f"{where} {show_key(key)}: no such key of [{section}] (keys: {', '.join(specs)})")
    meta, value = specs[name], getattr(part, name)
    if meta.get("choices") is not None or isinstance(value, bool):
        raise ParameterError(f"{where} {show_key(key)}: a choice ({show_value(value)}), not a number: it cannot vary")
    if not isinstance(value, (int, float)):
        raise ParameterError(f"{where} {show_key(key)}: not set in the base case ({show_value(value)}): it cannot vary")
    unit = meta.get("unit") or "-"
    lo, hi, positive = _rule_bounds(meta)
    log = positive and value > 0
    if bounds is None:
        if log:
            factor = 10.0**DEFAULT_DECADES
            lower, upper = max(value / factor, lo), min(value * factor, hi)
        elif math.isfinite(lo) and math.isfinite(hi):
            lower, upper = lo, hi
        else:
            raise ParameterError(
                f"{where} {show_key(key)}: its rule sets no finite range ({unit}): give [fit.bounds] {show_key(key)}"
            )
    else:
        lower, upper = map(float, bounds)
        shown = f"{where}: [fit.bounds] {show_key(key)} = [{lower:g}, {upper:g}] {unit}"
        if not lower < upper:
            raise ParameterError(f"{shown}: lower must be < upper")
        if not lower <= value <= upper:
            raise ParameterError(f"{shown}: excludes the base value {value:g} {unit}")
        if lower < lo or upper > hi or (log and not lower > 0):
            raise ParameterError(f"{shown}: outside the rule of {key} ({lo:g} .. {hi:g} {unit}; > 0 to fit in log)")
    if (log and lower == 0) or lower == upper:
        raise ParameterError(f"{where} {show_key(key)}: bounds [{lower:g}, {upper:g}] {unit} leave no range to fit")
    return Parameter(key=key, unit=unit, symbol=str(meta.get("symbol") or name), base=float(value), lower=lower,
                     upper=upper, log=log)  # fmt: skip


def with_values(case: Any, parameters: Sequence[Parameter], values: Sequence[float]) -> Any:
    """``case`` with the fitted parameters set to ``values`` (SI): its parts replaced and so re-validated."""
    return with_keys(case, {p.key: float(v) for p, v in zip(parameters, values, strict=False)})


def check_data_fits(case: Any, data: Sequence[DataSet], parameters: Sequence[Parameter], *, where: str) -> None:
    """Refuse data the base case cannot predict, and fewer data points than one more than the parameters.

    Raises
    ------
    ParameterError
        A contact kind on a case without a ``[tread]``; frequencies without ``[ring] density``; too few points.
    """
    for d in data:
        kind = DATA_KINDS[d.kind]
        if kind.contact and case.tire.tread is None:
            raise ParameterError(
                f"{where} data {show_value(d.label)}: kind = {d.kind!r} needs a road contact: the base case has no "
                "[tread] (thickness, modulus)"
            )
        if kind.density and case.tire.ring.density is None:
            raise ParameterError(f"{where} data {show_value(d.label)}: kind = {d.kind!r} needs [ring] density (kg/m^3)")
    points = sum(d.size for d in data)
    if points <= len(parameters):
        raise ParameterError(
            f"{where}: {points} data points for {len(parameters)} parameters: need at least {len(parameters) + 1} "
            "(one more than the parameters, for the residual variance)"
        )


def _contact_options(case: Any) -> dict[str, Any]:
    return case.contact_options(deflection=1.0).solver_kwargs()


def _contact_prediction(case: Any, d: DataSet) -> np.ndarray:
    from ..contact import solve_contact, stiffness_curve

    options = _contact_options(case)
    if d.kind == "stiffness" or "deflection" in d.x:
        results = stiffness_curve(case.tire, None, d.x["deflection"], **options)
    else:
        results = [solve_contact(case.tire, None, load=float(f), **options) for f in d.x["load"]]
    if d.kind == "stiffness":
        return np.array([r.force[1] for r in results])
    return np.array([r.contact_length for r in results])


#: Cut-off harmonic of a cleat test's roll without ``harmonics`` in its [[data]] table (as the example roll).
CLEAT_HARMONICS = 32


def _cleat_prediction(case: Any, d: DataSet) -> np.ndarray:
    """The axle forces F_x, F_z [N] of a roll over the data set's cleat, at its times (linear interpolation
    of the time steps). The roll's warnings (a time step coarse for accuracy) are dropped: they would repeat
    at every evaluation."""
    from ..roads import Cleat
    from ..rolling import plan_roll, roll

    o = d.options
    t = d.x["time"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        plan = plan_roll(case.tire, Cleat(**o["cleat"]), speed=o["speed"], deflection=o["deflection"],
                         harmonics=o.get("harmonics", CLEAT_HARMONICS), hoop_tension_choice=case.hoop_tension,
                         dt=o.get("step"), start=o.get("start"), duration=float(t.max()))  # fmt: skip
        result = roll(case.tire, Cleat(**o["cleat"]), plan, progress=False)
    hub = result.hub_force
    out = np.empty(d.size)
    for j, channel in enumerate(DATA_KINDS["cleat"].channels):
        mask = np.array([k == channel for k in d.kinds])
        out[mask] = np.interp(t[mask], result.t, hub[:, j])
    return out


def _frequencies(cases: Sequence[Any], d: DataSet) -> np.ndarray:
    n = d.x["n"].astype(int)
    if not d.kinds or all(k in ("", "lowest") for k in d.kinds):
        from ..study.outputs import batch_frequencies

        return batch_frequencies([c.tire for c in cases], int(n.max()))[:, n]
    from ..solvers.modal import natural_frequencies

    out = np.empty((len(cases), len(n)))
    for i, case in enumerate(cases):
        modes = natural_frequencies(case.tire, int(n.max()))
        for j, (nj, kind) in enumerate(zip(n, d.kinds, strict=False)):
            out[i, j] = modes.frequency_hz[nj, 0] if kind in ("", "lowest") else modes.lowest(kind)[nj]
    if not np.all(np.isfinite(out)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(out), axis=0))[0])
        raise ParameterError(f"data {d.label!r}: no mode of kind {d.kinds[bad]!r} at n = {n[bad]}")
    return out


def predict(cases: Sequence[Any], data: Sequence[DataSet]) -> list[np.ndarray]:
    """The model's values of every data set for every case: per data set an array (len(cases), points)."""
    out = []
    for d in data:
        if d.kind == "frequencies":
            out.append(_frequencies(cases, d))
        elif d.kind == "cleat":
            out.append(np.stack([_cleat_prediction(c, d) for c in cases]))
        else:
            out.append(np.stack([_contact_prediction(c, d) for c in cases]))
    return out
