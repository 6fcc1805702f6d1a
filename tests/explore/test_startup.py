"""The explorer's start without a browser: the first views computed ahead, kept on disk and read back."""

from __future__ import annotations

import gc

import pytest

from ringtire.explore import session, startup
from ringtire.explore.design import Design


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(session, "_FIRST_VIEWS", {})
    monkeypatch.setattr(session, "_DEMO_DESIGN", [])
    return tmp_path / "ringtire" / "explore"


def _kept() -> tuple:
    return session.first_views(Design())


def test_first_views_are_computed_then_read_back_from_the_cache(cache):
    startup.views_ahead(None)()  # computed in a forked process, kept for the sessions and on disk
    computed = _kept()
    assert len(list(cache.glob("first-views-*.pickle"))) == 1
    session._FIRST_VIEWS.clear()
    collect = startup.views_ahead(None)  # no process this time: read back at once
    collect()
    read = _kept()
    assert read[0].numbers == computed[0].numbers and read[1] == computed[1]
    assert "curve" in vars(read[0])  # the force-deflection curve too (part of the first page)


def test_a_page_is_built_while_the_second_process_computes_its_first_views_and_takes_them_from_it(cache):
    pytest.importorskip("bokeh")
    from ringtire.explore.documents import Spares

    forked = startup.views_ahead(None)  # a cold start: forked
    assert forked.computing
    built: list[bool] = []

    def wait() -> None:  # the page is built (its inputs too) before the views are waited for
        built.append(bool(session._FIRST_VIEWS))
        forked()

    spares = Spares(None, first=startup.FirstViews(wait, computing=True))
    page = spares.spare.result(timeout=120)
    try:
        assert built == [False]  # nothing kept when the page was built
        kept = session._FIRST_VIEWS[page.session.design.to_toml()]  # the second process's views, not computed again
        assert page.session.contact is kept[0] and page.sliders
        number = kept[0].numbers["vertical_stiffness"]
        assert f"{number:.6g}" in page.numbers.text and "computing" not in page.numbers.text.split("lowest")[0]
        assert startup.views_ahead(None).computing is False  # the next start reads them from the cache
    finally:
        page.session.close()


def test_a_broken_cache_file_is_computed_anew(cache):
    startup.views_ahead(None)()
    [path] = cache.glob("first-views-*.pickle")
    path.write_bytes(b"not a pickle")
    session._FIRST_VIEWS.clear()
    startup.views_ahead(None)()
    assert _kept()[0].numbers["vertical_stiffness"] > 0
    assert path.read_bytes() != b"not a pickle"


def test_the_cache_keeps_the_newest_designs(cache, monkeypatch):
    monkeypatch.setattr(startup, "CACHE_KEPT", 2)
    cache.mkdir(parents=True)
    for k in range(3):
        (cache / f"first-views-old{k}.pickle").write_bytes(b"")
    startup.views_ahead(None)()
    assert len(list(cache.glob("first-views-*.pickle"))) == 2


def test_sessions_take_the_demo_design_from_the_start_each_a_copy_of_their_own(cache):
    assert session.start_design(None)[0] is not None and not session._DEMO_DESIGN  # read from the demo case
    startup.views_ahead(None)()
    assert session._DEMO_DESIGN  # kept by the start
    first, notice = session.start_design(None)
    second, _ = session.start_design(None)
    assert notice is None and first is not second
    assert first.to_toml() == Design().to_toml() and first.inputs == Design().inputs
    first.accept("foundation.k_r", first.candidate("foundation.k_r", 2.5e5))
    assert second.to_toml() == Design().to_toml() != first.to_toml()


def test_the_start_pauses_the_garbage_collector_and_resumes_it_with_the_start_frozen():
    assert gc.isenabled()
    frozen = gc.get_freeze_count()
    try:
        startup.pause_gc()
        assert not gc.isenabled()
        startup.resume_gc()
        assert gc.isenabled() and gc.get_freeze_count() > frozen
        startup.resume_gc()  # once only: a second call (the fallback timer) changes nothing
        assert gc.isenabled()
    finally:
        gc.enable()
        gc.unfreeze()


def test_resuming_a_collector_the_start_did_not_pause_leaves_it_alone():
    gc.disable()
    try:
        startup.resume_gc()
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_the_install_keeps_the_demo_tires_first_views_for_the_first_start(cache, monkeypatch):
    assert startup.keep_demo_views()  # computed and kept (as the install's warm-up does)
    [path] = cache.glob("first-views-*.pickle")
    kept = path.read_bytes()
    monkeypatch.setattr(startup, "_first_payload", lambda _case: pytest.fail("computed again"))
    assert startup.keep_demo_views() and path.read_bytes() == kept  # held already
    monkeypatch.setattr(startup.os, "fork", lambda: pytest.fail("a second process"))
    session._FIRST_VIEWS.clear()
    startup.views_ahead(None)()  # the start reads them
    assert _kept()[0].numbers["vertical_stiffness"] > 0 and session._DEMO_DESIGN


LEAN_CHILD = """
import pickle, sys
import numpy
listed, shown = list(numpy.__all__), sorted(dir(numpy))
from ringtire.explore import startup
startup.lean_imports()
left_out = [name for name in ("numpy.f2py", "numpy.testing", "scipy.fft", "scipy.special") if name in sys.modules]
assert not left_out, left_out
assert "scipy.linalg" in sys.modules and "rocket_fft" in sys.modules
assert numpy.__all__ == listed and sorted(dir(numpy)) == shown, "NumPy's own list again after the import"
payload = startup._first_payload(None)
assert "numpy.f2py" not in sys.modules and "scipy.fft" not in sys.modules, "the views do not need them"
import scipy.fft  # still importable afterwards
assert scipy.fft.next_fast_len(7, real=True) == 8
open(sys.argv[1], "wb").write(payload)
"""


def test_the_second_process_solves_without_numpys_f2py_and_testing_or_scipy_fft(cache, tmp_path):
    """Its lean imports (a fresh interpreter: here scipy is imported already) leave those out, and its views are the
    ones this process computes with everything imported."""
    import pickle
    import subprocess
    import sys

    from ringtire.explore.views import contact_view

    out = tmp_path / "payload.pickle"
    subprocess.run([sys.executable, "-c", LEAN_CHILD, str(out)], check=True, cwd=tmp_path)
    _, (view, warned), _ = pickle.loads(out.read_bytes())
    here = contact_view(Design().case)
    assert view.numbers == here.numbers
    assert all(a.tobytes() == b.tobytes() for a, b in zip(view.curve, here.curve, strict=True))
    assert warned == session.first_views(Design())[1]


LAZY_IO = """
import sys
import ringtire.io.case
assert "ringtire.io.results" not in sys.modules, "a submodule without the results' modules"
import ringtire.io
from ringtire.io import config, results
for name in ringtire.io.__all__:
    home = config if name in config.__all__ else results
    assert getattr(ringtire.io, name) is getattr(home, name), name
    assert name in dir(ringtire.io), name
namespace = {}
exec("from ringtire.io import *", namespace)
assert set(ringtire.io.__all__) <= set(namespace)
try:
    ringtire.io.no_such_name
except AttributeError:
    pass
else:
    raise AssertionError("an unknown name")
"""


def test_ringtire_io_imports_its_names_at_their_first_use():
    """The start reads its case through ``ringtire.io``'s submodules: the package does not import the results' modules
    for them; its names are those of their modules, as when it imported them all (a fresh interpreter: this one has)."""
    import subprocess
    import sys

    subprocess.run([sys.executable, "-c", LAZY_IO], check=True)
