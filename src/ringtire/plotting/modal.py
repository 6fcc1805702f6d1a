"""Frequency responses and natural modes: |F| against frequency, mode shapes, the frequency table,
Wang (2015) Fig. 10.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .common import (
    XZ,
    FloatArray,
    amplification,
    axes_or_new,
    draw_undeformed,
    finish,
    gridded_figure,
    on_ring,
    ring_view,
    row_axes,
)


def _magnitude(response: Any, component: str) -> tuple[FloatArray, FloatArray]:
    """(frequency [Hz], |hub force component| per unit load factor) of a chirp or frequency-domain response."""
    if hasattr(response, "transfer"):  # ChirpResponse
        if response.output != f"hub_force_{component}":
            raise ValueError(f"a ChirpResponse of {response.output!r}: expected 'hub_force_{component}'")
        return response.frequency, np.abs(response.transfer)
    return response.frequency, np.abs(response.hub_force[:, XZ[component]])


def plot_frequency_response(
    responses: Sequence[Any],
    labels: Sequence[str],
    *,
    ax: Any = None,
    component: str = "z",
    load: float = 1.0,
    styles: Sequence[str] | None = None,
    mark_peaks: bool = True,
    reference: dict[str, float] | None = None,
    logy: bool = False,
) -> Any:
    """Thesis Fig. 10: |F_z| per unit load vs frequency [Hz], for several runs (e.g. different offsets).

    Parameters
    ----------
    responses
        :class:`~ringtire.solvers.modal.ChirpResponse` (FFT estimate from a chirp run) or
        :class:`~ringtire.solvers.modal.FrequencyResponse` (frequency domain, linear foundation) objects.
    labels
        One legend label per response.
    ax
        Axes to draw into; a new figure when None.
    component
        Hub-force component, ``"z"`` or ``"x"``.
    load
        Load magnitude [N] per unit load factor; the curves are divided by it, so that with the size of the
        load shape the y axis is the dimensionless transmissibility |F| / F (1 at low frequency).
    styles
        Line styles per response (default solid, then dashed, dash-dot, dotted).
    mark_peaks
        Mark each curve's maximum and write its frequency in the legend.
    reference
        Vertical lines {label: frequency [Hz]}, e.g. the natural frequency of the n = 1 translation mode.
    logy
        Logarithmic y axis.

    Returns
    -------
    matplotlib.axes.Axes
    """
    if len(responses) != len(labels):
        raise ValueError(f"{len(responses)} responses but {len(labels)} labels")
    if component not in XZ:
        raise ValueError(f"component = {component!r}: use 'x' or 'z'")
    ax = axes_or_new(ax, figsize=(8, 4.5))
    styles = list(styles) if styles is not None else ["-", "--", "-.", ":"]
    for i, (response, label) in enumerate(zip(responses, labels, strict=True)):
        f, mag = _magnitude(response, component)
        mag = mag / load
        text = label
        if mark_peaks and f.size:
            k = int(np.argmax(mag))
            text = f"{label} (peak {f[k]:.1f} Hz)"
        (line,) = ax.plot(f, mag, ls=styles[i % len(styles)], lw=1.6, label=text)
        if mark_peaks and f.size:
            ax.plot([f[k]], [mag[k]], "o", color=line.get_color(), ms=5)
    for j, (name, freq) in enumerate((reference or {}).items()):
        ax.axvline(freq, color="0.35", lw=1.0, ls=(0, (2, 2 + j)), label=f"{name}: {freq:.1f} Hz")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(
        f"|F_{component}| / F  (hub force per unit load)" if load != 1.0 else f"|F_{component}| [N per unit q]"
    )
    if logy:
        ax.set_yscale("log")
    return finish(ax, f"Frequency response of the hub force F_{component}")


# -------------------------------------------------------------------------------------------- modes
#: Marker and colour per mode kind in :func:`plot_frequency_table`.
_KIND_STYLE = {
    "translation": ("s", "C3"),
    "breathing": ("D", "C4"),
    "radial": ("o", "C0"),
    "tangential": ("^", "C1"),
    "rotation": ("v", "C2"),
    "torsional": ("x", "C5"),
}


def _default_mode(modes: Any, n: int) -> int:
    """The lowest mode of wave number n with a non-zero frequency (skip free rigid modes)."""
    positive = np.flatnonzero(modes.omega[n] > 0)
    return int(positive[0]) if positive.size else 0


def plot_modes(
    modes: Any,
    n_list: Sequence[int],
    *,
    axes: Any = None,
    j: int | None = None,
    fraction: float = 0.15,
    n_points: int = 361,
) -> Any:
    """Mode shapes as deformed rings, one panel per wave number n (x–z plane, θ = 0 at the bottom).

    Parameters
    ----------
    modes
        :func:`~ringtire.solvers.modal.natural_frequencies` result.
    n_list
        Wave numbers to draw.
    axes
        ``len(n_list)`` Axes; a new row of panels when None.
    j
        Mode index within each n (0, 1, 2 by ascending frequency); default the lowest with f > 0.
    fraction
        Largest displacement drawn as this fraction of R.
    n_points
        Points along the ring.

    Returns
    -------
    numpy.ndarray of matplotlib.axes.Axes
    """
    bad = [n for n in n_list if not (0 <= n < modes.n.size)]
    if bad:
        raise ValueError(f"n_list: {bad} outside the computed wave numbers 0..{modes.n.size - 1}")
    axes = row_axes(axes, len(n_list), figsize=(2.8 * len(n_list), 3.2))
    R = modes.tire.ring.radius
    theta = np.linspace(-np.pi, np.pi, n_points)
    for ax, n in zip(axes, n_list, strict=True):
        k = _default_mode(modes, n) if j is None else j
        u = modes.shape(n, k, theta)
        xz = on_ring(R, u, theta, amplification(R, u, fraction))
        draw_undeformed(ax, R, theta, label=None, lw=0.8, hub=False)
        ax.plot(xz[:, 0], xz[:, 1], color=_KIND_STYLE.get(modes.kinds[n][k], ("o", "C0"))[1], lw=1.8)
        ax.plot([0.0], [-R], marker="v", color="0.4", ms=4)
        ring_view(ax, R, labels=False)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"n = {n}: {modes.frequency_hz[n, k]:.1f} Hz\n({modes.kinds[n][k]})", fontsize=9)
    return axes


def plot_frequency_table(modes: Any, *, ax: Any = None, kinds: Sequence[str] | None = None, logy: bool = True) -> Any:
    """Natural frequency [Hz] against wave number n (a Campbell-like table; free rigid modes left out).

    The three branches (lowest, middle, highest frequency of each n) are thin grey lines; each mode is a
    marker coloured by its kind, so that the change of character along a branch (n = 1 translation,
    n >= 2 radial bending) shows.

    Parameters
    ----------
    modes
        :func:`~ringtire.solvers.modal.natural_frequencies` result.
    ax
        Axes to draw into; a new figure when None.
    kinds
        Kinds to draw (default all present).
    logy
        Logarithmic frequency axis (the three branches span decades).

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(7, 4.5))
    n_all = np.asarray(modes.n)
    for j in range(3):
        f = np.where(modes.omega[:, j] > 0, modes.frequency_hz[:, j], np.nan)
        ax.plot(n_all, f, color="0.7", lw=0.9, zorder=1)
    present = [k for k in _KIND_STYLE if any(k in row for row in modes.kinds)]
    for kind in kinds if kinds is not None else present:
        pts = [(n, modes.frequency_hz[n, j]) for n in range(n_all.size) for j in range(3)
               if modes.kinds[n][j] == kind and modes.omega[n, j] > 0]  # fmt: skip
        if not pts:
            continue
        marker, color = _KIND_STYLE.get(kind, ("o", "0.3"))
        n, f = np.array(pts).T
        ax.plot(n, f, marker=marker, color=color, ls="none", ms=6, label=kind, zorder=2)
    ax.set_xlabel("circumferential wave number n")
    ax.set_ylabel("natural frequency [Hz]")
    if logy:
        ax.set_yscale("log")
    ax.set_xticks(range(0, n_all.size, max(1, n_all.size // 10)))
    ax.grid(True, which="both", alpha=0.25)
    if not ax.get_title():
        ax.set_title(f"Natural frequencies by wave number ({modes.tire.foundation.kind} foundation)")
    ax.legend(fontsize=8)
    return ax


def modes_figure(modes: Any, n_list: Sequence[int] | None = None) -> Any:
    """One figure of a mode table: frequency vs n (top) and the lowest mode shape for each n (bottom).

    Returns
    -------
    matplotlib.figure.Figure
    """
    n_list = list(range(min(modes.n.size, 6))) if n_list is None else list(n_list)
    fig, grid = gridded_figure((max(10, 2.3 * len(n_list)), 8), 2, len(n_list), height_ratios=(1.6, 1))
    plot_frequency_table(modes, ax=fig.add_subplot(grid[0, :]))
    plot_modes(modes, n_list, axes=np.array([fig.add_subplot(grid[1, i]) for i in range(len(n_list))]))
    fig.tight_layout()
    return fig
