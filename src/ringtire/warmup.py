"""Compile the rolling kernels in a background process on a first run, while the caller does other work.

The compiled kernels are cached on disk by numba, but the first run on a machine compiles them: about half
of that time goes to the rolling steps (:func:`ringtire.engine.steps.contact_steps` and what it calls), which
a job such as ``ringtire demo`` or ``ringtire roll`` needs only after its static and contact solves. Those
solves compile the other half. :func:`start` runs a two-step roll of a small ring in a second process, which
compiles the rolling steps into the same cache on the second core; :meth:`Background.wait` is called before
the roll, which then loads them. Nothing is started when the cache already holds them, and a failure of the
background process costs nothing but the time: the roll then compiles them itself.

``python -m ringtire.warmup`` runs the two-step roll in the current process.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass

__all__ = ["Background", "start", "compile_rolling", "rolling_cached", "WAIT_LIMIT"]

#: Longest wait for the background compilation [s] (it takes ~30-60 s on a two-core machine).
WAIT_LIMIT = 300.0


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
    process = subprocess.Popen(
        [sys.executable, "-m", "ringtire.warmup"],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return Background(process)


if __name__ == "__main__":
    compile_rolling()
