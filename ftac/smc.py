"""The multivariable sliding-mode fault-tolerant law of the paper (Eqs. 51-52), one core for all
bound estimators.

Tracked vector ``x = [q, V]`` (Eq. 18), with the pitch-rate demand from the outer attitude loop
(:class:`ftac.pitch_loop.PitchLoop`), so ``x_d = [q_d, V_d]``.

**Scaling.** ``e = x - x_d`` mixes rad/s and m/s, so norms of it mean nothing. Everything in the
law is written in scaled coordinates ``x_s = D x`` with ``D = diag(1/q_scale, 1/V_scale)``;
the defaults ``q_scale = 1 deg/s`` and ``V_scale = 1 m/s`` make the scaled error "q in deg/s,
V in m/s". ``mu``, ``eta``, ``rho1``, ``S`` and the dead zone are in these scaled units
(``eta = 2`` is 2 deg/s^2 of pitch acceleration, or 2 m/s^2 along the flight path).
Allocation is unchanged by row scaling.

**Manifold and law.** With ``e_s = D (x - x_d)``::

    S = e_s + mu * I,        dI/dt = ||e_s||^(r-1) e_s                    (Eq. 51)
    F = D f0 - D x_d_dot + mu ||e_s||^(r-1) e_s
    v = -[F + (rho1_hat + rho2_hat ||F|| + eta) * S / (||S|| + delta)]    (Eq. 52)
    u = allocation of (D g0) u = v                                       (ftac.allocation)

``f0``, ``g0`` come from the nominal model (:func:`aircraft.reduced_model.control_affine_scalar`)
at the measured state. ``||e||^(r-1) e`` is continuous at 0 for 0 < r < 1 and is taken as 0
there. The integral starts at ``-e_s(0) / mu`` so that ``S(0) = 0`` (sliding from the first
sample); it is held while an actuator is at a position limit (``anti_windup``), because the
paper's law assumes none. ``delta = 0`` is the paper's unit-vector law; ``delta > 0`` is a
boundary layer (inside it, a linear gain ``K / delta`` on ``S``). The default is the paper's
law; at 100 Hz its discrete switching shows as chatter of about ``K * dt`` in ``S`` and of
``K`` in the virtual control, which the ideal actuators pass through. It is kept as the default
because it tracks best under the paper's Scenario I; a fixed ``delta`` smooths the fault-free
case, but once ``rho1_hat`` has grown the linear gain ``K / delta`` exceeds the sampling limit
``2 / dt`` and the chatter returns, and ``sample_layer`` (``delta + K dt``) removes the chatter
at the cost of holding ``||S||`` near ``dt`` times the disturbance, above the dead zone, so the
adaptive gains climb to their bounds.

**Bound estimators** (``ftac.estimators``) supply ``rho1_hat`` and ``rho2_hat`` from the scaled
tracking error ``e_s`` (the SCFNN inputs ``z = y = e_s``) and adapt while ``||S||`` exceeds the
dead zone.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np

from aircraft.b747_params import B747Params
from aircraft.errors import FtacError
from aircraft.reduced_model import control_affine_scalar, pack_params
from aircraft.trim_point import TrimPoint
from ftac.allocation import Allocator, controller_limits, weights_from_limits
from ftac.controller import DIAGNOSTIC_NAMES, Command, Measurement
from ftac.pitch_loop import PitchLoop

__all__ = ["BoundEstimator", "SlidingModeController"]

_RAD2DEG = 180.0 / math.pi


class BoundEstimator(Protocol):
    """What the SMC core needs from a bound estimator (see ``ftac.estimators``)."""

    name: str

    def reset(self, dt_s: float) -> None:
        """Forget everything learned."""
        ...

    def estimate(self, e0: float, e1: float) -> tuple[float, float]:
        """``(rho1_hat, rho2_hat)`` for the scaled tracking error ``(e0, e1)``."""
        ...

    def adapt(self, active: bool, f_norm: float, eta: float, dt_s: float) -> None:
        """One step of the adaptive laws after :meth:`estimate` (``active``: outside dead zone)."""
        ...

    def n_rules(self) -> tuple[int, int]:
        """Rules in the rho_1 and rho_2 estimators (0 where not applicable)."""
        ...


class SlidingModeController:
    """Multivariable SMC with a pluggable bound estimator (implements ``Controller``).

    Parameters
    ----------
    dt_s : float
        Control period, s.
    estimator : BoundEstimator
        Source of ``rho1_hat``, ``rho2_hat``; owned by this controller (reset with it).
    params : B747Params, optional
        Nominal design model (default nominal).
    mu : float
        Manifold gain (paper: 15), scaled units.
    eta : float
        Reaching gain (paper: 2), scaled acceleration units.
    r : float
        Exponent in (0, 1] of Eq. 51 (paper: 0 < r < 1, value not given; 1 = linear). Default
        0.75: near ``e = 0`` the term ``mu ||e||^(r-1) e`` has a discrete-time gain
        ``mu dt ||e||^(r-1)`` that exceeds 2 for ``||e|| < (mu dt / 2)^(1/(1-r))``, a limit cycle
        of 6e-3 scaled units at r = 0.5 (measured: 56 deg/s of elevator total variation per
        second, fault-free, with a 0.1 boundary layer) and 3e-5 at r = 0.75 (0.4 deg/s).
    boundary_layer : float
        ``delta`` >= 0 in scaled units (0 = the paper's law).
    dead_zone : float
        Adaptation runs only while ``||S||`` exceeds this, scaled units.
    k_theta_per_s : float
        Outer attitude-loop gain, 1/s.
    q_scale_degps, airspeed_scale_mps : float
        One scaled unit of pitch rate (deg/s) and airspeed (m/s).
    anti_windup : bool
        Hold the manifold integral while any actuator is clipped.
    sample_layer : bool
        Widen the boundary layer by ``K * dt`` (``K`` the switching gain), so the switching term
        never asks for more than cancelling ``S`` within one sample.
    name : str
        Controller name (as registered).
    """

    def __init__(
        self,
        dt_s: float,
        estimator: BoundEstimator,
        *,
        params: B747Params | None = None,
        mu: float = 15.0,
        eta: float = 2.0,
        r: float = 0.75,
        boundary_layer: float = 0.0,
        dead_zone: float = 0.05,
        k_theta_per_s: float = 2.0,
        q_scale_degps: float = 1.0,
        airspeed_scale_mps: float = 1.0,
        anti_windup: bool = True,
        sample_layer: bool = False,
        name: str = "smc",
    ) -> None:
        self.name = name
        self.dt_s = float(dt_s)
        self.estimator = estimator
        self.params = B747Params() if params is None else params
        self.mu = float(mu)
        self.eta = float(eta)
        self.r = float(r)
        self.boundary_layer = float(boundary_layer)
        self.dead_zone = float(dead_zone)
        self.k_theta_per_s = float(k_theta_per_s)
        self.q_scale_degps = float(q_scale_degps)
        self.airspeed_scale_mps = float(airspeed_scale_mps)
        self.anti_windup = bool(anti_windup)
        self.sample_layer = bool(sample_layer)
        self._validate()

    def _validate(self) -> None:
        where = f"controller {self.name}"
        if not (math.isfinite(self.dt_s) and self.dt_s > 0.0):
            raise FtacError(f"{where}: dt_s must be > 0, got {self.dt_s!r}")
        if not isinstance(self.params, B747Params):
            kind = type(self.params).__name__
            raise FtacError(f"{where}: option params must be a B747Params, got {kind}")
        checks = (
            ("mu", self.mu > 0.0, "must be > 0"),
            ("eta", self.eta > 0.0, "must be > 0"),
            ("r", 0.0 < self.r <= 1.0, "must be in (0, 1]"),
            ("boundary_layer", self.boundary_layer >= 0.0, "must be >= 0"),
            ("dead_zone", self.dead_zone >= 0.0, "must be >= 0"),
            ("k_theta_per_s", self.k_theta_per_s > 0.0, "must be > 0"),
            ("q_scale_degps", self.q_scale_degps > 0.0, "must be > 0"),
            ("airspeed_scale_mps", self.airspeed_scale_mps > 0.0, "must be > 0"),
        )
        for field, ok, reason in checks:
            value = getattr(self, field)
            if not (ok and math.isfinite(value)):
                raise FtacError(f"{where}: option {field} {reason}, got {value!r}")

    # -- Controller protocol ----------------------------------------------------------------
    def reset(self, trim: TrimPoint, t0_s: float = 0.0) -> None:
        """Forget everything learned; allocate about ``trim``'s controls."""
        self.pitch_loop_ = PitchLoop(self.k_theta_per_s)
        lower, upper = controller_limits()
        self.allocator_ = Allocator(weights_from_limits(lower, upper), lower, upper)
        self.u_trim_ = [float(x) for x in trim.controls]
        self.u_last_ = list(self.u_trim_)
        self.packed_params_ = pack_params(self.params)
        self.scale_q_ = _RAD2DEG / self.q_scale_degps  # rad/s -> scaled
        self.scale_v_ = 1.0 / self.airspeed_scale_mps  # m/s -> scaled
        self.integral_ = [0.0, 0.0]
        self.started_ = False
        self.t0_s_ = float(t0_s)
        self.estimator.reset(self.dt_s)
        self.rho1_hat_ = 0.0
        self.rho2_hat_ = 0.0
        self.s_ = (0.0, 0.0)
        self.s_norm_ = 0.0
        self.q_cmd_radps_ = 0.0
        self.f_norm_ = 0.0

    def step(self, t_s: float, measurement: Measurement, command: Command) -> np.ndarray:
        """Actuator commands, shape (4,): ``[elevator_inner deg, elevator_outer deg,
        stabilizer deg, thrust N per engine]``."""
        m = measurement
        mu = self.mu
        dq = self.scale_q_
        dv = self.scale_v_
        q_d, q_d_dot = self.pitch_loop_.q_command(m.theta_rad, m.q_radps, command)
        self.q_cmd_radps_ = q_d
        e0 = dq * (m.q_radps - q_d)
        e1 = dv * (m.airspeed_mps - command.airspeed_mps)

        ne = math.hypot(e0, e1)
        if ne > 1e-12:
            p = ne ** (self.r - 1.0)
            pe0 = p * e0
            pe1 = p * e1
        else:
            pe0 = pe1 = 0.0
        integral = self.integral_
        if not self.started_:
            integral[0] = -e0 / mu
            integral[1] = -e1 / mu
            self.started_ = True
        s0 = e0 + mu * integral[0]
        s1 = e1 + mu * integral[1]

        (f_q, f_v, g_q_ie, g_q_oe, g_q_s, g_q_t, g_v_ie, g_v_oe, g_v_s, g_v_t) = (
            control_affine_scalar(
                m.airspeed_mps, m.alpha_rad, m.q_radps, m.theta_rad, m.altitude_m,
                self.packed_params_,
            )
        )  # fmt: skip
        f0 = dq * f_q - dq * q_d_dot + mu * pe0
        f1 = dv * f_v - dv * command.airspeed_dot_mps2 + mu * pe1
        f_norm = math.hypot(f0, f1)

        rho1, rho2 = self.estimator.estimate(e0, e1)
        gain = rho1 + rho2 * f_norm + self.eta
        s_norm = math.hypot(s0, s1)
        den = s_norm + self.boundary_layer
        if self.sample_layer:
            den += gain * self.dt_s
        if den > 0.0:
            k = gain / den
            v0 = -(f0 + k * s0)
            v1 = -(f1 + k * s1)
        else:
            v0 = -f0
            v1 = -f1
        row0 = [dq * g_q_ie, dq * g_q_oe, dq * g_q_s, dq * g_q_t]
        row1 = [dv * g_v_ie, dv * g_v_oe, dv * g_v_s, dv * g_v_t]
        try:
            u = self.allocator_.allocate(row0, row1, v0, v1, self.u_trim_)
        except FtacError:
            u = None
        if u is None or not all(map(math.isfinite, u)):
            # Outside the nominal model's domain (e.g. non-positive airspeed during a
            # departure): hold the last command rather than pass NaN to the actuators.
            u = self.u_last_
        else:
            self.u_last_ = u
        self.estimator.adapt(s_norm > self.dead_zone, f_norm, self.eta, self.dt_s)

        if not (self.anti_windup and self.allocator_.saturated_):
            integral[0] += self.dt_s * pe0
            integral[1] += self.dt_s * pe1

        self.rho1_hat_ = rho1
        self.rho2_hat_ = rho2
        self.s_ = (s0, s1)
        self.s_norm_ = s_norm
        self.f_norm_ = f_norm
        return np.array(u)

    def diagnostics(self) -> dict[str, float]:
        """Values of :data:`ftac.controller.DIAGNOSTIC_NAMES` after the last step."""
        n1, n2 = self.estimator.n_rules()
        values = (
            self.rho1_hat_,
            self.rho2_hat_,
            float(n1),
            float(n2),
            self.s_[0],
            self.s_[1],
            self.s_norm_,
            self.q_cmd_radps_,
        )
        return dict(zip(DIAGNOSTIC_NAMES, values, strict=True))

    def get_params(self) -> dict[str, Any]:
        """The constructor's plain parameters (the estimator's live on the estimator)."""
        return {
            "mu": self.mu,
            "eta": self.eta,
            "r": self.r,
            "boundary_layer": self.boundary_layer,
            "dead_zone": self.dead_zone,
            "k_theta_per_s": self.k_theta_per_s,
            "q_scale_degps": self.q_scale_degps,
            "airspeed_scale_mps": self.airspeed_scale_mps,
            "anti_windup": self.anti_windup,
            "sample_layer": self.sample_layer,
        }
