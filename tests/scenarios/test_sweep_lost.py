"""A Dask cluster lost mid-sweep: exit 1, one line, the journal kept so that a re-run resumes.

The cluster is a stand-in (no Dask process): its futures finish, one by one, until it is
"lost" (a cancelled future, as when the last worker or the scheduler goes away).
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace

import pytest

from antpath.scenarios.cli.main import main
from antpath.scenarios.sweep import execute as sweep_exec
from antpath.scenarios.sweep.study import JOURNAL, RESULTS, SUMMARY_MD

ARGS = ["sweep", "paper_table1", "--seeds", "4", "--scheduler", "local", "--no-figures"]
ARGS += ["--set", "planner.iterations=2", "--set", "planner.ants=2"]


class _Future:
    def __init__(self, fn, args, lost: bool) -> None:
        self.status = "cancelled" if lost else "finished"
        self._result = None if lost else fn(*args)

    def result(self):
        return self._result

    def exception(self) -> None:
        return None


class _Client:
    """Finishes ``finish`` batches, then loses every later one."""

    def __init__(self, finish: float) -> None:
        self.finish, self.submitted = finish, 0

    def scheduler_info(self, n_workers: int = -1) -> dict:
        return {"workers": {"tcp://127.0.0.1:1": {}}}

    def scatter(self, source, broadcast: bool = False):
        return source

    def submit(self, fn, *args, key: str, pure: bool) -> _Future:
        self.submitted += 1
        return _Future(fn, args, lost=self.submitted > self.finish)

    def cancel(self, futures) -> None:
        raise OSError("the scheduler is gone")  # as a lost scheduler does


def _cluster(monkeypatch: pytest.MonkeyPatch, finish: float) -> None:
    @contextmanager
    def client(scheduler: str, workers: int | None = None, *, simulate: bool = True):
        yield _Client(finish)

    monkeypatch.setattr(sweep_exec, "dask_client", client)
    monkeypatch.setattr(
        sweep_exec, "_dask", lambda: SimpleNamespace(as_completed=lambda f: iter(list(f)))
    )


def test_a_lost_cluster_exits_1_and_the_same_command_resumes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    _cluster(monkeypatch, finish=2)
    assert main([*ARGS, "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "the Dask cluster was lost mid-sweep (cancelled); 2 of 4 tasks finished" in err[0]
    assert "run the same command again to resume" in err[0]
    assert len((out / JOURNAL).read_text().splitlines()) == 2  # the finished ones, kept
    assert not (out / RESULTS).exists() and not (out / SUMMARY_MD).exists()  # no partial ranking

    _cluster(monkeypatch, finish=float("inf"))
    assert main([*ARGS, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "2 run now" in text and "2 from the journal" in text, text
    assert (out / RESULTS).is_file()
    assert len((out / JOURNAL).read_text().splitlines()) == 4
