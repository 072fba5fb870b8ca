"""Outputs that appear together: ``antpath run``'s set, ``antpath figures``' checks and set.

A failure (or a Ctrl-C) while the outputs are written leaves none of the new files and the
older ones untouched; ``antpath figures`` refuses unusable outputs before any work.
"""

from __future__ import annotations

import errno
import json
import os
import stat
from pathlib import Path

import pytest
from hostile import no_temp_files, scenario_file

from antpath.scenarios.cli.main import main

OUTPUTS = ("t.json", "t.rrd", "t_waypoints.csv", "t_trajectory.csv", "t_reference.csv")


def _fail(exc: BaseException):
    def writer(*args, **kwargs):
        raise exc

    return writer


@pytest.mark.parametrize(
    ("writer", "exc", "code"),
    [
        ("write_trajectory_csv", OSError(28, "No space left on device"), 1),
        ("write_reference_csv", OSError(28, "No space left on device"), 1),
        ("write_reference_csv", KeyboardInterrupt(), 130),
    ],
    ids=["trajectory-csv-full-disk", "reference-csv-full-disk", "ctrl-c-at-the-last-csv"],
)
def test_a_failure_while_writing_leaves_no_half_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys, writer: str, exc, code: int
) -> None:
    import antpath.scenarios.outputs.exports as exports

    path = scenario_file(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "t.json").write_text("an older run")  # the older set is kept as it was
    monkeypatch.setattr(exports, writer, _fail(exc))
    assert main(["run", str(path), "--out", str(out)]) == code
    assert sorted(p.name for p in out.iterdir()) == ["t.json"]
    assert (out / "t.json").read_text() == "an older run"
    assert no_temp_files(out)
    captured = capsys.readouterr()
    assert "wrote" not in captured.out
    if code == 1:  # the one line names the file that could not be written
        name = {
            "write_trajectory_csv": "t_trajectory.csv",
            "write_reference_csv": "t_reference.csv",
        }
        err = captured.err.strip().splitlines()
        assert err[-1] == (
            f"antpath: error: cannot write {out / name[writer]}: No space left on device (errno 28)"
        ), err


# ---- a failed write names its file (not a temporary one) ------------------------------


def _full_device(path: Path) -> Path:
    if os.geteuid() != 0:
        pytest.skip("making a device node needs root")
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 7))  # a "full" device of our own
    return path


def test_plan_json_to_a_full_device_names_it(tmp_path: Path, capsys) -> None:
    full = _full_device(tmp_path / "full")
    assert main(["plan", str(scenario_file(tmp_path)), "--json", str(full)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == f"antpath: error: cannot write {full}: No space left on device (errno 28)"
    assert "Traceback" not in "".join(err)


def test_run_json_to_a_full_device_leaves_none_of_the_files(tmp_path: Path, capsys) -> None:
    full = _full_device(tmp_path / "full")
    out = tmp_path / "out"
    out.mkdir()
    (out / "t.json").write_text("an older run")  # the older set is kept as it was
    path = scenario_file(tmp_path)
    assert main(["run", str(path), "--json", str(full), "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == f"antpath: error: cannot write {full}: No space left on device (errno 28)"
    assert sorted(p.name for p in out.iterdir()) == ["t.json"]
    assert (out / "t.json").read_text() == "an older run"


@pytest.mark.parametrize(
    ("where", "exc"),
    [
        ("os.replace", OSError(errno.EROFS, "Read-only file system")),
        ("tempfile.mkstemp", PermissionError(errno.EACCES, "Permission denied", "/x/.t.tmp")),
    ],
    ids=["read-only-rename", "permission-denied-temp-file"],
)
def test_a_failed_write_names_the_target(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, where: str, exc: OSError
) -> None:
    from antpath.scenarios.outputs import files as io

    module, name = where.split(".")
    monkeypatch.setattr(getattr(io, module), name, _fail(exc))
    target = tmp_path / "sub" / "out.json"
    with pytest.raises(OSError) as caught:
        io.write_json(target, {"a": 1})
    assert (caught.value.filename, caught.value.errno) == (str(target), exc.errno)
    assert type(caught.value) is type(exc)
    assert no_temp_files(tmp_path)


def test_an_output_set_names_the_output_that_failed(tmp_path: Path) -> None:
    from antpath.scenarios.outputs.files import output_set

    def fill(tmp: Path) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")  # as a write() raises it

    with pytest.raises(OSError) as caught, output_set() as outputs:
        outputs.text(tmp_path / "a.txt", "fits")
        outputs.write(tmp_path / "b.csv", fill)
    assert caught.value.filename == str(tmp_path / "b.csv")
    assert os.listdir(tmp_path) == []


def test_a_broken_pipe_stays_a_broken_pipe(monkeypatch: pytest.MonkeyPatch) -> None:
    from antpath.scenarios.outputs import files as io

    monkeypatch.setattr(io.sys.stdout, "write", _fail(BrokenPipeError(errno.EPIPE, "Broken pipe")))
    with pytest.raises(BrokenPipeError):
        io.write_text("-", "text")


def test_run_writes_the_whole_set_and_json_to_stdout(tmp_path: Path, capsys) -> None:
    path = scenario_file(tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out), "--json", "-"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)  # stdout holds the JSON alone
    assert sorted(p.name for p in out.iterdir()) == sorted(OUTPUTS)
    assert no_temp_files(out)
    for name in data["files"].values():
        assert Path(name).is_file()
    assert json.loads((out / "t.json").read_text())["plan"] == data["plan"]
    assert "wrote standard output" in captured.err


def test_output_set_commits_all_or_nothing(tmp_path: Path) -> None:
    from antpath.scenarios.outputs.files import output_set

    (tmp_path / "b.txt").write_text("old")
    with pytest.raises(RuntimeError), output_set() as outputs:
        outputs.text(tmp_path / "a.txt", "new a")
        outputs.path(tmp_path / "b.txt").write_text("new b")
        raise RuntimeError("a later output failed")
    assert sorted(os.listdir(tmp_path)) == ["b.txt"]
    assert (tmp_path / "b.txt").read_text() == "old"
    with output_set() as outputs:
        outputs.text(tmp_path / "a.txt", "new a")
        outputs.path(tmp_path / "b.txt").write_text("new b")
        assert sorted(os.listdir(tmp_path)) != ["a.txt", "b.txt"]  # not before the end
    assert outputs.written == [tmp_path / "a.txt", tmp_path / "b.txt"]
    assert [(tmp_path / n).read_text() for n in ("a.txt", "b.txt")] == ["new a", "new b"]
    assert no_temp_files(tmp_path)


# ---- antpath figures: outputs checked before any work ---------------------------------


@pytest.fixture
def no_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Planning fails the test: the outputs must be refused before any work."""
    import antpath.scenarios.loop.runner as runner

    def plan(*args, **kwargs):
        raise AssertionError("planned before the outputs were checked")

    monkeypatch.setattr(runner, "plan_scenario", plan)


@pytest.mark.parametrize("bad", ["folder", "fifo", "scenario"])
def test_figures_refuses_unusable_outputs_before_any_work(
    tmp_path: Path, capsys, no_work: None, bad: str
) -> None:
    out = tmp_path / "figs"
    out.mkdir()
    scenario = scenario_file(tmp_path)
    target = out / {"folder": "fig2_convergence.png", "fifo": "fig3_tracking.png",
                    "scenario": "fig1_tracks.png"}[bad]  # fmt: skip
    if bad == "folder":
        target.mkdir()
    elif bad == "fifo":
        os.mkfifo(target)
    else:
        scenario = scenario_file(out, name=target.name)
    args = ["figures", str(scenario), "--seeds", "1", "--out", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    why = {"folder": "is a folder", "fifo": "is a device or FIFO", "scenario": "scenario file"}
    assert err.startswith(f"antpath: error: --out: {target}") and why[bad] in err, err
    assert len(err.splitlines()) == 1


def test_figures_refuses_an_out_that_is_a_file(tmp_path: Path, capsys, no_work: None) -> None:
    (tmp_path / "figs").write_text("not a folder")
    path = scenario_file(tmp_path)
    assert main(["figures", str(path), "--out", str(tmp_path / "figs")]) == 2
    assert "--out" in capsys.readouterr().err


def test_figures_appear_together(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import antpath.scenarios.report.figures as figures

    path = scenario_file(tmp_path)
    out = tmp_path / "figs"
    monkeypatch.setattr(figures, "plot_tracking", _fail(OSError(28, "No space left on device")))
    assert main(["figures", str(path), "--seeds", "1", "--out", str(out)]) == 1
    assert not out.exists()  # Fig. 1 and 2 were drawn, but none appears alone (nor the folder)
