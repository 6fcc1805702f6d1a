"""The examples run (small) and reproduce what the thesis says of its chapter-2 and chapter-3 figures."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: The thesis quotes no numbers for Figs. 3-6; the arc half-width of 62.08 deg is docs/model.md §6.2's value
#: (N = 50). The edge is interpolated on a grid of 408 points (0.9 deg), so 0.5 deg is a loose bound.
ARC_TOL_DEG = 0.5


def load_example(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(autouse=True)
def _examples_env(monkeypatch):
    """Examples import their shared helpers from examples/ and plot with the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.syspath_prepend(str(EXAMPLES))


def test_fig_2_02_gaussian_width(tmp_path):
    numbers = load_example("fig_2_02_gaussian_width").main(out=tmp_path)
    for sigma in (0.01, 0.02, 0.05, 0.1):
        assert numbers[f"integral_sigma_{sigma}"] == pytest.approx(1.0, rel=1e-9)  # Eq. (2.29)
        assert numbers[f"peak_sigma_{sigma}"] == pytest.approx(1 / (np.sqrt(2 * np.pi) * sigma), rel=1e-6)
    assert (tmp_path / "fig_2_02_gaussian_width.png").stat().st_size > 0


def test_fig_2_03_collapsible_vs_linear(tmp_path):
    numbers = load_example("fig_2_03_collapsible_vs_linear").main(n_max=50, out=tmp_path)
    # Fig. 3: the collapsible foundation deflects more than the linear one under the same inward force.
    assert abs(numbers["u_r_bottom_collapsible"]) > 2 * abs(numbers["u_r_bottom_linear"])
    # Fig. 4: an inward force deflects the bottom more than an outward one of the same size.
    assert abs(numbers["u_r_bottom_collapsible"]) > abs(numbers["u_r_bottom_collapsible_outward"])
    assert numbers["arc_half_width_deg_inward"] == pytest.approx(62.08, abs=ARC_TOL_DEG)
    assert (tmp_path / "fig_2_03_04_collapsible_vs_linear.png").stat().st_size > 0


def test_fig_2_05_distributed_force(tmp_path):
    numbers = load_example("fig_2_05_distributed_force").main(n_max=40, out=tmp_path)
    assert numbers["equilibrium_error"] < 1e-10
    # Fig. 6: the collapsed region lies where the force is, more on the left (θ < 0) than on the right.
    assert numbers["n_arcs"] >= 1
    assert -numbers["arc_start_deg"] > numbers["arc_end_deg"] > 0
    assert abs(numbers["u_r_min_collapsible"]) > abs(numbers["u_r_min_linear"])
    assert (tmp_path / "fig_2_05_06_distributed_force.png").stat().st_size > 0


# ------------------------------------------------------------------------------------ chapter 3
#: The discrete spectrum of the chirp estimate has a bin width of 1/(2 T_run) ≈ 0.4 Hz here and the
#: resonance is broad (ζ ≈ 5 %): the peak sits within 2 % of the linear frequency-domain peak.
CHIRP_PEAK_RTOL = 0.02


def test_fig_3_08_pulse_response(tmp_path):
    numbers = load_example("fig_3_08_pulse_response").main(n_max=20, t_end=0.03, out=tmp_path)
    # Fig. 8: under the same pulse the collapsible foundation lets the bottom deflect more, and later.
    assert numbers["u_r_bottom_min_collapsible"] < 1.5 * numbers["u_r_bottom_min_linear"] < 0
    assert numbers["t_u_r_bottom_min_collapsible"] > numbers["t_u_r_bottom_min_linear"]
    # The arc around the road side is collapsed at the deepest deflection.
    start, end = numbers["collapsed_arc_at_peak_deg"]
    assert start < 0 < end and start == pytest.approx(-end, abs=1.0)
    assert numbers["energy_balance_linear"] < 1e-9  # kinetic + strain + dissipated = work, from rest
    assert (tmp_path / "fig_3_08_pulse_response.png").stat().st_size > 0


def test_fig_3_09_deformation_snapshots(tmp_path):
    numbers = load_example("fig_3_09_deformation_snapshots").main(n_max=20, out=tmp_path)
    widths = [arcs[0][1] for arcs in numbers["collapsed_arcs_deg"]]
    # While the pulse pushes the bottom in (t <= 10 ms) the bottom deflects further and the arc opens.
    rising = [t <= 0.010 for t in numbers["t"]]
    w = np.array(numbers["u_r_bottom"])[rising]
    assert np.all(np.diff(w) < 0) and np.all(np.diff(np.array(widths)[rising]) > 0)
    for arcs in numbers["collapsed_arcs_deg"]:  # one arc, symmetric about the road side
        assert len(arcs) == 1 and arcs[0][0] == pytest.approx(-arcs[0][1], abs=1.0)
    assert (tmp_path / "fig_3_09_deformation_snapshots.png").stat().st_size > 0


def test_fig_3_10_chirp_offsets(tmp_path):
    numbers = load_example("fig_3_10_chirp_offsets").main(
        n_max=12, f1=80.0, sweep=1.0, dt=5e-4, offsets=(0.0, 1000.0), out=tmp_path
    )
    # Without offset the pre-tensioned foundation never collapses: the linear response, peaked at the
    # n = 1 translation mode.
    assert numbers["collapsed_fraction_max_offset_0"] == 0.0
    assert numbers["peak_hz_offset_0"] == pytest.approx(numbers["peak_hz_linear"], rel=CHIRP_PEAK_RTOL)
    assert numbers["peak_hz_linear"] == pytest.approx(numbers["translation_hz"], rel=CHIRP_PEAK_RTOL)
    # The offset collapses the bottom arc, softens the support and moves the peak down.
    assert numbers["collapsed_fraction_max_offset_1000"] > 0.1
    assert numbers["peak_hz_offset_1000"] < 0.8 * numbers["peak_hz_offset_0"]
    assert (tmp_path / "fig_3_10_chirp_offsets.png").stat().st_size > 0


def test_table_modes(tmp_path):
    numbers = load_example("table_modes").main(n_max=8, out=tmp_path)
    assert len(numbers["table"]) == 3 * 9
    # The ring is stiff against translation by its foundation: close to the rigid-ring limit
    # sqrt(π K_r / m) (bending compliance lowers it, measured 0.1 %).
    assert numbers["translation_hz"] == pytest.approx(numbers["translation_rigid_hz"], rel=3e-3)
    assert numbers["translation_hz"] < numbers["translation_rigid_hz"]
    radial = np.array(numbers["radial_hz"][2:])
    assert np.all(np.diff(radial) > 0)  # the bending branch rises with n
    assert (tmp_path / "table_modes.png").stat().st_size > 0


# ------------------------------------------------------------------------------------ chapter 4
#: The pressure is radial: b ∫ p dx is ∫ P dθ while F_z = ∫ P cos θ dθ, larger by ~θ_c²/2 (0.3 % at 30 mm),
#: plus the trapezoid rule on the grid; 1 % bounds both.
PRESSURE_INTEGRAL_RTOL = 1e-2
#: The P-controller stops at a relative pressure change of rtol = 1e-10 (rate ~0.997 per update).
FEEDBACK_RTOL = 1e-7


def test_fig_4_14_pressure_deflections(tmp_path):
    numbers = load_example("fig_4_14_pressure_deflections").main(n_max=32, out=tmp_path)
    for kind in ("linear", "collapsible"):
        rows = numbers[kind]
        # Pressed deeper, the tire carries more, on a longer patch, at a higher peak pressure.
        for key in ("force_z", "contact_length", "peak_pressure"):
            assert np.all(np.diff(rows[key]) > 0), (kind, key)
        assert min(rows["min_pressure"]) >= 0
        np.testing.assert_allclose(rows["pressure_integral"], rows["force_z"], rtol=PRESSURE_INTEGRAL_RTOL)
    # The collapsed spokes under the axle carry nothing: less than half the load of the linear foundation.
    assert np.all(np.array(numbers["collapsible"]["force_z"]) < 0.5 * np.array(numbers["linear"]["force_z"]))
    assert (tmp_path / "fig_4_14_pressure_deflections.png").stat().st_size > 0


def test_table_4_04_vertical_stiffness(tmp_path):
    example = load_example("table_4_04_vertical_stiffness")
    numbers = example.main(n_max=32, deflections=(0.005, 0.01, 0.02), out=tmp_path)
    for kind in ("linear", "collapsible"):
        forces = [row[f"force_z_{kind}"] for row in numbers["table"]]
        assert np.all(np.diff(forces) > 0) and forces[0] > 0
        # The curve stiffens a little as the patch grows (secant stiffness F/δ rises with δ).
        assert np.all(np.diff(numbers["secant_stiffness"][kind]) > 0)
    assert numbers["feedback_relative_difference"] < FEEDBACK_RTOL
    assert (tmp_path / "table_4_04_vertical_stiffness.png").stat().st_size > 0


def test_fig_4_15_cleat_deformation(tmp_path):
    numbers = load_example("fig_4_15_cleat_deformation").main(n_max=32, out=tmp_path)
    cleat, flat = np.array(numbers["u_r_bottom_cleat"]), np.array(numbers["u_r_bottom_flat"])
    assert np.all(np.diff(cleat) < 0)  # deeper deflection, deeper indentation
    # The 10 mm cleat pushes the bottom in further than the flat road, by less than its height.
    assert np.all(cleat < flat) and np.all(flat - cleat < 0.01)
    assert np.all(np.array(numbers["force_z_cleat"]) > np.array(numbers["force_z_flat"]))
    assert numbers["u_theta_asymmetry"] < 1e-12  # the centred cleat: u_θ antisymmetric about θ = 0
    assert (tmp_path / "fig_4_15_cleat_deformation.png").stat().st_size > 0
    assert (tmp_path / "fig_4_16_cleat_displacements.png").stat().st_size > 0


def test_fig_4_17_cleat_pass(tmp_path):
    numbers = load_example("fig_4_17_cleat_pass").main(n_max=32, steps=41, out=tmp_path)
    flat, peak = np.array(numbers["force_z_flat"]), np.array(numbers["force_z_max"])
    assert np.all(peak > 1.2 * flat) and np.all(np.diff(peak) > 0)
    np.testing.assert_allclose(numbers["force_z_ends"], flat, rtol=1e-9)  # the pass starts and ends on flat road
    # F_x resists while the cleat is ahead (x > 0) and pushes once it is behind, antisymmetrically.
    assert all(x > 0 for x in numbers["position_force_x_min"]) and all(x < 0 for x in numbers["position_force_x_max"])
    np.testing.assert_allclose(numbers["force_x_max"], -np.array(numbers["force_x_min"]), rtol=1e-6)
    assert np.all(np.diff(numbers["force_x_max"]) > 0)
    assert (tmp_path / "fig_4_17_cleat_pass.png").stat().st_size > 0


def test_fig_4_18_beam_variants(tmp_path):
    numbers = load_example("fig_4_18_beam_variants").main(n_max=32, steps=21, out=tmp_path)
    te, ti = numbers["Timoshenko, extensible"], numbers["Timoshenko, inextensible"]
    ee, ei = numbers["Euler-Bernoulli, extensible"], numbers["Euler-Bernoulli, inextensible"]
    # Each constraint (no shear, no stretch) stiffens the ring: more force at the same deflection.
    for key in ("force_z_flat", "force_z_max"):
        assert te[key] < ee[key] < ei[key] and te[key] < ti[key] < ei[key]
    # A shear-soft ring (G / 100) makes the shear-rigid model markedly stiffer.
    soft = load_example("fig_4_18_beam_variants").main(n_max=32, steps=3, shear_modulus=7.7e6)
    assert soft["Euler-Bernoulli, extensible"]["force_z_flat"] > 1.1 * soft["Timoshenko, extensible"]["force_z_flat"]
    assert (tmp_path / "fig_4_18_beam_variants.png").stat().st_size > 0


# ---------------------------------------------------------------------------------- chapter 5 (rolling)
def test_fig_5_21_26_steady_rolling(tmp_path):
    numbers = load_example("fig_5_21_26_steady_rolling").main(n_max=32, speeds=(0.0, 10.0, 20.0), out=tmp_path)
    fx = numbers["force_x_collapsible"]
    # Rolling resistance of the damped tire: F_x = 0 at rest, < 0 rolling, growing with speed.
    assert fx[0] == pytest.approx(0.0, abs=1e-6) and fx[2] < fx[1] < 0
    assert numbers["force_x_linear"][2] < numbers["force_x_linear"][1] < 0
    # Fig. 26: the collapsed arc leans against the direction of travel (its rear edge moves back).
    start, end = numbers["arc_start_deg"], numbers["arc_end_deg"]
    assert start[2] < start[1] < start[0] < 0 < end[2] < end[1] < end[0]
    assert (tmp_path / "fig_5_21_26_steady_rolling.png").stat().st_size > 0


def test_fig_5_22_25_cleat_at_speed(tmp_path):
    numbers = load_example("fig_5_22_25_cleat_at_speed").main(
        n_max=32, speeds=(5.0, 10.0), deflections=(0.02,), dt=4e-4, out=tmp_path
    )
    # At speed the ring's inertia adds to the cleat's force variation: it exceeds the quasi-static one.
    assert numbers["variation_z_vs_speed"][1] > 1.5 * numbers["quasi_static_variation_z"][0]
    assert min(numbers["variation_x_vs_speed"]) > 0
    assert (tmp_path / "fig_5_22_25_cleat_at_speed.png").stat().st_size > 0


def test_fig_5_27_29_campbell(tmp_path):
    numbers = load_example("fig_5_27_29_campbell").main(n_max=8, speeds=(0.0, 20.0, 40.0), out=tmp_path)
    crit = numbers["critical_km_h"]
    # Without the centrifugal hoop tension the critical speed is finite and far below the consistent one.
    assert 200 < crit["uniform_none"] < 0.2 * crit["uniform_consistent"]
    assert crit["partial_none"] < crit["uniform_none"]  # the collapsed arc lowers it (docs/model.md §12.5)
    # The backward waves slow down in space as the speed grows: the lowest flexural frequency falls.
    low = numbers["lowest_uniform_hz"]
    assert low[2] < low[1] < low[0]
    assert numbers["excitable_max_n"][0] == 0 < numbers["excitable_max_n"][2]
    assert (tmp_path / "fig_5_27_29_campbell.png").stat().st_size > 0


@pytest.mark.slow  # ~20 s: the rig tests of two tires at N = 32
def test_rig_to_tir(tmp_path):
    """Both tires from case file to .tir: the rigid ring carries FNOMIN at the ring's deflection (the quadratic
    fit's residual, 0.2 % / 2 %), and the written belt frequencies are the ring's modes (docs/your-own-tire.md:
    the car tire's ~40 and ~73 Hz)."""
    numbers = load_example("rig_to_tir").main(n_max=32, out=tmp_path)
    car, npt = numbers["car_205_55R16"], numbers["npt_shear_band"]
    assert car["static_force_ratio"] == pytest.approx(1.0, rel=0.01)
    assert npt["static_force_ratio"] == pytest.approx(1.0, rel=0.03)
    assert car["FREQ_LONG"] == pytest.approx(73.0, rel=0.01) and car["FREQ_WINDUP"] == pytest.approx(41.9, rel=0.01)
    assert (tmp_path / "npt_shear_band.tir").stat().st_size > 0
