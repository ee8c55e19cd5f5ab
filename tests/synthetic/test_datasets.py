import numpy as np
import pytest

from primsel.synthetic.datasets import SyntheticSpec, keep_edges_mask, make_synthetic


def test_costs_are_unwarped_euclidean_distances():
    d = make_synthetic(SyntheticSpec(n_primitives=4, dim=3, n_train=20, n_test=7), seed=1)
    for split in ("train", "test"):
        raw, cost = d[f"{split}_raw"], d[f"{split}_cost"]
        for i in range(raw.shape[0]):
            for j in range(4):
                assert cost[i, j] == pytest.approx(
                    np.sqrt(((raw[i] - d["primitives_raw"][j]) ** 2).sum())
                )


def test_features_are_warped_raw_plus_uniform_noise():
    spec = SyntheticSpec(n_primitives=3, dim=5, alpha=5.0, noise_dims=3, n_train=50, n_test=10)
    d = make_synthetic(spec, seed=0)
    assert d["train_X"].shape == (50, 8)
    np.testing.assert_allclose(d["train_X"][:, :5], d["train_raw"] ** 5)
    np.testing.assert_allclose(d["primitives"][:, :5], d["primitives_raw"] ** 5)
    noise = d["train_X"][:, 5:]
    assert noise.min() >= 0 and noise.max() <= 1
    # the noise is independent of the raw coordinates: the cost ignores it entirely
    assert abs(np.corrcoef(noise[:, 0], d["train_raw"][:, 0])[0, 1]) < 0.4
    assert np.all((d["train_raw"] >= 0) & (d["train_raw"] <= 1))


def test_same_seed_same_data_and_common_random_numbers():
    a = make_synthetic(SyntheticSpec(alpha=2.0), seed=5)
    b = make_synthetic(SyntheticSpec(alpha=2.0), seed=5)
    c = make_synthetic(SyntheticSpec(alpha=5.0), seed=5)
    big = make_synthetic(SyntheticSpec(n_train=3000), seed=5)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    np.testing.assert_array_equal(a["train_raw"], c["train_raw"])  # only the warp differs
    np.testing.assert_array_equal(big["train_raw"][:1000], a["train_raw"])  # x10 extends
    other = make_synthetic(SyntheticSpec(alpha=2.0), seed=6)
    assert not np.array_equal(a["train_raw"], other["train_raw"])


def test_edge_subsampling_exact_count_nested_and_test_complete():
    n, k = 1000, 10
    m20 = keep_edges_mask(n, k, 0.2, seed=0)
    m5 = keep_edges_mask(n, k, 0.05, seed=0)
    assert m20.sum() == 2000 and m5.sum() == 500
    assert np.all(m20[m5])  # the 5% edges are among the 20% edges
    d = make_synthetic(SyntheticSpec(edge_fraction=0.05), seed=0)
    assert np.isnan(d["train_cost"]).sum() == n * k - 500
    np.testing.assert_array_equal(np.isnan(d["train_cost"]), ~m5)
    assert not np.isnan(d["test_cost"]).any()
    assert not np.isnan(d["train_cost_full"]).any()


@pytest.mark.parametrize(
    "bad",
    [
        dict(n_primitives=0),
        dict(alpha=0.0),
        dict(alpha=-1.0),
        dict(edge_fraction=0.0),
        dict(edge_fraction=1.5),
        dict(noise_dims=-1),
        dict(n_train=0),
    ],
)
def test_invalid_spec_is_rejected_with_the_field_name(bad):
    key = next(iter(bad))
    with pytest.raises(ValueError, match=key):
        SyntheticSpec(**bad)
