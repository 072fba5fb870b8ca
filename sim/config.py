"""Robot and fault parameters: the ``[robot]`` and ``[faults]`` tables of a scenario."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RobotConfig:
    """Differential-drive robot parameters (SI units). Placeholder: extended by the sim work."""

    mass: float = 10.0  # [kg]


@dataclass(frozen=True)
class FaultConfig:
    """Faults injected into the simulated world. Placeholder: extended by the sim work."""
