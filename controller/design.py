"""Wheel-speed PI design with python-control on the DC-motor model.

Plant, duty ``u`` to wheel speed ``w`` (rad/s) of one wheel carrying half the chassis mass
(``J = m r^2 / 2``, straight-line motion), a motor whose torque lags its steady value
``T_s (u - w / w0)`` by ``tau``::

    G(s) = T_s / (tau J s^2 + J s + T_s / w0)

discretised as the simulator integrates it (:meth:`MotorModel.discrete_plant`) at the physics
step ``Ts``. The PI
``C(z) = kp + ki Ts / (z - 1)`` places its zero on the slow (mechanical) pole,
``ki / kp = p_slow``, and ``kp`` is found by bisection so the loop has the requested phase
margin. Predicted figures come from the closed loop ``C G / (1 + C G)``.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass
from typing import Any

import control as ct
import numpy as np

from antpath.controller.pid import PIGains

#: Settling band of the step-response figures (python-control's default).
SETTLING_BAND = 0.02  # [-]


@dataclass(frozen=True)
class MotorModel:
    """Linear wheel model of :func:`design_pi`.

    Parameters
    ----------
    stall_torque : float
        Torque at full duty and zero speed, N m.
    no_load_speed : float
        Wheel speed at full duty and no load, rad/s.
    lag : float
        Torque lag time constant, s.
    inertia : float
        Inertia reflected to one wheel, kg m^2.
    ts : float
        Sample time (physics step), s.
    """

    stall_torque: float
    no_load_speed: float
    lag: float
    inertia: float
    ts: float

    def __post_init__(self) -> None:
        for name in ("stall_torque", "no_load_speed", "lag", "inertia", "ts"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"MotorModel.{name} must be > 0, got {v!r}")

    def plant(self) -> ct.TransferFunction:
        """Continuous plant ``G(s)``, rad/s per duty."""
        j, tau, ts_ = self.inertia, self.lag, self.stall_torque
        return ct.tf([ts_], [tau * j, j, ts_ / self.no_load_speed])

    def discrete_plant(self) -> ct.TransferFunction:
        """``G`` discretised the way the simulator integrates it, at ``ts``.

        The torque lag is advanced exactly over the step from the torque target at the start
        of the step (``a = 1 - exp(-ts / lag)``) and the speed by semi-implicit Euler (pymunk's
        integrator), with ``x_k = [w_k, T_(k-1)]``::

            T_k     = (1 - a) T_(k-1) + a T_s (u_k - w_k / w0)
            w_(k+1) = w_k + ts / J * T_k
        """
        a = 1.0 - math.exp(-self.ts / self.lag)
        c = self.ts / self.inertia
        g = a * self.stall_torque
        k = g / self.no_load_speed
        sys = ct.ss(
            [[1.0 - c * k, c * (1.0 - a)], [-k, 1.0 - a]],
            [[c * g], [g]],
            [[1.0, 0.0]],
            [[0.0]],
            self.ts,
        )
        return ct.ss2tf(sys)

    def zoh_plant(self) -> ct.TransferFunction:
        """``G`` with an ideal zero-order hold at ``ts`` (for comparison)."""
        return ct.sample_system(self.plant(), self.ts, method="zoh")


def pi_tf(gains: PIGains) -> ct.TransferFunction:
    """``C(z) = kp + ki Ts / (z - 1)`` as a discrete transfer function."""
    return ct.tf([gains.kp, gains.ki * gains.ts - gains.kp], [1.0, -1.0], gains.ts)


def _margin(loop: ct.TransferFunction) -> tuple[float, float, float, float]:
    """Gain margin, phase margin (deg), phase- and gain-crossover frequencies (rad/s).

    python-control reports a "phase crossover" at exactly 0 rad/s for a loop with an
    integrator (its response is unbounded there), which would read as a gain margin of
    about -140 dB; crossovers at 0 rad/s are therefore dropped. It also misses a crossover
    exactly at the Nyquist frequency (``z = -1``), which is checked here. A loop whose phase
    never reaches -180 degrees has an infinite gain margin.
    """
    with warnings.catch_warnings():  # python-control notes its fallback to the FRD method
        warnings.simplefilter("ignore", UserWarning)
        gms, pms, _, wgs, wcs, _ = ct.stability_margins(loop, returnall=True)
    real = [(float(g), float(w)) for g, w in zip(gms, wgs, strict=True) if w > 1e-9]
    if loop.dt:  # a sampled loop may reach -180 degrees exactly at the Nyquist frequency
        nyq = complex(loop(-1.0))
        if nyq.real < 0.0 and abs(nyq.imag) <= 1e-9 * abs(nyq):
            real.append((1.0 / abs(nyq), math.pi / float(loop.dt)))
    gm, wg = min(real) if real else (math.inf, math.nan)
    if len(pms) == 0:
        return gm, math.inf, wg, math.nan
    i = int(np.argmin(pms))
    return gm, float(pms[i]), wg, float(wcs[i])


def plant_text(model: MotorModel) -> str:
    """``G(s)`` written out, e.g. ``4 / (0.00032 s^2 + 0.032 s + 0.2133)``."""
    num = model.stall_torque
    a, b, c = model.lag * model.inertia, model.inertia, model.stall_torque / model.no_load_speed
    return f"{num:.4g} / ({a:.4g} s^2 + {b:.4g} s + {c:.4g})"


@functools.lru_cache(maxsize=64)
def design_pi(model: MotorModel, phase_margin: float = 60.0) -> PIGains:
    """PI gains with the requested phase margin (degrees); see the module docstring."""
    poles = np.sort(np.abs(np.real(ct.poles(model.plant()))))
    ratio = float(poles[0])  # ki / kp: cancel the slow pole
    gd = model.discrete_plant()
    lo, hi = 1e-4, 100.0
    for _ in range(24):  # phase margin falls as kp rises; 24 halvings: kp to 1e-5 relative
        kp = math.sqrt(lo * hi)
        _, pm, _, _ = _margin(pi_tf(PIGains(kp, kp * ratio, model.ts)) * gd)
        if not math.isfinite(pm) or pm > phase_margin:
            lo = kp
        else:
            hi = kp
    kp = lo
    return PIGains(kp=kp, ki=kp * ratio, ts=model.ts)


def predict(model: MotorModel, gains: PIGains, horizon: float = 1.0) -> dict[str, Any]:
    """Design figures of a PI on the model.

    Parameters
    ----------
    model : MotorModel
        The wheel plant (duty to wheel speed) at the physics step.
    gains : PIGains
        The discrete PI.
    horizon : float
        Length of the predicted unit step in seconds.

    Returns
    -------
    dict
        ``plant`` (str), ``kp``, ``ki``, ``gain_margin_db``, ``phase_margin_deg``,
        ``crossover_rad_s``, ``rise_time_s``, ``settling_time_s``, ``overshoot_pct`` and the
        predicted unit step ``t`` / ``y`` arrays.
    """
    gd = model.discrete_plant()
    loop = pi_tf(gains) * gd
    gm, pm, _, wc = _margin(loop)
    closed = ct.feedback(loop, 1)
    n = round(horizon / model.ts) + 1
    t = np.arange(n) * model.ts
    resp = ct.step_response(closed, T=t)
    y = np.asarray(resp.outputs).reshape(-1)
    info = ct.step_info(y, t, yfinal=1.0, SettlingTimeThreshold=SETTLING_BAND)
    return {
        "plant": plant_text(model),
        "kp": gains.kp,
        "ki": gains.ki,
        "gain_margin_db": 20.0 * math.log10(gm) if math.isfinite(gm) and gm > 0 else math.inf,
        "phase_margin_deg": float(pm),
        "crossover_rad_s": float(wc),
        "rise_time_s": float(info["RiseTime"]),
        "settling_time_s": float(info["SettlingTime"]),
        "overshoot_pct": float(info["Overshoot"]),
        "t": t,
        "y": y,
    }


def step_figures(t: np.ndarray, y: np.ndarray, y0: float, y1: float) -> dict[str, float]:
    """Rise (10-90 %), settling (2 %) time and overshoot of a measured step from y0 to y1.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times in seconds, starting at the step.
    y : numpy.ndarray
        Measured response (e.g. wheel speed in rad/s).
    y0, y1 : float
        Value before the step and its target.

    Returns
    -------
    dict
        ``rise_time_s``, ``settling_time_s`` (s) and ``overshoot_pct`` (% of the step).
    """
    yn = (np.asarray(y, dtype=float) - y0) / (y1 - y0)
    info = ct.step_info(
        yn, np.asarray(t, dtype=float) - t[0], yfinal=1.0, SettlingTimeThreshold=SETTLING_BAND
    )
    return {
        "rise_time_s": float(info["RiseTime"]),
        "settling_time_s": float(info["SettlingTime"]),
        "overshoot_pct": float(info["Overshoot"]),
    }
