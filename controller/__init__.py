"""Path tracking: regulated pure pursuit, the wheel PI and its design, tracking metrics.

Public API: :class:`ControllerConfig`, :class:`TrackPath`, :func:`pursue`,
:func:`pursuit_params`, :func:`tracker_state`, :func:`curvature`, :func:`wheel_setpoints`,
:class:`PIGains`, :func:`pi_step`, :class:`MotorModel`, :func:`design_pi`, :func:`predict`,
:func:`step_figures`, :class:`TrackingMetrics`, :func:`tracking_metrics`,
:func:`cross_track` and :class:`ConfigError`. Never imports pymunk or :mod:`sim`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from antpath._lazy import lazy_exports

if TYPE_CHECKING:  # pragma: no cover
    from antpath.controller.config import ControllerConfig
    from antpath.controller.design import MotorModel, design_pi, predict, step_figures
    from antpath.controller.errors import ConfigError
    from antpath.controller.metrics import TrackingMetrics, cross_track, tracking_metrics
    from antpath.controller.pid import PIGains, pi_step
    from antpath.controller.pursuit import (
        TrackPath,
        curvature,
        pursue,
        pursuit_params,
        tracker_state,
        wheel_setpoints,
    )

__all__ = [
    "ConfigError",
    "ControllerConfig",
    "MotorModel",
    "PIGains",
    "TrackPath",
    "TrackingMetrics",
    "cross_track",
    "curvature",
    "design_pi",
    "pi_step",
    "predict",
    "pursue",
    "pursuit_params",
    "step_figures",
    "tracker_state",
    "tracking_metrics",
    "wheel_setpoints",
]

# Each name is imported from its submodule on first use (see antpath._lazy): importing the
# package loads no numba, pymunk or python-control.
_WHERE = {
    "ConfigError": "errors",
    "ControllerConfig": "config",
    "MotorModel": "design",
    "PIGains": "pid",
    "TrackPath": "pursuit",
    "TrackingMetrics": "metrics",
    "cross_track": "metrics",
    "curvature": "pursuit",
    "design_pi": "design",
    "pi_step": "pid",
    "predict": "design",
    "pursue": "pursuit",
    "pursuit_params": "pursuit",
    "step_figures": "design",
    "tracker_state": "pursuit",
    "tracking_metrics": "metrics",
    "wheel_setpoints": "pursuit",
}
__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
