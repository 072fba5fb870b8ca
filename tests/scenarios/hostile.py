"""Helpers of the hostile-input suites (``test_hostile_inputs``, ``test_hostile_outputs``).

Each CLI case runs ``python -m antpath`` in a child process bounded in time (timeout) and
memory (``RLIMIT_AS``), on files made in ``tmp_path``, and checks the exit code, at most a few
lines on stderr, no traceback, nothing replaced that was not named as an output and no
temporary file left behind.
"""

from __future__ import annotations

import os
import resource
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from test_bad_input import BASE

MEMORY_LIMIT = 3 * 1024**3  # bytes of address space per child (numba maps a lot)
TIMEOUT = 120  # s per child; a refusal takes a few seconds even on a loaded machine


def _limits(fsize: int | None = None):
    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))

    return apply


def _env() -> dict[str, str]:
    return {**os.environ, "ANTPATH_QUIET_COMPILE": "1", "PYTHONWARNINGS": "ignore"}


def antpath(cwd: Path, *args: str, fsize: int | None = None) -> subprocess.CompletedProcess:
    """Run the command in a bounded child; returns the completed process."""
    return subprocess.run(
        [sys.executable, "-m", "antpath", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        preexec_fn=_limits(fsize),
        env=_env(),
        check=False,
    )


def child(
    cwd: Path, source: str, *args: str, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess:
    """Run Python ``source`` (it calls antpath's entry point) in a bounded child process;
    ``env`` adds to (or replaces) variables of the environment."""
    return subprocess.run(
        [sys.executable, "-c", source, *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        preexec_fn=_limits(),
        env=_env() | (env or {}),
        check=False,
    )


#: A tiny kernel of a module named ``antpath.*`` (so cached as antpath's own), and the child
#: source that imports it from a file and prints ``twice(21.0)``.
PROBE_SOURCE = (
    "from antpath._numba import njit\n\n\n@njit(cache=True)\ndef twice(x):\n    return 2 * x\n"
)
_PROBE_KERNEL = """
import importlib.util, sys
spec = importlib.util.spec_from_file_location("antpath._probe_kernel", sys.argv[1])
module = sys.modules[spec.name] = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
print(module.twice(21.0))
"""


def probe_kernel(tmp: Path, cache: Path) -> subprocess.CompletedProcess:
    """Run :data:`PROBE_SOURCE`'s kernel (written to ``tmp/probe.py``) in a bounded child whose
    kernel cache is ``cache`` (``NUMBA_CACHE_DIR``); it prints ``42.0``."""
    (tmp / "probe.py").write_text(PROBE_SOURCE)
    return child(tmp, _PROBE_KERNEL, str(tmp / "probe.py"), env={"NUMBA_CACHE_DIR": str(cache)})


def assert_clean(proc: subprocess.CompletedProcess, code: int, *needles: str) -> None:
    err = proc.stderr.strip().splitlines()
    assert proc.returncode == code, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    assert len(err) <= 3, proc.stderr
    for needle in needles:
        assert needle in proc.stderr, proc.stderr


def no_temp_files(folder: Path) -> bool:
    return not [p for p in folder.rglob("*") if p.name.startswith(".") and p.suffix == ".tmp"]


def scenario_file(tmp: Path, text: str = BASE, name: str = "s.toml") -> Path:
    (tmp / name).write_text(text)
    return tmp / name


def map_scenario(tmp: Path, occupancy: str) -> Path:
    text = BASE.replace("bounds = [0, 0, 20, 20]\n", f'occupancy = "{occupancy}"\n')
    text = text.replace("threats = [[9, 9], [15, 5]]", "threats = []").replace(
        "goal = [20, 20]", "goal = [8, 6]"
    )
    return scenario_file(tmp, text)


def char_device(path: Path) -> Path:
    if os.geteuid() != 0:
        pytest.skip("making a device node needs root")
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # a null device of our own
    return path
