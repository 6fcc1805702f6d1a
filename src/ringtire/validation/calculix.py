"""Plane-stress finite-element model of the ring on its foundation, solved with CalculiX.

An independent check of the static ring solution of Wang (2015) Sec. 2.4 (linear foundation) and
Sec. 2.4.2 (collapsible / tensionless foundation). The ring is meshed as a 2-D continuum, so none of
the ring model's kinematic assumptions (plane sections, ε_rr = 0, shear factor, thin or exact section
constants) is built in; what the two models share is only the physics: a cylindrically orthotropic
ring (E_r, E_θ, G, all Poisson ratios zero), springs at the inner edge with stiffness per radian
K_r, K_θ in fixed radial and tangential directions, and loads given as force per radian.

FE model (see ``tests/data/fe/README.md`` for the choices and the mesh study):

* **Mesh.** ``n_circ`` × ``n_layers`` quadratic serendipity quads (``CPS8R`` by default, or ``CPS8``) on the exact
  annulus R ± h/2, thickness = ring width b. Node rows lie at r_i = R − h/2 + i h/(2 n_layers); with an
  even ``n_layers`` row i = n_layers is the centroid line r = R. Row i = 0 (inner) and every element
  boundary row carry 2 ``n_circ`` nodes at angles θ_j = −π + jπ/n_circ (θ = 0 is a node).
* **Material.** ``*ELASTIC, TYPE=ORTHO`` in ``*ORIENTATION, SYSTEM=CYLINDRICAL`` about the z axis
  (local 1 = radial, 2 = hoop, 3 = axial): D1111 = E_r, D2222 = E_θ, D1212 = G, no Poisson coupling.
* **Foundation.** At inner-surface nodes a radial ``SPRINGA`` "spoke" to a fixed hub node at the
  centre, and a tangential ``SPRING2`` to a fixed ground node at the same place in the hoop direction
  of the cylindrical orientation. The directions are those of the undeformed ring, e_r(θ_s) and
  e_θ(θ_s), as the ring model assumes (a spoke turns by u_θ/(R − h/2), negligible here). A spring has
  stiffness K w_s with the angular weight w_s of its node: by default springs sit at every inner node
  with the consistent (row-sum lumped) weights of the quadratic edge, Δ/3 at element corners and 2Δ/3 at mid-sides
  (Δ = 2π/n_circ; Simpson's rule), which reproduces a uniform foundation exactly; ``n_springs`` equally
  spaced springs get w_s = 2π/n_springs (trapezoid rule). A unilateral radial spring has a
  force-elongation table (``*SPRING, NONLINEAR``) with the two slopes of the foundation law
  (:mod:`ringtire.engine.laws`): K_r w_s where full, its retained fraction where reduced. Why
  ``SPRINGA`` and not ``SPRING2`` for it: in CalculiX 2.20 the tangent of a nonlinear SPRING1/SPRING2
  is looked up at an elongation that is never computed (``springstiff_n2f.f``), so Newton degrades to a
  fixed-point iteration with the active-spring slope; SPRINGA computes its elongation and gets the
  exact tangent.
* **Rigid rotation.** With K_θ = 0 the rotation is free; tangential springs of
  :data:`~ringtire.validation.ccx.ROTATION_PIN_RATIO` × K_r pin it (they change nothing else measurably), and loads with a net
  torque are refused then, as in the ring model (docs/model.md §4).
* **Loads.** Consistent nodal forces of the force density along the loaded node row (quadratic edge
  shape functions, Gauss quadrature), as ``*CLOAD`` in x, y; a :class:`~ringtire.loads.PointLoad` goes
  to the nearest node.
* **Step.** Linear foundation: a linear ``*STATIC`` step. Unilateral: a ``NLGEOM`` static step (the
  only way CalculiX 2.20 iterates on nonlinear springs). So that geometric nonlinearity cannot enter,
  every stiffness (E_r, E_θ, G, K_r, K_θ) is multiplied by 1/:data:`~ringtire.validation.ccx.DISPLACEMENT_SCALE` and u0 by
  DISPLACEMENT_SCALE: the forces are unchanged and the displacements, which are divided back, are
  10⁴ times smaller. The small-deformation problem, unilateral springs included, is exactly invariant
  under this change of units. (Scaling the loads down instead makes CalculiX's absolute "zero residual"
  test stop Newton early, at ~1e-5 relative equilibrium.) The linear step uses the same scaling.

Coordinates: CalculiX works in the x-y plane; its y is the ring model's z (docs/model.md §0), so that
e_r(θ) = (sin θ, −cos θ) and e_θ(θ) = (cos θ, sin θ) hold unchanged.

References: [Wang2015]_ and [Dhondt]_, listed in :mod:`ringtire.validation`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Unpack

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import ParameterError
from ..loads import Load
from ..params import Tire
from ..solvers.results import collapsed_arcs
from . import ccx
from .ccx import CalculixError, NodeRow, fmt, lines

__all__ = ["CalculixError", "FEStaticResult", "NodeRow", "solve_static_fe", "ELEMENTS", "RunRecord", "run_record"]

FloatArray = NDArray[np.float64]

#: Supported plane-stress elements: 8-node serendipity quads, full (3×3) or reduced (2×2) integration.
ELEMENTS = ("CPS8", "CPS8R")

#: Net torque of the loads, relative to |F| R, above which K_θ = 0 is refused (rotation unrestrained).
TORQUE_TOLERANCE = 1e-9


# --------------------------------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False, kw_only=True)
class RunRecord:
    """What an FE result records of its CalculiX run (filled by :func:`run_record`).

    Attributes
    ----------
    iterations
        Newton iterations CalculiX needed (0 for a linear step; over the whole step for a time response).
    wall_time
        CalculiX wall-clock time [s].
    ccx_version
        Version string CalculiX printed, e.g. ``"2.20"``.
    workdir
        Directory holding the CalculiX files (``ring.inp``, ``ring.dat``, ...), or None if it was a
        temporary directory that has been removed.
    """

    iterations: int
    wall_time: float
    ccx_version: str
    workdir: str | None


@dataclass(frozen=True, eq=False)
class FEStaticResult(RunRecord):
    """Static FE solution of the ring on its foundation (see the module docstring for the model), with the
    :class:`RunRecord` of its CalculiX run.

    Attributes
    ----------
    tire, loads
        The model and loads that were solved.
    element, n_circ, n_layers
        Element type and mesh: elements around the ring and through its thickness.
    centroid, inner, outer
        Node rows at r = R, R − h/2 and R + h/2.
    spring_theta
        (s,) angles of the spring nodes on the inner surface [rad].
    spring_weight
        (s,) angular weight of each spring node [rad]: its springs have stiffness K_r w_s, K_θ w_s.
    spring_force
        (s, 2) force (radial, tangential) each spring pair exerts on the ring relative to the reference
        state [N], as CalculiX reports it (reactions of the hub and ground nodes).
    spring_tension
        (s,) total radial spring tension [N], K_r (w + u0) w_s where full and the foundation law's retained
        fraction of it where reduced (0 where collapsed or slack), from ``spring_force`` and the pre-load
        K_r u0 w_s of the reference state.
    deformation
        (s,) radial foundation deformation w(R − h/2) + u0 at the springs [m].
    collapsed
        (s,) True where the foundation law reduces the radial spring (collapsed or slack), judged from
        ``deformation``; always False for a linear foundation.
    hub_force
        Force (F_x, F_z) the foundation exerts on the hub = −Σ spring forces [N] (docs/model.md §7).
    load_resultant
        Resultant (F_x, F_z) of the nodal forces applied to the mesh [N].
    """

    tire: Tire
    loads: tuple[Any, ...]
    element: str
    n_circ: int
    n_layers: int
    centroid: NodeRow
    inner: NodeRow
    outer: NodeRow
    spring_theta: FloatArray
    spring_weight: FloatArray
    spring_force: FloatArray
    spring_tension: FloatArray
    deformation: FloatArray
    collapsed: NDArray[np.bool_]
    hub_force: tuple[float, float]
    load_resultant: tuple[float, float]

    @property
    def theta(self) -> FloatArray:
        """Angles of the centroid-row nodes [rad]."""
        return self.centroid.theta

    def displacement(self, theta: ArrayLike) -> FloatArray:
        """Centroid (u_r, u_θ) at ``theta`` by periodic linear interpolation, (len(theta), 2) [m]."""
        return self.centroid.interpolate(theta)

    @property
    def collapsed_arcs(self) -> list[list[float]]:
        """Arcs [start, end] [rad] of collapsed springs, edges interpolated linearly between springs.

        Same convention as :attr:`ringtire.solvers.results.StaticResult.collapsed_arcs`: start in
        [−π, π), end = start + length.
        """
        if not self.tire.foundation.unilateral:
            return []
        return collapsed_arcs(self.collapsed, self.deformation, self.spring_theta)

    @property
    def equilibrium_error(self) -> float:
        """|hub force − load resultant| / |load resultant| (dimensionless)."""
        return force_mismatch(self.hub_force, self.load_resultant)

    @property
    def complementarity_error(self) -> float:
        """Largest departure of a reduced spring's tension from the foundation law, relative to the largest
        |tension| (dimensionless): |tension| itself for a law that retains nothing."""
        if not self.collapsed.any():
            return 0.0
        fnd = self.tire.foundation
        law = fnd.law.force(fnd.k_r * self.spring_weight, self.deformation)
        scale = max(np.abs(self.spring_tension).max(), np.finfo(float).tiny)
        return float(np.abs(self.spring_tension - law)[self.collapsed].max() / scale)


def run_record(run: ccx.Run, iterations: int | None = None) -> dict[str, Any]:
    """The :class:`RunRecord` fields of ``run`` as keyword arguments of a result: ``iterations`` (default the
    Newton iterations CalculiX printed), ``wall_time``, ``ccx_version`` and ``workdir``."""
    return {
        "iterations": run.iterations if iterations is None else iterations,
        "wall_time": run.wall_time,
        "ccx_version": run.version,
        "workdir": run.workdir,
    }


def force_mismatch(force: tuple[float, float], reference: tuple[float, float]) -> float:
    """|force − reference| / |reference| (dimensionless; |reference| floored at the smallest float)."""
    f, ref = np.array(force), np.array(reference)
    return float(np.linalg.norm(f - ref) / max(np.linalg.norm(ref), np.finfo(float).tiny))


def hub_force(reaction: FloatArray) -> tuple[float, float]:
    """(F_x, F_z) [N] the foundation exerts on the hub: −Σ of the spring reactions ``reaction`` (s, 2) at the
    hub and ground nodes (docs/model.md §7)."""
    hub = -reaction.sum(axis=0)
    return float(hub[0]), float(hub[1])


def spring_states(fnd: Any, u_r: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The radial deformation w + u0 [m] of the foundation's springs, from the ring's ``u_r`` [m] at their nodes,
    and where the foundation law reduces them (collapsed or slack; nowhere for a linear foundation)."""
    deformation = u_r + fnd.pre_deformation
    return deformation, fnd.law.reduced(deformation) if fnd.unilateral else np.zeros(deformation.size, dtype=bool)


# ----------------------------------------------------------------------------------------------- model
def nodal_loads(loads: Sequence[Load], mesh: ccx.Mesh, n_layers: int) -> dict[int, FloatArray]:
    """Summed consistent nodal forces {node: (F_x, F_y)} [N] of all loads, each on its node row."""
    total: dict[int, FloatArray] = {}
    for load in loads:
        if not isinstance(load, Load):
            raise ParameterError(f"loads: {load!r} is not a load (GaussianLoad, PointLoad, DistributedLoad)")
        ccx.add_forces(total, mesh.row(ccx.edge_row(load, 2 * n_layers)), ccx.row_forces(load, mesh.theta, order=2))
    return total


def spring_layout(mesh: ccx.Mesh, n_springs: int | None) -> tuple[NDArray[np.int64], FloatArray]:
    """Angle indices (s,) of the spring nodes on the inner row and their angular weights (s,) [rad].

    All inner nodes (``n_springs`` None): consistent lumped weights of the quadratic edge, Δ/3 at the
    element corners (even index) and 2Δ/3 at the mid-sides. Otherwise every k-th node, weight 2π/s.
    """
    n_inner = mesh.theta.size
    if n_springs is None:
        cols = np.arange(n_inner)
        span = 4 * np.pi / n_inner  # Δ, one element
        return cols, np.where(cols % 2 == 0, span / 3, 2 * span / 3)
    if not (isinstance(n_springs, int) and n_springs >= 8 and n_inner % n_springs == 0):
        raise ParameterError(f"n_springs = {n_springs!r}: must be an integer >= 8 dividing the {n_inner} inner nodes")
    return np.arange(0, n_inner, n_inner // n_springs), np.full(n_springs, 2 * np.pi / n_springs)


def support_nodes(mesh: ccx.Mesh, n_springs: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Node numbers of the hub nodes (radial springs) and ground nodes (tangential springs)."""
    hub = mesh.n_nodes + 1 + np.arange(n_springs)
    return hub, hub + n_springs


def foundation_springs(
    tire: Tire, mesh: ccx.Mesh, spring_nodes: NDArray[np.int64], spring_weights: FloatArray, *, scale: float
) -> tuple[list[str], list[str]]:
    """The *ELEMENT cards (:func:`~ringtire.validation.ccx.spring_elements`) and the *SPRING cards
    (:func:`~ringtire.validation.ccx.spring_cards`, in the units of ``scale``) of the foundation's springs at
    ``spring_nodes`` with angular weights ``spring_weights`` [rad], one set pair per distinct weight: their far
    nodes those of :func:`support_nodes`, the radial elements numbered after the elements of ``mesh``, the
    tangential ones after them."""
    n_springs = spring_nodes.size
    hub, ground = support_nodes(mesh, n_springs)
    radial_el = mesh.connectivity.shape[0] + 1 + np.arange(n_springs)
    weights, group = np.unique(np.round(spring_weights, 15), return_inverse=True)
    elements = ccx.spring_elements(group, radial_el, radial_el + n_springs, spring_nodes, hub, ground)
    fnd, radius = tire.foundation, tire.ring.radius
    cards = [card for g, weight in enumerate(weights) for card in ccx.spring_cards(fnd, str(g), weight, scale, radius)]
    return elements, cards


def plane_model(
    tire: Tire,
    mesh: ccx.Mesh,
    spring_nodes: NDArray[np.int64],
    spring_weights: FloatArray,
    *,
    element: str,
    scale: float,
) -> list[str]:
    """The model cards of the deck, up to the boundary conditions: nodes, elements, materials, springs.

    Nodes 1..n are the ring; then one hub node per radial spring (at the origin: the spring is a spoke
    along −e_r) and one ground node per tangential spring (at its ring node).
    """
    ring, fnd = tire.ring, tire.foundation
    hub, ground = support_nodes(mesh, spring_nodes.size)
    n_el = mesh.connectivity.shape[0]
    springs, spring_cards = foundation_springs(tire, mesh, spring_nodes, spring_weights, scale=scale)
    out = ["*HEADING", f"ringtire FE cross-check: {element} ring {n_el} elements, {fnd.kind} foundation"]
    out += ccx.plane_nodes(mesh.coordinates(), hub, ground, spring_nodes)
    out += [f"*ELEMENT, TYPE={element}, ELSET=ERING"]
    out += lines([(e + 1, *c) for e, c in enumerate(mesh.connectivity)])
    out += springs
    out += ccx.ring_material(ring, scale)
    out += ["*SOLID SECTION, ELSET=ERING, MATERIAL=RING, ORIENTATION=CYL", fmt(ring.width)]
    return out + spring_cards


def write_deck(
    tire: Tire,
    mesh: ccx.Mesh,
    spring_nodes: NDArray[np.int64],
    spring_weights: FloatArray,
    nodal_forces: dict[int, FloatArray],
    *,
    element: str,
    scale: float,
) -> str:
    """The CalculiX input deck of the static model (see the module docstring), in units where
    displacements are ``scale`` times the physical ones (stiffnesses / scale, forces unchanged); the hub
    and ground nodes are fixed."""
    out = plane_model(tire, mesh, spring_nodes, spring_weights, element=element, scale=scale)
    out += ccx.FIXED_SUPPORTS
    if tire.foundation.unilateral:
        out += ["*STEP, NLGEOM, INC=1000", "*STATIC", "1., 1., 1e-6, 1.", *ccx.field_controls()]
    else:
        out += ["*STEP", "*STATIC"]
    return "\n".join([*out, *ccx.end_static_step(nodal_forces), ""])


# ------------------------------------------------------------------------------------------------ solve
def solve_static_fe(
    tire: Tire,
    loads: Sequence[Load] | Load,
    *,
    n_circ: int = 360,
    n_layers: int = 4,
    n_springs: int | None = None,
    element: str = "CPS8R",
    **options: Unpack[ccx.RunOptions],
) -> FEStaticResult:
    """Solve the static ring problem with a plane-stress CalculiX model.

    Parameters
    ----------
    tire
        Ring and foundation. ``ring.E_r`` defaults to ``E_theta`` when None (it drops out of the ring
        model, but the continuum needs it).
    loads
        One load or a sequence of loads (:mod:`ringtire.loads`), at their edges (``"centroid"`` loads
        act on the node row at r = R).
    n_circ
        Elements around the circumference.
    n_layers
        Elements through the thickness; even, so that a node row lies on the centroid line.
    n_springs
        Number of equally spaced spring pairs on the inner surface; must divide the 2 ``n_circ`` inner
        nodes. Default: one at every inner node.
    element
        ``"CPS8R"`` (default, reduced 2×2 integration: converges faster in the mesh study of
        ``tests/data/fe/README.md``) or ``"CPS8"`` (full 3×3 integration).
    **options
        ``ccx``, ``workdir``, ``keep``: how CalculiX runs (:class:`~ringtire.validation.ccx.RunOptions`).

    Returns
    -------
    FEStaticResult

    Raises
    ------
    ParameterError
        For a bad mesh request, a free ring, or a net torque without tangential foundation.
    CalculixError
        If ``ccx`` is not found, fails or does not converge (with the tail of its output).
    """
    loads = tuple(loads) if isinstance(loads, Sequence) else (loads,)
    ring, fnd = tire.ring, tire.foundation
    if element not in ELEMENTS:
        raise ParameterError(f"element = {element!r}: must be one of {', '.join(map(repr, ELEMENTS))}")
    ccx.check_mesh(tire, n_circ, n_layers)
    mesh = ccx.build_mesh(ring.radius, ring.thickness, n_circ, n_layers)
    spring_cols, spring_weights = spring_layout(mesh, n_springs)
    spring_nodes = mesh.row(0)[spring_cols]
    spring_theta = mesh.theta[spring_cols]
    nodal = nodal_loads(loads, mesh, n_layers)
    applied = _check_torque(tire, mesh, nodal)
    scale = ccx.DISPLACEMENT_SCALE
    deck = write_deck(tire, mesh, spring_nodes, spring_weights, nodal, element=element, scale=scale)
    run = ccx.run_ccx(deck, **options)

    blocks = ccx.parse_dat(run.dat)
    hub, ground = support_nodes(mesh, spring_nodes.size)
    reaction = ccx.support_reactions(blocks, hub, ground)
    inner = ccx.node_row(blocks, mesh, 0, scale)
    # The reaction of a support node is the force its spring exerts on the ring node.
    spring_force = ccx.xy_to_polar(reaction, spring_theta)
    preload = fnd.k_r * fnd.pre_deformation * spring_weights
    deformation, collapsed = spring_states(fnd, inner.u_r[spring_cols])
    return FEStaticResult(
        tire=tire,
        loads=loads,
        element=element,
        n_circ=n_circ,
        n_layers=n_layers,
        centroid=ccx.node_row(blocks, mesh, n_layers, scale),
        inner=inner,
        outer=ccx.node_row(blocks, mesh, 2 * n_layers, scale),
        spring_theta=spring_theta,
        spring_weight=spring_weights,
        spring_force=spring_force,
        spring_tension=preload - spring_force[:, 0],
        deformation=deformation,
        collapsed=collapsed,
        hub_force=hub_force(reaction),
        load_resultant=(float(applied[0]), float(applied[1])),
        **run_record(run),
    )


def _check_torque(tire: Tire, mesh: ccx.Mesh, nodal: dict[int, FloatArray]) -> FloatArray:
    """The resultant (F_x, F_y) [N] of the nodal forces, after refusing a net torque on a ring whose
    rotation only the pin springs hold (K_θ = 0)."""
    xy = mesh.coordinates()
    applied = np.sum(list(nodal.values()), axis=0) if nodal else np.zeros(2)
    torque = sum(xy[n - 1, 0] * f[1] - xy[n - 1, 1] * f[0] for n, f in nodal.items())
    limit = TORQUE_TOLERANCE * max(np.linalg.norm(applied), 1.0) * tire.ring.radius
    if tire.foundation.k_theta == 0 and abs(torque) > limit:
        raise ParameterError(
            f"loads: net torque {torque:.4g} N m with Foundation.k_theta = 0 leaves the rigid rotation "
            "unrestrained (docs/model.md §4)"
        )
    return applied
