"""Controllers by name, so scenario files and the CLI can select them with a string."""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

from aircraft.errors import FtacError
from ftac.controller import Controller

__all__ = ["CONTROLLERS", "make_controller"]

CONTROLLERS: Mapping[str, str] = {
    "scfnn": "ftac.estimators:make_scfnn_smc",
    "self_learning": "ftac.estimators:make_self_learning_smc",
    "fls": "ftac.estimators:make_fls_smc",
    "fixed_smc": "ftac.estimators:make_fixed_smc",
    "indi": "ftac.indi:INDIController",
    "pid": "ftac.pid:ClassicalAutopilot",
}


def make_controller(name: str, *, dt_s: float, **options: Any) -> Controller:
    """Build the controller registered as ``name``.

    Parameters
    ----------
    name : str
        Registered controller name (a key of ``CONTROLLERS``).
    dt_s : float
        Control period, s.
    **options
        The controller's own constructor parameters (its nominal model parameters default to
        :class:`aircraft.b747_params.B747Params`).

    Returns
    -------
    Controller
        The new controller (call ``reset`` before the first step).
    """
    try:
        target = CONTROLLERS[name]
    except KeyError:
        known = ", ".join(CONTROLLERS)
        raise FtacError(f"unknown controller {name!r} (known: {known})") from None
    module_name, attr = target.split(":")
    factory = getattr(importlib.import_module(module_name), attr)
    return factory(dt_s=dt_s, **options)
