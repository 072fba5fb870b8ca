"""Hostile outputs and signals: devices, FIFOs, stdout, inputs never overwritten, full disks.

Nothing replaced that was not named as an output, no temporary file left (see hostile.py).
"""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from hostile import (
    TIMEOUT,
    _env,
    _limits,
    antpath,
    assert_clean,
    char_device,
    map_scenario,
    no_temp_files,
    scenario_file,
)
from test_bad_input import BASE, MAP_TEXT

# ---- outputs ---------------------------------------------------------------------------


def test_json_onto_a_character_device_keeps_the_device(tmp_path: Path) -> None:
    dev = char_device(tmp_path / "null")
    path = scenario_file(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, "--json", str(dev)), 0)
    assert stat.S_ISCHR(os.stat(dev).st_mode)


def test_json_to_standard_output(tmp_path: Path) -> None:
    path = scenario_file(tmp_path)
    proc = antpath(tmp_path, "plan", path.name, "--json", "-")
    assert proc.returncode == 0 and "Traceback" not in proc.stderr
    assert "scenario t" in proc.stderr  # the report goes to stderr, the JSON alone to stdout
    assert json.loads(proc.stdout)["scenario"]["name"] == "t"  # the table went to stderr


def test_json_into_a_fifo_is_written_in_place(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    path = scenario_file(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, "--json", str(fifo)), 0)
    reader.join(10)
    assert json.loads(got[0])["scenario"]["name"] == "t"
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


@pytest.mark.parametrize("which", ["scenario", "map", "own-recording"])
def test_outputs_never_overwrite_inputs_or_each_other(tmp_path: Path, which: str) -> None:
    (tmp_path / "m.map").write_text(MAP_TEXT)
    path = map_scenario(tmp_path, "m.map")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    target = {"scenario": "s.toml", "map": "m.map", "own-recording": "out/t.rrd"}[which]
    proc = antpath(tmp_path, "run", path.name, "--out", "out", "--json", target)
    assert_clean(proc, 2, "--json")
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_file_size_limit_while_recording_keeps_the_old_recording(tmp_path: Path) -> None:
    path = scenario_file(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    old = b"an older, good recording"
    (out / "t.rrd").write_bytes(old)
    start = time.monotonic()
    proc = antpath(tmp_path, "run", path.name, "--out", "out", fsize=100 * 1024)
    assert time.monotonic() - start < TIMEOUT
    assert_clean(proc, 1, "t.rrd")
    assert (out / "t.rrd").read_bytes() == old
    assert no_temp_files(out)
    assert not (out / "t.json").exists()  # nothing after the failed recording


def test_a_stalled_rerun_writer_is_abandoned(tmp_path: Path) -> None:
    from antpath.scenarios.recording import RecordingError, _run_with_stall_limit

    from antpath import _cleanup

    release = threading.Event()
    start = time.monotonic()
    with pytest.raises(RecordingError, match="no progress"):
        _run_with_stall_limit(lambda: release.wait(30), tmp_path / "x.rrd", 0.3, tmp_path / "y")
    assert time.monotonic() - start < 10
    release.set()
    assert _cleanup.state["hard_exit"]
    _cleanup.state["hard_exit"] = False


def test_a_recording_without_footer_is_refused(tmp_path: Path) -> None:
    from antpath.scenarios.recording import RecordingError, verify_recording

    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"RRF2" + b"\0" * 100)
    with pytest.raises(RecordingError, match="no footer"):
        verify_recording(bad)


# ---- signals ---------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sig", "code"),
    [(signal.SIGINT, 130), (signal.SIGTERM, 143), (signal.SIGHUP, 129)],
    ids=["SIGINT", "SIGTERM", "SIGHUP"],
)
@pytest.mark.parametrize("delay", [0.5, 1.5, 3.0])
def test_signals_end_cleanly_at_any_moment(tmp_path: Path, sig, code: int, delay: float) -> None:
    # from the first line of antpath on (the interpreter's own start-up, the first ~0.1 s,
    # still has Python's default handlers): during imports, kernel loading, planning, driving
    # long enough that no run ends before the last signal (a skip would test nothing)
    slow = (
        BASE.replace("iterations = 5", "iterations = 5000")
        .replace("bounds = [0, 0, 20, 20]", "bounds = [0, 0, 40, 40]")
        .replace("goal = [20, 20]", "goal = [40, 40]")
        + "[controller]\ncruise_speed = 0.05\n"  # about 1,100 s simulated: several s of wall
    )
    path = scenario_file(tmp_path, slow)
    child = subprocess.Popen(
        [sys.executable, "-m", "antpath", "run", path.name, "--out", "out"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_limits(),
        env=_env(),
    )
    time.sleep(delay)
    child.send_signal(sig)
    _, err = child.communicate(timeout=TIMEOUT)
    if child.returncode == 0:
        pytest.skip("the run finished before the signal")
    assert child.returncode == code, err
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 2, err
    assert not (tmp_path / "out").exists() or no_temp_files(tmp_path / "out")


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_a_signal_while_writing_removes_the_temporary_file(tmp_path: Path, sig, code) -> None:
    path = scenario_file(tmp_path)
    out = tmp_path / "out"
    child = subprocess.Popen(
        [sys.executable, "-m", "antpath", "run", path.name, "--out", "out"],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_limits(),
        env=_env(),
    )
    deadline = time.monotonic() + TIMEOUT
    while child.poll() is None and time.monotonic() < deadline:
        if out.exists() and not no_temp_files(out):  # the recording is being written
            child.send_signal(sig)
            break
        time.sleep(0.002)
    _, err = child.communicate(timeout=TIMEOUT)
    if child.returncode == 0:
        pytest.skip("the write finished before the signal landed")
    assert child.returncode == code, err
    assert "Traceback" not in err
    assert no_temp_files(out) and not (out / "t.rrd").exists()


def test_json_ready_turns_numpy_scalars_into_python_numbers() -> None:
    import numpy as np
    from antpath.scenarios.io import json_ready

    out = json_ready({"n": np.int64(2), "x": np.float64(0.5), "inf": np.float64("inf")})
    assert out == {"n": 2, "x": 0.5, "inf": None}
    assert type(out["n"]) is int and type(out["x"]) is float
    assert json.loads(json.dumps(out, allow_nan=False)) == out
