"""Model parameters: immutable, validated, SI units.

Ring, foundation and tire of Wang (2015) Sec. 2.3 (Fig. 1). Each field carries a :func:`spec` with its
unit, its bounds and its thesis symbol; :func:`validate` checks every field of a parameter object in one
place, so that a bad value always produces the same kind of message::

    Ring.thickness = -0.01 m: must be > 0 (h, Sec. 2.3)

Stiffnesses of the foundation are *per radian* (N/m/rad): the force on an arc dθ is K u dθ, as in the
thesis's Eq. (2.5).

References
----------
.. [Wang2015] C. Wang, A laminated ring on elastic foundation model with application to analysis of
   tire-road contact, PhD diss., Clemson Univ., 2015.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, fields
from typing import Any

from .engine.laws import LAWS, FoundationLaw
from .exceptions import ModelValidityWarning, ParameterError

__all__ = [
    "Ring",
    "Foundation",
    "Tread",
    "Inflation",
    "Tire",
    "spec",
    "validate",
    "FOUNDATION_KINDS",
    "SECTIONS",
    "BEAMS",
]

FOUNDATION_KINDS = tuple(LAWS)
#: The Foundation fields that set a law's reduced-side stiffness, by the kinds that take them.
LAW_STIFFNESS_KEYS = {law.stiffness_key: name for name, law in LAWS.items() if law.stiffness_key is not None}
SECTIONS = ("thin", "exact")
BEAMS = ("timoshenko", "euler-bernoulli")

#: Densest matter a ring is made of [kg/m³], above osmium's 22 590: beyond it the value is a unit slip.
MAX_DENSITY = 1e5
#: Largest ring dimension [m]: no tire or ring the model is meant for is a kilometre across (and R⁴ E stays
#: far inside double precision).
MAX_SIZE = 1e3
#: Largest modulus [Pa]: 1e18 is five million times steel's; the rigid-ring limit is reached long before.
MAX_MODULUS = 1e18
#: h/R above which the thin-section constants of Eq. (2.11) are off by more than ~0.5 % (error O(h²/R²)).
THIN_SECTION_LIMIT = 0.25


def spec(
    unit: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    symbol: str = "",
    ref: str = "",
    choices: tuple[str, ...] | None = None,
    optional: bool = False,
) -> dict[str, Any]:
    """Metadata of a parameter field: unit, bounds, thesis symbol and reference."""
    return dict(unit=unit, gt=gt, ge=ge, le=le, symbol=symbol, ref=ref, choices=choices, optional=optional)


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
    cls = type(obj).__name__
    for f in fields(obj):
        meta = f.metadata
        if "unit" not in meta:
            continue
        value = getattr(obj, f.name)
        unit = meta["unit"]
        shown = f"{cls}.{f.name} = {value!r}" + (f" {unit}" if unit not in ("", "-") else "")
        if value is None:
            if meta["optional"]:
                continue
            raise ParameterError(f"{shown}: is required{_where(meta)}")
        if meta["choices"] is not None:
            # bool is an int: True == 1, so compare types too for flag fields.
            if value not in meta["choices"] or type(value) is not type(meta["choices"][0]):
                raise ParameterError(f"{shown}: must be one of {', '.join(map(repr, meta['choices']))}")
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"{shown}: must be a real number in {unit}{_where(meta)}")
        # Written as `not (value > gt)` so that NaN fails every bound.
        if not math.isfinite(value):
            raise ParameterError(f"{shown}: must be finite{_where(meta)}")
        if meta["gt"] is not None and not (value > meta["gt"]):
            raise ParameterError(f"{shown}: must be > {meta['gt']:g}{_where(meta)}")
        if meta["ge"] is not None and not (value >= meta["ge"]):
            raise ParameterError(f"{shown}: must be >= {meta['ge']:g}{_where(meta)}")
        if meta["le"] is not None and not (value <= meta["le"]):
            raise ParameterError(f"{shown}: must be <= {meta['le']:g}{_where(meta)}")


@dataclass(frozen=True, kw_only=True)
class Ring:
    """Orthotropic, extensible Timoshenko ring, Sec. 2.3 (Fig. 1).

    Parameters
    ----------
    radius, thickness, width
        Centroid radius R, radial thickness h and axial width b [m].
    E_theta
        Circumferential Young's modulus E_θ [Pa].
    G
        Transverse shear modulus G [Pa].
    E_r
        Radial Young's modulus [Pa]. With the thesis's ν = 0 and ε_rr = 0 it does not enter the ring model
        (docs/model.md §2); it is kept for the finite-element cross-checks.
    density
        Mass density ρ [kg/m³]; needed for dynamics only.
    shear_factor
        Shear correction factor κ_s. 1 reproduces the thesis's plain GA; 5/6 (the default) is the
        rectangular-section value and matches a plane-stress continuum far better for shear-soft rings.
    section
        ``"thin"`` uses the thesis's R >> h approximations, Eq. (2.11); ``"exact"`` keeps the exact radial
        integrals (log terms) of the strain energy.
    beam
        ``"timoshenko"`` (shear-deformable, the thesis's ring) or ``"euler-bernoulli"`` (shear-rigid:
        γ = 0, β = (v − w')/R), the variants the thesis compares in Table 5 and Fig. 18.
    extensible
        False imposes an inextensible centroid (ε = (w + v')/R = 0).
    damping_r, damping_theta
        Viscous damping densities of the ring material C_Rr, C_Rθ [N s/m⁴] (force per volume per unit
        velocity), in the radial and tangential directions, Eq. (3.9).
    """

    radius: float = field(metadata=spec("m", gt=0, le=MAX_SIZE, symbol="R", ref="Sec. 2.3"))
    thickness: float = field(metadata=spec("m", gt=0, le=MAX_SIZE, symbol="h", ref="Sec. 2.3"))
    width: float = field(metadata=spec("m", gt=0, le=MAX_SIZE, symbol="b", ref="Sec. 2.3"))
    E_theta: float = field(metadata=spec("Pa", gt=0, le=MAX_MODULUS, symbol="E_θ", ref="Eq. (2.3)"))
    G: float = field(metadata=spec("Pa", gt=0, le=MAX_MODULUS, symbol="G", ref="Eq. (2.3)"))
    E_r: float | None = field(default=None, metadata=spec("Pa", gt=0, le=MAX_MODULUS, symbol="E_r", optional=True))
    density: float | None = field(
        default=None, metadata=spec("kg/m^3", gt=0, le=MAX_DENSITY, symbol="ρ", optional=True)
    )
    shear_factor: float = field(default=5 / 6, metadata=spec("-", gt=0, le=1.5, symbol="κ_s"))
    section: str = field(default="thin", metadata=spec("-", choices=SECTIONS, ref="Eq. (2.11)"))
    beam: str = field(default="timoshenko", metadata=spec("-", choices=BEAMS, ref="Table 5, Fig. 18"))
    extensible: bool = field(default=True, metadata=spec("-", choices=(True, False), ref="Table 5, Fig. 18"))
    damping_r: float = field(default=0.0, metadata=spec("N s/m^4", ge=0, symbol="C_Rr", ref="Eq. (3.9)"))
    damping_theta: float = field(default=0.0, metadata=spec("N s/m^4", ge=0, symbol="C_Rθ", ref="Eq. (3.9)"))

    def __post_init__(self) -> None:
        validate(self)
        if not (self.thickness < 2 * self.radius):
            raise ParameterError(
                f"Ring.thickness = {self.thickness!r} m: must be < 2 × radius = {2 * self.radius!r} m "
                "so that the inner radius R − h/2 is positive (h, Sec. 2.3)"
            )
        ratio = self.thickness / self.radius
        if self.section == "thin" and ratio > THIN_SECTION_LIMIT:
            warnings.warn(
                f"Ring.thickness/radius = {ratio:.3f} > {THIN_SECTION_LIMIT}: the thin-section constants of "
                "Eq. (2.11) lose accuracy (error O(h²/R²)); consider section='exact'",
                ModelValidityWarning,
                stacklevel=3,
            )

    @property
    def area(self) -> float:
        """Cross-section area A = b h [m²], Eq. (2.10)."""
        return self.width * self.thickness

    @property
    def second_moment(self) -> float:
        """Second moment of area I = b h³/12 [m⁴], Eq. (2.10)."""
        return self.width * self.thickness**3 / 12.0

    @property
    def inner_radius(self) -> float:
        """R − h/2 [m], where the foundation is attached."""
        return self.radius - self.thickness / 2

    @property
    def outer_radius(self) -> float:
        """R + h/2 [m], where external loads act."""
        return self.radius + self.thickness / 2


@dataclass(frozen=True, kw_only=True)
class Foundation:
    """Two-parameter elastic foundation, Sec. 2.3 and Eq. (2.5).

    Parameters
    ----------
    k_r, k_theta
        Radial and tangential stiffness per radian K_r, K_θ [N/m/rad], attached to the ring's inner edge.
    kind
        ``"linear"``; ``"collapsible"`` (no radial stiffness where compressed, as the spokes of a
        non-pneumatic tire); ``"tensionless"`` (none where stretched); ``"bilinear"`` (K_r where stretched,
        ``k_r_compression`` where compressed: spokes that keep part of their stiffness after buckling).
        K_θ is always linear (Sec. 2.4.2).
    k_r_compression
        Radial stiffness per radian K_rc [N/m/rad] on the compressed side (d = w + u0 < 0) of a
        ``"bilinear"`` foundation, 0 <= K_rc <= K_r (required there, refused with other kinds). K_rc = 0 is
        the collapsible foundation, K_rc = K_r the linear one; the radial damping C_Er keeps the same fraction
        K_rc / K_r on the compressed side (docs/model.md §6.6).
    pre_deformation
        Radial deformation u0 of the foundation in the reference state [m] (spoke pre-tension > 0). It
        shifts the unilateral threshold: a collapsible spring collapses where w + u0 < 0 (docs/model.md §6.4).
    c_r, c_theta
        Viscous damping of the foundation per radian C_Er, C_Eθ [N s/m/rad], Eq. (3.9). The radial damping
        is removed with the radial stiffness where the foundation has collapsed (Sec. 3.4.2).
    """

    k_r: float = field(metadata=spec("N/m/rad", ge=0, symbol="K_r", ref="Eq. (2.5)"))
    k_theta: float = field(default=0.0, metadata=spec("N/m/rad", ge=0, symbol="K_θ", ref="Eq. (2.5)"))
    kind: str = field(default="linear", metadata=spec("-", choices=FOUNDATION_KINDS, ref="Sec. 2.4.2"))
    k_r_compression: float | None = field(
        default=None, metadata=spec("N/m/rad", ge=0, symbol="K_rc", ref="docs/model.md §6.6", optional=True)
    )
    pre_deformation: float = field(default=0.0, metadata=spec("m", symbol="u0", ref="docs/model.md §6.4"))
    c_r: float = field(default=0.0, metadata=spec("N s/m/rad", ge=0, symbol="C_Er", ref="Eq. (3.9)"))
    c_theta: float = field(default=0.0, metadata=spec("N s/m/rad", ge=0, symbol="C_Eθ", ref="Eq. (3.9)"))

    def __post_init__(self) -> None:
        validate(self)
        own = LAWS[self.kind].stiffness_key
        for key, kind in LAW_STIFFNESS_KEYS.items():
            value = getattr(self, key)
            if key != own and value is not None:
                raise ParameterError(
                    f"Foundation.{key} = {value!r} N/m/rad: only for kind = {kind!r}, not kind = {self.kind!r}"
                )
        if own is None:
            return
        value = getattr(self, own)
        if value is None:
            raise ParameterError(
                f"Foundation.{own}: is required for kind = {self.kind!r} (N/m/rad, docs/model.md §6.6)"
            )
        if not (value <= self.k_r):
            raise ParameterError(
                f"Foundation.{own} = {value!r} N/m/rad: must be <= k_r = {self.k_r!r} N/m/rad (the {self.kind} law "
                "keeps a fraction of K_r where compressed; docs/model.md §6.6)"
            )

    @property
    def law(self) -> FoundationLaw:
        """The radial spring law of :attr:`kind` for this foundation (:mod:`ringtire.engine.laws`)."""
        law = LAWS[self.kind]
        return law if law.stiffness_key is None else law.of(self.k_r, getattr(self, law.stiffness_key))

    @property
    def unilateral(self) -> bool:
        """True when the radial springs are reduced on one side of the threshold (collapsible, tensionless,
        bilinear with K_rc < K_r)."""
        return self.law.unilateral and (self.k_r > 0 or self.c_r > 0)


#: Tread thickness over ring radius above which the independent-radial-spring layer is a poor model.
TREAD_THICKNESS_WARN = 0.25


@dataclass(frozen=True, kw_only=True)
class Tread:
    """External tread layer of the laminated ring, Ch. 4 (Fig. 11; docs/model.md §8).

    A massless layer with transverse (radial) stiffness only: every radial fibre is an independent spring
    between the ring's outer edge and the tread surface. Give the transverse modulus E_t (the stiffness per
    area is then E_t / h_t) or the stiffness per area directly.

    Parameters
    ----------
    thickness
        Tread thickness h_t [m].
    modulus
        Transverse (radial) Young's modulus E_t [Pa].
    stiffness
        Radial stiffness per unit outer-surface area k_t [N/m³] (instead of ``modulus``).
    """

    thickness: float = field(metadata=spec("m", gt=0, symbol="h_t", ref="Fig. 11"))
    modulus: float | None = field(default=None, metadata=spec("Pa", gt=0, symbol="E_t", optional=True))
    stiffness: float | None = field(default=None, metadata=spec("N/m^3", gt=0, symbol="k_t", optional=True))

    def __post_init__(self) -> None:
        validate(self)
        if (self.modulus is None) == (self.stiffness is None):
            raise ParameterError(
                f"Tread: give exactly one of modulus (Pa) or stiffness (N/m^3), got modulus = {self.modulus!r}, "
                f"stiffness = {self.stiffness!r}"
            )

    @property
    def stiffness_per_area(self) -> float:
        """k_t = E_t / h_t [N/m³]."""
        return self.stiffness if self.stiffness is not None else self.modulus / self.thickness


@dataclass(frozen=True, kw_only=True)
class Inflation:
    """Inflation pressure acting on the ring as a follower load (docs/model.md §3, §12.3).

    It puts the ring in hoop tension N_p = p0 b R and, with the follower-pressure energy, adds the
    geometric stiffness N_p (n² − 1)/R on w (n >= 1). The thesis models inflation through the foundation's
    pre-deformation instead (Foundation.pre_deformation); leave this out (or 0) to do the same.
    """

    pressure: float = field(default=0.0, metadata=spec("Pa", ge=0, symbol="p0", ref="docs/model.md §12.3"))

    def __post_init__(self) -> None:
        validate(self)


@dataclass(frozen=True, kw_only=True)
class Tire:
    """A ring on an elastic foundation, optionally with a tread layer (the laminated ring of Ch. 4)."""

    ring: Ring
    foundation: Foundation
    tread: Tread | None = None
    inflation: Inflation | None = None

    def __post_init__(self) -> None:
        for name, cls in (("ring", Ring), ("foundation", Foundation)):
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(f"Tire.{name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}")
        if self.inflation is not None and not isinstance(self.inflation, Inflation):
            raise ParameterError(f"Tire.inflation must be an Inflation or None, got {type(self.inflation).__name__}")
        if self.tread is not None:
            if not isinstance(self.tread, Tread):
                raise ParameterError(f"Tire.tread must be a Tread or None, got {type(self.tread).__name__}")
            h_t, R = self.tread.thickness, self.ring.radius
            if not (h_t < R):
                raise ParameterError(
                    f"Tread.thickness = {h_t!r} m: must be < Ring.radius = {R!r} m for a tread layer on the ring "
                    "(h_t, Fig. 11)"
                )
            if h_t > TREAD_THICKNESS_WARN * R:
                warnings.warn(
                    f"Tread.thickness/Ring.radius = {h_t / R:.3f} > {TREAD_THICKNESS_WARN}: a layer of independent "
                    "radial springs is a poor model of so thick a tread",
                    ModelValidityWarning,
                    stacklevel=3,
                )

    @property
    def inflation_tension(self) -> float:
        """Hoop tension of the inflation pressure N_p = p0 b R [N] (0 without inflation)."""
        return self.inflation.pressure * self.ring.width * self.ring.radius if self.inflation else 0.0

    @property
    def outer_radius(self) -> float:
        """Radius R_t = R + h/2 + h_t of the tread surface (the ring's outer edge without tread) [m]."""
        return self.ring.outer_radius + (self.tread.thickness if self.tread else 0.0)

    @property
    def tread_stiffness(self) -> float:
        """Radial tread stiffness per radian K_t = k_t b R_t [N/m/rad] (docs/model.md §8); inf without tread."""
        if self.tread is None:
            return float("inf")
        return self.tread.stiffness_per_area * self.ring.width * self.outer_radius
