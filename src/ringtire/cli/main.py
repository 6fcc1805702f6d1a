"""The parser of every registered subcommand, and :func:`main`: exit codes, one-line errors and warnings."""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

from ..exceptions import ModelValidityWarning, ParameterError, RingtireError
from ..version import __version__
from .core import COMMANDS, EXIT_FAILED, EXIT_USAGE, check_arguments, check_case_file, check_outputs, require_plotting

__all__ = ["main", "build_parser", "register_commands", "Parser"]

#: The command groups, in the order of ``ringtire --help``; each registers its commands on import. They are
#: imported when a parser is built: ``ringtire explore`` imports its own group only (the others import the
#: library, ~0.3 s, before its server could listen).
GROUPS = ("ring", "road", "rolling", "study", "fit", "rig", "demo", "explore")
#: Commands whose group is imported alone when the command line names them (the parser then has that command
#: only; its usage, help and errors are the same).
ALONE = {"explore": "explore"}

#: The short usage of ``ringtire`` in a one-line usage error.
SYNOPSIS = "ringtire [--version] [--debug] COMMAND [options]"


class Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr, ``error: ...`` with the short usage
    ``synopsis``, and exit 2 (argparse prints its whole usage block first)."""

    def __init__(self, *args: Any, synopsis: str = SYNOPSIS, **kwargs: Any) -> None:
        self.options: set[str] = {"--debug"}  # its own option strings (stray_option), --debug for every command
        self.commands: dict[str, Parser] = {}
        super().__init__(*args, **kwargs)
        self.synopsis = synopsis

    def add_argument(self, *args: Any, **kwargs: Any) -> Any:
        action = super().add_argument(*args, **kwargs)
        self.options.update(action.option_strings)  # with the --no-x of a BooleanOptionalAction
        return action

    def stray_option(self, argv: Sequence[str]) -> tuple[str, Parser] | None:
        """The first ``--option`` of ``argv`` that neither ringtire nor its command knows (not even as an
        abbreviation), with the parser of the command to report it; None if there is none. argparse names a
        missing argument first (``ringtire static --bogus``: "the following arguments are required: case")."""
        owner, known = self, set(self.options)
        for token in argv:
            if token == "--":
                break
            if owner is self and token in self.commands:
                owner = self.commands[token]
                known |= owner.options
            elif token.startswith("--") and not any(o.startswith(token.split("=", 1)[0]) for o in known):
                return token.split("=", 1)[0], owner
        return None

    def error(self, message: str) -> NoReturn:
        text = " ".join(message.split())
        self.exit(EXIT_USAGE, f"error: {text} (usage: {self.synopsis}; see {self.prog} --help)\n")


def register_commands(groups: Sequence[str] = GROUPS) -> None:
    """Import the command groups ``groups`` (modules of :mod:`ringtire.cli`), which register their commands."""
    for group in groups:
        importlib.import_module(f"{__package__}.{group}")


def _alone(argv: Sequence[str]) -> str | None:
    """The group of the command ``argv`` names, if it is imported alone (see :data:`ALONE`), else None."""
    command = next((token for token in argv if not token.startswith("-")), None)
    return ALONE.get(command) if command is not None else None


def build_parser(groups: Sequence[str] = GROUPS) -> Parser:
    """The argument parser, with one subparser per registered :data:`~ringtire.cli.COMMANDS` entry (of
    ``groups``, imported first: by default all of them)."""
    register_commands(groups)
    modules = {f"{__package__}.{group}" for group in groups}
    names = {name for name, cmd in COMMANDS.items() if tuple(groups) == GROUPS or cmd.run.__module__ in modules}
    parser = Parser(
        prog="ringtire",
        description=(
            "Ring-on-elastic-foundation tire model (Wang 2015) from TOML case files: statics, dynamics, "
            "natural frequencies, road contact, quasi-static and rolling passes over obstacles, Campbell "
            "diagrams, virtual rig tests with a rigid-ring .tir export, and a demo of the built-in cases."
        ),
        epilog="Run 'ringtire COMMAND --help' for the options of a command.",
    )
    parser.add_argument("--version", action="version", version=f"ringtire {__version__}")
    parser.add_argument("--debug", action="store_true", help="re-raise errors with their traceback")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True, title="commands")
    order = {f"{__package__}.{group}": k for k, group in enumerate(GROUPS)}  # as registered by the full import
    for cmd in sorted(
        (c for c in COMMANDS.values() if c.name in names), key=lambda c: order.get(c.run.__module__, len(order))
    ):
        p = sub.add_parser(cmd.name, help=cmd.help, description=cmd.help, parents=[common], synopsis=cmd.synopsis)
        for a in cmd.arguments:
            p.add_argument(*a.args, **a.kwargs)
        p.set_defaults(run=cmd.run)
        parser.commands[cmd.name] = p
    return parser


def _warning_printer(original: Callable[..., None]) -> Callable[..., None]:
    """``warnings.showwarning`` printing a ModelValidityWarning as one line ``warning: ...`` on stderr and
    other warnings as ``original`` does."""

    def show(message: Any, category: type, filename: str, lineno: int, file: Any = None, line: Any = None) -> None:
        if issubclass(category, ModelValidityWarning):
            print(f"warning: {' '.join(str(message).split())}", file=sys.stderr)
        else:
            original(message, category, filename, lineno, file, line)

    return show


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 1 failed computation, 2 bad input)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    alone = _alone(argv)
    parser = build_parser(GROUPS if alone is None else (alone,))
    try:
        stray = parser.stray_option(argv)
        if stray is not None:
            stray[1].error(f"unrecognized option {stray[0]}")
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version (0) and usage errors (2) from argparse
        return exc.code if isinstance(exc.code, int) else EXIT_USAGE
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", ModelValidityWarning)
            warnings.showwarning = _warning_printer(warnings.showwarning)
            arguments = COMMANDS[args.command].arguments
            check_arguments(arguments, args)
            check_outputs(args)
            check_case_file(args)
            require_plotting(arguments, args)
            return int(args.run(args))
    except (RingtireError, OSError, ImportError) as err:
        if args.debug:
            raise
        message = " ".join(str(err).split())
        print(f"error: {message}", file=sys.stderr)
        return EXIT_USAGE if isinstance(err, (ParameterError, OSError)) else EXIT_FAILED
