"""Path tracking: regulated pure pursuit, the wheel PI and its design, tracking metrics.

Public API: :class:`ControllerConfig`, :class:`TrackPath`, :func:`pursue`,
:func:`pursuit_params`, :func:`tracker_state`, :func:`curvature`, :func:`wheel_setpoints`,
:class:`PIGains`, :func:`pi_step`, :class:`MotorModel`, :func:`design_pi`, :func:`predict`,
:func:`step_figures`, :class:`TrackingMetrics`, :func:`tracking_metrics`,
:func:`cross_track` and :class:`ConfigError`. Never imports pymunk or :mod:`sim`.
"""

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
