"""``ringtire rig`` (virtual rig tests) and ``ringtire export tir`` (the rigid-ring .tir file), docs/model.md §22."""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any

from ..exceptions import ParameterError
from ..io.config import Case, read_case
from ..version import __version__
from .core import (
    EXIT_OK,
    HARMONICS,
    Range,
    arg,
    case_file,
    command,
    emit,
    out,
    output_file,
    outputs,
    require_density,
    section,
)

__all__ = ["RIG_TESTS"]

#: The rig tests of ``ringtire rig`` and what each needs of the case.
RIG_TESTS = ("vertical", "footprint", "modal", "envelope", "cleat")
#: Maximum load by default, in nominal loads (the range of a vehicle's wheel load over bumps).
MAX_LOAD_FACTOR = 2.0
LOAD = Range(0, 1e7, open_low=True)

_LOAD_OPTIONS = (
    arg("--load", type=float, metavar="N", check=LOAD, help="nominal load FNOMIN [N] (default: [contact] load)"),
    arg("--max-load", type=float, metavar="N", check=LOAD, help="largest load of the sweep [N] (default 2 x FNOMIN)"),
    arg("--points", type=int, default=12, metavar="K", check=Range(low=3), help="deflections of the sweep (12)"),
    arg("--harmonics", type=int, metavar="N", check=HARMONICS, help="cut-off harmonic (overrides [contact])"),
)


def _loads(case: Case, args: argparse.Namespace) -> tuple[float, float]:
    """(FNOMIN, max load) [N] from the options or the case's [contact] load."""
    fnomin = args.load if args.load is not None else (case.contact.load if case.contact is not None else None)
    if fnomin is None:
        raise ParameterError(f"{case.source}: give --load N (the nominal load) or [contact] load")
    max_load = args.max_load if args.max_load is not None else MAX_LOAD_FACTOR * fnomin
    if not fnomin <= max_load:
        raise ParameterError(f"--max-load {max_load:g} N: must be >= the nominal load {fnomin:g} N")
    return float(fnomin), float(max_load)


def _speeds(text: str) -> list[float]:
    """``"20,40,60"`` [km/h] → [20.0, 40.0, 60.0] (an argparse type)."""
    try:
        values = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated speeds (km/h), got {text!r}") from None
    if not values or not all(0 < v < 1000 for v in values):
        raise argparse.ArgumentTypeError(f"expected speeds > 0 and < 1000 km/h, got {text!r}")
    return values


def _cleat_road(case: Case) -> Any:
    """The case's [road] if it is a cleat, else the envelope test's rectangular cleat."""
    from ..rig.envelope import default_obstacles
    from ..roads import Cleat

    return case.road if isinstance(case.road, Cleat) else default_obstacles(case.tire)[1]


def _contact(case: Case, args: argparse.Namespace) -> dict[str, Any]:
    """The contact options of the sweep: the case's [contact] (checked for a tread) with --harmonics."""
    options = case.contact_options(load=1.0, harmonics=args.harmonics)  # the load is the sweep's, not this one
    return {
        k: v for k, v in options.solver_kwargs().items() if k in ("harmonics", "grid_points", "rim_radius", "method")
    }


def _modal(case: Case, args: argparse.Namespace) -> tuple[Any, list[str]]:
    """The unloaded modes; with a tread and a load (FNOMIN) also the loaded tire's belt modes."""
    from .. import rig

    result = rig.modal_test(case.tire, args.modes)
    rot, tr = result.rotation, result.translation
    lines = [
        f"belt rotation (n = 0): {rot.frequency_hz:.4g} Hz, damping ratio {rot.damping_ratio:.4g}",
        f"belt translation (n = 1): {tr.frequency_hz:.4g} Hz, damping ratio {tr.damping_ratio:.4g}",
        f"belt mass {result.belt_mass:.4g} kg, spin inertia {result.belt_inertia:.4g} kg m^2",
    ]
    has_load = args.load is not None or (case.contact is not None and case.contact.load is not None)
    if case.tire.tread is not None and has_load:
        from ..rig.loaded import loaded_modes

        fnomin, _ = _loads(case, args)
        contact = _contact(case, args)
        loaded = loaded_modes(case.tire, fnomin, **contact)
        result = dataclasses.replace(result, loaded=loaded)
        lines.append(
            f"loaded to {fnomin:g} N on a plate: vertical {loaded.vertical.frequency_hz:.4g} Hz (ζ "
            f"{loaded.vertical.damping_ratio:.3g}), fore/aft {loaded.fore_aft.frequency_hz:.4g} Hz (ζ "
            f"{loaded.fore_aft.damping_ratio:.3g}), rotation {loaded.rotation.frequency_hz:.4g} Hz"
        )
    return result, lines


def _flat_plate(case: Case, args: argparse.Namespace) -> tuple[Any, list[str]]:
    from .. import rig

    fnomin, max_load = _loads(case, args)
    contact = _contact(case, args)
    vertical = rig.vertical_test(case.tire, max_load, points=args.points, nominal_load=fnomin, **contact)
    if args.test == "vertical":
        lines = [
            f"F = c1 d + c2 d^2 through the ring's force and tangent at {fnomin:g} N: c1 = {vertical.c1:.6g} N/m, "
            f"c2 = {vertical.c2:.6g} N/m^2 (RMS {vertical.fit_rms:.2%} of the maximum load)",
            f"tangent stiffness at {fnomin:g} N: {vertical.stiffness_at(fnomin):.6g} N/m; deflection at "
            f"{max_load:g} N: {vertical.sweep.deflection[-1] * 1e3:.4g} mm",
        ]
        if case.tire.ring.density is not None:  # the case rotates: the speed terms too
            from ..rig.vertical import speed_test

            speed = speed_test(case.tire, vertical.deflection_at(fnomin), tangent_stiffness=vertical.stiffness_at(fnomin),
                               hoop_tension=case.hoop_tension, **contact)  # fmt: skip
            vertical = dataclasses.replace(vertical, speed=speed)
            lines.append(f"at speed (fixed deflection {speed.deflection * 1e3:.4g} mm): F_z {speed.force_z[0]:.5g} N at "
                         f"rest, {speed.force_z[-1]:.5g} N at {speed.speed[-1] * 3.6:.3g} km/h; Q_V1 = {speed.q_v1:.4g}, "
                         f"Q_V2 = {speed.q_v2:.4g} (LONGVL {speed.reference_speed:g} m/s)")  # fmt: skip
        return vertical, lines
    result = rig.footprint_test(case.tire, max_load, fnomin=fnomin, vertical=vertical)
    length = result.sweep.contact_length
    return result, [
        f"a/R0 = Q_RA2 F/(C_z R0) + Q_RA1 sqrt(F/(C_z R0)): Q_RA1 = {result.q_ra1:.5g}, Q_RA2 = "
        f"{result.q_ra2:.5g} (C_z = {result.vertical_stiffness:.6g} N/m; RMS {result.fit_rms:.2%})",
        f"contact length {length[0] * 1e3:.4g} .. {length[-1] * 1e3:.4g} mm",
    ]


def _rolling(case: Case, args: argparse.Namespace) -> tuple[Any, list[str]]:
    """The envelope test, or the cleat test with the rigid ring reduced from the other tests."""
    from .. import rig
    from ..rig.cleat import DEFAULT_SPEEDS_KMH
    from ..rig.reduce import ENVELOPE_LOADS

    fnomin, max_load = _loads(case, args)
    contact = _contact(case, args)
    if args.test == "envelope":
        vertical = rig.vertical_test(case.tire, max_load, points=args.points, nominal_load=fnomin, **contact)
        footprint = rig.footprint_test(case.tire, max_load, fnomin=fnomin, vertical=vertical)
        loads = [f * fnomin for f in ENVELOPE_LOADS if f * fnomin <= max_load]
        env = rig.envelope_test(case.tire, loads, footprint=footprint, c1=vertical.c1, c2=vertical.c2, **contact)
        pae, pbe, ce, pls = env.parameters
        return env, [
            f"ELLIPS_LENGTH = {pae:.4g}, ELLIPS_HEIGHT = {pbe:.4g}, ELLIPS_ORDER = {ce:.4g}, ELLIPS_SHIFT = {pls:.4g}",
            *(f"{getattr(p.obstacle, 'label', p.obstacle)} at {p.load:g} N: F_z RMS {env.rms(p):.2%} of its peak"
              for p in env.passes),
        ]  # fmt: skip
    red, env = rig.run_rigs(case.tire, fnomin=fnomin, max_load=max_load, points=args.points,
                            hoop_tension=case.hoop_tension, **contact)  # fmt: skip
    speeds = [v / 3.6 for v in (args.speeds or DEFAULT_SPEEDS_KMH)]
    result = rig.cleat_test(case.tire, _cleat_road(case), load=fnomin, speeds=speeds, harmonics=contact["harmonics"],
                            grid_points=contact.get("grid_points"), hoop_tension=case.hoop_tension, rigid=red.model,
                            envelope=env, half_length=float(red.footprint.half_length(fnomin)))  # fmt: skip
    lines = []
    for run in result.runs:
        p = run.peaks()
        measured = (f", {p['measured_road_force_z_max']:.5g} on the measured effective road"
                    if "measured_road_force_z_max" in p else "")  # fmt: skip
        lines.append(f"{run.speed * 3.6:g} km/h: peak F_z {p['force_z_max']:.5g} N (rigid ring {p['rigid_force_z_max']:.5g}"
                     f"{measured}), F_x {p['force_x_min']:.4g} .. {p['force_x_max']:.4g} N (rigid ring "
                     f"{p['rigid_force_x_min']:.4g} .. {p['rigid_force_x_max']:.4g}); {run.seconds:.3g} s (rigid ring "
                     f"{run.rigid_seconds:.2g} s)")  # fmt: skip
    return result, lines


@command(
    "rig",
    "virtual rig tests: vertical (load-deflection), footprint (contact length), modal (belt modes, fixed hub)",
    arg("test", choices=RIG_TESTS, help="the rig test"),
    case_file("case file: [ring] (density for modal), [foundation], [tread], [contact]"),
    *outputs(json="the test's results (SI, with units)", plot="the test's figure"),
    *_LOAD_OPTIONS,
    arg("--modes", type=int, default=6, metavar="N", check=Range(low=1, high=100), help="modal: wave numbers 0..N"),
    arg("--speeds", type=_speeds, default=None, metavar="V1,V2,...", help="cleat: road speeds [km/h] (20,40,60)"),
    arg("--tydex", type=output_file, metavar="OUT.tdx", help="vertical, footprint, cleat: also a TYDEX-style file"),
)
def cmd_rig(args: argparse.Namespace) -> int:
    """Run one rig test; print its summary; write the requested outputs."""
    from .. import rig

    if args.tydex is not None and args.test in ("modal", "envelope"):
        raise ParameterError(f"--tydex: the {args.test} test has no TYDEX channels (vertical, footprint, cleat do)")
    if args.tydex is not None and not args.tydex.parent.is_dir():
        raise ParameterError(f"--tydex {args.tydex}: the folder {args.tydex.parent} does not exist (create it first)")
    case = read_case(args.case)
    if args.test in ("modal", "cleat"):
        require_density(case, f"the {args.test} test needs the ring's mass")
    if args.test == "modal":
        result, lines = _modal(case, args)
    elif args.test in ("vertical", "footprint"):
        result, lines = _flat_plate(case, args)
    else:
        result, lines = _rolling(case, args)
    section(f"ringtire {__version__} rig {args.test}: {case.source}", lines)

    def document() -> dict[str, Any]:
        return {"test": args.test, **result.to_dict(), "units": rig.UNITS}

    if args.tydex is not None:
        from ..rig.tydex import write_rig_tydex

        out(f"wrote {write_rig_tydex(result, args.tydex, source=case.source)}")
    return emit(args, case.source, document, lambda p: p.plot_rig(result))


@command(
    "export",
    "export the rigid-ring (MF-Swift style) parameters of a case from its rig tests: a .tir property file",
    arg("format", choices=("tir",), help="the file format (tir: MF-Tyre/MF-Swift 6.2 property file)"),
    case_file("case file: [ring] with density, [foundation], [tread], [contact]"),
    arg("--out", type=output_file, required=True, metavar="TIRE.tir", help="the .tir file to write"),
    arg(
        "--base", type=output_file, metavar="BASE.tir", help="update a copy of this .tir: only the computed keys change"
    ),
    arg("--json", type=output_file, metavar="OUT.json", help="write the reduction (rigid-ring parameters, SI)"),
    *_LOAD_OPTIONS,
)
def cmd_export(args: argparse.Namespace) -> int:
    """Run the rig tests, reduce them, write the .tir; list the keys written and those left alone."""
    from ..io.results import write_json
    from ..io.tir import render_tir, update_tir
    from ..rig import UNITS, run_rigs
    from ..rig.export import NOT_COMPUTED, tir_entries

    if not args.out.parent.is_dir():
        raise ParameterError(f"--out {args.out}: the folder {args.out.parent} does not exist (create it first)")
    base = args.base.read_bytes().decode("latin-1") if args.base is not None else None
    longvl = None
    if base is not None:
        from ..io.tir import parse_tir

        parsed = parse_tir(base, str(args.base))  # a base that does not parse is refused before any solve
        longvl = parsed.values.get("MODEL", {}).get("LONGVL")
        if longvl is not None and not (isinstance(longvl, float) and longvl > 0):
            raise ParameterError(f"{args.base}, line {parsed.lines[('MODEL', 'LONGVL')]}: [MODEL] LONGVL = "
                                 f"{longvl!r}: the reference speed must be a number > 0 (m/s)")  # fmt: skip
    case = read_case(args.case)
    require_density(case, "the rigid ring's belt mass and modes need it")
    fnomin, max_load = _loads(case, args)
    contact = _contact(case, args)
    red, envelope = run_rigs(case.tire, fnomin=fnomin, max_load=max_load, points=args.points,
                             hoop_tension=case.hoop_tension, **contact)  # fmt: skip
    entries = tir_entries(red, envelope, rim_radius=contact.get("rim_radius"), longvl=longvl)
    provenance = f"ringtire {__version__}"
    if base is None:
        text = render_tir(entries, provenance=provenance, comments=[
            f"written by ringtire {__version__} (in-plane ring rig tests and rigid-ring reduction, docs/model.md section 21)",
            f"case: {case.source}; FNOMIN {fnomin:g} N, sweep to {max_load:g} N",
        ])  # fmt: skip
    else:
        text = update_tir(base, entries, provenance=provenance, source=str(args.base))
    args.out.write_bytes(text.encode("latin-1"))
    section(
        f"ringtire {__version__} export tir: {case.source}" + (f" onto {args.base}" if args.base else ""),
        [f"[{e.section}] {e.key} = {e.value:.6g} {e.unit}" for e in entries],
    )
    section("not computed (left as they are):", [
        f"[{sec}] {keys}: {why}" for sec, group in NOT_COMPUTED.items() for keys, why in group.items()
    ])  # fmt: skip
    if args.json:
        doc = {**red.to_dict(), **envelope.to_dict(), "case": case.source, "units": UNITS}
        out(f"wrote {write_json(doc, args.json)}")
    out(f"wrote {args.out}")
    return EXIT_OK
