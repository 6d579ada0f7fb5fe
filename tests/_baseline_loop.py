"""A small fixed-step closed loop for the baseline-controller tests.

The nominal reduced model integrated with RK4 at the controller rate, ideal actuators (the
measured positions are the commands applied over the previous period), noiseless sensors, and
a second-order, critically damped command prefilter (``prefilter_radps``) on a pitch step.
"""

from __future__ import annotations

import math

import numpy as np

from aircraft.b747_params import B747Params
from aircraft.reduced_model import ALPHA, THETA, H, Q, V, derivatives
from aircraft.trim import trim_reduced
from ftac.controller import Command, Measurement
from ftac.filters import SecondOrderLowPass

__all__ = ["measurement", "rk4", "step_metrics", "step_response", "trim_7000_230"]


def trim_7000_230(params: B747Params | None = None):
    return trim_reduced(params or B747Params(), 7000.0, 230.0)


def rk4(x: np.ndarray, u: np.ndarray, params: B747Params, dt_s: float) -> np.ndarray:
    k1 = derivatives(x, u, params)
    k2 = derivatives(x + 0.5 * dt_s * k1, u, params)
    k3 = derivatives(x + 0.5 * dt_s * k2, u, params)
    k4 = derivatives(x + dt_s * k3, u, params)
    return x + dt_s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def hold(trim, **changes) -> Command:
    """A command holding ``trim``'s attitude and speed, with ``changes`` applied."""
    values = dict(
        theta_rad=trim.theta_rad,
        theta_dot_radps=0.0,
        airspeed_mps=trim.airspeed_mps,
        airspeed_dot_mps2=0.0,
        theta_ddot_radps2=0.0,
    )
    values.update(changes)
    return Command(**values)


def measurement(t_s: float, x: np.ndarray, positions: np.ndarray) -> Measurement:
    return Measurement(t_s, x[THETA], x[Q], x[V], x[ALPHA], x[H], np.array(positions, float))


def step_response(
    controller,
    *,
    duration_s: float = 30.0,
    step_deg: float = 2.0,
    step_time_s: float = 1.0,
    prefilter_radps: float = 1.5,
    params: B747Params | None = None,
) -> dict[str, np.ndarray]:
    """Run ``controller`` on a prefiltered pitch step; return time series (deg, m/s, N)."""
    params = params or B747Params()
    dt = controller.dt_s
    trim = trim_7000_230(params)
    controller.reset(trim, 0.0)
    prefilter = SecondOrderLowPass(prefilter_radps, 1.0, dt)
    fs = prefilter.steady_state(0.0)
    x = trim.state.copy()
    positions = trim.controls.copy()
    n = round(duration_s / dt)
    out = {k: np.empty(n) for k in ("t_s", "theta_deg", "theta_cmd_deg", "airspeed_mps")}
    out["u"] = np.empty((n, 4))
    for k in range(n):
        t = k * dt
        target = math.radians(step_deg) if t >= step_time_s else 0.0
        cmd = Command(
            theta_rad=trim.theta_rad + fs[0, 0],
            theta_dot_radps=fs[1, 0],
            airspeed_mps=trim.airspeed_mps,
            airspeed_dot_mps2=0.0,
            theta_ddot_radps2=float(prefilter.acceleration(fs, target)[0]),
        )
        u = controller.step(t, measurement(t, x, positions), cmd)
        out["t_s"][k] = t
        out["theta_deg"][k] = math.degrees(x[THETA] - trim.theta_rad)
        out["theta_cmd_deg"][k] = math.degrees(cmd.theta_rad - trim.theta_rad)
        out["airspeed_mps"][k] = x[V]
        out["u"][k] = u
        positions = np.asarray(u, dtype=float)
        x = rk4(x, positions, params, dt)
        fs = prefilter.step(fs, target)
    return out


def step_metrics(run: dict[str, np.ndarray], step_deg: float = 2.0, step_time_s: float = 1.0):
    """Overshoot (% of the step), 2 % settling time from the step (s), final error (deg)."""
    th = run["theta_deg"]
    overshoot = max(0.0, (th.max() - step_deg) / step_deg * 100.0)
    outside = np.nonzero(np.abs(th - step_deg) > 0.02 * step_deg)[0]
    settle = run["t_s"][outside[-1]] - step_time_s + (run["t_s"][1] - run["t_s"][0])
    return overshoot, settle, th[-1] - step_deg
