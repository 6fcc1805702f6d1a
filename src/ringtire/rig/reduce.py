"""The reduction of the rig results to rigid-ring (MF-Swift) parameters, docs/model.md §22.3.

* belt mass m_b and inertia I_b: the ring's (:func:`~ringtire.rig.modal.belt_mass`, ``belt_inertia``);
* translation stiffness c_b = m_b ω_1² and damping k_b = 2 ζ_1 m_b ω_1 from the n = 1 belt mode, rotation
  c_bθ = I_b ω_0², k_bθ = 2 ζ_0 I_b ω_0 from the n = 0 belt mode (the mass-and-frequency identification of
  [Zegelaar1998]; the ring's own mode, not a closed form, so a flexible belt's reduction keeps its modes);
* the total vertical curve F = c1 δ + c2 δ² of the vertical test; the residual stiffness in series,
  c_rz = 1/(1/C_z − 1/c_b) at the nominal load with C_z the tangent stiffness there;
* the vertical damping of the series pair at low frequency, k_z = k_b (c_rz/(c_b + c_rz))²;
* the contact-patch form Q_RA1, Q_RA2 of the footprint test;
* the speed terms Q_V1, Q_V2 of the vertical force from the steady rolling contact at FNOMIN's deflection
  (:func:`~ringtire.rig.vertical.speed_test`).

References
----------
.. [Zegelaar1998] P. W. A. Zegelaar, The dynamic response of tyres to brake torque variations and road
   unevennesses, PhD diss., TU Delft, 1998.
.. [Pacejka2012] H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012, Ch. 9.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from ..exceptions import ParameterError
from ..rigidring import RigidRing
from .envelope import EnvelopeTest, envelope_test
from .modal import ModalTest, modal_test
from .vertical import FootprintTest, SpeedTest, VerticalTest, footprint_test, speed_test, vertical_test

__all__ = ["Reduction", "reduce", "run_rigs", "UNITS"]


@dataclass(frozen=True, eq=False)
class Reduction:
    """The rigid-ring model and the rig results it came from, at the nominal load ``fnomin`` [N]."""

    model: RigidRing
    fnomin: float
    vertical: VerticalTest
    footprint: FootprintTest
    modal: ModalTest
    speed: SpeedTest | None = None

    @property
    def nominal_stiffness(self) -> float:
        """Tangent vertical stiffness C_z [N/m] of the fit at the nominal load."""
        return self.vertical.stiffness_at(self.fnomin)

    @property
    def residual_stiffness(self) -> float:
        """Residual vertical stiffness c_rz [N/m] in series with the belt's c_b, at the nominal load."""
        return self.model.residual_stiffness(self.fnomin)

    @property
    def vertical_damping(self) -> float:
        """Low-frequency vertical damping of the belt damper in series with the residual spring [N s/m]."""
        cb, crz = self.model.belt_stiffness, self.residual_stiffness
        return self.model.belt_damping * (crz / (cb + crz)) ** 2

    def to_dict(self) -> dict[str, Any]:
        return {
            **self.model.to_dict(),
            "fnomin": self.fnomin,
            "nominal_vertical_stiffness": self.nominal_stiffness,
            "residual_vertical_stiffness": self.residual_stiffness,
            "vertical_damping": self.vertical_damping,
            "translation_frequency_hz": self.modal.translation.frequency_hz,
            "translation_damping_ratio": self.modal.translation.damping_ratio,
            "rotation_frequency_hz": self.modal.rotation.frequency_hz,
            "rotation_damping_ratio": self.modal.rotation.damping_ratio,
            "q_ra1": self.footprint.q_ra1,
            "q_ra2": self.footprint.q_ra2,
            **({"q_v1": self.speed.q_v1, "q_v2": self.speed.q_v2, "longvl": self.speed.reference_speed}
               if self.speed is not None else {}),
        }  # fmt: skip


def reduce(vertical: VerticalTest, footprint: FootprintTest, modal: ModalTest, *, fnomin: float) -> Reduction:
    """The rigid-ring parameters from the three rig tests, at the nominal load ``fnomin`` [N].

    Raises
    ------
    ParameterError
        ``fnomin`` outside (0, the vertical test's maximum load], a belt mode of frequency 0 (no foundation
        stiffness against it), or a vertical stiffness not below the belt's (no residual spring in series).
    """
    if not (0 < fnomin <= vertical.sweep.max_load):
        raise ParameterError(
            f"fnomin = {fnomin!r} N: must be > 0 and <= the vertical test's maximum load {vertical.sweep.max_load:g} N"
        )
    for mode, name in ((modal.translation, "translation (n = 1)"), (modal.rotation, "rotation (n = 0)")):
        if not mode.frequency_hz > 0:
            raise ParameterError(
                f"the belt's {name} mode has frequency 0 Hz (no foundation stiffness against it: k_theta = 0?): "
                "no rigid-ring reduction"
            )
    tr, ro = modal.translation, modal.rotation
    model = RigidRing(
        unloaded_radius=vertical.sweep.tire.outer_radius,
        belt_mass=modal.belt_mass,
        belt_inertia=modal.belt_inertia,
        belt_stiffness=modal.belt_mass * tr.omega**2,
        belt_damping=2 * tr.damping_ratio * modal.belt_mass * tr.omega,
        rotation_stiffness=modal.belt_inertia * ro.omega**2,
        rotation_damping=2 * ro.damping_ratio * modal.belt_inertia * ro.omega,
        vertical_c1=vertical.c1,
        vertical_c2=vertical.c2,
    )
    cz = vertical.stiffness_at(fnomin)
    if not cz < model.belt_stiffness:
        raise ParameterError(
            f"vertical stiffness {cz:.6g} N/m at fnomin = {fnomin:g} N >= the belt's translation stiffness "
            f"{model.belt_stiffness:.6g} N/m: no residual spring in series (docs/model.md §22.3)"
        )
    return Reduction(model=model, fnomin=float(fnomin), vertical=vertical, footprint=footprint, modal=modal)


#: Units of the rig documents' keys (the JSON of ``ringtire rig`` and ``ringtire export``).
UNITS = {
    "max_load": "N", "deflection": "m", "force_z": "N", "secant_stiffness": "N/m", "tangent_stiffness": "N/m",
    "c1": "N/m", "c2": "N/m^2", "rms_relative": "-", "rms_relative_quadratic": "-", "contact_length": "m", "q_ra1": "-", "q_ra2": "-",
    "vertical_stiffness": "N/m", "frequency_hz": "Hz", "damping_ratio": "-", "rigidity": "-", "belt_mass": "kg",
    "belt_inertia": "kg m^2", "unloaded_radius": "m", "belt_stiffness": "N/m", "belt_damping": "N s/m",
    "rotation_stiffness": "N m/rad", "rotation_damping": "N m s/rad", "vertical_c1": "N/m", "vertical_c2": "N/m^2",
    "fnomin": "N", "nominal_load": "N", "nominal_vertical_stiffness": "N/m", "residual_vertical_stiffness": "N/m",
    "vertical_damping": "N s/m", "translation_frequency_hz": "Hz", "translation_damping_ratio": "-",
    "rotation_frequency_hz": "Hz", "rotation_damping_ratio": "-", "ellips_length": "-", "ellips_height": "-",
    "ellips_order": "-", "ellips_shift": "-", "load": "N", "position": "m", "force_x": "N", "model_force_x": "N",
    "model_force_z": "N", "q_v1": "-", "q_v2": "-", "longvl": "m/s", "speed": "m/s", "reference_speed": "m/s", "speed_km_h": "km/h",
    "t": "s", "spectrum": "N s (per force), Hz (frequency_hz)",
    "peaks": "N", "seconds": "s",
}  # fmt: skip


#: Loads of the envelope test, in nominal loads.
ENVELOPE_LOADS = (0.5, 1.0, 1.5)


def run_rigs(
    tire: Any,
    *,
    fnomin: float,
    max_load: float,
    modal_harmonics: int = 6,
    points: int = 12,
    hoop_tension: str = "consistent",
    **contact: Any,
) -> tuple[Reduction, EnvelopeTest]:
    """The vertical (at rest and at speed, hoop tension ``hoop_tension``), footprint, modal and envelope tests
    of ``tire`` (contact options ``contact`` as for :func:`~ringtire.rig.vertical.load_sweep`), the reduction
    at ``fnomin`` [N] and the envelope fit (at :data:`ENVELOPE_LOADS` × fnomin, those within ``max_load``)."""
    vertical = vertical_test(tire, max_load, points=points, nominal_load=fnomin, **contact)
    footprint = footprint_test(tire, max_load, fnomin=fnomin, vertical=vertical)
    red = reduce(vertical, footprint, modal_test(tire, modal_harmonics), fnomin=fnomin)
    speeds = speed_test(tire, vertical.deflection_at(fnomin), tangent_stiffness=red.nominal_stiffness,
                        hoop_tension=hoop_tension, **contact)  # fmt: skip
    red = dataclasses.replace(red, speed=speeds)
    loads = [f * fnomin for f in ENVELOPE_LOADS if f * fnomin <= max_load]
    envelope = envelope_test(tire, loads, footprint=footprint, c1=vertical.c1, c2=vertical.c2, **contact)
    return red, envelope
