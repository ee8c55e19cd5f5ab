"""The MotionBenchMaker study's tables, from each scenario's files.

``results/mbm/losses.csv`` has one row per (scenario, selector): every selector of the
scenario's Table-III-like table (``table3_baselines.csv``: the paper's learners, the
constant choice, the cost predictors, NCA) with its test loss, its interval and its paired
comparisons with Euclidean and the constant choice. ``results/mbm/table.csv`` has one row
per (scenario, online method): success, mean time with its interval, median time, and for
a pipeline its selector's test loss with interval. ``results/mbm/scenarios.csv`` has the
library's planning and the test pairs' adaptation costs, ``results/mbm/planners.csv`` the
measured planning and checking speed beside VAMP's published figures.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from primsel.intervals import paired_comparison_columns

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


#: VAMP's published figures on these 700 problems (its README's reference run, one core of
#: a Ryzen 9 7950X): a reference row, not measured here.
VAMP_PUBLISHED = {
    "scenario": "all (VAMP, published)",
    "source": "published, other hardware, not measured here",
    "n_problems": 700,
    "valid_problems": 699,
    "rrtconnect_median_s": 35e-6,
    "rrtconnect_mean_s": 76e-6,
    "rrtconnect_p95_s": 343e-6,
    "simplify_mean_s": 67e-6,
}


def method_table(methods: pd.DataFrame, losses: pd.DataFrame) -> pd.DataFrame:
    """The online methods of every scenario with their selector's test-loss interval.

    Parameters
    ----------
    methods : pandas.DataFrame
        Every scenario's ``online_methods.csv`` (scenario, method, role, selector,
        fallback, success, mean and median time with their intervals, test_loss).
    losses : pandas.DataFrame
        :func:`loss_table`.

    Returns
    -------
    pandas.DataFrame
        ``methods`` with ``test_loss_lo`` and ``test_loss_hi`` of each pipeline's selector
        (NaN for a planner).
    """
    bounds = losses.rename(columns={"method": "selector"})[
        ["scenario", "selector", "test_loss_lo", "test_loss_hi"]
    ]
    out = methods.merge(bounds, on=["scenario", "selector"], how="left")
    cols = list(methods.columns)
    at = cols.index("test_loss") + 1
    return out[[*cols[:at], "test_loss_lo", "test_loss_hi", *cols[at:]]]


def planner_row(scenario: str, planners: Mapping, costs_timing: Mapping) -> dict:
    """A scenario's measured planning and checking speed.

    Parameters
    ----------
    scenario : str
        The scenario.
    planners : mapping
        Its ``planners.json`` (:func:`primsel.difficulty.levels.planner_summary`).
    costs_timing : mapping
        Its data's ``costs_timing.json``.

    Returns
    -------
    dict
        ``scenario``, ``source`` ("measured here"), RRTConnect's solved count, mean,
        median, 90th and 95th percentile and max time to a first solution, PRM*'s solve
        rate, ``ns_per_check`` (the adaptation's configuration checks, one thread) and
        ``adapt_attempt_s`` (one adaptation trial).
    """
    spc = costs_timing.get("seconds_per_check", float("nan"))
    tps = costs_timing.get("trials_per_second", float("nan"))
    return {
        "scenario": scenario,
        "source": "measured here",
        **planners,
        "ns_per_check": 1e9 * spc if spc == spc else float("nan"),
        "adapt_attempt_s": 1.0 / tps if tps and tps == tps else float("nan"),
    }


def pooled_table(
    regrets: Mapping[str, Mapping[str, np.ndarray]],
    labels: Mapping[str, str],
    *,
    level: float = 0.9,
    n_resamples: int = 2000,
    seed: int = 0,
) -> pd.DataFrame:
    """Every selector's test loss pooled over the scenarios, with paired intervals.

    Each selector is fitted per scenario and chooses within its scenario's library; pooling
    averages its per-problem regrets over every scenario's test problems, and the paired
    bootstrap resamples (scenario, problem) units, all selectors with the same draws.

    Parameters
    ----------
    regrets : mapping
        Scenario -> its ``table3_regrets.npz`` (method -> per-problem regret).
    labels : mapping
        Method -> its table label.
    level, n_resamples, seed
        The paired bootstrap.

    Returns
    -------
    pandas.DataFrame
        ``method``, ``label``, ``n_problems``, ``test_loss`` (pooled mean), its interval
        and the paired differences with Euclidean and the constant choice
        (:func:`primsel.intervals.paired_comparison_columns`). Only methods every scenario
        has.
    """
    scenarios = list(regrets)
    methods = [m for m in regrets[scenarios[0]] if all(m in regrets[s] for s in scenarios)]
    pooled = {m: np.concatenate([np.asarray(regrets[s][m]) for s in scenarios]) for m in methods}
    cols = paired_comparison_columns(
        pooled, metric="test_loss", level=level, n_resamples=n_resamples, seed=seed
    )
    rows = [
        {
            "method": m,
            "label": labels.get(m, m),
            "n_problems": int(pooled[m].size),
            "test_loss": float(pooled[m].mean()),
            **cols[m],
        }
        for m in methods
    ]
    return pd.DataFrame(rows)


__all__ += ["VAMP_PUBLISHED", "method_table", "planner_row", "pooled_table"]
