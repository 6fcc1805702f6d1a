"""The explorer's own small widgets, on Bokeh's models only (no Panel: its import and its scripts cost a new page
about a second on the server and in the browser).

* :class:`Texts` and its :class:`TextBox` es: HTML that changes with the design, shown without re-laying out
  the page.
* :func:`download_button`: a button whose file is made on the server when it is clicked.
* :class:`UploadBox`: a case file chosen in the browser, handed over whole.
* :class:`Stages`: the browser telling the server that a part of the page is painted.
"""

from __future__ import annotations

import base64
from collections.abc import Callable
from typing import Any

from bokeh.core.properties import Int, List, String
from bokeh.model import DataModel
from bokeh.models import Button, CustomJS, Div, FileInput
from bokeh.models import Column as BkColumn

__all__ = ["Texts", "TextBox", "download_button", "UploadBox", "Stages"]

#: In the page: a button's ``tags`` became [file name, text, click count]: save the text under the name.
_SAVE_JS = """
const [name, text] = cb_obj.tags;
const a = document.createElement('a');
a.href = URL.createObjectURL(new Blob([text], {type: 'application/octet-stream'}));
a.download = name;
document.body.appendChild(a);
a.click();
a.remove();
setTimeout(() => URL.revokeObjectURL(a.href), 60000);
"""

#: In the page: the carrier's texts changed: put each changed one into its box's element (the Div named
#: ``rt-text-<i>``), and into the Div's model silently (no re-rendering, nothing sent back).
_SHOW_JS = """
const shown = cb_obj.__rt_shown ?? (cb_obj.__rt_shown = []);
const doc = cb_obj.document;
cb_obj.texts.forEach((text, i) => {
  if (shown[i] === text) return;
  const div = doc.get_model_by_name('rt-text-' + i);
  const view = div == null ? null : Bokeh.index.find_one(div);
  if (view == null || view.markup_el == null) return;
  view.markup_el.innerHTML = text;
  div.setv({text}, {silent: true});
  shown[i] = text;
});
"""


#: In the page: a part of the page came (the document drawn, a layout's children changed): once the next frame is
#: painted (requestAnimationFrame runs just before it, the timeout after it), count it in the carrier's ``drawn``.
_DRAWN_JS = """
requestAnimationFrame(() => setTimeout(() => { stages.drawn = stages.drawn + 1; }, 0));
"""


class StageCarrier(DataModel):
    """The number of parts of the page painted in the browser (a model without a view)."""

    drawn = Int(0)


class Stages:
    """The page sent in parts, each once the browser has painted the last (a part sent sooner would be built before
    that one is painted, holding it up): ``.carrier`` (to place in the document, e.g. in a layout's tags) counts the
    parts painted; :meth:`watch` a layout whose children a part changes, :meth:`watch_document` the first drawing;
    ``on_drawn(n)`` runs on the server when the ``n``-th is painted (1: the document's first version)."""

    def __init__(self, on_drawn: Callable[[int], None]) -> None:
        self.carrier = StageCarrier()
        self.carrier.on_change("drawn", lambda _attr, _old, new: on_drawn(new))

    def callback(self) -> CustomJS:
        return CustomJS(args={"stages": self.carrier}, code=_DRAWN_JS)

    def watch(self, layout: Any) -> None:
        layout.js_on_change("children", self.callback())

    def watch_document(self, doc: Any) -> None:
        doc.js_on_event("document_ready", self.callback())


class TextCarrier(DataModel):
    """The page's changing texts, by box number (a model without a view: a change costs the browser no layout)."""

    texts = List(String)


class Texts:
    """The changing texts of one page, each in a :class:`TextBox` (a Bokeh ``Div``), all carried by one
    :class:`TextCarrier` (``.carrier``, to place in the document, e.g. in a layout's tags): changing a Div's text
    makes Bokeh re-render the Div and lay out the whole page again (~0.15 s in the browser on every change);
    the carrier's change is put into the Div's element by a few lines of JS instead."""

    def __init__(self) -> None:
        self.carrier = TextCarrier(texts=[])
        self.carrier.js_on_change("texts", CustomJS(code=_SHOW_JS))
        self.divs: list[Div] = []

    def box(self, text: str, *css_classes: str, **kwargs: Any) -> TextBox:
        """A new box showing the HTML ``text``; ``css_classes`` and ``kwargs`` go to its Div."""
        index = len(self.divs)
        self.carrier.texts = [*self.carrier.texts, text]
        div = Div(text=text, css_classes=list(css_classes), name=f"rt-text-{index}", disable_math=True, **kwargs)
        self.divs.append(div)
        return TextBox(self, index, div)

    def text(self, index: int) -> str:
        return self.carrier.texts[index]

    def set(self, index: int, text: str) -> None:
        """Show ``text`` in box ``index``: in its Div while the page is in no document yet (built ahead, it goes to
        the browser as it is), through the carrier once it is."""
        if self.carrier.texts[index] == text:  # an unchanged text is no message to the browser
            return
        texts = list(self.carrier.texts)
        texts[index] = text
        self.carrier.texts = texts
        if self.divs[index].document is None:
            self.divs[index].text = text


class TextBox:
    """A box of HTML that changes with the design: ``.model``, its Div (placed in the layout); ``.text``, its HTML."""

    def __init__(self, texts: Texts, index: int, model: Div) -> None:
        self._texts, self._index, self.model = texts, index, model

    @property
    def text(self) -> str:
        return self._texts.text(self._index)

    @text.setter
    def text(self, value: str) -> None:
        self._texts.set(self._index, value)


def download_button(label: str, filename: str, content: Callable[[], str], css_class: str) -> Button:
    """A button that saves ``content()`` (made when it is clicked) as ``filename`` in the browser."""
    button = Button(label=label, css_classes=[css_class])
    clicks = [0]

    def clicked(_event: Any) -> None:
        clicks[0] += 1  # a new value each time: the same text saved twice is still a change
        button.tags = [filename, content(), clicks[0]]

    button.on_click(clicked)
    button.js_on_change("tags", CustomJS(code=_SAVE_JS))
    return button


class UploadBox:
    """A file input for case files (``.model``: it, its caption and the line for a refusal ``.error``);
    ``on_file(content, name)`` gets each file chosen."""

    def __init__(
        self, texts: Texts, on_file: Callable[[bytes, str], None], schedule: Callable[[Callable[[], None]], None]
    ) -> None:
        self.input = FileInput(accept=".toml", css_classes=["rt-upload"])
        self.error = texts.box("", "rt-upload-error", styles={"color": "#c00"})
        self.model = BkColumn(children=[Div(text="upload a case file"), self.input, self.error.model])

        def chosen() -> None:  # the browser sends the content, the name and the type as one change: all arrived
            if self.input.value:
                on_file(base64.b64decode(self.input.value), self.input.filename or "upload.toml")

        self.input.on_change("value", lambda _attr, _old, _new: schedule(chosen))
