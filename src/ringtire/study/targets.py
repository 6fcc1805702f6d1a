"""Targets of a study (``[targets]``): equalities, bounds and objectives on the outputs.

.. code-block:: toml

    [targets]
    vertical_stiffness = "200 kN/m"          # equal to
    peak_pressure = { max = "250 kPa" }      # at most (min = ... at least; both: a band)
    mass = "min"                             # an objective: "min" or "max"
    frequencies = { n = 2, min = "40 Hz" }   # a modal output names its wave number n
    # frequencies = { n = 3, goal = "max" }  # an objective on a modal output

:func:`parse_targets` checks them against the outputs the study computes.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..exceptions import ParameterError
from ..io.units import show_key, show_value, to_si
from .outputs import OUTPUTS

__all__ = ["Target", "parse_targets"]


@dataclass(frozen=True)
class Target:
    """One target on an output (``n``: the wave number of a modal output, else None).

    ``equal`` [the output's unit] is a value to meet; ``low``/``high`` bounds (±inf when absent);
    ``objective`` is ``"min"``, ``"max"`` or ``""``.
    """

    output: str
    n: int | None = None
    equal: float | None = None
    low: float = -math.inf
    high: float = math.inf
    objective: str = ""

    @property
    def label(self) -> str:
        return self.output if self.n is None else f"{self.output}[n={self.n}]"

    @property
    def is_objective(self) -> bool:
        return bool(self.objective)

    def describe(self) -> str:
        unit = OUTPUTS[self.output].unit
        if self.objective:
            return f"{self.label}: {self.objective}imise"
        if self.equal is not None:
            return f"{self.label} = {self.equal:g} {unit}"
        parts = [
            f">= {self.low:g}" if math.isfinite(self.low) else "",
            f"<= {self.high:g}" if math.isfinite(self.high) else "",
        ]
        return f"{self.label} {' and '.join(p for p in parts if p)} {unit}"


def parse_targets(table: Mapping[str, Any], computed: Sequence[str], *, where: str) -> tuple[Target, ...]:
    """``[targets]`` → targets, each on an output the study computes.

    Raises
    ------
    ParameterError
        An unknown output, an output not in ``[outputs] keys``, a value whose unit does not fit the output,
        ``min > max``, a modal output without ``n`` (or with an ``n`` above ``modes``).
    """
    targets = []
    for name, spec in table.items():
        at = f"{where} {show_key(name)}"
        if name not in OUTPUTS:
            raise ParameterError(f"{at}: unknown output (known: {', '.join(OUTPUTS)})")
        if name not in computed:
            raise ParameterError(f"{at}: a target on an output the study does not compute (add it to [outputs] keys)")
        unit = OUTPUTS[name].unit
        n = None
        if isinstance(spec, Mapping):
            bad = [k for k in spec if k not in ("min", "max", "n", "equal", "goal")]
            if bad:
                raise ParameterError(f"{at}: unknown key {show_key(bad[0])} (keys: min, max, equal, goal, n)")
            n = spec.get("n")
            if OUTPUTS[name].modal and (isinstance(n, bool) or not isinstance(n, int) or n < 0):
                raise ParameterError(f"{at}: n = {show_value(n)}: a modal output's target names its wave number n >= 0")
            if not OUTPUTS[name].modal and n is not None:
                raise ParameterError(f"{at}: n = {show_value(n)}: only a modal output has a wave number")
            spec = {k: v for k, v in spec.items() if k != "n"}
            if set(spec) == {"goal"}:
                goal = spec["goal"]
                if goal not in ("min", "max"):
                    raise ParameterError(f'{at}: goal = {show_value(goal)}: must be "min" or "max"')
                spec = goal
            elif set(spec) == {"equal"}:
                spec = spec["equal"]
            elif "goal" in spec:
                raise ParameterError(f"{at}: goal is an objective of its own: give it without min, max or equal")
        elif OUTPUTS[name].modal:
            raise ParameterError(f'{at}: a modal output\'s target is a table naming n, e.g. {{ n = 2, min = "40 Hz" }}')
        if isinstance(spec, str) and spec in ("min", "max"):
            targets.append(Target(name, n=n, objective=spec))
        elif isinstance(spec, Mapping):
            if not spec:
                raise ParameterError(f"{at}: give min, max or equal")
            low = to_si(spec["min"], unit, where=f"{at} min") if "min" in spec else -math.inf
            high = to_si(spec["max"], unit, where=f"{at} max") if "max" in spec else math.inf
            if low > high:
                raise ParameterError(f"{at}: min = {low:g} {unit} > max = {high:g} {unit}")
            targets.append(Target(name, n=n, low=low, high=high))
        else:
            targets.append(Target(name, n=n, equal=to_si(spec, unit, where=at)))
    objectives = [t for t in targets if t.is_objective]
    if len(objectives) > 2:
        raise ParameterError(f"{where}: {len(objectives)} objectives: at most two (a Pareto front of two)")
    return tuple(targets)
