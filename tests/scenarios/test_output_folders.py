"""A folder a command created is removed again when the command ends with nothing in it.

A failure, a refusal or a signal leaves no empty output folder behind; a folder that existed
before, or one with anything in it, is never removed (:func:`antpath._cleanup.make_folder`).
"""

from __future__ import annotations

import signal
import socket
from pathlib import Path

import pytest
from hostile import child, scenario_file

from antpath import _cleanup
from antpath.scenarios.cli.main import main

#: The files of one run of hostile.py's scenario
# (:class:`scenarios.outputs.run_outputs.RunOutputs`).
RUN_SET = {"t.rrd", "t.json", "t_waypoints.csv", "t_trajectory.csv", "t_reference.csv"}


def _fail(*args, **kwargs):
    raise OSError(28, "No space left on device")


def test_make_folder_removes_only_the_empty_folders_it_made(tmp_path: Path) -> None:
    (tmp_path / "old").mkdir()
    _cleanup.make_folder(tmp_path / "old" / "a" / "b")
    _cleanup.make_folder(tmp_path / "kept" / "c")
    (tmp_path / "kept" / "c" / "file").write_text("content")
    _cleanup.remove_empty_folders()
    assert not (tmp_path / "old" / "a").exists()  # made here and left empty: gone
    assert (tmp_path / "old").is_dir()  # it existed before
    assert (tmp_path / "kept" / "c" / "file").exists()  # a folder with content stays
    _cleanup.remove_empty_folders()  # forgotten once removed: nothing happens twice
    assert (tmp_path / "old").is_dir()


@pytest.mark.parametrize("existed", [False, True], ids=["new-folder", "existing-folder"])
def test_a_failed_run_leaves_no_folder_it_made(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, existed: bool
) -> None:
    import antpath.scenarios.outputs.exports as exports

    path = scenario_file(tmp_path)
    out = tmp_path / "new" / "out"
    if existed:
        out.mkdir(parents=True)
    monkeypatch.setattr(exports, "write_trajectory_csv", _fail)
    assert main(["run", str(path), "--out", str(out)]) == 1
    assert out.is_dir() == existed and (tmp_path / "new").is_dir() == existed
    if existed:
        assert list(out.iterdir()) == []


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_makes_no_folder_and_says_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("distributed")
    out = tmp_path / "swy"
    address = f"tcp://127.0.0.1:{_free_port()}"
    args = ["sweep", "paper_table1", "--grid", "cost.weight=0.5", "--scheduler", address]
    assert main([*args, "--out", str(out), "--set", "planner.iterations=2"]) == 2
    captured = capsys.readouterr()
    assert not out.exists()
    assert captured.out == "", captured.out  # no "N tasks: ..." line before the error
    assert len(captured.err.strip().splitlines()) == 1, captured.err


# The child signals itself at one exact point: when antpath calls MODULE.FUNCTION.
_SIGNAL_AT = """
import importlib, os, signal, sys, time
from antpath._entry import main

module, name = importlib.import_module(sys.argv[1]), sys.argv[2]
real = getattr(module, name)
def patched(*args, **kwargs):
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(0.5)  # the handler runs here
    return real(*args, **kwargs)
setattr(module, name, patched)
sys.argv = ["antpath", *sys.argv[3:]]
sys.exit(main())
"""


def test_a_signal_midway_through_figures_leaves_no_folder(tmp_path: Path) -> None:
    scenario_file(tmp_path)
    # midway through drawing the figures
    args = ["figures", "s.toml", "--seeds", "1", "--out", "fg/inner"]
    proc = child(tmp_path, _SIGNAL_AT, "antpath.scenarios.report.figures", "_write_all", *args)
    assert proc.returncode == 128 + signal.SIGINT, proc.stderr[-2000:]
    assert "no partial output left" in proc.stderr
    assert not (tmp_path / "fg").exists()


# A sweep's outputs are one set: a signal while the figures are drawn (the table and the
# summaries already in temporary files) leaves none of them, only the journal (resume state),
# and the line says that it is kept.
def test_a_signal_while_a_sweep_writes_its_outputs_keeps_only_the_journal(
    tmp_path: Path,
) -> None:
    args = ["sweep", "paper_table1", "--grid", "cost.weight=0.5,0.99", "--set"]
    args += ["planner.iterations=2", "--set", "planner.ants=4", "--scheduler", "in-process"]
    where = ("antpath.scenarios.sweep.figures", "plot_key")
    proc = child(tmp_path, _SIGNAL_AT, *where, *args, "--out", "sw3")
    assert proc.returncode == 128 + signal.SIGINT, proc.stderr[-2000:]
    assert {p.name for p in (tmp_path / "sw3").iterdir()} == {"results.journal.jsonl"}
    line = proc.stderr.strip().splitlines()[-1]
    assert line.startswith("antpath: interrupted (SIGINT); no partial output left; "), line
    assert "sw3/results.journal.jsonl is kept" in line and "resumes" in line, line


# A signal once every output is written: after the set is committed (the command has not
# returned yet) one line says the outputs are complete; after the command returned (Python
# tearing down its modules, with the default actions given back) it ends as it would have.
_LATE_CHILD = """
import os, signal, sys, time
from antpath._entry import main
from antpath.scenarios.outputs import files as io

when = sys.argv[1]


class SignalAtTeardown:
    def __del__(self):  # run while the modules are torn down, after every exit hook
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)


if when == "after-commit":
    real = io.OutputSet.commit
    def commit(self):
        out = real(self)
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)  # the handler runs here
        return out
    io.OutputSet.commit = commit
else:
    io.marker = SignalAtTeardown()
sys.argv = ["antpath", "run", "s.toml", "--out", "out"]
sys.exit(main())
"""


@pytest.mark.slow
@pytest.mark.parametrize("when", ["after-commit", "teardown"])
def test_a_signal_after_every_output_is_written_says_so_or_finishes(
    tmp_path: Path, when: str
) -> None:
    scenario_file(tmp_path)
    proc = child(tmp_path, _LATE_CHILD, when)
    assert {p.name for p in (tmp_path / "out").iterdir()} == RUN_SET
    if when == "after-commit":
        assert proc.returncode == 128 + signal.SIGINT, proc.stderr[-2000:]
        line = proc.stderr.strip().splitlines()[-1]
        assert line == "antpath: interrupted (SIGINT) after writing every output; they are complete"
    else:
        assert proc.returncode == 0, proc.stderr[-2000:]
        assert "interrupted" not in proc.stderr
