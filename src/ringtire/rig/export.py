"""The rigid-ring parameters as MF-Tyre/MF-Swift 6.2 ``.tir`` keys, docs/model.md §22.5.

Each key is defined as in the MF-Tyre/MF-Swift 6.2 property file ([TNO2013]; [Pacejka2012] Ch. 9 for the
rigid ring, Sec. 4.3 for the vertical force) and computed from a :class:`~ringtire.rig.reduce.Reduction`.
:data:`NOT_COMPUTED` lists the keys of the sections written that an in-plane ring cannot or does not yet fill,
each with the reason; they are never written.

References
----------
.. [TNO2013] MF-Tyre/MF-Swift 6.2 Equation Manual and Help Manual, TNO Automotive / TASS, Helmond, 2013.
.. [Pacejka2012] H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012.
"""

from __future__ import annotations

from ..io.tir import TirEntry
from .envelope import EnvelopeTest
from .reduce import Reduction
from .vertical import LONGVL

__all__ = ["tir_entries", "NOT_COMPUTED"]

#: Keys of the sections ringtire writes that it leaves alone, and why.
NOT_COMPUTED = {
    "INERTIA": {
        "MASS IXX IYY": "the whole tire's mass and inertia: the ring model carries only the belt's (the sidewalls, "
        "beads and air are massless springs)",
        "BELT_IXX": "out of plane: the ring model is in-plane",
    },
    "VERTICAL": {
        "BREFF DREFF FREFF": "the effective rolling radius: the ring's contact is frictionless (no tread shear, no "
        "slip), so the model has no effective rolling radius of its own (its rolls take R_t - d as an input)",
        "BOTTOM_OFFST BOTTOM_STIFF": "bottoming: the ring model has no rim-contact stiffness; a load that brings "
        "the ring to [contact] rim_radius is refused, so there is no bottomed curve to fit",
        "MC_CONTOUR_A MC_CONTOUR_B Q_FCX Q_FCY Q_CAM PFZ1 Q_FCY2 Q_CAM1 Q_CAM2 Q_CAM3 Q_FYS1 Q_FYS2 Q_FYS3": (
            "camber, lateral-force, pressure and contour effects: out of plane or not varied"
        ),
    },
    "STRUCTURAL": {
        "LONGITUDINAL_STIFFNESS PCFX1 PCFX2 PCFX3": "the tread has no shear stiffness and the contact is frictionless "
        "in the ring model: no longitudinal stiffness of the loaded tire",
        "LATERAL_STIFFNESS YAW_STIFFNESS FREQ_LAT FREQ_YAW DAMP_LAT DAMP_YAW PCFY1 PCFY2 PCFY3 PCMZ1": "out of plane",
        "DAMP_VLOW": "a numerical low-speed damping of the slip model, not a tire property",
        "Q_BVX Q_BVT": "load and speed influence on the belt's in-plane stiffnesses: the loaded modal test gives the "
        "belt modes at FNOMIN (ringtire rig modal), but ringtire does not implement the published expression "
        "these coefficients enter",
    },
    "CONTACT_PATCH": {
        "Q_RB1 Q_RB2": "the contact width: the ring model is in-plane (its width is fixed)",
        "ELLIPS_MAX_STEP ELLIPS_NWIDTH ELLIPS_NLENGTH ENV_C1 ENV_C2": "the enveloping model's numerics and "
        "lateral cams (an in-plane ring fits only the two-cam shape and spacing)",
    },
    "MF coefficients": {"[*_COEFFICIENTS] [SCALING_COEFFICIENTS]": "slip forces and moments: frictionless contact"},
}


def tir_entries(
    red: Reduction,
    envelope: EnvelopeTest | None = None,
    *,
    rim_radius: float | None = None,
    longvl: float | None = None,
) -> list[TirEntry]:
    """The .tir keys of a reduction, in the order of the published files, SI units. Q_V1, Q_V2 are for the
    reference speed ``longvl`` [m/s] (a base file's [MODEL] LONGVL); without it LONGVL = 16.7 m/s is written."""
    m, r0, fz0 = red.model, red.model.unloaded_radius, red.fnomin
    tire = red.vertical.sweep.tire
    v0 = LONGVL if longvl is None else float(longvl)
    entries = [] if longvl is not None else [
        TirEntry("MODEL", "LONGVL", v0, "m/s", "reference speed V0 of the speed terms Q_V1, Q_V2")
    ]  # fmt: skip
    entries += [
        TirEntry("DIMENSION", "UNLOADED_RADIUS", r0, "m", "free tyre radius: the tread surface R_t"),
        TirEntry("DIMENSION", "WIDTH", tire.ring.width, "m", "nominal section width: the ring's width b"),
    ]
    if rim_radius:
        entries.append(TirEntry("DIMENSION", "RIM_RADIUS", rim_radius, "m", "nominal rim radius: [contact] rim_radius"))
    entries += [
        TirEntry("INERTIA", "BELT_MASS", m.belt_mass, "kg", "belt mass m_b = 2 pi rho A R"),
        TirEntry("INERTIA", "BELT_IYY", m.belt_inertia, "kg m^2", "belt spin inertia I_b about y"),
        TirEntry("VERTICAL", "FNOMIN", fz0, "N", "nominal wheel load, as given"),
        TirEntry("VERTICAL", "VERTICAL_STIFFNESS", red.nominal_stiffness, "N/m",
                 "tyre vertical stiffness C_z: tangent of the flat-plate test at FNOMIN"),
        TirEntry("VERTICAL", "VERTICAL_DAMPING", red.vertical_damping, "N s/m",
                 "tyre vertical damping: belt damper in series with the residual spring, low frequency"),
    ]  # fmt: skip
    if red.speed is not None:
        q_v1, q_v2 = red.speed.coefficients(v0)
        entries += [
            TirEntry("VERTICAL", "Q_RE0", 1.0, "-", "ratio of free tyre radius with nominal radius: R0 at rest"),
            TirEntry("VERTICAL", "Q_V1", q_v1, "-",
                     "tyre radius increase with speed: equivalent, from F_z of the steady rolling contact"),
            TirEntry("VERTICAL", "Q_V2", q_v2, "-", "vertical stiffness increase with speed (as Q_V1)"),
        ]  # fmt: skip
    entries += [
        TirEntry("VERTICAL", "Q_FZ2", m.vertical_c2 * r0**2 / fz0, "-",
                 "quadratic term in load vs deflection: F/FNOMIN = q1 d/R0 + Q_FZ2 (d/R0)^2"),
        TirEntry("STRUCTURAL", "FREQ_LONG", red.modal.translation.frequency_hz, "Hz",
                 "undamped frequency fore/aft and vertical mode: the belt translation n = 1, unloaded, fixed rim"),
        TirEntry("STRUCTURAL", "FREQ_WINDUP", red.modal.rotation.frequency_hz, "Hz",
                 "undamped frequency wind-up mode: the belt rotation n = 0, unloaded, fixed rim"),
        TirEntry("STRUCTURAL", "DAMP_LONG", red.modal.translation.damping_ratio, "-",
                 "dimensionless damping fore/aft and vertical mode"),
        TirEntry("STRUCTURAL", "DAMP_WINDUP", red.modal.rotation.damping_ratio, "-",
                 "dimensionless damping wind-up mode"),
        TirEntry("STRUCTURAL", "DAMP_RESIDUAL", 0.0, "s",
                 "residual damping (proportional to stiffness): the tread layer is undamped"),
        TirEntry("CONTACT_PATCH", "Q_RA1", red.footprint.q_ra1, "-",
                 "square root term in contact length: a/R0 = Q_RA2 F/(C_z R0) + Q_RA1 sqrt(F/(C_z R0))"),
        TirEntry("CONTACT_PATCH", "Q_RA2", red.footprint.q_ra2, "-", "linear term in contact length"),
    ]  # fmt: skip
    if envelope is not None:
        pae, pbe, ce, pls = envelope.parameters
        entries += [
            TirEntry(
                "CONTACT_PATCH", "ELLIPS_SHIFT", pls, "-", "scaling of distance between front and rear ellipsoid: l_s/a"
            ),
            TirEntry("CONTACT_PATCH", "ELLIPS_LENGTH", pae, "-", "semimajor axis of ellipsoid: a_e/R0"),
            TirEntry("CONTACT_PATCH", "ELLIPS_HEIGHT", pbe, "-", "semiminor axis of ellipsoid: b_e/R0"),
            TirEntry("CONTACT_PATCH", "ELLIPS_ORDER", ce, "-", "order of ellipsoid c_e"),
        ]
    return entries
