"""Plane-stress finite-element model of the laminated ring in frictionless contact with a rigid flat road.

An independent check of the road contact of Wang (2015) Ch. 4 (docs/model.md §8), solved with CalculiX: the
ring of :mod:`ringtire.validation.calculix` (2-D continuum, cylindrical orthotropy, spring "spokes" for
the linear or collapsible foundation, the same ×1e4 unit scaling) carries a bonded tread annulus, and a
rigid flat road is pushed up by the axle deflection δ. What the FE model shares with the ring model is
only the physics; the Timoshenko kinematics, the radial direction of the contact pressure and the gap
measured along the undeformed radial ray are not built in.

FE model (``tests/data/fe/contact/README.md`` records the choices, the mesh study and the agreement):

* **Mesh.** One structured mesh of 8-node quads (``CPS8R``) over R − h/2 ≤ r ≤ R_t = R + h/2 + h_t:
  ``n_layers`` element layers in the ring and ``tread_layers`` in the tread, sharing the node row
  r = R + h/2 (the tread is bonded). Circumferentially the elements are graded: size ``fine_angle``
  for |θ| < ``fine_zone``, growing by at most :data:`GROWTH` per element to ``coarse_angle`` elsewhere,
  symmetric about θ = 0 (a node).
* **Ring and foundation.** As in :mod:`ringtire.validation.calculix`: ``*ELASTIC, TYPE=ORTHO`` in a
  cylindrical ``*ORIENTATION``; a ``SPRINGA`` spoke to its own hub node and a ``SPRING2`` hoop spring at
  every inner node, weighted by the consistent (Simpson) weights of the quadratic edges, which here have
  unequal lengths; a force-elongation table for a unilateral law (reduced in compression only).
* **Tread.** Cylindrically orthotropic: radial modulus E_t, hoop modulus and in-plane shear modulus
  ``tread_softness`` × E_t, no Poisson coupling, so that radial fibres are independent springs of
  stiffness E_t/h_t per area (docs/model.md §8). The ring model also lets the tread surface move tangentially
  with the ring's outer edge; a shear-free continuum cannot do that by itself (a frictionless road's
  load has a tangential component P sin θ that only the tread's shear would carry, and with a soft shear
  the fibres tilt freely), so with ``tie_tread`` (default) every tread node's hoop displacement is
  tied by an ``*EQUATION`` to that of the ring's outer-edge node at the same angle. With
  ``tread="isotropic"`` the tread is an isotropic solid (E_t, ``tread_poisson``), untied: a real rubber
  layer, for information.
* **Road contact.** Node-to-node ``GAPUNI`` elements from every tread-surface node with |θ| < ``gap_zone``
  to its own road node: the rigid flat road. The gap is g = c − u_road,y + u_y with clearance
  c = R_t − R_t cos θ (the node's height above the road plane z = −R_t that touches the undeformed tread),
  direction −e_y, and the road nodes are moved up by δ (``*BOUNDARY``, x and z fixed): a frictionless
  flat surface, exact for any displacement of the tread nodes along the road. The penalty stiffness is
  :data:`PENALTY_RATIO` times the tread's stiffness at the node. ``contact="radial"`` instead measures the
  gap along the undeformed ray e_r(θ) with the ring model's clearance (R_t − δ)/cos θ − R_t and fixed road
  nodes: the ring model's contact kinematics, to separate the formulation's radial-pressure assumption
  from everything else. ``*CONTACT PAIR`` is not used (see the README: it needs the real displacements in
  an NLGEOM step, so geometric nonlinearity would enter, and its penalty contact is less exact for a flat
  rigid road than a gap per node).
* **Step.** One ``NLGEOM`` static step (CalculiX 2.20 iterates on gaps and nonlinear springs only there)
  with every stiffness divided by :data:`~ringtire.validation.ccx.DISPLACEMENT_SCALE` and every
  clearance, pre-deformation and δ multiplied by it: the displacements are 1e-4 of the physical ones, so
  the FE solution is the small-displacement one with the exact flat-road gap — the same level of theory as
  the ring model (geometrically linear ring, exact gap geometry). ``displacement_scale=1`` gives the
  geometrically nonlinear solution for comparison.

The road force is the sum of the road nodes' reactions; the hub force is minus the spring reactions
(equilibrium: they agree). Coordinates: CalculiX's y is the ring model's z (docs/model.md §0).

References: [Wang2015]_ and [Dhondt]_, listed in :mod:`ringtire.validation`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Unpack

import numpy as np
from numpy.typing import NDArray

from ..exceptions import ParameterError
from ..params import Tire
from . import ccx
from .calculix import (
    RunRecord,
    force_mismatch,
    foundation_springs,
    hub_force,
    run_record,
    spring_states,
    support_nodes,
)
from .ccx import CalculixError, NodeRow, fmt, lines

__all__ = ["FEContactResult", "solve_contact_fe", "contact_agreement", "graded_angles", "CONTACT_KINDS", "TREAD_KINDS"]

FloatArray = NDArray[np.float64]

#: Road contact kinematics: the real flat road (gap along the vertical) or the ring model's rays.
CONTACT_KINDS = ("vertical", "radial")
#: Tread material: radial-fibre orthotropic (the ring model's tread) or an isotropic solid.
TREAD_KINDS = ("orthotropic", "isotropic")

#: Gap penalty stiffness relative to the tread's radial stiffness at the node, K_t w_s: the penetration
#: F/k of a closed gap is then 1e-6 of the tread compression (force error ~1e-6).
PENALTY_RATIO = 1e6
#: Force of an open GAPUNI [N] (CalculiX's f_inf, default 1e-3: a slight pull even on an open gap).
GAP_OPEN_FORCE = 1e-9
#: Largest size ratio of neighbouring elements in the graded circumferential mesh.
GROWTH = 1.15


# --------------------------------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class FEContactResult(RunRecord):
    """FE solution of the laminated ring pressed onto a rigid flat road (module docstring for the model), with
    the :class:`~ringtire.validation.calculix.RunRecord` of its CalculiX run.

    Attributes
    ----------
    tire, deflection
        The model and the axle deflection δ [m].
    contact, tread, tread_softness, tie_tread
        FE model variant (see :func:`solve_contact_fe`).
    n_circ, n_layers, tread_layers
        Elements around, through the ring and through the tread.
    centroid, outer, surface
        Node rows at r = R, R + h/2 (ring outer edge) and R_t (tread surface).
    gap_theta
        (g,) angles of the tread-surface nodes with a gap element [rad].
    gap_weight
        (g,) angular weight of each of them (consistent weights of the quadratic edges) [rad].
    gap_force
        (g, 2) force (x, z) the road exerts on each of these nodes [N].
    gap
        (g,) gap to the road at the solution [m] (≤ 0 where closed: the penalty's tiny penetration).
    road_x
        (g,) deformed x position of the tread-surface nodes [m] (the road coordinate, hub at x = 0).
    spring_theta, spring_weight, deformation, collapsed
        Foundation springs on the inner surface: angles, weights [rad], radial deformation w + u0 [m],
        and True where the foundation law reduces the spring (a collapsible one carries no force there).
    force
        (F_x, F_z): the road's reaction on the tire, sum of the road-node reactions [N].
    hub_force
        (F_x, F_z) the foundation exerts on the hub = −Σ spring reactions [N].
    """

    tire: Tire
    deflection: float
    contact: str
    tread: str
    tread_softness: float
    tie_tread: bool
    n_circ: int
    n_layers: int
    tread_layers: int
    centroid: NodeRow
    outer: NodeRow
    surface: NodeRow
    gap_theta: FloatArray
    gap_weight: FloatArray
    gap_force: FloatArray
    gap: FloatArray
    road_x: FloatArray
    spring_theta: FloatArray
    spring_weight: FloatArray
    deformation: FloatArray
    collapsed: NDArray[np.bool_]
    force: tuple[float, float]
    hub_force: tuple[float, float]

    @property
    def equilibrium_error(self) -> float:
        """|road force − hub force| / |road force| (dimensionless)."""
        return force_mismatch(self.hub_force, self.force)

    @property
    def normal_force(self) -> FloatArray:
        """(g,) contact force of each node along the road normal (vertical) or the ray (radial) [N]."""
        if self.contact == "vertical":
            return self.gap_force[:, 1]
        th = self.gap_theta
        return -(self.gap_force[:, 0] * np.sin(th) - self.gap_force[:, 1] * np.cos(th))

    def pressure(self) -> tuple[FloatArray, FloatArray]:
        """Contact pressure along the road: x [m] (deformed tread-surface nodes) and p [Pa], sorted by x.

        p_i = F_i / (b ds_i): the nodal force over the node's consistent share ds_i = w_i |dx/dθ| of the
        road, w_i the Simpson weight of the quadratic edges (what a uniform pressure loads the node with).
        """
        x = self.road_x
        dxdth = np.abs(np.gradient(x, self.gap_theta))
        p = self.normal_force / (self.tire.ring.width * self.gap_weight * dxdth)
        order = np.argsort(x)
        return x[order], p[order]

    @property
    def contact_edges(self) -> tuple[float, float]:
        """Road coordinates (x_rear, x_front) [m] of the contact edges.

        At the zero crossings of φ = p/k_t − g (positive in contact, −gap outside; k_t = E_t/h_t), linearly
        interpolated between the nodes, as :attr:`ringtire.contact.ContactResult.contact_edges` does.
        """
        x, p = self.pressure()
        order = np.argsort(self.road_x)
        phi = p / self.tire.tread.stiffness_per_area - self.gap[order]
        inside = np.flatnonzero(phi > 0)
        if inside.size == 0:
            return (math.nan, math.nan)
        first, last = inside.min(), inside.max()
        if first == 0 or last == phi.size - 1:
            raise CalculixError("FE contact reaches the end of the gap zone: enlarge gap_zone")

        def crossing(j_in: int, j_out: int) -> float:
            t = phi[j_in] / (phi[j_in] - phi[j_out])
            return float(x[j_in] + t * (x[j_out] - x[j_in]))

        return crossing(first, first - 1), crossing(last, last + 1)

    @property
    def contact_length(self) -> float:
        """Length of the contact patch along the road [m]."""
        a, b = self.contact_edges
        return float(b - a)

    @property
    def collapsed_arcs(self) -> list[list[float]]:
        """Reduced (collapsed) arcs [start, end] [rad] of the foundation, edges interpolated between springs.

        Only arcs that do not contain θ = ±π are located (those of a ring pressed from below contain θ = 0).
        """
        if not self.tire.foundation.unilateral or not self.collapsed.any():
            return []
        th, d, c = self.spring_theta, self.deformation, self.collapsed
        arcs = []
        j = np.flatnonzero(c[1:] != c[:-1])  # a change between j and j + 1
        edges = th[j] + d[j] / (d[j] - d[j + 1]) * (th[j + 1] - th[j])
        starts = [e for e, k in zip(edges, j, strict=True) if c[k + 1]]
        ends = [e for e, k in zip(edges, j, strict=True) if c[k]]
        for s in starts:
            later = [e for e in ends if e > s]
            if later:
                arcs.append([float(s), float(min(later))])
        return arcs


# ------------------------------------------------------------------------------------------------ mesh
def graded_angles(fine_angle: float, fine_zone: float, coarse_angle: float) -> FloatArray:
    """Element-boundary angles b_0 = 0 < b_1 < ... < b_K = π of one half of the graded mesh [rad].

    ``fine_angle`` elements up to ``fine_zone``, then sizes growing by :data:`GROWTH` up to
    ``coarse_angle``; the growing and coarse part is scaled to end exactly at π.
    """
    if not (0 < fine_angle <= coarse_angle and 0 <= fine_zone < np.pi):
        raise ParameterError(
            f"mesh angles: need 0 < fine_angle <= coarse_angle and 0 <= fine_zone < π, got {fine_angle!r}, "
            f"{coarse_angle!r}, {fine_zone!r}"
        )
    n_fine = max(1, round(fine_zone / fine_angle))
    sizes = [fine_angle] * n_fine
    rest: list[float] = []
    size = fine_angle
    while n_fine * fine_angle + sum(rest) < np.pi:
        size = min(size * GROWTH, coarse_angle)
        rest.append(size)
    rest_arr = np.array(rest) * (np.pi - n_fine * fine_angle) / sum(rest)
    return np.concatenate([[0.0], np.cumsum(np.concatenate([sizes, rest_arr]))])


# ------------------------------------------------------------------------------------------------- deck
@dataclass(frozen=True)
class _Variant:
    """The FE model variant and numerical options of :func:`solve_contact_fe` (see there)."""

    deflection: float
    contact: str
    tread: str
    tread_softness: float
    tread_poisson: float
    tie_tread: bool
    scale: float
    penalty_ratio: float


def _tread_material(tire: Tire, v: _Variant) -> list[str]:
    e_t = tire.tread.stiffness_per_area * tire.tread.thickness / v.scale  # E_t
    if v.tread == "isotropic":
        return ["*MATERIAL, NAME=TREAD", "*ELASTIC", lines([(e_t, v.tread_poisson)])[0]]
    soft = v.tread_softness * e_t
    # local 1 = r, 2 = θ, 3 = z: D1111 = E_t, D2222 = D3333 = soft, shear moduli soft, ν = 0.
    return [
        "*MATERIAL, NAME=TREAD",
        "*ELASTIC, TYPE=ORTHO",
        *lines([(e_t, 0.0, soft, 0.0, 0.0, soft, soft, soft), (soft, 0.0)]),
    ]


def _write_deck(
    tire: Tire, mesh: ccx.Mesh, ring_rows: int, gap_cols: NDArray[np.intp], v: _Variant
) -> tuple[str, dict[str, NDArray[np.int64]]]:
    """The CalculiX deck and the node numbers of the hub, ground and road nodes."""
    ring, fnd = tire.ring, tire.foundation
    contact, scale = v.contact, v.scale
    n_el = mesh.connectivity.shape[0]
    n_circ = mesh.theta.size // 2
    ring_layers = ring_rows // 2
    # elements are ordered layer by layer (i0 outer loop in build_mesh): the first n_circ·layers are ring
    ring_el = np.arange(1, ring_layers * n_circ + 1)
    tread_el = np.arange(ring_layers * n_circ + 1, n_el + 1)
    w_inner = ccx.edge_weights(mesh.theta)
    spring_nodes = mesh.row(0)
    n_s = spring_nodes.size
    hub, ground = support_nodes(mesh, n_s)
    road = ground[-1] + 1 + np.arange(gap_cols.size)
    springs, spring_cards = foundation_springs(tire, mesh, spring_nodes, w_inner, scale=scale)
    gap_el = n_el + 2 * n_s + 1 + np.arange(gap_cols.size)  # after the radial and tangential springs
    r_t = tire.outer_radius
    top = mesh.row(mesh.radii.size - 1)
    th_gap = mesh.theta[gap_cols]

    out = ["*HEADING", f"ringtire FE contact cross-check: laminated ring, {fnd.kind} foundation, {contact} road gap"]
    out += ccx.plane_nodes(mesh.coordinates(), hub, ground, spring_nodes)
    road_xy = np.stack([r_t * np.sin(th_gap), np.full(th_gap.size, -r_t)], axis=1)
    out += ["*NODE, NSET=NROAD", *lines([(g, *p, 0.0) for g, p in zip(road, road_xy, strict=True)])]
    out += ["*ELEMENT, TYPE=CPS8R, ELSET=ERING", *lines([(e, *mesh.connectivity[e - 1]) for e in ring_el])]
    out += ["*ELEMENT, TYPE=CPS8R, ELSET=ETREAD", *lines([(e, *mesh.connectivity[e - 1]) for e in tread_el])]
    out += springs
    for e, node, r in zip(gap_el, top[gap_cols], road, strict=True):
        out += [f"*ELEMENT, TYPE=GAPUNI, ELSET=EG{e}", lines([(e, node, r)])[0]]
    out += ccx.ring_material(ring, scale)
    out += _tread_material(tire, v)
    out += ["*SOLID SECTION, ELSET=ERING, MATERIAL=RING, ORIENTATION=CYL", fmt(ring.width)]
    out += ["*SOLID SECTION, ELSET=ETREAD, MATERIAL=TREAD, ORIENTATION=CYL", fmt(ring.width)]
    out += spring_cards
    k_pen = v.penalty_ratio * tire.tread_stiffness * ccx.edge_weights(mesh.theta)[gap_cols] / scale
    out += _gap_cards(tire, gap_el, th_gap, k_pen, v)
    if v.tie_tread:
        out += _tie_equations(mesh, ring_rows)
    out += [*ccx.FIXED_SUPPORTS, "NROAD, 1, 1", "NROAD, 3, 3"]
    if contact == "radial":
        out += ["NROAD, 2, 2"]
    first = 1.0 if scale < 1e-2 else 0.05  # geometrically nonlinear runs (scale ~1) need load steps
    out += ["*STEP, NLGEOM, INC=1000", "*STATIC", f"{first}, 1., 1e-6, {first}", *ccx.field_controls()]
    if contact == "vertical":
        out += ["*BOUNDARY", f"NROAD, 2, 2, {fmt(v.deflection * scale)}"]
    out += [*ccx.PLANE_PRINTS, "*NODE PRINT, NSET=NROAD", "RF"]
    return "\n".join([*out, "*END STEP", ""]), {"hub": hub, "ground": ground, "road": road}


def _gap_cards(
    tire: Tire, elements: NDArray[np.int64], theta: FloatArray, penalty: FloatArray, v: _Variant
) -> list[str]:
    """*GAP cards of the gap elements at ``theta``: clearance c (scaled) and direction d, CalculiX's gap
    being c + (u_road − u_node)·d, penalty stiffness ``penalty``."""
    r_t = tire.outer_radius
    out = []
    for e, th, k in zip(elements, theta, penalty, strict=True):
        if v.contact == "vertical":
            c, d = r_t * (1 - np.cos(th)), (0.0, -1.0, 0.0)
        else:
            c, d = (r_t - v.deflection) / np.cos(th) - r_t, (np.sin(th), -np.cos(th), 0.0)
        out += [f"*GAP, ELSET=EG{e}", lines([(c * v.scale, *d)])[0] + f", , {fmt(k)}, {fmt(GAP_OPEN_FORCE)}"]
    return out


def _tie_equations(mesh: ccx.Mesh, ring_rows: int) -> list[str]:
    """u_θ of every tread node = u_θ of the ring's outer-edge node at the same angle (global x, y DOFs).

    u_θ = u_x cos θ + u_y sin θ; the dependent DOF is the tread node's x or y, whichever has the larger
    coefficient.
    """
    out = ["*EQUATION"]
    base = mesh.row(ring_rows)
    for i in range(ring_rows + 1, mesh.radii.size):
        for j in np.flatnonzero(mesh.ids[i]):
            c, s = math.cos(mesh.theta[j]), math.sin(mesh.theta[j])
            node, ref = int(mesh.ids[i, j]), int(base[j])
            terms = [(node, 1, c), (node, 2, s)] if abs(c) >= abs(s) else [(node, 2, s), (node, 1, c)]
            terms += [(ref, 1, -c), (ref, 2, -s)]
            out += ["4", ", ".join(f"{n}, {dof}, {fmt(a)}" for n, dof, a in terms)]
    return out


# ------------------------------------------------------------------------------------------------ solve
def solve_contact_fe(
    tire: Tire,
    deflection: float,
    *,
    contact: str = "vertical",
    tread: str = "orthotropic",
    tread_softness: float = 1e-3,
    tread_poisson: float = 0.0,
    tie_tread: bool | None = None,
    n_layers: int = 4,
    tread_layers: int = 2,
    fine_angle: float = np.deg2rad(0.125),
    fine_zone: float = np.deg2rad(6.0),
    coarse_angle: float = np.deg2rad(2.0),
    gap_zone: float = np.deg2rad(8.0),
    displacement_scale: float = ccx.DISPLACEMENT_SCALE,
    penalty_ratio: float = PENALTY_RATIO,
    **options: Unpack[ccx.RunOptions],
) -> FEContactResult:
    """Press the laminated ring onto a rigid flat road by ``deflection`` with a plane-stress CalculiX model.

    Parameters
    ----------
    tire
        Ring, foundation (linear, or a law reduced only in compression such as collapsible) and tread
        (required).
    deflection
        Axle deflection δ [m]: the road plane is raised from z = −R_t to z = −(R_t − δ).
    contact
        ``"vertical"`` (default: the real frictionless flat road) or ``"radial"`` (gap along the undeformed
        ray, the ring model's contact kinematics).
    tread
        ``"orthotropic"`` (default: radial fibres, hoop and shear moduli ``tread_softness`` × E_t) or
        ``"isotropic"`` (E_t and ``tread_poisson``).
    tie_tread
        Tie the tread nodes' hoop displacement to the ring's outer edge (default: True for the orthotropic
        tread, False for the isotropic one).
    n_layers, tread_layers
        Element layers through the ring and through the tread.
    fine_angle, fine_zone, coarse_angle
        Graded circumferential mesh: element angle ``fine_angle`` for |θ| < ``fine_zone``, growing to
        ``coarse_angle`` [rad].
    gap_zone
        Tread-surface nodes with |θ| < ``gap_zone`` get a gap element [rad].
    displacement_scale
        FE displacements relative to the physical ones (1e-4: small-displacement solution; 1: geometrically
        nonlinear, in load increments of 5 %).
    penalty_ratio
        Gap penalty stiffness relative to the tread stiffness at the node, K_t w_s (default
        :data:`PENALTY_RATIO`; a geometrically nonlinear run converges only with ~1e3).
    **options
        ``ccx``, ``workdir``, ``keep``: how CalculiX runs (:class:`~ringtire.validation.ccx.RunOptions`).

    Raises
    ------
    ParameterError
        No tread, a foundation reduced in tension (tensionless), bad options.
    CalculixError
        CalculiX missing, failing, or the contact reaching the edge of the gap zone.
    """
    _check_options(tire, deflection, contact=contact, tread=tread, n_layers=n_layers, tread_layers=tread_layers)
    if tie_tread is None:
        tie_tread = tread == "orthotropic"
    ring = tire.ring
    r_in, r_out, r_t = ring.radius - ring.thickness / 2, ring.outer_radius, tire.outer_radius
    radii = np.concatenate([np.linspace(r_in, r_out, n_layers + 1), np.linspace(r_out, r_t, tread_layers + 1)[1:]])
    mesh = ccx.layered_mesh(radii, graded_angles(fine_angle, fine_zone, coarse_angle))
    gap_cols = np.flatnonzero(np.abs(mesh.theta) < gap_zone)
    v = _Variant(
        deflection=float(deflection),
        contact=contact,
        tread=tread,
        tread_softness=float(tread_softness),
        tread_poisson=float(tread_poisson),
        tie_tread=bool(tie_tread),
        scale=float(displacement_scale),
        penalty_ratio=float(penalty_ratio),
    )
    deck, nodes = _write_deck(tire, mesh, 2 * n_layers, gap_cols, v)
    run = ccx.run_ccx(deck, **options, job="contact", prefix="ringtire-ccx-contact-")
    return _read_result(run, tire, mesh, nodes, gap_cols, v, n_layers=n_layers, tread_layers=tread_layers)


def _check_options(
    tire: Tire, deflection: float, *, contact: str, tread: str, n_layers: int, tread_layers: int
) -> None:
    if tire.tread is None:
        raise ParameterError("Tire.tread = None: the FE contact model needs the tread layer")
    law = tire.foundation.law
    if law.unilateral and law.side < 0:
        # A ring pressed from below reduces such a law over the top (θ = ±π), which
        # FEContactResult.collapsed_arcs does not locate.
        raise ParameterError(
            f"Foundation.kind = {law.name!r} (reduced where w + u0 > 0): the FE contact model covers foundations "
            "reduced only in compression, such as linear and collapsible"
        )
    if contact not in CONTACT_KINDS:
        raise ParameterError(f"contact = {contact!r}: must be one of {', '.join(map(repr, CONTACT_KINDS))}")
    if tread not in TREAD_KINDS:
        raise ParameterError(f"tread = {tread!r}: must be one of {', '.join(map(repr, TREAD_KINDS))}")
    if not (0 < deflection < tire.tread.thickness + tire.ring.thickness):
        raise ParameterError(f"deflection = {deflection!r} m: must be > 0 and below h + h_t")
    ccx.check_layers(n_layers)
    if not (isinstance(tread_layers, int) and tread_layers >= 1):
        raise ParameterError(f"tread_layers = {tread_layers!r}: must be an integer >= 1")


def _read_result(
    run: ccx.Run,
    tire: Tire,
    mesh: ccx.Mesh,
    nodes: dict[str, NDArray[np.int64]],
    gap_cols: NDArray[np.intp],
    v: _Variant,
    *,
    n_layers: int,
    tread_layers: int,
) -> FEContactResult:
    """The :class:`FEContactResult` of a run."""
    scale, deflection, contact = v.scale, v.deflection, v.contact
    blocks = ccx.parse_dat(run.dat)
    theta, r_t = mesh.theta, tire.outer_radius
    top_row = mesh.radii.size - 1
    reaction = ccx.support_reactions(blocks, nodes["hub"], nodes["ground"])
    road_rf = ccx.node_values(blocks, "forces", "NROAD", nodes["road"])
    u_top = ccx.node_values(blocks, "displacements", "NRING", mesh.row(top_row)[gap_cols]) / scale
    th_gap = theta[gap_cols]
    if contact == "vertical":
        gap = r_t * (1 - np.cos(th_gap)) - deflection + u_top[:, 1]
    else:
        gap = (r_t - deflection) / np.cos(th_gap) - r_t - ccx.xy_to_polar(u_top, th_gap)[:, 0]
    inner = ccx.node_row(blocks, mesh, 0, scale)
    fnd = tire.foundation
    deformation, collapsed = spring_states(fnd, inner.u_r)
    road_force = road_rf.sum(axis=0)
    return FEContactResult(
        tire=tire,
        deflection=deflection,
        contact=contact,
        tread=v.tread,
        tread_softness=v.tread_softness,
        tie_tread=v.tie_tread,
        n_circ=theta.size // 2,
        n_layers=n_layers,
        tread_layers=tread_layers,
        centroid=ccx.node_row(blocks, mesh, n_layers, scale),
        outer=ccx.node_row(blocks, mesh, 2 * n_layers, scale),
        surface=ccx.node_row(blocks, mesh, top_row, scale),
        gap_theta=th_gap,
        gap_weight=ccx.edge_weights(theta)[gap_cols],
        gap_force=road_rf,
        gap=gap,
        # the real road: the deformed node position; the ray model: the ray's road point, as the ring model
        road_x=r_t * np.sin(th_gap) + u_top[:, 0] if contact == "vertical" else (r_t - deflection) * np.tan(th_gap),
        spring_theta=theta.copy(),
        spring_weight=ccx.edge_weights(theta),
        deformation=deformation,
        collapsed=collapsed,
        force=(float(road_force[0]), float(road_force[1])),
        hub_force=hub_force(reaction),
        **run_record(run),
    )


# -------------------------------------------------------------------------------------------- compare
def contact_agreement(fe: FEContactResult, ring: Any) -> dict[str, float]:
    """Numbers that compare an FE contact with a ring-model :class:`~ringtire.contact.ContactResult`.

    Returns ``force_error`` (F_z,ring − F_z,FE) / F_z,FE; ``length_error`` (L_ring − L_FE) / L_FE;
    ``edge_error`` [m], the largest distance between matching contact edges; ``pressure_rms``, the RMS of
    p_ring − p_FE over the FE surface nodes inside either patch, relative to the FE peak pressure (the ring
    model's pressure interpolated linearly to the FE nodes' road coordinates); ``peak_error``, the peak
    pressures' relative difference.
    """
    x_fe, p_fe = fe.pressure()
    x_r, p_r = ring.pressure()
    edges_fe, edges_r = np.array(fe.contact_edges), np.array(ring.contact_edges)
    lo, hi = min(edges_fe[0], edges_r[0]), max(edges_fe[1], edges_r[1])
    sel = (x_fe >= lo) & (x_fe <= hi)
    diff = np.interp(x_fe[sel], x_r, p_r, left=0.0, right=0.0) - p_fe[sel]
    f_fe, f_r = fe.force[1], ring.force[1]
    return {
        "force_error": float((f_r - f_fe) / f_fe),
        "length_error": float((ring.contact_length - fe.contact_length) / fe.contact_length),
        "edge_error": float(np.max(np.abs(edges_r - edges_fe))),
        "pressure_rms": float(np.sqrt(np.mean(diff**2)) / p_fe.max()),
        "peak_error": float((p_r.max() - p_fe.max()) / p_fe.max()),
    }
