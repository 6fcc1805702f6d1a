"""The results of a study as an :class:`xarray.Dataset`, written as NetCDF or Zarr.

A grid study has one dimension per varied key (named by the dotted key, its values the coordinate); a
sampled one has the dimension ``design`` with each varied key a coordinate along it. ``frequencies`` adds
the dimension ``n`` (wave number). Every variable carries ``units``, ``long_name`` and ``definition``;
``status`` holds ``"ok"``, ``"warning: ..."`` or ``"error: ..."`` per design (failed designs are NaN). The
attributes hold the study file and the base case as text, so that a results file describes itself.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..version import __version__
from .evaluate import Batch, output_shape
from .outputs import OUTPUTS
from .spec import Study

__all__ = ["build_dataset", "prepare_dataset", "write_netcdf", "write_zarr", "count_status", "NETCDF_ENGINES"]

#: NetCDF-4 writers, in order of preference (NetCDF-3 cannot hold the status texts).
NETCDF_ENGINES = ("netcdf4", "h5netcdf")


def count_status(status: Sequence[str]) -> dict[str, int]:
    """``{"ok": ..., "warning": ..., "error": ...}``: designs by status."""
    kinds = [s.split(":", 1)[0] for s in status]
    return {k: kinds.count(k) for k in ("ok", "warning", "error")}


def prepare_dataset() -> None:
    """Import xarray now (a third of a second, the first time): a run calls it while its workers compute, so that
    :func:`build_dataset` does not add the import to the end of the run (nor is xarray missing an error here
    rather than there)."""
    try:
        import xarray  # noqa: F401
    except ImportError:
        pass


def build_dataset(study: Study, designs: dict[str, np.ndarray], batches: Sequence[Batch]) -> Any:
    """Assemble the batches (in any order, together covering every design once) into the Dataset."""
    import xarray as xr

    size = study.size
    values = {k: np.full((size, *output_shape(study, k)), np.nan) for k in study.outputs}
    status = np.empty(size, dtype=object)
    for b in batches:
        for k in study.outputs:
            values[k][b.index] = b.values[k]
        status[b.index] = list(b.status)
    if study.sampled:
        dims: tuple[str, ...] = ("design",)
        coords: dict[str, Any] = {"design": ("design", np.arange(size), {"long_name": "design number"})}
        for a in study.axes:
            coords[a.key] = ("design", _coordinate(designs[a.key]), _axis_attrs(a))
    else:
        dims = tuple(a.key for a in study.axes)
        coords = {a.key: (a.key, _coordinate(a.grid_values()), _axis_attrs(a)) for a in study.axes}
    shape = study.shape
    data: dict[str, Any] = {}
    for k in study.outputs:
        o = OUTPUTS[k]
        extra = ("n",) if o.modal else ()
        attrs = {"units": o.unit, "long_name": o.long_name, "definition": o.definition}
        data[k] = ((*dims, *extra), values[k].reshape(*shape, *output_shape(study, k)), attrs)
    if any(OUTPUTS[k].modal for k in study.outputs):
        coords["n"] = ("n", np.arange(study.modes + 1), {"units": "1", "long_name": "wave number n"})
    data["status"] = (dims, status.reshape(shape).astype(str), {"long_name": "design status", "units": "1",
                      "definition": '"ok", "warning: ..." (values stand) or "error: ..." (values NaN)'})  # fmt: skip
    counts = count_status(list(status))
    attrs = {
        "title": f"ringtire design study {Path(study.source).name}",
        "ringtire_version": __version__,
        "study_file": study.source,
        "study": study.text,
        "base": study.base,
        "base_case": study.base_text,
        "method": study.method,
        "seed": study.seed,
        "designs": size,
        "failed": counts["error"],
        "warned": counts["warning"],
        "fingerprint": study.fingerprint(),
    }
    if study.load is not None:
        attrs["load_N"] = study.load
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _coordinate(values: np.ndarray) -> np.ndarray:
    return values.astype(str) if values.dtype == object else values.astype(float)


def _axis_attrs(axis: Any) -> dict[str, str]:
    long_name = f"varied case key {axis.key}"
    return {"units": axis.unit or "1", "long_name": long_name} if axis.numeric else {"long_name": long_name}


def _engine() -> str:
    import importlib.util

    found = [e for e, m in zip(NETCDF_ENGINES, ("netCDF4", "h5netcdf"), strict=True) if importlib.util.find_spec(m)]
    if not found:
        raise ImportError('writing NetCDF needs netCDF4 or h5netcdf: pip install "ringtire[study]"')
    return found[0]


def write_netcdf(ds: Any, path: str | Path) -> Path:
    """Write ``ds`` as NetCDF-4 at ``path`` (through a temporary file: an interrupted write leaves none)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    ds.to_netcdf(tmp, engine=_engine())
    os.replace(tmp, path)
    return path


def write_zarr(ds: Any, path: str | Path) -> Path:
    """Write ``ds`` as a Zarr store at ``path`` (replacing one that is there), in Zarr format 2: format 3 has no
    stable specification of the text arrays (``status``, the choices of a list axis) yet."""
    import zarr

    path = Path(path)
    version = {"zarr_format": 2} if int(zarr.__version__.split(".")[0]) >= 3 else {}
    ds.to_zarr(path, mode="w", consolidated=False, **version)
    return path
