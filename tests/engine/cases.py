"""Runs through every compiled routine of the engine, for the interpreted-against-compiled comparison.

``python cases.py OUT.npz`` writes the results of :func:`run_all`; ``test_kernels.py`` runs it once with
``NUMBA_DISABLE_JIT=1`` (the same source, interpreted by numpy) and compares with the compiled run.
"""

from __future__ import annotations

import sys

import numpy as np

import ringtire as rt
from ringtire.contact import solve_contact
from ringtire.excitations import Constant, Forcing, HalfSine
from ringtire.model.rotating import Rotation
from ringtire.params import Tread
from ringtire.roads import Cleat
from ringtire.solvers.dynamic import RoadContact, solve_dynamic

RING = rt.Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=2.0e9, G=7.7e8, density=1100.0)
PULSE = Forcing(rt.GaussianLoad(radial=-3000.0, sigma=0.02), HalfSine(duration=0.01))
TREAD = Tread(thickness=0.01, modulus=1.0e7)
CLEAT = Cleat(shape="rectangular", height=0.01, width=0.02)
LOAD = rt.GaussianLoad(radial=-1000.0, sigma=0.02)


def tire(tread: bool = False, **foundation: float | str) -> rt.Tire:
    return rt.Tire(ring=RING, foundation=rt.Foundation(k_r=1e5, **foundation), tread=TREAD if tread else None)


def roll(
    t: rt.Tire, speed: float, *, dt: float = 4e-4, t_end: float = 0.03, deflection: float = 0.02, harmonics: int = 32
):
    """A cleat pass at ``speed`` [m/s] in the space-fixed frame."""
    return solve_dynamic(
        t,
        Forcing((), Constant(value=0.0)),
        t_end=t_end,
        dt=dt,
        harmonics=harmonics,
        initial="static",
        rotation=Rotation(speed=-speed / (t.outer_radius - deflection)),
        contact=RoadContact(road=CLEAT, deflection=deflection, travel_speed=speed, start=0.15),
        outputs=[0.2],
    )


def dynamic_arrays(res) -> dict[str, np.ndarray]:
    out = {"hub": res.hub_force, "u": res.displacements, "its": res.iterations, "x": res.final_state[0]}
    if res.collapsed is not None:
        out["chi"] = res.collapsed
    if res.road_force is not None:
        out["road"] = res.road_force
        out["p"] = res.contact_pressure
    return out


def run_all() -> dict[str, np.ndarray]:
    """Every driver over the compiled routines, small: statics (dense, CG and compensation), contact, Newmark
    steps on the unilateral foundation (both methods; a damped case with cycling steps), rolling contact."""
    arrays: dict[str, np.ndarray] = {}
    for method in ("active-set", "compensation"):
        for n in (16, 50):  # small sets by Cholesky, large by conjugate gradients
            res = rt.solve_static(tire(kind="collapsible"), LOAD, harmonics=n, method=method)
            arrays[f"static-{method}-{n}"] = res.coeffs
            arrays[f"static-{method}-{n}-springs"] = res.spring_force()
            arrays[f"static-{method}-{n}-hub"] = np.array(res.hub_force)
        res = rt.solve_static(tire(kind="tensionless", pre_deformation=-1e-3), LOAD, harmonics=16, method=method)
        arrays[f"static-tensionless-{method}"] = res.coeffs
        for c_r, t_end in ((5.0, 0.02), (200.0, 0.03)):
            res = solve_dynamic(
                tire(kind="collapsible", c_r=c_r), PULSE, t_end=t_end, dt=2e-4, harmonics=16, method=method
            )
            arrays.update({f"dyn-{method}-{c_r}-{k}": v for k, v in dynamic_arrays(res).items()})
    res = solve_contact(tire(tread=True, kind="collapsible"), deflection=0.02, harmonics=24)
    arrays["contact"] = res.pressure_force
    for kind in ("linear", "collapsible"):
        res = roll(tire(tread=True, kind=kind, c_r=36.0), 60 / 3.6)
        arrays.update({f"roll-{kind}-{k}": v for k, v in dynamic_arrays(res).items()})
    return arrays


if __name__ == "__main__":
    np.savez(sys.argv[1], **run_all())
