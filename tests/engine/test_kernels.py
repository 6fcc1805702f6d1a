"""The engine's compiled routines: the interpreted run of the same source, the safeguard hand-over, errors.

Every inner routine is written once (numba, :mod:`ringtire.engine.kernels`, :mod:`ringtire.engine.steps`);
with ``NUMBA_DISABLE_JIT=1`` the same source runs as plain numpy, which is the reference here.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ringtire as rt
import ringtire.engine.foundation as foundation
import ringtire.solvers.dynamic as dyn
import ringtire.solvers.steppers as steppers
from ringtire.contact import solve_contact
from ringtire.engine import steps
from ringtire.model.rotating import Rotation
from ringtire.roads import Cleat, Flat, Profile
from ringtire.roads import Sine as SineRoad
from ringtire.solvers.dynamic import solve_dynamic

from . import cases
from .cases import CLEAT, PULSE, roll, tire

#: Interpreted and compiled runs do the same operations on the same data with the same FFT library; what
#: differs is the compiler's floating-point contraction and summation order (1e-16 relative per operation),
#: grown over a few hundred steps of a stable scheme.
SAME_RUN_RTOL = 1e-12


@pytest.fixture(scope="module")
def interpreted(tmp_path_factory) -> dict[str, np.ndarray]:
    out = tmp_path_factory.mktemp("interpreted") / "cases.npz"
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    script = Path(cases.__file__)
    subprocess.run([sys.executable, str(script), str(out)], check=True, env=env, timeout=600)
    with np.load(out) as data:
        return dict(data)


@pytest.mark.slow
def test_interpreted_and_compiled_runs_of_the_same_source_agree(interpreted):
    compiled = cases.run_all()
    assert compiled.keys() == interpreted.keys()
    for name, x in compiled.items():
        y = interpreted[name]
        assert x.shape == y.shape, name
        if x.dtype == bool or x.dtype.kind == "i":
            assert np.array_equal(x, y), name  # the discrete decisions: sets, iteration counts
        else:
            assert np.abs(x - y).max() <= SAME_RUN_RTOL * max(np.abs(x).max(), 1e-300), name


def test_steps_the_kernel_hands_over_are_settled_by_the_safeguard(monkeypatch):
    """c_r = 200: damped arc edges cycle in a few steps; those steps, and only those, run the Python safeguard."""
    cycles, python_steps = [], []
    settle, step_solver = foundation.settle_cycle, steppers.solve_foundation
    monkeypatch.setattr(foundation, "settle_cycle", lambda *a, **k: cycles.append(1) or settle(*a, **k))
    monkeypatch.setattr(steppers, "solve_foundation", lambda *a, **k: python_steps.append(1) or step_solver(*a, **k))
    for method in ("active-set", "compensation"):
        cycles.clear()
        python_steps.clear()
        res = solve_dynamic(
            tire(kind="collapsible", c_r=200.0), PULSE, t_end=0.05, dt=2e-4, harmonics=30, method=method
        )
        assert len(cycles) >= 1  # the case does exercise the safeguard
        assert len(python_steps) == len(cycles)
        assert np.isfinite(res.hub_force).all() and res.collapsed.any()


def test_kernel_runs_without_the_python_solver(monkeypatch):
    """The dispatch really goes to the kernel: with the Python step solver broken, the run still works."""

    def broken(*args, **kwargs):
        raise AssertionError("the Python step solver ran")

    monkeypatch.setattr(steppers, "solve_foundation", broken)
    res = solve_dynamic(tire(kind="collapsible", c_r=5.0), PULSE, t_end=0.02, dt=1e-4, harmonics=20)
    assert res.collapsed.any()


@pytest.mark.parametrize("method", ["active-set", "compensation"])
def test_heavy_damping_at_the_threshold_is_settled_point_by_point(method):
    """c_r = 2000 with 1 mm pre-tension: neighbouring points at the threshold cannot all be held at d = 0 (their
    forces would leave their bounds); the safeguard settles them one at a time and the run completes (its error
    path, when no settling is allowed, is tested in tests/solvers/test_robustness.py)."""
    t = tire(kind="collapsible", c_r=2000.0, pre_deformation=1e-3)
    res = solve_dynamic(t, PULSE, t_end=0.05, dt=2e-4, harmonics=30, method=method)
    assert np.isfinite(res.hub_force).all() and res.collapsed.any()


def test_non_converging_step_reports_its_history():
    for method in ("compensation", "active-set"):
        with pytest.raises(rt.ConvergenceError, match=r"step \d+ at t = .* s") as info:
            solve_dynamic(tire(kind="collapsible"), PULSE, t_end=0.01, dt=1e-4, harmonics=30, method=method, max_iter=1)
        assert info.value.history


def test_rolling_hands_cycling_steps_to_the_safeguard(monkeypatch):
    """At 25 m/s and dt = 2e-4 s the damped arc edges cycle in a step of the impact: the kernel hands that
    step to the exact set solver and its threshold safeguard, and takes the run back."""
    import ringtire.engine.contact as ec

    held, python_steps = [], []
    threshold_sets, lcp = ec.threshold_sets, steppers.lcp
    monkeypatch.setattr(ec, "threshold_sets", lambda *a, **k: held.append(1) or threshold_sets(*a, **k))
    monkeypatch.setattr(steppers, "lcp", lambda *a, **k: python_steps.append(1) or lcp(*a, **k))
    res = roll(tire(tread=True, kind="collapsible", c_r=36.0), 25.0, dt=2e-4, t_end=0.036, harmonics=48)
    assert len(held) >= 1 and len(python_steps) >= len(held)
    assert res.road_force[:, 1].max() > 1.2 * res.road_force[0, 1]  # the cleat was hit
    assert np.isfinite(res.contact_pressure).all()


def test_contact_pressure_history_starts_from_the_steady_contact():
    """Row 0 of the pressure history is the steady state at t = 0."""
    t = tire(tread=True, kind="collapsible", c_r=36.0)
    speed = 60 / 3.6
    res = roll(t, speed, t_end=0.02)
    steady = solve_contact(t, deflection=0.02, harmonics=32, rotation=Rotation(speed=-speed / (t.outer_radius - 0.02)))
    p0 = np.interp(res.contact_theta, steady.theta, steady.pressure_force)
    np.testing.assert_allclose(res.contact_pressure[0], p0, atol=1e-9 * p0.max())


@pytest.mark.parametrize("road", ["cleat", "step", "profile", "sine", "flat"])
def test_road_gaps_of_a_moving_road_equal_the_per_step_rays(road):
    """road_gaps (all shifts at once) against road_distance of each shifted road."""
    from ringtire.roads.geometry import road_distance, road_gaps

    x = np.linspace(-0.5, 0.5, 201)
    roads = {
        "cleat": CLEAT,
        "step": Cleat(shape="step-up", height=0.01),
        "profile": Profile(x=x, z=0.004 * np.exp(-((x / 0.03) ** 2))),
        "sine": SineRoad(amplitude=0.002, wavelength=0.2),
        "flat": Flat(),
    }
    theta = np.linspace(-0.6, 0.6, 97)
    shifts = np.linspace(0.3, -0.3, 151)
    gaps = road_gaps(roads[road], theta, 0.31, shifts)
    each = np.array([road_distance(roads[road].shifted(float(s)), theta, 0.31) for s in shifts])
    assert np.array_equal(np.isfinite(gaps), np.isfinite(each))
    assert np.abs(gaps - each)[np.isfinite(each)].max() <= 1e-15


def test_progress_counts_every_step_once(monkeypatch):
    """The bar advances per kernel call and per handed-over step: n_steps in all (c_r = 200 hands some over)."""

    class Bar:
        n = 0

        def update(self, k):
            assert k >= 0
            Bar.n += k

        def close(self):
            pass

    monkeypatch.setattr(dyn, "_progress", lambda total, enabled: Bar())
    monkeypatch.setattr(dyn, "KERNEL_MIN_SPAN", 7)  # several kernel calls in a short run
    for kind in ("collapsible", "linear"):
        Bar.n = 0
        res = solve_dynamic(tire(kind=kind, c_r=200.0), PULSE, t_end=0.05, dt=2e-4, harmonics=30, progress=True)
        assert Bar.n == res.t.size - 1


#: The first product from the kept H f of the steps before and direct sums, against the transforms of the masked
#: guess: the same linear map summed in another order (m terms of round-off 1e-16 relative each).
FIRST_PRODUCT_RTOL = 1e-12


@pytest.mark.parametrize("removed", [0, 3, steps.FIRST_PRODUCT_POINTS + 1])
def test_first_product_is_the_product_of_the_masked_guess(removed):
    """H (χ guess) from 2 H f_n − H f_{n−1} less the points the set χ removes; past FIRST_PRODUCT_POINTS removed
    points it declines (the step then transforms)."""
    m, rng = 64, np.random.default_rng(7)
    transfer = np.zeros(m // 2 + 1, dtype=complex)
    transfer[:9] = rng.standard_normal(9)
    kernel = np.fft.irfft(transfer, m)
    old = np.zeros(m, dtype=bool)
    old[10:40] = True
    f_n, f_before = np.where(old, rng.standard_normal(m), 0.0), np.where(old, rng.standard_normal(m), 0.0)
    grid = np.zeros((6, m))
    grid[4], grid[5] = np.fft.irfft(np.fft.rfft(f_n) * transfer, m), np.fft.irfft(np.fft.rfft(f_before) * transfer, m)
    guess = 2 * f_n - f_before
    chi = old.copy()
    chi[10 : 10 + removed] = False
    chi[50:52] = True  # points that join the set carry no guess
    hf, ok = steps.first_product(grid, chi, guess, kernel)
    assert ok == (removed <= steps.FIRST_PRODUCT_POINTS)
    if ok:
        exact = np.fft.irfft(np.fft.rfft(np.where(chi, guess, 0.0)) * transfer, m)
        assert np.abs(hf - exact).max() <= FIRST_PRODUCT_RTOL * np.abs(exact).max()
