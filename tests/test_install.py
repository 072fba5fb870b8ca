"""The installed package: a wheel holds only ``antpath``; a read-only install runs for a user
without a writable home (kernels cached per user, or compiled in memory); uninstall is clean.

The install test installs the wheel into a fresh venv with ``--no-deps``; the dependencies
come from the test's own environment through a ``.pth`` line (no download). Run as root, it
drops to an unprivileged user in a user namespace (``unshare --user``): root ignores mode
bits, so a read-only test run as root would prove nothing.
"""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

import antpath

ROOT = Path(__file__).resolve().parents[1]
_SKIP = (".venv", ".git", "build", "dist", "*.egg-info", "recordings", "figures", "__pycache__",
         ".pytest_cache", ".ruff_cache", ".hypothesis")  # fmt: skip


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A wheel built from a copy of the working tree (so the tree gains no build folders)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(*_SKIP))
    build = [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(tmp / "dist")]
    out = subprocess.run([*build, str(src)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    (whl,) = (tmp / "dist").glob("antpath-*.whl")
    return whl


def test_the_wheel_holds_only_the_antpath_package(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    assert {n.split("/")[0] for n in names} == {
        "antpath",
        f"antpath-{antpath.__version__}.dist-info",
    }
    for part in ("planner", "sim", "controller", "scenarios"):
        assert f"antpath/{part}/__init__.py" in names
    assert "antpath/scenarios/data/paper_table1.toml" in names
    assert any(n.startswith("antpath/scenarios/data/maps/") for n in names)
    assert not any("__pycache__" in n or n.endswith((".nbi", ".nbc")) for n in names)


def _as_user(cmd: list[str]) -> list[str]:
    """``cmd`` run by an unprivileged user (mode bits apply)."""
    if os.geteuid() != 0:
        return cmd
    ns = ["unshare", "--user", "--map-user=1000", "--map-group=1000"]
    if shutil.which("unshare") is None or subprocess.run([*ns, "true"]).returncode != 0:
        pytest.skip("running as root without user namespaces: mode bits cannot be tested")
    return [*ns, *cmd]


def _tree(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def _chmod_tree(folder: Path, writable: bool) -> None:
    for p in [folder, *folder.rglob("*")]:
        mode = p.lstat().st_mode
        if stat.S_ISLNK(mode):
            continue
        w = stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH
        p.chmod((mode | stat.S_IWUSR) if writable else (mode & ~w))


@pytest.mark.slow
def test_read_only_install_runs_without_a_writable_home(wheel: Path, tmp_path: Path) -> None:
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    py = venv / "bin" / "python"
    site = Path(
        subprocess.run(
            [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            capture_output=True, text=True, check=True,
        ).stdout.strip()
    )  # fmt: skip
    (site / "_antpath_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    before = _tree(site)
    pip = [sys.executable, "-m", "pip", "--python", str(py)]
    subprocess.run([*pip, "install", "-q", "--no-deps", "--no-index", str(wheel)], check=True)
    installed = _tree(site)
    assert {p.split("/")[0] for p in installed - before} == {
        "antpath",
        f"antpath-{antpath.__version__}.dist-info",
    }

    home = tmp_path / "home"  # exists, but nobody may write to it
    home.mkdir()
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    env.update(HOME=str(home), TMPDIR=str(tmp), PYTHONDONTWRITEBYTECODE="1")
    exe = str(venv / "bin" / "antpath")
    _chmod_tree(site, writable=False)
    home.chmod(0o555)
    try:
        # no writable home: the kernels go to the user's folder in the temporary directory
        run = subprocess.run(
            _as_user([exe, "run", "paper_table1", "--out", str(out)]),
            env=env, capture_output=True, text=True, cwd=tmp_path, timeout=900,
        )  # fmt: skip
        assert run.returncode == 0, run.stderr
        assert "cross-track RMS" in run.stdout
        assert (out / "paper_table1.rrd").stat().st_size > 0
        assert run.stderr.count("compiling kernels into") == 1  # the one-line notice
        (cache,) = tmp.glob("antpath-cache-*")
        assert any(cache.rglob("*.nbi")), "no kernel cached in the temporary-folder fallback"
        assert list(home.iterdir()) == []

        # NUMBA_CACHE_DIR wins; a second run in the same place compiles nothing
        numba_dir = tmp_path / "numba"
        numba_dir.mkdir()
        env2 = {**env, "NUMBA_CACHE_DIR": str(numba_dir)}
        plan = [exe, "plan", "paper_table1"]
        first = subprocess.run(_as_user(plan), env=env2, capture_output=True, text=True)
        again = subprocess.run(_as_user(plan), env=env2, capture_output=True, text=True)
        assert first.returncode == again.returncode == 0, first.stderr + again.stderr
        assert "compiling kernels into" in first.stderr and "compiling" not in again.stderr
        assert any((numba_dir / "antpath").rglob("*.nbi"))

        # nothing writable at all: kernels compiled in memory, still working
        tmp.chmod(0o555)
        cli = [exe, "list"]
        listed = subprocess.run(_as_user(cli), env=env, capture_output=True, text=True)
        assert listed.returncode == 0 and "paper_table1" in listed.stdout, listed.stderr
        small = [exe, "plan", "paper_table1", "--set", "planner.iterations=2"]
        planned = subprocess.run(_as_user(small), env=env, capture_output=True, text=True)
        assert planned.returncode == 0, planned.stderr
        assert _tree(site) == installed  # nothing was written beside the installed sources
    finally:
        tmp.chmod(0o755)
        home.chmod(0o755)
        _chmod_tree(site, writable=True)
    subprocess.run([*pip, "uninstall", "-q", "-y", "antpath"], check=True)
    assert _tree(site) == before  # pip uninstall leaves nothing behind
