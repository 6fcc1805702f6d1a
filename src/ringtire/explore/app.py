"""The explorer's page (Panel on Bokeh): inputs bound to a :class:`~ringtire.explore.session.Session`, and its views.

The only module of ringtire that imports Panel and Bokeh (the optional extra ``app``). Every input is a text
box (a number in SI units or a string with a unit, read by the case reader) with a slider under it, or a
selection; a refused value shows the library's message under the input and the views keep the last good
design. The fast views are redrawn in the change's callback by replacing the data of their sources; the
slow ones (critical speed, Campbell, rolling resistance) come from the session's background runner, with a
busy indicator, and are handed to the page on Bokeh's next tick.
"""

from __future__ import annotations

import html
import io
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Span
from bokeh.plotting import figure

from .design import INPUTS, Input
from .session import Session
from .views import NUMBERS, ContactView, RollingView

__all__ = ["build_page", "serve", "css_class"]

GREY = "#9a9a9a"
#: Delay between a redraw and the start of the slow views' background run [ms].
SLOW_DELAY_MS = 150
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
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
    """The widgets, figures and sources of one browser session, bound to its :class:`Session`."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.doc = pn.state.curdoc
        self._syncing = False
        self.widgets: dict[str, Any] = {}
        self.errors: dict[str, pn.pane.HTML] = {}
        self.sliders: dict[str, pn.widgets.FloatSlider] = {}
        self.notice = pn.pane.HTML(self._notice_html(), css_classes=["rt-notice"], sizing_mode="stretch_width")
        self.status = pn.pane.HTML("", css_classes=["rt-status"], width=90, height=24)  # fixed sizes: no re-layout
        self.spinner = pn.indicators.LoadingSpinner(value=False, size=24, name="rolling views")
        self.numbers = pn.pane.HTML("", css_classes=["rt-numbers-pane"], width=460, height=420)
        self._make_figures()
        self.controls = pn.Column(*[self._input(spec) for spec in INPUTS], width=300, scroll=True, height=900)
        self.draw_contact()
        self.start_rolling()

    # ---------------------------------------------------------------- inputs
    def _input(self, spec: Input) -> pn.Column:
        value = self.session.design.value(spec.key)
        cls = css_class(spec.key)
        error = pn.pane.HTML("", css_classes=["rt-error", f"{cls}-error"], styles={"color": "#c00"}, width=290)
        self.errors[spec.key] = error
        if spec.choices is not None:
            widget = pn.widgets.Select(name=spec.label, options=list(spec.choices), value=value, css_classes=[cls])
            widget.param.watch(lambda e, k=spec.key: self.change(k, e.new), "value")
            self.widgets[spec.key] = widget
            return pn.Column(widget, error)
        text = pn.widgets.TextInput(name=f"{spec.label} [{spec.unit}]", value=self._text(value), css_classes=[cls])
        text.param.watch(lambda e, k=spec.key: self.change(k, e.new), "value")
        slider = pn.widgets.FloatSlider(
            start=spec.start, end=spec.end, step=spec.step, value=self._clip(spec, value), show_value=False,
            css_classes=[f"{cls}-slider"], width=280,
        )  # fmt: skip
        slider.param.watch(lambda e, k=spec.key: self._slid(k, e.new), "value_throttled")
        self.widgets[spec.key], self.sliders[spec.key] = text, slider
        return pn.Column(text, slider, error)

    @staticmethod
    def _text(value: Any) -> str:
        return "" if value is None else f"{value:.6g}" if isinstance(value, float) else str(value)

    @staticmethod
    def _clip(spec: Input, value: Any) -> float:
        v = float(value) if isinstance(value, (int, float)) else spec.start
        return min(max(v, spec.start), spec.end)

    def _slid(self, key: str, value: float) -> None:
        if not self._syncing:
            self.widgets[key].value = self._text(float(value))  # its watcher makes the change

    def change(self, key: str, value: Any) -> None:
        if self._syncing:
            return
        started = time.perf_counter()
        message = self.session.change(key, value)
        self._on_doc(lambda: self._show_change(key, message, started))

    def _show_change(self, key: str, message: str | None, started: float) -> None:
        """Every widget and source the change touches, sent to the browser as one patch (``pn.io.hold``)."""
        with pn.io.hold(self.doc):
            if key in self.errors:
                self.errors[key].object = _error_html(message)
            if message is None:
                self._sync_inputs()
                self._redraw()
            self.notice.object = self._notice_html()
            ms = 1e3 * (time.perf_counter() - started)
            self.status.object = f"<span class='rt-redraw-ms'>{ms:.0f}</span> ms"

    def _redraw(self) -> None:
        """Redraw the contact views now and start the slow ones a moment later: the background run holds
        Python's lock for much of its time, and the redraw must first be on its way to the browser (a slider
        dragged on starts each run anew anyway, cancelling the last)."""
        self.draw_contact()
        self._mark_busy()
        if self.doc is not None and self.doc.session_context is not None:
            self.doc.add_timeout_callback(self.start_rolling, SLOW_DELAY_MS)
        else:
            self.start_rolling()

    def _on_doc(self, fn: Any) -> None:
        """Run ``fn`` holding the document's lock: a watcher may run outside it (Panel dispatches some
        asynchronously), and the figures' sources are plain Bokeh models that must change under it."""
        if self.doc is not None and self.doc.session_context is not None:
            self.doc.add_next_tick_callback(fn)
        else:
            fn()

    def _sync_inputs(self) -> None:
        """Show every input's present value (a mode switch changes two; a unit string becomes SI)."""
        self._syncing = True
        try:
            design = self.session.design
            for spec in INPUTS:
                value = design.value(spec.key)
                widget = self.widgets[spec.key]
                changes: list[tuple[Any, str, Any]] = []
                if spec.choices is None:
                    off, slider = self._disabled(spec.key), self.sliders[spec.key]
                    changes += [(widget, "value", self._text(value)), (widget, "disabled", off),
                                (slider, "value", self._clip(spec, value)), (slider, "disabled", off)]  # fmt: skip
                else:
                    changes.append((widget, "value", value))
                if spec.key not in design.errors:
                    changes.append((self.errors[spec.key], "object", ""))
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
        return "<br>".join(f"<span class='rt-notice-line'>{line}</span>" for line in lines)

    # ---------------------------------------------------------------- figures
    def _make_figures(self) -> None:
        def src() -> ColumnDataSource:
            return ColumnDataSource({"x": [], "y": []})

        def multi() -> ColumnDataSource:
            return ColumnDataSource({"xs": [], "ys": []})

        self.src = {k: src() for k in ("tread", "inner", "outer", "undeformed", "road", "pressure", "curve", "point",
                                       "ref_tread", "ref_pressure", "ref_curve", "ref_point")}  # fmt: skip
        self.src.update({k: multi() for k in ("collapsed", "footprint", "forward", "backward", "ref_forward")})
        self.src["forward"].data = {"xs": [], "ys": [], "color": []}
        self.src["backward"].data = {"xs": [], "ys": [], "color": []}
        ring = figure(title="deformed ring (true scale)", match_aspect=True, width=480, height=480, x_axis_label="x [m]",
                      y_axis_label="z [m]")  # fmt: skip
        ring.line("x", "y", source=self.src["undeformed"], color=GREY, line_dash="dashed")
        ring.line("x", "y", source=self.src["ref_tread"], color=GREY, line_width=2)
        ring.line("x", "y", source=self.src["road"], color="black")
        for k in ("inner", "outer"):
            ring.line("x", "y", source=self.src[k], color=COLORS[0])
        ring.line("x", "y", source=self.src["tread"], color=COLORS[1], line_width=2, legend_label="tread")
        ring.multi_line("xs", "ys", source=self.src["collapsed"], color="red", line_width=4,
                        legend_label="collapsed arc")  # fmt: skip
        ring.multi_line("xs", "ys", source=self.src["footprint"], color="green", line_width=6, legend_label="footprint")
        pressure = figure(title="contact pressure", width=480, height=300, x_axis_label="road x [mm]",
                          y_axis_label="p [kPa]")  # fmt: skip
        pressure.line("x", "y", source=self.src["ref_pressure"], color=GREY, line_width=2)
        pressure.line("x", "y", source=self.src["pressure"], color=COLORS[0], line_width=2)
        curve = figure(title="force-deflection", width=480, height=300, x_axis_label="δ [mm]", y_axis_label="F_z [N]")
        curve.line("x", "y", source=self.src["ref_curve"], color=GREY, line_width=2)
        curve.scatter("x", "y", source=self.src["ref_point"], color=GREY, size=9)
        curve.line("x", "y", source=self.src["curve"], color=COLORS[0], line_width=2)
        curve.scatter("x", "y", source=self.src["point"], color="red", size=10)
        camp = figure(title="Campbell diagram (flexural pairs; solid forward, dashed backward)", width=480, height=360,
                      x_axis_label="road speed [km/h]", y_axis_label="frequency [Hz]")  # fmt: skip
        camp.multi_line("xs", "ys", source=self.src["ref_forward"], color=GREY)
        camp.multi_line("xs", "ys", source=self.src["forward"], color="color")
        camp.multi_line("xs", "ys", source=self.src["backward"], color="color", line_dash="dashed")
        self.critical = Span(location=0, dimension="height", line_color="red", line_dash="dotted", visible=False)
        camp.add_layout(self.critical)
        self.figures = {"ring": ring, "pressure": pressure, "curve": curve, "campbell": camp}

    def draw_contact(self) -> None:
        view, ref = self.session.contact, self.session.reference
        ring = view.ring
        for k in ("tread", "inner", "outer", "undeformed", "road"):
            self.src[k].data = {"x": ring[k][:, 0], "y": ring[k][:, 1]}
        self.src["collapsed"].data = {"xs": [a[:, 0] for a in view.collapsed], "ys": [a[:, 1] for a in view.collapsed]}
        z_road = -(self.session.design.case.tire.outer_radius - view.point[0])
        a, b = view.footprint
        ok = math.isfinite(a) and math.isfinite(b)
        self.src["footprint"].data = {"xs": [[a, b]] if ok else [], "ys": [[z_road, z_road]] if ok else []}
        self._contact_lines(view, "")
        if ref is not None:
            self._contact_lines(ref.contact, "ref_")
            self.src["ref_tread"].data = {"x": ref.contact.ring["tread"][:, 0], "y": ref.contact.ring["tread"][:, 1]}
        else:
            for k in ("ref_tread", "ref_pressure", "ref_curve", "ref_point"):
                self.src[k].data = {"x": [], "y": []}
        self._numbers()

    def _contact_lines(self, view: ContactView, prefix: str) -> None:
        x, p = view.pressure
        self.src[prefix + "pressure"].data = {"x": 1e3 * np.asarray(x), "y": 1e-3 * np.asarray(p)}
        self.src[prefix + "curve"].data = {"x": 1e3 * view.curve[0], "y": view.curve[1]}
        self.src[prefix + "point"].data = {"x": [1e3 * view.point[0]], "y": [view.point[1]]}

    def _numbers(self) -> None:
        ref = self.session.reference
        ref_numbers = None
        if ref is not None:
            ref_numbers = dict(ref.contact.numbers, **(ref.rolling.numbers if ref.rolling else {}))
        busy = self.spinner.value
        self.numbers.object = (
            _numbers_html(self.session.numbers(), ref_numbers, busy)
            + (f"<p class='rt-rolling-note'>{self.session.rolling_error}</p>" if self.session.rolling_error else "")
            + "".join(f"<p>{n}</p>" for n in (self.session.rolling.notes if self.session.rolling else ()))
        )

    # ---------------------------------------------------------------- slow views
    def _mark_busy(self) -> None:
        self.spinner.value = True
        self.src["forward"].data = {"xs": [], "ys": [], "color": []}
        self.src["backward"].data = {"xs": [], "ys": [], "color": []}
        self.critical.visible = False

    def start_rolling(self) -> None:
        self._mark_busy()

        def done(view: RollingView | None) -> None:  # in the worker thread: hand over to Bokeh's loop
            if self.doc is not None:
                self.doc.add_next_tick_callback(lambda: self.draw_rolling(view))

        self.session.start_rolling(done)

    def draw_rolling(self, view: RollingView | None) -> None:
        self.spinner.value = False
        if view is not None:
            for name, data in (("forward", view.forward), ("backward", view.backward)):
                n = data.shape[1]
                self.src[name].data = {
                    "xs": [3.6 * view.speeds] * (n - 2), "ys": [data[:, k] for k in range(2, n)],
                    "color": [COLORS[k % len(COLORS)] for k in range(2, n)],
                }  # fmt: skip
            v = view.numbers.get("critical_speed", math.inf)
            self.critical.location = 3.6 * v if math.isfinite(v) else 0.0
            self.critical.visible = math.isfinite(v) and v <= view.speeds[-1]
        ref = self.session.reference
        if ref is not None and ref.rolling is not None:
            n = ref.rolling.forward.shape[1]
            self.src["ref_forward"].data = {"xs": [3.6 * ref.rolling.speeds] * (n - 2),
                                            "ys": [ref.rolling.forward[:, k] for k in range(2, n)]}  # fmt: skip
        else:
            self.src["ref_forward"].data = {"xs": [], "ys": []}
        self._numbers()

    # ---------------------------------------------------------------- compare, files
    def pin(self, _event: Any = None) -> None:
        self.session.pin()
        self.draw_contact()
        self.draw_rolling(self.session.rolling)
        self.spinner.value = self.session.rolling is None and self.session.rolling_error is None

    def unpin(self, _event: Any = None) -> None:
        self.session.unpin()
        self.pin_free()

    def pin_free(self) -> None:
        self.draw_contact()
        self.draw_rolling(self.session.rolling)

    def upload(self, event: Any) -> None:
        if not event.new:
            return
        message = self.session.upload(event.new, self.upload_widget.filename or "upload.toml")
        self.upload_error.object = _error_html(message)
        if message is None:
            self._on_doc(lambda: self._show_change("upload", None, time.perf_counter()))
        self.notice.object = self._notice_html()

    def layout(self) -> pn.viewable.Viewable:
        pin = pn.widgets.Button(name="pin as reference", button_type="primary", css_classes=["rt-pin"])
        pin.on_click(self.pin)
        unpin = pn.widgets.Button(name="clear reference", css_classes=["rt-unpin"])
        unpin.on_click(self.unpin)
        case = pn.widgets.FileDownload(callback=lambda: io.StringIO(self.session.case_file()), filename="design.toml",
                                       label="download case file", css_classes=["rt-download-case"])  # fmt: skip
        results = pn.widgets.FileDownload(callback=lambda: io.StringIO(self.session.results_json()),
                                          filename="results.json", label="download results (JSON)",
                                          css_classes=["rt-download-results"])  # fmt: skip
        self.upload_widget = pn.widgets.FileInput(accept=".toml", css_classes=["rt-upload"])
        self.upload_widget.param.watch(self.upload, "value")
        self.upload_error = pn.pane.HTML("", css_classes=["rt-upload-error"], styles={"color": "#c00"})
        bar = pn.Row(pin, unpin, case, results, pn.Column("upload a case file", self.upload_widget, self.upload_error))
        views = pn.Column(
            pn.Row(self.figures["ring"], pn.Column(self.figures["pressure"], self.figures["curve"])),
            pn.Row(self.figures["campbell"], pn.Column(pn.Row("**key numbers**", self.spinner, self.status),
                                                       self.numbers)),
        )  # fmt: skip
        title = pn.pane.HTML(f"<h2>ringtire explore</h2><span class='rt-source'>{self.session.design.source}</span>")
        return pn.Column(title, self.notice, bar, pn.Row(self.controls, views))


def build_page(case_path: str | Path | None = None) -> pn.viewable.Viewable:
    """A new session's page (one per browser tab)."""
    page = Page(Session(case_path))
    pn.state.on_session_destroyed(lambda _ctx: page.session.close())
    return page.layout()


def serve(case_path: str | Path | None, *, host: str, port: int, show: bool) -> None:
    """Serve the page until interrupted (Ctrl-C)."""
    pn.extension(notifications=False)
    Session(case_path).close()  # loads the compiled kernels and computes the first views before the first page
    pn.serve(
        {"/": lambda: build_page(case_path)}, address=host, port=port, show=show, title="ringtire explore",
        websocket_origin=[f"{host}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"], print_url=False,
    )  # fmt: skip
