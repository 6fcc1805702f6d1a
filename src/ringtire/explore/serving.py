"""Serving the explorer: :func:`serve` listens at once, answering the page's HTML and BokehJS while the server
imports Bokeh and builds the first page in the background, then switches to Bokeh's server
(:mod:`~ringtire.explore.documents`).

Importing Bokeh and the page's modules takes the server ~1 s, building the first page another 0.3-0.5 s: the
browser loads and evaluates BokehJS (~1.6 MB) meanwhile, on the other core. The page is this module's HTML:
BokehJS, Bokeh's widgets and a script that asks for the page's session (``/rt-session``, answered once the
Bokeh server is up and the page is built) as soon as the HTML arrives, then connects to it and draws the
document. Only Tornado is imported here (it is light, and Bokeh's server runs on it), and the start's own module.
"""

from __future__ import annotations

import asyncio
import sys
import threading
import webbrowser
import zlib
from collections.abc import Callable
from concurrent.futures import Future
from importlib.metadata import version
from importlib.util import find_spec
from pathlib import Path
from typing import Any

from tornado.httpserver import HTTPServer
from tornado.ioloop import IOLoop
from tornado.locks import Event
from tornado.routing import Router
from tornado.web import Application, RequestHandler, StaticFileHandler

from .startup import pause_gc, resume_gc

if find_spec("bokeh") is None:  # the extra ``app``; the command line says how to install it
    raise ImportError("No module named 'bokeh'")

__all__ = ["serve", "read_scripts", "import_bokeh_models", "PAGE_HTML", "SESSION_PATH", "SCRIPTS"]

#: The page's request for its session (see :class:`~ringtire.explore.documents.SessionTokenHandler`).
SESSION_PATH = "/rt-session"
#: Bokeh's scripts and styles, served from its package (found without importing it).
STATIC = Path(find_spec("bokeh").submodule_search_locations[0]) / "server" / "static"
_V = version("bokeh")  # in the scripts' addresses: the browser may keep them (Tornado's static files)
#: The page: BokehJS and its widgets (the page has no tables, no WebGL, no TeX: Bokeh's own page of a server
#: session loads those too, ~2.3 MB more), the session asked for before the scripts load, the document drawn
#: into ``#rt-root`` once both are there.
PAGE_HTML = f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>ringtire explore</title>
<link rel="icon" href="data:,">
<style>html, body {{display: flow-root; box-sizing: border-box; height: 100%; margin: 0; padding: 0;}}</style>
<script>window.rtSession = fetch("{SESSION_PATH[1:]}", {{cache: "no-store"}}).then((r) => r.json());</script>
<script src="static/js/bokeh.min.js?v={_V}"></script>
<script src="static/js/bokeh-widgets.min.js?v={_V}"></script>
</head>
<body>
<div id="rt-root" style="display: contents;"></div>
<script>
window.rtSession.then((s) => Bokeh.embed.embed_items({{}}, [{{token: s.token, elementid: "rt-root", use_for_title: false}}]));
</script>
</body>
</html>
"""


class PageHandler(RequestHandler):
    """``GET /``: the page (see :data:`PAGE_HTML`)."""

    def get(self) -> None:
        self.set_header("Cache-Control", "no-store")
        self.write(PAGE_HTML)


#: The page's scripts (see :data:`PAGE_HTML`), served by :class:`ScriptHandler`.
SCRIPTS = ("bokeh.min.js", "bokeh-widgets.min.js")
#: The start's longest pause of Python's garbage collector [s] (see :func:`~ringtire.explore.startup.pause_gc`).
GC_PAUSE_LATEST_S = 30.0


def read_scripts() -> dict[str, Future]:
    """Each of :data:`SCRIPTS` as (its bytes, gzip-compressed too), read and compressed in a thread (~20 ms, most of
    it outside Python's lock)."""
    scripts: dict[str, Future] = {name: Future() for name in SCRIPTS}

    def read() -> None:
        for name, future in scripts.items():
            try:
                plain = (STATIC / "js" / name).read_bytes()
                future.set_result((plain, zlib.compress(plain, 1, wbits=31)))
            except BaseException as err:  # the request raises it
                future.set_exception(err)

    threading.Thread(target=read, name="ringtire-scripts", daemon=True).start()
    return scripts


def import_bokeh_models() -> None:
    """Import Bokeh's models (``bokeh.models``, once) without the signature Bokeh gives the ``__init__`` of each of
    its model classes as the class is defined (from ``Model.parameters()``: every property's default and the type
    link of its documentation, ~0.15 s of the ~0.9 s of CPU the server spends importing Bokeh and the page's modules
    before it can answer the first page). Only ``help()`` and ``inspect.signature`` of a model class tell the
    difference, in this process; ``Model.parameters`` is Bokeh's own again after the import."""
    from bokeh.model import Model

    own = Model.__dict__.get("parameters")
    lean = "bokeh.models" not in sys.modules and isinstance(own, classmethod)  # (else: imported already; another Bokeh)
    if lean:
        Model.parameters = classmethod(lambda cls: [])  # type: ignore[assignment,method-assign]
    try:
        import bokeh.models  # noqa: F401
    finally:
        if lean:
            Model.parameters = own  # type: ignore[method-assign]


class ScriptHandler(RequestHandler):
    """``GET /static/js/<one of SCRIPTS>``: the script from memory in one write, gzip-compressed when the browser
    takes it (a third of the bytes). Tornado's static files go out in 64 kB pieces, each waiting for the server's
    loop, which shares Python's lock with the import of Bokeh then: the page's 1.65 MB of scripts reached the
    browser 0.3-0.7 s after it asked for them, now 0.05-0.3 s (measured in the browser at load 1.4-3)."""

    def initialize(self, scripts: dict[str, Future]) -> None:
        self.scripts = scripts

    def compute_etag(self) -> None:  # the address holds Bokeh's version: no need to hash the body
        return None

    async def get(self, name: str) -> None:
        plain, packed = await asyncio.wrap_future(self.scripts[name])
        self.set_header("Content-Type", "text/javascript; charset=utf-8")
        self.set_header("Cache-Control", "public, max-age=31536000, immutable")
        self.set_header("Vary", "Accept-Encoding")
        if "gzip" in self.request.headers.get("Accept-Encoding", ""):
            self.set_header("Content-Encoding", "gzip")
            self.write(packed)
        else:
            self.write(plain)


class WaitingHandler(RequestHandler):
    """Any other request while Bokeh's server is not up yet: waits for it, then has the browser ask again."""

    def initialize(self, ready: Event) -> None:
        self.ready = ready

    async def get(self) -> None:
        await self.ready.wait()
        self.redirect(self.request.uri or "/")


class Switch(Router):
    """The server's router: the page and Bokeh's static files from the start, every other request to Bokeh's
    server once :attr:`route` (a request -> its handler) is set, and waiting for it until then."""

    def __init__(self, ready: Event, scripts: dict[str, Future]) -> None:
        self.route: Callable[[Any], Any] | None = None
        names = "|".join(name.replace(".", r"\.") for name in scripts)
        self.early = Application([
            (r"/", PageHandler),
            (rf"/static/js/({names})", ScriptHandler, {"scripts": scripts}),
            (r"/static/(.*)", StaticFileHandler, {"path": str(STATIC)}),
            (r".*", WaitingHandler, {"ready": ready}),
        ])  # fmt: skip

    def find_handler(self, request: Any, **kwargs: Any) -> Any:
        if self.route is None or request.path == "/" or request.path.startswith("/static/"):
            return self.early.find_handler(request, **kwargs)
        return self.route(request)


def serve(
    case_path: str | Path | None, *, host: str, port: int, show: bool, views: Callable[[], None] = lambda: None
) -> None:
    """Serve the page until interrupted (Ctrl-C); ``views()`` first, the first views computed ahead
    (:func:`~ringtire.explore.startup.views_ahead`). Listens at once; Bokeh's server follows (see the module's
    docstring)."""
    pause_gc()
    loop = IOLoop.current()
    loop.call_later(GC_PAUSE_LATEST_S, resume_gc)  # a page that never loads
    ready = Event()
    switch = Switch(ready, read_scripts())
    http_server = HTTPServer(switch)
    http_server.listen(port, address=host)
    if show:
        shown = f"[{host}]" if ":" in host else host
        threading.Thread(target=webbrowser.open, args=(f"http://{shown}:{port}/",), daemon=True).start()
    failed: list[BaseException] = []

    def fail(err: BaseException) -> None:
        failed.append(err)
        loop.stop()

    def install(documents: Any) -> None:  # on the server's loop: Bokeh's server needs it
        try:
            switch.route = documents.bokeh_server(
                case_path, host=host, port=port, http_server=http_server, first=views, session_path=SESSION_PATH
            )
        except BaseException as err:
            fail(err)
            return
        ready.set()

    def start() -> None:  # in a thread: the loop answers the browser meanwhile
        try:
            import_bokeh_models()
            from . import documents
        except BaseException as err:
            loop.add_callback(fail, err)
            return
        loop.add_callback(install, documents)

    threading.Thread(target=start, name="ringtire-import", daemon=True).start()
    loop.start()
    if failed:
        raise failed[0]
