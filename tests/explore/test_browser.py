"""The explorer in a real headless browser: Debian's Chromium driven by Playwright (no browser download).

One server (``ringtire explore --no-browser`` in a subprocess) for the module, a fresh page (a fresh
session on the demo tire) per test. The numbers the page shows are compared with direct library calls.
Screenshots of two designs are kept in ``tests/artifacts/`` (git-ignored); the redraw time of a change is
measured in the browser, from the slider's release to the new number on the page, and printed.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ringtire.contact import solve_contact
from ringtire.explore.design import Design
from ringtire.io.config import read_case

pytestmark = pytest.mark.slow

CHROMIUM = Path("/usr/bin/chromium")
ARTIFACTS = Path(__file__).resolve().parents[1] / "artifacts"
#: The page shows 6 significant digits: a number agrees with the library's to half a unit of the 6th.
SHOWN = 5e-6
#: The longest wait for the page or a redraw [s] (a loaded 2-core machine; the measured times are printed).
WAIT_MS = 20_000

sync_api = pytest.importorskip("playwright.sync_api")
pytest.importorskip("bokeh")
if not CHROMIUM.exists():
    if os.environ.get("CI"):
        raise RuntimeError(f"{CHROMIUM} is missing: .ci/run installs Debian's chromium")
    pytest.skip(f"{CHROMIUM} is missing (apt-get install chromium)", allow_module_level=True)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    port = _free_port()
    home = tmp_path_factory.mktemp("explore")
    # The server's cache of first views in the test's folder: the first page's views computed, not read back.
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2] / "src"), XDG_CACHE_HOME=str(home))
    log = home / "server.log"
    started = time.perf_counter()
    with open(log, "w") as sink:  # a file, not a pipe: the server's request log must never block it
        proc = subprocess.Popen(
            [sys.executable, "-m", "ringtire", "explore", "--no-browser", "--port", str(port)],
            stdout=sink, stderr=subprocess.STDOUT, text=True, env=env,
        )  # fmt: skip
    url = f"http://127.0.0.1:{port}/"
    for _ in range(600):
        if log.read_text().strip() or proc.poll() is not None:
            break
        time.sleep(0.05)
    first = log.read_text().splitlines()[0]
    assert first.strip() == f"ringtire explore: {url} (Ctrl-C stops the server)", first
    for _ in range(600):  # listening (a GET would open a session of its own)
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            break
        except OSError:
            time.sleep(0.05)
    yield url, started
    proc.terminate()
    proc.wait(10)


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=["--no-sandbox"])
        yield b
        b.close()


@pytest.fixture
def page(browser, server):
    url, _ = server
    ctx = browser.new_context(viewport={"width": 1500, "height": 1150}, accept_downloads=True)
    pg = ctx.new_page()
    pg.goto(url)
    pg.wait_for_selector("#rt-num-vertical_stiffness", timeout=WAIT_MS)
    pg.wait_for_selector(".rt-foundation-k-r-slider .noUi-handle", timeout=WAIT_MS)
    pg.wait_for_selector(".bk-Canvas", timeout=WAIT_MS)  # the figures, sent once the inputs are painted
    pg.wait_for_load_state("networkidle")
    yield pg
    ctx.close()


def _number(page, name: str) -> float:
    return float(page.locator(f"#rt-num-{name}").inner_text())


def _wait_change(page, name: str, old: str) -> float:
    """Wait until number ``name`` no longer reads ``old``; the time it took [ms]."""
    return _until(page, lambda: page.locator(f"#rt-num-{name}").inner_text() not in (old, "—", "computing…"))


def _until(page, condition) -> float:
    """Poll ``condition()`` (Playwright's locators see into Bokeh's shadow roots, document.querySelector does
    not) every 10 ms until it holds; the time it took [ms]."""
    t = time.perf_counter()
    while not condition():
        if time.perf_counter() - t > WAIT_MS / 1e3:
            raise AssertionError(f"not within {WAIT_MS} ms")
        page.wait_for_timeout(10)
    return 1e3 * (time.perf_counter() - t)


#: In the page: the time from the next mouse release or key press until every fast view has been redrawn (see
#: the file's comment); shared with benchmarks/bench_explore.py.
_REDRAW_TIMER = (Path(__file__).parent / "redraw_timer.js").read_text(encoding="utf-8")


def _type(page, key_class: str, text: str) -> None:
    box = page.locator(f".{key_class} input").first
    box.fill(text)
    box.press("Enter")


def test_page_loads_with_the_demo_tire(browser, server):
    url, started = server
    ctx = browser.new_context()
    pg = ctx.new_page()
    t = time.perf_counter()
    pg.goto(url)
    pg.wait_for_selector("#rt-num-vertical_stiffness", timeout=WAIT_MS)
    print(f"\npage ready {time.perf_counter() - t:.2f} s after the request, "
          f"{time.perf_counter() - started:.2f} s after the command (server start included)")  # fmt: skip
    demo = Design().case
    res = solve_contact(demo.tire, demo.road, **demo.contact_kwargs())
    assert _number(pg, "vertical_stiffness") == pytest.approx(res.force[1] / res.deflection, rel=SHOWN)
    assert "demo tire" in pg.locator(".rt-source").first.inner_text()
    ctx.close()


def test_k_r_slider_gives_the_stiffness_of_a_direct_solve(page):
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    handle = page.locator(".rt-foundation-k-r-slider .noUi-handle").first
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 25, y, steps=5)  # a drag to the right: a stiffer foundation
    page.evaluate(_REDRAW_TIMER, "rt-num-vertical_stiffness")
    t = time.perf_counter()
    page.mouse.up()  # the release sets the value
    _wait_change(page, "vertical_stiffness", old)
    number_ms, ms = page.evaluate("() => window.__redraw")
    k_r = float(page.locator(".rt-foundation-k-r input").first.input_value())
    assert k_r > 1e5
    demo = Design().case
    tire = dataclasses.replace(demo.tire, foundation=dataclasses.replace(demo.tire.foundation, k_r=k_r))
    res = solve_contact(tire, demo.road, **demo.contact_kwargs())
    _until(page, lambda: abs(_number(page, "vertical_stiffness") / (res.force[1] / res.deflection) - 1) < SHOWN)
    total = 1e3 * (time.perf_counter() - t)
    assert _number(page, "vertical_stiffness") == pytest.approx(res.force[1] / res.deflection, rel=SHOWN)
    server_ms = float(page.locator(".rt-redraw-ms").first.inner_text())
    print(f"\nredraw after a k_r slider move (in the browser): the new number {number_ms:.0f} ms and every fast view "
          f"{ms:.0f} ms after the release (k_r = {k_r:g} N/m/rad, its stiffness checked {total:.0f} ms after it); "
          f"server-side change + views {server_ms:.0f} ms")  # fmt: skip


def test_an_invalid_value_shows_the_error_and_keeps_the_result(page):
    kept = page.locator("#rt-num-vertical_stiffness").inner_text()
    t = time.perf_counter()
    _type(page, "rt-ring-thickness", "-5 mm")
    page.locator(".rt-ring-thickness-error").first.wait_for()
    text = page.locator(".rt-ring-thickness-error .rt-error-text")
    _until(page, lambda: text.count() > 0 and "must be > 0" in text.first.inner_text())
    print(f"\nerror shown {1e3 * (time.perf_counter() - t):.0f} ms after Enter")
    assert re.search(r"Ring\.thickness = -0\.005 m: must be > 0", text.first.inner_text())
    assert page.locator("#rt-num-vertical_stiffness").inner_text() == kept
    page.evaluate(_REDRAW_TIMER, "rt-num-vertical_stiffness")
    _type(page, "rt-ring-thickness", "22 mm")  # a good value clears the error
    _wait_change(page, "vertical_stiffness", kept)
    number_ms, ms = page.evaluate("() => window.__redraw")
    print(
        f"redraw after a typed value (in the browser): the new number {number_ms:.0f} ms, every fast view {ms:.0f} ms "
        "after Enter"
    )
    _until(page, lambda: text.count() == 0)


def test_case_file_and_results_download_and_upload(page, tmp_path):
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    _type(page, "rt-foundation-k-r", "1.5e5")
    _wait_change(page, "vertical_stiffness", old)
    with page.expect_download(timeout=WAIT_MS) as info:
        page.locator(".rt-download-case button, .rt-download-case a").first.click()
    path = tmp_path / "design.toml"
    info.value.save_as(path)
    back = read_case(path)
    expected = Design()
    expected.accept("foundation.k_r", expected.candidate("foundation.k_r", 1.5e5))
    assert back.tire == expected.case.tire and back.road == expected.case.road
    assert back.contact == expected.case.contact
    with page.expect_download(timeout=WAIT_MS) as info:
        page.locator(".rt-download-results button, .rt-download-results a").first.click()
    doc = json.loads(Path(info.value.path()).read_text())
    res = solve_contact(back.tire, back.road, **back.contact_kwargs())
    assert doc["numbers"]["vertical_stiffness"] == pytest.approx(res.force[1] / res.deflection, rel=1e-12)
    assert doc["units"]["vertical_stiffness"] == "N/m"
    # ... and a case file uploaded (on the same page: a fresh page costs seconds) becomes the design.
    other = Design()
    other.accept("ring.radius", other.candidate("ring.radius", 0.35))
    path = tmp_path / "other.toml"
    path.write_text(other.to_toml(), encoding="utf-8")
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    page.locator(".rt-upload input[type=file]").first.set_input_files(str(path))
    _wait_change(page, "vertical_stiffness", old)
    res = solve_contact(other.case.tire, other.case.road, **other.case.contact_kwargs())
    assert _number(page, "vertical_stiffness") == pytest.approx(res.force[1] / res.deflection, rel=SHOWN)
    # The inputs show the uploaded design too. The browser shows them 10-40 ms after the numbers (measured under
    # load; CI once read the box at 0.3 just after the number had changed): wait for the box, then assert.
    radius = page.locator(".rt-ring-radius input").first
    lag = _until(page, lambda: radius.input_value() == "0.35")
    print(f"\nradius box shown {lag:.0f} ms after the numbers")
    assert float(radius.input_value()) == 0.35


def test_an_uploaded_ply_layup_gets_inputs_per_ply(page):
    layup = Path(__file__).resolve().parents[2] / "examples" / "cases" / "layup_cross_ply.toml"
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    page.locator(".rt-upload input[type=file]").first.set_input_files(str(layup))
    _wait_change(page, "vertical_stiffness", old)
    angle = page.locator(".rt-ring-plies-1-angle input").first
    angle.wait_for(timeout=WAIT_MS)
    assert angle.input_value() == "90" and page.locator(".rt-ring-thickness input").count() == 0
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    _type(page, "rt-ring-plies-1-angle", "45")
    _wait_change(page, "vertical_stiffness", old)
    expected = Design(read_case(layup))
    expected.accept("ring.plies.1.angle", expected.candidate("ring.plies.1.angle", 45.0))
    case = expected.case
    res = solve_contact(case.tire, case.road, **case.contact_kwargs())
    assert _number(page, "vertical_stiffness") == pytest.approx(res.force[1] / res.deflection, rel=SHOWN)


def test_screenshots_of_two_designs(page, tmp_path):
    ARTIFACTS.mkdir(exist_ok=True)
    page.wait_for_selector("#rt-num-critical_speed", timeout=WAIT_MS)
    first = ARTIFACTS / "explore_demo.png"
    page.locator(".rt-pin button").first.click()  # the demo tire as the grey reference
    page.wait_for_timeout(300)
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    page.screenshot(path=str(first), full_page=True)
    _type(page, "rt-foundation-k-r", "2.5e5")
    _wait_change(page, "vertical_stiffness", old)
    old = page.locator("#rt-num-vertical_stiffness").inner_text()
    page.locator(".rt-road-type select").first.select_option("flat")
    _wait_change(page, "vertical_stiffness", old)
    _until(page, lambda: page.locator("#rt-num-critical_speed").inner_text() not in ("—", "computing…"))
    second = ARTIFACTS / "explore_stiff_flat.png"
    page.screenshot(path=str(second), full_page=True)
    for f in (first, second):
        assert f.stat().st_size > 20_000  # a drawn page, not a blank one
        shutil.copy(f, tmp_path / f.name)
