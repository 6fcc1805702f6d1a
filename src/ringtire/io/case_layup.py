"""Laminated rings in case files: ``[materials.NAME]`` and ``[[ring.plies]]`` (docs/model.md §20).

Reading: :func:`resolve_layup` turns the materials and the plies of a case's mapping into
:class:`~ringtire.params.Material` and :class:`~ringtire.params.Ply` objects and puts into ``[ring]`` the
fields that the layup gives (thickness, E_theta, G, density, and the defaults of shear_factor and
section), so that ``[ring]`` is then built like any other section. Writing: :func:`ring_tables` gives
back the ``[ring]`` table (plies naming their materials) and the ``[materials]`` tables.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

from ..exceptions import ParameterError
from ..params import LAYUP_KEYS, Material, Ply, Ring, layup_fields
from .case_tables import build
from .units import show_key, show_value

__all__ = ["resolve_layup", "ring_tables", "MATERIALS"]

#: The case-file section of the ply materials: ``[materials.NAME]``, one table per material.
MATERIALS = "materials"


def resolve_layup(data: Mapping[str, Any], source: str) -> Mapping[str, Any]:
    """``data`` with ``[materials]`` taken out and ``[ring] plies`` resolved into Ply objects (as is without).

    Raises
    ------
    ParameterError
        ``[materials]`` without plies; plies together with thickness, E_theta, G, density or E_r; a ply
        naming an unknown material; a bad material or ply (each message names its table and key).
    """
    materials = data.get(MATERIALS)
    ring = data.get("ring")
    plies = ring.get("plies") if isinstance(ring, Mapping) else None
    if plies is None:
        if materials is not None:
            raise ParameterError(f"{source}: [{MATERIALS}] is given but [ring] has no [[ring.plies]] that use it")
        return data
    given = [k for k in LAYUP_KEYS if ring.get(k) is not None]
    if given:
        raise ParameterError(
            f"{source}: [ring]: plies and {', '.join(given)} both given: with [[ring.plies]], "
            f"{', '.join(LAYUP_KEYS[:4])} come from the layup (and E_r from the plies' E3)"
        )
    built = _materials(materials, source)
    if not (isinstance(plies, Sequence) and not isinstance(plies, str)) or not all(
        isinstance(p, Mapping) for p in plies
    ):
        raise ParameterError(f"{source}: [ring] plies must be an array of tables (write [[ring.plies]] per ply)")
    if not plies:
        raise ParameterError(f"{source}: [ring] plies is empty: give at least one [[ring.plies]]")
    objects = tuple(_ply(entry, built, f"{source}: [[ring.plies]] #{i}") for i, entry in enumerate(plies, start=1))
    table = {k: v for k, v in ring.items() if k != "plies"}
    try:
        fields = layup_fields(objects, table.get("ply_reduction", "plane-stress"), table.get("laminate_theory"))
    except ParameterError as err:
        raise ParameterError(f"{source}: [ring]: {err}") from None
    if fields["density"] is None:
        del fields["density"]
    out = {k: v for k, v in data.items() if k != MATERIALS}
    out["ring"] = {**fields, **table}
    return out


def _materials(materials: Any, source: str) -> dict[str, Material]:
    if materials is None:
        return {}
    if not isinstance(materials, Mapping) or not all(isinstance(m, Mapping) for m in materials.values()):
        raise ParameterError(f"{source}: [{MATERIALS}] must hold one table per material ([{MATERIALS}.NAME])")
    out = {}
    for name, table in materials.items():
        where = f"{source}: [{MATERIALS}.{show_key(name)[1:-1]}]"
        if "name" in table:
            raise ParameterError(f"{where}: unknown key 'name' (the material's name is its table's key)")
        out[name] = build(Material, {**table, "name": name}, where=where)
    return out


def _ply(entry: Mapping[str, Any], materials: dict[str, Material], where: str) -> Ply:
    name = entry.get("material")
    if name is None:
        raise ParameterError(f"{where}: missing required key material (the name of a [{MATERIALS}.NAME] table)")
    if not isinstance(name, str) or name not in materials:
        known = ", ".join(materials) or "none"
        raise ParameterError(
            f"{where} material = {show_value(name)}: no [{MATERIALS}.NAME] of that name (the case has: {known})"
        )
    return build(Ply, {**entry, "material": materials[name]}, where=where)


def _material_table(material: Material) -> dict[str, Any]:
    return {k: v for k, v in dataclasses.asdict(material).items() if v is not None and k != "name"}


def ring_tables(ring: Ring) -> dict[str, Any]:
    """``{"ring": table}``, and for a laminated ring also ``"materials"``, as a case file has them (SI numbers).

    A homogeneous ring's table has every field (None where unset) but the layup's; a laminated ring's
    leaves out the keys the layup gives (:data:`~ringtire.params.LAYUP_KEYS`, and the shear factor where it is
    the layup's own) and names each ply's material.
    """
    table = {f.name: getattr(ring, f.name) for f in dataclasses.fields(ring)}
    if ring.plies is None:
        return {"ring": {k: v for k, v in table.items() if k not in ("plies", "ply_reduction", "laminate_theory")}}
    materials: dict[str, Material] = {}
    for ply in ring.plies:
        known = materials.setdefault(ply.material.name, ply.material)
        if known != ply.material:
            raise ParameterError(
                f"Ring.plies: two different materials are named {ply.material.name!r}; give each its own name"
            )
    table = {k: v for k, v in table.items() if k not in LAYUP_KEYS and v is not None}
    if ring.shear_factor == layup_fields(ring.plies, ring.ply_reduction, ring.laminate_theory)["shear_factor"]:
        del table["shear_factor"]  # the layup's own κ: a file with other plies must get theirs, not this one
    table["plies"] = [{"material": p.material.name, "thickness": p.thickness, "angle": p.angle} for p in ring.plies]
    return {"ring": table, MATERIALS: {name: _material_table(m) for name, m in materials.items()}}
