"""The result of a fit: estimates with intervals, correlations, residuals per data set, the starts, a summary."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..version import __version__
from .data import DATA_KINDS, DataSet
from .model import Parameter
from .uncertainty import LEVEL, Uncertainty

__all__ = ["Estimate", "Misfit", "Start", "FitResult"]


@dataclass(frozen=True)
class Estimate:
    """A fitted value (SI) with its standard error and 95 % interval (None where undetermined)."""

    parameter: Parameter
    value: float
    standard_error: float | None
    lower: float | None
    upper: float | None

    @property
    def determined(self) -> bool:
        return self.standard_error is not None

    def contains(self, value: float) -> bool:
        """Whether ``value`` lies in the 95 % interval (False where undetermined)."""
        return self.lower is not None and self.upper is not None and self.lower <= value <= self.upper

    def to_dict(self) -> dict[str, Any]:
        p = self.parameter
        return {"key": p.key, "symbol": p.symbol, "unit": p.unit, "value": self.value, "base": p.base,
                "standard_error": self.standard_error, "lower_95": self.lower, "upper_95": self.upper,
                "determined": self.determined, "scale": "log" if p.log else "linear",
                "bounds": [p.lower, p.upper]}  # fmt: skip


@dataclass(frozen=True)
class Misfit:
    """How one data set is met: its RMS residual (in its unit) and in % of the range of its values."""

    label: str
    kind: str
    unit: str
    points: int
    rms: float
    percent_of_range: float

    def to_dict(self) -> dict[str, Any]:
        return {k: _finite(v) if isinstance(v, float) else v for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class Start:
    """One local fit of the multi-start: its starting values, where it ended, its cost, whether it converged,
    and whether it stopped on reaching the best fit's basin (:mod:`ringtire.fit.solve`)."""

    start: tuple[float, ...]
    end: tuple[float, ...]
    cost: float
    converged: bool
    reached_best: bool = False


def _finite(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True, eq=False)
class FitResult:
    """A fit: the estimates, the uncertainty, how each data set is met, the model at the fit, the effort.

    ``cost`` is ½ Σ r² of the scaled residuals; ``gradient_norm`` the ∞-norm of Jᵀr at the end;
    ``evaluations`` the model evaluations (parameter sets solved) of all starts, the screening and the
    final Jacobian, and ``seconds_per_evaluation`` their mean time. ``starts_agree``: every local fit that
    converged ended at the best cost (within :data:`~ringtire.fit.solve.AGREE_RTOL`).
    """

    estimates: tuple[Estimate, ...]
    uncertainty: Uncertainty
    data: tuple[DataSet, ...]
    predictions: tuple[np.ndarray, ...]
    misfits: tuple[Misfit, ...]
    case: Any
    cost: float
    gradient_norm: float
    converged: bool
    message: str
    evaluations: int
    seconds: float
    seconds_per_evaluation: float
    starts: tuple[Start, ...]
    starts_agree: bool

    @property
    def values(self) -> dict[str, float]:
        """Fitted values by dotted key (SI)."""
        return {e.parameter.key: e.value for e in self.estimates}

    @property
    def undetermined(self) -> tuple[str, ...]:
        """The keys of the parameters the data do not determine."""
        return tuple(e.parameter.key for e in self.estimates if not e.determined)

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready data (SI; no NaN: a missing value is None)."""
        u = self.uncertainty
        return {
            "ringtire": __version__,
            "converged": self.converged,
            "message": self.message,
            "cost": self.cost,
            "gradient_norm": self.gradient_norm,
            "residual_sigma": _finite(u.sigma),
            "confidence": LEVEL,
            "parameters": [e.to_dict() for e in self.estimates],
            "correlation": {"keys": [e.parameter.key for e in self.estimates], "matrix": u.correlation()},
            "singular_values": list(u.singular_values),
            "undetermined": [
                {
                    "keys": list(d.keys),
                    "direction": list(d.direction),
                    "singular_value": d.singular_value,
                    "standard_error": _finite(d.spread),
                    "text": d.text,
                }
                for d in u.undetermined
            ],  # fmt: skip
            "data": [
                {
                    **m.to_dict(),
                    "x": {k: v.tolist() for k, v in d.x.items()},
                    "measured": d.y.tolist(),
                    "model": [_finite(v) for v in p.tolist()],
                    "weight": d.weight,
                }
                for m, d, p in zip(self.misfits, self.data, self.predictions, strict=False)
            ],  # fmt: skip
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "seconds_per_evaluation": self.seconds_per_evaluation,
            "starts": [
                {
                    "start": list(s.start),
                    "end": list(s.end),
                    "cost": s.cost,
                    "converged": s.converged,
                    "reached_best": s.reached_best,
                }
                for s in self.starts
            ],  # fmt: skip
            "starts_agree": self.starts_agree,
        }

    def lines(self) -> list[str]:
        """The summary printed by ``ringtire fit``."""
        out = []
        for e in self.estimates:
            p = e.parameter
            if e.determined:
                out.append(f"{p.key} = {e.value:.6g} {p.unit} ± {e.standard_error:.3g} "
                           f"(95 %: {e.lower:.6g} .. {e.upper:.6g})")  # fmt: skip
            else:
                out.append(f"{p.key} = {e.value:.6g} {p.unit}: not determined by the data")
        for d in self.uncertainty.undetermined:
            out.append(f"undetermined: {d.text}")
        for m in self.misfits:
            out.append(f"data {m.label} ({m.kind}, {m.points} points): RMS residual {m.rms:.4g} {m.unit} "
                       f"= {m.percent_of_range:.3g} % of its range")  # fmt: skip
        agree = "agree" if self.starts_agree else "do NOT agree (a local minimum: see starts in the JSON)"
        reached = sum(s.reached_best for s in self.starts)
        if reached:
            agree += f" ({reached} stopped on reaching the best fit's basin)"
        out.append(f"{len(self.starts)} start(s), {agree}; {self.evaluations} model evaluations, "
                   f"{1e3 * self.seconds_per_evaluation:.3g} ms each, {self.seconds:.3g} s in all")  # fmt: skip
        status = "converged" if self.converged else "NOT converged"
        out.append(f"{status}: {self.message}; cost {self.cost:.4g}, gradient norm {self.gradient_norm:.3g}")
        return out


def misfits(data: Sequence[DataSet], predictions: Sequence[np.ndarray]) -> tuple[Misfit, ...]:
    """RMS residual of each data set, and in % of its range."""
    out = []
    for d, p in zip(data, predictions, strict=False):
        rms = float(np.sqrt(np.mean((p - d.y) ** 2)))
        rms = rms if math.isfinite(rms) else math.inf
        out.append(Misfit(label=d.label, kind=d.kind, unit=DATA_KINDS[d.kind].y[1], points=d.size, rms=rms,
                          percent_of_range=100 * rms / d.span))  # fmt: skip
    return tuple(out)
