"""Plots of a fit (:class:`~ringtire.fit.FitResult`): each data set against the fitted model, with residuals."""

from __future__ import annotations

from typing import Any

import numpy as np

from .common import require_matplotlib, zero_line

__all__ = ["fit_figure", "plot_fit_data"]

#: Axis labels of the data kinds' inputs and measured values.
_LABELS = {"deflection": "deflection δ [mm]", "load": "load F_z [kN]", "n": "wave number n", "time": "time [ms]"}
_SCALE = {"deflection": 1e3, "load": 1e-3, "n": 1.0, "time": 1e3}
_Y = {"stiffness": ("force F_z [kN]", 1e-3), "frequencies": ("frequency [Hz]", 1.0),
      "contact_length": ("contact length [mm]", 1e3), "cleat": ("axle force [kN]", 1e-3)}  # fmt: skip
_CHANNEL_COLORS = ("tab:blue", "tab:green", "tab:purple")


def plot_fit_data(result: Any, index: int, *, axes: Any = None) -> Any:
    """Data set ``index`` of ``result``: measured points and the fitted model over its input (top), and the
    residual model − measured in % of the data's range (bottom). ``axes``: two Axes, or None for new ones."""
    plt = require_matplotlib()
    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, figsize=(5.5, 5), gridspec_kw={"height_ratios": [3, 1]})
    d, model, misfit = result.data[index], result.predictions[index], result.misfits[index]
    name = d.x_name
    x = d.x[name] * _SCALE[name]
    label, factor = _Y[d.kind]
    top, bottom = axes
    channels = list(dict.fromkeys(d.kinds)) if d.kind == "cleat" else [None]
    for j, channel in enumerate(channels):
        mask = np.array([k == channel for k in d.kinds]) if channel else np.ones(d.size, bool)
        xs, order = x[mask], np.argsort(x[mask], kind="stable")
        tag = f" {channel}" if channel else ""
        top.plot(xs, d.y[mask] * factor, "o", ms=3 if channel else 6, color=_CHANNEL_COLORS[j], label="measured" + tag)
        top.plot(xs[order], model[mask][order] * factor, "-" if d.kind != "frequencies" else "s", color="tab:orange",
                 mfc="none", label="fitted model" if j == 0 else None)  # fmt: skip
    top.set_ylabel(label)
    top.set_title(f"{d.label} ({d.kind}): RMS {misfit.percent_of_range:.2g} % of range", fontsize=9)
    top.legend(fontsize=8)
    bottom.plot(x, 100 * (model - d.y) / d.span, "o", color="tab:red", ms=3 if d.kind == "cleat" else 4)
    zero_line(bottom)
    bottom.set_ylabel("residual [%]")
    bottom.set_xlabel(_LABELS[name])
    if name == "n":  # wave numbers are integers: no ticks between them
        for ax in axes:
            ax.xaxis.set_major_locator(require_matplotlib().MaxNLocator(integer=True))
    return axes


def fit_figure(result: Any) -> Any:
    """Every data set of a fit side by side (:func:`plot_fit_data`), the fitted values in the title."""
    plt = require_matplotlib()
    k = len(result.data)
    fig, axes = plt.subplots(2, k, figsize=(4.8 * k, 5.2), squeeze=False, gridspec_kw={"height_ratios": [3, 1]})
    for i in range(k):
        plot_fit_data(result, i, axes=axes[:, i])
    text = ", ".join(f"{e.parameter.symbol} = {e.value:.4g} {e.parameter.unit}" + ("" if e.determined else " (?)")
                     for e in result.estimates)  # fmt: skip
    fig.suptitle(("fit: " if result.converged else "fit (NOT converged): ") + text, fontsize=9)
    fig.tight_layout()
    return fig
