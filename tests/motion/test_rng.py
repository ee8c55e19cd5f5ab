"""The counter-based generator of the adaptation trials: identical in numba and numpy, and its
normals are standard normal (moments, tails, KS) with independent halves of a pair."""

import math

import numba
import numpy as np
import pytest
from scipy import stats

from primsel.motion.rng import (
    log,
    log_np,
    normal_pair,
    normal_pair_np,
    seed_key,
    trial_key,
    trial_key_np,
    uniform,
    uniform_np,
)

N_PAIRS = 100_000  # 200k normals per stream layout


@numba.njit(cache=False)
def _numba_normals(key, n):
    out = np.empty((n, 2))
    for k in range(n):
        out[k, 0], out[k, 1] = normal_pair(key, 2 * k)
    return out


@numba.njit(cache=False)
def _numba_keys(seed_key_, n):
    out = np.empty(n, dtype=np.uint64)
    for t in range(n):
        out[t] = trial_key(seed_key_, 3, 5, t)
    return out


def _one_key_stream():
    """One trial's stream: pairs at counters 0, 2, 4, ... (how a trial draws them)."""
    key = trial_key_np(seed_key(0, "test-rng"), 1, 2, 0)
    return normal_pair_np(key, 2 * np.arange(N_PAIRS))


def _many_key_stream():
    """The first pair of many trials: keys of consecutive trial indices, counter 0."""
    keys = trial_key_np(seed_key(0, "test-rng"), 3, 5, np.arange(N_PAIRS))
    return normal_pair_np(keys, np.zeros(N_PAIRS, dtype=np.int64))


def test_numba_and_numpy_draw_identical_bits():
    sk = seed_key(7, "adapt-test")
    keys = _numba_keys(sk, 500)
    np.testing.assert_array_equal(keys, trial_key_np(sk, 3, 5, np.arange(500)))
    key = keys[17]
    z = _numba_normals(key, 2000)
    z0, z1 = normal_pair_np(key, 2 * np.arange(2000))
    np.testing.assert_array_equal(z[:, 0], z0)
    np.testing.assert_array_equal(z[:, 1], z1)
    for c in (0, 1, 99, 2**40):
        assert uniform(key, c) == uniform_np(key, c)
    x = np.array([1e-300, 1e-16, 0.3, 0.5, 1.0, 2.0, math.e, 1e10])
    np.testing.assert_array_equal([log(v) for v in x], log_np(x))


def test_log_is_accurate_over_the_range_of_the_uniforms():
    x = np.concatenate([np.geomspace(2.0**-54, 1.0, 5000), np.linspace(0.5, 1.0, 5000)])
    np.testing.assert_allclose(log_np(x), np.log(x), rtol=4e-16, atol=1e-300)


def test_uniforms_are_uniform_on_the_open_interval():
    key = trial_key_np(seed_key(1, "test-rng"), 0, 0, 0)
    u = uniform_np(key, np.arange(200_000))
    assert u.min() > 0.0 and u.max() < 1.0
    assert stats.kstest(u, "uniform").pvalue > 1e-3
    assert abs(u.mean() - 0.5) < 4 * math.sqrt(1 / 12 / u.size)


@pytest.mark.parametrize("stream", [_one_key_stream, _many_key_stream])
def test_normals_have_standard_moments_and_tails(stream):
    z0, z1 = stream()
    z = np.concatenate([z0, z1])
    n = z.size
    assert n == 2 * N_PAIRS and np.isfinite(z).all()
    assert abs(z.mean()) < 0.01  # sd of the mean: 1 / sqrt(n) = 0.0022
    assert abs(z.var() - 1.0) < 0.02  # sd of the variance: sqrt(2 / n) = 0.0032
    for t in (2.0, 3.0):
        p = 2 * stats.norm.sf(t)  # 0.0455, 0.0027
        tol = 5 * math.sqrt(p * (1 - p) / n)  # five binomial standard deviations
        assert abs(np.mean(np.abs(z) > t) - p) < tol, t
    # beyond 4 sd: Poisson with mean n * 6.3e-5 = 12.7
    assert 1 <= int((np.abs(z) > 4.0).sum()) <= 35
    assert abs(stats.skew(z)) < 5 * math.sqrt(6 / n)
    assert abs(stats.kurtosis(z)) < 5 * math.sqrt(24 / n)
    assert stats.kstest(z, "norm").pvalue > 1e-3
    for half in (z0, z1):  # each half alone is standard normal too
        assert stats.kstest(half, "norm").pvalue > 1e-3


@pytest.mark.parametrize("stream", [_one_key_stream, _many_key_stream])
def test_the_two_halves_and_neighbouring_pairs_are_independent(stream):
    z0, z1 = stream()
    bound = 5 / math.sqrt(z0.size)  # five standard deviations of a correlation of 0
    assert abs(np.corrcoef(z0, z1)[0, 1]) < bound
    assert abs(np.corrcoef(z0**2, z1**2)[0, 1]) < 2 * bound  # no dependence through r
    assert abs(np.corrcoef(z0[:-1], z0[1:])[0, 1]) < bound
    assert abs(np.corrcoef(z1[:-1], z0[1:])[0, 1]) < bound
    # the pair's angle is uniform and its radius is Rayleigh: r^2 ~ chi^2 with 2 dof
    angle = np.arctan2(z1, z0)
    assert stats.kstest(angle, stats.uniform(-math.pi, 2 * math.pi).cdf).pvalue > 1e-3
    assert stats.kstest(z0**2 + z1**2, stats.chi2(2).cdf).pvalue > 1e-3


def test_streams_of_different_keys_differ():
    sk = seed_key(0, "test-rng")
    a = normal_pair_np(trial_key_np(sk, 1, 2, 0), 2 * np.arange(1000))[0]
    b = normal_pair_np(trial_key_np(sk, 1, 2, 1), 2 * np.arange(1000))[0]
    c = normal_pair_np(trial_key_np(seed_key(0, "other"), 1, 2, 0), 2 * np.arange(1000))[0]
    assert abs(np.corrcoef(a, b)[0, 1]) < 5 / math.sqrt(1000)
    assert abs(np.corrcoef(a, c)[0, 1]) < 5 / math.sqrt(1000)
    assert not np.isin(a, b).any()  # not even a shifted copy of one another
