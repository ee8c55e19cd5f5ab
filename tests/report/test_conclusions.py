"""The generated conclusions and the interval tables: statements follow the intervals."""

from __future__ import annotations

import pandas as pd

from primsel.report.conclusions import (
    motion_conclusions,
    scaling_conclusions,
    synthetic_conclusions,
)
from primsel.report.tables import interval_markdown, seed_comparison_markdown


def _paired(rows):
    cols = ["dataset", "reference_kind", "reference", "learner", "diff", "diff_lo", "diff_hi"]
    df = pd.DataFrame(rows, columns=[*cols, "beats"])
    df["n_seeds"] = 3
    return df


def test_synthetic_conclusions_follow_the_intervals_not_the_means():
    summary = pd.DataFrame(
        {
            "learner": ["euclidean", "lmnn_local", "kissme_local", "cost_ridge"],
            "dataset": "noisy",
            "test_loss_mean": [0.07, 0.02, 0.03, 0.01],
        }
    )
    paired = _paired(
        [
            ("noisy", "euclidean", "euclidean", "lmnn_local", -0.05, -0.07, -0.03, True),
            ("noisy", "euclidean", "euclidean", "kissme_local", -0.04, -0.09, 0.01, False),
            # lower mean than the predictor would be needed to win; here it is higher but
            # the interval straddles zero: no difference, and no win is claimed
            ("noisy", "best cost predictor", "cost_ridge", "lmnn_local", 0.01, -0.01, 0.03, False),
        ]
    )
    body, wins = synthetic_conclusions([(summary, paired, ["noisy"])])
    assert "Ridge cost per primitive * (0.010)" in body
    assert "-0.050 [-0.070, -0.030] (better)" in body
    assert "no difference at this level" in body
    assert "| 1 of 2 |" in body  # one of the two learned metrics present beats Euclidean
    assert wins == []
    paired.loc[2, ["diff", "diff_lo", "diff_hi"]] = [-0.02, -0.03, -0.01]
    assert synthetic_conclusions([(summary, paired, ["noisy"])])[1] == ["Noisy"]


def _baselines():
    return pd.DataFrame(
        {
            "method": [
                "euclidean",
                "lmnn_local",
                "direct_global",
                "constant",
                "cost_ridge",
                "fullscan",
            ],
            "test_loss": [0.30, 0.17, 0.22, 0.19, 0.08, 0.02],
            "beats_euclidean": [False, True, False, True, True, True],
            "beats_constant": [False, False, False, False, True, True],
            "best_predictor": "cost_ridge",
            "diff_vs_best_predictor": [0.22, 0.09, 0.14, 0.11, 0.0, -0.06],
            "diff_vs_best_predictor_lo": [0.18, 0.06, 0.1, 0.08, 0.0, -0.08],
            "diff_vs_best_predictor_hi": [0.26, 0.12, 0.18, 0.14, 0.0, -0.04],
        }
    )


def test_motion_conclusions_name_the_pick_and_count_only_interval_wins():
    times = {"cost_ridge": 2e-5, "lmnn_local": 4e-5, "fullscan": 4e-4}
    lines = "\n".join(motion_conclusions(_baselines(), times, 0.9))
    assert "**Pick**: Ridge cost per primitive *" in lines
    assert "The lowest of all methods: Full scan (fewest invalid states) *" in lines
    assert "1 of 2 beat it (LMNN local)" in lines  # learned metrics present: lmnn, direct
    assert "0 of 3 of the paper's learners beat it." in lines
    assert "LMNN local − Ridge cost per primitive * = +0.090 [+0.060, +0.120] (worse)" in lines
    assert "0.040 ms against 0.020 ms" in lines


def test_scaling_conclusions_per_size_and_selection_time_at_the_largest():
    losses = pd.concat([_baselines().assign(size=s) for s in (50, 100)])
    times = pd.DataFrame(
        {
            "size": [100, 100, 100],
            "method": ["lmnn_local", "cost_ridge", "euclidean"],
            "single_median_s": [5e-5, 3e-5, 1e-5],
        }
    )
    lines = scaling_conclusions(losses, times)
    assert lines[0].count("LMNN local − Ridge cost per primitive *") == 2
    assert "fastest paper learner, Euclidean, 0.010 ms" in lines[1]
    assert "Ridge cost per primitive *, 0.030 ms" in lines[1]


def test_interval_markdown_marks_beats_and_not_from_paper_rows():
    table = pd.DataFrame(
        {
            "method": ["euclidean", "cost_ridge"],
            "test_loss": [0.3, 0.08],
            "test_loss_lo": [0.27, 0.06],
            "test_loss_hi": [0.33, 0.1],
            "diff_vs_euclidean": [0.0, -0.22],
            "diff_vs_euclidean_lo": [0.0, -0.25],
            "diff_vs_euclidean_hi": [0.0, -0.19],
            "beats_euclidean": [False, True],
        }
    )
    md = interval_markdown(table, "T", 0.9)
    assert (
        "| Ridge cost per primitive * | 0.080 [0.060, 0.100] | -0.220 [-0.250, -0.190] | yes |"
        in md
    )
    assert "| Euclidean | 0.300 [0.270, 0.330] | +0.000 [+0.000, +0.000] |  |" in md
    assert "not from the paper" in md and "90 % paired bootstrap" in md


def test_seed_comparison_markdown_marks_better_and_worse():
    paired = _paired(
        [
            ("basic", "euclidean", "euclidean", "random", 0.1, 0.05, 0.15, False),
            ("basic", "euclidean", "euclidean", "lmnn_local", -0.1, -0.15, -0.05, True),
        ]
    )
    md = seed_comparison_markdown(paired, ["basic"], 0.9)
    assert "+0.100 [+0.050, +0.150] worse" in md
    assert "-0.100 [-0.150, -0.050] **better**" in md
    assert "Test loss minus Euclidean's" in md
