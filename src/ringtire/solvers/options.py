"""Numerical options of the solvers, validated once, by the solver that owns them.

:func:`~ringtire.solve_static` and :func:`~ringtire.solvers.dynamic.solve_dynamic` take
:class:`StaticOptions` (the case file's ``[solver]`` section), :func:`~ringtire.contact.solve_contact`
takes :class:`ContactOptions` (``[contact]``). The solvers build them from their keyword arguments, so a bad
option gets the same message from Python and from a case file; the case-file layer only converts units.
The defaults live here and nowhere else.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from functools import lru_cache
from typing import Any

import numpy as np

from ..engine.foundation import METHODS
from ..exceptions import ParameterError
from ..model import harmonics as fourier
from ..params import check_one_of, spec, validate

__all__ = [
    "StaticOptions",
    "ContactOptions",
    "CONTACT_METHODS",
    "harmonics_grid_size",
    "is_integer",
    "checked",
]

#: Largest cut-off harmonic: 8 (N + 1) grid points and the per-harmonic matrices stay within memory, and no
#: contact patch or load needs more (a 1 mm feature on a 0.3 m ring needs ~2000).
MAX_HARMONICS = 100_000
#: Contact methods: the joint active set (complementarity) or the thesis's P-controller (Sec. 4.5).
CONTACT_METHODS = ("lcp", "feedback")


def is_integer(value: Any) -> bool:
    """An int (numpy's too), not a bool."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def harmonics_grid_size(n_max: int, grid_points: int | None) -> int:
    """Validated quadrature grid size for ``n_max`` harmonics (default :func:`~ringtire.model.harmonics.default_grid_size`)."""
    if grid_points is None:
        return fourier.default_grid_size(n_max)
    if not is_integer(grid_points):
        raise ParameterError(f"grid_points = {grid_points!r}: must be an even integer > 2 × harmonics")
    if not (grid_points > 2 * n_max and grid_points % 2 == 0):
        raise ParameterError(
            f"grid_points = {grid_points}: must be even and > 2 × harmonics = {2 * n_max} (Nyquist rule)"
        )
    return int(grid_points)


def _integer(rule: str = "", **kw: Any) -> dict[str, Any]:
    """Metadata of an integer option; ``rule`` words the requirement when it is more than a lower bound."""
    return {**spec("-", **kw), "integer": True, "rule": rule}


def _check(options: Any) -> None:
    """Integer fields, the tolerance, then every field's spec, then the Nyquist rule (the grid size it finds is kept
    on the options: :attr:`StaticOptions.grid_size`)."""
    cls = type(options).__name__
    for f in fields(options):
        value = getattr(options, f.name)
        if f.metadata.get("integer") and value is not None and not is_integer(value):
            bound = f" >= {f.metadata['ge']:g}" if f.metadata.get("ge") is not None else ""
            rule = f.metadata["rule"] or f"an integer{bound}"
            raise ParameterError(f"{cls}.{f.name} = {value!r}: must be {rule}")
    rtol = options.rtol
    if isinstance(rtol, (int, float)) and not isinstance(rtol, bool) and not (0 < rtol < 1):
        raise ParameterError(f"{cls}.rtol = {rtol!r}: must be in (0, 1)")
    validate(options)
    object.__setattr__(options, "_grid_size", harmonics_grid_size(options.harmonics, options.grid_points))


@dataclass(frozen=True, kw_only=True)
class StaticOptions:
    """Numerical options of the static and dynamic solvers (the ``[solver]`` section).

    Parameters
    ----------
    harmonics
        Cut-off harmonic number N, Eq. (2.13).
    method
        Unilateral foundation: ``"active-set"`` or ``"compensation"`` (the thesis's, Sec. 2.4.2).
    grid_points
        Quadrature grid size M (even, > 2N); default 8 (N + 1), at least 64, rounded to a fast FFT size.
    rtol
        Convergence tolerance of the unilateral iteration (relative change of w).
    max_iter
        Iteration limit (default 100 for the active set, 10000 for the compensation).
    """

    harmonics: int = field(default=50, metadata=_integer(ge=1, le=MAX_HARMONICS, symbol="N", ref="Eq. (2.13)"))
    method: str = field(default="active-set", metadata=spec("-", choices=METHODS, ref="Sec. 2.4.2"))
    grid_points: int | None = field(
        default=None, metadata=_integer("an even integer > 2 × harmonics", gt=0, optional=True)
    )
    rtol: float = field(default=1e-10, metadata=spec("-", gt=0))
    max_iter: int | None = field(default=None, metadata=_integer(ge=1, optional=True))

    def __post_init__(self) -> None:
        _check(self)

    @property
    def grid_size(self) -> int:
        """The quadrature grid size M (found by the options' check)."""
        return self._grid_size  # type: ignore[attr-defined, no-any-return]

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`ringtire.solve_static`."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True, kw_only=True)
class ContactOptions:
    """Road contact of the laminated ring, :func:`ringtire.contact.solve_contact` (the ``[contact]`` section).

    Give exactly one of ``deflection`` and ``load``. :meth:`kwargs` are the keyword arguments of
    :func:`~ringtire.contact.solve_contact` besides the tire and the road; :meth:`solver_kwargs` leaves out
    deflection and load (for :func:`~ringtire.contact.stiffness_curve` and
    :func:`~ringtire.contact.cleat_pass`, which take their own deflections).

    Parameters
    ----------
    deflection
        Axle deflection δ [m]: the road's nominal plane at z = −(R_t − δ) (docs/model.md §8).
    load
        Vertical load F_z [N] to carry instead; the solver finds δ.
    method
        ``"lcp"`` (joint active set) or ``"feedback"`` (the thesis's P-controller, Sec. 4.5).
    harmonics, grid_points
        Cut-off harmonic N and quadrature grid M (default >= 8 (N + 1)).
    rim_radius
        Radius of the rim [m]: the ring's inner surface must stay outside it (default: none).
    foundation_method
        Unilateral method of the foundation inside the feedback iteration.
    rtol, max_iter
        Tolerance of the feedback iteration; iteration limit (default per method).
    """

    deflection: float | None = field(
        default=None, metadata=spec("m", optional=True, symbol="δ", ref="docs/model.md §8")
    )
    load: float | None = field(default=None, metadata=spec("N", gt=0, optional=True, symbol="F_z"))
    method: str = field(default="lcp", metadata=spec("-", choices=CONTACT_METHODS, ref="Sec. 4.5"))
    harmonics: int = field(default=64, metadata=_integer(ge=1, le=MAX_HARMONICS, symbol="N", ref="Eq. (2.13)"))
    grid_points: int | None = field(
        default=None, metadata=_integer("an even integer > 2 × harmonics", gt=0, optional=True)
    )
    rim_radius: float | None = field(default=None, metadata=spec("m", ge=0, optional=True))
    foundation_method: str = field(default="active-set", metadata=spec("-", choices=METHODS, ref="Sec. 2.4.2"))
    rtol: float = field(default=1e-10, metadata=spec("-", gt=0))
    max_iter: int | None = field(default=None, metadata=_integer(ge=1, optional=True))

    def __post_init__(self) -> None:
        _check(self)
        check_one_of(self, "deflection", "load")

    @property
    def grid_size(self) -> int:
        """The quadrature grid size M (found by the options' check)."""
        return self._grid_size  # type: ignore[attr-defined, no-any-return]

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`~ringtire.contact.solve_contact` (deflection or load, and the options)."""
        control = {"deflection": self.deflection} if self.deflection is not None else {"load": self.load}
        return {**control, **self.solver_kwargs()}

    def solver_kwargs(self) -> dict[str, Any]:
        """The numerical options alone (no deflection or load)."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("deflection", "load")}


@lru_cache(maxsize=256)
def _checked(cls: type, items: tuple[tuple[str, type, Any], ...]) -> Any:
    return cls(**{name: value for name, _, value in items})


def checked(cls: type, **options: Any) -> Any:
    """``cls(**options)``, validated once per distinct set of options (a sweep repeats the same ones).

    Unhashable values (which are always invalid) go straight to the class, which names them in its error.
    """
    try:
        # The type is part of the key: 1, 1.0 and True are equal (and hash alike) but not equally valid. The names
        # are in the call's order (a call site passes them in one order: unsorted, no work of sorting per call).
        return _checked(cls, tuple((name, type(value), value) for name, value in options.items()))
    except TypeError:  # unhashable: construct it, so that its own check raises
        return cls(**options)
