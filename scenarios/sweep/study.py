"""``antpath sweep``: every combination of swept settings and seeds as a task, on any scheduler.

:func:`plan_sweep` validates everything (scenarios, grid keys and values) and lists the tasks;
:func:`run_sweep` runs them (:mod:`~antpath.scenarios.sweep.execute`), then writes into the output
folder ``results.parquet`` (one row per task), ``summary.md`` and ``summary.csv`` (median and
spread per setting, the best setting) and one figure per swept key, as one set
(:func:`~antpath.scenarios.outputs.files.output_set`: a failure or a signal while they are
written leaves none of them). Finished tasks are journaled in ``results.journal.jsonl`` as
they arrive, so the same command run again resumes an interrupted sweep (and re-runs nothing
once it is complete): the journal is resume state, kept on a signal (whose line says so).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from antpath import _cleanup
from antpath.scenarios.errors import counted
from antpath.scenarios.outputs.checks import check_outputs
from antpath.scenarios.outputs.files import output_set
from antpath.scenarios.sweep.execute import IN_PROCESS, check_scheduler, execute
from antpath.scenarios.sweep.grid import GridAxis, ScenarioSource, Task, build_tasks, parse_grid
from antpath.scenarios.sweep.journal import Journal
from antpath.scenarios.sweep.summary import csv_text, markdown, summarize
from antpath.scenarios.sweep.table import build_table
from antpath.scenarios.sweep.task import ERROR

ProgressFn = Callable[[float, float], None]
#: File names in the output folder.
RESULTS, JOURNAL, SUMMARY_MD, SUMMARY_CSV = (
    "results.parquet",
    "results.journal.jsonl",
    "summary.md",
    "summary.csv",
)


@dataclass(frozen=True, eq=False)
class Sweep:
    """A validated sweep: its axes, scenarios and tasks."""

    axes: tuple[GridAxis, ...]
    sources: dict[str, ScenarioSource]
    tasks: tuple[Task, ...]
    simulate: bool

    @property
    def keys(self) -> list[str]:
        """The swept keys, in ``--grid`` order (``--algorithms`` last)."""
        return [a.key for a in self.axes]


@dataclass(frozen=True, eq=False)
class SweepOutcome:
    """What :func:`run_sweep` did and wrote.

    Attributes
    ----------
    table : pyarrow.Table
        One row per task, sorted by task index.
    summary : str
        The markdown summary (also in ``summary.md``).
    written : list of pathlib.Path
        Files written.
    ran, reused, failed : int
        Tasks run now, taken from the journal, and failed (status ``error``).
    wall_s : float
        Wall time of the tasks run now, s (from the first submitted to the last result; a
        Dask cluster's start-up is left out).
    """

    table: pa.Table
    summary: str
    written: list[Path]
    ran: int
    reused: int
    failed: int
    wall_s: float


def plan_sweep(
    scenarios: Sequence[str],
    grid: Sequence[str] = (),
    seeds: int = 1,
    *,
    algorithms: str | None = None,
    simulate: bool = False,
    first_seed: int = 0,
    scheduler: str = IN_PROCESS,
    fixed: Sequence[str] = (),
    progress: ProgressFn | None = None,
) -> Sweep:
    """Validate the command line and list the tasks (raises ``ScenarioError``, runs nothing);
    ``progress(validated, combinations)`` is called after each combination's validation."""
    check_scheduler(scheduler)
    axes = parse_grid(grid, algorithms)
    sources, tasks = build_tasks(
        scenarios,
        axes,
        seeds,
        first_seed=first_seed,
        simulate=simulate,
        fixed=fixed,
        progress=progress,
    )
    return Sweep(axes, sources, tuple(tasks), simulate)


def run_sweep(
    sweep: Sweep,
    out: Path,
    *,
    scheduler: str = IN_PROCESS,
    workers: int | None = None,
    progress: ProgressFn | None = None,
    figures: bool = True,
    started: Callable[[], None] | None = None,
) -> SweepOutcome:
    """Run the sweep's unfinished tasks and write the table, the summary and the figures.

    Parameters
    ----------
    sweep : Sweep
        From :func:`plan_sweep`.
    out : pathlib.Path
        Output folder (created when missing).
    scheduler : str
        ``in-process``, ``local`` or ``tcp://HOST:PORT``.
    workers : int, optional
        Worker processes of the ``local`` cluster (default one per core).
    progress : callable, optional
        ``progress(done_tasks, total_tasks)``.
    figures : bool
        Write the PNG figures.
    started : callable, optional
        Called once the scheduler is ready (:func:`~antpath.scenarios.sweep.execute.execute`).

    Returns
    -------
    SweepOutcome
    """
    out = Path(out)
    check_sweep_outputs(sweep, out, figures=figures)
    _cleanup.make_folder(out)  # removed again if the sweep ends with nothing in it
    _cleanup.keep(out / JOURNAL, "the finished tasks: the same command again resumes the sweep")
    results, reused, wall = execute(
        sweep.sources,
        sweep.tasks,
        Journal(out / JOURNAL),
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        started=started,
    )
    table = build_table(sweep.axes, sweep.tasks, results, sweep.simulate)
    text, written = write_outputs(table, sweep.keys, out, figures=figures)
    failed = table.column("status").to_pylist().count(ERROR)
    return SweepOutcome(table, text, written, table.num_rows - reused, reused, failed, wall)


def check_sweep_outputs(sweep: Sweep, out: Path, *, figures: bool = True) -> None:
    """Refuse, before any task runs, an output in ``out`` that cannot be written or that is
    one of the sweep's inputs (a scenario or map file in the output folder under an output's
    name), as ``run``, ``plot`` and ``figures`` do.

    Raises
    ------
    ScenarioError
        Naming ``--out``, the file and what is wrong (a folder, a device, an input).
    """
    Journal(out / JOURNAL).check()  # its own message: a link, folder or device there
    names = [RESULTS, SUMMARY_MD, SUMMARY_CSV, JOURNAL]
    if figures:  # every name a figure may get (only keys with several values get one)
        from antpath.scenarios.sweep.figures import figure_name

        names += sorted({figure_name(k) for k in [*sweep.keys, "scenario"]})
    inputs: list[tuple[str, Path]] = []
    for src in sweep.sources.values():
        inputs.append(("scenario file", Path(src.path)))
        inputs += [("map file", Path(src.path).parent / rel) for rel, _ in src.maps]
    check_outputs([("--out", out / name, False) for name in names], inputs)


def write_outputs(
    table: pa.Table, keys: Sequence[str], out: Path, *, figures: bool = True
) -> tuple[str, list[Path]]:
    """Write the table, the summaries and the figures of a finished sweep, as one set.

    Parameters
    ----------
    table : pyarrow.Table
        The sweep table (:func:`~antpath.scenarios.sweep.table.build_table`).
    keys : sequence of str
        The swept keys (columns of ``table``).
    out : pathlib.Path
        Output folder.
    figures : bool
        Write the PNG figures.

    Returns
    -------
    summary : str
        The markdown summary.
    written : list of pathlib.Path
        The files written.
    """
    rows = table.to_pylist()
    summaries = summarize(rows, keys)
    text = markdown(summaries, keys)
    with output_set() as outputs:
        outputs.write(out / RESULTS, lambda tmp: pq.write_table(table, tmp))
        outputs.text(out / SUMMARY_MD, text)
        outputs.text(out / SUMMARY_CSV, csv_text(summaries, keys))
        if figures:
            from antpath.scenarios.sweep.figures import write_sweep_figures

            seeds = len(set(table.column("seed").to_pylist()))
            write_sweep_figures(rows, keys, out, f"{counted(seeds, 'seed')}; ", outputs=outputs)
    return text, outputs.written
