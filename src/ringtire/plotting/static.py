"""Static results and loads: the deformed ring, the displacements, the load density, Wang (2015) Figs. 2-6."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..loads import PointLoad
from ..solvers.results import StaticResult
from .common import (
    COLLAPSED_COLOR,
    FloatArray,
    amplification,
    arc_degrees,
    arc_spans,
    axes_or_new,
    draw_arcs,
    draw_undeformed,
    finish,
    finish_below,
    gridded_figure,
    mark_road_side,
    on_ring,
    ring_view,
    zero_line,
)

#: Automatic amplification: the largest displacement is drawn as this fraction of the radius.
DEFAULT_SCALE_FRACTION = 0.10


def auto_scale(result: StaticResult, *, fraction: float = DEFAULT_SCALE_FRACTION, n_points: int = 721) -> float:
    """Amplification that draws the largest centroid displacement as ``fraction`` × R (1 if it is zero)."""
    theta = np.linspace(-np.pi, np.pi, n_points)
    return amplification(result.tire.ring.radius, result.displacement(theta), fraction)


def plot_deformed(
    result: StaticResult,
    *,
    ax: Any = None,
    scale: float | None = None,
    show_collapsed: bool = True,
    show_undeformed: bool = True,
    label: str | None = None,
    color: str | None = None,
    n_points: int = 721,
) -> Any:
    """Deformed centroid line (amplified) against the undeformed ring, x–z plane (thesis Figs. 3, 4, 6).

    Parameters
    ----------
    result
        A static result.
    ax
        Axes to draw into; a new figure when None.
    scale
        Amplification of the displacements; default :func:`auto_scale` (largest displacement drawn as
        10 % of R). The thesis uses ×10.
    show_collapsed
        Mark the collapsed (unsupported) arcs: a thick line on the deformed ring and a shaded sector.
    show_undeformed
        Draw the undeformed centroid circle and the θ = 0 (road side) mark; pass False when overlaying a
        second result on the same Axes.
    label
        Legend label of the deformed line (the amplification is appended).
    color
        Line colour; default the next colour of the Axes' cycle.
    n_points
        Points along the ring.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(6, 6))
    R = result.tire.ring.radius
    if scale is None:
        scale = auto_scale(result)
    theta = np.linspace(-np.pi, np.pi, n_points)
    if show_undeformed:
        draw_undeformed(ax, R, theta, label="undeformed", lw=1)
        mark_road_side(ax, R)
    xz = on_ring(R, result.displacement(theta), theta, scale)
    text = f"{label} (×{scale:.3g})" if label else f"deformed (×{scale:.3g})"
    ax.plot(xz[:, 0], xz[:, 1], color=color, lw=1.8, label=text)
    if show_collapsed and result.collapsed_arcs:
        _mark_collapsed(ax, result, scale, label)
    ring_view(ax, R)
    title = f"Deformed centroid line, displacements ×{scale:.3g}"
    return finish_below(ax, title, ncol=2)


def _mark_collapsed(ax: Any, result: StaticResult, scale: float, label: str | None) -> None:
    from matplotlib.patches import Wedge

    ring = result.tire.ring
    arcs = result.collapsed_arcs
    text = f"collapsed{f' ({label})' if label else ''}: {arc_degrees(arcs)}"
    draw_arcs(ax, arcs, ring.radius, result.displacement, scale, label=text, color=COLLAPSED_COLOR, lw=4, alpha=0.6)
    for a, b in arcs:
        # Matplotlib measures angles from +x counter-clockwise; e_r(θ) points at θ − 90°.
        ax.add_patch(
            Wedge(
                (0.0, 0.0),
                ring.inner_radius,
                np.degrees(a) - 90.0,
                np.degrees(b) - 90.0,
                width=0.45 * ring.inner_radius,
                color=COLLAPSED_COLOR,
                alpha=0.12,
                lw=0,
            )
        )


def _as_loads(loads: Any) -> tuple[Any, ...]:
    if isinstance(loads, StaticResult):
        return loads.loads
    if isinstance(loads, Sequence) and not isinstance(loads, (str, bytes)):
        return tuple(loads)
    return (loads,)


def plot_load_density(
    loads: Any,
    *,
    ax: Any = None,
    theta: Any = None,
    components: Sequence[str] = ("radial", "tangential"),
    label: str | None = None,
    zoom: bool = False,
) -> Any:
    """Radial and tangential force density F_r, F_θ [N/rad] of the loads vs θ [deg] (thesis Figs. 2, 5).

    Parameters
    ----------
    loads
        A load, a sequence of loads (summed), or a :class:`~ringtire.StaticResult` (its loads).
    ax
        Axes to draw into; a new figure when None.
    theta
        Angles [rad]; default 3601 points on [−π, π] (0.1°).
    components
        Which of ``"radial"``, ``"tangential"`` to draw.
    label
        Prefix of the legend labels.
    zoom
        Limit the θ axis to the loaded region (where the density exceeds 0.1 % of its peak), padded.

    Notes
    -----
    A :class:`~ringtire.PointLoad` has no finite density; it is marked by a vertical line at its angle,
    labelled with its force [N].

    Returns
    -------
    matplotlib.axes.Axes
    """
    unknown = [c for c in components if c not in ("radial", "tangential")]
    if unknown:
        raise ValueError(f"components: unknown {unknown!r}; use 'radial' and/or 'tangential'")
    ax = axes_or_new(ax, figsize=(7, 4))
    loads = _as_loads(loads)
    th = np.linspace(-np.pi, np.pi, 3601) if theta is None else np.asarray(theta, dtype=float)
    density = np.zeros((th.size, 2))
    points = [load for load in loads if isinstance(load, PointLoad)]
    for load in loads:
        if not isinstance(load, PointLoad):
            density += load.sample(th)
    prefix = f"{label}: " if label else ""
    styles = {"radial": ("F_r", "-", 0), "tangential": ("F_θ", "--", 1)}
    for name in components:
        symbol, ls, col = styles[name]
        ax.plot(np.degrees(th), density[:, col], ls=ls, lw=1.6, color=f"C{col}", label=f"{prefix}{name} {symbol}")
    for load in points:
        ax.axvline(np.degrees(load.theta), color="0.3", ls=":", lw=1.2)
        ax.annotate(
            f"point load\nF_r = {load.radial:g} N\nF_θ = {load.tangential:g} N",
            xy=(np.degrees(load.theta), 0.0),
            xytext=(6, 6),
            textcoords="offset points",
            fontsize=8,
        )
    zero_line(ax)
    ax.set_xlabel("θ [deg] (0 = bottom, road side)")
    ax.set_ylabel("force density [N/rad]")
    ax.set_xlim(*_load_window(th, density, points) if zoom else (np.degrees(th.min()), np.degrees(th.max())))
    return finish(ax, "Applied load density (negative radial = towards the centre)")


def _load_window(theta: FloatArray, density: FloatArray, points: Sequence[PointLoad]) -> tuple[float, float]:
    """θ limits [deg] around the loaded region: where |F| > 0.1 % of its peak, padded by half its width."""
    magnitude = np.abs(density).max(axis=1)
    loaded = list(theta[magnitude > 1e-3 * magnitude.max()]) if magnitude.max() > 0 else []
    loaded += [p.theta for p in points]
    if not loaded:
        return float(np.degrees(theta.min())), float(np.degrees(theta.max()))
    lo, hi = np.degrees(min(loaded)), np.degrees(max(loaded))
    pad = max(0.5 * (hi - lo), 5.0)
    return float(max(lo - pad, np.degrees(theta.min()))), float(min(hi + pad, np.degrees(theta.max())))


def plot_displacements(
    result: StaticResult,
    *,
    ax: Any = None,
    where: str | float = "centroid",
    show_beta: bool = True,
    show_collapsed: bool = True,
    n_points: int = 721,
) -> Any:
    """u_r and u_θ [mm] (left axis) and β [mrad] (right axis) vs θ [deg].

    Parameters
    ----------
    result
        A static result.
    ax
        Axes to draw into; a new figure when None. β goes on a twin Axes.
    where
        ``"centroid"``, ``"inner"``, ``"outer"`` or a radius [m] (see :meth:`StaticResult.displacement`).
    show_beta
        Draw β on a twin y-axis.
    show_collapsed
        Shade the collapsed arcs.
    n_points
        Points on [−π, π].

    Returns
    -------
    matplotlib.axes.Axes
        The primary (displacement) Axes.
    """
    ax = axes_or_new(ax, figsize=(8, 4))
    theta = np.linspace(-np.pi, np.pi, n_points)
    u = result.displacement(theta, where=where)
    deg = np.degrees(theta)
    lines = ax.plot(deg, u[:, 0] * 1e3, color="C0", lw=1.6, label="u_r")
    lines += ax.plot(deg, u[:, 1] * 1e3, color="C1", lw=1.6, ls="--", label="u_θ")
    ax.set_ylabel(f"displacement ({where}) [mm]")
    if show_beta:
        twin = ax.twinx()
        lines += twin.plot(deg, u[:, 2] * 1e3, color="C2", lw=1.2, ls="-.", label="β")
        twin.set_ylabel("β [mrad]")
    if show_collapsed:
        for i, (a, b) in enumerate(arc_spans(result.collapsed_arcs)):
            span = ax.axvspan(
                np.degrees(a),
                np.degrees(b),
                color=COLLAPSED_COLOR,
                alpha=0.12,
                lw=0,
                label="collapsed" if i == 0 else None,
            )
            if i == 0:
                lines.append(span)
    zero_line(ax)
    ax.set_xlabel("θ [deg] (0 = bottom, road side)")
    ax.set_xlim(-180, 180)
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper right")
    return finish(ax, "Displacements and section rotation", legend=False)


def static_figure(result: StaticResult, *, scale: float | None = None) -> Any:
    """One figure of a static result: deformed ring (left), displacements and load density (right).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, grid = gridded_figure((12, 6), 2, 2, width_ratios=(1, 1.25))
    plot_deformed(result, ax=fig.add_subplot(grid[:, 0]), scale=scale)
    plot_displacements(result, ax=fig.add_subplot(grid[0, 1]))
    plot_load_density(result, ax=fig.add_subplot(grid[1, 1]))
    fig.tight_layout()
    return fig
