"""Summary statistics of the online runs: per-problem rows, per-method summaries and paired
bootstrap intervals of the speedups (data in, rows out; the Markdown is in
:mod:`primsel.report.online`).

A run is the dict of arrays of :func:`~primsel.online.pipeline.run_online` (a
select-adapt-fallback pipeline) or of
:func:`~primsel.online.pipeline.run_planner_baseline` (a planner from scratch);
``runs`` maps a method name to its run, every run on the same problems in the same order.
"""

from __future__ import annotations

import math

import numpy as np

from primsel.intervals import paired_comparison_columns

#: The row sets of :func:`online_summary` (column ``problems``).
SUMMARY_SETS = ("all", "prmstar_solved")


def summarize(
    runs: dict[str, dict[str, np.ndarray]], reference: str = "prmstar", subset=None
) -> list[dict]:
    """One row per method: success, time per problem, speedup and path-length ratio.

    Parameters
    ----------
    runs : dict
        Method name -> its run (see the module docstring).
    reference : str
        The method the speedups and path-length ratios are against.
    subset : (n,) bool array, optional
        Restrict every statistic to these problems, e.g. the ones the reference solved: on
        an unsolvable problem each method pays only its own give-up time (a planner's cap),
        which can dominate a mean.

    Returns
    -------
    list of dict
        One per method, in the order of ``runs``: ``method``, ``n_problems``,
        ``success_rate``, ``fallback_rate`` (0 for a planner), ``n_uncertified`` (adapted
        paths that passed at e but were not certified, so fell back; 0 for a planner),
        ``mean_s``, ``median_s``,
        ``p10_s``, ``p90_s`` (time per problem), ``speedup_vs_<reference>`` (ratio of mean
        times), ``path_ratio_median`` / ``path_ratio_mean`` (path length over the
        reference's on the problems both solved; NaN if none).
    """
    if reference not in runs:
        raise ValueError(f"reference {reference!r} is not among the runs {sorted(runs)}")
    ref = runs[reference]
    n = ref["total_s"].shape[0]
    keep = np.ones(n, dtype=bool) if subset is None else np.asarray(subset, dtype=bool)
    if keep.shape != (n,) or not keep.any():
        raise ValueError(f"subset must be a boolean mask of shape ({n},) selecting a problem")
    rows = []
    for name, r in runs.items():
        if r["total_s"].shape[0] != n or not np.array_equal(r["problem_id"], ref["problem_id"]):
            raise ValueError(f"run {name!r} is not on the same problems as {reference!r}")
        t = r["total_s"][keep]
        both = (r["success"] & ref["success"])[keep]
        ratio = r["path_length"][keep][both] / ref["path_length"][keep][both]
        rows.append(
            {
                "method": name,
                "n_problems": int(keep.sum()),
                "success_rate": float(r["success"][keep].mean()),
                "fallback_rate": float(r["fallback_ran"][keep].mean())
                if "fallback_ran" in r
                else 0.0,
                "n_uncertified": int(_uncertified(r)[keep].sum()),
                "mean_s": float(t.mean()),
                "median_s": float(np.median(t)),
                "p10_s": float(np.quantile(t, 0.1)),
                "p90_s": float(np.quantile(t, 0.9)),
                "speedup_vs_" + reference: float(ref["total_s"][keep].mean() / t.mean()),
                "path_ratio_median": float(np.median(ratio)) if ratio.size else math.nan,
                "path_ratio_mean": float(np.mean(ratio)) if ratio.size else math.nan,
            }
        )
    return rows


def _uncertified(run: dict) -> np.ndarray:
    """(n,) bool: the adaptation succeeded at e but its path was not certified (False for
    a planner and for a run without the ``adapt_certified`` column)."""
    n = run["total_s"].shape[0]
    if "adapt_success" not in run or "adapt_certified" not in run:
        return np.zeros(n, dtype=bool)
    return np.asarray(run["adapt_success"], dtype=bool) & ~np.asarray(
        run["adapt_certified"], dtype=bool
    )


def _is_pipeline(run: dict) -> bool:
    """True for a :func:`run_online` result, False for a from-scratch planner's."""
    return "select_s" in run


def _same_problems(runs: dict, reference: str) -> np.ndarray:
    if reference not in runs:
        raise ValueError(f"reference {reference!r} is not among the runs {sorted(runs)}")
    ids = np.asarray(runs[reference]["problem_id"])
    for name, r in runs.items():
        if not np.array_equal(np.asarray(r["problem_id"]), ids):
            raise ValueError(f"run {name!r} is not on the same problems as {reference!r}")
    return ids


def online_rows(runs: dict[str, dict[str, np.ndarray]], reference: str = "prmstar") -> list[dict]:
    """One row per problem per method (methods in the order of ``runs``).

    Parameters
    ----------
    runs : dict
        Method name -> its run (see the module docstring).
    reference : str
        The method the path-length ratios are against.

    Returns
    -------
    list of dict
        Columns ``method``, ``problem_id``, ``selected``, ``select_s``, ``adapt_s``,
        ``adapt_success``, ``adapt_certified``, ``fallback_ran``, ``fallback_success``
        (None for a from-scratch planner, which has no such stages), ``total_s``,
        ``success``, ``path_length`` (NaN without a path) and
        ``path_ratio_vs_<reference>``: path length over the reference's on the same
        problem, NaN unless both solved it.
    """
    ids = _same_problems(runs, reference)
    ref = runs[reference]
    ref_len = np.where(ref["success"], ref["path_length"], np.nan)
    rows = []
    for name, r in runs.items():
        pipe = _is_pipeline(r)
        ratio = np.where(r["success"], r["path_length"], np.nan) / ref_len
        for i, pid in enumerate(ids):
            rows.append(
                {
                    "method": name,
                    "problem_id": int(pid),
                    "selected": int(r["selected"][i]) if pipe else None,
                    "select_s": float(r["select_s"][i]) if pipe else None,
                    "adapt_s": float(r["adapt_s"][i]) if pipe else None,
                    "adapt_success": bool(r["adapt_success"][i]) if pipe else None,
                    "adapt_certified": bool(r["adapt_certified"][i])
                    if pipe and "adapt_certified" in r
                    else None,
                    "fallback_ran": bool(r["fallback_ran"][i]) if pipe else None,
                    "fallback_success": bool(r["fallback_success"][i]) if pipe else None,
                    "total_s": float(r["total_s"][i]),
                    "success": bool(r["success"][i]),
                    "path_length": float(r["path_length"][i]),
                    f"path_ratio_vs_{reference}": float(ratio[i]),
                }
            )
    return rows


def speedup_interval(
    t, t_ref, *, level: float = 0.9, n_boot: int = 2000, seed: int = 0
) -> tuple[float, float]:
    """Paired bootstrap interval over problems of the speedup mean(t_ref) / mean(t).

    Problems are resampled with replacement, the same draw for both methods, so a hard
    problem stays hard for both.

    Parameters
    ----------
    t, t_ref : (n,) arrays
        Time per problem of the method and of the reference, on the same problems.
    level : float
        Coverage of the interval, in (0, 1).
    n_boot : int
        Number of resamples.
    seed : int
        Seed of the resampling (the interval is deterministic for a given seed).

    Returns
    -------
    (float, float)
        The (1 - level) / 2 and (1 + level) / 2 quantiles of the resampled ratio of means.
    """
    t = np.asarray(t, dtype=np.float64)
    t_ref = np.asarray(t_ref, dtype=np.float64)
    if t.ndim != 1 or t.shape != t_ref.shape or t.size == 0:
        raise ValueError(
            f"t and t_ref must be equal-length 1-d arrays, got {t.shape}, {t_ref.shape}"
        )
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1), got {level}")
    idx = np.random.default_rng(seed).integers(0, t.size, size=(int(n_boot), t.size))
    ratio = t_ref[idx].mean(axis=1) / t[idx].mean(axis=1)
    lo, hi = np.quantile(ratio, [(1 - level) / 2, (1 + level) / 2])
    return float(lo), float(hi)


def online_summary(
    runs: dict[str, dict[str, np.ndarray]],
    *,
    nominal_adapt_s: float,
    nominal_plan_s: float,
    reference: str = "prmstar",
    fast_reference: str = "rrtconnect",
    level: float = 0.9,
    n_boot: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """:func:`summarize` over all problems and over those PRM* solved, with intervals and
    the paper's formula beside the measurement.

    Parameters
    ----------
    runs : dict
        Method name -> its run (see the module docstring).
    nominal_adapt_s, nominal_plan_s : float
        The paper's nominal adaptation and planning times.
    reference : str
        The from-scratch planner the speedups are against (PRM*).
    fast_reference : str
        A second planner to compare with, if among the runs (RRTConnect).
    level, n_boot, seed : float, int, int
        The bootstrap intervals' coverage, resamples and seed (:func:`speedup_interval`).

    Returns
    -------
    list of dict
        For each row set of :data:`SUMMARY_SETS` (column ``problems``: ``"all"``, then
        ``"prmstar_solved"``, absent when the reference solved none) the rows of
        :func:`summarize`, with added columns ``speedup_vs_<reference>_lo`` / ``_hi``
        (paired bootstrap), ``speedup_vs_<fast_reference>`` (with ``_lo`` / ``_hi``), and,
        for the select-adapt-fallback runs (NaN for the planners), ``select_median_s``,
        ``adapt_median_s`` and the formula of :func:`primsel.motion.speedup.speedup_rows`
        with f = the measured fallback rate: ``formula_nominal_s`` /
        ``formula_nominal_speedup`` (the paper's (1 - f) t_adapt + f t_plan with the
        nominal times), ``formula_adapt_s`` (measured mean selection + adaptation time),
        ``formula_plan_s`` (measured mean time of the reference), ``formula_measured_s`` =
        ``formula_adapt_s`` + f ``formula_plan_s`` and ``formula_measured_speedup`` =
        ``formula_plan_s`` / ``formula_measured_s``, to set beside the measured ``mean_s``
        and speedup.
    """
    from primsel.motion.speedup import speedup_rows

    _same_problems(runs, reference)
    ref = runs[reference]
    fast = runs.get(fast_reference)
    n = ref["total_s"].shape[0]
    masks = {"all": np.ones(n, dtype=bool)}
    if ref["success"].any():
        masks["prmstar_solved"] = np.asarray(ref["success"], dtype=bool)
    out = []
    for label, keep in masks.items():
        rows = summarize(runs, reference, subset=keep)
        t_ref = ref["total_s"][keep]
        t_plan = float(t_ref.mean())
        for row, (name, r) in zip(rows, runs.items(), strict=True):
            t = r["total_s"][keep]
            row = {"problems": label, **row}
            lo, hi = speedup_interval(t, t_ref, level=level, n_boot=n_boot, seed=seed)
            row[f"speedup_vs_{reference}_lo"], row[f"speedup_vs_{reference}_hi"] = lo, hi
            if fast is not None:
                t_fast = fast["total_s"][keep]
                lo, hi = speedup_interval(t, t_fast, level=level, n_boot=n_boot, seed=seed)
                row[f"speedup_vs_{fast_reference}"] = float(t_fast.mean() / t.mean())
                row[f"speedup_vs_{fast_reference}_lo"] = lo
                row[f"speedup_vs_{fast_reference}_hi"] = hi
            formula = dict.fromkeys(
                [
                    "select_median_s",
                    "adapt_median_s",
                    "formula_nominal_s",
                    "formula_nominal_speedup",
                    "formula_adapt_s",
                    "formula_plan_s",
                    "formula_measured_s",
                    "formula_measured_speedup",
                ],
                math.nan,
            )
            if _is_pipeline(r):
                t_adapt = float((r["select_s"] + r["adapt_s"])[keep].mean())
                f = row["fallback_rate"]
                (sp,) = speedup_rows(
                    [name], {name: f}, {name: t_adapt}, t_plan, nominal_adapt_s, nominal_plan_s
                )
                formula.update(
                    select_median_s=float(np.median(r["select_s"][keep])),
                    adapt_median_s=float(np.median(r["adapt_s"][keep])),
                    formula_nominal_s=sp["expected_s_nominal"],
                    formula_nominal_speedup=sp["speedup_nominal"],
                    formula_adapt_s=sp["adapt_s_measured"],
                    formula_plan_s=sp["plan_s_measured"],
                    formula_measured_s=sp["expected_s_measured"],
                    formula_measured_speedup=sp["speedup_measured"],
                )
            out.append({**row, **formula})
        out[len(out) - len(rows) :] = _with_pipeline_comparisons(
            out[len(out) - len(rows) :], runs, keep, level=level, n_resamples=n_boot, seed=seed
        )
    return out


def _with_pipeline_comparisons(rows, runs, keep, **intervals) -> list[dict]:
    """Add the paired comparisons of the pipelines' fallback rates and mean times against
    the Euclidean and the constant choice (NaN / None for the planners)."""
    pipes = {name: r for name, r in runs.items() if _is_pipeline(r)}
    if not pipes:
        return rows
    fallback = paired_comparison_columns(
        {n: np.asarray(r["fallback_ran"], dtype=float)[keep] for n, r in pipes.items()},
        metric="fallback_rate",
        diff_prefix="fallback_",
        **intervals,
    )
    time = paired_comparison_columns(
        {n: np.asarray(r["total_s"], dtype=float)[keep] for n, r in pipes.items()},
        metric="mean_s",
        diff_prefix="time_",
        **intervals,
    )
    names = sorted({k for c in (*fallback.values(), *time.values()) for k in c})
    return [
        row
        | dict.fromkeys(names, math.nan)
        | fallback.get(row["method"], {})
        | time.get(row["method"], {})
        for row in rows
    ]


__all__ = ["SUMMARY_SETS", "online_rows", "online_summary", "speedup_interval", "summarize"]
