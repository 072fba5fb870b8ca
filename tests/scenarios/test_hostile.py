"""Hostile input, full disks and signals: every run ends cleanly, fast, and loses nothing.

Each CLI case runs ``python -m antpath`` in a child process bounded in time (timeout) and
memory (``RLIMIT_AS``), on files made in ``tmp_path``, and checks the exit code, at most a few
lines on stderr, no traceback, nothing replaced that was not named as an output and no
temporary file left behind.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from test_bad_input import BASE, MAP_TEXT

from antpath.inputs import InputError, read_input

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


def assert_clean(proc: subprocess.CompletedProcess, code: int, *needles: str) -> None:
    err = proc.stderr.strip().splitlines()
    assert proc.returncode == code, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr
    assert len(err) <= 3, proc.stderr
    for needle in needles:
        assert needle in proc.stderr, proc.stderr


def no_temp_files(folder: Path) -> bool:
    return not [p for p in folder.rglob("*") if p.name.startswith(".") and p.suffix == ".tmp"]


def _scenario(tmp: Path, text: str = BASE, name: str = "s.toml") -> Path:
    (tmp / name).write_text(text)
    return tmp / name


def _map_scenario(tmp: Path, occupancy: str) -> Path:
    text = BASE.replace("bounds = [0, 0, 20, 20]\n", f'occupancy = "{occupancy}"\n')
    text = text.replace("threats = [[9, 9], [15, 5]]", "threats = []").replace(
        "goal = [20, 20]", "goal = [8, 6]"
    )
    return _scenario(tmp, text)


def _char_device(path: Path) -> Path:
    if os.geteuid() != 0:
        pytest.skip("making a device node needs root")
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # a null device of our own
    return path


# ---- bounded reads ---------------------------------------------------------------------


def _make_map(tmp: Path, kind: str) -> str:
    target = tmp / "m.map"
    if kind == "char-device":
        _char_device(target)
    elif kind == "fifo":
        os.mkfifo(target)
    elif kind == "folder":
        target.mkdir()
    elif kind == "link-loop":
        os.symlink(tmp / "m2.map", target)
        os.symlink(target, tmp / "m2.map")
    elif kind == "oversized":
        with open(target, "wb") as fh:
            fh.truncate(200 * 1024**2)  # sparse: costs no disk
    elif kind == "huge-header":
        target.write_text("type octile\nheight 1\nwidth 10000000000000\nmap\n.....\n")
    elif kind == "header-beyond-rows":
        target.write_text("type octile\nheight 1000\nwidth 1000\nmap\n.....\n")
    elif kind == "too-many-cells":
        target.write_text("type octile\nheight 3000\nwidth 3000\nmap\n.....\n")
    return target.name


@pytest.mark.parametrize(
    ("kind", "needle"),
    [
        ("char-device", "character device"),
        ("fifo", "FIFO"),
        ("folder", "folder"),
        ("link-loop", "loop of symbolic links"),
        ("oversized", "more than the limit"),
        ("huge-header", "10,000,000,000,000 cells"),
        ("header-beyond-rows", "holds only"),
        ("too-many-cells", "crop or downsample"),
    ],
)
def test_hostile_map_files_are_refused(tmp_path: Path, kind: str, needle: str) -> None:
    path = _map_scenario(tmp_path, _make_map(tmp_path, kind))
    proc = antpath(tmp_path, "plan", path.name)
    assert_clean(proc, 2, "map.occupancy", needle)
    assert "grid spacing" not in proc.stderr


def test_override_with_a_device_map_on_a_bundled_scenario(tmp_path: Path) -> None:
    dev = _char_device(tmp_path / "zero")
    proc = antpath(tmp_path, "plan", "berlin_threats", "--set", f"map.occupancy={dev}")
    assert_clean(proc, 2, "map.occupancy", "character device")


@pytest.mark.parametrize("kind", ["fifo", "oversized", "folder"])
def test_hostile_scenario_files_are_refused(tmp_path: Path, kind: str) -> None:
    target = tmp_path / "s.toml"
    if kind == "fifo":
        os.mkfifo(target)
    elif kind == "folder":
        target.mkdir()
    else:
        with open(target, "wb") as fh:
            fh.truncate(50 * 1024**2)
    assert_clean(antpath(tmp_path, "plan", "./s.toml"), 2, "s.toml")


def test_read_input_reads_at_most_the_limit(tmp_path: Path) -> None:
    f = tmp_path / "f"
    f.write_bytes(b"x" * 10)
    assert read_input(f, 10) == b"x" * 10
    with pytest.raises(InputError, match="more than the limit"):
        read_input(f, 9)
    os.mkfifo(tmp_path / "p")
    with pytest.raises(InputError, match="FIFO"):
        read_input(tmp_path / "p", 10)  # returns at once: no open() on the FIFO
    with pytest.raises(InputError, match="not found"):
        read_input(tmp_path / "missing", 10)


# ---- the budget, integers and bounds ---------------------------------------------------


@pytest.mark.parametrize(
    ("args", "key", "needle"),
    [
        (("--set", "planner.ants=1000000000"), "planner.ants", "ant steps"),
        (("--set", "planner.iterations=100000000"), "planner.iterations", "GiB"),
        (("--set", "planner.ants=9223372036854775808"), "planner.ants", "64 bits"),
        (("--set", "planner.max_nodes=1000000000000"), "planner.max_nodes", "GiB"),
        (("--set", "map.threats=[[5, 5]]", "--set", "map.grid=0.001"), "map.grid", "GiB"),
        (("--set", "map.bounds=[0, 0, 1e307, 1e307]"), "map.bounds", "1e+09"),
        (("--set", "seed=18446744073709551616"), "seed", "64 bits"),
    ],
    ids=[
        "ants-1e9",
        "iterations-1e8",
        "ants-2e63",
        "max-nodes",
        "fine-grid",
        "bounds-1e307",
        "seed",
    ],
)
def test_work_beyond_the_budget_is_refused(tmp_path: Path, args, key: str, needle: str) -> None:
    path = _scenario(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, *args), 2, key, needle)


def test_a_drive_beyond_the_budget_is_refused_before_any_output(tmp_path: Path) -> None:
    # 11 x 11 nodes, but a 1.4e6 m drive: 32 GiB of trajectory before the check
    path = _scenario(tmp_path)
    args = ("--set", "map.bounds=[0,0,1e6,1e6]", "--set", "map.grid=1e5")
    args += ("--set", "map.goal=[1e6,1e6]", "--set", "map.threats=[]")
    proc = antpath(tmp_path, "run", path.name, *args, "--out", "out")
    assert_clean(proc, 2, "map.goal", "GiB", "simulated")
    assert not (tmp_path / "out").exists()


def test_too_many_threats_are_refused(tmp_path: Path) -> None:
    threats = ", ".join("[3.5, 4.5]" for _ in range(25_000))
    path = _scenario(
        tmp_path, BASE.replace("threats = [[9, 9], [15, 5]]", f"threats = [{threats}]")
    )
    assert_clean(antpath(tmp_path, "plan", path.name), 2, "map.threats", "20,000")


def test_budget_counts_snapshots_and_advises_no_record() -> None:
    from antpath.scenarios.budget import estimate
    from antpath.scenarios.loader import load_scenario

    s = load_scenario("berlin_threats")
    with_snaps = estimate(s, snapshots=True).memory["snapshots"]
    n = s.blocked.size
    assert with_snaps == pytest.approx(min(100, s.planner.iterations) * n * 4)
    assert "snapshots" not in estimate(s, snapshots=False).memory


def test_bundled_scenarios_are_within_budget() -> None:
    from antpath.scenarios.budget import check_budget
    from antpath.scenarios.loader import bundled, load_scenario

    for path in bundled():
        check_budget(load_scenario(path), snapshots=True, simulate=True)


# ---- names, text and validation before output ------------------------------------------


@pytest.mark.parametrize(
    ("name", "needle"),
    [
        ("a\\u0000b", "\\x00"),
        ("x" * 237, "1 to 100 characters"),
        ("x" * 300, "1 to 100 characters"),
        ("a\\nb\\u001b[31mRED", "\\x1b"),
    ],
    ids=["nul", "237-chars", "300-chars", "newline-and-escape"],
)
def test_bad_names_fail_before_any_work(tmp_path: Path, name: str, needle: str) -> None:
    path = _scenario(tmp_path, BASE.replace('name = "t"', f'name = "{name}"'))
    proc = antpath(tmp_path, "run", path.name, "--out", "out")
    assert_clean(proc, 2, "name", needle)
    assert "\x1b" not in proc.stderr and proc.stdout == ""
    assert not (tmp_path / "out").exists()


def test_exit_2_after_loading_leaves_no_folder(tmp_path: Path) -> None:
    path = _scenario(tmp_path)
    proc = antpath(tmp_path, "run", path.name, "--set", "map.start=[8, 8]", "--out", "a/b")
    assert_clean(proc, 2, "map.start")
    assert not (tmp_path / "a").exists()


@pytest.mark.parametrize(
    ("text", "code", "needle"),
    [
        ("\ufeff" + BASE, 0, ""),
        ("x = " + "[" * 3000 + "]" * 3000 + "\n" + BASE, 2, "nested"),
    ],
    ids=["bom", "deeply-nested"],
)
def test_toml_oddities(tmp_path: Path, text: str, code: int, needle: str) -> None:
    path = _scenario(tmp_path, text)
    assert_clean(antpath(tmp_path, "plan", path.name), code, needle)


def test_threat_on_the_start_with_zero_safety_radius_names_the_threat(tmp_path: Path) -> None:
    path = _scenario(tmp_path)
    args = ["--set", "map.threats=[[5, 5], [0, 0]]", "--set", "map.safety_radius=0"]
    args += ["--set", "map.threat_radius=0", "--set", "planner.r_critical=0"]
    assert_clean(antpath(tmp_path, "plan", path.name, *args), 2, "map.threats[1]", "threat 2")


def test_a_path_never_falls_back_to_a_bundled_scenario(tmp_path: Path) -> None:
    assert_clean(antpath(tmp_path, "plan", "/nonexistent/dir/paper_table1"), 2, "no such file")


def test_tune_with_an_extreme_robot_is_a_clean_error(tmp_path: Path) -> None:
    args = ["--set", "robot.mass=1000", "--set", "robot.motor_lag=1"]
    assert_clean(antpath(tmp_path, "tune", "paper_table1", *args), 2, "robot")


def test_no_record_keeps_no_pheromone_snapshots() -> None:
    from antpath.scenarios.loader import load_scenario
    from antpath.scenarios.runner import run_scenario

    s = load_scenario("paper_table1", ["planner.iterations=4"])
    assert run_scenario(s, simulate=False, snapshots=False).plan.pheromone is None
    assert run_scenario(s, simulate=False, snapshots=True).plan.pheromone is not None


# ---- outputs ---------------------------------------------------------------------------


def test_json_onto_a_character_device_keeps_the_device(tmp_path: Path) -> None:
    dev = _char_device(tmp_path / "null")
    path = _scenario(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, "--json", str(dev)), 0)
    assert stat.S_ISCHR(os.stat(dev).st_mode)


def test_json_to_standard_output(tmp_path: Path) -> None:
    path = _scenario(tmp_path)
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
    path = _scenario(tmp_path)
    assert_clean(antpath(tmp_path, "plan", path.name, "--json", str(fifo)), 0)
    reader.join(10)
    assert json.loads(got[0])["scenario"]["name"] == "t"
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


@pytest.mark.parametrize("which", ["scenario", "map", "own-recording"])
def test_outputs_never_overwrite_inputs_or_each_other(tmp_path: Path, which: str) -> None:
    (tmp_path / "m.map").write_text(MAP_TEXT)
    path = _map_scenario(tmp_path, "m.map")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    target = {"scenario": "s.toml", "map": "m.map", "own-recording": "out/t.rrd"}[which]
    proc = antpath(tmp_path, "run", path.name, "--out", "out", "--json", target)
    assert_clean(proc, 2, "--json")
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_file_size_limit_while_recording_keeps_the_old_recording(tmp_path: Path) -> None:
    path = _scenario(tmp_path)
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
    path = _scenario(tmp_path, BASE.replace("iterations = 5", "iterations = 400"))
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
    path = _scenario(tmp_path)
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


def test_budget_estimate_worked_by_hand(tmp_path: Path) -> None:
    from antpath.planner.problem import BYTES_PER_NODE
    from antpath.scenarios.budget import BYTES_PER_SAMPLE, estimate
    from antpath.scenarios.loader import load_scenario

    s = load_scenario(_scenario(tmp_path))  # 20 m square at G = 2: 11 x 11 nodes, 2 threats
    est = estimate(s, simulate=True)
    assert (est.nx, est.ny, est.threats) == (11, 11, 2)
    assert est.memory["grid"] == 121 * BYTES_PER_NODE
    assert est.threat_pairs == 5 * 121 * 2
    assert est.ant_steps == 4 * 5 * 44  # ants x iterations x min(122, 2 (11 + 11)) steps
    drive_s = 3.0 * (20 * 2**0.5 / 1.0 + 2.0) + 10.0  # factor (straight line / cruise + 2 s) + 10
    assert est.drive_s == pytest.approx(drive_s)
    assert est.physics_steps == pytest.approx((drive_s + 2.0) * 240.0)
    assert est.memory["drive record"] == pytest.approx((drive_s + 2.0) * 60.0 * BYTES_PER_SAMPLE)


def test_the_api_checks_the_budget_and_the_drive_from_the_planned_length(tmp_path: Path) -> None:
    from antpath.scenarios.budget import check_budget
    from antpath.scenarios.errors import ScenarioError

    import antpath

    s = antpath.load_scenario(_scenario(tmp_path), ["planner.ants=1000000000"])
    with pytest.raises(ScenarioError, match="ant steps"):
        antpath.plan(s)
    with pytest.raises(ScenarioError, match="ant steps"):
        antpath.run(s)
    s = antpath.load_scenario(_scenario(tmp_path))
    check_budget(s, simulate=True)  # the straight line fits; a 1e7 m planned path does not
    with pytest.raises(ScenarioError, match=r"map\.goal.*simulated"):
        check_budget(s, simulate=True, path_length=1e7)
