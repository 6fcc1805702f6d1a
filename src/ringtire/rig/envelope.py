"""The ``envelope`` rig test: quasi-static passes over a step and a cleat at several loads, and the fit of the
two-cam enveloping model to them, docs/model.md §22.6.

At each load the axle is held at the deflection that carries it on the flat road and the obstacle is moved
under the tire (:func:`~ringtire.contact.cleat_pass`). The rigid ring on the effective road of
:class:`~ringtire.enveloping.TwoCam` gives, quasi-statically, F_n = F(δ0 + w_eff), F_z = F_n and F_x = −β F_n,
with F(δ) the tire's vertical characteristic. The enveloping model is identified on the **measured**
characteristic (the vertical test's points, monotone cubic between them: the way MF-Swift's effective road is
obtained from a tire's quasi-static passes, [Schmeitz2004] Ch. 3), so that the error of the .tir's quadratic
F = c1 δ + c2 δ² (the complete rigid ring's, reported by :meth:`EnvelopeTest.rms_rigid`) is not taken into the
cam shape. The four parameters p = (a_e/R0, b_e/R0, c_e, l_s/a) minimise the squared differences to the ring's
F_z and F_x, each pass's scaled by its peak F_z (scipy's trust-region least squares within :data:`BOUNDS`).

References
----------
.. [Schmeitz2004] A. J. C. Schmeitz, A semi-empirical three-dimensional model of the pneumatic tyre rolling
   over arbitrarily uneven road surfaces, PhD diss., TU Delft, 2004.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..contact import cleat_pass, solve_contact
from ..enveloping import TwoCam
from ..exceptions import ParameterError
from ..params import Tire
from ..roads import Cleat
from .vertical import FootprintTest

__all__ = ["EnvelopePass", "EnvelopeTest", "envelope_test", "default_obstacles", "BOUNDS", "START"]

#: Bounds and start of (a_e/R0, b_e/R0, c_e, l_s/a); the start is the published example's (1, 1, 1.8, 0.8). c_e >= 1
#: keeps the cam convex; l_s up to 3 a (the non-pneumatic example's fit reaches 2 a).
BOUNDS = ((0.2, 0.2, 1.0, 0.05), (3.0, 3.0, 6.0, 3.0))
START = (1.0, 1.0, 1.8, 0.8)
#: Positions of a pass by default, and its span in unloaded radii (the obstacle from ahead of the patch to
#: behind it).
PASS_POINTS, PASS_SPAN = 61, 0.6
#: Points across a cam while fitting (the obstacles' corners are breakpoints, so a coarse grid is exact there).
FIT_SAMPLES = 201


def default_obstacles(tire: Tire) -> tuple[Cleat, ...]:
    """A step up and a rectangular cleat, each 10 mm high (the cleat 20 mm wide), the SAE J2730 cleat's size
    class; scaled by R0/0.3 m for other tires."""
    s = tire.outer_radius / 0.3
    return (Cleat(shape="step-up", height=0.01 * s), Cleat(shape="rectangular", height=0.01 * s, width=0.02 * s))


@dataclass(frozen=True, eq=False)
class EnvelopePass:
    """One quasi-static pass: the obstacle, the load [N] and its deflection [m], the obstacle positions [m]
    (road x of its reference, hub at 0), the ring's F_x, F_z [N] and the half contact length a [m]."""

    obstacle: Any
    load: float
    deflection: float
    position: NDArray[np.float64]
    force_x: NDArray[np.float64]
    force_z: NDArray[np.float64]
    half_length: float


@dataclass(frozen=True, eq=False)
class EnvelopeTest:
    """The passes, the fitted :data:`parameters` (a_e/R0, b_e/R0, c_e, l_s/a), the measured vertical
    characteristic (``curve_deflection`` [m], ``curve_force`` [N], ascending from (0, 0)) and the .tir's quadratic
    F = c1 δ + c2 δ² (``c1`` [N/m], ``c2`` [N/m²])."""

    passes: tuple[EnvelopePass, ...]
    unloaded_radius: float
    c1: float
    c2: float
    curve_deflection: NDArray[np.float64]
    curve_force: NDArray[np.float64]
    parameters: tuple[float, float, float, float]

    def cams(self, p: EnvelopePass, parameters: Any = None) -> TwoCam:
        """The two-cam model of pass ``p`` (its spacing scales with the pass's half contact length)."""
        pae, pbe, ce, pls = self.parameters if parameters is None else parameters
        r0 = self.unloaded_radius
        return TwoCam(half_length=pae * r0, height=pbe * r0, order=ce, spacing=pls * p.half_length)

    @functools.cached_property
    def _characteristic(self) -> tuple[Any, float]:
        from scipy.interpolate import PchipInterpolator

        curve = PchipInterpolator(self.curve_deflection, self.curve_force)
        return curve, float(curve.derivative()(self.curve_deflection[-1]))

    def vertical_force(self, deflection: Any) -> NDArray[np.float64]:
        """The measured characteristic F(δ) [N] at ``deflection`` [m]: monotone cubic (PCHIP) through the points,
        the tangent line beyond the last one, 0 for δ <= 0."""
        curve, slope = self._characteristic
        d, f = self.curve_deflection[-1], self.curve_force[-1]
        x = np.maximum(np.asarray(deflection, dtype=float), 0.0)
        return np.where(x <= d, curve(np.minimum(x, d)), f + slope * (x - d))

    def model(
        self, p: EnvelopePass, parameters: Any = None, samples: int = FIT_SAMPLES, *, curve: str = "measured"
    ) -> NDArray[np.float64]:
        """The rigid ring's quasi-static (F_x, F_z) [N], (k, 2), on the effective road of pass ``p``, through the
        measured characteristic (``curve="measured"``) or the .tir's quadratic (``"fit"``)."""
        w, beta = self.cams(p, parameters).effective(p.obstacle, -p.position, samples=samples)
        d = np.maximum(p.deflection + w, 0.0)
        fn = self.vertical_force(d) if curve == "measured" else self.c1 * d + self.c2 * d * d
        return np.stack([-beta * fn, fn], axis=1)

    def rms(self, p: EnvelopePass) -> float:
        """RMS of the enveloping model's F_z (measured characteristic) against the ring's over the pass,
        relative to the ring's peak F_z [-]."""
        err = self.model(p)[:, 1] - p.force_z
        return float(np.sqrt(np.mean(err**2)) / np.max(p.force_z))

    def rms_rigid(self, p: EnvelopePass) -> float:
        """As :meth:`rms` through the .tir's quadratic characteristic: the complete rigid ring, quasi-statically."""
        err = self.model(p, curve="fit")[:, 1] - p.force_z
        return float(np.sqrt(np.mean(err**2)) / np.max(p.force_z))

    def find(self, obstacle: Any, load: float) -> EnvelopePass | None:
        """The pass over ``obstacle`` at ``load`` [N] (to 1e-9 relative), or None."""
        for p in self.passes:
            if p.obstacle == obstacle and abs(p.load - load) <= 1e-9 * load:
                return p
        return None

    def to_dict(self) -> dict[str, Any]:
        pae, pbe, ce, pls = self.parameters
        return {
            "ellips_length": pae, "ellips_height": pbe, "ellips_order": ce, "ellips_shift": pls,
            "passes": [
                {"obstacle": getattr(p.obstacle, "label", str(p.obstacle)), "load": p.load, "deflection": p.deflection,
                 "position": p.position.tolist(), "force_x": p.force_x.tolist(), "force_z": p.force_z.tolist(),
                 "model_force_x": self.model(p)[:, 0].tolist(), "model_force_z": self.model(p)[:, 1].tolist(),
                 "rms_relative": self.rms(p), "rms_relative_quadratic": self.rms_rigid(p)}
                for p in self.passes
            ],
        }  # fmt: skip


def envelope_test(
    tire: Tire,
    loads: Any,
    *,
    footprint: FootprintTest,
    c1: float,
    c2: float,
    obstacles: Any = None,
    points: int = PASS_POINTS,
    **contact: Any,
) -> EnvelopeTest:
    """Quasi-static passes of ``obstacles`` (default :func:`default_obstacles`) at each load [N], and the fit.

    ``footprint`` gives the half contact length per load and, through its sweep, the measured vertical
    characteristic; (c1, c2) the .tir's quadratic F = c1 δ + c2 δ²;
    ``contact`` are solve_contact's options (harmonics, grid_points, rim_radius, method).

    Raises
    ------
    ParameterError
        No loads or a load <= 0 (and as :func:`~ringtire.contact.solve_contact`).
    """
    from scipy.optimize import least_squares

    values = np.atleast_1d(np.asarray(loads, dtype=float))
    if values.size == 0 or not np.all(values > 0):
        raise ParameterError(f"loads = {loads!r} N: the envelope test needs one or more loads > 0")
    obstacles = tuple(default_obstacles(tire) if obstacles is None else obstacles)
    options = {k: v for k, v in contact.items() if k not in ("deflection", "load")}
    span = PASS_SPAN * tire.outer_radius
    x = np.linspace(-span, span, points)
    passes = []
    for load in values:
        delta = solve_contact(tire, None, load=float(load), **options).deflection
        a = float(footprint.half_length(load))
        for obstacle in obstacles:
            forces = np.array([r.force for r in cleat_pass(tire, obstacle, x, deflection=delta, **options)])
            passes.append(EnvelopePass(obstacle=obstacle, load=float(load), deflection=delta, position=x,
                                       force_x=forces[:, 0], force_z=forces[:, 1], half_length=a))  # fmt: skip
    sweep = footprint.sweep
    curve = {"curve_deflection": np.concatenate([[0.0], sweep.deflection]),
             "curve_force": np.concatenate([[0.0], sweep.force])}  # fmt: skip
    test = EnvelopeTest(passes=tuple(passes), unloaded_radius=tire.outer_radius, c1=c1, c2=c2, parameters=START,
                        **curve)  # fmt: skip

    def residual(p: NDArray[np.float64]) -> NDArray[np.float64]:
        parts = []
        for q in test.passes:
            model = test.model(q, p)
            parts.append(np.concatenate([model[:, 1] - q.force_z, model[:, 0] - q.force_x]) / np.max(q.force_z))
        return np.concatenate(parts)

    fit = least_squares(residual, np.array(START), bounds=BOUNDS, x_scale=np.array(START), diff_step=1e-4)
    return dataclasses.replace(test, parameters=tuple(float(v) for v in fit.x))
