"""antpath: ACO path planning with a guidance factor, tracked by a simulated robot.

The one import package. Its parts are subpackages, imported only when used:

* :mod:`antpath.planner` - the grid graph, the Eq. 1-5 cost model, the colonies and the
  exact solver (knows nothing of pymunk or rerun);
* :mod:`antpath.controller` - pure pursuit, the wheel PI and its design, tracking metrics;
* :mod:`antpath.sim` - the pymunk differential-drive robot;
* :mod:`antpath.scenarios` - scenario files, the runner (the one place that wires the others
  together), recordings and the ``antpath`` command line.

The top-level API, for scripts and notebooks::

    import antpath

    scenario = antpath.load_scenario("paper_table1", overrides=["cost.weight=0.99"])
    plan = antpath.plan(scenario)          # -> PlanResult
    run = antpath.run(scenario)            # -> RunResult (plan + drive + metrics)
"""

from __future__ import annotations

from antpath._version import __version__

#: ``typing.TYPE_CHECKING`` without importing ``typing`` (and ``re``, ``enum``): the console
#: script imports this package before its signal handlers are in place.
TYPE_CHECKING = False
if TYPE_CHECKING:  # pragma: no cover
    from typing import Any

    from antpath.api import load_scenario, plan, run

__all__ = ["__version__", "load_scenario", "plan", "run"]


def __dir__() -> list[str]:
    """The public API (``__all__``), as ``dir(antpath)`` and tab completion show it (not the
    typing names this module imports)."""
    return sorted(__all__)


def __getattr__(name: str) -> Any:
    # Lazy: `import antpath` (and so `antpath --help`) stays free of numpy, numba and pymunk.
    if name in ("load_scenario", "plan", "run"):
        from antpath import api

        return getattr(api, name)
    raise AttributeError(f"module 'antpath' has no attribute {name!r}")
