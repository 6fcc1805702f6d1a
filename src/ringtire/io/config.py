"""Case files: TOML (or a dict) → validated :class:`Case` (tire, loads, solver options).

This module gathers the case-file API; its parts live in :mod:`~ringtire.io.case_schema` (the schema
tables), :mod:`~ringtire.io.case_tables` (a table → a dataclass), :mod:`~ringtire.io.case_reading` (a file
→ a :class:`Case`), :mod:`~ringtire.io.case` (the :class:`Case`), :mod:`~ringtire.io.case_options` (the
``[time]``, ``[rotation]`` and ``[roll]`` options) and :mod:`~ringtire.io.case_writing` (a case back to tables).

The schema is table-driven. :data:`SCHEMA` maps each TOML section to the dataclass(es) it builds; the
keys of a section are the ``init`` fields of its dataclass, and the SI unit of each key is the ``unit``
of the field's :func:`ringtire.params.spec` metadata. No key is handled by hand: adding a section
(``[tread]``, ``[road]``, ...) means adding one :class:`Section` row and, where it belongs, a field of
:class:`Case` or of :class:`ringtire.Tire` of the same name.

.. code-block:: toml

    [ring]        # radius, thickness, width, E_theta, G, E_r, density, shear_factor, section
                  # or radius, width and [[ring.plies]] (material, thickness, angle), ply_reduction,
                  # laminate_theory ("first-order" | "layerwise"):
    [materials.NAME]  # E1, E2, E3, nu12, nu13, nu23, G12, G13, G23 or E, nu; density (ringtire.io.case_layup)
    [foundation]  # k_r, k_theta, kind, k_r_compression (kind = "bilinear"), pre_deformation
    [[loads]]     # type = "gaussian" | "point" | "distributed", then that load's fields
    [solver]      # harmonics, method, grid_points, rtol, max_iter (static and dynamic runs)
    [time]        # end, step (s); outputs (rad), snapshots (s); initial = "rest" | "static"
    [[excitation]]  # type = "constant" | "step" | "half-sine" | ... (TIME_FUNCTIONS), that function's
                    # fields, and loads = 0 or [0, 1]: which [[loads]] it scales (0-based; default all)
    [tread]       # thickness (m), modulus (Pa) or stiffness (N/m^3): the laminated ring's tread (Ch. 4)
    [road]        # type = "flat" | "cleat" | "sine" | "profile" | "crg" | "iso8608" (ROAD_TYPES), its fields
    [contact]     # deflection (m) or load (N), method = "lcp" | "feedback", harmonics, grid_points, ...
    [inflation]   # pressure (Pa): the inflation's hoop tension and geometric stiffness (docs/model.md §12.3)
    [rotation]    # hoop_tension = "none" | "free-ring" | "consistent"; speed (rad/s, or a road speed "60 km/h")
    [roll]        # speed (m/s or "60 km/h"), duration (s) or distance (m), step (s), start (m), rolling_radius (m)

Damping is part of the model: ``damping_r``, ``damping_theta`` in ``[ring]`` and ``c_r``, ``c_theta`` in
``[foundation]``. A single ``[excitation]`` table is read as a one-entry ``[[excitation]]``. A key that
refers to another section's entries (the ``loads`` of an excitation) is a :class:`Link` of the section.

A ``[road]`` key that names a file (``file`` of a ``profile`` or ``crg`` road) is resolved against the
folder of the case file when it is relative. A ``cleat`` road is checked against the tire
(:meth:`ringtire.roads.Cleat.check_fits`) when the case is read.

Every number may be a string of one number and a unit (``"20 mm"``, ``"2 GPa"``, ``"5 deg"``, ``"60 km/h"``);
plain numbers are SI. A case file is UTF-8 (a byte-order mark is accepted), nested at most
:data:`~ringtire.io.case_reading.MAX_NESTING` levels; ``nan`` and ``inf`` are refused, and so are integers
where a boolean is required. Every error is a :class:`ringtire.ParameterError` naming the file, the section, the key, the value and the
expected unit::

    case.toml: [ring] thickness = "2 kg": expected a length (m)
"""

from __future__ import annotations

from ..solvers.options import ContactOptions, StaticOptions
from . import case, case_options, case_reading, case_schema, case_tables, case_writing
from .case import *  # noqa: F403
from .case_options import *  # noqa: F403
from .case_reading import *  # noqa: F403
from .case_schema import *  # noqa: F403
from .case_tables import *  # noqa: F403
from .case_writing import *  # noqa: F403

__all__ = [
    "StaticOptions",
    "ContactOptions",
    *case.__all__,
    *case_options.__all__,
    *case_schema.__all__,
    *case_tables.__all__,
    *case_reading.__all__,
    *case_writing.__all__,
]
