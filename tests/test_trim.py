"""Trim of the reduced model: the paper's trim, residuals, the calibration, a grid, errors."""

import math
from dataclasses import replace

import numpy as np
import pytest

import aircraft.trim_point
from aircraft.b747_params import CALIBRATION_TARGET, B747Params
from aircraft.errors import FtacError
from aircraft.reduced_model import ALPHA, ALPHA_RANGE_RAD, Q, V, derivatives
from aircraft.trim import TrimError, TrimPoint, calibrate_mass_and_k_alpha, trim_reduced

NOMINAL = B747Params()


def test_reexports_are_the_contract_classes():
    assert TrimPoint is aircraft.trim_point.TrimPoint
    assert TrimError is aircraft.trim_point.TrimError
    assert issubclass(TrimError, FtacError)


def test_paper_trim_7000m_230mps():
    # Paper, Section V: alpha 0.928 deg, stabilizer 0.733 deg, 41,631 N per engine.
    t = trim_reduced(NOMINAL, 7000.0, 230.0)
    assert t.plant == "reduced" and t.converged
    assert math.degrees(t.alpha_rad) == pytest.approx(0.928, abs=0.05)
    assert t.stabilizer_deg == pytest.approx(0.733, abs=0.05)
    assert t.thrust_n_per_engine == pytest.approx(41_631.0, rel=0.05)
    assert t.theta_rad == t.alpha_rad  # level flight
    assert t.elevator_inner_deg == t.elevator_outer_deg == 0.0


def test_trim_residuals_are_zero():
    t = trim_reduced(NOMINAL, 7000.0, 230.0)
    d = derivatives(t.state, t.controls, NOMINAL)
    assert np.max(np.abs(d[:3])) < 1e-9
    assert t.residual < 1e-9
    assert d[4] == pytest.approx(0.0, abs=1e-12)  # level: no climb


def test_calibration_reproduces_the_defaults():
    # The documented calibration: solving the trim equations for mass and K_alpha at the
    # paper's alpha and stabilizer gives the defaults (to the digits kept).
    tgt = CALIBRATION_TARGET
    mass, k_alpha, thrust = calibrate_mass_and_k_alpha(
        replace(NOMINAL, mass_kg=2.5e5, k_alpha=0.5),  # start away from the answer
        tgt["altitude_m"], tgt["airspeed_mps"], math.radians(tgt["alpha_deg"]),
        tgt["stabilizer_deg"],
    )
    assert mass == pytest.approx(NOMINAL.mass_kg, rel=5e-4)
    assert k_alpha == pytest.approx(NOMINAL.k_alpha, rel=1e-3)
    # Thrust is the model's own drag balance: 3.3 % above the paper's 41,631 N.
    assert thrust == pytest.approx(43_015.0, rel=1e-3)
    # With the calibrated values, trim returns the targets themselves.
    t = trim_reduced(replace(NOMINAL, mass_kg=mass, k_alpha=k_alpha),
                     tgt["altitude_m"], tgt["airspeed_mps"])
    assert math.degrees(t.alpha_rad) == pytest.approx(tgt["alpha_deg"], abs=1e-9)
    assert t.stabilizer_deg == pytest.approx(tgt["stabilizer_deg"], abs=1e-9)


def test_calibration_without_engine_moment():
    # The figure quoted in b747_params: engines on the CG line need a smaller K_alpha.
    tgt = CALIBRATION_TARGET
    _, k_alpha, _ = calibrate_mass_and_k_alpha(
        replace(NOMINAL, z_eng_m=0.0), tgt["altitude_m"], tgt["airspeed_mps"],
        math.radians(tgt["alpha_deg"]), tgt["stabilizer_deg"],
    )
    assert k_alpha == pytest.approx(0.677, abs=0.001)


@pytest.mark.parametrize("altitude_m", np.linspace(3000.0, 11_000.0, 5))
def test_trim_converges_over_the_grid(altitude_m):
    for airspeed_mps in np.linspace(180.0, 260.0, 5):
        t = trim_reduced(NOMINAL, altitude_m, airspeed_mps)
        assert t.converged and t.residual < 1e-9
        d = derivatives(t.state, t.controls, NOMINAL)
        assert np.max(np.abs(d[:3])) < 1e-9
        assert ALPHA_RANGE_RAD[0] <= t.alpha_rad <= ALPHA_RANGE_RAD[1]
        assert t.thrust_n_per_engine > 0


def test_trim_trends():
    # Faster at the same altitude needs less angle of attack; higher at the same airspeed more.
    slow, fast = trim_reduced(NOMINAL, 7000.0, 200.0), trim_reduced(NOMINAL, 7000.0, 250.0)
    assert fast.alpha_rad < slow.alpha_rad
    low, high = trim_reduced(NOMINAL, 5000.0, 230.0), trim_reduced(NOMINAL, 9000.0, 230.0)
    assert high.alpha_rad > low.alpha_rad


def test_climb_needs_the_weight_component_in_thrust():
    gamma = math.radians(3.0)
    level = trim_reduced(NOMINAL, 7000.0, 230.0)
    climb = trim_reduced(NOMINAL, 7000.0, 230.0, flight_path_rad=gamma)
    assert climb.theta_rad == pytest.approx(climb.alpha_rad + gamma, abs=1e-15)
    d = derivatives(climb.state, climb.controls, NOMINAL)
    assert np.max(np.abs(d[:3])) < 1e-9
    assert d[4] == pytest.approx(230.0 * math.sin(gamma), rel=1e-12)
    # Extra thrust along the path ~ m g sin(gamma), up to the small drag change with alpha.
    extra = 4 * (climb.thrust_n_per_engine - level.thrust_n_per_engine)
    assert extra == pytest.approx(NOMINAL.mass_kg * NOMINAL.g_mps2 * math.sin(gamma), rel=0.02)


def test_held_elevator_is_trimmed_out_by_the_stabilizer():
    # Both elevators 2 deg down (nose-down) must be balanced by the stabilizer moving nose-up;
    # to first order by 2 * 2 * dCm/d(delta_e) / dCm/d(delta_s) degrees.
    base = trim_reduced(NOMINAL, 7000.0, 230.0)
    held = trim_reduced(NOMINAL, 7000.0, 230.0, elevator_deg=2.0)
    assert held.elevator_inner_deg == held.elevator_outer_deg == 2.0
    cm_de = 2.18e-7 * 230.0**2 - 0.58e-4 * 230.0 - 0.88e-2  # per deg, Eq. 13
    cm_ds = math.radians(NOMINAL.dcm_dstab_per_rad)  # per deg
    expected = -2 * 2.0 * cm_de / cm_ds
    assert held.stabilizer_deg - base.stabilizer_deg == pytest.approx(expected, rel=0.05)
    assert held.stabilizer_deg < base.stabilizer_deg


def test_perturbed_plant_trims_elsewhere():
    heavy = trim_reduced(replace(NOMINAL, mass_kg=1.2 * NOMINAL.mass_kg), 7000.0, 230.0)
    nominal = trim_reduced(NOMINAL, 7000.0, 230.0)
    assert heavy.alpha_rad > nominal.alpha_rad


def test_trim_is_a_fixed_point_of_the_dynamics():
    # Integrating the model from trim with the trim controls stays put (Euler, 2 s at 100 Hz).
    t = trim_reduced(NOMINAL, 9000.0, 240.0)
    x = t.state.copy()
    for _ in range(200):
        x = x + 0.01 * derivatives(x, t.controls, NOMINAL)
    assert abs(x[V] - 240.0) < 1e-6 and abs(x[ALPHA] - t.alpha_rad) < 1e-9 and abs(x[Q]) < 1e-9


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"altitude_m": 15_000.0, "airspeed_mps": 230.0}, "altitude_m"),
        ({"altitude_m": -100.0, "airspeed_mps": 230.0}, "altitude_m"),
        ({"altitude_m": 7000.0, "airspeed_mps": -5.0}, "airspeed_mps"),
        ({"altitude_m": 7000.0, "airspeed_mps": math.nan}, "airspeed_mps"),
        ({"altitude_m": 11_000.0, "airspeed_mps": 280.0}, "Mach"),
        ({"altitude_m": 11_000.0, "airspeed_mps": 130.0}, "alpha"),
        ({"altitude_m": 7000.0, "airspeed_mps": 230.0, "flight_path_rad": -0.1}, "thrust"),
        ({"altitude_m": 7000.0, "airspeed_mps": 230.0, "flight_path_rad": 0.5}, "flight_path"),
        ({"altitude_m": 7000.0, "airspeed_mps": 230.0, "elevator_deg": 25.0}, "elevator_deg"),
        ({"altitude_m": 7000.0, "airspeed_mps": 230.0, "elevator_deg": -15.0}, "stabilizer"),
    ],
)
def test_out_of_range_raises_trim_error_naming_the_quantity(kwargs, field):
    with pytest.raises(TrimError, match=field) as info:
        trim_reduced(NOMINAL, **kwargs)
    assert "\n" not in str(info.value)


def test_non_convergence_is_reported():
    # Without stabilizer effectiveness (K_alpha = 0) no stabilizer setting balances the moment.
    with pytest.raises(TrimError, match="did not converge"):
        trim_reduced(replace(NOMINAL, k_alpha=0.0), 7000.0, 230.0)


def test_repeated_trim_is_the_same_answer_as_a_fresh_solve():
    import aircraft.trim

    first = trim_reduced(NOMINAL, 6500.0, 225.0, flight_path_rad=0.01)
    again = trim_reduced(NOMINAL, 6500.0, 225.0, flight_path_rad=0.01)
    aircraft.trim._solve_trim.cache_clear()
    fresh = trim_reduced(NOMINAL, 6500.0, 225.0, flight_path_rad=0.01)
    assert again == first == fresh  # every field, bit for bit
    # Any change of parameters or condition is a different trim, never the kept one.
    heavier = trim_reduced(replace(NOMINAL, mass_kg=NOMINAL.mass_kg * 1.01), 6500.0, 225.0,
                           flight_path_rad=0.01)  # fmt: skip
    faster = trim_reduced(NOMINAL, 6500.0, 226.0, flight_path_rad=0.01)
    assert heavier.alpha_rad > first.alpha_rad
    assert faster.alpha_rad < first.alpha_rad and faster.airspeed_mps == 226.0
    # A failure is raised again on every call (nothing is kept of it).
    for _ in range(2):
        with pytest.raises(TrimError, match="did not converge"):
            trim_reduced(replace(NOMINAL, k_alpha=0.0), 6500.0, 225.0)
