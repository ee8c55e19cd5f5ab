"""Motion sweep cells: the swept setting lands where the study reads it."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.extensions.adaptation_sweep import first_problems, motion_cell_setup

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
