"""A fuzz test of the command line: mutated example case files and mutated arguments, run in-process.

Every run of ``ringtire.cli.main(argv)`` must end in one of three ways:

- exit 2 with exactly one ``error: ...`` line on stderr (``warning: ...`` lines may come before it);
- exit 0, every JSON file written strict JSON (no NaN or Infinity);
- exit 1 with one ``error: ...`` line holding the residual history of the failed iteration;

never a traceback, and within :data:`CASE_SECONDS`. Runs are kept small with the commands' own options
(few harmonics, few positions, short runs).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import time
import tomllib
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from ringtire.cli import main  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "examples" / "cases"
#: Longest run of one case [s] (a run is a few small solves; the margin is for a loaded machine).
CASE_SECONDS = float(os.environ.get("RINGTIRE_FUZZ_CASE_SECONDS", "20"))
#: Examples per test (the two tests together stay within about a minute).
EXAMPLES = int(os.environ.get("RINGTIRE_FUZZ_EXAMPLES", "100"))

#: The case files fuzzed, with a command and the options that keep its run small.
RUNS = {
    "npt_collapsible.toml": ["static", "--harmonics", "8"],
    "npt_linear.toml": ["static", "--harmonics", "8"],
    "npt_bilinear.toml": ["static", "--harmonics", "8"],
    "distributed.toml": ["static", "--harmonics", "8"],
    "modes.toml": ["modes", "--harmonics", "3"],
    "contact_flat_linear.toml": ["contact", "--harmonics", "12"],
    "contact_cleat.toml": ["cleat", "--steps", "2", "--harmonics", "12"],
    "contact_load.toml": ["stiffness", "--deflections", "0.01", "--harmonics", "12"],
    "roll_cleat.toml": ["campbell", "--speeds", "0,100", "--harmonics", "3"],
    "pulse_collapsible.toml": ["dynamic", "--harmonics", "6"],
}

#: Failures found in modules the command line does not own, pinned so that the test still runs: each
#: entry is (the exception's type name, a piece of its message), matched against an escaped exception.
#: See the report of the fuzzing work for the inputs that raise them.
KNOWN: tuple[tuple[str, str], ...] = (
    # Tracebacks the fuzzer has found in the library and that are not fixed yet (exception type, message part);
    # each one is an open defect. Empty: the ones it found (a singular compliance at E_theta = 1e300, overflows at
    # harmonics = 10**30 and radius = 1e300, inf in the eigensolver at width = 1e300) are refused by bounds now.
)


# ------------------------------------------------------------------------------------------- TOML text
def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def toml_text(doc: dict) -> str:
    """A TOML document of tables, arrays of tables and values (what the example cases use)."""
    lines = []
    for name, section in doc.items():
        if isinstance(section, dict):
            lines.append(f"[{json.dumps(name)}]")
            lines.extend(f"{json.dumps(k)} = {_toml_value(v)}" for k, v in section.items())
        elif isinstance(section, list) and section and all(isinstance(s, dict) for s in section):
            for table in section:
                lines.append(f"[[{json.dumps(name)}]]")
                lines.extend(f"{json.dumps(k)} = {_toml_value(v)}" for k, v in table.items())
        else:
            lines.insert(0, f"{json.dumps(name)} = {_toml_value(section)}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------ strategies
NUMBERS = st.one_of(
    st.sampled_from([0, -1, 1, 0.0, -0.0, -1.0, 1e300, -1e300, 1e-300, 10**30, -(10**30), 2**63, math.nan, math.inf]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**40), max_value=10**40),
)
QUANTITIES = st.sampled_from(
    ["5 kg", "3 s", "2 GPa", "20 mm", "1e400 m", "-5 deg", "60 km/h", "1 N/m/rad", "nan m", "abc", "", "1 +", "m"]
)
VALUES = st.one_of(
    NUMBERS,
    QUANTITIES,
    st.text(max_size=12),
    st.booleans(),
    st.lists(NUMBERS, max_size=3),
    st.just({"x": 1}),
)


@st.composite
def mutated_case(draw: st.DrawFn) -> tuple[str, str]:
    """(case file name, the TOML text of a mutated copy): values replaced, keys removed or added."""
    name = draw(st.sampled_from(sorted(RUNS)))
    doc = tomllib.loads((CASES / name).read_text(encoding="utf-8"))
    for _ in range(draw(st.integers(1, 3))):
        tables = [(k, t) for k, v in doc.items() for t in (v if isinstance(v, list) else [v]) if isinstance(t, dict)]
        section, table = draw(st.sampled_from(tables))
        action = draw(st.sampled_from(["replace", "replace", "replace", "remove", "add", "drop-section"]))
        keys = sorted(table)
        if action == "replace" and keys:
            table[draw(st.sampled_from(keys))] = draw(VALUES)
        elif action == "remove" and keys:
            del table[draw(st.sampled_from(keys))]
        elif action == "add":
            table[draw(st.sampled_from(["bogus", "file", "type", "kind", "harmonics", "speed"]))] = draw(VALUES)
        elif action == "drop-section" and len(doc) > 1:
            doc.pop(section, None)
    return name, toml_text(doc)


OPTION_VALUES = st.one_of(
    st.sampled_from(["0", "-1", "1", "3", "1e9", "99999999999999999999", "nan", "inf", "-inf", "1e-300", "abc", ""]),
    QUANTITIES,
    st.text(max_size=8),
)
OPTIONS = st.sampled_from(
    ["--harmonics", "--speed", "--dt", "--deflection", "--load", "--start", "--stop", "--steps", "--deflections",
     "--speeds", "--method", "--json", "--plot", "--save"]
)  # fmt: skip
FILES = st.sampled_from(["", ".", "out/", "missing/x.json", "x.txt", "x", "x.json", "x.svg", "/dev/null"])


# ------------------------------------------------------------------------------------------ the oracle
def run(argv: list[str]) -> tuple[int | None, str, BaseException | None, float]:
    """main(argv): (exit code, stderr, the exception that escaped it or None, seconds)."""
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    code, escaped = None, None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # main prints a ModelValidityWarning itself; numpy's own are not ours
        try:
            code = main(argv)
        except SystemExit as exc:  # pragma: no cover - main returns its exit code
            code = exc.code if isinstance(exc.code, int) else 2
        except BaseException as exc:  # noqa: BLE001 - any escape is the finding
            escaped = exc
    return code, err.getvalue(), escaped, time.perf_counter() - start


def _strict(constant: str) -> None:
    raise ValueError(f"the JSON holds {constant}")


#: Exit codes seen, for a look at what the fuzzer reached (``pytest -s``).
SEEN: dict[int | None, int] = {}


def check(argv: list[str], folder: Path) -> None:
    for old in folder.rglob("*"):
        if old.is_file() and old.suffix in (".json", ".npz", ".png", ".svg"):
            old.unlink()
    code, err, escaped, seconds = run(argv)
    SEEN[code] = SEEN.get(code, 0) + 1
    if escaped is not None:
        if any(type(escaped).__name__ == kind and text in str(escaped) for kind, text in KNOWN):
            return
        raise AssertionError(f"{argv}: {type(escaped).__name__}: {escaped}") from escaped
    assert "Traceback" not in err, (argv, err)
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("warning: ")]
    if code == 2:
        assert len(lines) == 1 and lines[0].startswith("error: "), (argv, err)
    elif code == 1:  # a ConvergenceError (its residual history) or an EquilibriumError (no equilibrium)
        assert len(lines) == 1 and lines[0].startswith("error: "), (argv, err)
        assert "residual history" in lines[0] or "equilibrium" in lines[0], (argv, err)
    else:
        assert code == 0, (argv, code, err)
        for path in folder.rglob("*.json"):
            json.loads(path.read_text(encoding="utf-8"), parse_constant=_strict)
    assert seconds < CASE_SECONDS, (argv, seconds)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("fuzz")
    (path / "profile.csv").write_text("0 0\n1 0.01\n", encoding="utf-8")
    return path


@pytest.fixture(autouse=True)
def _in_folder(folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(folder)


COMMON = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def teardown_module() -> None:
    print("exit codes of the fuzzed runs:", SEEN)


@COMMON
@given(case=mutated_case(), json_out=st.booleans())
def test_mutated_case_files(folder: Path, case: tuple[str, str], json_out: bool) -> None:
    name, text = case
    path = folder / f"fuzz_{name}"
    path.write_text(text, encoding="utf-8")
    command, *options = RUNS[name]
    check([command, str(path), *options, *(["--json", "fuzz.json"] if json_out else [])], folder)


@COMMON
@given(
    name=st.sampled_from(sorted(RUNS)),
    changes=st.lists(st.tuples(OPTIONS, st.one_of(OPTION_VALUES, FILES)), min_size=1, max_size=3),
    case_file=st.one_of(st.none(), FILES, st.sampled_from(["/dev/zero", "profile.csv", "missing.toml"])),
)
def test_mutated_arguments(folder: Path, name: str, changes: list[tuple[str, str]], case_file: str | None) -> None:
    command, *options = RUNS[name]
    argv = [command, str(CASES / name) if case_file is None else case_file, *options]
    for option, value in changes:
        argv += [option, value]
    check(argv, folder)
