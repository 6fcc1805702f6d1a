"""The explorer's page (on Bokeh): inputs bound to a :class:`~ringtire.explore.session.Session`, and its views.

With :mod:`~ringtire.explore.figures`, :mod:`~ringtire.explore.widgets` and :mod:`~ringtire.explore.documents`, the
only modules of ringtire that import Bokeh (the optional extra ``app``). Every input is a text box (a number in SI
units or a string with a unit, read by the case reader) with a slider under it, or a selection; a refused value
shows the library's message under the input and the views keep the last good design. The fast views are redrawn in
the change's callback by replacing the data of their sources (the contact views and the force-deflection line from
half its points in one message to the browser, the whole line in a second); the slow ones (critical speed, Campbell,
rolling resistance) come from the session's background runner, with a busy indicator, and are handed to the page on
Bokeh's next tick.
"""

from __future__ import annotations

import html
import math
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from bokeh.models import Button, Div, Select, Slider, TextInput
from bokeh.models import Column as BkColumn
from bokeh.models import Row as BkRow

from .batching import held
from .design import Input
from .figures import COLORS, GREY, Figures
from .session import Session
from .views import NUMBERS, ContactView, RollingView
from .widgets import Stages, TextBox, Texts, UploadBox, download_button

__all__ = ["Page", "css_class", "TITLE"]

#: Delay between a redraw and the start of the slow views' background run [ms].
SLOW_DELAY_MS = 150
TITLE = "ringtire explore"
#: Display units of the key numbers: name -> (factor from SI, unit shown).
SHOWN = {"contact_length": (1e3, "mm"), "deflection": (1e3, "mm"), "peak_pressure": (1e-3, "kPa"),
         "collapsed_arc": (180 / math.pi, "°"), "critical_speed": (3.6, "km/h")}  # fmt: skip


def css_class(key: str) -> str:
    """The CSS class of input ``key``'s widgets (``rt-ring-radius``), for tests and styling."""
    return "rt-" + key.replace(".", "-").replace("_", "-")


def _fmt(value: float | None) -> str:
    if value is None or not math.isfinite(value):
        return "—" if value is None or math.isnan(value) else "none below the search bound"
    return f"{value:.6g}"


def _joined(arcs: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The collapsed arcs, (points, 2) each, as one line with gaps (NaN) between them."""
    if not arcs:
        return np.zeros(0), np.zeros(0)
    gap = np.full((1, 2), np.nan)
    points = np.concatenate([part for arc in arcs for part in (gap, arc)][1:])
    return points[:, 0], points[:, 1]


def _error_html(message: str | None) -> str:
    """An input's error line (a span the page's tests find inside the pane's shadow root)."""
    return "" if not message else f"<span class='rt-error-text'>{html.escape(message)}</span>"


def _numbers_html(numbers: dict[str, float], reference: dict[str, float] | None, busy: bool) -> str:
    rows = []
    for name, (unit, label) in NUMBERS.items():
        value = numbers.get(name)
        shown = ""
        if name in SHOWN and value is not None and math.isfinite(value):
            factor, u = SHOWN[name]
            shown = f"{value * factor:.4g} {u}"
        ref = ""
        if reference is not None and reference.get(name) is not None:
            ref = f"<td style='color:{GREY}'>{_fmt(reference[name])}</td>"
        text = _fmt(value) if value is not None else ("computing…" if busy else "—")
        rows.append(f"<tr><td>{label}</td><td class='rt-num-{name}' id='rt-num-{name}'>{text}</td><td>{unit}</td>"
                    f"<td>{shown}</td>{ref}</tr>")  # fmt: skip
    return "<table class='rt-numbers'>" + "".join(rows) + "</table>"


class Page:
    """The widgets, figures and sources of one browser session, bound to its :class:`Session`: built without a
    document (ahead of its request, see :class:`Spares`), then :meth:`attach` ed to the session's.

    Built and sent in three parts, each once the browser has painted the last (:class:`Stages`, a part sent
    sooner is built before the last is painted): the first version of the page (:meth:`layout`: the title and the
    key numbers, with every text box of the page), the inputs and the buttons (:meth:`show_inputs`), the figures
    (:meth:`show_figures`, then ``when_whole()``: the slow views, the server's warm-up). The browser builds the
    figures' views in 0.5-0.8 s, the inputs' in 0.2-0.3 s: the inputs come that much sooner than with the figures.
    The parts but the first are built ahead (:meth:`build_rest`, in the thread that built the page, while its first
    version is on its way to the browser), else when they are first needed; :meth:`complete` puts in both."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.doc: Any = None
        self._syncing = False
        self.widgets: dict[str, Any] = {}
        self.errors: dict[str, TextBox] = {}
        self.sliders: dict[str, Slider] = {}
        self.texts = Texts()
        self.notice = self.texts.box(self._notice_html(), "rt-notice", sizing_mode="stretch_width")
        self.status = self.texts.box("<span class='rt-redraw-ms'>–</span> ms", "rt-status", width=90, height=24)
        # The busy indicator is a line of text in a pane of fixed size: a text change costs the browser ~10 ms,
        # where toggling a LoadingSpinner's CSS classes re-styled the whole page (120-160 ms each way).
        self.busy = False
        self.busy_pane = self.texts.box("", "rt-busy", width=170, height=24)
        self.numbers = self.texts.box("", "rt-numbers-pane", width=460, height=420)
        self.upload_box = UploadBox(self.texts, self.upload, self._on_doc)  # (its text box with the others)
        self._mark_busy()
        self._figures: Figures | None = None
        self._body: BkRow | None = None
        self._inputs_lock, self._figures_lock = threading.Lock(), threading.RLock()
        #: Run once the figures are sent (documents: the slow views, the warm-up, the next spare page).
        self.when_whole: Callable[[], None] = lambda: None
        self.stages = Stages(self._drawn)
        self.root = self.layout()

    def take_first_views(self) -> None:
        """A page built before its session's first views (:class:`~ringtire.explore.session.Session` ``pending``,
        the inputs built meanwhile): the views, its key numbers and the model's warnings on them."""
        self.session.take_first_views()
        self.notice.text = self._notice_html()
        self._numbers()

    def build_rest(self) -> None:
        """The inputs and the figures (see the class docstring), each once: in the thread that built the page, while
        its first version is on its way to the browser (they touch no model of that version: every text box is in
        it already), else when first needed."""
        self.build_inputs()
        self.figures  # noqa: B018 (built)

    def build_inputs(self) -> BkRow:
        """The buttons' bar and the inputs (once), in the page's body with the key numbers (the figures' place)."""
        with self._inputs_lock:
            if self._body is None:
                # One Bokeh column of Bokeh widgets (Panel would wrap each model in a pane of its own: ~7 ms each
                # on every new page), scrolled within the page's height.
                self.controls = BkColumn(children=self._inputs(), width=300, height=900, styles={"overflow-y": "auto"})
                self.bar = self._bar()
                body = BkRow(children=[self.controls, self.key_numbers])
                self.stages.watch(body)
                self._body = body
            return self._body

    @property
    def figures(self) -> Figures:
        """The figures, built with the present design's lines at the first call (and the grid of them with the key
        numbers, ``.views``)."""
        with self._figures_lock:  # (reentrant: the lines drawn here ask for the figures)
            if self._figures is None:
                self._figures = Figures()
                self._contact_lines()
                self._curve_lines()
                self.views = self._figures.grid(self.key_numbers)
            return self._figures

    def attach(self, doc: Any) -> BkColumn:
        """Bind the page to ``doc``, the document of its server session (None: none); its root, to add to it (its
        first version: see :meth:`layout`); the browser says when that is drawn (:meth:`_drawn`)."""
        self.doc = doc
        if doc is not None:
            self.stages.watch_document(doc)
        return self.root

    def show_inputs(self) -> None:
        """The buttons and the inputs in place of the first version (:meth:`layout`), the key numbers beside them."""
        body = self.build_inputs()
        whole = [self.title, self.notice.model, self.bar, body]
        if self.root.children != whole:
            self.root.children = whole

    def show_figures(self) -> None:
        """The figures (with the key numbers) beside the inputs."""
        self.show_inputs()
        body = self.build_inputs()
        children = [self.controls, self.figures and self.views]
        if body.children != children:
            body.children = children

    def complete(self) -> None:
        """The whole page in place of its first version, at once (a page without a browser; a browser's page gets
        its parts as it paints them, see :meth:`_drawn`)."""
        self.show_figures()

    def _drawn(self, parts: int) -> None:
        """The browser has painted ``parts`` parts of the page: the next (the inputs after the first version, the
        figures after the inputs)."""
        if parts == 1:
            self.show_inputs()
        elif parts == 2:
            self.show_figures()
            self.when_whole()

    # ---------------------------------------------------------------- inputs
    def _inputs(self) -> list[Any]:
        """The widgets of every input of the present design (a ply layup has inputs per ply)."""
        self.widgets, self.sliders, self.errors = {}, {}, {}
        return [w for spec in self.session.design.inputs for w in self._input(spec)]

    def _input(self, spec: Input) -> list[Any]:
        """The widgets of one input: Bokeh's own, whose callbacks run as soon as the browser's change arrives
        (Panel's widgets hold every change from the browser back for 50 ms)."""
        value = self.session.design.value(spec.key)
        cls = css_class(spec.key)
        if spec.choices is not None:
            widget = Select(title=spec.label, options=list(spec.choices), value=value, css_classes=[cls], width=280)
            widget.on_change("value", lambda _attr, _old, new, k=spec.key: self.change(k, new))
            self.widgets[spec.key] = widget
            return [widget]
        off = self._disabled(spec.key)  # as _sync_inputs keeps it: the first change must not re-style the inputs
        text = TextInput(title=f"{spec.label} [{spec.unit}]", value=self._text(value), css_classes=[cls],
                         disabled=off, width=280)  # fmt: skip
        text.on_change("value", lambda _attr, _old, new, k=spec.key: self.change(k, new))
        slider = Slider(
            start=spec.start, end=spec.end, step=spec.step, value=self._clip(spec, value), show_value=False,
            title="", css_classes=[f"{cls}-slider"], width=280, disabled=off,
        )  # fmt: skip
        slider.on_change("value_throttled", lambda _attr, _old, new, k=spec.key: self._slid(k, new))
        self.widgets[spec.key], self.sliders[spec.key] = text, slider
        return [text, slider]

    def _show_error(self, key: str, message: str | None) -> None:
        """Input ``key``'s error line (None: none): made and put under the input at its first refusal (a page starts
        without any, one box fewer per input to build on the server and in the browser)."""
        if key in self.errors:
            self.errors[key].text = _error_html(message)
            return
        last = self.sliders.get(key, self.widgets.get(key))
        if not message or last is None:
            return
        box = self.texts.box(_error_html(message), "rt-error", f"{css_class(key)}-error", styles={"color": "#c00"},
                             width=290)  # fmt: skip
        self.errors[key] = box
        children = list(self.controls.children)
        children.insert(children.index(last) + 1, box.model)
        self.controls.children = children

    @staticmethod
    def _text(value: Any) -> str:
        return "" if value is None else f"{value:.6g}" if isinstance(value, float) else str(value)

    @staticmethod
    def _clip(spec: Input, value: Any) -> float:
        v = float(value) if isinstance(value, (int, float)) else spec.start
        return min(max(v, spec.start), spec.end)

    def _slid(self, key: str, value: float) -> None:
        """A slider released: the change, its text box following in the change's patch (one message to the
        browser, not a second one before the solve)."""
        self.change(key, float(value))

    def change(self, key: str, value: Any) -> None:
        if self._syncing or self._is_echo(key, value):
            return
        started = time.perf_counter()
        message = self.session.change(key, value)
        self._on_doc(lambda: self._show_change(key, value, message, started))

    def _is_echo(self, key: str, value: Any) -> bool:
        """Whether ``value`` is what input ``key`` shows already (Bokeh calls a widget's callbacks for the values
        the page sets itself at the end of a held block, see :func:`held`; a refused input is never one)."""
        design = self.session.design
        if key in design.errors:
            return False
        current = design.value(key)
        return value == current or (isinstance(value, str) and value == self._text(current))

    def _show_change(self, key: str, value: Any, message: str | None, started: float) -> None:
        """Every widget and source the change touches, sent to the browser as one patch (:func:`held`)."""
        with held(self.doc):
            self._show_error(key, message)
            if message is None:
                self._sync_inputs()
                self._redraw(started)
            elif key in self.sliders:  # a refused slider value stays in its text box, next to the message
                self._syncing = True
                try:
                    self.widgets[key].value = self._text(value)
                finally:
                    self._syncing = False
            self.notice.text = self._notice_html()
            self._show_time(started)

    def _show_time(self, started: float) -> None:
        """The server's time for the change so far (its solve and the fast views) [ms]."""
        self.status.text = f"<span class='rt-redraw-ms'>{1e3 * (time.perf_counter() - started):.0f}</span> ms"

    def _redraw(self, started: float) -> None:
        """Redraw the contact views and the force-deflection line from half its points now (one message), the whole
        line on the next tick (its other 6 solves run while the browser draws the rest; measured in the browser,
        every view came 13-19 ms sooner than with the 12-point line in a second message, the number 3-15 ms later),
        and start the slow ones a moment later: the background run holds Python's lock for much of its time, and
        the redraw must first be on its way to the browser (a slider dragged on starts each run anew anyway,
        cancelling the last)."""
        self.draw_contact()
        self.draw_curve(started, first=True)
        self._mark_busy()
        if self.doc is not None and self.doc.session_context is not None:
            self.doc.add_timeout_callback(self.start_rolling, SLOW_DELAY_MS)
        else:
            self.start_rolling()

    def _on_doc(self, fn: Any) -> None:
        """Run ``fn`` holding the document's lock, on the server's next tick (the figures' sources are plain Bokeh
        models that must change under it)."""
        if self.doc is not None and self.doc.session_context is not None:
            self.doc.add_next_tick_callback(fn)
        else:
            fn()

    def _sync_inputs(self) -> None:
        """Show every input's present value (a mode switch changes two; a unit string becomes SI)."""
        self._syncing = True
        try:
            design = self.session.design
            for spec in design.inputs:
                value = design.value(spec.key)
                widget = self.widgets[spec.key]
                changes: list[tuple[Any, str, Any]] = []
                if spec.choices is None:
                    off, slider = self._disabled(spec.key), self.sliders[spec.key]
                    changes += [(widget, "value", self._text(value)), (widget, "disabled", off),
                                (slider, "value", self._clip(spec, value)), (slider, "disabled", off)]  # fmt: skip
                else:
                    changes.append((widget, "value", value))
                if spec.key not in design.errors and spec.key in self.errors:
                    changes.append((self.errors[spec.key], "text", ""))
                for target, name, new in changes:  # only what changed: each change is a message to the browser
                    if getattr(target, name) != new:
                        setattr(target, name, new)
        finally:
            self._syncing = False

    def _disabled(self, key: str) -> bool:
        design = self.session.design
        if key.startswith("road.") and key != "road.type":
            return design.value("road.type") != "cleat"
        if key in ("contact.deflection", "contact.load"):
            return design.value("contact.mode") != key.split(".")[1]
        if key == "foundation.k_r_compression":
            return design.value("foundation.kind") != "bilinear"
        return False

    def _notice_html(self) -> str:
        lines = [self.session.notice] if self.session.notice else []
        lines += [f"warning: {w}" for w in self.session.warnings]
        return "<br>".join(f"<span class='rt-notice-line'>{html.escape(line)}</span>" for line in lines)

    # ---------------------------------------------------------------- figures
    def draw_contact(self) -> None:
        """The ring, the footprint, the collapsed arcs and the contact pressure (with the reference's in grey), and
        the numbers; only the lines that changed go to the browser."""
        self._contact_lines()
        self._numbers()

    def _contact_lines(self) -> None:
        view, ref = self.session.contact, self.session.reference
        ring = view.ring
        lines = {k: (ring[k][:, 0], ring[k][:, 1]) for k in ("undeformed", "road", "inner", "outer", "tread")}
        lines["collapsed"] = _joined(view.collapsed)
        z_road = -(self.session.design.case.tire.outer_radius - view.point[0])
        a, b = view.footprint
        lines["footprint"] = ([a, b], [z_road, z_road]) if math.isfinite(a) and math.isfinite(b) else ([], [])
        tread = None if ref is None else ref.contact.ring["tread"]
        lines["ref_tread"] = ([], []) if tread is None else (tread[:, 0], tread[:, 1])
        self.figures.ring_rows.set(**lines)
        self.figures.pressure_rows.set(
            pressure=self._pressure_line(view),
            ref_pressure=([], []) if ref is None else self._pressure_line(ref.contact),
        )

    @staticmethod
    def _pressure_line(view: ContactView) -> tuple[np.ndarray, np.ndarray]:
        x, p = view.pressure
        return 1e3 * np.asarray(x), 1e-3 * np.asarray(p)

    def _curve_lines(self, first: bool = False) -> None:
        view, ref = self.session.contact, self.session.reference
        ref_view = None if ref is None else ref.contact
        curve = view.first_curve if first and not view.curve_ready else view.curve
        self.figures.curve_rows.set(
            curve=(1e3 * curve[0], curve[1]),
            ref_curve=([], []) if ref_view is None else (1e3 * ref_view.curve[0], ref_view.curve[1]),
        )
        ref_point = None if ref_view is None else (1e3 * ref_view.point[0], ref_view.point[1])
        self.figures.set_points((1e3 * view.point[0], view.point[1]), ref_point)

    def draw_curve(self, started: float | None = None, first: bool = False) -> None:
        """The force-deflection view of the present design, its line and its point together (one repaint of the
        figure); with ``started``, the change's server time shown includes it. ``first``: the line from half its
        points (:attr:`ContactView.first_curve`), then, on the next tick, the whole line (the other half solved
        while the browser draws the first)."""
        view = self.session.contact
        with held(self.doc):
            self._curve_lines(first)
            if started is not None:
                self._show_time(started)
        if first and not view.curve_ready:
            self._on_doc(lambda: self.draw_curve(started) if self.session.contact is view else None)

    def _numbers(self) -> None:
        ref = self.session.reference
        ref_numbers = None
        if ref is not None:
            ref_numbers = dict(ref.contact.numbers, **(ref.rolling.numbers if ref.rolling else {}))
        busy = self.busy
        self.numbers.text = (
            _numbers_html(self.session.numbers(), ref_numbers, busy)
            + (f"<p class='rt-rolling-note'>{html.escape(error)}</p>" if (error := self.session.rolling_error) else "")
            + "".join(f"<p>{html.escape(n)}</p>" for n in (self.session.rolling.notes if self.session.rolling else ()))
        )

    # ---------------------------------------------------------------- slow views
    def _set_busy(self, busy: bool) -> None:
        """The busy indicator and the numbers' "computing…" marks, always together."""
        self.busy = busy
        self.busy_pane.text = "<span class='rt-busy-text'>⏳ rolling views…</span>" if busy else ""
        self._numbers()

    def _mark_busy(self) -> None:
        """The slow views are stale: say so (the Campbell diagram keeps its lines until the new ones come, as
        clearing and redrawing it would cost the browser two repaints of a figure per change)."""
        self._set_busy(True)

    def start_rolling(self) -> None:
        self._mark_busy()

        def done(view: RollingView | None) -> None:  # in the worker thread: hand over to Bokeh's loop
            if self.doc is not None:
                self.doc.add_next_tick_callback(lambda: self.draw_rolling(view))

        self.session.start_rolling(done)

    def draw_rolling(self, view: RollingView | None) -> None:
        """The slow views of ``view`` (None: they failed, the diagram is emptied and the numbers say why), with the
        reference's forward waves in grey."""
        lines: dict[str, list[Any]] = {"xs": [], "ys": [], "color": [], "dash": []}

        def add(speeds: np.ndarray, data: np.ndarray, dash: str, grey: bool = False) -> None:
            for k in range(2, data.shape[1]):  # the flexural waves n >= 2
                lines["xs"].append(3.6 * speeds)
                lines["ys"].append(data[:, k])
                lines["color"].append(GREY if grey else COLORS[k % len(COLORS)])
                lines["dash"].append(dash)

        ref = self.session.reference
        if ref is not None and ref.rolling is not None:
            add(ref.rolling.speeds, ref.rolling.forward, "solid", grey=True)
        if view is not None:
            add(view.speeds, view.forward, "solid")
            add(view.speeds, view.backward, "dashed")
        self.figures.campbell_lines.data = lines
        v = math.inf if view is None else view.numbers.get("critical_speed", math.inf)
        self.figures.critical.location = 3.6 * v if math.isfinite(v) else 0.0
        self.figures.critical.visible = view is not None and math.isfinite(v) and v <= view.speeds[-1]
        self._set_busy(False)  # and the numbers

    # ---------------------------------------------------------------- compare, files
    def pin(self, _event: Any = None) -> None:
        self.session.pin()
        self.draw_contact()
        self.draw_curve()
        self.draw_rolling(self.session.rolling)
        self._set_busy(self.session.rolling is None and self.session.rolling_error is None)

    def unpin(self, _event: Any = None) -> None:
        self.session.unpin()
        self.pin_free()

    def pin_free(self) -> None:
        self.draw_contact()
        self.draw_curve()
        self.draw_rolling(self.session.rolling)

    def upload(self, content: bytes, name: str) -> None:
        message = self.session.upload(content, name)
        self.upload_box.error.text = _error_html(message)
        if message is None:
            self._on_doc(self._show_upload)
        self.notice.text = self._notice_html()

    def _show_upload(self) -> None:
        """An uploaded design: new inputs where it has others (a ply layup, other plies), then the change."""
        if [spec.key for spec in self.session.design.inputs] != list(self.widgets):
            self.controls.children = self._inputs()
        self._show_change("upload", None, None, time.perf_counter())

    def layout(self) -> BkColumn:
        """The page's root, first showing the title and the key numbers only, until :meth:`complete` puts in the
        rest (the inputs, the figures, the buttons: ~190 models of the ~210 that the browser builds, lays out and
        draws, 0.4-0.5 s before the numbers would show)."""
        head = BkRow(children=[Div(text="<b>key numbers</b>"), self.busy_pane.model, self.status.model])
        self.key_numbers = BkColumn(children=[head, self.numbers.model])
        source = html.escape(self.session.design.source)
        self.title = Div(text=f"<h2>{TITLE}</h2><span class='rt-source'>{source}</span>", disable_math=True)
        root = BkColumn(children=[self.title, self.notice.model, self.key_numbers],
                        tags=[self.texts.carrier, self.stages.carrier])  # fmt: skip
        self.stages.watch(root)
        return root

    def _bar(self) -> BkRow:
        """The buttons' bar, of Bokeh's own layouts and widgets (Panel's are a second object per model, built anew on
        every page, with stylesheets of their own)."""
        pin = Button(label="pin as reference", button_type="primary", css_classes=["rt-pin"])
        pin.on_click(self.pin)
        unpin = Button(label="clear reference", css_classes=["rt-unpin"])
        unpin.on_click(self.unpin)
        case = download_button("download case file", "design.toml", self.session.case_file, "rt-download-case")
        results = download_button("download results (JSON)", "results.json", self.session.results_json,
                                  "rt-download-results")  # fmt: skip
        return BkRow(children=[pin, unpin, case, results, self.upload_box.model])
