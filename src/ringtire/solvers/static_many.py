"""Many static designs at once (a design study): :func:`solve_static` of each, with what is not design-specific
done once for the stack.

Per design the same computation as :func:`~ringtire.solvers.static.solve_static`: its loads' harmonics, its
compliance (for the unconstrained rings one stacked LAPACK inverse of every design's 3×3 blocks,
:func:`~ringtire.model.ring.compliance_stack`, equal to each design's own), its solved state (each design has its
own sets: the active sets of a chunk of designs in one compiled pass, :func:`~ringtire.solvers.static.compiled_states`,
as a single solve runs its own; the designs it hands back and the compensation method by
:func:`~ringtire.solvers.static.static_state`), and the checks of every solved state from its solver's check
numbers (:func:`~ringtire.solvers.static_checks.design_errors`, over the stack).
A design that any step refuses is solved again alone, so that its error is exactly the one it meets
alone.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..engine.threads import single_threaded
from ..exceptions import ParameterError, RingtireError
from ..loads import shared_fourier_sum
from ..model.ring import compliance, compliance_stack, constrained
from ..params import Tire
from .options import StaticOptions, checked
from .results import StaticResult, _as_tuple, edge_lever
from .static import StaticState, compiled_states, solve_static, static_result, static_state
from .static_checks import design_errors, resolvable_errors

__all__ = ["solve_static_many", "static_states_many", "COMPILED_CHUNK"]

#: Designs per compiled pass: its arrays hold ~4 M + 16 N doubles a design (the grid of M points, 5 fields and 2
#: forces), ~1 MB for 32 designs at N = 50, M = 432.
COMPILED_CHUNK = 32


@single_threaded
def solve_static_many(
    tires: Sequence[Tire],
    loads: Sequence[Any],
    *,
    harmonics: int = StaticOptions.harmonics,
    method: str = StaticOptions.method,
    grid_points: int | None = None,
    rtol: float = StaticOptions.rtol,
    max_iter: int | None = None,
) -> list[StaticResult | RingtireError]:
    """:func:`~ringtire.solvers.static.solve_static` of every ``tires[i]`` under ``loads[i]`` (a load or a
    sequence of loads per tire), with the same options, checked once.

    Element i is the result ``solve_static(tires[i], loads[i], ...)`` returns (the same floating-point
    operations: bit for bit), or the library error it raises. ``timings["total"]`` of each result is the
    call's time shared among its designs.
    """
    t_start = time.perf_counter()
    out, forces, load_sets, opts = _solved(tires, loads, harmonics, method, grid_points, rtol, max_iter)
    share = (time.perf_counter() - t_start) / max(len(out), 1)
    for i, got in enumerate(out):
        if isinstance(got, StaticState):
            method_i = opts.method if tires[i].foundation.unilateral else "linear"
            out[i] = static_result(tires[i], load_sets[i], got, forces[i], method_i, seconds=share)
    return out


@single_threaded
def static_states_many(
    tires: Sequence[Tire],
    loads: Sequence[Any],
    *,
    harmonics: int = StaticOptions.harmonics,
    method: str = StaticOptions.method,
    grid_points: int | None = None,
    rtol: float = StaticOptions.rtol,
    max_iter: int | None = None,
) -> list[StaticState | StaticResult | RingtireError]:
    """:func:`solve_static_many` without the result objects of the designs solved together (a design study reads
    a few numbers of each): element i is the checked :class:`~ringtire.solvers.static.StaticState` of a design
    solved in the stack (the state its result holds), the :class:`StaticResult` of one solved alone (refused by a
    step of the stack, :func:`solve_static`), or the library error it raises."""
    return _solved(tires, loads, harmonics, method, grid_points, rtol, max_iter)[0]


def _solved(
    tires: Sequence[Tire],
    loads: Sequence[Any],
    harmonics: int,
    method: str,
    grid_points: int | None,
    rtol: float,
    max_iter: int | None,
) -> tuple[list[Any], dict[int, NDArray[np.complex128]], list[tuple[Any, ...]], StaticOptions]:
    """Per design its checked state, its result alone or its error (:func:`static_states_many`), with the designs'
    generalised forces, load sets and the checked options."""
    opts = checked(
        StaticOptions, harmonics=harmonics, method=method, grid_points=grid_points, rtol=rtol, max_iter=max_iter
    )
    options = {"harmonics": harmonics, "method": method, "grid_points": grid_points, "rtol": rtol, "max_iter": max_iter}
    tires, load_sets = list(tires), [_as_tuple(one) for one in loads]
    if len(load_sets) != len(tires):
        raise ParameterError(f"loads: {len(load_sets)} load sets for {len(tires)} tires: give one per tire")
    out: list[Any] = [None] * len(tires)
    forces = _load_harmonics(tires, load_sets, opts.harmonics, out, options)
    solved = _solve(tires, forces, opts, out, load_sets, options)
    _check(tires, load_sets, forces, solved, opts, out, options)
    return out, forces, load_sets, opts


def _solve_one(tire: Any, loads: tuple[Any, ...], options: dict[str, Any]) -> StaticResult | RingtireError:
    """The design alone (:func:`solve_static`): its result, or its error."""
    try:
        return solve_static(tire, loads, **options)
    except RingtireError as err:
        return err


def _load_harmonics(
    tires: list[Any], load_sets: list[tuple[Any, ...]], n_max: int, out: list[Any], options: dict[str, Any]
) -> dict[int, NDArray[np.complex128]]:
    """The generalised forces of every design that passes the input checks; the others' errors go to ``out``."""
    forces = {}
    fourier_sum = shared_fourier_sum()  # read-only arrays; a study's designs share theirs
    designs = [i for i, tire in enumerate(tires) if isinstance(tire, Tire)]  # (solve_static's error names another)
    refused = dict(zip(designs, resolvable_errors([tires[i] for i in designs]), strict=True))
    for i, tire in enumerate(tires):
        if refused.get(i, True) is not None:  # (the loads are checked by each design's solve)
            out[i] = _solve_one(tire, load_sets[i], options)
            continue
        try:
            q = fourier_sum(load_sets[i], n_max, edge_lever(tire))
        except RingtireError:
            out[i] = _solve_one(tire, load_sets[i], options)
            continue
        forces[i] = q
    return forces


def _solve(
    tires: list[Tire],
    forces: dict[int, NDArray[np.complex128]],
    opts: StaticOptions,
    out: list[Any],
    load_sets: list[tuple[Any, ...]],
    options: dict[str, Any],
) -> dict[int, StaticState]:
    """Per design its solved state; refused designs go to ``out``. The unconstrained rings' active sets in compiled
    passes of :data:`COMPILED_CHUNK` designs (:func:`~ringtire.solvers.static.compiled_states`), the others and
    those that need its fallbacks by :func:`~ringtire.solvers.static.static_state`."""
    stacked = [i for i in forces if not constrained(tires[i].ring)]
    c_stack = compliance_stack([tires[i] for i in stacked], opts.harmonics)
    c_stack.flags.writeable = False  # (the compiled pass takes its chunks, C-ordered views, so)
    comp = dict(zip(stacked, c_stack, strict=True))
    comp.update((i, compliance(tires[i], opts.harmonics)) for i in forces if i not in comp)  # a basis T of its own
    solved: dict[int, Any] = dict.fromkeys(sorted(forces))
    if opts.method == "active-set":
        for lo in range(0, len(stacked), COMPILED_CHUNK):
            chunk = stacked[lo : lo + COMPILED_CHUNK]
            rows, which = _load_rows([forces[i] for i in chunk])
            states = compiled_states(
                [tires[i] for i in chunk], c_stack[lo : lo + COMPILED_CHUNK], rows, which, opts.grid_size, opts.rtol,
                opts.max_iter,
            )  # fmt: skip
            solved.update(zip(chunk, states, strict=True))
    for i, state in solved.items():
        if state is not None:
            continue
        try:
            solved[i] = static_state(
                tires[i], forces[i], opts.harmonics, opts.grid_size, method=opts.method, rtol=opts.rtol,
                max_iter=opts.max_iter, c=comp[i],
            )  # fmt: skip
        except RingtireError:
            out[i] = _solve_one(tires[i], load_sets[i], options)
    return {i: state for i, state in solved.items() if state is not None}


def _load_rows(forces: list[NDArray[np.complex128]]) -> tuple[NDArray[np.complex128], NDArray[np.int64]]:
    """The distinct generalised-force arrays of designs (a study's designs share their loads' array) stacked
    read-only, and each design's row of them."""
    index: dict[int, int] = {}
    distinct, which = [], []
    for q in forces:
        if id(q) not in index:
            index[id(q)] = len(distinct)
            distinct.append(q)
        which.append(index[id(q)])
    return _read_only_stack(distinct), np.array(which, dtype=np.int64)


def _read_only_stack(arrays: list[NDArray[Any]]) -> NDArray[Any]:
    """``np.stack`` of ``arrays`` (C-ordered), read-only: the compiled pass takes its inputs so (one type to compile)."""
    out = np.stack(arrays)
    out.flags.writeable = False
    return out


def _check(
    tires: list[Tire],
    load_sets: list[tuple[Any, ...]],
    forces: dict[int, NDArray[np.complex128]],
    solved: dict[int, StaticState],
    opts: StaticOptions,
    out: list[Any],
    options: dict[str, Any],
) -> None:
    """The solved designs' checks (:func:`~ringtire.solvers.static_checks.design_errors` of the stack, from their
    solver's check numbers); each its state, or its result or error alone."""
    index = list(solved)
    if not index:
        return
    checked_tires = [tires[i] for i in index]
    errors = design_errors(
        checked_tires, [forces[i] for i in index], np.array([solved[i].numbers for i in index]),
        [solved[i].history for i in index], [opts.method if t.foundation.unilateral else "linear" for t in checked_tires],
        [False] * len(index), opts.rtol,
    )  # fmt: skip
    for i, error in zip(index, errors, strict=True):
        out[i] = solved[i] if error is None else _solve_one(tires[i], load_sets[i], options)
