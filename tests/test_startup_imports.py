"""What a command imports before it computes: the start-up every command (and the explorer's first page) pays.

Each check runs in a fresh interpreter, so that nothing imported by the test session hides an import.
``scipy`` (0.35 s with its array-API layer), ``numba`` (the kernels' compiler) and, before the explorer's server
listens, numpy itself are loaded where they are used, not when a module is imported.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "scipy", "numba", "bokeh", "matplotlib")


def _loaded_after(code: str) -> dict[str, bool]:
    """Which of HEAVY are in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    script = f"import json, sys\n{code}\nprint(json.dumps({{m: m in sys.modules for m in {HEAVY!r}}}))"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    ("code", "absent"),
    [
        # the package and its public names: no numerical library beyond numpy until a solver runs
        (
            "import ringtire\nringtire.Tire, ringtire.solve_static, ringtire.Foundation",
            ("scipy", "numba", "matplotlib"),
        ),
        # every command's parser (``ringtire --help``, the usage errors)
        ("from ringtire.cli.main import build_parser\nbuild_parser()", ("scipy", "numba", "bokeh", "matplotlib")),
        # ``ringtire explore`` up to its server's listening: its command and the cache of first views
        ("import ringtire.cli.explore, ringtire.explore.startup", HEAVY),
    ],
    ids=["package", "parser", "explore-before-listening"],
)
def test_start_up_leaves_the_heavy_libraries_unimported(code, absent):
    loaded = _loaded_after(code)
    assert not any(loaded[m] for m in absent), {m: loaded[m] for m in absent}


def test_a_solve_imports_what_it_needs():
    """The other side: a static solve does load the compiled kernels (the check above can fail)."""
    loaded = _loaded_after(
        "import ringtire as rt\n"
        "ring = rt.Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7.7e8)\n"
        "rt.solve_static(rt.Tire(ring=ring, foundation=rt.Foundation(k_r=1e5, kind='collapsible')),"
        " rt.GaussianLoad(radial=-1000.0, sigma=0.02))"
    )
    assert loaded["numba"] and loaded["numpy"]
