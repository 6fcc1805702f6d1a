"""The laminated section of docs/model.md §20 (``ringtire.model.laminate``) against what it did not produce.

* the ply reduction against a 4th-order tensor rotation and condensation done here with numpy, and
  against the textbook closed forms (Jones, *Mechanics of Composite Materials*: 1/S̄11 of a ply in plane
  stress, Q̄11 of classical laminate theory);
* the curved-laminate constants against classical laminate theory (CLT) of the flat strip, exactly for
  the thin section and with an error falling as h/R for the exact one;
* K(n) and M against the Hessians of the continuum strain and kinetic energies of an unsymmetric layup,
  integrated here ply by ply (the coupling D_mb enters the operators as the energy says);
* a symmetric homogeneous layup against today's homogeneous ring, to 1e-12;
* the shear correction: 5/6 for any split of a homogeneous band, ≤ 1, and invariant where it must be.
"""

from __future__ import annotations

import copy
import dataclasses
import gc
import math
import pickle
import time
import weakref

import numpy as np
import pytest

from ringtire import Foundation, GaussianLoad, Ring, Tire, solve_static
from ringtire.exceptions import ParameterError
from ringtire.model.laminate import Layup, plane_compliance, shear_correction
from ringtire.model.ring import mass_matrix, ring_section, section_constants, stiffness
from ringtire.params import Material, Ply, layup_fields

#: A symmetric homogeneous layup vs today's ring: the issue's 1e-12 (the two sum the same integrals in a
#: different order; the exact section has no cancellation left, so round-off stays ~1e-15).
HOMOGENEOUS_RTOL = 1e-12
#: Independent tensor rotation vs the closed-form reduction: round-off of moduli spanning 1e3.
REDUCTION_RTOL = 1e-12
#: Thin section vs CLT: the same sums, round-off only.
CLT_RTOL = 1e-12
#: Quadrature energies vs ½ Uᴴ K U: Gauss-Legendre per ply (exact for polynomials, 1e-15 for the 1/r terms).
ENERGY_RTOL = 1e-10
RNG_SEED = 20261217

CORD = Material(
    name="cord", E1=20.4e9, E2=30.2e6, E3=30.2e6, nu12=0.39, nu13=0.39, nu23=0.52,
    G12=10.2e6, G13=10.2e6, G23=9.92e6, density=1150.0,
)  # fmt: skip
RUBBER = Material(name="rubber", E=4.8e6, nu=0.45, density=1100.0)
STEEL = Material(name="steel", E=2.0e9, nu=0.3, density=1100.0)


def _cross_ply(*angles: float, t: float = 0.003348, **kwargs) -> Ring:
    plies = [Ply(material=CORD, thickness=t, angle=a) for a in angles]
    return Ring.from_plies(radius=0.3348, width=0.168, plies=plies, **kwargs)


# ------------------------------------------------------------------------------- reduction of a ply
def _compliance_tensor(m: Material) -> np.ndarray:
    """S_ijkl (3, 3, 3, 3) in material axes, from the engineering constants (ε_ij = S_ijkl σ_kl)."""
    E1, E2, E3, n12, n13, n23, G12, G13, G23 = m.constants
    voigt = np.zeros((6, 6))  # order 11, 22, 33, 23, 13, 12; engineering shear strains
    voigt[:3, :3] = [[1 / E1, -n12 / E1, -n13 / E1], [-n12 / E1, 1 / E2, -n23 / E2], [-n13 / E1, -n23 / E2, 1 / E3]]
    voigt[3, 3], voigt[4, 4], voigt[5, 5] = 1 / G23, 1 / G13, 1 / G12
    return _from_voigt(voigt)


_PAIRS = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)]


def _from_voigt(v: np.ndarray) -> np.ndarray:
    s = np.zeros((3, 3, 3, 3))
    for a, (i, j) in enumerate(_PAIRS):
        for b, (k, l) in enumerate(_PAIRS):
            value = v[a, b] / ((2 if a > 2 else 1) * (2 if b > 2 else 1))
            for p, q in ((i, j), (j, i)):
                for r, t in ((k, l), (l, k)):
                    s[p, q, r, t] = value
    return s


def _to_voigt(s: np.ndarray) -> np.ndarray:
    return np.array([[s[i, j, k, l] * (2 if a > 2 else 1) * (2 if b > 2 else 1) for b, (k, l) in enumerate(_PAIRS)]
                     for a, (i, j) in enumerate(_PAIRS)])  # fmt: skip


def _reference_compliance(m: Material, angle: float, reduction: str) -> tuple[float, float, float, float]:
    """(S_θθ, S_θr, S_rr, S_γ) by rotating the 4th-order tensor about r and condensing, global (θ, y, r)."""
    a = math.radians(angle)
    rot = np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]])
    s = _to_voigt(np.einsum("ia,jb,kc,ld,abcd->ijkl", rot, rot, rot, rot, _compliance_tensor(m)))
    plane = [0, 2, 4]  # θθ, rr, θr
    if reduction == "plane-stress":  # σ_y = τ_θy = τ_ry = 0: the (θ, r) rows of the compliance
        sub = s[np.ix_(plane, plane)]
    else:  # ε_y = γ_θy = γ_ry = 0: the (θ, r) rows of the stiffness, inverted
        sub = np.linalg.inv(np.linalg.inv(s)[np.ix_(plane, plane)])
    assert abs(sub[0, 2]) + abs(sub[1, 2]) <= 1e-12 * abs(sub).max()  # monoclinic: shear decoupled in-plane
    return sub[0, 0], sub[0, 1], sub[1, 1], sub[2, 2]


@pytest.mark.parametrize("reduction", ["plane-stress", "plane-strain"])
@pytest.mark.parametrize("material", [CORD, RUBBER], ids=["cord", "rubber"])
def test_ply_reduction_is_the_rotated_condensed_tensor(material, reduction):
    for angle in (0.0, 17.0, 45.0, -60.0, 90.0):
        got = plane_compliance(material.constants, angle, reduction)
        ref = _reference_compliance(material, angle, reduction)
        scale = max(abs(x) for x in ref)
        assert np.allclose(got, ref, rtol=REDUCTION_RTOL, atol=REDUCTION_RTOL * scale), angle


def test_ply_hoop_moduli_are_the_textbook_formulas():
    """Plane stress: 1/E_x = c⁴/E1 + (1/G12 − 2ν12/E1) s²c² + s⁴/E2; plane strain: CLT's Q̄11."""
    E1, E2, _, n12, _, _, G12, _, _ = CORD.constants
    n21 = n12 * E2 / E1
    q11, q22, q12, q66 = E1 / (1 - n12 * n21), E2 / (1 - n12 * n21), n12 * E2 / (1 - n12 * n21), G12
    for angle in (0.0, 20.0, 45.0, 75.0, 90.0):
        c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
        free = 1 / (c**4 / E1 + (1 / G12 - 2 * n12 / E1) * s * s * c * c + s**4 / E2)
        held = q11 * c**4 + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * s**4
        assert 1 / plane_compliance(CORD.constants, angle, "plane-stress")[0] == pytest.approx(free, rel=1e-13)
        assert 1 / plane_compliance(CORD.constants, angle, "plane-strain")[0] == pytest.approx(held, rel=1e-13)


# ------------------------------------------------------------------------- classical laminate theory
def _clt(ring: Ring) -> tuple[float, float, float]:
    """A11, B11, D11 [N/m, N, N m] of the flat strip, from CLT's Q̄11 of each ply (plane strain) or 1/S̄11."""
    z = np.concatenate([[0.0], np.cumsum([p.thickness for p in ring.plies])])
    z -= z[-1] / 2
    q = np.array([1 / plane_compliance(p.material.constants, p.angle, ring.ply_reduction)[0] for p in ring.plies])
    return float(q @ np.diff(z)), float(q @ np.diff(z**2)) / 2, float(q @ np.diff(z**3)) / 3


@pytest.mark.parametrize("reduction", ["plane-stress", "plane-strain"])
def test_thin_section_is_classical_laminate_theory(reduction):
    ring = _cross_ply(0.0, 90.0, 30.0, section="thin", ply_reduction=reduction)
    a, b, d = _clt(ring)
    c = section_constants(ring)
    assert (c.D_m, c.D_mb, c.D_b) == pytest.approx((ring.width * a, ring.width * b, ring.width * d), rel=CLT_RTOL)


def test_exact_section_tends_to_classical_laminate_theory_as_h_over_r():
    """The curvature weight R/r = 1 − s/R + ...: relative departures from CLT fall as h/R."""
    base = _cross_ply(0.0, 90.0, section="exact", ply_reduction="plane-strain")
    a, b, d = _clt(base)
    errors = []
    for radius in (10 * base.thickness, 100 * base.thickness, 1000 * base.thickness):
        c = section_constants(dataclasses.replace(base, radius=radius))
        w = base.width
        errors.append([abs(c.D_m / (w * a) - 1), abs(c.D_mb / (w * b) - 1), abs(c.D_b / (w * d) - 1)])
    errors = np.array(errors)
    assert errors[-1].max() < 1e-3
    ratios = errors[:-1] / errors[1:]
    assert np.all((ratios > 8) & (ratios < 12)), ratios  # first order in h/R


# -------------------------------------------------------------------------------- energies and operators
def _ply_quadrature(ring: Ring, n: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre points s (m), weights, and the ply index of each, ply by ply."""
    x, w = np.polynomial.legendre.leggauss(n)
    bounds = np.asarray(ring.laminate.bounds)
    s, weights, ply = [], [], []
    for k in range(len(ring.plies)):
        a, b = bounds[k], bounds[k + 1]
        s.append((a + b) / 2 + (b - a) / 2 * x)
        weights.append((b - a) / 2 * w)
        ply.append(np.full(n, k))
    return np.concatenate(s), np.concatenate(weights), np.concatenate(ply)


def _continuum_energy(ring: Ring, u: np.ndarray, n: int) -> float:
    """Strain energy of u = Re(U e^{inθ}) over the plies: (b/2)∫∫(E_k ε² + κ G_k γ²) r dr dθ (docs/model.md §2)."""
    m = 4 * (n + 2)
    theta = 2 * np.pi * np.arange(m) / m
    e = np.exp(1j * n * theta)
    w, v, beta = ((e * u[k]).real for k in range(3))
    dw, dv, dbeta = ((1j * n * e * u[k]).real for k in range(3))
    s, ws, ply = _ply_quadrature(ring)
    E, G = np.asarray(ring.laminate.modulus)[ply], np.asarray(ring.laminate.shear)[ply]
    R = ring.radius
    r = (R + s)[:, None] if ring.section == "exact" else R
    eps = (w + dv + s[:, None] * dbeta) / r
    gam = (dw - v + R * beta) / r
    density = E[:, None] * eps**2 + ring.shear_factor * G[:, None] * gam**2
    measure = r if ring.section == "exact" else R
    return 0.5 * ring.width * float(np.sum(ws[:, None] * density * measure) * 2 * np.pi / m)


def _kinetic_hessian(ring: Ring) -> np.ndarray:
    """Per radian, the matrix of ½∫ρ b (u̇_r² + u̇_θ²) r dr with u_θ = v + sβ on (w, v, β)."""
    s, ws, ply = _ply_quadrature(ring)
    rho = np.array([p.material.density for p in ring.plies])[ply]
    r = ring.radius + s if ring.section == "exact" else np.full_like(s, ring.radius)
    m0, m1, m2 = (ring.width * float(np.sum(ws * rho * r * s**k)) for k in range(3))
    return np.array([[m0, 0.0, 0.0], [0.0, m0, m1], [0.0, m1, m2]])


@pytest.mark.parametrize("section", ["thin", "exact"])
def test_stiffness_is_the_energy_hessian_of_an_unsymmetric_layup(section):
    ring = Ring.from_plies(
        radius=0.3, width=0.1, section=section,
        plies=[Ply(material=CORD, thickness=0.004, angle=0.0), Ply(material=RUBBER, thickness=0.006),
               Ply(material=CORD, thickness=0.002, angle=60.0)],
    )  # fmt: skip
    assert abs(section_constants(ring).D_mb) > 1e-3 * math.sqrt(
        section_constants(ring).D_m * section_constants(ring).D_b
    )
    free = Tire(ring=ring, foundation=Foundation(k_r=0.0))
    rng = np.random.default_rng(RNG_SEED)
    for n in (1, 2, 5, 13):
        u = (rng.normal(size=3) + 1j * rng.normal(size=3)) * np.array([1e-3, 1e-3, 1e-2])
        k = stiffness(free, [n])[0]
        assert 0.5 * np.pi * float((u.conj() @ k @ u).real) == pytest.approx(
            _continuum_energy(ring, u, n), rel=ENERGY_RTOL
        )


@pytest.mark.parametrize("section", ["thin", "exact"])
def test_mass_matrix_is_the_kinetic_energy_hessian(section):
    ring = Ring.from_plies(
        radius=0.3, width=0.1, section=section,
        plies=[Ply(material=CORD, thickness=0.004), Ply(material=RUBBER, thickness=0.007)],
    )  # fmt: skip
    ref = _kinetic_hessian(ring)
    assert np.allclose(mass_matrix(ring), ref, rtol=ENERGY_RTOL, atol=ENERGY_RTOL * np.abs(ref).max())
    assert mass_matrix(ring)[1, 2] != 0  # the unsymmetric layup's mass moment m1


def test_flipping_the_layup_flips_the_coupling():
    thin = [section_constants(_cross_ply(*a, section="thin")).D_mb for a in ((0.0, 90.0), (90.0, 0.0))]
    assert thin[0] == pytest.approx(-thin[1], rel=1e-12) and thin[0] < 0  # the stiff ply inside: B < 0
    # and the static response feels it: the same plies, another order, another deflection
    load = GaussianLoad(radial=-1000.0, sigma=0.02)
    fnd = Foundation(k_r=1e5, k_theta=2.5e4)
    u = [solve_static(Tire(ring=_cross_ply(*a), foundation=fnd), load, harmonics=60).displacement([0.0])[0, 0]
         for a in ((0.0, 90.0), (90.0, 0.0))]  # fmt: skip
    assert abs(u[0] / u[1] - 1) > 1e-3


# ------------------------------------------------------------------------ today's homogeneous ring
@pytest.mark.parametrize("section", ["thin", "exact"])
@pytest.mark.parametrize("n_plies", [1, 4])
def test_symmetric_homogeneous_layup_reproduces_todays_ring(section, n_plies):
    E, nu, h = STEEL.E, STEEL.nu, 0.02
    ring = Ring(radius=0.3, thickness=h, width=0.1, E_theta=E, G=E / (2 * (1 + nu)), density=STEEL.density,
                section=section)  # fmt: skip
    layered = Ring.from_plies(
        radius=0.3, width=0.1, section=section, plies=[Ply(material=STEEL, thickness=h / n_plies)] * n_plies
    )
    assert layered.shear_factor == pytest.approx(5 / 6, rel=1e-15)
    assert (layered.thickness, layered.E_theta, layered.density) == pytest.approx((h, E, STEEL.density), rel=1e-15)
    fnd = Foundation(k_r=1e5, k_theta=3e4)
    a, b = Tire(ring=layered, foundation=fnd), Tire(ring=ring, foundation=fnd)
    n = np.arange(61)
    ka, kb = stiffness(a, n), stiffness(b, n)
    scale = np.abs(kb).max(axis=(1, 2))[:, None, None]
    assert np.all(np.abs(ka - kb) <= HOMOGENEOUS_RTOL * scale)
    ma, mb = mass_matrix(layered), mass_matrix(ring)
    assert np.abs(ma - mb).max() <= HOMOGENEOUS_RTOL * np.abs(mb).max()
    load = GaussianLoad(radial=-1000.0, sigma=0.02)
    ua, ub = (solve_static(t, load, harmonics=60).coeffs for t in (a, b))
    assert np.abs(ua - ub).max() <= HOMOGENEOUS_RTOL * np.abs(ub).max()


def test_homogeneous_section_report_is_the_ring_itself():
    """Thin homogeneous ring: neutral radius R, equivalent (E_θ, G, h) = the ring's; exact: h/ln(r_o/r_i)."""
    ring = Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7.7e8, density=1100.0)
    sec = ring_section(Tire(ring=ring, foundation=Foundation(k_r=1e5)))
    assert (sec.E_theta, sec.G, sec.h, sec.neutral_radius) == pytest.approx((2e9, 7.7e8, 0.02, 0.3), rel=1e-14)
    assert sec.mass_per_length == pytest.approx(1100.0 * 0.02 * 0.1, rel=1e-14)
    exact = ring_section(Tire(ring=dataclasses.replace(ring, section="exact"), foundation=Foundation(k_r=1e5)))
    assert exact.neutral_radius == pytest.approx(0.02 / math.log(0.31 / 0.29), rel=1e-13)  # curved-beam theory


# ----------------------------------------------------------------------------------- shear correction
def test_shear_correction_of_a_homogeneous_band_is_five_sixths_for_any_split():
    for k in (1, 2, 3, 8):
        bounds = tuple(np.linspace(-0.01, 0.01, k + 1))
        assert shear_correction(bounds, (2e9,) * k, (7e8,) * k) == pytest.approx(5 / 6, rel=1e-14)


def test_shear_correction_bounds_and_invariances():
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(50):
        k = int(rng.integers(2, 7))
        bounds = tuple(np.cumsum(np.concatenate([[0.0], rng.uniform(0.5, 3.0, k)])) * 1e-3)
        E, G = tuple(10 ** rng.uniform(6, 10.5, k)), tuple(10 ** rng.uniform(6, 8, k))
        kappa = shear_correction(bounds, E, G)
        assert 0 < kappa <= 1 + 1e-12  # Cauchy-Schwarz on ∫S dz = EI_n
        assert shear_correction(tuple(np.add(bounds, 0.7)), tuple(3 * e for e in E), G) == pytest.approx(
            kappa, rel=1e-9
        )
        assert shear_correction(bounds, E, tuple(5 * g for g in G)) == pytest.approx(kappa, rel=1e-12)
        mirror = tuple(-z for z in bounds[::-1])
        assert shear_correction(mirror, E[::-1], G[::-1]) == pytest.approx(kappa, rel=1e-9)


#: Building a tire from 10 plies (issue target: adds < 0.1 ms; a cold build takes ~55 µs in all, ~42 µs more
#: than a homogeneous one, CPU time on a loaded 2-core machine, benchmarks/bench_layup.py). The test allows
#: 15× that, so that it fails on a regression, not on a busy machine.
BUILD_LIMIT = 1e-3


@pytest.mark.slow
def test_building_a_ten_ply_tire_is_cheap():
    fnd = Foundation(k_r=1e5)
    layups = [[Ply(material=CORD if k % 2 else RUBBER, thickness=1e-3 * (1 + 1e-9 * i), angle=20.0 * (-1) ** k)
               for k in range(10)] for i in range(300)]  # fmt: skip
    start = time.perf_counter()
    for plies in layups:  # a new layup each time: nothing cached
        Tire(ring=Ring.from_plies(radius=0.3, width=0.1, plies=plies), foundation=fnd)
    assert (time.perf_counter() - start) / len(layups) < BUILD_LIMIT


# ------------------------------------------------------------------------- ply checks (fast path)
@pytest.mark.parametrize(
    "thickness, angle, rule",
    [(-1e-3, 0.0, "must be > 0"), (float("nan"), 0.0, "must be finite"), (1e-3, float("inf"), "must be finite"),
     (1e-3, "10", "must be a real number"), (2e3, 0.0, "must be <= 1000")],
)  # fmt: skip
def test_a_bad_ply_names_its_field_value_and_rule(thickness, angle, rule):
    with pytest.raises(ParameterError, match=rf"Ply\.(thickness|angle) = .*{rule}"):
        Ply(material=Material(E=4.8e6, nu=0.45), thickness=thickness, angle=angle)


def test_equal_plies_hash_equal_whatever_the_number_type():
    rubber = Material(E=4.8e6, nu=0.45)
    a, b = Ply(material=rubber, thickness=1e-3, angle=0), Ply(material=Material(E=4.8e6, nu=0.45), thickness=1e-3)
    assert a == b and hash(a) == hash(b)


def test_ply_hashes_are_of_numbers_only_so_a_pickled_copy_keeps_them():
    # A worker process (ringtire.study) hashes a str or None differently: the kept hashes must not use them.
    rubber = Material(name="rubber", E=4.8e6, nu=0.45)
    ply = Ply(material=rubber, thickness=1e-3, angle=5.0)
    assert hash(rubber) == hash((rubber.constants, 0.0)) and hash(ply) == hash((hash(rubber), 1e-3, 5.0))
    loaded = pickle.loads(pickle.dumps(ply))
    assert loaded == ply and hash(loaded) == hash(ply)


def test_a_ply_of_floats_is_the_ply_the_generic_check_builds():
    # Floats take Ply's quick path, ints the generic check (validate): the same ply, frozen, copied and replaced alike.
    rubber = Material(E=4.8e6, nu=0.45)
    quick, checked = Ply(material=rubber, thickness=1.0, angle=30.0), Ply(material=rubber, thickness=1, angle=30)
    assert quick == checked and hash(quick) == hash(checked) and list(vars(quick)) == list(vars(checked))
    assert [f.name for f in dataclasses.fields(Ply)] == ["material", "thickness", "angle"]
    assert Ply(material=rubber, thickness=1e-3).angle == 0.0
    for ply in (quick, checked):
        with pytest.raises(dataclasses.FrozenInstanceError):
            ply.angle = 0.0  # type: ignore[misc]
        assert pickle.loads(pickle.dumps(ply)) == ply and copy.deepcopy(ply) == ply
        turned = dataclasses.replace(ply, angle=-30.0)
        assert turned.angle == -30.0 and hash(turned) == hash(Ply(material=rubber, thickness=1.0, angle=-30.0))


@pytest.mark.parametrize(
    "given, message",
    [({"thickness": -1e-3}, "Ply.thickness = -0.001 m: must be > 0 (t_k, docs/model.md §20)"),
     ({"thickness": 0}, "Ply.thickness = 0 m: must be > 0 (t_k, docs/model.md §20)"),
     ({"thickness": True}, "Ply.thickness = True m: must be a real number in m (t_k, docs/model.md §20)"),
     ({"thickness": 1e-3, "angle": -math.inf}, "Ply.angle = -inf deg: must be finite (α_k, docs/model.md §20)"),
     ({"thickness": 1e-3, "angle": None}, "Ply.angle = None deg: is required (α_k, docs/model.md §20)"),
     ({"material": "rubber", "thickness": -1.0}, "Ply.material must be a Material, got str")],
)  # fmt: skip
def test_a_bad_ply_has_the_message_of_every_parameter_class(given, message):
    rubber = Material(E=4.8e6, nu=0.45)
    with pytest.raises(ParameterError) as made:
        Ply(**{"material": rubber, **given})
    assert str(made.value) == message
    with pytest.raises(ParameterError) as replaced:
        dataclasses.replace(Ply(material=rubber, thickness=1e-3), **given)
    assert str(replaced.value) == message


@pytest.mark.parametrize("reduction", ["plane-stress", "plane-strain"])
@pytest.mark.parametrize("with_density", [True, False])
def test_a_layup_from_plies_is_the_layup_its_fields_make(reduction, with_density):
    # 24 plies of 12 (material, angle) pairs, more than from_plies shares a reduction between: every ply's is its
    # own all the same, and the constructor, given the bounds and compliance, makes the same moduli, averages, κ.
    pairs = [(CORD if k % 3 else RUBBER, 7.5 * k) for k in range(12)] * 2
    constants = [m.constants for m, _ in pairs]
    angles = [a for _, a in pairs]
    thickness = [1e-3 * (1 + k % 5) for k in range(len(pairs))]
    density = [m.density for m, _ in pairs] if with_density else None
    layup = Layup.from_plies(constants, angles, thickness, density, reduction)
    assert layup.compliance == tuple(plane_compliance(c, a, reduction) for c, a in zip(constants, angles, strict=True))
    again = Layup(bounds=layup.bounds, compliance=layup.compliance, density=layup.density)
    for name in ("modulus", "shear", "averages", "shear_factor"):
        assert getattr(again, name) == getattr(layup, name), name
    assert layup.shear_factor == pytest.approx(shear_correction(layup.bounds, layup.modulus, layup.shear), rel=1e-15)


def test_the_layup_cache_is_by_value_and_keeps_no_plies_alive():
    def plies() -> list[Ply]:
        return [Ply(material=CORD if k % 2 else RUBBER, thickness=1e-3 * (1 + k), angle=20.0 * (-1) ** k)
                for k in range(4)]  # fmt: skip

    first, again = plies(), plies()
    ring = Ring.from_plies(radius=0.3, width=0.1, plies=first)
    assert Ring.from_plies(radius=0.3, width=0.1, plies=again).laminate is ring.laminate
    checked = Ring(radius=0.3, width=0.1, **layup_fields(again))  # through __init__'s check against the plies
    assert checked == ring and checked.laminate is ring.laminate
    kept = weakref.ref(first[0])
    del ring, first
    gc.collect()
    assert kept() is None  # the cache holds the plies' numbers and materials, not the plies
