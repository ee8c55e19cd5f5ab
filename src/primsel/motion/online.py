"""The measured online pipeline: select, adapt once, plan from scratch on failure (issue 4.4).

Not in the paper.  The paper's five-fold speedup is a formula with nominal times (0.1 s per
adaptation, 1 s per plan); this module runs the pipeline and times every stage per problem:

1. **select** a primitive (one query, wall time of the call);
2. **adapt** it once (:func:`primsel.motion.adaptation.adapt_once`: one trial with the
   study's round budget, ``AdaptParams``);
3. on failure, **plan from scratch** (PRM* for ``plan_time_s``, the paper's baseline, or
   RRTConnect to its first solution).

:func:`run_planner_baseline` plans the same problems from scratch, for the comparison.

Readings and choices:

* Random numbers: the adaptation trial is keyed by (seed, ``stream``, problem id, primitive
  id, ``trial``); the default stream ``"online"`` differs from the cost streams, so the
  online attempt is a fresh trial, not one of the 100 that estimated the failure rates.
  The planners are seeded per problem with ``derive_seed(seed, "online-plan", problem id)``,
  the same in the fallback and in the baseline, so a fallback plan *is* the baseline plan of
  that problem (up to PRM*'s timing nondeterminism).
* Times are wall clock (``time.perf_counter``) around each stage, including its Python
  overhead; one untimed warm-up per run loads the numba kernels and OMPL first, so no
  problem pays for compilation or imports.
* Selection is a callable ``select(i) -> primitive index`` (``i`` = position in
  ``problems``), so feature-space selectors and collision-count selectors (which need the
  geometry) run through the same loop; :func:`make_select_fn` builds it.
* RRTConnect: OMPL's ``og.RRTConnect`` with the same state space, validity checker and exact
  motion validator as :func:`primsel.motion.planning.plan` (set up again here because
  ``plan`` builds them inline and its planner is fixed to PRM*), default range, stopped at
  the first solution (``time_limit_s`` is only a cap); then the same simplification and
  exact verification at e as ``plan``, with the same fallback to the raw path.

Every OMPL object stays inside the function that made it; only numpy arrays and dicts leave.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from primsel.motion.adaptation import DEFAULT_PARAMS, AdaptParams, adapt_once
from primsel.motion.arm import (
    DEFAULT_ARM,
    Arm,
    obstacle_tables,
)
from primsel.motion.planning import DEFAULT_RESOLUTION, PlanResult, path_length, plan
from primsel.motion.problems import Problem
from primsel.seeding import derive_seed

#: Fallback / baseline planners by name.
PLANNERS = ("prmstar", "rrtconnect")


# --------------------------------------------------------------------------- RRTConnect


def plan_rrtconnect(
    problem: Problem,
    arm: Arm = DEFAULT_ARM,
    *,
    seed: int = 0,
    time_limit_s: float = 10.0,
    resolution: float = DEFAULT_RESOLUTION,
    simplify: bool = True,
) -> PlanResult:
    """Plan start -> goal with OMPL's RRTConnect, stopping at the first solution.

    What a user who wants a feasible path fast would run.  ``time_limit_s`` caps the search
    (RRTConnect returns as soon as its two trees connect).  Validity, motion checking,
    simplification and verification are those of :func:`primsel.motion.planning.plan`;
    ``PlanResult.vertices`` is the number of states on the unsimplified path (RRTConnect
    does not expose its tree size through these bindings).
    """
    if not isinstance(problem, Problem):
        raise TypeError(f"problem must be a Problem, got {type(problem).__name__}")
    return plan(
        problem,
        arm,
        seed=seed,
        termination="time",
        time_limit_s=time_limit_s,
        resolution=resolution,
        simplify=simplify,
        planner="rrtconnect",
    )


def plan_seed(seed: int, problem_id: int) -> int:
    """The planner seed of a problem, shared by the fallback and the from-scratch baseline."""
    return derive_seed(int(seed), "online-plan", int(problem_id)) % (2**31 - 1)


def _run_planner(
    name: str,
    problem: Problem,
    arm: Arm,
    seed: int,
    time_limit_s: float,
    resolution: float,
    n_vertices: int | None = None,
) -> PlanResult:
    if name == "prmstar":
        return plan(
            problem,
            arm,
            seed=seed,
            termination="time" if n_vertices is None else "vertices",
            time_limit_s=time_limit_s,
            n_vertices=n_vertices or 3,
            resolution=resolution,
        )
    if name == "rrtconnect":
        return plan_rrtconnect(
            problem, arm, seed=seed, time_limit_s=time_limit_s, resolution=resolution
        )
    raise ValueError(f"planner must be one of {PLANNERS}, got {name!r}")


def _warm_planner(name: str, arm: Arm, resolution: float) -> None:
    """Import OMPL and run the planner once on an empty problem (untimed)."""
    empty = Problem(np.zeros((0, 2)), np.zeros(0))
    if name == "prmstar":
        plan(empty, arm, termination="vertices", n_vertices=3, resolution=resolution)
    else:
        plan_rrtconnect(empty, arm, time_limit_s=0.05, resolution=resolution)


# --------------------------------------------------------------------------- inputs


def _check_problems(problems, problem_ids) -> tuple[list[Problem], np.ndarray]:
    problems = list(problems)
    if not problems:
        raise ValueError("need at least one problem")
    for i, p in enumerate(problems):
        if not isinstance(p, Problem):
            raise TypeError(f"problems[{i}] is a {type(p).__name__}, not a Problem")
    if problem_ids is None:
        ids = np.arange(len(problems), dtype=np.int64)
    else:
        ids = np.asarray(problem_ids)
        if ids.shape != (len(problems),):
            raise ValueError(f"problem_ids must have shape ({len(problems)},), got {ids.shape}")
        if not np.issubdtype(ids.dtype, np.integer) or np.any(ids < 0):
            raise ValueError("problem_ids must be non-negative integers")
        ids = ids.astype(np.int64)
    return problems, ids


def _check_planner(name, allow_none: bool = False) -> str | None:
    if name is None and allow_none:
        return None
    if name not in PLANNERS:
        allowed = PLANNERS + ((None,) if allow_none else ())
        raise ValueError(f"planner must be one of {allowed}, got {name!r}")
    return name


# --------------------------------------------------------------------------- selection


def make_select_fn(
    selector,
    *,
    X=None,
    paths: Sequence[np.ndarray] | None = None,
    problems: Sequence[Problem] | None = None,
    arm: Arm = DEFAULT_ARM,
    query_ids=None,
) -> Callable[[int], int]:
    """A ``select(i) -> primitive index`` callable for the i-th online problem.

    * a :class:`~primsel.learners.base.PrimitiveSelector` (anything with ``select(X)``
      taking features): needs ``X`` (n, d); ``select(i)`` runs ``selector.select(X[i:i+1])``,
      one query as online (a global metric queries its k-d tree).
    * a :class:`~primsel.baselines.CollisionCountSelector` (Lightning, full scan): needs
      ``paths``, ``problems`` and ``arm``; the library is densified once here (a library
      stores its paths that way) and Lightning's candidate draws are made here, as
      ``select_problems`` does outside its timed region; ``select(i)`` then does the timed
      part of ``select_problems`` for problem i (obstacle tables, invalid-state counts,
      argmin), with the same result.
    * the ``random`` learner: its draw depends only on the number of queries (one query
      always gets the same primitive), so the selection of all of ``X`` is drawn once here,
      as in the study's evaluation, and ``select(i)`` returns its i-th entry.
    * a plain callable is returned unchanged.
    """
    from primsel.baselines import CollisionCountSelector, _count_invalid

    if isinstance(selector, CollisionCountSelector):
        if paths is None or problems is None:
            raise ValueError("a collision-count selector needs paths and problems")
        problems = list(problems)
        ids = list(range(len(problems))) if query_ids is None else [int(q) for q in query_ids]
        if len(ids) != len(problems):
            raise ValueError(f"{len(ids)} query ids for {len(problems)} problems")
        Q, offsets = selector._pack(paths, selector.resolution)
        m = offsets.shape[0] - 1
        cands = [selector.candidates(m, q) for q in ids]
        lengths = np.ascontiguousarray(arm.lengths, dtype=np.float64)
        warm = obstacle_tables(lengths, np.zeros((0, 2)), np.zeros(0))
        _count_invalid(Q, offsets, np.zeros(1, dtype=np.int64), lengths, *warm, np.zeros(1, int))

        def select_cc(i: int) -> int:
            p = problems[i]
            tables = obstacle_tables(lengths, p.centres, p.radii)
            cand = cands[i]
            counts = np.empty(cand.shape[0], dtype=np.int64)
            _count_invalid(Q, offsets, cand, lengths, *tables, counts)
            return int(cand[int(np.argmin(counts))])

        return select_cc
    if hasattr(selector, "select"):
        if X is None:
            raise ValueError("a feature-space selector needs the features X")
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2:
            raise ValueError(f"X must be (n, d), got shape {X.shape}")
        from primsel.learners.simple import RandomSelector

        if isinstance(selector, RandomSelector):
            # RandomSelector's draw depends only on the number of queries, so one query at
            # a time would give the same primitive for every problem; draw for the whole
            # set once (the study's evaluation does the same) and hand out its entries.
            drawn = np.asarray(selector.select(X), dtype=np.int64)

            def select_random(i: int) -> int:
                return int(drawn[i])

            return select_random

        def select_feat(i: int) -> int:
            return int(selector.select(X[i : i + 1])[0])

        return select_feat
    if callable(selector):
        return selector
    raise TypeError(
        "selector must be a PrimitiveSelector, a CollisionCountSelector or a callable "
        f"select(i) -> index, got {type(selector).__name__}"
    )


# --------------------------------------------------------------------------- pipeline


def run_online(
    selector,
    problems: Sequence[Problem],
    problem_ids=None,
    X=None,
    paths: Sequence[np.ndarray | None] | None = None,
    arm: Arm = DEFAULT_ARM,
    *,
    adapt_params: AdaptParams = DEFAULT_PARAMS,
    plan_time_s: float = 1.0,
    seed: int = 0,
    fallback: str | None = "prmstar",
    stream: str = "online",
    trial: int = 0,
    warmup: bool = True,
    return_paths: bool = False,
    progress: Callable[[int, dict], None] | None = None,
    fallback_vertices: int | None = None,
) -> dict:
    """Run select -> adapt once -> (on failure) plan from scratch on every problem.

    ``selector``: a selector object or a callable ``select(i)`` (see :func:`make_select_fn`;
    an object is wrapped with ``X``, ``paths``, ``problems``, ``arm``, ``problem_ids``);
    ``problems`` (n): the online problems, ``problem_ids`` (n,) their stable ids (key the
    adaptation and planner random numbers; default 0..n-1); ``X`` (n, d) their features;
    ``paths``: the library's waypoint paths (index = primitive id).  ``fallback``: planner
    on failure (``"prmstar"`` for ``plan_time_s``, ``"rrtconnect"`` with ``plan_time_s`` as
    cap, or None: failures stay failures).  ``warmup`` calls ``select(0)``, one adaptation
    on an empty problem and the fallback planner once, untimed, before the loop.

    Returns arrays of length n: ``selected``, ``select_s``, ``adapt_s``, ``adapt_success``,
    ``adapt_rounds``, ``adapt_checks``, ``fallback_ran``, ``fallback_success``,
    ``fallback_s`` (wall time of the planner call, 0 when it did not run),
    ``fallback_solve_s`` (time inside OMPL's solve), ``total_s`` (sum of the stages),
    ``success`` (a verified path came out), ``path_length`` (joint-space length of the
    final path, NaN without one), ``problem_id``; with ``return_paths`` also ``paths``, a
    list of the final (m, 4) paths (None without one), for checking them.

    ``progress(done, out)``, if given, is called after each problem (untimed) with the
    number of problems done and the arrays filled so far, e.g. to log.

    ``fallback_vertices``: stop the PRM* fallback at this roadmap size instead of after
    ``plan_time_s`` (repeatable whatever the machine's speed; the tests use it).
    """
    if fallback_vertices is not None and (
        isinstance(fallback_vertices, bool)
        or not isinstance(fallback_vertices, (int, np.integer))
        or fallback_vertices < 3
    ):
        raise ValueError(f"fallback_vertices must be an integer >= 3, got {fallback_vertices!r}")
    if not isinstance(adapt_params, AdaptParams):
        raise TypeError("adapt_params must be an AdaptParams")
    if not isinstance(arm, Arm):
        raise TypeError(f"arm must be a primsel.motion.arm.Arm, got {type(arm).__name__}")
    if not plan_time_s > 0:
        raise ValueError(f"plan_time_s must be positive, got {plan_time_s}")
    fallback = _check_planner(fallback, allow_none=True)
    problems, ids = _check_problems(problems, problem_ids)
    if paths is None or isinstance(paths, np.ndarray) or len(paths) == 0:
        raise ValueError("paths must be a non-empty sequence of library waypoint paths")
    paths = list(paths)
    n = len(problems)
    if X is not None and np.shape(X)[0] != n:
        raise ValueError(f"X has {np.shape(X)[0]} rows for {n} problems")
    select = make_select_fn(selector, X=X, paths=paths, problems=problems, arm=arm, query_ids=ids)
    res = adapt_params.resolution

    if warmup:
        select(0)
        some = next((p for p in paths if p is not None), None)
        if some is None:
            raise ValueError("every library path is None")
        adapt_once(some, Problem(np.zeros((0, 2)), np.zeros(0)), params=adapt_params, arm=arm)
        if fallback is not None:
            _warm_planner(fallback, arm, res)

    out = {
        "problem_id": ids.copy(),
        "selected": np.zeros(n, dtype=np.int64),
        "select_s": np.zeros(n),
        "adapt_s": np.zeros(n),
        "adapt_success": np.zeros(n, dtype=bool),
        "adapt_rounds": np.zeros(n, dtype=np.int64),
        "adapt_checks": np.zeros(n, dtype=np.int64),
        "fallback_ran": np.zeros(n, dtype=bool),
        "fallback_success": np.zeros(n, dtype=bool),
        "fallback_s": np.zeros(n),
        "fallback_solve_s": np.zeros(n),
        "total_s": np.zeros(n),
        "success": np.zeros(n, dtype=bool),
        "path_length": np.full(n, np.nan),
    }
    final: list[np.ndarray | None] = [None] * n
    for i, problem in enumerate(problems):
        t0 = time.perf_counter()
        j = select(i)
        t1 = time.perf_counter()
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)):
            raise TypeError(f"select({i}) returned {j!r}, not a primitive index")
        if not 0 <= j < len(paths) or paths[j] is None:
            raise ValueError(f"select({i}) returned {j}, which is not a library path")
        ok, adapted, rounds, checks = adapt_once(
            paths[j],
            problem,
            seed=seed,
            stream=stream,
            problem_id=int(ids[i]),
            primitive_id=int(j),
            trial=trial,
            params=adapt_params,
            arm=arm,
        )
        t2 = time.perf_counter()
        out["selected"][i] = j
        out["select_s"][i] = t1 - t0
        out["adapt_s"][i] = t2 - t1
        out["adapt_success"][i] = ok
        out["adapt_rounds"][i] = rounds
        out["adapt_checks"][i] = checks
        if ok:
            out["success"][i] = True
            out["path_length"][i] = path_length(adapted)
            final[i] = adapted
        elif fallback is not None:
            r = _run_planner(
                fallback,
                problem,
                arm,
                plan_seed(seed, ids[i]),
                plan_time_s,
                res,
                fallback_vertices if fallback == "prmstar" else None,
            )
            out["fallback_s"][i] = time.perf_counter() - t2
            out["fallback_ran"][i] = True
            out["fallback_solve_s"][i] = r.seconds
            out["fallback_success"][i] = r.solved
            if r.solved:
                out["success"][i] = True
                out["path_length"][i] = r.cost
                final[i] = r.path
        out["total_s"][i] = out["select_s"][i] + out["adapt_s"][i] + out["fallback_s"][i]
        if progress is not None:
            progress(i + 1, out)
    if return_paths:
        out["paths"] = final
    return out


def run_planner_baseline(
    problems: Sequence[Problem],
    arm: Arm = DEFAULT_ARM,
    planner: str = "prmstar",
    time_limit_s: float = 1.0,
    seed: int = 0,
    *,
    problem_ids=None,
    resolution: float = DEFAULT_RESOLUTION,
    warmup: bool = True,
    progress: Callable[[int, dict], None] | None = None,
) -> dict[str, np.ndarray]:
    """Plan every problem from scratch: PRM* for ``time_limit_s`` (the paper's baseline, 1 s)
    or RRTConnect to the first solution (``time_limit_s`` a cap).

    Seeds as the online fallback (:func:`plan_seed`).  Returns arrays of length n:
    ``problem_id``, ``total_s`` (wall time of the whole call: set-up, solve, simplification,
    verification), ``solve_s`` (inside OMPL's solve), ``success``, ``path_length`` (NaN when
    unsolved), ``vertices``.  ``progress(done, out)`` as in :func:`run_online`.
    """
    planner = _check_planner(planner)
    if not isinstance(arm, Arm):
        raise TypeError(f"arm must be a primsel.motion.arm.Arm, got {type(arm).__name__}")
    if not time_limit_s > 0:
        raise ValueError(f"time_limit_s must be positive, got {time_limit_s}")
    problems, ids = _check_problems(problems, problem_ids)
    n = len(problems)
    if warmup:
        _warm_planner(planner, arm, resolution)
    out = {
        "problem_id": ids.copy(),
        "total_s": np.zeros(n),
        "solve_s": np.zeros(n),
        "success": np.zeros(n, dtype=bool),
        "path_length": np.full(n, np.nan),
        "vertices": np.zeros(n, dtype=np.int64),
    }
    for i, problem in enumerate(problems):
        t0 = time.perf_counter()
        r = _run_planner(planner, problem, arm, plan_seed(seed, ids[i]), time_limit_s, resolution)
        out["total_s"][i] = time.perf_counter() - t0
        out["solve_s"][i] = r.seconds
        out["success"][i] = r.solved
        out["path_length"][i] = r.cost
        out["vertices"][i] = r.vertices
        if progress is not None:
            progress(i + 1, out)
    return out


def summarize(
    runs: dict[str, dict[str, np.ndarray]], reference: str = "prmstar", subset=None
) -> list[dict]:
    """One row per method: success rate, time per problem (mean, median, p10, p90), mean
    speedup over ``reference`` (ratio of mean times), and the median / mean per-problem
    path-length ratio against ``reference`` over problems both solved.

    ``runs`` maps a method name to the dict of :func:`run_online` or
    :func:`run_planner_baseline` on the same problems in the same order.  ``subset`` (bool
    (n,)) restricts every statistic to those problems, e.g. the ones the reference solved:
    on an unsolvable problem each method pays only its own give-up time (a planner's cap),
    which can dominate a mean.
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


# --------------------------------------------------------------------------- tables

#: Display names of the methods of the online tables that are not learners.
METHOD_LABELS = {
    "lightning": "Lightning-style (not a learner)",
    "fullscan": "Full scan (not a learner)",
    "prmstar": "PRM* from scratch",
    "rrtconnect": "RRTConnect from scratch",
}

#: The row sets of :func:`online_summary` (column ``problems``).
SUMMARY_SETS = ("all", "prmstar_solved")


def method_label(name: str) -> str:
    """Display name of an online method (a learner's paper name, else ``METHOD_LABELS``)."""
    from primsel.tables import LEARNER_LABELS

    return LEARNER_LABELS.get(name, METHOD_LABELS.get(name, name))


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

    Columns: ``method``, ``problem_id``, ``selected``, ``select_s``, ``adapt_s``,
    ``adapt_success``, ``fallback_ran``, ``fallback_success`` (None for a from-scratch
    planner, which has no such stages), ``total_s``, ``success``, ``path_length`` (NaN
    without a path) and ``path_ratio_vs_<reference>``: path length over the reference's
    on the same problem, NaN unless both solved it.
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

    Problems are resampled with replacement (the same draw for both methods, so a hard
    problem stays hard for both); returns the (1 - level) / 2 and (1 + level) / 2 quantiles
    of the resampled ratio of means.  Deterministic for a given ``seed``.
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
    """The rows of :func:`summarize`, over all problems and over the problems the
    reference (PRM*) solved, with the speedup's bootstrap interval, the speedup over
    ``fast_reference`` and the paper's formula beside the measurement.

    Column ``problems``: ``"all"`` or ``"prmstar_solved"`` (absent when PRM* solved none).
    Added to :func:`summarize`'s columns: ``speedup_vs_<ref>_lo`` / ``_hi`` (paired bootstrap,
    :func:`speedup_interval`), ``speedup_vs_<fast_reference>`` (with ``_lo`` / ``_hi``), and
    for the select-adapt-fallback runs (NaN for the planners): ``select_median_s``,
    ``adapt_median_s`` and the formula of :func:`primsel.motion.report.speedup_rows` with
    f = the measured fallback rate: ``formula_nominal_s`` / ``formula_nominal_speedup``
    (the paper's (1 - f) t_adapt + f t_plan with the nominal times), and
    ``formula_adapt_s`` (measured mean selection + adaptation time), ``formula_plan_s``
    (measured mean time of the reference), ``formula_measured_s`` = ``formula_adapt_s``
    + f ``formula_plan_s`` and ``formula_measured_speedup`` = ``formula_plan_s`` /
    ``formula_measured_s``, to set beside the measured ``mean_s`` and speedup.
    """
    from primsel.motion.report import speedup_rows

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
    return out


def _fmt_s(t: float) -> str:
    """A time per problem: milliseconds below 10 ms, else seconds."""
    if t != t:
        return "n/a"
    if t < 0.01:
        return f"{t * 1e3:.2f} ms"
    return f"{t:.3f} s"


def _fmt_x(x: float, lo: float | None = None, hi: float | None = None) -> str:
    """A speedup, with its interval when given."""
    if x != x:
        return "n/a"
    if lo is None or hi is None:
        return f"{x:.3g}x"
    return f"{x:.3g}x [{lo:.3g}, {hi:.3g}]"


def _speedup_cell(row: dict, reference: str) -> str:
    if row["method"] == reference:
        return "reference"
    key = f"speedup_vs_{reference}"
    return _fmt_x(row.get(key, math.nan), row.get(key + "_lo"), row.get(key + "_hi"))


def online_markdown(
    summary: list[dict],
    *,
    n_primitives: int,
    seed: int,
    plan_time_s: float,
    rrtconnect_cap_s: float,
    nominal_adapt_s: float,
    nominal_plan_s: float,
    learners: Sequence[str] = (),
    level: float = 0.9,
) -> str:
    """The Markdown summary of :func:`online_summary`'s rows: the measurement over all
    problems and over those PRM* solved, the best learner, and the paper's formula with
    nominal and with measured times beside the measured mean."""
    from primsel.tables import markdown_table

    by_set: dict[str, list[dict]] = {}
    for row in summary:
        by_set.setdefault(row["problems"], []).append(row)
    every = by_set["all"]
    n = every[0]["n_problems"]
    pct = f"{level * 100:.0f} %"
    header = [
        "Method",
        "success",
        "fallback rate",
        "mean",
        "median",
        "p10",
        "p90",
        f"x PRM* {plan_time_s:g} s [{pct}]",
        f"x RRTConnect [{pct}]",
        "path / PRM* (median)",
    ]

    def measured(rows):
        return markdown_table(
            header,
            [
                [
                    method_label(r["method"]),
                    f"{r['success_rate']:.2f}",
                    f"{r['fallback_rate']:.2f}" if r["method"] not in PLANNERS else "-",
                    _fmt_s(r["mean_s"]),
                    _fmt_s(r["median_s"]),
                    _fmt_s(r["p10_s"]),
                    _fmt_s(r["p90_s"]),
                    _speedup_cell(r, "prmstar"),
                    _speedup_cell(r, "rrtconnect"),
                    f"{r['path_ratio_median']:.2f}"
                    if r["path_ratio_median"] == r["path_ratio_median"]
                    else "n/a",
                ]
                for r in rows
            ],
        )

    text = [
        "## The measured online pipeline (not from the paper)\n",
        f"The first {n} test problems of motion seed {seed}, library of {n_primitives} "
        "primitives. Each selector picks one primitive (one query), it is adapted once "
        f"(the study's round budget), and on failure PRM* plans from scratch for "
        f"{plan_time_s:g} s. Beside it, from scratch on the same problems: PRM* for "
        f"{plan_time_s:g} s (the paper's baseline) and RRTConnect to its first solution "
        f"(capped at {rrtconnect_cap_s:g} s). Times are wall clock per problem on this "
        "machine (a measurement: reruns differ). Speedup: ratio of mean times, in brackets "
        f"a {pct} paired bootstrap interval over problems. Path / PRM*: median over the "
        "problems both solved of the path length over PRM*'s.\n",
        f"### All {n} problems\n",
        measured(every),
    ]
    best = [r for r in every if r["method"] in set(learners)]
    if best:
        b = max(best, key=lambda r: r["speedup_vs_prmstar"])
        text.append(
            f"Best learner by mean time: {method_label(b['method'])}, "
            f"{_speedup_cell(b, 'prmstar')} over PRM* and "
            f"{_speedup_cell(b, 'rrtconnect')} over RRTConnect.\n"
        )
    solved = by_set.get("prmstar_solved")
    if not solved:
        text.append(f"PRM* solved none of the {n} problems.\n")
    elif solved[0]["n_problems"] == n:
        text.append(f"PRM* solved all {n} problems (so no separate table for those).\n")
    else:
        m = solved[0]["n_problems"]
        text += [
            f"### The {m} problems PRM* solved\n",
            "On the problems PRM* did not solve, the planners from scratch and every "
            f"fallback usually run to their limit (PRM* {plan_time_s:g} s, RRTConnect its "
            f"{rrtconnect_cap_s:g} s cap), which can dominate a mean.\n",
            measured(solved),
        ]
    pipe = [r for r in every if r["formula_nominal_s"] == r["formula_nominal_s"]]
    if pipe:
        text += [
            "### The paper's formula beside the measurement (all problems)\n",
            f"f = the measured fallback rate. Paper: T = (1 - f) {nominal_adapt_s:g} s + "
            f"f {nominal_plan_s:g} s, speedup {nominal_plan_s:g} s / T (nominal times). "
            "Same formula with measured times: T = t_sel+adapt + f t_PRM*, with the measured "
            "mean selection + adaptation time per problem (a failed attempt is paid too, "
            "hence no 1 - f) and the measured mean PRM* time, speedup t_PRM* / T. Measured: "
            "the mean time per problem and the speedup of the table above.\n",
            markdown_table(
                [
                    "Method",
                    "f",
                    "T paper formula",
                    "speedup (formula)",
                    "t_sel+adapt",
                    "t_PRM*",
                    "T formula, measured times",
                    "speedup (formula, measured times)",
                    "T measured",
                    "speedup measured",
                ],
                [
                    [
                        method_label(r["method"]),
                        f"{r['fallback_rate']:.2f}",
                        _fmt_s(r["formula_nominal_s"]),
                        _fmt_x(r["formula_nominal_speedup"]),
                        _fmt_s(r["formula_adapt_s"]),
                        _fmt_s(r["formula_plan_s"]),
                        _fmt_s(r["formula_measured_s"]),
                        _fmt_x(r["formula_measured_speedup"]),
                        _fmt_s(r["mean_s"]),
                        _fmt_x(r["speedup_vs_prmstar"]),
                    ]
                    for r in pipe
                ],
            ),
        ]
    return "\n".join(text)


__all__ = [
    "METHOD_LABELS",
    "PLANNERS",
    "SUMMARY_SETS",
    "make_select_fn",
    "method_label",
    "online_markdown",
    "online_rows",
    "online_summary",
    "plan_rrtconnect",
    "plan_seed",
    "run_online",
    "run_planner_baseline",
    "speedup_interval",
    "summarize",
]
