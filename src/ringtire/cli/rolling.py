"""``ringtire roll`` and ``campbell``: the rotating ring at road speed (thesis Ch. 5)."""

from __future__ import annotations

import argparse
import math
from functools import partial

from ..exceptions import ParameterError
from ..io.config import parse_speed, read_case
from ..io.results import (
    campbell_summary_lines,
    campbell_to_json,
    resistance_summary_lines,
    resistance_to_json,
    roll_summary_lines,
    roll_to_json,
)
from ..resistance import RESISTANCE_HARMONICS, resistance_sweep, roll_resistance
from ..rolling import KM_H, campbell_sweep, quasi_static_reference, roll
from ..version import __version__
from .core import (
    MAX_HARMONICS,
    PROGRESS,
    Argument,
    Range,
    arg,
    case_file,
    check_json_size,
    command,
    describe_roll,
    emit,
    harmonics_option,
    out,
    outputs,
    report,
    require_density,
    section,
)

__all__ = ["CAMPBELL_SPEEDS", "CAMPBELL_HARMONICS"]

#: Speeds of ``ringtire campbell`` without --speeds [km/h] (start:stop:step, inclusive).
CAMPBELL_SPEEDS = "0:300:5"
#: Highest wave number of ``ringtire campbell`` without --harmonics.
CAMPBELL_HARMONICS = 10
#: Numbers a roll's history records per step: t, position, road shift, the axle and road forces (x, z),
#: the collapsed fraction, the peak pressure, the iteration count, and the quasi-static pass at most.
ROLL_NUMBERS_PER_STEP = 12
#: Most speeds of a Campbell sweep (each is an eigenvalue problem per harmonic; --partial a contact too).
MAX_SPEEDS = 10_000
#: Speeds [km/h] and loads [N] of ``ringtire resistance`` without --speeds, --loads; most loads; JSON numbers
#: per point (force, coefficient, power, road force, deflection, radius and five dissipation parts).
RESISTANCE_SPEEDS, RESISTANCE_LOADS, MAX_LOADS, RESISTANCE_NUMBERS_PER_POINT = "10:120:10", "1000,2000,3000", 1000, 12
#: Road speeds [m/s] and time steps [s] of the command line (a speed beyond the critical speed, or a step
#: too coarse for the road, is refused by the roll plan with its reason).
SPEED, STEP = Range(0, 1000.0, open_low=True), Range(0, 1.0, open_low=True)


def _speed(text: str) -> float:
    """``"60 km/h"`` → m/s (an argparse type; a plain number such as ``60`` is m/s)."""
    try:
        return float(text)
    except ValueError:
        pass
    try:
        return parse_speed(text)
    except ParameterError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def _speed_list(text: str) -> list[float]:
    """``"0:300:5"`` (start:stop:step, stop included) or ``"0,50,100"`` [km/h] → km/h values."""
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) != 3 or not parts[2] > 0 or not parts[1] >= parts[0]:
                raise ValueError
            start, stop, step = parts
            if not all(math.isfinite(p) for p in parts) or (stop - start) / step >= MAX_SPEEDS:
                raise argparse.ArgumentTypeError(
                    f"{text!r}: expected finite speeds, at most {MAX_SPEEDS} of them (km/h)"
                )
            count = int(round((stop - start) / step + 1e-9)) + 1
            values = [start + i * step for i in range(count) if start + i * step <= stop * (1 + 1e-12) + 1e-12]
        else:
            values = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected start:stop:step (stop included, step > 0) or a comma list of speeds in km/h, got {text!r}"
        ) from None
    if not values or not all(v >= 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected speeds >= 0 km/h, got {text!r}")
    if not all(math.isfinite(v) for v in values) or len(values) > MAX_SPEEDS:
        raise argparse.ArgumentTypeError(f"{text!r}: expected finite speeds, at most {MAX_SPEEDS} of them (km/h)")
    return values


def _speeds_option(default: str) -> Argument:
    """The --speeds option of a sweep over road speeds [km/h] (:func:`_speed_list`), ``default`` its
    start:stop:step (also its metavar)."""
    return arg(
        "--speeds",
        type=_speed_list,
        default=_speed_list(default),
        metavar=default,
        help=f"road speeds in km/h: start:stop:step (stop included) or a comma list (default {default})",
    )


@command(
    "roll",
    "roll over the case's road at speed: axle force history with the ring rotating (thesis Ch. 5, Figs. 22-25)",
    case_file(
        "case file: [ring] (with density), [foundation], [tread], [road], [contact] (deflection), [rotation], [roll]"
    ),
    arg(
        "--speed",
        type=_speed,
        metavar='"60 km/h"',
        check=SPEED,
        help="road speed (overrides [roll] speed; a plain number is m/s)",
    ),
    arg(
        "--dt",
        type=float,
        metavar="S",
        check=STEP,
        help="time step [s] (overrides [roll] step; default: the rule of "
        "ringtire.rolling, from the speed, the grid and the road)",
    ),  # fmt: skip
    *outputs(
        json="t, position, force_x, force_z, road_force_x/z, speed, ...",
        plot="a figure: axle F_z and F_x against obstacle position",
        save=True,
    ),
    arg("--quasi-static", action="store_true", help="also the quasi-static pass (Ch. 4) at the same positions"),
    PROGRESS,
    harmonics_option("contact"),
)
def cmd_roll(args: argparse.Namespace) -> int:
    """Check the speed and the step, roll over the road, print a summary, write the requested outputs."""
    case = read_case(args.case)
    plan = case.roll_plan(speed=args.speed, step=args.dt, harmonics=args.harmonics)
    check_json_size(args, plan.duration / plan.dt, ROLL_NUMBERS_PER_STEP)
    out(f"ringtire {__version__} roll: {describe_roll(case)}")
    result = roll(case.tire, case.road, plan, progress=args.progress)
    quasi = quasi_static_reference(case.tire, case.road, plan, result.t) if args.quasi_static else None
    steady = roll_resistance(case.tire, plan)
    section(None, roll_summary_lines(result, plan, quasi, steady))
    extras = {"road": case.road, "quasi": quasi}
    document = partial(roll_to_json, result, plan, resistance=steady, **extras)
    return emit(args, case.source, document, lambda p: p.plot_roll(result, plan, **extras), result)


def _load_list(text: str) -> list[float]:
    """``"1000,2000,3000"`` or ``"1000:4000:500"`` (start:stop:step, stop included) [N] → loads > 0."""
    try:
        values = _speed_list(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"expected start:stop:step (stop included, step > 0) or a comma list of loads in N, got {text!r}"
        ) from None
    if not all(v > 0 for v in values) or len(values) > MAX_LOADS:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_LOADS} loads > 0 N, got {text!r}")
    return values


@command(
    "resistance",
    "rolling resistance from steady rolling on a flat road, against speed and load (docs/model.md §18)",
    case_file(
        "case file: [ring] (with density; damping_r, damping_theta, loss_factor), [foundation] "
        "(c_r, c_theta), [tread], [rotation] (hoop_tension), [contact] (harmonics, grid_points)"
    ),
    _speeds_option(RESISTANCE_SPEEDS),
    arg(
        "--loads",
        type=_load_list,
        default=_load_list(RESISTANCE_LOADS),
        metavar="1000,2000,3000",
        help=f"vertical loads in N: a comma list or start:stop:step (default {RESISTANCE_LOADS})",
    ),  # fmt: skip
    *outputs(
        json="speed, loads, force, coefficient, power [speed][load], ...",
        plot="the force against speed and the coefficient against load",
    ),
    harmonics_option("contact", default=RESISTANCE_HARMONICS),
    PROGRESS,
)
def cmd_resistance(args: argparse.Namespace) -> int:
    """Rolling resistance of one case at every speed and load; print a summary; write the requested outputs."""
    case = read_case(args.case)
    require_density(case, "the rolling ring needs its mass density (kg/m^3, ρ, docs/model.md §12)")
    if case.tire.tread is None:
        raise ParameterError(f"{case.source}: rolling resistance needs [tread] (the laminated ring on the road)")
    if 0 in args.speeds:
        raise ParameterError("--speeds: the rolling resistance needs road speeds > 0 km/h (D/V at V = 0 is undefined)")
    options = case.contact
    harmonics = args.harmonics or (options.harmonics if options is not None else RESISTANCE_HARMONICS)
    grid = options.grid_points if options is not None else None
    check_json_size(args, len(args.speeds) * len(args.loads), RESISTANCE_NUMBERS_PER_POINT)
    header = f"{case.source}, {case.tire.foundation.kind} foundation, hoop_tension = {case.hoop_tension!r}"
    sweep = resistance_sweep(
        case.tire, [v * KM_H for v in args.speeds], args.loads, harmonics=harmonics, grid_points=grid,
        hoop_tension_choice=case.hoop_tension, progress=args.progress,
    )  # fmt: skip
    document = partial(resistance_to_json, sweep)
    return report(args, case, header, resistance_summary_lines(sweep), document, lambda p: p.plot_resistance(sweep))


@command(
    "campbell",
    "damped frequencies of the rotating ring against road speed, and its critical speeds (thesis Figs. 27-29)",
    case_file(
        "case file: [ring] (with density), [foundation], [rotation] (hoop_tension); "
        "[tread], [contact] (deflection) set the rolling radius and, with --partial, the contact"
    ),
    _speeds_option(CAMPBELL_SPEEDS),
    *outputs(
        json="speed, omega_rad_s, modes, critical_speed, ...",
        plot="the Campbell diagram (and the partial one with --partial)",
    ),
    arg(
        "--harmonics",
        type=int,
        default=CAMPBELL_HARMONICS,
        metavar="N",
        check=Range(1, MAX_HARMONICS),
        help=f"highest wave number n (default {CAMPBELL_HARMONICS})",
    ),  # fmt: skip
    arg(
        "--partial",
        action="store_true",
        help="also the partial foundation with the steady rolling contact's "
        "collapsed arc at each speed (needs [tread], [contact] deflection, a collapsible foundation)",
    ),  # fmt: skip
    arg(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="show a progress bar over the steady contacts of --partial (default: many speeds on a terminal)",
    ),
)
def cmd_campbell(args: argparse.Namespace) -> int:
    """Campbell diagram and critical speeds of one case; print a summary; write the requested outputs."""
    case = read_case(args.case)
    require_density(case, "the rotating ring's frequencies need its mass density (kg/m^3, ρ, docs/model.md §12)")
    deflection = None
    if args.partial:
        options = case.contact_options()
        if options.deflection is None:
            raise ParameterError(
                f"{case.source}: --partial needs [contact] deflection (m) for the steady rolling contact"
            )
        deflection = options.deflection
    sweep = campbell_sweep(
        case.tire,
        [v * KM_H for v in args.speeds],
        radius=case.rolling_radius(),
        hoop_tension_choice=case.hoop_tension,
        harmonics=args.harmonics,
        partial_deflection=deflection,
        progress=args.progress,
    )
    header = f"{case.source}, {case.tire.foundation.kind} foundation, hoop_tension = {case.hoop_tension!r}"
    document = partial(campbell_to_json, sweep)
    return report(args, case, header, campbell_summary_lines(sweep), document, lambda p: p.campbell_figure(sweep))
