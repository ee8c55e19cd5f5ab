"""Intervals on every comparison of losses (not from the paper, which reports none).

Two designs, one per study:

* **Motion study: a paired bootstrap over test problems.** Every method is scored on the
  same test problems, so a difference between two methods is estimated from the per-problem
  differences (``scipy.stats.bootstrap`` with ``paired=True``): a hard problem is hard for
  both, and the interval is much narrower than two unpaired intervals would suggest. All
  methods of a table are resampled with the same seed, so their intervals come from the
  same resampled problem sets. Percentile intervals: the per-problem regrets are discrete
  (multiples of 1 / n_trials) and often zero, where BCa's acceleration estimate is
  unstable; with several library seeds the units are (seed, problem) pairs.
* **Synthetic study: paired over seeds.** Each seed draws its own dataset and every
  learner is fitted on it, so the per-seed differences are the paired sample; the interval
  is Student's t on their mean (ten seeds by default).

"A beats B at level L" means the whole L interval of mean(loss_A - loss_B) is below zero.

A shared module: the tables of the paper's two studies and those of the studies beyond it
(the sweeps, library scaling, top-k, the baselines, the online pipeline) take their
intervals from here.
"""

from __future__ import annotations

import numpy as np
from scipy import special

#: Coverage of every interval in the tables.
DEFAULT_LEVEL = 0.9


def _check_level(level: float) -> float:
    level = float(level)
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    return level


def per_problem_regret(cost, selected) -> np.ndarray:
    """Regret of each problem's selected primitive: its cost minus the problem's best cost.

    Parameters
    ----------
    cost : (n, k) array_like
        Complete test costs (no NaN).
    selected : (n,) int array_like
        The primitive chosen for each problem.

    Returns
    -------
    (n,) float ndarray
        The per-problem terms whose mean is the adaptation loss of eq. (4).

    Raises
    ------
    ValueError
        If ``cost`` has NaN or ``selected`` is not one index per row.
    """
    cost = np.asarray(cost, dtype=float)
    selected = np.asarray(selected, dtype=np.int64)
    if cost.ndim != 2 or np.isnan(cost).any():
        raise ValueError("cost must be a complete (n, k) matrix")
    if selected.shape != (cost.shape[0],):
        raise ValueError(f"selected must have shape ({cost.shape[0]},), got {selected.shape}")
    return cost[np.arange(cost.shape[0]), selected] - cost.min(axis=1)


def bootstrap_mean_interval(
    values, *, level: float = DEFAULT_LEVEL, n_resamples: int = 2000, seed: int = 0
) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean of per-problem values.

    Parameters
    ----------
    values : (n,) array_like
        One value per problem (a regret, or a paired difference of two methods' values).
    level : float
        Coverage, in (0, 1).
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the resampling: the same seed and n resample the same problems.

    Returns
    -------
    (float, float)
        Lower and upper end. Constant values give the degenerate interval (value, value).

    Raises
    ------
    ValueError
        If ``values`` is empty, not 1-d, or not finite.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or v.size == 0 or not np.isfinite(v).all():
        raise ValueError("values must be a non-empty 1-d array of finite numbers")
    level = _check_level(level)
    if np.all(v == v[0]):
        return float(v[0]), float(v[0])
    from scipy import stats  # here, not at the top: it costs most jobs a second to import

    res = stats.bootstrap(
        (v,),
        np.mean,
        n_resamples=int(n_resamples),
        confidence_level=level,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def paired_comparison_columns(
    per_problem: dict[str, np.ndarray],
    references=("euclidean", "constant"),
    *,
    best_of=(),
    metric: str = "test_loss",
    diff_prefix: str = "",
    level: float = DEFAULT_LEVEL,
    n_resamples: int = 2000,
    seed: int = 0,
) -> dict[str, dict]:
    """Interval columns of every method of a table, paired by problem.

    Parameters
    ----------
    per_problem : dict
        Method -> (n,) values on the same n problems (lower is better), e.g.
        :func:`per_problem_regret`.
    references : sequence of str
        Methods every row is compared against; one missing from ``per_problem`` is skipped.
    best_of : sequence of str
        Candidates for one more reference, ``best_predictor``: the one among them (present
        in ``per_problem``) with the lowest mean; its name goes in column
        ``best_predictor``.
    metric : str
        Name of the value, the prefix of the columns of its interval.
    diff_prefix : str
        Prefix of the comparison columns (to keep two metrics' columns apart in one row).
    level, n_resamples, seed
        As in :func:`bootstrap_mean_interval` (one seed for all methods).

    Returns
    -------
    dict
        Method -> ``{metric}_lo``, ``{metric}_hi`` (interval of its mean), and per present
        reference r (after ``diff_prefix``): ``diff_vs_{r}`` (mean of the paired
        differences), ``diff_vs_{r}_lo``, ``diff_vs_{r}_hi`` and ``beats_{r}`` (the whole
        interval below zero; False for r itself).

    Raises
    ------
    ValueError
        If the methods' values differ in length.
    """
    lengths = {np.asarray(v).shape for v in per_problem.values()}
    if len(lengths) > 1:
        raise ValueError(f"every method needs values on the same problems, got shapes {lengths}")
    refs = {r: r for r in references if r in per_problem}
    candidates = [n for n in best_of if n in per_problem]
    if candidates:
        refs["best_predictor"] = min(candidates, key=lambda n: float(np.mean(per_problem[n])))
    out = {}
    for name, values in per_problem.items():
        values = np.asarray(values, dtype=float)
        lo, hi = bootstrap_mean_interval(values, level=level, n_resamples=n_resamples, seed=seed)
        cols = {f"{metric}_lo": lo, f"{metric}_hi": hi}
        if candidates:
            cols[f"{diff_prefix}best_predictor"] = refs["best_predictor"]
        for ref, ref_name in refs.items():
            diff = values - np.asarray(per_problem[ref_name], dtype=float)
            d_lo, d_hi = bootstrap_mean_interval(
                diff, level=level, n_resamples=n_resamples, seed=seed
            )
            cols |= {
                f"{diff_prefix}diff_vs_{ref}": float(diff.mean()),
                f"{diff_prefix}diff_vs_{ref}_lo": d_lo,
                f"{diff_prefix}diff_vs_{ref}_hi": d_hi,
                f"{diff_prefix}beats_{ref}": bool(d_hi < 0.0),
            }
        out[name] = cols
    return out


def seed_paired_difference(a, b, *, level: float = DEFAULT_LEVEL) -> dict:
    """Paired comparison over seeds: mean, std and Student-t interval of a - b.

    Parameters
    ----------
    a, b : (n_seeds,) array_like
        Two methods' losses on the same seeds (same order).
    level : float
        Coverage of the interval, in (0, 1).

    Returns
    -------
    dict
        ``diff`` (mean of a - b), ``diff_std`` (ddof=1; 0 for one seed), ``diff_lo``,
        ``diff_hi`` (NaN with one seed: no spread to estimate) and ``beats`` (diff_hi < 0).

    Raises
    ------
    ValueError
        If ``a`` and ``b`` differ in shape or are empty.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1 or a.size == 0:
        raise ValueError(f"a and b must be equal-length 1-d arrays, got {a.shape}, {b.shape}")
    level = _check_level(level)
    d = a - b
    mean = float(d.mean())
    if d.size < 2:
        return {"diff": mean, "diff_std": 0.0, "diff_lo": np.nan, "diff_hi": np.nan, "beats": False}
    std = float(d.std(ddof=1))
    half = float(special.stdtrit(d.size - 1, 0.5 + level / 2)) * std / np.sqrt(d.size)
    return {
        "diff": mean,
        "diff_std": std,
        "diff_lo": mean - half,
        "diff_hi": mean + half,
        "beats": bool(mean + half < 0.0),
    }


def seed_comparison_rows(
    records: list[dict],
    cost_predictors=(),
    *,
    metric: str = "test_loss",
    level: float = DEFAULT_LEVEL,
) -> list[dict]:
    """Every learner against Euclidean and against the best cost predictor, paired by seed.

    Parameters
    ----------
    records : list of dict
        Evaluation records (``eval.json``): learner, dataset, seed and ``metric``.
    cost_predictors : sequence of str
        The names that count as cost predictors; per dataset, the one with the lowest mean
        ``metric`` is the second reference (none when no such record exists).
    metric : str
        The loss compared (lower is better).
    level : float
        Coverage of the Student-t interval over seeds.

    Returns
    -------
    list of dict
        One row per (dataset, reference, learner): dataset, reference_kind
        (``"euclidean"`` or ``"best cost predictor"``), reference, learner, n_seeds and
        :func:`seed_paired_difference`'s columns; the reference itself is left out.
    """
    by = {}
    for r in records:
        by.setdefault(r["dataset"], {}).setdefault(r["learner"], {})[int(r["seed"])] = float(
            r[metric]
        )
    rows = []
    for dataset, learners in by.items():
        refs = []
        if "euclidean" in learners:
            refs.append(("euclidean", "euclidean"))
        present = [n for n in cost_predictors if n in learners]
        if present:
            best = min(present, key=lambda n: np.mean(list(learners[n].values())))
            refs.append(("best cost predictor", best))
        for kind, ref in refs:
            for name, values in learners.items():
                if name == ref:
                    continue
                seeds = sorted(set(values) & set(learners[ref]))
                if not seeds:
                    continue
                diff = seed_paired_difference(
                    [values[s] for s in seeds], [learners[ref][s] for s in seeds], level=level
                )
                rows.append(
                    {"dataset": dataset, "reference_kind": kind, "reference": ref}
                    | {"learner": name, "n_seeds": len(seeds), **diff}
                )
    return rows


def pooled_regrets(selections: dict[str, list], costs: list) -> dict[str, np.ndarray]:
    """Per-problem regrets of every method, pooled over library seeds in seed order.

    Parameters
    ----------
    selections : dict
        Method -> one (n_s,) array of selected primitives per seed.
    costs : list of (n_s, k_s) arrays
        The complete test costs of each seed, in the same order.

    Returns
    -------
    dict
        Method -> (sum n_s,) regrets; the units of a paired bootstrap are (seed, problem).
    """
    return {
        name: np.concatenate([per_problem_regret(c, s) for c, s in zip(costs, sel, strict=True)])
        for name, sel in selections.items()
    }


__all__ = [
    "DEFAULT_LEVEL",
    "bootstrap_mean_interval",
    "paired_comparison_columns",
    "per_problem_regret",
    "pooled_regrets",
    "seed_comparison_rows",
    "seed_paired_difference",
]
