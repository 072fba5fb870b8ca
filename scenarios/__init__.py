"""Scenario files, the runner that wires planner -> controller + sim -> metrics -> recording,
and the ``antpath`` command line.
"""

from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loader import Scenario, bundled, load_scenario, resolve

__all__ = ["Scenario", "ScenarioError", "bundled", "load_scenario", "resolve"]
