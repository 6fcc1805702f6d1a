"""The start of ``ringtire explore``: the first design's views from the cache of the last runs or computed in a
second process, the rest warmed up once the first page is in the browser.

Before it can answer a page, the server imports Bokeh (~0.7 s) and the first design needs its contact views
(loading the compiled kernels from Numba's cache and the solves, 0.5-0.9 s). Both hold Python's lock, so a thread
would not run them side by side; a forked child computes the views on the other core and hands them over through
a pipe (:func:`views_ahead`), to the sessions' cache of first views, and they are kept on disk for the next start
of the same design with the same ringtire (:func:`cache_dir`): then neither the child nor its share of the two
cores, which the browser needs while it loads the page, is needed. The server's own process has not loaded the
kernels yet: :func:`warm_up` loads them (and builds the unit parser) in a background thread once the first page is
drawn, before the first change needs them.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import platform
import sys
import threading
import traceback
from collections.abc import Callable
from pathlib import Path

from ..io.units import unit_registry
from ..version import __version__
from .design import Design
from .session import REFUSED, first_views, keep_first_views
from .views import contact_view

__all__ = ["views_ahead", "warm_up", "cache_dir", "CACHE_KEPT"]

_warmed = threading.Event()
#: Designs whose first views the cache keeps (the newest).
CACHE_KEPT = 16


def cache_dir() -> Path:
    """Where the first views of the designs last started are kept (``$XDG_CACHE_HOME/ringtire/explore``, by default
    ``~/.cache/ringtire/explore``); deleting it costs the next start its solves, nothing else."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "ringtire" / "explore"


def _cache_file(key: str) -> Path:
    """The cache's file of the design whose case-file text is ``key``, for this ringtire: its version, its sources
    (path, size and time of every module: a changed solver is a new cache), Python's and NumPy's versions."""
    import numpy as np

    digest = hashlib.sha256(f"{__version__} {platform.python_version()} {np.__version__}\n{key}".encode())
    root = Path(__file__).resolve().parents[1]
    for path in sorted(root.rglob("*.py")):
        stat = path.stat()
        digest.update(f"{path.relative_to(root)} {stat.st_size} {stat.st_mtime_ns}\n".encode())
    return cache_dir() / f"first-views-{digest.hexdigest()[:32]}.pickle"


def _cached(path: Path, key: str) -> tuple | None:
    try:
        with open(path, "rb") as source:
            stored, views = pickle.load(source)
    except Exception:  # none, or unreadable: computed anew (and written anew)
        return None
    return views if stored == key else None


def _keep(path: Path, payload: bytes) -> None:
    """Write the cache's file (whole or not at all), the oldest files beyond :data:`CACHE_KEPT` removed."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        part = path.with_suffix(f".{os.getpid()}.part")
        part.write_bytes(payload)
        os.replace(part, path)
        kept = sorted(path.parent.glob("first-views-*.pickle"), key=lambda p: p.stat().st_mtime, reverse=True)
        for old in kept[CACHE_KEPT:]:
            old.unlink(missing_ok=True)
    except OSError:  # a cache that cannot be written: the next start computes them again
        pass


def _first_payload(design: Design) -> bytes:
    views = first_views(design)
    views[0].curve  # noqa: B018 (computed here, as it is part of the first page)
    return pickle.dumps((design.to_toml(), views), protocol=pickle.HIGHEST_PROTOCOL)


def views_ahead(case_path: str | Path | None) -> Callable[[], None]:
    """The first views of ``case_path``'s design: from the cache, or being computed in a forked process; the
    function returned waits for them and keeps them for the sessions (and in the cache; a child that failed
    leaves the sessions to compute them). Without ``os.fork`` (Windows) and no cache the function does nothing."""
    design, _ = Design.from_file(case_path)
    key = design.to_toml()
    path = _cache_file(key)
    views = _cached(path, key)
    if views is not None:
        return lambda: keep_first_views(key, views)
    if not hasattr(os, "fork"):
        return lambda: None
    sys.stdout.flush()
    sys.stderr.flush()
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: its views, then out at once (no atexit handlers, no second server)
        code = 1
        try:
            os.close(read)
            with os.fdopen(write, "wb") as sink:
                sink.write(_first_payload(design))
            code = 0
        except BaseException:
            traceback.print_exc()
        finally:
            os._exit(code)
    os.close(write)

    def collect() -> None:
        with os.fdopen(read, "rb") as source:
            payload = source.read()
        os.waitpid(pid, 0)
        if payload:
            stored, views = pickle.loads(payload)
            keep_first_views(stored, views)
            _keep(path, payload)

    return collect


def warm_up(design: Design) -> None:
    """Once per server, in a background thread: the unit parser (else the first typed "22 mm" waits for it,
    0.4-1.1 s) and the contact kernels in this process (else the first change loads them)."""
    if _warmed.is_set():
        return
    _warmed.set()

    def run() -> None:
        unit_registry()
        try:
            contact_view(design.case).curve  # noqa: B018
        except REFUSED:  # a design that does not solve: the page says why, at its first change too
            pass

    threading.Thread(target=run, name="ringtire-warm-up", daemon=True).start()
