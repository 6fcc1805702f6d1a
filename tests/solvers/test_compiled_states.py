"""The compiled pass of static states (ringtire.solvers.static.compiled_states, ringtire.engine.statics.solve_designs)
against the Python path of the same steps that a design needing the fallbacks takes: the linear response, the set
solve by solve_foundation and the solved state give every design the same state to the bit, and a design whose
active set needs the fallbacks (here its iteration limit) is handed back (None), its error the Python path's."""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.engine import statics
from ringtire.engine.operator import foundation_operator
from ringtire.exceptions import ConvergenceError
from ringtire.loads import fourier_sum
from ringtire.model import harmonics as fourier
from ringtire.model.ring import UR, compliance_stack
from ringtire.solvers import static
from ringtire.solvers.results import edge_lever

N = 24
M = static.harmonics_grid_size(N, None)
LOADS = (rt.GaussianLoad(radial=-1000.0, sigma=0.02), rt.GaussianLoad(radial=-600.0, tangential=120.0, sigma=0.05))


def _tires() -> list[rt.Tire]:
    ring = rt.Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7.7e8)
    tires = []
    for i, kind in enumerate(("linear", "collapsible", "tensionless", "bilinear") * 2):
        k_r = 1e5 * (1 + 0.3 * i)
        fnd = rt.Foundation(k_r=k_r, k_theta=(0.0, 2e4)[i % 2], kind=kind, pre_deformation=(0.0, -1e-4, 2e-4)[i % 3],
                            k_r_compression=0.1 * k_r if kind == "bilinear" else None)  # fmt: skip
        tires.append(rt.Tire(ring=ring, foundation=fnd))
    return tires


def _python_path(tire, c, q, max_iter=None):
    """static_state's steps in Python: linear_state, foundation_force (solve_foundation's active set), solved_state."""
    fnd = tire.foundation
    side = float(fnd.law.side) if fnd.unilateral else 0.0
    syn = fourier.spectral_scales(N, M)[0]
    x, w_lin, reduced, size = statics.linear_state(c, q, syn, M, side, fnd.pre_deformation)
    static.check_loads(tire, q, size)
    f, history = None, []
    if fnd.unilateral:
        op = foundation_operator(fnd, c[:, UR, UR], M)
        f, reduced, history = static.foundation_force(
            tire, op, w_lin, reduced, method="active-set", rtol=1e-10, max_iter=max_iter
        )
    return static.solved_state(tire, c, x, f, q, reduced, history)


def _stack(tires):
    q = np.stack([fourier_sum(LOADS[: 1 + i % 2], N, edge_lever(t)) for i, t in enumerate(tires)])
    q.flags.writeable = False
    c = statics.read_only(compliance_stack(tires, N))
    return c, q


def test_the_compiled_pass_is_the_python_path_bit_for_bit():
    tires = _tires()
    c, q = _stack(tires)
    states = static.compiled_states(tires, c, q, np.arange(len(tires), dtype=np.int64), M, 1e-10, None)
    assert all(state is not None for state in states)
    for d, (tire, state) in enumerate(zip(tires, states, strict=True)):
        ref = _python_path(tire, c[d], q[d])
        assert state.history == ref.history and (tire.foundation.unilateral or state.history == [])
        for got, want in zip(state[:2] + state[3:], ref[:2] + ref[3:], strict=True):  # all but the history
            assert np.array_equal(got, want), tire.foundation.kind
    assert any(state.reduced.any() for state in states)  # the unilateral laws did reduce springs


def test_a_design_that_needs_the_fallbacks_is_handed_back_with_the_python_paths_error():
    tires = _tires()
    c, q = _stack(tires)
    states = static.compiled_states(tires, c, q, np.arange(len(tires), dtype=np.int64), M, 1e-10, 1)
    handed_back = [d for d, state in enumerate(states) if state is None]
    assert handed_back  # one active-set iteration does not settle a set that changes
    for d in handed_back:
        with pytest.raises(ConvergenceError):
            _python_path(tires[d], c[d], q[d], max_iter=1)
    for d, state in enumerate(states):
        if state is not None:  # a set that holds at once: the same state as the Python path's
            assert np.array_equal(state.grid, _python_path(tires[d], c[d], q[d], max_iter=1).grid)


def test_the_check_numbers_carry_the_loads_resultant_bit_for_bit():
    from ringtire.loads import resultant

    tires = _tires()
    c, q = _stack(tires)
    states = static.compiled_states(tires, c, q, np.arange(len(tires), dtype=np.int64), M, 1e-10, None)
    for d, state in enumerate(states):
        assert (state.numbers[statics.LOAD_X], state.numbers[statics.LOAD_Z]) == resultant(q[d])


#: The closed-form eigenvalue against numpy's of the same 2 × 2 matrix: rounding of sums of M terms of order 1.
EIGEN_RTOL = 1e-12


@pytest.mark.parametrize("retained", [0.0, 1e-10])
def test_the_support_check_refuses_the_sets_whose_translation_stiffness_is_below_its_bound(retained):
    """The support rule (``kernels.unsupported``, which the static pass and ``check_support`` both call) refuses a
    set exactly where the smaller eigenvalue of the springs' translation stiffness, computed here by numpy from its
    2 × 2 matrix, is below SUPPORT_TOL K_r π (sets clearly away from the bound), over arcs of every width; the
    static pass flags the same sets."""
    from ringtire.engine.foundation import SUPPORT_TOL, check_support
    from ringtire.engine.kernels import unsupported
    from ringtire.exceptions import EquilibriumError

    fnd = rt.Foundation(k_r=1e5, kind="collapsible")
    s, cos = fourier.grid_trig(M)
    outcomes = set()
    for active in range(M + 1):  # an arc of `active` springs that carry load, the others collapsed
        for start in (0, M // 3):
            reduced = np.ones(M, dtype=bool)
            reduced[(start + np.arange(active)) % M] = False
            weight = np.where(reduced, retained, 1.0)
            sc = weight @ (s * cos)
            matrix = np.array([[weight @ (s * s), -sc], [-sc, weight @ (cos * cos)]])
            lowest = fnd.k_r * 2 * np.pi / M * np.linalg.eigvalsh(matrix)[0]
            bound = SUPPORT_TOL * fnd.k_r * np.pi
            if abs(lowest - bound) <= EIGEN_RTOL * fnd.k_r * np.pi:
                continue  # on the bound itself: either verdict is right
            refused = lowest < bound
            assert unsupported(reduced, fnd.k_r, 0.0, retained, s, cos, SUPPORT_TOL) == refused, (active, start)
            try:
                check_support(fnd, reduced)
                raised = False
            except EquilibriumError:
                raised = True
            assert raised == refused, (active, start)
            outcomes.add(refused)
    assert outcomes == {True, False}  # both sides met


def test_the_budget_by_unknowns_is_active_set_budget_of_the_operator():
    from ringtire.engine.foundation import active_set_budget
    from ringtire.engine.operator import fourier_unknowns

    table = static._budgets(N + 1, M)
    transfer = np.zeros(M // 2 + 1, dtype=complex)
    for carried in ([0, 1, 2, 5], [1, 3], list(range(N + 1))):
        transfer[:] = 0.0
        transfer[carried] = 1.0 + 0.5j
        k = statics._unknowns(transfer, N + 1)
        assert k == fourier_unknowns(np.array(carried))
        assert table[k] == active_set_budget(k, M)
