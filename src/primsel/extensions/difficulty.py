"""The difficulty study (not from the paper): planners per level, and one combined table.

A level is a planar arm of n links among its own obstacle distribution (config
``difficulty.levels``); the motion study's pipeline runs on it unchanged (problems,
library, costs, learners, the Table III baselines). This module adds what a level needs
beyond that and combines the levels:

* :func:`planner_runs`: planning from scratch on a level's first test problems, RRTConnect
  to its first solution (capped) and PRM* for the paper's 1 s, each seeded per problem;
* :func:`planner_summary`: RRTConnect's time-to-first-solution distribution (mean,
  median, 90th percentile, solved), PRM*'s solve rate;
* :func:`level_rows` / :func:`planner_level_row`: the rows of ``results/difficulty``'s
  tables, with the level's adaptation throughput from its cost timing.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from primsel.motion.planning import plan
from primsel.seeding import derive_seed

log = logging.getLogger(__name__)

#: Columns of a level's losses kept in ``results/difficulty/table.csv``.
LOSS_COLUMNS = ("test_loss", "test_loss_lo", "test_loss_hi", "test_accuracy")


def planner_runs(
    problems: Sequence,
    domain,
    seed: int,
    *,
    rrtconnect_cap_s: float,
    prmstar_time_s: float,
) -> list[dict]:
    """Plan every problem from scratch with RRTConnect and with PRM*.

    Parameters
    ----------
    problems : sequence of Problem
        The problems (their position is the problem id).
    domain : MotionDomain
        The level's robot.
    seed : int
        The study's seed; problem i's planners are seeded with
        ``derive_seed(seed, "difficulty-plan", i)``.
    rrtconnect_cap_s : float
        RRTConnect runs to its first solution, at most this long.
    prmstar_time_s : float
        PRM*'s planning time (the paper's 1 s).

    Returns
    -------
    list of dict
        Per problem: ``problem_id``, ``rrtconnect_solved``, ``rrtconnect_s`` (time to the
        first solution, or the cap), ``rrtconnect_length``, ``prmstar_solved``,
        ``prmstar_length``, ``prmstar_vertices``.
    """
    rows = []
    for i, problem in enumerate(problems):
        s = derive_seed(seed, "difficulty-plan", i)
        rrt = plan(problem, domain, seed=s, planner="rrtconnect", time_limit_s=rrtconnect_cap_s)
        prm = plan(problem, domain, seed=s, planner="prmstar", time_limit_s=prmstar_time_s)
        rows.append(
            {
                "problem_id": i,
                "rrtconnect_solved": bool(rrt.solved),
                "rrtconnect_s": float(rrt.seconds),
                "rrtconnect_length": float(rrt.cost),
                "prmstar_solved": bool(prm.solved),
                "prmstar_length": float(prm.cost),
                "prmstar_vertices": int(prm.vertices),
            }
        )
        if (i + 1) % 10 == 0 or i + 1 == len(problems):
            log.info("planned %d of %d problems", i + 1, len(problems))
    return rows


def planner_summary(rows: Sequence[Mapping]) -> dict:
    """RRTConnect's time-to-first-solution distribution and PRM*'s solve rate.

    Parameters
    ----------
    rows : sequence of dict
        :func:`planner_runs`' rows.

    Returns
    -------
    dict
        ``n_problems``; RRTConnect's ``rrtconnect_solved`` (count), ``rrtconnect_mean_s``,
        ``rrtconnect_median_s``, ``rrtconnect_p90_s``, ``rrtconnect_max_s`` over all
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
        ``method``, ``from_paper`` and :data:`LOSS_COLUMNS`.
    """
    head = {
        "level": level,
        "n_links": int(spec["n_links"]),
        "min_obstacles": int(spec["min_obstacles"]),
        "max_obstacles": int(spec["max_obstacles"]),
        "clutter": float(spec.get("clutter", 0.0)),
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


__all__ = [
    "LOSS_COLUMNS",
    "level_rows",
    "planner_level_row",
    "planner_runs",
    "planner_summary",
]
