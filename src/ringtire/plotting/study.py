"""Plots of design studies (:mod:`ringtire.study`): response maps, scatter matrices, sensitivity bars and
Pareto fronts. Each takes the study's :class:`xarray.Dataset` (or what a study function returned) and an
optional ``ax``, and returns the Axes (an array of Axes for multi-panel plots)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .common import axes_or_new, finish, require_matplotlib

__all__ = [
    "plot_response_map",
    "plot_response_line",
    "plot_scatter_matrix",
    "plot_sensitivity",
    "plot_pareto",
    "study_figure",
]


def _label(ds: Any, name: str) -> str:
    units = ds[name].attrs.get("units", "")
    return f"{name} [{units}]" if units and units != "1" else name


def plot_response_map(
    ds: Any, output: str, *, x: str | None = None, y: str | None = None, ax: Any = None, levels: int = 15, **sel: Any
) -> Any:
    """``output`` over two varied keys of a grid study (filled contours, with units); ``sel`` fixes the
    other dimensions (default: their first value; ``frequencies`` needs ``n=``)."""
    var = ds[output]
    dims = [d for d in var.dims if d not in sel]
    x = x or dims[0]
    y = y or dims[1]
    rest = {d: var[d].values[0] for d in var.dims if d not in (x, y) and d not in sel}
    field = var.sel(**sel, **rest).transpose(y, x)
    ax = axes_or_new(ax, figsize=(6.4, 4.8))
    contour = ax.contourf(ds[x].values, ds[y].values, field.values, levels=levels)
    ax.figure.colorbar(contour, ax=ax, label=_label(ds, output))
    for name, scale in ((x, ax.set_xscale), (y, ax.set_yscale)):
        v = np.asarray(ds[name].values, dtype=float)
        if v.size > 2 and np.all(v > 0) and np.allclose(np.diff(np.log(v)), np.log(v[1] / v[0])):
            scale("log")
    ax.set_xlabel(_label(ds, x))
    ax.set_ylabel(_label(ds, y))
    fixed = ", ".join(f"{k} = {v}" for k, v in {**sel, **rest}.items())
    return finish(ax, f"{output}" + (f" ({fixed})" if fixed else ""), legend=False)


def plot_scatter_matrix(ds: Any, outputs: Sequence[str] | None = None, *, axes: Any = None) -> Any:
    """Each output of a sampled study against each varied key (a row per output, a column per key)."""
    plt = require_matplotlib()
    keys = [c for c in ds.coords if ds[c].dims == ("design",) and c != "design"]
    outputs = list(outputs or [v for v in ds.data_vars if v != "status" and ds[v].dims == ("design",)])
    if axes is None:
        _, axes = plt.subplots(len(outputs), len(keys), figsize=(2.6 * len(keys), 2.2 * len(outputs)), squeeze=False)
    axes = np.asarray(axes).reshape(len(outputs), len(keys))
    for i, out in enumerate(outputs):
        for j, key in enumerate(keys):
            ax = axes[i, j]
            values = ds[key].values
            xs = values if values.dtype.kind in "fi" else np.unique(values, return_inverse=True)[1]
            ax.scatter(xs, ds[out].values, s=4, alpha=0.5)
            ax.set_xlabel(_label(ds, key) if i == len(outputs) - 1 else "")
            ax.set_ylabel(_label(ds, out) if j == 0 else "")
            ax.grid(True, alpha=0.25)
    return axes


def plot_sensitivity(indices: Any, *, axes: Any = None) -> Any:
    """Sensitivity bars per output (:func:`ringtire.study.sensitivity.analyze`): S1 and ST with their
    intervals (Sobol'), or μ* with its interval (Morris)."""
    plt = require_matplotlib()
    outputs = list(indices["output"].values)
    params = list(indices["parameter"].values)
    if axes is None:
        _, axes = plt.subplots(len(outputs), 1, figsize=(6.4, 1.0 + 1.6 * len(outputs)), squeeze=False)
    axes = np.asarray(axes).ravel()
    pos = np.arange(len(params))
    sobol = indices.attrs["method"] == "sobol"
    bars = [("S1", "S1_conf"), ("ST", "ST_conf")] if sobol else [("mu_star", "mu_star_conf")]
    width = 0.8 / len(bars)
    for ax, out in zip(axes, outputs, strict=True):
        row = indices.sel(output=out)
        for k, (name, conf) in enumerate(bars):
            ax.bar(pos + (k - (len(bars) - 1) / 2) * width, row[name].values, width, yerr=row[conf].values,
                   capsize=3, label=name)  # fmt: skip
        ax.set_xticks(pos, params if ax is axes[-1] else [""] * len(params))
        ax.set_ylabel(out, fontsize=8)
        finish(ax, None, legend=ax is axes[0])
    axes[0].set_title(f"{indices.attrs['method']} sensitivities ({indices.attrs['designs']} designs, 95 % intervals)")
    return axes


def plot_pareto(ds: Any, result: Any, *, ax: Any = None) -> Any:
    """The sampled designs in the plane of the two objectives of a target search, the Pareto front drawn."""
    a, b = result.objectives
    ax = axes_or_new(ax, figsize=(6.4, 4.8))

    def values(label: str) -> np.ndarray:
        name, _, n = label.partition("[n=")
        v = ds[name]
        return np.asarray(v.sel(n=int(n.rstrip("]"))) if n else v).ravel()

    ax.scatter(values(a), values(b), s=5, alpha=0.4, color="0.5", label="designs")
    f = result.front_values
    ax.plot(f[:, 0], f[:, 1], "o-", color="C3", ms=4, label="Pareto front (feasible)")
    ax.set_xlabel(a)
    ax.set_ylabel(b)
    return finish(ax, "target search: Pareto front")


def plot_response_line(ds: Any, output: str, *, x: str | None = None, ax: Any = None, **sel: Any) -> Any:
    """``output`` along one varied key of a grid study (the other dimensions at ``sel`` or their first value)."""
    var = ds[output]
    x = x or next(d for d in var.dims if d not in sel)
    rest = {d: var[d].values[0] for d in var.dims if d != x and d not in sel}
    ax = axes_or_new(ax, figsize=(6.4, 4.0))
    ax.plot(ds[x].values, var.sel(**sel, **rest).values, "o-", ms=3)
    ax.set_xlabel(_label(ds, x))
    ax.set_ylabel(_label(ds, output))
    fixed = ", ".join(f"{k} = {v}" for k, v in {**sel, **rest}.items())
    return finish(ax, f"{output}" + (f" ({fixed})" if fixed else ""), legend=False)


def study_figure(ds: Any) -> Any:
    """The default picture of a study: for a grid, its first scalar output over its first two numeric keys (a
    response map), or along its one numeric key; for a sampled study, the scatter matrix."""
    outputs = [v for v in ds.data_vars if v != "status" and "output" not in ds[v].dims]
    if "design" in ds.dims:
        return plot_scatter_matrix(ds, [o for o in outputs if "n" not in ds[o].dims] or None)
    name = next((o for o in outputs if "n" not in ds[o].dims), outputs[0])
    sel = {"n": int(ds["n"].values[min(2, ds.sizes["n"] - 1)])} if "n" in ds[name].dims else {}
    numeric = [d for d in ds[name].dims if d != "n" and ds[d].dtype.kind in "fiu" and ds.sizes[d] > 1]
    if len(numeric) >= 2:
        return plot_response_map(ds, name, x=numeric[0], y=numeric[1], **sel)
    return plot_response_line(ds, name, x=numeric[0] if numeric else None, **sel)
