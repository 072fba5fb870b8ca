"""Scenario files, the runner that wires planner -> controller + sim -> metrics -> recording,
and the ``antpath`` command line.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.scenarios.errors import ScenarioError
    from antpath.scenarios.loader import Scenario, bundled, load_scenario, resolve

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
    "Scenario": "loader",
    "ScenarioError": "errors",
    "bundled": "loader",
    "load_scenario": "loader",
    "resolve": "loader",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
