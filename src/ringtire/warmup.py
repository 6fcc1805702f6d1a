"""Compile the numba kernels ahead of their use: at install time, or in a background process on a first run.

The compiled kernels are cached on disk by numba, but the first run on a machine compiles them: on a two-core
machine about 30 s of CPU for the static and contact kernels with the rigid ring's (:func:`compile_solvers`),
35-40 s for the rolling steps (:func:`compile_rolling`; about 20 s after the solvers in the same process, which
share the static kernels of its initial state) and 45 s for the unilateral Newmark steps (:func:`compile_newmark`).

* At install time: ``pip install -e .`` runs :func:`compile_all` (the build hook ``hatch_build.py``), which
  compiles the static and contact solvers and the rolling steps here and the Newmark steps with the remaining
  solvers' kernels in a second process, into the source tree's cache that the editable install then loads, and
  then the design explorer's first views of the demo tire (:func:`keep_explorer_start`).
  ``RINGTIRE_NO_PRECOMPILE=1`` skips it.
* On a first run without that cache: a job such as ``ringtire demo`` or ``ringtire roll`` needs the rolling
  steps only after its static and contact solves, which compile the other kernels. :func:`start` runs
  :func:`compile_rolling` in a second process meanwhile; :meth:`Background.wait` is called before the roll,
  which then loads them. Nothing is started when the cache already holds them, and a failure of the
  background process costs nothing but the time: the roll then compiles them itself.

``python -m ringtire.warmup [NAME ...]`` runs the named :data:`JOBS` in the current process (default: the
rolling steps); ``all`` compiles everything, on two processes.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Background",
    "start",
    "compile_all",
    "compile_solvers",
    "compile_core",
    "compile_side",
    "compile_newmark",
    "compile_rolling",
    "keep_explorer_start",
    "rolling_cached",
    "JOBS",
    "WAIT_LIMIT",
]

#: Longest wait for the background compilation [s] (it takes ~30-60 s on a two-core machine).
WAIT_LIMIT = 300.0


def _ring():
    import ringtire as rt

    return rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8, density=1100.0)


def compile_solvers() -> None:
    """Small runs of the static and contact solvers, the rigid ring's time loop, the two-cam effective road and
    the energy descent's Hessian, with the types their commands use: statics by both methods (a set small
    enough to factorise, and one for conjugate gradients), contact on a treaded ring (:func:`compile_core` and
    :func:`compile_side`)."""
    compile_core()
    compile_side()


def compile_core() -> None:
    """The active-set static solves (with the compiled compliance of a ring at rest, ``model.blocks.rest_compliance``),
    the result's hub force and the contact on a treaded ring (at a deflection and at a load, and its road outputs)."""
    import ringtire as rt
    from ringtire.contact import solve_contact
    from ringtire.params import Tread

    foundation = rt.Foundation(k_r=1e5, kind="collapsible")
    for harmonics in (16, 50):
        res = rt.solve_static(rt.Tire(ring=_ring(), foundation=foundation), _load(), harmonics=harmonics)
    assert res.hub_force  # the result's hub force (its pairwise sums), which the demo prints
    treaded = rt.Tire(ring=_ring(), foundation=foundation, tread=Tread(thickness=0.01, modulus=1.0e7))
    solve_contact(treaded, deflection=0.01, harmonics=16)
    res = solve_contact(treaded, load=500.0, harmonics=16)  # a load search: its prediction's compiled step
    assert res.contact_length > 0 and res.peak_pressure > 0  # its road outputs (compiled): a study reads them


def compile_side() -> None:
    """The compensation's static solves, the active set called from Python (the static solve's fallbacks, the
    contact's P-controller), the rigid ring's time loop, the two-cam effective road and the energy descent's
    Hessian (stiff foundations' fallback): what no other job's kernels call."""
    import ringtire as rt
    from ringtire.engine import kernels
    from ringtire.engine.foundation import solve_foundation
    from ringtire.engine.operator import static_operator
    from ringtire.enveloping import TwoCam
    from ringtire.rigidring import RigidRing
    from ringtire.roads import Cleat
    from ringtire.solvers.options import harmonics_grid_size

    foundation = rt.Foundation(k_r=1e5, kind="collapsible")
    for harmonics in (16, 50):
        rt.solve_static(
            rt.Tire(ring=_ring(), foundation=foundation), _load(), harmonics=harmonics, method="compensation"
        )
    op = static_operator(rt.Tire(ring=_ring(), foundation=foundation), 16, harmonics_grid_size(16, None))
    theta = np.arange(op.m) * (2 * np.pi / op.m)
    solve_foundation(op, 1e-3 * np.cos(theta), op.alpha * op.u0, method="active-set")
    belt = RigidRing(
        unloaded_radius=0.31, belt_mass=5.0, belt_inertia=0.5, belt_stiffness=1e6, belt_damping=100.0,
        rotation_stiffness=1e4, rotation_damping=1.0, vertical_c1=2e5, vertical_c2=1e6,
    )  # fmt: skip
    t = np.linspace(0.0, 0.01, 11)
    belt.simulate(t, np.zeros_like(t), deflection=0.01)
    cams = TwoCam(half_length=0.05, height=0.02, order=2.0, spacing=0.03)
    cams.effective(Cleat(shape="rectangular", height=0.01, width=0.02), t)
    harmonic = np.array([0, 1, 1], dtype=np.int64)
    kernels.gram(np.ones(8), harmonic, np.array([False, False, True]), np.ones(3))


def _load():
    import ringtire as rt

    return rt.GaussianLoad(radial=-1000.0, sigma=0.02)


def compile_newmark() -> None:
    """Newmark steps on a damped collapsible foundation by both methods (the unilateral steps of a pulse), and on a
    linear one (the linear steps)."""
    import ringtire as rt
    from ringtire.excitations import Forcing, HalfSine
    from ringtire.solvers.dynamic import solve_dynamic

    tire = rt.Tire(ring=_ring(), foundation=rt.Foundation(k_r=1e5, kind="collapsible", c_r=5.0))
    pulse = Forcing(rt.GaussianLoad(radial=-1000.0, sigma=0.02), HalfSine(duration=0.005))
    for method in ("active-set", "compensation"):
        solve_dynamic(tire, pulse, t_end=2e-3, dt=5e-4, harmonics=8, method=method, progress=False)
    linear = rt.Tire(ring=_ring(), foundation=rt.Foundation(k_r=1e5, c_r=5.0))
    solve_dynamic(linear, pulse, t_end=2e-3, dt=5e-4, harmonics=8, progress=False)


def compile_all() -> None:
    """Compile every kernel into numba's cache, on two cores where there are two: the Newmark steps and then
    :func:`compile_side` (:data:`JOBS`) in a second process while this one runs :func:`compile_core` and then
    :func:`compile_rolling`.

    The split balances the two processes (about 50 s of CPU each on this project's 2-core machine) and keeps the
    static kernels, which the solvers and the rolling run's initial state share, in this process: the second
    reaches the compensation's static solves after the Newmark steps, when this one has cached those kernels.
    """
    background = Background(_spawn("newmark", "side") if len(os.sched_getaffinity(0)) >= 2 else None)
    compile_core()
    compile_rolling()
    background.wait()
    compile_side()  # loads what the second process compiled, or compiles what it did not
    compile_newmark()
    keep_explorer_start()


def keep_explorer_start() -> None:
    """The design explorer's first views of the demo tire, into its cache of first views: ``ringtire explore`` without
    a case file then starts from them, not from their solves in a second process (:mod:`ringtire.explore.startup`;
    about 1 s of CPU, here once)."""
    from .explore.startup import keep_demo_views

    keep_demo_views()


def compile_rolling() -> None:
    """A two-step roll of a small ring over a flat road: compiles the rolling kernels with the types of any roll.

    The foundation is linear so that the steady contact it starts from needs no foundation kernels (the caller
    compiles those); the rolling steps have the same types for every foundation law.
    """
    import ringtire as rt
    from ringtire.excitations import Constant, Forcing
    from ringtire.model.rotating import Rotation
    from ringtire.params import Tread
    from ringtire.roads import Flat
    from ringtire.solvers.dynamic import RoadContact, solve_dynamic

    ring = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8, density=1100.0)
    foundation = rt.Foundation(k_r=1e5)
    tire = rt.Tire(ring=ring, foundation=foundation, tread=Tread(thickness=0.01, modulus=1.0e7))
    speed = 8.0  # m/s
    solve_dynamic(
        tire,
        Forcing((), Constant(value=0.0)),
        t_end=8e-4,
        dt=4e-4,
        harmonics=8,
        initial="static",
        rotation=Rotation(speed=-speed / 0.3),
        contact=RoadContact(road=Flat(), deflection=0.005, travel_speed=speed, start=0.0),
        progress=False,
    )


def rolling_cached() -> bool:
    """Whether numba's cache holds the rolling steps (False when it cannot tell)."""
    from .engine import steps

    try:
        return bool(os.path.exists(steps.contact_steps._cache._cache_file._index_path))  # numba's cache index
    except AttributeError:  # another numba version: assume a first run
        return False


@dataclass
class Background:
    """A running background compilation."""

    process: subprocess.Popen[bytes] | None

    def wait(self) -> None:
        """Wait for it to finish (at most :data:`WAIT_LIMIT`; then stop it and go on)."""
        if self.process is None:
            return
        try:
            self.process.wait(timeout=WAIT_LIMIT)
        except subprocess.TimeoutExpired:
            self.process.kill()
        self.process = None


def start() -> Background:
    """Start compiling the rolling kernels in a second process, if they are not cached and a second core exists."""
    if rolling_cached() or len(os.sched_getaffinity(0)) < 2 or os.environ.get("NUMBA_DISABLE_JIT") == "1":
        return Background(None)
    return Background(_spawn("rolling"))


def _spawn(*jobs: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "ringtire.warmup", *jobs],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


#: What ``python -m ringtire.warmup NAME...`` runs (no name: the rolling steps).
JOBS = {
    "solvers": compile_solvers,
    "core": compile_core,
    "side": compile_side,
    "newmark": compile_newmark,
    "rolling": compile_rolling,
    "explore": keep_explorer_start,
    "all": compile_all,
}

if __name__ == "__main__":
    for job in sys.argv[1:] or ["rolling"]:
        JOBS[job]()
