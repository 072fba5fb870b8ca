"""antpath._numba: where compiled kernels are cached, the fallbacks, the key, the notice."""

from __future__ import annotations

import importlib
import tempfile
from pathlib import Path

import numpy as np
import platformdirs
import pytest

import antpath
from antpath import _numba


@pytest.fixture
def fresh(monkeypatch: pytest.MonkeyPatch, tmp_path: Path):
    """Resolve the cache folder anew (restored afterwards), with every candidate in tmp_path."""
    monkeypatch.setattr(_numba, "_RESOLVED", False)
    monkeypatch.setattr(_numba, "_ROOT", None)
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(
        platformdirs, "user_cache_dir", lambda *a, **k: str(tmp_path / "home" / "cache")
    )
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    return tmp_path


def _block(path: Path) -> None:
    """Make ``path`` impossible to create, even for root: a regular file sits in its place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("not a folder")


def test_numba_cache_dir_wins(fresh: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(fresh / "numba"))
    assert _numba.cache_dir() == fresh / "numba" / "antpath" / _numba.kernel_key()


def test_user_cache_folder_by_default(fresh: Path) -> None:
    assert _numba.cache_dir() == fresh / "home" / "cache" / _numba.kernel_key()


def test_temporary_folder_when_home_is_not_writable(fresh: Path) -> None:
    _block(fresh / "home")
    folder = _numba.cache_dir()
    assert folder is not None and folder.parent.parent == fresh / "tmp"
    assert folder.parent.name.startswith("antpath-cache-") and folder.is_dir()


def test_a_temporary_folder_open_to_others_is_never_used(fresh: Path) -> None:
    import os

    _block(fresh / "home")
    planted = fresh / "tmp" / f"antpath-cache-{os.getuid()}"
    planted.mkdir()
    planted.chmod(0o777)  # anyone could have put kernels in it
    assert _numba.cache_dir() is None
    planted.chmod(0o700)
    _numba._RESOLVED = False  # restored by the fixture's monkeypatch
    assert _numba.cache_dir() is not None and _numba.cache_dir().parent == planted


def test_in_memory_when_nothing_is_writable(fresh: Path) -> None:
    _block(fresh / "home")
    (fresh / "tmp").rmdir()
    _block(fresh / "tmp")
    assert _numba.cache_dir() is None

    def twice(x):
        return 2 * x

    kernel = _numba.njit(cache=True)(twice)
    assert type(kernel._cache).__name__ == "NullCache"  # no locator needed, nothing raised
    assert kernel(3) == 6


def test_key_is_version_and_source_hash(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    src = tmp_path / "planner"
    src.mkdir()
    (src / "k.py").write_text("x = 1\n")
    monkeypatch.setattr(_numba, "_source_dirs", lambda: [src])
    a = _numba.source_key()
    assert a.startswith(f"{antpath.__version__}-") and len(a.split("-")[-1]) == 12
    (src / "k.py").write_text("x = 2\n")
    assert _numba.source_key() != a  # an edited source means a new folder


def test_cache_key_counts_kernel_sources_and_their_constants_only(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    src = tmp_path / "planner"
    src.mkdir()
    (src / "k.py").write_text(
        "from antpath._numba import njit\nfrom antpath.planner.consts import LIMIT\n"
        "from antpath.planner.types import Thing\n"
    )
    (src / "consts.py").write_text("LIMIT = 1\n")
    (src / "types.py").write_text("class Thing: ...\n")
    (src / "app.py").write_text("x = 1\n")
    monkeypatch.setattr(_numba, "_source_dirs", lambda: [src])
    _numba.kernel_sources.cache_clear()
    try:
        assert {p.name for p in _numba.kernel_sources()} == {"k.py", "consts.py"}
        a = _numba.kernel_key()
        (src / "app.py").write_text("x = 2\n")  # no kernel: same folder, nothing recompiles
        (src / "types.py").write_text("class Thing:\n    pass\n")  # a class: same folder
        assert _numba.kernel_key() == a
        (src / "consts.py").write_text("LIMIT = 2\n")  # a constant a kernel freezes
        assert _numba.kernel_key() != a
        b = _numba.kernel_key()
        (src / "k.py").write_text((src / "k.py").read_text() + "# edited\n")
        assert _numba.kernel_key() != b
    finally:
        _numba.kernel_sources.cache_clear()


def test_kernels_are_cached_in_the_cache_folder_never_beside_the_sources() -> None:
    from antpath.planner.graph import kernels as graph_kernels

    folder = _numba.cache_dir()
    if folder is None:
        pytest.skip("no writable cache folder in this environment")
    graph_kernels.edge_geometry  # noqa: B018 - a cached kernel module is imported
    antpath.plan("paper_table1")
    assert any(folder.rglob("*.nbi"))
    for part in ("planner", "sim", "controller", "scenarios"):
        pkg = Path(importlib.import_module(f"antpath.{part}").__file__).parent
        assert not list(pkg.rglob("*.nbi")) and not list(pkg.rglob("*.nbc")), part


def test_a_kernel_imported_under_a_bare_name_still_caches_in_the_cache_folder(
    tmp_path: Path,
) -> None:
    # `from scenarios.loop.closed_loop import ...` from a clone's root (a mistake the namespace test
    # cannot see inside strings) must not make numba write beside the sources
    import subprocess
    import sys

    code = (
        "from scenarios.loop.drive_kernel import pi_drive_step as k\n"
        "print(type(k._cache._impl.locator).__name__)"
    )
    root = Path(antpath.__file__).resolve().parents[1]
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=root, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "AntpathCacheLocator"


def test_one_line_notice_when_an_antpath_kernel_compiles(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(_numba, "_NOTICE_SHOWN", False)
    monkeypatch.delenv("ANTPATH_QUIET_COMPILE", raising=False)

    def other(x):
        return x + 1

    _numba.njit(other)(np.int64(1))  # not an antpath kernel: silent
    assert capsys.readouterr().err == ""

    def ours(x):
        return x + 2

    ours.__module__ = "antpath.test_fake"
    kernel = _numba.njit(ours)
    before = _numba.compiles()
    assert kernel(np.int64(1)) == 3 and kernel(np.float64(1.0)) == 3.0  # two compiles
    assert _numba.compiles() == before + 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("antpath: compiling kernels ")
