"""The start of ``ringtire explore``: the first design's views from the cache of the last runs or computed in a
second process, the rest warmed up once the first page is in the browser.

Before it can answer a page, the server imports Bokeh (~0.7 s) and the first design needs its contact views
(loading the compiled kernels from Numba's cache and the solves, 0.5-0.9 s). Both hold Python's lock, so a thread
would not run them side by side; a forked child computes the views on the other core and hands them over through
a pipe (:func:`views_ahead`), to the sessions' cache of first views, and they are kept on disk for the next start
of the same case file with the same ringtire (:func:`cache_dir`): then neither the child nor its share of the two
cores, which the browser needs while it loads the page, is needed. The cache is looked up by the case file's text,
without the library (0.5-0.7 s of imports): the server listens first, and the browser loads BokehJS while the
server imports the library and Bokeh and loads the cached views in the background. The server's own process has not loaded the
kernels yet: :func:`warm_up` loads them (and builds the unit parser) in a background thread once the first page is
drawn, before the first change needs them.
"""

from __future__ import annotations

import gc
import hashlib
import os
import pickle
import platform
import sys
import threading
import traceback
from collections.abc import Callable
from importlib.metadata import version
from pathlib import Path
from typing import TYPE_CHECKING

from ..version import __version__

if TYPE_CHECKING:
    from .design import Design

__all__ = [
    "views_ahead",
    "FirstViews",
    "warm_up",
    "keep_demo_views",
    "cache_dir",
    "pause_gc",
    "resume_gc",
    "lean_imports",
    "CACHE_KEPT",
    "NUMPY_LEFT_OUT",
]

_warmed = threading.Event()
_gc_paused = threading.Event()
#: Designs whose first views the cache keeps (the newest).
CACHE_KEPT = 16


def cache_dir() -> Path:
    """Where the first views of the designs last started are kept (``$XDG_CACHE_HOME/ringtire/explore``, by default
    ``~/.cache/ringtire/explore``); deleting it costs the next start its solves, nothing else."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "ringtire" / "explore"


def _start_key(case_path: str | Path | None) -> str:
    """What the start is asked for, known without the library: the case file's path and text (a file that cannot be
    read is its path; the demo tire is ``demo``)."""
    if case_path is None:
        return "demo"
    try:
        return f"{Path(case_path).resolve()}\n{Path(case_path).read_bytes().decode('utf-8', 'replace')}"
    except OSError:
        return f"{case_path} (unreadable)"


def _cache_file(key: str) -> Path:
    """The cache's file of the start ``key`` (:func:`_start_key`), for this ringtire: its version, its sources
    (path, size and time of every module: a changed solver is a new cache), Python's and NumPy's versions."""
    digest = hashlib.sha256(f"{__version__} {platform.python_version()} {version('numpy')}\n{key}".encode())
    root = Path(__file__).resolve().parents[1]
    for path in sorted(root.rglob("*.py")):
        stat = path.stat()
        digest.update(f"{path.relative_to(root)} {stat.st_size} {stat.st_mtime_ns}\n".encode())
    return cache_dir() / f"first-views-{digest.hexdigest()[:32]}.pickle"


def _cached(path: Path, key: str) -> bytes | None:
    """The views' part of the cache's file (still pickled: loading it imports the library), if the file is the
    start's: it begins with the start's key, pickled on its own."""
    try:
        data = path.read_bytes()
        with open(path, "rb") as source:
            stored = pickle.load(source)
            offset = source.tell()
    except Exception:  # none, or unreadable: computed anew (and written anew)
        return None
    return data[offset:] if stored == key else None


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


#: NumPy's submodules that the second process leaves out of scipy's array-API layer (see :func:`lean_imports`).
NUMPY_LEFT_OUT = frozenset({"f2py", "testing"})


def lean_imports() -> None:
    """Import what the first views' solves need without the parts that none uses, as the second process does
    (~0.15 s of its ~0.85 s of CPU; it exits once the views are sent):

    * ``scipy.linalg`` (LAPACK) without NumPy's ``f2py`` and ``testing``: scipy's array-API layer copies every name
      NumPy lists (``from numpy import *`` and ``dir(numpy)``) and NumPy imports a listed submodule at its first use:
      f2py's Fortran reader and charset detection, testing's unittest (~0.1 s). The layer then lacks ``xp.f2py``
      and ``xp.testing``; NumPy's list is its own again after the import. Nothing left out if the layer is imported.
    * rocket-fft (``numpy.fft`` for the compiled kernels, :mod:`ringtire.engine.kernels`) without its overloads of
      ``scipy.fft``, which it registers only if it can import ``scipy.fft`` (and ``scipy.special``, ~0.07 s): no
      kernel calls ``scipy.fft``; ``scipy.fft`` itself can still be imported afterwards. Nothing left out if either
      is imported already."""
    import numpy

    if "scipy._lib._array_api" not in sys.modules:
        listed, own_dir = numpy.__all__, numpy.__dict__.get("__dir__")
        numpy.__all__ = [name for name in listed if name not in NUMPY_LEFT_OUT]
        if own_dir is not None:
            numpy.__dir__ = lambda: [name for name in own_dir() if name not in NUMPY_LEFT_OUT]
        try:
            import scipy.linalg  # noqa: F401
        finally:
            numpy.__all__ = listed
            if own_dir is not None:
                numpy.__dir__ = own_dir
    if "rocket_fft" not in sys.modules and "scipy.fft" not in sys.modules:
        sys.modules["scipy.fft"] = None  # type: ignore[assignment]  (its import raises ImportError meanwhile)
        try:
            import rocket_fft  # noqa: F401
        except ImportError:  # pragma: no cover - a dependency (the kernels' module says what it then lacks)
            pass
        finally:
            del sys.modules["scipy.fft"]


def _first_payload(case_path: str | Path | None) -> bytes:
    from .design import Design
    from .session import first_views

    design, _ = Design.from_file(case_path)
    views = first_views(design)
    views[0].curve  # noqa: B018 (computed here, as it is part of the first page)
    pickled = pickle.dumps(design, protocol=pickle.HIGHEST_PROTOCOL)
    return pickle.dumps((design.to_toml(), views, pickled), protocol=pickle.HIGHEST_PROTOCOL)


def _keep_for_sessions(payload: bytes, demo: bool) -> bool:
    """The first views of a payload (:func:`_first_payload`) kept for the sessions, and its design if it is the
    demo tire's (``demo``); False if it does not load."""
    from .session import keep_demo_design, keep_first_views

    try:
        stored, views, design = pickle.loads(payload)
    except Exception:  # a cache's file cut short: the sessions compute them
        return False
    keep_first_views(stored, views)
    if demo:
        keep_demo_design(design)
    return True


class FirstViews:
    """What :func:`views_ahead` returns: calling it waits for the first views and keeps them for the sessions;
    :attr:`computing` says whether a second process computes them (else they are read from the cache, or there are
    none: the sessions compute them)."""

    def __init__(self, wait: Callable[[], None], computing: bool) -> None:
        self._wait, self.computing = wait, computing

    def __call__(self) -> None:
        self._wait()


def views_ahead(case_path: str | Path | None) -> FirstViews:
    """The first views of ``case_path``'s design: from the cache, or being computed in a forked process; calling
    what is returned waits for them and keeps them for the sessions (and in the cache; a child that failed
    leaves the sessions to compute them). Without ``os.fork`` (Windows) and no cache it does nothing.

    Only the cache's file is looked up here, by the case file's text (no library imported: the server listens
    next); calling what is returned loads the views and the library (the server calls it in a background thread).
    The sessions key the views by their design, so a design that differs from the one cached (a file it refers
    to has changed) is computed by its session."""
    key = _start_key(case_path)
    path = _cache_file(key)
    cached = _cached(path, key)
    if cached is not None:

        def load() -> None:
            _keep_for_sessions(cached, case_path is None)

        return FirstViews(load, computing=False)
    if not hasattr(os, "fork"):
        return FirstViews(lambda: None, computing=False)
    # Forked before the library is imported: the child imports what its solves need (~0.2 s) beside the server's
    # import of Bokeh, rather than after it in the server's process, where it held up the child's start (the views
    # are what a cold start waits for; the server imports the same modules later, on the other core).
    sys.stdout.flush()
    sys.stderr.flush()
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: its views, then out at once (no atexit handlers, no second server)
        code = 1
        gc.disable()  # its imports' ~150,000 objects, scanned again and again: ~0.1 s of its ~0.9 s
        try:
            os.close(read)
            lean_imports()
            with os.fdopen(write, "wb") as sink:
                sink.write(_first_payload(case_path))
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
        if payload and _keep_for_sessions(payload, case_path is None):
            _keep(path, pickle.dumps(key, protocol=pickle.HIGHEST_PROTOCOL) + payload)

    return FirstViews(collect, computing=True)


def keep_demo_views() -> bool:
    """The demo tire's first views into the cache (computed here, if it does not hold them yet): ``ringtire explore``
    without a case file then starts from them (the install's warm-up calls it, :mod:`ringtire.warmup`); whether the
    cache holds them now (False: it cannot be written)."""
    key = _start_key(None)
    path = _cache_file(key)
    if _cached(path, key) is None:
        _keep(path, pickle.dumps(key, protocol=pickle.HIGHEST_PROTOCOL) + _first_payload(None))
    return _cached(path, key) is not None


def pause_gc() -> None:
    """The server's start without Python's cyclic garbage collector, until :func:`resume_gc`: importing Bokeh and the
    library creates ~150,000 objects that would be scanned again and again (~0.05 s of the server's, while the browser
    needs the cores to load the page); the start makes next to no garbage of cycles."""
    if gc.isenabled():
        gc.disable()
        _gc_paused.set()


def resume_gc() -> None:
    """The collector back on, if :func:`pause_gc` stopped it; what the start made (modules, classes, the first page)
    kept out of its scans from now on (``gc.freeze``: a full collection during a redraw scans only what came later)."""
    if _gc_paused.is_set():
        _gc_paused.clear()
        gc.freeze()
        gc.enable()


def warm_up(design: Design) -> None:
    """Once per server, in a background thread: the unit parser (else the first typed "22 mm" waits for it,
    0.4-1.1 s), the case reader's first read (``scipy.fft`` for the solver options' grid sizes) and the contact
    kernels in this process (else the first change loads them); then the garbage collector is back
    (:func:`resume_gc`)."""
    if _warmed.is_set():
        return
    _warmed.set()

    from ..io.case_reading import default_contact_case
    from ..io.units import unit_registry
    from .session import REFUSED
    from .views import contact_view

    def run() -> None:
        try:
            unit_registry()
            default_contact_case()  # the case reader's first read (a design from the start's cache had none)
            try:
                contact_view(design.case).curve  # noqa: B018
            except REFUSED:  # a design that does not solve: the page says why, at its first change too
                pass
        finally:
            resume_gc()  # the start is over: its imports done

    threading.Thread(target=run, name="ringtire-warm-up", daemon=True).start()
