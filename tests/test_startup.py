"""antpath._startup (collector held off while a command starts, exit without teardown) and
antpath._numba_import's deferral of numba's scipy imports."""

from __future__ import annotations

import gc
import json
import subprocess
import sys
from types import SimpleNamespace

import pytest

from antpath import _numba, _numba_import, _startup


@pytest.fixture
def collector_on(monkeypatch: pytest.MonkeyPatch):
    """The collector on, as in the console script's process; nothing frozen or paused after."""
    monkeypatch.setitem(_startup.state, "console", True)
    frozen: list[bool] = []  # gc.freeze calls (the test process's own objects stay young)
    monkeypatch.setattr(gc, "freeze", lambda: frozen.append(gc.isenabled()))
    was = gc.isenabled()
    gc.enable()
    yield frozen
    _startup.state["paused"] = False
    gc.enable() if was else gc.disable()


def test_gc_paused_changes_nothing_outside_the_console_script(collector_on, monkeypatch) -> None:
    monkeypatch.setitem(_startup.state, "console", False)
    with _startup.gc_paused():
        assert gc.isenabled()
    assert collector_on == []  # nothing frozen


def test_gc_paused_holds_the_collector_off_for_the_block(collector_on) -> None:
    with _startup.gc_paused():
        assert not gc.isenabled()
    assert gc.isenabled()
    assert collector_on == [False]  # what start-up made is frozen before collecting again


def test_resume_gc_switches_it_back_on_early(collector_on) -> None:
    with _startup.gc_paused():
        _startup.resume_gc()
        assert gc.isenabled()
    assert gc.isenabled()


def test_gc_paused_leaves_a_collector_switched_off_by_someone_else_off(collector_on) -> None:
    gc.disable()
    with _startup.gc_paused():
        _startup.resume_gc()  # not ours to switch on
        assert not gc.isenabled()
    assert not gc.isenabled()


def test_a_kernel_compile_switches_the_collector_back_on(collector_on, monkeypatch) -> None:
    monkeypatch.setattr(_numba, "_notice", lambda: None)
    monkeypatch.setattr(_numba, "_COMPILES", 0)
    py_func = SimpleNamespace(__module__="antpath.planner.exact.dijkstra")
    event = SimpleNamespace(data={"dispatcher": SimpleNamespace(py_func=py_func)})
    with _startup.gc_paused():
        _numba._CompileListener().on_start(event)
        assert gc.isenabled() and _numba.compiles() == 1


def test_exit_now_runs_the_exit_hooks_flushes_and_keeps_the_code() -> None:
    code = (
        "import atexit, sys\nfrom antpath import _startup\n"
        "atexit.register(lambda: print('hook ran'))\n"
        "print('buffered', end='')\n_startup.exit_now(7)\n"
        "print('never')"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 7
    assert proc.stdout == "bufferedhook ran\n"


_DEFERRED = """
import json, sys
import numpy as np
from antpath import _numba
import numba
from numba.np import arraymath
before = "scipy" in sys.modules
a, b = np.arange(5.0), np.array([0.5, -1.0, 2.0])
dot = numba.njit(lambda x, y: np.dot(x, y))(a, a)
corr = numba.njit(lambda x, y: np.correlate(x, y))(a, b)
print(json.dumps({
    "scipy_before": before, "blas": arraymath._HAVE_BLAS,
    "linalg_after": "scipy.linalg" in sys.modules,
    "dot": bool(dot == np.dot(a, a)),
    "corr": bool(np.array_equal(corr, np.correlate(a, b))),
}))
"""


@pytest.mark.slow
def test_numbas_scipy_imports_are_deferred_not_disabled() -> None:
    # numba's BLAS probe answers as with scipy imported; np.dot and np.correlate compiled
    # afterwards import scipy.linalg themselves and give numpy's results
    out = subprocess.run(
        [sys.executable, "-c", _DEFERRED], capture_output=True, text=True, check=True
    ).stdout
    got = json.loads(out.strip().splitlines()[-1])
    assert got == {
        "scipy_before": False,
        "blas": True,
        "linalg_after": True,
        "dot": True,
        "corr": True,
    }


def test_pyyaml_and_cffi_are_deferred_in_the_console_script_only(monkeypatch, tmp_path) -> None:
    for name in ("cffi", "yaml"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    monkeypatch.chdir(tmp_path)
    assert not {"cffi", "yaml"} & set(_numba_import._deferred())  # a user's process: numba as usual
    monkeypatch.setitem(_startup.state, "console", True)
    assert {"cffi", "yaml"} <= set(_numba_import._deferred())
    (tmp_path / ".numba_config.yaml").write_text("DEBUG_CACHE: 0\n")  # numba reads it with yaml
    assert "yaml" not in _numba_import._deferred() and "cffi" in _numba_import._deferred()


def test_the_hidden_package_is_hidden_from_the_hiding_thread_only() -> None:
    import threading

    hidden = _numba_import._Hidden("colorsys", "wave")
    for name in ("colorsys", "wave.sub"):
        with pytest.raises(ModuleNotFoundError):
            hidden.find_spec(name)
    assert hidden.find_spec("json") is None
    seen: list[object] = []
    other = threading.Thread(target=lambda: seen.append(hidden.find_spec("colorsys")))
    other.start()
    other.join()
    assert seen == [None]
