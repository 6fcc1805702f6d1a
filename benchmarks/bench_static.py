"""Benchmark of the static solvers (collapsible and bilinear N = 50 under 1 ms; >= 1000x faster than CalculiX).

Run:  python benchmarks/bench_static.py [--repeat 200] [--no-fe]

The case is the thesis Table 1 ring on a collapsible foundation under a Gaussian −1000 N at the bottom; the
bilinear target is the same ring with 10 % of K_r kept in compression (docs/model.md §6.6).
Two timings per N and method:

* ``warm``: the same tire solved again (a load sweep on one design): the per-harmonic compliance and the
  factorisation of the collapsed set are cached on the immutable Tire;
* ``cold``: a new design every call (K_r varied by 1e-9 relative), so nothing is cached: what a design
  sweep pays.

Baselines run in the same process: the linear-foundation solve, the thesis's compensation iteration, and —
when CalculiX (``ccx``) is installed — the finite-element model of the same case
(:func:`ringtire.validation.calculix.solve_static_fe`, default mesh 360 × 4 CPS8R).
"""

from __future__ import annotations

import argparse
import itertools
import shutil
import time

from _timing import median_time

import ringtire as rt

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8)
LOAD = rt.GaussianLoad(radial=-1000.0, sigma=0.02)


def tire(kind: str, k_r: float = 1.0e5) -> rt.Tire:
    k_rc = 0.1 * k_r if kind == "bilinear" else None
    return rt.Tire(ring=RING, foundation=rt.Foundation(k_r=k_r, kind=kind, k_r_compression=k_rc))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=200)
    parser.add_argument("--no-fe", action="store_true", help="skip the CalculiX baseline")
    args = parser.parse_args(argv)

    counter = itertools.count(1)

    def fresh(kind: str) -> rt.Tire:
        return tire(kind, 1.0e5 * (1 + 1e-9 * next(counter)))

    print(f"{'N':>5} {'method':>13} {'iters':>6} {'warm ms':>9} {'cold ms':>9} {'cold/linear':>12}")
    warm: dict[tuple[int, str], float] = {}
    cold: dict[tuple[int, str], float] = {}
    for n in (50, 100, 200, 400):
        t_lin = median_time(lambda n=n: rt.solve_static(fresh("linear"), LOAD, harmonics=n), args.repeat)
        print(f"{n:>5} {'linear':>13} {0:>6} {'':>9} {t_lin * 1e3:>9.3f} {1.0:>12.1f}")
        for method in ("active-set", "compensation"):
            same = tire("collapsible")
            res = rt.solve_static(same, LOAD, harmonics=n, method=method)
            warm[n, method] = median_time(
                lambda n=n, m=method, t=same: rt.solve_static(t, LOAD, harmonics=n, method=m), args.repeat
            )
            cold[n, method] = median_time(
                lambda n=n, m=method: rt.solve_static(fresh("collapsible"), LOAD, harmonics=n, method=m), args.repeat
            )
            print(
                f"{n:>5} {method:>13} {res.iterations:>6} {warm[n, method] * 1e3:>9.3f} "
                f"{cold[n, method] * 1e3:>9.3f} {cold[n, method] / t_lin:>12.1f}"
            )
    for method in ("active-set", "compensation"):
        growth = ", ".join(f"N={n}: x{cold[n, method] / cold[50, method]:.1f}" for n in (100, 200, 400))
        print(f"growth of the cold {method} time relative to N=50: {growth}")
    t50 = cold[50, "active-set"]
    print(f"compensation / active-set at N=50 (cold): {cold[50, 'compensation'] / t50:.2f}")
    print(f"target: collapsible N=50 under 1 ms median (cold) -> {t50 * 1e3:.3f} ms {'PASS' if t50 < 1e-3 else 'FAIL'}")
    for method in ("active-set", "compensation"):
        t_bl = median_time(
            lambda m=method: rt.solve_static(fresh("bilinear"), LOAD, harmonics=50, method=m), args.repeat
        )
        print(f"target: bilinear (K_rc = 0.1 K_r) {method} N=50 under 1 ms median (cold) -> {t_bl * 1e3:.3f} ms "
              f"{'PASS' if t_bl < 1e-3 else 'FAIL'}")  # fmt: skip

    if args.no_fe:
        return 0
    if shutil.which("ccx") is None:
        print("CalculiX baseline skipped: ccx not found (apt-get install calculix-ccx)")
        return 0
    from ringtire.validation.calculix import solve_static_fe

    t0 = time.perf_counter()
    fe = solve_static_fe(tire("collapsible"), [LOAD])
    t_fe = time.perf_counter() - t0
    ring = rt.solve_static(tire("collapsible"), LOAD, harmonics=50)
    print(f"CalculiX, same collapsible case (360 x 4 CPS8R, {fe.iterations} Newton iterations): {t_fe:.2f} s wall")
    print(
        f"  bottom u_r: ring model {ring.displacement([0.0])[0, 0] * 1e3:.4f} mm, FE {fe.displacement([0.0])[0, 0] * 1e3:.4f} mm"
    )
    ratio = t_fe / t50
    print(
        f"ringtire active-set N=50 (cold) is x{ratio:,.0f} faster than CalculiX {'PASS' if ratio >= 1000 else 'FAIL'}"
    )
    return 0


if __name__ == "__main__":
    from threadpoolctl import threadpool_limits

    # The targets are per core, and the dense kernels are small: one BLAS thread (no oversubscription).
    with threadpool_limits(limits=1):
        raise SystemExit(main())
