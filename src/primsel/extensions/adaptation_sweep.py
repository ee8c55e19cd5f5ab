"""Sweeps of the motion study's adaptation settings (not from the paper): a cell's data.

Each value of the swept parameter recomputes the adaptation costs, so a cell runs on the
first ``n_train`` training and ``n_test`` test problems of the study (the costs are the
expensive part) against the study's library; :func:`primsel.sweeps.evaluate_cell` then fits
and evaluates the sweep's learners. Pairs are drawn and seeded exactly as in the study
(:func:`primsel.motion.costs.cost_pairs`, random numbers keyed by problem, primitive and
trial), so the cell at the study's own value reproduces the study's costs on those problems:
that cell is assembled from the study's cost shards (:func:`study_cell_data`) instead of
being computed again (:func:`is_study_setting` tells which cell it is).

Sweepable: the adaptation settings ``max_rounds`` (the budget), ``sigma_deg``, ``taper``,
``merge_gap``, ``length_cap``; ``n_trials`` (trials per pair); ``edges_per_problem`` (|D|).
The costs go through the motion domain (:mod:`primsel.motion.domain`); an adaptation setting
counts only where the domain reads it (:data:`primsel.motion.domain.ADAPT_KEYS`: the
point robot reads ``max_rounds`` and ``length_cap`` of these), which the config check
enforces.
"""

from __future__ import annotations

import logging

import numpy as np

from primsel.motion.costs import assemble_data, cost_pairs, cost_shard, cost_timing_summary
from primsel.motion.domain import MotionDomain, as_domain
from primsel.motion.study import pool_problems

log = logging.getLogger(__name__)

ADAPT_PARAMS = ("max_rounds", "sigma_deg", "taper", "merge_gap", "length_cap")
MOTION_SWEEPABLE = (*ADAPT_PARAMS, "n_trials", "edges_per_problem")
#: Sweep parameters taking integers (the config checks refuse other values for them).
INTEGER_PARAMS = ("max_rounds", "taper", "merge_gap", "n_trials", "edges_per_problem")


def motion_cell_setup(
    param: str, value, adapt: dict, n_trials: int, edges_per_problem: int
) -> tuple[dict, int, int]:
    """(adapt settings, n_trials, edges_per_problem) of one cell: the study's, param = value.

    Parameters
    ----------
    param : str
        One of :data:`MOTION_SWEEPABLE`.
    value : float or int
        The cell's value; cast to int for :data:`INTEGER_PARAMS`.
    adapt : dict
        The study's adaptation settings (``motion.adapt``; not modified).
    n_trials : int
        The study's trials per pair.
    edges_per_problem : int
        The study's edges per training problem (|D| / n_train).

    Returns
    -------
    adapt : dict
        A copy of ``adapt``, with ``param`` set when it is an adaptation setting.
    n_trials : int
    edges_per_problem : int

    Raises
    ------
    ValueError
        If ``param`` is not sweepable, or an integer parameter gets a non-integral value.
    """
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


def is_study_setting(param: str, value, adapt: dict, n_trials: int, edges_per_problem: int) -> bool:
    """Whether the cell ``param = value`` computes with exactly the study's settings.

    Parameters
    ----------
    param, value
        The cell (see :func:`motion_cell_setup`).
    adapt : dict
        The study's adaptation settings.
    n_trials, edges_per_problem : int
        The study's trials per pair and edges per training problem.

    Returns
    -------
    bool
        True when the cell's settings equal the study's, so its costs are the study's on
        its problems (pairs and random numbers are keyed by problem, primitive and trial).
    """
    cell = motion_cell_setup(param, value, adapt, n_trials, edges_per_problem)
    return cell == (dict(adapt), int(n_trials), int(edges_per_problem))


def _pairs_of_first(shard: dict, n_problems: int) -> dict:
    """The pairs of a cost shard whose problem index is below ``n_problems``."""
    keep = np.asarray(shard["pair_problem"]) < n_problems
    return {key: np.asarray(v)[keep] for key, v in shard.items()}


def study_cell_data(
    problems_arrays: dict,
    library: dict,
    train_shards: list[dict],
    test_shards: list[dict],
    train_timings: list[dict],
    test_timings: list[dict],
    *,
    n_train: int,
    n_test: int,
) -> tuple[dict, dict, dict]:
    """The cell at the study's own settings, from the study's cost shards.

    The same arrays :func:`motion_cell_data` computes at those settings (tested), without
    running the trials again: the shards' pairs on the first ``n_train`` / ``n_test``
    problems, assembled.

    Parameters
    ----------
    problems_arrays : dict of arrays
        The study's ``problems.npz``.
    library : dict of arrays
        The study's library file.
    train_shards, test_shards : list of dict
        The study's cost shards (:func:`primsel.motion.costs.cost_shard` arrays).
    train_timings, test_timings : list of dict
        Their timing records.
    n_train, n_test : int
        Leading problems of each split used (see :func:`first_problems`).

    Returns
    -------
    data, summary : dict
        As :func:`motion_cell_data`.
    timing : dict
        The study's cost timing (:func:`primsel.motion.costs.cost_timing_summary`) under
        ``study``: the costs were computed once, there.
    """
    arrays = first_problems(problems_arrays, n_train, n_test)
    data, summary = assemble_data(
        arrays,
        library,
        [_pairs_of_first(s, n_train) for s in train_shards],
        [_pairs_of_first(s, n_test) for s in test_shards],
    )
    timing = {"from_study_shards": True, "study": cost_timing_summary(train_timings + test_timings)}
    return data, summary, timing


def first_problems(problems_arrays: dict, n_train: int, n_test: int) -> dict:
    """The study's problem arrays cut to the first ``n_train`` / ``n_test`` problems.

    Parameters
    ----------
    problems_arrays : dict of arrays
        The study's ``problems.npz`` (``grid`` and, per split, the packed problems
        ``{split}_<key>`` and features ``{split}_X``, first axis the problem).
    n_train, n_test : int
        Number of leading problems kept per split.

    Returns
    -------
    dict of arrays
        ``grid`` and every ``train_*`` / ``test_*`` array, cut (the library pool's arrays
        are dropped).

    Raises
    ------
    ValueError
        If a count is outside [1, the split's size].
    """
    out = {"grid": problems_arrays["grid"]}
    for split, n in (("train", n_train), ("test", n_test)):
        have = problems_arrays[f"{split}_X"].shape[0]
        if not 1 <= n <= have:
            raise ValueError(f"n_{split} must lie in [1, {have}], got {n}")
        for key, arr in problems_arrays.items():
            if key.startswith(f"{split}_"):
                out[key] = arr[:n]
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
    domain: MotionDomain | None = None,
) -> tuple[dict, dict, dict]:
    """The cell's ``data.npz`` arrays, their cost summary, and the cost timings (wall times).

    Parameters
    ----------
    problems_arrays : dict of arrays
        The study's ``problems.npz``.
    library : dict of arrays
        The study's library file (packed paths ``path_points`` / ``path_offsets``, its
        features ``X`` and problems).
    adapt : dict
        Adaptation settings of the cell (see :func:`motion_cell_setup`).
    n_trials : int
        Adaptation trials per (problem, primitive) pair.
    edges_per_problem : int
        Primitives paired with each training problem.
    n_train, n_test : int
        Leading problems of each split used (see :func:`first_problems`).
    seed : int
        The study's seed (pairs and trials are keyed by it as in the study).
    domain : MotionDomain or Arm, optional
        The robot (None: the default arm).

    Returns
    -------
    data : dict of arrays
        :func:`primsel.motion.costs.assemble_data`'s arrays (failure rates in [0, 1] as
        costs, NaN off the training pairs; the test costs are complete).
    summary : dict
        Per-split cost summary.
    timing : dict
        Per-split timing records of the cost computation (wall times, not reproducible).
    """
    domain = as_domain(domain)
    arrays = first_problems(problems_arrays, n_train, n_test)
    paths = domain.unpack_paths(library["path_points"], library["path_offsets"])
    params = domain.adapt_params(adapt)
    shards, timing = {}, {}
    for split in ("train", "test"):
        problems = pool_problems(arrays, split, domain)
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
            domain=domain,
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


__all__ = [
    "MOTION_SWEEPABLE",
    "first_problems",
    "is_study_setting",
    "motion_cell_data",
    "motion_cell_setup",
    "study_cell_data",
]
