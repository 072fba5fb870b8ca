"""Hostile sweeps: servers that are not Dask schedulers, ports and worker counts out of range,
tampered journal rows.

Every server here is a loopback listener the test starts and stops itself; each case ends
within the documented connect timeout with one line and exit 2 (see hostile.py).
"""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from hostile import antpath, assert_clean, scenario_file

pytest.importorskip("distributed")

SWEEP = ("sweep", "s.toml", "--grid", "cost.weight=0.1,0.5", "--set", "planner.iterations=2")
#: 2 settings x 10 seeds (the default) = 20 tasks.


@contextmanager
def loopback_server(reply: bytes | None) -> Iterator[int]:
    """A TCP server on 127.0.0.1 that sends ``reply`` to each connection (None: stays silent)
    and holds it open; yields its port, closed when the block ends."""
    server = socket.create_server(("127.0.0.1", 0))
    server.settimeout(0.2)
    held: list[socket.socket] = []
    stop = threading.Event()

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except TimeoutError:
                continue
            held.append(conn)
            if reply is not None:
                conn.sendall(reply)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield server.getsockname()[1]
    finally:
        stop.set()
        thread.join(5)
        for conn in held:
            conn.close()
        server.close()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("reply", "needle"),
    [
        (None, "sent no Dask handshake within 5 s"),  # a silent server, a dashboard port
        (b"HTTP/1.0 200 OK\r\nContent-Length: 2\r\n\r\nok", "no handshake"),
        (b"\xff" * 64, "no handshake"),  # read as a huge length: "out of memory" before
    ],
    ids=["silent", "http", "0xff"],
)
def test_a_server_that_is_not_a_dask_scheduler_is_one_line(
    tmp_path: Path, reply: bytes | None, needle: str
) -> None:
    scenario_file(tmp_path)
    with loopback_server(reply) as port:
        start = time.monotonic()
        proc = antpath(tmp_path, *SWEEP, "--scheduler", f"tcp://127.0.0.1:{port}", "--out", "o")
        took = time.monotonic() - start
    assert_clean(proc, 2, "--scheduler", needle)
    assert took < 60  # hung past 120 s
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("port", ["112736", "0", "-1", "８０"])
def test_ports_outside_1_to_65535_are_refused(tmp_path: Path, port: str) -> None:
    scenario_file(tmp_path)
    proc = antpath(tmp_path, *SWEEP, "--scheduler", f"tcp://127.0.0.1:{port}", "--out", "o")
    assert_clean(proc, 2, "--scheduler", "from 1 to 65535")  # 112736 wrapped to 47200


def test_workers_are_bounded_by_the_machine(tmp_path: Path) -> None:
    scenario_file(tmp_path)
    proc = antpath(tmp_path, *SWEEP, "--scheduler", "local", "--workers", "100000", "--out", "o")
    assert_clean(proc, 2, "--workers", "cores of this machine")


@pytest.mark.slow
@pytest.mark.parametrize(
    ("column", "value"),
    [("cost", "abc"), ("cost", 2**70), ("host", {}), ("gap", -1.0), ("status", "great")],
)
def test_tampered_journal_rows_are_run_again_never_reused(
    tmp_path: Path, column: str, value
) -> None:
    scenario_file(tmp_path)
    args = (*SWEEP, "--scheduler", "in-process", "--out", "o", "--no-figures")
    assert_clean(antpath(tmp_path, *args), 0)
    journal = tmp_path / "o" / "results.journal.jsonl"
    rows = [json.loads(line) for line in journal.read_text().splitlines()]
    rows[0][column] = value
    journal.write_text("".join(json.dumps(r) + "\n" for r in rows))
    proc = antpath(tmp_path, *args)
    assert_clean(proc, 0)
    assert ": 1 run now in " in proc.stdout and "19 from the journal" in proc.stdout
