"""The background compilation of the rolling kernels compiles exactly what a real roll then uses."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

from ringtire import warmup

ROLL_AFTER_WARMUP = """
import sys
sys.path.insert(0, {tests!r})
from engine.cases import roll, tire
from ringtire import warmup
from ringtire.engine import steps
warmup.compile_rolling()
before = len(steps.contact_steps.signatures)
roll(tire(tread=True, kind="collapsible", c_r=36.0), 8.0, t_end=2e-3, harmonics=8)
print(before, len(steps.contact_steps.signatures))
"""


def test_a_roll_after_the_warmup_adds_no_specialisation():
    """A collapsible, damped roll over a cleat has the types of the warm-up's linear roll on a flat road: the
    kernel compiled in the background is the one the roll loads (a second signature would compile again)."""
    code = ROLL_AFTER_WARMUP.format(tests=str(Path(__file__).parent))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, check=True)
    assert done.stdout.split() == ["1", "1"], done.stderr[-2000:]


def test_nothing_starts_when_the_kernels_are_cached():
    warmup.compile_rolling()  # in this process: compiled or loaded, and cached
    assert warmup.rolling_cached()
    background = warmup.start()
    assert background.process is None
    background.wait()  # a no-op


COMMANDS_AFTER_WARMUP = """
import json
from ringtire import warmup
from ringtire.demo import solve_demo
from ringtire.engine import kernels, statics, steps
from ringtire.engine.setsolve import fourier_sets_solve, hessian_update, next_sets, road_outputs, window_numbers
from ringtire.enveloping import cam_maximum
from ringtire.model.blocks import block_inverse, harmonic_blocks, rest_compliance, shift_modes, unshift_modes
from ringtire.io.case_reading import read_case
from ringtire.rigidring import newmark_steps, residual_scalar
from ringtire.solvers.dynamic import solve_dynamic

for job in ("solvers", "newmark", "rolling"):
    warmup.JOBS[job]()
compiled = [kernels.active_set, kernels.compensation, steps.unilateral_steps, steps.contact_steps,
            newmark_steps, residual_scalar, cam_maximum, kernels.gram,  # kernels.sweeps: inside the rolling steps
            kernels.spectra, kernels.product, kernels.reduced_of, block_inverse, statics.linear_state,
            statics.finish, statics.spring_stack, statics.hub_forces, statics.state_numbers, harmonic_blocks,
            shift_modes, unshift_modes, statics.solve_designs, steps.linear_steps, next_sets, rest_compliance,
            kernels.unsupported, fourier_sets_solve, hessian_update, window_numbers,
            road_outputs]
before = [len(k.signatures) for k in compiled]
solve_demo()
case = read_case({pulse!r})
solve_dynamic(case.tire, case.excitation, **{{**case.dynamic_kwargs(), "t_end": 0.02, "progress": False}})
print(json.dumps([before, [len(k.signatures) for k in compiled]]))
"""


def test_the_install_time_warmup_compiles_what_the_demo_and_a_pulse_use():
    """After the jobs that ``pip install -e`` runs (hatch_build.py), the demo and the pulse example add no
    specialisation to any kernel: what the install compiled is what they load (a new signature would compile
    again on the user's first run)."""
    pulse = str(Path(__file__).parents[1] / "examples" / "cases" / "pulse_collapsible.toml")
    code = COMMANDS_AFTER_WARMUP.format(pulse=pulse)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900, check=True)
    before, after = json.loads(done.stdout.strip().splitlines()[-1])
    assert all(n == 1 for n in before), before
    assert after == before, done.stderr[-2000:]


def _hook(tmp_path, monkeypatch, calls):
    """The build hook of hatch_build.py with a recording app and subprocess (nothing compiles)."""
    monkeypatch.syspath_prepend(str(Path(__file__).parents[1]))
    import hatch_build

    messages = []
    app = SimpleNamespace(display_info=messages.append, display_warning=lambda m: messages.append("warning: " + m))

    def run(cmd, **kwargs):
        calls.append((cmd, kwargs))
        return subprocess.CompletedProcess(cmd, 0, "", "")

    monkeypatch.setattr(hatch_build.subprocess, "run", run)
    hook = hatch_build.CompileKernels(str(tmp_path), {}, None, None, str(tmp_path), "wheel", app)
    return hatch_build, hook, messages


def test_the_build_hook_compiles_for_an_editable_install_only(tmp_path, monkeypatch):
    calls = []
    hatch_build, hook, messages = _hook(tmp_path, monkeypatch, calls)
    monkeypatch.delenv("RINGTIRE_NO_PRECOMPILE", raising=False)
    hook.initialize("standard", {})
    assert calls == []  # a regular wheel's installed sources would not match the cache
    hook.initialize("editable", {})
    ((cmd, kwargs),) = calls
    assert cmd[1:] == ["-m", "ringtire.warmup", "all"]
    assert kwargs["env"]["PYTHONPATH"].split(os.pathsep)[0] == str(tmp_path / "src")
    assert kwargs["cwd"] == str(tmp_path)
    assert "kernels compiled" in messages[-1]
    monkeypatch.setenv("RINGTIRE_NO_PRECOMPILE", "1")
    hook.initialize("editable", {})
    assert len(calls) == 1


def test_the_editable_build_writes_the_sources_bytecode_whatever_python_writes_itself(tmp_path, monkeypatch):
    """As pip does for a regular install: each process then loads the bytecode instead of compiling the sources."""
    package = tmp_path / "src" / "ringtire"
    (package / "engine").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "engine" / "kernels.py").write_text("x = 1\n")
    hatch_build, hook, _ = _hook(tmp_path, monkeypatch, [])
    monkeypatch.setenv("RINGTIRE_NO_PRECOMPILE", "1")  # the bytecode does not wait for the kernels
    monkeypatch.setattr(sys, "dont_write_bytecode", True)
    hook.initialize("standard", {})
    assert not list(package.rglob("*.pyc"))
    hook.initialize("editable", {})
    tag = sys.implementation.cache_tag
    assert {p.name for p in package.rglob("*.pyc")} == {f"__init__.{tag}.pyc", f"kernels.{tag}.pyc"}


def test_the_build_hook_skips_where_the_installed_numba_differs(tmp_path, monkeypatch):
    """numba rejects a cache written by another version: the hook says why it does not compile."""
    calls = []
    hatch_build, hook, messages = _hook(tmp_path, monkeypatch, calls)
    monkeypatch.delenv("RINGTIRE_NO_PRECOMPILE", raising=False)
    assert hatch_build._mismatch() is None  # outside a build environment: the same installation
    monkeypatch.setattr(hatch_build, "_installed_elsewhere", lambda name: "0.0.1" if name == "numba" else None)
    assert "numba 0.0.1 is installed" in hatch_build._mismatch()
    hook.initialize("editable", {})
    assert calls == [] and messages[-1].startswith("warning: ringtire: kernels not compiled at install (numba 0.0.1")


def test_the_build_hook_skips_where_numba_is_missing(tmp_path, monkeypatch):
    """A build without isolation, before the dependencies are installed: no numba to compile with."""
    calls = []
    hatch_build, hook, messages = _hook(tmp_path, monkeypatch, calls)
    monkeypatch.delenv("RINGTIRE_NO_PRECOMPILE", raising=False)
    real = hatch_build.metadata.version

    def version(name):
        if name == "numba":
            raise hatch_build.metadata.PackageNotFoundError(name)
        return real(name)

    monkeypatch.setattr(hatch_build.metadata, "version", version)
    hook.initialize("editable", {})
    assert calls == [] and "numba is not installed where the build runs" in messages[-1]


def test_a_failed_compilation_does_not_fail_the_install(tmp_path, monkeypatch):
    calls = []
    hatch_build, hook, messages = _hook(tmp_path, monkeypatch, calls)
    monkeypatch.delenv("RINGTIRE_NO_PRECOMPILE", raising=False)
    monkeypatch.setattr(
        hatch_build.subprocess, "run", lambda cmd, **kw: subprocess.CompletedProcess(cmd, 1, "", "Traceback\nBoom: no")
    )
    hook.initialize("editable", {})
    assert messages[-1] == "warning: ringtire: kernels not compiled at install (Boom: no); the first run compiles them"
