"""Rolling resistance from steady rolling (ringtire.resistance) and the ring's hysteretic loss (docs/model.md §18)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ringtire.exceptions import ModelValidityWarning, ParameterError
from ringtire.excitations import Forcing, HalfSine
from ringtire.io.config import default_contact_case
from ringtire.loads import GaussianLoad, fourier_sum
from ringtire.model import harmonics as fourier
from ringtire.model.loss import material_stiffness
from ringtire.model.ring import UR, damping_matrix, mass_matrix, stiffness
from ringtire.model.rotating import Rotation
from ringtire.params import Foundation, Ring, Tire
from ringtire.resistance import LOAD_RTOL, dissipation, resistance_sweep, rolling_resistance
from ringtire.solvers.dynamic import solve_dynamic
from ringtire.solvers.modal import frequency_response
from ringtire.solvers.results import edge_lever
from ringtire.solvers.static import solve_static

#: The issue's tolerance on "the power of the rolling-resistance force equals the dissipation rate": the
#: identity is algebraic (round-off ~1e-14), so 1e-6 has a wide margin.
POWER_TOL = 1e-6
#: Closed forms of the thin ring at low speed: the neglected rotating terms are O(m0 Ω² n² / k_n) ~ 1e-7 here.
LOW_SPEED_TOL = 1e-5
SPEED = 60 / 3.6  # m/s


def demo_tire(kind: str = "collapsible", ring: dict | None = None, **foundation) -> Tire:
    """The built-in contact case's tire (the demo tire) with the roll's C_Er = 36 N s/m/rad and changes."""
    tire = default_contact_case().tire
    fnd = dataclasses.replace(tire.foundation, kind=kind, **{"c_r": 36.0, **foundation})
    return dataclasses.replace(tire, foundation=fnd, ring=dataclasses.replace(tire.ring, **(ring or {})))


SOURCES = {
    "foundation_radial": ({}, {}),
    "foundation_tangential": ({}, {"c_r": 0.0, "k_theta": 2e4, "c_theta": 20.0}),
    "ring_viscous": ({"damping_r": 2e3, "damping_theta": 1e3}, {"c_r": 0.0}),
    "ring_hysteretic": ({"loss_factor": 0.1}, {"c_r": 0.0}),
}


@pytest.mark.parametrize("source", SOURCES)
def test_road_power_equals_the_dissipation_rate(source):
    # Linear foundation: the contact pressure is the ring's only load, so its power on the material velocity
    # Ω ∂w/∂θ is the dissipation rate exactly (docs/model.md §18); each source dissipates alone.
    ring, fnd = SOURCES[source]
    rr = rolling_resistance(demo_tire("linear", ring, **fnd), speed=SPEED, deflection=0.02)
    parts = rr.parts.to_dict()
    assert parts[source] > 0
    assert all(v == 0 for k, v in parts.items() if k not in (source, "total"))
    assert rr.road_power == pytest.approx(rr.power, rel=POWER_TOL)
    assert rr.force * rr.speed == pytest.approx(rr.power, rel=1e-15)
    assert rr.coefficient == pytest.approx(rr.force / rr.contact.force[1], rel=1e-15)


def test_power_balance_on_a_collapsible_foundation():
    # Collapsed, the foundation's missing springs are a load on the ring too: the dissipation is the road's
    # power plus theirs, Ω Σ_χ K_r (w + u0) ∂w/∂θ Δθ, which is zero in the continuum (d d' over arcs ending
    # at d = 0) and a small grid remainder here.
    tire = demo_tire("collapsible", {"damping_r": 2e3, "loss_factor": 0.05}, k_theta=2e4, c_theta=20.0)
    rr = rolling_resistance(tire, speed=SPEED, deflection=0.02)
    st = rr.contact.static
    fnd = tire.foundation
    n = np.arange(st.coeffs.shape[0])
    dw = fourier.synthesize(1j * n * st.coeffs[:, UR], st.theta.size)
    removed = np.where(st.collapsed, fnd.law.removed, 0.0)
    springs = rr.omega * 2 * np.pi / st.theta.size * np.sum(removed * fnd.k_r * (st.u_r + fnd.pre_deformation) * dw)
    assert st.collapsed.any()
    assert rr.power == pytest.approx(rr.road_power + springs, rel=POWER_TOL)
    assert abs(springs) < 1e-3 * rr.power


def test_zero_damping_gives_zero_resistance():
    rr = rolling_resistance(demo_tire("collapsible", c_r=0.0), speed=SPEED, deflection=0.02)
    assert rr.power == 0.0 and rr.force == 0.0 and rr.coefficient == 0.0
    # Undamped, the steady contact is symmetric fore and aft: no horizontal road force either.
    assert abs(rr.road_force_x) < 1e-9 * rr.load


def test_resistance_is_minus_the_road_force_x_to_the_contact_angle():
    # The radial pressure's power is −Ω ∫ P ∂ρ/∂θ dθ with ρ = r/cos θ on a flat road at r = R_t − δ, so
    # D/V = ∫ P sin θ / cos² θ dθ exactly in the continuum, while −F_x = ∫ P sin θ dθ: they differ by
    # O(θ_c²). F_x is a small difference of a large pressure (F_x/F_z ~ 0.2 %), so it needs a fine grid.
    rr = rolling_resistance(demo_tire("linear"), speed=SPEED, deflection=0.02, grid_points=4160)
    th, p = rr.contact.theta, rr.contact.pressure_force
    weighted = 2 * np.pi / th.size * np.sum(p * np.sin(th) / np.cos(th) ** 2)
    assert rr.force == pytest.approx(weighted, rel=1e-3)  # grid remainder of ∫ P (P/K_t)' dθ = 0
    edge = max(np.abs(th[p > 0]))
    assert 0 < rr.force / -rr.road_force_x - 1 < edge**2


def thin_ring_tire(**ring) -> Tire:
    """A thin, shear-rigid, inextensible ring on a radial foundation (the closed form's assumptions)."""
    base = dict(radius=0.3, thickness=0.01, width=0.1, E_theta=2e9, G=7.7e8, density=1100.0,
                beam="euler-bernoulli", extensible=False)  # fmt: skip
    return Tire(ring=Ring(**{**base, **ring}), foundation=Foundation(k_r=1e5, c_r=36.0))


def thin_ring_amplitudes(tire: Tire, q: float, sigma: float, n: np.ndarray, eta: float = 0.0) -> np.ndarray:
    """Static W_n of the thin inextensible ring under a Gaussian radial load q: per harmonic the energy
    (π/2)|W|² [EI (n² − 1)²/R³ + K_r] (w = W cos nθ, v = −(W/n) sin nθ) against the work q_n W, with the
    hysteretic bending stiffness EI (n² − 1)²/R³ (1 + iη)."""
    ring = tire.ring
    bend = ring.E_theta * ring.second_moment * (n**2 - 1) ** 2 / ring.radius**3
    q_n = q / np.pi * np.exp(-(n**2) * sigma**2 / 2)
    return q_n / (bend * (1 + 1j * eta) + tire.foundation.k_r), bend


@pytest.mark.parametrize("eta", [0.0, 0.2])
def test_thin_ring_at_low_speed_matches_the_closed_form(eta):
    # At low speed the steady field is the static one travelling at Ω: per harmonic the dampers dissipate
    # π n² Ω² |W_n|² (C_Er + C_Rr A R) and the hysteresis π |nΩ| η EI (n² − 1)²/R³ |W_n|².
    c_ring = 4e3
    tire = thin_ring_tire(damping_r=c_ring if eta == 0 else 0.0, loss_factor=eta)
    if eta:
        tire = dataclasses.replace(tire, foundation=Foundation(k_r=1e5))
    omega, q, sigma, n_max = -0.1, -1000.0, 0.05, 40
    state = solve_static(tire, GaussianLoad(radial=q, sigma=sigma), harmonics=n_max,
                         rotation=Rotation(speed=omega, hoop_tension="none"))  # fmt: skip
    n = np.arange(1, n_max + 1)
    w, bend = thin_ring_amplitudes(tire, q, sigma, n, eta)
    assert np.abs(state.coeffs[1:, UR]) == pytest.approx(np.abs(w), rel=LOW_SPEED_TOL)
    parts = dissipation(state)
    ring = tire.ring
    viscous = (
        np.pi
        * omega**2
        * np.sum(n**2 * np.abs(w) ** 2)
        * (tire.foundation.c_r + ring.damping_r * ring.area * ring.radius)
    )
    hysteretic = np.pi * abs(omega) * eta * np.sum(n * bend * np.abs(w) ** 2)
    assert parts.total == pytest.approx(viscous + hysteretic, rel=LOW_SPEED_TOL)
    assert parts.ring_hysteretic == pytest.approx(hysteretic, rel=LOW_SPEED_TOL, abs=0.0)


def test_resistance_grows_with_load_and_speed():
    # The demo tire (viscous foundation damping): more load deforms more, and at low speed the viscous
    # dissipation grows as Ω², the force D/V as V.
    sweep = resistance_sweep(demo_tire(), np.array([30.0, 60.0, 90.0]) / 3.6, [1000.0, 2000.0, 3000.0], harmonics=48)
    force = sweep.grid("force")
    assert np.all(np.diff(force, axis=1) > 0) and np.all(np.diff(force, axis=0) > 0)
    assert sweep.grid("load") == pytest.approx(np.broadcast_to(sweep.loads, force.shape), rel=LOAD_RTOL)
    assert np.all(np.diff(sweep.grid("deflection"), axis=1) > 0)
    # Each point equals its own search from scratch: the sweep's carried guesses and contact sets only start the
    # searches elsewhere (both land within LOAD_RTOL of the load; D/V grows about as F_z^1.5).
    alone = rolling_resistance(demo_tire(), speed=90.0 / 3.6, load=2000.0, harmonics=48)
    assert sweep.points[2][1].force == pytest.approx(alone.force, rel=3 * LOAD_RTOL)


def test_load_control_keeps_the_rolling_radius_consistent():
    rr = rolling_resistance(demo_tire(), speed=SPEED, load=2500.0)
    assert rr.load == pytest.approx(2500.0, rel=LOAD_RTOL)
    assert rr.rolling_radius == pytest.approx(rr.contact.tire.outer_radius - rr.deflection, rel=1e-15)
    assert rr.contact.static.rotation.speed == pytest.approx(-SPEED / rr.rolling_radius, rel=1e-15)


@pytest.mark.parametrize("value, rule", [(2.0, "must be < 2"), (-0.1, "must be >= 0"), (math.nan, "finite")])
def test_loss_factor_outside_its_range_is_refused(value, rule):
    with pytest.raises(ParameterError, match=rf"Ring\.loss_factor = .*{rule}"):
        thin_ring_tire(loss_factor=value)
    assert thin_ring_tire(loss_factor=1.99).ring.loss_factor == 1.99


def test_material_stiffness_is_the_ring_part_of_k():
    # K is linear in the moduli: doubling E_θ and G adds exactly the ring's own stiffness.
    tire = demo_tire("linear", k_theta=3e4)
    n = np.arange(6)
    doubled = dataclasses.replace(tire, ring=dataclasses.replace(tire.ring, E_theta=4e9, G=1.54e9))
    k_ring = material_stiffness(tire, n)
    assert k_ring == pytest.approx(stiffness(doubled, n) - stiffness(tire, n), rel=1e-12, abs=1e-6)
    translation = np.array([1.0, 1j, 0.0])  # the rigid translation strains nothing
    assert np.abs(k_ring[1] @ translation).max() < 1e-12 * np.abs(k_ring[1]).max()


def test_frequency_response_with_a_loss_factor():
    # (K − ω²M + iωC + iη K_ring) U = Q per harmonic, K_ring from the moduli's linearity (independent of
    # material_stiffness), against frequency_response's displacements. The load is symmetric about θ = 0,
    # so its w coefficients are real in space (group A, docs/model.md §4) and one complex solve carries the
    # temporal phase in their imaginary part.
    eta, f = 0.15, 70.0
    tire = demo_tire("linear", {"loss_factor": eta})
    load = GaussianLoad(radial=-1000.0, sigma=0.05)
    res = frequency_response(tire, load, [f], harmonics=12, outputs=[0.0, 1.0])
    n = np.arange(13)
    doubled = dataclasses.replace(tire, ring=dataclasses.replace(tire.ring, E_theta=4e9, G=1.54e9))
    k = stiffness(tire, n)
    k_ring = stiffness(doubled, n) - k
    w = 2 * np.pi * f
    a = k - w**2 * mass_matrix(tire.ring) + 1j * w * damping_matrix(tire) + 1j * eta * k_ring
    q = fourier_sum((load,), 12, edge_lever(tire))
    u = np.linalg.solve(a, q[..., None])[..., 0]
    basis = np.exp(1j * np.multiply.outer([0.0, 1.0], n))
    # û = A + iB with A, B the real fields of the real and imaginary parts of U (in time).
    expected = (basis @ u.real)[:, UR].real + 1j * (basis @ u.imag)[:, UR].real
    assert res.displacements[0, :, UR] == pytest.approx(expected, rel=1e-10)
    plain = frequency_response(dataclasses.replace(tire, ring=dataclasses.replace(tire.ring, loss_factor=0.0)),
                               load, [f], harmonics=12, outputs=[0.0, 1.0])  # fmt: skip
    assert np.abs(plain.displacements[0, 0, UR] - expected[0]) > 1e-2 * np.abs(expected[0])


def test_newmark_leaves_the_loss_factor_out_with_a_warning():
    tire = demo_tire("linear", {"loss_factor": 0.1})
    forcing = Forcing((GaussianLoad(radial=-500.0, sigma=0.05),), HalfSine(duration=2e-3))
    with pytest.warns(ModelValidityWarning, match="loss_factor = 0.1 is left out of the time-domain"):
        lossy = solve_dynamic(tire, forcing, t_end=4e-3, dt=1e-4, harmonics=8)
    plain = solve_dynamic(dataclasses.replace(tire, ring=dataclasses.replace(tire.ring, loss_factor=0.0)),
                          forcing, t_end=4e-3, dt=1e-4, harmonics=8)  # fmt: skip
    assert lossy.u_r_bottom.tolist() == plain.u_r_bottom.tolist()


# ------------------------------------------------------------------------------------ command line
def test_resistance_command_writes_json_and_plot(tmp_path, capsys):
    import json

    import matplotlib

    matplotlib.use("Agg")
    from ringtire.cli import main

    case = tmp_path / "case.toml"
    text = (default_contact_case_path().read_text()
            .replace('kind = "collapsible"', 'kind = "collapsible"\nc_r = 36.0')
            .replace("density = 1100.0", "density = 1100.0\nloss_factor = 0.05"))  # fmt: skip
    case.write_text(text)
    code = main(["resistance", str(case), "--speeds", "30,90", "--loads", "1500,3000", "--harmonics", "48",
                 "--json", str(tmp_path / "r.json"), "--plot", str(tmp_path / "r.png")])  # fmt: skip
    captured = capsys.readouterr()
    assert code == 0, captured.err
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["speed"] == pytest.approx([30.0, 90.0]) and doc["loads"] == [1500.0, 3000.0]
    assert np.shape(doc["force"]) == np.shape(doc["coefficient"]) == np.shape(doc["power"]) == (2, 2)
    assert doc["units"]["force"] == "N" and doc["units"]["power"] == "W" and doc["units"]["coefficient"] == "-"
    assert np.array(doc["force"]) * np.array(doc["speed_m_s"])[:, None] == pytest.approx(np.array(doc["power"]))
    assert np.all(np.array(doc["dissipation"]["ring_hysteretic"]) > 0)
    assert (tmp_path / "r.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "coefficient" in captured.out


@pytest.mark.parametrize("value", ["2.0", "-0.5", '"fast"'])
def test_resistance_command_refuses_a_bad_loss_factor(tmp_path, capsys, value):
    from ringtire.cli import main

    case = tmp_path / "case.toml"
    case.write_text(
        default_contact_case_path().read_text().replace("density = 1100.0", f"density = 1100.0\nloss_factor = {value}")
    )
    assert main(["resistance", str(case), "--speeds", "30", "--loads", "1000"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "loss_factor" in lines[0], lines


def default_contact_case_path():
    from pathlib import Path

    import ringtire

    return Path(ringtire.__file__).parent / "data" / "contact.toml"


@pytest.mark.parametrize(
    "argv, replace, message",
    [
        (["--speeds", "0,30"], None, "road speeds > 0"),
        (["--loads", "0,1000"], None, "loads > 0"),
        ([], ("[tread]\nthickness = 0.01       # m, h_t\nmodulus = 1.0e7", ""), "needs [tread]"),
        ([], ("density = 1100.0", ""), "density"),
        (["--speeds", "2000"], ('harmonics = 64', 'harmonics = 64\n[rotation]\nhoop_tension = "none"'),
         "beyond the critical speed"),
    ],
)  # fmt: skip
def test_resistance_command_bad_input_exits_2(tmp_path, capsys, argv, replace, message):
    from ringtire.cli import main

    text = default_contact_case_path().read_text()
    if replace is not None:
        assert replace[0] in text, replace[0]
        text = text.replace(*replace)
    case = tmp_path / "case.toml"
    case.write_text(text)
    assert main(["resistance", str(case), "--speeds", "30", "--loads", "1000", *argv]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines


def test_ring_dampers_react_on_the_hub_in_steady_rolling():
    # The ring's viscous dampers act on material rates relative to the rotating hub frame (docs/model.md §12.1):
    # in steady rolling their resultant reaches the hub, which then balances the road's force again.
    tire = demo_tire("linear", {"damping_r": 5e3, "damping_theta": 5e3}, c_r=0.0)
    rr = rolling_resistance(tire, speed=SPEED, deflection=0.02)
    st = rr.contact.static
    ring_part = st.ring_damping_force()
    assert np.abs(ring_part).max() > 0
    assert st.hub_force == pytest.approx(rr.contact.force, rel=1e-10, abs=1e-10 * rr.load)
    # At rest the same dampers exert nothing.
    at_rest = solve_static(tire, GaussianLoad(radial=-1000.0, sigma=0.05), harmonics=16)
    assert not at_rest.ring_damping_force().any()
