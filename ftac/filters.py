"""Small discrete filters for the baseline controllers.

The filters here hold no state of their own: a filter object stores only its coefficients, and
the caller keeps the filter state (an array) and passes it in, so a controller's runtime state
stays in its own ``_``-attributes and can be copied, reset or linearised as one vector.

:class:`SecondOrderLowPass` is the filter incremental nonlinear dynamic inversion uses to estimate
pitch acceleration and airspeed rate from measured ``q`` and ``V``; the same filter applied to
the measured actuator positions keeps the increments synchronised with the estimates
(Smeur, de Croon and Chu, "Adaptive incremental nonlinear dynamic inversion for attitude control
of micro air vehicles", J. Guidance Control Dyn. 39(3), 2016, section on filter synchronisation).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from aircraft.errors import FtacError

__all__ = ["SecondOrderLowPass"]


class SecondOrderLowPass:
    """Unit-DC-gain second-order low-pass, discretised exactly for a zero-order-hold input.

    Continuous model: ``y'' = wn**2 (u - y) - 2 zeta wn y'``, state ``[y, y']``. The state's
    second entry is the derivative of the filtered signal, so the same filter gives a smoothed
    signal and its rate (the rate estimate is the signal passed through
    ``s wn**2 / (s**2 + 2 zeta wn s + wn**2)``).

    Parameters
    ----------
    natural_frequency_radps : float
        ``wn`` in rad/s, > 0.
    damping : float
        ``zeta``, > 0 (1.0 = critically damped, no overshoot).
    dt_s : float
        Sample period in seconds, > 0.

    Notes
    -----
    A filter state has shape (2, n): row 0 the filtered values, row 1 their rates, one column
    per channel. Units follow the input (a pitch rate in rad/s gives rad/s and rad/s**2).
    """

    def __init__(self, natural_frequency_radps: float, damping: float, dt_s: float) -> None:
        for field, value in (
            ("natural_frequency_radps", natural_frequency_radps),
            ("damping", damping),
            ("dt_s", dt_s),
        ):
            if not (math.isfinite(value) and value > 0.0):
                raise FtacError(
                    f"SecondOrderLowPass: {field} must be a positive number, got {value}"
                )
        self.natural_frequency_radps = float(natural_frequency_radps)
        self.damping = float(damping)
        self.dt_s = float(dt_s)
        wn, zeta = self.natural_frequency_radps, self.damping
        a = np.array([[0.0, 1.0], [-(wn**2), -2.0 * zeta * wn]])
        b = np.array([[0.0], [wn**2]])
        # Exact ZOH discretisation from the exponential of the augmented matrix [[A, B], [0, 0]].
        aug = np.zeros((3, 3))
        aug[:2, :2] = a
        aug[:2, 2:] = b
        phi = expm(aug * self.dt_s)
        self.transition = phi[:2, :2]  # (2, 2)
        self.input_gain = phi[:2, 2]  # (2,)

    def steady_state(self, value: np.ndarray | float) -> np.ndarray:
        """The filter state at rest on ``value``.

        Parameters
        ----------
        value : numpy.ndarray, shape (n,), or float
            Held input, in the unit of the filtered signal.

        Returns
        -------
        numpy.ndarray, shape (2, n)
            Output and its rate (zero), indexed by state row and channel.
        """
        v = np.atleast_1d(np.asarray(value, dtype=float))
        return np.vstack([v, np.zeros_like(v)])

    def step(self, state: np.ndarray, value: np.ndarray | float) -> np.ndarray:
        """Advance one sample with input ``value`` held over it.

        Parameters
        ----------
        state : ndarray, shape (2, n)
            Filter state before the sample.
        value : ndarray, shape (n,), or float
            Input at this sample.

        Returns
        -------
        ndarray, shape (2, n)
            New state: row 0 filtered values, row 1 their rates (input unit per second).
        """
        v = np.atleast_1d(np.asarray(value, dtype=float))
        return self.transition @ state + np.outer(self.input_gain, v)

    def acceleration(self, state: np.ndarray, value: np.ndarray | float) -> np.ndarray:
        """Second derivative of the filtered signal at ``state`` with input ``value``.

        Parameters
        ----------
        state : numpy.ndarray, shape (2, n)
            Filter state: output and its rate per channel.
        value : numpy.ndarray, shape (n,), or float
            Input, in the unit of the filtered signal.

        Returns
        -------
        numpy.ndarray, shape (n,)
            Output acceleration, signal unit per s^2.
        """
        v = np.atleast_1d(np.asarray(value, dtype=float))
        wn, zeta = self.natural_frequency_radps, self.damping
        return wn**2 * (v - state[0]) - 2.0 * zeta * wn * state[1]
