"""Benchmark of parameter fits (issue 13): the whole fit's wall time, its model evaluations and their time.

Run:  python benchmarks/bench_fit.py [--repeat 5] [--no-cleat]

* ``examples/fit/plate_modes.toml``: four parameters (k_r, k_θ, E_θ, E_t) from a 10-point stiffness curve and
  6 frequencies, three starts. Issue target < 2 s; it must hold on a machine up to 2x slower, so the PASS
  mark here is < 1 s (median of ``--repeat`` fits after a warm-up one).
* ``examples/fit/cleat.toml``: k_r and c_r from a cleat test's axle-force history (one roll per evaluation).
  Issue target < 60 s, PASS mark here < 30 s (one fit, after a warm-up evaluation).

Each line also gives the fit's evaluations, the median time of one model evaluation of the base case
measured in the same process between the fits, and the fit's wall time in units of it: a figure the
machine's load changes less than the seconds. Reference (commit e0e9b7b, before the speed work): 252 evaluations, 2.67 s.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from ringtire.fit.model import make_parameter
from ringtire.fit.problem import Problem
from ringtire.fit.spec import read_fit

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "fit"


def _evaluation(spec):
    """One model evaluation of the base case (a fresh problem: no cache)."""
    params = [make_parameter(spec.case, k, spec.bounds.get(k), where="bench") for k in spec.parameters]
    return lambda: Problem(case=spec.case, parameters=params, data=spec.data).residual([0.0] * len(params))


def _fit(name: str, repeat: int, mark: float, target: float) -> None:
    """Median wall time of the fit over ``repeat`` runs after a warm-up one; each run follows three timed
    evaluations of the base case, so that the fit's time in evaluations sees the same machine load."""
    spec = read_fit(EXAMPLES / name)
    one = _evaluation(spec)
    one()  # warm-up: the compiled kernels
    if repeat > 1:
        spec.run()
    walls, evals, result = [], [], None
    for _ in range(max(repeat, 1)):
        for _ in range(3):
            t0 = time.perf_counter()
            one()
            evals.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        result = spec.run()
        walls.append(time.perf_counter() - t0)
    wall, per = statistics.median(walls), statistics.median(evals)
    agree = "agree" if result.starts_agree else "do NOT agree"
    print(
        f"{name:18s} {wall:7.3f} s (median of {len(walls)}; PASS mark < {mark:g} s, issue target < {target:g} s): "
        f"{'PASS' if wall < mark else 'FAIL'}; {result.evaluations} evaluations, {len(result.starts)} start(s) {agree}; "
        f"one evaluation {1e3 * per:.2f} ms (median of {len(evals)}), the fit = {wall / per:.0f} evaluations' time"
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
