"""Table III beside the selectors a user would pick instead: one table of every selector.

The paper's learners keep the losses of their own evaluation; NCA is fitted here on the
same split; Lightning-style retrieval and the full scan select by collision counting. Every
row carries the selection time per single query (a measurement, kept apart) and whether the
method is from the paper (``in_paper`` of :mod:`primsel.selection.registry`).
"""

from __future__ import annotations

import numpy as np

from primsel.selection.collision_count import select_for_test_problems
from primsel.selection.evaluation import (
    adaptation_loss,
    recorded_selection_time,
    selection_row,
    selection_time_per_query,
)
from primsel.selection.registry import entry, label, make_selector

LOSS_COLUMNS = ("train_loss", "test_loss", "test_accuracy", "test_selected_cost")


def baseline_rows(
    data: dict,
    split,
    learners: dict,
    baseline_params: dict[str, dict],
    arm,
    repeats: int = 3,
    timing_queries: int | None = None,
) -> tuple[list[dict], dict[str, float]]:
    """Rows of the baselines table and the median selection time of every method.

    Parameters
    ----------
    data : dict of arrays
        The motion study's ``data.npz``.
    split : NearFarSplit
        Its near/far split (NCA is fitted on it).
    learners : dict
        Selector name -> (its ``eval.json`` dict, its fitted selector), in table order: the
        paper's learners and the cost predictors.
    baseline_params : dict
        Constructor parameters of ``nca_global`` and of the collision-count selectors
        ``lightning`` and ``fullscan``; a collision-count selector without an entry is
        left out (they need the planar_arm domain).
    arm : Arm or MotionDomain
        The robot, for the collision-count selectors (an Arm or the planar_arm domain).
    repeats : int
        Repeats of the selection-time measurement.
    timing_queries : int, optional
        Time the first this many test problems (all when None).

    Returns
    -------
    rows : list of dict
        method, label, from_paper and the loss columns (train loss NaN where a method has
        no training selection).
    seconds : dict
        Method -> median selection time per single query (s).
    selected : dict
        Method -> (n_test,) primitive selected for each test problem (for the intervals).
    """
    X, cost = data["test_X"], data["test_cost"]
    X_timed = X[:timing_queries]
    rows, seconds, selected = [], {}, {}
    for name, (ev, selector) in learners.items():
        rows.append({"method": name, "label": label(name), "from_paper": entry(name).in_paper})
        rows[-1].update({c: ev[c] for c in LOSS_COLUMNS})
        timing = recorded_selection_time(ev, selector, X_timed, repeats)
        seconds[name] = timing["single_median_s"]
        selected[name] = selector.select(X)
    nca = make_selector("nca_global", **baseline_params["nca_global"])
    nca.fit(data["primitives"], data["train_X"], data["train_cost"], split=split)
    train = adaptation_loss(data["train_cost"], nca.select(data["train_X"]))["loss"]
    selected["nca_global"] = nca.select(X)
    rows.append(
        {"method": "nca_global", "label": label("nca_global"), "from_paper": False}
        | {"train_loss": train, **selection_row(cost, selected["nca_global"])}
    )
    seconds["nca_global"] = selection_time_per_query(nca, X_timed, repeats)["single_median_s"]
    for name in [n for n in ("lightning", "fullscan") if n in baseline_params]:
        selector = make_selector(name, **baseline_params[name])
        idx, _, secs = select_for_test_problems(selector, data, arm)
        selected[name] = idx
        rows.append(
            {"method": name, "label": label(name), "from_paper": False}
            | {"train_loss": float("nan"), **selection_row(cost, idx)}
        )
        seconds[name] = float(np.median(secs))
    return rows, seconds, selected
