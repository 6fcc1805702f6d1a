"""What every subcommand shares: its declaration (:func:`command`, :func:`arg`, :func:`case_file`), the exit
codes, the text that describes a case, :func:`section`, which prints a command's summary, :func:`emit`, which
writes the outputs its flags ask for, and :func:`report`, which does both under the command's header."""

from __future__ import annotations

import argparse
import math
import stat
import sys
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..exceptions import ParameterError
from ..version import __version__

if TYPE_CHECKING:  # the commands' modules import the case reader; ``ringtire explore`` starts without it
    from ..io.config import Case

__all__ = [
    "Argument",
    "arg",
    "case_file",
    "Range",
    "check_arguments",
    "output_file",
    "plot_file",
    "PLOT_FORMATS",
    "MAX_HARMONICS",
    "harmonics_option",
    "check_outputs",
    "check_case_file",
    "check_json_size",
    "MAX_JSON_BYTES",
    "Command",
    "COMMANDS",
    "command",
    "outputs",
    "require_density",
    "PROGRESS",
    "EXIT_OK",
    "EXIT_FAILED",
    "EXIT_USAGE",
    "out",
    "section",
    "require_plotting",
    "emit",
    "report",
    "describe_case",
    "describe_contact",
    "describe_roll",
]

#: Exit codes.
EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


@dataclass(frozen=True)
class Range:
    """The admissible values of a numeric option: ``low <= value`` (``low < value`` with ``open_low``) and
    ``value <= high``, and finite. Calling it gives the rule a value breaks (``"must be >= 1"``, followed by
    ``why``, the reason of the lower bound, in parentheses) or None."""

    low: float | None = None
    high: float | None = None
    open_low: bool = False
    why: str = ""

    def __call__(self, value: float) -> str | None:
        if not math.isfinite(value):
            return "must be finite"
        if self.low is not None and (value <= self.low if self.open_low else value < self.low):
            rule = f"must be {'>' if self.open_low else '>='} {self.low:g}"
            return f"{rule} ({self.why})" if self.why else rule
        if self.high is not None and value > self.high:
            return f"must be <= {self.high:g}"
        return None


#: Highest cut-off harmonic a command line accepts (thesis runs use N <= 100; beyond 1000 the grid
#: resolves features below 2 mm of a 0.3 m ring, far finer than the ring model means).
MAX_HARMONICS = 1000
#: The range of --harmonics where the solver checks the lower end itself (``StaticOptions.harmonics = 0:
#: must be >= 1``): the upper end only.
HARMONICS = Range(high=MAX_HARMONICS)


def harmonics_option(section: str, *, default: int | None = None) -> Argument:
    """The --harmonics N option of a command whose case sets its cut-off harmonic in ``[section]
    harmonics``: the value, checked against :data:`HARMONICS`, overrides the case's. ``default`` is the
    cut-off the command takes when neither gives one, named in the help (the option's own default stays
    None: the command decides)."""
    note = f"; default {default}" if default is not None else ""
    return arg(
        "--harmonics",
        type=int,
        metavar="N",
        check=HARMONICS,
        help=f"cut-off harmonic N (overrides [{section}] harmonics{note})",
    )


@dataclass(frozen=True)
class Argument:
    """The positional and keyword arguments of one ``ArgumentParser.add_argument`` call, and the
    :class:`Range` its value (or each of its values) must lie in."""

    args: tuple[str, ...]
    kwargs: dict[str, Any]
    check: Range | None = None

    @property
    def dest(self) -> str:
        """The name of the parsed value (``--write-case`` → ``write_case``), as argparse derives it."""
        return self.kwargs.get("dest") or self.args[0].lstrip("-").replace("-", "_")


def arg(*args: str, check: Range | None = None, **kwargs: Any) -> Argument:
    """Declare an argument of a subcommand, as for ``ArgumentParser.add_argument``; ``check`` is the range
    of a numeric value, checked by :func:`check_arguments` (``--harmonics 0: must be >= 1``)."""
    return Argument(args, kwargs, check)


def case_file(help: str) -> Argument:
    """The positional case file (TOML) of a command; ``help`` says which of its sections the command reads."""
    return arg("case", type=Path, help=help)


def check_arguments(arguments: Iterable[Argument], args: argparse.Namespace) -> None:
    """Refuse a numeric option outside its declared :class:`Range`: ``--harmonics 0: must be >= 1``.

    Raises
    ------
    ParameterError
        The first option out of its range (a list option: its first value out of range).
    """
    for a in arguments:
        if a.check is None:
            continue
        value = getattr(args, a.dest, None)
        for v in value if isinstance(value, (list, tuple)) else [value]:
            rule = a.check(v) if v is not None else None
            if rule is not None:
                raise ParameterError(f"{a.args[0]} {v if isinstance(v, int) else format(v, 'g')}: {rule}")


# ------------------------------------------------------------------------------------ output files
#: What matplotlib writes, by suffix, when it cannot be asked (its default backends' formats).
PLOT_FORMATS = ("eps", "jpeg", "jpg", "pdf", "pgf", "png", "ps", "raw", "rgba", "svg", "svgz", "tif", "tiff", "webp")


def _plot_formats() -> tuple[str, ...]:
    """The file formats matplotlib's savefig writes (:data:`PLOT_FORMATS` without matplotlib)."""
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        return PLOT_FORMATS
    return tuple(sorted(FigureCanvasBase.get_supported_filetypes()))


def output_file(text: str) -> Path:
    """An output file name (an argparse type): not empty, not a folder name such as ``.`` or ``out/``."""
    path = Path(text)
    if not text.strip() or text.endswith(("/", "\\")) or path.name in ("", ".", "..") or "\x00" in text:
        raise argparse.ArgumentTypeError(f"expected a file name, got {text!r}")
    return path


def plot_file(text: str) -> Path:
    """A --plot file name (an argparse type): its suffix one of the image formats matplotlib writes."""
    path = output_file(text)
    formats = _plot_formats()
    if path.suffix.lower().lstrip(".") not in formats:
        raise argparse.ArgumentTypeError(
            f"{text!r}: the file name must end in an image format matplotlib writes: {', '.join('.' + f for f in formats)}"
        )
    return path


#: Largest case file read [bytes] (the example cases are ~2 KB; sampled roads belong in a road file).
MAX_CASE_BYTES = 16 * 2**20


def check_case_file(args: argparse.Namespace) -> None:
    """Refuse, before reading it, a case file that is a device or pipe (``/dev/zero``), a folder, or larger
    than :data:`MAX_CASE_BYTES`. A missing file is left to the reader (its one-line ``No such file``).

    Raises
    ------
    ParameterError
        ``/dev/zero: not a regular file (a case file must be a TOML file)``.
    """
    path = getattr(args, "case", None)
    if path is None:
        return
    try:
        info = path.stat()
    except (OSError, ValueError):
        return
    if not stat.S_ISREG(info.st_mode):
        raise ParameterError(f"{path}: not a regular file (a case file must be a TOML file)")
    if info.st_size > MAX_CASE_BYTES:
        raise ParameterError(
            f"{path}: {info.st_size / 2**20:.0f} MiB: case files are limited to {MAX_CASE_BYTES // 2**20} MiB"
        )


def check_outputs(args: argparse.Namespace) -> None:
    """Refuse, before solving, a --json, --plot or --save file whose folder does not exist, or that is a
    folder. Folders are never created here: only ``ringtire demo --out DIR`` creates the folder it is given.

    Raises
    ------
    ParameterError
        ``--json a/b/x.json: the folder a/b does not exist (create it first)``.
    """
    for name in ("json", "plot", "save"):
        path: Path | None = getattr(args, name, None)
        if path is None:
            continue
        base = path.with_suffix("") if path.suffix in (".npz", ".json") else path
        targets = [base.with_name(base.name + s) for s in (".npz", ".json")] if name == "save" else [path]
        if path.parent.exists() and not path.parent.is_dir():
            raise ParameterError(f"--{name} {path}: {path.parent} is a file, not a folder")
        if not path.parent.is_dir():
            raise ParameterError(f"--{name} {path}: the folder {path.parent} does not exist (create it first)")
        for target in targets:
            if target.is_dir():
                raise ParameterError(f"--{name} {path}: {target} is a folder, not a file")
        _check_writable(name, path)


def _check_writable(name: str, path: Path) -> None:
    """Refuse an output folder where no file can be created (read-only, or /proc), before the solve: by
    creating and removing a temporary file there (permissions alone do not tell, e.g. for root)."""
    try:
        with tempfile.TemporaryFile(dir=path.parent):
            pass
    except OSError as exc:
        raise ParameterError(
            f"--{name} {path}: no file can be written in {path.parent} ({exc.strerror or exc})"
        ) from None


@dataclass(frozen=True)
class Command:
    """A subcommand: its name, one-line help, arguments and the function that runs it."""

    name: str
    help: str
    arguments: tuple[Argument, ...]
    run: Callable[[argparse.Namespace], int]

    @property
    def synopsis(self) -> str:
        """``ringtire NAME POSITIONAL... [options]``: the short usage of a one-line usage error."""
        positionals = [a.args[0] for a in self.arguments if not a.args[0].startswith("-")]
        return " ".join(["ringtire", self.name, *positionals, "[options]"])


#: Registered subcommands, in the order of ``ringtire --help``.
COMMANDS: dict[str, Command] = {}


def command(name: str, help: str, *arguments: Argument) -> Callable[[Callable[[argparse.Namespace], int]], Any]:
    """Register the decorated function ``run(args) -> exit code`` as subcommand ``name``."""

    def register(run: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
        COMMANDS[name] = Command(name, help, arguments, run)
        return run

    return register


def outputs(*, json: str, plot: str, save: bool = False) -> tuple[Argument, ...]:
    """The options --json OUT.json, --plot OUT.png and (with ``save``) --save BASE of a command, their help
    saying what the files hold (``json``, ``plot``: "write ..." follows)."""
    files = (
        arg("--json", type=output_file, metavar="OUT.json", help=f"write {json}"),
        arg("--plot", type=plot_file, metavar="OUT.png", help=f"write {plot} (.png, .pdf, .svg, ...)"),
    )
    saved = arg(
        "--save", type=output_file, metavar="BASE", help="write BASE.npz + BASE.json (exact, reloadable result)"
    )
    return (*files, saved) if save else files


def require_density(case: Case, need: str) -> None:
    """Refuse a case whose ring has no mass density: ``SOURCE: [ring] density is missing: NEED``."""
    if case.tire.ring.density is None:
        raise ParameterError(f"{case.source}: [ring] density is missing: {need}")


#: The --progress / --no-progress option of the long runs.
PROGRESS = arg(
    "--progress",
    action=argparse.BooleanOptionalAction,
    default=None,
    help="show a progress bar (default: for long runs on a terminal)",
)


# ------------------------------------------------------------------------------------------ output
def out(text: str = "") -> None:
    """Print one line on stdout."""
    print(text, file=sys.stdout)


def section(header: str | None, lines: Iterable[str]) -> None:
    """Print a header line (unless None) and, indented by two spaces, its summary lines."""
    if header is not None:
        out(header)
    for line in lines:
        out(f"  {line}")


def _plotting() -> Any:
    """The plotting module, after checking that matplotlib is importable (ImportError otherwise)."""
    from .. import plotting

    plotting.require_matplotlib()
    return plotting


def require_plotting(arguments: Iterable[Argument], args: argparse.Namespace) -> None:
    """When a figure is asked for (an option of type :func:`plot_file` is given: --plot, study's
    --plot-sensitivity, ...), check that matplotlib is importable (ImportError), before anything is read or
    solved. :func:`~ringtire.cli.main.main` checks it for every command."""
    if any(a.kwargs.get("type") is plot_file and getattr(args, a.dest, None) for a in arguments):
        _plotting()


def emit(
    args: argparse.Namespace,
    source: str,
    document: Callable[[], dict[str, Any]],
    plot: Callable[[Any], Any],
    result: Any = None,
) -> int:
    """Write the outputs a command's flags ask for, say what was written, and return EXIT_OK.

    The command has printed its summary (:func:`section`). With --json, ``document()`` builds the document,
    written with ``"case": source`` (the case file); with --save (where the command has it) ``result`` is
    written as ``BASE.npz`` + ``BASE.json``; with --plot, ``plot(plotting)`` draws the figure with the
    :mod:`ringtire.plotting` module and returns its axes.
    """
    from ..io.results import save_result, write_json

    written = []
    if args.json:
        doc = document()
        doc["case"] = source
        written.append(write_json(doc, args.json))
    if getattr(args, "save", None):
        written.extend(save_result(result, args.save))
    if getattr(args, "plot", None):
        plotting = _plotting()
        written.append(plotting.save_figure(plot(plotting), args.plot))
    for path in written:
        out(f"wrote {path}")
    return EXIT_OK


def report(
    args: argparse.Namespace,
    case: Case,
    header: str,
    lines: Iterable[str],
    document: Callable[[], dict[str, Any]],
    plot: Callable[[Any], Any],
    result: Any = None,
) -> int:
    """The last step of a command on a case: print its summary ``lines`` under ``ringtire VERSION COMMAND:
    header`` (:func:`section`), then write the outputs its flags ask for (:func:`emit`); returns EXIT_OK."""
    section(f"ringtire {__version__} {args.command}: {header}", lines)
    return emit(args, case.source, document, plot, result)


#: Largest --json document of a time history [bytes]: a JSON number costs ~20 bytes on disk and ~50 in
#: memory while it is written, so 64 MiB of JSON needs ~200 MB; the .npz of --save has no such limit.
MAX_JSON_BYTES = 64 * 2**20
#: Bytes of one recorded number in a JSON history (a float's shortest repr, ~18 characters, and a comma).
JSON_BYTES_PER_NUMBER = 20


def check_json_size(args: argparse.Namespace, steps: float, numbers_per_step: int) -> None:
    """With --json, refuse before running a history whose document would exceed :data:`MAX_JSON_BYTES`.

    ``steps`` time steps with ``numbers_per_step`` recorded numbers each (the step's time, forces,
    displacements, ...) give about ``steps × numbers_per_step × 20`` bytes.

    Raises
    ------
    ParameterError
        ``--json out.json: 2000000 steps × 17 numbers: about 648 MiB of JSON, beyond the 64 MiB limit of
        --json; write the run with --save BASE (BASE.npz holds every array exactly) instead``.
    """
    if not getattr(args, "json", None):
        return
    estimate = steps * numbers_per_step * JSON_BYTES_PER_NUMBER
    if estimate > MAX_JSON_BYTES:
        alternative = "--save BASE (BASE.npz holds every array exactly)" if hasattr(args, "save") else "no --json"
        raise ParameterError(
            f"--json {args.json}: {steps:.0f} steps × {numbers_per_step} numbers: about {estimate / 2**20:.0f} MiB "
            f"of JSON, beyond the {MAX_JSON_BYTES // 2**20} MiB limit of --json; write the run with {alternative} "
            "instead"
        )


# ----------------------------------------------------------------------------------- case summaries
def describe_case(case: Case) -> str:
    """``SOURCE: KIND foundation, N loads``."""
    n = len(case.loads)
    return f"{case.source}: {case.tire.foundation.kind} foundation, {n} load{'s' if n != 1 else ''}"


def describe_contact(case: Case) -> str:
    """``SOURCE: KIND foundation, tread H mm, ROAD`` (the road as it labels itself; no [road]: flat)."""
    fnd, tread = case.tire.foundation, case.tire.tread
    layer = f", tread {tread.thickness * 1e3:g} mm" if tread is not None else ", no tread"
    road = "flat road" if case.road is None else case.road.label
    return f"{case.source}: {fnd.kind} foundation{layer}, {road}"


def describe_roll(case: Case) -> str:
    """:func:`describe_contact` with the foundation damping, the inflation and the hoop tension."""
    inflation = case.tire.inflation
    pressure = f", inflation {inflation.pressure / 1e5:g} bar" if inflation is not None else ""
    return (
        f"{describe_contact(case)}, c_r = {case.tire.foundation.c_r:g} N s/m/rad{pressure}, "
        f"hoop_tension = {case.hoop_tension!r}"
    )
