"""Forced vibration of the ring on a linear or unilateral foundation, and rolling contact, Wang (2015) Ch. 3, 5.

The driver of the Newmark integrator (:mod:`ringtire.solvers.newmark`): it validates the options, builds the
per-harmonic system and the initial state, and advances it with a stepper (:mod:`ringtire.solvers.steppers`):
the linear ring, the unilateral foundation (the compensation force f = χ [K_r (w1 + u0) + C_Er ẇ1] on the
reduced set, stiffness *and* damping removed there, Sec. 3.4.2, solved inside every step with
α = K_r + 2C_Er/Δt, docs/model.md §6.5, warm-started from the previous step's set), or rolling contact
with a road moving past the hub (§9). The steps with the grid problem run compiled
(:mod:`ringtire.engine.steps`).

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine.foundation import CYCLE_TOL, DEFAULT_LIMITS, DIRECT_SOLVE_CONTRACTION
from ..engine.operator import GridOperator
from ..engine.threads import single_threaded
from ..exceptions import ModelValidityWarning, ParameterError
from ..excitations import Forcing, as_forcings
from ..model import harmonics as fourier
from ..model.ring import UR, constraint_basis
from ..params import Tire, spec, validate
from ..progress import progress_bar
from .limits import check_memory
from .modal import _hub_n1
from .newmark import MIN_STEPS_PER_TIME_SCALE as MIN_STEPS_PER_TIME_SCALE
from .newmark import Recording, check_time, newmark_system, run_memory
from .options import StaticOptions
from .results import DynamicResult
from .static import static_state

__all__ = ["solve_dynamic", "RoadContact", "MIN_STEPS_PER_TIME_SCALE"]

#: Times the reduced set is re-checked against the exactly consistent displacement of a step.
SET_CHECKS = 3
#: Steps above which a progress bar is shown by default (when stderr is a terminal).
PROGRESS_MIN_STEPS = 20_000
#: Fewest steps a compiled kernel runs per call: each call costs ~0.3 ms in Python (the road gaps of its
#: steps), ~2 steps' worth; the progress bar advances per call.
KERNEL_MIN_SPAN = 256
#: Sweeps on fixed sets stop when the next sweep would change w by less than this fraction of max|w|.
SWEEP_RTOL = 1e-11


def without_loss_factor(tire: Tire) -> Tire:
    """``tire`` without its ring's hysteretic loss factor, with a warning when it had one.

    A frequency-independent loss has no time-domain form (each harmonic would need its own frequency,
    docs/model.md §18), so a Newmark run leaves it out rather than guess one; the viscous dampers stay.
    """
    eta = tire.ring.loss_factor if isinstance(tire, Tire) else 0.0
    if not eta:
        return tire
    warnings.warn(
        f"Ring.loss_factor = {eta:g} is left out of the time-domain (Newmark) run: a frequency-independent loss "
        "has no time-domain form; it applies to steady rolling (ringtire resistance) and the frequency response",
        ModelValidityWarning,
        stacklevel=3,
    )
    return dataclasses.replace(tire, ring=dataclasses.replace(tire.ring, loss_factor=0.0))


@dataclass(frozen=True, kw_only=True)
class RoadContact:
    """Contact with a road moving past the hub, inside every Newmark step (Ch. 5; docs/model.md §9).

    The road's nominal plane is at z = −(R_t − δ); the road moves at −V past the hub, so its profile
    at time t is ``road.shifted(start − V t)`` (an obstacle at road x = 0 reaches the hub at t = start/V).
    The tread is massless: the contact is quasi-static within each step (Signorini on the grid).
    """

    road: Any = None
    deflection: float = field(metadata=spec("m", symbol="δ"))
    travel_speed: float = field(default=0.0, metadata=spec("m/s", symbol="V"))
    start: float = field(default=0.0, metadata=spec("m"))

    def __post_init__(self) -> None:
        validate(self)

    def shift(self, t: ArrayLike) -> Any:
        """How far the road has moved [m] at time(s) ``t`` [s]: start − V t (``road.shifted`` takes it)."""
        return self.start - self.travel_speed * np.asarray(t, dtype=float)

    def road_at(self, t: float) -> Any:
        return None if self.road is None else self.road.shifted(float(self.shift(t)))


def _contact_setup(
    tire: Tire,
    contact: RoadContact,
    theta: NDArray[np.float64],
    *,
    harmonics: int,
    grid_points: int,
    initial: str,
    q0_loads: NDArray[np.complex128],
    rotation: Any = None,
) -> dict[str, Any]:
    """Window, tread stiffness and the steady contact state at t = 0 for a rolling run."""
    from ..contact.solver import WINDOW_GAP, check_tire, solve_contact
    from ..roads.geometry import road_distance, road_gaps

    check_tire(tire)
    if initial != "static":
        raise ParameterError(
            "initial = 'rest' with road contact: a rolling run starts from the steady contact (initial='static')"
        )
    if np.any(q0_loads):
        raise ParameterError("road contact: loads other than the road are not supported in a rolling run yet")
    road0 = contact.road_at(0.0)
    if road0 is not None and hasattr(road0, "check_fits"):
        road0.check_fits(tire.outer_radius)
    steady = solve_contact(
        tire, road0, deflection=contact.deflection, harmonics=harmonics, grid_points=grid_points, rotation=rotation
    )
    r_t = tire.outer_radius
    z0 = r_t - contact.deflection
    flat = road_distance(None, theta, z0) - r_t
    top = 0.0 if contact.road is None else max(0.0, float(contact.road.max_height))
    window = np.isfinite(flat) & (flat < WINDOW_GAP * r_t + 2 * contact.deflection + top)
    idx = np.flatnonzero(window)

    def gaps(t: NDArray[np.float64]) -> NDArray[np.float64]:
        """The undeformed gaps g0 of the window's rays at the times ``t``, (len(t), window size)."""
        return road_gaps(contact.road, theta[idx], z0, contact.shift(t)) - r_t

    return {
        "x0": steady.static.coeffs.copy(),
        "act": steady.in_contact.copy(),
        "p": steady.pressure_force.copy(),
        "force": np.array(steady.force),
        "window": idx,
        "gaps": gaps,
    }


@single_threaded
def solve_dynamic(
    tire: Tire,
    excitation: Forcing | Sequence[Forcing],
    *,
    t_end: float,
    dt: float,
    harmonics: int = StaticOptions.harmonics,
    method: str = StaticOptions.method,
    grid_points: int | None = None,
    initial: str = "rest",
    outputs: ArrayLike = (0.0,),
    snapshots: ArrayLike = (),
    rtol: float = 1e-10,
    max_iter: int | None = None,
    energy: bool | None = None,
    rotation: Any = None,
    contact: RoadContact | None = None,
    progress: bool | None = None,
) -> DynamicResult:
    """Time response of ``tire`` to ``excitation`` by Newmark with the unilateral foundation in each step.

    Parameters
    ----------
    tire
        Ring (with a density) and foundation (with optional damping); a ring's loss factor is left out (warned).
    excitation
        A :class:`~ringtire.excitations.Forcing` or a sequence of them (Eq. (3.16)).
    t_end, dt
        Simulated time and time step [s].
    harmonics, grid_points
        Cut-off harmonic N and quadrature grid size M (default 8 (N + 1)).
    method
        Unilateral solution inside each step: ``"active-set"`` or ``"compensation"`` (the thesis's).
    initial
        ``"rest"`` (x = v = 0) or ``"static"`` (the static solution of the load at t = 0, at rest: use it
        with a :class:`~ringtire.excitations.Constant` preload).
    outputs
        Angles [rad] at which centroid displacements are recorded every step (θ = 0 is always included).
    snapshots
        Times [s] at which the full harmonic state is kept, for deformed-shape plots (Fig. 9).
    rtol, max_iter
        Tolerance and iteration limit of the unilateral iteration in each step.
    energy
        Keep the energy bookkeeping (kinetic, strain, work, dissipated); default: for a linear foundation.
        Rotating, "strain" is the Hamiltonian's ½ Uᴴ K(Ω) U, conserved with the kinetic part when undamped.
    rotation
        A :class:`~ringtire.model.rotating.Rotation`: the ring rotates at Ω; the equations are those of the
        space-fixed frame (Coriolis, centripetal, convective terms), loads fixed in space (docs/model.md §12).
    contact
        A :class:`RoadContact`: the tire (with a tread) on a road moving past at V, the contact solved in every
        step from the steady contact (``initial = "static"``); results gain the road force history.
    progress
        Show a progress bar (default: for long runs on a terminal).
    Returns
    -------
    DynamicResult

    Raises
    ------
    ParameterError
        Bad input: no density, negative damping, a time step too coarse for the excitation, ...
    ConvergenceError
        A step whose unilateral iteration does not converge, with its time and residual history.
    """
    t_wall = time.perf_counter()
    tire = without_loss_factor(tire)
    opts = dict(harmonics=harmonics, method=method, grid_points=grid_points, rtol=rtol, max_iter=max_iter)
    forcings, n_steps, opts = _check_options(tire, excitation, t_end, dt, initial, (outputs, snapshots, contact), opts)
    n_max, m = opts.harmonics, opts.grid_size
    fnd = tire.foundation
    grid_work = fnd.unilateral or contact is not None
    t = dt * np.arange(n_steps + 1)
    system = newmark_system(tire, n_max, dt, forcings, t, rotation)
    energy = _energy_choice(energy, grid_work, system.circulatory)
    theta = fourier.grid(m)
    rec = Recording(n_steps, n_max, m, outputs, snapshots, dt)
    q0 = np.tensordot(system.q_t[0], system.q_terms, axes=1)  # (N+1, 3): the loads at t = 0
    x0, ctx = _initial_shape(
        tire, q0, m, initial, contact, method=method, rtol=rtol, max_iter=max_iter, rotation=rotation
    )
    state = np.zeros((n_max + 1, 9), dtype=complex)
    state[:, :3] = x0
    basis = constraint_basis(tire.ring, np.arange(n_max + 1))
    if grid_work:
        stepper, out = _grid_stepper(
            tire, system, rec, state, q0, ctx, basis, m, t, method=method, rtol=rtol, max_iter=max_iter
        )
    else:
        from .steppers import Energies, LinearStepper

        state[:, 6:] = system.initial_acceleration(x0, q0, basis)
        energies = Energies(n_steps, n_max, system, dt) if energy else None
        stepper, out = LinearStepper(system, state, rec, energies), None
    _advance(stepper, n_steps, progress, KERNEL_MIN_SPAN)
    hub_k, hub_c = _hub_forces(rec, fnd, system.omega, tire.ring.thickness)
    state = stepper.state
    return DynamicResult(
        tire=tire,
        forcings=forcings,
        t=t,
        dt=dt,
        theta=theta,
        output_angles=rec.angles,
        displacements=rec.displacements,
        hub_force_stiffness=hub_k,
        hub_force_damping=hub_c,
        collapsed=out.collapsed if fnd.unilateral else None,
        iterations=rec.iterations,
        method=method if fnd.unilateral else "linear",
        harmonics=n_max,
        energy=None if grid_work or energies is None else energies.values,
        snapshot_times=rec.snapshot_times,
        snapshot_coeffs=rec.snap_coeffs,
        final_state=(state[:, :3], state[:, 3:6], state[:, 6:]),
        road_force=out.road_force if ctx else None,
        contact_theta=theta[ctx["window"]] if ctx else None,
        contact_pressure=out.pressure if ctx else None,
        wall_time=time.perf_counter() - t_wall,
    )


def _initial_shape(
    tire: Tire, q0: NDArray[np.complex128], m: int, initial: str, contact: Any, **static: Any
) -> tuple[NDArray[np.complex128], dict[str, Any] | None]:
    """The displacement harmonics at t = 0 (rest, the static solution of the loads at t = 0, or the steady
    contact of a rolling run) and the rolling run's contact set-up (None without a road)."""
    n_max = q0.shape[0] - 1
    if initial == "static":
        x0 = static_state(tire, q0, n_max, m, **static).coeffs
    else:
        x0 = np.zeros((n_max + 1, 3), dtype=complex)
    if contact is None:
        return x0, None
    ctx = _contact_setup(
        tire, contact, fourier.grid(m), harmonics=n_max, grid_points=m, initial=initial, q0_loads=q0,
        rotation=static["rotation"],
    )  # fmt: skip
    return ctx["x0"], ctx


def _check_options(
    tire: Tire, excitation: Any, t_end: float, dt: float, initial: str, recorded: tuple[Any, ...], options: Any
) -> tuple[tuple[Forcing, ...], int, StaticOptions]:
    """Validated forcings, number of steps and numerical options; the run's memory (with the ``recorded``
    outputs, snapshots and contact) and time-step checks, before anything is allocated."""
    if not isinstance(tire, Tire):
        raise ParameterError(f"tire must be a ringtire.Tire, got {type(tire).__name__}")
    opts = StaticOptions(**options)
    if initial not in ("rest", "static"):
        raise ParameterError(f"initial = {initial!r}: must be 'rest' or 'static'")
    forcings = as_forcings(excitation)
    n_steps = check_time(dt, t_end, ())  # the steps; the excitation's time scales after the memory
    _check_memory(tire, n_steps, opts, forcings, *recorded)
    check_time(dt, t_end, forcings, tire=tire, harmonics=opts.harmonics, initial=initial)  # the ring's modes too
    return forcings, n_steps, opts


def _check_memory(
    tire: Tire, n_steps: int, opts: StaticOptions, forcings: Sequence[Forcing], outputs: Any, snapshots: Any,
    contact: Any,
) -> None:  # fmt: skip
    """Refuse a run whose arrays would exceed the memory limit (:mod:`ringtire.solvers.limits`)."""
    n_out = np.unique(np.concatenate([[0.0], np.atleast_1d(np.asarray(outputs, dtype=float))])).size
    nbytes = run_memory(
        n_steps, opts.harmonics, opts.grid_size, outputs=n_out, snapshots=np.size(snapshots), terms=len(forcings),
        unilateral=tire.foundation.unilateral, contact=contact is not None,
        limit=int(opts.max_iter or DEFAULT_LIMITS[opts.method]),
    )  # fmt: skip
    check_memory(
        nbytes,
        f"harmonics = {opts.harmonics}, {n_steps} steps (t_end / dt), grid_points = {opts.grid_size}",
        "the run's arrays",
    )


def _energy_choice(energy: bool | None, grid_work: bool, circulatory: bool) -> bool:
    """Energy bookkeeping by default for a linear foundation without contact (undamped when rotating)."""
    if energy is None:
        return not grid_work and not circulatory
    if energy and (grid_work or circulatory):
        raise ParameterError(
            "energy = True: the energy bookkeeping is for a linear foundation without road contact (and, "
            "rotating, an undamped ring)"
        )
    return bool(energy)


def _contiguous(a: NDArray[Any]) -> NDArray[Any]:
    """The layouts the compiled steps are compiled for: C-contiguous complex128, float64, int64 or bool."""
    if a.dtype == bool or a.dtype.kind == "i":
        return np.ascontiguousarray(a)
    return np.ascontiguousarray(a, dtype=np.complex128 if np.iscomplexobj(a) else np.float64)


def _grid_stepper(
    tire: Tire, system: Any, rec: Any, state: NDArray[np.complex128], q0: NDArray[np.complex128], ctx: Any,
    basis: Any, m: int, t: NDArray[np.float64], *, method: str, rtol: float, max_iter: int | None,
) -> tuple[Any, Any]:  # fmt: skip
    """The compiled stepper of a unilateral foundation or of rolling contact, from the state at t = 0.

    At rest the reduced springs' force is f = χ K_r (w + u0), and in the space-fixed frame of a rolling ring
    also the convective damping χ C_Er Ω ∂w/∂θ (docs/model.md §12.1); f enters the initial acceleration.
    """
    from ..engine import steps  # the compiled steps: importing numba is kept out of `import ringtire`
    from .steppers import ContactStepper, UnilateralStepper

    fnd, law_ = tire.foundation, tire.foundation.law
    n_max, dt, omega = state.shape[0] - 1, float(t[1] - t[0]), system.omega
    k_r, c_r, u0 = law_.removed * fnd.k_r, law_.removed * fnd.c_r, fnd.pre_deformation
    trig = np.stack(fourier.grid_trig(m))  # for the resultant of grid forces
    x0 = state[:, :3]
    w_g = fourier.synthesize(x0[:, UR], m)
    chi = law_.reduced(w_g + u0) if fnd.unilateral else np.zeros(m, dtype=bool)
    f_k0 = np.where(chi, k_r * (w_g + u0), 0.0)
    f_c0 = np.zeros(m)
    if omega and c_r:
        f_c0 = np.where(chi, c_r * omega * fourier.synthesize(1j * np.arange(n_max + 1) * x0[:, UR], m), 0.0)
    p0 = ctx["p"] if ctx else np.zeros(m)
    force0 = q0.copy()
    force0[:, UR] += fourier.decompose(f_k0 + f_c0 - p0, n_max)
    state[:, 6:] = system.initial_acceleration(x0, force0, basis)
    rec.comp[0, 0], rec.comp[0, 1] = trig @ f_k0, trig @ f_c0
    rec.record(0, state)

    transfer = np.zeros(m // 2 + 1, dtype=complex)
    transfer[: n_max + 1] = system.compliance[:, UR, UR]
    # f = χ [K_r (w1 + u0) + C_Er (ẇ1 + Ω ∂w1/∂θ)] with ẇ1 = (2/Δt)(w1 − w0) − ẇ0 (docs/model.md §6.5, §12.1).
    op = GridOperator(transfer=transfer, alpha=k_r + 2 * c_r / dt, law=law_, u0=u0, gamma=c_r * omega)
    syn, dec = fourier.spectral_scales(n_max, m)
    arrays = (system.step, system.load_gain, system.q_t, system.gain[:, :, UR], syn, dec, op.transfer,
              op.slope_spectrum, op.slope_kernel, op.kernel, trig, rec.basis)  # fmt: skip
    fx = steps.Fixed(*map(_contiguous, arrays))
    limit = int(max_iter or DEFAULT_LIMITS[method])
    law = steps.Law(
        alpha=float(op.alpha), gamma=float(op.gamma), u0=float(u0), k_r=float(k_r), c_r=float(c_r), dt=dt,
        side=float(law_.side), unilateral=bool(fnd.unilateral), compensation=method == "compensation",
        direct=bool(op.contraction > DIRECT_SOLVE_CONTRACTION), symmetric=bool(op.symmetric), rtol=float(rtol),
        limit=limit, rho=float(op.contraction), gain=float(op.gain), set_checks=SET_CHECKS,
        cycle_tol=float(CYCLE_TOL), k_t=float(tire.tread_stiffness) if ctx else 1.0, wq=2 * np.pi / m,
        sweep_rtol=SWEEP_RTOL,
    )  # fmt: skip
    n = t.size
    collapsed = np.zeros((n if fnd.unilateral else 1, m), dtype=bool)
    collapsed[0] = chi
    window = ctx["window"] if ctx else np.zeros(1, dtype=np.intp)
    road_force, pressure = np.zeros((n if ctx else 1, 2)), np.zeros((n if ctx else 1, window.size))
    out = steps.Outputs(
        rec.displacements, rec.first, rec.comp, rec.iterations, collapsed, rec.snap_index, rec.snap_coeffs,
        road_force, pressure,
    )  # fmt: skip
    if ctx is None:
        hf0 = op.apply(f_k0 + f_c0)  # H f of the steps before (:func:`ringtire.engine.steps.first_product`)
        grid = np.stack([w_g, np.zeros(m), f_k0 + f_c0, f_k0 + f_c0, hf0, hf0])
        args = (state, grid, chi[None, :], fx, law, out, t)
        return UnilateralStepper(*args, op=op, method=method, rtol=rtol, max_iter=max_iter), out
    road_force[0], pressure[0] = ctx["force"], p0[window]
    grid = np.stack([w_g, np.zeros(m), np.zeros(m), p0])
    args = (state, grid, np.stack([chi, ctx["act"]]), fx, law, out, t)
    stepper = ContactStepper(*args, op=op, gaps=ctx["gaps"], window=window, max_iter=limit)
    return stepper, out


def _advance(stepper: Any, n_steps: int, progress: bool | None, min_span: int) -> None:
    """Run the stepper over all steps in stretches (a progress-bar chunk, or at least ``min_span``)."""
    bar = _progress(n_steps, progress)
    span = max(max(1, n_steps // 100), min_span)
    step = 1
    while step <= n_steps:
        nxt = stepper.run(step, min(n_steps, (step // span + 1) * span))
        if bar is not None:
            bar.update(nxt - step)
        step = nxt
    if bar is not None:
        bar.close()


def _progress(total: int, enabled: bool | None) -> Any:
    return progress_bar(total, enabled, unit="step", desc="ringtire dynamic", auto_from=PROGRESS_MIN_STEPS)


def _hub_forces(rec: Any, fnd: Any, omega: float, h: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Stiffness and damping parts of the hub force (docs/model.md §7): harmonic 1 of the linear foundation,
    less what the compensation removed. The foundation's dampers act on material rates, D = d/dt + inΩ."""
    first, comp = rec.first, rec.comp
    hub_k = _hub_n1(first[:, :3], fnd.k_r, fnd.k_theta, h)
    hub_c = _hub_n1(first[:, 3:6] + 1j * omega * first[:, :3], fnd.c_r, fnd.c_theta, h)
    hub_k += rec.grid_weight * np.stack([-comp[:, 0, 0], comp[:, 0, 1]], axis=1)
    hub_c += rec.grid_weight * np.stack([-comp[:, 1, 0], comp[:, 1, 1]], axis=1)
    return hub_k, hub_c
