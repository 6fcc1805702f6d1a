"""Serving the explorer's pages: each built ahead of its request, handed to the browser in the order that lets the
server and the browser work side by side (see :class:`Spares`), and :func:`serve`.

A new page's path, as the browser sees it: the HTML of an empty page at once; BokehJS and Panel's scripts
(~2.5 MB, 0.4-0.7 s to load and evaluate), meanwhile the server puts the page, built ahead in a thread, into
the session's document and serialises it in a thread (:class:`FirstPull`); the document, pulled over the
websocket and built into views by BokehJS (0.4-0.6 s); the page's slow views and the next spare page once
it is drawn.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import Future
from pathlib import Path
from typing import Any

import panel as pn
from bokeh.document import Document
from bokeh.models import Column as BkColumn
from bokeh.settings import settings as bokeh_settings
from tornado.ioloop import IOLoop

from .app import TITLE, Page
from .session import Session
from .startup import warm_up

__all__ = ["Spares", "FirstPull", "serve"]

#: Delay between a page's first drawing in the browser and the building of the next spare page [s] (it shares
#: Python's lock with the server for 0.3-0.5 s: not while the page's slow views and first changes come; a
#: change typed 1-2 s after the drawing waited 0.5 s for it), and the longest wait for that drawing.
REFILL_DELAY_S = 5.0
REFILL_LATEST_S = 10.0
#: Delay between a page's filling and the start of the server's warm-up (:func:`~ringtire.explore.startup.warm_up`,
#: once per server) [s]: the browser then has BokehJS and the page's document, and builds and draws it for ~1 s,
#: a time in which the server has nothing else to do.
WARM_UP_DELAY_S = 0.6
#: How often a page's request looks whether its page is built [ms].
FILL_POLL_MS = 20


class FirstPull:
    """The document of a new page serialised in a background thread, in the ~0.5 s the browser spends evaluating
    BokehJS, for the browser's first pull of it (else 0.15-0.25 s of the server's after the browser asks).

    The document is quiet then (no browser connected, the page's callbacks start once it is drawn); a change
    from now on, or a failure of the thread, makes the first pull serialise it anew, as Bokeh does."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc
        self.stale = False
        self.result: Any = None
        self.done = threading.Event()
        doc.on_change(self._changed)
        doc.to_json = self._to_json  # the pull's own call (bokeh.protocol.messages.pull_doc_reply), once
        threading.Thread(target=self._serialise, name="ringtire-first-pull", daemon=True).start()

    def _changed(self, _event: Any) -> None:
        self.stale = True

    def _serialise(self) -> None:
        try:
            self.result = Document.to_json(self.doc)
        except Exception:  # a change in the middle of it: the pull serialises it anew
            self.stale = True
        self.done.set()

    def _to_json(self, *, deferred: bool = True) -> Any:
        del self.doc.to_json
        self.doc.remove_on_change(self._changed)
        self.done.wait()
        if deferred and not self.stale and self.result is not None:
            return self.result
        return self.doc.to_json(deferred=deferred)


class Spares:
    """Pages built ahead of their requests, each in a background thread (its models belong to no document yet, so
    no other thread sees them): building the ~300 Bokeh models and the first design's numbers into them takes
    0.3-0.5 s, in which the server would answer nothing, not even the browser's requests for BokehJS. The first
    is started with the server (``first()`` before it: the first views, see :func:`serve`); the next a while
    after the page just handed out is drawn, so that the page's first changes are not held up by it."""

    def __init__(self, case_path: str | Path | None, first: Callable[[], None] = lambda: None) -> None:
        self.case_path = case_path
        self.spare: Future | None = None
        self.refill(first)

    def build(self, before: Callable[[], None] = lambda: None) -> Page:
        before()
        return Page(Session(self.case_path))

    def refill(self, before: Callable[[], None] = lambda: None) -> None:
        if self.spare is None:
            self.spare = Future()
            threading.Thread(
                target=self._build_into, args=(self.spare, before), name="ringtire-page", daemon=True
            ).start()

    def _build_into(self, future: Future, before: Callable[[], None]) -> None:
        try:
            future.set_result(self.build(before))
        except BaseException as err:  # the request that takes it raises it
            future.set_exception(err)

    def page(self) -> None:
        """A new session's page (one per browser tab), into Panel's current document: an empty root at once, for
        the answer to the browser's request, and the spare page in it on a later tick of the server, once built
        (attaching ~300 models to the document takes 0.05-0.1 s, and Panel's look for stylesheets among them at
        the answer as much again), while the browser loads BokehJS; the browser then asks for the document and
        mostly gets it whole."""
        doc = pn.state.curdoc
        self.refill()
        built, self.spare = self.spare, None
        doc.title = TITLE
        root = BkColumn(children=[])
        doc.add_root(root)
        if doc.session_context is None:
            page = built.result()
            root.children = [page.attach(None)]
            page.start_rolling()
            return

        def fill() -> None:
            if not built.done():
                doc.add_timeout_callback(fill, FILL_POLL_MS)
                return
            page = built.result()
            # A closed tab does not hold the server until its background step ends (up to seconds).
            doc.on_session_destroyed(lambda _ctx: page.session.close(wait=False))
            root.children = [page.attach(doc)]
            loop.call_later(WARM_UP_DELAY_S, lambda: warm_up(page.session.design))
            pages.append(page)
            if drawn_already:  # the browser drew the empty page: the page came to it as a change
                page.start_rolling()
            else:
                FirstPull(doc)

        def drawn() -> None:  # the page is in the browser: its slow views have a page to go to
            drawn_already.append(True)
            if pages:
                pages[0].start_rolling()
            loop.call_later(REFILL_DELAY_S, self.refill)

        loop, pages, drawn_already = IOLoop.current(), [], []
        doc.add_next_tick_callback(fill)
        pn.state.onload(drawn)
        loop.call_later(REFILL_LATEST_S, self.refill)  # a page that never loads


def serve(
    case_path: str | Path | None, *, host: str, port: int, show: bool, views: Callable[[], None] = lambda: None
) -> None:
    """Serve the page until interrupted (Ctrl-C); ``views()`` first, the first views computed ahead
    (:func:`~ringtire.explore.startup.views_ahead`)."""
    pn.extension(notifications=False)
    # Bokeh checks every model of a new page for mistakes of the page's author (0.1-0.2 s a page): the page's
    # models are the same on every page, and the browser tests draw them.
    bokeh_settings.perform_document_validation.set_value(False)
    # The first page is built while the server starts, after the first design's views, which are computed
    # meanwhile in a second process (ringtire.explore.startup).
    spares = Spares(case_path, first=views)
    pn.serve(
        {"/": spares.page}, address=host, port=port, show=show, title=TITLE,
        websocket_origin=[f"{host}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"], print_url=False,
    )  # fmt: skip
