"""The start of ``ringtire explore``: the first design's views computed in a second process, the rest warmed up
once the first page is in the browser.

Before it can answer a page, the server imports Panel and Bokeh (~1 s) and the first design needs its contact
views (loading the compiled kernels from Numba's cache and the solves, 0.5-0.9 s). Both hold Python's lock, so
a thread would not run them side by side; a forked child computes the views on the other core and hands them
over through a pipe (:func:`views_ahead`), to the sessions' cache of first views. The server's own process then
has not loaded the kernels yet: :func:`warm_up` loads them (and builds the unit parser) in a background thread
once the first page is drawn, before the first change needs them.
"""

from __future__ import annotations

import os
import pickle
import sys
import threading
import traceback
from collections.abc import Callable
from pathlib import Path

from ..io.units import unit_registry
from .design import Design
from .session import REFUSED, first_views, keep_first_views
from .views import contact_view

__all__ = ["views_ahead", "warm_up"]

_warmed = threading.Event()


def _first_payload(case_path: str | Path | None) -> bytes:
    design, _ = Design.from_file(case_path)
    views = first_views(design)
    views[0].curve  # noqa: B018 (computed here, as it is part of the first page)
    return pickle.dumps((design.to_toml(), views), protocol=pickle.HIGHEST_PROTOCOL)


def views_ahead(case_path: str | Path | None) -> Callable[[], None]:
    """Start computing the first views of ``case_path``'s design in a forked process; the function returned waits
    for them and keeps them for the sessions (a child that failed leaves the sessions to compute them). Without
    ``os.fork`` (Windows) the function does nothing."""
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
        if payload:
            key, views = pickle.loads(payload)
            keep_first_views(key, views)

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
