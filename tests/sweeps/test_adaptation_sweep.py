"""Motion sweep cells: the swept setting lands where the study reads it, and the data of the
first problems cut from costs computed for more problems equals the costs computed on them."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.motion.costs import assemble_first, cost_pairs, cost_shard, first_problems
from primsel.motion.domain import make_domain
from primsel.motion.problem_files import pack_paths, pack_problems
from primsel.motion.study import pool_problems
from primsel.sweeps.adaptation import motion_cell_setup

ADAPT = {
    "resolution": 0.05,
    "sigma_deg": 5.0,
    "taper": 20,
    "merge_gap": 20,
    "max_rounds": 25,
    "length_cap": 4.0,
    "time_limit_s": None,
}


def test_cell_setup_replaces_exactly_the_swept_setting():
    adapt, trials, edges = motion_cell_setup("max_rounds", 100.0, ADAPT, 100, 20)
    assert adapt == {**ADAPT, "max_rounds": 100} and isinstance(adapt["max_rounds"], int)
    assert (trials, edges) == (100, 20)
    assert ADAPT["max_rounds"] == 25  # the study's settings are not modified
    assert motion_cell_setup("sigma_deg", 2.5, ADAPT, 100, 20)[0]["sigma_deg"] == 2.5
    assert motion_cell_setup("n_trials", 30, ADAPT, 100, 20)[1:] == (30, 20)
    assert motion_cell_setup("edges_per_problem", 5, ADAPT, 100, 20)[1:] == (100, 5)
    with pytest.raises(ValueError, match="unknown motion sweep parameter 'budget'"):
        motion_cell_setup("budget", 10, ADAPT, 100, 20)
    with pytest.raises(ValueError, match="integers"):
        motion_cell_setup("taper", 2.5, ADAPT, 100, 20)


def test_first_problems_cuts_every_pool_array():
    arrays = {"grid": np.zeros((4, 2))}
    for split, n in (("train", 7), ("test", 5)):
        arrays[f"{split}_X"] = np.arange(n * 3.0).reshape(n, 3)
        arrays[f"{split}_centres"] = np.zeros((n, 2, 2))
        arrays[f"{split}_radii"] = np.zeros((n, 2))
        arrays[f"{split}_counts"] = np.arange(n)
        arrays[f"{split}_n_rejected"] = np.zeros(n, dtype=int)
    cut = first_problems(arrays, 3, 2)
    np.testing.assert_array_equal(cut["train_X"], arrays["train_X"][:3])
    np.testing.assert_array_equal(cut["test_counts"], [0, 1])
    assert cut["train_centres"].shape == (3, 2, 2) and cut["grid"] is arrays["grid"]
    with pytest.raises(ValueError, match=r"n_test must lie in \[1, 5\]"):
        first_problems(arrays, 3, 6)


def _problem_arrays(problems, n_train):
    out = {"grid": np.zeros((4, 2))}
    for split, chunk in (("train", problems[:n_train]), ("test", problems[n_train:])):
        for key, v in pack_problems(chunk).items():
            out[f"{split}_{key}"] = v
        out[f"{split}_X"] = np.arange(len(chunk) * 3.0).reshape(len(chunk), 3)
    return out


def _shards(paths, arrays, counts, adapt, halves):
    """Cost shards of the first ``counts[split]`` problems of each split (in two halves)."""
    domain = make_domain()  # the default arm
    shards = {}
    for split, n in counts.items():
        prob, prim = cost_pairs(split, 3, n, len(paths), 2)
        cuts = (slice(0, prob.size // 2), slice(prob.size // 2, None)) if halves else (slice(None),)
        shards[split] = [
            cost_shard(
                paths,
                pool_problems(arrays, split, domain)[:n],
                prob[c],
                prim[c],
                split=split,
                seed=3,
                n_trials=6,
                params=domain.adapt_params(adapt),
                domain=domain,
            )[0]
            for c in cuts
        ]
    return shards


def test_the_first_problems_cut_from_more_problems_costs_equal_their_own_costs(tiny_library):
    """The reuse is exact: a cell that keeps the first problems of the study's cost stage
    has the arrays of costs computed on those problems alone."""
    paths, problems = tiny_library
    adapt = {**ADAPT, "max_rounds": 8}
    arrays = _problem_arrays(problems, 8)  # 8 training, 4 test problems
    library = {
        "candidate_ids": np.arange(len(paths), dtype=np.int64),
        "X": np.arange(len(paths) * 3.0).reshape(len(paths), 3),
        **{f"problem_{k}": v for k, v in pack_problems(problems[:4]).items()},
        **pack_paths(paths),
    }
    more = _shards(paths, arrays, {"train": 8, "test": 4}, adapt, halves=True)
    own = _shards(paths, arrays, {"train": 5, "test": 3}, adapt, halves=False)
    reused, summary = assemble_first(
        arrays, library, more["train"], more["test"], n_train=5, n_test=3
    )
    computed, summary2 = assemble_first(
        arrays, library, own["train"], own["test"], n_train=5, n_test=3
    )
    assert reused.keys() == computed.keys() and summary == summary2
    for key in computed:
        np.testing.assert_array_equal(reused[key], computed[key], err_msg=key)
    assert reused["test_cost"].shape == (3, 4) and reused["train_X"].shape[0] == 5
    # a graded comparison: some pairs collide and are neither always nor never adapted
    assert np.any((computed["test_cost"] > 0) & (computed["test_cost"] < 1))
