"""Benchmark of the design explorer in a real browser (issue 15 targets): page ready and redraw times.

Run:  python benchmarks/bench_explore.py [--moves 8] [--starts 3] [--port 5199] [--against OTHER/src]

Starts ``ringtire explore --no-browser`` and drives Debian's Chromium (``/usr/bin/chromium``) with Playwright,
as the browser tests do (``pip install -e ".[app,test]"``; no browser download). It prints

* the time from the command to the page ready: the whole page, the inputs with their sliders painted (the page
  can be used), timed in the page (the server's start and the browser's, started together, included): target 5 s
  from the command, here < 2.5 s (the figure must hold on a machine up to 2x slower); twice: a cold start (an empty
  cache of first views: they are computed) and a start of the same design again (they are read from the cache the
  first start wrote, see ``ringtire.explore.startup``); with the first page's (the key numbers: the first frame
  painted with the vertical stiffness there as a number), the times Playwright saw them (its look waits for the
  page's scripts) and the figures' (sent once the inputs are painted); and from a new page's request to its numbers;
* the redraw after ``--moves`` releases of the K_r slider, 2.5 s apart (the background views of the last
  change done): timers in the page, from the mouse release to the new vertical stiffness on the page and to
  the redrawn force-deflection line (the last fast view the server sends), each followed by one painted
  frame: target 200 ms, here < 100 ms.

With ``--against`` (another tree's ``src``, e.g. a git worktree of an earlier commit), both trees: their starts
alternated (a pair of this tree's, cold and again, then a pair of the other's, ...), then the redraw of both pages,
their servers side by side and the moves alternated between them in one browser (ports ``--port`` and the next):
the load the same for both. ``--starts 0`` or ``--moves 0`` leaves that part out.

The starts are repeated (``--starts`` pairs, cold and again: the machine is shared, one start says little) and
printed as the median and the range, with the load average before and after. Medians over the moves; the browser
is headless and software-rendered (no GPU), and shares the 2 cores with the server.
"""

from __future__ import annotations

import argparse
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"
SRC = Path(__file__).resolve().parents[1] / "src"
#: The issue's targets halved: they must hold on a machine up to 2x slower.
READY_TARGET_S = 2.5
REDRAW_TARGET_MS = 100.0
WAIT_MS = 20_000

#: The page's redraw timer (the browser tests' own): from the next mouse release, [ms to the new number, ms to
#: the redrawn force-deflection line], each after one painted frame.
TIMER = (Path(__file__).resolve().parents[1] / "tests" / "explore" / "redraw_timer.js").read_text(encoding="utf-8")


#: In the page, from its first script on: the time (ms since the epoch) of the first frame painted with the vertical
#: stiffness as a number (``window.__rtShown.number``), of the first with a slider (``.whole``: the inputs are there,
#: the page can be used) and of the first with the figures (``.figures``: the four plots' canvases, two each), the elements found
#: through Bokeh's shadow roots. requestAnimationFrame runs just before a frame is
#: painted; Playwright's own look for the number waits for the page's scripts, which build the rest of the page
#: once the first version is drawn (0.5-1 s of the browser's on a loaded machine).
SHOWN = """() => {
  const shown = (window.__rtShown = {});
  const deep = (root, test) => {
    for (const el of root.querySelectorAll('*')) {
      if (test(el) || (el.shadowRoot && deep(el.shadowRoot, test))) return true;
    }
    return false;
  };
  const number = (el) => el.id === 'rt-num-vertical_stiffness' && el.textContent.trim() !== '' && !isNaN(Number(el.textContent));
  const slider = (el) => el.classList.contains('noUi-handle');
  const plots = (root) => {
    let n = 0;
    for (const el of root.querySelectorAll('*')) {
      if (el.tagName === 'CANVAS' && el.classList.contains('bk-layer') && !el.classList.contains('bk-glyph')) n += 1;
      if (el.shadowRoot) n += plots(el.shadowRoot);
    }
    return n;
  };
  const tick = () => {
    const now = Date.now();  // the system's clock, as Python's time.time()
    if (shown.number === undefined && deep(document, number)) shown.number = now;
    if (shown.whole === undefined && deep(document, slider)) shown.whole = now;
    // (the figures looked for once the sliders are there: each look costs the page a few ms a frame)
    if (shown.whole !== undefined && shown.figures === undefined && plots(document) >= 8) shown.figures = now;
    if (shown.whole === undefined || shown.figures === undefined) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}"""


#: In the page: [s to the HTML's last byte, s to the end of the load event (every script evaluated)].
NAVIGATION = "() => { const n = performance.getEntriesByType('navigation')[0]; return [n.responseEnd / 1e3, n.loadEventEnd / 1e3]; }"


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def start_server(port: int, cache_home: str, src: Path = SRC) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(src), XDG_CACHE_HOME=cache_home)
    cmd = [sys.executable, "-m", "ringtire", "explore", "--no-browser", "--port", str(port)]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)


def wait_listening(port: int, server: subprocess.Popen) -> float:
    """Until ``server`` listens on ``port``: the time then (perf_counter). It must still run a moment later (a port in
    use: it exits 2, and the page would be another server's, e.g. one left running by an interrupted run)."""
    for _ in range(1500):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            listening = time.perf_counter()
            break
        except OSError:
            time.sleep(0.02)
    else:
        raise RuntimeError(f"the server did not listen on port {port}")
    time.sleep(0.1)
    if server.poll() is not None:
        raise RuntimeError(f"port {port} is another server's (this one exited with {server.returncode})")
    return listening


def open_page(browser, url: str):
    """A new page, once it shows its first number (the element there and holding a number, not a placeholder)."""
    ctx = browser.new_context(viewport={"width": 1500, "height": 1150})
    page = ctx.new_page()
    page.add_init_script(f"({SHOWN})()")
    page.goto(url)
    number = page.locator("#rt-num-vertical_stiffness")
    number.wait_for(timeout=WAIT_MS)
    deadline = time.perf_counter() + WAIT_MS / 1e3
    while not _is_number(number.inner_text()):
        if time.perf_counter() > deadline:
            raise RuntimeError("the page shows no vertical stiffness")
        page.wait_for_timeout(5)
    return ctx, page


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def slider_move(page, step_px: int) -> tuple[float, float]:
    handle = page.locator(".rt-foundation-k-r-slider .noUi-handle").first
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + step_px, y, steps=3)
    page.evaluate(TIMER, "rt-num-vertical_stiffness")
    page.mouse.up()
    number, every = page.evaluate("() => window.__redraw")
    return number, every


def first_page(p, port: int, cache_home: str, src: Path = SRC) -> tuple[dict[str, float], Any, Any]:
    """Start the server and the browser together: the seconds from the command to the server listening, to the first
    page's numbers, to the whole page (the inputs with their sliders) and to the figures, painted (:data:`SHOWN`), and
    as Playwright saw the first two; the server and the browser."""
    t_cmd, t_epoch = time.perf_counter(), time.time()
    server = start_server(port, cache_home, src)
    browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
    t_listen = wait_listening(port, server)
    ctx, page = open_page(browser, f"http://127.0.0.1:{port}/")
    seen = time.perf_counter() - t_cmd
    page.wait_for_selector(".rt-foundation-k-r-slider .noUi-handle", timeout=WAIT_MS)
    seen_whole = time.perf_counter() - t_cmd
    page.wait_for_function("() => window.__rtShown.whole !== undefined && window.__rtShown.figures !== undefined",
                           timeout=WAIT_MS)  # fmt: skip
    shown = page.evaluate("() => window.__rtShown")
    ctx.close()
    found = {"listen": t_listen - t_cmd, "first": shown["number"] / 1e3 - t_epoch, "whole": shown["whole"] / 1e3 - t_epoch,
             "figures": shown["figures"] / 1e3 - t_epoch, "seen": seen, "seen_whole": seen_whole}  # fmt: skip
    return found, server, browser


def stop(server: subprocess.Popen) -> None:
    server.terminate()
    server.wait(10)


def spread(values: list[float], unit: str = "s", digits: int = 2) -> str:
    """``median (range low-high, n runs)``."""
    if len(values) == 1:
        return f"{values[0]:.{digits}f} {unit}"
    return (f"{statistics.median(values):.{digits}f} {unit} (range {min(values):.{digits}f}-{max(values):.{digits}f}, "
            f"{len(values)} starts)")  # fmt: skip


#: The figures of a start (:func:`first_page`'s), cold and again.
FIGURES = ("listen", "first", "whole", "figures", "seen", "seen_whole")


def start_pair(p, port: int, found: dict[str, list[float]], src: Path = SRC) -> tuple[Any, Any, str]:
    """A cold start (a fresh cache of first views) and one again (the views it kept) of ``src``'s server, their
    figures appended to ``found`` (``cold_<figure>`` and ``again_<figure>``, :data:`FIGURES`); the second server and
    browser left running, with the cache's folder (removed by the caller)."""
    cache_home = tempfile.mkdtemp(prefix="rt-bench-")
    cold, server, browser = first_page(p, port, cache_home, src)
    browser.close()
    stop(server)
    again, server, browser = first_page(p, port, cache_home, src)
    for kind, figures in (("cold", cold), ("again", again)):
        for key, value in figures.items():
            found.setdefault(f"{kind}_{key}", []).append(value)
    return server, browser, cache_home


def starts(
    p, port: int, count: int, trees: tuple[Path, ...] = (SRC,)
) -> tuple[list[dict[str, list[float]]], Any, Any, str]:
    """``count`` pairs of starts of each of ``trees`` (alternated: a pair of each in turn), each a cold one and one
    again (:func:`start_pair`): the figures per tree; the last server and browser left running (the first tree's),
    with the cache's folder (removed by the caller)."""
    found: list[dict[str, list[float]]] = [{} for _ in trees]
    kept: tuple[Any, Any, str] | None = None
    for k in range(count):
        # Each tree first in turn (a load that rises or falls over the run is shared), the first tree's last in the
        # last round: its server stays for the new page.
        order = list(range(len(trees)))
        if (count - 1 - k) % 2 == 0:
            order.reverse()
        for i in order:
            server, browser, cache_home = start_pair(p, port, found[i], trees[i])
            if k == count - 1 and i == 0:
                kept = (server, browser, cache_home)
                continue
            browser.close()
            stop(server)
            shutil.rmtree(cache_home, ignore_errors=True)
    assert kept is not None
    return found, *kept


def print_load(before: float) -> None:
    print(f"load average (1 min) {before:.2f} before, {os.getloadavg()[0]:.2f} after, on {os.cpu_count()} cores")


def print_starts(found: dict[str, list[float]], label: str = "") -> None:
    """The figures of :func:`starts`: the page ready (the whole page: the inputs with their sliders painted, the page
    can be used) against the target; the first page (the key numbers), as Playwright saw them (after the page's
    scripts), and the figures too."""
    for kind, what in (("cold", "cold start (first views computed)"), ("again", "start again (first views cached)")):
        whole = found[f"{kind}_whole"]
        print(f"{label}{what}: server listening {spread(found[f'{kind}_listen'])} after the command, the page ready "
              f"(inputs, sliders) painted {spread(whole)} after it   (target {READY_TARGET_S:g} s here) "
              f"{verdict(statistics.median(whole) < READY_TARGET_S)}")  # fmt: skip
        print(f"{label}  first page (key numbers) painted {spread(found[f'{kind}_first'])}, seen by Playwright "
              f"{spread(found[f'{kind}_seen'])}; the whole page seen {spread(found[f'{kind}_seen_whole'])}; the "
              f"figures painted {spread(found[f'{kind}_figures'])}")  # fmt: skip
    worst = max(found["cold_whole"] + found["again_whole"])
    print(f"{label}the slowest start's page ready: painted {worst:.2f} s {verdict(worst < READY_TARGET_S)}")


def paired(p, port: int, moves: int, against: Path) -> None:
    """The redraw of this tree's page and of ``against``'s (another tree's ``src``), their servers running side by
    side and their moves alternated in one browser (the machine's load the same for both): medians of ``moves``."""
    load_before = os.getloadavg()[0]
    caches = [tempfile.mkdtemp(prefix="rt-bench-") for _ in range(2)]
    servers = [
        start_server(port + i, cache, src) for i, (cache, src) in enumerate(zip(caches, (SRC, against), strict=True))
    ]
    browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
    try:
        pages = []
        for i in range(2):
            wait_listening(port + i, servers[i])
            _, page = open_page(browser, f"http://127.0.0.1:{port + i}/")
            page.wait_for_selector(".rt-foundation-k-r-slider .noUi-handle", timeout=WAIT_MS)
            pages.append(page)
        pages[0].wait_for_timeout(3000)  # the pages' background views done
        times: list[list[tuple[float, float]]] = [[], []]
        for k in range(moves):
            for page, found in zip(pages, times, strict=True):
                page.bring_to_front()
                found.append(slider_move(page, 12 if k % 2 == 0 else -12))
                page.wait_for_timeout(1500)  # the other page's move, then this one's next: 3 s apart
        browser.close()
    finally:
        for server in servers:
            stop(server)
        for cache in caches:
            shutil.rmtree(cache, ignore_errors=True)
    print_load(load_before)
    for src, found in zip((SRC, against), times, strict=True):
        numbers, every = [t[0] for t in found], [t[1] for t in found]
        print(f"{src}: redraw after a K_r slider move, median of {moves}: new number {statistics.median(numbers):.0f} ms, "
              f"every fast view {statistics.median(every):.0f} ms (range {min(every):.0f}-{max(every):.0f})")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=8)
    ap.add_argument("--starts", type=int, default=3, help="pairs of starts, cold and again (default 3)")
    ap.add_argument("--port", type=int, default=5199)
    ap.add_argument("--against", type=Path, help="another tree's src: both trees, starts and moves alternated")
    args = ap.parse_args()
    if args.against is not None:
        trees = (SRC, args.against.resolve())
        with sync_playwright() as p:
            if args.starts > 0:
                load_before = os.getloadavg()[0]
                found, server, browser, cache_home = starts(p, args.port, args.starts, trees)
                browser.close()
                stop(server)
                shutil.rmtree(cache_home, ignore_errors=True)
                print_load(load_before)
                for src, figures in zip(trees, found, strict=True):
                    print_starts(figures, f"{src}: ")
            if args.moves > 0:
                paired(p, args.port, args.moves, args.against.resolve())
        return
    url = f"http://127.0.0.1:{args.port}/"
    load_before = os.getloadavg()[0]
    with sync_playwright() as p:
        [found], server, browser, cache_home = starts(p, args.port, max(1, args.starts))
        try:
            t = time.perf_counter()
            ctx, page = open_page(browser, url)
            again = time.perf_counter() - t
            html_s, scripts_s = page.evaluate(NAVIGATION)
            page.wait_for_selector(".rt-foundation-k-r-slider .noUi-handle", timeout=WAIT_MS)
            page.wait_for_timeout(3000)  # the page's background views done
            times = []
            for k in range(args.moves):
                times.append(slider_move(page, 12 if k % 2 == 0 else -12))
                page.wait_for_timeout(2500)
            ctx.close()
            browser.close()
        finally:
            stop(server)
            shutil.rmtree(cache_home, ignore_errors=True)
    print_load(load_before)
    print_starts(found)
    print(f"a new page ready {again:.2f} s after its request (its HTML after {html_s:.2f} s, its scripts loaded "
          f"and evaluated after {scripts_s:.2f} s; the rest: the document pulled, built and drawn)")  # fmt: skip
    if times:
        numbers, every = [t[0] for t in times], [t[1] for t in times]
        print(f"redraw after a K_r slider move, median of {args.moves}: new number {statistics.median(numbers):.0f} ms "
              f"(range {min(numbers):.0f}-{max(numbers):.0f})")  # fmt: skip
        med = statistics.median(every)
        print(f"  every fast view {med:.0f} ms (range {min(every):.0f}-{max(every):.0f})   "
              f"(target {REDRAW_TARGET_MS:g} ms here) {verdict(med < REDRAW_TARGET_MS)}")  # fmt: skip


if __name__ == "__main__":
    main()
