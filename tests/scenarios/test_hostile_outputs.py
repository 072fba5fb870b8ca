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
    child,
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
    from antpath import _cleanup
    from antpath.scenarios.outputs.recording import RecordingError, _run_with_stall_limit

    release = threading.Event()
    start = time.monotonic()
    with pytest.raises(RecordingError, match="no progress"):
        _run_with_stall_limit(lambda: release.wait(30), tmp_path / "x.rrd", 0.3, tmp_path / "y")
    assert time.monotonic() - start < 10
    release.set()
    assert _cleanup.state["hard_exit"]
    _cleanup.state["hard_exit"] = False


def test_a_recording_without_footer_is_refused(tmp_path: Path) -> None:
    from antpath.scenarios.outputs.recording import RecordingError, verify_recording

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


# The child signals itself at one exact point of writing the outputs (a signal sent from
# outside lands wherever the run happens to be, even after the files are complete): what the
# handler must leave is then known. Each point is a patch run before antpath's entry point.
_CHILD = """
import os, signal, sys, threading, time
import rerun as rr
from antpath import _cleanup
from antpath._entry import main

sig, point = int(sys.argv[1]), sys.argv[2]


def signal_then(real, wait=lambda: time.sleep(0.5)):
    def patched(*args, **kwargs):
        if not fired:
            fired.append(1)
            os.kill(os.getpid(), sig)
            wait()  # the handler runs here, before the call goes on
        return real(*args, **kwargs)
    return patched


fired = []
if point == "recording":  # rerun's thread is logging; the main thread waits on it
    rr.RecordingStream.send_columns = signal_then(rr.RecordingStream.send_columns)
elif point == "csv":  # the main thread is writing a CSV
    from antpath.scenarios.outputs import exports
    exports.write_trajectory_csv = signal_then(exports.write_trajectory_csv)
elif point == "commit":  # the first file of the set is renamed onto its name, not the others
    real_replace = os.replace
    def replace(src, dst):
        real_replace(src, dst)
        if os.path.basename(dst) == "t.rrd":
            os.kill(os.getpid(), sig)
            time.sleep(0.5)
    os.replace = replace
elif point == "rerun-save":  # rerun creates the file by name once the handler removed it
    removed, real_remove = threading.Event(), _cleanup.remove_all
    def remove_all():
        real_remove()
        removed.set()
        time.sleep(0.5)  # the main thread held up before it exits (a loaded machine)
    _cleanup.remove_all = remove_all
    rr.RecordingStream.save = signal_then(rr.RecordingStream.save, lambda: removed.wait(1.0))
sys.argv = ["antpath", "run", "s.toml", "--out", "out"]
sys.exit(main())
"""

#: The files of one run (:class:`scenarios.outputs.run_outputs.RunOutputs`).
RUN_SET = {"t.rrd", "t.json", "t_waypoints.csv", "t_trajectory.csv", "t_reference.csv"}


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sig", "code", "point"),
    [
        (signal.SIGTERM, 143, "recording"),
        (signal.SIGHUP, 129, "recording"),
        (signal.SIGINT, 130, "csv"),
        (signal.SIGTERM, 143, "rerun-save"),
        (signal.SIGTERM, 143, "commit"),
    ],
)
def test_a_signal_while_writing_leaves_no_temporary_file_and_no_partial_set(
    tmp_path: Path, sig, code: int, point: str
) -> None:
    scenario_file(tmp_path)
    proc = child(tmp_path, _CHILD, str(int(sig)), point)
    assert proc.returncode == code, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    out = tmp_path / "out"
    left = {p.name for p in out.iterdir()} if out.exists() else set()
    assert no_temp_files(out) if out.exists() else True, left
    # the renames of a set are not interrupted: all of it once the first is in place, else none
    assert left == (RUN_SET if point == "commit" else set()), left
    assert out.exists() == (point == "commit")  # the folder the run made goes when left empty


@pytest.mark.parametrize("signals", [1, 2])
def test_a_signal_in_a_held_section_waits_for_its_end(tmp_path: Path, signals: int) -> None:
    # a signal delivered to another thread (the main one blocks it) used to run the handler
    # in the middle of the section all the same: a set of renames cut in two. A second
    # signal ends the process at once (a section that never ends cannot make it immortal).
    child = f"""
import os, signal, sys, threading, time
from antpath import _cleanup
_cleanup.install_signal_handlers()
threading.Thread(target=time.sleep, args=(5,), daemon=True).start()  # signals can land here
_cleanup.register("temp")
open("temp", "w").close()
with _cleanup.signals_held():
    for _ in range({signals}):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.3)
    open("section-ended", "w").close()
print("after the section")
"""
    proc = subprocess.run(
        [sys.executable, "-c", child], cwd=tmp_path, capture_output=True, text=True,
        timeout=TIMEOUT, env=_env(), check=False,
    )  # fmt: skip
    assert proc.returncode == 143, proc.stderr
    assert (tmp_path / "section-ended").exists() == (signals == 1)
    assert not (tmp_path / "temp").exists() and "after the section" not in proc.stdout


def test_json_ready_turns_numpy_scalars_into_python_numbers() -> None:
    import numpy as np

    from antpath.scenarios.outputs.files import json_ready

    out = json_ready({"n": np.int64(2), "x": np.float64(0.5), "inf": np.float64("inf")})
    assert out == {"n": 2, "x": 0.5, "inf": None}
    assert type(out["n"]) is int and type(out["x"]) is float
    assert json.loads(json.dumps(out, allow_nan=False)) == out


# A signal while the entry point imports its real handlers (``signal`` and ``threading``
# took tens of milliseconds on a loaded machine: bench_signals.py saw KeyboardInterrupt
# tracebacks there). The child signals itself as that import begins.
_EARLY_CHILD = """
import os, sys

sig = int(sys.argv[1])


class SignalOnImport:
    def find_spec(self, name, path=None, target=None):
        if name == "antpath._cleanup":
            os.kill(os.getpid(), sig)
        return None


sys.meta_path.insert(0, SignalOnImport())
sys.argv = ["antpath", "plan", "s.toml"]
from antpath._entry import main
sys.exit(main())
"""


@pytest.mark.parametrize(
    ("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143), (signal.SIGHUP, 129)]
)
def test_a_signal_before_the_handlers_are_imported_is_one_line(
    tmp_path: Path, sig, code: int
) -> None:
    scenario_file(tmp_path)
    proc = child(tmp_path, _EARLY_CHILD, str(int(sig)))
    assert_clean(proc, code, f"({signal.Signals(sig).name}); no partial output left")
    assert proc.stdout == ""
