"""Section constants of a laminated ring from its ply layup (docs/model.md §20).

A ply is an orthotropic layer (1 = fibre, 2 = across the fibre in the ply, 3 = radial) whose fibres make
the angle α with the circumferential direction θ, in the θ-y (circumferential-axial) plane. Its 3-D
stiffness is reduced to the ring's plane (θ, r) across the width (:data:`REDUCTIONS`), and then to the
hoop modulus E_θ,k of plane stress in r (σ_rr = 0) and the transverse shear modulus G_k (in r-θ). The
ring's strain energy (docs/model.md §2), integrated over the plies with the exact curvature weight 1/r,

    U1 = (1/2R) ∫ [ D_m e² + 2 D_mb e β' + D_b β'² + D_s g² ] dθ,
    D_m, D_mb, D_b = b R Σ_k E_θ,k ∫ (1, s, s²) ds / r,     D_s = κ b R Σ_k G_k ∫ ds / r,

(s = r − R, over ply k) gives the extension, coupling and bending constants: the A, B, D of classical
laminate theory times the curvature weight R/r. The thin-ring option replaces R/r by 1 and gives A, B, D
themselves. κ is the energy-consistent shear correction of the layup (:func:`shear_correction`).

Everything here works on plain numbers (it imports nothing of ringtire's parameters), so that the
parameter classes (:mod:`ringtire.params`) can use it when a ring is built.

References
----------
.. [Whitney1973] J. M. Whitney, Shear correction factors for orthotropic laminates under static load,
   J. Appl. Mech. 40 (1973) 302-304.

[Wang2015]_ is listed in :mod:`ringtire`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import accumulate
from operator import mul, sub
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..schema import output

__all__ = [
    "REDUCTIONS",
    "ORTHOTROPIC_KEYS",
    "isotropic_constants",
    "stiffness_rule",
    "plane_compliance",
    "Layup",
    "shear_correction",
    "section_integrals",
    "layerwise_matrices",
    "LAYERWISE_SUBLAYERS",
    "THEORIES",
    "EquivalentSection",
    "equivalent_section",
]

#: How a ply's 3-D stiffness is reduced to the ring's plane (θ, r), across the width y:
#: ``"plane-stress"``: σ_yy = τ_θy = τ_ry = 0 in every ply (free lateral faces, the default);
#: ``"plane-strain"``: ε_yy = γ_θy = γ_ry = 0 (the width held, a band much wider than it bends).
REDUCTIONS = ("plane-stress", "plane-strain")
#: The theories of a layup's section: one section rotation for all plies, or u_θ resolved through the plies (docs/model.md §20).
THEORIES = ("first-order", "layerwise")
#: The nine constants of an orthotropic material, in the order of a ply's ``constants``.
ORTHOTROPIC_KEYS = ("E1", "E2", "E3", "nu12", "nu13", "nu23", "G12", "G13", "G23")
#: Half-thickness over mid-radius τ of a ply below which φ(τ) = atanh(τ)/τ − 1 is summed as its series
#: (16 terms: τ^34 < 1e-17 of φ), where the closed form loses digits to cancellation (5e-12 at h/R = 1/15).
_SERIES_LIMIT = 0.3
_SERIES = tuple(1.0 / (2 * k + 1) for k in range(16, 0, -1))  # Horner order: τ^32/33, ..., τ²/3
_SERIES_DIGITS = math.log(1e-17)  # the series stops at the first term below 1e-17 of its first (τ^{2m} < 1e-17)

#: How many distinct (material, angle) pairs of a layup _reduced remembers, for its later plies to share their reduction.
_PAIRS = 8

# Everything here is a scalar loop over the plies: a layup has a few to a few tens of them, where numpy's
# per-call cost (~1 µs per array operation, some 30 of them) exceeds the work (measured for 10 plies: the
# moduli, averages and κ of a Layup take 10 µs as written, 59 µs vectorised with numpy; the target: building a
# 10-ply ring adds under 0.1 ms). The loops run once per layup, in one pass where they can (the κ loop
# shares each interface's powers u³, u⁵ with the next ply), plies that repeat a material and angle share
# one reduction, and the φ series stops at the digits it needs. A homogeneous ring is the one-ply case of
# the same integrals (docs/model.md §20).


def isotropic_constants(E: float, nu: float) -> tuple[float, ...]:
    """The nine constants (:data:`ORTHOTROPIC_KEYS`) of an isotropic material: G = E / (2 (1 + ν))."""
    G = E / (2.0 * (1.0 + nu))
    return (E, E, E, nu, nu, nu, G, G, G)


def stiffness_rule(constants: tuple[float, ...]) -> str | None:
    """The rule by which the normal compliance of ``constants`` (E > 0) is not positive definite, or None.

    Its leading minors: 1 − ν12ν21 > 0 and 1 − ν12ν21 − ν13ν31 − ν23ν32 − 2ν12ν23ν31 > 0 (ν_ji = ν_ij E_j/E_i);
    for an isotropic material that is −1 < ν < 1/2.
    """
    E1, E2, E3, n12, n13, n23 = constants[:6]
    if E1 == E2 == E3 and n12 == n13 == n23:
        return None if -1.0 < n12 < 0.5 else "must be -1 < nu < 0.5"
    n21, n31, n32 = n12 * E2 / E1, n13 * E3 / E1, n23 * E3 / E2
    minor = 1.0 - n12 * n21
    det = minor - n13 * n31 - n23 * n32 - 2.0 * n12 * n23 * n31
    if minor > 0 and det > 0:
        return None
    ratios = "(nu21 = nu12 E2/E1, nu31 = nu13 E3/E1, nu32 = nu23 E3/E2)"
    if not minor > 0:
        return f"1 - nu12 nu21 = {minor:.4g} must be > 0 {ratios}"
    return f"1 - nu12 nu21 - nu13 nu31 - nu23 nu32 - 2 nu12 nu23 nu31 = {det:.4g} must be > 0 {ratios}"


def plane_compliance(constants: tuple[float, ...], angle: float, reduction: str) -> tuple[float, float, float, float]:
    """Compliance of a ply in the ring's plane: (S_θθ, S_θr, S_rr, S_γ) [1/Pa].

    ``constants`` are E1, E2, E3, ν12, ν13, ν23, G12, G13, G23 (:data:`ORTHOTROPIC_KEYS`, ν_ij the
    contraction in j under stress in i); ``angle`` the fibre angle to θ [deg]. In the ring's plane the ply
    is orthotropic: ε_θ = S_θθ σ_θ + S_θr σ_r, ε_r = S_θr σ_θ + S_rr σ_r, γ_rθ = S_γ τ_rθ. Its hoop modulus
    under σ_r = 0 is 1/S_θθ, its shear modulus 1/S_γ.

    ``"plane-stress"`` (σ_y = τ_θy = τ_ry = 0): the compliance rotated about r, restricted to (θ, r);
    ``"plane-strain"`` (ε_y = γ_θy = γ_ry = 0): the stiffness rotated about r, restricted to (θ, r), inverted.
    """
    E1, E2, E3, n12, n13, n23, G12, G13, G23 = constants
    a = math.radians(angle)
    c2, s2 = math.cos(a) ** 2, math.sin(a) ** 2
    if reduction == "plane-stress":
        s_tt = c2 * c2 / E1 + s2 * s2 / E2 + c2 * s2 * (1.0 / G12 - 2.0 * n12 / E1)
        return s_tt, -(c2 * n13 / E1 + s2 * n23 / E2), 1.0 / E3, c2 / G13 + s2 / G23
    if reduction != "plane-strain":
        raise ValueError(f"reduction = {reduction!r}: must be one of {REDUCTIONS}")
    # The normal compliance [[a, d, e], [d, b, f], [e, f, c]] (axes 1, 2, 3), inverted by cofactors.
    a_, b_, c_, d_, e_, f_ = 1.0 / E1, 1.0 / E2, 1.0 / E3, -n12 / E1, -n13 / E1, -n23 / E2
    det = a_ * (b_ * c_ - f_ * f_) - d_ * (d_ * c_ - e_ * f_) + e_ * (d_ * f_ - b_ * e_)
    C11, C22, C33 = (b_ * c_ - f_ * f_) / det, (a_ * c_ - e_ * e_) / det, (a_ * b_ - d_ * d_) / det
    C12, C13, C23 = (e_ * f_ - d_ * c_) / det, (d_ * f_ - b_ * e_) / det, (d_ * e_ - a_ * f_) / det
    q_tt = c2 * c2 * C11 + s2 * s2 * C22 + 2 * c2 * s2 * (C12 + 2 * G12)
    q_tr = c2 * C13 + s2 * C23
    q = q_tt * C33 - q_tr * q_tr
    return C33 / q, -q_tr / q, q_tt / q, 1.0 / (c2 * G13 + s2 * G23)


def shear_correction(bounds: tuple[float, ...], modulus: tuple[float, ...], shear: tuple[float, ...]) -> float:
    """Energy-consistent shear correction κ of a flat layered strip (Whitney 1973), 0 < κ ≤ 1.

    The shear flow of a bending state is S(z) = ∫_{z0}^{z} E(ζ)(ζ − z_n) dζ (per width, z_n the neutral
    axis); equating its complementary energy ∫ S²/G dz / (EI_n)² to 1/(κ Σ G_k t_k) gives κ; 5/6 for one
    homogeneous ply. ``bounds`` (k+1) are the ply interfaces [m], ``modulus``, ``shear`` (k) E_θ,k, G_k [Pa].
    """
    if not len(bounds) == len(modulus) + 1 == len(shear) + 1:
        raise ValueError(f"shear_correction: {len(bounds)} bounds for {len(modulus)} moduli, {len(shear)} shear moduli")
    e_t, g_t, first = _thickness_sums(bounds, modulus, shear)
    return _kappa(bounds, modulus, shear, e_t, g_t, first / 2)


def _thickness_sums(
    bounds: tuple[float, ...] | list[float],
    modulus: tuple[float, ...] | list[float],
    shear: tuple[float, ...] | list[float],
) -> tuple[float, float, float]:
    """Σ E_k t_k, Σ G_k t_k and Σ E_k (z_{k+1}² − z_k²) over the plies, in one pass (what the averages and κ need)."""
    e_t = g_t = first = 0.0
    z0 = bounds[0]
    for z1, E, G in zip(bounds[1:], modulus, shear, strict=True):
        t = z1 - z0
        e_t += E * t
        g_t += G * t
        first += E * (z1 * z1 - z0 * z0)
        z0 = z1
    return e_t, g_t, first


def _kappa(
    bounds: tuple[float, ...], modulus: tuple[float, ...], shear: tuple[float, ...], a: float, ga: float, first: float
) -> float:
    """:func:`shear_correction` given a = Σ E_k t_k, ga = Σ G_k t_k and the first moment of E about the
    reference, first = Σ E_k (z_{k+1}² − z_k²)/2 (a Layup sums them in its own pass over the plies)."""
    zn = first / a
    flow = energy = ei = 0.0
    u0 = bounds[0] - zn
    p2 = u0 * u0
    p3 = p2 * u0
    p5 = p3 * p2
    for z1, E, G in zip(bounds[1:], modulus, shear, strict=True):  # S = c + h u² in a ply (u = z − z_n, h = E/2)
        u1, h = z1 - zn, E / 2
        q2 = u1 * u1  # powers as products: quicker than u**3, u**5, the same to round-off
        q3 = q2 * u1
        q5 = q3 * q2
        c = flow - h * p2
        w = E * (q3 - p3)
        ei += w
        energy += (c * (c * (u1 - u0) + w / 3) + h * h * (q5 - p5) / 5) / G  # ∫ S² du / G over the ply
        flow = c + h * q2
        u0, p2, p3, p5 = u1, q2, q3, q5
    ei /= 3
    return ei * ei / (energy * ga)


def _phi(tau: float) -> float:
    """φ(τ) = atanh(τ)/τ − 1 = τ²/3 + τ⁴/5 + ..., accurate also for small τ.

    Below :data:`_SERIES_LIMIT` the series is summed with only the terms above 1e-17 of φ: the first
    ``m`` with τ^{2m} < 1e-17, m ≤ 16 (three or four for a ply of a tire's band).
    """
    if tau >= _SERIES_LIMIT:
        return math.atanh(tau) / tau - 1.0
    x = tau * tau
    if x == 0.0:
        return 0.0
    acc = 0.0
    for c in _SERIES[-min(16, int(_SERIES_DIGITS / math.log(x)) + 1) :]:
        acc = (acc + c) * x
    return acc


def section_integrals(
    bounds: tuple[float, ...],
    modulus: tuple[float, ...],
    shear: tuple[float, ...],
    density: tuple[float, ...] | None,
    *,
    radius: float,
    width: float,
    section: str,
    shear_factor: float,
) -> tuple[float, ...]:
    """(D_m [N], D_mb [N m], D_b [N m²], D_s [N], m0 [kg/rad], m1 [kg m/rad], m2 [kg m²/rad]) of the plies
    between ``bounds`` (s = r − R [m]) with moduli E_θ,k, G_k [Pa] and densities [kg/m³] (or None).

    ``"exact"``: the stiffness integrals weighted by R/r, ``b R ∫ E (1, s, s²) ds/r``, and the masses
    ``b ∫ ρ r (1, s, s²) ds``; ``"thin"``: R/r → 1 and r → R (Eq. (2.11)). docs/model.md §2, §20. Each
    ply's integral is taken about its mid-radius r_m (s = s_m + u, |u| ≤ t/2), so that no digits are lost
    to cancellation: ∫ du/r = 2 atanh(τ), ∫ u du/r = −t φ(τ), ∫ u² du/r = r_m t φ(τ), τ = t/(2 r_m).
    ``"thin"`` is arithmetic only: its numbers may be arrays over rings (the same operations elementwise).
    """
    R, b = radius, width
    dm = dmb = db = ds = m0 = m1 = m2 = 0.0
    for k in range(len(modulus)):
        z0, z1 = bounds[k], bounds[k + 1]
        t, sm = z1 - z0, (z0 + z1) / 2
        t3 = t * t * t / 12  # ∫ u² du
        if section == "thin":
            w0, w1, w2 = t, sm * t, sm * sm * t + t3
            r0, r1, r2 = R * t, R * sm * t, R * (sm * sm * t + t3)
        else:
            rm = R + sm
            tau = t / (2 * rm)
            log, phi = 2 * math.atanh(tau), _phi(tau)
            j1, j2 = -t * phi, rm * t * phi
            w0, w1, w2 = R * log, R * (sm * log + j1), R * (sm * sm * log + 2 * sm * j1 + j2)
            r0, r1, r2 = rm * t, rm * sm * t + t3, rm * (sm * sm * t + t3) + 2 * sm * t3
        E = modulus[k]
        dm, dmb, db, ds = dm + E * w0, dmb + E * w1, db + E * w2, ds + shear[k] * w0
        if density is not None:
            rho = density[k]
            m0, m1, m2 = m0 + rho * r0, m1 + rho * r1, m2 + rho * r2
    return b * dm, b * dmb, b * db, shear_factor * b * ds, b * m0, b * m1, b * m2


#: Sub-layers per ply of the layerwise section (u_θ linear on each): the cross-ply's peak moves by 0.24 % from 8
#: to 32 of them, the sandwich's by 0.03 % (docs/model.md §20).
LAYERWISE_SUBLAYERS = 8
#: Gauss-Legendre points per sub-layer: its integrands are polynomials times powers of R/r, whose expansion in s/R
#: converges like (t/2R)^k; 6 points are exact for degree 11, far below round-off for t < R.
LAYERWISE_GAUSS = 6
_GAUSS = np.polynomial.legendre.leggauss(LAYERWISE_GAUSS)


def layerwise_matrices(
    bounds: tuple[float, ...],
    modulus: tuple[float, ...],
    shear: tuple[float, ...],
    *,
    radius: float,
    width: float,
    section: str,
    shear_factor: float,
    sublayers: int | None = LAYERWISE_SUBLAYERS,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(P0, P1, P2), real (k, k), of the ring's own stiffness P0 + in P1 + n² P2 per harmonic on the degrees of
    freedom (w, v, β, u_1 .. u_{k−3}) of the layerwise section (docs/model.md §20).

    u_θ is piecewise linear through the thickness on ``sublayers`` equal sub-layers of each ply (nodal values
    u_0 .. u_m, the faces' u_0 = v − (h/2)β and u_m = v + (h/2)β, so that the foundation and the loads see the
    ring's own edges), u_r = w; the strains are those of §2, ε = (∂u_θ/∂θ + w)/r and γ = ∂u_θ/∂r + (∂w/∂θ − u_θ)/r
    (``"thin"``: r → R), and the energy (b/2)∫∫(E_k ε² + κ G_k γ²) r dr is integrated sub-layer by sub-layer.
    ``sublayers`` None is one element through the whole thickness: the first-order section (k = 3), by the same
    quadrature.
    """
    edges = np.asarray(bounds, dtype=float)
    plies = len(modulus)
    per = 1 if sublayers is None else int(sublayers)
    cells = np.concatenate([np.linspace(edges[k], edges[k + 1], per + 1)[:-1] for k in range(plies)] + [edges[-1:]])
    nodes = cells if sublayers is not None else edges[[0, -1]]
    x, w = _GAUSS
    lo, t = cells[:-1, None], np.diff(cells)[:, None]
    s = (lo + 0.5 * t * (1 + x)).ravel()  # the quadrature points, cell by cell
    ws = (0.5 * t * w).ravel()
    ply = np.repeat(np.repeat(np.arange(plies), per), x.size)
    E, G = np.asarray(modulus, dtype=float)[ply], np.asarray(shear, dtype=float)[ply]
    r = np.full_like(s, radius) if section == "thin" else radius + s
    # u_θ at a point from its element's two nodes: shape functions and their slope in r.
    elem = np.clip(np.searchsorted(nodes, s, side="right") - 1, 0, nodes.size - 2)
    length = nodes[elem + 1] - nodes[elem]
    xi = (s - nodes[elem]) / length
    k = nodes.size + 1  # w, u_0 .. u_m
    rows = np.arange(s.size)
    shape = np.zeros((s.size, k))
    shape[rows, 1 + elem], shape[rows, 2 + elem] = 1 - xi, xi
    slope = np.zeros((s.size, k))
    slope[rows, 1 + elem], slope[rows, 2 + elem] = -1 / length, 1 / length
    unit_w = np.zeros((s.size, k))
    unit_w[:, 0] = 1.0
    # ε = a0 + in a1 and γ = c0 + in c1 on the nodal unknowns; conj(a) ⊗ a = a0a0 + in (a0a1 − a1a0) + n² a1a1.
    a0, a1 = unit_w / r[:, None], shape / r[:, None]
    c0, c1 = slope - shape / r[:, None], unit_w / r[:, None]
    weight = width * ws * r
    e_w, g_w = weight * E, weight * shear_factor * G

    def form(p: NDArray[np.float64], q: NDArray[np.float64], f: NDArray[np.float64]) -> NDArray[np.float64]:
        return (p * f[:, None]).T @ q  # Σ over the points of f pᵢ qⱼ

    p0 = form(a0, a0, e_w) + form(c0, c0, g_w)
    p1 = form(a0, a1, e_w) - form(a1, a0, e_w) + form(c0, c1, g_w) - form(c1, c0, g_w)
    p2 = form(a1, a1, e_w) + form(c1, c1, g_w)
    basis = np.zeros((k, k))  # (w, u_0 .. u_m) = basis (w, v, β, u_1 .. u_{m−1})
    h = edges[-1] - edges[0]
    basis[0, 0] = 1.0
    basis[1, 1], basis[1, 2] = 1.0, -h / 2
    basis[k - 1, 1], basis[k - 1, 2] = 1.0, h / 2
    basis[2 : k - 1, 3:] = np.eye(k - 3)
    return basis.T @ p0 @ basis, basis.T @ p1 @ basis, basis.T @ p2 @ basis


def _reduced(
    constants: list[tuple[float, ...]], angle: list[float], reduction: str
) -> tuple[list[tuple[float, float, float, float]], list[float], list[float]]:
    """Each ply's compliance (:func:`plane_compliance`), E_θ,k and G_k.

    Plies that repeat a material (the same constants object) at the same angle share one reduction. A band has a
    few such pairs: a scan of them beats hashing float keys; past :data:`_PAIRS` a new pair is not remembered (it
    costs a reduction, not a longer scan for every ply after it).
    """
    pairs: list[tuple[tuple[float, ...], float, tuple[tuple[float, float, float, float], float, float]]] = []
    compliance, modulus, shear = [], [], []
    for c, a in zip(constants, angle, strict=True):
        for known, at, reduced in pairs:
            if known is c and at == a:
                value, E, G = reduced
                break
        else:
            value = plane_compliance(c, a, reduction)
            E, G = 1.0 / value[0], 1.0 / value[3]
            if len(pairs) < _PAIRS:
                pairs.append((c, a, (value, E, G)))
        compliance.append(value)
        modulus.append(E)
        shear.append(G)
    return compliance, modulus, shear


@dataclass(frozen=True, eq=False)
class Layup:
    """The plies of a ring, innermost first, with their in-plane moduli.

    Attributes
    ----------
    bounds
        (k+1) ply interfaces s = r − R [m], from −h/2 to h/2 (R the mid-thickness radius).
    compliance
        (k) the plies' compliance in the ring's plane (:func:`plane_compliance`).
    density
        (k) mass densities [kg/m³], or None when a ply's material has none.
    modulus, shear
        (k) hoop modulus E_θ,k (σ_rr = 0) and transverse shear modulus G_k [Pa] of each ply.
    averages
        Thickness averages (E_θ [Pa], G [Pa], ρ [kg/m³] or None): what the Ring's fields hold.
    shear_factor
        The layup's shear correction κ (:func:`shear_correction`).

    Everything is computed once, when the layup is made (a ring is built from it at once).
    """

    bounds: tuple[float, ...]
    compliance: tuple[tuple[float, float, float, float], ...]
    density: tuple[float, ...] | None
    modulus: tuple[float, ...] = field(init=False)
    shear: tuple[float, ...] = field(init=False)
    averages: tuple[float, float, float | None] = field(init=False)
    shear_factor: float = field(init=False)

    def __post_init__(self) -> None:
        bounds, compliance, density = self.bounds, self.compliance, self.density
        n = len(compliance)
        if not len(bounds) == n + 1 or not (density is None or len(density) == n):
            given = "no" if density is None else len(density)
            raise ValueError(f"Layup: {len(bounds)} bounds for {n} plies' compliance and {given} densities")
        modulus = tuple([1.0 / c[0] for c in compliance])
        shear = tuple([1.0 / c[3] for c in compliance])
        self._derive(modulus, shear)

    def _derive(self, modulus: tuple[float, ...], shear: tuple[float, ...]) -> None:
        """Set the plies' moduli, the thickness averages and κ."""
        bounds, density = self.bounds, self.density
        e_t, g_t, first = _thickness_sums(bounds, modulus, shear)
        h = bounds[-1] - bounds[0]
        rho = None if density is None else sum(map(mul, density, map(sub, bounds[1:], bounds))) / h
        set_ = object.__setattr__
        set_(self, "modulus", modulus)
        set_(self, "shear", shear)
        set_(self, "averages", (e_t / h, g_t / h, rho))
        set_(self, "shear_factor", _kappa(bounds, modulus, shear, e_t, g_t, first / 2))

    @classmethod
    def from_plies(
        cls,
        constants: list[tuple[float, ...]],
        angle: list[float],
        thickness: list[float],
        density: list[float] | None,
        reduction: str,
    ) -> Layup:
        """From each ply's constants (9), angle [deg], thickness [m] and density [kg/m³] (or None for all)."""
        total = sum(thickness)
        bounds = list(accumulate(thickness, initial=-total / 2))
        bounds[-1] = total / 2
        if not len(constants) == len(angle) == len(thickness):
            raise ValueError(
                f"Layup.from_plies: {len(constants)} constants, {len(angle)} angles, {len(thickness)} thicknesses"
            )
        compliance, modulus, shear = _reduced(constants, angle, reduction)
        # Made here rather than by __init__, whose __post_init__ would take the moduli from the compliance again.
        layup = cls.__new__(cls)
        set_ = object.__setattr__
        set_(layup, "bounds", tuple(bounds))
        set_(layup, "compliance", tuple(compliance))
        set_(layup, "density", None if density is None else tuple(density))
        layup._derive(tuple(modulus), tuple(shear))
        return layup

    @property
    def thickness(self) -> float:
        """Total thickness h [m]."""
        return self.bounds[-1] - self.bounds[0]

    def constants(self, radius: float, width: float, section: str, shear_factor: float) -> tuple[float, ...]:
        """The section constants of the layup (:func:`section_integrals`)."""
        return section_integrals(
            self.bounds, self.modulus, self.shear, self.density,
            radius=radius, width=width, section=section, shear_factor=shear_factor,
        )  # fmt: skip


def _out(unit: str, description: str) -> Any:
    return field(metadata=output(unit, description, kind="real"))


@dataclass(frozen=True, eq=False)
class EquivalentSection:
    """A ring's section as a designer states it: stiffnesses, mass, neutral radius and the homogeneous ring
    (E_θ, G, h) with the same EA, EI and κGA (``ringtire section``, docs/model.md §20)."""

    section: str = field(metadata=output("", "section constants used: thin (1/r -> 1/R) or exact (1/r kept)"))
    EA: float = _out("N", "extension stiffness D_m (the A of the layup times the curvature weight, times b)")
    EI: float = _out("N m^2", "bending stiffness about the neutral radius, D_b - D_mb^2 / D_m")
    EI_reference: float = _out("N m^2", "bending stiffness about the reference (mid-thickness) radius, D_b")
    coupling: float = _out("N m", "extension-bending coupling D_mb about the reference radius (B times b)")
    kGA: float = _out("N", "transverse shear stiffness D_s = kappa G A")
    shear_factor: float = _out("-", "shear correction factor kappa of D_s")
    mass_per_length: float = _out("kg/m", "mass per length of the reference circle, m0 / R (0 without density)")
    neutral_radius: float = _out("m", "radius of the neutral fibre, R + D_mb / D_m")
    radius: float = _out("m", "reference (mid-thickness) radius R")
    thickness: float = _out("m", "thickness of the section (of the layup)")
    E_theta: float = _out("Pa", "equivalent homogeneous ring: E_theta = EA / (b h_eq)")
    G: float = _out("Pa", "equivalent homogeneous ring: G = kGA / (kappa b h_eq)")
    h: float = _out("m", "equivalent homogeneous ring: thickness h_eq = sqrt(12 EI / EA)")
    plies: int = field(metadata=output("-", "number of plies (0 for a homogeneous ring)", kind="count"))
    tire: Any = field(default=None, metadata=output("", "", store="tire"))


def equivalent_section(
    constants: Any,
    *,
    radius: float,
    width: float,
    thickness: float,
    shear_factor: float,
    section: str,
    plies: int,
    tire: Any = None,
) -> EquivalentSection:
    """The :class:`EquivalentSection` of section constants ``constants`` (D_m, D_mb, D_b, D_s, m0 attributes)."""
    c = constants
    ei = c.D_b - c.D_mb**2 / c.D_m
    h_eq = math.sqrt(12 * ei / c.D_m)
    return EquivalentSection(
        section=section,
        EA=c.D_m,
        EI=ei,
        EI_reference=c.D_b,
        coupling=c.D_mb,
        kGA=c.D_s,
        shear_factor=shear_factor,
        mass_per_length=c.m0 / radius,
        neutral_radius=radius + c.D_mb / c.D_m,
        radius=radius,
        thickness=thickness,
        E_theta=c.D_m / (width * h_eq),
        G=c.D_s / (shear_factor * width * h_eq),
        h=h_eq,
        plies=plies,
        tire=tire,
    )
