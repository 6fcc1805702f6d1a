"""The compiled modules' caches follow every source their compiled functions use (ringtire.jit)."""

from __future__ import annotations

import ast
import importlib
import types
from pathlib import Path

from numba.core.registry import CPUDispatcher

import ringtire
from ringtire import jit

PACKAGE = Path(ringtire.__file__).resolve().parent


def _tree(root: Path) -> None:
    (root / "sub" / "__pycache__").mkdir(parents=True)
    (root / "__pycache__").mkdir()
    (root / "a.py").write_text("x = 1\n")
    (root / "sub" / "b.py").write_text("y = 2\n")
    for name in ("a.f-10.py311.nbi", "a.f-10.py311.1.nbc", "c.h-4.py311.nbi"):
        (root / "__pycache__" / name).write_bytes(b"")
    (root / "sub" / "__pycache__" / "b.g-3.py311.nbi").write_bytes(b"")


def _indexes(root: Path) -> set[str]:
    return {p.name for p in root.rglob("*.nbi")}


def test_a_changed_source_removes_the_cache_indexes_of_every_listed_module(tmp_path):
    _tree(tmp_path)
    sources = ("a.py", "sub/b.py")
    assert jit.refresh_caches(tmp_path, sources)  # no hash kept yet: the caches' sources are unknown
    assert _indexes(tmp_path) == {"c.h-4.py311.nbi"}  # another module's index and the data files stay
    assert (tmp_path / "__pycache__" / "a.f-10.py311.1.nbc").exists()
    (tmp_path / "__pycache__" / "a.f-10.py311.nbi").write_bytes(b"")  # compiled again from these sources
    assert not jit.refresh_caches(tmp_path, sources)
    assert "a.f-10.py311.nbi" in _indexes(tmp_path)
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")  # an edit of the module a's kernels call
    assert jit.refresh_caches(tmp_path, sources)
    assert _indexes(tmp_path) == {"c.h-4.py311.nbi"}


def test_an_unreadable_source_leaves_the_caches_to_numba(tmp_path):
    _tree(tmp_path)
    assert not jit.refresh_caches(tmp_path, ("a.py", "missing.py"))
    assert "a.f-10.py311.nbi" in _indexes(tmp_path)


def _compiled_modules() -> list[str]:
    """The package's modules that compile functions: they import njit from ringtire.jit (none from numba itself)."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and any(a.name == "njit" for a in node.names):
                rel = path.relative_to(PACKAGE).as_posix()
                assert node.module == "jit" or rel == "jit.py", f"{rel} imports njit from {node.module}"
                if rel != "jit.py":
                    found.append(rel)
    return found


def _names_read(code: types.CodeType) -> set[str]:
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            names |= _names_read(const)
    return names


def test_the_hashed_sources_are_the_compiled_modules_and_the_modules_their_kernels_read_names_from():
    compiled = _compiled_modules()
    assert compiled and set(compiled) <= set(jit.SOURCES)
    for rel in compiled:
        path = PACKAGE / rel
        tree = ast.parse(path.read_text(encoding="utf-8"))
        module = importlib.import_module("ringtire." + rel[:-3].replace("/", "."))
        origin = {}  # a name imported from another module of the package -> that module's path
        for node in tree.body:
            if isinstance(node, ast.ImportFrom) and node.level > 0:
                base = path.parent
                for _ in range(node.level - 1):
                    base = base.parent
                target = base.joinpath(*(node.module or "").split("."))
                for alias in node.names:
                    where = (
                        target / f"{alias.name}.py"
                        if (target / f"{alias.name}.py").exists()
                        else target.with_suffix(".py")
                    )
                    origin[alias.asname or alias.name] = where.relative_to(PACKAGE).as_posix()
        kernels = [
            v for v in vars(module).values() if isinstance(v, CPUDispatcher) and v.py_func.__module__ == module.__name__
        ]
        assert kernels, rel
        for kernel in kernels:
            for name in _names_read(kernel.py_func.__code__) & set(origin):
                assert origin[name] in jit.SOURCES, (rel, kernel.__name__, name, origin[name])


def test_the_package_keeps_the_hash_of_the_sources_its_caches_come_from():
    assert not jit.refresh_caches(PACKAGE)  # done at the first import: the hash kept is the present one
    assert (PACKAGE / jit.DIGEST_FILE).read_text(encoding="ascii").strip()
