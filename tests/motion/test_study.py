"""The study pipeline helpers behind the library-size scaling: prefixes, pairs, assembly."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.motion.adaptation import AdaptParams
from primsel.motion.costs import assemble_data, cost_pairs, cost_shard
from primsel.motion.problems import pack_paths, pack_problems
from primsel.motion.study import library_prefix


def fake_library(problems, paths, d=3):
    return {
        "candidate_ids": np.arange(len(paths), dtype=np.int64) * 2,
        "X": np.arange(len(paths) * d, dtype=float).reshape(len(paths), d),
        **{f"problem_{k}": v for k, v in pack_problems(problems).items()},
        **pack_paths(paths),
    }


def test_library_prefix_cuts_rows_and_packed_paths(tiny_library):
    paths, problems = tiny_library
    lib = fake_library(problems[:4], paths)
    pre = library_prefix(lib, 2)
    assert pre["X"].shape[0] == 2 and pre["candidate_ids"].tolist() == [0, 2]
    assert pre["path_offsets"].tolist() == lib["path_offsets"][:3].tolist()
    np.testing.assert_array_equal(pre["path_points"], np.concatenate(paths[:2]))
    np.testing.assert_array_equal(pre["problem_radii"], lib["problem_radii"][:2])
    full = library_prefix(lib, 4)
    for key, value in lib.items():
        np.testing.assert_array_equal(full[key], value)
    for bad in (0, 5, 2.0):
        with pytest.raises(ValueError, match="prefix"):
            library_prefix(lib, bad)


def test_scaling_pairs_reproduce_the_main_edges_and_add_only_new_test_columns():
    main = cost_pairs("train", 3, 6, 10, 4)
    again = cost_pairs("train", 3, 6, 10, 4, first_test_primitive=10)
    for a, b in zip(main, again, strict=True):
        np.testing.assert_array_equal(a, b)
    prob, prim = cost_pairs("train", 3, 6, 25, 4)
    assert prim.max() < 25 and np.bincount(prob).tolist() == [4] * 6
    prob, prim = cost_pairs("test", 3, 5, 14, 4, first_test_primitive=10)
    assert sorted(set(zip(prob.tolist(), prim.tolist(), strict=True))) == [
        (i, j) for i in range(5) for j in range(10, 14)
    ]
    assert cost_pairs("test", 3, 5, 8, 4, first_test_primitive=10)[0].size == 0  # nothing new
    full = cost_pairs("test", 3, 2, 3, 4)
    assert full[0].tolist() == [0, 0, 0, 1, 1, 1] and full[1].tolist() == [0, 1, 2] * 2
    with pytest.raises(ValueError, match="split"):
        cost_pairs("valid", 3, 5, 8, 4)


def test_a_pairs_cost_does_not_depend_on_which_shard_computes_it(tiny_library, arm):
    """Why columns can be reused between library sizes: costs are keyed by stable ids."""
    paths, problems = tiny_library
    params = AdaptParams(max_rounds=5)
    kw = {"split": "test", "seed": 1, "n_trials": 6, "params": params, "arm": arm}
    big, _ = cost_shard(paths, problems, np.array([0, 2, 5, 5]), np.array([1, 3, 0, 2]), **kw)
    alone, _ = cost_shard(paths, problems, np.array([5]), np.array([0]), **kw)
    assert alone["rate"][0] == big["rate"][2]


def _shard(pairs, rates):
    prob, prim = (np.array(c, dtype=np.int64) for c in zip(*pairs, strict=True))
    n = len(pairs)
    return {
        "pair_problem": prob,
        "pair_primitive": prim,
        "rate": np.asarray(rates, dtype=float),
        "colliding": np.ones(n, dtype=bool),
        "endpoint_collisions": np.zeros(n, dtype=bool),
        "cap_hits": np.zeros(n, dtype=np.int64),
        "mean_rounds": np.ones(n),
        "mean_checks": np.full(n, 7.0),
    }


def _problem_arrays(problems, n_train, n_test):
    out = {"grid": np.zeros((4, 2))}
    for split, chunk in (("train", problems[:n_train]), ("test", problems[n_train:][:n_test])):
        for k, v in pack_problems(chunk).items():
            out[f"{split}_{k}"] = v
        out[f"{split}_X"] = np.ones((len(chunk), 3))
    return out


def test_assemble_data_keeps_the_library_columns_and_counts_rows_without_edges(tiny_library):
    paths, problems = tiny_library
    lib = library_prefix(fake_library(problems[:4], paths), 2)
    arrays = _problem_arrays(problems, 3, 2)
    # training: problem 0 has edges 0 and 3 (3 lies beyond the library), problem 2 only 3
    train = _shard([(0, 0), (0, 3), (1, 1), (2, 3)], [0.2, 0.9, 1.0, 0.0])
    test = _shard([(i, j) for i in range(2) for j in range(4)], np.linspace(0, 1, 8))
    data, summary = assemble_data(arrays, lib, [train], [test])
    assert data["test_cost"].shape == (2, 2) and data["train_cost"].shape == (3, 2)
    np.testing.assert_array_equal(data["test_cost"], np.linspace(0, 1, 8).reshape(2, 4)[:, :2])
    np.testing.assert_array_equal(data["train_cost"][0], [0.2, np.nan])
    assert np.isnan(data["train_cost"][2]).all()
    assert summary["train"]["problems_without_edges"] == 1
    assert summary["train"]["n_pairs"] == 2
    np.testing.assert_array_equal(data["primitives"], lib["X"])
    with pytest.raises(ValueError, match="2 of 4 .* missing"):
        assemble_data(arrays, lib, [train], [_shard([(0, 0), (0, 1)], [0.0, 0.5])])
