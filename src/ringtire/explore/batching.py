"""Every change of a page's models in a block sent to the browser as one message (:func:`held`).

Bokeh's own ``Document.hold`` combines the changes of one property, and then sends each changed property as a
message of its own: a redraw of the explorer is ~15 of them (the sources of the lines, the texts, the inputs),
each serialised against the whole document (2-3 ms apiece here) and drawn by the browser on its own. Panel sends
them as one; so does :func:`held`, on Bokeh's server session (its connections and the writes it awaits at the end
of the callback: Bokeh has no public call for a message of several changes), falling back to Bokeh's own hold
where that session is not there (no server session, another listener to the document's changes).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from bokeh.document.events import DocumentPatchedEvent

__all__ = ["held"]


@contextmanager
def held(doc: Any) -> Iterator[None]:
    """The changes to ``doc`` (None: none) in the block, sent to the browser as one message when it ends (within
    a held block: nothing more). The models' Python callbacks of the changes run then, as with Bokeh's hold."""
    if doc is None or doc.callbacks.hold_value is not None:
        yield
        return
    doc.hold("combine")
    try:
        yield
    finally:
        _release(doc)


def _release(doc: Any) -> None:
    callbacks = doc.callbacks
    events = list(callbacks._held_events)
    patches = [e for e in events if isinstance(e, DocumentPatchedEvent)]
    session = getattr(doc.session_context, "session", None)
    connections = getattr(session, "_subscribed_connections", None)
    pending = getattr(session, "_pending_writes", None)
    plain = (
        len(patches) < 2
        or not connections
        or pending is None
        or len(callbacks.change_callbacks()) != 1  # another listener than the session (the first pull's)
        or any(e.setter is not None for e in patches)  # a change from the browser's side: Bokeh's rules
    )
    if plain:
        doc.unhold()
        return
    callbacks._held_events = [e for e in events if e not in patches]  # callbacks added, removed: Bokeh's way
    doc.unhold()
    for event in patches:
        if event.callback_invoker is not None:
            event.callback_invoker()
    for connection in connections:
        message = connection.protocol.create("PATCH-DOC", patches)
        pending.append(connection._socket.send_message(message))
