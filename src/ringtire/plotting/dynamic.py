"""Dynamic results: hub force, displacements, collapse and energy over time, snapshots, Wang (2015) Figs. 8-9."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..solvers.results import DynamicResult
from .common import (
    COLLAPSED_COLOR,
    XZ,
    amplification,
    axes_or_new,
    draw_arcs,
    draw_undeformed,
    finish,
    finish_below,
    gridded_figure,
    mark_road_side,
    on_ring,
    require_matplotlib,
    ring_view,
    stacked_axes,
    zero_line,
)

#: Automatic amplification of snapshots (Fig. 9): largest displacement drawn as this fraction of R.
SNAPSHOT_SCALE_FRACTION = 0.2

_DOF = {"u_r": (0, "u_r", "mm", 1e3), "u_theta": (1, "u_θ", "mm", 1e3), "beta": (2, "β", "mrad", 1e3)}


def plot_hub_force(
    result: DynamicResult,
    *,
    ax: Any = None,
    component: str = "z",
    parts: bool = True,
    label: str | None = None,
    color: str | None = None,
) -> Any:
    """Force of the foundation on the hub vs time [ms], with its stiffness and damping parts (Sec. 3.4.3).

    Parameters
    ----------
    result
        A dynamic result.
    ax
        Axes to draw into; a new figure when None.
    component
        ``"z"`` (vertical, up positive) or ``"x"`` (forward).
    parts
        Also draw the spring (dashed) and damper (dotted) parts of the total (solid).
    label
        Prefix of the legend labels (e.g. the foundation kind when overlaying runs).
    color
        Colour of the lines; default the next colour of the Axes' cycle.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if component not in XZ:
        raise ValueError(f"component = {component!r}: use 'x' or 'z'")
    ax = axes_or_new(ax, figsize=(8, 4))
    k = XZ[component]
    t = result.t * 1e3
    prefix = f"{label}: " if label else ""
    (line,) = ax.plot(t, result.hub_force[:, k], color=color, lw=1.8, label=f"{prefix}F_{component} total")
    if parts:
        c = line.get_color()
        ax.plot(t, result.hub_force_stiffness[:, k], color=c, lw=1.1, ls="--", label=f"{prefix}stiffness part")
        ax.plot(t, result.hub_force_damping[:, k], color=c, lw=1.1, ls=":", label=f"{prefix}damping part")
    zero_line(ax)
    _time_axis(ax, result)
    ax.set_ylabel(f"hub force F_{component} [N]")
    return finish(ax, f"Force of the foundation on the hub, F_{component}" + (" (up positive)" if k else ""))


def plot_displacement_history(
    result: DynamicResult,
    *,
    ax: Any = None,
    theta: float = 0.0,
    component: str = "u_r",
    label: str | None = None,
    color: str | None = None,
) -> Any:
    """A centroid displacement at an output angle vs time [ms] (default u_r at θ = 0, the road side).

    ``theta`` [rad] picks the nearest of the result's output angles; ``component`` is ``"u_r"``,
    ``"u_theta"`` [mm] or ``"beta"`` [mrad].

    Returns
    -------
    matplotlib.axes.Axes
    """
    if component not in _DOF:
        raise ValueError(f"component = {component!r}: use one of {', '.join(_DOF)}")
    ax = axes_or_new(ax, figsize=(8, 4))
    j, symbol, unit, factor = _DOF[component]
    i = int(np.argmin(np.abs(np.angle(np.exp(1j * (result.output_angles - theta))))))
    deg = np.degrees(result.output_angles[i])
    text = f"{symbol}(θ = {deg:.0f}°)"
    ax.plot(result.t * 1e3, result.displacements[:, i, j] * factor, color=color, lw=1.6,
            label=f"{label}: {text}" if label else text)  # fmt: skip
    zero_line(ax)
    _time_axis(ax, result)
    ax.set_ylabel(f"{symbol} at the centroid [{unit}]")
    return finish(ax, f"Centroid displacement {text}" + (" (road side, outward positive)" if deg == 0 else ""))


def _time_axis(ax: Any, result: DynamicResult) -> None:
    """The x axis of a time history: t [ms] over the run."""
    ax.set_xlabel("t [ms]")
    ax.set_xlim(result.t[0] * 1e3, result.t[-1] * 1e3)


def plot_collapsed_history(result: DynamicResult, *, ax: Any = None) -> Any:
    """Where the foundation is collapsed, θ [deg] against t [ms] (a linear foundation draws nothing).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(8, 3))
    if result.collapsed is not None:
        from matplotlib.colors import ListedColormap

        order = np.argsort(result.theta)
        dt2, dth2 = result.dt * 1e3 / 2, np.degrees(np.pi / result.theta.size)
        extent = (result.t[0] * 1e3 - dt2, result.t[-1] * 1e3 + dt2, -180.0 - dth2, 180.0 - dth2)
        cmap = ListedColormap(["white", COLLAPSED_COLOR])
        ax.imshow(result.collapsed[:, order].T.astype(float), origin="lower", aspect="auto", extent=extent,
                  cmap=cmap, vmin=0.0, vmax=1.0, interpolation="nearest", alpha=0.6)  # fmt: skip
        ax.plot([], [], color=COLLAPSED_COLOR, lw=6, alpha=0.6, label="collapsed")
    else:
        ax.text(0.5, 0.5, f"{result.tire.foundation.kind} foundation: never collapses", ha="center",
                va="center", transform=ax.transAxes, color="0.4")  # fmt: skip
    _time_axis(ax, result)
    ax.set_ylim(-180, 180)
    ax.set_yticks([-180, -90, 0, 90, 180])
    ax.set_ylabel("θ [deg]")
    title = "Collapsed foundation over time (θ = 0 at the road side)"
    return finish(ax, title, legend=result.collapsed is not None, loc="upper right")


def plot_energy(result: DynamicResult, *, ax: Any = None) -> Any:
    """Energy bookkeeping of a linear-foundation run vs time [ms]: kinetic, strain, dissipated, work [J].

    The balance kinetic + strain − (their initial values) + dissipated = work holds to round-off for the
    average-acceleration scheme; it is drawn as a dotted black line over the work.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if result.energy is None:
        raise ValueError("plot_energy: the result has no energy bookkeeping (a unilateral foundation)")
    ax = axes_or_new(ax, figsize=(8, 3.5))
    e, t = result.energy, result.t * 1e3
    stored = e["kinetic"] + e["strain"]
    for name, ls in (("kinetic", "-"), ("strain", "--"), ("dissipated", "-."), ("work", "-")):
        ax.plot(t, e[name], ls=ls, lw=1.4 if name != "work" else 2.4, alpha=1.0 if name != "work" else 0.4,
                label=name + (" (of the loads)" if name == "work" else ""))  # fmt: skip
    ax.plot(t, stored - stored[0] + e["dissipated"], ":", color="k", lw=1.2, label="kinetic + strain + dissipated")
    _time_axis(ax, result)
    ax.set_ylabel("energy [J]")
    return finish(ax, "Energy bookkeeping (linear foundation)", ncol=3)


def plot_time_history(
    result: DynamicResult,
    *,
    axes: Any = None,
    components: Sequence[str] = ("z",),
    parts: bool = True,
    label: str | None = None,
    color: str | None = None,
) -> Any:
    """Thesis Fig. 8: hub force per component (with stiffness and damping parts) and u_r at θ = 0 vs time.

    Parameters
    ----------
    result
        A dynamic result.
    axes
        ``len(components) + 1`` Axes to draw into (pass the return value again to overlay a second run);
        a new figure when None.
    components
        Hub-force components, ``"z"`` and/or ``"x"``, one panel each.
    parts, label, color
        As for :func:`plot_hub_force`.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        The hub-force panels, then the displacement panel.
    """
    axes = stacked_axes(axes, len(components) + 1, figsize=(8, 3.2 * (len(components) + 1)))
    if axes.size != len(components) + 1:
        raise ValueError(
            f"axes: need {len(components) + 1} Axes (hub force {', '.join(components)}; u_r), got {axes.size}"
        )
    for ax, component in zip(axes, components, strict=False):
        plot_hub_force(result, ax=ax, component=component, parts=parts, label=label, color=color)
        ax.set_xlabel("")
    plot_displacement_history(result, ax=axes[-1], label=label, color=color)
    return axes


def plot_snapshots(
    result: DynamicResult,
    *,
    ax: Any = None,
    indices: Sequence[int] | None = None,
    scale: float | None = None,
    show_collapsed: bool = True,
    cmap: str = "viridis",
    n_points: int = 721,
) -> Any:
    """Thesis Fig. 9: the deformed centroid line at the snapshot times, x–z plane, amplified.

    Parameters
    ----------
    result
        A dynamic result run with ``snapshots=``.
    ax
        Axes to draw into; a new figure when None.
    indices
        Which snapshots to draw (default all).
    scale
        Amplification; default the largest snapshot displacement drawn as 20 % of R.
    show_collapsed
        Mark the collapsed arcs of each snapshot with a thick translucent line.
    cmap
        Colour map over time.
    n_points
        Points along the ring.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if result.snapshot_times.size == 0:
        raise ValueError("plot_snapshots: the result has no snapshots (run solve_dynamic with snapshots=[...])")
    plt = require_matplotlib()
    ax = axes_or_new(ax, figsize=(6.5, 6.5))
    R = result.tire.ring.radius
    theta = np.linspace(-np.pi, np.pi, n_points)
    all_snapshots = range(result.snapshot_times.size)
    if scale is None:
        scale = amplification(R, np.stack([result.snapshot(i, theta) for i in all_snapshots]), SNAPSHOT_SCALE_FRACTION)
    idx = list(all_snapshots) if indices is None else list(indices)
    colors = plt.get_cmap(cmap)(np.linspace(0.0, 0.9, max(len(idx), 1)))
    draw_undeformed(ax, R, theta, label="undeformed", lw=1)
    for c, i in zip(colors, idx, strict=True):
        ts = result.snapshot_times[i]
        xz = on_ring(R, result.snapshot(i, theta), theta, scale)
        ax.plot(xz[:, 0], xz[:, 1], color=c, lw=1.5, label=f"t = {ts * 1e3:.3g} ms")
        if show_collapsed:
            arcs = result.collapsed_arcs(int(round(ts / result.dt)))
            draw_arcs(ax, arcs, R, lambda th, i=i: result.snapshot(i, th), scale, color=c, lw=5, alpha=0.35)
    if show_collapsed and result.collapsed is not None:
        ax.plot([], [], color="0.3", lw=5, alpha=0.35, label="collapsed arc (thick)")
    mark_road_side(ax, R)
    ring_view(ax, R)
    title = f"Deformed centroid line at several instants, displacements ×{scale:.3g}"
    return finish_below(ax, title, ncol=3)


def dynamic_figure(result: DynamicResult) -> Any:
    """One figure of a dynamic result: hub force, u_r(θ = 0), collapse over time (or the energy bookkeeping
    of a linear run) on the left, the snapshots (if any) on the right.

    Returns
    -------
    matplotlib.figure.Figure
    """
    snaps = result.snapshot_times.size > 0
    fig, grid = gridded_figure((14 if snaps else 9, 9), 3, 2 if snaps else 1, width_ratios=(1.3, 1) if snaps else None)
    left = [fig.add_subplot(grid[0, 0])]
    left += [fig.add_subplot(grid[i, 0], sharex=left[0]) for i in (1, 2)]
    plot_time_history(result, axes=np.array(left[:2]))
    if result.energy is not None:
        plot_energy(result, ax=left[2])
    else:
        plot_collapsed_history(result, ax=left[2])
    if snaps:
        plot_snapshots(result, ax=fig.add_subplot(grid[:, 1]))
    fig.tight_layout()
    return fig
