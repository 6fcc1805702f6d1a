"""Road contact: pressure, the laminated ring on the road, displacements, cleat passes and the
force-deflection curve, Wang (2015) Figs. 12-18 and Table 4.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .common import (
    COLLAPSED_COLOR,
    FloatArray,
    arc_degrees,
    axes_or_new,
    axle_force_panels,
    draw_arcs,
    draw_undeformed,
    finish,
    finish_below,
    gridded_figure,
    obstacle_axis,
    on_ring,
    require_matplotlib,
    stacked_axes,
    xz_labels,
    zero_line,
)

#: Colours of the laminated ring's parts and of the road in the contact plots.
RING_COLOR, TREAD_COLOR, ROAD_COLOR = "0.35", "tab:orange", "0.55"


def _contact_results(results: Any) -> list[Any]:
    """A ContactResult or a sequence of them, as a list."""
    if isinstance(results, Sequence) and not isinstance(results, (str, bytes)):
        return list(results)
    return [results]


def _deflection_labels(results: Sequence[Any], labels: Sequence[str] | None) -> list[str]:
    if labels is None:
        return [f"δ = {r.deflection * 1e3:g} mm" for r in results]
    if len(labels) != len(results):
        raise ValueError(f"labels: {len(labels)} labels for {len(results)} results")
    return list(labels)


def plot_pressure(
    results: Any,
    *,
    ax: Any = None,
    labels: Sequence[str] | None = None,
    show_edges: bool = True,
) -> Any:
    """Contact pressure p [kPa] along the road x [mm] for one or several contact results (thesis Fig. 14).

    Parameters
    ----------
    results
        A :class:`~ringtire.contact.ContactResult` or a sequence of them (e.g. several deflections).
    ax
        Axes to draw into; a new figure when None.
    labels
        Legend labels, one per result; default ``"δ = 20 mm"``.
    show_edges
        Mark the contact edges (interpolated zero crossings) with small ticks on the x axis. The curve
        falls to zero at these edges (:func:`draw_to_edges`), not at the first free grid point.

    Returns
    -------
    matplotlib.axes.Axes
    """
    items = _contact_results(results)
    names = _deflection_labels(items, labels)
    ax = axes_or_new(ax, figsize=(7, 4))
    reach = 0.0
    for res, name in zip(items, names, strict=True):
        x, p = res.pressure()
        (line,) = ax.plot(x * 1e3, p / 1e3, lw=1.6, label=f"{name}: F_z = {res.force[1]:.0f} N")
        edges = np.array(res.contact_edges) * 1e3
        draw_to_edges(ax, line, x * 1e3, p / 1e3, (float(edges[0]), float(edges[1])))
        if show_edges:
            ax.plot(edges, [0.0, 0.0], ls="none", marker="|", ms=10, color=line.get_color())
        loaded = x[p > 0]
        if loaded.size:
            reach = max(reach, float(np.abs(loaded).max()) * 1e3, *np.abs(edges[np.isfinite(edges)]))
    if reach > 0:  # the contact patch and as much again on either side
        ax.set_xlim(-2 * reach, 2 * reach)
    zero_line(ax)
    ax.set_xlabel("x [mm] along the road (forward; the axle at x = 0)")
    ax.set_ylabel("contact pressure p [kPa]")
    ax.set_ylim(bottom=0.0)
    return finish(ax, "Contact pressure along the road")


def draw_to_edges(ax: Any, line: Any, x: FloatArray, p: FloatArray, edges: tuple[float, float]) -> None:
    """Make the pressure ``line`` (drawn through the grid points x, p [mm, kPa]) fall to zero at the patch
    ``edges`` [mm] rather than at the first free grid point beyond them.

    The pressure lives on the grid's rays; the edges are the interpolated zero crossings of P/K_t − g between
    the last loaded ray and the first free one. Drawn through the grid points alone, the curve falls to zero
    at the free ray, up to one ray spacing beyond the edge tick. So the line is clipped to its loaded rays,
    and from the outermost loaded ray on each side a segment of the same colour runs down to (edge, 0).
    Without contact (NaN edges) the line is left as it is.
    """
    rear, front = sorted(edges)
    loaded = np.flatnonzero(p > 0)
    if not (np.isfinite(rear) and np.isfinite(front)) or loaded.size == 0:
        return
    from matplotlib.patches import Rectangle
    from matplotlib.transforms import blended_transform_factory

    first, last = loaded[0], loaded[-1]
    band = blended_transform_factory(ax.transData, ax.transAxes)  # x in mm, y over the whole axes
    line.set_clip_path(Rectangle((x[first], -1.0), x[last] - x[first], 3.0, transform=band))
    style = {"color": line.get_color(), "lw": line.get_linewidth(), "label": "_edge"}
    ax.plot([rear, x[first]], [0.0, p[first]], **style)
    ax.plot([x[last], front], [p[last], 0.0], **style)


def _interp_grid(result: Any, values: FloatArray, theta: FloatArray) -> FloatArray:
    """Linear interpolation of grid values (periodic in θ) at ``theta``."""
    return np.interp(theta, result.theta, values, period=2 * np.pi)


def _amplified(points: FloatArray, radius: float, scale: float) -> FloatArray:
    """Points (x, z) drawn with their radial distance from the circle of ``radius`` amplified by ``scale``."""
    if scale == 1.0:
        return points
    rho = np.hypot(points[:, 0], points[:, 1])
    th = np.arctan2(points[:, 0], -points[:, 1])  # x = ρ sin θ, z = −ρ cos θ (docs/model.md §0)
    r = radius + scale * (rho - radius)
    return np.stack([r * np.sin(th), -r * np.cos(th)], axis=1)


def contact_window(result: Any) -> float:
    """Half-width [m] of a zoomed view of the contact: 2.5 × the farthest contact edge, at least R_t/6."""
    edges = np.abs(np.array(result.contact_edges, dtype=float))
    reach = float(np.nanmax(edges)) if np.isfinite(edges).any() else 0.0
    return max(2.5 * reach, result.tire.outer_radius / 6)


def plot_contact_deformed(
    result: Any,
    *,
    ax: Any = None,
    scale: float = 1.0,
    window: float | None = None,
    show_undeformed: bool = True,
    show_collapsed: bool = True,
    n_points: int = 2881,
) -> Any:
    """The deformed laminated ring on its road, x–z plane: ring, tread layer and road (thesis Figs. 12, 15).

    The ring's inner and outer edges and the tread surface are drawn from the solution: the ring at
    (r + s u_r) e_r + s u_θ(r) e_θ for r = R ∓ h/2, the tread surface at (R_t + s w_t) e_r + s u_θ(outer) e_θ
    with w_t = u_r − P/K_t, and the road z = −(R_t − δ) + η(x).

    Parameters
    ----------
    result
        A :class:`~ringtire.contact.ContactResult`.
    ax
        Axes to draw into; a new figure when None.
    scale
        Amplification s. 1 (default) is the true geometry. Otherwise every radial distance from the
        undeformed tread circle is amplified, the road's included, so that the tread still meets the road
        where they are in contact (the road is then drawn distorted).
    window
        Half-width [m] of a zoomed view around the contact (see :func:`contact_window`); None shows the whole
        ring.
    show_undeformed
        Draw the undeformed tread circle (dashed) and the hub.
    show_collapsed
        Mark the collapsed arcs of a unilateral foundation on the ring.
    n_points
        Points along the ring and along the road.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(7, 7) if window is None else (9, 4.5))
    tire, static = result.tire, result.static
    ring = tire.ring
    r_t, delta = tire.outer_radius, result.deflection
    theta = np.linspace(-np.pi, np.pi, n_points)
    inner = on_ring(ring.inner_radius, static.displacement(theta, where="inner"), theta, scale)
    outer_u = static.displacement(theta, where="outer")
    outer = on_ring(ring.outer_radius, outer_u, theta, scale)
    w_t = _interp_grid(result, result.tread_displacement(), theta)
    tread = on_ring(r_t, np.stack([w_t, outer_u[:, 1]], axis=1), theta, scale)
    if show_undeformed:
        draw_undeformed(ax, r_t, theta, label="undeformed tread surface", lw=0.9)
    # The ring and the tread as filled annuli (outer boundary forwards, inner boundary backwards).
    ax.fill(np.r_[outer[:, 0], inner[::-1, 0]], np.r_[outer[:, 1], inner[::-1, 1]], color=RING_COLOR, alpha=0.35,
            lw=0, label="ring")  # fmt: skip
    ax.fill(np.r_[tread[:, 0], outer[::-1, 0]], np.r_[tread[:, 1], outer[::-1, 1]], color=TREAD_COLOR, alpha=0.45,
            lw=0, label="tread")  # fmt: skip
    for curve in (inner, outer):
        ax.plot(curve[:, 0], curve[:, 1], color=RING_COLOR, lw=1.0)
    ax.plot(tread[:, 0], tread[:, 1], color=TREAD_COLOR, lw=1.4)
    arcs = static.collapsed_arcs
    if show_collapsed and arcs:
        draw_arcs(ax, arcs, ring.inner_radius, lambda th: static.displacement(th, where="inner"), scale,
                  points_per_pi=400, label=f"collapsed foundation: {arc_degrees(arcs)}", color=COLLAPSED_COLOR, lw=3,
                  alpha=0.7)  # fmt: skip
    half = 1.25 * r_t if window is None else float(window)
    bottom = _draw_road(ax, result, half, n_points, scale, depth=0.3 * half if window is not None else 0.15 * r_t)
    ax.set_aspect("equal")
    xz_labels(ax)
    if window is None:
        ax.set_xlim(-1.25 * r_t, 1.25 * r_t)
        ax.set_ylim(bottom, 1.2 * r_t)
    else:
        z_road = -(r_t - scale * delta)  # the nominal road plane under the axle, as drawn
        ax.set_xlim(-half, half)
        ax.set_ylim(z_road - 0.3 * half, z_road + 0.7 * half)
    amp = "true scale" if scale == 1.0 else f"radial distances from the tread circle ×{scale:g}"
    title = f"Laminated ring on the road, δ = {delta * 1e3:g} mm ({amp})"
    return finish_below(ax, title, ncol=3, drop=0.14)


def _draw_road(ax: Any, result: Any, half: float, n_points: int, scale: float, *, depth: float) -> float:
    """The road over |x| <= ``half``, its true profile or, for ``scale`` != 1, distorted as the ring is, filled
    down to ``depth`` below its lowest point; returns the z of that bottom [m]."""
    r_t = result.tire.outer_radius
    x_road = np.linspace(-half, half, n_points)
    eta = np.zeros_like(x_road) if result.road is None else np.asarray(result.road.elevation(x_road), dtype=float)
    road = _amplified(np.stack([x_road, -(r_t - result.deflection) + eta], axis=1), r_t, scale)
    bottom = float(road[:, 1].min()) - depth
    # A named artist ('_' keeps it out of the legend): an unnamed fill's label is None, not a string.
    ax.fill(np.r_[road[:, 0], road[-1, 0], road[0, 0]], np.r_[road[:, 1], bottom, bottom], color=ROAD_COLOR,
            alpha=0.3, lw=0, label="_road fill")  # fmt: skip
    ax.plot(road[:, 0], road[:, 1], color="0.2", lw=1.2, label="road")
    return bottom


def plot_contact_displacements(
    results: Any,
    *,
    axes: Any = None,
    labels: Sequence[str] | None = None,
    window_deg: float | None = None,
    n_points: int = 1441,
) -> Any:
    """Centroid u_r and u_θ [mm] vs θ [deg] of contact results, e.g. at several deflections (thesis Fig. 16).

    Parameters
    ----------
    results
        A :class:`~ringtire.contact.ContactResult` or a sequence of them.
    axes
        Two Axes (u_r, u_θ); a new figure with two panels when None.
    labels
        Legend labels, one per result; default ``"δ = 20 mm"``.
    window_deg
        Limit θ to ±window_deg around the road side (details of the contact region); None: ±180°.
    n_points
        Points on the θ range.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        The two Axes (u_r, u_θ).
    """
    items = _contact_results(results)
    names = _deflection_labels(items, labels)
    axes = stacked_axes(axes, 2, figsize=(8, 6))
    lim = 180.0 if window_deg is None else float(window_deg)
    theta = np.radians(np.linspace(-lim, lim, n_points))
    for res, name in zip(items, names, strict=True):
        u = res.static.displacement(theta)
        axes[0].plot(np.degrees(theta), u[:, 0] * 1e3, lw=1.5, label=name)
        axes[1].plot(np.degrees(theta), u[:, 1] * 1e3, lw=1.5, label=name)
    for ax, symbol in zip(axes[:2], ("u_r", "u_θ"), strict=True):
        zero_line(ax)
        ax.set_ylabel(f"{symbol} [mm]")
        ax.set_xlim(-lim, lim)
        ax.grid(True, alpha=0.25)
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("θ [deg] (0 = bottom, road side; counter-clockwise)")
    if not axes[0].get_title():
        axes[0].set_title("Centroid displacements: u_r outward, u_θ counter-clockwise")
    return axes[:2]


def _forces(results_or_forces: Any) -> FloatArray:
    """(n, 2) forces (F_x, F_z) [N] of contact results, an (n, 2) array or a {"x": [...], "z": [...]} mapping."""
    if isinstance(results_or_forces, dict):
        return np.stack([np.asarray(results_or_forces["x"], float), np.asarray(results_or_forces["z"], float)], 1)
    items = list(results_or_forces)
    if items and hasattr(items[0], "force"):
        return np.array([r.force for r in items], dtype=float)
    forces = np.asarray(items, dtype=float)
    if forces.ndim != 2 or forces.shape[1] != 2:
        raise ValueError(f"forces: expected contact results or an (n, 2) array of (F_x, F_z), got shape {forces.shape}")
    return forces


def plot_cleat_pass(
    positions: Any,
    results: Any,
    *,
    axes: Any = None,
    label: str | None = None,
    color: str | None = None,
) -> Any:
    """Axle force vs cleat position in quasi-static rolling: F_z (top) and F_x (bottom) (thesis Figs. 17-18).

    The x axis runs from + (the cleat ahead of the axle) to − as in :func:`~ringtire.plotting.plot_roll`:
    rolling forward, the cleat moves from left to right.

    Parameters
    ----------
    positions
        Cleat positions [m] (the road shifts of :func:`~ringtire.contact.cleat_pass`; the axle at x = 0).
    results
        The contact results of the pass, or their forces as an (n, 2) array of (F_x, F_z) or a mapping
        ``{"x": [...], "z": [...]}`` [N] (the road's reaction on the tire, as the hub feels it in statics).
    axes
        Two Axes (F_z, F_x); a new figure with two panels when None. Overlay passes by passing them again.
    label
        Legend label (e.g. ``"δ = 20 mm"``).
    color
        Line colour; default the next colour of the Axes' cycle.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
        The two Axes (F_z, F_x).
    """
    x = np.atleast_1d(np.asarray(positions, dtype=float)) * 1e3
    f = _forces(results)
    if f.shape[0] != x.size:
        raise ValueError(f"positions: {x.size} positions for {f.shape[0]} forces")
    axes = stacked_axes(axes, 2, figsize=(8, 6))
    axle_force_panels(axes, x, f, color=color, lw=1.6, label=label)
    zero_line(axes[1])
    obstacle_axis(axes[:2])
    finish(axes[0], "Axle force while rolling slowly over the cleat", legend=label is not None)
    finish(axes[1], None, legend=label is not None)
    return axes[:2]


def plot_stiffness(results: Any, *, ax: Any = None, label: str | None = None, color: str | None = None) -> Any:
    """Vertical force F_z [N] vs axle deflection δ [mm] (thesis Table 4 as a curve).

    ``results`` is a sequence of contact results (:func:`~ringtire.contact.stiffness_curve`) or a pair
    (deflections [m], forces F_z [N]).

    Returns
    -------
    matplotlib.axes.Axes
    """
    if isinstance(results, tuple) and len(results) == 2 and not hasattr(results[0], "force"):
        delta, fz = np.asarray(results[0], dtype=float), np.asarray(results[1], dtype=float)
    else:
        items = _contact_results(results)
        delta = np.array([r.deflection for r in items])
        fz = np.array([r.force[1] for r in items])
    ax = axes_or_new(ax, figsize=(6, 4))
    ax.plot(delta * 1e3, fz, marker="o", lw=1.6, color=color, label=label)
    ax.set_xlabel("axle deflection δ [mm]")
    ax.set_ylabel("vertical force F_z [N]")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    return finish(ax, "Vertical force at the axle vs deflection", legend=label is not None)


def contact_figure(result: Any) -> Any:
    """One figure of a contact result: the whole ring and a zoom on the contact (true scale), the pressure
    along the road, and the centroid displacements.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, grid = gridded_figure((14, 9), 2, 2, width_ratios=(1, 1.4))
    plot_contact_deformed(result, ax=fig.add_subplot(grid[0, 0]))
    plot_contact_deformed(result, ax=fig.add_subplot(grid[0, 1]), window=contact_window(result))
    plot_pressure(result, ax=fig.add_subplot(grid[1, 0]))
    sub = grid[1, 1].subgridspec(2, 1, hspace=0.05)
    ax_r = fig.add_subplot(sub[0])
    plot_contact_displacements(result, axes=[ax_r, fig.add_subplot(sub[1], sharex=ax_r)])
    fig.tight_layout()
    return fig


def stiffness_figure(results: Any) -> Any:
    """One figure of a force-deflection curve: F_z vs δ (left) and the pressures (right)."""
    plt = require_matplotlib()
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    plot_stiffness(results, ax=axes[0])
    plot_pressure(results, ax=axes[1])
    fig.tight_layout()
    return fig
