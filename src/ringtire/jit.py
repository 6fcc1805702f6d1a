"""numba's ``njit`` for ringtire's compiled modules, with their on-disk cache kept in step with every source it uses.

numba caches a compiled function next to its source (``__pycache__``) and loads it again while that one file's
content is unchanged. It does not look at the other modules whose compiled functions it calls or inlines, nor at the
constants it froze in: after an edit of ``engine/kernels.py``, or a ``git pull`` that brings one, the cached static
pass of ``engine/statics.py`` would still run the old set solver. At its first import this module hashes the
sources of every compiled module and of the modules whose names their compiled functions read (:data:`SOURCES`);
where the hash differs from the one it kept, it removes their cache indexes, so that each kernel compiles again
from the present sources (numba treats a missing index as an empty cache). The compiled modules import ``njit``
from here (``from .jit import njit``), never from numba directly: this runs before any of their caches is read.

A cache numba keeps outside the source tree (a read-only installation: numba then uses a user-wide folder) is left
as numba keeps it; an installation's sources are new files, which numba's own check already refuses.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from pathlib import Path

from numba import njit

__all__ = ["njit", "SOURCES", "DIGEST_FILE", "refresh_caches"]

#: The compiled modules and the modules their compiled functions read names from (relative to the package).
SOURCES = (
    "engine/gridloops.py",
    "engine/kernels.py",
    "engine/laws.py",
    "engine/setsolve.py",
    "engine/statics.py",
    "engine/steps.py",
    "model/blocks.py",
    "enveloping.py",
    "rigidring.py",
)
#: Where the hash of :data:`SOURCES` that the caches were compiled from is kept (in the package's ``__pycache__``).
DIGEST_FILE = "__pycache__/ringtire-compiled-sources.sha256"


def refresh_caches(root: Path, sources: Sequence[str] = SOURCES, digest_file: str = DIGEST_FILE) -> bool:
    """Remove the numba cache indexes (``__pycache__/<module>.*.nbi``) of ``sources`` under ``root`` if the hash of
    their contents is not the one kept in ``digest_file``, and keep the new one; True where it removed them. Does
    nothing where the files cannot be read or written (the caches are then numba's business alone)."""
    try:
        digest = hashlib.sha256()
        for name in sources:
            digest.update(name.encode() + b"\0" + (root / name).read_bytes() + b"\0")
        kept = root / digest_file
        now = digest.hexdigest()
        if kept.is_file() and kept.read_text(encoding="ascii").strip() == now:
            return False
        for name in sources:
            path = root / name
            for index in (path.parent / "__pycache__").glob(f"{path.stem}.*.nbi"):
                index.unlink(missing_ok=True)
        kept.parent.mkdir(exist_ok=True)
        kept.write_text(now + "\n", encoding="ascii")
        return True
    except OSError:
        return False


refresh_caches(Path(__file__).resolve().parent)
