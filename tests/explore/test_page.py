"""The page's models without a browser: its first version shows the key numbers, the rest follows."""

from __future__ import annotations

import asyncio
import gzip
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("bokeh")

from bokeh.document import Document  # noqa: E402
from bokeh.models import Plot  # noqa: E402

from ringtire.explore.app import Page  # noqa: E402
from ringtire.explore.session import Session  # noqa: E402
from ringtire.explore.views import CURVE_FIRST_POINTS, CURVE_POINTS  # noqa: E402


def test_the_first_page_holds_the_numbers_and_completing_it_adds_the_inputs_and_figures():
    page = Page(Session())
    doc = Document()
    doc.add_root(page.attach(None))
    try:
        first = set(doc.models)
        assert page.numbers.model in first and page.texts.carrier in first
        assert not page.sliders and not any(isinstance(m, Plot) for m in first)
        page.complete()
        whole = set(doc.models)
        assert first < whole
        assert page.sliders and all(slider in whole for slider in page.sliders.values())
        assert page.figures.curve in whole and page.figures.ring in whole
        assert page.numbers.model in whole and page.upload_box.input in whole
    finally:
        page.session.close()


def test_the_browser_painting_each_part_brings_the_next_the_inputs_before_the_figures():
    page = Page(Session())
    doc = Document()
    doc.add_root(page.attach(doc))
    whole: list[bool] = []
    page.when_whole = lambda: whole.append(True)
    try:
        assert doc.callbacks.js_event_callbacks["document_ready"]  # the browser says when the first version is drawn
        plots = lambda: [m for m in doc.models if isinstance(m, Plot)]  # noqa: E731
        page._drawn(1)  # the first version painted: the inputs and buttons
        models = set(doc.models)
        assert page.sliders and all(slider in models for slider in page.sliders.values())
        assert page.numbers.model in models and page.upload_box.input in models and not plots() and not whole
        page._drawn(2)  # the inputs painted: the figures
        assert page.figures.curve in plots() and page.figures.campbell in plots() and whole == [True]
        page._drawn(3)  # the figures painted: nothing more
        assert whole == [True]
    finally:
        page.session.close()


def test_a_change_draws_the_curve_from_half_its_points_then_from_all():
    page = Page(Session())
    Document().add_root(page.attach(None))  # no server session: the next tick's drawing runs at once
    try:
        page.complete()
        drawn: list[int] = []
        rows = page.figures.curve_rows
        set_rows = rows.set
        rows.set = lambda **lines: (drawn.append(len(lines["curve"][0])), set_rows(**lines))[1]
        page.change("foundation.k_r", 1.1 * page.session.design.value("foundation.k_r"))
        assert drawn == [CURVE_FIRST_POINTS + 1, CURVE_POINTS + 1]
        assert np.array_equal(rows.source.data["ys"][rows.names.index("curve")], page.session.contact.curve[1])
    finally:
        page.session.close()


class _Socket:
    def __init__(self) -> None:
        self.nodelay: list[bool] = []

    def set_nodelay(self, value: bool) -> None:
        self.nodelay.append(value)


class _Session:
    def __init__(self) -> None:
        self.connections: list = []

    def subscribe(self, connection) -> None:
        self.connections.append(connection)


def test_the_servers_websockets_send_without_waiting_for_acks():
    from bokeh.application import Application
    from tornado.ioloop import IOLoop

    from ringtire.explore.documents import Tornado

    app = Tornado({"/": Application()})
    app.initialize(IOLoop.current())
    socket, session = _Socket(), _Session()
    connection = app.new_connection(None, socket, None, session)
    assert socket.nodelay == [True]  # Nagle's algorithm off: a redraw's frames leave at once
    assert session.connections == [connection]


def test_the_pages_scripts_come_from_memory_gzipped_for_a_browser_that_takes_it():
    from tornado.httpclient import AsyncHTTPClient
    from tornado.httpserver import HTTPServer
    from tornado.locks import Event
    from tornado.netutil import bind_sockets

    from ringtire.explore.serving import SCRIPTS, STATIC, Switch, read_scripts

    async def fetch_all() -> list:
        [sock] = bind_sockets(0, "127.0.0.1")
        server = HTTPServer(Switch(Event(), read_scripts()))
        server.add_sockets([sock])
        port = sock.getsockname()[1]
        client = AsyncHTTPClient(force_instance=True)
        try:
            return [
                await client.fetch(
                    f"http://127.0.0.1:{port}/static/js/{name}?v=1",
                    decompress_response=False,
                    headers={"Accept-Encoding": encoding},
                )  # fmt: skip
                for name in SCRIPTS
                for encoding in ("gzip, deflate", "identity")
            ]
        finally:
            client.close()
            server.stop()

    replies = asyncio.run(fetch_all())
    for k, name in enumerate(SCRIPTS):
        script = (STATIC / "js" / name).read_bytes()
        packed, plain = replies[2 * k], replies[2 * k + 1]
        assert packed.headers["Content-Encoding"] == "gzip" and gzip.decompress(packed.body) == script
        assert len(packed.body) < len(script) / 2
        assert "Content-Encoding" not in plain.headers and plain.body == script
        assert packed.headers["Content-Type"].startswith("text/javascript")


#: In a new interpreter: Bokeh's models imported as the server imports them; the number of parameters of a model's
#: ``__init__`` signature, of its ``parameters()`` and of ``figure.line``'s, then whether a model is made as usual.
_LEAN_IMPORT = """
import inspect
from bokeh.model import Model
from ringtire.explore.serving import import_bokeh_models
own = Model.__dict__["parameters"]
import_bokeh_models()
from bokeh.models import Slider
import bokeh.plotting
print(Model.__dict__["parameters"] is own, len(Slider.__init__.__signature__.parameters), len(Slider.parameters()),
      len(inspect.signature(bokeh.plotting.figure.line).parameters), Slider(start=0, end=1, value=0.5).value)
"""


def test_the_server_imports_bokehs_models_without_their_signatures_then_bokeh_is_its_own_again():
    src = str(Path(__file__).resolve().parents[2] / "src")
    out = subprocess.run([sys.executable, "-c", _LEAN_IMPORT], capture_output=True, text=True, check=True,
                         env=dict(os.environ, PYTHONPATH=src)).stdout.split()  # fmt: skip
    restored, signature, parameters, line, value = out
    assert restored == "True" and signature == "0" and float(value) == 0.5
    assert int(parameters) > 0 and int(line) > 0  # Bokeh's own parameters() after the import (the glyph methods')
