"""Benchmark of building a laminated tire (issue 11: a 10-ply layup adds under 0.1 ms to building a tire).

Run:  python benchmarks/bench_layup.py [--repeat 2000]

Baseline: a homogeneous Ring + Tire. Layup: the same with ``Ring.from_plies`` of 10 plies (alternating
cord at ±20° and rubber), three ways:

* ``warm``: the same plies again (a load or foundation sweep on one band: the layup is cached);
* ``cold``: new ply thicknesses every call (a design sweep over the band: nothing cached);
* ``cold + plies``: the 10 Ply objects built in the call too.

The section constants are computed when a solver first asks (``section_constants``), timed separately.
"""

from __future__ import annotations

import argparse
import itertools

from _timing import median_time

import ringtire as rt
from ringtire.model.ring import section_constants
from ringtire.params import Material, Ply

CORD = Material(name="cord", E1=20.4e9, E2=30.2e6, E3=30.2e6, nu12=0.39, nu13=0.39, nu23=0.52, G12=10.2e6,
                G13=10.2e6, G23=9.92e6, density=1150.0)  # fmt: skip
RUBBER = Material(name="rubber", E=4.8e6, nu=0.45, density=1100.0)
FOUNDATION = rt.Foundation(k_r=1e5, k_theta=2.5e4)
TARGET = 1e-4  # s


def plies(t: float) -> list[Ply]:
    return [Ply(material=CORD if i % 2 else RUBBER, thickness=t, angle=20.0 * (-1) ** i) for i in range(10)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2000)
    args = parser.parse_args(argv)
    counter = itertools.count(1)
    fixed = plies(1e-3)
    made = [plies(1e-3 * (1 + 1e-9 * i)) for i in range(args.repeat + 2)]  # one fresh layup per call
    fresh = iter(made)

    def base() -> rt.Tire:
        ring = rt.Ring(radius=0.3, thickness=0.01, width=0.1, E_theta=1e9, G=1e7, density=1100.0)
        return rt.Tire(ring=ring, foundation=FOUNDATION)

    def layup(p: list[Ply]) -> rt.Tire:
        return rt.Tire(ring=rt.Ring.from_plies(radius=0.3, width=0.1, plies=p), foundation=FOUNDATION)

    t_base = median_time(base, args.repeat)
    t_warm = median_time(lambda: layup(fixed), args.repeat)
    t_cold = median_time(lambda: layup(next(fresh)), args.repeat)
    t_plies = median_time(lambda: layup(plies(1e-3 * (1 + 1e-9 * next(counter)))), args.repeat)
    ring = layup(fixed).ring
    t_section = median_time(lambda: section_constants(ring), args.repeat)
    print(f"homogeneous Ring + Tire      {t_base * 1e6:8.1f} us")
    for name, t in (("10 plies, warm", t_warm), ("10 plies, cold", t_cold), ("10 plies, cold + plies", t_plies)):
        added = t - t_base
        verdict = "PASS" if added < TARGET else "FAIL"
        print(f"{name:<28} {t * 1e6:8.1f} us  adds {added * 1e6:7.1f} us  {verdict} (< {TARGET * 1e6:.0f} us)")
    print(f"section_constants, 10 plies  {t_section * 1e6:8.1f} us (once per solve)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
