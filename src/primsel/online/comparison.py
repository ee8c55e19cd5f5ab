"""The online comparison of one motion setting (not from the paper).

A setting is a difficulty level, a MotionBenchMaker scenario or the main study
(``results/motion/{setting}``). On its first test problems, three selectors run the
pipeline select -> adapt once -> plan on failure, each with both fallbacks (PRM* for the
paper's 1 s, RRTConnect to its first solution): the best learned metric of the setting
(the paper's learners less random and Euclidean, by test loss), the best cost predictor,
and the full scan. The same selectors and the constant choice also run the race of
:mod:`primsel.online.race` (their k best primitives, adapted and/or repaired, against
RRTConnect from scratch in a child process). Beside them the planners from scratch on the
same problems: RRTConnect, PRM* for 1 s, and PRM* run until it has a path as short as the
best learned metric's pipeline (PRM* fallback) delivered
(:func:`primsel.online.planners.run_cost_threshold`).

Every speedup is taken over the problems at least one run of the setting solved (a problem
none solves within its cap says nothing about speed; :func:`solved_by_any`).

The selectors are chosen by the setting's test loss and measured on its first test problems,
a subset of the problems they were chosen on: the choice favours them slightly, which
works against the question the study asks (whether a learned choice beats planning).

:func:`method_rows` gives each method's success rate and time per problem with a paired
bootstrap interval of the mean; :func:`speedup_rows` the fair speedups of
:mod:`primsel.online.fair_speedup` and each pipeline against the full scan's;
:func:`crossovers` per setting whether learned selection beats RRTConnect and the full
scan; :func:`race_verdicts` whether each race beats RRTConnect alone at the margin.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from primsel.online.fair_speedup import (
    DEFAULT_MARGIN,
    RACE_COLUMNS,
    RATIO_COLUMNS,
    equal_length_rows,
    first_solution_rows,
    formula_rows,
    paired_bootstrap,
    race_rows,
    ratio_of_means,
)
from primsel.online.pipeline import run_online
from primsel.online.planners import run_cost_threshold, run_planner_baseline
from primsel.online.race import run_race
from primsel.selection import load_learner
from primsel.selection.registry import COST_PREDICTORS, make_selector

#: Paper learners that learn nothing: not candidates for "the best learned metric".
NOT_LEARNED = ("random", "euclidean")

#: The selector roles of the comparison, in table order.
ROLES = ("metric", "predictor", "fullscan")

#: The selector roles that race the library against RRTConnect, in table order.
RACE_ROLES = ("metric", "predictor", "constant", "fullscan")

#: Suffix of a selector's race.
RACE = "+race"

#: The two fallbacks of every pipeline.
FALLBACKS = ("prmstar", "rrtconnect")

#: Suffix of the run of a planner to the learned pipeline's path length.
EQUAL_LENGTH = "_equal_length"


def best_selectors(
    baselines: pd.DataFrame,
    learners: Sequence[str],
    require_fullscan: bool = True,
    strict: bool = True,
) -> dict[str, str]:
    """The setting's best learned metric and best cost predictor by test loss, and the scan.

    Parameters
    ----------
    baselines : pandas.DataFrame
        The setting's ``table3_baselines.csv`` (``method``, ``test_loss``).
    learners : sequence of str
        The paper's learners that were fitted (``config["learners"]``).
    require_fullscan : bool
        Whether the table must have the full scan (a domain without collision counting
        has none: the roles are then the metric and the predictor).
    strict : bool
        Raise for a missing metric or predictor (False: leave the role out, as the main
        study's races do when its config fits no cost predictor).

    Returns
    -------
    dict
        ``metric``, ``predictor`` and (when the table has them) ``constant`` and
        ``fullscan`` -> selector name (ties: table order).

    Raises
    ------
    ValueError
        If ``strict`` and the table has no learned metric or no cost predictor, or it has
        no full scan where one is required.
    """
    loss = dict(zip(baselines["method"], baselines["test_loss"], strict=True))
    metrics = [m for m in learners if m in loss and m not in NOT_LEARNED]
    predictors = [m for m in COST_PREDICTORS if m in loss]
    missing = strict and (not metrics or not predictors)
    if missing or (require_fullscan and "fullscan" not in loss):
        raise ValueError(
            "the table needs a learned metric, a cost predictor"
            f"{' and the full scan' if require_fullscan else ''}; it has {sorted(loss)}"
        )
    roles = {}
    if metrics:
        roles["metric"] = min(metrics, key=lambda m: loss[m])
    if predictors:
        roles["predictor"] = min(predictors, key=lambda m: loss[m])
    if "constant" in loss:
        roles["constant"] = "constant"
    if "fullscan" in loss:
        roles["fullscan"] = "fullscan"
    return roles


def setting_selectors(
    roles: Mapping[str, str],
    models: Mapping[str, str],
    fullscan: Mapping | None = None,
) -> tuple[dict, dict]:
    """The selectors of a setting's comparison: the pipelines' and the races'.

    Parameters
    ----------
    roles : mapping
        :func:`best_selectors`' roles.
    models : mapping
        Selector name -> its saved ``model.npz`` (every fitted one).
    fullscan : mapping, optional
        The full scan's constructor arguments.

    Returns
    -------
    pipelines : dict
        Name -> selector for the select -> adapt -> fallback pipelines: every role but the
        constant choice.
    races : dict
        Name -> selector for the races, in :data:`RACE_ROLES` order.
    """
    built = {
        sel: make_selector(sel, **(fullscan or {}))
        if role == "fullscan"
        else load_learner(models[sel])
        for role, sel in roles.items()
    }
    pipelines = {sel: built[sel] for role, sel in roles.items() if role != "constant"}
    races = {roles[r]: built[roles[r]] for r in RACE_ROLES if r in roles}
    return pipelines, races


def run_setting(
    selectors: Mapping[str, object],
    problems: Sequence,
    X: np.ndarray,
    paths: Sequence,
    domain,
    *,
    seed: int,
    adapt_params,
    plan_time_s: float,
    rrtconnect_cap_s: float,
    cost_cap_s: float,
    metric: str,
    equal_length_planners: Sequence[str] = ("prmstar",),
    race_selectors: Mapping[str, object] | None = None,
    race_mode: str = "adapt_then_repair",
    race_top_k: int = 3,
    progress=None,
) -> dict[str, dict]:
    """Every pipeline, race and planner of a setting on the same problems.

    Parameters
    ----------
    selectors : mapping
        Selector name -> fitted selector (or a collision-count selector), e.g. the three
        of :func:`best_selectors`.
    problems : sequence
        The problems (ids 0..n-1 key the random numbers and planner seeds).
    X : (n, d) array
        Their features.
    paths : sequence of arrays
        The setting's library paths.
    domain : MotionDomain
        The setting's robot.
    seed : int
        The study's seed.
    adapt_params : object
        The adaptation's settings (``domain.adapt_params``).
    plan_time_s : float
        PRM*'s time, as fallback and from scratch.
    rrtconnect_cap_s : float
        RRTConnect's cap, as fallback and from scratch.
    cost_cap_s : float
        The cap of a planner run to the best learned metric's path length.
    metric : str
        The best learned metric's name (its PRM*-fallback pipeline sets the lengths).
    equal_length_planners : sequence of str
        The asymptotically optimal planners run to that length (``"prmstar"``,
        ``"bitstar"``, ``"aitstar"``: :func:`run_cost_threshold`).
    race_selectors : mapping, optional
        Selector name -> selector, each raced against RRTConnect
        (:func:`~primsel.online.race.run_race`, capped at ``rrtconnect_cap_s``); None: no
        race.
    race_mode : {"adapt", "repair", "adapt_then_repair"}
        How a race's library side turns a primitive into a path.
    race_top_k : int
        The primitives a race's library side tries.
    progress : callable, optional
        ``progress(name)`` before each run.

    Returns
    -------
    dict
        Run name -> per-problem arrays: ``{selector}+{fallback}`` (:func:`run_online`
        with ``simplify=True``), ``{selector}+race`` (:func:`run_race`), ``rrtconnect``
        and ``prmstar`` (:func:`run_planner_baseline`), ``{planner}_equal_length`` for
        each equal-length planner (:func:`run_cost_threshold`).
    """
    ids = np.arange(len(problems))
    # what every selector's pipeline and race reads, in their shared argument order
    library = (problems, ids, X, paths, domain)
    runs = {}
    for name, selector in selectors.items():
        for fallback in FALLBACKS:
            if progress is not None:
                progress(f"{name}+{fallback}")
            runs[f"{name}+{fallback}"] = run_online(
                selector,
                *library,
                adapt_params=adapt_params,
                plan_time_s=plan_time_s if fallback == "prmstar" else rrtconnect_cap_s,
                seed=seed,
                fallback=fallback,
                simplify=True,
            )
    for name, selector in (race_selectors or {}).items():
        if progress is not None:
            progress(f"{name}{RACE}")
        runs[f"{name}{RACE}"] = run_race(
            selector,
            *library,
            adapt_params=adapt_params,
            mode=race_mode,
            top_k=race_top_k,
            rrtconnect_cap_s=rrtconnect_cap_s,
            seed=seed,
        )
    for planner, limit in (("rrtconnect", rrtconnect_cap_s), ("prmstar", plan_time_s)):
        if progress is not None:
            progress(planner)
        runs[planner] = run_planner_baseline(
            problems, domain, planner, limit, seed, problem_ids=ids
        )
    for planner in equal_length_planners:
        if progress is not None:
            progress(f"{planner}{EQUAL_LENGTH}")
        runs[f"{planner}{EQUAL_LENGTH}"] = run_cost_threshold(
            problems,
            runs[f"{metric}+prmstar"]["path_length_simplified"],
            domain,
            planner,
            cost_cap_s,
            seed,
            problem_ids=ids,
        )
    return runs


def _interval(t: np.ndarray, stat, level: float, n_resamples: int, seed: int):
    """``stat(t)`` and its bootstrap interval over problems (NaN for no problem)."""
    lo, hi = paired_bootstrap(
        [t], lambda a: float(stat(a)), level=level, n_resamples=n_resamples, seed=seed
    )
    return float(stat(t)) if t.size else math.nan, lo, hi


def method_rows(
    level_name: str,
    runs: Mapping[str, dict],
    roles: Mapping[str, str],
    losses: Mapping[str, float],
    *,
    level: float = 0.9,
    n_resamples: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """One row per method of a setting: success, time per problem and its interval, loss.

    Parameters
    ----------
    level_name : str
        The setting's name, in the ``level`` column (a difficulty level or a
        MotionBenchMaker scenario).
    runs : mapping
        :func:`run_setting`'s runs.
    roles : mapping
        :func:`best_selectors`' roles.
    losses : mapping
        Selector name -> its test loss on the level.
    level, n_resamples, seed
        The bootstrap over problems of the mean time.

    Returns
    -------
    list of dict
        ``level``, ``method`` (run name), ``role`` (metric, predictor, fullscan, planner),
        ``selector``, ``fallback``, ``n_problems``, ``success``, ``fallback_rate``,
        ``mean_s``, ``mean_s_lo``, ``mean_s_hi``, ``median_s``, ``median_s_lo``,
        ``median_s_hi`` (bootstrap over problems), ``test_loss`` (NaN for
        a planner) and ``library_win_share`` (a race: the share of problems its library
        side won; NaN otherwise). A planner run to an equal length counts its time to that
        length (or to its cap) and succeeds where it reached it; a problem without a target
        is left out.
    """
    by_name = {name: role for role, name in roles.items()}
    rows = []
    for name, run in runs.items():
        selector, _, fallback = name.partition("+")
        t = np.asarray(run["total_s"], dtype=float)
        ok = np.asarray(run["success"], dtype=bool)
        if name.endswith(EQUAL_LENGTH):
            keep = np.asarray(run["ran"], dtype=bool)
            t, ok = t[keep], np.asarray(run["reached"], dtype=bool)[keep]
        mean, lo, hi = _interval(t, np.mean, level, n_resamples, seed)
        median, med_lo, med_hi = _interval(t, np.median, level, n_resamples, seed)
        rows.append(
            {
                "level": level_name,
                "method": name,
                "role": by_name.get(selector, "planner") if fallback else "planner",
                "selector": selector if fallback else "",
                "fallback": fallback,
                "n_problems": int(t.size),
                "success": float(ok.mean()) if ok.size else math.nan,
                "fallback_rate": (
                    float(np.mean(run["fallback_ran"]))
                    if fallback and "library_won" not in run
                    else math.nan
                ),
                "mean_s": mean,
                "mean_s_lo": lo,
                "mean_s_hi": hi,
                "median_s": median,
                "median_s_lo": med_lo,
                "median_s_hi": med_hi,
                "test_loss": float(losses.get(selector, math.nan)) if fallback else math.nan,
                "library_win_share": (
                    float(np.mean(run["library_won"])) if "library_won" in run else math.nan
                ),
            }
        )
    return rows


def solved_by_any(runs: Mapping[str, dict]) -> np.ndarray:
    """(n,) bool: the problems at least one run solved (a path came out).

    Parameters
    ----------
    runs : mapping
        :func:`run_setting`'s runs.

    Returns
    -------
    numpy.ndarray
    """
    return np.any([np.asarray(run["success"], dtype=bool) for run in runs.values()], axis=0)


def speedup_rows(
    level_name: str,
    runs: Mapping[str, dict],
    roles: Mapping[str, str],
    *,
    level: float = 0.9,
    n_resamples: int = 2000,
    seed: int = 0,
    margin: float = DEFAULT_MARGIN,
) -> list[dict]:
    """A setting's fair speedups, and each pipeline against the full scan's.

    Parameters
    ----------
    level_name, runs, roles
        As :func:`method_rows`.
    level, n_resamples, seed
        The paired bootstrap over problems.
    margin : float
        A race's practical margin (``beats_at_margin``: its whole interval above it).

    Returns
    -------
    list of dict
        :mod:`primsel.online.fair_speedup`'s rows with ``level``: (a) every pipeline
        with the RRTConnect fallback, and every race, against RRTConnect; (b) the best
        learned metric's pipeline (PRM* fallback) against PRM* to its path length; (c) the
        paper's formula for that pipeline; and ``comparison`` = ``"vs_fullscan"``: every
        pipeline against the full scan's with the same fallback (speedup > 1: faster than
        the scan). The first-solution and race rows are over the problems some run solved
        (:func:`solved_by_any`), with the others counted in ``n_left_out``.
    """
    boot = {"level": level, "n_resamples": n_resamples, "seed": seed}
    metric = roles["metric"]
    solved = solved_by_any(runs)
    out = []
    for name in (roles[r] for r in ROLES if r in roles):
        out += first_solution_rows(
            runs[f"{name}+rrtconnect"],
            runs["rrtconnect"],
            method=f"{name}+rrtconnect",
            solved=solved,
            **boot,
        )
    for name in (roles[r] for r in RACE_ROLES if r in roles):
        if f"{name}{RACE}" in runs:
            out += race_rows(
                runs[f"{name}{RACE}"],
                runs["rrtconnect"],
                method=f"{name}{RACE}",
                solved=solved,
                margin=margin,
                **boot,
            )
    out += equal_length_rows(
        runs[f"{metric}+prmstar"],
        {
            name.removesuffix(EQUAL_LENGTH): run
            for name, run in runs.items()
            if name.endswith(EQUAL_LENGTH)
        },
        method=f"{metric}+prmstar",
        **boot,
    )
    out += formula_rows(
        runs[f"{metric}+prmstar"], runs["prmstar"], method=f"{metric}+prmstar", **boot
    )
    scan = roles.get("fullscan")
    for name in (roles["metric"], roles["predictor"]) if scan else ():
        for fallback in FALLBACKS:
            t_m = np.asarray(runs[f"{name}+{fallback}"]["total_s"], dtype=float)
            t_s = np.asarray(runs[f"{scan}+{fallback}"]["total_s"], dtype=float)
            lo, hi = paired_bootstrap([t_s, t_m], ratio_of_means, **boot)
            out.append(
                {
                    "comparison": "vs_fullscan",
                    "problems": "all",
                    "method": f"{name}+{fallback}",
                    "reference": f"{scan}+{fallback}",
                    "n_problems": int(t_m.size),
                    "method_mean_s": float(t_m.mean()),
                    "reference_mean_s": float(t_s.mean()),
                    "speedup": ratio_of_means(t_s, t_m),
                    "speedup_lo": lo,
                    "speedup_hi": hi,
                }
            )
    return [{"level": level_name, **r} for r in out]


def crossovers(speedups: pd.DataFrame, roles_by_level: Mapping[str, Mapping[str, str]]):
    """Per level: does the best learned selection beat RRTConnect, and the full scan?

    "Beats" means the whole interval of the speedup lies above 1 (RRTConnect fallback,
    over the problems some run solved; against the scan, with the same fallback).

    Parameters
    ----------
    speedups : pandas.DataFrame
        Every level's :func:`speedup_rows`.
    roles_by_level : mapping
        Level -> :func:`best_selectors`' roles.

    Returns
    -------
    pandas.DataFrame
        ``level``, ``role``, ``selector``, ``vs_rrtconnect`` and ``vs_fullscan`` (speedup
        with its interval, as numbers), ``beats_rrtconnect``, ``beats_fullscan``.
    """
    rows = []
    for level_name, roles in roles_by_level.items():
        s = speedups[speedups["level"] == level_name]
        for role in ("metric", "predictor"):
            name = roles[role]
            a = s[
                (s["comparison"] == "first_solution")
                & (s["problems"] == "any_solved")
                & (s["method"] == f"{name}+rrtconnect")
            ].iloc[0]
            b = s[(s["comparison"] == "vs_fullscan") & (s["method"] == f"{name}+rrtconnect")].iloc[
                0
            ]
            rows.append(
                {
                    "level": level_name,
                    "role": role,
                    "selector": name,
                    "vs_rrtconnect": a["speedup"],
                    "vs_rrtconnect_lo": a["speedup_lo"],
                    "vs_rrtconnect_hi": a["speedup_hi"],
                    "vs_fullscan": b["speedup"],
                    "vs_fullscan_lo": b["speedup_lo"],
                    "vs_fullscan_hi": b["speedup_hi"],
                    "beats_rrtconnect": bool(a["speedup_lo"] > 1.0),
                    "beats_fullscan": bool(b["speedup_lo"] > 1.0),
                }
            )
    return pd.DataFrame(rows)


def race_verdicts(speedups: pd.DataFrame, group: str = "level") -> pd.DataFrame:
    """Per setting and race: does it beat RRTConnect alone at the margin, and by how much
    at the median?

    Parameters
    ----------
    speedups : pandas.DataFrame
        Every setting's :func:`speedup_rows` (column ``group`` names the setting).
    group : str
        The setting's column (``level``, ``scenario``).

    Returns
    -------
    pandas.DataFrame
        One row per race over the problems some run solved: ``group``, ``method``,
        ``n_problems``, ``n_left_out``, the ratio of means, the ratio of medians and the
        geometric mean of the per-problem ratios (each with ``_lo`` and ``_hi``),
        ``beats_at_margin``, ``library_win_share`` and the overhead where the library side
        lost (``n_library_lost``, ``overhead``, ``overhead_median``, with intervals;
        :func:`~primsel.online.fair_speedup.race_rows`).
    """
    cols = [
        group,
        "method",
        "n_problems",
        "n_left_out",
        "speedup",
        "speedup_lo",
        "speedup_hi",
        *RATIO_COLUMNS,
        *RACE_COLUMNS,
    ]
    r = speedups[(speedups["comparison"] == "race") & (speedups["problems"] == "any_solved")]
    return r[cols].reset_index(drop=True)


__all__ = [
    "FALLBACKS",
    "NOT_LEARNED",
    "RACE",
    "RACE_ROLES",
    "ROLES",
    "best_selectors",
    "crossovers",
    "method_rows",
    "race_verdicts",
    "run_setting",
    "setting_selectors",
    "solved_by_any",
    "speedup_rows",
]
