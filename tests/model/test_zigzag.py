"""The refined zig-zag section of a ply layup (docs/model.md §20): its stiffness is the continuum energy of the
zig-zag kinematics minimised over the zig-zag amplitude, it vanishes where the plies shear alike, it only
softens, and it is read from and written to case files."""

from __future__ import annotations

import dataclasses
import math
import tomllib

import numpy as np
import pytest

from ringtire import Foundation, GaussianLoad, Ring, Tire, solve_static
from ringtire.exceptions import ModelValidityWarning, ParameterError
from ringtire.io.case_reading import parse_case
from ringtire.io.case_writing import case_to_dict
from ringtire.model.ring import mass_matrix, stiffness, zigzag_softening
from ringtire.params import Material, Ply

#: Quadrature energies vs ½ Uᴴ K U: Gauss-Legendre per ply (exact for polynomials, 1e-15 for the 1/r terms).
ENERGY_RTOL = 1e-10
RNG_SEED = 20261218

CORD = Material(
    name="cord", E1=20.4e9, E2=30.2e6, E3=30.2e6, nu12=0.39, nu13=0.39, nu23=0.52,
    G12=10.2e6, G13=10.2e6, G23=9.92e6, density=1150.0,
)  # fmt: skip
RUBBER = Material(name="rubber", E=4.8e6, nu=0.45, density=1100.0)


def _sandwich(section: str = "exact", theory: str | None = "zigzag", core: float = 0.01) -> Ring:
    plies = [
        Ply(material=CORD, thickness=1e-3),
        Ply(material=RUBBER, thickness=core),
        Ply(material=CORD, thickness=1e-3),
    ]
    return Ring.from_plies(radius=0.30, width=0.18, plies=plies, section=section, laminate_theory=theory)


def _unsymmetric(section: str) -> Ring:
    plies = [Ply(material=CORD, thickness=0.004), Ply(material=RUBBER, thickness=0.006),
             Ply(material=CORD, thickness=0.002, angle=60.0)]  # fmt: skip
    return Ring.from_plies(radius=0.3, width=0.1, plies=plies, section=section, laminate_theory="zigzag")


def _zigzag_function(ring: Ring, s: np.ndarray, ply: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """φ(s) and φ'(s) of the refined zig-zag theory: slope G_h/G_k − 1 in ply k, φ = 0 on the inner face."""
    bounds = np.asarray(ring.laminate.bounds)
    G = np.asarray(ring.laminate.shear)
    t = np.diff(bounds)
    slope = (ring.thickness / np.sum(t / G)) / G - 1
    start = np.concatenate([[0.0], np.cumsum(slope * t)])
    return start[ply] + slope[ply] * (s - bounds[ply]), slope[ply]


def _energy(ring: Ring, u: np.ndarray, psi: complex, n: int) -> float:
    """(b/2)∫∫(E_k ε² + κ G_k γ²) r dr dθ of u_θ = v + sβ + φ(s)ψ, u_r = w, with u = Re(U e^{inθ}), ψ = Re(Ψ e^{inθ})."""
    m = 4 * (n + 2)
    e = np.exp(1j * n * 2 * np.pi * np.arange(m) / m)
    w, v, beta, z = ((e * a).real for a in (*u, psi))
    dw, dv, dbeta, dz = ((1j * n * e * a).real for a in (*u, psi))
    x, wg = np.polynomial.legendre.leggauss(16)
    bounds = np.asarray(ring.laminate.bounds)
    s = np.concatenate([(a + b) / 2 + (b - a) / 2 * x for a, b in zip(bounds[:-1], bounds[1:], strict=True)])
    ws = np.concatenate([(b - a) / 2 * wg for a, b in zip(bounds[:-1], bounds[1:], strict=True)])
    ply = np.repeat(np.arange(len(ring.plies)), x.size)
    phi, dphi = _zigzag_function(ring, s, ply)
    E, G = np.asarray(ring.laminate.modulus)[ply], np.asarray(ring.laminate.shear)[ply]
    R = ring.radius
    r = R + s if ring.section == "exact" else np.full_like(s, R)
    eps = (w + dv + s[:, None] * dbeta + phi[:, None] * dz) / r[:, None]
    gam = (dw - v + R * beta + (r * dphi - phi)[:, None] * z) / r[:, None]
    density = E[:, None] * eps**2 + ring.shear_factor * G[:, None] * gam**2
    return 0.5 * ring.width * float(np.sum(ws[:, None] * density * r[:, None]) * 2 * np.pi / m)


@pytest.mark.parametrize("section", ["thin", "exact"])
def test_stiffness_is_the_zigzag_energy_minimised_over_the_amplitude(section):
    ring = _unsymmetric(section)
    free = Tire(ring=ring, foundation=Foundation(k_r=0.0))
    rng = np.random.default_rng(RNG_SEED)
    for n in (0, 1, 2, 5, 13, 40):
        u = (rng.normal(size=3) + 1j * rng.normal(size=3)) * np.array([1e-3, 1e-3, 1e-2])
        if n == 0:
            u = u.real + 0j
        # The energy is a real quadratic in (Re Ψ, Im Ψ): its minimum from three values along each axis.
        e0 = _energy(ring, u, 0j, n)
        grad, hess = [], []
        for d in (1.0, 1j):
            ep, em = _energy(ring, u, d, n), _energy(ring, u, -d, n)
            grad.append((ep - em) / 2)
            hess.append(ep + em - 2 * e0)
        if n == 0:  # ψ = Re Ψ only: the imaginary part carries no field
            least = e0 - grad[0] ** 2 / (2 * hess[0])
        else:
            mixed = _energy(ring, u, 1 + 1j, n) - e0 - grad[0] - grad[1] - (hess[0] + hess[1]) / 2
            h2 = np.array([[hess[0], mixed], [mixed, hess[1]]])
            least = e0 - 0.5 * np.asarray(grad) @ np.linalg.solve(h2, grad)
        k = stiffness(free, [n])[0]
        form = (2 if n == 0 else 1) * np.pi / 2 * float((u.conj() @ k @ u).real)
        assert form == pytest.approx(least, rel=ENERGY_RTOL)


def test_the_zigzag_only_softens_and_is_hermitian():
    ring = _sandwich()
    z = zigzag_softening(ring, np.arange(60.0))
    assert np.allclose(z, np.conj(np.swapaxes(z, 1, 2)), rtol=0, atol=1e-12 * np.abs(z).max())
    assert np.all(np.linalg.eigvalsh(z) > -1e-9 * np.abs(z).max())  # positive semi-definite: K only loses stiffness
    first = Tire(ring=_sandwich(theory=None), foundation=Foundation(k_r=1e5))
    zz = Tire(ring=ring, foundation=Foundation(k_r=1e5))
    load = GaussianLoad(radial=-1000.0, sigma=0.02, edge="outer")
    assert first.ring.shear_factor == pytest.approx(0.539, abs=1e-3) and zz.ring.shear_factor == 1.0
    # The sandwich's faces bend on their own and its core shears: the zig-zag ring is stiffer than the first-order
    # ring with the layup's κ (which is too soft for it, docs/model.md §20) and softer than with κ = 1.
    u_zz = solve_static(zz, load, harmonics=200).displacement([0.0])[0, 0]
    u_first = solve_static(first, load, harmonics=200).displacement([0.0])[0, 0]
    stiff_ring = Ring.from_plies(radius=0.30, width=0.18, plies=_sandwich().plies, section="exact", shear_factor=1.0)
    stiff = Tire(ring=stiff_ring, foundation=Foundation(k_r=1e5))
    u_stiff = solve_static(stiff, load, harmonics=200).displacement([0.0])[0, 0]
    assert u_stiff > u_zz > u_first  # (negative displacements: less deflection is larger)


def test_plies_that_shear_alike_have_no_zigzag():
    plies = [Ply(material=CORD, thickness=0.003348, angle=25.0), Ply(material=CORD, thickness=0.003348, angle=-25.0)]
    with pytest.warns(ModelValidityWarning, match="degenerate"):
        zz = Ring.from_plies(radius=0.3348, width=0.168, plies=plies, laminate_theory="zigzag")
    assert zigzag_softening(zz, np.arange(10.0)) is None
    first = Ring.from_plies(radius=0.3348, width=0.168, plies=plies, shear_factor=1.0)
    fnd = Foundation(k_r=1e5, k_theta=2.5e4)
    np.testing.assert_array_equal(stiffness(Tire(ring=zz, foundation=fnd), np.arange(30)),
                                  stiffness(Tire(ring=first, foundation=fnd), np.arange(30)))  # fmt: skip


def test_the_zigzag_keeps_the_mass_and_a_first_order_ring_keeps_its_stiffness():
    zz, first = _sandwich(), _sandwich(theory=None)
    np.testing.assert_array_equal(mass_matrix(zz), mass_matrix(first))
    assert zigzag_softening(first, np.arange(5.0)) is None


CASE = """
[materials.cord]
E1 = 20.4e9
E2 = 30.2e6
E3 = 30.2e6
nu12 = 0.39
nu13 = 0.39
nu23 = 0.52
G12 = 10.2e6
G13 = 10.2e6
G23 = 9.92e6
density = 1150.0
[materials.rubber]
E = 4.8e6
nu = 0.45
density = 1100.0
[ring]
radius = 0.30
width = 0.18
{theory}
[[ring.plies]]
material = "cord"
thickness = 0.001
[[ring.plies]]
material = "rubber"
thickness = 0.01
[[ring.plies]]
material = "cord"
thickness = 0.001
[foundation]
k_r = 1e5
[[loads]]
type = "gaussian"
radial = -1000.0
"""


def test_a_case_file_reads_and_writes_the_theory():
    case = parse_case(tomllib.loads(CASE.format(theory='laminate_theory = "zigzag"')))
    assert case.tire.ring.laminate_theory == "zigzag" and case.tire.ring.shear_factor == 1.0
    assert case.tire.ring == _sandwich()
    back = parse_case(case_to_dict(case))
    assert back.tire == case.tire
    assert parse_case(tomllib.loads(CASE.format(theory=""))).tire.ring.laminate_theory is None


@pytest.mark.parametrize(
    "theory, message",
    [('laminate_theory = "layerwise"', "laminate_theory"), ("laminate_theory = 1", "laminate_theory")],
)
def test_a_bad_theory_names_the_key(theory, message):
    with pytest.raises(ParameterError, match=message):
        parse_case(tomllib.loads(CASE.format(theory=theory)))


def test_a_zigzag_needs_plies():
    with pytest.raises(ParameterError, match="needs plies"):
        Ring(radius=0.3, thickness=0.01, width=0.1, E_theta=1e9, G=1e7, laminate_theory="zigzag")
    assert math.isfinite(_sandwich(core=0.02).shear_factor)


def test_the_example_sandwich_band_runs_with_its_zigzag():
    from pathlib import Path

    from ringtire.contact import solve_contact
    from ringtire.io.config import read_case

    case = read_case(Path(__file__).parents[2] / "examples" / "cases" / "layup_sandwich_zigzag.toml")
    assert case.tire.ring.laminate_theory == "zigzag" and len(case.tire.ring.plies) == 3
    res = solve_contact(case.tire, case.road, **case.contact_kwargs())
    first = solve_contact(
        Tire(ring=_sandwich(theory=None), foundation=case.tire.foundation, tread=case.tire.tread), case.road,
        **case.contact_kwargs(),
    )  # fmt: skip
    assert res.force[1] > first.force[1] > 0  # the zig-zag band is stiffer than the too-soft first-order one


def test_a_zigzag_without_a_shear_contrast_warns_that_its_mode_is_degenerate():
    # The cross-ply's plies shear alike (10.2 and 9.92 MPa): RZT's zig-zag function is then small, but its
    # amplitude makes up for it, so its effect is the same for any contrast and none at equal moduli.
    plies = [Ply(material=CORD, thickness=0.003348, angle=0.0), Ply(material=CORD, thickness=0.003348, angle=90.0)]
    fnd = Foundation(k_r=1e5, k_theta=2.5e4)
    load = GaussianLoad(radial=-1000.0, sigma=0.02, edge="outer")
    peaks = []
    for g23 in (9.92e6, 10.19e6):
        cord = dataclasses.replace(CORD, G23=g23)
        layup = [Ply(material=cord, thickness=p.thickness, angle=p.angle) for p in plies]
        with pytest.warns(ModelValidityWarning, match="degenerate"):
            ring = Ring.from_plies(radius=0.3348, width=0.168, plies=layup, laminate_theory="zigzag")
        peaks.append(solve_static(Tire(ring=ring, foundation=fnd), load, harmonics=100).displacement([0.0])[0, 0])
    assert peaks[0] == pytest.approx(peaks[1], rel=1e-4)


def test_a_study_varying_the_theory_gives_each_design_its_default_shear_factor(tmp_path):
    from ringtire.study import design_values, read_study

    base = CASE.format(theory="")
    (tmp_path / "base.toml").write_text(base, encoding="utf-8")
    (tmp_path / "study.toml").write_text(
        'base = "base.toml"\n[vary]\n"ring.laminate_theory" = ["first-order", "zigzag"]\n[outputs]\n'
        'keys = ["hub_deflection"]\nload = "1 kN"\n',
        encoding="utf-8",
    )
    study = read_study(tmp_path / "study.toml")
    values = design_values(study)
    first, zz = (study.case({k: v[i] for k, v in values.items()}).tire.ring for i in range(2))
    assert (first.laminate_theory, zz.laminate_theory) == ("first-order", "zigzag")
    assert first.shear_factor == pytest.approx(0.539, abs=1e-3) and zz.shear_factor == 1.0
