"""Sweep cells and tables: every sweep value carries an interval and a comparison."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from primsel.report.sweeps import sweep_markdown
from primsel.sweeps.cells import evaluate_cell, sweep_table

INTERVALS = {"level": 0.9, "n_resamples": 500, "seed": 0}


def _records(losses: dict[str, list[float]], value: float) -> list[dict]:
    return [
        {"param": "alpha", "value": value, "learner": name, "seed": s, "test_loss": loss}
        for name, seq in losses.items()
        for s, loss in enumerate(seq)
    ]


def test_seed_table_has_the_student_t_interval_and_the_paired_difference():
    a, e = [0.10, 0.14, 0.12, 0.20], [0.30, 0.31, 0.25, 0.40]
    evals = pd.DataFrame(_records({"euclidean": e, "lmnn_local": a}, 2.0))
    table = sweep_table(evals, 0.9).set_index("learner")
    half = stats.t.ppf(0.95, 3) * np.std(a, ddof=1) / 2.0
    row = table.loc["lmnn_local"]
    assert row["test_loss_lo"] == pytest.approx(np.mean(a) - half)
    assert row["test_loss_hi"] == pytest.approx(np.mean(a) + half)
    d = np.subtract(a, e)
    dhalf = stats.t.ppf(0.95, 3) * np.std(d, ddof=1) / 2.0
    assert row["reference"] == "euclidean"
    assert row["diff"] == pytest.approx(d.mean())
    assert row["diff_hi"] == pytest.approx(d.mean() + dhalf) and row["beats"]
    assert table.loc["euclidean", "diff"] == 0.0 and not table.loc["euclidean", "beats"]


def _motion_like(rng, n=120, k=6):
    """A one-replicate dataset where the cost is a function of the features."""
    P = rng.random((k, 3))
    X_train, X_test = rng.random((200, 3)), rng.random((n, 3))

    def cost(X):
        return np.clip(((X[:, None, :] - P[None]) ** 2).sum(-1) / 3.0, 0.0, 1.0)

    train = cost(X_train)
    return {
        "primitives": P,
        "train_X": X_train,
        "train_cost": train,
        "test_X": X_test,
        "test_cost": cost(X_test),
    }


def test_one_replicate_cell_carries_the_bootstrap_over_its_test_problems(rng):
    data = _motion_like(rng)
    params = {"random": {"random_state": 0}, "euclidean": {}, "constant": {}}
    records = evaluate_cell([(0, data)], 0.1, params, intervals=INTERVALS)
    by = {r["learner"]: r for r in records}
    for r in records:
        assert r["test_loss_lo"] <= r["test_loss"] <= r["test_loss_hi"]
    # Euclidean recovers the nearest primitive of a distance cost: clearly better than random
    assert by["random"]["diff_vs_euclidean_lo"] > 0 and not by["random"]["beats_euclidean"]
    assert by["euclidean"]["beats_constant"]
    evals = pd.DataFrame(records).assign(param="max_rounds", value=50)
    table = sweep_table(evals, 0.9).set_index("learner")
    assert (table["n_seeds"] == 1).all() and (table["reference"] == "constant").all()
    assert table.loc["euclidean", "diff"] == pytest.approx(by["euclidean"]["diff_vs_constant"])
    md = sweep_markdown(table.reset_index(), [50], "t", 0.9)
    assert "paired bootstrap" in md and "against constant" in md
    assert f"[{by['euclidean']['test_loss_lo']:.3f}," in md


def test_without_intervals_the_cell_has_no_interval_columns(rng):
    records = evaluate_cell([(0, _motion_like(rng))], 0.1, {"euclidean": {}})
    assert "test_loss_lo" not in records[0]
