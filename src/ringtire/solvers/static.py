"""Static response of the ring on a linear or unilateral foundation, Wang (2015) Sec. 2.4.

* Linear foundation (Sec. 2.4.1): one complex 3×3 solve per harmonic, Eqs. (2.13)-(2.20).
* Unilateral foundation (Sec. 2.4.2): the radial springs carry no force where collapsed (collapsible,
  w + u0 < 0) or slack (tensionless, w + u0 > 0). Their missing force is the compensation force
  F_cp = K_r (w + u0) χ, Eqs. (2.21)-(2.24), applied to the linear model. Two methods solve the same
  discrete problem on the quadrature grid:

  - ``"compensation"``: the thesis's fixed-point iteration, Eqs. (2.21)-(2.27);
  - ``"active-set"`` (default): a semi-smooth Newton / primal-dual active-set method (docs/model.md §6.3)
    that terminates in a few steps.

Both work in grid space with the circulant influence kernel of the radial compliance, so that the
per-harmonic compliance is factorised once and every iteration is a pair of FFTs (compensation) or a
Cholesky solve on the collapsed points only (active set).

Notes
-----
Deviation from thesis: the active-set method replaces the thesis's iteration as the default; it solves
the same equations. The active-set linear system is the Schur complement I − K_r H_CC on the collapsed grid
points instead of the dense harmonic matrix K − K_r Φᵀ W χ Φ of docs/model.md §6.3 (equivalent by the
Woodbury identity, and much smaller).

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, lru_cache
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..engine.foundation import (
    DEFAULT_LIMITS,
    DIRECT_SOLVE_CONTRACTION,
    METHODS,
    SUPPORT_TOL,
    active_set_budget,
    check_support,
    solve_foundation,
)
from ..engine.operator import foundation_operator, static_operator, static_slopes, wave_numbers
from ..engine.threads import single_threaded
from ..exceptions import ConvergenceError, EquilibriumError, ParameterError, RingtireError
from ..loads import fourier_sum
from ..model import harmonics as fourier
from ..model.ring import UR, compliance
from ..params import Tire
from .options import StaticOptions, checked, harmonics_grid_size
from .results import StaticResult, _as_tuple, edge_lever
from .static_checks import (
    COMPLEMENTARITY_TOL,
    check_loads,
    check_resolvable,
    design_error,
    design_errors,
    load_errors,
)

__all__ = [
    "solve_static",
    "check_loads",
    "SolvedStates",
    "state_errors",
    "design_error",
    "StaticState",
    "static_state",
    "compiled_states",
    "foundation_force",
    "solved_state",
    "static_result",
    "check_solution",
    "check_resolvable",
    "load_errors",
    "design_errors",
    "harmonics_grid_size",
    "METHODS",
]


@single_threaded
def solve_static(
    tire: Tire,
    loads: Any,
    *,
    harmonics: int = StaticOptions.harmonics,
    method: str = StaticOptions.method,
    grid_points: int | None = None,
    rtol: float = StaticOptions.rtol,
    max_iter: int | None = None,
    rotation: Any = None,
) -> StaticResult:
    """Static response of ``tire`` to ``loads``, Sec. 2.4.

    Parameters
    ----------
    tire
        Ring and foundation.
    loads
        A load or a sequence of loads (:mod:`ringtire.loads`), superposed.
    harmonics
        Cut-off harmonic number N, Eq. (2.13).
    method
        ``"active-set"`` or ``"compensation"``; ignored for a linear foundation.
    grid_points
        Quadrature grid size M (even, > 2N) on which the foundation state is resolved; the edges of the
        collapsed arcs are resolved to 2π/M before interpolation. Default 8 (N + 1), at least 64.
    rtol
        Convergence tolerance of the compensation iteration (largest change of w relative to max|w|).
    max_iter
        Iteration limit; default 10000 (compensation) or 100 (active set).
    rotation
        A :class:`~ringtire.model.rotating.Rotation`: the steady state of the ring rolling at Ω in the
        space-fixed frame, (K(Ω) + C_Ω) x = Q (docs/model.md §9, §12); loads and any collapsed arc are fixed in
        space.

    Returns
    -------
    StaticResult

    Raises
    ------
    ParameterError
        Bad options, or loads with a net torque (net force) the foundation cannot balance.
    ConvergenceError
        The unilateral iteration did not converge (with the residual history).
    EquilibriumError
        The supported part of the foundation cannot hold the ring.
    """
    t_start = time.perf_counter()
    if not isinstance(tire, Tire):
        raise ParameterError(f"tire must be a ringtire.Tire, got {type(tire).__name__}")
    opts = checked(
        StaticOptions, harmonics=harmonics, method=method, grid_points=grid_points, rtol=rtol, max_iter=max_iter
    )
    n_max, m = opts.harmonics, opts.grid_size
    loads = _as_tuple(loads)
    fnd = tire.foundation

    q = fourier_sum(loads, n_max, edge_lever(tire))
    state = static_state(tire, q, n_max, m, method=method, rtol=rtol, max_iter=max_iter, rotation=rotation)
    res = static_result(
        tire, loads, state, q, method if fnd.unilateral else "linear", rotation, time.perf_counter() - t_start
    )
    check_solution(res, rtol, state.numbers)
    return res


class StaticState(NamedTuple):
    """A solved static state: the harmonics (N+1, 3) of (w, v, β), the reduced set (M,), the set solver's history,
    the grid (M, 5) of (u_r, u_θ, β, load_r, load_θ), the foundation's (tension, shear) (M, 2) on it and the numbers
    of its checks (:func:`ringtire.engine.statics.state_numbers`); the last two None for a rolling ring, whose
    dampers add to the forces (:meth:`StaticResult.spring_force` computes them)."""

    coeffs: NDArray[np.complex128]
    reduced: NDArray[np.bool_]
    history: list[float]
    grid: NDArray[np.float64]
    springs: NDArray[np.float64] | None
    numbers: NDArray[np.float64] | None


def static_result(
    tire: Tire, loads: tuple[Any, ...], state: StaticState, q: NDArray[np.complex128], method: str,
    rotation: Any = None, seconds: float | None = None,
) -> StaticResult:  # fmt: skip
    """The result of a solved state under ``loads`` (their generalised forces ``q``), by ``method``; ``seconds``: the
    solve's time, for its ``timings``."""
    res = StaticResult(
        tire=tire, loads=loads, coeffs=state.coeffs, load_coeffs=q, theta=fourier.grid(state.reduced.size),
        collapsed=state.reduced, method=method, iterations=len(state.history), residual_history=tuple(state.history),
        timings={} if seconds is None else {"total": seconds}, rotation=rotation,
    )  # fmt: skip
    res.keep_grid(state.grid, state.springs)
    return res


def static_state(
    tire: Tire,
    q: NDArray[np.complex128],
    n_max: int,
    m: int,
    *,
    method: str = "active-set",
    rtol: float = 1e-10,
    max_iter: int | None = None,
    rotation: Any = None,
    c: NDArray[np.complex128] | None = None,
) -> StaticState:
    """The static state under the generalised forces ``q`` (N+1, 3, read-only) on ``m`` grid points.

    The kernel of :func:`solve_static`, also of a design study's solves (``c``: the tire's compliance at rest,
    read-only, when it is at hand: its caller has checked the tire with :func:`check_resolvable` before computing
    it) and of the preloaded initial state of dynamic runs. The linear response and the grid step after the set
    solve are compiled (:mod:`ringtire.engine.statics`).
    """
    statics = _statics()
    given = c is not None
    if c is None:
        check_resolvable(tire)
        c = compliance(tire, n_max, rotation)
    c, q = statics.read_only(c), statics.read_only(q)
    fnd = tire.foundation
    if method == "active-set" and fnd.unilateral:  # (a linear foundation's state: the two compiled steps below)
        state = compiled_states([tire], c[None], q[None], _FIRST_ROW, m, rtol, max_iter, rotation)[0]
        if state is not None:
            return state
    syn = fourier.spectral_scales(n_max, m)[0]
    x, w_lin, reduced, size = statics.linear_state(c, q, syn, m, _law_side(fnd), fnd.pre_deformation)
    check_loads(tire, q, size)
    f, history = None, []
    if fnd.unilateral:
        # The tire's own operator is cached with it (a load sweep reuses its factorisations); a study's is not.
        op = foundation_operator(fnd, c[:, UR, UR], m) if given else static_operator(tire, n_max, m, rotation)
        f, reduced, history = foundation_force(tire, op, w_lin, reduced, method=method, rtol=rtol, max_iter=max_iter)
    return solved_state(tire, c, x, f, q, reduced, history, rotation)


@cache
def _statics() -> Any:
    """:mod:`ringtire.engine.statics`, imported at the first solve (importing numba is kept out of `import ringtire`;
    an import statement in a function costs microseconds at every call)."""
    from ..engine import statics

    return statics


#: The one design's row of its loads (``which`` of :func:`compiled_states`), never written: writable as a study's
#: rows are (one type for the kernel to compile).
_FIRST_ROW = np.zeros(1, dtype=np.int64)


def compiled_states(
    tires: Sequence[Tire],
    c: NDArray[np.complex128],
    q: NDArray[np.complex128],
    which: NDArray[np.int64],
    m: int,
    rtol: float,
    max_iter: int | None,
    rotation: Any = None,
) -> list[StaticState | None]:
    """The active-set static states of ``tires`` in one compiled pass (:func:`ringtire.engine.statics.solve_designs`):
    compliances ``c`` (D, N+1, 3, 3) and generalised forces ``q`` (L, N+1, 3), both read-only, ``which`` (D,) each
    design's row of ``q``. None for a design whose active set needs :func:`static_state`'s fallbacks (a cycle, a
    trial set that does not hold the ring, the iteration limit or budget) or whose loads or support a check refuses:
    its caller solves it by :func:`static_state`'s steps, which meet the same state and raise the design's error."""
    statics = _statics()
    limit = int(max_iter or DEFAULT_LIMITS["active-set"])
    budget = statics.BY_UNKNOWNS if max_iter is None else np.inf  # (a linear foundation's is not used)
    rows, unilateral = [], []
    for tire in tires:
        fnd = tire.foundation
        law = fnd.law
        unilateral.append(fnd.unilateral)
        alpha, gamma = static_slopes(fnd, rotation)
        rows.append((float(law.side), fnd.pre_deformation, alpha, gamma, fnd.k_r, fnd.k_theta, tire.ring.thickness,
                     law.retained, budget if fnd.unilateral else np.inf))  # fmt: skip
    constants = np.array(rows, dtype=float).reshape(len(tires), statics.DESIGN_CONSTANTS)
    record, x, grid, springs, numbers, reduced = statics.solve_designs(
        c, q, which, constants, np.array(unilateral, dtype=bool), *_grid_constants(c.shape[1] - 1, m), rtol, limit,
        *_set_constants(c.shape[1], m),
    )  # fmt: skip
    records = record.tolist()  # (per design: its numbers at once)
    states: list[StaticState | None] = [None] * len(tires)
    refused = load_errors(tires, q, which, [r[statics.SIZE] for r in records])
    for d, (tire, r) in enumerate(zip(tires, records, strict=True)):
        if r[statics.STATUS] != statics.OK or refused[d] is not None:
            continue
        if unilateral[d] and not r[statics.SUPPORTED]:
            try:
                check_support(tire.foundation, reduced[d])
            except RingtireError:
                continue
        steps = r[statics.RECORD : statics.RECORD + int(r[statics.ITERATIONS])]
        if rotation is not None:  # the rolling ring's dampers add to the foundation's forces and to the hub's
            states[d] = StaticState(x[d], reduced[d], steps, grid[d], None, None)
        else:
            states[d] = StaticState(x[d], reduced[d], steps, grid[d], springs[d], numbers[d])
    return states


@lru_cache(maxsize=64)
def _grid_constants(n_max: int, m: int) -> tuple[Any, ...]:
    """The arguments of :func:`ringtire.engine.statics.solve_designs` from ``syn`` to ``m`` on m grid points for harmonics
    n <= n_max: the synthesis and decomposition scales, m and the operator's wave numbers (all read-only, cached)."""
    return (*fourier.spectral_scales(n_max, m), m, wave_numbers(m // 2 + 1))


@lru_cache(maxsize=64)
def _set_constants(per: int, m: int) -> tuple[Any, ...]:
    """The arguments of :func:`ringtire.engine.statics.solve_designs` after ``limit`` on m grid points for an operator
    carrying harmonics n < per: the direct solves' contraction, the checks' tolerance, sin θ and cos θ, the budgets
    (:func:`_budgets`) and the support tolerance (all read-only, cached)."""
    return (DIRECT_SOLVE_CONTRACTION, COMPLEMENTARITY_TOL, *fourier.grid_trig(m), _budgets(per, m), SUPPORT_TOL)


@lru_cache(maxsize=64)
def _budgets(per: int, m: int) -> NDArray[np.float64]:
    """The active set's budgets (:func:`~ringtire.engine.foundation.active_set_budget`) on m grid points by the
    unknowns k = 0..2 per of an operator carrying harmonics n < per; read-only (:func:`compiled_states`)."""
    table = np.array([active_set_budget(k, m) for k in range(2 * per + 1)])
    table.flags.writeable = False
    return table


def solved_state(
    tire: Tire,
    c: NDArray[np.complex128],
    x: NDArray[np.complex128],
    f: NDArray[np.float64] | None,
    q: NDArray[np.complex128],
    reduced: NDArray[np.bool_],
    history: list[float],
    rotation: Any = None,
) -> StaticState:
    """The state from the linear response ``x`` (N+1, 3) and the radial grid force ``f`` (M,; None: none) through
    the compliance ``c`` (read-only) under the loads ``q`` (N+1, 3, read-only) with the reduced set (M,): the grid
    step of :func:`static_state`, also the contact's (f the compensation force less the contact pressure, q the
    loads with the pressure)."""
    fnd, m = tire.foundation, reduced.size
    syn, dec = fourier.spectral_scales(x.shape[0] - 1, m)
    x, grid, springs, numbers = _statics().finish(
        x, c, np.zeros(0) if f is None else f, q, reduced, syn, dec, m, fnd.k_r, fnd.k_theta, fnd.pre_deformation,
        tire.ring.thickness, fnd.law.retained, f is not None, _law_side(fnd),
        COMPLEMENTARITY_TOL, *fourier.grid_trig(m),
    )  # fmt: skip
    if rotation is not None:  # the rolling ring's dampers add to the foundation's forces and to the hub's
        return StaticState(x, reduced, history, grid, None, None)
    return StaticState(x, reduced, history, grid, springs, numbers)


def _law_side(foundation: Any) -> float:
    """The side of the foundation's law as the kernels take it (:mod:`ringtire.engine.statics`): 0, a law that
    reduces nothing and has nothing to check, unless the foundation is unilateral."""
    return float(foundation.law.side) if foundation.unilateral else 0.0


def foundation_force(
    tire: Tire,
    op: Any,
    w_lin: NDArray[np.float64],
    chi0: NDArray[np.bool_] | None = None,
    *,
    method: str,
    rtol: float,
    max_iter: int | None,
) -> tuple[NDArray[np.float64], NDArray[np.bool_], list[float]]:
    """The unilateral foundation's compensation force on the grid (M,), its reduced set and the set solver's
    history, from the radial field ``w_lin`` of the response with the linear foundation and the grid operator
    ``op`` of the foundation on the tire's compliance (:mod:`ringtire.engine.operator`); ``chi0`` is the active
    set's first trial set (default: the set of w_lin)."""
    beta = op.alpha * op.u0  # the reduced springs' pre-load K_r u0, removed-scaled
    try:
        _, f_cp, collapsed, history = solve_foundation(
            op, w_lin, beta, method=method, chi0=chi0, rtol=rtol, max_iter=max_iter, want_w=False
        )
    except EquilibriumError as exc:
        if method != "active-set":
            raise
        # A trial set of the active-set method can leave the ring unsupported although the problem has a
        # solution: e.g. the linear solution's set when a pre-compression u0 < 0 (docs/model.md §6.4) exceeds
        # max w_lin collapses every spring. The compensation iteration is globally convergent whenever an
        # equilibrium exists; restart the active set from its collapsed set. If it does not converge either,
        # there is no equilibrium: report the original error. The history is that of the final active set.
        try:
            _, _, chi0, _ = solve_foundation(op, w_lin, beta, method="compensation", rtol=rtol)
            _, f_cp, collapsed, history = solve_foundation(
                op, w_lin, beta, method="active-set", chi0=chi0, rtol=rtol, max_iter=max_iter
            )
        except ConvergenceError:  # (EquilibriumError included)
            raise exc from None
    check_support(tire.foundation, collapsed)
    return f_cp, collapsed, history


def check_solution(
    res: StaticResult, rtol: float = StaticOptions.rtol, numbers: NDArray[np.float64] | None = None
) -> None:
    """Refuse a solved state that is not finite, far outside the model, out of equilibrium or off its law.

    Raises ParameterError (not finite; a displacement of orders of the radius), ConvergenceError
    (equilibrium or complementarity off by more than its tolerance): :func:`state_errors` of the one state, with
    its check numbers when its solver has them (:attr:`StaticState.numbers`; then the rules of
    :func:`design_error` directly).
    """
    if numbers is not None:
        error = design_error(
            res.tire, res.load_coeffs, numbers, res.residual_history, res.method, res.rotation is not None, rtol
        )
    else:
        springs = hub = None  # a linear solve at rest needs no balance: its harmonics are exact
        if res.tire.foundation.unilateral or res.rotation is not None:
            springs = res.spring_force()
            hub = springs if res.rotation is None else springs + res.ring_damping_force()
        error = state_errors(
            SolvedStates(
                tires=(res.tire,), coeffs=res.coeffs[None], load_coeffs=res.load_coeffs[None],
                fields=res.grid_fields()[None], loads=res.load_density()[None],
                springs=None if springs is None else springs[None], hub_springs=None if hub is None else hub[None],
                reduced=res.collapsed[None], histories=(res.residual_history,), methods=(res.method,),
                rotating=(res.rotation is not None,),
            ),
            rtol,
        )[0]  # fmt: skip
    if error is not None:
        raise error


@dataclass(frozen=True)
class SolvedStates:
    """Solved static states stacked over a leading axis of D designs, as :func:`state_errors` checks them: the
    harmonics (D, N+1, 3) of the fields and the loads, on the grid (D, M, ·) the fields (u_r, u_θ, β), the
    load density, the spring forces, those whose resultant is the hub force (the springs, and rolling the ring's
    dampers), the reduced set; per design its residual history, method and whether it rolls."""

    tires: Sequence[Tire]
    coeffs: NDArray[np.complex128]
    load_coeffs: NDArray[np.complex128]
    fields: NDArray[np.float64]
    loads: NDArray[np.float64]
    springs: NDArray[np.float64] | None  # None: every design is linear at rest (no balance to check)
    hub_springs: NDArray[np.float64] | None
    reduced: NDArray[np.bool_]
    histories: Sequence[Sequence[float]]
    methods: Sequence[str]
    rotating: Sequence[bool]


def state_errors(st: SolvedStates, rtol: float = StaticOptions.rtol) -> list[RingtireError | None]:
    """Per design, the error that refuses its state (None: it stands): :func:`design_error` of each, from the
    check numbers of the stacked grids (:func:`ringtire.engine.statics.state_numbers`; a solver that has them
    calls :func:`design_error` itself)."""
    if st.springs is None and any(t.foundation.unilateral or r for t, r in zip(st.tires, st.rotating, strict=True)):
        raise ValueError("state_errors: a unilateral or rolling state needs its spring forces to check its balance")
    numbers = _state_numbers(st, np.array([t.foundation.pre_deformation for t in st.tires]))
    return design_errors(st.tires, st.load_coeffs, numbers, st.histories, st.methods, st.rotating, rtol)


def _state_numbers(st: SolvedStates, u0: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`ringtire.engine.statics.state_numbers` of the stacked states."""
    statics = _statics()
    springs = st.springs if st.springs is not None else np.zeros(st.loads.shape)
    hub = st.hub_springs if st.hub_springs is not None else springs
    fnd = [t.foundation for t in st.tires]
    per_design = np.array([[f.k_r, _law_side(f)] for f in fnd]).T
    return statics.state_numbers(
        *map(statics.read_only, (st.coeffs, st.load_coeffs, st.fields, st.loads, springs, hub, st.reduced, u0)),
        *map(statics.read_only, per_design), COMPLEMENTARITY_TOL, *fourier.grid_trig(st.fields.shape[1]),
    )  # fmt: skip
