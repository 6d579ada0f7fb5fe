"""Parameter perturbations of Eq. 17: the reduced *plant* differs from the nominal model.

``m = m0 (1 + D_m)``, ``S = S0 (1 + D_S)``, ``Iyy = Iyy0 (1 + D_Iyy)``,
``cbar = cbar0 (1 + D_c)``, ``qbar = qbar0 (1 + D_qbar)``. The controller keeps the nominal
:class:`~aircraft.b747_params.B747Params`; only the plant is built from a perturbed copy.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace

from aircraft.b747_params import B747Params
from aircraft.errors import FtacError

__all__ = ["MAX_RELATIVE_PERTURBATION", "PERTURBATION_FIELDS", "perturb"]

# Eq. 17 names (as scenario files spell them) and the parameter each one scales.
PERTURBATION_FIELDS: Mapping[str, str] = {
    "mass": "mass_kg",
    "iyy": "iyy_kgm2",
    "chord": "chord_m",
    "dynamic_pressure": "dynamic_pressure_factor",
    "area": "wing_area_m2",
}
# A relative change of -90 % or worse would leave a parameter near zero or negative.
MAX_RELATIVE_PERTURBATION = 0.9


def perturb(params: B747Params, uncertainty: Mapping[str, float]) -> B747Params:
    """A copy of ``params`` with the Eq. 17 perturbations applied.

    Parameters
    ----------
    params : B747Params
        The parameters to perturb (usually the nominal ones); not modified.
    uncertainty : Mapping[str, float]
        Relative perturbations by name (``mass``, ``iyy``, ``chord``, ``dynamic_pressure``,
        ``area``), dimensionless: 0.2 means +20 %. Names left out stay nominal.

    Returns
    -------
    B747Params
        The perturbed parameters; ``dynamic_pressure`` multiplies ``dynamic_pressure_factor``.

    Raises
    ------
    FtacError
        If a name is unknown, or a value is not a finite number with magnitude below 0.9.
    """
    changes: dict[str, float] = {}
    for key, value in uncertainty.items():
        if key not in PERTURBATION_FIELDS:
            known = ", ".join(PERTURBATION_FIELDS)
            raise FtacError(f"uncertainty.{key}: unknown parameter (known: {known})")
        try:
            delta = float(value)
        except (TypeError, ValueError):
            raise FtacError(f"uncertainty.{key}: {value!r} is not a number") from None
        if not (math.isfinite(delta) and abs(delta) < MAX_RELATIVE_PERTURBATION):
            raise FtacError(
                f"uncertainty.{key}: {delta:g} is not a relative change with magnitude below "
                f"{MAX_RELATIVE_PERTURBATION:g}"
            )
        name = PERTURBATION_FIELDS[key]
        changes[name] = getattr(params, name) * (1.0 + delta)
    return replace(params, **changes)
