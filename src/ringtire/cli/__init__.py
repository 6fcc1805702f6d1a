"""Command line of ringtire: parse, load, call the library, write. No numerics here.

::

    ringtire static CASE.toml [--json OUT.json] [--plot OUT.png] [--save BASE] [--harmonics N] [--method M]
    ringtire dynamic CASE.toml [--json OUT.json] [--plot OUT.png] [--save BASE] [--progress | --no-progress]
                               [--harmonics N] [--method M]
    ringtire modes CASE.toml [--json OUT.json] [--plot OUT.png] [--harmonics N]
    ringtire section CASE.toml [--json OUT.json]
    ringtire contact CASE.toml [--json OUT.json] [--plot OUT.png] [--save BASE] [--deflection M | --load N]
                               [--harmonics N] [--method lcp|feedback]
    ringtire stiffness CASE.toml --deflections D1,D2,... [--json OUT.json] [--plot OUT.png] [--harmonics N]
                                 [--method M]
    ringtire cleat CASE.toml [--start X0] [--stop X1] [--steps K] [--deflection M] [--json OUT.json]
                             [--plot OUT.png] [--harmonics N] [--method M]
    ringtire roll CASE.toml [--speed "60 km/h"] [--dt S] [--json OUT.json] [--plot OUT.png] [--save BASE]
                            [--quasi-static] [--progress | --no-progress] [--harmonics N]
    ringtire campbell CASE.toml [--speeds 0:300:5] [--json OUT.json] [--plot OUT.png] [--harmonics N] [--partial]
                                [--progress | --no-progress]
    ringtire study STUDY.toml --out RESULTS.nc [--zarr RESULTS.zarr] [--workers N] [--scheduler ADDR]
                              [--batch-size K] [--resume] [--force] [--sensitivity sobol|morris]
                              [--plot OUT.png] [--plot-sensitivity OUT.png] [--plot-pareto OUT.png]
    ringtire fit FIT.toml [--json OUT.json] [--plot OUT.png] [--write-case FITTED.toml]
    ringtire demo [--out DIR] [--write-case FILE]
    ringtire --version

Exit codes: 0 success; 2 parameter or usage errors (:class:`~ringtire.ParameterError`, bad arguments,
unreadable files); 1 failed computations (:class:`~ringtire.ConvergenceError`,
:class:`~ringtire.EquilibriumError`) and a missing optional dependency (matplotlib). An error prints one
line, ``error: ...``, on stderr; ``--debug`` re-raises it with its traceback instead. A
:class:`~ringtire.ModelValidityWarning` (valid input outside the model's assumptions, or an accuracy
matter such as a coarse time step) prints one line ``warning: ...`` on stderr and the run goes on.

A usage error (an unknown command or option, a bad value, a missing argument) is one line too,
``error: ... (usage: ringtire COMMAND ...; see ringtire COMMAND --help)``, and exits 2.

A subcommand is one function decorated with :func:`command`, which declares its arguments, in the module
of its group (:mod:`~ringtire.cli.ring`: static, dynamic, modes, section; :mod:`~ringtire.cli.road`: contact,
stiffness, cleat; :mod:`~ringtire.cli.rolling`: roll, campbell; :mod:`~ringtire.cli.study`; :mod:`~ringtire.cli.fit`;
:mod:`~ringtire.cli.demo`). It parses,
calls the library and hands the result to :func:`~ringtire.cli.core.emit`, which prints the summary and
writes the ``--json``, ``--save`` and ``--plot`` outputs. Adding a subcommand means adding one such function.
"""

from __future__ import annotations

from typing import Any

from .core import arg, command
from .main import build_parser, main

__all__ = ["main", "build_parser", "command", "COMMANDS", "arg", "CLEAT_START", "CLEAT_STOP", "CLEAT_STEPS"]


def __getattr__(name: str) -> Any:
    """``COMMANDS`` with every command registered, and the cleat defaults, imported on first use (PEP 562):
    ``ringtire explore`` imports none of the other commands' groups."""
    if name == "COMMANDS":
        from . import core
        from .main import register_commands

        register_commands()
        return core.COMMANDS
    if name in ("CLEAT_START", "CLEAT_STEPS", "CLEAT_STOP"):
        from . import road

        return getattr(road, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
