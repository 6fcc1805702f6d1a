"""Roads for tire-road contact: height profiles η(x) and the ray geometry of the gap, docs/model.md §8-§9.

Road coordinates: x forward [m] (the hub at x = 0), heights η [m] above the nominal road plane, positive up.

* :class:`Flat`, :class:`Cleat` (rectangular, trapezoidal, round, triangular, step-up, step-down),
  :class:`Sine`, :class:`Profile` (samples or a CSV file), :class:`ISO8608Road` (random, classes A-H),
  :class:`CRGRoad` (ASAM OpenCRG files, optional package ``pyopencrg``);
* :func:`ray_distance`: where the radial ray of angle θ meets the road; :func:`is_plane`: whether a road is
  the nominal plane (by its heights);
* the optional protocols :class:`RayHints` (for the ray search) and :class:`Features` (a road's shortest
  feature and label, for the rolling time step and summaries);
* :data:`ROAD_TYPES`: the ``type`` name of each class, as used by :meth:`describe` and case files;
  :func:`road_from_dict` is the inverse of ``describe``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..exceptions import ParameterError
from . import profiles
from .crg import CRGRoad, MissingDependencyError
from .geometry import is_plane, ray_distance
from .iso8608 import ISO8608_CLASSES, ISO8608Road, displacement_psd
from .profiles import *  # noqa: F403 (its __all__, exported below as it is)
from .profiles import Cleat, Flat, Road, Sine  # by name too: ROAD_TYPES and road_from_dict use them
from .sampled import Profile

__all__ = [
    *profiles.__all__,
    "Profile",
    "ISO8608Road",
    "CRGRoad",
    "ray_distance",
    "is_plane",
    "displacement_psd",
    "ROAD_TYPES",
    "ISO8608_CLASSES",
    "MissingDependencyError",
    "road_from_dict",
]

#: The ``type`` name of every road class (in :meth:`describe` output and ``[road]`` tables of case files).
ROAD_TYPES: dict[str, type] = {
    "flat": Flat,
    "cleat": Cleat,
    "sine": Sine,
    "profile": Profile,
    "crg": CRGRoad,
    "iso8608": ISO8608Road,
}


def road_from_dict(table: Mapping[str, Any]) -> Road:
    """The road of a ``describe()`` mapping (SI numbers): ``ROAD_TYPES[table["type"]](**other keys)``."""
    kind = table.get("type")
    if kind not in ROAD_TYPES:
        raise ParameterError(f"road: type = {kind!r}: must be one of {', '.join(map(repr, ROAD_TYPES))}")
    cls = ROAD_TYPES[kind]
    kwargs = {k: v for k, v in table.items() if k != "type"}
    try:
        return cls(**kwargs)  # type: ignore[no-any-return]
    except TypeError as err:
        raise ParameterError(f"road ({kind}): {err}") from None
