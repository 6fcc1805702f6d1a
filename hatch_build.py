"""Build hook: an editable install compiles the sources' bytecode and the numba kernels into the source tree's cache.

``pip install -e .`` builds an editable wheel that points at ``src/``; numba caches compiled kernels next to
their source (``__pycache__``) and loads them while the source is unchanged. Compiling here, once, moves the
first run's ~50 s of CPU (``ringtire demo``: 33-38 s on a two-core machine) into the install, where it runs
on two cores (``ringtire.warmup.compile_all``). The build environment gets the project's runtime
dependencies for this (``require-runtime-dependencies``).

Nothing here can fail the install: where numba in the build environment differs from the one already
installed for the user (numba would reject the cache) or the compilation fails, the hook says so and the
first run compiles as before. ``RINGTIRE_NO_PRECOMPILE=1`` skips it; a regular (non-editable) wheel never
compiles, since its installed sources are new files that the cache would not match.

The bytecode (``__pycache__/*.pyc``) is what pip writes for a regular install: an editable one points at the
sources, and where Python does not write bytecode itself (``PYTHONDONTWRITEBYTECODE``, a read-only checkout)
every process would compile them again as it imports them (~0.14 s of CPU for the solvers, in each command, each
worker of a study and each of the explorer's two processes). ``compileall`` writes it whatever that setting.
"""

from __future__ import annotations

import compileall
import os
import subprocess
import sys
import sysconfig
import time
from importlib import metadata
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

#: Packages whose version the compiled code depends on (numba checks its own; rocket-fft's C functions are
#: linked by name).
COMPILED_AGAINST = ("numba", "rocket-fft")
#: Longest compilation [s] before the hook gives up (about 45 s on an idle two-core machine).
TIME_LIMIT = 900


def _installed_elsewhere(name: str) -> str | None:
    """The version of ``name`` in the interpreter's own site-packages (outside the build environment)."""
    paths = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    for dist in metadata.distributions(path=sorted(paths)):
        if dist.metadata["Name"] and dist.metadata["Name"].lower().replace("_", "-") == name:
            return dist.version
    return None


def _mismatch() -> str | None:
    """Why a cache compiled here would not be loaded by the user's installation, else None."""
    for name in COMPILED_AGAINST:
        try:
            here = metadata.version(name)
        except metadata.PackageNotFoundError:  # --no-build-isolation before the dependencies are installed
            return f"{name} is not installed where the build runs"
        there = _installed_elsewhere(name)
        if there is not None and there != here:
            return f"{name} {there} is installed, the build environment has {here}"
    return None


class CompileKernels(BuildHookInterface):
    PLUGIN_NAME = "custom"

    def initialize(self, version: str, build_data: dict) -> None:
        if version != "editable":
            return
        compileall.compile_dir(str(Path(self.root) / "src" / "ringtire"), quiet=1)  # (it reports, never raises)
        if os.environ.get("RINGTIRE_NO_PRECOMPILE") == "1":
            return
        reason = _mismatch()
        if reason is not None:
            self.app.display_warning(
                f"ringtire: kernels not compiled at install ({reason}); the first run compiles them"
            )
            return
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(Path(self.root) / "src"), *filter(None, [env.get("PYTHONPATH")])])
        self.app.display_info("ringtire: compiling the numba kernels into the source tree's cache (~1 min)")
        start = time.perf_counter()
        try:
            done = subprocess.run(
                [sys.executable, "-m", "ringtire.warmup", "all"],
                cwd=self.root, env=env, capture_output=True, text=True, timeout=TIME_LIMIT,
            )  # fmt: skip
        except (OSError, subprocess.TimeoutExpired) as exc:
            self.app.display_warning(f"ringtire: kernels not compiled at install ({exc}); the first run compiles them")
            return
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or ["no message"])[-1]
            self.app.display_warning(f"ringtire: kernels not compiled at install ({last}); the first run compiles them")
            return
        self.app.display_info(f"ringtire: kernels compiled in {time.perf_counter() - start:.0f} s")
