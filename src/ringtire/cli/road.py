"""``ringtire contact``, ``stiffness`` and ``cleat``: the laminated ring on a road (thesis Ch. 4)."""

from __future__ import annotations

import argparse
from functools import partial
from typing import Any

from ..contact import CONTACT_METHODS, cleat_pass, solve_contact, stiffness_curve, warn_unconverged
from ..exceptions import ParameterError
from ..io.config import read_case
from ..io.results import (
    cleat_pass_to_json,
    cleat_summary_lines,
    contact_result_to_json,
    contact_summary_lines,
    stiffness_summary_lines,
    stiffness_to_json,
)
from ..roads import is_plane
from .core import Argument, Range, arg, case_file, command, describe_contact, harmonics_option, outputs, report

__all__ = ["CLEAT_START", "CLEAT_STOP", "CLEAT_STEPS"]

#: Default cleat positions of ``ringtire cleat`` [m] (road shifts; the hub is at x = 0) and their number.
CLEAT_START, CLEAT_STOP, CLEAT_STEPS = -0.2, 0.2, 201
#: Most positions of a cleat pass (each is a contact solution), and the largest road shift [m].
MAX_CLEAT_STEPS, MAX_SHIFT = 10_000, 100.0
#: Deflections [m] and loads [N] of the command line: positive (a tire of any size is deflected less than
#: 1 m; the solver refuses a deflection beyond its own tread).
STEPS = Range(2, MAX_CLEAT_STEPS, why="a cleat pass needs at least 2 positions")
DEFLECTION, LOAD = Range(0, 1.0, open_low=True), Range(0, 1e7, open_low=True)

_CONTACT_OPTIONS = (
    harmonics_option("contact"),
    arg("--method", choices=CONTACT_METHODS, help="contact method (overrides [contact] method)"),
)


def _floats(text: str) -> list[float]:
    """``"0.005,0.01,0.02"`` → [0.005, 0.01, 0.02] (an argparse type)."""
    try:
        values = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers (m), got {text!r}") from None
    if not values:
        raise argparse.ArgumentTypeError("expected at least one number (m)")
    return values


def _contact_overrides(args: argparse.Namespace) -> dict[str, Any]:
    return {k: getattr(args, k, None) for k in ("harmonics", "method")}


def _contact_command(name: str, help: str, case_help: str, *arguments: Argument) -> Any:
    """Register a command that solves contacts of a case on its road: the case file (``case_help``),
    ``arguments``, then the contact options --harmonics and --method (read back by
    :func:`_contact_overrides`)."""
    return command(name, help, case_file(case_help), *arguments, *_CONTACT_OPTIONS)


def _deflection_option(help: str) -> Argument:
    """The --deflection M option [m] of a contact at one axle deflection, ``help`` its help."""
    return arg("--deflection", type=float, metavar="M", check=DEFLECTION, help=help)


def _shift_option(name: str, metavar: str, default: float, which: str) -> Argument:
    """--start or --stop of a cleat pass: the ``which`` (first, last) road shift [m], within ±MAX_SHIFT."""
    return arg(
        name,
        type=float,
        default=default,
        metavar=metavar,
        check=Range(-MAX_SHIFT, MAX_SHIFT),
        help=f"{which} road shift [m] (default {default})",
    )


def _positions(start: float, stop: float, steps: int) -> list[float]:
    """The road shifts of --start, --stop, --steps: ``steps`` evenly spaced values, both ends included."""
    return [start + (stop - start) * i / (steps - 1) for i in range(steps)]


@_contact_command(
    "contact",
    "road contact of the laminated ring (thesis Ch. 4): pressure, patch, deformation at a deflection or a load",
    "case file: [ring], [foundation], [tread], [road] (default flat), [contact]",
    *outputs(
        json="the result (deflection, force, pressure, ...; SI)",
        plot="a figure: deformed ring and road, pressure, u_r, u_θ",
        save=True,
    ),
    _deflection_option("axle deflection [m] (overrides [contact])"),
    arg("--load", type=float, metavar="N", check=LOAD, help="vertical load [N] to carry (overrides [contact])"),
)
def cmd_contact(args: argparse.Namespace) -> int:
    """Solve the contact of one case; print a summary; write the requested outputs."""
    if args.deflection is not None and args.load is not None:
        raise ParameterError("give --deflection or --load, not both")
    case = read_case(args.case)
    options = case.contact_options(deflection=args.deflection, load=args.load, **_contact_overrides(args))
    result = solve_contact(case.tire, case.road, **options.kwargs())
    warn_unconverged(case.tire, case.road, result, **options.kwargs())
    lines = contact_summary_lines(result, load=options.load)
    document = partial(contact_result_to_json, result)
    return report(args, case, describe_contact(case), lines, document, lambda p: p.contact_figure(result), result)


@_contact_command(
    "stiffness",
    "vertical force-deflection curve of the laminated ring on its road (thesis Table 4)",
    "case file: [ring], [foundation], [tread], [road], [contact] (options)",
    arg(
        "--deflections",
        type=_floats,
        required=True,
        metavar="D1,D2,...",
        check=DEFLECTION,
        help="axle deflections [m], comma-separated (e.g. 0.005,0.01,0.02)",
    ),
    *outputs(
        json="deflection and force_z lists (and more per point)", plot="a figure: F_z vs deflection and the pressures"
    ),
)
def cmd_stiffness(args: argparse.Namespace) -> int:
    """Solve the contact at each deflection; print the table; write the requested outputs."""
    case = read_case(args.case)
    options = case.contact_options(deflection=args.deflections[0], **_contact_overrides(args))
    results = stiffness_curve(case.tire, case.road, args.deflections, **options.solver_kwargs())
    document = partial(stiffness_to_json, results)
    lines = stiffness_summary_lines(results)
    return report(args, case, describe_contact(case), lines, document, lambda p: p.stiffness_figure(results))


@_contact_command(
    "cleat",
    "quasi-static rolling over the case's obstacle at a fixed deflection: axle force vs position (Figs. 17-18)",
    "case file: [ring], [foundation], [tread], [road] (the obstacle), [contact]",
    _shift_option("--start", "X0", CLEAT_START, "first"),
    _shift_option("--stop", "X1", CLEAT_STOP, "last"),
    arg(
        "--steps",
        type=int,
        default=CLEAT_STEPS,
        metavar="K",
        check=STEPS,
        help=f"number of positions, 2 to {MAX_CLEAT_STEPS} (default {CLEAT_STEPS})",
    ),
    _deflection_option("axle deflection [m] (default: [contact] deflection)"),
    *outputs(
        json="position, force_x, force_z lists (and more per point)", plot="a figure: F_z and F_x vs cleat position"
    ),
)
def cmd_cleat(args: argparse.Namespace) -> int:
    """Shift the road through the contact at a fixed deflection; print the extremes; write the outputs."""
    case = read_case(args.case)
    if is_plane(case.road):
        raise ParameterError(
            f"{case.source}: a cleat pass needs an obstacle: a [road] section of type cleat (or sine, profile, ...), "
            "not a flat road"
        )
    options = case.contact_options(deflection=args.deflection, **_contact_overrides(args))
    if options.deflection is None:
        raise ParameterError(
            f"{case.source}: a cleat pass runs at a fixed deflection: give [contact] deflection (m) or --deflection"
        )
    positions = _positions(args.start, args.stop, args.steps)
    results = cleat_pass(case.tire, case.road, positions, deflection=options.deflection, **options.solver_kwargs())
    document = partial(cleat_pass_to_json, positions, results, road=case.road)
    label = f"δ = {options.deflection * 1e3:g} mm"
    lines = cleat_summary_lines(positions, results)
    return report(
        args,
        case,
        describe_contact(case),
        lines,
        document,
        lambda p: p.plot_cleat_pass(positions, results, label=label),
    )
