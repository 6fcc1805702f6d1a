"""Benchmark of the rolling resistance (issue 11 target: one speed and load under 20 ms).

Run:  python benchmarks/bench_resistance.py

The demo tire (the built-in contact case with C_Er = 36 N s/m/rad) on its collapsible foundation and on a
linear one, at 60 km/h under 2000 N: the time of one value from scratch (after the tire's critical speed,
computed once per tire), of one value with the deflection of a neighbouring speed as the load search's start
(as a sweep's first solve), and of one value at a given deflection; with N = 64 (the default) and N = 32. The
convergence of D/V in N is printed beside (against N = 128). Last, the time a point of a 6 × 3 speed-load
sweep (``resistance_sweep``, each load's search from the last speed's deflection and contact sets).
"""

from __future__ import annotations

import dataclasses
import time

from ringtire.io.config import default_contact_case
from ringtire.resistance import resistance_sweep, rolling_resistance

SPEED, LOAD, REPEAT = 60 / 3.6, 2000.0, 9
#: The issue's 20 ms for one value, halved: another machine of this kind may be 2x slower.
MARGIN_TARGET = 0.010


def tire(kind: str):
    base = default_contact_case().tire
    return dataclasses.replace(base, foundation=dataclasses.replace(base.foundation, kind=kind, c_r=36.0))


CALLS = iter(range(1, 10_000))


def best(fn) -> float:
    """Best of REPEAT calls, each at a speed of its own (no cached operator of an earlier call helps it)."""
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        fn(SPEED * (1 + 1e-3 * next(CALLS)))
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    for kind in ("collapsible", "linear"):
        t = tire(kind)
        ref = rolling_resistance(t, speed=SPEED, load=LOAD, harmonics=128)
        for n in (64, 48, 32):
            rr = rolling_resistance(t, speed=SPEED, load=LOAD, harmonics=n)  # also the cached critical speed
            cold = best(lambda v, t=t, n=n: rolling_resistance(t, speed=v, load=LOAD, harmonics=n))
            warm = best(
                lambda v, t=t, n=n, d=rr.deflection: rolling_resistance(t, speed=v, load=LOAD, harmonics=n, guess=d)
            )
            fixed = best(lambda v, t=t, n=n, d=rr.deflection: rolling_resistance(t, speed=v, deflection=d, harmonics=n))
            print(
                f"{kind:11s} N = {n:3d}: F = {rr.force:.5g} N (coefficient {rr.coefficient:.4g}, {rr.power:.4g} W, "
                f"δ = {rr.deflection * 1e3:.3f} mm; D/V vs N = 128: {rr.force / ref.force - 1:+.1e}); "
                f"load search {cold * 1e3:.1f} ms, from a neighbour's δ {warm * 1e3:.1f} ms, at a deflection "
                f"{fixed * 1e3:.1f} ms; target 20 ms, with the 2x margin 10 ms: {'PASS' if cold < MARGIN_TARGET else 'FAIL'}"
            )

    sweep_speeds, sweep_loads = [v / 3.6 for v in (30, 40, 50, 60, 70, 80)], [1000.0, 2000.0, 3000.0]
    for kind in ("collapsible", "linear"):
        t = tire(kind)
        resistance_sweep(t, sweep_speeds[:1], sweep_loads[:1])  # the critical speed, cached per tire
        t0 = time.perf_counter()
        resistance_sweep(t, sweep_speeds, sweep_loads)
        per = (time.perf_counter() - t0) / (len(sweep_speeds) * len(sweep_loads))
        print(f"{kind:11s} N =  64: a 6 x 3 speed-load sweep (each load's search from the last speed's deflection "
              f"and contact sets): {per * 1e3:.1f} ms a point")  # fmt: skip


if __name__ == "__main__":
    main()
