"""The reduced 747 model: the control-affine split, control derivatives, signs, invariants."""

import math
from dataclasses import replace

import numpy as np
import pytest

from aircraft.atmosphere import density_kgpm3
from aircraft.b747_params import B747Params
from aircraft.reduced_model import (
    ALPHA,
    IE,
    OE,
    PACKED_FIELDS,
    STAB,
    THETA,
    THRUST,
    H,
    Q,
    V,
    control_affine,
    derivatives,
    derivatives_scalar,
    pack_params,
)

NOMINAL = B747Params()
# Near the paper's trim (7000 m, 230 m/s): state [V, alpha, q, theta, h];
# controls [deg, deg, deg, N per engine].
CRUISE_STATE = np.array([230.0, math.radians(0.93), 0.0, math.radians(0.93), 7000.0])
CRUISE_CONTROLS = np.array([0.0, 0.0, 0.733, 43_000.0])


def random_points(n, seed):
    """States and controls spread over the model's range (seeded, so runs repeat)."""
    rng = np.random.default_rng(seed)
    states = np.column_stack([
        rng.uniform(150.0, 280.0, n),  # V
        rng.uniform(-0.05, 0.15, n),  # alpha
        rng.uniform(-0.1, 0.1, n),  # q
        rng.uniform(-0.2, 0.3, n),  # theta
        rng.uniform(0.0, 12_000.0, n),  # h
    ])
    controls = np.column_stack([
        rng.uniform(-20.0, 17.0, n),
        rng.uniform(-20.0, 17.0, n),
        rng.uniform(-12.0, 3.0, n),
        rng.uniform(0.0, 120_000.0, n),
    ])
    return states, controls


def off_nominal_params():
    # CG shifted aft and below the reference, so the transfer terms are exercised too.
    return replace(NOMINAL, x_cg=0.32, z_cg=0.05)


def test_index_constants_and_packing():
    assert (V, ALPHA, Q, THETA, H) == (0, 1, 2, 3, 4)
    assert (IE, OE, STAB, THRUST) == (0, 1, 2, 3)
    packed = pack_params(NOMINAL)
    assert len(packed) == len(PACKED_FIELDS)
    assert all(isinstance(x, float) for x in packed)
    assert packed[PACKED_FIELDS.index("mass_kg")] == NOMINAL.mass_kg


def test_array_wrapper_equals_scalar_core():
    out = derivatives(CRUISE_STATE, CRUISE_CONTROLS, NOMINAL)
    assert out.shape == (5,)
    core = derivatives_scalar(*CRUISE_STATE, *CRUISE_CONTROLS, pack_params(NOMINAL))
    assert tuple(out) == core


def test_kinematics():
    states, controls = random_points(50, seed=1)
    for x, u in zip(states, controls, strict=True):
        d = derivatives(x, u, NOMINAL)
        assert d[THETA] == x[Q]
        assert d[H] == pytest.approx(x[V] * math.sin(x[THETA] - x[ALPHA]), rel=1e-12)


@pytest.mark.parametrize("params", [NOMINAL, off_nominal_params()], ids=["nominal", "cg_shift"])
def test_affine_split_reproduces_full_model(params):
    states, controls = random_points(200, seed=2)
    for x, u in zip(states, controls, strict=True):
        f0, g0 = control_affine(x, params)
        assert f0.shape == (2,) and g0.shape == (2, 4)
        d = derivatives(x, u, params)
        predicted = f0 + g0 @ u
        assert predicted[0] == pytest.approx(d[Q], rel=1e-9, abs=1e-12)
        assert predicted[1] == pytest.approx(d[V], rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("params", [NOMINAL, off_nominal_params()], ids=["nominal", "cg_shift"])
def test_control_derivatives_match_finite_differences(params):
    states, controls = random_points(20, seed=3)
    steps = np.array([0.1, 0.1, 0.1, 100.0])  # deg, deg, deg, N
    for x, u in zip(states, controls, strict=True):
        _, g0 = control_affine(x, params)
        for j in range(4):
            up, dn = u.copy(), u.copy()
            up[j] += steps[j]
            dn[j] -= steps[j]
            d_up, d_dn = derivatives(x, up, params), derivatives(x, dn, params)
            fd_q = (d_up[Q] - d_dn[Q]) / (2 * steps[j])
            fd_v = (d_up[V] - d_dn[V]) / (2 * steps[j])
            assert g0[0, j] == pytest.approx(fd_q, rel=1e-6, abs=1e-13)
            assert g0[1, j] == pytest.approx(fd_v, rel=1e-6, abs=1e-13)


def test_elevator_effectiveness_known_value():
    # By hand at 7000 m, 230 m/s, nominal CG (no transfer): qdot per deg of one elevator =
    # qbar S cbar / Iyy * K_alpha * dCm/d(delta) with dCm/d(delta) = -0.0106 / deg (Eq. 13);
    # the alpha-dot coupling changes it by well under 1 %.
    qbar = 0.5 * density_kgpm3(7000.0) * 230.0**2
    cm_per_deg = 2.18e-7 * 230.0**2 - 0.58e-4 * 230.0 - 0.88e-2
    assert cm_per_deg == pytest.approx(-0.0106, abs=1e-4)
    expected = qbar * 511.0 * 8.324 / 4.488e7 * NOMINAL.k_alpha * cm_per_deg
    _, g0 = control_affine(CRUISE_STATE, NOMINAL)
    assert g0[0, IE] == pytest.approx(expected, rel=0.01)
    assert g0[0, OE] == g0[0, IE]
    # Stabilizer: Cm_ds = -2.7 / rad.
    expected_s = qbar * 511.0 * 8.324 / 4.488e7 * NOMINAL.k_alpha * math.radians(-2.7)
    assert g0[0, STAB] == pytest.approx(expected_s, rel=0.01)
    # Thrust on Vdot: 4 (cos a - 0.0436 sin a) / m, exactly.
    a = CRUISE_STATE[ALPHA]
    assert g0[1, THRUST] == pytest.approx(
        4 * (math.cos(a) - 0.0436 * math.sin(a)) / NOMINAL.mass_kg, rel=1e-12
    )


def test_control_signs():
    states, _ = random_points(100, seed=4)
    for x in states:
        _, g0 = control_affine(x, NOMINAL)
        # Positive deflection = trailing edge down = nose-down pitch acceleration.
        assert g0[0, IE] < 0 and g0[0, OE] < 0 and g0[0, STAB] < 0
        # Surfaces do not change the drag, so no direct Vdot; thrust accelerates.
        assert np.all(g0[1, :3] == 0.0)
        assert g0[1, THRUST] > 0
        # Engines below the CG: more thrust pitches the nose up.
        assert g0[0, THRUST] > 0
    # The same signs on the full model, from the cruise point.
    base = derivatives(CRUISE_STATE, CRUISE_CONTROLS, NOMINAL)
    for j, step in ((IE, 1.0), (OE, 1.0), (STAB, 0.5)):
        u = CRUISE_CONTROLS.copy()
        u[j] += step
        assert derivatives(CRUISE_STATE, u, NOMINAL)[Q] < base[Q]
    u = CRUISE_CONTROLS.copy()
    u[THRUST] += 5000.0
    more = derivatives(CRUISE_STATE, u, NOMINAL)
    assert more[V] > base[V] and more[Q] > base[Q]
    # More thrust also adds lift along the normal: the flight path bends up (alpha falls).
    assert more[ALPHA] < base[ALPHA]


def test_engines_on_cg_line_have_almost_no_pitch_effect():
    _, g0 = control_affine(CRUISE_STATE, replace(NOMINAL, z_eng_m=0.0))
    _, g0_low = control_affine(CRUISE_STATE, NOMINAL)
    # Only the small alpha-dot coupling of the thrust's normal component remains.
    assert abs(g0[0, THRUST]) < 0.01 * g0_low[0, THRUST]


def test_static_stability_and_cg_shift():
    # Pitch stiffness d(qdot)/d(alpha) < 0 at the nominal CG; moving the CG aft reduces it.
    def stiffness(params):
        dx = np.zeros(5)
        dx[ALPHA] = dx[THETA] = 1e-4  # same flight path, so only alpha changes
        up = derivatives(CRUISE_STATE + dx, CRUISE_CONTROLS, params)[Q]
        dn = derivatives(CRUISE_STATE - dx, CRUISE_CONTROLS, params)[Q]
        return (up - dn) / 2e-4

    nominal = stiffness(NOMINAL)
    assert nominal < 0
    assert stiffness(replace(NOMINAL, x_cg=0.30)) > nominal
    assert stiffness(replace(NOMINAL, x_cg=0.20)) < nominal


def test_pitch_damping():
    # A pitch rate produces an opposing pitch acceleration (Cm_q < 0).
    x_up, x_dn = CRUISE_STATE.copy(), CRUISE_STATE.copy()
    x_up[Q], x_dn[Q] = 0.02, -0.02
    base = derivatives(CRUISE_STATE, CRUISE_CONTROLS, NOMINAL)[Q]
    assert derivatives(x_up, CRUISE_CONTROLS, NOMINAL)[Q] < base
    assert derivatives(x_dn, CRUISE_CONTROLS, NOMINAL)[Q] > base


def test_gravity_along_the_flight_path():
    # Tilting the flight path by gamma at the same alpha changes Vdot by -g sin(gamma) only.
    gamma = math.radians(5.0)
    x = CRUISE_STATE.copy()
    x[THETA] += gamma
    level = derivatives(CRUISE_STATE, CRUISE_CONTROLS, NOMINAL)
    climbing = derivatives(x, CRUISE_CONTROLS, NOMINAL)
    assert climbing[V] - level[V] == pytest.approx(-NOMINAL.g_mps2 * math.sin(gamma), rel=1e-9)


def test_no_airspeed_gives_nan_not_an_exception():
    x = CRUISE_STATE.copy()
    x[V] = 0.0
    assert np.all(np.isnan(derivatives(x, CRUISE_CONTROLS, NOMINAL)))
    f0, g0 = control_affine(x, NOMINAL)
    assert np.all(np.isnan(f0)) and np.all(np.isnan(g0))
