"""The background compilation of the rolling kernels compiles exactly what a real roll then uses."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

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
