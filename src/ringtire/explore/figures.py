"""The explorer's four figures and their data sources (Bokeh), built lean: every model is one more for the server
to create and serialise and for the browser to build on each new page.

* Glyph renderers are made directly (``add_glyph``), not by the plotting API, which gives each one a
  non-selection and a muted copy of its glyph: the explorer selects and mutes nothing.
* The four figures share one toolbar (a grid of them, the tools of a kind merged: one pan, one zoom, one
  reset for all, one save of the whole grid): each toolbar and each of its buttons is a view of its own that
  the browser builds and lays out, 0.3-0.4 s of a new page's ~1.2 s in the browser with one per figure.
* The auto-fitting ranges are not synchronised back to the server: after every redraw the browser would
  otherwise send each figure's new bounds, a message the server decodes and applies while the next view
  waits for it.
"""

from __future__ import annotations

from typing import Any

from bokeh.layouts import group_tools
from bokeh.models import (
    ColumnDataSource,
    GridPlot,
    LayoutDOM,
    Legend,
    LegendItem,
    Line,
    MultiLine,
    SaveTool,
    Scatter,
    Span,
    Toolbar,
)
from bokeh.plotting import figure

__all__ = ["Figures", "GREY", "COLORS", "TOOLS"]

GREY = "#9a9a9a"
#: The figures' tools: pan and zoom to read a footprint, reset, save (fewer models per figure than Bokeh's default
#: set, which a new page builds and the browser draws).
TOOLS = "pan,wheel_zoom,reset,save"
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
#: The sources of single lines (x, y): the browser tests find a view's source by its name, ``rt-<name>``.
LINES = ("tread", "inner", "outer", "undeformed", "road", "pressure", "curve", "point",
         "ref_tread", "ref_pressure", "ref_curve", "ref_point")  # fmt: skip
#: The sources of several lines (xs, ys; the Campbell diagram's with a colour per line).
MULTI = ("collapsed", "footprint", "forward", "backward", "ref_forward")


def _figure(title: str, width: int, height: int, x_label: str, y_label: str, **kwargs: Any) -> Any:
    fig = figure(tools=TOOLS, title=title, width=width, height=height, x_axis_label=x_label, y_axis_label=y_label,
                 **kwargs)  # fmt: skip
    fig.x_range.syncable = False
    fig.y_range.syncable = False
    return fig


def _one_save(cls: type, _tools: list[Any]) -> Any:
    """The merged tool of a kind (None: a proxy for all of them): one save, of the whole grid."""
    return cls() if issubclass(cls, SaveTool) else None


class Figures:
    """The figures (``.ring``, ``.pressure``, ``.curve``, ``.campbell``), their sources (``.src[name]``) and the
    critical speed's marker (``.critical``)."""

    def __init__(self) -> None:
        self.src: dict[str, ColumnDataSource] = {k: ColumnDataSource({"x": [], "y": []}, name=f"rt-{k}") for k in LINES}
        self.src.update({k: ColumnDataSource({"xs": [], "ys": []}) for k in MULTI})
        for k in ("forward", "backward"):
            self.src[k].data = {"xs": [], "ys": [], "color": []}
        ring = _figure("deformed ring (true scale)", 480, 480, "x [m]", "z [m]", match_aspect=True)
        self._line(ring, "undeformed", color=GREY, line_dash="dashed")
        self._line(ring, "ref_tread", color=GREY, width=2)
        self._line(ring, "road", color="black")
        for k in ("inner", "outer"):
            self._line(ring, k, color=COLORS[0])
        items = [LegendItem(label="tread", renderers=[self._line(ring, "tread", color=COLORS[1], width=2)])]
        for k, color, width, label in (
            ("collapsed", "red", 4, "collapsed arc"),
            ("footprint", "green", 6, "footprint"),
        ):
            glyph = MultiLine(xs="xs", ys="ys", line_color=color, line_width=width)
            items.append(LegendItem(label=label, renderers=[ring.add_glyph(self.src[k], glyph)]))
        ring.add_layout(Legend(items=items))
        pressure = _figure("contact pressure", 480, 300, "road x [mm]", "p [kPa]")
        self._line(pressure, "ref_pressure", color=GREY, width=2)
        self._line(pressure, "pressure", color=COLORS[0], width=2)
        curve = _figure("force-deflection", 480, 300, "δ [mm]", "F_z [N]")
        self._line(curve, "ref_curve", color=GREY, width=2)
        curve.add_glyph(self.src["ref_point"], Scatter(x="x", y="y", size=9, fill_color=GREY, line_color=GREY))
        self._line(curve, "curve", color=COLORS[0], width=2)
        curve.add_glyph(self.src["point"], Scatter(x="x", y="y", size=10, fill_color="red", line_color="red"))
        camp = _figure("Campbell diagram (flexural pairs; solid forward, dashed backward)", 480, 360,
                       "road speed [km/h]", "frequency [Hz]")  # fmt: skip
        camp.add_glyph(self.src["ref_forward"], MultiLine(xs="xs", ys="ys", line_color=GREY))
        camp.add_glyph(self.src["forward"], MultiLine(xs="xs", ys="ys", line_color="color"))
        camp.add_glyph(self.src["backward"], MultiLine(xs="xs", ys="ys", line_color="color", line_dash="dashed"))
        self.critical = Span(location=0, dimension="height", line_color="red", line_dash="dotted", visible=False)
        camp.add_layout(self.critical)
        self.ring, self.pressure, self.curve, self.campbell = ring, pressure, curve, camp

    def grid(self, beside_campbell: LayoutDOM) -> GridPlot:
        """The figures in a grid with one toolbar: the ring left of the pressure and the curve, the Campbell diagram
        under it, ``beside_campbell`` right of that."""
        figures = (self.ring, self.pressure, self.curve, self.campbell)
        for fig in figures:
            fig.toolbar_location = None
        tools = group_tools([t for fig in figures for t in fig.toolbar.tools], merge=_one_save)
        children = [(self.ring, 0, 0, 2, 1), (self.pressure, 0, 1), (self.curve, 1, 1), (self.campbell, 2, 0),
                    (beside_campbell, 2, 1)]  # fmt: skip
        return GridPlot(children=children, toolbar=Toolbar(tools=tools), toolbar_location="right")

    def _line(self, fig: Any, name: str, *, color: str, width: float = 1, line_dash: str = "solid") -> Any:
        return fig.add_glyph(
            self.src[name], Line(x="x", y="y", line_color=color, line_width=width, line_dash=line_dash)
        )
