"""Rolling: Campbell diagrams, quantities against speed, the axle force of a roll, Wang (2015) Figs. 21-29."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .common import (
    FloatArray,
    axes_or_new,
    axle_force_panels,
    finish,
    obstacle_axis,
    require_matplotlib,
    row_axes,
    stacked_axes,
    zero_line,
)

_KMH = 3.6
#: Frequency range of :func:`campbell_figure` [Hz]: the flexural modes the road excites (n <= ~6).
CAMPBELL_FIGURE_MAX_HZ = 600.0


def _speed_axis(values: FloatArray, radius: float | None) -> tuple[FloatArray, str]:
    """Ring speeds Ω [rad/s] as road speed [km/h] with ``radius`` (|Ω| r), else |Ω| [rad/s]."""
    if radius is None:
        return np.abs(values), "ring speed |Ω| [rad/s]"
    return np.abs(values) * radius * _KMH, f"road speed V [km/h] (V = |Ω| × {radius:.4g} m)"


def _mark_critical(ax: Any, critical: Any, radius: float | None, label: str, style: str = "--") -> None:
    """A vertical line at the critical speed; beyond the x axis, an arrow at its right edge instead (so that
    the legend lists only what is drawn within the axes)."""
    if critical is None:
        return
    x = abs(critical.omega) * (radius * _KMH if radius is not None else 1.0)
    lo, hi = ax.get_xlim()
    if lo <= x <= hi:
        ax.axvline(x, color="k", ls=style, lw=1.0, label=f"{label} {x:.0f} (n = {critical.n})")
    else:
        bottom, top = ax.get_ylim()
        ax.plot([hi if x > hi else lo], [bottom + 0.97 * (top - bottom)], ">" if x > hi else "<", color="k",
                ms=7, clip_on=False, label=f"{label} {x:.0f} (n = {critical.n}) beyond the axis")  # fmt: skip


def _in_view(y: FloatArray, top: float) -> bool:
    """Whether any finite value of ``y`` lies on the frequency axis [0, top]."""
    y = y[np.isfinite(y)]
    return bool(np.any((y >= 0) & (y <= top)))


#: The legend of a Campbell diagram: beside the axes, on the right, so that it covers no curve.
OUTSIDE = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0}


def plot_campbell(
    campbell: Any,
    *,
    ax: Any = None,
    radius: float | None = None,
    critical: Any = None,
    critical_label: str = "critical",
    n_list: Sequence[int] | None = None,
    max_frequency: float | None = None,
) -> Any:
    """Campbell diagram (thesis Fig. 27): the lowest forward (solid) and backward (dashed) wave of each n
    against speed, one colour per n, the critical speed marked.

    Parameters
    ----------
    campbell
        A :class:`~ringtire.solvers.modal.Campbell`.
    radius
        Rolling radius [m]: the x axis is then the road speed |Ω| r in km/h (else |Ω| in rad/s).
    critical
        A :class:`~ringtire.solvers.modal.CriticalSpeed` (or a sequence of (CriticalSpeed, label)) to mark.
    n_list
        Wave numbers to draw (default 1..N).
    max_frequency
        Upper limit of the frequency axis [Hz] (default: the largest frequency drawn).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(8, 5))
    x, xlabel = _speed_axis(np.asarray(campbell.speeds, dtype=float), radius)
    fw, bw = campbell.flexural_pairs()  # backward NaN where the pair has none (above its critical speed)
    ns = list(n_list) if n_list is not None else [int(n) for n in campbell.n if n >= 1]
    require_matplotlib()
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    shown = np.concatenate([fw[:, ns].ravel(), bw[:, ns].ravel()])
    top = max_frequency if max_frequency is not None else float(np.nanmax(shown[np.isfinite(shown)])) * 1.05
    for k, n in enumerate(ns):
        color = cmap(k / max(len(ns) - 1, 1))
        label = f"n = {n}" if _in_view(fw[:, n], top) or _in_view(bw[:, n], top) else "_off the axes"
        ax.plot(x, fw[:, n], "-", color=color, lw=1.4, label=label)
        ax.plot(x, bw[:, n], "--", color=color, lw=1.2)
    ax.plot([], [], "k-", label="forward wave")
    ax.plot([], [], "k--", label="backward wave")
    _frequency_against_speed(ax, x, xlabel, top)
    items = critical if isinstance(critical, (list, tuple)) else [(critical, critical_label)]
    for i, (crit, text) in enumerate(items):
        _mark_critical(ax, crit, radius, text, style=("--", ":", "-.")[i % 3])
    return finish(ax, "Campbell diagram: uniform foundation (thesis Fig. 27)", fontsize=7, **OUTSIDE)


def _frequency_against_speed(ax: Any, x: FloatArray, xlabel: str, top: float) -> None:
    """Axes of damped frequency [Hz], 0 to ``top``, against the speeds ``x`` (labelled ``xlabel``)."""
    ax.set_xlim(x.min(), x.max() if x.max() > x.min() else x.min() + 1)
    ax.set_ylim(0, top)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("damped frequency [Hz] (space-fixed)")


def plot_partial_campbell(
    partial: Any,
    *,
    ax: Any = None,
    radius: float | None = None,
    critical: Any = None,
    max_frequency: float | None = None,
) -> Any:
    """Damped frequencies on the partial foundation against speed (thesis Figs. 27-28): one dot per mode,
    coloured by its dominant wave number; the critical speed marked.

    ``partial`` is a :class:`~ringtire.solvers.partial.PartialCampbell`; ``radius`` [m] as in :func:`plot_campbell`.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(8, 5))
    x, xlabel = _speed_axis(np.asarray(partial.speeds, dtype=float), radius)
    f = np.asarray(partial.frequency_hz)
    xs = np.repeat(x[:, None], f.shape[1], axis=1)
    dots = ax.scatter(xs.ravel(), f.ravel(), c=np.asarray(partial.dominant_n).ravel(), s=6, cmap="viridis")
    require_matplotlib().colorbar(dots, ax=ax, label="dominant wave number n")
    _frequency_against_speed(ax, x, xlabel, max_frequency if max_frequency is not None else float(np.nanmax(f)) * 1.05)
    _mark_critical(ax, critical, radius, "critical (partial)")
    title = "Partial foundation: collapsed arc of the steady rolling contact (thesis Figs. 27-28)"
    return finish(ax, title, legend=critical is not None, **OUTSIDE)


def plot_speed_sweep(
    speeds: Any,
    values: Any,
    *,
    ax: Any = None,
    ylabel: str = "",
    label: str | None = None,
    marker: str = "o",
) -> Any:
    """A quantity against road speed (thesis Figs. 21, 23, 26): ``speeds`` [m/s], drawn in km/h.

    ``values`` is a sequence (one line, ``label``) or a mapping {label: sequence} (one line each).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(7, 4.5))
    v = np.asarray(speeds, dtype=float) * _KMH
    series = values if isinstance(values, dict) else {label: values}
    for name, ys in series.items():
        y = np.asarray(ys, dtype=float)
        if y.shape != v.shape:
            raise ValueError(f"values {name!r}: {y.size} values for {v.size} speeds")
        ax.plot(v, y, marker=marker, lw=1.5, label=name)
    ax.set_xlabel("road speed V [km/h]")
    ax.set_ylabel(ylabel)
    return finish(ax, None, legend=any(name is not None for name in series))


def plot_roll(
    result: Any,
    plan: Any,
    *,
    road: Any = None,
    quasi: Any = None,
    axes: Any = None,
    against: str = "position",
    label: str | None = None,
) -> Any:
    """Axle force of a roll (thesis Fig. 22): F_z (top) and F_x (bottom) against the obstacle's position
    [mm] (or time [ms]), the quasi-static pass dashed.

    Parameters
    ----------
    result
        The :class:`~ringtire.DynamicResult` of :func:`ringtire.rolling.roll`.
    plan
        Its :class:`~ringtire.rolling.RollPlan` (speed, start: the positions).
    road
        The road (its obstacle's road x shifts the positions).
    quasi
        (times, shifts, forces) of :func:`ringtire.rolling.quasi_static_reference`, drawn dashed.
    against
        ``"position"`` (hub-frame x of the obstacle, mm; rolling forward it moves from + to −) or ``"time"``.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        The two Axes (F_z, F_x).
    """
    if against not in ("position", "time"):
        raise ValueError(f"against = {against!r}: must be 'position' or 'time'")
    x0 = float(getattr(road, "position", 0.0) or 0.0) if road is not None else 0.0

    def abscissa(t: Any, shift: Any) -> FloatArray:
        return (np.asarray(shift) + x0) * 1e3 if against == "position" else np.asarray(t) * 1e3

    axes = stacked_axes(axes, 2, figsize=(8, 6.5))
    x = abscissa(result.t, plan.road_shift(result.t))
    axle_force_panels(axes, x, result.hub_force, lw=1.5, label=label or f"{plan.speed * _KMH:.4g} km/h")
    if quasi is not None:
        tq, sq, fq = quasi
        axle_force_panels(axes, abscissa(tq, sq), np.asarray(fq), ls="--", color="k", lw=1.2, label="quasi-static")
    zero_line(axes[1])
    if against == "position":
        obstacle_axis(axes)
    else:
        axes[1].set_xlabel("time t [ms]")
    title = f"Rolling at {plan.speed * _KMH:.4g} km/h, δ = {plan.deflection * 1e3:g} mm, dt = {plan.dt:.3g} s (thesis Fig. 22)"
    finish(axes[0], title)
    finish(axes[1], None)
    return axes[:2]


def campbell_figure(sweep: Any) -> Any:
    """One figure of :func:`ringtire.rolling.campbell_sweep`: the uniform Campbell diagram with both critical
    speeds and, with the partial foundation, its diagram and the excitable wave numbers (Figs. 27-29).

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = require_matplotlib()
    panels = 1 if sweep.partial is None else 3
    fig, axes = plt.subplots(1, panels, figsize=(8 if panels == 1 else 18, 5.5), squeeze=False)
    axes = axes[0]
    marks = [(sweep.critical, f"critical ({sweep.hoop_tension})")]
    if sweep.hoop_tension != "none":
        marks.append((sweep.critical_no_centrifugal, "critical (none)"))
    top = CAMPBELL_FIGURE_MAX_HZ
    plot_campbell(sweep.campbell, ax=axes[0], radius=sweep.radius, critical=marks, max_frequency=top)
    axes[0].set_title(f"Uniform foundation, hoop tension {sweep.hoop_tension!r} (Fig. 27)")
    if sweep.partial is not None:
        plot_partial_campbell(
            sweep.partial, ax=axes[1], radius=sweep.radius, critical=sweep.partial_critical, max_frequency=top
        )
        axes[1].set_title(f"Partial foundation, N = {sweep.partial_harmonics} (Figs. 27-28)")
        v = sweep.speeds * _KMH
        for i, e in enumerate(sweep.excitable):
            axes[2].plot([v[i]] * e.size, e, "ko", ms=3)
        axes[2].set_xlabel("road speed V [km/h]")
        axes[2].set_ylabel("wave number n")
        axes[2].grid(True, alpha=0.25)
        axes[2].set_title("Excitable: below V/L_c (Fig. 29, our definition)")
    fig.tight_layout()
    return fig


def plot_resistance(sweep: Any, *, axes: Any = None) -> Any:
    """Rolling resistance of :func:`ringtire.resistance.resistance_sweep`: the force [N] against road speed, one
    line per load (left), and the coefficient against load, one line per speed (right).

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        The two Axes.
    """
    plt = require_matplotlib()
    axes = row_axes(axes, 2, figsize=(12, 4.8))
    force, coef = sweep.grid("force"), sweep.grid("coefficient")
    v, loads = sweep.speeds * _KMH, sweep.loads
    for j, load in enumerate(loads):
        axes[0].plot(v, force[:, j], marker="o", lw=1.5, label=f"F_z = {load:.4g} N")
    axes[0].set_xlabel("road speed V [km/h]")
    axes[0].set_ylabel("rolling-resistance force D/V [N]")
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, v.size))  # ordered by speed (more speeds than a cycle)
    for i, speed in enumerate(v):
        axes[1].plot(loads, coef[i], marker="o", lw=1.5, color=colours[i], label=f"{speed:.4g} km/h")
    axes[1].set_xlabel("vertical load F_z [N]")
    axes[1].set_ylabel("rolling-resistance coefficient D/(V F_z) [-]")
    finish(axes[0], "Rolling resistance against speed (steady rolling, flat road)")
    finish(axes[1], "Coefficient against load")
    return axes[:2]
