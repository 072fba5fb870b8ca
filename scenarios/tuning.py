"""``antpath tune``: the wheel-PI design next to a wheel-speed step measured on the pymunk robot.

The measured step: the robot drives straight in an empty world with both wheel set-points at
``BASE_SPEED`` until steady, then both set-points step up by ``STEP_SPEED`` (rim speeds,
m/s); the mean wheel speed is sampled at every physics step for ``HORIZON`` seconds. Starting
from a moving robot keeps rolling resistance constant across the step (the integrator has
already absorbed it), so the linear design and the measurement see the same loop. Both use
python-control's ``step_info`` (rise 10-90 %, settling 2 %, overshoot).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from controller.design import predict, step_figures
from controller.pid import C_SP_L, C_SP_R
from scenarios.closed_loop import motor_model, pi_drive_step, wheel_gains
from scenarios.loader import Scenario
from sim import FaultConfig, Simulator, world_geometry

BASE_SPEED = 0.5  # [m/s] rim speed before the step
STEP_SPEED = 0.1  # [m/s] size of the step (small enough not to saturate duty or torque)
SETTLE = 2.0  # [s] run-in before the step
HORIZON = 1.0  # [s] recorded after the step

FIGURES = ("rise_time_s", "settling_time_s", "overshoot_pct")


def measure_step(scenario: Scenario) -> dict[str, Any]:
    """Step response of the wheel loop on the simulated robot (see the module docstring)."""
    robot = scenario.robot
    gains = wheel_gains(robot, scenario.controller)
    length = 2.0 * (SETTLE + HORIZON) * (BASE_SPEED + STEP_SPEED) + 10.0
    geom = world_geometry(1.0, (0.0, 0.0), (11, math.ceil(length)), np.zeros((0, 2)), 0.0, None)
    sim = Simulator(robot, geom, FaultConfig(), (2.0, 5.0, 0.0))
    cbuf = gains.buffer()
    w0 = BASE_SPEED / robot.wheel_radius
    w1 = (BASE_SPEED + STEP_SPEED) / robot.wheel_radius
    cbuf[C_SP_L] = cbuf[C_SP_R] = w0
    sim.run_kernel(round(SETTLE / robot.dt), pi_drive_step, cbuf)
    y0 = float(np.mean(sim.wheel_speeds()))
    cbuf[C_SP_L] = cbuf[C_SP_R] = w1
    n = round(HORIZON / robot.dt) + 1
    y = np.empty(n)
    y[0] = y0
    peak_torque = 0.0
    for i in range(1, n):
        sim.run_kernel(1, pi_drive_step, cbuf)
        y[i] = float(np.mean(sim.wheel_speeds()))
        s = sim.state()
        peak_torque = max(peak_torque, abs(s.torque_left), abs(s.torque_right))
    t = np.arange(n) * robot.dt
    out = step_figures(t, y, y0, w1)
    out.update({"t": t, "y": (y - y0) / (w1 - y0), "peak_torque_nm": peak_torque})
    return out


def tune_report(scenario: Scenario) -> dict[str, Any]:
    """The design and the measured step, side by side.

    Returns
    -------
    dict
        ``plant``, ``kp``, ``ki``, ``gain_margin_db``, ``phase_margin_deg``,
        ``crossover_rad_s``, ``step_rad_s``, ``predicted`` and ``measured`` (each with
        ``rise_time_s``, ``settling_time_s``, ``overshoot_pct``), and ``deviation_pct``
        (measured vs predicted, per figure; overshoot in percentage points).
    """
    robot = scenario.robot
    model = motor_model(robot)
    gains = wheel_gains(robot, scenario.controller)
    pred = predict(model, gains, horizon=HORIZON)
    meas = measure_step(scenario)
    dev = {}
    for k in FIGURES:
        p, m = pred[k], meas[k]
        if k == "overshoot_pct":
            dev[k] = m - p
        else:
            dev[k] = 100.0 * (m - p) / p if p > 0 else math.nan
    return {
        "plant": pred["plant"],
        "kp": gains.kp,
        "ki": gains.ki,
        "gain_margin_db": pred["gain_margin_db"],
        "phase_margin_deg": pred["phase_margin_deg"],
        "crossover_rad_s": pred["crossover_rad_s"],
        "step_rad_s": STEP_SPEED / robot.wheel_radius,
        "predicted": {k: pred[k] for k in FIGURES},
        "measured": {k: meas[k] for k in FIGURES},
        "deviation_pct": dev,
        "peak_torque_nm": meas["peak_torque_nm"],
    }


def format_tune(report: dict[str, Any]) -> str:
    """A plain-text table of :func:`tune_report`."""
    r = report
    lines = [
        f"plant G(s) (duty -> wheel rad/s): {r['plant']}",
        f"PI: kp = {r['kp']:.4g} duty s/rad, ki = {r['ki']:.4g} duty/rad  "
        f"(C(z) = kp + ki Ts / (z - 1))",
        f"gain margin {r['gain_margin_db']:.1f} dB, phase margin {r['phase_margin_deg']:.1f} deg, "
        f"crossover {r['crossover_rad_s']:.1f} rad/s",
        f"step: +{r['step_rad_s']:.3g} rad/s on both wheels of the pymunk robot "
        f"(peak torque {r['peak_torque_nm']:.2f} N m)",
        "",
        f"{'figure':<18}{'predicted':>12}{'measured':>12}{'deviation':>12}",
    ]
    names = {
        "rise_time_s": ("rise time", "s"),
        "settling_time_s": ("settling time", "s"),
        "overshoot_pct": ("overshoot", "%"),
    }
    for k in FIGURES:
        label, unit = names[k]
        dev = r["deviation_pct"][k]
        dev_s = f"{dev:+.1f} pt" if k == "overshoot_pct" else f"{dev:+.1f} %"
        lines.append(
            f"{label + ' [' + unit + ']':<18}{r['predicted'][k]:>12.4g}{r['measured'][k]:>12.4g}"
            f"{dev_s:>12}"
        )
    return "\n".join(lines)
