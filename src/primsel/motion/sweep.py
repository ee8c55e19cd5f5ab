"""Sweeps of the motion study's adaptation settings: one cell = one value (issue 5).

Each value of the swept parameter recomputes the adaptation costs, so a cell runs on the
first ``n_train`` training and ``n_test`` test problems of the study (the costs are the
expensive part) against the study's library, then fits and evaluates the sweep's learners.
Pairs are drawn and seeded exactly as in the study (:func:`primsel.motion.study.cost_pairs`,
random numbers keyed by problem, primitive and trial), so the cell at the study's own value
reproduces the study's costs on those problems.

Sweepable: the adaptation settings ``max_rounds`` (the budget), ``sigma_deg``, ``taper``,
``merge_gap``, ``length_cap``; ``n_trials`` (trials per pair); ``edges_per_problem`` (|D|).
"""

from __future__ import annotations

import logging

import numpy as np

from primsel.config_checks import MOTION_INTEGER_PARAMS
from primsel.evaluation import evaluate
from primsel.learners import make_learner
from primsel.motion.arm import Arm
from primsel.motion.problems import unpack_paths
from primsel.motion.study import (
    assemble_data,
    cost_pairs,
    cost_shard,
    make_adapt_params,
    pool_problems,
)
from primsel.nearfar import near_far_split

log = logging.getLogger(__name__)

ADAPT_PARAMS = ("max_rounds", "sigma_deg", "taper", "merge_gap", "length_cap")
MOTION_SWEEPABLE = (*ADAPT_PARAMS, "n_trials", "edges_per_problem")
INTEGER_PARAMS = MOTION_INTEGER_PARAMS
_PROBLEM_KEYS = ("centres", "radii", "counts", "n_rejected", "X")


def motion_cell_setup(
    param: str, value, adapt: dict, n_trials: int, edges_per_problem: int
) -> tuple[dict, int, int]:
    """(adapt settings, n_trials, edges_per_problem) of one cell: the study's, param = value."""
    if param not in MOTION_SWEEPABLE:
        raise ValueError(
            f"unknown motion sweep parameter {param!r}; allowed: {', '.join(MOTION_SWEEPABLE)}"
        )
    if param in INTEGER_PARAMS:
        if float(value) != int(value):
            raise ValueError(f"{param} takes integers, got {value!r}")
        value = int(value)
    adapt = dict(adapt)
    if param in ADAPT_PARAMS:
        adapt[param] = value
    elif param == "n_trials":
        n_trials = value
    else:
        edges_per_problem = value
    return adapt, int(n_trials), int(edges_per_problem)


def first_problems(problems_arrays: dict, n_train: int, n_test: int) -> dict:
    """The study's problem arrays cut to the first ``n_train`` / ``n_test`` problems."""
    out = {"grid": problems_arrays["grid"]}
    for split, n in (("train", n_train), ("test", n_test)):
        have = problems_arrays[f"{split}_X"].shape[0]
        if not 1 <= n <= have:
            raise ValueError(f"n_{split} must lie in [1, {have}], got {n}")
        for key in _PROBLEM_KEYS:
            out[f"{split}_{key}"] = problems_arrays[f"{split}_{key}"][:n]
    return out


def motion_cell_data(
    problems_arrays: dict,
    library: dict,
    *,
    adapt: dict,
    n_trials: int,
    edges_per_problem: int,
    n_train: int,
    n_test: int,
    seed: int,
    arm: Arm,
) -> tuple[dict, dict, dict]:
    """The cell's ``data.npz`` arrays, their cost summary, and the cost timings (wall times)."""
    arrays = first_problems(problems_arrays, n_train, n_test)
    paths = unpack_paths(library["path_points"], library["path_offsets"])
    params = make_adapt_params(adapt)
    shards, timing = {}, {}
    for split in ("train", "test"):
        problems = pool_problems(arrays, split)
        prob, prim = cost_pairs(split, seed, len(problems), len(paths), edges_per_problem)
        shards[split], timing[split] = cost_shard(
            paths,
            problems,
            prob,
            prim,
            split=split,
            seed=seed,
            n_trials=n_trials,
            params=params,
            arm=arm,
        )
        log.info(
            "%s: %d pairs x %d trials evaluated in %.1f s (mean rate %.3f)",
            split,
            prob.size,
            n_trials,
            timing[split]["seconds"],
            float(np.mean(shards[split]["rate"])),
        )
    data, summary = assemble_data(arrays, library, [shards["train"]], [shards["test"]])
    return data, summary, timing


def fit_motion_cell(data: dict, eps: float, learner_params: dict[str, dict]) -> list[dict]:
    """Fit and evaluate the sweep's learners on one cell's data: one record per learner."""
    split = near_far_split(data["train_cost"], eps)
    records = []
    for i, (name, kwargs) in enumerate(learner_params.items(), start=1):
        selector = make_learner(name, **kwargs).fit(
            data["primitives"], data["train_X"], data["train_cost"], split=split
        )
        res = evaluate(
            selector, data["train_X"], data["train_cost"], data["test_X"], data["test_cost"]
        )
        records.append({"learner": name, **res})
        log.info("[%d/%d] %s: test loss %.4f", i, len(learner_params), name, res["test_loss"])
    return records


__all__ = [
    "MOTION_SWEEPABLE",
    "first_problems",
    "fit_motion_cell",
    "motion_cell_data",
    "motion_cell_setup",
]
