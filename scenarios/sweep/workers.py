"""The set-up step of a sweep's Dask workers: kernels loaded (or compiled) before any task.

Without it the first task on each worker paid numba's cache load or compile (8.3-8.5 s
against 0.7-0.8 s for the others, measured on 2 cores), and that showed in the task's
``compute_s`` and in the summary's median time per task. :class:`KernelLoader` is a Dask
worker plugin: registered with :meth:`distributed.Client.register_plugin` before the tasks
are submitted, it runs on every worker already connected (the registration returns when they
are done) and on every worker that joins later, e.g. one restarted after a crash.

Imported only for a Dask sweep (it imports ``distributed``).
"""

from __future__ import annotations

from typing import Any

from distributed import WorkerPlugin

from antpath.scenarios.sweep.task import load_task_kernels

#: The plugin's name on the cluster: registering it again replaces it.
NAME = "antpath-kernels"


class KernelLoader(WorkerPlugin):
    """Load the kernels a sweep's tasks call on a worker before it runs any of them.

    Parameters
    ----------
    simulate : bool
        The tasks also drive the plan (load the controller and simulator kernels too).
    """

    name = NAME

    def __init__(self, simulate: bool) -> None:
        self.simulate = simulate
        self.seconds: float | None = None

    def setup(self, worker: Any) -> None:
        """Load (or compile) the kernels in the worker's process; keep how long it took."""
        self.seconds = load_task_kernels(self.simulate)


def loaded_seconds(dask_worker: Any) -> float | None:
    """Seconds the worker's set-up step took (for :meth:`distributed.Client.run`), or None
    when the plugin has not run there."""
    plugin = dask_worker.plugins.get(NAME)
    return None if plugin is None else plugin.seconds
