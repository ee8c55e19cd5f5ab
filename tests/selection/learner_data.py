"""Small datasets with a known answer, shared by the learner tests."""

import numpy as np


def synthetic(seed, n=40, k=4, alpha=2.0, n_noise=3, keep=None):
    """Paper-style data: raw U[0,1]^10, features raw**alpha + noise columns, cost = raw dist."""
    r = np.random.default_rng(seed)
    p_raw, x_raw = r.random((k, 10)), r.random((n, 10))
    P = np.hstack([p_raw**alpha, r.random((k, n_noise))])
    X = np.hstack([x_raw**alpha, r.random((n, n_noise))])
    cost = np.linalg.norm(x_raw[:, None] - p_raw[None], axis=2)
    if keep is not None:
        cost[r.random(cost.shape) > keep] = np.nan
    return P, X, cost


def noise_dim_data(seed, n=300, k=6, noise_amp=5.0):
    """Cost depends on dimension 0 only; dimension 1 is large-amplitude noise."""
    r = np.random.default_rng(seed)

    def draw(m):
        return np.column_stack([r.random(m), noise_amp * r.random(m)])

    P, X, T = draw(k), draw(n), draw(400)
    cost = np.abs(X[:, None, 0] - P[None, :, 0])
    test_cost = np.abs(T[:, None, 0] - P[None, :, 0])
    return P, X, cost, T, test_cost
