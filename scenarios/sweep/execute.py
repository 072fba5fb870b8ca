"""Run a sweep's tasks in this process or on a Dask cluster, journaling each finished task.

Schedulers: ``in-process`` (a loop here), ``local`` (a :class:`dask.distributed.LocalCluster`
of one single-threaded worker process per core, on 127.0.0.1, no dashboard) and
``tcp://HOST:PORT`` (a running ``dask scheduler`` with its ``dask worker`` processes). The
same task function runs everywhere, so the results do not depend on the scheduler.

Every finished task is appended to a journal (JSON lines) as soon as its result arrives; a
sweep started again with the same tasks skips those already journaled, so an interrupted
sweep resumes where it stopped. A task that raised is journaled with its error (it would raise
again). When a worker or the scheduler is lost the sweep stops (:class:`ClusterLost`, exit
1, no summary from partial data); the tasks it did not finish are not journaled, so the same
command resumes it.
"""

from __future__ import annotations

import os
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, suppress
from typing import Any

from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.sweep.grid import ScenarioSource, Task
from antpath.scenarios.sweep.journal import Journal
from antpath.scenarios.sweep.task import (
    describe,
    load_task_kernels,
    result_problem,
    run_batch,
    run_task,
)

ProgressFn = Callable[[float, float], None]
#: How ``--scheduler`` names the built-in schedulers.
IN_PROCESS, LOCAL = "in-process", "local"
#: Batches per worker a Dask sweep is cut into (load balance against per-task overhead).
BATCHES_PER_WORKER = 16
#: Most tasks in one Dask task.
MAX_BATCH = 25
INSTALL_HINT = "pip install 'antpath[sweep]'"


def check_scheduler(scheduler: str) -> None:
    """Reject a ``--scheduler`` value that is neither built in nor a ``tcp://`` address."""
    if scheduler in (IN_PROCESS, LOCAL):
        return
    if not scheduler.startswith("tcp://") or ":" not in scheduler.removeprefix("tcp://"):
        raise ScenarioError(
            "--scheduler",
            scheduler,
            f"expected {IN_PROCESS}, {LOCAL} or the address tcp://HOST:PORT of a Dask scheduler",
        )
    port = scheduler.rpartition(":")[2]
    if not (port.isascii() and port.isdigit() and 1 <= int(port) <= 65535):
        raise ScenarioError(
            "--scheduler", scheduler, "the port must be a number from 1 to 65535"
        )  # fmt: skip


def _dask() -> Any:
    try:
        import distributed
    except ImportError:
        raise ScenarioError(
            "--scheduler",
            "",
            f"a Dask scheduler needs dask and distributed: {INSTALL_HINT} "
            f"(or run with --scheduler {IN_PROCESS})",
        ) from None
    return distributed


@contextmanager
def _quiet(prefix: str) -> Iterator[None]:
    """Loggers named ``prefix`` or ``prefix.*`` print nothing below CRITICAL meanwhile."""
    import logging

    names = [prefix, *(n for n in logging.root.manager.loggerDict if n.startswith(prefix + "."))]
    saved = {n: logging.getLogger(n).level for n in names}
    for n in names:
        logging.getLogger(n).setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for n, level in saved.items():
            logging.getLogger(n).setLevel(level)


class ClusterLost(RuntimeError):
    """The Dask workers or scheduler went away mid-sweep; the journal keeps what finished."""


@contextmanager
def dask_client(
    scheduler: str, workers: int | None = None, *, simulate: bool = True
) -> Iterator[Any]:
    """A connected :class:`distributed.Client` (and its local cluster), closed on exit, whose
    workers have loaded the kernels (:class:`~antpath.scenarios.sweep.workers.KernelLoader`;
    ``simulate``: the controller and simulator kernels too) before it is yielded.

    Raises
    ------
    ScenarioError
        Dask is not installed, the scheduler cannot be reached, no worker joins it within a
        minute, or its workers run other antpath code than this machine.
    """
    import logging

    distributed = _dask()
    from antpath._numba import source_key

    cluster = None
    n = workers or os.cpu_count() or 1
    try:
        if scheduler == LOCAL:
            warnings.filterwarnings("ignore", "Port .* is already in use", UserWarning)
            cluster = distributed.LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",  # every server of the cluster listens on loopback only
                dashboard_address=None,
                silence_logs=logging.ERROR,
                # no NUMBA_NUM_THREADS here: Dask sets it after numba may have read it, and
                # numba then refuses to compile; each task sets its own thread count instead
            )
            client = distributed.Client(cluster)
        else:
            try:
                _reachable(scheduler)
                client = distributed.Client(scheduler, timeout="15s")
            except (OSError, TimeoutError) as exc:
                raise ScenarioError(
                    "--scheduler", scheduler, f"cannot reach the Dask scheduler ({describe(exc)})"
                ) from None
        try:
            try:
                client.wait_for_workers(n if cluster is not None else 1, timeout=60)
            except TimeoutError:
                raise ScenarioError(
                    "--scheduler", scheduler, "no Dask worker joined the scheduler within 60 s"
                ) from None
            here = source_key()
            for worker, theirs in sorted(client.run(source_key).items()):
                if theirs != here:
                    raise ScenarioError(
                        "--scheduler",
                        scheduler,
                        f"worker {worker} runs antpath {theirs}, this machine {here}: install "
                        "the same antpath on every worker",
                    )
            from antpath.scenarios.sweep.workers import KernelLoader

            # each worker loads (or compiles, once) the kernels now, and any worker that
            # joins later before its first task: no task's compute_s includes it
            client.register_plugin(KernelLoader(simulate))
            with _quiet("distributed"):  # a lost worker: one line (ClusterLost), no tracebacks
                yield client
        finally:
            with suppress(Exception), _quiet("distributed"):  # a lost scheduler cannot close
                client.close()
    finally:
        if cluster is not None:
            cluster.close()


#: Seconds a ``tcp://`` scheduler has to accept the connection and send its handshake.
CONNECT_TIMEOUT = 5.0
#: Largest first message of a Dask scheduler (its handshake: a few hundred bytes).
MAX_HANDSHAKE = 1024**2


def _reachable(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Connect to ``tcp://HOST:PORT`` and read the handshake a Dask scheduler sends first.

    A Dask listener writes one message as soon as a connection opens: 8 bytes of length
    (little-endian), then that many bytes. Anything else within ``timeout`` seconds (silence,
    an HTTP server waiting for a request, bytes that are no such length) is not a Dask
    scheduler, and is refused here: distributed's own handshake is outside its connect
    timeout and waited forever, or read a huge "length" into memory.

    Raises
    ------
    ScenarioError
        Naming ``--scheduler`` and what the server did.
    OSError
        The connection was refused or failed.
    """
    import socket
    import struct
    import time

    check_scheduler(address)
    host, _, port = address.removeprefix("tcp://").rpartition(":")
    deadline = time.monotonic() + timeout

    def read(sock: socket.socket, n: int) -> bytes:
        data = b""
        while len(data) < n:
            sock.settimeout(max(0.01, deadline - time.monotonic()))
            try:
                chunk = sock.recv(min(n - len(data), 65536))
            except TimeoutError:
                chunk = None
            if not chunk:
                what = "closed the connection" if chunk == b"" else "sent no Dask handshake"
                raise ScenarioError(
                    "--scheduler", address,
                    f"not a Dask scheduler: it {what} within {timeout:g} s",
                )  # fmt: skip
            data += chunk
        return data

    with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout) as sock:
        (length,) = struct.unpack("<Q", read(sock, 8))
        if not 0 < length <= MAX_HANDSHAKE:
            raise ScenarioError(
                "--scheduler", address, "not a Dask scheduler: its first bytes are no handshake"
            )
        read(sock, length)


def _batches(tasks: Sequence[Task], workers: int) -> list[list[Task]]:
    """Tasks cut into batches of one scenario, about :data:`BATCHES_PER_WORKER` per worker."""
    size = max(1, min(MAX_BATCH, len(tasks) // max(1, workers * BATCHES_PER_WORKER)))
    out: list[list[Task]] = []
    for t in tasks:
        if out and len(out[-1]) < size and out[-1][0].scenario == t.scenario:
            out[-1].append(t)
        else:
            out.append([t])
    return out


def execute(
    sources: dict[str, ScenarioSource],
    tasks: Sequence[Task],
    journal: Journal,
    *,
    scheduler: str = IN_PROCESS,
    workers: int | None = None,
    progress: ProgressFn | None = None,
    started: Callable[[], None] | None = None,
) -> tuple[dict[str, dict[str, Any]], int, float]:
    """Run the tasks not yet in the journal; return every task's result and how many were reused.

    Parameters
    ----------
    sources : dict of str to ScenarioSource
        The scenarios by name.
    tasks : sequence of Task
        The sweep.
    journal : Journal
        Finished results; new ones are appended as they arrive.
    scheduler : str
        ``in-process``, ``local`` or ``tcp://HOST:PORT``.
    workers : int, optional
        Worker processes of the ``local`` cluster (default: one per core).
    progress : callable, optional
        ``progress(done_tasks, total_tasks)``.
    started : callable, optional
        Called once the scheduler is ready, before the first task (and the first progress):
        a scheduler that cannot be reached fails before it is called.

    Returns
    -------
    results : dict of str to dict
        Result by task key.
    reused : int
        Tasks taken from the journal.
    wall_s : float
        Wall time from the first task submitted to the last result, s (a cluster's start-up,
        the workers' kernel loading and the shut-down left out).

    Raises
    ------
    ClusterLost
        A worker or the scheduler was lost (the finished tasks are journaled).
    """
    done = journal.read()
    wanted = {t.key: t.simulate for t in tasks}  # a row unlike a result is run again
    results = {
        k: r for k, r in done.items() if k in wanted and result_problem(r, wanted[k]) is None
    }
    todo = [t for t in tasks if t.key not in results]
    total, reused = len(tasks), len(results)

    def tick() -> None:
        if progress is not None:
            progress(len(results), total)

    def begin() -> None:
        if started is not None:
            started()
        tick()

    if not todo:
        begin()
        return results, reused, 0.0
    simulate = any(t.simulate for t in todo)
    if scheduler == IN_PROCESS:
        begin()
        load_task_kernels(simulate)  # before the first task, as on a Dask worker
        t0 = time.perf_counter()
        for t in todo:
            r = run_task(sources[t.scenario], t)
            journal.append([(t.key, r)])
            results[t.key] = r
            tick()
        return results, reused, time.perf_counter() - t0
    with dask_client(scheduler, workers, simulate=simulate) as client:
        begin()
        wall = _run_on_dask(client, sources, todo, journal, results, tick)
    return results, reused, wall


def _run_on_dask(
    client: Any,
    sources: dict[str, ScenarioSource],
    todo: Sequence[Task],
    journal: Journal,
    results: dict[str, dict[str, Any]],
    tick: Callable[[], None],
) -> float:
    """Run ``todo`` on a Dask client's workers in batches (:func:`_batches`), journaling and
    adding each batch's results to ``results`` as it arrives (``tick()`` after each); return
    the wall time from the first task submitted to the last result, s.

    Raises
    ------
    ClusterLost
        A worker or the scheduler was lost (the batches journaled so far stay).
    """
    distributed = _dask()
    reused = len(results)
    n_workers = max(1, len(client.scheduler_info(n_workers=-1)["workers"]))
    t0 = time.perf_counter()
    scattered = {name: client.scatter(src, broadcast=True) for name, src in sources.items()}
    futures = {}
    for batch in _batches(todo, n_workers):
        fut = client.submit(
            run_batch,
            scattered[batch[0].scenario],
            batch,
            key=f"antpath-sweep-{batch[0].key}-{len(batch)}",
            pure=False,
        )
        futures[fut] = batch
    try:
        for fut in distributed.as_completed(futures):
            batch = futures[fut]
            if fut.status == "finished":
                rows = list(zip((t.key for t in batch), fut.result(), strict=True))
                journal.append(rows)
            else:  # a worker or the scheduler was lost: no summary from partial data
                why = describe(fut.exception()) if fut.status == "error" else fut.status
                raise ClusterLost(
                    f"the Dask cluster was lost mid-sweep ({why}); "
                    f"{len(results) - reused:,} of {len(todo):,} tasks finished"
                )
            results.update(rows)
            tick()
    finally:
        with suppress(Exception):  # a lost scheduler cannot cancel
            client.cancel(list(futures))
    return time.perf_counter() - t0
