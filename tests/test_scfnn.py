"""The SCFNN bound estimator: self-construction, adaptive laws, projection, FBF gradients."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aircraft.errors import FtacError
from ftac.scfnn import SCFNN, fbf, fbf_gradients, grid_centres


def _net(**kw):
    net = SCFNN(2, **kw)
    net.reset()
    return net


def test_starts_empty_and_first_input_creates_a_zero_weight_rule():
    net = _net()
    assert net.n_rules_ == 0
    assert net.weights_.shape == (0,) and net.centres_.shape == (0, 2)
    out = net.estimate(np.array([0.3, -0.2]))
    assert net.n_rules_ == 1
    np.testing.assert_array_equal(net.centres_[0], [0.3, -0.2])
    np.testing.assert_array_equal(net.widths_[0], [net.width_init] * 2)
    assert net.weights_[0] == 0.0 and out == 0.0


def test_generation_threshold_is_the_corrected_test():
    # A rule is created exactly when no rule fires above eps1: D_min > ln(1/eps1).
    eps1, sigma = 0.25, 0.5
    net = _net(generation_firing=eps1, width_init=sigma)
    net.estimate(np.zeros(2))
    radius = sigma * math.sqrt(math.log(1.0 / eps1))
    net.estimate(np.array([0.99 * radius, 0.0]))  # fires at more than eps1: no new rule
    assert net.n_rules_ == 1
    net.estimate(np.array([1.01 * radius, 0.0]))  # fires below eps1: new rule
    assert net.n_rules_ == 2


def test_grows_on_novel_inputs_and_never_exceeds_cap():
    net = _net(max_rules=4)
    for k in range(10):
        net.estimate(np.array([float(k), 0.0]) * 2.0 - 4.0)
    assert net.n_rules_ == 4
    assert net.rules_created_ == 4


def test_drops_stale_rules_after_the_window():
    net = _net(removal_window_steps=20)
    net.estimate(np.array([3.0, 3.0]))
    net.estimate(np.zeros(2))  # first quiet sample of the far rule
    assert net.n_rules_ == 2
    for _ in range(18):
        net.estimate(np.zeros(2))
    assert net.n_rules_ == 2  # the far rule has been quiet for 19 samples only
    net.estimate(np.zeros(2))
    assert net.n_rules_ == 1 and net.rules_removed_ == 1
    np.testing.assert_array_equal(net.centres_[0], [0.0, 0.0])


def test_a_rule_that_fires_again_is_not_removed():
    net = _net(removal_window_steps=10)
    net.estimate(np.array([3.0, 3.0]))
    for k in range(50):
        net.estimate(np.zeros(2) if k % 5 else np.array([3.0, 3.0]))
    assert net.n_rules_ == 2


def test_adaptation_laws_known_answers():
    net = _net(weight_rate=2.0, centre_rate=1.0, width_rate=1.0, width_bounds=(0.1, 3.0))
    net.estimate(np.zeros(2))
    net.weights_[:] = 1.5
    z = np.array([0.2, -0.1])
    net.estimate(z)
    phi = float(np.exp(-np.sum((z / 0.5) ** 2)))
    c0, s0, w0 = net.centres_.copy(), net.widths_.copy(), net.weights_.copy()
    dt, drive = 0.01, 3.0
    net.adapt(drive, dt)
    dc, ds = fbf_gradients(z, c0, s0)
    np.testing.assert_allclose(net.weights_, w0 + dt * 2.0 * drive * phi, rtol=1e-12)
    np.testing.assert_allclose(net.centres_, c0 + dt * drive * w0[:, None] * dc, rtol=1e-12)
    np.testing.assert_allclose(net.widths_, s0 + dt * drive * w0[:, None] * ds, rtol=1e-12)
    # centres move towards the input, widths grow (positive weight)
    assert np.all(np.sign(net.centres_ - c0) == np.sign(z))
    assert np.all(net.widths_ > s0)


def test_frozen_centres_and_widths():
    net = _net(centre_rate=0.0, width_rate=0.0)
    net.estimate(np.zeros(2))
    for _ in range(100):
        net.estimate(np.array([0.3, 0.2]))
        net.adapt(5.0, 0.01)
    np.testing.assert_array_equal(net.centres_, [[0.0, 0.0]])
    np.testing.assert_array_equal(net.widths_, [[0.5, 0.5]])
    assert net.weights_[0] > 0.0


def test_fixed_grid_without_self_construction():
    centres = grid_centres(np.array([-1.0, -1.0]), np.array([1.0, 1.0]), 3)
    assert centres.shape == (9, 2)
    net = _net(self_construct=False, initial_centres=centres, initial_widths=1.0)
    for z in ([4.0, 4.0], [-4.0, 0.0], [0.0, 0.0]):
        net.estimate(np.array(z))
    assert net.n_rules_ == 9


@pytest.mark.parametrize("seed", range(5))
def test_fbf_gradients_match_finite_differences(seed):
    rng = np.random.default_rng(seed)
    n, m = 4, 2
    z = rng.uniform(-2, 2, m)
    c = rng.uniform(-2, 2, (n, m))
    s = rng.uniform(0.5, 2.0, (n, m))
    dc, ds = fbf_gradients(z, c, s)
    h = 1e-6
    for i in range(m):
        step = np.zeros((n, m))
        step[:, i] = h
        fd_c = (fbf(z, c + step, s) - fbf(z, c - step, s)) / (2 * h)
        fd_s = (fbf(z, c, s + step) - fbf(z, c, s - step)) / (2 * h)
        np.testing.assert_allclose(dc[:, i], fd_c, rtol=1e-6, atol=1e-10)
        np.testing.assert_allclose(ds[:, i], fd_s, rtol=1e-6, atol=1e-10)


_inputs = st.lists(
    st.tuples(
        st.floats(-20, 20), st.floats(-20, 20), st.floats(0, 200), st.booleans()
    ),
    min_size=1,
    max_size=120,
)


@settings(max_examples=60, deadline=None)
@given(_inputs)
def test_parameters_stay_in_their_projection_boxes(seq):
    # Aggressive learning rates so the bounds are actually reached.
    nets = [
        _net(weight_rate=50.0, centre_rate=20.0, width_rate=20.0, weight_bound=3.0,
             max_rules=6, removal_window_steps=15),
        _net(weight_rate=5.0, centre_rate=20.0, width_rate=20.0, weight_bound=0.9,
             output_max=0.9, max_rules=6, removal_window_steps=15),
    ]  # fmt: skip
    for z0, z1, drive, active in seq:
        for net in nets:
            out = net.estimate(np.array([z0, z1]))
            assert 0.0 <= out <= net.output_max
            if active:
                net.adapt(drive, 0.05)
            b = net.projection_bounds()
            assert net.n_rules_ <= net.max_rules
            assert np.all(np.abs(net.weights_) <= b["weight_bound"])
            assert np.all(net.centres_ >= b["centre_lower"]) and np.all(
                net.centres_ <= b["centre_upper"]
            )
            assert np.all(net.widths_ >= b["width_lower"]) and np.all(
                net.widths_ <= b["width_upper"]
            )
    assert nets[1].output_ < 1.0


def test_reset_forgets_everything():
    net = _net()
    for k in range(30):
        net.estimate(np.array([k * 0.3, 0.0]))
        net.adapt(10.0, 0.01)
    net.reset()
    assert net.n_rules_ == 0 and net.rules_created_ == 0 and net.output_ == 0.0


@pytest.mark.parametrize(
    "kw",
    [
        {"generation_firing": 1.0},
        {"removal_firing": 0.0},
        {"max_rules": 0},
        {"width_bounds": (0.0, 1.0)},
        {"width_init": 5.0},
        {"centre_bounds": (1.0, -1.0)},
        {"weight_rate": -1.0},
    ],
)
def test_bad_configuration_is_a_user_error(kw):
    with pytest.raises(FtacError):
        SCFNN(2, **kw)
