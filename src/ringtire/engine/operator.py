"""The grid operator: the ring's radial compliance as a circulant on the quadrature grid, and the spring law.

On the grid θ_j the radial displacement is w = w_lin + H f, where w_lin is the response with the linear
foundation, H the circulant grid compliance for radial forces (its transfer function is the ww entry of the
per-harmonic compliance) and f a radial grid force [N/rad] (the compensation force of the reduced springs,
less a contact pressure). The reduced springs' force is f = χ [(α + γ∂θ) w + β] (docs/model.md §6):
statics α = K_r, β = K_r u0; a Newmark step α = K_r + 2 C_Er/Δt with β carrying the previous step
(§6.5); a rolling ring adds the convective damping C_Er Ω ∂w/∂θ, γ = C_Er Ω (§12). All three are scaled
by the law's removed fraction (:attr:`ringtire.engine.laws.FoundationLaw.removed`).

References: [Wang2015]_, listed in :mod:`ringtire`.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.lib.stride_tricks import as_strided
from numpy.typing import NDArray

from ..model.ring import UR, compliance
from ..solvers.limits import check_memory
from .laws import FoundationLaw

__all__ = [
    "GridOperator",
    "FACTOR_CACHE_SIZE",
    "BLOCK_BYTES_PER_ENTRY",
    "SetCache",
    "static_operator",
    "foundation_operator",
    "wave_numbers",
    "fourier_unknowns",
    "static_slopes",
]

#: Factorisations kept per operator and per kind of set (rolling runs and stiffness curves revisit sets).
FACTOR_CACHE_SIZE = 64
#: A set of more than FOURIER_SET_RATIO times the k Fourier columns its operator carries is factorised in their
#: basis (a k × k system, :meth:`GridOperator.factor`) rather than on its points: the two took the same time at
#: |C| = 1.1-1.3 k (N = 32, 64, static and rolling, one BLAS thread); at 1.5 k the basis is 1.4-1.7x faster.
FOURIER_SET_RATIO = 1.25
#: Largest table of Fourier columns kept for reuse across operators [bytes] (larger ones are built per operator).
FOURIER_CACHE_BYTES = 2**23
#: Entries of a block above which it is gathered from the circulant's strided view (:meth:`GridOperator.block`), not
#: from an array of its indices: slower per entry (3 against 2 ns) but without the index array's fresh pages (a
#: 160 × 160 block 85 against 270 µs, a 110 × 110 one 39 against 23 µs).
BLOCK_GATHER_ENTRIES = 128 * 128
#: Bytes a dense set system takes per entry of its block: the block's index (8) and values (8), and the
#: system or factorisation assembled from it (8).
BLOCK_BYTES_PER_ENTRY = 24


class SetCache:
    """A bounded cache of set-dependent factorisations, keyed by the sets' bytes (oldest out first)."""

    def __init__(self, size: int = FACTOR_CACHE_SIZE) -> None:
        self._size = size
        self._data: OrderedDict[bytes, Any] = OrderedDict()

    def get(self, key: bytes) -> Any:
        return self._data.get(key)

    def put(self, key: bytes, value: Any) -> Any:
        if len(self._data) >= self._size:
            self._data.popitem(last=False)
        self._data[key] = value
        return value

    def __contains__(self, key: bytes) -> bool:
        return key in self._data


@dataclass(eq=False)
class GridOperator:
    """The grid compliance H for radial forces, and the law f = χ [(α + γ∂θ) w + β] of the reduced springs.

    Parameters
    ----------
    transfer
        rfft-domain transfer function of H (length m//2 + 1; zero above the cut-off harmonic; complex
        for a damped rotating ring): H f = irfft(rfft(f) · transfer).
    alpha
        Slope α of the compensation force in w [N/m/rad] (already scaled by the law's removed fraction).
    law
        The foundation law (which side of the threshold is reduced).
    u0
        Pre-deformation [m]: the threshold is at d = w + u0 = 0.
    gamma
        Slope γ in ∂w/∂θ [N/m] (C_Er Ω for a rotating ring's convective foundation damping).
    """

    transfer: NDArray[np.complex128]
    alpha: float
    law: FoundationLaw
    u0: float
    gamma: float = 0.0
    factors: SetCache = field(init=False, default_factory=SetCache)
    schur: SetCache = field(init=False, default_factory=SetCache)

    def __post_init__(self) -> None:
        # Complex always, real or not: the compiled routines then exist in one specialisation.
        self.transfer = np.ascontiguousarray(self.transfer, dtype=np.complex128)
        self.m = 2 * (self.transfer.size - 1)
        from . import kernels  # compiled; importing numba is kept out of `import ringtire`

        sp = kernels.spectra(self.transfer, float(self.alpha), float(self.gamma), wave_numbers(self.transfer.size))
        self.slope_spectrum, self.kernel, self.slope_kernel = sp[:3]
        self.gain, self.contraction, self.symmetric = float(sp[3]), float(sp[4]), bool(sp[5])
        self._doubled: dict[bool, NDArray[np.float64]] = {}
        self._mixings: dict[str, tuple[NDArray[Any], ...] | None] = {}

    @property
    def harmonics(self) -> int:
        """The highest harmonic N that H carries."""
        carried = np.flatnonzero(self.transfer)
        return int(carried[-1]) if carried.size else 0

    def reduced(self, w: NDArray[np.float64]) -> NDArray[np.bool_]:
        """The reduced (collapsed or slack) set of the springs at displacement ``w`` (the law's rule at the
        solution's scale max(|w|, |u0|), compiled: :func:`ringtire.engine.kernels.reduced_of`)."""
        from . import kernels

        return kernels.reduced_of(float(self.law.side), np.ascontiguousarray(w, dtype=float), float(self.u0))

    def apply(self, f: NDArray[np.float64]) -> NDArray[np.float64]:
        """H f on the grid (f (m,) [N/rad]); compiled (:func:`ringtire.engine.kernels.product`)."""
        from . import kernels

        return kernels.product(np.ascontiguousarray(f, dtype=float), self.transfer, self.m)

    def slope(self, w: NDArray[np.float64]) -> NDArray[np.float64]:
        """(α + γ∂θ) w on the grid."""
        if self.gamma == 0:
            return self.alpha * w
        return np.fft.irfft(np.fft.rfft(w) * self.slope_spectrum, self.m)

    def block(
        self, rows: NDArray[np.intp], cols: NDArray[np.intp], *, slope: bool = False, transposed: bool = False
    ) -> NDArray[np.float64]:
        """H (or Ĥ = (α + γ∂θ)H) restricted to grid rows × cols, or its transpose (``transposed``: cols × rows, whose
        C-order array is the block in Fortran order); refused beyond the memory limit
        (:func:`~ringtire.solvers.limits.check_memory`, :data:`BLOCK_BYTES_PER_ENTRY`)."""
        nbytes = BLOCK_BYTES_PER_ENTRY * rows.size * cols.size
        if nbytes > 2**20:  # (the check reads the limit's setting: not for the many small blocks)
            check_memory(
                nbytes,
                f"harmonics = {self.harmonics}",
                f"a dense system on {rows.size} × {cols.size} of the grid's {self.m} points",
            )
        doubled = self._doubled.get(slope)
        if doubled is None:  # each kernel twice over: h[i − j + m] needs no modulo (6× faster for a block)
            doubled = self._doubled[slope] = np.concatenate([self.slope_kernel if slope else self.kernel] * 2)
        if rows.size * cols.size > BLOCK_GATHER_ENTRIES:  # one gather of rows and columns, no array of indices
            # The circulant H[i, j] read from h[m] with strides (+1, −1), its transpose with (−1, +1).
            sign = -1 if transposed else 1
            step = sign * doubled.strides[0]
            view = as_strided(doubled[self.m :], shape=(self.m, self.m), strides=(step, -step), writeable=False)
            return view[cols[:, None], rows] if transposed else view[rows[:, None], cols]
        if transposed:
            return np.take(doubled, (rows + self.m)[None, :] - cols[:, None])
        return np.take(doubled, (rows + self.m)[:, None] - cols[None, :])

    def factor(self, chi: NDArray[np.bool_], idx: NDArray[np.intp]) -> tuple[str, object] | None:
        """Factorisation of S = I − Ĥ_CC on the set ``idx``, cached by set: of S itself (Cholesky when symmetric,
        else LU), or, on a set of more points than the k Fourier columns Ĥ carries (FOURIER_SET_RATIO), of the
        k × k matrix of its Woodbury form (:meth:`_fourier_factor`).

        None when S is not positive definite (symmetric) or singular: the set does not hold the ring.
        """
        key = chi.tobytes()
        fac = self.factors.get(key)
        if fac is not None:
            return fac
        k = self.unknowns
        fac = self._fourier_factor(idx) if 0 < FOURIER_SET_RATIO * k < idx.size else self._dense_factor(idx)
        return None if fac is None else self.factors.put(key, fac)

    def _dense_factor(self, idx: NDArray[np.intp]) -> tuple[str, object] | None:
        from scipy.linalg.lapack import dgetrf, dpotrf

        if self.symmetric:
            a = self.block(idx, idx, slope=True)
            np.negative(a, out=a)
            a.flat[:: a.shape[0] + 1] += 1.0
            c, info = dpotrf(a, lower=True, overwrite_a=True, clean=False)
            return None if info != 0 else ("cholesky", c)
        # S built as its transpose in C order, whose transpose LAPACK takes in place (no Fortran-order copy).
        a = self.block(idx, idx, slope=True, transposed=True)
        np.negative(a, out=a)
        a.flat[:: a.shape[0] + 1] += 1.0
        lu, piv, info = dgetrf(a.T, overwrite_a=True)
        return ("lu", (lu, piv)) if _regular(lu, info) else None

    def _fourier_factor(self, idx: NDArray[np.intp]) -> tuple[str, object] | None:
        """S = I − F_C B Fᵀ_C in Woodbury form: Ĥ = F B Fᵀ with F the k orthonormal Fourier columns (:meth:`columns`)
        and B block-diagonal (per harmonic [[t_r, t_i], [−t_i, t_r]] of the slope transfer t̂ = (α + iγn) T_n on
        (cos, sin)); F_C its rows on the set. Then S⁻¹ = I + F_C B (I − G B)⁻¹ Fᵀ_C with the Gram matrix
        G = Fᵀ_C F_C from one FFT (:meth:`gram`): a k × k factorisation and O(|C| k) products instead of the
        |C| × |C| block and its factorisation. Symmetric (γ = 0, real t̂ > 0), with W = F_C B^½ it is
        S⁻¹ = I + W (I − B^½ G B^½)⁻¹ Wᵀ, positive definite exactly when S is (the same non-unit eigenvalues).

        Non-symmetric, B (I − G B)⁻¹ = (B⁻¹ − G)⁻¹ = Q⁻¹, B⁻¹ the blocks of 1/t̂: S⁻¹ = I + F_C Q⁻¹ Fᵀ_C. Q is G
        negated with B⁻¹ added on its diagonal blocks, formed in G's own array (as Qᵀ, whose transpose LAPACK
        factors in place): no k × k temporary (fresh pages cost ~4 µs each here, more than the arithmetic). Q is
        singular exactly when S is: refused with a pivot below 1e-13 of its column's largest entry or of |1/t̂|
        (B⁻¹ scales the columns of Q = (I − G B) B⁻¹). A slope spectrum with a zero (α = 0, no radial springs)
        has no B⁻¹: the set is factorised on its points. The data are (LU of Q, pivots, the set, F)."""
        from scipy.linalg.lapack import dgetrf, dpotrf

        root = self._slope_root()
        inverse = None if root is not None else self._mixing("inverse")
        if root is None and inverse is None:
            return self._dense_factor(idx)
        indicator = np.zeros(self.m)
        indicator[idx] = 1.0
        g = self.gram(indicator)
        if root is not None:  # symmetric: B = diag(t_r) > 0, ``root`` its square root
            inner = np.negative(root[:, None] * g * root[None, :])
            inner.flat[:: inner.shape[0] + 1] += 1.0
            c, info = dpotrf(inner, lower=True, overwrite_a=True, clean=False)
            return None if info != 0 else ("fourier-cholesky", (c, self.fourier_columns()[idx] * root))
        real, cross, partner = inverse
        k = g.shape[0]
        np.negative(g, out=g)  # Qᵀ = B⁻ᵀ − G (G is symmetric): Qᵀ[j, j] += (1/t̂)_r, Qᵀ[j, partner] the cross term
        g.flat[:: k + 1] += real
        g.flat[np.arange(k) * k + partner] += cross
        # The pivots' scale: Q's column maxima, and at least |1/t̂| (Q = M B⁻¹, M = I − G B has a unit diagonal part).
        scale = np.maximum(np.maximum(g.max(axis=1), -g.min(axis=1)), np.hypot(real, cross))
        lu, piv, info = dgetrf(g.T, overwrite_a=True)
        if info < 0 or not np.all(np.abs(np.diag(lu)) > 1e-13 * scale):
            return None
        return ("fourier-lu", (lu, piv, idx, self.fourier_columns()))

    def set_factor(self, d: NDArray[np.float64]) -> NDArray[np.float64] | None:
        """Cholesky factor (lower) of I − L Fᵀ diag(d) F L, L = Λ^½ of :meth:`basis`: the scaled Hessian of a symmetric
        operator's set equations r = d w + b in the Fourier coordinates y = L z of w − w_lin (:func:`ringtire.engine.
        contact.solve_sets`; d = α on the collapsed set, −K_t on the contact set). Its Gram matrix is one FFT of d
        (:meth:`gram`) and the factorisation k × k whatever the sets' sizes. None when it is not positive definite
        (the sets do not hold the ring) or the operator has no such root (:meth:`spectral_root`)."""
        from scipy.linalg.lapack import dpotrf

        from . import kernels  # compiled; importing numba is kept out of `import ringtire`

        root = self.spectral_root()
        if root is None:
            return None
        harm, is_sin, norm = self.columns()
        # L Fᵀ diag(−d) F L in one pass: the Gram matrix of the columns scaled by L (their norms times L), of −d.
        a = kernels.gram(np.negative(d), harm, is_sin, self._scaled_norms())
        a.flat[:: a.shape[0] + 1] += 1.0
        c, info = dpotrf(a.T, lower=True, overwrite_a=True, clean=False)  # (symmetric: its Fortran-order view)
        return None if info != 0 else c

    def _scaled_norms(self) -> NDArray[np.float64]:
        """The columns' norms times Λ^½ (:meth:`set_factor`); cached."""
        if "_norms_root" not in self.__dict__:
            self._norms_root = self.columns()[2] * self.spectral_root()
        return self._norms_root

    def spectral_root(self) -> NDArray[np.float64] | None:
        """Λ^½ of :meth:`basis` when the operator is symmetric with Λ > 0, else None; cached."""
        if "_spectral_root" not in self.__dict__:
            lam = self.transfer.real[self.columns()[0]]
            self._spectral_root = np.sqrt(lam) if self.symmetric and lam.size and np.all(lam > 0) else None
        return self._spectral_root

    def _slope_root(self) -> NDArray[np.float64] | None:
        """√t_r when B of :meth:`_fourier_factor` is diag(t_r) with t_r > 0 (symmetric), else None (its inverse's
        blocks are :meth:`_mixing`'s); cached."""
        if "_root" not in self.__dict__:
            t = (self.slope_spectrum * self.transfer)[self.columns()[0]]
            self._root = np.sqrt(t.real) if self.symmetric and np.all(t.real > 0) else None
        return self._root

    def _mixing(self, kind: str) -> tuple[NDArray[Any], ...] | None:
        """(t_r, ∓t_i, partner) of a block-diagonal matrix on the Fourier columns, cached: per harmonic the blocks
        of 1/t, t = (α + iγn) T_n (``"inverse"``: B⁻¹ of Ĥ = F B Fᵀ) or of 1/(α + iγn) (``"inverse slope"``: B⁻¹
        times the blocks of H); None for an inverse of a zero. X D = X t_r + X[:, partner] (∓t_i) (:func:`_mix_columns`;
        the partner is the other column of the same harmonic)."""
        if kind not in self._mixings:
            harm, is_sin, _ = self.columns()
            s = self.slope_spectrum[harm]
            t = s * self.transfer[harm]
            if not np.all(s):
                self._mixings[kind] = None
                return None
            t = 1 / t if kind == "inverse" else 1 / s
            partner = np.arange(harm.size) + np.where(is_sin, -1, 1) * (harm > 0)
            self._mixings[kind] = (t.real.copy(), np.where(is_sin, t.imag, -t.imag) * (harm > 0), partner)
        return self._mixings[kind]

    def times_blocks(self, x: NDArray[np.float64], kind: str) -> NDArray[np.float64]:
        """X D for rows X on the Fourier columns and D the block-diagonal matrix of :meth:`_mixing`'s ``kind``: the
        contact solves a non-symmetric operator's sets in the coordinates of its factorisation (:meth:`_fourier_factor`,
        :func:`ringtire.engine.contact.solve_sets`)."""
        mixing = self._mixing(kind)
        if mixing is None:
            raise ValueError(f"times_blocks: the slope spectrum has a zero, no {kind!r} blocks")
        return _mix_columns(x, mixing)

    def basis(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """H = F Λ Fᵀ: orthonormal real Fourier columns F (m, k) of the harmonics H carries and their Λ (k,).

        Only for a symmetric operator (real transfer): the energy descent (:mod:`ringtire.engine.energy`)
        solves its sets in these k <= 2N + 1 coordinates.
        """
        return self.fourier_columns(), self.transfer.real[self.columns()[0]]

    def fourier_columns(self) -> NDArray[np.float64]:
        """The orthonormal Fourier columns F (m, k) of :meth:`columns` on the grid, read-only; shared by the
        operators of one grid and harmonics (a rolling resistance search builds one operator a speed)."""
        if getattr(self, "_fourier", None) is None:
            k = self.unknowns
            nbytes = 8 * self.m * k
            check_memory(nbytes, f"harmonics = {self.harmonics}", f"the {k} Fourier columns on {self.m} points")
            build = _fourier_columns if nbytes <= FOURIER_CACHE_BYTES else _fourier_columns.__wrapped__
            self._fourier = build(self.m, self._carried())
        return self._fourier

    def gram(self, d: NDArray[np.float64]) -> NDArray[np.float64]:
        """Fᵀ diag(d) F (k, k) in the basis of :meth:`basis`, from one FFT of d: O(m log m + k²), not O(m k²).

        With A(p) − i B(p) = Σ_j d_j e^{−2πi p j/m}, products of the Fourier columns are sums and differences of
        A and B at k ± l: Σ d cos_k cos_l = (A(k−l) + A(k+l))/2, Σ d sin_k sin_l = (A(k−l) − A(k+l))/2,
        Σ d cos_k sin_l = (B(k+l) − B(k−l))/2 (the constant column is cos_0 with its own norm). Compiled
        (:func:`ringtire.engine.kernels.gram`): 0.3 ms for k = 377, a quarter of the step's Cholesky.
        """
        from . import kernels  # compiled on first use; importing numba is kept out of `import ringtire`

        return kernels.gram(np.ascontiguousarray(d, dtype=float), *self.columns())

    def _carried(self) -> tuple[int, ...]:
        """The harmonics H carries: those of a non-zero transfer (no Nyquist term). Cached."""
        if "_harmonics_carried" not in self.__dict__:
            self._harmonics_carried = tuple(np.flatnonzero(self.transfer[: self.m // 2]).tolist())
        return self._harmonics_carried

    @property
    def unknowns(self) -> int:
        """k, the number of :meth:`columns` (the energy descent's unknowns), counted without building them: a
        cosine and a sine per carried harmonic, the cosine alone for n = 0 (a solver's work budget asks for it)."""
        return fourier_unknowns(self._carried())

    def columns(self) -> tuple[NDArray[np.int64], NDArray[np.bool_], NDArray[np.float64]]:
        """The k columns of :meth:`basis`: each one's harmonic n, whether it is the sine (else the cosine) and
        its norm (1/√M for n = 0, √(2/M) else); their number k is the energy descent's unknowns. Kept (a set solve
        asks for them each time; the shared layout's cache hashes the carried harmonics)."""
        if "_columns" not in self.__dict__:
            self._columns = _fourier_layout(self.m, self._carried())
        return self._columns

    @staticmethod
    def solve(fac: tuple[str, Any], rhs: NDArray[np.float64]) -> NDArray[np.float64]:
        """(I − Ĥ_CC)⁻¹ rhs (rhs: vector or matrix) with a factorisation from :meth:`factor`."""
        from scipy.linalg.lapack import dgetrs, dpotrs

        kind, data = fac
        if kind == "cholesky":
            x, _ = dpotrs(data, rhs, lower=True)
            return x
        if kind == "lu":
            x, _ = dgetrs(*data, rhs)
            return x
        if kind == "fourier-cholesky":
            c, w = data
            return rhs + w @ dpotrs(c, w.T @ rhs, lower=True)[0]
        lu, piv, idx, fourier = data
        fc = fourier[idx]
        return rhs + fc @ dgetrs(lu, piv, fc.T @ rhs)[0]  # I + F_C Q⁻¹ Fᵀ_C


def _regular(lu: NDArray[np.float64], info: int) -> bool:
    """Whether an LU factorisation has no pivot below 1e-13 of its largest entry (the set holds the ring)."""
    return info >= 0 and bool(np.all(np.abs(np.diag(lu)) > 1e-13 * max(lu.max(), -lu.min())))


def _mix_columns(x: NDArray[np.float64], mixing: tuple[NDArray[np.float64], ...]) -> NDArray[np.float64]:
    """X D for a block-diagonal D of :meth:`GridOperator._mixing` (columns of X on the Fourier columns)."""
    real, cross, partner = mixing
    return x * real + x[..., partner] * cross


@lru_cache(maxsize=64)
def _fourier_layout(
    m: int, carried: tuple[int, ...]
) -> tuple[NDArray[np.int64], NDArray[np.bool_], NDArray[np.float64]]:
    """(harmonic, is sine, norm) of the orthonormal cos/sin columns of ``carried`` harmonics on m points (the cosine
    alone for n = 0: sin 0 = 0), shared by the operators of one grid (:meth:`GridOperator.columns`)."""
    harm = np.repeat(np.asarray(carried, dtype=np.int64), 2)
    is_sin = np.tile([False, True], len(carried))
    keep = ~(is_sin & (harm == 0))
    harm, is_sin = harm[keep], is_sin[keep]
    # Left writeable: the compiled Gram kernel takes them, and a read-only array is another type to compile for.
    return harm, is_sin, np.where(harm == 0, 1 / np.sqrt(m), np.sqrt(2 / m))


@lru_cache(maxsize=8)
def _fourier_columns(m: int, carried: tuple[int, ...]) -> NDArray[np.float64]:
    """The columns of :func:`_fourier_layout` on the grid of m points (m, k), read-only."""
    harm, is_sin, norm = _fourier_layout(m, carried)
    arg = 2 * np.pi / m * np.outer(np.arange(m), harm)
    cols = np.where(is_sin, np.sin(arg), np.cos(arg)) * norm
    cols.flags.writeable = False
    return cols


@lru_cache(maxsize=64)
@lru_cache(maxsize=64)
def wave_numbers(size: int) -> NDArray[np.float64]:
    """k = 0..m/2 with the Nyquist term's 0 (it has no derivative); read-only, cached."""
    k = np.arange(size, dtype=float)
    k[-1] = 0.0
    k.flags.writeable = False
    return k


@lru_cache(maxsize=64)
def static_operator(tire: Any, n_max: int, m: int, rotation: Any = None) -> GridOperator:
    """The static grid operator of ``tire``: T_n = K(n)⁻¹_ww (n <= N), α = removed · K_r, on ``m`` points.

    Its constant compensation force is β = α u0 (the reduced springs' pre-load, removed-scaled).

    Rolling at Ω (``rotation``), the reduced springs also lose the convective damping C_Er Ω ∂w/∂θ. Cached
    per (tire, N, M, rotation): a load sweep on one design reuses the operator and its factorisations.
    """
    return foundation_operator(tire.foundation, compliance(tire, n_max, rotation)[:, UR, UR], m, rotation)


def foundation_operator(
    foundation: Any, transfer_ww: NDArray[np.complex128], m: int, rotation: Any = None
) -> GridOperator:
    """The grid operator of ``foundation`` on a ring whose radial compliance per harmonic n = 0..N is
    ``transfer_ww`` (K(n)⁻¹_ww), on ``m`` points: :func:`static_operator` from a compliance already at hand
    (a design study's stacked inverse)."""
    transfer = np.zeros(m // 2 + 1, dtype=complex)
    transfer[: transfer_ww.shape[0]] = transfer_ww
    alpha, gamma = static_slopes(foundation, rotation)
    return GridOperator(transfer=transfer, alpha=alpha, law=foundation.law, u0=foundation.pre_deformation, gamma=gamma)


def static_slopes(foundation: Any, rotation: Any = None) -> tuple[float, float]:
    """(α, γ) of a static operator's reduced springs: the law's removed fraction of K_r and, rolling at Ω, of the
    convective damping C_Er Ω (0 at rest)."""
    removed = foundation.law.removed
    gamma = foundation.c_r * rotation.speed if rotation is not None else 0.0
    return removed * foundation.k_r, removed * gamma


def fourier_unknowns(carried: Any) -> int:
    """k, the Fourier columns of the ``carried`` harmonics (ascending): a cosine and a sine each, the cosine alone
    for n = 0."""
    return 2 * len(carried) - int(len(carried) > 0 and carried[0] == 0)
