"""The multivariable SMC core: known answers at trim, signs, the virtual control, guards."""

import math
from dataclasses import replace

import numpy as np
import pytest

from aircraft.b747_params import B747Params
from aircraft.errors import FtacError
from aircraft.reduced_model import Q, V, derivatives
from aircraft.trim import trim_reduced
from ftac.controller import Command, Measurement
from ftac.estimators import FixedBounds
from ftac.registry import make_controller
from ftac.smc import SlidingModeController, channel_saturated


@pytest.fixture(scope="module")
def trim():
    return trim_reduced(B747Params(), 7000.0, 230.0)


def _meas(trim, theta=None, q=0.0, v=None):
    return Measurement(
        0.0,
        trim.theta_rad if theta is None else theta,
        q,
        trim.airspeed_mps if v is None else v,
        trim.alpha_rad,
        trim.altitude_m,
        trim.controls,
    )


def _hold(trim):
    return Command(trim.theta_rad, 0.0, trim.airspeed_mps, 0.0)


@pytest.mark.parametrize("name", ["scfnn", "self_learning", "fls", "fixed_smc"])
def test_at_trim_commands_trim(name, trim):
    ctrl = make_controller(name, dt_s=0.01)
    ctrl.reset(trim)
    for _ in range(3):
        u = ctrl.step(0.0, _meas(trim), _hold(trim))
    np.testing.assert_allclose(u, trim.controls, rtol=1e-6, atol=1e-6)
    assert ctrl.diagnostics()["s_norm"] == pytest.approx(0.0, abs=1e-9)


def test_nose_up_demand_moves_surfaces_trailing_edge_up(trim):
    ctrl = make_controller("fixed_smc", dt_s=0.01)
    ctrl.reset(trim)
    ctrl.step(0.0, _meas(trim), _hold(trim))
    # theta below its command: the pitch loop asks for positive q, the surfaces go nose-up
    u = ctrl.step(0.01, _meas(trim, theta=trim.theta_rad - math.radians(1.0)), _hold(trim))
    assert ctrl.diagnostics()["q_cmd_radps"] > 0.0
    assert u[0] < trim.elevator_inner_deg and u[1] < trim.elevator_outer_deg
    assert u[2] < trim.stabilizer_deg


def test_low_speed_adds_thrust(trim):
    ctrl = make_controller("fixed_smc", dt_s=0.01)
    ctrl.reset(trim)
    ctrl.step(0.0, _meas(trim), _hold(trim))
    u = ctrl.step(0.01, _meas(trim, v=trim.airspeed_mps - 2.0), _hold(trim))
    assert u[3] > trim.thrust_n_per_engine


def test_on_the_manifold_the_nominal_model_follows_the_demand(trim):
    # With e = 0 and S = 0 the law is exact inversion: the nominal model then accelerates
    # exactly as the reference asks (q_dot = q_d_dot, V_dot = V_d_dot).
    params = B747Params()
    ctrl = SlidingModeController(0.01, FixedBounds(), params=params)
    ctrl.reset(trim)
    cmd = Command(trim.theta_rad, 0.0, trim.airspeed_mps, 0.05, theta_ddot_radps2=0.004)
    u = ctrl.step(0.0, _meas(trim), cmd)
    xdot = derivatives(trim.state, u, params)
    assert xdot[Q] == pytest.approx(0.004, rel=1e-6, abs=1e-9)
    assert xdot[V] == pytest.approx(0.05, rel=1e-6, abs=1e-9)


def test_sliding_variable_starts_at_zero_and_grows_with_error(trim):
    ctrl = make_controller("fixed_smc", dt_s=0.01)
    ctrl.reset(trim)
    ctrl.step(0.0, _meas(trim, q=0.01), _hold(trim))
    assert ctrl.diagnostics()["s_norm"] == pytest.approx(0.0, abs=1e-12)
    ctrl.step(0.01, _meas(trim, q=0.02), _hold(trim))
    d = ctrl.diagnostics()
    # one step later S_q = e_q(t1) - e_q(t0) + mu dt phi(e_q(t0)), in deg/s: positive
    assert d["s_q"] > 0.5 and d["s_v"] == pytest.approx(0.0, abs=1e-12)


def test_outside_the_model_domain_holds_the_last_command(trim):
    ctrl = make_controller("scfnn", dt_s=0.01)
    ctrl.reset(trim)
    u0 = ctrl.step(0.0, _meas(trim), _hold(trim))
    u1 = ctrl.step(0.01, _meas(trim, v=0.0), _hold(trim))
    np.testing.assert_array_equal(u1, u0)


@pytest.mark.parametrize(
    "options",
    [
        {"r": 0.0},
        {"r": 1.5},
        {"eta": 0.0},
        {"boundary_layer": -0.1},
        {"params": "b747"},
        {"layer_time_constant_s": -0.1},
    ],
)
def test_bad_core_options(options):
    with pytest.raises(FtacError, match="option"):
        make_controller("scfnn", dt_s=0.01, **options)


def test_bad_dt():
    with pytest.raises(FtacError, match="dt_s"):
        make_controller("fixed_smc", dt_s=0.0)


def test_trim_bias_is_zero_on_the_nominal_trim_and_large_on_a_jsbsim_like_trim(trim):
    ctrl = make_controller("fixed_smc", dt_s=0.01)
    ctrl.reset(trim)
    assert ctrl.trim_bias_ == pytest.approx((0.0, 0.0), abs=1e-9)
    # JSBSim's own trim at the same flight condition (alpha 2.44 deg, stabilizer -1.67 deg,
    # 50.8 kN per engine): the nominal model predicts a nose-up pitch acceleration there.
    alpha = math.radians(2.44)
    jsb = replace(trim, plant="jsbsim", alpha_rad=alpha, theta_rad=alpha, stabilizer_deg=-1.67,
                  thrust_n_per_engine=50.8e3)  # fmt: skip
    ctrl.reset(jsb)
    bias_q, bias_v = ctrl.trim_bias_
    assert 4.0 < math.degrees(bias_q) < 7.0
    assert abs(bias_v) < 0.2
    # with the bias removed, the controller holds the plant's own trim controls there
    u = ctrl.step(0.0, _meas(jsb), _hold(jsb))
    np.testing.assert_allclose(u, jsb.controls, rtol=1e-9, atol=1e-6)
    plain = make_controller("fixed_smc", dt_s=0.01, trim_referenced=False)
    plain.reset(jsb)
    # without it the law fights the predicted nose-up acceleration: surfaces trailing edge down
    u_plain = plain.step(0.0, _meas(jsb), _hold(jsb))
    assert u_plain[0] > 0.5 and u_plain[2] > jsb.stabilizer_deg + 0.5


def test_layer_time_constant_bounds_the_linear_gain(trim):
    # With a huge switching gain K the pitch demand for a small S stays near S / tau.
    tau = 0.25
    ctrl = make_controller("fixed_smc", dt_s=0.01, rho1_hat=1e4, boundary_layer=0.0,
                           layer_time_constant_s=tau)  # fmt: skip
    ctrl.reset(trim)
    ctrl.step(0.0, _meas(trim), _hold(trim))
    u = ctrl.step(0.01, _meas(trim, q=math.radians(0.01)), _hold(trim))
    s_q = ctrl.diagnostics()["s_q"]  # deg/s
    assert s_q > 0.0
    # elevator (both) and stabilizer effectiveness of the nominal model, deg/s^2 per deg
    g_elev, g_stab = 0.755, 3.35
    accel_degps2 = abs(2 * g_elev * u[0] + g_stab * (u[2] - trim.stabilizer_deg))
    assert accel_degps2 < 1.5 * s_q / tau + 1.0
    paper = make_controller("fixed_smc", dt_s=0.01, rho1_hat=1e4, boundary_layer=0.0,
                            layer_time_constant_s=0.0)  # fmt: skip
    paper.reset(trim)
    paper.step(0.0, _meas(trim), _hold(trim))
    u_paper = paper.step(0.01, _meas(trim, q=math.radians(0.01)), _hold(trim))
    assert u_paper[0] == pytest.approx(17.0) or u_paper[0] == pytest.approx(-20.0)


def test_only_actuators_that_matter_to_a_channel_count_for_its_anti_windup():
    lower = np.array([-20.0, -20.0, -12.0, 0.0])
    upper = np.array([17.0, 17.0, 3.0, 120e3])
    pitch_row = np.array([-0.755, -0.755, -3.35, 1.1e-5])  # deg/s^2 per deg and per N
    speed_row = np.array([0.0, 0.0, 0.0, 1.3e-5])
    thrust_at_stop = np.array([0.0, 0.0, -1.0, 120e3])
    assert not channel_saturated(pitch_row, thrust_at_stop, lower, upper, 0.1)
    assert channel_saturated(speed_row, thrust_at_stop, lower, upper, 0.1)
    elevator_at_stop = np.array([-20.0, 0.0, -1.0, 50e3])
    assert channel_saturated(pitch_row, elevator_at_stop, lower, upper, 0.1)
    assert not channel_saturated(speed_row, elevator_at_stop, lower, upper, 0.1)
