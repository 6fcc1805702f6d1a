"""Design studies: many designs of one base case, swept or sampled, solved in batches, locally or on Dask.

::

    import ringtire.study as rs
    ds = rs.run("study.toml", out="results.nc")        # an xarray.Dataset, also written as NetCDF

The study file (:mod:`~ringtire.study.spec`), the outputs and their definitions
(:mod:`~ringtire.study.outputs`), the designs (:mod:`~ringtire.study.sampling`), one batch
(:mod:`~ringtire.study.evaluate`), the execution (:mod:`~ringtire.study.runner`), the batch files of a
resumable run (:mod:`~ringtire.study.store`), the Dataset (:mod:`~ringtire.study.dataset`). Needs the
``study`` extra (xarray, h5netcdf); Dask clusters the ``cluster`` extra.
"""

from __future__ import annotations

from .outputs import OUTPUTS, Output
from .runner import BATCH_SIZE, default_batch_size, run, summary_lines
from .sampling import design_values
from .spec import Axis, Study, parse_study, read_study

__all__ = [
    "run",
    "read_study",
    "parse_study",
    "Study",
    "Axis",
    "OUTPUTS",
    "Output",
    "BATCH_SIZE",
    "default_batch_size",
    "design_values",
    "summary_lines",
]
