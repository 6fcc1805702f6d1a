"""Uncertainty and identifiability of fitted parameters from the Jacobian at the optimum (docs/model.md §21).

With the scaled Jacobian J = ∂r/∂x (m × p) at the optimum, its singular values s_i and right singular
vectors v_i, and the residual variance σ² = Σ r² / (m − p) (one variance for all data sets: their residuals
are already in units of each set's size and weighted), the covariance of the scaled coordinates is

    C = σ² Σ_{i determined} v_i v_iᵀ / s_i²

A direction v_i is **undetermined** when ``s_i <= RANK_RTOL · s_max`` (the data do not depend on it: a
rank-deficient Jacobian) or when its 95 % half-interval, t σ / s_i, exceeds :data:`SPREAD_LIMIT` = ln 2
(the data leave it free to move by more than a factor 2 either way, for log parameters).
A parameter with a share of at least :data:`INVOLVED` in an undetermined direction is flagged
undetermined, and the direction is named (``k_r and E_θ only as their ratio k_r/E_θ``); it gets no
standard error. The others' standard errors and 95 % intervals are those of C with Student's t at m − p
degrees of freedom, symmetric in x (so in log scale for a log parameter).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .model import Parameter

__all__ = ["Undetermined", "Uncertainty", "uncertainty", "RANK_RTOL", "SPREAD_LIMIT", "INVOLVED", "LEVEL"]

#: Relative singular value at or below which a direction is structurally undetermined: far above the
#: noise of the forward-difference Jacobian (~1e-5 relative, :data:`~ringtire.fit.problem.FORWARD_STEP`).
RANK_RTOL = 1e-4
#: 95 % half-interval along a direction (scaled coordinate) above which the data do not determine it:
#: a factor 2 either way of a log parameter's combination.
SPREAD_LIMIT = math.log(2)
#: Share |v_ij| of a parameter in an undetermined direction from which it is named as undetermined.
INVOLVED = 0.1
#: The confidence level of the intervals.
LEVEL = 0.95
#: Exponent ratio within which two parameters are said to be determined "only as their ratio/product".
RATIO_TOL = 0.15


@dataclass(frozen=True)
class Undetermined:
    """A direction the data do not determine: the parameters in it, its components (scaled coordinates),
    its relative singular value and the standard error along it (inf where structural), and the text."""

    keys: tuple[str, ...]
    direction: tuple[float, ...]
    singular_value: float
    spread: float
    text: str


@dataclass(frozen=True)
class Uncertainty:
    """Standard errors of x (None: undetermined), their covariance, the t quantile, σ, the relative
    singular values and the undetermined directions."""

    x_error: tuple[float | None, ...]
    covariance: np.ndarray
    t: float
    sigma: float
    singular_values: tuple[float, ...]
    undetermined: tuple[Undetermined, ...]

    @property
    def determined(self) -> tuple[bool, ...]:
        return tuple(e is not None for e in self.x_error)

    def correlation(self) -> list[list[float | None]]:
        """Correlation of the parameters' estimates; None for a pair with an undetermined parameter."""
        d = np.sqrt(np.diag(self.covariance))
        p = len(d)
        out: list[list[float | None]] = []
        for i in range(p):
            row: list[float | None] = []
            for j in range(p):
                if not (self.determined[i] and self.determined[j]):
                    row.append(None)
                elif i == j:
                    row.append(1.0)
                else:
                    row.append(float(self.covariance[i, j] / (d[i] * d[j])) if d[i] > 0 and d[j] > 0 else 0.0)
            out.append(row)
        return out


def _describe(parameters: Sequence[Parameter], v: np.ndarray, involved: list[int]) -> str:
    names = [parameters[j].symbol for j in involved]
    if len(involved) == 1:
        return f"{names[0]} is not determined by the data"
    if len(involved) == 2:
        a, b = involved
        pa, pb = parameters[a], parameters[b]
        ratio = v[a] / v[b]  # along v, x_a changes ratio times as much as x_b: x_a − ratio·x_b is determined
        if pa.log and pb.log:
            if abs(ratio - 1) < RATIO_TOL:
                return f"{pa.symbol} and {pb.symbol} only as their ratio {pa.symbol}/{pb.symbol}"
            if abs(ratio + 1) < RATIO_TOL:
                return f"{pa.symbol} and {pb.symbol} only as their product {pa.symbol}·{pb.symbol}"
            return f"{pa.symbol} and {pb.symbol} only as {pa.symbol}·{pb.symbol}^{-ratio:.2g}"
        return f"{pa.symbol} and {pb.symbol} only as the combination x({pa.symbol}) − {ratio:.2g}·x({pb.symbol})"
    terms = " ".join(f"{v[j]:+.2f} {'ln ' if parameters[j].log else ''}{parameters[j].symbol}" for j in involved)
    return f"{', '.join(names)} only in combinations that leave ({terms}) free"


def _merged(parameters: Sequence[Parameter], found: list[Undetermined]) -> list[Undetermined]:
    """Directions that share parameters, as many as the parameters they share: those parameters are each
    undetermined (the singular vectors of a null space are any basis of it), said in one entry."""
    groups: list[list[Undetermined]] = []
    for d in found:
        hit = [g for g in groups if any(set(d.keys) & set(e.keys) for e in g)]
        for g in hit:
            groups.remove(g)
        groups.append([d] + [e for g in hit for e in g])
    out = []
    for g in groups:
        keys = tuple(dict.fromkeys(k for e in g for k in e.keys))
        if len(g) == 1:
            out.append(g[0])
            continue
        symbols = [p.symbol for p in parameters if p.key in keys]
        what = (
            f"{', '.join(symbols)} are not determined by the data (neither alone nor combined)"
            if len(g) >= len(keys)
            else f"{', '.join(symbols)}: only {len(keys) - len(g)} combination(s) of them are determined"
        )
        worst = min(g, key=lambda e: e.singular_value)
        out.append(Undetermined(keys=keys, direction=worst.direction, singular_value=worst.singular_value,
                                spread=max(e.spread for e in g), text=what))  # fmt: skip
    return out


def uncertainty(jac: np.ndarray, residuals: np.ndarray, parameters: Sequence[Parameter]) -> Uncertainty:
    """The :class:`Uncertainty` of a fit from its scaled Jacobian (m, p) and residuals (m,) at the optimum."""
    from scipy.special import stdtrit  # Student's t quantile, without importing scipy.stats (~1 s)

    m, p = jac.shape
    dof = m - p
    sigma = math.sqrt(float(residuals @ residuals) / dof) if dof > 0 else math.inf
    t = float(stdtrit(dof, 0.5 + LEVEL / 2)) if dof > 0 else math.inf
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    s_max = float(s[0]) if s.size and s[0] > 0 else 1.0
    undetermined: list[Undetermined] = []
    cov = np.zeros((p, p))
    flagged: set[int] = set()
    for i in range(p):
        v = vt[i] / (np.sign(vt[i][np.argmax(np.abs(vt[i]))]) or 1.0)
        structural = s[i] <= RANK_RTOL * s_max
        spread = math.inf if structural else sigma / s[i]
        if structural or t * spread > SPREAD_LIMIT:
            involved = [j for j in range(p) if abs(v[j]) >= INVOLVED]
            flagged.update(involved)
            undetermined.append(
                Undetermined(keys=tuple(parameters[j].key for j in involved), direction=tuple(map(float, v)),
                             singular_value=float(s[i] / s_max), spread=spread,
                             text=_describe(parameters, v, involved))
            )  # fmt: skip
        else:
            cov += sigma**2 * np.outer(v, v) / s[i] ** 2
    undetermined = _merged(parameters, undetermined)
    errors = tuple(None if j in flagged or not math.isfinite(sigma) else float(math.sqrt(cov[j, j])) for j in range(p))
    return Uncertainty(x_error=errors, covariance=cov, t=t, sigma=sigma, singular_values=tuple(float(x / s_max) for x in s),
                       undetermined=tuple(undetermined))  # fmt: skip
