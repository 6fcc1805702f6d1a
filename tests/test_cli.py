"""The command line (ringtire.cli): outputs, summaries, exit codes and one-line errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import ringtire as rt  # noqa: E402
from ringtire.cli import COMMANDS, main  # noqa: E402
from ringtire.io.config import default_case, read_case  # noqa: E402
from ringtire.io.results import load_result  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "examples" / "cases"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


def write_case(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ")
    return lines[0]


# ------------------------------------------------------------------------------------------ outputs
@pytest.mark.parametrize(
    ("output", "message"),
    [
        ("new/dirs/x.json", "--json new/dirs/x.json: the folder new/dirs does not exist (create it first)"),
        ("case.toml/x.json", "--json case.toml/x.json: case.toml is a file, not a folder"),
        ("/proc/x.json", "--json /proc/x.json: no file can be written in /proc"),
    ],
)
def test_an_output_that_cannot_be_written_is_refused_before_the_solve(output, message, tmp_path, capsys):
    """One line, exit 2, and no folder created: only ``demo --out`` creates the folder it is given."""
    write_case(tmp_path / "case.toml", (CASES / "npt_collapsible.toml").read_text(encoding="utf-8"))
    assert main(["static", "case.toml", "--json", output]) == 2
    captured = capsys.readouterr()
    assert message in one_error_line(captured.err) and captured.out == ""  # nothing solved
    assert not (tmp_path / "new").exists()


# ------------------------------------------------------------------------------------------ static
def test_static_writes_json_plot_and_save(tmp_path, capsys):
    (tmp_path / "out").mkdir()  # the command line creates no folder for --json, --plot, --save
    code = main(
        [
            "static",
            str(CASES / "npt_collapsible.toml"),
            "--json",
            "out/result.json",
            "--plot",
            "out/result.png",
            "--save",
            "out/run",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads((tmp_path / "out/result.json").read_text())
    assert doc["method"] == "active-set" and doc["harmonics"] == 50
    assert doc["case"].endswith("npt_collapsible.toml")
    assert doc["units"]["u_r"] == "m"
    assert (tmp_path / "out/result.png").read_bytes()[:8] == PNG
    again = load_result(tmp_path / "out/run")
    assert again.collapsed_arcs == doc["collapsed_arcs"]
    # The human summary: peak u_r, hub force, collapsed arcs in degrees, iterations, time.
    assert "peak u_r:       -15.8" in out
    assert "hub force:" in out and "F_z = +999.8 N" in out
    assert "collapsed arcs: [-62.07°, +62.07°]" in out
    assert "iterations" in out and " ms" in out
    for name in ("result.json", "result.png", "run.npz", "run.json"):
        assert f"wrote out/{name}" in out


def test_static_overrides(tmp_path, capsys):
    code = main(
        ["static", str(CASES / "npt_collapsible.toml"), "--json", "r.json", "--harmonics", "20", "--method",
         "compensation"]
    )  # fmt: skip
    assert code == 0
    doc = json.loads((tmp_path / "r.json").read_text())
    assert (doc["harmonics"], doc["method"]) == (20, "compensation")
    assert doc["iterations"] > 2


def test_static_summary_only(capsys):
    assert main(["static", str(CASES / "npt_linear.toml")]) == 0
    assert "collapsed arcs: none (linear foundation)" in capsys.readouterr().out


def test_static_distributed_case(capsys):
    assert main(["static", str(CASES / "distributed.toml"), "--json", "d.json"]) == 0
    assert json.loads(Path("d.json").read_text())["loads"][0]["type"] == "distributed"


# -------------------------------------------------------------------------------------------- demo
def test_demo_writes_into_out_dir(tmp_path, capsys):
    assert main(["demo", "--out", "demo"]) == 0
    out = capsys.readouterr().out
    folder = tmp_path / "demo"
    for name in ("demo_deformed.png", "demo_load.png"):
        assert (folder / name).read_bytes()[:8] == PNG
    summary = json.loads((folder / "demo_summary.json").read_text())
    collapsible, linear = summary["collapsible"]["u_r_bottom"], summary["linear"]["u_r_bottom"]
    assert collapsible < linear < 0  # the collapsible foundation gives the larger inward deflection
    assert summary["ringtire_version"] == rt.__version__
    assert load_result(folder / "demo_result").method == "active-set"
    assert str(folder.resolve()) in out
    assert f"collapsible:  u_r(θ=0) = {collapsible * 1e3:+.4f} mm" in out
    assert f"linear:       u_r(θ=0) = {linear * 1e3:+.4f} mm" in out
    for name in ("demo_deformed.png", "demo_load.png", "demo_summary.json", "demo_result.npz", "demo_result.json"):
        assert name in out
    # The contact part: the footprint at several deflections and a cleat pass at 20 mm (thesis Figs. 14, 17).
    for name in ("demo_pressure.png", "demo_cleat_pass.png"):
        assert (folder / name).read_bytes()[:8] == PNG and name in out
    flat = summary["contact"]["flat"]
    assert flat["deflection"] == 0.02 and flat["force"]["z"] > 0
    passing = json.loads((folder / "demo_cleat_pass.json").read_text())
    assert passing["deflection"] == 0.02 and passing["road"]["type"] == "cleat"
    assert max(passing["force_z"]) > 1.2 * flat["force"]["z"]  # the cleat raises the axle load
    assert "deflection [mm]" in out and "F_x:" in out
    # The rolling part: the cleat at 30 km/h (Fig. 22) and the Campbell diagram with its critical speeds (Fig. 27).
    for name in ("demo_roll.png", "demo_campbell.png"):
        assert (folder / name).read_bytes()[:8] == PNG and name in out
    rolled = json.loads((folder / "demo_roll.json").read_text())
    assert rolled["speed"]["km_h"] == pytest.approx(30.0) and rolled["time_step"]["source"] == "rule"
    assert max(rolled["force_z"]) - min(rolled["force_z"]) > np.ptp(rolled["quasi_static"]["force_z"])
    assert rolled["rolling_resistance"]["force"] > 0 and rolled["rolling_resistance"]["coefficient"] < 0.05
    diagram = json.loads((folder / "demo_campbell.json").read_text())
    assert (
        diagram["speed"][-1] == pytest.approx(300.0) and diagram["critical_speed_no_centrifugal_tension"]["km_h"] < 400
    )
    assert "critical speed:" in out and "without centrifugal tension:" in out and "road speed = |Ω| × 0.3 m" in out


def test_demo_defaults_to_current_folder(tmp_path, capsys):
    assert main(["demo"]) == 0
    assert (tmp_path / "demo_summary.json").exists()


def test_demo_write_case(tmp_path, capsys):
    assert main(["demo", "--out", "d", "--write-case", "case.toml"]) == 0
    copy = read_case(tmp_path / "case.toml")
    assert (copy.tire, copy.loads, copy.solver) == (default_case().tire, default_case().loads, default_case().solver)
    assert "ringtire static case.toml" in capsys.readouterr().out
    # It does not overwrite an existing file.
    assert main(["demo", "--out", "d", "--write-case", "case.toml"]) == 2
    assert "file exists" in one_error_line(capsys.readouterr().err)


# ----------------------------------------------------------------------------------------- dynamic
PULSE = CASES / "pulse_collapsible.toml"


def pulse_text(**replace: str) -> str:
    """The pulse example case, shortened to 20 ms and N = 20, with text replacements (old=new pairs)."""
    text = PULSE.read_text().replace('end = "60 ms"', 'end = "20 ms"').replace("harmonics = 50", "harmonics = 20")
    text = text.replace('snapshots = ["2.5 ms", "5 ms", "7.5 ms", "10 ms", "11 ms", "15 ms", "20 ms"]',
                        'snapshots = ["5 ms", "10 ms"]')  # fmt: skip
    for old, new in replace.values():
        assert old in text, old
        text = text.replace(old, new)
    return text


def test_dynamic_writes_json_plot_and_save(tmp_path, capsys):
    write_case(tmp_path / "case.toml", pulse_text())
    (tmp_path / "out").mkdir()
    code = main(["dynamic", "case.toml", "--json", "out/d.json", "--plot", "out/d.png", "--save", "out/run"])
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads((tmp_path / "out/d.json").read_text())
    for key in ("t", "hub_force", "hub_force_stiffness", "hub_force_damping", "u_r_bottom", "output_angles",
                "displacements", "collapsed_arcs", "collapsed_fraction", "iterations", "method", "energy", "units",
                "snapshots", "excitation", "loads", "tire", "summary"):  # fmt: skip
        assert key in doc, key
    steps = 201
    assert len(doc["t"]) == len(doc["u_r_bottom"]) == len(doc["hub_force"]["x"]) == len(doc["hub_force"]["z"]) == steps
    assert doc["t"][-1] == pytest.approx(0.02)
    assert (doc["units"]["hub_force"], doc["units"]["u_r_bottom"]) == ("N", "m")
    assert doc["output_angles"] == pytest.approx([0.0, np.pi / 2, np.pi])
    assert doc["method"] == "active-set" and doc["harmonics"] == 20 and doc["energy"] is None
    assert doc["case"] == "case.toml"
    # The pulse pushes the bottom in and collapses the foundation there.
    assert min(doc["u_r_bottom"]) < -0.005
    assert any(arcs and arcs[0][0] < 0 < arcs[0][1] for arcs in doc["collapsed_arcs"])
    assert np.allclose(np.add(doc["hub_force_stiffness"]["z"], doc["hub_force_damping"]["z"]), doc["hub_force"]["z"])
    assert (tmp_path / "out/d.png").read_bytes()[:8] == PNG
    again = load_result(tmp_path / "out/run")
    assert again.u_r_bottom.tolist() == doc["u_r_bottom"]
    assert "u_r(θ=0):       min -" in out and "collapsed:      up to" in out
    for name in ("d.json", "d.png", "run.npz", "run.json"):
        assert f"wrote out/{name}" in out


def test_dynamic_linear_case_keeps_the_energy(tmp_path, capsys):
    write_case(tmp_path / "case.toml", pulse_text(kind=('kind = "collapsible"', 'kind = "linear"')))
    assert main(["dynamic", "case.toml", "--json", "d.json", "--harmonics", "10"]) == 0
    doc = json.loads(Path("d.json").read_text())
    assert doc["method"] == "linear" and doc["harmonics"] == 10
    assert set(doc["energy"]) == {"kinetic", "strain", "work", "dissipated"}
    assert doc["summary"]["energy_balance_error"] < 1e-9
    assert doc["collapsed_fraction"] is None
    assert "energy:" in capsys.readouterr().out


def test_dynamic_progress_bar(tmp_path, capsys):
    write_case(tmp_path / "case.toml", pulse_text())
    assert main(["dynamic", "case.toml", "--progress"]) == 0
    assert "ringtire dynamic" in capsys.readouterr().err  # tqdm's bar, on stderr
    assert main(["dynamic", "case.toml", "--no-progress"]) == 0
    assert capsys.readouterr().err == ""


def test_dynamic_overrides_method(tmp_path, capsys):
    write_case(tmp_path / "case.toml", pulse_text())
    assert main(["dynamic", "case.toml", "--json", "d.json", "--method", "compensation"]) == 0
    assert json.loads(Path("d.json").read_text())["method"] == "compensation"


@pytest.mark.parametrize(
    ("replace", "message"),
    [
        (
            ("density = 1100.0       # kg/m^3, required for dynamics", ""),
            "error: case.toml: [ring] density is missing: a dynamic run needs the ring's mass density",
        ),
        (
            ('step = "0.1 ms"', 'step = "2 ms"'),
            "error: case.toml: [time] step = 0.002 s cannot resolve [[excitation]] #1 (half-sine, shortest time "
            "scale 0.01 s): need step <= 0.001 s",
        ),
        (
            ('type = "half-sine"', 'type = "pulse"'),
            'error: case.toml: [[excitation]] #1: type = "pulse": must be one of',
        ),
        (
            ('duration = "10 ms"', 'duration = "10 kg"'),
            'error: case.toml: [[excitation]] #1 (half-sine) duration = "10 kg": expected a time (s)',
        ),
        (
            ("c_r = 36.0", "c_r = -36.0"),
            "error: case.toml: [foundation]: Foundation.c_r = -36.0 N s/m/rad: must be >= 0",
        ),
        (("loads = 0 ", "loads = 3 "), "error: case.toml: [[excitation]] #1 (half-sine) loads = [3]: no [[loads]]"),
    ],
    ids=["no-density", "coarse-step", "unknown-type", "bad-unit", "negative-damping", "bad-load-index"],
)
def test_dynamic_bad_input_exits_2_naming_it(tmp_path, capsys, replace, message):
    write_case(tmp_path / "case.toml", pulse_text(r=replace))
    assert main(["dynamic", "case.toml", "--json", "d.json"]) == 2
    captured = capsys.readouterr()
    assert one_error_line(captured.err).startswith(message)
    assert captured.out == "" and not Path("d.json").exists()


def test_dynamic_needs_time_and_excitation(capsys):
    assert main(["dynamic", str(CASES / "npt_collapsible.toml")]) == 2
    assert "a dynamic run needs a [time] section with end and step (s)" in one_error_line(capsys.readouterr().err)


def test_dynamic_non_convergence_exits_1(tmp_path, capsys):
    write_case(tmp_path / "case.toml", pulse_text(m=('method = "active-set"', 'method = "compensation"\nmax_iter = 1')))
    assert main(["dynamic", "case.toml", "--json", "d.json"]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert line.startswith("error: step ") and " s: compensation" in line
    assert not Path("d.json").exists()


# ------------------------------------------------------------------------------------------- modes
def test_modes_writes_the_table(tmp_path, capsys):
    (tmp_path / "m").mkdir()
    code = main(["modes", str(CASES / "modes.toml"), "--json", "m/modes.json", "--plot", "m/modes.png"])
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads((tmp_path / "m/modes.json").read_text())
    assert len(doc["modes"]) == 3 * 11  # n = 0..10 by default
    assert all(set(m) == {"n", "frequency_hz", "kind"} for m in doc["modes"])
    kinds = {m["kind"] for m in doc["modes"]}
    assert {"breathing", "translation", "radial", "tangential"} <= kinds
    (translation,) = [m for m in doc["modes"] if m["kind"] == "translation"]
    assert translation["n"] == 1 and translation["frequency_hz"] == pytest.approx(43.76, abs=0.01)
    assert doc["units"]["modes"]["frequency_hz"] == "Hz"
    assert (tmp_path / "m/modes.png").read_bytes()[:8] == PNG
    assert "43.76 (translation)" in out and "wrote m/modes.json" in out


def test_modes_harmonics_and_unilateral_note(tmp_path, capsys):
    assert main(["modes", str(PULSE), "--json", "m.json", "--harmonics", "3"]) == 0
    assert len(json.loads(Path("m.json").read_text())["modes"]) == 12
    assert "collapsible foundation taken as linear" in capsys.readouterr().out


def test_modes_bad_input_exits_2(tmp_path, capsys):
    assert main(["modes", str(CASES / "npt_collapsible.toml")]) == 2
    assert "[ring] density is missing: natural frequencies need" in one_error_line(capsys.readouterr().err)
    assert main(["modes", str(CASES / "modes.toml"), "--harmonics", "-1"]) == 2
    assert "--harmonics -1: must be >= 1" in one_error_line(capsys.readouterr().err)  # the rule of 0 too


# -------------------------------------------------------------------------------------- exit codes
def test_parameter_error_exits_2_with_one_line(tmp_path, capsys):
    text = (CASES / "npt_collapsible.toml").read_text().replace("thickness = 0.02     # m", 'thickness = "2 kg"')
    write_case(tmp_path / "case.toml", text)
    assert main(["static", "case.toml", "--json", "out.json"]) == 2
    captured = capsys.readouterr()
    assert one_error_line(captured.err) == 'error: case.toml: [ring] thickness = "2 kg": expected a length (m)'
    assert captured.out == ""
    assert not (tmp_path / "out.json").exists()


def test_validation_error_exits_2(tmp_path, capsys):
    text = (CASES / "npt_collapsible.toml").read_text().replace("k_r = 1.0e5", "k_r = -1.0")
    write_case(tmp_path / "case.toml", text)
    assert main(["static", "case.toml"]) == 2
    assert "Foundation.k_r = -1.0 N/m/rad: must be >= 0" in one_error_line(capsys.readouterr().err)


@pytest.mark.parametrize(
    "old, new, message",
    [
        ('"1e4 N/m/rad"', '"-1 N/m/rad"', "[foundation]: Foundation.k_r_compression = -1.0 N/m/rad: must be >= 0"),
        ('"1e4 N/m/rad"', "2e5", "Foundation.k_r_compression = 200000.0 N/m/rad: must be <= k_r = 100000.0 N/m/rad"),
        ('kind = "bilinear"', 'kind = "linear"', "k_r_compression = 10000.0 N/m/rad: only for kind = 'bilinear'"),
    ],
)
def test_bilinear_bad_input_exits_2_naming_the_key(tmp_path, capsys, old, new, message):
    text = (CASES / "npt_bilinear.toml").read_text()
    assert old in text
    write_case(tmp_path / "case.toml", text.replace(old, new, 1))
    assert main(["static", "case.toml"]) == 2
    assert message in one_error_line(capsys.readouterr().err)


def test_missing_case_file_exits_2(capsys):
    assert main(["static", "nope.toml"]) == 2
    assert "nope.toml" in one_error_line(capsys.readouterr().err)


def test_bad_override_exits_2(capsys):
    assert main(["static", str(CASES / "npt_collapsible.toml"), "--harmonics", "0"]) == 2
    assert "StaticOptions.harmonics = 0: must be >= 1" in one_error_line(capsys.readouterr().err)


@pytest.mark.parametrize(
    "argv",
    [
        [],
        ["bogus"],
        ["static"],
        ["static", "x.toml", "--method", "newton"],
        ["static", "x.toml", "--harmonics", "many"],
    ],
)
def test_usage_errors_exit_2(argv, capsys):
    assert main(argv) == 2
    assert "usage: ringtire" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "usage"),
    [
        ([], "usage: ringtire [--version] [--debug] COMMAND [options]; see ringtire --help"),
        (["bogus"], "usage: ringtire [--version] [--debug] COMMAND"),
        (["static"], "usage: ringtire static case [options]; see ringtire static --help"),
        (["static", "x.toml", "--method", "newton"], "usage: ringtire static case [options]"),
        (["stiffness", "x.toml", "--deflections", "a,b"], "usage: ringtire stiffness case [options]"),
        (["roll", "x.toml", "--speed", "60 kg"], "usage: ringtire roll case [options]"),
        (["demo", "--bogus"], "unrecognized option --bogus (usage: ringtire demo"),
        (["--bogus"], "unrecognized option --bogus (usage: ringtire [--version]"),
        (["static", "--bogus"], "unrecognized option --bogus (usage: ringtire static case"),  # not "case is required"
        (["static", "x.toml", "--harm=5", "--bogus=1"], "unrecognized option --bogus (usage: ringtire static"),
    ],
)
def test_usage_errors_are_one_line(argv, usage, capsys):
    """argparse's usage block is not printed: one line says what is wrong, the short usage and where the help is."""
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert usage in one_error_line(captured.err) and captured.out == ""


def test_help_lists_every_command(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    listed = {line.split()[0] for line in out.splitlines() if line.startswith("    ") and line.strip()}
    assert set(COMMANDS) <= listed
    for name, cmd in COMMANDS.items():
        assert main([name, "--help"]) == 0
        text = capsys.readouterr().out
        assert text.startswith(f"usage: ringtire {name}") and " ".join(cmd.help.split()[:3]) in " ".join(text.split())


def test_python_dash_m_help_and_one_line_error(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}

    def run(*argv: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "ringtire", *argv], capture_output=True, text=True, env=env, check=False
        )

    done = run("--help")
    assert done.returncode == 0 and all(name in done.stdout for name in COMMANDS)
    done = run("cleat", "x.toml", "--steps", "many")
    assert done.returncode == 2 and done.stdout == ""
    assert one_error_line(done.stderr).startswith("error: argument --steps: invalid int value: 'many'")


def test_convergence_error_exits_1_with_one_line(tmp_path, capsys):
    text = (
        (CASES / "npt_collapsible.toml")
        .read_text()
        .replace('method = "active-set"', 'method = "compensation"\nmax_iter = 2')
    )
    write_case(tmp_path / "case.toml", text)
    assert main(["static", "case.toml", "--json", "out.json"]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert line.startswith("error: compensation iteration: no convergence in 2 iterations")
    assert not (tmp_path / "out.json").exists()


def test_debug_reraises(tmp_path):
    text = (
        (CASES / "npt_collapsible.toml")
        .read_text()
        .replace('method = "active-set"', 'method = "compensation"\nmax_iter = 2')
    )
    write_case(tmp_path / "case.toml", text)
    with pytest.raises(rt.ConvergenceError):
        main(["--debug", "static", "case.toml"])
    with pytest.raises(rt.ConvergenceError):
        main(["static", "case.toml", "--debug"])
    with pytest.raises(FileNotFoundError):
        main(["--debug", "static", "nope.toml"])


def test_missing_matplotlib_exits_1_before_solving(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["static", str(CASES / "npt_collapsible.toml"), "--plot", "x.png"]) == 1
    captured = capsys.readouterr()
    assert "needs matplotlib" in one_error_line(captured.err)
    assert captured.out == ""


@pytest.mark.parametrize(
    "argv",
    [
        ["fit", "nope.toml", "--plot", "x.png"],
        ["study", "nope.toml", "--out", "x.nc", "--plot-pareto", "x.png"],
        ["study", "nope.toml", "--out", "x.nc", "--sensitivity", "sobol", "--plot-sensitivity", "x.png"],
    ],
)
def test_every_figure_option_checks_matplotlib_before_reading(monkeypatch, tmp_path, capsys, argv):
    # the file is never read: the missing plotting library is the one error
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(argv) == 1
    captured = capsys.readouterr()
    assert "needs matplotlib" in one_error_line(captured.err)
    assert captured.out == ""


def test_version_and_help(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"ringtire {rt.__version__}"
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for name in COMMANDS:
        assert name in out


def test_python_dash_m(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    done = subprocess.run(
        [sys.executable, "-m", "ringtire", "--version"], capture_output=True, text=True, env=env, check=False
    )
    assert done.returncode == 0
    assert done.stdout.strip() == f"ringtire {rt.__version__}"


# ----------------------------------------------------------------------------------------- contact
CONTACT_LINEAR = CASES / "contact_flat_linear.toml"
CONTACT_CLEAT = CASES / "contact_cleat.toml"


def contact_text(path: Path = CONTACT_LINEAR, **replace: tuple[str, str]) -> str:
    """An example contact case with text replacements (old, new pairs) and N = 32 to keep the tests fast."""
    text = path.read_text()
    text += "" if "harmonics" in text else "harmonics = 32\n"
    for old, new in replace.values():
        assert old in text, old
        text = text.replace(old, new)
    return text


def test_contact_writes_json_plot_and_save(tmp_path, capsys):
    write_case(tmp_path / "case.toml", contact_text(CONTACT_CLEAT))
    (tmp_path / "out").mkdir()
    code = main(["contact", "case.toml", "--json", "out/c.json", "--plot", "out/c.png", "--save", "out/run"])
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads((tmp_path / "out/c.json").read_text())
    # The keys the issue promises scripts.
    assert doc["deflection"] == 0.02
    assert set(doc["force"]) == {"x", "z"} and doc["force"]["z"] > 0
    assert len(doc["pressure"]["x"]) == len(doc["pressure"]["p"]) > 0 and min(doc["pressure"]["p"]) >= 0
    assert doc["contact_length"] > 0
    assert doc["collapsed_arcs"] and doc["case"] == "case.toml"
    assert (tmp_path / "out/c.png").read_bytes()[:8] == PNG
    again = load_result(tmp_path / "out/run")
    assert again.force == (doc["force"]["x"], doc["force"]["z"])
    assert "contact: case.toml: collapsible foundation, tread 10 mm, cleat road (rectangular, 10 mm high)" in out
    assert "deflection:     20.0000 mm (prescribed)" in out
    assert "contact patch:" in out and "peak pressure" in out and "collapsed arcs: [-" in out
    for name in ("c.json", "c.png", "run.npz", "run.json"):
        assert f"wrote out/{name}" in out


def test_contact_load_case_and_overrides(tmp_path, capsys):
    assert main(["contact", str(CASES / "contact_load.toml"), "--json", "l.json", "--harmonics", "32"]) == 0
    doc = json.loads(Path("l.json").read_text())
    assert doc["force"]["z"] == pytest.approx(3000.0, rel=1e-9) and 0.0 < doc["deflection"] < 0.05
    assert doc["harmonics"] == 32
    assert "(carries the load F_z = 3000 N)" in capsys.readouterr().out
    # --deflection replaces the case's load; --method the method.
    code = main(["contact", str(CASES / "contact_load.toml"), "--json", "d.json", "--harmonics", "32",
                 "--deflection", "0.01", "--method", "feedback"])  # fmt: skip
    assert code == 0
    doc = json.loads(Path("d.json").read_text())
    assert (doc["deflection"], doc["method"]) == (0.01, "feedback")


def test_stiffness_writes_the_curve(tmp_path, capsys):
    write_case(tmp_path / "case.toml", contact_text())
    code = main(["stiffness", "case.toml", "--deflections", "0.005,0.01,0.02", "--json", "k.json", "--plot", "k.png"])
    out = capsys.readouterr().out
    assert code == 0
    doc = json.loads(Path("k.json").read_text())
    assert doc["deflection"] == [0.005, 0.01, 0.02]
    assert len(doc["force_z"]) == 3 and np.all(np.diff(doc["force_z"]) > 0)
    assert Path("k.png").read_bytes()[:8] == PNG
    assert "deflection [mm]     F_z [N]" in out and "20.000" in out


def test_cleat_writes_the_pass(tmp_path, capsys):
    write_case(tmp_path / "case.toml", contact_text(CONTACT_CLEAT))
    argv = ["cleat", "case.toml", "--start", "-0.2", "--stop", "0.2", "--steps", "21", "--json", "p.json"]
    assert main([*argv, "--plot", "p.png"]) == 0
    out = capsys.readouterr().out
    doc = json.loads(Path("p.json").read_text())
    assert doc["position"] == pytest.approx(np.linspace(-0.2, 0.2, 21).tolist(), abs=1e-15)
    fx, fz = np.array(doc["force_x"]), np.array(doc["force_z"])
    assert len(fx) == len(fz) == 21
    assert fz.max() > fz[0] == pytest.approx(fz[-1])  # the cleat raises F_z; far away the flat-road load
    x = np.array(doc["position"])
    ahead, behind = (x > 0.01) & (x < 0.09), (x < -0.01) & (x > -0.09)  # the cleat inside the contact
    assert fx[ahead].max() < 0 < fx[behind].min()  # the cleat ahead resists, behind it pushes the tire on
    assert Path("p.png").read_bytes()[:8] == PNG
    assert "pass:           21 positions" in out
    # --deflection overrides [contact]
    assert main([*argv, "--deflection", "0.01"]) == 0
    assert json.loads(Path("p.json").read_text())["deflection"] == 0.01


def test_cleat_defaults(tmp_path, capsys):
    from ringtire.cli import CLEAT_START, CLEAT_STEPS, CLEAT_STOP

    assert (CLEAT_START, CLEAT_STOP, CLEAT_STEPS) == (-0.2, 0.2, 201)  # the example
    parser_args = COMMANDS["cleat"].arguments
    defaults = {a.args[0]: a.kwargs.get("default") for a in parser_args}
    assert (defaults["--start"], defaults["--stop"], defaults["--steps"]) == (-0.2, 0.2, 201)


@pytest.mark.parametrize(
    ("argv", "replace", "message"),
    [
        (["contact"], {"d": ("deflection = 0.02", "deflection = -0.05")}, "lifts the tire off the road"),
        (["contact"], {"d": ("deflection = 0.02", "deflection = 0.5")}, "pushes the tire through the rim"),
        (["contact"], {"t": ("thickness = 0.01     # m, h_t", "thickness = 0.35")}, "Tread.thickness = 0.35 m"),
        (
            ["contact"],
            {"r": ('type = "flat"', 'type = "cleat"\nshape = "rectangular"\nheight = 0.4\nwidth = 0.02')},
            "the cleat is larger than the tire",
        ),
        (["contact"], {"r": ('type = "flat"', 'type = "profile"\nfile = "missing.csv"')}, "missing.csv: cannot read"),
        (["contact"], {"c": ("deflection = 0.02", "deflection = 0.02\nload = 3000.0")}, "exactly one of deflection"),
        (["contact"], {"m": ('method = "lcp"', 'method = "newton"')}, "ContactOptions.method = 'newton'"),
        (["stiffness", "--deflections", "0.01,0.6"], {}, "pushes the tire through the rim"),
        (["cleat"], {}, "a cleat pass needs an obstacle"),
    ],
)
def test_contact_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, replace, message):
    write_case(tmp_path / "case.toml", contact_text(**replace))
    command, *rest = argv
    assert main([command, "case.toml", *rest]) == 2
    assert message in one_error_line(capsys.readouterr().err)


SMALL_RING_CASE = """
[ring]
radius = 0.05294
thickness = 3.084e-4
width = 0.09185
E_theta = 2.152e8
G = 1.742e8
section = "exact"
[foundation]
kind = "collapsible"
k_r = 6.201e8
k_theta = 13840
pre_deformation = 1.851e-7
[tread]
thickness = 9.774e-4
modulus = 2.699e6
[contact]
deflection = 0.000540713
harmonics = 8
"""


def test_contact_with_too_few_harmonics_for_its_footprint_warns_in_one_line(tmp_path, capsys):
    """The state balances (exit 0) but its force is not converged in N: one warning line says by how much
    F_z changes from N/2 and what to try; at N = 128 nothing is said."""
    write_case(tmp_path / "case.toml", SMALL_RING_CASE)
    assert main(["contact", "case.toml"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("warning: harmonics = 8: F_z = 85.0")
    assert "from harmonics = 4" in err[0] and "solve again with harmonics = 16" in err[0]
    assert main(["contact", "case.toml", "--harmonics", "128"]) == 0
    assert capsys.readouterr().err == ""


def test_contact_needs_a_tread(tmp_path, capsys):
    text = contact_text().replace("[tread]\nthickness = 0.01     # m, h_t\n", "").replace("modulus = 1.0e7 ", "# ")
    write_case(tmp_path / "case.toml", text)
    assert main(["contact", "case.toml"]) == 2
    assert "road contact needs a [tread] section" in one_error_line(capsys.readouterr().err)


def test_road_file_that_does_not_parse_exits_2(tmp_path, capsys):
    (tmp_path / "road.csv").write_text("x,z\n0,0\n1,bad\n", encoding="utf-8")
    write_case(tmp_path / "case.toml", contact_text(r=('type = "flat"', 'type = "profile"\nfile = "road.csv"')))
    assert main(["contact", "case.toml"]) == 2
    assert "road.csv line 3: z = 'bad' (column 1) is not a number" in one_error_line(capsys.readouterr().err)


@pytest.mark.parametrize(
    "argv",
    [
        ["stiffness", "case.toml"],  # --deflections is required
        ["stiffness", "case.toml", "--deflections", "a,b"],
        ["contact", "case.toml", "--method", "newton"],
    ],
)
def test_contact_usage_errors_exit_2(tmp_path, capsys, argv):
    write_case(tmp_path / "case.toml", contact_text())
    assert main(argv) == 2


def test_contact_deflection_and_load_together_exit_2(tmp_path, capsys):
    write_case(tmp_path / "case.toml", contact_text())
    assert main(["contact", "case.toml", "--deflection", "0.01", "--load", "100"]) == 2
    assert "not both" in one_error_line(capsys.readouterr().err)


def test_cleat_needs_a_deflection_and_two_steps(tmp_path, capsys):
    write_case(tmp_path / "case.toml", contact_text(CONTACT_CLEAT, d=("deflection = 0.02", "load = 1500.0")))
    assert main(["cleat", "case.toml", "--steps", "5"]) == 2
    assert "runs at a fixed deflection" in one_error_line(capsys.readouterr().err)
    assert main(["cleat", "case.toml", "--steps", "1", "--deflection", "0.02"]) == 2
    assert "at least 2 positions" in one_error_line(capsys.readouterr().err)


# ----------------------------------------------------------------------------------------- rolling
ROLL = CASES / "roll_cleat.toml"


def roll_text(**replace: tuple[str, str]) -> str:
    """The rolling example case with text replacements (old, new pairs); 0.15 m of road to keep tests fast."""
    text = ROLL.read_text().replace("distance = 0.3 ", "distance = 0.15 ")
    for old, new in replace.values():
        assert old in text, old
        text = text.replace(old, new)
    return text


def test_roll_writes_json_plot_and_save(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text())
    (tmp_path / "out").mkdir()
    code = main(["roll", "case.toml", "--speed", "60 km/h", "--json", "out/r.json", "--plot", "out/r.png",
                 "--save", "out/run", "--quasi-static"])  # fmt: skip
    captured = capsys.readouterr()
    assert code == 0, captured.err
    doc = json.loads((tmp_path / "out/r.json").read_text())
    for key in ("t", "force_x", "force_z", "road_force_x", "road_force_z", "speed", "position", "critical_speed",
                "hoop_tension", "dt", "time_step", "quasi_static", "units", "descriptions", "summary"):  # fmt: skip
        assert key in doc, key
    assert doc["speed"]["km_h"] == pytest.approx(60.0) and doc["speed"]["m_s"] == pytest.approx(60 / 3.6)
    assert doc["speed"]["rolling_radius_m"] == pytest.approx(0.30)
    assert doc["speed"]["omega_rad_s"] == pytest.approx(-60 / 3.6 / 0.30)
    assert doc["critical_speed"]["radius_m"] == doc["speed"]["rolling_radius_m"]
    assert len(doc["t"]) == len(doc["force_z"]) == len(doc["position"]) == doc["steps"] + 1
    assert doc["position"][0] == pytest.approx(0.15) and doc["position"][-1] == pytest.approx(0.0, abs=1e-3)
    assert doc["units"]["force_z"] == "N" and doc["units"]["speed"]["km_h"] == "km/h"
    # The cleat raises the axle force above its value on the flat road ahead of it.
    assert max(doc["force_z"]) > 1.2 * doc["force_z"][0]
    assert len(doc["quasi_static"]["force_z"]) == len(doc["quasi_static"]["position"]) > 10
    # The steady rolling resistance at the roll's speed and deflection: its road force is the roll's at t = 0
    # (the run starts in the steady contact, the cleat still ahead), and force = power / V.
    rr = doc["rolling_resistance"]
    assert rr["force"] > 0 and rr["force"] * 60 / 3.6 == pytest.approx(rr["power"], rel=1e-12)
    assert rr["road_force_x"] == pytest.approx(doc["road_force_x"][0], rel=1e-6)
    assert rr["load"] == pytest.approx(doc["road_force_z"][0], rel=1e-9)
    assert doc["units"]["rolling_resistance"]["force"] == "N" and doc["units"]["rolling_resistance"]["power"] == "W"
    assert (tmp_path / "out/r.png").read_bytes()[:8] == PNG
    again = load_result(tmp_path / "out/run")
    assert again.road_force[:, 1].tolist() == pytest.approx(doc["road_force_z"])
    assert "speed:          60 km/h" in captured.out and "critical speed:" in captured.out
    assert "the rule of ringtire.rolling" in captured.out and captured.err == ""


def test_roll_speed_from_the_case_and_progress_bar(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text(d=("distance = 0.15 ", "distance = 0.05 ")))
    assert main(["roll", "case.toml", "--json", "r.json", "--progress"]) == 0
    captured = capsys.readouterr()
    assert "ringtire dynamic" in captured.err  # tqdm's bar
    assert json.loads(Path("r.json").read_text())["speed"]["km_h"] == pytest.approx(30.0)


def test_roll_beyond_critical_speed_exits_2(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text(h=('hoop_tension = "consistent"', 'hoop_tension = "none"')))
    assert main(["roll", "case.toml", "--speed", "500 km/h", "--json", "r.json"]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "beyond the critical speed the steady rolling solution does not exist" in line
    assert "hoop_tension = 'none'" in line and "km/h" in line
    assert not Path("r.json").exists()


def test_roll_coarse_step_exits_2_or_warns(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text())
    assert main(["roll", "case.toml", "--speed", "60 km/h", "--dt", "2e-3"]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert line.startswith("error: case.toml: dt = 0.002 s at 60 km/h") and "Nyquist" in line
    assert main(["roll", "case.toml", "--speed", "60 km/h", "--dt", "4e-4", "--json", "r.json"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("warning: dt = 0.0004 s at 60 km/h") and "accuracy only" in err
    assert json.loads(Path("r.json").read_text())["time_step"]["notes"]


@pytest.mark.parametrize(
    ("argv", "replace", "message"),
    [
        ([], ("density = 1100.0 ", ""), "error: case.toml: [ring] density is missing"),
        (["--speed", "60 kg"], None, 'argument --speed: --speed = "60 kg": expected a speed (m/s)'),
        ([], ('speed = "30 km/h" ', ""), "a roll needs a speed"),
        ([], ("deflection = 0.02 ", "load = 1500.0 "), "a roll runs at a fixed deflection"),
    ],
    ids=["no-density", "bad-speed-unit", "no-speed", "load-not-deflection"],
)
def test_roll_bad_input_exits_2(tmp_path, capsys, argv, replace, message):
    write_case(tmp_path / "case.toml", roll_text(**({"r": replace} if replace else {})))
    assert main(["roll", "case.toml", *argv]) == 2
    err = capsys.readouterr().err
    assert message in (one_error_line(err) if "argument" not in message else err)


def test_campbell_writes_json_and_plot(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text())
    assert main(["campbell", "case.toml", "--speeds", "0:300:50", "--json", "c.json", "--plot", "c.png"]) == 0
    out = capsys.readouterr().out
    doc = json.loads(Path("c.json").read_text())
    assert doc["speed"] == pytest.approx([0, 50, 100, 150, 200, 250, 300])
    assert doc["omega_rad_s"] == pytest.approx([-v / 3.6 / 0.30 for v in doc["speed"]])
    assert doc["hoop_tension"] == "consistent" and doc["rolling_radius_m"] == pytest.approx(0.30)
    n2 = doc["modes"][2]
    assert n2["n"] == 2 and len(n2["forward_hz"]) == len(n2["backward_hz"]) == 7
    assert n2["forward_hz"][0] == pytest.approx(n2["backward_hz"][0])  # at rest the pair coincides
    assert n2["backward_hz"][-1] < n2["backward_hz"][0] < n2["forward_hz"][-1]
    crit, none = doc["critical_speed"], doc["critical_speed_no_centrifugal_tension"]
    assert set(crit) >= {"omega_rad_s", "m_s", "km_h", "radius_m"}
    assert none["km_h"] < 500 < crit["km_h"]  # the centrifugal tension stiffens the ring a lot
    assert "partial" not in doc and (tmp_path / "c.png").read_bytes()[:8] == PNG
    assert "without centrifugal tension:" in out


def test_campbell_partial_and_comma_speeds(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text(h=('hoop_tension = "consistent"', 'hoop_tension = "none"')))
    assert main(["campbell", "case.toml", "--speeds", "0,100,200", "--partial", "--json", "c.json"]) == 0
    doc = json.loads(Path("c.json").read_text())
    part = doc["partial"]
    assert len(part["frequency_hz"]) == len(part["arcs_deg"]) == len(part["excitable_n"]) == 3
    centre = [0.5 * (a + b) for a, b in part["arcs_deg"]]
    assert centre[2] < centre[1] < centre[0] == pytest.approx(0.0, abs=1e-9)  # the arc leans back with speed
    assert part["critical_speed"]["km_h"] < doc["critical_speed"]["km_h"]  # the arc lowers it (docs/model.md §12.5)
    assert part["excitable_n"][0] == [] and 2 in part["excitable_n"][2]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--speeds", "0:300"], "expected start:stop:step"),
        (["--speeds=-5,10"], "expected speeds >= 0 km/h"),
        (["--harmonics", "0"], "--harmonics 0: must be >= 1"),
    ],
)
def test_campbell_bad_input_exits_2(tmp_path, capsys, argv, message):
    write_case(tmp_path / "case.toml", roll_text())
    assert main(["campbell", "case.toml", *argv]) == 2
    assert message in capsys.readouterr().err


def test_campbell_missing_density_exits_2(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text(r=("density = 1100.0 ", "")))
    assert main(["campbell", "case.toml"]) == 2
    assert "[ring] density is missing" in one_error_line(capsys.readouterr().err)


# ------------------------------------------------------------------ inputs nobody expected (one line each)
def test_plain_number_speed_is_m_per_s(tmp_path, capsys):
    from ringtire.cli.rolling import _speed

    assert _speed("60") == 60.0 and _speed("60 km/h") == pytest.approx(60 / 3.6)


@pytest.mark.parametrize(
    ("command", "argv", "message"),
    [
        ("static", ["--save", ""], "argument --save: expected a file name, got ''"),
        ("static", ["--plot", "out.txt"], "must end in an image format matplotlib writes: "),
        (
            "static",
            ["--json", "path/to/new/dirs/x.json"],
            "--json path/to/new/dirs/x.json: the folder path/to/new/dirs",
        ),
        ("modes", ["--harmonics", "0"], "--harmonics 0: must be >= 1"),
        ("modes", ["--harmonics", "100000"], "--harmonics 100000: must be <= 1000"),
        ("static", ["--harmonics", "100000"], "--harmonics 100000: must be <= 1000"),
    ],
)
def test_bad_outputs_and_ranges_exit_2_with_one_line(tmp_path, capsys, command, argv, message):
    case = "modes.toml" if command == "modes" else "npt_linear.toml"
    assert main([command, str(CASES / case), *argv]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert message in line
    assert ".png" in line or "--plot" not in argv
    assert not (tmp_path / "path").exists()


@pytest.mark.parametrize(
    ("command", "argv", "message"),
    [
        ("contact", ["--deflection", "-0.01"], "--deflection -0.01: must be > 0"),
        ("contact", ["--load", "nan"], "--load nan: must be finite"),
        ("stiffness", ["--deflections", "0.01,inf"], "--deflections inf: must be finite"),
        ("cleat", ["--steps", "1000000"], "--steps 1000000: must be <= 10000"),
        ("cleat", ["--start=-1e300"], "--start -1e+300: must be >= -100"),
    ],
)
def test_numeric_options_are_range_checked(tmp_path, capsys, command, argv, message):
    write_case(tmp_path / "case.toml", contact_text(CONTACT_CLEAT))
    extra = ["--deflections", "0.01"] if command == "stiffness" and "--deflections" not in argv else []
    assert main([command, "case.toml", *argv, *extra]) == 2
    assert message in one_error_line(capsys.readouterr().err)


def test_roll_speed_and_step_ranges(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text())
    assert main(["roll", "case.toml", "--speed", "-5"]) == 2
    assert "--speed -5: must be > 0" in one_error_line(capsys.readouterr().err)
    assert main(["roll", "case.toml", "--dt", "0"]) == 2
    assert "--dt 0: must be > 0" in one_error_line(capsys.readouterr().err)
    assert main(["campbell", "case.toml", "--speeds", "0:1e12:1e-3"]) == 2
    assert "at most 10000" in one_error_line(capsys.readouterr().err)


def test_campbell_refuses_a_negative_deflection(tmp_path, capsys):
    write_case(tmp_path / "case.toml", roll_text(d=("deflection = 0.02 ", "deflection = -1.0 ")))
    assert main(["campbell", "case.toml", "--speeds", "0,100", "--harmonics", "3"]) == 2
    assert "deflection = -1.0 m: must be >= 0 and < the tread radius" in one_error_line(capsys.readouterr().err)


def test_case_file_that_is_a_device_exits_2(tmp_path, capsys):
    assert main(["static", "/dev/zero"]) == 2
    assert "/dev/zero: not a regular file" in one_error_line(capsys.readouterr().err)


def test_a_history_too_large_for_json_is_refused_before_running(tmp_path, capsys):
    write_case(tmp_path / "case.toml", pulse_text(e=('end = "20 ms"', 'end = "1000 s"')))
    assert main(["dynamic", "case.toml", "--json", "d.json"]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "MiB limit of --json" in line and "--save BASE" in line
    assert not (tmp_path / "d.json").exists()
