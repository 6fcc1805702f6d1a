"""``ringtire explore``'s refusals before it serves: a port in use, a bad port, a host that is not one."""

from __future__ import annotations

import socket

from ringtire.cli import main


def test_a_port_in_use_is_one_line_and_exit_2(capsys):
    with socket.socket() as held:
        held.bind(("127.0.0.1", 0))
        held.listen()
        port = held.getsockname()[1]
        assert main(["explore", "--no-browser", "--port", str(port)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"error: --port {port}: port {port} is in use on 127.0.0.1; choose another with --port"]


def test_a_port_out_of_range_is_refused(capsys):
    assert main(["explore", "--no-browser", "--port", "70000"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "--port" in err[0] and "70000" in err[0]
