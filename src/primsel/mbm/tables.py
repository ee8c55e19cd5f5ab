"""The MotionBenchMaker study's tables, from each scenario's files.

``results/mbm/table.csv`` has one row per (scenario, method): every selector of the
scenario's Table-III-like table (``table3_baselines.csv``: the paper's learners, the
constant choice, the cost predictors, NCA) with its test loss, its interval and its paired
comparisons with Euclidean and the constant choice. ``results/mbm/scenarios.csv`` has one
row per scenario: the library's planning (candidates planned, solved, kept) and the
adaptation costs of the test pairs.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

#: Columns of a scenario's baselines table carried into the study's table.
LOSS_COLUMNS = (
    "method",
    "label",
    "from_paper",
    "test_loss",
    "test_loss_lo",
    "test_loss_hi",
    "test_accuracy",
    "diff_vs_euclidean",
    "diff_vs_euclidean_lo",
    "diff_vs_euclidean_hi",
    "beats_euclidean",
    "diff_vs_constant",
    "diff_vs_constant_lo",
    "diff_vs_constant_hi",
    "beats_constant",
)


def loss_table(baselines: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Every scenario's selectors, one row each, scenarios in the given order.

    Parameters
    ----------
    baselines : mapping
        Scenario -> its ``table3_baselines.csv``.

    Returns
    -------
    pandas.DataFrame
        ``scenario`` and :data:`LOSS_COLUMNS` (those the tables have).
    """
    frames = []
    for scenario, table in baselines.items():
        cols = [c for c in LOSS_COLUMNS if c in table.columns]
        frames.append(table[cols].assign(scenario=scenario)[["scenario", *cols]])
    return pd.concat(frames, ignore_index=True)


def scenario_row(scenario: str, planning: Mapping, costs: Mapping) -> dict:
    """One scenario's library planning and adaptation costs.

    Parameters
    ----------
    scenario : str
        The scenario.
    planning : mapping
        Its library's ``planning_summary.json``.
    costs : mapping
        Its data's ``costs_summary.json``.

    Returns
    -------
    dict
        Candidates planned and solved, the library's size and mean path length, the
        planner's mean vertices (roadmap, or path states for RRTConnect), and the
        test pairs' mean failure rate, share colliding at the first check, share graded,
        and the test problems some primitive adapts to.
    """
    test = costs["test"]
    return {
        "scenario": scenario,
        "candidates_planned": int(planning["n_candidates_planned"]),
        "candidates_solved": int(planning["n_solved"]),
        "library_size": int(planning["library_size"]),
        "path_length_mean": float(planning["path_cost_mean"]),
        "planner_vertices_mean": float(planning["vertices_mean"]),
        "test_pairs": int(test["n_pairs"]),
        "test_mean_rate": float(test["mean_rate"]),
        "test_colliding_fraction": float(test["colliding_fraction"]),
        "test_graded_fraction": float(test["fraction_graded"]),
        "test_problems": int(test["n_problems"]),
        "test_problems_none_adapts": int(test["problems_no_primitive_adapts"]),
    }


__all__ = ["LOSS_COLUMNS", "loss_table", "scenario_row"]
