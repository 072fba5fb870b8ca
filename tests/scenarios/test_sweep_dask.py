"""``antpath sweep`` on Dask: a local cluster and a real scheduler + worker give the same table.

Every Dask process listens on 127.0.0.1 only and is stopped when its test ends.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from subprocess import STDOUT

import pyarrow.parquet as pq
import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.sweep.study import RESULTS, plan_sweep, run_sweep
from antpath.scenarios.sweep.table import comparable

pytest.importorskip("distributed")

TINY = ("planner.iterations=6", "planner.ants=4")
#: Table I; the start [12, 20] is the threat point T3: those tasks raise.
GRID = ["map.start=[0, 0],[12, 20]", "cost.weight=0.5,0.99"]


@pytest.mark.slow
def test_local_cluster_of_two_workers_gives_the_in_process_table(tmp_path: Path) -> None:
    sweep = plan_sweep(["paper_table1"], GRID, 2, fixed=TINY, simulate=True)
    here = run_sweep(sweep, tmp_path / "here", figures=False)
    there = run_sweep(sweep, tmp_path / "there", scheduler="local", workers=2, figures=False)
    assert there.ran == len(sweep.tasks) == 8
    assert here.failed == there.failed == 4
    assert comparable(there.table).equals(comparable(here.table))
    solved = [r for r in there.table.to_pylist() if r["status"] == "solved"]
    assert len(solved) == 4 and all(r["track_reached_goal"] for r in solved)


@pytest.mark.slow
def test_workers_load_the_kernels_in_a_set_up_step_before_any_task() -> None:
    from antpath.scenarios.sweep.execute import LOCAL, dask_client
    from antpath.scenarios.sweep.workers import loaded_seconds

    def _kernels_loaded() -> tuple[bool, bool]:  # in a worker (pickled by value)
        import sys

        from antpath.planner import warmup

        return bool(warmup._LOADED), "antpath.scenarios.loop.closed_loop" in sys.modules

    with dask_client(LOCAL, 2, simulate=True) as client:
        seconds = client.run(loaded_seconds)  # no task submitted yet
        loaded = client.run(_kernels_loaded)
    assert len(seconds) == 2 and all(s is not None and s > 0 for s in seconds.values())
    assert sorted(loaded.values()) == [(True, True), (True, True)]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _wait_for_port(port: int, proc: subprocess.Popen[bytes], timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"dask scheduler exited with {proc.returncode}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1):
                return
        except OSError:
            time.sleep(0.2)
    raise TimeoutError(f"no dask scheduler on 127.0.0.1:{port} after {timeout} s")


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@pytest.fixture
def dask_scheduler(tmp_path: Path) -> Iterator[str]:
    """A real ``dask scheduler`` and one ``dask worker`` on 127.0.0.1; stopped at the end."""
    port = _free_port()
    env = dict(os.environ)
    dask = [sys.executable, "-m", "dask"]
    logs = [(tmp_path / name).open("wb") for name in ("scheduler.log", "worker.log")]
    procs: list[subprocess.Popen[bytes]] = []
    try:
        scheduler = ["scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"]
        procs.append(subprocess.Popen([*dask, *scheduler], stdout=logs[0], stderr=STDOUT, env=env))
        _wait_for_port(port, procs[0], 60)
        address = f"tcp://127.0.0.1:{port}"
        worker = ["worker", address, "--host", "127.0.0.1", "--nworkers", "1", "--nthreads", "1"]
        worker.append("--no-dashboard")
        procs.append(subprocess.Popen([*dask, *worker], stdout=logs[1], stderr=STDOUT, env=env))
        yield address
    finally:
        for proc in reversed(procs):
            _stop(proc)
        for log in logs:
            log.close()


@pytest.mark.slow
def test_sweep_through_a_running_dask_scheduler(
    tmp_path: Path, dask_scheduler: str, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["sweep", "paper_table1", "--seeds", "2", "--algorithms", "aco-gf,paper"]
    for item in [*GRID, *TINY]:
        args += ["--grid" if item in GRID else "--set", item]
    assert main([*args, "--scheduler", "in-process", "--out", str(tmp_path / "here")]) == 0
    assert main([*args, "--scheduler", dask_scheduler, "--out", str(tmp_path / "there")]) == 0
    out = capsys.readouterr().out
    assert f"16 tasks: 8 settings x 2 seeds, on {dask_scheduler}" in out
    here = pq.read_table(tmp_path / "here" / RESULTS)
    there = pq.read_table(tmp_path / "there" / RESULTS)
    assert there.num_rows == 16 and there.column("status").to_pylist().count("error") == 8
    assert comparable(there).equals(comparable(here))


def test_unreachable_scheduler_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    address = f"tcp://127.0.0.1:{_free_port()}"
    args = ["sweep", "paper_table1", "--seeds", "1", "--scheduler", address]
    code = main([*args, "--out", str(tmp_path), "--set", "planner.iterations=2"])
    err = capsys.readouterr().err
    assert code == 2
    assert f"--scheduler: {address}: cannot reach the Dask scheduler" in err
