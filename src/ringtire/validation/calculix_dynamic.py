"""Finite-element pulse response of the ring on its foundation, with CalculiX.

An independent check of the forced response by Newmark with the linear or collapsible foundation inside
each step (Sec. 3.4) of the ring model. As in :mod:`ringtire.validation.calculix`, the
ring is a continuum (ν = 0, cylindrical orthotropy E_r, E_θ, G), the foundation is discrete springs at the
inner-surface nodes in the fixed directions e_r(θ_s), e_θ(θ_s), and loads are consistent nodal forces of
the force per radian. The natural frequencies are :mod:`ringtire.validation.calculix_modal`.

The model (see ``tests/data/fe/dynamic/README.md`` for the choices, the convergence study and the
measured agreement):

* **Time response** (:func:`solve_dynamic_fe`): a *3-D* ring, one ``C3D8I`` element (8-node brick with
  incompatible modes) across the width b, u_z = 0 at every node, springs and nodal forces split equally
  between the two faces z = 0 and z = b. With ν = 0 and a linear interpolation in z this is exactly the
  plane-stress problem (the z-independent field solves the discrete 3-D equations). Why not the 2-D
  elements: in CalculiX 2.20 the 2-D elements are expanded internally into 3-D ones tied by MPCs, and in
  a ``*DYNAMIC`` step the mass of that expansion is wrong (``CPS8R``: a free ring under a constant force
  accelerates at exactly 2 F/m; ``CPS8``: the right total mass, a wrong response), while ``*FREQUENCY``
  gets it right. ``C3D8I`` passes the same rigid-body test (:func:`rigid_body_acceleration_ratio`).
  The step is ``*DYNAMIC, DIRECT, ALPHA=0``: the Hilber-Hughes-Taylor α-method with α = 0 is the
  classical average-acceleration Newmark scheme (β = 1/4, γ = 1/2) of the ring model, with a fixed
  increment Δt. Loads follow an ``*AMPLITUDE`` table of q(t) sampled at the increments (the ring model
  evaluates q at the same times). A unilateral foundation needs an ``NLGEOM`` step (the only one in which
  CalculiX iterates on nonlinear springs) and uses the displacement scaling of the static model
  (:data:`~ringtire.validation.ccx.DISPLACEMENT_SCALE`); the density is scaled with the stiffnesses,
  so that every time scale is unchanged.
* **Damping.** Foundation damping C_Er, C_Eθ becomes linear ``DASHPOTA`` elements parallel to the
  springs (radial: to the hub node; tangential: to a ground node one ring radius away along e_θ(θ_s)).
  A linear dashpot cannot be removed where the spring collapses (the ring model removes C_Er with K_r,
  Sec. 3.4.2), so C_Er > 0 on a unilateral foundation is refused. Ring material damping (C_Rr, C_Rθ) has
  no CalculiX counterpart in a direct-integration step and is refused too.
* **Hub force.** F = −Σ (reaction forces of the hub and ground nodes): each is the force its spring (and
  dashpot) exerts on the ring, docs/model.md §7.

References: [Wang2015]_ and [Dhondt]_, listed in :mod:`ringtire.validation`.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any, Unpack

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ParameterError
from ..excitations import Forcing, as_forcings
from ..loads import Load
from ..params import Tire
from . import ccx
from .calculix import ELEMENTS, RunRecord, run_record
from .calculix_modal import plane_model_with_mass, ring_density
from .ccx import CalculixError, fmt, lines

__all__ = [
    "FEDynamicResult",
    "solve_dynamic_fe",
    "dynamic_deck",
    "rigid_body_acceleration_ratio",
    "DYNAMIC_ELEMENT",
]

FloatArray = NDArray[np.float64]

#: Element of the time-response model (see the module docstring for why not a 2-D element).
DYNAMIC_ELEMENT = "C3D8I"

#: Length of the tangential dashpots, in ring radii (a DASHPOTA acts along the line between its nodes).
DASHPOT_ARM = 1.0

_TOTAL = re.compile(r"total force \(fx,fy,fz\) for set (\S+) and time\s+(\S+)\s*\n\s*(\S+)\s+(\S+)\s+(\S+)")
_VELOCITY = re.compile(r"velocities \(vx,vy,vz\) for set NINNER and time\s+(\S+)")
_DISP = re.compile(r"displacements \(vx,vy,vz\) for set NBOTTOM and time\s+(\S+)\s*\n\s*\d+\s+(\S+)\s+(\S+)")


def _forcing_loads(forcing: Forcing, mesh: ccx.BrickMesh, n_layers: int) -> dict[int, FloatArray]:
    """Consistent nodal forces {node: (F_x, F_y)} of one forcing's loads on linear edges, half on each face [N]."""
    total: dict[int, FloatArray] = {}
    for load in forcing.loads:
        if not isinstance(load, Load):
            raise ParameterError(f"Forcing.loads: {load!r} is not a load (GaussianLoad, PointLoad, DistributedLoad)")
        forces = ccx.row_forces(load, mesh.theta, order=1) / 2
        for face in (0, 1):
            ccx.add_forces(total, mesh.ids[face, ccx.edge_row(load, n_layers)], forces)
    return total


# ------------------------------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class FEDynamicResult(RunRecord):
    """FE time response (see the module docstring for the model), with the
    :class:`~ringtire.validation.calculix.RunRecord` of its CalculiX run (its Newton iterations over the
    whole step, from CalculiX's .sta file).

    Attributes
    ----------
    tire, forcings
        The model and excitation.
    n_circ, n_layers
        C3D8I mesh: elements around and through the thickness (one across the width).
    dt, alpha
        Time increment [s] and the α of CalculiX's α-method (0: average-acceleration Newmark).
    t
        (steps+1,) times [s], t[0] = 0 (the state at rest).
    hub_force
        (steps+1, 2) force (F_x, F_z) of the foundation on the hub [N], docs/model.md §7.
    u_r_bottom
        (steps+1,) radial displacement of the centroid node at θ = 0 [m].
    """

    tire: Tire
    forcings: tuple[Forcing, ...]
    n_circ: int
    n_layers: int
    dt: float
    alpha: float
    t: FloatArray
    hub_force: FloatArray
    u_r_bottom: FloatArray


# -------------------------------------------------------------------------------------- time response
def _dynamic_deck(
    tire: Tire,
    forcing: Forcing,
    mesh: ccx.BrickMesh,
    n_layers: int,
    t: FloatArray,
    *,
    alpha: float,
    scale: float,
) -> str:
    """The CalculiX deck of the time response, in units where displacements are ``scale`` × physical."""
    ring, fnd = tire.ring, tire.foundation
    ids = mesh.ids
    n_circ = mesh.theta.size
    z = (0.0, mesh.width)
    r, th = np.meshgrid(mesh.radii, mesh.theta, indexing="ij")
    xy = np.stack([r * np.sin(th), -r * np.cos(th)], axis=-1)  # (rows, cols, 2), docs/model.md §0
    inner = ids[:, 0, :].ravel()  # spring nodes, both faces
    theta_s = np.tile(mesh.theta, 2)
    n_s = inner.size
    base = mesh.n_nodes
    hub = base + 1 + np.arange(n_s)
    ground = hub + n_s
    arm = ground + n_s  # tangential dashpot anchors
    weight = 2 * np.pi / n_circ / 2  # trapezoid weight of a linear edge, half per face
    damped_r, damped_t = fnd.c_r > 0, fnd.c_theta > 0

    out = ["*HEADING", f"ringtire FE dynamics: {DYNAMIC_ELEMENT} ring {n_circ} x {n_layers}, {fnd.kind} foundation"]
    out += ["*NODE, NSET=NRING"]
    out += lines([(ids[f, i, j], *xy[i, j], z[f]) for f in (0, 1) for i in range(ids.shape[1]) for j in range(n_circ)])
    out += ["*NODE, NSET=NHUB", *lines([(g, 0.0, 0.0, zf) for g, zf in zip(hub, np.repeat(z, n_circ), strict=True)])]
    zs = np.repeat(z, n_circ)
    xy_s = np.tile(xy[0], (2, 1))
    out += ["*NODE, NSET=NGROUND", *lines([(g, *p, zf) for g, p, zf in zip(ground, xy_s, zs, strict=True)])]
    if damped_t:
        e_t = np.stack([np.cos(theta_s), np.sin(theta_s)], axis=1)
        anchor = xy_s + DASHPOT_ARM * ring.radius * e_t
        out += ["*NODE, NSET=NARM", *lines([(g, *p, zf) for g, p, zf in zip(arm, anchor, zs, strict=True)])]
    conn = mesh.connectivity()
    n_el = conn.shape[0]
    out += [f"*ELEMENT, TYPE={DYNAMIC_ELEMENT}, ELSET=ERING", *lines([(e + 1, *c) for e, c in enumerate(conn)])]
    el = n_el + 1 + np.arange(n_s)
    out += ["*ELEMENT, TYPE=SPRINGA, ELSET=ER", *lines(list(zip(el, inner, hub, strict=True)))]
    out += ["*ELEMENT, TYPE=SPRING2, ELSET=ET", *lines(list(zip(el + n_s, inner, ground, strict=True)))]
    if damped_r:
        out += ["*ELEMENT, TYPE=DASHPOTA, ELSET=DR", *lines(list(zip(el + 2 * n_s, inner, hub, strict=True)))]
    if damped_t:
        out += ["*ELEMENT, TYPE=DASHPOTA, ELSET=DT", *lines(list(zip(el + 3 * n_s, inner, arm, strict=True)))]
    out += ccx.ring_material(ring, scale)
    out += ["*DENSITY", fmt(ring_density(tire) / scale)]
    out += ["*SOLID SECTION, ELSET=ERING, MATERIAL=RING, ORIENTATION=CYL"]
    out += ccx.spring_cards(fnd, "", weight, scale, ring.radius)
    if damped_r:
        out += ["*DASHPOT, ELSET=DR", "", fmt(fnd.c_r * weight / scale)]
    if damped_t:
        out += ["*DASHPOT, ELSET=DT", "", fmt(fnd.c_theta * weight / scale)]
    q = np.asarray(forcing.q(t), dtype=float)
    out += ["*AMPLITUDE, NAME=Q1", *lines(list(zip(t, q, strict=True)))]
    out += ["*NSET, NSET=NBOTTOM", str(ids[0, n_layers // 2, n_circ // 2])]
    out += ccx.node_set("NINNER", inner)
    out += ["*BOUNDARY", "NRING, 3, 3", "NHUB, 1, 3", "NGROUND, 1, 3"]
    if damped_t:
        out += ["NARM, 1, 3"]
    dt, t_end = float(t[1] - t[0]), float(t[-1])
    header = f"*STEP, NLGEOM, INC={t.size + 10}" if fnd.unilateral else f"*STEP, INC={t.size + 10}"
    out += [header, f"*DYNAMIC, DIRECT, ALPHA={alpha:.6g}", f"{fmt(dt)}, {fmt(t_end)}"]
    if fnd.unilateral:
        out += ccx.field_controls()
    nodal = _forcing_loads(forcing, mesh, n_layers)
    out += ["*CLOAD, AMPLITUDE=Q1"]
    for node, f in sorted(nodal.items()):
        out += lines([(node, 1, f[0]), (node, 2, f[1])])
    supports = ["NHUB", "NGROUND"] + (["NARM"] if damped_t else [])
    for nset in supports:
        out += [f"*NODE PRINT, NSET={nset}, TOTALS=ONLY", "RF"]
    out += ["*NODE PRINT, NSET=NBOTTOM", "U"]
    if damped_r or damped_t:  # CalculiX leaves the dashpot forces out of RF: add them from the velocities
        out += ["*NODE PRINT, NSET=NINNER", "V"]
    out += ["*END STEP", ""]
    return "\n".join(out)


def _prepare(
    tire: Tire, forcings: Forcing | Sequence[Forcing], t_end: float, dt: float, n_circ: int, n_layers: int, alpha: float
) -> tuple[tuple[Forcing, ...], FloatArray, float, str]:
    """Validate the inputs of :func:`solve_dynamic_fe`; return (forcings, times, scale, deck)."""
    forcing_tuple = as_forcings(forcings)
    if len(forcing_tuple) != 1:
        raise ParameterError(f"forcings: the FE model takes one Forcing, got {len(forcing_tuple)}")
    ring, fnd = tire.ring, tire.foundation
    ring_density(tire)
    ccx.check_mesh(tire, n_circ, n_layers)
    if ring.damping_r > 0 or ring.damping_theta > 0:
        raise ParameterError("Ring.damping_r/damping_theta > 0: the FE dynamic model has no ring material damping")
    if fnd.unilateral and fnd.c_r > 0:
        raise ParameterError(
            f"Foundation.c_r = {fnd.c_r!r} N s/m/rad on a {fnd.kind} foundation: a linear FE dashpot cannot be "
            "removed where the spring collapses, nor reduced with it (Sec. 3.4.2); use c_r = 0"
        )
    if not (-1 / 3 <= alpha <= 0):
        raise ParameterError(f"alpha = {alpha!r}: must lie in [-1/3, 0] (CalculiX α-method)")
    if not (dt > 0 and t_end >= dt and np.isfinite(t_end)):
        raise ParameterError(f"dt = {dt!r} s, t_end = {t_end!r} s: need 0 < dt <= t_end, finite")
    t = dt * np.arange(int(round(t_end / dt)) + 1)
    scale = ccx.DISPLACEMENT_SCALE if fnd.unilateral else 1.0
    mesh = ccx.build_brick_mesh(ring.radius, ring.thickness, ring.width, n_circ, n_layers)
    deck = _dynamic_deck(tire, forcing_tuple[0], mesh, n_layers, t, alpha=alpha, scale=scale)
    return forcing_tuple, t, scale, deck


def dynamic_deck(tire: Tire, forcings: Forcing | Sequence[Forcing], **problem: Any) -> str:
    """The CalculiX input deck that ``solve_dynamic_fe(tire, forcings, **problem)`` runs, without running it.

    ``problem`` takes the keywords of :func:`solve_dynamic_fe` but its run options, with its defaults
    (``t_end`` and ``dt`` are required): they are stated once, there.
    """
    args = inspect.signature(solve_dynamic_fe).bind(tire, forcings, **problem)
    args.apply_defaults()
    if options := args.arguments.pop("options"):
        raise TypeError(f"dynamic_deck() got unexpected keyword arguments {sorted(options)}")
    return _prepare(**args.arguments)[3]


def solve_dynamic_fe(
    tire: Tire,
    forcings: Forcing | Sequence[Forcing],
    *,
    t_end: float,
    dt: float,
    n_circ: int = 180,
    n_layers: int = 2,
    alpha: float = 0.0,
    **options: Unpack[ccx.RunOptions],
) -> FEDynamicResult:
    """Time response from rest of the C3D8I ring to a forcing, by CalculiX's implicit *DYNAMIC step.

    Parameters
    ----------
    tire
        Ring with a density; undamped ring material; foundation linear or unilateral (C_Er = 0 then).
    forcings
        One :class:`~ringtire.excitations.Forcing` (its loads superposed; CalculiX replaces, rather than
        adds, a second amplitude-scaled load on the same node and direction).
    t_end, dt
        Simulated time and the fixed time increment [s].
    n_circ, n_layers
        Elements around and through the thickness (even, so that a node row lies at r = R). The default
        180 × 2 changes the hub force by < 0.1 % of its peak on refinement (tests/data/fe/dynamic/README.md).
    alpha
        α of the α-method, in [−1/3, 0]; 0 (default) is the average-acceleration Newmark scheme.
    **options
        ``ccx``, ``workdir``, ``keep``: how CalculiX runs (:class:`~ringtire.validation.ccx.RunOptions`).

    Raises
    ------
    ParameterError
        Bad input, or what the FE model cannot represent (see the module docstring).
    CalculixError
        If ``ccx`` is missing, fails or does not converge.
    """
    forcing_tuple, t, scale, deck = _prepare(tire, forcings, t_end, dt, n_circ, n_layers, alpha)
    steps = t.size - 1

    run = ccx.run_ccx(deck, **options)

    hub = np.zeros((steps + 1, 2))
    times: dict[str, list[float]] = {}
    for m in _TOTAL.finditer(run.dat):
        k = int(round(float(m.group(2)) / dt))
        times.setdefault(m.group(1), []).append(k)
        if 0 < k <= steps:
            hub[k] -= (float(m.group(3)), float(m.group(4)))
    u = np.zeros(steps + 1)
    for m in _DISP.finditer(run.dat):
        k = int(round(float(m.group(1)) / dt))
        if 0 < k <= steps:
            u[k] = -float(m.group(3)) / scale  # θ = 0: e_r = (0, −1), so u_r = −u_y
    fnd = tire.foundation
    if fnd.c_r > 0 or fnd.c_theta > 0:
        hub += _dashpot_force(run.dat, tire, n_circ, dt, steps) / scale
    done = {name: len(v) for name, v in times.items()}
    if not done or min(done.values()) != steps:
        raise CalculixError(f"CalculiX printed {done} support-force increments, expected {steps} each")
    iterations = sum(int(line.split()[3]) for line in run.sta.splitlines()[2:] if len(line.split()) >= 7)
    return FEDynamicResult(
        tire=tire,
        forcings=forcing_tuple,
        n_circ=n_circ,
        n_layers=n_layers,
        dt=dt,
        alpha=alpha,
        t=t,
        hub_force=hub,
        u_r_bottom=u,
        **run_record(run, iterations),
    )


def _dashpot_force(dat: str, tire: Tire, n_circ: int, dt: float, steps: int) -> FloatArray:
    """(steps+1, 2) force of the dashpots on the hub: Σ w_s (C_Er u̇_r e_r + C_Eθ u̇_θ e_θ) at the inner nodes.

    CalculiX 2.20 does not include DASHPOTA forces in the reaction forces of a *DYNAMIC step (the FE hub
    RF matches the ring model's stiffness part alone, to 1e-3), so they are summed here from the printed
    velocities of the inner nodes (both faces, weight π/n_circ each; docs/model.md §7).
    """
    fnd = tire.foundation
    theta = np.tile(-np.pi + 2 * np.pi * np.arange(n_circ) / n_circ, 2)
    force = np.zeros((steps + 1, 2))
    for head, values in ccx.printed_blocks(dat, _VELOCITY, 3):
        k = int(round(float(head.group(1)) / dt))
        v = np.array([row[:2] for row in values.values()][: theta.size])
        if v.shape[0] != theta.size or not 0 < k <= steps:
            continue
        polar = ccx.xy_to_polar(v, theta) * np.array([fnd.c_r, fnd.c_theta])
        force[k] = (np.pi / n_circ) * ccx.polar_to_xy(polar, theta).sum(axis=0)
    return force


def rigid_body_acceleration_ratio(
    tire: Tire,
    *,
    element: str = DYNAMIC_ELEMENT,
    n_circ: int = 36,
    n_layers: int = 2,
    **options: Unpack[ccx.RunOptions],
) -> float:
    """a_FE / (F/m) for a free ring (springs of 1e-9 K_r) under a uniform body-fixed force: 1 if the mass is right.

    A CalculiX mass check behind the choice of element (``"C3D8I"`` or the 2-D ``"CPS8R"`` / ``"CPS8"``):
    1000 N in +y spread over the centroid row for 1 ms from rest, mean u_y of that row against F t²/(2m).
    ``options`` (``ccx``, ``workdir``, ``keep``) say how CalculiX runs (:class:`~ringtire.validation.ccx.RunOptions`).
    """
    ring = tire.ring
    density = ring_density(tire)
    loose = replace(
        tire,
        foundation=replace(
            tire.foundation,
            kind="linear",
            k_r_compression=None,
            k_r=1e-9 * max(tire.foundation.k_r, 1.0),
            k_theta=0.0,
            c_r=0.0,
            c_theta=0.0,
        ),
    )
    force, t_end, dt = 1000.0, 1e-3, 1e-4
    area = np.pi * (ring.outer_radius**2 - ring.inner_radius**2)
    if element == DYNAMIC_ELEMENT:  # straight-sided bricks: the annulus of a regular n_circ-gon
        area *= np.sin(2 * np.pi / n_circ) / (2 * np.pi / n_circ)
    mass = density * ring.width * area
    if element == DYNAMIC_ELEMENT:
        mesh = ccx.build_brick_mesh(ring.radius, ring.thickness, ring.width, n_circ, n_layers)
        row = mesh.ids[:, n_layers // 2, :].ravel()
        deck = _dynamic_deck(
            loose, Forcing((), _ConstantOne()), mesh, n_layers, dt * np.arange(11), alpha=0.0, scale=1.0
        )
        deck = deck.replace(
            "*CLOAD, AMPLITUDE=Q1\n", "*CLOAD\n" + "\n".join(f"{n}, 2, {force / row.size:.12e}" for n in row) + "\n"
        )
    elif element in ELEMENTS:
        mesh2, model = plane_model_with_mass(tire, loose, n_circ, n_layers, element=element)
        row = mesh2.row(n_layers)
        deck = "\n".join(
            [
                *model,
                "*STEP, INC=100",
                "*DYNAMIC, DIRECT, ALPHA=0",
                f"{dt}, {t_end}",
                "*CLOAD",
                *(f"{n}, 2, {force / row.size:.12e}" for n in row),
                "*END STEP",
                "",
            ]
        )
    else:
        raise ParameterError(f"element = {element!r}: must be {DYNAMIC_ELEMENT!r} or one of {ELEMENTS}")
    deck = re.sub(r"\*NODE PRINT, NSET=\w+, TOTALS=ONLY\nRF\n", "", deck)
    deck = deck.replace("*STEP", "\n".join(ccx.node_set("NMEAN", row)) + "\n*STEP", 1)
    deck = deck.replace("*END STEP", "*NODE PRINT, NSET=NMEAN\nU\n*END STEP")
    run = ccx.run_ccx(deck, **options)
    u = ccx.node_values(ccx.parse_dat(run.dat), "displacements", "NMEAN", row)
    return float(u[:, 1].mean() / (force * t_end**2 / (2 * mass)))


@dataclass(frozen=True)
class _ConstantOne:
    """q(t) = 1 (a placeholder amplitude for :func:`rigid_body_acceleration_ratio`)."""

    def __call__(self, t: Any) -> FloatArray:
        return np.ones_like(np.asarray(t, dtype=float))

    @property
    def shortest_time_scale(self) -> float:
        return float("inf")
