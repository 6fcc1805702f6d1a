"""Benchmark of the contact solver (issue 4 targets).

Run:  python benchmarks/bench_contact.py [--repeat 50] [--no-fe]

* flat-road contact at 20 mm on the collapsible foundation, N = 64: target < 5 ms median;
* the same at a load of 2000 N, a new design each call (a design study's contact: no cache reused);
* a 20-point vertical stiffness curve (5..25 mm, warm-started): target < 50 ms;
* a 200-position quasi-static pass over a 10 mm × 20 mm rectangular cleat at 20 mm: target < 1 s;
* the thesis's P-controller against the default complementarity solver, same case, same run;
* the CalculiX contact model of the same case, when ccx is installed (ratio).
"""

from __future__ import annotations

import argparse
import shutil
import time

import numpy as np
from _timing import median_time

import ringtire as rt
from ringtire.contact import cleat_pass, solve_contact, stiffness_curve
from ringtire.params import Tread

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8)
TREAD = Tread(thickness=0.01, modulus=1.0e7)


def tire(kind: str) -> rt.Tire:
    return rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1.0e5, kind=kind), tread=TREAD)


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50)
    parser.add_argument("--no-fe", action="store_true")
    args = parser.parse_args(argv)
    col = tire("collapsible")

    t_lin = median_time(lambda: solve_contact(tire("linear"), deflection=0.02, harmonics=64), args.repeat)
    t_col = median_time(lambda: solve_contact(col, deflection=0.02, harmonics=64), args.repeat)
    res = solve_contact(col, deflection=0.02, harmonics=64)
    print(
        f"flat 20 mm, N=64: linear {t_lin * 1e3:.2f} ms, collapsible {t_col * 1e3:.2f} ms "
        f"({res.iterations} set updates, F_z = {res.force[1]:.1f} N) -> target < 5 ms {verdict(t_col < 5e-3)}"
    )

    # A design study's contact: a new tire each call (K_r moved by 1e-9), so no operator or factorisation is reused.
    designs = iter(range(1, 10**9))

    def new_design() -> rt.Tire:
        return rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1.0e5 * (1 + 1e-9 * next(designs)), kind="collapsible"),
                       tread=TREAD)  # fmt: skip

    t_load = median_time(lambda: solve_contact(new_design(), load=2000.0, harmonics=64), args.repeat)
    at_load = solve_contact(new_design(), load=2000.0, harmonics=64)
    print(
        f"flat at 2000 N, N=64, a new design each call: {t_load * 1e3:.2f} ms "
        f"({at_load.timings['contact_solves']:.0f} contact solve(s) in its load search, "
        f"|dF_z|/F_z = {abs(at_load.force[1] - 2000.0) / 2000.0:.1e})"
    )

    deflections = np.linspace(0.005, 0.025, 20)
    t_curve = median_time(lambda: stiffness_curve(col, None, deflections, harmonics=64), max(3, args.repeat // 10))
    print(f"20-point stiffness curve: {t_curve * 1e3:.1f} ms -> target < 50 ms {verdict(t_curve < 0.05)}")

    try:
        from ringtire.roads import Cleat
    except ImportError:
        print("cleat pass skipped: ringtire.roads not available")
    else:
        cleat = Cleat(shape="rectangular", height=0.01, width=0.02, position=0.0)
        positions = np.linspace(-0.2, 0.2, 200)
        t0 = time.perf_counter()
        cleat_pass(col, cleat, positions, deflection=0.02, harmonics=64)
        t_pass = time.perf_counter() - t0
        print(f"200-position cleat pass: {t_pass:.3f} s -> target < 1 s {verdict(t_pass < 1.0)}")

    t0 = time.perf_counter()
    fb = solve_contact(col, deflection=0.02, harmonics=64, method="feedback", rtol=1e-10)
    t_fb = time.perf_counter() - t0
    print(
        f"P-controller (feedback, rtol 1e-10): {t_fb * 1e3:.1f} ms, {fb.iterations} pressure updates; "
        f"x{t_fb / t_col:.0f} the complementarity solver's time ({res.iterations} set updates); "
        f"|dF_z|/F_z = {abs(fb.force[1] - res.force[1]) / res.force[1]:.1e}"
    )

    if args.no_fe or shutil.which("ccx") is None:
        return 0
    try:
        from ringtire.validation import calculix_contact
    except ImportError:
        print("CalculiX contact baseline skipped: ringtire.validation.calculix_contact not available")
        return 0
    t0 = time.perf_counter()
    calculix_contact.solve_contact_fe(col, deflection=0.02)
    t_fe = time.perf_counter() - t0
    print(f"CalculiX contact model, same case: {t_fe:.2f} s -> ringtire x{t_fe / t_col:,.0f} faster")
    return 0


if __name__ == "__main__":
    from threadpoolctl import threadpool_limits

    # The targets are per core, and the dense kernels are small: one BLAS thread (no oversubscription).
    with threadpool_limits(limits=1):
        raise SystemExit(main())
