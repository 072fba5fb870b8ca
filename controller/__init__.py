"""Path tracking: regulated pure pursuit, the wheel PI and its design, tracking metrics.

Public API: :class:`ControllerConfig`, :class:`PurePursuit` (``step(Pose) -> Command``) with
:class:`Pose`, :class:`Command` and the :class:`ReferencePath` it follows,
:func:`speed_profile`, :func:`curvature`, :func:`wheel_setpoints`, :class:`LatencyCompensator`,
:class:`PIGains`, :class:`WheelPI`, :func:`pi_step`, :class:`MotorModel`, :func:`design_pi`,
:func:`predict`, :func:`step_figures`, :class:`TrackingMetrics`, :func:`tracking_metrics`,
:func:`cross_track` and :class:`ConfigError`. Never imports pymunk, :mod:`sim` or
:mod:`planner`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.controller.compensation import LatencyCompensator
    from antpath.controller.config import ControllerConfig
    from antpath.controller.design import MotorModel, design_pi, predict, step_figures
    from antpath.controller.errors import ConfigError
    from antpath.controller.metrics import TrackingMetrics, cross_track, tracking_metrics
    from antpath.controller.pid import PIGains, WheelPI, pi_step
    from antpath.controller.pursuit import (
        Command,
        Pose,
        PurePursuit,
        ReferencePath,
        curvature,
        speed_profile,
        wheel_setpoints,
    )

__all__ = [
    "Command",
    "ConfigError",
    "ControllerConfig",
    "LatencyCompensator",
    "MotorModel",
    "PIGains",
    "Pose",
    "PurePursuit",
    "ReferencePath",
    "TrackingMetrics",
    "WheelPI",
    "cross_track",
    "curvature",
    "design_pi",
    "pi_step",
    "predict",
    "speed_profile",
    "step_figures",
    "tracking_metrics",
    "wheel_setpoints",
]

# Each name is imported from its submodule on first use (see antpath._lazy): importing the
# package loads no numba, pymunk or python-control.
_WHERE = {
    "Command": "pursuit",
    "ConfigError": "errors",
    "ControllerConfig": "config",
    "LatencyCompensator": "compensation",
    "MotorModel": "design",
    "PIGains": "pid",
    "Pose": "pursuit",
    "PurePursuit": "pursuit",
    "ReferencePath": "pursuit",
    "TrackingMetrics": "metrics",
    "WheelPI": "pid",
    "cross_track": "metrics",
    "curvature": "pursuit",
    "design_pi": "design",
    "pi_step": "pid",
    "predict": "design",
    "speed_profile": "pursuit",
    "step_figures": "design",
    "tracking_metrics": "metrics",
    "wheel_setpoints": "pursuit",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
