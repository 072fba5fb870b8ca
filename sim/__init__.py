"""Top-down pymunk simulation of a differential-drive robot among posts, boxes and walls.

Public API: :class:`RobotConfig`, :class:`FaultConfig`, :class:`Simulator`,
:class:`RobotState`, :func:`world_geometry`, :class:`WorldGeometry`, :func:`merge_cells`,
the step-kernel parts for :meth:`Simulator.run_kernel` (:func:`duty_step`, :func:`encoder`,
:func:`wheel_forces`), the pose sensor (:class:`SensingConfig`, :class:`PoseSensor`) and
:class:`ConfigError`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.sim.config import FaultConfig, RobotConfig
    from antpath.sim.drive import duty_step, encoder, wheel_forces
    from antpath.sim.errors import ConfigError
    from antpath.sim.sensing import PoseSensor, SensingConfig
    from antpath.sim.simulator import Contact, RobotState, Simulator
    from antpath.sim.world import WorldGeometry, merge_cells, world_geometry

__all__ = [
    "ConfigError",
    "Contact",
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

# Each name is imported from its submodule on first use (see antpath._lazy): importing the
# package loads no numba, pymunk or python-control.
_WHERE = {
    "ConfigError": "errors",
    "Contact": "simulator",
    "FaultConfig": "config",
    "PoseSensor": "sensing",
    "RobotConfig": "config",
    "RobotState": "simulator",
    "SensingConfig": "sensing",
    "Simulator": "simulator",
    "WorldGeometry": "world",
    "duty_step": "drive",
    "encoder": "drive",
    "merge_cells": "world",
    "wheel_forces": "drive",
    "world_geometry": "world",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
