"""Steppers of the Newmark integrator: the linear ring, the unilateral foundation and rolling contact.

Each stepper owns the run's state and advances it over a stretch of steps with :meth:`run`, which returns
the next step to do. Each runs the compiled steps of :mod:`ringtire.engine.steps` (the linear one a step at a
time where it keeps the energy bookkeeping); the unilateral and the contact steppers settle
the rare step a kernel hands back (a set that cycles, an iteration that fails) with the Python safeguard of
:mod:`ringtire.engine.foundation` and :mod:`ringtire.engine.contact`, through the same compiled pieces, or
raise its error with the time and the residual history.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..engine import kernels, steps
from ..engine.contact import ContactProblem, lcp
from ..engine.foundation import solve_foundation
from ..exceptions import ConvergenceError
from .newmark import NewmarkSystem, Recording

__all__ = ["LinearStepper", "UnilateralStepper", "ContactStepper", "Energies"]


class Energies:
    """Energy bookkeeping of a linear run: kinetic, strain (rotating: the Hamiltonian's ½ Uᴴ K(Ω) U), work, dissipated."""

    def __init__(self, n_steps: int, n_max: int, system: NewmarkSystem, dt: float) -> None:
        self.values = {k: np.zeros(n_steps + 1) for k in ("kinetic", "strain", "work", "dissipated")}
        self.weight = np.full(n_max + 1, np.pi)
        self.weight[0] = 2 * np.pi  # ∫ Re(A e^{inθ}) Re(B e^{inθ}) dθ = weight_n Re(A* B)
        self.system, self.dt = system, dt

    def _form(self, a: NDArray[np.complex128], mat: Any, b: NDArray[np.complex128]) -> float:
        mb = b @ mat.T if mat.ndim == 2 else np.einsum("nij,nj->ni", mat, b)
        return float(np.sum(self.weight * np.sum(a.conj() * mb, axis=1).real))

    def account(self, step: int, s0: NDArray[np.complex128], s1: NDArray[np.complex128], q_a: Any, q_b: Any) -> None:
        sys, e = self.system, self.values
        x1, v1 = s1[:, :3], s1[:, 3:6]
        e["kinetic"][step] = 0.5 * self._form(v1, sys.mass, v1)
        e["strain"][step] = 0.5 * self._form(x1, sys.stiff, x1)
        if step:
            v_mid = 0.5 * (s0[:, 3:6] + v1)
            work = float(np.sum(self.weight * np.sum((0.5 * (q_a + q_b)).conj() * (x1 - s0[:, :3]), axis=1).real))
            e["work"][step] = e["work"][step - 1] + work
            e["dissipated"][step] = e["dissipated"][step - 1] + self.dt * self._form(v_mid, sys.damp, v_mid)


class LinearStepper:
    """The linear foundation: s1 = step · s0 + gain · Q1 per harmonic, compiled (:func:`ringtire.engine.steps.linear_steps`,
    its record of each step that of the other steppers); with the energy bookkeeping, a step at a time."""

    def __init__(self, system: NewmarkSystem, state: NDArray[np.complex128], rec: Recording, energies: Any) -> None:
        self.system, self.rec, self.energies, self.dt = system, rec, energies, system.dt
        self.state = np.array(state, dtype=np.complex128, order="C")
        self.q_flat = system.q_terms.reshape(system.q_terms.shape[0], -1)
        rec.record(0, self.state)
        if energies is not None:
            energies.account(0, self.state, self.state, None, None)
        self.fx, self.out = _linear_arrays(system, rec)

    def run(self, start: int, stop: int) -> int:
        if self.energies is None:
            return int(steps.linear_steps(start, stop, self.state, self.dt, self.fx, self.out)[0])
        q_t, shape = self.system.q_t, self.state.shape
        for step in range(start, stop + 1):
            s0 = self.state.copy()
            steps.linear_steps(step, step, self.state, self.dt, self.fx, self.out)
            q_a = (q_t[step - 1] @ self.q_flat).reshape(shape[0], 3)
            q_b = (q_t[step] @ self.q_flat).reshape(shape[0], 3)
            self.energies.account(step, s0, self.state, q_a, q_b)
        return stop + 1


def _linear_arrays(system: NewmarkSystem, rec: Recording) -> tuple[Any, Any]:
    """The fixed arrays and the output buffers of :func:`ringtire.engine.steps.linear_steps`: the Newmark map, the
    load terms and the output basis as C-ordered copies (one type to compile for), the grid's arrays empty."""

    def own(a: Any, dtype: Any) -> NDArray[Any]:
        return np.array(a, dtype=dtype, order="C")

    empty_c, empty_r = np.zeros(1, dtype=np.complex128), np.zeros(1)
    fx = steps.Fixed(
        step_matrix=own(system.step, np.complex128), load=own(system.load_gain, np.complex128), q_t=own(system.q_t, float),
        comp_gain=np.zeros((1, 1), dtype=np.complex128), syn_scale=empty_r, dec_scale=empty_r.copy(), transfer=empty_c,
        slope_spectrum=empty_c.copy(), slope_kernel=empty_r.copy(), kernel=empty_r.copy(), trig=np.zeros((2, 1)),
        basis_out=own(rec.basis, np.complex128),
    )  # fmt: skip
    out = steps.Outputs(
        rec.displacements, rec.first, rec.comp, rec.iterations, np.zeros((1, 1), dtype=bool), rec.snap_index,
        rec.snap_coeffs, np.zeros((1, 2)), np.zeros((1, 1)),
    )  # fmt: skip
    return fx, out


class _CompiledStepper:
    """The state buffers of a compiled stepper and the loop that hands failed steps to :meth:`python_step`."""

    def __init__(self, state, grid, sets, fx, law, out, t: NDArray[np.float64]) -> None:
        self.state = np.ascontiguousarray(state, dtype=np.complex128)
        self.grid = np.ascontiguousarray(grid, dtype=float)
        self.sets = np.ascontiguousarray(sets, dtype=bool)
        self.fx, self.law, self.out, self.t = fx, law, out, t

    def run(self, start: int, stop: int) -> int:
        nxt, status = self.kernel(start, stop)
        if status == steps.DONE:
            return nxt
        try:
            self.python_step(nxt)
        except ConvergenceError as exc:
            raise type(exc)(f"step {nxt} at t = {self.t[nxt]:.6g} s: {exc.message}", exc.history) from None
        return nxt + 1


class UnilateralStepper(_CompiledStepper):
    """The unilateral foundation without contact (:func:`ringtire.engine.steps.unilateral_steps`)."""

    def __init__(self, *args: Any, op: Any, method: str, rtol: float, max_iter: int | None) -> None:
        super().__init__(*args)
        self.op, self.method, self.rtol, self.max_iter = op, method, rtol, max_iter

    def kernel(self, start: int, stop: int) -> tuple[int, int]:
        return steps.unilateral_steps(start, stop, self.state, self.grid, self.sets, self.fx, self.law, self.out)

    def python_step(self, step: int) -> None:
        """One step by the Python set solver (with the threshold safeguard), then the compiled set checks."""
        fx, law = self.fx, self.law
        s1, w_lin, beta, guess = steps.step_inputs(step, self.state, self.grid, fx, law)
        try:
            _, f, chi, hist = solve_foundation(
                self.op, w_lin, beta, method=self.method, chi0=self.sets[0], f0=guess, rtol=self.rtol,
                max_iter=self.max_iter,
            )  # fmt: skip
        except ConvergenceError as exc:
            f, chi, hist = self._settle_cycle(w_lin, beta, guess, exc)
        ok, s1, w1, f, chi, its, worst = steps.settle(s1, w_lin, beta, f, chi, len(hist), fx, law)
        if not ok:
            raise ConvergenceError(
                f"the collapsed set does not settle (|w + u0| up to {worst:.1e} × max|w| off its set)", hist
            )
        steps.commit_unilateral(step, s1, w_lin, w1, f, chi, its, self.state, self.grid, self.sets, fx, law, self.out)

    def _settle_cycle(self, w_lin, beta, guess, exc: ConvergenceError) -> tuple[Any, Any, list[float]]:
        """A cycle the threshold safeguard could not settle, by :func:`ringtire.engine.steps.settle_threshold`
        (the three states); any other failure is raised as it was."""
        history = np.zeros(self.law.limit + 1)
        status, _, chi_a, chi_b, n = steps.solve_set(
            w_lin, beta, self.sets[0], guess, self.fx, self.law, history, w_lin, False
        )
        if status != kernels.CYCLE:
            raise exc
        hist = history[:n].tolist()
        _, f, chi = steps.settle_threshold(self.op, w_lin, beta, chi_a, chi_b, hist)
        return f, chi, hist


class ContactStepper(_CompiledStepper):
    """Rolling contact (:func:`ringtire.engine.steps.contact_steps`); the road's gaps for a stretch at once."""

    def __init__(self, *args: Any, op: Any, gaps: Any, window: NDArray[np.intp], max_iter: int) -> None:
        super().__init__(*args)
        self.op, self.gaps, self.window, self.max_iter = op, gaps, window, max_iter
        self.compiled = op.contraction < 1  # the sweeps contract by ‖Ĥ‖; else every step is solved exactly

    def kernel(self, start: int, stop: int) -> tuple[int, int]:
        if not self.compiled:
            return start, steps.NEEDS_PYTHON
        gaps = self.gaps(self.t[start : stop + 1])
        return steps.contact_steps(
            start, stop, self.state, self.grid, self.sets, gaps, self.window, self.fx, self.law, self.out
        )

    def python_step(self, step: int) -> None:
        """One step by the exact set solver of the static contact (:func:`ringtire.engine.contact.lcp`)."""
        fx, law, window = self.fx, self.law, self.window
        s1, w_lin, beta, _ = steps.step_inputs(step, self.state, self.grid, fx, law)
        m = w_lin.size
        g0 = np.full(m, np.inf)
        g0[window] = self.gaps(self.t[step : step + 1])[0]
        pb = ContactProblem(
            op=self.op, k_t=law.k_t, w_lin=w_lin, g0=g0, beta=beta if law.unilateral else 0.0,
            unilateral=law.unilateral,
        )  # fmt: skip
        in_window = np.zeros(m, dtype=bool)
        in_window[window] = True
        chi = self.sets[0] if law.unilateral else np.zeros(m, dtype=bool)
        f, p, chi, act, hist = lcp(pb, window, chi, self.sets[1] & in_window, self.max_iter)
        if act[window[0]] or act[window[-1]]:
            raise ConvergenceError(
                "road contact reached the edge of the contact window (a road feature too high for the window)", hist
            )
        steps.commit_contact(
            step, s1, f, p, chi, act, len(hist), self.state, self.grid, self.sets, window, fx, law, self.out
        )
