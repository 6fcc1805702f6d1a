"""Benchmark of building a laminated tire (issue 11: a 10-ply layup adds under 0.1 ms to building a tire).

Run:  python benchmarks/bench_layup.py [--rounds 41] [--batch 200]

What is timed, per call (a call builds a ``Tire`` with a ``Ring``):

* ``homogeneous`` (the baseline): ``Ring(radius, thickness, width, E_theta, G, density)`` and a Tire;
* ``warm``: ``Ring.from_plies`` of the same 10 Ply objects again (a load or foundation sweep on one band:
  the plies' Layup is cached by value);
* ``cold``: 10 plies (alternating cord and rubber at ±20°) whose thicknesses and angles are new in every
  call, the Ply objects built beforehand: nothing of the layup is cached (neither the Layup nor any
  ply's plane compliance), the case of a design sweep over the band;
* ``cold + plies``: as ``cold``, with the 10 Ply objects built inside the call from their (material,
  thickness, angle), as a case file's plies are (the new numbers themselves are made beforehand).

The section constants are computed when a solver first asks (``section_constants``, once per solve): timed
separately, against the same call for the homogeneous ring.

The machine may be shared: time is this process's CPU time (``time.process_time``, so that other
processes' turns on the cores do not count), the variants are timed interleaved, in ``--rounds`` rounds of
``--batch`` calls each (the mean per call of a batch), and each figure is the median over the rounds of
the difference to the baseline's batch of the same round. Figures must hold on a machine up to 2x slower,
so each verdict is against half the target: PASS when the added time is under 50 us (target 100 us).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

import ringtire as rt
from ringtire.model.ring import section_constants
from ringtire.params import Material, Ply

CORD = Material(name="cord", E1=20.4e9, E2=30.2e6, E3=30.2e6, nu12=0.39, nu13=0.39, nu23=0.52, G12=10.2e6,
                G13=10.2e6, G23=9.92e6, density=1150.0)  # fmt: skip
RUBBER = Material(name="rubber", E=4.8e6, nu=0.45, density=1100.0)
FOUNDATION = rt.Foundation(k_r=1e5, k_theta=2.5e4)
#: The issue's target for the time a 10-ply layup adds to building a tire [s].
TARGET = 1e-4
#: The verdict's limit: the target on a machine 2x slower than this one [s].
LIMIT = TARGET / 2


def layers(i: int) -> list[tuple[Material, float, float]]:
    """(material, thickness [m], angle [deg]) of 10 plies, perturbed by ``i`` (a new layup for every i > 0)."""
    f = 1 + 1e-9 * i
    return [(CORD if k % 2 else RUBBER, 1e-3 * f, 20.0 * f * (-1) ** k) for k in range(10)]


def plies(i: int) -> list[Ply]:
    """The 10 plies of :func:`layers`."""
    return [Ply(material=m, thickness=t, angle=a) for m, t, a in layers(i)]


def batch_time(fn: Callable[[], Any], batch: int) -> float:
    """Mean CPU time [s] per call of ``batch`` calls of ``fn``."""
    t0 = time.process_time()
    for _ in range(batch):
        fn()
    return (time.process_time() - t0) / batch


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=41)
    parser.add_argument("--batch", type=int, default=200)
    args = parser.parse_args(argv)
    calls = (args.rounds + 1) * args.batch + 2
    fixed = plies(0)
    made = iter([plies(i) for i in range(1, calls)])  # one fresh layup per call
    numbers = iter([layers(i) for i in range(calls, 2 * calls)])  # and fresh numbers for the plies of one

    def base() -> rt.Tire:
        ring = rt.Ring(radius=0.3, thickness=0.01, width=0.1, E_theta=1e9, G=1e7, density=1100.0)
        return rt.Tire(ring=ring, foundation=FOUNDATION)

    def layup(p: list[Ply]) -> rt.Tire:
        return rt.Tire(ring=rt.Ring.from_plies(radius=0.3, width=0.1, plies=p), foundation=FOUNDATION)

    ring, hom = layup(fixed).ring, base().ring
    variants: dict[str, Callable[[], Any]] = {
        "homogeneous": base,
        "warm": lambda: layup(fixed),
        "cold": lambda: layup(next(made)),
        "cold + plies": lambda: layup([Ply(material=m, thickness=t, angle=a) for m, t, a in next(numbers)]),
        "section, homogeneous": lambda: section_constants(hom),
        "section, 10 plies": lambda: section_constants(ring),
    }
    samples: dict[str, list[float]] = {name: [] for name in variants}
    for r in range(args.rounds + 1):  # round 0 warms up (caches, branch predictors) and is dropped
        for name, fn in variants.items():
            t = batch_time(fn, args.batch)
            if r:
                samples[name].append(t)
    median = {name: statistics.median(s) for name, s in samples.items()}

    def added(name: str, baseline: str) -> float:
        return statistics.median(a - b for a, b in zip(samples[name], samples[baseline], strict=True))

    print(f"{'homogeneous Ring + Tire':<28} {median['homogeneous'] * 1e6:8.1f} us")
    for name in ("warm", "cold", "cold + plies"):
        extra = added(name, "homogeneous")
        verdict = "PASS" if extra < LIMIT else "FAIL"
        print(
            f"{'10 plies, ' + name:<28} {median[name] * 1e6:8.1f} us  adds {extra * 1e6:6.1f} us "
            f"(x{median[name] / median['homogeneous']:.2f})  {verdict} (< {LIMIT * 1e6:.0f} us, "
            f"target {TARGET * 1e6:.0f} us)"
        )
    extra = added("section, 10 plies", "section, homogeneous")
    print(
        f"{'section_constants, 10 plies':<28} {median['section, 10 plies'] * 1e6:8.1f} us  adds {extra * 1e6:6.1f} us"
        f" to the homogeneous {median['section, homogeneous'] * 1e6:.1f} us (once per solve)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
