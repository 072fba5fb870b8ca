"""Top-down pymunk simulation of a differential-drive robot among posts, boxes and walls.

Public API: :class:`RobotConfig`, :class:`FaultConfig`, :class:`Simulator`,
:class:`RobotState`, :func:`world_geometry`, :class:`WorldGeometry`, :func:`merge_cells`,
the step-kernel parts for :meth:`Simulator.run_kernel` (:func:`duty_step`, :func:`encoder`,
:func:`wheel_forces`), the pose sensor (:class:`SensingConfig`, :class:`PoseSensor`) and
:class:`ConfigError`.
"""

from antpath.sim.config import FaultConfig, RobotConfig
from antpath.sim.drive import duty_step, encoder, wheel_forces
from antpath.sim.errors import ConfigError
from antpath.sim.sensing import PoseSensor, SensingConfig
from antpath.sim.simulator import RobotState, Simulator
from antpath.sim.world import WorldGeometry, merge_cells, world_geometry

__all__ = [
    "ConfigError",
    "FaultConfig",
    "PoseSensor",
    "RobotConfig",
    "RobotState",
    "SensingConfig",
    "Simulator",
    "WorldGeometry",
    "duty_step",
    "encoder",
    "merge_cells",
    "wheel_forces",
    "world_geometry",
]
