"""Model parameters: immutable, validated, SI units.

Ring, foundation and tire of Wang (2015) Sec. 2.3 (Fig. 1). Each field carries a :func:`spec` with its
unit, its bounds and its thesis symbol; :func:`validate` checks every field of a parameter object in one
place, so that a bad value always produces the same kind of message::

    Ring.thickness = -0.01 m: must be > 0 (h, Sec. 2.3)

Stiffnesses of the foundation are *per radian* (N/m/rad): the force on an arc dθ is K u dθ, as in the
thesis's Eq. (2.5).

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import lru_cache
from operator import attrgetter
from typing import Any

from .engine.laws import LAWS, FoundationLaw
from .exceptions import ModelValidityWarning, ParameterError
from .model.laminate import ORTHOTROPIC_KEYS, REDUCTIONS, THEORIES, Layup, isotropic_constants, stiffness_rule
from .paramspec import check_one_of, spec, validate

__all__ = [
    "Material",
    "Ply",
    "Ring",
    "Foundation",
    "Tread",
    "Inflation",
    "Tire",
    "spec",
    "validate",
    "check_one_of",
    "FOUNDATION_KINDS",
    "SECTIONS",
    "BEAMS",
    "REDUCTIONS",
    "LAYUP_KEYS",
    "layup_fields",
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


#: Keys of a ring that come from its plies when it has them (docs/model.md §20): giving one too is an error.
LAYUP_KEYS = ("thickness", "E_theta", "G", "density", "E_r")
#: Relative difference within which a ring's thickness, E_θ, G and ρ agree with those of its plies.
LAYUP_MATCH = 1e-12
_ISOTROPIC_KEYS = ("E", "nu")
_INF = math.inf
_SET = object.__setattr__  # of a frozen dataclass


def _modulus(symbol: str) -> Any:
    return field(default=None, metadata=spec("Pa", gt=0, le=MAX_MODULUS, symbol=symbol, optional=True))


def _ratio(symbol: str) -> Any:
    return field(default=None, metadata=spec("-", symbol=symbol, optional=True))


@dataclass(frozen=True, kw_only=True)
class Material:
    """A ply material, orthotropic (E1 ... G23) or isotropic (E, nu), docs/model.md §20.

    Axes: 1 = the fibre direction, 2 = across the fibre in the ply, 3 = through the thickness (radial).
    ν_ij is the contraction in j under a stress in i (ν_ji = ν_ij E_j / E_i). An isotropic material has
    E1 = E2 = E3 = E, all ν = nu and G = E / (2 (1 + nu)). ``density`` [kg/m³] is needed for dynamics only.
    The 3-D stiffness must be positive definite (checked on the Poisson ratios).
    """

    name: str = "material"
    E1: float | None = _modulus("E_1")
    E2: float | None = _modulus("E_2")
    E3: float | None = _modulus("E_3")
    nu12: float | None = _ratio("ν_12")
    nu13: float | None = _ratio("ν_13")
    nu23: float | None = _ratio("ν_23")
    G12: float | None = _modulus("G_12")
    G13: float | None = _modulus("G_13")
    G23: float | None = _modulus("G_23")
    E: float | None = _modulus("E")
    nu: float | None = _ratio("ν")
    density: float | None = field(
        default=None, metadata=spec("kg/m^3", gt=0, le=MAX_DENSITY, symbol="ρ", optional=True)
    )

    def __post_init__(self) -> None:
        if not (isinstance(self.name, str) and self.name):
            raise ParameterError(f"Material.name = {self.name!r}: must be a non-empty string")
        validate(self)
        who = f"Material {self.name!r}"
        iso = [k for k in _ISOTROPIC_KEYS if getattr(self, k) is not None]
        ortho = [k for k in ORTHOTROPIC_KEYS if getattr(self, k) is not None]
        if iso and ortho:
            raise ParameterError(
                f"{who}: {', '.join(iso)} and {', '.join(ortho)} both given: give E, nu (isotropic) or "
                f"{', '.join(ORTHOTROPIC_KEYS)} (orthotropic)"
            )
        wanted = _ISOTROPIC_KEYS if iso else ORTHOTROPIC_KEYS
        missing = [k for k in wanted if getattr(self, k) is None]
        if missing:
            kind = "an isotropic material needs E, nu" if iso else f"an orthotropic one needs {', '.join(wanted)}"
            raise ParameterError(f"{who}: missing {', '.join(missing)} ({kind})")
        object.__setattr__(self, "_constants", isotropic_constants(self.E, self.nu) if iso else
                           tuple(getattr(self, k) for k in ORTHOTROPIC_KEYS))  # fmt: skip
        broken = stiffness_rule(self._constants)  # type: ignore[attr-defined]
        if broken is not None:
            given = f"nu = {self.nu!r}" if iso else f"nu12 = {self.nu12!r}, nu13 = {self.nu13!r}, nu23 = {self.nu23!r}"
            raise ParameterError(f"{who}: {given}: the stiffness is not positive definite: {broken}")
        # Kept: materials are hashed on every layup lookup. Of numbers only (equal materials hash equal, as eq asks),
        # so that it is the same in every process (a str's or None's hash is not), as in a pickled copy.
        _SET(self, "_hash", hash((self._constants, self.density or 0.0)))  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return self._hash  # type: ignore[attr-defined, no-any-return]

    @property
    def constants(self) -> tuple[float, ...]:
        """(E1, E2, E3, ν12, ν13, ν23, G12, G13, G23) [Pa, -], those of an isotropic material filled in."""
        return self._constants  # type: ignore[attr-defined, no-any-return]


@dataclass(frozen=True, kw_only=True)
class Ply:
    """One layer of a laminated ring: its material, thickness and fibre angle (docs/model.md §20).

    ``angle`` [deg] is between the fibres (material axis 1) and the circumferential direction, in the
    circumferential-axial plane.
    """

    material: Material
    thickness: float = field(metadata=spec("m", gt=0, le=MAX_SIZE, symbol="t_k", ref="docs/model.md §20"))
    angle: float = field(default=0.0, metadata=spec("deg", symbol="α_k", ref="docs/model.md §20"))

    def __init__(self, *, material: Material, thickness: float, angle: float = 0.0) -> None:
        # Written by hand (dataclass keeps a class's own __init__): a case file or a design sweep builds plies by
        # the ten, and the generated one (an object.__setattr__ call per field, then __post_init__) takes half as
        # long again. The fields go into __dict__ directly, past the frozen __setattr__ (measured quicker, in a
        # cold build, than object.__setattr__ per field or a new dict set as __dict__).
        t, a = thickness, angle
        d = self.__dict__
        d["material"], d["thickness"], d["angle"] = material, t, a
        # The common case (a Material, float thickness in its bounds, finite float angle) without the generic check.
        if not (type(t) is float and 0.0 < t <= MAX_SIZE and type(a) is float and -_INF < a < _INF
                and isinstance(material, Material)):  # fmt: skip
            self._check()
        d["_hash"] = hash((material._hash, t, a))

    def _check(self) -> None:
        """The checks of a ply off the common case, with :func:`validate`'s messages."""
        if not isinstance(self.material, Material):
            raise ParameterError(f"Ply.material must be a Material, got {type(self.material).__name__}")
        validate(self)

    def __hash__(self) -> int:  # kept, of numbers only: see Material
        return self._hash  # type: ignore[attr-defined, no-any-return]


#: A ply's (material, thickness, angle): what Ply equality compares.
_PLY_FIELDS = attrgetter("material", "thickness", "angle")


def _layup(plies: tuple[Ply, ...], reduction: str) -> Layup:
    """The plies' :class:`~ringtire.model.laminate.Layup`, cached by value (a ring and its variants share it).

    Cached by each ply's (material, thickness, angle), equal when the plies are, not by the Ply objects: the
    cache then keeps no plies alive, so that those of a design sweep go with their ring instead of filling
    memory until they are evicted (the last 256 layups' plies cost a cold 10-ply build some 10 µs, measured).
    """
    return _layup_of(tuple(map(_PLY_FIELDS, plies)), reduction)


@lru_cache(maxsize=256)
def _layup_of(key: tuple[tuple[Material, float, float], ...], reduction: str) -> Layup:
    materials, thickness, angle = zip(*key, strict=True)
    density = [m.density for m in materials]
    return Layup.from_plies(
        [m._constants for m in materials],  # the attribute behind Material.constants, without the property call
        list(angle),
        list(thickness),
        None if None in density else density,
        reduction,
    )


def _check_plies(plies: Any, reduction: Any) -> tuple[Ply, ...]:
    if isinstance(plies, (str, bytes)) or not hasattr(plies, "__iter__"):
        raise ParameterError(f"Ring.plies = {plies!r}: must be a sequence of Ply")
    plies = tuple(plies)
    if not plies or (set(map(type, plies)) != {Ply} and not all(isinstance(p, Ply) for p in plies)):
        raise ParameterError(f"Ring.plies: must be a non-empty sequence of Ply, got {plies!r}")
    if reduction not in REDUCTIONS:
        raise ParameterError(f"Ring.ply_reduction = {reduction!r}: must be one of {', '.join(map(repr, REDUCTIONS))}")
    return plies


def layup_fields(plies: Any, reduction: Any = "plane-stress", theory: Any = "first-order") -> dict[str, Any]:
    """The fields of :class:`Ring` that a layup gives: ``plies`` (a tuple), ``thickness``, ``E_theta``,
    ``G`` and ``density`` (the thickness averages, density None if a ply's material has none), and the
    defaults ``shear_factor`` (the layup's κ; 1 for the layerwise ``theory``) and ``section = "exact"``
    (docs/model.md §20)."""
    plies = _check_plies(plies, reduction)
    return _fields_of(plies, _layup(plies, reduction), theory)


def _fields_of(plies: tuple[Ply, ...], layup: Layup, theory: Any) -> dict[str, Any]:
    """:func:`layup_fields` of checked ``plies`` and their ``layup``."""
    E, G, rho = layup.averages
    kappa = 1.0 if theory == "layerwise" else layup.shear_factor  # resolved through the plies: no correction
    return dict(plies=plies, thickness=layup.thickness, E_theta=E, G=G, density=rho, shear_factor=kappa,
                section="exact")  # fmt: skip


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
    plies
        A laminated ring: its plies, innermost first (build it with :meth:`from_plies`). The section
        constants then come from the layup (docs/model.md §20), and ``thickness``, ``E_theta``, ``G`` and
        ``density`` hold the layup's total thickness and its thickness averages (they must agree with it).
    ply_reduction
        How the plies' stiffness is reduced to the ring's plane across the width: ``"plane-stress"``
        (default, free lateral faces) or ``"plane-strain"`` (the width held), docs/model.md §20.
    laminate_theory
        A laminated ring's section: ``"first-order"`` (None, the default: one section rotation for all plies,
        with the layup's shear correction) or ``"layerwise"`` (u_θ resolved through the plies, piecewise linear on
        sub-layers of each: a sandwich's faces bend on their own and its core shears; shear factor 1 by default),
        docs/model.md §20. The default shear factor follows it in :meth:`from_plies` and a case file, not in
        ``dataclasses.replace`` (give it there).
    loss_factor
        Hysteretic (frequency-independent) loss factor η of the ring material, in [0, 2): the complex moduli
        E_θ (1 + iη), G (1 + iη) at every frequency, the usual model of filled rubber. Applied where a
        frequency is defined: steady rolling (harmonic n at n|Ω|) and the frequency response; left out of the
        time-domain (Newmark) runs and the free vibration (docs/model.md §18).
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
    loss_factor: float = field(default=0.0, metadata=spec("-", ge=0, lt=2, symbol="η", ref="docs/model.md §18"))
    plies: tuple[Ply, ...] | None = field(
        default=None, metadata={**spec("", optional=True, ref="docs/model.md §20"), "nested": True}
    )
    ply_reduction: str = field(default="plane-stress", metadata=spec("-", choices=REDUCTIONS, ref="docs/model.md §20"))
    laminate_theory: str | None = field(
        # "defaults": it sets another field's default (the shear factor), so a design study reads the case anew
        default=None,
        metadata={**spec("-", choices=THEORIES, optional=True, ref="docs/model.md §20"), "defaults": True},
    )

    @classmethod
    def from_plies(cls, *, plies: Any, **kwargs: Any) -> Ring:
        """A laminated ring: ``radius``, ``width`` and the other keywords of :class:`Ring`, but not
        thickness, E_theta, G, density or E_r, which come from ``plies`` (docs/model.md §20).

        ``shear_factor`` defaults to the layup's energy-consistent κ (1 with ``laminate_theory = "layerwise"``)
        and ``section`` to ``"exact"`` (the curvature weight over the plies).
        """
        given = [k for k in LAYUP_KEYS if k in kwargs]
        if given:
            raise ParameterError(
                f"Ring: plies and {', '.join(given)} both given: with plies, {', '.join(LAYUP_KEYS[:4])} come "
                "from the layup (and E_r from the plies' E3)"
            )
        reduction = kwargs.get("ply_reduction", "plane-stress")
        plies = _check_plies(plies, reduction)
        layup = _layup(plies, reduction)
        # The ring's thickness, E_θ, G and ρ are the layup's own (kwargs cannot hold them): it is given the layup
        # before __init__, so that __post_init__ neither checks them against it nor looks the plies up again.
        ring = cls.__new__(cls)
        _SET(ring, "_laminate", layup)
        ring.__init__(**{**_fields_of(plies, layup, kwargs.get("laminate_theory")), **kwargs})  # type: ignore[misc]
        return ring

    def __post_init__(self) -> None:
        validate(self)
        if self.plies is not None and getattr(self, "_laminate", None) is None:  # from_plies has set it
            self._attach_layup()
        if self.laminate_theory == "layerwise" and self.plies is None:
            raise ParameterError(
                "Ring.laminate_theory = 'layerwise' needs plies: the section is resolved through the plies "
                "(docs/model.md §20); give a homogeneous ring as one ply"
            )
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

    def _attach_layup(self) -> None:
        """Check thickness, E_θ, G and ρ against the plies and keep their :class:`Layup` in ``laminate``."""
        plies = _check_plies(self.plies, self.ply_reduction)
        object.__setattr__(self, "plies", plies)
        layup = _layup(plies, self.ply_reduction)
        if self.E_r is not None:
            raise ParameterError(f"Ring.E_r = {self.E_r!r} Pa and plies both given: with plies, E_r is the plies' E3")
        E, G, rho = layup.averages
        for name, unit, value in (("thickness", "m", layup.thickness), ("E_theta", "Pa", E), ("G", "Pa", G),
                                  ("density", "kg/m^3", rho)):  # fmt: skip
            mine = getattr(self, name)
            same = mine == value or (None not in (mine, value) and abs(mine - value) <= LAYUP_MATCH * abs(value))
            if not same:
                raise ParameterError(
                    f"Ring.{name} = {mine!r} {unit} and plies both given: with plies, {name} comes from the layup "
                    f"({value!r} {unit}); build the ring with Ring.from_plies"
                )
        object.__setattr__(self, "_laminate", layup)

    @property
    def laminate(self) -> Layup | None:
        """The layup of ``plies`` (interfaces, ply moduli, κ), None for a homogeneous ring (docs/model.md §20)."""
        return self.__dict__.get("_laminate")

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
        law = LAWS[self.kind]
        own = law.stiffness_key
        for key, kind in LAW_STIFFNESS_KEYS.items():
            value = getattr(self, key)
            if key != own and value is not None:
                raise ParameterError(
                    f"Foundation.{key} = {value!r} N/m/rad: only for kind = {kind!r}, not kind = {self.kind!r}"
                )
        if own is not None:
            value = getattr(self, own)
            if value is None:
                raise ParameterError(
                    f"Foundation.{own}: is required for kind = {self.kind!r} (N/m/rad, docs/model.md §6.6)"
                )
            if not (value <= self.k_r):
                raise ParameterError(
                    f"Foundation.{own} = {value!r} N/m/rad: must be <= k_r = {self.k_r!r} N/m/rad (the {self.kind} "
                    "law keeps a fraction of K_r where compressed; docs/model.md §6.6)"
                )
            law = law.of(self.k_r, value)
        # Kept with the foundation as it is built (it is immutable; every solve and its checks read them): a
        # functools.cached_property takes a lock at its first read, as long again as this.
        d = self.__dict__
        d["_law"], d["_unilateral"] = law, law.unilateral and (self.k_r > 0 or self.c_r > 0)

    @property
    def law(self) -> FoundationLaw:
        """The radial spring law of :attr:`kind` for this foundation (:mod:`ringtire.engine.laws`), with
        ``k_r_compression / k_r`` retained for a law that has a stiffness key."""
        return self._law  # type: ignore[attr-defined, no-any-return]

    @property
    def unilateral(self) -> bool:
        """True when the radial springs are reduced on one side of the threshold (collapsible, tensionless,
        bilinear with K_rc < K_r)."""
        return self._unilateral  # type: ignore[attr-defined, no-any-return]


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
        check_one_of(self, "modulus", "stiffness")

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
