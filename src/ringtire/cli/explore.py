"""``ringtire explore``: the design explorer in the browser (:mod:`ringtire.explore`, the extra ``app``)."""

from __future__ import annotations

import argparse
import errno
import socket
import sys
from pathlib import Path

from ..exceptions import ParameterError
from .core import EXIT_OK, Range, arg, command, out

__all__ = ["check_port"]

#: The default port of ``ringtire explore`` (Bokeh's).
DEFAULT_PORT = 5006


def check_port(host: str, port: int) -> None:
    """Refuse a port that another program holds on ``host`` (checked by binding it once, then released).

    Raises
    ------
    ParameterError
        ``--port 5006: port 5006 is in use on 127.0.0.1``; a host that is not an address of this machine.
    """
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as err:
        raise ParameterError(f"--host {host}: not a host name or address ({err.strerror})") from None
    family, _, _, _, address = infos[0]
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        try:
            probe.bind(address)
        except OSError as err:
            if err.errno == errno.EADDRINUSE:
                raise ParameterError(
                    f"--port {port}: port {port} is in use on {host}; choose another with --port"
                ) from None
            raise ParameterError(f"--host {host} --port {port}: cannot listen there ({err.strerror})") from None


@command(
    "explore",
    "a design explorer in the browser: sliders for the ring, foundation, tread and operating point; the deformed "
    "ring, contact pressure, force-deflection curve, Campbell diagram and key numbers (needs ringtire[app])",
    arg(
        "case_file",
        nargs="?",
        type=Path,
        default=None,
        metavar="CASE.toml",
        help="case file to start from (default: the demo tire; one that does not load shows the demo tire and why)",
    ),
    arg(
        "--port", type=int, default=DEFAULT_PORT, check=Range(low=1, high=65535), help=f"port (default {DEFAULT_PORT})"
    ),
    arg("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1, this machine only)"),
    arg("--no-browser", action="store_true", help="do not open a browser; only print the address"),
)
def cmd_explore(args: argparse.Namespace) -> int:
    """Serve the explorer until interrupted (Ctrl-C)."""
    check_port(args.host, args.port)
    from ..explore.startup import views_ahead  # no Bokeh: it starts before Bokeh's import, in a second process

    views = views_ahead(args.case_file)
    try:
        from ..explore.serving import serve
    except ImportError as err:
        raise ImportError(f'ringtire explore needs Bokeh: pip install "ringtire[app]" ({err})') from None
    shown = f"[{args.host}]" if ":" in args.host else args.host
    out(f"ringtire explore: http://{shown}:{args.port}/ (Ctrl-C stops the server)")
    sys.stdout.flush()
    try:
        serve(args.case_file, host=args.host, port=args.port, show=not args.no_browser, views=views)
    except KeyboardInterrupt:
        pass
    return EXIT_OK
