"""The difficulty study's levels: a level's settings, its planners, one combined table.

A level is a planar arm of n links among its own obstacle distribution (config
``difficulty.levels``); the motion study's pipeline runs on it unchanged (problems,
library, costs, learners, the Table III baselines). This module adds what a level needs
beyond that and combines the levels:

* :func:`planner_rows`: the from-scratch planners of the level's online stage
  (:mod:`primsel.online.comparison`), RRTConnect to its first solution (capped)
  and PRM* for the paper's 1 s, per problem;
* :func:`planner_summary`: RRTConnect's time-to-first-solution distribution (mean,
  median, 90th percentile, solved), PRM*'s solve rate;
* :func:`level_rows` / :func:`planner_level_row`: the rows of ``results/difficulty``'s
  tables, with the level's adaptation throughput from its cost timing;
* :func:`level_motion`: the ``motion`` section of a level (the study's, with the level's
  arm and obstacles);
* :func:`is_main_study`: a level with ``main_study: true`` takes the main study's pools,
  library and trials (:mod:`primsel.study_settings` then resolves it to the main study);
  :func:`same_domain`: whether its arm and obstacles are the study's (the config check).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from primsel.motion.domain import domain_config, make_domain

#: Keys of a level that replace the study's ``motion.problems`` keys.
LEVEL_PROBLEM_KEYS = ("min_obstacles", "max_obstacles", "min_radius", "max_radius", "clutter")

#: Columns of a level's losses kept in ``results/difficulty/table.csv``.
LOSS_COLUMNS = ("test_loss", "test_loss_lo", "test_loss_hi", "test_accuracy")


def planner_rows(rrtconnect: Mapping, prmstar: Mapping) -> list[dict]:
    """Per-problem rows of the from-scratch planners of a level's online stage.

    Parameters
    ----------
    rrtconnect, prmstar : mapping of (n,) arrays
        :func:`~primsel.online.planners.run_planner_baseline` of RRTConnect
        (capped) and of PRM* on the same problems (``problem_id``, ``total_s``,
        ``success``).

    Returns
    -------
    list of dict
        Per problem: ``problem_id``, ``rrtconnect_solved``, ``rrtconnect_s`` (its wall time:
        to the first solution, or the cap), ``prmstar_solved``.

    Raises
    ------
    ValueError
        If the two runs are not of the same problems.
    """
    ids = np.asarray(rrtconnect["problem_id"])
    if not np.array_equal(ids, np.asarray(prmstar["problem_id"])):
        raise ValueError("the RRTConnect and PRM* runs must be of the same problems")
    return [
        {
            "problem_id": int(i),
            "rrtconnect_solved": bool(rrtconnect["success"][k]),
            "rrtconnect_s": float(rrtconnect["total_s"][k]),
            "prmstar_solved": bool(prmstar["success"][k]),
        }
        for k, i in enumerate(ids)
    ]


def planner_summary(rows: Sequence[Mapping]) -> dict:
    """RRTConnect's time-to-first-solution distribution and PRM*'s solve rate.

    Parameters
    ----------
    rows : sequence of dict
        :func:`planner_rows`' rows.

    Returns
    -------
    dict
        ``n_problems``; RRTConnect's ``rrtconnect_solved`` (count), ``rrtconnect_mean_s``,
        ``rrtconnect_median_s``, ``rrtconnect_p90_s``, ``rrtconnect_p95_s``,
        ``rrtconnect_max_s`` over all
        problems (an unsolved one counts at the cap: the mean is then a lower bound);
        ``prmstar_solve_rate``.

    Raises
    ------
    ValueError
        For no rows.
    """
    if not rows:
        raise ValueError("no planner runs to summarise")
    t = np.array([r["rrtconnect_s"] for r in rows], dtype=float)
    return {
        "n_problems": len(rows),
        "rrtconnect_solved": int(sum(r["rrtconnect_solved"] for r in rows)),
        "rrtconnect_mean_s": float(t.mean()),
        "rrtconnect_median_s": float(np.median(t)),
        "rrtconnect_p90_s": float(np.quantile(t, 0.9)),
        "rrtconnect_p95_s": float(np.quantile(t, 0.95)),
        "rrtconnect_max_s": float(t.max()),
        "prmstar_solve_rate": float(np.mean([r["prmstar_solved"] for r in rows])),
    }


def level_rows(level: str, spec: Mapping, baselines: pd.DataFrame) -> list[dict]:
    """A level's rows of ``results/difficulty/table.csv``: every selector's test loss.

    Parameters
    ----------
    level : str
        The level's name.
    spec : mapping
        Its ``difficulty.levels`` entry (``n_links``, obstacle counts, ``clutter``).
    baselines : pandas.DataFrame
        The level's ``table3_baselines.csv`` (every selector, with intervals).

    Returns
    -------
    list of dict
        ``level``, ``n_links``, ``min_obstacles``, ``max_obstacles``, ``clutter``,
        ``main_study`` (:func:`is_main_study`), ``method``, ``from_paper`` and
        :data:`LOSS_COLUMNS`.
    """
    head = {
        "level": level,
        "n_links": int(spec["n_links"]),
        "min_obstacles": int(spec["min_obstacles"]),
        "max_obstacles": int(spec["max_obstacles"]),
        "clutter": float(spec.get("clutter", 0.0)),
        "main_study": is_main_study(spec),
    }
    cols = [c for c in LOSS_COLUMNS if c in baselines.columns]
    return [
        head
        | {"method": r["method"], "from_paper": bool(r["from_paper"])}
        | {c: float(r[c]) for c in cols}
        for r in baselines.to_dict("records")
    ]


def planner_level_row(level: str, planners: Mapping, costs_timing: Mapping) -> dict:
    """A level's row of ``results/difficulty/planners.csv``.

    Parameters
    ----------
    level : str
        The level's name.
    planners : mapping
        :func:`planner_summary` of the level.
    costs_timing : mapping
        The level's ``costs_timing.json``
        (:func:`primsel.motion.costs.cost_timing_summary`).

    Returns
    -------
    dict
        ``level``, the planner summary, ``checks_per_second`` of the adaptation kernel
        and ``adapt_attempt_s`` (its mean time per adaptation trial, one thread).
    """
    spc = costs_timing.get("seconds_per_check", math.nan)
    tps = costs_timing.get("trials_per_second", math.nan)
    return {
        "level": level,
        **planners,
        "checks_per_second": 1.0 / spc if spc and spc == spc else math.nan,
        "adapt_attempt_s": 1.0 / tps if tps and tps == tps else math.nan,
    }


def same_domain(motion_a: Mapping, motion_b: Mapping) -> bool:
    """Whether two ``motion`` config sections give the same domain.

    The domains compare by value: for the planar arm, the arm, the obstacle sampler (with
    its defaults filled in, so ``clutter: 0`` equals no ``clutter`` key) and the feature
    grid. Equal domains draw the same problems and features from the same seed.

    Parameters
    ----------
    motion_a, motion_b : mapping
        ``motion`` config sections (with ``problems``).

    Returns
    -------
    bool
        True when both build equal domains of one type.
    """
    a = make_domain(domain_config(motion_a))
    b = make_domain(domain_config(motion_b))
    return type(a) is type(b) and a == b


def level_motion(motion: Mapping, level: Mapping) -> dict:
    """The ``motion`` section of a difficulty level.

    Parameters
    ----------
    motion : mapping
        The study's ``motion`` section.
    level : mapping
        An entry of ``difficulty.levels``: ``n_links`` and the obstacle keys
        (:data:`LEVEL_PROBLEM_KEYS`) it sets.

    Returns
    -------
    dict
        The study's section with the arm of the n-link rule and the level's obstacles.
    """
    problems = {**motion["problems"], **{k: level[k] for k in LEVEL_PROBLEM_KEYS if k in level}}
    return {**motion, "arm": {"n_links": int(level["n_links"])}, "problems": problems}


def is_main_study(level: Mapping) -> bool:
    """Whether a level is the main study itself (``main_study: true``).

    Such a level takes the main study's pools, library and trials (``motion.pools``,
    ``motion.adapt.n_trials``); its arm and obstacles must be the study's, so it resolves
    to the main study's first seed (:mod:`primsel.study_settings`) and adds only its
    online comparison.

    Parameters
    ----------
    level : mapping
        An entry of ``difficulty.levels``.

    Returns
    -------
    bool
        The flag, False when absent.
    """
    return bool(level.get("main_study", False))


__all__ = [
    "LEVEL_PROBLEM_KEYS",
    "LOSS_COLUMNS",
    "is_main_study",
    "level_motion",
    "level_rows",
    "planner_level_row",
    "planner_rows",
    "planner_summary",
    "same_domain",
]
