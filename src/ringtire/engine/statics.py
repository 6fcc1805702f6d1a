"""Compiled steps of a static solve around the foundation's set solver (Sec. 2.4, docs/model.md §6).

A static solve is the linear response x = K(n)⁻¹ Q per harmonic with its radial field w_lin on the grid, the
compensation force f of the reduced springs (:func:`ringtire.engine.foundation.solve_foundation`), and then the
response to f with the fields, the load and the foundation's forces on the grid, which the solved state's
checks read. Each step here is one numba call where numpy took a dozen calls of a few µs each.

The grid fields are :func:`ringtire.model.harmonics.synthesize`'s floating-point operations (the same pocketfft
transforms and scales), and a result's foundation forces and hub force are the functions here
(:func:`ringtire.solvers.static_result.spring_forces` calls :func:`spring_rows`, ``hub_resultant``
:func:`hub_forces`), so a result's grid values are the same to the bit whether its solver or the result computed
them. :func:`trapezoid` is numpy's pairwise summation, so that the hub force is also that of the numpy
expression a result read from an earlier version's file was saved with.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit
from .kernels import OK, active_set, reduced_into, spectra, unsupported
from .steps import from_grid, to_grid

__all__ = [
    "read_only",
    "linear_state",
    "finish",
    "solve_designs",
    "DESIGN_CONSTANTS",
    "RECORD",
    "spring_rows",
    "spring_stack",
    "trapezoid",
    "hub_forces",
    "state_numbers",
    "FINITE",
    "LARGEST_R",
    "WORST",
    "GROSS",
    "OFF_LAW",
    "OFF_LAW_WORST",
    "HUB_X",
    "HUB_Z",
    "LOAD_X",
    "LOAD_Z",
    "NUMBERS",
]


def read_only(a):
    """``a`` as a C-contiguous read-only array, a view where it can be: the kernels here take every array so (the
    solvers' cached arrays are read-only, and each kind of array is another specialisation to compile)."""
    a = np.ascontiguousarray(a)
    if a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


#: Block below which :func:`trapezoid` adds term by term, and up to which it adds in eight running sums (numpy's
#: pairwise summation, whose round-off it reproduces).
PAIRWISE_BLOCK = 128


@njit(cache=True)
def linear_state(c, q, syn, m, side, u0):
    """The response x = C(n) Q(n) per harmonic (N+1, 3) to the generalised forces ``q`` (N+1, 3) through the
    compliance ``c`` (N+1, 3, 3), its radial field w_lin on the grid of m points (``syn``: the synthesis scales of
    :func:`ringtire.model.harmonics.spectral_scales`), the set a law of ``side`` reduces there at the
    pre-deformation ``u0`` (:func:`ringtire.engine.kernels.reduced_into`, the active set's first trial set), and
    the loads' size max|Q_r, Q_θ| [N/rad] (inf if a harmonic is not finite) for their checks."""
    per = q.shape[0]
    x = np.empty((per, 3), dtype=np.complex128)
    w = np.empty(per, dtype=np.complex128)
    size = 0.0
    for n in range(per):
        for i in range(3):
            x[n, i] = c[n, i, 0] * q[n, 0] + c[n, i, 1] * q[n, 1] + c[n, i, 2] * q[n, 2]
            if not (np.isfinite(q[n, i].real) and np.isfinite(q[n, i].imag)):
                size = np.inf
            elif i < 2:
                size = max(size, abs(q[n, i]))
        w[n] = x[n, 0]
    w_lin = to_grid(w, syn, m)
    chi = np.empty(m, dtype=np.bool_)
    reduced_into(chi, side, w_lin, u0)
    return x, w_lin, chi, size


@njit(cache=True)
def finish(x, c, f, q, reduced, syn, dec, m, k_r, k_theta, u0, thickness, retained, compensated, side, tolerance, s,
           cos):  # fmt: skip
    """The solved state from the linear response ``x`` and the compensation force ``f`` (m,) on the reduced set.

    Returns the harmonics x + c[:, :, w] F(f) (only ``compensated``; else a copy of x), the grid (m, 5) of
    (u_r, u_θ, β, load_r, load_θ) from them and the loads ``q``, the foundation's (tension, shear) (m, 2):
    K_r (w + u0), the law's ``retained`` part where ``reduced``, and K_θ (u_θ − h/2 β), and the numbers (:data:`NUMBERS`,) of
    the state's checks (:func:`state_numbers`, the law's ``side`` and ``tolerance``; sin θ, cos θ: ``s``, ``cos``).
    """
    harmonics = np.empty((x.shape[0], 3), dtype=np.complex128)
    grid = np.empty((m, 5))
    springs = np.empty((m, 2))
    numbers = np.empty(NUMBERS)
    _finish_into(harmonics, grid, springs, numbers, x, c, f, q, reduced, syn, dec, m, k_r, k_theta, u0, thickness,
                 retained, compensated, side, tolerance, s, cos)  # fmt: skip
    return harmonics, grid, springs, numbers


@njit(cache=True)
def _finish_into(harmonics, grid, springs, numbers, x, c, f, q, reduced, syn, dec, m, k_r, k_theta, u0, thickness,
                 retained, compensated, side, tolerance, s, cos):  # fmt: skip
    """:func:`finish` into its four outputs (N+1, 3), (m, 5), (m, 2) and (:data:`NUMBERS`,)."""
    per = x.shape[0]
    if compensated:
        force = from_grid(f, dec)
        for n in range(per):
            for i in range(3):
                harmonics[n, i] = x[n, i] + c[n, i, 0] * force[n]
    else:
        harmonics[:] = x
    column = np.empty(per, dtype=np.complex128)
    for k in range(5):
        for n in range(per):
            column[n] = harmonics[n, k] if k < 3 else q[n, k - 3]
        grid[:, k] = to_grid(column, syn, m)
    spring_rows(springs, grid, reduced, k_r, k_theta, u0, thickness, retained, grid[:, :0], 0.0, 0.0)
    _numbers_into(numbers, harmonics, q, grid, grid[:, 3:], springs, springs, reduced, u0, k_r, side, tolerance, s, cos)


#: Columns of the per-design constants of :func:`solve_designs`: the law's side (0 for a linear foundation), u0 [m],
#: the reduced springs' slope α and convective γ (removed-scaled), K_r, K_θ [N/m/rad], h [m], the law's retained
#: fraction, and the active set's budget of conjugate-gradient products (inf: none; :data:`BY_UNKNOWNS`: the entry of
#: the table of budgets for the unknowns k of the design's operator, the cosine and sine columns of the harmonics that
#: its radial compliance carries).
SIDE, U0, ALPHA, GAMMA, K_R, K_THETA, THICKNESS, RETAINED, BUDGET = range(9)
DESIGN_CONSTANTS = 9
BY_UNKNOWNS = -1.0
#: Columns of a design's record from :func:`solve_designs`: the active set's status (:data:`~ringtire.engine.kernels.OK`
#: ...) and iterations, the loads' size max|Q_r, Q_θ| [N/rad] (inf: not finite), whether the reduced set supports the
#: ring (1.0) or not (0.0); the active set's history follows from column :data:`RECORD` on.
STATUS, ITERATIONS, SIZE, SUPPORTED = range(4)
RECORD = 4


@njit(cache=True)
def solve_designs(c, q, which, constants, unilateral, syn, dec, m, wave, rtol, limit, direct_above, tolerance, s,
                  cos, budgets, support_tol):  # fmt: skip
    """The static states of D designs, each the sequence of a static solve in one compiled pass: the linear response
    (:func:`linear_state`), the unilateral foundation's active set from its set (:func:`~ringtire.engine.kernels.active_set`,
    each set solved exactly where the contraction ‖Ĥ‖ exceeds ``direct_above``) and the solved state (:func:`finish`).

    ``c`` (D, N+1, 3, 3) the compliances, ``q`` (L, N+1, 3) the loads' generalised forces and ``which`` (D,) each
    design's row of them, ``constants`` (D, :data:`DESIGN_CONSTANTS`) and ``unilateral`` (D,) the foundations; the grid
    of m points (``syn``, ``dec``: :func:`ringtire.model.harmonics.spectral_scales`, ``wave`` the operator's wave
    numbers, sin θ and cos θ ``s``, ``cos``); ``budgets`` the active set's budgets by unknowns k (0..2(N+1)).
    Returns per design its record (:data:`RECORD` + limit + 1,: the active set's status and iterations, the loads'
    size, whether the set supports the ring, then the active set's history; one array for the caller to read as
    numbers at once), harmonics, grid, springs and numbers as :func:`finish` gives them, and the reduced set; a design
    whose active set ends with another status than OK has only its record and set (its caller's fallbacks take it
    from there, :func:`ringtire.engine.foundation.solve_foundation`). ``supported`` is the verdict of the support check
    on the reduced set (:func:`~ringtire.engine.kernels.unsupported`, the rule
    :func:`ringtire.engine.foundation.check_support` applies): the caller raises its error where it is 0.
    """
    designs, per = c.shape[0], c.shape[1]
    record = np.zeros((designs, RECORD + limit + 1))
    harmonics = np.empty((designs, per, 3), dtype=np.complex128)  # (rows of designs that end with OK)
    grid = np.empty((designs, m, 5))
    springs = np.empty((designs, m, 2))
    numbers = np.empty((designs, NUMBERS))
    reduced = np.empty((designs, m), dtype=np.bool_)
    transfer = np.zeros(m // 2 + 1, dtype=np.complex128)
    for d in range(designs):
        k = constants[d]
        side = k[SIDE] if unilateral[d] else 0.0
        loads = q[which[d]]
        x, w_lin, chi, record[d, SIZE] = linear_state(c[d], loads, syn, m, side, k[U0])
        record[d, SUPPORTED] = 1.0
        f = np.zeros(0)
        status = OK
        if unilateral[d]:
            transfer[:per] = c[d, :, 0, 0]
            slope_spectrum, _, slope_kernel, gain, contraction, symmetric = spectra(transfer, k[ALPHA], k[GAMMA], wave)
            budget = k[BUDGET] if k[BUDGET] != BY_UNKNOWNS else budgets[_unknowns(transfer, per)]
            beta = np.full(m, k[ALPHA] * k[U0])
            status, f, chi, _, iterations = active_set(
                w_lin, beta, chi, np.zeros(m), transfer, slope_spectrum, slope_kernel, m, k[ALPHA], k[GAMMA], k[U0],
                side, rtol, limit, contraction, gain, contraction > direct_above, symmetric,
                budget if symmetric else np.inf, record[d, RECORD:],
            )  # fmt: skip
            record[d, STATUS], record[d, ITERATIONS] = status, iterations
            if unsupported(chi, k[K_R], k[K_THETA], k[RETAINED], s, cos, support_tol):
                record[d, SUPPORTED] = 0.0
        reduced[d] = chi
        if status != OK:
            continue
        _finish_into(harmonics[d], grid[d], springs[d], numbers[d], x, c[d], f, loads, chi, syn, dec, m, k[K_R],
                     k[K_THETA], k[U0], k[THICKNESS], k[RETAINED], unilateral[d], side, tolerance, s, cos)  # fmt: skip
    return record, harmonics, grid, springs, numbers, reduced


@njit(cache=True, inline="always")
def _unknowns(transfer, per):
    """k, the Fourier columns of the harmonics n < per that ``transfer`` carries (non-zero): a cosine and a sine each,
    the cosine alone for n = 0 (:func:`ringtire.engine.operator.fourier_unknowns`)."""
    k = 0
    for n in range(per):
        if transfer[n] != 0:
            k += 1 if n == 0 else 2
    return k


@njit(cache=True, inline="always")
def spring_rows(out, u, reduced, k_r, k_theta, u0, thickness, retained, du, c_r, c_theta):
    """The foundation's (tension, shear) [N/rad] into ``out`` (M, 2) from the fields u (M, >= 3) = (u_r, u_θ, β):
    K_r (w + u0), the law's ``retained`` part where ``reduced`` (M,), and K_θ u_θ(R − h/2); with rates du (M, 3)
    (a steadily rolling ring's ∂u/∂θ; none: an (M, 0) array) their dampers' C_Er Ω ∂w/∂θ and C_Eθ Ω ∂u_θ(R − h/2)/∂θ
    (``c_r``, ``c_theta``: C_Er Ω, C_Eθ Ω)."""
    half = -thickness / 2
    rates = du.shape[1] > 0
    for j in range(u.shape[0]):
        tension = (u[j, 0] + u0) * k_r
        shear = (u[j, 2] * half + u[j, 1]) * k_theta
        if rates:
            tension += c_r * du[j, 0]
            shear += c_theta * (du[j, 1] - thickness / 2 * du[j, 2])
        out[j, 0] = tension * retained if reduced[j] else tension
        out[j, 1] = shear


@njit(cache=True)
def spring_stack(u, reduced, constants, du):
    """:func:`spring_rows` of D designs (D, M, 2): u (D, M, 3), reduced (D, M), du (D, M, 3) or (D, M, 0), and per
    design (D, 7) its K_r, K_θ, u0, h, retained, C_Er Ω, C_Eθ Ω."""
    out = np.empty((u.shape[0], u.shape[1], 2))
    for d in range(u.shape[0]):
        k_r, k_theta, u0, thickness, retained, c_r, c_theta = constants[d]
        spring_rows(out[d], u[d], reduced[d], k_r, k_theta, u0, thickness, retained, du[d], c_r, c_theta)
    return out


@njit(cache=True, inline="always")
def _block_sum(a, lo, n):
    """a[lo] + ... + a[lo + n − 1] for n <= PAIRWISE_BLOCK, as numpy adds a block: term by term below 8, else in
    eight running sums."""
    if n < 8:
        total = 0.0
        for i in range(n):
            total += a[lo + i]
        return total
    r = a[lo : lo + 8].copy()
    i = 8
    while i < n - n % 8:
        for k in range(8):
            r[k] += a[lo + i + k]
        i += 8
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    while i < n:
        total += a[lo + i]
        i += 1
    return total


@njit(cache=True, inline="always")
def trapezoid(a):
    """Σ a in numpy's pairwise order (``np.sum`` of a contiguous row, to the bit): a block of more than
    PAIRWISE_BLOCK terms is the sum of its halves (the first a multiple of 8), evaluated here with a stack of
    pending halves (numba's cache does not keep recursive functions)."""
    los = np.empty(128, dtype=np.int64)  # pending blocks: start, length, and whether their halves are summed
    ns = np.empty(128, dtype=np.int64)
    joins = np.empty(128, dtype=np.bool_)
    sums = np.empty(128)
    los[0], ns[0], joins[0] = 0, a.size, False
    tasks, done = 1, 0
    while tasks:
        tasks -= 1
        lo, n, join = los[tasks], ns[tasks], joins[tasks]
        if join:  # both halves are summed: the first below the second on the stack
            done -= 1
            sums[done - 1] = sums[done - 1] + sums[done]
        elif n <= PAIRWISE_BLOCK:
            sums[done] = _block_sum(a, lo, n)
            done += 1
        else:
            half = n // 2
            half -= half % 8
            los[tasks], ns[tasks], joins[tasks] = lo, n, True
            los[tasks + 1], ns[tasks + 1], joins[tasks + 1] = lo + half, n - half, False
            los[tasks + 2], ns[tasks + 2], joins[tasks + 2] = lo, half, False
            tasks += 3
    return sums[0]


@njit(cache=True, inline="always")
def _hub_row(f, s, c, ex, ez):
    """(F_x, F_z) [N] of one design's force densities f (M, 2) (:func:`hub_forces`); ex, ez (M,) are work space."""
    m = f.shape[0]
    for j in range(m):
        ex[j] = f[j, 0] * s[j] + f[j, 1] * c[j]
        ez[j] = f[j, 1] * s[j] - f[j, 0] * c[j]
    wq = 2 * np.pi / m
    return wq * trapezoid(ex), wq * trapezoid(ez)


@njit(cache=True)
def hub_forces(f, s, c):
    """(F_x, F_z) [N] (D, 2) on the hub of force densities f (D, M, 2) = (f_r, f_θ) [N/rad] on the grid whose
    sin θ, cos θ are ``s``, ``c``: ∫ (f_r e_r + f_θ e_θ) dθ by the trapezoid rule (docs/model.md §7)."""
    designs, m = f.shape[0], f.shape[1]
    out = np.empty((designs, 2))
    ex = np.empty(m)
    ez = np.empty(m)
    for d in range(designs):
        out[d, 0], out[d, 1] = _hub_row(f[d], s, c, ex, ez)
    return out


#: Columns of :func:`state_numbers`: whether the harmonics are finite (1.0) or not (0.0), max|u_r| [m], max(|u_r|,
#: |u_θ|) [m], the gross force of the foundation and the loads Σ(|f| + |q| + K_r |w + u0|) Δθ [N], the springs off
#: their law: their number and their largest |w + u0| [m], the hub force (F_x, F_z) [N] (:func:`hub_forces`) and
#: the loads' resultant (F_x, F_z) [N] from their n = 1 harmonics (:func:`ringtire.loads.resultant`'s arithmetic).
FINITE, LARGEST_R, WORST, GROSS, OFF_LAW, OFF_LAW_WORST, HUB_X, HUB_Z, LOAD_X, LOAD_Z = range(10)
NUMBERS = 10


@njit(cache=True, inline="always")
def _numbers_into(out, coeffs, load_coeffs, fields, loads, springs, hub, reduced, u0, k_r, side, tolerance, s, c):
    """One design's :func:`state_numbers` into ``out`` (:data:`NUMBERS`,): coeffs, load_coeffs (N+1, 3); fields (M, >= 3); loads,
    springs, hub (M, 2); reduced (M,)."""
    m = fields.shape[0]
    finite = True
    for n in range(coeffs.shape[0]):
        for k in range(3):
            for z in (coeffs[n, k], load_coeffs[n, k]):
                finite = finite and np.isfinite(z.real) and np.isfinite(z.imag)
    w = np.empty(m)
    d = np.empty(m)
    largest = 0.0
    worst = 0.0
    gross = 0.0
    for j in range(m):
        w[j] = fields[j, 0]
        d[j] = w[j] + u0
        if not (np.isfinite(fields[j, 0]) and np.isfinite(fields[j, 1])):
            largest = np.inf  # (overflow in the synthesis: refused as a displacement beyond any ring's)
        largest = max(largest, abs(fields[j, 0]))
        worst = max(worst, abs(fields[j, 1]))
        gross += abs(springs[j, 0]) + abs(springs[j, 1]) + abs(loads[j, 0]) + abs(loads[j, 1]) + k_r * abs(d[j])
    law = np.empty(m, dtype=np.bool_)
    reduced_into(law, side, w, u0)
    limit = tolerance * max(max(largest, abs(u0)), 1e-300)
    out[:] = 0.0
    for j in range(m):
        if reduced[j] != law[j] and abs(d[j]) > limit:
            out[OFF_LAW] += 1
            out[OFF_LAW_WORST] = max(out[OFF_LAW_WORST], abs(d[j]))
    out[FINITE] = 1.0 if finite else 0.0
    out[LARGEST_R] = largest
    out[WORST] = max(largest, worst)
    out[GROSS] = 2 * np.pi / m * gross
    out[HUB_X], out[HUB_Z] = _hub_row(hub, s, c, w, d)  # (w and d are spent: the sums' work space)
    fr, ft = load_coeffs[1, 0], load_coeffs[1, 1]
    out[LOAD_X] = np.pi * (-fr.imag + ft.real)
    out[LOAD_Z] = np.pi * (-fr.real - ft.imag)


@njit(cache=True)
def state_numbers(coeffs, load_coeffs, fields, loads, springs, hub, reduced, u0, k_r, side, tolerance, s, c):
    """The numbers (D, :data:`NUMBERS`) that a solved state's checks read, per design of a stack of D (columns :data:`FINITE` ...).

    ``coeffs``, ``load_coeffs`` (D, N+1, 3); on the grid (sin θ, cos θ: ``s``, ``c``) ``fields`` (D, M, 3), ``loads``,
    ``springs`` and the forces whose resultant is the hub force ``hub`` (D, M, 2), and the reduced set (D, M); per
    design u0, K_r and the law's side (0: no law to check). A spring is off its law where its state disagrees with
    the law's at d = w + u0 (:func:`ringtire.engine.kernels.reduced_into`, at the solution's scale max(|w|, |u0|))
    by more than ``tolerance`` times that scale.
    """
    out = np.empty((fields.shape[0], NUMBERS))
    for i in range(fields.shape[0]):
        _numbers_into(out[i], coeffs[i], load_coeffs[i], fields[i], loads[i], springs[i], hub[i], reduced[i], u0[i],
                      k_r[i], side[i], tolerance, s, c)  # fmt: skip
    return out
