"""The built-in demonstration (``ringtire demo``): the thesis's showcase cases solved and drawn.

:func:`run_demo` solves the built-in cases (:func:`solve_demo`) and writes their plots and JSON into a
folder; the command line prints the summaries of the returned :class:`Demo`.

* The default case (thesis Table 1 ring, F_r = −1000 N at θ = 0) on its collapsible foundation and on a
  linear one (Figs. 3-4).
* The built-in contact case: the footprint on a flat road at several deflections (Fig. 14) and a
  quasi-static pass over its cleat (Fig. 17).
* The same cleat at :data:`ROLL_SPEED_KMH` with foundation damping (Fig. 22), and the Campbell diagram of
  the tire on its uniform foundation with the critical speeds (Fig. 27).

This is a job built on many solves: it uses the solvers' public API and nothing below imports it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import warmup
from .contact import cleat_pass, stiffness_curve
from .exceptions import ParameterError
from .io.config import Case, RollOptions, default_case, default_case_text, default_contact_case
from .io.results import campbell_to_json, cleat_pass_to_json, roll_to_json, save_result, write_json
from .params import Tire
from .resistance import RollingResistance, roll_resistance
from .rolling import KM_H, RollPlan, SpeedSweep, campbell_sweep, default_start, quasi_static_reference, roll
from .solvers.results import ContactResult, DynamicResult, StaticResult
from .solvers.static import solve_static
from .version import __version__

__all__ = [
    "Demo",
    "run_demo",
    "solve_demo",
    "DEFORMED_SCALE",
    "FOOTPRINT_DEFLECTIONS",
    "CLEAT_DEFLECTION",
    "CLEAT_RANGE",
    "CLEAT_STEPS",
    "ROLL_SPEED_KMH",
    "ROLL_HARMONICS",
    "FOUNDATION_DAMPING",
    "ROLL_AFTER",
    "roll_note",
    "CAMPBELL_SPEEDS_KMH",
    "CAMPBELL_HARMONICS",
]

#: Amplification of the deformed-shape plot, as in thesis Figs. 3, 4, 6.
DEFORMED_SCALE = 10.0
#: Deflections of the footprint plot (thesis Fig. 14) [m].
FOOTPRINT_DEFLECTIONS = (0.005, 0.01, 0.02, 0.03)
#: The cleat pass (Fig. 17): deflection [m] (one of the footprints'), positions from −x to +x [m] and their number.
CLEAT_DEFLECTION = 0.02
CLEAT_RANGE, CLEAT_STEPS = 0.15, 61
#: The roll (thesis Fig. 22): road speed [km/h] and harmonics (the built-in contact case's N = 64 costs ~4x
#: the time for < 1 % in the peak force).
ROLL_SPEED_KMH, ROLL_HARMONICS = 30.0, 32
#: Radial foundation damping of the roll [N s/m/rad] (the built-in contact case has none): about 5 % of
#: critical for the n = 1 translation, as in examples/_rolling.py; it gives the rolling resistance.
FOUNDATION_DAMPING = 36.0
#: Road travel of the roll beyond the mirror of its start [m]: the ring rings on after the cleat has left
#: the contact (the n = 1 translation at ~44 Hz, damped ~5 %: it decays by e in ~70 ms, 0.6 m at 30 km/h,
#: so settling fully would take ~2 m of road and squeeze the pass into a corner of the plot). 0.15 m more
#: (18 ms, about one period) shows the ringing after the cleat; the plot and the summary say why it stops.
ROLL_AFTER = 0.15
#: Speeds of the Campbell diagram [km/h]: start, stop (included), step; and its highest wave number.
CAMPBELL_SPEEDS_KMH = (0.0, 300.0, 5.0)
CAMPBELL_HARMONICS = 10


@dataclass(frozen=True, eq=False)
class Demo:
    """What the demo solved, and the files it wrote (``files``, in the order written).

    ``case`` the default case and its static solutions on the ``collapsible`` and ``linear`` foundation;
    ``contact`` the built-in contact case, its ``footprints`` at :data:`FOOTPRINT_DEFLECTIONS` on a flat road
    (``flat`` the one at :data:`CLEAT_DEFLECTION`) and the quasi-static pass ``passing`` at the road shifts
    ``positions`` [m]; ``rolling`` that case with foundation damping, its ``plan``, the ``rolled`` run and
    its ``quasi`` static reference and its steady rolling ``resistance``; ``sweep`` the Campbell diagram of the
    tire on a uniform foundation.
    """

    case: Case
    collapsible: StaticResult
    linear: StaticResult
    contact: Case
    footprints: tuple[ContactResult, ...]
    flat: ContactResult
    positions: NDArray[np.float64]
    passing: tuple[ContactResult, ...]
    rolling: Case
    plan: RollPlan
    rolled: DynamicResult
    quasi: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
    sweep: SpeedSweep
    resistance: RollingResistance | None = None
    files: tuple[Path, ...] = ()


def _with_foundation(tire: Tire, **changes: Any) -> Tire:
    """``tire`` with some of its foundation's fields changed."""
    return dataclasses.replace(tire, foundation=dataclasses.replace(tire.foundation, **changes))


def solve_demo() -> Demo:
    """Solve the demo's cases (module docstring); write nothing.

    On a first run the rolling kernels compile in a second process meanwhile (:mod:`ringtire.warmup`).
    """
    compiling = warmup.start()
    case = default_case()
    collapsible = solve_static(case.tire, case.loads, **case.solver.kwargs())
    linear = solve_static(_with_foundation(case.tire, kind="linear"), case.loads, **case.solver.kwargs())

    contact = default_contact_case()
    options = contact.contact_options()
    footprints = tuple(stiffness_curve(contact.tire, None, FOOTPRINT_DEFLECTIONS, **options.solver_kwargs()))
    flat = footprints[FOOTPRINT_DEFLECTIONS.index(CLEAT_DEFLECTION)]
    positions = np.linspace(-CLEAT_RANGE, CLEAT_RANGE, CLEAT_STEPS)
    passing = tuple(
        cleat_pass(contact.tire, contact.road, positions, deflection=CLEAT_DEFLECTION, **options.solver_kwargs())
    )

    tire = _with_foundation(contact.tire, c_r=FOUNDATION_DAMPING)
    start = default_start(tire, contact.road, CLEAT_DEFLECTION)
    rolling = dataclasses.replace(contact, tire=tire, roll=RollOptions(start=start, distance=2 * start + ROLL_AFTER))
    plan = rolling.roll_plan(speed=ROLL_SPEED_KMH * KM_H, harmonics=ROLL_HARMONICS)
    compiling.wait()
    rolled = roll(rolling.tire, rolling.road, plan, progress=False)
    quasi = quasi_static_reference(rolling.tire, rolling.road, plan, rolled.t)
    start, stop, step = CAMPBELL_SPEEDS_KMH
    sweep = campbell_sweep(
        _with_foundation(rolling.tire, kind="linear"),
        np.arange(start, stop + 0.5 * step, step) * KM_H,
        radius=plan.rolling_radius,
        hoop_tension_choice=rolling.hoop_tension,
        harmonics=CAMPBELL_HARMONICS,
    )
    return Demo(
        case, collapsible, linear, contact, footprints, flat, positions, passing, rolling, plan, rolled, quasi, sweep,
        roll_resistance(rolling.tire, plan),
    )  # fmt: skip


def run_demo(out: Path, *, write_case: Path | None = None) -> Demo:
    """Solve the demo (:func:`solve_demo`) and write its plots and JSON into the folder ``out``.

    With ``write_case``, also the built-in case as a TOML file to edit (first, so that it is ``files[0]``).

    Raises
    ------
    ParameterError
        ``write_case`` exists (it is never overwritten); checked before anything is solved.
    ImportError
        matplotlib is missing; checked before anything is solved.
    """
    from . import plotting

    plotting.require_matplotlib()
    if write_case is not None and write_case.exists():
        raise ParameterError(f"--write-case {write_case}: file exists; remove it or choose another name")
    if write_case is not None and not write_case.parent.is_dir():
        raise ParameterError(
            f"--write-case {write_case}: the folder {write_case.parent} does not exist (create it first)"
        )
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out {out}: not a folder")
    out.mkdir(parents=True, exist_ok=True)  # the one folder the command line creates: the one asked for
    demo = solve_demo()
    files = []
    if write_case is not None:
        write_case.write_text(default_case_text(), encoding="utf-8")
        files.append(write_case)
    files.extend(_write(demo, out, plotting))
    return dataclasses.replace(demo, files=tuple(files))


def roll_note(plan: RollPlan) -> str:
    """Why the demo's roll stops where it does (written on its plot and in its summary)."""
    behind = (plan.distance - plan.start) * 1e3
    return (
        f"the run stops with the cleat {behind:.0f} mm behind the axle, the ring still ringing (n = 1 at ~44 Hz, "
        f"c_r = {FOUNDATION_DAMPING:g} N s/m/rad ≈ 5 % damping: it decays by e in ~70 ms, 0.6 m at 30 km/h)"
    )


def _write(demo: Demo, out: Path, plotting: Any) -> list[Path]:
    """Write the demo's plots and JSON into ``out``; return the files in the order written."""
    ax = plotting.plot_deformed(demo.collapsible, scale=DEFORMED_SCALE, label="collapsible")
    plotting.plot_deformed(demo.linear, ax=ax, scale=DEFORMED_SCALE, label="linear", show_undeformed=False)
    ax.set_title("Built-in case: F_r = −1000 N at θ = 0\ncollapsible vs linear foundation (×10 as in thesis Fig. 3)")
    files = [plotting.save_figure(ax, out / "demo_deformed.png")]
    files.append(plotting.save_figure(plotting.plot_load_density(demo.case.loads, zoom=True), out / "demo_load.png"))
    summary = {
        "ringtire_version": __version__,
        "case": demo.case.source,
        "collapsible": demo.collapsible.summary(),
        "linear": demo.linear.summary(),
        "contact": {"case": demo.contact.source, "flat": demo.flat.summary()},
    }
    files.append(write_json(summary, out / "demo_summary.json"))
    files.extend(save_result(demo.collapsible, out / "demo_result"))

    ax = plotting.plot_pressure(list(demo.footprints))
    ax.set_title("Laminated ring on a flat road: contact pressure at several deflections (thesis Fig. 14)")
    files.append(plotting.save_figure(ax, out / "demo_pressure.png"))
    passing = list(demo.passing)
    axes = plotting.plot_cleat_pass(demo.positions, passing, label=f"δ = {CLEAT_DEFLECTION * 1e3:g} mm")
    cleat = demo.contact.road
    axes[0].set_title(
        f"Rolling slowly over a {cleat.height * 1e3:g} mm × {cleat.width * 1e3:g} mm cleat (thesis Fig. 17)"
    )
    files.append(plotting.save_figure(axes, out / "demo_cleat_pass.png"))
    doc = cleat_pass_to_json(demo.positions, passing, road=cleat)
    doc["case"] = demo.contact.source
    files.append(write_json(doc, out / "demo_cleat_pass.json"))

    road, plan = demo.rolling.road, demo.plan
    doc = roll_to_json(demo.rolled, plan, road=road, quasi=demo.quasi, resistance=demo.resistance)
    doc["case"] = f"{demo.contact.source} with c_r = {FOUNDATION_DAMPING:g} N s/m/rad"
    files.append(write_json(doc, out / "demo_roll.json"))
    axes = plotting.plot_roll(demo.rolled, plan, road=road, quasi=demo.quasi)
    note = roll_note(plan).replace(" (", "\n(", 1)
    axes[0].text(0.99, 0.03, note, transform=axes[0].transAxes, ha="right", va="bottom", fontsize=7, color="0.3")
    files.append(plotting.save_figure(axes, out / "demo_roll.png"))
    doc = campbell_to_json(demo.sweep)
    doc["case"] = f"{demo.contact.source}, uniform (linear) foundation"
    files.append(write_json(doc, out / "demo_campbell.json"))
    files.append(plotting.save_figure(plotting.campbell_figure(demo.sweep), out / "demo_campbell.png"))
    return files
