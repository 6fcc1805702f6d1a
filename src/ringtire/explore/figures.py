"""The explorer's four figures and their data sources (Bokeh), built lean: every model is one more for the server
to create and serialise and for the browser to build on each new page.

* Glyph renderers are made directly (``add_glyph``) on plain plots, not by the plotting API, which gives each one a
  non-selection and a muted copy of its glyph: the explorer selects and mutes nothing.
* The lines of a figure are the rows of one multi-line renderer (:class:`Rows`: each renderer is six models, its
  source and glyph among them, and its source one more change to send and draw on every redraw), each drawn in
  its own colour, width and dash; a redraw patches the rows that changed, in place (the ring's undeformed line
  and the grey reference stay as they are).
* The four figures share one toolbar (a grid of them, the tools of a kind merged: one pan, one zoom, one
  reset for all, one save of the whole grid): each toolbar and each of its buttons is a view of its own that
  the browser builds and lays out, 0.3-0.4 s of a new page's ~1.2 s in the browser with one per figure.
* The auto-fitting ranges are not synchronised back to the server: after every redraw the browser would
  otherwise send each figure's new bounds, a message the server decodes and applies while the next view
  waits for it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from bokeh.layouts import group_tools
from bokeh.models import (
    ColumnDataSource,
    DataRange1d,
    Grid,
    GridPlot,
    LayoutDOM,
    Legend,
    LegendItem,
    LinearAxis,
    MultiLine,
    PanTool,
    Plot,
    ResetTool,
    SaveTool,
    Scatter,
    Span,
    Title,
    Toolbar,
    WheelZoomTool,
)

__all__ = ["Figures", "Rows", "GREY", "COLORS", "TOOLS"]

GREY = "#9a9a9a"
#: The figures' tools: pan and zoom to read a footprint, reset, save (fewer models per figure than Bokeh's default
#: set, which a new page builds and the browser draws).
TOOLS = (PanTool, WheelZoomTool, ResetTool, SaveTool)
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
#: The rows of each figure's lines, drawn in this order: name -> (colour, width, dash).
RING = {"undeformed": (GREY, 1, "dashed"), "ref_tread": (GREY, 2, "solid"), "road": ("black", 1, "solid"),
        "inner": (COLORS[0], 1, "solid"), "outer": (COLORS[0], 1, "solid"), "tread": (COLORS[1], 2, "solid"),
        "collapsed": ("red", 4, "solid"), "footprint": ("green", 6, "solid")}  # fmt: skip
PRESSURE = {"ref_pressure": (GREY, 2, "solid"), "pressure": (COLORS[0], 2, "solid")}
CURVE = {"ref_curve": (GREY, 2, "solid"), "curve": (COLORS[0], 2, "solid")}
#: The force-deflection figure's points: the reference's and the present design's operating point.
POINTS = {"ref_point": (GREY, 9), "point": ("red", 10)}


class Rows:
    """The lines of a figure as the rows of one multi-line source (``.source``), each by name with its style; with
    ``patch``, :meth:`set` sends only the rows that changed, else the source's data anew (the force-deflection
    curve's, whose new data the browser tests wait for)."""

    def __init__(
        self, styles: dict[str, tuple[str, float, str]], *, name: str | None = None, patch: bool = True
    ) -> None:
        self.names, self.patch = list(styles), patch
        empty = [np.zeros(0) for _ in styles]
        self.source = ColumnDataSource(
            {"xs": list(empty), "ys": list(empty), "color": [c for c, _, _ in styles.values()],
             "width": [w for _, w, _ in styles.values()], "dash": [d for _, _, d in styles.values()]},
            name=name,
        )  # fmt: skip

    def glyph(self) -> MultiLine:
        return MultiLine(xs="xs", ys="ys", line_color="color", line_width="width", line_dash="dash")

    def set(self, **rows: tuple[Sequence[float], Sequence[float]]) -> None:
        """Set the rows given (name = (x, y)); an unchanged row is no change."""
        data = self.source.data
        changed = {}
        for name, (x, y) in rows.items():
            i = self.names.index(name)
            x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
            if not (
                np.array_equal(x, data["xs"][i], equal_nan=True) and np.array_equal(y, data["ys"][i], equal_nan=True)
            ):
                changed[i] = (x, y)
        if not changed:
            return
        if self.patch:
            self.source.patch({"xs": [(i, x) for i, (x, _) in changed.items()],
                               "ys": [(i, y) for i, (_, y) in changed.items()]})  # fmt: skip
        else:
            xs, ys = list(data["xs"]), list(data["ys"])
            for i, (x, y) in changed.items():
                xs[i], ys[i] = x, y
            self.source.data = dict(data, xs=xs, ys=ys)


def _figure(title: str, width: int, height: int, x_label: str, y_label: str, **kwargs: Any) -> Plot:
    """A plot with its axes, grid lines and :data:`TOOLS`, as ``bokeh.plotting.figure`` makes it (whose import,
    its glyph methods and their docs, costs the server's start 0.15-0.2 s), its ranges fitted to the data and not
    sent back to the server."""
    x_range, y_range = DataRange1d(), DataRange1d()
    x_range.syncable = False
    y_range.syncable = False
    fig = Plot(title=Title(text=title), width=width, height=height, x_range=x_range, y_range=y_range,
               toolbar=Toolbar(tools=[tool() for tool in TOOLS]), **kwargs)  # fmt: skip
    for dimension, label, place in ((0, x_label, "below"), (1, y_label, "left")):
        axis = LinearAxis(axis_label=label)
        fig.add_layout(axis, place)
        fig.add_layout(Grid(dimension=dimension, axis=axis))
    return fig


def _one_save(cls: type, _tools: list[Any]) -> Any:
    """The merged tool of a kind (None: a proxy for all of them): one save, of the whole grid."""
    return cls() if issubclass(cls, SaveTool) else None


class Figures:
    """The figures (``.ring``, ``.pressure``, ``.curve``, ``.campbell``), their lines (:class:`Rows` ``.ring_rows``,
    ``.pressure_rows``, ``.curve_rows``), the operating points' source (``.points``: x, y with the rows of
    :data:`POINTS`), the Campbell diagram's (``.campbell_lines``: xs, ys, color, dash) and the critical speed's
    marker (``.critical``)."""

    def __init__(self) -> None:
        self.ring_rows = Rows(RING, name="rt-ring")
        self.pressure_rows = Rows(PRESSURE, name="rt-pressure")
        self.curve_rows = Rows(CURVE, name="rt-curve", patch=False)
        self.points = ColumnDataSource({"x": [np.nan, np.nan], "y": [np.nan, np.nan],
                                        "color": [c for c, _ in POINTS.values()],
                                        "size": [s for _, s in POINTS.values()]}, name="rt-points")  # fmt: skip
        self.campbell_lines = ColumnDataSource({"xs": [], "ys": [], "color": [], "dash": []}, name="rt-campbell")
        ring = _figure("deformed ring (true scale)", 480, 480, "x [m]", "z [m]", match_aspect=True)
        lines = ring.add_glyph(self.ring_rows.source, self.ring_rows.glyph())
        labels = {"tread": "tread", "collapsed": "collapsed arc", "footprint": "footprint"}
        items = [
            LegendItem(label=label, renderers=[lines], index=self.ring_rows.names.index(k))
            for k, label in labels.items()
        ]
        ring.add_layout(Legend(items=items))
        pressure = _figure("contact pressure", 480, 300, "road x [mm]", "p [kPa]")
        pressure.add_glyph(self.pressure_rows.source, self.pressure_rows.glyph())
        curve = _figure("force-deflection", 480, 300, "δ [mm]", "F_z [N]")
        curve.add_glyph(self.curve_rows.source, self.curve_rows.glyph())
        curve.add_glyph(self.points, Scatter(x="x", y="y", size="size", fill_color="color", line_color="color"))
        camp = _figure("Campbell diagram (flexural pairs; solid forward, dashed backward)", 480, 360,
                       "road speed [km/h]", "frequency [Hz]")  # fmt: skip
        camp.add_glyph(self.campbell_lines, MultiLine(xs="xs", ys="ys", line_color="color", line_dash="dash"))
        self.critical = Span(location=0, dimension="height", line_color="red", line_dash="dotted", visible=False)
        camp.add_layout(self.critical)
        self.ring, self.pressure, self.curve, self.campbell = ring, pressure, curve, camp

    def set_points(self, point: tuple[float, float], ref: tuple[float, float] | None) -> None:
        """The operating point and the reference's (None: none), in the figure's units."""
        rx, ry = (np.nan, np.nan) if ref is None else ref
        self.points.data = dict(self.points.data, x=[rx, point[0]], y=[ry, point[1]])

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
