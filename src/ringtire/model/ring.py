"""Per-harmonic operators of the Timoshenko ring on a two-parameter foundation, Ch. 2-3.

The equations of motion (2.8)/(3.12), written per radian of the ring for the centroid fields
u = (w, v, β) = (u_r(R), u_θ(R), section rotation), are a constant-coefficient ODE system in θ

    A2 u'' + A1 u' + A0 u = q(θ),        q = (F_r, F_θ, ±(h/2) F_θ)  [N/rad, N/rad, N],

derived from the strain energy (2.4) and the foundation energy (2.5) (docs/model.md §2-§4). Substituting
u = Re[U e^{inθ}] turns it into one complex 3×3 system per harmonic,

    K(n) U_n = Q_n,        K(n) = A0 + (in) A1 + (in)² A2,

which replaces the four radial/tangential × cos/sin cases of Sec. 2.4.1 and Appendix A. K(n) is
Hermitian because A0, A2 are symmetric and A1 is skew (the system comes from an energy).

Notes
-----
Deviation from thesis: complex exponentials instead of the thesis's separate cos/sin cases, and the
3×3 systems are solved numerically rather than through the closed forms of Appendix A (which cancel badly
at large n). Appendix A's real groups are K_A = π Re-form of K(n), checked in the tests.

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ParameterError
from ..params import Ring, Tire
from .laminate import LAYERWISE_SUBLAYERS, EquivalentSection, equivalent_section, layerwise_matrices, section_integrals

__all__ = [
    "UR",
    "UT",
    "PHI",
    "SectionConstants",
    "section_constants",
    "ring_section",
    "operator_matrices",
    "stiffness",
    "layerwise_correction",
    "compliance_stack",
    "compliance",
    "rigid_modes",
    "free_modes",
    "mass_matrix",
    "damping_matrix",
    "constraint_basis",
    "constrained",
    "reduced_inverse",
]

UR, UT, PHI = 0, 1, 2  # DOF order (w, v, β) of every (..., 3) array


@dataclass(frozen=True)
class SectionConstants:
    """Membrane, coupling, bending and shear constants of the section (docs/model.md §2).

    D_m [N], D_mb [N m], D_b [N m²], D_s [N]; mass constants per radian m0 = ρAR [kg/rad],
    m1 = ρI (exact) or 0 (thin) [kg m/rad], m2 = ρIR [kg m²/rad] (zero when no density is given).
    """

    D_m: float
    D_mb: float
    D_b: float
    D_s: float
    m0: float
    m1: float
    m2: float


def section_constants(ring: Ring) -> SectionConstants:
    """Section constants, thin (Eq. (2.11): 1/r → 1/R) or exact (log integrals, docs/model.md §2).

    A laminated ring (``ring.plies``) integrates the same energy over its plies (docs/model.md §20); its
    coupling D_mb and mass moment m1 are then non-zero for an unsymmetric layup, also in the thin option.
    Cached per ring (Ring is immutable; a sweep of the foundation's stiffness solves one ring many times).
    """
    try:
        return _section_constants(ring)
    except TypeError:  # (a ring that does not hash)
        return _section_constants.__wrapped__(ring)


@lru_cache(maxsize=256)
def _section_constants(ring: Ring) -> SectionConstants:
    """:func:`section_constants`, cached."""
    R, b = ring.radius, ring.width
    if ring.laminate is not None:
        return SectionConstants(*ring.laminate.constants(R, b, ring.section, ring.shear_factor))
    # One homogeneous ply: thin D_m = E_θ A, D_mb = 0, D_b = E_θ I, D_s = κ_s G A; exact the log integrals.
    h = ring.thickness
    rho = None if ring.density is None else (ring.density,)
    return SectionConstants(
        *section_integrals(
            (-h / 2, h / 2),
            (ring.E_theta,),
            (ring.G,),
            rho,
            radius=R,
            width=b,
            section=ring.section,
            shear_factor=ring.shear_factor,
        )  # fmt: skip
    )


def ring_section(tire: Tire) -> EquivalentSection:
    """The tire's ring section as ``ringtire section`` reports it: EA, EI, coupling, κGA, mass per length,
    neutral radius and the equivalent homogeneous (E_θ, G, h) (docs/model.md §20)."""
    ring = tire.ring
    return equivalent_section(
        section_constants(ring), radius=ring.radius, width=ring.width, thickness=ring.thickness,
        shear_factor=ring.shear_factor, section=ring.section, plies=len(ring.plies or ()), tire=tire,
    )  # fmt: skip


def operator_matrices(tire: Tire) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(A0, A1, A2), each (3, 3), of the static EOMs (2.8) per radian (docs/model.md §3)."""
    a0, a1, a2 = _operator_array(tire)
    return a0, a1, a2


def _operator_array(tire: Tire) -> NDArray[np.float64]:
    """:func:`operator_matrices` as one (3, 3, 3) array (a new one): the stack of one of :func:`_operator_arrays`."""
    return _operator_arrays([tire])[0]


def _operator_entries(tire: Tire) -> tuple[float, ...]:
    """The distinct non-zero entries of (A0, A1, A2) (docs/model.md §3), as :data:`_OPERATOR_GATHER` places them."""
    ring, fnd = tire.ring, tire.foundation
    c = section_constants(ring)
    return _entries(ring.radius, ring.thickness, (c.D_m, c.D_mb, c.D_b, c.D_s), fnd.k_r, fnd.k_theta)


def _square(x: Any) -> Any:
    """x**2 as Python computes it (libm's pow), also for an array: numpy's ``x ** 2`` is x·x, which differs from
    pow in the last bit for ~0.1 % of numbers; its power of an array of exponents calls pow."""
    return np.power(x, np.full(x.shape, 2.0)) if isinstance(x, np.ndarray) else x**2


def _entries(R: Any, h: Any, constants: tuple[Any, ...], Kr: Any, Kt: Any) -> tuple[Any, ...]:
    """:func:`_operator_entries` from the radius, thickness, section stiffnesses (D_m, D_mb, D_b, D_s) and the
    foundation's K_r, K_θ: numbers, or arrays over designs (elementwise, the same operations)."""
    Dm, Dmb, Db, Ds = (d / R for d in constants)
    a0_vb = -Ds * R - Kt * h / 2
    a1_vw, a1_bw = Dm + Ds, Dmb - Ds * R
    return (
        Dm + Kr, Ds + Kt, a0_vb, Ds * _square(R) + Kt * _square(h) / 4,  # A0
        a1_vw, a1_bw, -a1_vw, -a1_bw,  # A1
        -Ds, -Dm, -Dmb, -Db,  # A2
    )  # fmt: skip


#: Where each of the 27 entries of (A0, A1, A2) comes from: an entry of :func:`_operator_entries`, 12 (0.0) or 13
#: (−0.0, where A2's products with −1 give it, as the matrices always had).
_OPERATOR_GATHER = np.array(
    [
        [[0, 12, 12], [12, 1, 2], [12, 2, 3]],
        [[12, 4, 5], [6, 12, 12], [7, 12, 12]],
        [[8, 13, 13], [13, 9, 10], [13, 10, 11]],
    ]
).reshape(27)


def _operator_arrays(tires: Sequence[Tire]) -> NDArray[np.float64]:
    """(A0, A1, A2) of every tire, (len(tires), 3, 3, 3), a new array: each design's entries (:func:`_operator_entries`)
    gathered into their places at once (one design's as one array, without the stack's bookkeeping)."""
    if len(tires) == 1:
        return np.array((*_operator_entries(tires[0]), 0.0, -0.0))[_OPERATOR_GATHER].reshape(1, 3, 3, 3)
    entries = np.empty((len(tires), 14))
    entries[:, 12:] = 0.0, -0.0
    thin = [i for i, t in enumerate(tires) if t.ring.laminate is None and t.ring.section == "thin"]
    if len(thin) < 2:
        thin = []
    else:  # the homogeneous thin sections' integrals (arithmetic only) over the stack of their rings
        rows = [(r.radius, r.thickness, r.width, r.E_theta, r.G, r.shear_factor, t.foundation.k_r, t.foundation.k_theta)
                for t in (tires[i] for i in thin) for r in (t.ring,)]  # fmt: skip
        R, h, b, E, G, kappa, Kr, Kt = np.array(rows, dtype=float).T
        constants = section_integrals((-h / 2, h / 2), (E,), (G,), None, radius=R, width=b, section="thin",
                                      shear_factor=kappa)[:4]  # fmt: skip
        entries[thin, :12] = np.column_stack(_entries(R, h, constants, Kr, Kt))
    stacked = set(thin)
    for i, tire in enumerate(tires):
        if i not in stacked:
            entries[i, :12] = _operator_entries(tire)
    return entries[:, _OPERATOR_GATHER].reshape(-1, 3, 3, 3)


def stiffness(tire: Tire, n: ArrayLike, *, tension: float = 0.0) -> NDArray[np.complex128]:
    """K(n), shape (len(n), 3, 3), of Eq. (2.8) under u = Re[U e^{inθ}] (cf. Eqs. (2.17)-(2.19)).

    With a hoop pre-tension (``tension`` [N], e.g. centrifugal, plus the inflation's N_p) it includes the
    geometric stiffness of U_G = (N0/2R)∫(w' − v)² dθ, and with inflation the follower-pressure term of
    U_p = −(N_p/2R)∫(w² + v² − 2vw') dθ (docs/model.md §3, §13).
    """
    nn = np.ascontiguousarray(n, dtype=float).reshape(-1)
    k = _tensioned(_blocks().harmonic_blocks(_operator_array(tire), nn), tire, nn[:, None, None], tension)
    layers = layerwise_correction(tire.ring, nn)
    return k if layers is None else k + layers


def layerwise_correction(
    ring: Ring, n: NDArray[np.float64], sublayers: int = LAYERWISE_SUBLAYERS
) -> NDArray[np.complex128] | None:
    """What the layerwise section changes in K(n), (len(n), 3, 3): the ring's stiffness with u_θ resolved through the
    plies, its inner nodes condensed out per harmonic, less the first-order one by the same quadrature (docs/model.md
    §20); None for a first-order ring.

    Statically exact for the model; in dynamics the inner nodes carry no inertia of their own (the mass stays the
    first-order section's).
    """
    if ring.laminate_theory != "layerwise" or ring.laminate is None:
        return None
    n = np.ascontiguousarray(n, dtype=float)
    return _layerwise_correction(ring, sublayers, n.tobytes())


@lru_cache(maxsize=64)
def _layerwise_correction(ring: Ring, sublayers: int, wave_numbers: bytes) -> NDArray[np.complex128]:
    """:func:`layerwise_correction` at the wave numbers given as bytes (a Campbell diagram asks for the same n at
    every speed); read-only."""
    n = np.frombuffer(wave_numbers, dtype=float)
    fine, coarse = _layerwise_matrices(ring, sublayers)

    def per_harmonic(p: tuple[NDArray[np.float64], ...]) -> NDArray[np.complex128]:
        return p[0] + (1j * n)[:, None, None] * p[1] + (n * n)[:, None, None] * p[2]  # P0 + in P1 + n² P2

    k = per_harmonic(fine)
    outer, inner = slice(0, 3), slice(3, None)
    # The inner nodes couple only with their neighbours: K_ii is tridiagonal (and Hermitian positive definite).
    k_ii = k[:, inner, inner]
    solved = _tridiagonal_solve(
        np.diagonal(k_ii, -1, 1, 2), np.diagonal(k_ii, 0, 1, 2), np.diagonal(k_ii, 1, 1, 2), k[:, inner, outer]
    )
    condensed = k[:, outer, outer] - k[:, outer, inner] @ solved
    out = condensed - per_harmonic(coarse)
    # The ring's rigid modes, the rotation (n = 0) and the translation (n = 1), strain it at no energy in both
    # sections: the change is exactly zero on them, and is projected so, lest its round-off (a thin stiff ply's
    # sub-layer stiffnesses are 1e8 times a soft foundation's) hold the ring as a foundation would.
    for mode, at in (((0.0, ring.radius, 1.0), 0.0), ((1.0, 1j, 0.0), 1.0)):
        z = np.asarray(mode, dtype=complex) / np.linalg.norm(mode)
        project = np.eye(3) - np.outer(z, z.conj())
        out[n == at] = project @ out[n == at] @ project
    out.flags.writeable = False
    return out


@lru_cache(maxsize=64)
def _layerwise_matrices(
    ring: Ring, sublayers: int
) -> tuple[tuple[NDArray[np.float64], ...], tuple[NDArray[np.float64], ...]]:
    """The ring's layerwise matrices and those of one element through its thickness; cached (Ring is immutable)."""
    lam = ring.laminate
    args = (lam.bounds, lam.modulus, lam.shear)
    kw = {"radius": ring.radius, "width": ring.width, "section": ring.section, "shear_factor": ring.shear_factor}
    return layerwise_matrices(*args, sublayers=sublayers, **kw), layerwise_matrices(*args, sublayers=None, **kw)


def _tridiagonal_solve(
    lower: NDArray[np.complex128],
    diag: NDArray[np.complex128],
    upper: NDArray[np.complex128],
    rhs: NDArray[np.complex128],
) -> NDArray[np.complex128]:
    """x of A x = rhs for tridiagonal A (…, m, m) given by its sub-, main and super-diagonals (…, m−1), (…, m),
    (…, m−1), rhs (…, m, r): elimination without pivoting (A Hermitian positive definite), a loop over m."""
    m = diag.shape[-1]
    d = diag.astype(complex)
    x = rhs.astype(complex)
    for i in range(1, m):
        w = lower[..., i - 1] / d[..., i - 1]
        d[..., i] -= w * upper[..., i - 1]
        x[..., i, :] -= w[..., None] * x[..., i - 1, :]
    x[..., m - 1, :] /= d[..., m - 1, None]
    for i in range(m - 2, -1, -1):
        x[..., i, :] = (x[..., i, :] - upper[..., i, None] * x[..., i + 1, :]) / d[..., i, None]
    return x


def _tensioned(
    k: NDArray[np.complex128], tire: Tire, nn: NDArray[np.float64], tension: float
) -> NDArray[np.complex128]:
    """K(n) with the geometric stiffness of the hoop pre-tension and inflation's follower pressure (:func:`stiffness`)."""
    n_p = tire.inflation_tension
    n0 = n_p + tension
    if n0 or n_p:
        R = tire.ring.radius
        b = np.zeros(k.shape[:2], dtype=complex)  # w' − v = bᵀ U with b = (in, −1, 0)
        b[:, UR], b[:, UT] = 1j * nn[:, 0, 0], -1.0
        k = k + (n0 / R) * np.conj(b)[:, :, None] * b[:, None, :]
        follower = np.zeros_like(k)  # w² + v² − 2 v w' = Uᴴ A U, A = [[1, in, 0], [−in, 1, 0], [0, 0, 0]]
        follower[:, UR, UR] = follower[:, UT, UT] = 1.0
        follower[:, UR, UT], follower[:, UT, UR] = 1j * nn[:, 0, 0], -1j * nn[:, 0, 0]
        k = k - (n_p / R) * follower
    return k


def rigid_modes(tire: Tire) -> dict[int, NDArray[np.complex128]]:
    """Unit null vectors of K(n) for the rigid modes the foundation leaves free (docs/model.md §4).

    ``{0: rotation (0, R, 1)}`` when K_θ = 0, and ``{1: translation (1, i, 0)}`` when K_r = K_θ = 0
    (the complex form of (w_c, v_s) ∝ (1, −1) and (w_s, v_c) ∝ (1, 1)). A new dict of read-only vectors.
    """
    return dict(_rigid_modes(*_mode_key(tire)))


def free_modes(k_r: Any, k_theta: Any) -> tuple[Any, Any]:
    """(whether the rigid rotation is free, whether the rigid translation is) of a foundation of stiffnesses K_r,
    K_θ [N/m/rad], numbers or arrays (elementwise): the rotation when K_θ = 0, the translation when also K_r = 0."""
    rotation = k_theta == 0
    return rotation, rotation & (k_r == 0)


def _mode_key(tire: Tire) -> tuple[float, bool, bool]:
    """(R, whether the translation is free, whether the rotation is): what decides a tire's rigid modes
    (:func:`rigid_modes`, :func:`free_modes`)."""
    rotation, translation = free_modes(tire.foundation.k_r, tire.foundation.k_theta)
    return tire.ring.radius, translation, rotation


@lru_cache(maxsize=256)
def _rigid_modes(radius: float, translation: bool, rotation: bool) -> tuple[tuple[int, NDArray[np.complex128]], ...]:
    out = []
    if rotation:
        out.append((0, np.array([0.0, radius, 1.0], dtype=complex) / np.hypot(radius, 1.0)))
        if translation:
            out.append((1, np.array([1.0, 1j, 0.0]) / np.sqrt(2)))
    for _, v in out:
        v.flags.writeable = False
    return tuple(out)


def constrained(ring: Ring) -> bool:
    """Whether the beam variant constrains (w, v, β): shear-rigid or inextensible (:func:`constraint_basis`)."""
    return ring.beam == "euler-bernoulli" or not ring.extensible


def constraint_basis(ring: Ring, n: ArrayLike) -> NDArray[np.complex128]:
    """Basis T(n), shape (len(n), 3, k), of the (w, v, β) amplitudes the beam variant allows: U = T z.

    * Timoshenko, extensible: T = I (k = 3).
    * Euler-Bernoulli (shear-rigid, γ = 0): β = (v − w')/R, so B = (V − in W)/R (k = 2, z = (W, V)).
    * inextensible (ε = 0): w = −v', so W = −in V (k = 2, z = (V, B)); both: z = V (k = 1).

    Used as K_red = Tᴴ K T, M_red = Tᴴ M T and loads Tᴴ Q (thesis Table 5, Fig. 18).
    """
    nn = np.asarray(n, dtype=float).reshape(-1)
    R = ring.radius
    shear_rigid = ring.beam == "euler-bernoulli"
    one, zero = np.ones_like(nn, dtype=complex), np.zeros_like(nn, dtype=complex)
    if not constrained(ring):
        return np.broadcast_to(np.eye(3, dtype=complex), (nn.size, 3, 3)).copy()
    if ring.extensible:  # z = (W, V)
        cols = [[one, zero, -1j * nn / R], [zero, one, one / R]]
    elif not shear_rigid:  # z = (V, B)
        cols = [[-1j * nn, one, zero], [zero, zero, one]]
    else:  # z = V
        cols = [[-1j * nn, one, (1 - nn**2) / R]]
    return np.stack([np.stack(c, axis=-1) for c in cols], axis=-1)


def _projector_of(z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """z z* / |z|², the orthogonal projector onto a mode z."""
    z = z / np.sqrt(np.vdot(z, z).real)
    return np.outer(z, z.conj())


@lru_cache(maxsize=64)
def _projectors(modes: tuple[tuple[int, bytes], ...]) -> tuple[NDArray[np.intp], NDArray[np.complex128]]:
    """The blocks (k,) and the :func:`_projector_of` (k, 3, 3) of modes (0, R, 1) or (1, i, 0) of :func:`rigid_modes`
    given as (block, the mode's bytes); read-only."""
    at = np.array([i for i, _ in modes], dtype=np.intp)
    zz = np.array([_projector_of(np.frombuffer(mode, dtype=complex)) for _, mode in modes]).reshape(-1, 3, 3)
    return _read_only(at), _read_only(zz)


def _reduced_projectors(
    basis: NDArray[np.complex128], modes: dict[int, NDArray[np.complex128]]
) -> tuple[NDArray[np.intp], NDArray[np.complex128]]:
    """The blocks and the projectors of ``modes`` in the reduced coordinates z of U = T z (:func:`constraint_basis`)."""
    k = basis.shape[-1]
    zz = [_projector_of(np.linalg.lstsq(basis[i], u, rcond=None)[0]) for i, u in modes.items()]
    return _read_only(np.fromiter(modes, dtype=np.intp)), _read_only(np.array(zz).reshape(-1, k, k))


def _read_only(a: NDArray[Any]) -> NDArray[Any]:
    a.flags.writeable = False
    return a


def reduced_inverse(
    a: NDArray[np.complex128],
    basis: NDArray[np.complex128] | None,
    modes: dict[int, NDArray[np.complex128]] | None = None,
) -> NDArray[np.complex128]:
    """T (Tᴴ A T)⁻¹ Tᴴ per harmonic, (len, 3, 3); the Moore-Penrose inverse on the blocks with a rigid mode.

    ``basis`` None is T = I (the unconstrained ring). ``modes`` maps a row index of ``a`` to a null vector u
    of A in (w, v, β) (it must lie in the span of T).
    """
    # T invertible (the unconstrained ring, T = I): T (TᴴAT)⁻¹ Tᴴ = A⁻¹
    square = basis is None or basis.shape[-1] == a.shape[-1]
    th = None if square else np.conj(np.swapaxes(basis, 1, 2))
    red = np.array(a, dtype=complex, order="C") if square else np.ascontiguousarray(th @ a @ basis)
    projectors = None
    if modes:
        projectors = (
            _projectors(tuple((i, u.tobytes()) for i, u in modes.items()))
            if square
            else _reduced_projectors(basis, modes)
        )
    inv = _shifted_inverse(red, projectors)
    return inv if square else basis @ inv @ th


def _shifted_inverse(
    red: NDArray[np.complex128], projectors: tuple[NDArray[np.intp], NDArray[np.complex128]] | None
) -> NDArray[np.complex128]:
    """The inverse of the C-ordered blocks ``red`` (overwritten), each block with a rigid mode (the blocks and the
    projectors of :func:`_projectors`, or None: none) inverted on the mode's complement (:func:`reduced_inverse`)."""
    if projectors is not None:
        at, zz = projectors
        scale = _blocks().shift_modes(red, at, zz)
    inv, singular = _blocks().block_inverse(red)
    if singular >= 0:  # an exact zero pivot: LAPACK's elimination (raises LinAlgError if it meets one too)
        inv = np.linalg.inv(red)
    if projectors is not None:
        _blocks().unshift_modes(inv, at, zz, scale)
    return inv


@lru_cache(maxsize=256)
def _rest_projectors(
    radius: float, translation: bool, rotation: bool
) -> tuple[NDArray[np.intp], NDArray[np.complex128]] | None:
    """The :func:`_projectors` of the rigid modes of :func:`_rigid_modes` (radius, translation, rotation), None
    without one: a ring at rest's, per design without the modes' bytes."""
    modes = _rigid_modes(radius, translation, rotation)
    return _projectors(tuple((i, u.tobytes()) for i, u in modes)) if modes else None


@lru_cache(maxsize=64)
def compliance(tire: Tire, n_max: int, rotation: Any = None) -> NDArray[np.complex128]:
    """K(n)⁻¹ for n = 0..n_max, shape (n_max+1, 3, 3); cached, since Tire is immutable.

    For a constrained beam variant it is T (Tᴴ K T)⁻¹ Tᴴ (:func:`constraint_basis`). Blocks with a rigid mode
    (see :func:`rigid_modes`) are inverted on the complement of the mode (pseudo-inverse): loads that drive
    the mode have no equilibrium and are rejected by the solvers. With a
    :class:`~ringtire.model.rotating.Rotation` it is the steady-rolling compliance (K(Ω) + C_Ω)⁻¹ of the
    space-fixed frame (docs/model.md §9, §12.4), non-Hermitian when damped. The result is read-only.
    """
    if not (isinstance(n_max, (int, np.integer)) and n_max >= 1):
        raise ParameterError(f"harmonics = {n_max!r}: must be an integer >= 1 (cut-off harmonic N, Eq. (2.13))")
    if rotation is None and _at_rest_plain(tire):
        c = _rest_compliance([tire], n_max)
        if c is not None:
            c = c[0]
            c.flags.writeable = False
            return c
    n = np.arange(n_max + 1)
    if rotation is None:
        k = stiffness(tire, n)
        # The n = 0 block is real and decouples into breathing (w0) and torsion (v0, β0).
        k[0] = k[0].real
        if not constrained(tire.ring):  # T = I: K(n) itself inverted, in place (a new array of complex blocks)
            projectors = _rest_projectors(*_mode_key(tire))
            c = _shifted_inverse(np.ascontiguousarray(k, dtype=complex), projectors)
            c.flags.writeable = False
            return c
        modes = rigid_modes(tire)
    else:
        k = rotation.displacement_matrices(tire, n)  # the rotating ring's module knows its matrices
        hermitian = np.allclose(k, np.conj(np.swapaxes(k, 1, 2)), rtol=0, atol=1e-14 * np.abs(k).max())
        modes = rigid_modes(tire) if hermitian else {}
    c = reduced_inverse(k, constraint_basis(tire.ring, n) if constrained(tire.ring) else None, modes)
    c.flags.writeable = False
    return c


def _at_rest_plain(tire: Tire) -> bool:
    """Whether the tire's K(n) at rest is its operator's blocks alone: an unconstrained ring (T = I) without hoop
    tension (no inflation) and without a layerwise correction (:func:`stiffness`), whose compliance is one compiled
    call (:func:`_rest_compliance`)."""
    ring = tire.ring
    return (
        not constrained(ring)
        and not tire.inflation_tension
        and (ring.laminate_theory != "layerwise" or ring.laminate is None)
    )


def _rest_compliance(tires: Sequence[Tire], n_max: int) -> NDArray[np.complex128] | None:
    """The compliances (len(tires), n_max+1, 3, 3) of unconstrained rings at rest without tension (:func:`_at_rest_plain`)
    by :func:`ringtire.model.blocks.rest_compliance`: K(n) from their operators (A0, A1, A2), the n = 0 block real, the
    free rigid modes shifted, inverted: what :func:`compliance` and :func:`compliance_stack` compute with :func:`stiffness`
    and :func:`reduced_inverse`, operation for operation. None where a block meets an exact zero pivot (the caller's
    LAPACK path then inverts the stack)."""
    per = n_max + 1
    keyed = [(d, p) for d, tire in enumerate(tires) if (p := _rest_projectors(*_mode_key(tire))) is not None]
    if len(keyed) == 1 and len(tires) == 1:  # (the kernel takes them read-only, as _projectors has them: one type)
        blocks, shifts = keyed[0][1]
    elif keyed and all(p is keyed[0][1] for _, p in keyed):  # (a study's designs: all the same modes)
        at, zz = keyed[0][1]
        first = np.array([d for d, _ in keyed], dtype=np.intp) * per
        blocks = _read_only((first[:, None] + at).reshape(-1))  # each design's blocks, offset to its place in the stack
        shifts = _read_only(np.tile(zz, (len(keyed), 1, 1)))
    else:
        blocks = _read_only(np.concatenate([p[0] + d * per for d, p in keyed])) if keyed else _NO_BLOCKS
        shifts = _read_only(np.concatenate([p[1] for _, p in keyed])) if keyed else _NO_SHIFTS
    out, singular = _blocks().rest_compliance(_operator_arrays(tires), _waves(per), blocks, shifts)
    return None if singular >= 0 else out


@cache
def _blocks() -> Any:
    """:mod:`ringtire.model.blocks`, imported at its first use (numba is kept out of `import ringtire`) and once."""
    from . import blocks

    return blocks


@lru_cache(maxsize=64)
def _waves(per: int) -> NDArray[np.float64]:
    """The wave numbers 0, 1, ..., per − 1 as floats; read-only."""
    return _read_only(np.arange(per, dtype=float))


_NO_BLOCKS = _read_only(np.zeros(0, dtype=np.intp))
_NO_SHIFTS = _read_only(np.zeros((0, 3, 3), dtype=complex))


def compliance_stack(tires: Sequence[Tire], n_max: int) -> NDArray[np.complex128]:
    """:func:`compliance` of every tire at rest, (len(tires), n_max+1, 3, 3), as one batched inverse (a design study).

    For unconstrained rings (T = I): their K(n) stacked into one :func:`reduced_inverse`, each free rigid mode
    keyed by its block in the stack, so that each design's blocks are its :func:`compliance` (the same matrices,
    shift and LAPACK inverse per matrix).
    """
    for tire in tires:
        if constrained(tire.ring):
            raise ParameterError(
                f"compliance_stack: a {tire.ring.beam} ring with extensible = {tire.ring.extensible} is constrained "
                "(a basis T per harmonic): use compliance(), design by design"
            )
    if all(_at_rest_plain(tire) for tire in tires):
        c = _rest_compliance(tires, n_max) if tires else np.zeros((0, n_max + 1, 3, 3), complex)
        if c is not None:
            return c
    per = n_max + 1
    k = np.stack([stiffness(tire, np.arange(per)) for tire in tires]) if tires else np.zeros((0, per, 3, 3), complex)
    k[:, 0] = k[:, 0].real  # the n = 0 block is real, as in compliance()
    modes = {d * per + i: mode for d, tire in enumerate(tires) for i, mode in rigid_modes(tire).items()}
    return reduced_inverse(k.reshape(-1, 3, 3), None, modes).reshape(k.shape)


def mass_matrix(ring: Ring) -> NDArray[np.float64]:
    """Mass per radian (3, 3) on (w, v, β), the same for every harmonic (docs/model.md §4-§5, Eq. (3.6)).

    [[m0, 0, 0], [0, m0, m1], [0, m1, m2]] with m0 = ρAR, m1 = ρI (exact section) or 0 (thin), m2 = ρIR.

    Raises
    ------
    ParameterError
        If the ring has no density.
    """
    if ring.density is None:
        raise ParameterError("Ring.density = None kg/m^3: a density is required for dynamics (ρ, Sec. 3.3)")
    c = section_constants(ring)
    return np.array([[c.m0, 0.0, 0.0], [0.0, c.m0, c.m1], [0.0, c.m1, c.m2]])


def damping_matrix(tire: Tire, *, foundation_radial: bool = True) -> NDArray[np.float64]:
    """Viscous damping per radian (3, 3) on (w, v, β), Eqs. (3.9)-(3.11) (docs/model.md §3-§4).

    Ring: c_r0 = C_Rr A R on w; c_t0 = C_Rθ A R, c_t1 = C_Rθ I (exact) or 0 (thin), c_t2 = C_Rθ I R on (v, β).
    Foundation at the inner edge: C_Er on w, C_Eθ on u_θ(R − h/2) = v − (h/2)β. ``foundation_radial=False``
    leaves out C_Er (it is then added only where the foundation is active).
    """
    ring, fnd = tire.ring, tire.foundation
    R, h = ring.radius, ring.thickness
    A, I = ring.area, ring.second_moment
    ct1 = ring.damping_theta * I if ring.section == "exact" else 0.0
    cr = ring.damping_r * A * R + (fnd.c_r if foundation_radial else 0.0)
    ce = fnd.c_theta
    return np.array(
        [
            [cr, 0.0, 0.0],
            [0.0, ring.damping_theta * A * R + ce, ct1 - ce * h / 2],
            [0.0, ct1 - ce * h / 2, ring.damping_theta * I * R + ce * h**2 / 4],
        ]
    )
