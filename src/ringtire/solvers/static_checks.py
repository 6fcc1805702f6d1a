"""The checks of a static design and of its solved state, each rule once, over a stack of designs: a single solve
(:mod:`ringtire.solvers.static`) checks a stack of one, a design study (:mod:`ringtire.solvers.static_many`) its
whole batch in a few array operations. Each rule's message is built only for the designs that break it.

* :func:`resolvable_errors`: stiffness ratios that double precision cannot resolve;
* :func:`load_errors`: loads that are not finite or drive a rigid mode the foundation leaves free;
* :func:`design_errors`: a solved state that is not finite, far outside the model, out of equilibrium or off
  its law (from its solver's check numbers, :func:`ringtire.engine.statics.state_numbers`).

The rules are written once, elementwise over columns of the designs' numbers (:func:`_columns`): arrays for a
stack of designs, Python numbers for a stack of one (a single solve then pays no array operations; the same
arithmetic, operation for operation, as numpy's elementwise one).
"""

from __future__ import annotations

import contextlib
import math
import operator
from collections.abc import Sequence
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ConvergenceError, ParameterError, RingtireError
from ..model.ring import free_modes, rigid_modes
from ..params import Tire

__all__ = [
    "RIGID_LOAD_TOL",
    "EQUILIBRIUM_TOL",
    "COMPLEMENTARITY_TOL",
    "DISPLACEMENT_LIMIT",
    "FOUNDATION_RATIO_MIN",
    "BENDING_RATIO_MAX",
    "SHEAR_RATIO",
    "resolvable_errors",
    "check_resolvable",
    "load_errors",
    "check_loads",
    "design_errors",
    "design_error",
]

#: Relative size of a load's projection onto a free rigid mode above which it is a net force/torque.
RIGID_LOAD_TOL = 1e-9
#: Largest |hub force − load resultant| of a returned state, relative to the total force of the foundation
#: and the loads Σ(|f| + |q|) Δθ (the exact set solves balance to ~1e-13; the compensation's rtol enters linearly, 1e3 rtol).
EQUILIBRIUM_TOL = 1e-8
#: Largest |w + u0| of a spring whose state disagrees with the sign of w + u0, relative to max|w| (points held
#: at the threshold by the safeguard sit at d = 0 to the round-off of its dense solve, CYCLE_TOL at most).
COMPLEMENTARITY_TOL = 1e-6
#: max|u| / R beyond which a solved state is refused: the linear algebra is exact for any load (superposition),
#: but a displacement of 1e4 ring radii is no ring's, only the road to overflow (a 1e300 N load).
DISPLACEMENT_LIMIT = 1e4
#: Least K_r + K_θ (and K_θ when > 0) relative to E_θ A / R: the 3×3 solve of a rigid mode (n = 0, 1) keeps
#: ~6 digits down to a restraint 1e-10 of the membrane stiffness (double precision: 16).
FOUNDATION_RATIO_MIN = 1e-10
#: Largest K_r R³ / (E_θ I): 1 − K_r T_2 ~ 9 E_θ I / (K_r R³) must stay ~1e4 above round-off.
BENDING_RATIO_MAX = 1e12
#: Range of G / E_θ: K(n) holds G A and E_θ I / R² side by side; 1e-8 to 1e8 keeps both above round-off.
SHEAR_RATIO = (1e-8, 1e8)


def _first(errors: list[RingtireError | None]) -> None:
    """Raise the error of a stack of one, if any."""
    if errors[0] is not None:
        raise errors[0]


def _columns(values: list[tuple[Any, ...]], width: int) -> Any:
    """The designs' rows of numbers as columns: ``width`` arrays of floats (D,), or for one design its numbers."""
    if len(values) == 1:
        return values[0]
    return np.array(values, dtype=float).reshape(len(values), width).T


#: The context of the rules over one design's numbers (Python's numbers overflow to inf silently; array columns turn
#: numpy's floating-point warnings off, an overflow being what some rules test). Reusable: it does nothing.
_AS_IS = contextlib.nullcontext()


def _where_max(a: Any, b: Any) -> Any:
    """Python's ``max(a, b)``, elementwise over arrays (b where b > a, else a: NaN as the builtin takes it)."""
    return np.where(b > a, b, a)


#: The elementwise operations of the rules, chosen once per stack: numpy's for array columns, Python's for one
#: design's numbers (not, isfinite and max: the same results, without a type test at every use).
_ARRAY_OPS = (np.logical_not, np.isfinite, _where_max)
_NUMBER_OPS = (operator.not_, math.isfinite, max)


def _flagged(mask: Any) -> list[int]:
    """The designs a mask marks (an array, or one design's truth)."""
    if isinstance(mask, np.ndarray):
        return np.flatnonzero(mask).tolist()  # type: ignore[no-any-return]
    return [0] if mask else []


def _at(x: Any, d: int) -> Any:
    """Design d's value of a column, a Python number."""
    return x[d].item() if isinstance(x, np.ndarray) else x


def resolvable_errors(tires: Sequence[Tire]) -> list[ParameterError | None]:
    """Per design, the error refusing stiffness ratios that double precision cannot resolve (None: it passes).

    The per-harmonic 3×3 solve carries the foundation's restraint of the rigid translation (n = 1) beside the
    ring's membrane stiffness E_θ A/R; below FOUNDATION_RATIO_MIN of it the translation is lost in round-off.
    The set solves resolve 1 − K_r T_n, the ring's share of the n = 2 stiffness 9 E_θ I/R³ against K_r; above
    BENDING_RATIO_MAX that share is below round-off.
    """
    rows = [(t.ring.E_theta, t.ring.width, t.ring.thickness, t.ring.radius, t.ring.G, t.foundation.k_r,
             t.foundation.k_theta) for t in tires]  # fmt: skip
    E, b, h, R, G, k_r, k_t = _columns(rows, 7)
    stacked = type(E) is np.ndarray
    not_, isfinite, _ = _ARRAY_OPS if stacked else _NUMBER_OPS
    with np.errstate(all="ignore") if stacked else _AS_IS:  # (overflow: one of the rules; numbers overflow to inf)
        membrane = E * (b * h) / R  # E_θ A / R, A = b h (Ring.area)
        bending = E * (b * h**3 / 12.0) / R**3  # E_θ I / R³ (Ring.second_moment)
        ratio = G / E
        both = k_r + k_t
        rules = (
            not_(isfinite(membrane) & isfinite(bending) & (bending > 0)),
            not_((SHEAR_RATIO[0] <= ratio) & (ratio <= SHEAR_RATIO[1])),
            (both > 0) & not_(both >= FOUNDATION_RATIO_MIN * membrane),
            (k_t > 0) & not_(k_t >= FOUNDATION_RATIO_MIN * membrane),
            not_(k_r <= BENDING_RATIO_MAX * bending),
        )
    errors: list[ParameterError | None] = [None] * len(tires)
    for d in _flagged(rules[0] | rules[1] | rules[2] | rules[3] | rules[4]):
        first = next(k for k, rule in enumerate(rules) if _at(rule, d))
        errors[d] = _resolvable_error(tires[d], first, _at(membrane, d), _at(bending, d))
    return errors


def _resolvable_error(tire: Tire, rule: int, membrane: float, bending: float) -> ParameterError:
    """The message of the first ``rule`` of :func:`resolvable_errors` that ``tire`` breaks."""
    ring, fnd = tire.ring, tire.foundation
    if rule == 0:
        return ParameterError(
            f"Ring: E_θ b h / R = {membrane:.3g} N/m, E_θ I / R³ = {bending:.3g} N/m overflow double precision "
            f"(Ring.width = {ring.width:g} m, thickness = {ring.thickness:g} m, E_theta = {ring.E_theta:g} Pa)"
        )
    if rule == 1:
        ratio = ring.G / ring.E_theta
        return ParameterError(
            f"Ring.G = {ring.G:g} Pa: G / E_θ = {ratio:.3g} must lie in [{SHEAR_RATIO[0]:.0e}, {SHEAR_RATIO[1]:.0e}]: "
            "beyond, the shear and bending stiffnesses of K(n) differ by more than double precision resolves "
            "(for a shear-rigid ring use beam = 'euler-bernoulli'; Eq. (2.3))"
        )
    if rule in (2, 3):
        name, k = ("k_r + k_theta", fnd.k_r + fnd.k_theta) if rule == 2 else ("k_theta", fnd.k_theta)
        return ParameterError(
            f"Foundation.{name} = {k:.4g} N/m/rad: must be 0 or >= {FOUNDATION_RATIO_MIN:.0e} × E_θ b h / R = "
            f"{FOUNDATION_RATIO_MIN * membrane:.4g} N/m/rad, the least restraint of a rigid mode that double "
            "precision resolves beside the ring's membrane stiffness (Eq. (2.5))"
        )
    return ParameterError(
        f"Foundation.k_r = {fnd.k_r:.4g} N/m/rad: k_r R³ / (E_θ I) = {fnd.k_r / bending:.3g} must be <= "
        f"{BENDING_RATIO_MAX:.0e}: beyond it the ring's bending is below the round-off of the foundation's "
        "stiffness and the solvers cannot resolve the ring (Eq. (2.5))"
    )


def check_resolvable(tire: Tire) -> None:
    """Refuse a design whose stiffness ratios double precision cannot resolve, naming the rule
    (:func:`resolvable_errors` of the one design)."""
    _first(resolvable_errors([tire]))  # type: ignore[arg-type]


def load_errors(
    tires: Sequence[Tire], q: NDArray[np.complex128], which: Sequence[int], size: Sequence[float]
) -> list[ParameterError | None]:
    """Per design, the error refusing its generalised forces ``q[which[d]]`` (N+1, 3) of max|Q_r, Q_θ| ``size[d]``
    [N/rad] (inf: not finite): not finite, or driving a rigid mode the foundation leaves free (a net torque with
    K_θ = 0, a net force with K_r = K_θ = 0; docs/model.md §4). None: they pass."""
    R, k_r, k_t, size = _columns([(t.ring.radius, t.foundation.k_r, t.foundation.k_theta, s)
                                  for t, s in zip(tires, size, strict=True)], 4)  # fmt: skip
    stacked = type(R) is np.ndarray
    not_, isfinite, py_max = _ARRAY_OPS if stacked else _NUMBER_OPS
    if stacked:
        rows = np.asarray(which, dtype=np.int64)
        q01, q02 = q[rows, 0, 1], q[rows, 0, 2]
    else:  # (Python's complex arithmetic: numpy's, operation for operation, without its scalars' overhead)
        rows = which
        q01, q02 = q[rows[0], 0, 1:].tolist()
    rotation, translation = free_modes(k_r, k_t)
    with np.errstate(all="ignore") if stacked else _AS_IS:  # (numpy's warnings off for array columns)
        finite = isfinite(size)
        scale = size * py_max(1.0, R) + 1e-300
        # Projection onto the rigid rotation (v0, β0) ∝ (R, 1): F_θ,0 (R + lever), i.e. torque / 2π.
        torque = 2 * np.pi * (q01 * R + q02).real
        twisted = rotation & finite & (abs(torque) > RIGID_LOAD_TOL * 2 * np.pi * scale)
    errors: list[ParameterError | None] = [None] * len(tires)
    for d in _flagged(not_(finite) | twisted | translation):
        if not _at(finite, d):
            errors[d] = ParameterError(
                "loads: their Fourier coefficients are not finite (a load beyond double precision)"
            )
        elif _at(twisted, d):
            errors[d] = ParameterError(
                f"net torque M_y = {_at(torque, d):.6g} N m with Foundation.k_theta = 0 N/m/rad: the rigid rotation "
                "is unrestrained and there is no equilibrium; balance the tangential loads or give k_theta > 0"
            )
        else:  # a free ring: the projection onto its translation (1, i, 0)
            qd = q[rows[d]]
            if abs(np.vdot(rigid_modes(tires[d])[1], qd[1])) > RIGID_LOAD_TOL * _at(scale, d):
                fx = np.pi * (-qd[1, 0].imag + qd[1, 1].real)
                fz = np.pi * (-qd[1, 0].real - qd[1, 1].imag)
                errors[d] = ParameterError(
                    f"net force (F_x, F_z) = ({fx:.6g}, {fz:.6g}) N on a free ring (Foundation.k_r = k_theta = 0 "
                    "N/m/rad): no equilibrium; the loads must be self-equilibrated"
                )
    return errors


def check_loads(tire: Tire, q: NDArray[np.complex128], size: float | None = None) -> None:
    """Refuse generalised forces ``q`` (N+1, 3) that are not finite, or that drive a rigid mode the tire's
    foundation leaves free (:func:`load_errors` of the one design); ``size``: their max|Q_r, Q_θ| [N/rad] when it
    is at hand (inf: not finite; :func:`ringtire.engine.statics.linear_state`)."""
    if size is None:
        size = float(np.abs(q[:, :2]).max()) if np.isfinite(q).all() else np.inf
    _first(load_errors([tire], q[None], [0], [size]))  # type: ignore[arg-type]


@cache
def _number_places() -> tuple[int, ...]:
    """Where :func:`ringtire.engine.statics.state_numbers` puts each check number: FINITE, GROSS, HUB_X, HUB_Z,
    LARGEST_R, LOAD_X, LOAD_Z, OFF_LAW, WORST, then OFF_LAW_WORST (imported at the first check: numba is lazy)."""
    from ..engine import statics as s

    return (s.FINITE, s.GROSS, s.HUB_X, s.HUB_Z, s.LARGEST_R, s.LOAD_X, s.LOAD_Z, s.OFF_LAW, s.WORST, s.OFF_LAW_WORST)


def design_errors(
    tires: Sequence[Tire],
    load_coeffs: Sequence[NDArray[np.complex128]],
    numbers: NDArray[np.float64],
    histories: Sequence[Sequence[float]],
    methods: Sequence[str],
    rotating: Sequence[bool],
    rtol: float,
) -> list[RingtireError | None]:
    """Per design, the error that refuses its solved state (None: it stands), from its check numbers ``numbers[d]``
    (:func:`ringtire.engine.statics.state_numbers`, with the loads' resultant) and its loads' harmonics (N+1, 3).

    Not finite, or max|u| beyond DISPLACEMENT_LIMIT radii (ParameterError); with a unilateral foundation or
    rolling, the hub force off the load resultant by more than EQUILIBRIUM_TOL of the gross forces (unless the
    threshold safeguard held points, a negative history entry), or springs off their law by more than
    COMPLEMENTARITY_TOL (ConvergenceError). A linear solve at rest is not balanced: its hub force and load
    resultant come from the same exact harmonics.
    """
    FINITE, GROSS, HUB_X, HUB_Z, LARGEST_R, LOAD_X, LOAD_Z, OFF_LAW, WORST, _ = _number_places()
    R, unilateral, compensation = _columns([(t.ring.radius, t.foundation.unilateral, m == "compensation")
                                            for t, m in zip(tires, methods, strict=True)], 3)  # fmt: skip
    stacked = type(R) is np.ndarray
    not_, _, py_max = _ARRAY_OPS if stacked else _NUMBER_OPS
    if stacked:
        nums = np.asarray(numbers, dtype=float).reshape(len(tires), -1).T
        rolling = np.asarray(rotating, dtype=bool)
        unilateral, relaxed = unilateral != 0, np.where(compensation != 0, 1e3 * rtol, 0.0)
    else:  # (one design: its numbers as floats, the checks' arithmetic without numpy's scalars)
        nums, rolling = numbers.reshape(-1).tolist(), rotating[0]
        relaxed = 1e3 * rtol if compensation else 0.0
    with np.errstate(all="ignore") if stacked else _AS_IS:  # (numpy's warnings off for array columns)
        finite = nums[FINITE] != 0
        large = finite & not_(nums[WORST] <= DISPLACEMENT_LIMIT * R)
        balanced = finite & not_(large) & (unilateral | rolling)
        unbalance = py_max(abs(nums[HUB_X] - nums[LOAD_X]), abs(nums[HUB_Z] - nums[LOAD_Z]))
        tol = py_max(EQUILIBRIUM_TOL, relaxed)
        out_of_balance = balanced & (unbalance > tol * py_max(nums[GROSS], 1e-300))
        off_law = balanced & (abs(nums[OFF_LAW]) >= 1)  # (a count: int() of it is non-zero)
    errors: list[RingtireError | None] = [None] * len(tires)
    for d in _flagged(not_(finite) | large | out_of_balance | off_law):
        row = [_at(n, d) for n in nums]
        if not _at(finite, d):
            errors[d] = ParameterError(
                "the solved displacement is not finite: the loads or the parameters are beyond double precision "
                f"(largest load harmonic {np.abs(load_coeffs[d]).max():.3g} N/rad)"
            )
        elif _at(large, d):
            errors[d] = ParameterError(
                f"loads: the solved displacement max|u| = {row[WORST]:.4g} m exceeds {DISPLACEMENT_LIMIT:.0e} × "
                f"Ring.radius = {DISPLACEMENT_LIMIT * tires[d].ring.radius:.4g} m: no ring deforms by orders of its "
                "radius; the loads are outside any physical range"
            )
        else:
            size = max(row[LARGEST_R], abs(tires[d].foundation.pre_deformation))
            unbalanced = bool(_at(out_of_balance, d))
            errors[d] = _balance_error(histories[d], row, _at(unbalance, d), _at(tol, d), size, unbalanced)
    return errors


def design_error(
    tire: Tire,
    load_coeffs: NDArray[np.complex128],
    numbers: NDArray[np.float64],
    history: Sequence[float],
    method: str,
    rotating: bool,
    rtol: float,
) -> RingtireError | None:
    """The error that refuses one solved state (None: it stands): :func:`design_errors` of the one design."""
    return design_errors([tire], [load_coeffs], numbers[None], [history], [method], [rotating], rtol)[0]


def _balance_error(
    history: Sequence[float], numbers: list[float], error: float, tol: float, size: float, unbalanced: bool
) -> ConvergenceError | None:
    """One design's equilibrium and complementarity (:func:`design_errors`) from its check numbers
    (:func:`ringtire.engine.statics.state_numbers`), its unbalance [N] beyond ``tol`` of the gross forces or not
    (``unbalanced``) and the solution's scale max(|w|, |u0|) [m]."""
    _, GROSS, _, _, _, _, _, OFF_LAW, _, OFF_LAW_WORST = _number_places()

    # The gross forces whose round-off the balance carries: the springs', the loads', and the force the law
    # removes from the linear springs (K_r |w + u0|: a pre-compressed foundation collapsed everywhere has no net
    # spring force, but its compensation cancels K_r u0 at every point).
    scale = numbers[GROSS]
    # Points the threshold safeguard held at d = 0 (a negative history entry) carry a partial force that the
    # result's spring law does not know: its hub force then balances only up to those points' forces.
    if unbalanced and not any(h < 0 for h in history):
        return ConvergenceError(
            f"static: the solution is out of equilibrium: |hub force − load resultant| = {error:.3e} N > {tol:.0e} × "
            f"{scale:.3e} N (EQUILIBRIUM_TOL of the total force of the foundation and the loads)",
            list(history) or [error / max(scale, 1e-300)],
        )
    off = int(numbers[OFF_LAW])
    if off:
        return ConvergenceError(
            f"static: {off} springs are off their law (state against the sign of w + u0 by up to "
            f"{numbers[OFF_LAW_WORST] / max(size, 1e-300):.1e} × max|w|, COMPLEMENTARITY_TOL {COMPLEMENTARITY_TOL:.0e})",
            list(history) or [float(off)],
        )
    return None
