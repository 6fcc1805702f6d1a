"""The ``modal`` test of the loaded tire: the belt modes with the contact patch held on a fixed plate,
docs/model.md §22.2.

The tire pressed on a flat plate at a load (:func:`~ringtire.contact.solve_contact`), then linearised about
that state: the tread springs K_t act on the contact arc [θ_r, θ_f] (the plate holds the patch elastically,
frictionless, so tangentially free) and, for a unilateral foundation, the springs of the collapsed arcs are
missing. On the real coefficients of all harmonics (the coupled, space-fixed system of
:func:`~ringtire.solvers.partial.global_matrices`) the stiffness gains K_t Γ_patch on w (Γ the arc's Gram
matrix, docs/model.md §12.5); the damped modes follow from the state-space form with the case's dampers.
The belt modes are those with the largest mass-weighted overlap with the rigid vertical translation
(w, v) = (cos θ, −sin θ), the fore/aft one (sin θ, cos θ) and the rotation (v, β) = (R, 1).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..contact import solve_contact
from ..exceptions import ConvergenceError
from ..model.ring import PHI, UR, UT
from ..params import Tire
from ..solvers.partial import arc_gram, global_matrices, w_indices
from .modal import BeltMode

__all__ = ["LoadedModes", "loaded_modes", "damped_mode", "LOADED_HARMONICS"]

#: Harmonics of the coupled loaded problem (6N + 3 unknowns; the patch of a car tire spans ~2π/20).
LOADED_HARMONICS = 24


def _rigid_vectors(n_max: int, radius: float) -> dict[str, NDArray[np.float64]]:
    """The rigid motions on the global real coefficients (w0, v0, β0; per n: w_c, v_c, β_c, w_s, v_s, β_s)."""
    size = 3 + 6 * n_max
    vertical, fore_aft, rotation = np.zeros(size), np.zeros(size), np.zeros(size)
    vertical[3 + UR], vertical[3 + 3 + UT] = 1.0, -1.0  # w = cos θ, v = −sin θ: the belt moving down
    fore_aft[3 + 3 + UR], fore_aft[3 + UT] = 1.0, 1.0  # w = sin θ, v = cos θ: the belt moving back
    rotation[UT], rotation[PHI] = radius, 1.0
    return {"vertical": vertical, "fore_aft": fore_aft, "rotation": rotation}


@dataclass(frozen=True, eq=False)
class LoadedModes:
    """The loaded tire's belt modes (vertical, fore/aft, rotation) at ``load`` [N], the contact arc [rad]."""

    load: float
    deflection: float
    patch: tuple[float, float]
    vertical: BeltMode
    fore_aft: BeltMode
    rotation: BeltMode

    def to_dict(self) -> dict[str, Any]:
        return {"load": self.load, "deflection": self.deflection, "patch_rad": list(self.patch),
                "vertical": self.vertical.to_dict(), "fore_aft": self.fore_aft.to_dict(),
                "rotation": self.rotation.to_dict()}  # fmt: skip


def loaded_modes(tire: Tire, load: float, *, harmonics: int = LOADED_HARMONICS, **contact: Any) -> LoadedModes:
    """The belt modes of the tire loaded to ``load`` [N] on a flat plate, its hub fixed (module docstring).

    Raises
    ------
    ParameterError
        No density or tread, or a load the tire cannot carry (as :func:`~ringtire.contact.solve_contact`).
    """
    res = solve_contact(tire, None, load=float(load), **contact)
    theta = np.where(res.theta > np.pi, res.theta - 2 * np.pi, res.theta)[res.in_contact]
    step = np.pi / res.theta.size  # half a grid spacing on each side of the outermost rays in contact
    patch = (float(theta.min() - step), float(theta.max() + step))
    mats = global_matrices(tire, harmonics, None, None)
    k, m, c = mats.stiffness.copy(), mats.mass, mats.velocity.copy()
    sel = np.ix_(*(w_indices(harmonics),) * 2)
    k[sel] += tire.tread_stiffness * arc_gram(harmonics, *patch)
    fnd = tire.foundation
    if fnd.unilateral:
        removed = 1.0 - fnd.law.retained if fnd.law.side else 1.0
        for a, b in res.collapsed_arcs:
            gram = arc_gram(harmonics, a, b)
            k[sel] -= removed * fnd.k_r * gram
            c[sel] -= removed * fnd.c_r * gram
    from scipy.linalg import eigh

    _, phi = eigh(k, m)  # the undamped modes, mass-normalised: each belt mode is found among them
    modes = {}
    for name, rigid in _rigid_vectors(harmonics, tire.ring.radius).items():
        j = int(np.argmax((rigid @ m @ phi) ** 2))
        lam, shape = damped_mode(k, m, c, phi[:, j])
        overlap = abs(rigid @ m @ shape) ** 2 / (rigid @ m @ rigid * np.vdot(shape, m @ shape).real)
        omega = float(abs(lam))
        modes[name] = BeltMode(n=0 if name == "rotation" else 1, frequency_hz=omega / (2 * np.pi),
                               damping_ratio=float(-lam.real / omega), rigidity=float(overlap))  # fmt: skip
    return LoadedModes(load=float(load), deflection=res.deflection, patch=patch, **modes)


#: Iterations of :func:`damped_mode` and their tolerance on λ (relative): it converges quadratically from the
#: undamped mode (light damping), in 3-4 iterations to round-off; where the stiffness spans many decades (a
#: near-rigid belt) round-off stops it earlier, and it ends when the change stops falling.
MODE_ITERATIONS, MODE_RTOL = 20, 1e-13


def damped_mode(
    k: NDArray[np.float64], m: NDArray[np.float64], c: NDArray[np.float64], start: NDArray[np.float64]
) -> tuple[complex, NDArray[np.complex128]]:
    """The damped mode (λ with Im λ > 0, shape x) of (λ² M + λ C + K) x = 0 nearest the undamped mode ``start``
    (symmetric K, M, C): inverse iteration x ← (λ² M + λ C + K)⁻¹ (2λ M + C) x with λ the root of the
    Rayleigh functional xᵀ(λ² M + λ C + K) x = 0 nearest the last (the complex-symmetric form, no conjugate).

    Raises
    ------
    ConvergenceError
        No convergence in :data:`MODE_ITERATIONS` iterations.
    """
    x = start.astype(complex)
    lam = complex(-0.5 * (start @ c @ start) / (start @ m @ start), np.sqrt((start @ k @ start) / (start @ m @ start)))
    history = []
    for _ in range(MODE_ITERATIONS):
        a, b, cc = x @ m @ x, x @ c @ x, x @ k @ x
        disc = np.sqrt(b * b - 4 * a * cc)
        roots = ((-b + disc) / (2 * a), (-b - disc) / (2 * a))
        new = min(roots, key=lambda r: abs(r - lam))
        history.append(abs(new - lam))
        done = history[-1] <= MODE_RTOL * abs(new) or (len(history) > 3 and history[-1] >= history[-2])
        lam = complex(new)
        if done:
            return lam, x
        y = np.linalg.solve(lam * lam * m + lam * c + k, (2 * lam * m + c) @ x)
        x = y / np.linalg.norm(y)
    raise ConvergenceError(f"damped_mode: no convergence in {MODE_ITERATIONS} iterations (last λ = {lam:.6g})")
