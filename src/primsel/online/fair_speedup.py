"""Fair speedups of the select -> adapt -> plan pipeline (not from the paper).

The paper's five-fold speedup (V.B) is the formula T = (1 - f) t_adapt + f t_plan against
t_plan with nominal times (0.1 s, 1 s). PRM* always spends its whole second, so that ratio is
about 1 / f by construction: it compares a pipeline that stops at its first path with a
planner that never stops early. Three comparisons that do not, from per-problem records of
the same problems (dicts of (n,) arrays as :mod:`primsel.online` returns them):

(a) **First solution against first solution**: the pipeline with an RRTConnect fallback
    (``run_online(..., fallback="rrtconnect")``) against RRTConnect alone
    (``run_planner_baseline(..., "rrtconnect")``): ratio of mean wall times
    (:func:`first_solution_rows`).
(b) **Equal path length**: per problem, the time an asymptotically optimal planner (PRM*,
    BIT* / AIT* when the OMPL wheel has them) needs to reach a path as short as the
    pipeline's simplified path (``run_cost_threshold`` with the thresholds
    ``path_length_simplified`` of ``run_online(..., simplify=True)``), against the
    pipeline's time to that path (``total_s + simplify_s``): ratio of means
    (:func:`equal_length_rows`). The threshold is compared with the planner's
    *unsimplified* solution (the only cost OMPL's termination sees); its returned path is
    then shortcut as well, so the planner's time is an upper bound on its time to a
    *delivered* path that short. A problem where the planner did not reach the threshold
    within its cap is handled by ``unreached``: ``"cap"`` (default) counts the time it
    spent, about the cap, so the planner's mean and the speedup are lower bounds (column
    ``lower_bound``); ``"exclude"`` drops it (then the problems compared are the easier
    ones). Problems without a pipeline path have no target and are left out (counted in
    ``n_no_target``).
(c) **The paper's formula** with nominal and with measured times
    (:func:`primsel.motion.speedup.speedup_rows`, f = the measured fallback rate), beside
    the measured ratio of mean times (:func:`formula_rows`).

Every ratio is reported with a paired percentile bootstrap interval over problems
(:func:`paired_bootstrap`: problems resampled with replacement, the same draw for every
array of a comparison, the statistic recomputed; seeded, default 90 %, 2000 resamples).
Speedups are reference / method: above 1 the pipeline is faster.

Degenerate input: records with no problem, or of different problems, raise ``ValueError``;
a comparison over an empty subset (e.g. no adapted problem, or no pipeline path at all)
gives a row with ``n_problems`` 0 and NaN speedup and interval; a zero mean denominator
gives NaN (in the point estimate and in any resample).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from primsel.motion.speedup import speedup_rows

#: Coverage of the intervals.
DEFAULT_LEVEL = 0.9

#: The ways :func:`equal_length_rows` treats a problem whose threshold was not reached.
UNREACHED_RULES = ("cap", "exclude")

#: The ratio of medians and the geometric mean of the per-problem ratios, with intervals.
RATIO_COLUMNS = tuple(
    f"{k}{end}" for k in ("median_speedup", "geomean_speedup") for end in ("", "_lo", "_hi")
)

#: A race's own columns (:func:`race_rows`).
RACE_COLUMNS = (
    "library_win_share",
    "beats_at_margin",
    "n_library_lost",
    *(f"{k}{end}" for k in ("overhead", "overhead_median") for end in ("", "_lo", "_hi")),
)

#: The columns of every row (missing values are NaN, or "" for text).
COLUMNS = (
    "comparison",
    "problems",
    "method",
    "reference",
    "n_problems",
    "method_mean_s",
    "reference_mean_s",
    "speedup",
    "speedup_lo",
    "speedup_hi",
    "method_success_rate",
    "reference_success_rate",
    "n_not_reached",
    "n_no_target",
    "unreached_rule",
    "lower_bound",
    "fallback_rate",
    "n_left_out",
    *RATIO_COLUMNS,
    *RACE_COLUMNS,
)

#: The practical margin of a race's first-solution speedup: the whole interval above it.
DEFAULT_MARGIN = 1.05


def ratio_of_means(num, den) -> float:
    """mean(num) / mean(den); NaN for empty arrays or a zero mean denominator.

    Parameters
    ----------
    num, den : (n,) array_like
        Per-problem values (e.g. the reference's and the method's times).

    Returns
    -------
    float
    """
    num = np.asarray(num, dtype=np.float64)
    den = np.asarray(den, dtype=np.float64)
    if num.size == 0 or den.size == 0 or den.mean() == 0.0:
        return math.nan
    return float(num.mean() / den.mean())


def ratio_of_medians(num, den) -> float:
    """median(num) / median(den); NaN for empty arrays or a zero median denominator.

    Parameters
    ----------
    num, den : (n,) array_like
        Per-problem values.

    Returns
    -------
    float
    """
    num = np.asarray(num, dtype=np.float64)
    den = np.asarray(den, dtype=np.float64)
    if num.size == 0 or den.size == 0:
        return math.nan
    d = float(np.median(den))
    return math.nan if d == 0.0 else float(np.median(num)) / d


def geomean_ratio(num, den) -> float:
    """The geometric mean of the per-problem ratios num / den; NaN for empty arrays or a
    non-positive value.

    Parameters
    ----------
    num, den : (n,) array_like
        Per-problem values on the same problems.

    Returns
    -------
    float
    """
    num = np.asarray(num, dtype=np.float64)
    den = np.asarray(den, dtype=np.float64)
    if num.size == 0 or np.any(num <= 0.0) or np.any(den <= 0.0):
        return math.nan
    return float(np.exp(np.mean(np.log(num) - np.log(den))))


def paired_bootstrap(
    arrays: Sequence,
    statistic: Callable[..., float],
    *,
    level: float = DEFAULT_LEVEL,
    n_resamples: int = 2000,
    seed: int = 0,
) -> tuple[float, float]:
    """Percentile interval of ``statistic(*arrays)`` over problems resampled in pairs.

    Parameters
    ----------
    arrays : sequence of (n,) array_like
        Per-problem values on the same n problems; every resample takes the same problems
        from each.
    statistic : callable
        ``statistic(*resampled_arrays) -> float``.
    level : float
        Coverage, in (0, 1).
    n_resamples : int
        Number of resamples (>= 1).
    seed : int
        The resample indices are ``numpy.random.default_rng(seed).integers(0, n,
        size=(n_resamples, n))``, row b the problems of resample b.

    Returns
    -------
    (float, float)
        The (1 - level) / 2 and (1 + level) / 2 quantiles of the resampled statistic;
        (NaN, NaN) for n = 0 or when a resample's statistic is NaN.

    Raises
    ------
    ValueError
        For arrays of different lengths, a level outside (0, 1) or n_resamples < 1.
    """
    arrays = [np.asarray(a, dtype=np.float64) for a in arrays]
    shapes = {a.shape for a in arrays}
    if len(shapes) != 1 or arrays[0].ndim != 1:
        raise ValueError(f"arrays must be 1-d of one length, got shapes {sorted(shapes)}")
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    if int(n_resamples) < 1:
        raise ValueError(f"n_resamples must be >= 1, got {n_resamples}")
    n = arrays[0].shape[0]
    if n == 0:
        return math.nan, math.nan
    idx = np.random.default_rng(seed).integers(0, n, size=(int(n_resamples), n))
    values = np.array([statistic(*(a[row] for a in arrays)) for row in idx], dtype=np.float64)
    if np.isnan(values).any():
        return math.nan, math.nan
    lo, hi = np.quantile(values, [(1.0 - level) / 2.0, (1.0 + level) / 2.0])
    return float(lo), float(hi)


def _row(**cols) -> dict:
    """A row with every column of :data:`COLUMNS` (defaults NaN / "" / False)."""
    text = {"comparison", "problems", "method", "reference", "unreached_rule"}
    base = {c: ("" if c in text else math.nan) for c in COLUMNS}
    base["lower_bound"] = False
    base["beats_at_margin"] = False
    base["n_left_out"] = 0
    unknown = set(cols) - set(COLUMNS)
    if unknown:
        raise KeyError(f"unknown columns {sorted(unknown)}")
    return base | cols


def _speedup_cols(t_method, t_ref, **boot) -> dict:
    """n_problems, the two means, the speedup mean(t_ref) / mean(t_method), the ratio of
    medians and the geometric mean of the per-problem ratios, each with its interval (one
    resampling of the problems for all three)."""
    lo, hi = paired_bootstrap([t_ref, t_method], ratio_of_means, **boot)
    mlo, mhi = paired_bootstrap([t_ref, t_method], ratio_of_medians, **boot)
    glo, ghi = paired_bootstrap([t_ref, t_method], geomean_ratio, **boot)
    return {
        "n_problems": int(t_method.size),
        "method_mean_s": float(t_method.mean()) if t_method.size else math.nan,
        "reference_mean_s": float(t_ref.mean()) if t_ref.size else math.nan,
        "speedup": ratio_of_means(t_ref, t_method),
        "speedup_lo": lo,
        "speedup_hi": hi,
        "median_speedup": ratio_of_medians(t_ref, t_method),
        "median_speedup_lo": mlo,
        "median_speedup_hi": mhi,
        "geomean_speedup": geomean_ratio(t_ref, t_method),
        "geomean_speedup_lo": glo,
        "geomean_speedup_hi": ghi,
    }


def _solved_mask(solved, n: int) -> np.ndarray:
    """The problems at least one method solved (all of them when ``solved`` is None)."""
    if solved is None:
        return np.ones(n, dtype=bool)
    solved = np.asarray(solved, dtype=bool)
    if solved.shape != (n,):
        raise ValueError(f"solved must have shape ({n},), got {solved.shape}")
    return solved


def _times(run: dict, key: str, name: str) -> np.ndarray:
    t = np.asarray(run[key], dtype=np.float64)
    if t.ndim != 1:
        raise ValueError(f"{name}[{key!r}] must be 1-d, got shape {t.shape}")
    return t


def _check_same(runs: dict[str, dict]) -> int:
    """The common number of problems of ``runs`` (name -> record); ValueError if they are
    empty or not on the same problem ids."""
    names = list(runs)
    ids = np.asarray(runs[names[0]]["problem_id"])
    if ids.size == 0:
        raise ValueError("no problems: every record is empty")
    for name in names[1:]:
        if not np.array_equal(np.asarray(runs[name]["problem_id"]), ids):
            raise ValueError(f"{name!r} is not on the same problems as {names[0]!r}")
    return int(ids.size)


def _finite(t: np.ndarray, name: str) -> np.ndarray:
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError(f"{name}: times must be finite and non-negative")
    return t


def first_solution_rows(
    pipeline: dict,
    rrtconnect: dict,
    *,
    method: str = "pipeline_rrtconnect",
    solved=None,
    level: float = DEFAULT_LEVEL,
    n_resamples: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """(a) The pipeline with an RRTConnect fallback against RRTConnect alone.

    Parameters
    ----------
    pipeline : dict of (n,) arrays
        ``run_online(..., fallback="rrtconnect")``: ``problem_id``, ``total_s``,
        ``success``, ``fallback_ran``.
    rrtconnect : dict of (n,) arrays
        ``run_planner_baseline(..., "rrtconnect")`` on the same problems: ``problem_id``,
        ``total_s``, ``success``.
    method : str
        The pipeline's name in the rows.
    solved : (n,) bool array, optional
        The problems at least one method of the comparison solved; the others say nothing
        about speed and are left out of every row (counted in ``n_left_out``). None: all.
    level, n_resamples, seed
        As in :func:`paired_bootstrap`.

    Returns
    -------
    list of dict
        Rows of :data:`COLUMNS`, ``comparison`` = ``"first_solution"``: over the problems
        some method solved (each method pays its own give-up time, RRTConnect's cap, on a
        problem it cannot solve) and over those both solved (``problems`` =
        ``"any_solved"``, ``"both_solved"``).
    """
    n = _check_same({method: pipeline, "rrtconnect": rrtconnect})
    some = _solved_mask(solved, n)
    t_p = _finite(_times(pipeline, "total_s", method), method)
    t_r = _finite(_times(rrtconnect, "total_s", "rrtconnect"), "rrtconnect")
    ok_p = np.asarray(pipeline["success"], dtype=bool)
    ok_r = np.asarray(rrtconnect["success"], dtype=bool)
    fb = np.asarray(pipeline["fallback_ran"], dtype=bool)
    boot = {"level": level, "n_resamples": n_resamples, "seed": seed}
    rows = []
    for label, keep in (("any_solved", some), ("both_solved", some & ok_p & ok_r)):
        rows.append(
            _row(
                comparison="first_solution",
                problems=label,
                method=method,
                reference="rrtconnect",
                **_speedup_cols(t_p[keep], t_r[keep], **boot),
                method_success_rate=float(ok_p[keep].mean()) if keep.any() else math.nan,
                reference_success_rate=float(ok_r[keep].mean()) if keep.any() else math.nan,
                fallback_rate=float(fb[keep].mean()) if keep.any() else math.nan,
                n_left_out=int((~some).sum()),
            )
        )
    return rows


def race_rows(
    race: dict,
    rrtconnect: dict,
    *,
    method: str = "race",
    solved=None,
    margin: float = DEFAULT_MARGIN,
    level: float = DEFAULT_LEVEL,
    n_resamples: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """(a) A race of the library against RRTConnect, against RRTConnect alone.

    Parameters
    ----------
    race : dict of (n,) arrays
        :func:`primsel.online.race.run_race`: ``problem_id``, ``total_s`` (to both sides
        joined), ``success``, ``library_won``.
    rrtconnect : dict of (n,) arrays
        ``run_planner_baseline(..., "rrtconnect")`` on the same problems.
    method : str
        The race's name in the rows.
    solved : (n,) bool array, optional
        The problems some method solved (as :func:`first_solution_rows`).
    margin : float
        The practical margin: ``beats_at_margin`` is True when the whole interval of the
        ratio of means lies above it.
    level, n_resamples, seed
        As in :func:`paired_bootstrap`.

    Returns
    -------
    list of dict
        :func:`first_solution_rows`' two rows, ``comparison`` = ``"race"``, with
        ``library_win_share`` (the share of the set's problems the library side won),
        ``beats_at_margin``, and the race's overhead where the library side did not win:
        on the set's problems both solved and the library lost (``n_library_lost``), the
        race's time over RRTConnect's alone as a ratio of means (``overhead``) and of
        medians (``overhead_median``), each with its interval (above 1: the race was
        slower by that factor).
    """
    n = _check_same({method: race, "rrtconnect": rrtconnect})
    won = np.asarray(race["library_won"], dtype=bool)
    if won.shape != (n,):
        raise ValueError(f"{method}['library_won'] must have shape ({n},)")
    rows = first_solution_rows(
        {**race, "fallback_ran": np.ones(n, dtype=bool)},
        rrtconnect,
        method=method,
        solved=solved,
        level=level,
        n_resamples=n_resamples,
        seed=seed,
    )
    some = _solved_mask(solved, n)
    ok_p = np.asarray(race["success"], dtype=bool)
    ok_r = np.asarray(rrtconnect["success"], dtype=bool)
    t_p = _times(race, "total_s", method)
    t_r = _times(rrtconnect, "total_s", "rrtconnect")
    boot = {"level": level, "n_resamples": n_resamples, "seed": seed}
    for row, keep in zip(rows, (some, some & ok_p & ok_r), strict=True):
        row["comparison"] = "race"
        row["fallback_rate"] = math.nan
        row["library_win_share"] = float(won[keep].mean()) if keep.any() else math.nan
        row["beats_at_margin"] = bool(row["speedup_lo"] > margin)
        lost = keep & ok_p & ok_r & ~won
        a, b = t_p[lost], t_r[lost]
        lo, hi = paired_bootstrap([a, b], ratio_of_means, **boot)
        mlo, mhi = paired_bootstrap([a, b], ratio_of_medians, **boot)
        row.update(
            n_library_lost=int(lost.sum()),
            overhead=ratio_of_means(a, b),
            overhead_lo=lo,
            overhead_hi=hi,
            overhead_median=ratio_of_medians(a, b),
            overhead_median_lo=mlo,
            overhead_median_hi=mhi,
        )
    return rows


def equal_length_rows(
    pipeline: dict,
    cost_runs: dict[str, dict],
    *,
    method: str = "pipeline",
    unreached: str = "cap",
    time_key: str = "total_s",
    level: float = DEFAULT_LEVEL,
    n_resamples: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """(b) Per problem, a planner's time to a path as short as the pipeline's simplified one.

    Parameters
    ----------
    pipeline : dict of (n,) arrays
        ``run_online(..., simplify=True)``: ``problem_id``, ``total_s``, ``simplify_s``,
        ``path_length_simplified`` (NaN without a path), ``adapt_certified``,
        ``fallback_ran``.
    cost_runs : dict
        Planner name -> ``run_cost_threshold`` on the same problems with
        ``thresholds = pipeline["path_length_simplified"]``: ``problem_id``,
        ``threshold``, ``ran``, ``reached``, ``total_s`` and ``solve_s``.
    method : str
        The pipeline's name in the rows.
    unreached : {"cap", "exclude"}
        A problem whose threshold was not reached: counted with the time the planner spent
        (about its cap; the speedup is then a lower bound) or left out.
    time_key : {"total_s", "solve_s"}
        The planner's time: the whole call (set-up, solve, simplification, verification;
        as the baselines) or only OMPL's solve.
    level, n_resamples, seed
        As in :func:`paired_bootstrap`.

    Returns
    -------
    list of dict
        Rows of :data:`COLUMNS`, ``comparison`` = ``"equal_length"``, one per planner and
        problem set: ``"with_target"`` (the pipeline returned a path) and ``"adapted"``
        (its path was the adapted primitive, no fallback); ``reference_success_rate`` is
        the fraction of the set where the threshold was reached, ``n_not_reached`` counts the
        set's unreached problems (before any exclusion), ``n_no_target`` the problems
        without a pipeline path, ``lower_bound`` is True when unreached problems were
        counted at the cap.

    Raises
    ------
    ValueError
        For an unknown rule or time key, records of different problems, or thresholds
        that are not the pipeline's simplified lengths.
    """
    if unreached not in UNREACHED_RULES:
        raise ValueError(f"unreached must be one of {UNREACHED_RULES}, got {unreached!r}")
    if time_key not in ("total_s", "solve_s"):
        raise ValueError(f"time_key must be 'total_s' or 'solve_s', got {time_key!r}")
    if "path_length_simplified" not in pipeline:
        raise ValueError("the pipeline needs path_length_simplified: run_online(simplify=True)")
    _check_same({method: pipeline, **cost_runs})
    target = np.asarray(pipeline["path_length_simplified"], dtype=np.float64)
    has = ~np.isnan(target)
    t_pipe = _times(pipeline, "total_s", method) + _times(pipeline, "simplify_s", method)
    _finite(t_pipe[has], method)
    adapted = np.asarray(pipeline["adapt_certified"], dtype=bool) & has
    fb = np.asarray(pipeline["fallback_ran"], dtype=bool)
    boot = {"level": level, "n_resamples": n_resamples, "seed": seed}
    rows = []
    for name, run in cost_runs.items():
        c = np.asarray(run["threshold"], dtype=np.float64)
        if not np.allclose(c, target, rtol=1e-12, atol=0.0, equal_nan=True):
            raise ValueError(f"{name}: thresholds are not the pipeline's simplified lengths")
        reached = np.asarray(run["reached"], dtype=bool)
        t_plan = _times(run, time_key, name)
        _finite(t_plan[has], name)
        for label, keep in (("with_target", has), ("adapted", adapted)):
            n_not = int((keep & ~reached).sum())
            use = keep & reached if unreached == "exclude" else keep
            rows.append(
                _row(
                    comparison="equal_length",
                    problems=label,
                    method=method,
                    reference=name,
                    **_speedup_cols(t_pipe[use], t_plan[use], **boot),
                    method_success_rate=1.0 if use.any() else math.nan,
                    reference_success_rate=float(reached[keep].mean()) if keep.any() else math.nan,
                    n_not_reached=n_not,
                    n_no_target=int((~has).sum()),
                    unreached_rule=unreached,
                    lower_bound=bool(unreached == "cap" and n_not > 0),
                    fallback_rate=float(fb[use].mean()) if use.any() else math.nan,
                )
            )
    return rows


def formula_rows(
    pipeline: dict,
    prmstar: dict,
    *,
    method: str = "pipeline",
    nominal_adapt_s: float = 0.1,
    nominal_plan_s: float = 1.0,
    level: float = DEFAULT_LEVEL,
    n_resamples: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """(c) The paper's formula with nominal and with measured times, and the measured ratio.

    Parameters
    ----------
    pipeline : dict of (n,) arrays
        ``run_online`` with the PRM* fallback (the paper's): ``problem_id``, ``select_s``,
        ``adapt_s``, ``fallback_ran``, ``total_s``, ``success``.
    prmstar : dict of (n,) arrays
        ``run_planner_baseline(..., "prmstar")`` on the same problems.
    method : str
        The pipeline's name in the rows.
    nominal_adapt_s, nominal_plan_s : float
        The paper's nominal times (0.1 s, 1 s).
    level, n_resamples, seed
        As in :func:`paired_bootstrap` (f and the measured means are resampled together).

    Returns
    -------
    list of dict
        Rows of :data:`COLUMNS`, ``problems`` = ``"all"``: ``comparison`` =
        ``"formula_nominal"`` (``(1 - f) t_a + f t_p`` with the nominal times, against
        ``t_p``), ``"formula_measured"`` (``t_sel+adapt + f t_PRM*`` with the measured mean
        times, against ``t_PRM*``; :func:`~primsel.motion.speedup.speedup_rows`) and
        ``"measured"`` (mean PRM* time over the pipeline's mean time); ``fallback_rate`` is
        f.
    """
    _check_same({method: pipeline, "prmstar": prmstar})
    t_adapt = _finite(
        _times(pipeline, "select_s", method) + _times(pipeline, "adapt_s", method), method
    )
    f = np.asarray(pipeline["fallback_ran"], dtype=np.float64)
    t_pipe = _finite(_times(pipeline, "total_s", method), method)
    t_prm = _finite(_times(prmstar, "total_s", "prmstar"), "prmstar")
    boot = {"level": level, "n_resamples": n_resamples, "seed": seed}

    def formula(ff, ta, tp) -> dict:
        (row,) = speedup_rows(
            [method],
            {method: float(ff.mean())},
            {method: float(ta.mean())},
            float(tp.mean()),
            nominal_adapt_s,
            nominal_plan_s,
        )
        return row

    point = formula(f, t_adapt, t_prm)
    common = {
        "problems": "all",
        "method": method,
        "n_problems": int(f.size),
        "method_success_rate": float(np.mean(pipeline["success"])),
        "reference_success_rate": float(np.mean(prmstar["success"])),
        "fallback_rate": float(f.mean()),
    }
    rows = []
    for kind, key, t_method, t_ref in (
        ("formula_nominal", "speedup_nominal", "expected_s_nominal", None),
        ("formula_measured", "speedup_measured", "expected_s_measured", "plan_s_measured"),
    ):
        lo, hi = paired_bootstrap([f, t_adapt, t_prm], lambda *a, key=key: formula(*a)[key], **boot)
        rows.append(
            _row(
                comparison=kind,
                reference="prmstar" if t_ref else "nominal plan",
                method_mean_s=point[t_method],
                reference_mean_s=point[t_ref] if t_ref else float(nominal_plan_s),
                speedup=point[key],
                speedup_lo=lo,
                speedup_hi=hi,
                **common,
            )
        )
    rows.append(
        _row(
            comparison="measured",
            reference="prmstar",
            **{**common, **_speedup_cols(t_pipe, t_prm, **boot)},
        )
    )
    return rows


__all__ = [
    "COLUMNS",
    "DEFAULT_LEVEL",
    "DEFAULT_MARGIN",
    "RACE_COLUMNS",
    "RATIO_COLUMNS",
    "UNREACHED_RULES",
    "equal_length_rows",
    "first_solution_rows",
    "formula_rows",
    "geomean_ratio",
    "paired_bootstrap",
    "race_rows",
    "ratio_of_means",
    "ratio_of_medians",
]
