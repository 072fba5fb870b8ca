"""Scenario files, the runner that wires planner -> controller + sim -> metrics -> recording,
and the ``antpath`` command line.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.scenarios.config.loader import bundled, load_scenario, resolve
    from antpath.scenarios.config.scenario import Scenario
    from antpath.scenarios.errors import ScenarioError

__all__ = [
    "Scenario",
    "ScenarioError",
    "bundled",
    "load_scenario",
    "resolve",
]

# Each name is imported from its submodule on first use (see antpath._lazy): importing the
# package loads no numba, pymunk or python-control.
_WHERE = {
    "Scenario": "config.scenario",
    "ScenarioError": "errors",
    "bundled": "config.loader",
    "load_scenario": "config.loader",
    "resolve": "config.loader",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
