"""The rotating ring in time and in steady rolling (Ch. 5): Hamiltonian, steady states, low-speed limits."""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.contact import solve_contact
from ringtire.excitations import Constant, Forcing, HalfSine, Step
from ringtire.model.rotating import Rotation
from ringtire.params import Tread
from ringtire.solvers.dynamic import solve_dynamic

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8, density=1100.0)
TREAD = Tread(thickness=0.01, modulus=1.0e7)
LOAD = rt.GaussianLoad(radial=-1000.0, sigma=0.03)

#: The trapezoidal rule conserves ½vᴴMv + ½xᴴK(Ω)x exactly when G is skew-Hermitian: round-off only.
HAMILTONIAN_RTOL = 1e-9


def test_hamiltonian_of_the_undamped_rotating_ring_is_conserved():
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, k_theta=2e4))
    res = solve_dynamic(
        tire,
        Forcing(LOAD, HalfSine(duration=2e-3)),
        t_end=0.03,
        dt=2e-5,
        harmonics=16,
        rotation=Rotation(speed=-60.0, hoop_tension="consistent"),
    )
    e = res.energy
    assert np.abs(e["kinetic"] + e["strain"] - e["work"]).max() <= HAMILTONIAN_RTOL * e["work"].max()
    after = res.t > 2.2e-3
    h = e["kinetic"][after] + e["strain"][after]
    assert np.ptp(h) <= HAMILTONIAN_RTOL * h.max()


@pytest.mark.parametrize("kind", ["linear", "collapsible"])
def test_steady_rolling_state_is_at_rest_in_the_space_fixed_frame(kind):
    """Started from the steady rolling solution under a constant load, the damped rotating ring stays put
    (this checks the steady compensation, including the convective damping C_Er Ω w' on the arc)."""
    fnd = rt.Foundation(k_r=1e5, kind=kind, c_r=30.0, c_theta=5.0, k_theta=1e4)
    tire = rt.Tire(ring=RING, foundation=fnd)
    rot = Rotation(speed=-50.0)
    steady = rt.solve_static(tire, LOAD, harmonics=24, rotation=rot)
    res = solve_dynamic(
        tire, Forcing(LOAD, Constant()), t_end=0.01, dt=1e-4, harmonics=24, initial="static", rotation=rot
    )
    u0 = steady.displacement([0.0])[0, 0]
    assert res.u_r_bottom[0] == pytest.approx(u0, rel=1e-12)
    assert np.ptp(res.u_r_bottom) <= 1e-8 * abs(u0)
    np.testing.assert_allclose(res.hub_force[-1], steady.hub_force, rtol=1e-7, atol=1e-6)


def test_slow_ramp_at_speed_reaches_steady_rolling():
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible", c_r=200.0, c_theta=20.0))
    rot = Rotation(speed=-40.0)
    res = solve_dynamic(tire, Forcing(LOAD, Step(rise=0.2)), t_end=0.4, dt=2e-4, harmonics=24, rotation=rot)
    steady = rt.solve_static(tire, LOAD, harmonics=24, rotation=rot)
    assert res.u_r_bottom[-1] == pytest.approx(steady.displacement([0.0])[0, 0], rel=2e-3)
    # Damping on material rates makes the steady shape lean (u_r(θ) != u_r(−θ)); with a fixed load the hub
    # force still equals its resultant (the dampers' convective forces included).
    th = np.linspace(0.1, 1.5, 8)
    assert np.abs(steady.displacement(th)[:, 0] - steady.displacement(-th)[:, 0]).max() > 1e-3 * abs(
        steady.displacement([0.0])[0, 0]
    )
    assert steady.equilibrium_error < 1e-10
    np.testing.assert_allclose(res.hub_force[-1], steady.hub_force, rtol=2e-3, atol=1e-2 * abs(steady.hub_force[1]))


def test_steady_rolling_contact_at_vanishing_speed_is_the_static_contact():
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible", c_r=50.0), tread=TREAD)
    static = solve_contact(tire, deflection=0.02)
    slow = solve_contact(tire, deflection=0.02, rotation=Rotation(speed=-1e-6))
    assert slow.force[1] == pytest.approx(static.force[1], rel=1e-9)
    np.testing.assert_allclose(slow.pressure_force, static.pressure_force, atol=1e-6 * static.pressure_force.max())


def test_damped_rolling_shifts_the_patch_forward_and_resists():
    """Rolling towards +x (Ω < 0) with foundation damping: F_x opposes the motion and the collapsed arc leans."""
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible", c_r=50.0), tread=TREAD)
    res = solve_contact(tire, deflection=0.02, rotation=Rotation(speed=-30.0 / tire.outer_radius))
    assert res.force[0] < 0  # the road pushes back against the direction of travel
    assert res.hub_force == pytest.approx(res.force, rel=1e-9, abs=1e-9)
    ((a, b),) = res.collapsed_arcs
    assert abs(a + b) > np.radians(0.5)  # asymmetric arc


# ------------------------------------------------------------------------------- dynamic rolling contact
from ringtire.contact import cleat_pass  # noqa: E402
from ringtire.roads import Cleat  # noqa: E402
from ringtire.solvers.dynamic import RoadContact  # noqa: E402

#: Quasi-static limit: at 0.5 m/s over a 40 mm round cleat (smooth), with foundation damping, the dynamic
#: road force follows the quasi-static pass up to the ring's small inertial overshoot (about 1 %).
LOW_SPEED_RTOL = 0.02


def rolling(kind: str, c_r: float, cleat, speed: float, t_end: float, dt: float, n: int = 48):
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind=kind, c_r=c_r), tread=TREAD)
    rot = Rotation(speed=-speed / (tire.outer_radius - 0.02))
    res = solve_dynamic(
        tire,
        Forcing((), Constant(value=0.0)),
        t_end=t_end,
        dt=dt,
        harmonics=n,
        initial="static",
        rotation=rot,
        contact=RoadContact(road=cleat, deflection=0.02, travel_speed=speed, start=0.1),
    )
    return tire, res


@pytest.mark.parametrize("kind", ["linear", "collapsible"])
def test_slow_rolling_over_a_cleat_is_the_quasi_static_pass(kind):
    cleat = Cleat(shape="round", height=0.01, width=0.04)
    tire, res = rolling(kind, 300.0, cleat, speed=0.5, t_end=0.2 / 0.5, dt=2e-4)
    x = 0.1 - 0.5 * res.t
    sample = slice(None, None, 50)
    quasi = cleat_pass(tire, cleat, x[sample], deflection=0.02, harmonics=48)
    fz = np.array([q.force[1] for q in quasi])
    assert np.abs(res.road_force[sample, 1] - fz).max() <= LOW_SPEED_RTOL * fz.max()
    assert fz.max() > 1.2 * fz[0]  # the cleat is really felt


def test_rolling_on_a_flat_road_stays_steady():
    from ringtire.roads import Flat

    tire, res = rolling("collapsible", 36.0, Flat(), speed=15.0, t_end=0.02, dt=1e-4)
    steady = solve_contact(
        tire, deflection=0.02, harmonics=48, rotation=Rotation(speed=-15.0 / (tire.outer_radius - 0.02))
    )
    assert np.ptp(res.road_force[:, 1]) <= 1e-7 * steady.force[1]
    np.testing.assert_allclose(res.road_force[-1], steady.force, rtol=1e-7, atol=1e-6)
    np.testing.assert_allclose(res.hub_force[-1], steady.force, rtol=1e-6, atol=1e-4)


def test_rolling_contact_needs_a_steady_start_and_a_tread():
    from ringtire.roads import Flat

    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5), tread=TREAD)
    with pytest.raises(rt.ParameterError, match="initial = 'rest' with road contact"):
        solve_dynamic(
            tire,
            Forcing((), Constant(value=0.0)),
            t_end=0.01,
            dt=1e-4,
            harmonics=16,
            contact=RoadContact(road=Flat(), deflection=0.02),
        )
    with pytest.raises(rt.ParameterError, match="Tire.tread = None"):
        solve_dynamic(
            rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5)),
            Forcing((), Constant(value=0.0)),
            t_end=0.01,
            dt=1e-4,
            harmonics=16,
            initial="static",
            contact=RoadContact(road=Flat(), deflection=0.02),
        )


def test_threshold_springs_of_a_damped_rolling_ring_are_settled():
    """Regressions: the arc-edge springs of a damped rolling ring flip at every set update (their damper
    force C_Er Ω w' jumps); the safeguard holds them at d = 0. Steady: LCP equals the P-controller. Rolling:
    a step that used to cycle (dt = 2e-4 s) agrees with the run at dt = 1e-4 s."""
    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible", c_r=36.0), tread=TREAD)
    rot = Rotation(speed=-30 / 0.30)
    lcp = solve_contact(tire, deflection=0.02, harmonics=24, rotation=rot)
    fb = solve_contact(tire, deflection=0.02, harmonics=24, rotation=rot, method="feedback", rtol=1e-12)
    assert -1.0 in lcp.residual_history  # the safeguard did act
    np.testing.assert_allclose(lcp.force, fb.force, rtol=1e-8)
    kw = dict(
        t_end=0.036,
        harmonics=64,
        initial="static",
        rotation=Rotation(speed=-(30 / 3.6) / 0.30),
        contact=RoadContact(
            road=Cleat(shape="rectangular", height=0.01, width=0.02), deflection=0.02, travel_speed=30 / 3.6, start=0.15
        ),
    )
    coarse = solve_dynamic(tire, Forcing((), Constant(value=0.0)), dt=2e-4, **kw)
    fine = solve_dynamic(tire, Forcing((), Constant(value=0.0)), dt=1e-4, **kw)
    # Newmark's error at the impact: a few per mille of the peak between the two steps.
    assert coarse.hub_force[:, 1].max() == pytest.approx(fine.hub_force[:, 1].max(), rel=5e-3)


def test_rolling_over_random_and_sampled_roads():
    """Dynamic rolling takes any road: an ISO 8608 class-C road and a sampled profile (a smooth bump)."""
    from ringtire.roads import ISO8608Road, Profile

    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, kind="collapsible", c_r=36.0), tread=TREAD)
    speed = 10.0
    rot = Rotation(speed=-speed / (tire.outer_radius - 0.02))
    x = np.linspace(-0.5, 0.5, 201)
    bump = Profile(x=x, z=0.004 * np.exp(-((x / 0.03) ** 2)))
    iso = ISO8608Road(road_class="C", length=20.0, seed=7, dx=0.005, n_max=20.0)
    for road in (iso, bump):
        res = solve_dynamic(
            tire,
            Forcing((), Constant(value=0.0)),
            t_end=0.03,
            dt=2e-4,
            harmonics=32,
            initial="static",
            rotation=rot,
            contact=RoadContact(road=road, deflection=0.02, travel_speed=speed, start=0.15),
        )
        assert np.all(np.isfinite(res.hub_force)) and np.ptp(res.road_force[:, 1]) > 1.0  # the road is felt
        assert np.all(res.contact_pressure >= 0)


# ------------------------------------------------------------------------------- time-step rules
def test_the_time_step_follows_the_road_s_shortest_feature():
    """ringtire.rolling asks the road for its shortest feature; a road that does not say has none."""
    from ringtire.rolling import DEFAULT_STEP_CAP, MIN_STEPS_ACROSS_FEATURE, default_time_step, shortest_feature

    class Bare:  # the Road protocol only: no Features
        max_height = min_height = 0.0

    tire = rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5), tread=TREAD)
    cleat = Cleat(shape="rectangular", height=0.01, width=0.02)
    assert shortest_feature(cleat) == (0.02, "width") and shortest_feature(None) is None
    assert shortest_feature(Bare()) is None
    speed = 20.0
    assert default_time_step(tire, cleat, speed, 512) == pytest.approx(0.02 / (MIN_STEPS_ACROSS_FEATURE * speed))
    assert default_time_step(tire, Bare(), 0.1, 512) == DEFAULT_STEP_CAP


def test_the_speed_check_and_the_campbell_sweep_refuse_a_ring_without_density():
    from dataclasses import replace

    from ringtire.rolling import campbell_sweep, check_speed

    tire = rt.Tire(ring=replace(RING, density=None), foundation=rt.Foundation(k_r=1e5))
    for run in (lambda: check_speed(tire, 10.0, radius=0.3), lambda: campbell_sweep(tire, [0.0, 10.0], radius=0.3)):
        with pytest.raises(rt.ParameterError, match="a rotating ring needs its mass density"):
            run()
