"""One user's exploration, without a page: the design, its views, the pinned reference and the background work.

:class:`Session` is what the page calls: :meth:`Session.change` sets an input (validated by the case
reader and solved; a refused value keeps the last good design and result and returns the message to show
next to the input), :meth:`Session.pin` keeps the current design as the reference drawn in grey,
:meth:`Session.case_file` / :meth:`Session.results_json` are the downloads and :meth:`Session.upload` reads
a case file. The fast views are computed in the call; the slow ones (:func:`~ringtire.explore.views.rolling_view`)
by a :class:`LatestOnly` runner in a background thread, a newer change cancelling the older computation.
"""

from __future__ import annotations

import json
import pickle
import threading
import warnings
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..exceptions import ConvergenceError, ModelValidityWarning, ParameterError
from ..io.case_writing import case_to_dict
from ..io.documents import jsonable
from .design import Design, parse_upload
from .views import NUMBERS, Cancelled, ContactView, RollingView, contact_view, rolling_view

__all__ = [
    "Session",
    "LatestOnly",
    "Snapshot",
    "REFUSED",
    "first_views",
    "keep_first_views",
    "keep_demo_design",
    "start_design",
]

#: What a change may raise and be a refused value rather than a broken page: the library's own errors and
#: the numerical ones (as a design study counts a failed design).
REFUSED = (ParameterError, ConvergenceError, ValueError, ArithmeticError)


class LatestOnly:
    """Runs one job at a time in a background thread; submitting a job cancels the one before it.

    A job is ``fn(cancelled)``, with ``cancelled()`` true once a newer job has been submitted: the job checks
    it between its steps and raises :class:`~ringtire.explore.views.Cancelled` to stop. ``on_done(result)``
    is called (in the worker thread) only for the newest job; ``on_error(exc)`` likewise for its failures.
    """

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ringtire-explore")
        self._lock = threading.Lock()
        self._generation = 0
        self.cancelled_jobs = 0  # jobs that stopped at a check because a newer one came

    def submit(
        self, fn: Callable[[Callable[[], bool]], Any], on_done: Callable[[Any], None],
        on_error: Callable[[BaseException], None] | None = None,
    ) -> Future:  # fmt: skip
        with self._lock:
            self._generation += 1
            mine = self._generation

        def stale() -> bool:
            return self._generation != mine

        def run() -> None:
            if stale():  # replaced before it started
                self.cancelled_jobs += 1
                return
            try:
                result = fn(stale)
            except Cancelled:
                self.cancelled_jobs += 1
                return
            except Exception as err:  # reported to the newest job's owner, never lost in the thread
                if not stale() and on_error is not None:
                    on_error(err)
                return
            if not stale():
                on_done(result)

        return self._pool.submit(run)

    @property
    def generation(self) -> int:
        return self._generation

    def shutdown(self, wait: bool = True) -> None:
        """Stop: whatever runs is stale, and is waited for unless ``wait`` is false (it then ends at its next
        check, in its thread)."""
        with self._lock:
            self._generation += 1
        self._pool.shutdown(wait=wait, cancel_futures=True)


def _warned(fn: Callable[[Any], Any], arg: Any) -> tuple[Any, tuple[str, ...]]:
    """``fn(arg)`` and the model's warnings it gave (each once, as one line)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ModelValidityWarning)
        out = fn(arg)
    lines = [" ".join(str(w.message).split()) for w in caught if issubclass(w.category, ModelValidityWarning)]
    return out, tuple(dict.fromkeys(lines))


#: The first views of the last few starting designs, by their case-file text: every new page of a server starts
#: from the same case, and the views are immutable (shared between sessions, never changed).
_FIRST_VIEWS: dict[str, tuple[ContactView, tuple[str, ...]]] = {}
_FIRST_VIEWS_KEPT = 4


def first_views(design: Design) -> tuple[ContactView, tuple[str, ...]]:
    """The first views of ``design`` and the model's warnings on it, computed once per starting design."""
    key = design.to_toml()
    if key not in _FIRST_VIEWS:
        keep_first_views(key, _warned(contact_view, design.case))
    return _FIRST_VIEWS[key]


def keep_first_views(key: str, views: tuple[ContactView, tuple[str, ...]]) -> None:
    """Keep the first views of the design whose case-file text is ``key`` (computed elsewhere: in a process started
    with the server, see :mod:`ringtire.explore.startup`)."""
    if key not in _FIRST_VIEWS and len(_FIRST_VIEWS) >= _FIRST_VIEWS_KEPT:
        _FIRST_VIEWS.pop(next(iter(_FIRST_VIEWS)))
    _FIRST_VIEWS[key] = views


#: The demo tire's design, pickled (each session unpickles a design of its own: it changes with its page), as the
#: start computed it (see :mod:`~ringtire.explore.startup`): reading the demo's case builds its solver options,
#: whose grid sizes import ``scipy.fft`` (0.3-0.45 s of the server's, before the first page could be answered).
_DEMO_DESIGN: list[bytes] = []


def keep_demo_design(design: bytes) -> None:
    """Keep the demo tire's :class:`Design` (pickled) for the sessions that start from it."""
    _DEMO_DESIGN[:] = [design]


def start_design(case_path: str | Path | None) -> tuple[Design, str | None]:
    """A new session's design and the notice why its case file did not load (:meth:`Design.from_file`): the demo
    tire's from :func:`keep_demo_design` when kept (its case comes from the library's sources, which the start's
    cache is keyed by; a case file is read anew: a file it refers to may have changed)."""
    if case_path is None and _DEMO_DESIGN:
        return pickle.loads(_DEMO_DESIGN[0]), None
    return Design.from_file(case_path)


@dataclass(frozen=True, eq=False)
class Snapshot:
    """A design and its views, as pinned for comparison."""

    tables: dict[str, Any]
    contact: ContactView
    rolling: RollingView | None


class Session:
    """A user's exploration (see the module docstring). ``case_path``: the case file to start from (None: the
    demo tire); when it does not load, the demo tire is shown and :attr:`notice` says why. ``pending``: its first
    views are still being computed elsewhere (a second process, see :mod:`~ringtire.explore.startup`):
    :attr:`contact` is None until :meth:`take_first_views`."""

    def __init__(self, case_path: str | Path | None = None, *, pending: bool = False) -> None:
        self.design, self.notice = start_design(case_path)
        #: The model's warnings on the present design (e.g. a deflection beyond the small-displacement range).
        self.warnings: tuple[str, ...] = ()
        self.contact: ContactView | None = None
        if not pending:
            self.take_first_views()
        self.rolling: RollingView | None = None
        self.rolling_error: str | None = None
        self.reference: Snapshot | None = None
        self.runner = LatestOnly()

    def take_first_views(self) -> ContactView:
        """The first views of the starting design (computed here unless kept, :func:`keep_first_views`), unless the
        session has its views already."""
        if self.contact is None:
            self.contact, self.warnings = first_views(self.design)
        return self.contact

    # ------------------------------------------------------------------ changes
    def change(self, key: str, value: Any) -> str | None:
        """Set input ``key`` to ``value``: None when the design took it (the fast views are recomputed and
        the slow ones are stale until :meth:`start_rolling` runs), else the message to show at the input."""
        try:
            case = self.design.candidate(key, value)
            view, self.warnings = _warned(contact_view, case)
        except REFUSED as err:
            self.design.refuse(key, str(err))
            return self.design.errors[key]
        self.design.accept(key, case)
        self.contact = view
        self.rolling = None
        self.rolling_error = None
        return None

    def upload(self, content: bytes, name: str) -> str | None:
        """Replace the design by an uploaded case file: None, or the message why it was refused."""
        try:
            case = parse_upload(content, name)
            probe = Design.of(case)  # completed where the file has no tread, road or operating point
            view, self.warnings = _warned(contact_view, probe.case)
        except REFUSED as err:
            return " ".join(str(err).split())
        self.design.replace(probe)
        self.contact = view
        self.rolling = None
        self.rolling_error = None
        return None

    def start_rolling(self, on_done: Callable[[RollingView | None], None]) -> Future:
        """Compute the slow views of the present design in the background (cancelling any older run); then
        :attr:`rolling` (or :attr:`rolling_error`) is set and ``on_done(view or None)`` is called, only
        for the newest run."""
        case, delta = self.design.case, self.contact.point[0]

        def done(view: RollingView) -> None:
            self.rolling, self.rolling_error = view, None
            on_done(view)

        def failed(err: BaseException) -> None:
            self.rolling, self.rolling_error = None, " ".join(str(err).split())
            on_done(None)

        return self.runner.submit(lambda cancelled: rolling_view(case, delta, cancelled), done, failed)

    # ------------------------------------------------------------------ compare
    def pin(self) -> Snapshot:
        """Keep the present design and its views as the reference."""
        self.reference = Snapshot(self.design.tables(), self.contact, self.rolling)
        return self.reference

    def unpin(self) -> None:
        self.reference = None

    # ------------------------------------------------------------------ numbers and downloads
    def numbers(self) -> dict[str, float]:
        """The key numbers of the present design (SI; the slow ones once computed; none while its first views are
        pending)."""
        out = {} if self.contact is None else dict(self.contact.numbers)
        if self.rolling is not None:
            out.update(self.rolling.numbers)
        return {k: out[k] for k in NUMBERS if k in out}

    def case_file(self) -> str:
        """The present design as the text of a case file."""
        return self.design.to_toml()

    def results_json(self) -> str:
        """The present design's results as a JSON document: the key numbers with their units, the contact
        (as ``ringtire contact --json`` writes it), the Campbell diagram when computed, and the design."""
        from ..io.results import contact_result_to_json  # (not needed before a download)

        doc: dict[str, Any] = {
            "numbers": self.numbers(),
            "units": {k: NUMBERS[k][0] for k in self.numbers()},
            "contact": contact_result_to_json(self.contact.contact),
            "force_deflection": {"deflection": self.contact.curve[0], "force_z": self.contact.curve[1]},
            "case": case_to_dict(self.design.case),
        }
        if self.rolling is not None:
            doc["campbell"] = {
                "speed_m_s": self.rolling.speeds,
                "forward_hz": self.rolling.forward,
                "backward_hz": self.rolling.backward,
            }
        return json.dumps(jsonable(doc), indent=1, allow_nan=False)

    def close(self, wait: bool = True) -> None:
        """End the background work (see :meth:`LatestOnly.shutdown`)."""
        self.runner.shutdown(wait)
