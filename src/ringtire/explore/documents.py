"""The Bokeh side of serving the explorer: the pages, each built ahead of its request (:class:`Spares`), their
documents handed to the browser in the order that lets the server and the browser work side by side, and the
Bokeh server application that :mod:`~ringtire.explore.serving` switches to once this module is imported.

A new page's path, as the browser sees it (see :mod:`~ringtire.explore.serving` for the page's HTML): while it
loads and evaluates BokehJS (~1.6 MB, 0.3-0.6 s), it asks for its session (:class:`SessionTokenHandler`); the
server waits for the page built ahead in a thread, puts it into the session's document and serialises that in
a thread (:class:`FirstPull`); the browser then connects, pulls the document over the websocket and builds it
into views: its first version, the title and the key numbers (0.1-0.2 s; the whole page took 0.6-1.1 s). Once
that is painted, the inputs follow, once those are, the figures (the browser says when, see
:class:`~ringtire.explore.widgets.Stages`), then the page's slow views start, and the next spare page later.
"""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Callable
from concurrent.futures import Future
from pathlib import Path
from typing import Any

from bokeh.application import Application
from bokeh.application.handlers import FunctionHandler
from bokeh.document import Document
from bokeh.server.server import BaseServer
from bokeh.server.tornado import BokehTornado
from bokeh.server.views.session_handler import SessionHandler
from bokeh.settings import settings as bokeh_settings
from tornado.httpserver import HTTPServer
from tornado.httputil import HTTPServerRequest
from tornado.ioloop import IOLoop

from .app import TITLE, Page
from .session import Session
from .startup import warm_up

__all__ = ["Spares", "FirstPull", "Tornado", "SessionTokenHandler", "bokeh_server"]

#: Delay between a page's figures sent to the browser (its inputs drawn) and the building of the next spare page
#: [s] (it shares Python's lock with the server for 0.3-0.5 s: not while the page's slow views and first changes
#: come; a change typed 1-2 s after the drawing waited 0.5 s for it), and the longest wait for that drawing.
REFILL_DELAY_S = 5.0
REFILL_LATEST_S = 10.0


class FirstPull:
    """The document of a new page serialised in a background thread, in the time the browser spends evaluating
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
    no other thread sees them): building the ~210 Bokeh models and the first design's numbers into them takes
    0.25-0.5 s, in which the server would answer nothing, not even the browser's requests for BokehJS (a page's
    request waits for its first version only, the thread then builds the rest: :meth:`Page.build_rest`). The first
    is started with the server (``first()`` before it: the first views, see :func:`bokeh_server`); the next a
    while after the page just handed out is drawn, so that the page's first changes are not held up by it."""

    def __init__(self, case_path: str | Path | None, first: Callable[[], None] = lambda: None) -> None:
        self.case_path = case_path
        self.spare: Future | None = None
        self.refill(first)

    def build(self, before: Callable[[], None] = lambda: None) -> Page:
        """A page, once ``before()`` has kept the first views; built (with its inputs) while ``before()`` waits for a
        second process that computes them (``before.computing``, :class:`~ringtire.explore.startup.FirstViews`):
        this process is otherwise idle then, and the page's ~0.1 s of building is off the start's critical path."""
        if not getattr(before, "computing", False):
            before()
            return Page(Session(self.case_path))
        page = Page(Session(self.case_path, pending=True))
        page.build_inputs()
        before()
        page.take_first_views()
        return page

    def refill(self, before: Callable[[], None] = lambda: None) -> None:
        if self.spare is None:
            self.spare = Future()
            threading.Thread(
                target=self._build_into, args=(self.spare, before), name="ringtire-page", daemon=True
            ).start()

    def _build_into(self, future: Future, before: Callable[[], None]) -> None:
        try:
            page = self.build(before)
        except BaseException as err:  # the request that takes it raises it
            future.set_exception(err)
            return
        future.set_result(page)  # its first version: the request need not wait for the rest
        try:
            page.build_rest()
        except Exception:  # built again, and raised, where the page is completed
            pass

    async def built(self) -> None:
        """Wait, without holding up the server, until the next page is built (or failed building)."""
        self.refill()
        assert self.spare is not None
        await asyncio.wait([asyncio.wrap_future(self.spare)])

    def page(self, doc: Document) -> None:
        """A new session's page (one per browser tab), into its document ``doc``: the spare page, whose build its
        request has waited for (:class:`SessionTokenHandler`), serialised for the browser's first pull."""
        self.refill()
        built, self.spare = self.spare, None
        doc.title = TITLE
        page = built.result()
        doc.add_root(page.attach(doc))
        if doc.session_context is None:
            page.complete()
            page.start_rolling()
            return
        # A closed tab does not hold the server until its background step ends (up to seconds).
        doc.on_session_destroyed(lambda _ctx: page.session.close(wait=False))
        loop = IOLoop.current()
        FirstPull(doc)

        def whole() -> None:  # the page's figures are sent (its inputs are in the browser): its slow views
            page.start_rolling()
            # Once per server, the kernels and the unit parser for the first change: not while the browser builds
            # the page's first parts (~1 s of both cores: the two would share them).
            warm_up(page.session.design)
            loop.call_later(REFILL_DELAY_S, self.refill)

        page.when_whole = whole
        loop.call_later(REFILL_LATEST_S, self.refill)  # a page that never loads


class Tornado(BokehTornado):
    """Bokeh's server application, its websockets sending each message at once (``TCP_NODELAY``).

    Tornado leaves Nagle's algorithm on unless told otherwise, and Bokeh does not tell it: the frames of a redraw's
    message, written just after the acknowledgement of the slider's change, waited in the server's socket for the
    browser's delayed ACK of that one (~40 ms on Linux) before they went out."""

    def new_connection(self, protocol: Any, socket: Any, application_context: Any, session: Any) -> Any:
        socket.set_nodelay(True)
        return super().new_connection(protocol, socket, application_context, session)


class SessionTokenHandler(SessionHandler):
    """``GET /rt-session`` (the page's first request): a new server session for a page, once its spare page is
    built (waited for without holding up the server), as ``{"token": ...}`` for BokehJS to connect with."""

    def initialize(self, *args: Any, spares: Spares | None = None, **kwargs: Any) -> None:
        self.spares = spares

    async def get(self) -> None:
        if self.spares is not None:
            await self.spares.built()
        session = await self.get_session()
        self.set_header("Cache-Control", "no-store")
        self.write({"token": session.token})


def bokeh_server(
    case_path: str | Path | None, *, host: str, port: int, http_server: HTTPServer, first: Callable[[], None],
    session_path: str,
) -> Callable[[HTTPServerRequest], Any]:  # fmt: skip
    """Start the Bokeh server of the explorer on the current IOLoop and ``http_server`` (already listening), its
    first page building (after ``first()``, the first views computed ahead); the route of a request to its
    handler (``session_path``: :class:`SessionTokenHandler`)."""
    # Bokeh checks every model of a new page for mistakes of the page's author (0.1-0.2 s a page): the page's
    # models are the same on every page, and the browser tests draw them.
    bokeh_settings.perform_document_validation.set_value(False)
    spares = Spares(case_path, first=first)
    origins = [f"{host}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"]
    tornado_app = Tornado({"/": Application(FunctionHandler(spares.page))}, extra_websocket_origins=origins)
    server = BaseServer(IOLoop.current(), tornado_app, http_server)
    server.start()
    kwargs = {"application_context": tornado_app.applications["/"], "bokeh_websocket_path": "/ws", "spares": spares}

    def route(request: HTTPServerRequest) -> Any:
        if request.path == session_path:
            return tornado_app.get_handler_delegate(request, SessionTokenHandler, kwargs)
        return tornado_app.find_handler(request)

    route.server = server  # type: ignore[attr-defined]  # kept with the route, as long as it serves
    return route
