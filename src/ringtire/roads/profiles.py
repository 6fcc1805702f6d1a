"""Road height profiles η(x) for tire-road contact, Wang (2015) Ch. 4 (docs/model.md §8-§9).

A road is a pure function of the forward coordinate x [m] (the hub is at x = 0): the height η(x) [m]
of the surface above the nominal road plane, positive up. The contact solver puts the nominal plane
at z = −z0 (z0 = R_t − δ) in the hub frame and finds where each radial ray meets the surface
(:func:`ringtire.roads.geometry.ray_distance`). Quasi-static rolling over a cleat at x_c uses
η(x − x_c) (docs/model.md §9): every road has a cheap :meth:`shifted`.

Every road class is a frozen, keyword-only dataclass in SI units whose fields carry a
:func:`ringtire.params.spec` (unit, bounds, symbol), so that the case-file layer can read the keys and
their units from the metadata. Fields holding sample arrays are marked ``"array": True`` in their
metadata; fields without a ``unit`` (file names, delimiters, flags) are passed through as they are.

Besides the :class:`Road` protocol, the roads here offer two hints that make the ray search of
:mod:`~ringtire.roads.geometry` exact and fast (see :class:`RayHints`): ``breakpoints(lo, hi)``, the x
of every kink or jump in [lo, hi], and ``curvature``, a bound on |η''| between them. They also say what
they are (see :class:`Features`): ``shortest_feature``, the length scale a rolling run's time step must
resolve, and ``label``, a few words for a run's summary. Code that needs such a fact of a road asks the
road, never its class.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ParameterError
from ..params import spec, validate

# What this module adds to the API of ringtire.roads, which exports it as it is. The helpers below (a
# piecewise-linear road's pieces, the field checks and describe) serve the other road modules.
__all__ = ["Road", "RayHints", "Features", "Flat", "Cleat", "Sine", "CLEAT_SHAPES"]

FloatArray = NDArray[np.float64]

CLEAT_SHAPES = ("rectangular", "trapezoidal", "round", "triangular", "step-up", "step-down")
_STEPS = ("step-up", "step-down")
_BEVELLED = ("trapezoidal", "step-up", "step-down")

_NO_BREAKPOINTS = np.empty(0)


@runtime_checkable
class Road(Protocol):
    """What the contact solver needs of a road (binding interface, see the module docstring)."""

    def elevation(self, x: ArrayLike) -> FloatArray:
        """η(x) [m] above the nominal road plane, positive up; same shape as ``x``."""
        ...

    @property
    def max_height(self) -> float:
        """sup η [m] (>= 0 for cleats)."""
        ...

    @property
    def min_height(self) -> float:
        """inf η [m]."""
        ...

    def shifted(self, dx: float) -> Road:
        """The road moved forward by dx [m]: x ↦ η(x − dx)."""
        ...


@runtime_checkable
class RayHints(Protocol):
    """Optional extras that let :func:`~ringtire.roads.geometry.ray_distance` be exact and fast."""

    def breakpoints(self, lo: float, hi: float) -> FloatArray:
        """Sorted x [m] in [lo, hi] of every point where η or its slope may jump; η is smooth between them."""
        ...

    @property
    def curvature(self) -> float:
        """Upper bound of |η''| [1/m] between breakpoints (0 for piecewise-linear profiles)."""
        ...


@runtime_checkable
class Features(Protocol):
    """Optional facts of a road for the rules and the summaries of a run (:mod:`ringtire.rolling`, the CLI)."""

    @property
    def shortest_feature(self) -> tuple[float, str] | None:
        """The road's shortest feature: its length [m] and what it is (``(0.02, "width")``), or None when the
        road has no length scale beyond its samples (flat and sampled roads) or only a sharp step."""
        ...

    @property
    def label(self) -> str:
        """What the road is, in a few words: ``"cleat road (rectangular, 10 mm high)"``."""
        ...


# ------------------------------------------------------------------ helpers (for every road class of the package)
def validate_fields(obj: Any) -> None:
    """:func:`ringtire.params.validate` on the scalar fields; fields marked ``array`` are checked by their class."""
    cls = type(obj)
    scalar = {
        name: f for name, f in cls.__dataclass_fields__.items() if "unit" in f.metadata and not f.metadata.get("array")
    }
    view = type(cls.__name__, (), {"__dataclass_fields__": scalar})()
    for name in scalar:
        setattr(view, name, getattr(obj, name))
    validate(view)


def check_integer(obj: Any, name: str) -> None:
    """Refuse a field ``name`` of ``obj`` that is not an integer (or None)."""
    value = getattr(obj, name)
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer))):
        raise ParameterError(f"{type(obj).__name__}.{name} = {value!r}: must be an integer")


def check_shift(dx: float) -> float:
    """The shift dx [m] of :meth:`Road.shifted` as a float, refused unless it is a finite real number."""
    if isinstance(dx, bool) or not isinstance(dx, (int, float, np.floating, np.integer)) or not math.isfinite(dx):
        raise ParameterError(f"shifted: dx = {dx!r} m must be a finite real number")
    return float(dx)


def describe_fields(obj: Any, type_name: str) -> dict[str, Any]:
    """``{"type": type_name, field: value, ...}`` of the init fields (not None), JSON-ready."""
    out: dict[str, Any] = {"type": type_name}
    for f in fields(obj):
        if not f.init:
            continue
        value = getattr(obj, f.name)
        if value is None:
            continue
        if isinstance(value, (tuple, list, np.ndarray)):
            value = [float(v) for v in value]
        elif isinstance(value, (np.floating, np.integer)):
            value = value.item()
        out[f.name] = value
    return out


def as_floats(x: ArrayLike) -> FloatArray:
    """``x`` as a float array (road abscissae [m])."""
    return np.asarray(x, dtype=float)


class PiecewiseLinear:
    """The :class:`RayHints` curvature and the :class:`Features` feature scale of a road that is piecewise
    linear with no length scale of its own: the flat road, and sampled roads between their samples."""

    @property
    def curvature(self) -> float:
        """0: η'' vanishes between the breakpoints."""
        return 0.0

    @property
    def shortest_feature(self) -> None:
        """None: no feature scale beyond the samples (the rolling rule of the grid-ray spacing covers them)."""
        return None


# --------------------------------------------------------------------------------------------- flat
@dataclass(frozen=True, kw_only=True)
class Flat(PiecewiseLinear):
    """The nominal road plane, η = 0. :func:`~ringtire.roads.geometry.ray_distance` is exact: z0 / cos θ."""

    def elevation(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(as_floats(x))

    @property
    def max_height(self) -> float:
        return 0.0

    @property
    def min_height(self) -> float:
        return 0.0

    def shifted(self, dx: float) -> Flat:
        check_shift(dx)
        return self

    def breakpoints(self, lo: float, hi: float) -> FloatArray:
        return _NO_BREAKPOINTS

    @property
    def label(self) -> str:
        return "flat road"

    def describe(self) -> dict[str, Any]:
        return {"type": "flat"}


# --------------------------------------------------------------------------------------------- cleat
@dataclass(frozen=True, kw_only=True)
class Cleat:
    """A single obstacle on the road plane (thesis Sec. 4.5 cleat tests; docs/model.md §9).

    With u = x − position (the cleat centre, or the step edge), h = ``height``, w = ``width`` and
    b = ``bevel``, the heights are :

    ``rectangular``
        η = h for |u| <= w/2 (the top includes its edges), else 0: vertical faces at u = ±w/2.
    ``trapezoidal``
        Top of width w, each flank a straight slope of horizontal length b:
        η = h min(1, (w/2 + b − |u|)/b) for |u| < w/2 + b, else 0 (base width w + 2b; b = 0 is rectangular).
    ``round``
        A circular segment of chord w and height h <= w/2 (at most a half disc), radius
        r = (w²/4 + h²)/(2h), centre at u = 0, z = h − r: η = h − r + √(r² − u²) for |u| <= w/2, else 0.
    ``triangular``
        Base w, apex h at u = 0: η = h max(0, 1 − 2|u|/w).
    ``step-up`` / ``step-down``
        η = 0 for u < 0 and ±h for u >= 0 (a kerb up, a drop down); with b > 0 a straight ramp of
        horizontal length b centred at u = 0. ``width`` is not used.

    ``bevel`` applies to the trapezoidal cleat and the steps only. Use :meth:`check_fits` to refuse a cleat
    larger than the tire.
    """

    shape: str = field(metadata=spec("-", choices=CLEAT_SHAPES))
    height: float = field(metadata=spec("m", gt=0, symbol="h_c"))
    width: float | None = field(default=None, metadata=spec("m", gt=0, symbol="w_c", optional=True))
    position: float = field(default=0.0, metadata=spec("m", symbol="x_c", ref="docs/model.md §9"))
    bevel: float = field(default=0.0, metadata=spec("m", ge=0, symbol="b_c"))

    def __post_init__(self) -> None:
        validate_fields(self)
        if self.shape in _STEPS:
            if self.width is not None:
                raise ParameterError(
                    f"Cleat.width = {self.width!r} m: a {self.shape} cleat has no width (leave it out; "
                    "use bevel for a ramp)"
                )
        elif self.width is None:
            raise ParameterError(f"Cleat.width: is required for a {self.shape} cleat (m)")
        if self.bevel != 0 and self.shape not in _BEVELLED:
            raise ParameterError(
                f"Cleat.bevel = {self.bevel!r} m: only {', '.join(_BEVELLED)} cleats have a bevel "
                f"(a {self.shape} cleat needs bevel = 0)"
            )
        if self.shape == "round" and not (self.height <= 0.5 * self.width):  # type: ignore[operator]
            raise ParameterError(
                f"Cleat.height = {self.height!r} m: a round cleat (circular segment) must be at most "
                f"half as high as it is wide, height <= width/2 = {0.5 * self.width!r} m"  # type: ignore[operator]
            )

    # geometry ---------------------------------------------------------------------------------
    @property
    def radius(self) -> float:
        """Radius r = (w²/4 + h²)/(2h) [m] of a round cleat (inf for the other shapes)."""
        if self.shape != "round":
            return math.inf
        w, h = self.width, self.height
        return (0.25 * w * w + h * h) / (2 * h)  # type: ignore[operator]

    @property
    def base_width(self) -> float:
        """Length [m] of road the cleat covers, w + 2b (0 for steps; they extend to infinity)."""
        if self.shape in _STEPS:
            return 0.0
        return self.width + 2 * self.bevel  # type: ignore[operator]

    def height_at(self, u: FloatArray) -> FloatArray:
        """η at u = x − position [m] (the profile of the cleat centred at 0)."""
        h, b = self.height, self.bevel
        shape = self.shape
        if shape in _STEPS:
            sign = 1.0 if shape == "step-up" else -1.0
            if b == 0:
                return np.where(u >= 0, sign * h, 0.0)
            return sign * h * np.clip(u / b + 0.5, 0.0, 1.0)
        half = 0.5 * self.width  # type: ignore[operator]
        a = np.abs(u)
        if shape == "rectangular" or (shape == "trapezoidal" and b == 0):
            return np.where(a <= half, h, 0.0)
        if shape == "trapezoidal":
            return h * np.clip((half + b - a) / b, 0.0, 1.0)
        if shape == "triangular":
            return h * np.clip(1.0 - a / half, 0.0, None)
        r = self.radius  # round
        inside = a <= half
        cap = h - r + np.sqrt(np.maximum(r * r - np.where(inside, u, 0.0) ** 2, 0.0))
        return np.where(inside, np.maximum(cap, 0.0), 0.0)

    def elevation(self, x: ArrayLike) -> FloatArray:
        return self.height_at(as_floats(x) - self.position)

    @property
    def max_height(self) -> float:
        return 0.0 if self.shape == "step-down" else self.height

    @property
    def min_height(self) -> float:
        return -self.height if self.shape == "step-down" else 0.0

    def shifted(self, dx: float) -> Cleat:
        return replace(self, position=self.position + check_shift(dx))

    def breakpoints(self, lo: float, hi: float) -> FloatArray:
        b = self.bevel
        if self.shape in _STEPS:
            u = np.array([0.0]) if b == 0 else np.array([-0.5 * b, 0.5 * b])
        else:
            half = 0.5 * self.width  # type: ignore[operator]
            if self.shape == "trapezoidal" and b > 0:
                u = np.array([-half - b, -half, half, half + b])
            elif self.shape == "triangular":
                u = np.array([-half, 0.0, half])
            else:
                u = np.array([-half, half])
        x = u + self.position
        return x[(x >= lo) & (x <= hi)]

    @property
    def curvature(self) -> float:
        return 1.0 / self.radius if self.shape == "round" else 0.0

    @property
    def shortest_feature(self) -> tuple[float, str] | None:
        """Its width; a triangular cleat's flank, w/2; a trapezoidal one's top or flank, the shorter; a step's
        ramp (bevel), and None for a sharp step (no length scale)."""
        b = self.bevel
        if self.shape in _STEPS:
            return (b, "ramp length (bevel)") if b > 0 else None
        width: float = self.width  # type: ignore[assignment]
        if self.shape == "triangular":
            return 0.5 * width, "flank (width/2)"
        if self.shape == "trapezoidal" and b > 0:
            return (width, "top width") if width <= b else (b, "flank (bevel)")
        return width, "width"

    @property
    def label(self) -> str:
        return f"cleat road ({self.shape}, {self.height * 1e3:g} mm high)"

    def check_fits(self, outer_radius: float) -> None:
        """Refuse a cleat larger than the tire of outer (tread) radius R_t [m].

        Raises
        ------
        ParameterError
            If height >= R_t, or (cleats) the base width w + 2 bevel >= 2 R_t: the ring would have to wrap
            around the obstacle, beyond what a radial contact model describes.
        """
        if isinstance(outer_radius, bool) or not isinstance(outer_radius, (int, float)) or not (outer_radius > 0):
            raise ParameterError(f"Cleat.check_fits: outer_radius = {outer_radius!r} m must be > 0 (R_t)")
        if not (self.height < outer_radius):
            raise ParameterError(
                f"Cleat.height = {self.height!r} m: the cleat is larger than the tire; must be < the outer "
                f"radius R_t = {outer_radius!r} m"
            )
        if self.shape not in _STEPS and not (self.base_width < 2 * outer_radius):
            raise ParameterError(
                f"Cleat.width = {self.width!r} m (base width w + 2 bevel = {self.base_width!r} m): the cleat is "
                f"larger than the tire; must be < 2 R_t = {2 * outer_radius!r} m"
            )

    def describe(self) -> dict[str, Any]:
        return describe_fields(self, "cleat")


# --------------------------------------------------------------------------------------------- sine
@dataclass(frozen=True, kw_only=True)
class Sine:
    """A sinusoidal road, η = A sin(2π x/λ + φ)."""

    amplitude: float = field(metadata=spec("m", ge=0, symbol="A"))
    wavelength: float = field(metadata=spec("m", gt=0, symbol="λ"))
    phase: float = field(default=0.0, metadata=spec("rad", symbol="φ"))

    def __post_init__(self) -> None:
        validate_fields(self)

    def elevation(self, x: ArrayLike) -> FloatArray:
        return self.amplitude * np.sin((2 * np.pi / self.wavelength) * as_floats(x) + self.phase)

    @property
    def max_height(self) -> float:
        return self.amplitude

    @property
    def min_height(self) -> float:
        return -self.amplitude

    def shifted(self, dx: float) -> Sine:
        """η(x − dx) = A sin(2π x/λ + φ − 2π dx/λ): the phase moves (not wrapped, so no rounding creeps in)."""
        return replace(self, phase=self.phase - 2 * np.pi * check_shift(dx) / self.wavelength)

    def breakpoints(self, lo: float, hi: float) -> FloatArray:
        return _NO_BREAKPOINTS

    @property
    def curvature(self) -> float:
        return self.amplitude * (2 * np.pi / self.wavelength) ** 2

    @property
    def shortest_feature(self) -> tuple[float, str]:
        """One period: the wavelength."""
        return self.wavelength, "wavelength"

    @property
    def label(self) -> str:
        return "sine road"

    def describe(self) -> dict[str, Any]:
        return describe_fields(self, "sine")
