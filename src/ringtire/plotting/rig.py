"""Plots of the rig tests (:mod:`ringtire.rig`): load-deflection with its fit and stiffnesses, contact length
against load, the modal table with the belt modes marked, and the rigid ring against the flexible one."""

from __future__ import annotations

from typing import Any

import numpy as np

from .common import axes_or_new, finish, require_matplotlib, row_axes
from .modal import plot_frequency_table

__all__ = [
    "plot_vertical_test",
    "plot_footprint_test",
    "plot_modal_test",
    "plot_envelope_test",
    "plot_cleat_test",
    "plot_rig",
    "plot_hub_transmissibility",
]


def plot_vertical_test(test: Any, *, axes: Any = None) -> Any:
    """F_z against δ (rig points, the fit c1 δ + c2 δ²) and the secant and tangent stiffness: two panels."""
    if axes is None:
        _, axes = require_matplotlib().subplots(1, 2, figsize=(10, 4))
    s = test.sweep
    d = np.linspace(0.0, s.deflection[-1], 101)
    ax = axes[0]
    ax.plot(s.deflection * 1e3, s.force, "o", label="rig (ring model)")
    ax.plot(d * 1e3, test.fitted(d), "-", label=f"fit: c1 = {test.c1:.4g} N/m, c2 = {test.c2:.4g} N/m²")
    ax.set_xlabel("deflection δ [mm]")
    ax.set_ylabel("vertical force F_z [N]")
    finish(ax, "flat-plate load-deflection")
    ax = axes[1]
    ax.plot(s.force, test.secant / 1e3, "o-", label="secant F/δ")
    ax.plot(s.force, test.tangent / 1e3, "s-", label="tangent dF/dδ")
    ax.plot(s.force, (test.c1 + 2 * test.c2 * s.deflection) / 1e3, "--", label="fit's tangent")
    ax.set_xlabel("vertical force F_z [N]")
    ax.set_ylabel("stiffness [kN/m]")
    finish(ax, "vertical stiffness")
    return axes


def plot_footprint_test(test: Any, *, ax: Any = None) -> Any:
    """Contact length 2a against F_z: rig points and the Q_RA1, Q_RA2 fit."""
    ax = axes_or_new(ax, figsize=(6, 4))
    s = test.sweep
    f = np.linspace(0.0, s.force[-1], 101)
    ax.plot(s.force, s.contact_length * 1e3, "o", label="rig (ring model)")
    ax.plot(f, 2 * test.half_length(f) * 1e3, "-", label=f"fit: Q_RA1 = {test.q_ra1:.4g}, Q_RA2 = {test.q_ra2:.4g}")
    ax.set_xlabel("vertical force F_z [N]")
    ax.set_ylabel("contact length 2a [mm]")
    return finish(ax, "footprint length")


def plot_modal_test(test: Any, *, ax: Any = None) -> Any:
    """The natural-frequency table with the belt's rotation (n = 0) and translation (n = 1) marked."""
    ax = plot_frequency_table(test.modes, ax=axes_or_new(ax, figsize=(6, 4.5)))
    for mode, name in ((test.rotation, "belt rotation"), (test.translation, "belt translation")):
        if mode.frequency_hz > 0:
            ax.plot([mode.n], [mode.frequency_hz], "k*", ms=14, mfc="none",
                    label=f"{name} {mode.frequency_hz:.1f} Hz, ζ = {mode.damping_ratio:.3f}")  # fmt: skip
    ax.figure.set_size_inches(8.5, 4.5)
    return finish(ax, "modes on a fixed hub (unloaded)", loc="center left", bbox_to_anchor=(1.0, 0.5))


def plot_rig(result: Any, **kw: Any) -> Any:
    """The plot of a rig test's result (vertical, footprint, modal, envelope or cleat)."""
    from ..rig import CleatTest, EnvelopeTest, FootprintTest, ModalTest, VerticalTest

    if isinstance(result, VerticalTest):
        return plot_vertical_test(result, **kw)
    if isinstance(result, FootprintTest):
        return plot_footprint_test(result, **kw)
    if isinstance(result, ModalTest):
        return plot_modal_test(result, **kw)
    if isinstance(result, EnvelopeTest):
        return plot_envelope_test(result, **kw)
    if isinstance(result, CleatTest):
        return plot_cleat_test(result, **kw)
    raise TypeError(f"plot_rig: not a rig test result: {type(result).__name__}")


def plot_hub_transmissibility(
    frequency: Any, flexible: Any, rigid: Any, *, ax: Any = None, title: str | None = None
) -> Any:
    """|axle force / belt force| against frequency of the flexible ring and of its rigid-ring reduction."""
    ax = axes_or_new(ax, figsize=(6, 4))
    ax.semilogy(frequency, np.abs(flexible), "-", label="flexible ring")
    ax.semilogy(frequency, np.abs(rigid), "--", label="rigid ring (reduced)")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|F_hub / F| [-]")
    return finish(ax, title or "hub transmissibility, unloaded, fixed hub")


def plot_envelope_test(test: Any, *, axes: Any = None) -> Any:
    """F_z against obstacle position per pass: the ring's (solid) and the two-cam rigid ring's (dashed)."""
    obstacles = sorted({getattr(p.obstacle, "label", str(p.obstacle)) for p in test.passes})
    axes = row_axes(axes, len(obstacles), figsize=(5 * len(obstacles), 4))
    for p in test.passes:
        ax = axes[obstacles.index(getattr(p.obstacle, "label", str(p.obstacle)))]
        line = ax.plot(p.position * 1e3, p.force_z, "-", label=f"ring, {p.load:g} N")[0]
        ax.plot(p.position * 1e3, test.model(p)[:, 1], "--", color=line.get_color(),
                label=f"two-cam ({test.rms(p):.1%} RMS)")  # fmt: skip
    for ax, name in zip(axes, obstacles, strict=False):
        ax.set_xlabel("obstacle position x [mm] (hub at 0)")
        ax.set_ylabel("vertical force F_z [N]")
        finish(ax, f"quasi-static pass: {name}", fontsize=7)
    return axes


def plot_cleat_test(test: Any, *, axes: Any = None) -> Any:
    """Axle F_z and F_x against obstacle position per speed (ring solid, rigid ring on the two-cam road dashed,
    on the measured effective road dotted), and the F_z spectra: three panels."""
    from ..rig.cleat import spectrum

    if axes is None:
        _, axes = require_matplotlib().subplots(1, 3, figsize=(15, 4))
    for run in test.runs:
        label = f"{run.speed * 3.6:g} km/h"
        line = axes[0].plot(run.position * 1e3, run.force_z, "-", label=label)[0]
        axes[1].plot(run.position * 1e3, run.force_x, "-", color=line.get_color(), label=label)
        freq, fz = spectrum(run.t, run.force_z)
        axes[2].plot(freq, fz, "-", color=line.get_color(), label=label)
        if run.rigid_force_z is not None:
            axes[0].plot(
                run.position * 1e3, run.rigid_force_z, "--", color=line.get_color(), label=f"{label} rigid ring"
            )
            axes[1].plot(run.position * 1e3, run.rigid_force_x, "--", color=line.get_color())
            axes[2].plot(freq, spectrum(run.t, run.rigid_force_z)[1], "--", color=line.get_color())
        if run.measured_road_force_z is not None:
            axes[0].plot(run.position * 1e3, run.measured_road_force_z, ":", color=line.get_color(),
                         label=f"{label} rigid ring, measured road")  # fmt: skip
    for ax, name in zip(axes[:2], ("F_z", "F_x"), strict=True):
        ax.set_xlabel("obstacle position x [mm] (hub frame)")
        ax.set_ylabel(f"axle {name} [N]")
        ax.invert_xaxis()  # the obstacle comes from ahead (x > 0) and leaves behind
    axes[2].set_xlabel("frequency [Hz]")
    axes[2].set_ylabel("|F_z(f) − F_z(0)| [N s]")
    axes[2].set_xlim(0, 300)
    finish(axes[0], f"cleat at {test.load:g} N, constant axle height", fontsize=7)
    finish(axes[1], "axle F_x (ring solid, rigid ring dashed)", legend=False)
    finish(axes[2], "F_z spectrum", fontsize=7)
    return axes
