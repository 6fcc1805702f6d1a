"""Benchmark of parameter fits (issue 13): the whole fit's wall time, its model evaluations and their time.

Run:  python benchmarks/bench_fit.py [--repeat 5] [--no-cleat]

* ``examples/fit/plate_modes.toml``: four parameters (k_r, k_θ, E_θ, E_t) from a 10-point stiffness curve and
  6 frequencies, three starts. Issue target < 2 s; it must hold on a machine up to 2x slower, so the PASS
  mark here is < 1 s (median of ``--repeat`` fits after a warm-up one).
* ``examples/fit/cleat.toml``: k_r and c_r from a cleat test's axle-force history (one roll per evaluation).
  Issue target < 60 s, PASS mark here < 30 s (one fit, after a warm-up evaluation).

Each line also gives the fit's evaluations, the median time of one model evaluation measured in the same
process (the base case, ``--repeat`` times), and the fit's wall time in units of it: a figure the machine's
load hardly changes. Reference (commit e0e9b7b, before the speed work): 252 evaluations, 2.67 s.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from _timing import median_time

from ringtire.fit.model import make_parameter
from ringtire.fit.problem import Problem
from ringtire.fit.spec import read_fit

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "fit"


def _evaluation_time(spec, repeat: int) -> float:
    """Median time [s] of one model evaluation of the base case (a fresh problem each time: no cache)."""
    params = [make_parameter(spec.case, k, spec.bounds.get(k), where="bench") for k in spec.parameters]

    def one() -> None:
        Problem(case=spec.case, parameters=params, data=spec.data).residual([0.0] * len(params))

    return median_time(one, repeat)


def _fit(name: str, repeat: int, mark: float, target: float) -> None:
    spec = read_fit(EXAMPLES / name)
    per = _evaluation_time(spec, repeat)
    if repeat > 1:
        spec.run()  # warm-up: the compiled kernels and the caches of the first run
    samples, result = [], None
    for _ in range(max(repeat, 1)):
        t0 = time.perf_counter()
        result = spec.run()
        samples.append(time.perf_counter() - t0)
    wall = statistics.median(samples)
    agree = "agree" if result.starts_agree else "do NOT agree"
    print(
        f"{name:18s} {wall:7.3f} s (median of {len(samples)}; PASS mark < {mark:g} s, issue target < {target:g} s): "
        f"{'PASS' if wall < mark else 'FAIL'}; {result.evaluations} evaluations, {len(result.starts)} start(s) {agree}; "
        f"one evaluation {1e3 * per:.2f} ms, the fit = {wall / per:.0f} evaluations' time"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--no-cleat", action="store_true")
    args = parser.parse_args(argv)
    _fit("plate_modes.toml", args.repeat, 1.0, 2.0)
    if not args.no_cleat:
        _fit("cleat.toml", 1, 30.0, 60.0)
    return 0


if __name__ == "__main__":
    from threadpoolctl import threadpool_limits

    # The targets are per core, and the dense kernels are small: one BLAS thread (no oversubscription).
    with threadpool_limits(limits=1):
        raise SystemExit(main())
