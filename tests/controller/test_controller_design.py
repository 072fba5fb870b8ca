"""Wheel-PI design and the PI kernel against the python-control prediction."""

from __future__ import annotations

import numpy as np
import pytest

from antpath.controller.design import MotorModel, design_pi, pi_tf, predict, step_figures
from antpath.controller.pid import C_I_L, C_SP_L, C_SP_R, PIGains, pi_step

MODEL = MotorModel(stall_torque=4.0, no_load_speed=18.75, lag=0.01, inertia=0.032, ts=1 / 240)


def test_design_meets_the_margins_of_issue_3() -> None:
    gains = design_pi(MODEL, 70.0)
    r = predict(MODEL, gains)
    assert r["phase_margin_deg"] == pytest.approx(70.0, abs=0.5)
    assert r["overshoot_pct"] <= 5.0
    assert 0.0 < r["rise_time_s"] < r["settling_time_s"] < 0.5
    assert gains.ki / gains.kp == pytest.approx(1.0 / 0.1388, rel=0.05)  # slow pole cancelled


def test_lower_phase_margin_means_higher_gain_and_more_overshoot() -> None:
    lo, hi = predict(MODEL, design_pi(MODEL, 50.0)), predict(MODEL, design_pi(MODEL, 75.0))
    assert lo["kp"] > hi["kp"] and lo["overshoot_pct"] > hi["overshoot_pct"]


def simulate_discrete_plant(gains: PIGains, n: int, target: float) -> np.ndarray:
    """The PI kernel on the plant model of MotorModel.discrete_plant, stepped by hand."""
    a = 1.0 - np.exp(-MODEL.ts / MODEL.lag)
    c = gains.buffer()
    c[C_SP_L] = c[C_SP_R] = target
    w, torque, out = 0.0, 0.0, [0.0]
    for _ in range(n - 1):
        u, _ = pi_step(c, w, w)
        torque += a * (MODEL.stall_torque * (u - w / MODEL.no_load_speed) - torque)
        w += MODEL.ts / MODEL.inertia * torque
        out.append(w)
    return np.array(out)


def test_pi_kernel_step_matches_the_python_control_prediction() -> None:
    gains = design_pi(MODEL, 70.0)
    r = predict(MODEL, gains, horizon=1.0)
    y = simulate_discrete_plant(gains, len(r["t"]), 1.0)
    np.testing.assert_allclose(y, r["y"], atol=1e-9)
    got = step_figures(r["t"], y, 0.0, 1.0)
    assert got["rise_time_s"] == pytest.approx(r["rise_time_s"])
    assert got["overshoot_pct"] == pytest.approx(r["overshoot_pct"], abs=1e-6)


def test_anti_windup_holds_the_integrator_in_saturation() -> None:
    c = PIGains(kp=0.2, ki=2.0, ts=0.01).buffer()
    c[C_SP_L] = c[C_SP_R] = 100.0
    for _ in range(1000):
        u, _ = pi_step(c, 0.0, 0.0)
    assert u == 1.0 and c[C_I_L] <= 1.0
    c[C_SP_L] = c[C_SP_R] = 0.0
    u, _ = pi_step(c, 0.0, 0.0)
    assert u <= 1.0  # unwinds at once instead of staying saturated for seconds
    for _ in range(100):
        u, _ = pi_step(c, 0.0, 0.0)
    assert u < 1.0


def test_gain_margin_is_the_nyquist_crossover_worked_by_hand() -> None:
    # The sampled loop reaches -180 degrees only at z = -1 (the Nyquist frequency); there the
    # gain margin is 1 / |C(-1) P(-1)|. python-control alone reports a spurious crossover at
    # 0 rad/s (the integrator), about -140 dB.
    gains = design_pi(MODEL, 70.0)
    loop = pi_tf(gains) * MODEL.discrete_plant()
    by_hand = 1.0 / abs(complex(loop(-1.0)))
    r = predict(MODEL, gains)
    assert r["gain_margin_db"] == pytest.approx(20.0 * np.log10(by_hand), abs=1e-6)
    assert r["gain_margin_db"] > 6.0
