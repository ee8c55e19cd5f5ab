"""Shared fixtures: small synthetic datasets."""

import numpy as np
import pytest

from primsel.synthetic import SyntheticSpec, make_synthetic


@pytest.fixture(scope="session")
def noisy_small():
    """A small Noisy dataset (k=5, 300 train, 200 test) for fast learner tests."""
    return make_synthetic(
        SyntheticSpec(n_primitives=5, dim=4, alpha=2.0, noise_dims=2, n_train=300, n_test=200),
        seed=3,
    )


@pytest.fixture()
def rng():
    return np.random.default_rng(12345)
