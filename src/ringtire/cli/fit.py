"""``ringtire fit``: fit a base case's parameters to measured data (a fit file), with uncertainty."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..exceptions import ParameterError
from ..io.results import write_json
from ..version import __version__
from .core import EXIT_FAILED, EXIT_OK, arg, command, out, output_file, plot_file, section

__all__: list[str] = []


@command(
    "fit",
    "fit case parameters to measured data (stiffness curve, frequencies, contact lengths), with uncertainty",
    arg("case", type=Path, metavar="FIT.toml", help="fit file (TOML): base, [fit] parameters, [fit.bounds], [[data]]"),
    arg("--json", type=output_file, metavar="OUT.json", help="write the fitted values, intervals, correlations, residuals"),
    arg("--plot", type=plot_file, metavar="OUT.png", help="write each data set against the fitted model, with residuals"),
    arg("--write-case", type=output_file, metavar="FITTED.toml", help="write the base case with the fitted values"),
)  # fmt: skip
def cmd_fit(args: argparse.Namespace) -> int:
    """Fit; print the estimates; write what the flags ask for (also when the fit did not converge: exit 1)."""
    from ..fit.spec import read_fit
    from ..fit.writing import fitted_case_text

    target = args.write_case
    if target is not None and not target.parent.is_dir():
        raise ParameterError(f"--write-case {target}: the folder {target.parent} does not exist (create it first)")
    if target is not None and target.is_dir():
        raise ParameterError(f"--write-case {target}: a folder, not a file")
    spec = read_fit(args.case)
    result = spec.run()
    section(f"ringtire {__version__} fit: {spec.source} (base {spec.base})", result.lines())
    written = []
    if args.json is not None:
        written.append(write_json({"fit": spec.source, "base": spec.base, **result.to_dict()}, args.json))
    if args.plot is not None:
        from .. import plotting

        written.append(plotting.save_figure(plotting.fit_figure(result), args.plot))
    if target is not None:
        header = (f"{spec.base} with the values fitted by ringtire {__version__} fit {spec.source}"
                  + ("" if result.converged else " (NOT converged)"))  # fmt: skip
        target.write_text(fitted_case_text(spec.base_data, result.values, header=header), encoding="utf-8")
        written.append(target)
    for path in written:
        out(f"wrote {path}")
    if not result.converged:
        print(
            f"error: the fit did not converge: cost {result.cost:.4g}, gradient norm {result.gradient_norm:.3g}",
            file=sys.stderr,
        )
        return EXIT_FAILED
    return EXIT_OK
