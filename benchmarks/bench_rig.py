"""Benchmark of the virtual rig tests and the rigid ring (issue 14 targets), both example tires.

Run:  python benchmarks/bench_rig.py [--repeat 3] [--harmonics 64]

* all rig tests of one tire together (vertical and footprint sweep to 2 FNOMIN, modal unloaded and loaded,
  envelope passes and fit, cleat at 20/40/60 km/h with the rigid ring on both effective roads): target
  < 30 s, here < 15 s (the figure must hold on a machine up to 2x slower);
* the rigid ring's cleat run (effective road and time loop) against the ring's roll at 40 km/h, same
  times, same run: target >= 100x faster.

Timings are medians over --repeat calls after one warm-up call (numba's disk caches loaded, the ring's
factorisations built); the warm-up call's time is printed too.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from _timing import median_time

from ringtire.io.config import read_case
from ringtire.rig import cleat_test, run_rigs
from ringtire.rig.cleat import CAM_SAMPLES, rigid_run
from ringtire.rig.envelope import default_obstacles
from ringtire.rig.loaded import loaded_modes
from ringtire.rolling import KM_H, plan_roll, roll

CASES = Path(__file__).parents[1] / "examples" / "cases"
TIRES = ("car_205_55R16", "npt_shear_band")
FNOMIN = 4000.0  # N: both cases' [contact] load
#: The target for all rig tests of one tire on this machine: the issue's 30 s on a machine up to 2x slower.
ALL_RIGS_TARGET = 15.0
SPEEDUP_TARGET = 100.0


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def all_rigs(case, harmonics: int):
    """Every rig test of one tire, as ``ringtire rig`` runs them; returns the reduction, envelope and cleat test."""
    tire = case.tire
    red, env = run_rigs(tire, fnomin=FNOMIN, max_load=2 * FNOMIN, harmonics=harmonics)
    loaded_modes(tire, FNOMIN)
    cleat = cleat_test(tire, default_obstacles(tire)[1], load=FNOMIN, harmonics=harmonics,
                       hoop_tension=case.hoop_tension, rigid=red.model, envelope=env,
                       half_length=float(red.footprint.half_length(FNOMIN)))  # fmt: skip
    return red, env, cleat


def bench_tire(name: str, repeat: int, harmonics: int) -> bool:
    """Print one tire's figures; True if both meet their targets."""
    case = read_case(CASES / f"{name}.toml")
    t0 = time.perf_counter()
    red, env, test = all_rigs(case, harmonics)
    first = time.perf_counter() - t0
    t_all = median_time(lambda: all_rigs(case, harmonics), repeat)
    ok_all = t_all < ALL_RIGS_TARGET
    print(f"{name}: all rig tests {t_all:.2f} s (median of {repeat}; first call {first:.2f} s) "
          f"-> target < {ALL_RIGS_TARGET:g} s {verdict(ok_all)}")  # fmt: skip

    # The cleat run at 40 km/h: the ring's roll (warm) against the rigid ring's road and time loop.
    road, speed = default_obstacles(case.tire)[1], 40 * KM_H
    plan = plan_roll(case.tire, road, speed=speed, deflection=test.deflection, harmonics=harmonics,
                     hoop_tension_choice=case.hoop_tension)  # fmt: skip
    t = roll(case.tire, road, plan, progress=False).t
    t_ring = median_time(lambda: roll(case.tire, road, plan, progress=False), max(3, repeat))
    cams = env.cams(env.find(road, FNOMIN))
    shift = plan.road_shift(t)
    t_rigid = median_time(lambda: rigid_run(red.model, cams, road, t, shift, test.deflection), 50)
    t_loop = median_time(lambda: red.model.simulate(t, 0 * t, deflection=test.deflection), 50)
    ratio = t_ring / t_rigid
    ok_ratio = ratio >= SPEEDUP_TARGET
    print(f"  cleat at 40 km/h, {t.size} steps: ring {t_ring * 1e3:.1f} ms, rigid ring {t_rigid * 1e3:.3f} ms "
          f"(time loop {t_loop * 1e3:.3f} ms, two-cam road on {CAM_SAMPLES} points the rest) -> x{ratio:.0f} "
          f"faster, target >= x{SPEEDUP_TARGET:g} {verdict(ok_ratio)}")  # fmt: skip
    run = test.runs[0]
    print(f"  first speed of the first call (the ring's factorisations built, numba's caches loaded): ring "
          f"{run.seconds:.3f} s, rigid ring {run.rigid_seconds * 1e3:.2f} ms")  # fmt: skip
    return ok_all and ok_ratio


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--harmonics", type=int, default=64)
    args = parser.parse_args(argv)
    results = [bench_tire(name, args.repeat, args.harmonics) for name in TIRES]
    return 0 if all(results) else 1


if __name__ == "__main__":
    from threadpoolctl import threadpool_limits

    # The targets are per core, and the dense kernels are small: one BLAS thread (no oversubscription).
    with threadpool_limits(limits=1):
        raise SystemExit(main())
