"""The reduced plant's actuators: fault stage (Eq. 19) followed by an actuator model.

Two actuator models:

``ideal``
    The paper's: the actuator is at the faulted command ``u_F = gain * u + bias`` at once; no lag,
    no position or rate limit.
``realistic``
    ``u_F`` is clipped to the position range, passed through a first-order lag (time constant
    from :mod:`aircraft.actuator_limits`, discretised exactly for a command held over the step),
    and the step's change is limited to ``rate_max * dt``.

Override modes behave the same in both models, because they describe the hardware, not the
servo loop: ``MODE_STUCK`` holds the position; ``MODE_HARDOVER_POS``/``NEG`` drives to the upper
or lower position limit at the rate limit; ``MODE_FLOAT`` reads position 0 (no force).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from aircraft.actuator_limits import ACTUATOR_LIMITS, ActuatorLimits
from aircraft.errors import FtacError
from cosim.plant import (
    ACTUATOR_NAMES,
    ENGINES,
    MODE_FLOAT,
    MODE_HARDOVER_NEG,
    MODE_HARDOVER_POS,
    MODE_STUCK,
    N_ACTUATORS,
    FaultState,
)

__all__ = [
    "ACTUATOR_MODELS",
    "ActuatorBank",
    "expand_controller_commands",
    "to_controller_space",
]

ACTUATOR_MODELS: tuple[str, ...] = ("ideal", "realistic")


def expand_controller_commands(commands: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Controller-space commands to plant actuator commands.

    Parameters
    ----------
    commands : numpy.ndarray, shape (4,)
        ``[elevator_inner deg, elevator_outer deg, stabilizer deg, thrust N per engine]``.
    out : numpy.ndarray, shape (7,), optional
        Array to write into (avoids an allocation per step).

    Returns
    -------
    numpy.ndarray, shape (7,)
        Indexed by ``ACTUATOR_NAMES``: the three surfaces, then the same thrust on all engines.
    """
    if out is None:
        out = np.empty(N_ACTUATORS)
    out[0] = commands[0]
    out[1] = commands[1]
    out[2] = commands[2]
    out[ENGINES] = commands[3]
    return out


def to_controller_space(positions: np.ndarray) -> np.ndarray:
    """Plant actuator vector (7,) to controller space (4,): surfaces, mean engine thrust."""
    return np.array([positions[0], positions[1], positions[2], float(np.mean(positions[ENGINES]))])


class ActuatorBank:
    """The seven pitch actuators and engines of the reduced plant.

    Parameters
    ----------
    dt_s : float
        Step length, s.
    model : {"ideal", "realistic"}
        Actuator model (see the module docstring).
    limits : mapping of str to ActuatorLimits, optional
        Per-actuator limits keyed by ``ACTUATOR_NAMES``; default
        :data:`aircraft.actuator_limits.ACTUATOR_LIMITS`.

    Attributes
    ----------
    positions : numpy.ndarray, shape (7,)
        Current positions (deg, N), indexed by ``ACTUATOR_NAMES``; overwritten in place by
        :meth:`step`.
    """

    def __init__(
        self,
        dt_s: float,
        model: str = "ideal",
        limits: Mapping[str, ActuatorLimits] | None = None,
    ) -> None:
        if model not in ACTUATOR_MODELS:
            raise FtacError(
                f"actuator_model: unknown actuator model {model!r} "
                f"(known: {', '.join(ACTUATOR_MODELS)})"
            )
        if not dt_s > 0.0:
            raise FtacError(f"dt_s: must be positive, got {dt_s!r}")
        table = ACTUATOR_LIMITS if limits is None else limits
        self.dt_s = float(dt_s)
        self.model = model
        self._realistic = model == "realistic"
        self.position_min = np.array([table[a].position_min for a in ACTUATOR_NAMES])
        self.position_max = np.array([table[a].position_max for a in ACTUATOR_NAMES])
        self.max_step = np.array([table[a].rate_max for a in ACTUATOR_NAMES]) * self.dt_s
        # Exact discretisation of x' = (u - x)/tau with u held over the step.
        self.lag_blend = np.array(
            [
                1.0 - math.exp(-self.dt_s / table[a].time_constant_s)
                if table[a].time_constant_s > 0.0
                else 1.0
                for a in ACTUATOR_NAMES
            ]
        )
        self._neg_max_step = -self.max_step
        self.positions = np.zeros(N_ACTUATORS)
        self._target = np.zeros(N_ACTUATORS)

    def reset(self, positions: np.ndarray) -> None:
        """Place every actuator at ``positions`` (shape (7,), deg and N), at rest."""
        self.positions[:] = positions

    def step(self, commands: np.ndarray, faults: FaultState) -> np.ndarray:
        """Move the actuators over one step.

        Parameters
        ----------
        commands : numpy.ndarray, shape (7,)
            Commanded positions (deg, N), indexed by ``ACTUATOR_NAMES``.
        faults : FaultState
            Gain, bias and mode of each actuator for this step.

        Returns
        -------
        numpy.ndarray, shape (7,)
            :attr:`positions` after the step (the same array, updated in place).
        """
        pos = self.positions
        target = self._target
        np.multiply(faults.gain, commands, out=target)
        target += faults.bias
        modes = faults.mode
        overridden = np.count_nonzero(modes)
        if overridden:
            held = pos.copy()
        if self._realistic:
            np.clip(target, self.position_min, self.position_max, out=target)
            target -= pos
            target *= self.lag_blend
            np.clip(target, self._neg_max_step, self.max_step, out=target)
            pos += target
        else:
            pos[:] = target
        if overridden:
            for i in np.flatnonzero(modes):
                mode = modes[i]
                if mode == MODE_STUCK:
                    pos[i] = held[i]
                elif mode == MODE_HARDOVER_POS or mode == MODE_HARDOVER_NEG:
                    up = mode == MODE_HARDOVER_POS
                    stop = self.position_max[i] if up else self.position_min[i]
                    move = min(max(stop - held[i], -self.max_step[i]), self.max_step[i])
                    pos[i] = held[i] + move
                elif mode == MODE_FLOAT:
                    pos[i] = 0.0
        return pos
