"""``ringtire static``, ``dynamic``, ``modes`` and ``section``: the ring on its foundation (thesis Ch. 2-3)."""

from __future__ import annotations

import argparse
import dataclasses
import math
from functools import partial
from typing import Any

from ..exceptions import ParameterError
from ..io.config import Case, read_case
from ..io.results import (
    dynamic_result_to_json,
    dynamic_summary_lines,
    modes_summary_lines,
    modes_to_json,
    result_to_json,
    section_summary_lines,
    section_to_json,
    summary_lines,
)
from ..model.ring import ring_section
from ..solvers.dynamic import solve_dynamic
from ..solvers.modal import natural_frequencies
from ..solvers.options import StaticOptions
from ..solvers.static import METHODS, solve_static
from .core import (
    MAX_HARMONICS,
    PROGRESS,
    Range,
    arg,
    case_file,
    check_json_size,
    command,
    describe_case,
    harmonics_option,
    output_file,
    outputs,
    report,
    require_density,
)

__all__ = ["MODES_HARMONICS"]

#: Numbers a dynamic history records per step besides the displacements: t, three hub forces (x, z),
#: u_r(θ=0), the collapsed fraction, the iteration count and a collapsed arc (two ends).
DYNAMIC_NUMBERS_PER_STEP = 14
#: Most time steps of ``ringtire dynamic`` (its histories, ~150 bytes a step, are held in memory).
MAX_DYNAMIC_STEPS = 10_000_000
#: Highest wave number of ``ringtire modes`` without --harmonics.
MODES_HARMONICS = 10

_SOLVER_OPTIONS = (
    harmonics_option("solver"),
    arg("--method", choices=METHODS, help="unilateral method (overrides [solver] method)"),
)


def _solver_overrides(args: argparse.Namespace) -> dict[str, object]:
    return {k: getattr(args, k) for k in ("harmonics", "method") if getattr(args, k) is not None}


def _solver(case: Case, args: argparse.Namespace) -> StaticOptions:
    """The case's [solver] options with the --harmonics and --method of the command line."""
    return dataclasses.replace(case.solver, **_solver_overrides(args))


def _solver_command(name: str, help: str, case_help: str, *, json: str, plot: str, progress: bool = False) -> Any:
    """Register a command that solves a case with its [solver] options: the case file (``case_help``), the
    outputs --json, --plot (``json``, ``plot``: what they hold) and --save, with ``progress`` --progress,
    then the solver options --harmonics and --method (read back by :func:`_solver`)."""
    files = outputs(json=json, plot=plot, save=True)
    return command(name, help, case_file(case_help), *files, *([PROGRESS] if progress else []), *_SOLVER_OPTIONS)


@_solver_command(
    "static",
    "solve a static case file (TOML)",
    "case file (TOML): [ring], [foundation], [[loads]], [solver]",
    json="the result document (fields on the grid, SI units)",
    plot="a figure: deformed ring, displacements, load",
)
def cmd_static(args: argparse.Namespace) -> int:
    """Solve one case; print a summary; write the requested outputs."""
    case = read_case(args.case)
    result = solve_static(case.tire, case.loads, **_solver(case, args).kwargs())
    document = partial(result_to_json, result)
    return report(
        args, case, describe_case(case), summary_lines(result), document, lambda p: p.static_figure(result), result
    )


@_solver_command(
    "dynamic",
    "solve a dynamic case file (TOML): time response to an excitation (thesis Ch. 3)",
    "case file: [ring] (with density), [foundation], [[loads]], [time], [[excitation]]",
    json="the time histories (t, hub_force, u_r_bottom, ...)",
    plot="a figure: hub force, u_r(θ=0), collapse, snapshots",
    progress=True,
)
def cmd_dynamic(args: argparse.Namespace) -> int:
    """Integrate one case in time; print a summary; write the requested outputs."""
    case = read_case(args.case)
    case = dataclasses.replace(case, solver=_solver(case, args))
    kwargs = case.dynamic_kwargs()
    steps = case.time.end / case.time.step
    if steps > MAX_DYNAMIC_STEPS:
        raise ParameterError(
            f"{case.source}: [time] end = {case.time.end:g} s, step = {case.time.step:g} s: {steps:.3g} steps, more "
            f"than the {MAX_DYNAMIC_STEPS} a dynamic run holds in memory; shorten end or lengthen step"
        )
    recorded = DYNAMIC_NUMBERS_PER_STEP + 3 * (1 + len(case.time.outputs))  # displacements: 3 per angle
    check_json_size(args, math.ceil(steps), recorded)
    result = solve_dynamic(case.tire, case.excitation, **kwargs, progress=args.progress)
    n = len(case.excitation)
    terms = f"{n} excitation term{'s' if n != 1 else ''}"
    document = partial(dynamic_result_to_json, result)
    header = f"{describe_case(case)}, {terms}"
    return report(
        args, case, header, dynamic_summary_lines(result), document, lambda p: p.dynamic_figure(result), result
    )


@command(
    "modes",
    "natural frequencies and mode shapes of a case's ring on its linear foundation",
    case_file("case file: [ring] (with density) and [foundation]; loads are not needed"),
    *outputs(
        json="the mode table: modes = [{n, frequency_hz, kind}]", plot="a figure: frequency vs n, and mode shapes"
    ),
    arg(
        "--harmonics",
        type=int,
        metavar="N",
        default=MODES_HARMONICS,
        check=Range(1, MAX_HARMONICS),  # n = 1 is the translation: n = 0 alone is no mode table
        help=f"highest wave number n, 1 to {MAX_HARMONICS} (default {MODES_HARMONICS})",
    ),
)
def cmd_modes(args: argparse.Namespace) -> int:
    """Tabulate the natural frequencies by wave number; write the requested outputs."""
    case = read_case(args.case)
    require_density(case, "natural frequencies need the ring's mass density (kg/m^3, ρ, Sec. 3.3)")
    modes = natural_frequencies(case.tire, args.harmonics)
    kind = case.tire.foundation.kind
    note = "" if kind == "linear" else f" (the {kind} foundation taken as linear: fully supported)"
    header = f"{case.source}, n = 0..{args.harmonics}{note}"
    return report(
        args, case, header, modes_summary_lines(modes), partial(modes_to_json, modes), lambda p: p.modes_figure(modes)
    )


@command(
    "section",
    "the ring's section: EA, EI, coupling, kGA, mass per length, neutral radius, equivalent (E_theta, G, h)",
    case_file(
        "case file: [ring] (with [[ring.plies]] and [materials.NAME], or homogeneous); "
        "[foundation] and the other sections are not needed"
    ),
    arg("--json", type=output_file, metavar="OUT.json", help="write the section document (SI units)"),
)
def cmd_section(args: argparse.Namespace) -> int:
    """Print and write the section constants of a case's ring (docs/model.md §20)."""
    case = read_case(args.case, ring_only=True)
    sec = ring_section(case.tire)
    return report(args, case, case.source, section_summary_lines(sec), partial(section_to_json, sec), lambda p: None)
