"""The layerwise section of a ply layup (docs/model.md §20): its stiffness is the continuum energy of u_θ piecewise
linear through the plies, with one element through the thickness it is the first-order ring, resolving the
plies only softens it and converges, and it is read from and written to case files and studies."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from ringtire import Foundation, GaussianLoad, Ring, Tire, solve_static
from ringtire.exceptions import ParameterError
from ringtire.io.case_reading import parse_case
from ringtire.io.case_writing import case_to_dict
from ringtire.model.laminate import layerwise_matrices
from ringtire.model.ring import layerwise_correction, mass_matrix, stiffness
from ringtire.params import Material, Ply

from .test_laminate import CORD, RUBBER

#: Quadrature energies vs ½ zᴴ K z: Gauss-Legendre per sub-layer (exact for polynomials, 1e-15 for the 1/r terms).
ENERGY_RTOL = 1e-10
#: The first-order ring from its section constants (closed-form log integrals) vs by the layerwise quadrature.
SAME_RTOL = 1e-12
#: The cross-ply's Gaussian peak from 8 to 16 sub-layers a ply (docs/model.md §20: 0.18 %).
CONVERGED = 3e-3
RNG_SEED = 20261218

LOAD = GaussianLoad(radial=-1000.0, sigma=0.02, edge="outer")


def _sandwich(section: str = "exact", theory: str | None = "layerwise", **kwargs) -> Ring:
    plies = [
        Ply(material=CORD, thickness=1e-3),
        Ply(material=RUBBER, thickness=0.01),
        Ply(material=CORD, thickness=1e-3),
    ]
    return Ring.from_plies(radius=0.30, width=0.18, plies=plies, section=section, laminate_theory=theory, **kwargs)


def _cross_ply(theory: str | None = "layerwise") -> Ring:
    plies = [Ply(material=CORD, thickness=0.003348, angle=0.0), Ply(material=CORD, thickness=0.003348, angle=90.0)]
    return Ring.from_plies(radius=0.3348, width=0.168, plies=plies, laminate_theory=theory)


def _energy(ring: Ring, z: np.ndarray, nodes: np.ndarray, n: int) -> float:
    """(b/2)∫∫(E_k ε² + κ G_k γ²) r dr dθ of u = Re(Z e^{inθ}): u_r = w, u_θ linear between ``nodes`` with the
    faces' values v ∓ (h/2)β and the inner ones z[3:], by its own quadrature (16 points a node interval)."""
    m = 4 * (n + 2)
    e = np.exp(1j * n * 2 * np.pi * np.arange(m) / m)
    h = ring.thickness
    values = np.concatenate([[z[1] - h / 2 * z[2]], z[3:], [z[1] + h / 2 * z[2]]])  # u_θ at the nodes
    x, wg = np.polynomial.legendre.leggauss(16)
    bounds = np.asarray(ring.laminate.bounds)
    total = 0.0
    for j in range(nodes.size - 1):
        a, b = nodes[j], nodes[j + 1]
        s, ws = (a + b) / 2 + (b - a) / 2 * x, (b - a) / 2 * wg
        k = np.clip(np.searchsorted(bounds, (a + b) / 2) - 1, 0, len(ring.plies) - 1)
        E, G = ring.laminate.modulus[k], ring.laminate.shear[k]
        r = ring.radius + s if ring.section == "exact" else np.full_like(s, ring.radius)
        xi = (s - a) / (b - a)
        u = np.outer(1 - xi, e * values[j]) + np.outer(xi, e * values[j + 1])  # (points, θ) complex
        du_dr = np.outer(np.ones_like(s), e * (values[j + 1] - values[j]) / (b - a))
        w = e * z[0]
        eps = ((1j * n * u).real + w.real) / r[:, None]
        gam = du_dr.real + ((1j * n * w).real - u.real) / r[:, None]
        density = E * eps**2 + ring.shear_factor * G * gam**2
        total += 0.5 * ring.width * float(np.sum(ws[:, None] * density * r[:, None]) * 2 * np.pi / m)
    return total


@pytest.mark.parametrize("section", ["thin", "exact"])
def test_stiffness_matrices_are_the_energy_of_piecewise_linear_kinematics(section):
    ring = _sandwich(section)
    lam = ring.laminate
    p0, p1, p2 = layerwise_matrices(lam.bounds, lam.modulus, lam.shear, radius=ring.radius, width=ring.width,
                                    section=section, shear_factor=ring.shear_factor, sublayers=2)  # fmt: skip
    bounds = np.asarray(lam.bounds)
    nodes = np.concatenate([np.linspace(bounds[k], bounds[k + 1], 3)[:-1] for k in range(3)] + [bounds[-1:]])
    rng = np.random.default_rng(RNG_SEED)
    for n in (0, 1, 2, 7, 30):
        z = (rng.normal(size=p0.shape[0]) + 1j * rng.normal(size=p0.shape[0])) * 1e-3
        if n == 0:
            z = z.real + 0j
        k = p0 + 1j * n * p1 + n * n * p2
        form = (2 if n == 0 else 1) * np.pi / 2 * float((z.conj() @ k @ z).real)
        assert form == pytest.approx(_energy(ring, z, nodes, n), rel=ENERGY_RTOL)


def test_one_element_through_the_thickness_is_the_first_order_ring():
    first = _sandwich(theory=None, shear_factor=1.0)
    lam = first.laminate
    coarse = layerwise_matrices(lam.bounds, lam.modulus, lam.shear, radius=first.radius, width=first.width,
                                section=first.section, shear_factor=1.0, sublayers=None)  # fmt: skip
    n = np.arange(40.0)
    free = Tire(ring=first, foundation=Foundation(k_r=0.0))
    ring_only = coarse[0] + 1j * n[:, None, None] * coarse[1] + (n * n)[:, None, None] * coarse[2]
    k = stiffness(free, n)
    np.testing.assert_allclose(ring_only, k, rtol=0, atol=SAME_RTOL * np.abs(k).max(axis=(1, 2))[:, None, None].max())


def test_resolving_the_plies_only_softens_and_converges():
    n = np.arange(60.0)
    correction = layerwise_correction(_sandwich(), n)
    assert np.allclose(
        correction, np.conj(np.swapaxes(correction, 1, 2)), rtol=0, atol=1e-12 * np.abs(correction).max()
    )
    assert np.all(np.linalg.eigvalsh(correction) < 1e-9 * np.abs(correction).max())  # K only loses stiffness
    # The cross-ply's Gaussian peak with 4, 8, 16 sub-layers a ply: K(n) of its first-order ring (κ = 1) plus the
    # correction, on the Table 1 foundation.
    ring = _cross_ply()
    first = Ring.from_plies(radius=ring.radius, width=ring.width, plies=ring.plies, shear_factor=1.0)
    tire = Tire(ring=first, foundation=Foundation(k_r=1e5, k_theta=2.5e4))
    n = np.arange(301.0)
    q = LOAD.fourier(300)[:, 0]
    peaks = []
    for per in (4, 8, 16):
        k = stiffness(tire, n) + layerwise_correction(ring, n, sublayers=per)
        k[0] = k[0].real
        peaks.append(float(np.real(np.sum(np.linalg.inv(k)[:, 0, 0] * q))))
    assert peaks[0] > peaks[1] > peaks[2]  # softer with every refinement (negative displacements)
    assert abs(peaks[2] / peaks[1] - 1) <= CONVERGED
    assert peaks[1] == pytest.approx(
        solve_static(Tire(ring=ring, foundation=tire.foundation), LOAD, harmonics=300).displacement([0.0])[0, 0],
        rel=1e-9,
    )  # the default, 8 a ply, is what the solvers use


def test_the_layerwise_sandwich_is_stiffer_than_its_first_order_ring_and_keeps_the_mass():
    zz, first = _sandwich(), _sandwich(theory=None)
    assert first.shear_factor == pytest.approx(0.539, abs=1e-3) and zz.shear_factor == 1.0
    np.testing.assert_array_equal(mass_matrix(zz), mass_matrix(first))
    fnd = Foundation(k_r=1e5)
    u_lw = solve_static(Tire(ring=zz, foundation=fnd), LOAD, harmonics=200).displacement([0.0])[0, 0]
    u_first = solve_static(Tire(ring=first, foundation=fnd), LOAD, harmonics=200).displacement([0.0])[0, 0]
    stiff = _sandwich(theory=None, shear_factor=1.0)
    u_stiff = solve_static(Tire(ring=stiff, foundation=fnd), LOAD, harmonics=200).displacement([0.0])[0, 0]
    # One rotation with the layup's κ is too soft for a sandwich (docs/model.md §20), with κ = 1 too stiff.
    assert u_stiff > u_lw > u_first  # (negative displacements: less deflection is larger)
    assert layerwise_correction(first, np.arange(5.0)) is None


#: The sandwich band's case file; its [ring] line ``laminate_theory = "layerwise"`` is what the tests change.
EXAMPLE = Path(__file__).parents[2] / "examples" / "cases" / "layup_sandwich_layerwise.toml"
THEORY_LINE = 'laminate_theory = "layerwise"'


def _case_text(theory: str) -> str:
    text = EXAMPLE.read_text(encoding="utf-8")
    assert THEORY_LINE in text
    return text.replace(THEORY_LINE, theory)


def test_a_case_file_reads_and_writes_the_theory():
    case = parse_case(tomllib.loads(_case_text(THEORY_LINE)))
    assert case.tire.ring.laminate_theory == "layerwise" and case.tire.ring.shear_factor == 1.0
    assert case.tire.ring == _sandwich()
    back = parse_case(case_to_dict(case))
    assert back.tire == case.tire
    assert parse_case(tomllib.loads(_case_text(""))).tire.ring.laminate_theory is None


@pytest.mark.parametrize("theory", ['laminate_theory = "zigzag"', "laminate_theory = 1"])
def test_a_bad_theory_names_the_key(theory):
    with pytest.raises(ParameterError, match="laminate_theory"):
        parse_case(tomllib.loads(_case_text(theory)))


def test_a_layerwise_section_needs_plies():
    with pytest.raises(ParameterError, match="needs plies"):
        Ring(radius=0.3, thickness=0.01, width=0.1, E_theta=1e9, G=1e7, laminate_theory="layerwise")
    assert math.isfinite(_sandwich().shear_factor)


def test_the_example_sandwich_band_runs_with_its_layerwise_section():
    from ringtire.contact import solve_contact
    from ringtire.io.config import read_case

    case = read_case(EXAMPLE)
    assert case.tire.ring.laminate_theory == "layerwise" and len(case.tire.ring.plies) == 3
    res = solve_contact(case.tire, case.road, **case.contact_kwargs())
    first = solve_contact(
        Tire(ring=_sandwich(theory=None), foundation=case.tire.foundation, tread=case.tire.tread), case.road,
        **case.contact_kwargs(),
    )  # fmt: skip
    assert res.force[1] > first.force[1] > 0  # the layerwise band is stiffer than the too-soft first-order one


def test_a_study_varying_the_theory_gives_each_design_its_default_shear_factor(tmp_path):
    from ringtire.study import design_values, read_study

    (tmp_path / "base.toml").write_text(_case_text(""), encoding="utf-8")
    (tmp_path / "study.toml").write_text(
        'base = "base.toml"\n[vary]\n"ring.laminate_theory" = ["first-order", "layerwise"]\n[outputs]\n'
        'keys = ["hub_deflection"]\nload = "1 kN"\n',
        encoding="utf-8",
    )
    study = read_study(tmp_path / "study.toml")
    values = design_values(study)
    first, lw = (study.case({k: v[i] for k, v in values.items()}).tire.ring for i in range(2))
    assert (first.laminate_theory, lw.laminate_theory) == ("first-order", "layerwise")
    assert first.shear_factor == pytest.approx(0.539, abs=1e-3) and lw.shear_factor == 1.0


def test_rigid_modes_stay_free_of_the_correction_so_a_soft_foundation_balances_the_load():
    # A 10 µm steel skin on a rubber band: sub-layer stiffnesses ~1e8 times the foundation's, whose round-off would
    # otherwise hold the ring like a foundation (the hub force 1e-5 off the load: an equilibrium error).
    steel = Material(name="steel", E=2e11, nu=0.3, density=7800.0)
    plies = [
        Ply(material=steel, thickness=1e-5),
        Ply(material=RUBBER, thickness=0.005),
        Ply(material=CORD, thickness=1e-3),
    ]
    ring = Ring.from_plies(radius=0.3, width=0.1, plies=plies, laminate_theory="layerwise")
    correction = layerwise_correction(ring, np.array([0.0, 1.0]))
    rotation, translation = np.array([0.0, 0.3, 1.0]), np.array([1.0, 1j, 0.0])
    assert np.abs(correction[0] @ rotation).max() <= 1e-15 * np.abs(correction[0]).max()
    assert np.abs(correction[1] @ translation).max() <= 1e-15 * np.abs(correction[1]).max()
    tire = Tire(ring=ring, foundation=Foundation(k_r=2e4, k_theta=1e4, kind="collapsible"))
    res = solve_static(tire, LOAD, harmonics=40)
    assert res.hub_force[1] == pytest.approx(res.load_resultant[1], rel=1e-9)
