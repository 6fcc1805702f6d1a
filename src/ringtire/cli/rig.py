"""``ringtire rig`` (virtual rig tests) and ``ringtire export tir`` (the rigid-ring .tir file), docs/model.md §21."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..exceptions import ParameterError
from ..io.config import Case, read_case
from ..version import __version__
from .core import (
    HARMONICS,
    EXIT_OK,
    Range,
    arg,
    command,
    emit,
    out,
    output_file,
    outputs,
    require_density,
    require_plotting,
    section,
)

__all__ = ["RIG_TESTS"]

#: The rig tests of ``ringtire rig`` and what each needs of the case.
RIG_TESTS = ("vertical", "footprint", "modal")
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


def _contact(case: Case, args: argparse.Namespace) -> dict[str, Any]:
    """The contact options of the sweep: the case's [contact] (checked for a tread) with --harmonics."""
    options = case.contact_options(load=1.0, harmonics=args.harmonics)  # the load is the sweep's, not this one
    return {k: v for k, v in options.solver_kwargs().items() if k in ("harmonics", "grid_points", "rim_radius", "method")}


@command(
    "rig",
    "virtual rig tests: vertical (load-deflection), footprint (contact length), modal (belt modes, fixed hub)",
    arg("test", choices=RIG_TESTS, help="the rig test"),
    arg("case", type=Path, help="case file: [ring] (density for modal), [foundation], [tread], [contact]"),
    *outputs(json="the test's results (SI, with units)", plot="the test's figure"),
    *_LOAD_OPTIONS,
    arg("--modes", type=int, default=6, metavar="N", check=Range(low=1, high=100), help="modal: wave numbers 0..N"),
)
def cmd_rig(args: argparse.Namespace) -> int:
    """Run one rig test; print its summary; write the requested outputs."""
    from .. import rig

    require_plotting(args)
    case = read_case(args.case)
    if args.test == "modal":
        require_density(case, "the modal test needs the belt's mass")
        result: Any = rig.modal_test(case.tire, args.modes)
        lines = [
            f"belt rotation (n = 0): {result.rotation.frequency_hz:.4g} Hz, damping ratio {result.rotation.damping_ratio:.4g}",
            f"belt translation (n = 1): {result.translation.frequency_hz:.4g} Hz, damping ratio "
            f"{result.translation.damping_ratio:.4g}",
            f"belt mass {result.belt_mass:.4g} kg, spin inertia {result.belt_inertia:.4g} kg m^2",
        ]
    else:
        fnomin, max_load = _loads(case, args)
        contact = _contact(case, args)
        vertical = rig.vertical_test(case.tire, max_load, points=args.points, **contact)
        if args.test == "vertical":
            result = vertical
            lines = [
                f"F = c1 d + c2 d^2: c1 = {vertical.c1:.6g} N/m, c2 = {vertical.c2:.6g} N/m^2 "
                f"(RMS {vertical.fit_rms:.2%} of the maximum load)",
                f"tangent stiffness at {fnomin:g} N: {vertical.stiffness_at(fnomin):.6g} N/m; deflection at "
                f"{max_load:g} N: {vertical.sweep.deflection[-1] * 1e3:.4g} mm",
            ]
        else:
            result = rig.footprint_test(case.tire, max_load, fnomin=fnomin, vertical=vertical)
            lines = [
                f"a/R0 = Q_RA2 F/(C_z R0) + Q_RA1 sqrt(F/(C_z R0)): Q_RA1 = {result.q_ra1:.5g}, Q_RA2 = "
                f"{result.q_ra2:.5g} (C_z = {result.vertical_stiffness:.6g} N/m; RMS {result.fit_rms:.2%})",
                f"contact length {result.sweep.contact_length[0] * 1e3:.4g} .. {result.sweep.contact_length[-1] * 1e3:.4g} mm",
            ]
    section(f"ringtire {__version__} rig {args.test}: {case.source}", lines)

    def document() -> dict[str, Any]:
        return {"test": args.test, **result.to_dict(), "units": rig.UNITS}

    return emit(args, case.source, document, lambda p: p.plot_rig(result))


@command(
    "export",
    "export the rigid-ring (MF-Swift style) parameters of a case from its rig tests: a .tir property file",
    arg("format", choices=("tir",), help="the file format (tir: MF-Tyre/MF-Swift 6.2 property file)"),
    arg("case", type=Path, help="case file: [ring] with density, [foundation], [tread], [contact]"),
    arg("--out", type=output_file, required=True, metavar="TIRE.tir", help="the .tir file to write"),
    arg("--base", type=Path, metavar="BASE.tir", help="update a copy of this .tir: only the computed keys change"),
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
    if base is not None:
        from ..io.tir import parse_tir

        parse_tir(base, str(args.base))  # a base that does not parse is refused before any solve
    case = read_case(args.case)
    require_density(case, "the rigid ring's belt mass and modes need it")
    fnomin, max_load = _loads(case, args)
    contact = _contact(case, args)
    red = run_rigs(case.tire, fnomin=fnomin, max_load=max_load, points=args.points, **contact)
    entries = tir_entries(red, rim_radius=contact.get("rim_radius"))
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
        out(f"wrote {write_json({**red.to_dict(), 'case': case.source, 'units': UNITS}, args.json)}")
    out(f"wrote {args.out}")
    return EXIT_OK
