"""Linearisation and loop-margin tools against known answers."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from aircraft.b747_params import B747Params
from aircraft.trim import trim_reduced
from ftac.linear_analysis import discretise_zoh, linearise_plant, loop_margins


def third_order(w, k):
    s = 1j * w
    return k / (s * (s + 1.0) * (s + 2.0))


def test_margins_of_a_third_order_loop():
    # L = K / (s (s+1) (s+2)): phase -180 deg at w = sqrt(2), where |L| = K / 6.
    k = 2.0
    w = np.logspace(-2, 2, 4000)
    m = loop_margins(w, third_order(w, k))
    assert m.phase_crossover_radps == pytest.approx(math.sqrt(2.0), rel=1e-3)
    assert m.gain_margin_db == pytest.approx(20 * math.log10(6.0 / k), abs=1e-2)
    wc = brentq(lambda x: abs(third_order(x, k)) - 1.0, 0.1, 1.4)
    pm = 180.0 + math.degrees(np.angle(third_order(wc, k)))
    assert m.gain_crossover_radps == pytest.approx(wc, rel=1e-3)
    assert m.phase_margin_deg == pytest.approx(pm, abs=0.05)
    assert math.isinf(m.gain_reduction_margin_db)


def test_unstable_loop_has_negative_phase_margin_distance_and_gain_above_one():
    # K = 12 doubles past the critical gain 6: the phase crossover has |L| = 2.
    w = np.logspace(-2, 2, 4000)
    m = loop_margins(w, third_order(w, 12.0))
    assert m.gain_reduction_margin_db == pytest.approx(-20 * math.log10(2.0), abs=1e-2)
    assert math.isinf(m.gain_margin_db)


def test_zoh_of_a_first_order_system():
    a, b, dt = np.array([[-2.0]]), np.array([[3.0]]), 0.1
    ad, bd = discretise_zoh(a, b, dt)
    assert ad[0, 0] == pytest.approx(math.exp(-0.2))
    assert bd[0, 0] == pytest.approx((1.0 - math.exp(-0.2)) / 2.0 * 3.0)


def test_plant_has_747_short_period_and_phugoid():
    params = B747Params()
    trim = trim_reduced(params, 7000.0, 230.0)
    a, b = linearise_plant(trim, params)
    ev = np.linalg.eigvals(a)
    osc = sorted((e for e in ev if e.imag > 0), key=lambda e: abs(e))
    phugoid, short = osc[0], osc[-1]
    # Short period about 1-2 rad/s, damped; phugoid period of order 100 s, lightly damped.
    assert 1.0 < abs(short) < 2.5 and -short.real / abs(short) > 0.2
    assert 50.0 < 2 * math.pi / phugoid.imag < 200.0
    assert 0.0 < -phugoid.real / abs(phugoid) < 0.15
    # Signs: trailing-edge-down surfaces pitch nose-down; thrust accelerates.
    assert b[2, 0] < 0.0 and b[2, 2] < 0.0 and b[0, 3] > 0.0
