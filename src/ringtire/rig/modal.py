"""The ``modal`` rig test: in-plane modes of the tire on a fixed hub, the belt's rigid-ring modes identified,
docs/model.md §22.2.

The free, unloaded tire with its hub clamped: the ring's natural frequencies per wave number
(:func:`~ringtire.solvers.modal.natural_frequencies`) and, for the two rigid-body modes of the belt on its
foundation, the damped complex modes of the per-harmonic equation (λ² M + λ C + K(n)) U = 0 (C of the case's
dampers): the belt **rotation** (n = 0, the mode closest to the rigid rotation (v, β) = (R, 1)) and the belt
**translation** (n = 1, the mode closest to (w, v) = (1, i)), their undamped frequencies ω = |λ| and damping
ratios ζ = −Re λ / |λ|.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..model.ring import constraint_basis, damping_matrix, mass_matrix, rigid_modes, section_constants, stiffness
from ..params import Tire
from ..solvers.modal import Modes, natural_frequencies

__all__ = ["BeltMode", "ModalTest", "modal_test", "damped_modes", "belt_mass", "belt_inertia", "RIGID_SHAPES"]

#: The rigid motions of the belt in (w, v, β) amplitudes: n = 0 rotation by 1 rad, n = 1 translation by 1 m.
RIGID_SHAPES = {0: lambda r: np.array([0.0, r, 1.0], dtype=complex), 1: lambda r: np.array([1.0, 1j, 0.0])}
#: Wave numbers of the modal table by default (the flexural modes up to n = 6 lie in a vehicle model's band).
MODAL_HARMONICS = 6


def belt_mass(tire: Tire) -> float:
    """Mass of the ring (the belt) m_b = 2π m0 = 2π ρ A R [kg] (the tread layer is massless)."""
    return 2 * np.pi * section_constants(tire.ring).m0


def belt_inertia(tire: Tire) -> float:
    """Spin inertia of the ring I_b = 2π (m0 R² + 2 m1 R + m2) [kg m²]: the kinetic energy of the rigid rotation
    (v, β) = (R, 1) under the mass matrix of docs/model.md §5."""
    c = section_constants(tire.ring)
    r = tire.ring.radius
    return 2 * np.pi * (c.m0 * r**2 + 2 * c.m1 * r + c.m2)


def damped_modes(tire: Tire, n: int) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Eigenvalues λ (k,) with Im λ >= 0 and shapes (3, k) of (λ² M + λ C + K(n)) U = 0, by the first-order
    (state-space) form on the beam variant's basis; ascending |λ|."""
    mass = mass_matrix(tire.ring)
    t = constraint_basis(tire.ring, [n])[0]
    th = t.conj().T
    k = stiffness(tire, [n])[0]
    if n == 0:
        k = k.real
    m_r, c_r, k_r = th @ mass @ t, th @ damping_matrix(tire) @ t, th @ k @ t
    dof = m_r.shape[0]
    m_inv = np.linalg.inv(m_r)
    a = np.block([[np.zeros((dof, dof)), np.eye(dof)], [-m_inv @ k_r, -m_inv @ c_r]])
    lam, vec = np.linalg.eig(a)
    keep = np.flatnonzero(lam.imag >= -1e-12 * np.abs(lam).max())
    keep = keep[np.argsort(np.abs(lam[keep]))][:dof]
    return lam[keep], t @ vec[:dof, keep]


@dataclass(frozen=True)
class BeltMode:
    """A rigid-ring mode of the belt: wave number ``n``, undamped frequency [Hz], damping ratio [-] and the
    mass-weighted overlap with the rigid motion [-] (1 = the belt moves as a rigid body)."""

    n: int
    frequency_hz: float
    damping_ratio: float
    rigidity: float

    @property
    def omega(self) -> float:
        """Undamped angular frequency [rad/s]."""
        return 2 * np.pi * self.frequency_hz

    def to_dict(self) -> dict[str, Any]:
        return {"n": self.n, "frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "rigidity": self.rigidity}  # fmt: skip


def belt_mode(tire: Tire, n: int) -> BeltMode:
    """The damped mode of wave number ``n`` (0 or 1) closest to the belt's rigid motion :data:`RIGID_SHAPES`."""
    if n in rigid_modes(tire):  # no foundation stiffness against this motion: a free rigid mode
        return BeltMode(n=n, frequency_hz=0.0, damping_ratio=0.0, rigidity=1.0)
    lam, shapes = damped_modes(tire, n)
    mass = mass_matrix(tire.ring)
    rigid = RIGID_SHAPES[n](tire.ring.radius)
    rr = np.vdot(rigid, mass @ rigid).real
    overlap = np.abs(rigid.conj() @ mass @ shapes) ** 2 / (
        rr * np.einsum("ik,ij,jk->k", shapes.conj(), mass, shapes).real
    )
    j = int(np.argmax(overlap))
    omega = float(np.abs(lam[j]))
    return BeltMode(n=n, frequency_hz=omega / (2 * np.pi), damping_ratio=float(-lam[j].real / omega),
                    rigidity=float(overlap[j]))  # fmt: skip


@dataclass(frozen=True, eq=False)
class ModalTest:
    """The modal test's modes table, the belt's rotation (n = 0) and translation (n = 1) modes, m_b and I_b;
    ``loaded``: the loaded tire's belt modes (:func:`ringtire.rig.loaded.loaded_modes`) when run."""

    modes: Modes
    rotation: BeltMode
    translation: BeltMode
    belt_mass: float
    belt_inertia: float
    loaded: Any = None

    def to_dict(self) -> dict[str, Any]:
        return {
            **({"loaded": self.loaded.to_dict()} if self.loaded is not None else {}),
            "modes": self.modes.table(),
            "belt_rotation": self.rotation.to_dict(),
            "belt_translation": self.translation.to_dict(),
            "belt_mass": self.belt_mass,
            "belt_inertia": self.belt_inertia,
        }


def modal_test(tire: Tire, harmonics: int = MODAL_HARMONICS) -> ModalTest:
    """Modes of the unloaded tire on a clamped hub for n = 0..harmonics, and its belt modes.

    A belt motion the foundation does not resist (K_θ = 0: the rotation) is a mode of frequency 0.

    Raises
    ------
    ParameterError
        No density (``mass_matrix``).
    """
    modes = natural_frequencies(tire, harmonics)
    return ModalTest(modes=modes, rotation=belt_mode(tire, 0), translation=belt_mode(tire, 1),
                     belt_mass=belt_mass(tire), belt_inertia=belt_inertia(tire))  # fmt: skip
