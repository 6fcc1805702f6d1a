"""In-plane loads on the ring, as force per radian, and their Fourier coefficients.

Sec. 2.4 and Eqs. (2.12)-(2.15), (2.28)-(2.31). A load is a radial and a tangential force density
F_r(θ), F_θ(θ) [N/rad] acting at one edge of the ring. Loads superpose: a solver takes a sequence of them.

θ = 0 is the bottom of the ring (the road side) and θ grows counter-clockwise (towards +x); a negative
radial force points to the centre. The thesis's pressure q [N/m²] on the outer edge converts as
F = q b (R + h/2).

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import ParameterError
from .model import harmonics
from .params import spec, validate

__all__ = [
    "shared_fourier_sum",
    "Load",
    "GaussianLoad",
    "PointLoad",
    "DistributedLoad",
    "EDGES",
    "fourier_sum",
    "resultant",
]

EDGES = ("outer", "inner", "centroid")

#: Oversampling of a distributed load's grid relative to the cut-off harmonic (trapezoid rule, docs/model.md §4).
DISTRIBUTED_OVERSAMPLING = 16


@runtime_checkable
class Load(Protocol):
    """What a solver needs of a load."""

    edge: str

    def fourier(self, n_max: int) -> NDArray[np.complex128]:
        """Coefficients (n_max+1, 2) of (F_r, F_θ) with F(θ) = Re Σ F_n e^{inθ} [N/rad]."""
        ...

    def sample(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Force density (len(theta), 2) of (F_r, F_θ) [N/rad] at the given angles."""
        ...


def _wrap(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angles mapped to [−π, π)."""
    return (theta + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True, kw_only=True)
class GaussianLoad:
    """A "concentrated" force spread as a periodic Gaussian of angular width σ, Eq. (2.28).

    F(θ) = P/(√(2π) σ) exp(−(θ−θ0)²/(2σ²)), so that ∫F dθ = P. Its Fourier coefficients are
    F_0 = P/(2π) and F_n = (P/π) exp(−n²σ²/2) e^{−inθ0}, Eq. (2.31) (exact for the periodised Gaussian).
    """

    radial: float = field(default=0.0, metadata=spec("N", symbol="F_c", ref="Eq. (2.28)"))
    tangential: float = field(default=0.0, metadata=spec("N", ref="Eq. (2.28)"))
    theta: float = field(default=0.0, metadata=spec("rad", symbol="θ0"))
    sigma: float = field(default=0.02, metadata=spec("rad", gt=0, le=math.pi, symbol="σ", ref="Eq. (2.28)"))
    edge: str = field(default="outer", metadata=spec("-", choices=EDGES))

    def __post_init__(self) -> None:
        validate(self)

    def fourier(self, n_max: int) -> NDArray[np.complex128]:
        n = np.arange(n_max + 1)
        shape = np.exp(-0.5 * (n * self.sigma) ** 2 - 1j * n * self.theta) / np.pi
        shape[0] = 1.0 / (2 * np.pi)
        return shape[:, None] * np.array([self.radial, self.tangential])

    def sample(self, theta: ArrayLike) -> NDArray[np.float64]:
        th = np.asarray(theta, dtype=float)
        # Periodised Gaussian, as its Fourier coefficients assume. With d in [−π, π) the image k lies at least
        # (2|k| − 1)π away; keeping |k| <= K drops images with exp(−(2K+1)²π²/(2σ²)) < e^{−40}: K = 1 for
        # σ < 0.35 rad, K = 5 for σ = π (three images lose 0.27 % of the integral there).
        d = _wrap(th - self.theta)
        n_img = max(1, math.ceil((self.sigma * math.sqrt(80.0) / np.pi + 1) / 2))
        g = sum(np.exp(-0.5 * ((d + 2 * np.pi * k) / self.sigma) ** 2) for k in range(-n_img, n_img + 1))
        g = g / (math.sqrt(2 * np.pi) * self.sigma)
        return g[..., None] * np.array([self.radial, self.tangential])


@dataclass(frozen=True, kw_only=True)
class PointLoad:
    """An ideal point force (Dirac density) at θ0: F_0 = P/(2π), F_n = (P/π) e^{−inθ0}.

    Its Fourier series does not converge pointwise at θ0 (Gibbs); results converge in N as for any
    concentrated load, the centroid displacement being continuous.
    """

    radial: float = field(default=0.0, metadata=spec("N"))
    tangential: float = field(default=0.0, metadata=spec("N"))
    theta: float = field(default=0.0, metadata=spec("rad", symbol="θ0"))
    edge: str = field(default="outer", metadata=spec("-", choices=EDGES))

    def __post_init__(self) -> None:
        validate(self)

    def fourier(self, n_max: int) -> NDArray[np.complex128]:
        n = np.arange(n_max + 1)
        shape = np.exp(-1j * n * self.theta) / np.pi
        shape[0] = 1.0 / (2 * np.pi)
        return shape[:, None] * np.array([self.radial, self.tangential])

    def sample(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Zero everywhere: a Dirac density has no finite samples (use its Fourier series to plot)."""
        th = np.asarray(theta, dtype=float)
        return np.zeros(th.shape + (2,))


@dataclass(frozen=True, kw_only=True)
class DistributedLoad:
    """An arbitrary distributed load, Sec. 2.5.2 (Fig. 5), as functions of θ or as samples.

    Give either ``radial`` / ``tangential`` as callables of θ [rad] returning N/rad, or ``theta`` with
    sampled ``radial`` / ``tangential`` values (periodic linear interpolation between samples). The
    Fourier coefficients come from the periodic trapezoid rule on a grid of
    16 × (n_max + 1) points (docs/model.md §4).
    """

    radial: Callable[[NDArray[np.float64]], ArrayLike] | Sequence[float] | NDArray[np.float64] | None = None
    tangential: Callable[[NDArray[np.float64]], ArrayLike] | Sequence[float] | NDArray[np.float64] | None = None
    theta: Sequence[float] | NDArray[np.float64] | None = None
    edge: str = field(default="outer", metadata=spec("-", choices=EDGES))

    def __post_init__(self) -> None:
        validate(self)
        if self.radial is None and self.tangential is None:
            raise ParameterError("DistributedLoad: give radial and/or tangential force density (N/rad)")
        sampled = [c for c in (self.radial, self.tangential) if c is not None and not callable(c)]
        if sampled:
            if self.theta is None:
                raise ParameterError("DistributedLoad.theta: sampled densities need the angles (rad) of the samples")
            th = np.asarray(self.theta, dtype=float)
            if th.ndim != 1 or th.size < 2 or not np.all(np.isfinite(th)):
                raise ParameterError(
                    f"DistributedLoad.theta: need a 1-D finite array of >= 2 angles (rad), got shape {th.shape}"
                )
            span = th.max() - th.min()
            if not np.all(np.diff(th) > 0) or not (span < 2 * np.pi):
                raise ParameterError(
                    "DistributedLoad.theta: angles must increase strictly and span less than 2π rad "
                    f"(got span {span:.4g} rad)"
                )
            for name, c in (("radial", self.radial), ("tangential", self.tangential)):
                if c is not None and not callable(c):
                    v = np.asarray(c, dtype=float)
                    if v.shape != th.shape or not np.all(np.isfinite(v)):
                        raise ParameterError(
                            f"DistributedLoad.{name}: need {th.size} finite samples (N/rad) matching theta, "
                            f"got shape {v.shape}"
                        )

    def _component(self, c: object, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        if c is None:
            return np.zeros_like(theta)
        if callable(c):
            v = np.broadcast_to(np.asarray(c(theta), dtype=float), theta.shape)
            if not np.all(np.isfinite(v)):
                raise ParameterError("DistributedLoad: the load function returned non-finite values (N/rad)")
            return np.array(v)
        th = np.asarray(self.theta, dtype=float)
        return np.interp(theta, th, np.asarray(c, dtype=float), period=2 * np.pi)

    def sample(self, theta: ArrayLike) -> NDArray[np.float64]:
        th = np.asarray(theta, dtype=float)
        return np.stack([self._component(self.radial, th), self._component(self.tangential, th)], axis=-1)

    def fourier(self, n_max: int) -> NDArray[np.complex128]:
        theta = harmonics.grid(DISTRIBUTED_OVERSAMPLING * (n_max + 1))
        return harmonics.decompose(self.sample(theta), n_max)


def fourier_sum(loads: Sequence[Load], n_max: int, lever: dict[str, float]) -> NDArray[np.complex128]:
    """Generalised force per harmonic, (n_max+1, 3) on (w, v, β), of a sum of loads, Eq. (2.15); read-only.

    A tangential force F_θ at an edge a distance ``lever[edge]`` from the centroid (+h/2 outer,
    −h/2 inner) also drives β with the moment lever·F_θ (docs/model.md §3). Cached for loads that hash
    and are frozen dataclasses (every built-in load but a sampled DistributedLoad): a design sweep applies the
    same loads to each design.
    """
    loads = tuple(loads)
    if not all(_immutable(load) for load in loads):  # a load object that may change between calls
        return _fourier_sum.__wrapped__(loads, int(n_max), tuple(sorted(lever.items())))
    try:
        return _fourier_sum(loads, int(n_max), _levers_used(loads, int(n_max), lever))
    except TypeError:  # an unhashable load (a DistributedLoad holding arrays)
        return _fourier_sum.__wrapped__(loads, int(n_max), tuple(sorted(lever.items())))


def shared_fourier_sum() -> Callable[[tuple[Load, ...], int, dict[str, float]], NDArray[np.complex128]]:
    """:func:`fourier_sum` for the designs of one stack (a design study's batch): designs given the same tuple of
    hashable frozen loads and the same levers of the edges where those loads have a tangential part share one
    call's array (the one its cache would give each), without hashing the loads again per design. Other loads go
    to :func:`fourier_sum` per design."""
    edges: dict[tuple[Any, ...], tuple[Any, tuple[str, ...] | None]] = {}
    done: dict[tuple[Any, ...], NDArray[np.complex128]] = {}

    def fourier_sum_of(loads: tuple[Load, ...], n_max: int, lever: dict[str, float]) -> NDArray[np.complex128]:
        key = (id(loads), n_max, tuple(lever))
        known = edges.get(key)
        if known is None:  # (the tuple is kept with its edges: its id stays its own)
            known = edges[key] = (loads, _tangential_edges(loads, n_max, lever))
        names = known[1]
        if names is None:
            return fourier_sum(loads, n_max, lever)
        at = (key, *(lever[e] for e in names))
        q = done.get(at)
        if q is None:
            q = done[at] = fourier_sum(loads, n_max, lever)
        return q

    return fourier_sum_of


def _tangential_edges(loads: Any, n_max: int, lever: dict[str, float]) -> tuple[str, ...] | None:
    """The edges whose levers :func:`fourier_sum` of the tuple ``loads`` uses (:func:`_levers_used`); None where it
    does not cache them (a load that is not frozen or does not hash, or not a tuple)."""
    if not (type(loads) is tuple and all(_immutable(load) for load in loads)):
        return None
    try:
        hash(loads)
    except TypeError:
        return None
    return tuple(edge for edge, _ in _levers_used(loads, int(n_max), lever))


def _levers_used(loads: tuple[Load, ...], n_max: int, lever: dict[str, float]) -> tuple[tuple[str, float], ...]:
    """The levers of the edges whose loads have a tangential part: the others multiply zeros, so that designs of
    other thicknesses share the sum of radial loads (a design study)."""
    used = {
        load.edge
        for load in loads
        if callable(getattr(load, "fourier", None)) and getattr(load, "edge", None) in lever and _turns(load, n_max)
    }  # fmt: skip
    return tuple(sorted((edge, lever[edge]) for edge in used))


@lru_cache(maxsize=64)
def _turns(load: Load, n_max: int) -> bool:
    """Whether the (hashable, frozen) load has a tangential part up to harmonic n_max."""
    return bool(np.any(_harmonics_of(load, n_max)[:, 1]))


def _immutable(load: Any) -> bool:
    """Whether ``load`` is a frozen dataclass (its harmonics may be cached by its value)."""
    params = getattr(type(load), "__dataclass_params__", None)
    return bool(params is not None and params.frozen)


@lru_cache(maxsize=64)
def _fourier_sum(loads: tuple[Load, ...], n_max: int, lever: tuple[tuple[str, float], ...]) -> NDArray[np.complex128]:
    arms = dict(lever)
    q = np.zeros((n_max + 1, 3), dtype=complex)
    for load in loads:
        if not (callable(getattr(load, "fourier", None)) and hasattr(load, "edge")):  # the Load protocol
            raise ParameterError(f"loads: {load!r} is not a load (GaussianLoad, PointLoad, DistributedLoad)")
        f = _harmonics_of(load, n_max)
        q[:, 0] += f[:, 0]
        q[:, 1] += f[:, 1]
        if load.edge in arms:  # (else no tangential part: lever · 0 would add zeros)
            q[:, 2] += arms[load.edge] * f[:, 1]
    q.flags.writeable = False
    return q


def _harmonics_of(load: Load, n_max: int) -> NDArray[np.complex128]:
    """``load.fourier(n_max)``, cached for a hashable frozen load apart from the edge levers of the designs it is
    applied to (a study that varies the thickness gives each design its own lever)."""
    if _immutable(load):
        try:
            return _load_fourier(load, n_max)
        except TypeError:  # unhashable (a DistributedLoad holding arrays)
            pass
    return load.fourier(n_max)


@lru_cache(maxsize=64)
def _load_fourier(load: Load, n_max: int) -> NDArray[np.complex128]:
    """:func:`_harmonics_of` a hashable frozen load, read-only."""
    f = np.asarray(load.fourier(n_max))
    f.flags.writeable = False
    return f


def resultant(q: NDArray[np.complex128]) -> tuple[Any, Any]:
    """Resultant (F_x, F_z) [N] of force densities with harmonics ``q[..., :, 0:2]`` = (F_r, F_θ): floats, or
    arrays over the leading axes of a stack (..., N+1, 3).

    With e_r = (sin θ, −cos θ) and e_θ = (cos θ, sin θ) (docs/model.md §0) only n = 1 contributes:
    F_x = π (F_r,s1 + F_θ,c1), F_z = π (−F_r,c1 + F_θ,s1), where F_n = F_c − i F_s.
    """
    fr, ft = q[..., 1, 0], q[..., 1, 1]
    fx = np.pi * (-fr.imag + ft.real)
    fz = np.pi * (-fr.real - ft.imag)
    return (float(fx), float(fz)) if np.ndim(fx) == 0 else (fx, fz)
