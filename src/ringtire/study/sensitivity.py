"""Global sensitivities of a study's outputs to its varied keys (SALib): Sobol' indices or Morris screening.

``ringtire study STUDY.toml --sensitivity sobol`` replaces the study's designs by Saltelli's sample of its
axes (each axis is the unit interval mapped as in a sampled study: linearly, or in its logarithm for
``scale = "log"``, a list by equal shares), runs them through the same batches, and estimates per scalar
output the first-order index S1 and the total index ST of each key with their 95 % bootstrap confidence
intervals. ``[sample] points`` is the base sample N: Sobol' takes N (D + 2) designs for D keys and N should be
a power of 2 (at least 512 for intervals near ±0.05 on smooth outputs; the intervals say what was reached);
Morris takes N trajectories, N (D + 1) designs (10-50 trajectories screen well), and gives μ* (the mean
absolute elementary effect, in the output's unit per unit interval) with its interval and σ.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from .outputs import OUTPUTS
from .spec import Study

__all__ = [
    "SENSITIVITY_METHODS",
    "sensitivity_study",
    "unit_points",
    "analyze",
    "indices_of",
    "sensitivity_table",
    "CONF_LEVEL",
]

#: Methods of ``--sensitivity``.
SENSITIVITY_METHODS = ("sobol", "morris")
#: Confidence level of the intervals.
CONF_LEVEL = 0.95
#: Levels of the Morris grid.
MORRIS_LEVELS = 4
#: Bootstrap resamples of the intervals.
RESAMPLES = 200


def _problem(study: Study) -> dict[str, Any]:
    return {"num_vars": len(study.axes), "names": [a.key for a in study.axes], "bounds": [[0.0, 1.0]] * len(study.axes)}


def sensitivity_study(study: Study, method: str) -> Study:
    """The study whose designs are the ``method`` sample of ``study``'s axes (``[sample] points`` = N)."""
    if method not in SENSITIVITY_METHODS:
        raise ParameterError(f"--sensitivity {method!r}: must be one of {', '.join(SENSITIVITY_METHODS)}")
    n = study.points
    if study.method == "grid" or n < 2:
        raise ParameterError(
            f'{study.source}: --sensitivity {method} samples the ranges: give [sample] method = "sobol" (or lhs, '
            "random) and points = N, the base sample (a power of 2 for Sobol', e.g. 512)"
        )
    if method == "sobol" and n & (n - 1):
        raise ParameterError(f"{study.source}: [sample] points = {n}: Sobol' indices need a power of 2 (e.g. 512)")
    d = len(study.axes)
    size = n * (d + 2) if method == "sobol" else n * (d + 1)
    return dataclasses.replace(study, method=f"sensitivity-{method}", points=size)


def unit_points(study: Study) -> np.ndarray:
    """The points of the unit cube of a :func:`sensitivity_study`, shape (designs, axes)."""
    from SALib.sample import morris, sobol

    method = study.method.removeprefix("sensitivity-")
    d = len(study.axes)
    if method == "sobol":
        return sobol.sample(_problem(study), study.points // (d + 2), calc_second_order=False, seed=study.seed)
    return morris.sample(_problem(study), study.points // (d + 1), num_levels=MORRIS_LEVELS, seed=study.seed)


def _scalar_outputs(ds: Any) -> list[tuple[str, Any]]:
    """(label, values over the designs) of every scalar output, and of ``frequencies`` per n."""
    found = []
    for name, var in ds.data_vars.items():
        if name not in OUTPUTS or var.dims[:1] != ("design",):
            continue
        if "n" in var.dims:
            found.extend((f"{name}[n={n}]", var.sel(n=n).values) for n in var["n"].values)
        elif var.dims == ("design",):
            found.append((name, var.values))
    return found


def analyze(study: Study, ds: Any) -> Any:
    """The indices of every scalar output as an :class:`xarray.Dataset` over (``output``, ``parameter``).

    Sobol': ``S1``, ``S1_conf``, ``ST``, ``ST_conf`` (the half-widths of the 95 % intervals); Morris:
    ``mu_star``, ``mu_star_conf``, ``sigma``. An output with a failed design (NaN) or no variance is left
    NaN, named in the ``note`` attribute.
    """
    import xarray as xr
    from SALib.analyze import morris, sobol

    method = study.method.removeprefix("sensitivity-")
    problem = _problem(study)
    keys = ("S1", "S1_conf", "ST", "ST_conf") if method == "sobol" else ("mu_star", "mu_star_conf", "sigma")
    rows, skipped, labels = {k: [] for k in keys}, [], []
    x = unit_points(study) if method == "morris" else None
    for label, y in _scalar_outputs(ds):
        y = np.asarray(y, dtype=float)
        labels.append(label)
        if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
            skipped.append(label)
            for k in keys:
                rows[k].append(np.full(len(study.axes), np.nan))
            continue
        if method == "sobol":
            got = sobol.analyze(
                problem, y, calc_second_order=False, num_resamples=RESAMPLES, conf_level=CONF_LEVEL, seed=study.seed
            )
        else:
            got = morris.analyze(
                problem, x, y, num_resamples=RESAMPLES, conf_level=CONF_LEVEL, num_levels=MORRIS_LEVELS, seed=study.seed
            )
        for k in keys:
            rows[k].append(np.asarray(got[k], dtype=float))
    dims = ("output", "parameter")
    data = {
        k: (dims, np.array(v).reshape(len(labels), len(study.axes)), {"long_name": _LONG[k]}) for k, v in rows.items()
    }
    coords = {"output": labels, "parameter": [a.key for a in study.axes]}
    note = f"not analysed (a failed design or no variance): {', '.join(skipped)}" if skipped else ""
    return xr.Dataset(data, coords=coords, attrs={"method": method, "conf_level": CONF_LEVEL, "designs": study.size,
                                                   "base_sample": _base(study), "note": note})  # fmt: skip


_LONG = {
    "S1": "first-order Sobol' index",
    "S1_conf": "half-width of the 95 % interval of S1",
    "ST": "total Sobol' index",
    "ST_conf": "half-width of the 95 % interval of ST",
    "mu_star": "Morris mean absolute elementary effect (output unit per unit interval of the key)",
    "mu_star_conf": "half-width of the 95 % interval of mu_star",
    "sigma": "Morris standard deviation of the elementary effects",
}


def _base(study: Study) -> int:
    d = len(study.axes)
    return study.points // (d + 2) if study.method == "sensitivity-sobol" else study.points // (d + 1)


def indices_of(ds: Any) -> Any:
    """The indices held in a study's Dataset (run with ``sensitivity=``), as :func:`analyze` returned them."""
    names = [v for v in ds.data_vars if ds[v].dims == ("output", "parameter")]
    attrs = {k.removeprefix("sensitivity_"): v for k, v in ds.attrs.items() if k.startswith("sensitivity_")}
    return ds[names].assign_attrs(attrs)


def sensitivity_table(indices: Any) -> list[str]:
    """The indices as text lines: one per (output, key)."""
    sobol = indices.attrs["method"] == "sobol"
    lines = [
        f"{indices.attrs['method']} sensitivities from {indices.attrs['designs']} designs (base sample "
        f"{indices.attrs['base_sample']}), ± the {CONF_LEVEL:.0%} interval"
    ]
    for out in indices["output"].values:
        for par in indices["parameter"].values:
            r = indices.sel(output=out, parameter=par)
            if sobol:
                text = (
                    f"S1 = {float(r.S1):.3f} ± {float(r.S1_conf):.3f}, ST = {float(r.ST):.3f} ± {float(r.ST_conf):.3f}"
                )
            else:
                text = f"mu* = {float(r.mu_star):.4g} ± {float(r.mu_star_conf):.2g}, sigma = {float(r.sigma):.4g}"
            lines.append(f"{out} / {par}: {text}")
    if indices.attrs["note"]:
        lines.append(indices.attrs["note"])
    return lines
