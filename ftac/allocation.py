"""Control allocation: weighted pseudo-inverse of the control-effectiveness matrix, with limits.

The controllers demand a virtual control ``v`` (here ``[q_dot, V_dot]``); the actuators are
``u = [elevator_inner deg, elevator_outer deg, stabilizer deg, thrust N per engine]``. With
``g0`` the effectiveness matrix (shape ``(m, n)``, ``m`` = 2 rows, ``n`` = 4 actuators), the
allocation solves ``g0 u = v`` with least weighted effort about a preferred point ``u_pref``::

    minimise (u - u_pref)^T W (u - u_pref)   subject to   g0 u = v
    u = u_pref + W^-1 g0^T (g0 W^-1 g0^T)^-1 (v - g0 u_pref)

A plain pseudo-inverse (``W = I``) would depend on the units of ``u`` (degrees against newtons);
weighting each actuator by ``1 / range^2`` makes the cost the sum of squared fractions of travel,
which is unit-free. The preferred point is the trim, so a trimmed aircraft keeps its trim
distribution (elevators at 0, stabilizer carrying the trim moment). The result is clipped to the
position limits afterwards; clipping breaks ``g0 u = v`` only when a limit is reached.

Row scaling of ``g0`` and ``v`` (e.g. expressing ``q_dot`` in deg/s^2) does not change ``u``.

:func:`allocate_pair` is the two-row case on plain floats and sequences, written so that numba
can compile it (:data:`allocate_pair_kernel`, called from the sliding-mode controller's compiled
step); :class:`Allocator` calls the plain function.
"""

from __future__ import annotations

import numpy as np

from aircraft._jit import compiled
from aircraft.actuator_limits import ACTUATOR_LIMITS
from aircraft.errors import FtacError

__all__ = [
    "CONTROLLER_ACTUATORS",
    "Allocator",
    "allocate",
    "allocate_pair",
    "allocate_pair_kernel",
    "controller_limits",
    "weighted_pseudo_inverse",
    "weights_from_limits",
]

# Controller-space actuators and the limits entry each one takes (thrust is per engine, and all
# four engines share one command, so the engine_1 entry stands for each).
CONTROLLER_ACTUATORS: tuple[tuple[str, str], ...] = (
    ("elevator_inner", "elevator_inner"),
    ("elevator_outer", "elevator_outer"),
    ("stabilizer", "stabilizer"),
    ("thrust", "engine_1"),
)


def controller_limits() -> tuple[np.ndarray, np.ndarray]:
    """Position limits of the controller-space actuators.

    Returns
    -------
    lower, upper : numpy.ndarray
        Shape (4,), ordered ``[elevator_inner deg, elevator_outer deg, stabilizer deg,
        thrust N per engine]``.
    """
    lower = np.array([ACTUATOR_LIMITS[key].position_min for _, key in CONTROLLER_ACTUATORS])
    upper = np.array([ACTUATOR_LIMITS[key].position_max for _, key in CONTROLLER_ACTUATORS])
    return lower, upper


def weights_from_limits(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Allocation weights ``1 / (upper - lower)^2``, shape (n,), in 1/unit^2 of each actuator.

    Raises :class:`FtacError` when a range is empty or not finite.

    Parameters
    ----------
    lower, upper : numpy.ndarray, shape (n,)
        Position limits of each actuator, in its own unit (deg for surfaces, N per engine for
        thrust).

    Returns
    -------
    numpy.ndarray, shape (n,)
        The weights, 1/unit^2.
    """
    span = np.asarray(upper, dtype=float) - np.asarray(lower, dtype=float)
    if span.ndim != 1 or not np.all(np.isfinite(span)) or np.any(span <= 0.0):
        raise FtacError(f"allocation: actuator ranges must be finite and positive, got {span!r}")
    return 1.0 / span**2


def weighted_pseudo_inverse(g0: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``W^-1 g0^T (g0 W^-1 g0^T)^-1`` with ``W = diag(weights)``.

    Parameters
    ----------
    g0 : numpy.ndarray
        Effectiveness matrix, shape (m, n), indexed by virtual-control row and actuator; full row
        rank ``m``.
    weights : numpy.ndarray
        Positive actuator weights, shape (n,).

    Returns
    -------
    numpy.ndarray
        Right inverse, shape (n, m): ``g0 @ result = I_m``.
    """
    g0 = np.asarray(g0, dtype=float)
    winv = 1.0 / np.asarray(weights, dtype=float)
    gw = g0 * winv  # g0 W^-1, shape (m, n)
    gram = gw @ g0.T
    try:
        return gw.T @ np.linalg.inv(gram)
    except np.linalg.LinAlgError:
        raise FtacError("allocation: effectiveness matrix g0 is rank deficient") from None


def allocate(
    g0: np.ndarray,
    v: np.ndarray,
    weights: np.ndarray,
    u_pref: np.ndarray | None = None,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
) -> np.ndarray:
    """Weighted least-effort solution of ``g0 u = v`` about ``u_pref``, then clipped.

    Parameters
    ----------
    g0 : numpy.ndarray
        Shape (m, n).
    v : numpy.ndarray
        Demanded virtual control, shape (m,), in the units of ``g0``'s rows.
    weights : numpy.ndarray
        Shape (n,), see :func:`weights_from_limits`.
    u_pref : numpy.ndarray, optional
        Preferred actuator point, shape (n,) (default zeros).
    lower, upper : numpy.ndarray, optional
        Position limits, shape (n,); no clipping where omitted.

    Returns
    -------
    numpy.ndarray
        Actuator commands, shape (n,).
    """
    g0 = np.asarray(g0, dtype=float)
    u0 = np.zeros(g0.shape[1]) if u_pref is None else np.asarray(u_pref, dtype=float)
    u = u0 + weighted_pseudo_inverse(g0, weights) @ (np.asarray(v, dtype=float) - g0 @ u0)
    if lower is not None or upper is not None:
        u = np.clip(u, lower, upper)
    return u


def allocate_pair(g_row0, g_row1, v0: float, v1: float, winv, u_pref, lower, upper, out) -> int:
    """Weighted least-effort solution of a two-row ``g0 u = v`` about ``u_pref``, then clipped.

    Parameters
    ----------
    g_row0, g_row1 : sequence of float, length n
        The two rows of ``g0``.
    v0, v1 : float
        Demanded virtual controls, units of the rows.
    winv : sequence of float, length n
        Inverse weights ``1 / W_i``.
    u_pref, lower, upper : sequence of float, length n
        Preferred point and position limits.
    out : mutable sequence of float, length n
        Receives the commands (left untouched when the matrix is rank deficient).

    Returns
    -------
    int
        -1 when ``g0`` is rank deficient, 1 when a command was clipped, 0 otherwise.
    """
    n = len(u_pref)
    a00 = 0.0
    a01 = 0.0
    a11 = 0.0
    r0 = v0
    r1 = v1
    for i in range(n):
        g0i = g_row0[i]
        g1i = g_row1[i]
        wi = winv[i]
        ui = u_pref[i]
        a00 += wi * g0i * g0i
        a01 += wi * g0i * g1i
        a11 += wi * g1i * g1i
        r0 -= g0i * ui
        r1 -= g1i * ui
    det = a00 * a11 - a01 * a01
    if not det > 1e-300 * (a00 * a11 + 1e-300):
        return -1
    lam0 = (a11 * r0 - a01 * r1) / det
    lam1 = (a00 * r1 - a01 * r0) / det
    saturated = 0
    for i in range(n):
        u = u_pref[i] + winv[i] * (g_row0[i] * lam0 + g_row1[i] * lam1)
        if u < lower[i]:
            u = lower[i]
            saturated = 1
        elif u > upper[i]:
            u = upper[i]
            saturated = 1
        out[i] = u
    return saturated


allocate_pair_kernel = compiled(allocate_pair)


class Allocator:
    """Allocation for two virtual controls on plain floats (the controllers' hot path).

    Same result as :func:`allocate` for ``m = 2`` (tested), without building matrices.

    Parameters
    ----------
    weights : numpy.ndarray
        Shape (n,), positive.
    lower, upper : numpy.ndarray
        Position limits, shape (n,).
    """

    def __init__(self, weights: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> None:
        weights = np.asarray(weights, dtype=float)
        if weights.ndim != 1 or np.any(weights <= 0.0):
            raise FtacError("allocation: weights must be a positive 1-D array")
        self.weights = weights
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self._winv = (1.0 / weights).tolist()
        self._lo = self.lower.tolist()
        self._hi = self.upper.tolist()
        self.saturated_ = False  # whether the last call clipped any actuator

    def allocate(
        self, g_row0: list[float], g_row1: list[float], v0: float, v1: float, u_pref: list[float]
    ) -> list[float]:
        """Commands for virtual controls ``(v0, v1)``.

        Parameters
        ----------
        g_row0, g_row1 : list of float
            The two rows of ``g0``, length n each.
        v0, v1 : float
            Demanded virtual controls, units of the rows.
        u_pref : list of float
            Preferred actuator point, length n.

        Returns
        -------
        list of float
            Clipped commands, length n. Sets :attr:`saturated_`.
        """
        out = [0.0] * len(u_pref)
        status = allocate_pair(g_row0, g_row1, v0, v1, self._winv, u_pref, self._lo, self._hi, out)
        if status < 0:
            raise FtacError("allocation: effectiveness matrix g0 is rank deficient")
        self.saturated_ = status == 1
        return out
