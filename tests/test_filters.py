"""Discrete second-order low-pass: exact ZOH samples, unit DC gain, rate estimate."""

import math

import numpy as np
import pytest

from aircraft.errors import FtacError
from ftac.filters import SecondOrderLowPass


def test_step_response_matches_the_continuous_solution_at_the_samples():
    # Critically damped: y(t) = 1 - (1 + wn t) exp(-wn t), y'(t) = wn^2 t exp(-wn t); a held
    # step is exactly what the ZOH discretisation assumes.
    wn, dt = 3.0, 0.02
    f = SecondOrderLowPass(wn, 1.0, dt)
    s = f.steady_state(0.0)
    for k in range(1, 200):
        s = f.step(s, 1.0)
        t = k * dt
        assert s[0, 0] == pytest.approx(1.0 - (1.0 + wn * t) * math.exp(-wn * t), abs=1e-12)
        assert s[1, 0] == pytest.approx(wn**2 * t * math.exp(-wn * t), abs=1e-12)


def test_rate_of_a_ramp_converges_to_its_slope_per_channel():
    f = SecondOrderLowPass(20.0, 0.8, 0.01)
    slopes = np.array([0.5, -2.0, 0.0])
    s = f.steady_state(np.zeros(3))
    for k in range(300):
        s = f.step(s, slopes * k * 0.01)
    # A sampled ramp is held as a staircase, whose sawtooth leaves a small periodic residue at
    # the sample instants (0.3 % here); the slope itself is recovered.
    np.testing.assert_allclose(s[1], slopes, rtol=5e-3, atol=1e-9)


def test_rest_stays_at_rest_and_acceleration_is_zero_there():
    f = SecondOrderLowPass(5.0, 0.7, 0.01)
    s = f.steady_state(np.array([1.5, -4.0]))
    np.testing.assert_allclose(f.step(s, [1.5, -4.0]), s, atol=1e-14)
    np.testing.assert_allclose(f.acceleration(s, [1.5, -4.0]), 0.0)


@pytest.mark.parametrize("field", ["natural_frequency_radps", "damping", "dt_s"])
def test_bad_parameters_are_user_errors(field):
    values = {"natural_frequency_radps": 5.0, "damping": 1.0, "dt_s": 0.01}
    values[field] = -1.0
    with pytest.raises(FtacError, match=field):
        SecondOrderLowPass(**values)
