"""Top-down pymunk simulation of a differential-drive robot among posts, boxes and walls.

Public API: :class:`RobotConfig`, :class:`FaultConfig`, :class:`Simulator`,
:class:`RobotState`, :func:`world_geometry`, :class:`WorldGeometry`, :func:`merge_cells` and
:class:`ConfigError`.
"""

from sim.config import FaultConfig, RobotConfig
from sim.errors import ConfigError
from sim.simulator import RobotState, Simulator
from sim.world import WorldGeometry, merge_cells, world_geometry

__all__ = [
    "ConfigError",
    "FaultConfig",
    "RobotConfig",
    "RobotState",
    "Simulator",
    "WorldGeometry",
    "merge_cells",
    "world_geometry",
]
