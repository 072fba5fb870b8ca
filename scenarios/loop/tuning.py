"""``antpath tune``: the wheel-PI design next to a wheel-speed step measured on the pymunk robot.

The measured step: the robot drives straight in an empty world with both wheel set-points at
``BASE_SPEED`` until steady, then both set-points step up by ``STEP_SPEED`` (rim speeds,
m/s); the mean wheel speed is sampled at every physics step for ``HORIZON`` seconds. Starting
from a moving robot keeps rolling resistance constant across the step (the integrator has
already absorbed it), so the linear design and the measurement see the same loop. Both use
python-control's ``step_info`` (rise 10-90 %, settling 2 %, overshoot).

A second step, turning in place (set-points ``-w`` and ``+w``, half their difference
measured), checks the design where its model is not exact: the design lumps half the
chassis mass on each wheel, while a turn loads the wheels with the yaw inertia instead.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from antpath.controller.design import predict, step_figures
from antpath.scenarios.config.loader import Scenario
from antpath.scenarios.errors import ScenarioError
from antpath.scenarios.loop.closed_loop import WheelDrive, motor_model, wheel_gains
from antpath.sim import FaultConfig, world_geometry

BASE_SPEED = 0.5  # [m/s] rim speed before the step
STEP_SPEED = 0.1  # [m/s] size of the step (small enough not to saturate duty or torque)
SETTLE = 2.0  # [s] run-in before the step
HORIZON = 1.0  # [s] recorded after the step

FIGURES = ("rise_time_s", "settling_time_s", "overshoot_pct")


def measure_step(scenario: Scenario, turn: bool = False) -> dict[str, Any]:
    """Step response of the wheel loop on the simulated robot (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        Supplies ``[robot]`` and ``[controller]`` (gains).
    turn : bool
        Step the wheels in opposite directions (turn in place) instead of driving straight.

    Returns
    -------
    dict
        ``rise_time_s``, ``settling_time_s``, ``overshoot_pct``, the normalised step ``t`` /
        ``y`` and ``peak_torque_nm``.
    """
    robot = scenario.robot
    gains = wheel_gains(robot, scenario.controller)
    length = 2.0 * (SETTLE + HORIZON) * (BASE_SPEED + STEP_SPEED) + 10.0
    geom = world_geometry(1.0, (0.0, 0.0), (11, math.ceil(length)), np.zeros((0, 2)), 0.0, None)
    wheels = WheelDrive(robot, geom, FaultConfig(), (2.0, 5.0, 0.0), gains)
    sim = wheels.sim
    w0 = BASE_SPEED / robot.wheel_radius
    w1 = (BASE_SPEED + STEP_SPEED) / robot.wheel_radius
    sign = -1.0 if turn else 1.0

    def speed() -> float:  # mean rim-speed magnitude over the two wheels, rad/s
        wl, wr = sim.wheel_speeds()
        return 0.5 * (sign * wl + wr)

    wheels.set_setpoints(sign * w0, w0)
    wheels.run(round(SETTLE / robot.dt))
    y0 = speed()
    wheels.set_setpoints(sign * w1, w1)
    n = round(HORIZON / robot.dt) + 1
    y = np.empty(n)
    y[0] = y0
    peak_torque = 0.0
    for i in range(1, n):
        wheels.run(1)
        y[i] = speed()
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
        (measured vs predicted, per figure; overshoot in percentage points); the same for
        the turn-in-place step as ``measured_turn`` and ``deviation_turn_pct``.
    """
    robot = scenario.robot
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            model = motor_model(robot)
            gains = wheel_gains(robot, scenario.controller)
            pred = predict(model, gains, horizon=HORIZON)
            meas = measure_step(scenario)
            turn = measure_step(scenario, turn=True)
    except (IndexError, ValueError, ArithmeticError) as exc:
        # python-control's step_info fails on a response that never rises to 90 %
        raise ScenarioError(
            str(scenario.source),
            "robot",
            f"the wheel loop of this robot cannot be measured: its step response does not "
            f"rise and settle within the {HORIZON:g} s horizon ({type(exc).__name__}); check "
            "robot.mass, robot.stall_torque, robot.torque_limit and robot.motor_lag",
        ) from None
    bad = [k for k in FIGURES if not math.isfinite(pred[k]) or not math.isfinite(meas[k])]
    if bad or not all(math.isfinite(v) for v in (gains.kp, gains.ki)):
        raise ScenarioError(
            str(scenario.source),
            "robot",
            f"the wheel loop of this robot does not settle ({', '.join(bad) or 'gains'} not "
            f"finite); check robot.physics_rate, robot.mass and the controller.wheel_kp/ki",
        )

    def deviation(m: dict[str, Any]) -> dict[str, float]:
        dev = {}
        for k in FIGURES:
            if k == "overshoot_pct":
                dev[k] = m[k] - pred[k]
            else:
                dev[k] = 100.0 * (m[k] - pred[k]) / pred[k] if pred[k] > 0 else math.nan
        return dev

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
        "deviation_pct": deviation(meas),
        "measured_turn": {k: turn[k] for k in FIGURES},
        "deviation_turn_pct": deviation(turn),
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
        f"step: +{r['step_rad_s']:.3g} rad/s on the wheels of the pymunk robot "
        f"(peak torque {r['peak_torque_nm']:.2f} N m)",
        "",
        f"{'figure':<18}{'predicted':>12}{'straight':>12}{'deviation':>12}"
        f"{'turning':>12}{'deviation':>12}",
    ]
    names = {
        "rise_time_s": ("rise time", "s"),
        "settling_time_s": ("settling time", "s"),
        "overshoot_pct": ("overshoot", "%"),
    }
    for k in FIGURES:
        label, unit = names[k]
        row = f"{label + ' [' + unit + ']':<18}{r['predicted'][k]:>12.4g}"
        for meas, dev in (("measured", "deviation_pct"), ("measured_turn", "deviation_turn_pct")):
            d = r[dev][k]
            d_s = f"{d:+.1f} pt" if k == "overshoot_pct" else f"{d:+.1f} %"
            row += f"{r[meas][k]:>12.4g}{d_s:>12}"
        lines.append(row)
    lines.append("straight: both wheels step together (the design's model); turning: in place")
    return "\n".join(lines)
