"""Controller parameters: the ``[controller]`` table of a scenario."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ControllerConfig:
    """Pure pursuit + wheel PID parameters. Placeholder: extended by the controller work."""

    cruise_speed: float = 1.0  # [m/s]
