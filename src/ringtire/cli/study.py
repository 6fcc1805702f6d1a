"""``ringtire study``: a design study from a study file (TOML), locally or on a Dask cluster."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..exceptions import ParameterError
from ..version import __version__
from .core import PROGRESS, Range, arg, command, output_file, out, section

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
    arg("--batch-size", type=int, default=None, metavar="K", check=Range(low=1), help="designs per task (default 200)"),
    arg("--resume", action="store_true", help="keep the finished batches of an interrupted run of this study"),
    arg("--force", action="store_true", help="overwrite existing results (and start an unfinished run over)"),
    PROGRESS,
)
def cmd_study(args: argparse.Namespace) -> int:
    """Run the study; print its summary; say what was written."""
    from ..study import BATCH_SIZE, read_study, run, summary_lines

    _check_folder("--out", args.out)
    _check_folder("--zarr", args.zarr)
    study = read_study(args.study)
    ds = run(
        study,
        out=args.out,
        zarr=args.zarr,
        workers=args.workers,
        scheduler=args.scheduler,
        batch_size=args.batch_size or BATCH_SIZE,
        resume=args.resume,
        force=args.force,
        progress=args.progress,
    )
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else "this machine"
    section(f"ringtire {__version__} study: {study.source} on {where}", summary_lines(ds))
    for path in (args.out, args.zarr):
        if path is not None:
            out(f"wrote {path}")
    return 0
