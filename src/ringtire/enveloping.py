"""The tandem two-cam enveloping model (effective road) of MF-Swift, docs/model.md §22.6.

A road's short obstacles are felt by a tire through its contact patch: the tire envelops them. The
two-cam model [Schmeitz2004] replaces the road by an effective plane from two elliptical cams, a front and a
rear one, spaced l_s apart and centred at x ± l_s/2 about the contact centre x. Each cam has the contour
(|u|/a_e)^c_e + (z/b_e)^c_e = 1 and rests on the road profile η: its lowest point stands at

    z_cam(x_c) = max over |ξ − x_c| < a_e of [ η(ξ) + b_e (1 − (|ξ − x_c|/a_e)^c_e)^(1/c_e) ] − b_e,

and the effective road is the mean height w_eff = (z_f + z_r)/2 with the slope β = (z_f − z_r)/l_s. The
.tir parameters are ELLIPS_LENGTH = a_e/R0, ELLIPS_HEIGHT = b_e/R0, ELLIPS_ORDER = c_e and ELLIPS_SHIFT =
l_s/a, with a the half contact length at the current load ([TNO2013]; [Pacejka2012] Sec. 10.2).

The maximum over ξ is taken on a uniform grid of :data:`CAM_SAMPLES` points across the cam plus the road's
breakpoints (the edges of a cleat or a step), so that sharp corners are not missed.

References
----------
.. [Schmeitz2004] A. J. C. Schmeitz, A semi-empirical three-dimensional model of the pneumatic tyre rolling
   over arbitrarily uneven road surfaces, PhD diss., TU Delft, 2004.
.. [Pacejka2012] H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012.
.. [TNO2013] MF-Tyre/MF-Swift 6.2 Equation Manual, TNO Automotive / TASS, Helmond, 2013.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .jit import njit
from .params import spec, validate

__all__ = ["TwoCam", "CAM_SAMPLES", "cam_maximum"]

#: Points of the uniform grid across a cam (its length 2 a_e; ~0.3 mm apart for a_e = 0.3 m).
CAM_SAMPLES = 2001


@dataclass(frozen=True, kw_only=True)
class TwoCam:
    """Two elliptical cams: semi-axes ``half_length`` a_e and ``height`` b_e [m], exponent ``order`` c_e and
    the spacing l_s [m] of their centres."""

    half_length: float = field(metadata=spec("m", gt=0, symbol="a_e"))
    height: float = field(metadata=spec("m", gt=0, symbol="b_e"))
    order: float = field(metadata=spec("-", ge=1, symbol="c_e"))
    spacing: float = field(metadata=spec("m", ge=0, symbol="l_s"))

    def __post_init__(self) -> None:
        validate(self)

    def contour(self, u: ArrayLike) -> NDArray[np.float64]:
        """Height of the cam's lower contour above its lowest point at offset u [m] (inf outside |u| < a_e)."""
        s = np.abs(np.asarray(u, dtype=float)) / self.half_length
        inside = s < 1
        lift = self.height * (1 - (1 - np.minimum(s, 1) ** self.order) ** (1 / self.order))
        return np.where(inside, lift, np.inf)

    def cam_heights(self, road: Any, centres: ArrayLike, *, samples: int = CAM_SAMPLES) -> NDArray[np.float64]:
        """The height z_cam [m] of the lowest point of a cam resting on ``road`` at each centre x_c [m], on
        ``samples`` points across the cam (odd: the centre is one) and the road's breakpoints (the maximum by
        the compiled :func:`cam_maximum`)."""
        xc = np.atleast_1d(np.asarray(centres, dtype=float))
        s = np.linspace(-1.0, 1.0, samples | 1)[1:-1] * self.half_length
        grid = road.elevation(xc[:, None] + s[None, :])  # (k, S)
        pts = np.empty(0)
        hints = getattr(road, "breakpoints", None)
        if hints is not None:
            bp = np.asarray(hints(xc.min() - self.half_length, xc.max() + self.half_length), dtype=float)
            pts = np.concatenate([bp - 1e-9, bp, bp + 1e-9])  # both sides of a jump
        eta = road.elevation(pts) if pts.size else np.empty(0)
        return cam_maximum(xc, np.ascontiguousarray(grid, dtype=float), np.asarray(self.contour(s), dtype=float),
                           pts, np.asarray(eta, dtype=float), self.half_length, self.height, self.order)  # fmt: skip

    def effective(
        self, road: Any, x: ArrayLike, *, samples: int = CAM_SAMPLES
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(w_eff, β) at contact centres x [m]: the mean height [m] and the slope [-] of the two cams."""
        xx = np.atleast_1d(np.asarray(x, dtype=float))
        half = 0.5 * self.spacing
        front, rear = np.split(self.cam_heights(road, np.concatenate([xx + half, xx - half]), samples=samples), 2)
        slope = (front - rear) / self.spacing if self.spacing > 0 else np.zeros_like(xx)
        return 0.5 * (front + rear), slope


@njit(cache=True)
def cam_maximum(centres, grid, lift, points, eta, half_length, height, order):
    """max over ξ of η(ξ) − lift(ξ − x_c) per centre: on the grid (``grid`` (k, S) the road at x_c + s_j,
    ``lift`` (S,) the contour there) and at the road's ``points`` (heights ``eta``), the contour
    b_e (1 − (1 − (|u|/a_e)^c_e)^(1/c_e)) for |u| < a_e (:meth:`TwoCam.contour`)."""
    out = np.empty(centres.size)
    for i in range(centres.size):
        best = -np.inf
        for j in range(lift.size):
            best = max(best, grid[i, j] - lift[j])
        for p in range(points.size):
            r = abs(points[p] - centres[i]) / half_length
            if r < 1.0:
                best = max(best, eta[p] - height * (1.0 - (1.0 - r**order) ** (1.0 / order)))
        out[i] = best
    return out
