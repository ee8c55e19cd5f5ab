"""Intervals on the comparisons: paired bootstrap over problems, Student-t over seeds."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from primsel.intervals import (
    bootstrap_mean_interval,
    paired_comparison_columns,
    per_problem_regret,
    pooled_regrets,
    seed_comparison_rows,
    seed_paired_difference,
)


def test_regret_is_the_chosen_cost_minus_the_row_minimum():
    cost = np.array([[0.2, 0.5, 0.1], [0.0, 0.3, 0.3]])
    np.testing.assert_allclose(per_problem_regret(cost, [1, 2]), [0.4, 0.3])
    with pytest.raises(ValueError, match="complete"):
        per_problem_regret(np.array([[np.nan, 0.1]]), [0])
    with pytest.raises(ValueError, match="shape"):
        per_problem_regret(cost, [0])


def test_bootstrap_interval_matches_a_hand_written_percentile_bootstrap(rng):
    v = rng.exponential(size=400)
    lo, hi = bootstrap_mean_interval(v, level=0.9, n_resamples=4000, seed=3)
    # an independent resampling loop: the two agree to Monte-Carlo error
    idx = np.random.default_rng(99).integers(0, v.size, size=(4000, v.size))
    ref_lo, ref_hi = np.quantile(v[idx].mean(axis=1), [0.05, 0.95])
    se = v.std(ddof=1) / np.sqrt(v.size)
    assert abs(lo - ref_lo) < 0.15 * se and abs(hi - ref_hi) < 0.15 * se
    # and both are close to the normal-theory interval for a sample this large
    z = stats.norm.ppf(0.95)
    assert abs(lo - (v.mean() - z * se)) < 0.3 * se
    assert bootstrap_mean_interval(v, seed=3) == bootstrap_mean_interval(v, seed=3)


def test_constant_values_give_a_degenerate_interval():
    assert bootstrap_mean_interval(np.full(5, 0.25)) == (0.25, 0.25)
    with pytest.raises(ValueError, match="level"):
        bootstrap_mean_interval([1.0, 2.0], level=1.0)
    with pytest.raises(ValueError, match="finite"):
        bootstrap_mean_interval([1.0, np.nan])


def test_pairing_detects_a_small_shift_that_unpaired_intervals_cannot(rng):
    hard = rng.uniform(0, 1, size=300)  # per-problem difficulty, shared by both methods
    a = hard + 0.02
    b = hard
    cols = paired_comparison_columns({"euclidean": b, "learned": a, "constant": b + 0.05})
    learned = cols["learned"]
    assert learned["diff_vs_euclidean"] == pytest.approx(0.02)
    # every per-problem difference is exactly 0.02: the paired interval collapses on it
    assert learned["diff_vs_euclidean_lo"] == pytest.approx(0.02)
    assert not learned["beats_euclidean"] and learned["beats_constant"]
    # while the two methods' own intervals overlap
    assert learned["test_loss_lo"] < cols["euclidean"]["test_loss_hi"]
    assert cols["euclidean"]["diff_vs_euclidean"] == 0 and not cols["euclidean"]["beats_euclidean"]


def test_a_noisy_difference_is_beaten_only_when_the_interval_excludes_zero(rng):
    base = rng.uniform(0, 1, 500)
    better = base - 0.1 + rng.normal(0, 0.05, 500)
    noise = rng.normal(0, 0.05, 500)
    tie = base + noise - noise.mean()  # mean difference exactly zero
    cols = paired_comparison_columns({"euclidean": base, "better": better, "tie": tie})
    assert cols["better"]["beats_euclidean"]
    assert cols["better"]["diff_vs_euclidean_hi"] < 0
    lo, hi = cols["tie"]["diff_vs_euclidean_lo"], cols["tie"]["diff_vs_euclidean_hi"]
    assert lo < 0 < hi and not cols["tie"]["beats_euclidean"]
    assert "beats_constant" not in cols["tie"]  # no constant row: no constant columns
    with pytest.raises(ValueError, match="same problems"):
        paired_comparison_columns({"a": np.zeros(3), "b": np.zeros(4)})


def test_seed_difference_is_students_t_on_the_paired_differences():
    a = np.array([0.10, 0.12, 0.11, 0.15])
    b = np.array([0.20, 0.19, 0.25, 0.22])
    r = seed_paired_difference(a, b, level=0.9)
    d = a - b
    half = stats.t.ppf(0.95, 3) * d.std(ddof=1) / 2.0
    assert r["diff"] == pytest.approx(d.mean())
    assert (r["diff_lo"], r["diff_hi"]) == pytest.approx((d.mean() - half, d.mean() + half))
    assert r["beats"]
    one = seed_paired_difference([0.1], [0.2])
    assert np.isnan(one["diff_lo"]) and not one["beats"]


def test_seed_comparison_takes_the_best_cost_predictor_per_dataset():
    records = []
    losses = {"euclidean": 0.3, "lmnn_local": 0.2, "cost_ridge": 0.1, "cost_boosted": 0.05}
    for dataset, shift in (("a", 0.0), ("b", 0.2)):
        for seed in range(3):
            for name, loss in losses.items():
                value = loss + 0.01 * seed + (shift if name == "cost_boosted" else 0.0)
                records.append(
                    {"dataset": dataset, "learner": name, "seed": seed} | {"test_loss": value}
                )
    rows = seed_comparison_rows(records, ("cost_ridge", "cost_boosted"))
    refs = {(r["dataset"], r["reference_kind"]): r["reference"] for r in rows}
    assert refs[("a", "best cost predictor")] == "cost_boosted"
    assert refs[("b", "best cost predictor")] == "cost_ridge"  # 0.25 > 0.1 on dataset b
    lmnn = [r for r in rows if r["learner"] == "lmnn_local" and r["dataset"] == "a"]
    by_kind = {r["reference_kind"]: r for r in lmnn}
    assert by_kind["euclidean"]["diff"] == pytest.approx(-0.1) and by_kind["euclidean"]["beats"]
    assert by_kind["best cost predictor"]["diff"] == pytest.approx(0.15)
    assert not any(r["learner"] == r["reference"] for r in rows)


def test_pooled_regrets_concatenate_seeds_in_order():
    c0 = np.array([[0.0, 1.0], [0.5, 0.2]])
    c1 = np.array([[0.3, 0.1, 0.9]])
    pooled = pooled_regrets({"m": [np.array([1, 0]), np.array([2])]}, [c0, c1])
    np.testing.assert_allclose(pooled["m"], [1.0, 0.3, 0.8])
