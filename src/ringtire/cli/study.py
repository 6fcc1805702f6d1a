"""``ringtire study``: a design study from a study file (TOML), locally or on a Dask cluster."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..exceptions import ParameterError
from ..study.sensitivity import SENSITIVITY_METHODS
from ..version import __version__
from .core import PROGRESS, Range, arg, command, out, output_file, plot_file, section

__all__: list[str] = []


def _check_folder(option: str, path: Path | None) -> None:
    if path is not None and not path.parent.is_dir():
        raise ParameterError(f"{option} {path}: the folder {path.parent} does not exist (create it first)")


@command(
    "study",
    "a design study: vary case keys over a grid or a sample, keep outputs per design (NetCDF / Zarr)",
    arg("study", type=Path, help="study file (TOML): base, [sample], [vary], [outputs], [targets]"),
    arg("--out", type=output_file, required=True, metavar="RESULTS.nc", help="write the results as NetCDF-4"),
    arg("--zarr", type=output_file, metavar="RESULTS.zarr", help="also write them as a Zarr store"),
    arg("--workers", type=int, metavar="N", check=Range(low=1), help="local worker processes (default: all cores)"),
    arg("--scheduler", metavar="ADDR", help="run the batches on the Dask scheduler at ADDR (tcp://host:8786)"),
    arg(
        "--batch-size",
        type=int,
        default=None,
        metavar="K",
        check=Range(low=1),
        help="designs per task (default <= 200)",
    ),
    arg("--resume", action="store_true", help="keep the finished batches of an interrupted run of this study"),
    arg("--force", action="store_true", help="overwrite existing results (and start an unfinished run over)"),
    arg("--sensitivity", choices=SENSITIVITY_METHODS, help="sample for and estimate Sobol' indices or Morris effects"),
    arg("--plot", type=plot_file, metavar="OUT.png", help="write a response map (grid) or a scatter matrix (sampled)"),
    arg("--plot-sensitivity", type=plot_file, metavar="OUT.png", help="write the sensitivity bars (--sensitivity)"),
    arg("--plot-pareto", type=plot_file, metavar="OUT.png", help="write the Pareto front of two [targets] objectives"),
    PROGRESS,
)
def cmd_study(args: argparse.Namespace) -> int:
    """Run the study; print its summary; say what was written."""
    from ..study import read_study, run, summary_lines

    for option in ("out", "zarr", "plot", "plot_sensitivity", "plot_pareto"):
        _check_folder(f"--{option.replace('_', '-')}", getattr(args, option))
    if args.plot_sensitivity and not args.sensitivity:
        raise ParameterError("--plot-sensitivity: give --sensitivity sobol|morris too")
    study = read_study(args.study)
    if args.plot_pareto and sum(t.is_objective for t in study.targets) != 2:
        raise ParameterError(f'--plot-pareto: {study.source} [targets] must have two objectives ("min" or "max")')
    ds = run(
        study,
        out=args.out,
        zarr=args.zarr,
        workers=args.workers,
        scheduler=args.scheduler,
        batch_size=args.batch_size,
        resume=args.resume,
        force=args.force,
        progress=args.progress,
        sensitivity=args.sensitivity,
    )
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else "this machine"
    section(f"ringtire {__version__} study: {study.source} on {where}", summary_lines(ds))
    written = [p for p in (args.out, args.zarr) if p is not None]
    if args.sensitivity:
        from ..study.sensitivity import indices_of, sensitivity_table

        section("sensitivities:", sensitivity_table(indices_of(ds)))
    result = None
    if study.targets and not args.sensitivity:
        from ..study.search import search

        result = search(study, ds)
        section("target search (" + "; ".join(t.describe() for t in study.targets) + "):", result.lines())
    if args.plot or args.plot_sensitivity or args.plot_pareto:
        from .. import plotting

        if args.plot:
            written.append(plotting.save_figure(plotting.study_figure(ds), args.plot))
        if args.plot_sensitivity:
            from ..study.sensitivity import indices_of

            written.append(plotting.save_figure(plotting.plot_sensitivity(indices_of(ds)), args.plot_sensitivity))
        if args.plot_pareto and result is not None:
            written.append(plotting.save_figure(plotting.plot_pareto(ds, result), args.plot_pareto))
    for path in written:
        out(f"wrote {path}")
    return 0
