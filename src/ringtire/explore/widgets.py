"""The explorer's own small widgets, on Bokeh's models and Panel's HTML model only: a page made of Panel's widgets
carries their stylesheets and a second, Python-side object per model, both built anew on every page.

* :class:`TextBox`: HTML that changes with the design.
* :func:`download_button`: a button whose file is made on the server when it is clicked.
* :class:`UploadBox`: a case file chosen in the browser, handed over whole.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Callable
from typing import Any

from bokeh.models import Button, CustomJS, FileInput
from bokeh.models import Column as BkColumn
from panel.models import HTML as HTMLModel

__all__ = ["TextBox", "download_button", "UploadBox"]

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


class TextBox:
    """A box of HTML that changes with the design, as Panel's own HTML model (``.model``, placed in the layout)
    without its pane: a pane's first change after the page is drawn sends its stylesheets anew, and Bokeh then
    re-collects every model of the document (0.1-0.2 s on the server and in the browser on a page's first
    change); Bokeh's own ``Div`` re-lays out the whole page on every change of its text (~0.15 s in the browser).
    The model's text is HTML-escaped, as the pane sends it (the browser side decodes it)."""

    def __init__(self, text: str, *css_classes: str, **kwargs: Any) -> None:
        self.model = HTMLModel(text=html.escape(text), css_classes=list(css_classes), **kwargs)

    @property
    def text(self) -> str:
        return html.unescape(self.model.text)

    @text.setter
    def text(self, value: str) -> None:
        escaped = html.escape(value)
        if escaped != self.model.text:  # an unchanged text is no message to the browser
            self.model.text = escaped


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

    def __init__(self, on_file: Callable[[bytes, str], None], schedule: Callable[[Callable[[], None]], None]) -> None:
        self.input = FileInput(accept=".toml", css_classes=["rt-upload"])
        self.error = TextBox("", "rt-upload-error", styles={"color": "#c00"})
        self.model = BkColumn(children=[TextBox("upload a case file").model, self.input, self.error.model])

        def chosen() -> None:  # the browser sends the content, the name and the type as one change: all arrived
            if self.input.value:
                on_file(base64.b64decode(self.input.value), self.input.filename or "upload.toml")

        self.input.on_change("value", lambda _attr, _old, _new: schedule(chosen))
