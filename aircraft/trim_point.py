"""The result of a trim: one straight, steady flight condition of a plant."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aircraft.errors import FtacError

__all__ = ["TrimError", "TrimPoint"]


class TrimError(FtacError):
    """Trim did not converge, or the requested condition is outside the model's range."""


@dataclass(frozen=True)
class TrimPoint:
    """Straight, steady flight of a plant at ``altitude_m``, ``airspeed_mps``, ``flight_path_rad``.

    Deflections are in degrees (positive = trailing edge down = nose-down moment); thrust is
    per engine, in newtons (the 747 has four engines).
    """

    plant: str
    altitude_m: float
    airspeed_mps: float
    flight_path_rad: float
    alpha_rad: float
    theta_rad: float
    elevator_inner_deg: float
    elevator_outer_deg: float
    stabilizer_deg: float
    thrust_n_per_engine: float
    converged: bool = True
    residual: float = 0.0

    @property
    def state(self) -> np.ndarray:
        """Reduced-model state ``[V m/s, alpha rad, q rad/s, theta rad, h m]``, shape (5,)."""
        return np.array(
            [self.airspeed_mps, self.alpha_rad, 0.0, self.theta_rad, self.altitude_m]
        )

    @property
    def controls(self) -> np.ndarray:
        """Controller-space controls ``[elevator_inner deg, elevator_outer deg, stabilizer deg,
        thrust N per engine]``, shape (4,)."""
        return np.array(
            [
                self.elevator_inner_deg,
                self.elevator_outer_deg,
                self.stabilizer_deg,
                self.thrust_n_per_engine,
            ]
        )

    def to_json_dict(self) -> dict[str, float | bool | str]:
        """The keys printed by ``ftac trim --json``."""
        return {
            "plant": self.plant,
            "altitude_m": self.altitude_m,
            "airspeed_mps": self.airspeed_mps,
            "flight_path_deg": math.degrees(self.flight_path_rad),
            "alpha_deg": math.degrees(self.alpha_rad),
            "theta_deg": math.degrees(self.theta_rad),
            "elevator_inner_deg": self.elevator_inner_deg,
            "elevator_outer_deg": self.elevator_outer_deg,
            "stabilizer_deg": self.stabilizer_deg,
            "thrust_n_per_engine": self.thrust_n_per_engine,
            "converged": bool(self.converged),
        }
