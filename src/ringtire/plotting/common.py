"""What the plotting modules share: matplotlib on demand, new Axes (one, a column or a row of them), the ring in the x–z plane, saving.

The ring is drawn in the x–z plane of the model's frame: x forward (right), z up, θ = 0 at the bottom (the
road side) and θ counter-clockwise, so that a point of the centroid line is at (R + u_r) e_r + u_θ e_θ
with e_r = (sin θ, −cos θ), e_θ = (cos θ, sin θ).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Colour of the collapsed (unsupported) foundation.
COLLAPSED_COLOR = "tab:red"
#: Column of the force components x (forward) and z (up) in (..., 2) force arrays.
XZ = {"x": 0, "z": 1}
#: Half-width of the ring plots' square view, in ring radii.
RING_VIEW = 1.3


def require_matplotlib() -> Any:
    """Import and return ``matplotlib.pyplot``, choosing Agg when there is no display.

    Raises
    ------
    ImportError
        With the install hint, if matplotlib is missing.
    """
    try:
        import matplotlib
    except ImportError as err:
        raise ImportError(
            "ringtire.plotting needs matplotlib, which is not installed: pip install 'ringtire[plot]'"
        ) from err
    if "matplotlib.pyplot" not in sys.modules and _headless():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _headless() -> bool:
    if os.environ.get("MPLBACKEND"):
        return False
    if sys.platform.startswith(("win", "darwin")):
        return False
    return not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def axes_or_new(ax: Any, **subplot_kw: Any) -> Any:
    """``ax``, or the Axes of a new figure made with ``subplot_kw`` (e.g. ``figsize``) when it is None."""
    if ax is not None:
        return ax
    _, ax = require_matplotlib().subplots(**subplot_kw)
    return ax


def stacked_axes(axes: Any, rows: int, figsize: tuple[float, float]) -> NDArray[np.object_]:
    """``axes`` as a flat array, or ``rows`` new Axes above each other sharing x when it is None."""
    if axes is None:
        _, axes = require_matplotlib().subplots(rows, 1, figsize=figsize, sharex=True)
    return np.atleast_1d(np.asarray(axes)).ravel()


def row_axes(axes: Any, columns: int, figsize: tuple[float, float]) -> NDArray[np.object_]:
    """``axes`` as a flat array, or ``columns`` new Axes side by side when it is None."""
    if axes is None:
        _, axes = require_matplotlib().subplots(1, columns, figsize=figsize, squeeze=False)
    return np.atleast_1d(np.asarray(axes)).ravel()


def gridded_figure(figsize: tuple[float, float], rows: int, columns: int, **grid_kw: Any) -> tuple[Any, Any]:
    """A new Figure of ``figsize`` and a ``rows`` × ``columns`` GridSpec on it (``grid_kw`` go to
    ``add_gridspec``): the start of every ``*_figure`` that composes several plots."""
    fig = require_matplotlib().figure(figsize=figsize)
    return fig, fig.add_gridspec(rows, columns, **grid_kw)


def finish(ax: Any, title: str | None, *, legend: bool = True, **legend_kw: Any) -> Any:
    """Grid, ``title`` unless None or the Axes has one, and with ``legend`` a legend of the keyword
    arguments ``legend_kw`` (font size 8 by default); returns ``ax``."""
    ax.grid(True, alpha=0.25)
    if title is not None and not ax.get_title():
        ax.set_title(title)
    if legend:
        ax.legend(**{"fontsize": 8, **legend_kw})
    return ax


def finish_below(ax: Any, title: str, *, ncol: int, drop: float = 0.1) -> Any:
    """:func:`finish` with the legend in ``ncol`` columns, unframed, centred ``drop`` (in Axes heights) below
    the Axes: the ring pictures, whose square view leaves no room for it inside."""
    return finish(ax, title, loc="upper center", bbox_to_anchor=(0.5, -drop), ncol=ncol, frameon=False)


def axle_force_panels(axes: Any, x: FloatArray, forces: FloatArray, **style: Any) -> None:
    """F_z = ``forces[:, 1]`` on ``axes[0]`` and F_x = ``forces[:, 0]`` on ``axes[1]`` against ``x``, in
    one colour (``style`` goes to ``plot``), with the axle-force labels."""
    (line,) = axes[0].plot(x, forces[:, 1], **style)
    axes[1].plot(x, forces[:, 0], **{**style, "color": line.get_color()})
    axes[0].set_ylabel("axle force F_z [N] (up)")
    axes[1].set_ylabel("axle force F_x [N] (forward)")


#: The x label of the axle force against the obstacle's position (cleat passes and rolls alike).
OBSTACLE_LABEL = "obstacle position x [mm] (axle at 0, + ahead; rolling forward it moves from + to −, left to right)"


def obstacle_axis(axes: Any) -> None:
    """Label the x axis of stacked axle-force panels as the obstacle's position and run it from + (ahead of
    the axle, left) to − (behind, right), so that a pass reads left to right in time whatever was drawn."""
    axes[-1].set_xlabel(OBSTACLE_LABEL)
    for ax in axes:
        if not ax.xaxis_inverted():
            ax.invert_xaxis()


def zero_line(ax: Any) -> None:
    """A thin grey line at y = 0."""
    ax.axhline(0.0, color="0.5", lw=0.8)


def on_ring(radius: float, u: FloatArray, theta: FloatArray, scale: float) -> FloatArray:
    """(x, z) of the points R e_r + scale (u_r e_r + u_θ e_θ), shape (len(theta), 2)."""
    r = radius + scale * u[:, 0]
    t = scale * u[:, 1]
    s, c = np.sin(theta), np.cos(theta)
    return np.stack([r * s + t * c, -r * c + t * s], axis=1)


def amplification(radius: float, u: FloatArray, fraction: float) -> float:
    """The scale that draws the largest |(u_r, u_θ)| of ``u`` (..., 2 or 3) as ``fraction`` × ``radius``
    (1 if ``u`` is zero)."""
    peak = float(np.max(np.hypot(u[..., 0], u[..., 1])))
    return fraction * radius / peak if peak > 0 else 1.0


def arc_spans(arcs: Sequence[Sequence[float]]) -> list[tuple[float, float]]:
    """Collapsed arcs split at θ = ±π into spans within [−π, π] [rad]."""
    spans = []
    for a, b in arcs:
        if b > np.pi:
            spans += [(a, np.pi), (-np.pi, b - 2 * np.pi)]
        else:
            spans.append((a, b))
    return spans


def arc_degrees(arcs: Sequence[Sequence[float]]) -> str:
    """``"-62.1°..+62.1°, ..."``: the arcs [start, end] [rad] in degrees, for a legend."""
    return ", ".join(f"{np.degrees(a):+.1f}°..{np.degrees(b):+.1f}°" for a, b in arcs)


def draw_arcs(
    ax: Any,
    arcs: Sequence[Sequence[float]],
    radius: float,
    displacement: Callable[[FloatArray], FloatArray],
    scale: float,
    *,
    points_per_pi: int = 200,
    label: str | None = None,
    **style: Any,
) -> None:
    """The deformed ring along each arc [start, end] [rad] as a thick line (the collapsed foundation).

    ``displacement(theta)`` gives the (u_r, u_θ, ...) drawn at ``radius``, amplified by ``scale``; the
    first arc carries ``label``; ``style`` goes to ``ax.plot``.
    """
    for i, (a, b) in enumerate(arcs):
        theta = np.linspace(a, b, max(8, int(points_per_pi * (b - a) / np.pi)))
        xz = on_ring(radius, displacement(theta), theta, scale)
        ax.plot(xz[:, 0], xz[:, 1], solid_capstyle="butt", label=label if i == 0 else None, **style)


def draw_undeformed(
    ax: Any, radius: float, theta: FloatArray, *, label: str | None, lw: float, hub: bool = True
) -> None:
    """The undeformed circle of ``radius`` (dashed grey) at ``theta`` and, with ``hub``, the hub (+)."""
    circle = on_ring(radius, np.zeros((theta.size, 2)), theta, 0.0)
    ax.plot(circle[:, 0], circle[:, 1], color="0.6", ls="--", lw=lw, label=label)
    if hub:
        ax.plot([0.0], [0.0], marker="+", color="0.4", ms=10, ls="none")


def mark_road_side(ax: Any, radius: float) -> None:
    """An arrow to θ = 0, the bottom of the ring (the road side)."""
    ax.annotate("θ = 0 (road side)", xy=(0.0, -radius), xytext=(0.0, -radius * 1.22), ha="center", va="top",
                fontsize=9, arrowprops=dict(arrowstyle="->", color="0.4"))  # fmt: skip


def ring_view(ax: Any, radius: float, *, labels: bool = True) -> None:
    """Equal aspect, the square ±:data:`RING_VIEW` R around the hub and, with ``labels``, the axis labels."""
    ax.set_aspect("equal")
    lim = RING_VIEW * radius
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    if labels:
        xz_labels(ax)


def xz_labels(ax: Any) -> None:
    ax.set_xlabel("x [m] (forward)")
    ax.set_ylabel("z [m] (up)")


def save_figure(fig_or_ax: Any, path: str | Path, *, dpi: int = 120) -> Path:
    """Save a Figure (or the Figure of an Axes, or of an array of Axes) to ``path`` and close it; return the path."""
    if isinstance(fig_or_ax, np.ndarray):
        fig_or_ax = fig_or_ax.flat[0]
    fig = fig_or_ax if hasattr(fig_or_ax, "savefig") else fig_or_ax.figure
    path = Path(path)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    require_matplotlib().close(fig)
    return path
