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

import math

from ..enveloping import TwoCam
from ..exceptions import ParameterError
from ..io.tir import TirEntry, TirFile
from ..rigidring import RigidRing
from .envelope import EnvelopeTest
from .reduce import Reduction
from .vertical import LONGVL

__all__ = ["tir_entries", "NOT_COMPUTED", "rigid_ring_from_tir", "two_cam_from_tir"]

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


def rigid_ring_from_tir(tir: TirFile) -> RigidRing:
    """The rigid ring of a .tir file's keys (the inverse of :func:`tir_entries`, docs/model.md §22.3, §22.5):
    c_b = m_b ω_1², k_b = 2 ζ_1 m_b ω_1 (ω_1 = 2π FREQ_LONG, ζ_1 = DAMP_LONG), the same for the wind-up mode,
    c2 = Q_FZ2 F_z0/R0² and c1 = q_Fz1 F_z0/R0 with q_Fz1 = √((C_z R0/F_z0)² − 4 Q_FZ2).

    Raises
    ------
    KeyError
        A key it needs is missing (naming the key and section).
    ParameterError
        Values that give no rigid ring (as :class:`~ringtire.rigidring.RigidRing`), or C_z² R0² < 4 Q_FZ2 F_z0².
    """

    def get(section: str, key: str) -> float:
        return float(tir.get(section, key))

    r0, fz0 = get("DIMENSION", "UNLOADED_RADIUS"), get("VERTICAL", "FNOMIN")
    cz, q2 = get("VERTICAL", "VERTICAL_STIFFNESS"), get("VERTICAL", "Q_FZ2")
    m_b, i_b = get("INERTIA", "BELT_MASS"), get("INERTIA", "BELT_IYY")
    w1, w0 = 2 * math.pi * get("STRUCTURAL", "FREQ_LONG"), 2 * math.pi * get("STRUCTURAL", "FREQ_WINDUP")
    square = (cz * r0 / fz0) ** 2 - 4 * q2
    if not square > 0:
        raise ParameterError(f"{tir.source}: (C_z R0/FNOMIN)^2 - 4 Q_FZ2 = {square:.6g}: no vertical curve")
    return RigidRing(
        unloaded_radius=r0, belt_mass=m_b, belt_inertia=i_b, belt_stiffness=m_b * w1**2,
        belt_damping=2 * get("STRUCTURAL", "DAMP_LONG") * m_b * w1, rotation_stiffness=i_b * w0**2,
        rotation_damping=2 * get("STRUCTURAL", "DAMP_WINDUP") * i_b * w0, vertical_c1=math.sqrt(square) * fz0 / r0,
        vertical_c2=q2 * fz0 / r0**2,
    )  # fmt: skip


def two_cam_from_tir(tir: TirFile, load: float) -> TwoCam:
    """The two-cam model of a .tir file's ELLIPS_* keys at ``load`` [N]: its spacing ELLIPS_SHIFT × a with the
    half contact length a/R0 = Q_RA2 ρ + Q_RA1 √ρ, ρ = load/(C_z R0) (docs/model.md §22.1, §22.6)."""
    r0 = float(tir.get("DIMENSION", "UNLOADED_RADIUS"))
    rho = load / (float(tir.get("VERTICAL", "VERTICAL_STIFFNESS")) * r0)
    a = r0 * (
        float(tir.get("CONTACT_PATCH", "Q_RA2")) * rho + float(tir.get("CONTACT_PATCH", "Q_RA1")) * math.sqrt(rho)
    )
    return TwoCam(
        half_length=float(tir.get("CONTACT_PATCH", "ELLIPS_LENGTH")) * r0,
        height=float(tir.get("CONTACT_PATCH", "ELLIPS_HEIGHT")) * r0,
        order=float(tir.get("CONTACT_PATCH", "ELLIPS_ORDER")),
        spacing=float(tir.get("CONTACT_PATCH", "ELLIPS_SHIFT")) * a,
    )
