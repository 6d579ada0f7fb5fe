"""Eq. 17 parameter perturbations and their effect on the model."""

import math
from dataclasses import fields

import numpy as np
import pytest

from aircraft.b747_params import B747Params
from aircraft.errors import FtacError
from aircraft.perturbation import PERTURBATION_FIELDS, perturb
from aircraft.reduced_model import control_affine, derivatives

NOMINAL = B747Params()
LEVEL_STATE = np.array([230.0, math.radians(0.93), 0.0, math.radians(0.93), 7000.0])


@pytest.mark.parametrize(("key", "name"), list(PERTURBATION_FIELDS.items()))
@pytest.mark.parametrize("delta", [-0.2, 0.2])
def test_each_key_scales_its_parameter_only(key, name, delta):
    perturbed = perturb(NOMINAL, {key: delta})
    for f in fields(B747Params):
        before, after = getattr(NOMINAL, f.name), getattr(perturbed, f.name)
        if f.name == name:
            assert after == pytest.approx(before * (1 + delta), rel=1e-15)
        else:
            assert after == before
    assert NOMINAL == B747Params()  # the input is untouched


def test_empty_mapping_is_nominal():
    assert perturb(NOMINAL, {}) == NOMINAL


def test_paper_factor_1_all_at_once():
    p = perturb(NOMINAL, {"mass": 0.2, "iyy": -0.2, "chord": 0.2, "dynamic_pressure": -0.2,
                          "area": 0.2})
    assert p.mass_kg == pytest.approx(1.2 * NOMINAL.mass_kg)
    assert p.iyy_kgm2 == pytest.approx(0.8 * NOMINAL.iyy_kgm2)
    assert p.dynamic_pressure_factor == pytest.approx(0.8)


def test_effects_on_the_dynamics():
    # At controls zero and level flight, f0's Vdot is pure drag: -qbar S C_D / m, so it scales
    # with (1 + D_qbar), (1 + D_S) and 1 / (1 + D_m); qdot scales with 1 / (1 + D_Iyy).
    f0, _ = control_affine(LEVEL_STATE, NOMINAL)
    for key, factor in (("dynamic_pressure", 1.2), ("area", 1.2), ("mass", 1 / 1.2)):
        f0_p, _ = control_affine(LEVEL_STATE, perturb(NOMINAL, {key: 0.2}))
        assert f0_p[1] == pytest.approx(f0[1] * factor, rel=1e-12)
    controls = np.array([1.0, -2.0, 0.5, 40_000.0])
    d = derivatives(LEVEL_STATE, controls, NOMINAL)
    d_p = derivatives(LEVEL_STATE, controls, perturb(NOMINAL, {"iyy": 0.2}))
    assert d_p[2] == pytest.approx(d[2] / 1.2, rel=1e-12)


@pytest.mark.parametrize(
    ("uncertainty", "key"),
    [
        ({"wingspan": 0.1}, "wingspan"),
        ({"mass": 0.9}, "mass"),
        ({"area": -0.95}, "area"),
        ({"iyy": math.nan}, "iyy"),
        ({"chord": "big"}, "chord"),
    ],
)
def test_bad_input_names_the_key(uncertainty, key):
    with pytest.raises(FtacError, match=f"uncertainty.{key}") as info:
        perturb(NOMINAL, uncertainty)
    assert "\n" not in str(info.value)
