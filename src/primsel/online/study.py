"""The online pipeline on a motion study's data: one method per call (a workflow job)."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

import numpy as np

from primsel.motion.domain import MotionDomain
from primsel.motion.planning import DEFAULT_RESOLUTION
from primsel.online.pipeline import run_online, run_planner_baseline

log = logging.getLogger(__name__)


def study_inputs(data: dict, n_problems: int, domain: MotionDomain) -> dict:
    """The first ``n_problems`` test problems of a motion study's data and its library.

    Parameters
    ----------
    data : dict of arrays
        A motion study's ``data.npz`` (``test_X``, the packed test problems
        ``test_<key>``, ``primitive_path_points``, ``primitive_path_offsets``).
    n_problems : int
        How many test problems to take (fewer if the data has fewer).
    domain : MotionDomain
        The domain that packed them.

    Returns
    -------
    dict
        ``problems`` (the domain's problems), ``problem_ids`` (their test indices, which
        key the adaptation and planner seeds), ``X`` (their features) and ``paths`` (the
        library's waypoint paths).
    """
    n = min(int(n_problems), data["test_X"].shape[0])
    packed = {k.removeprefix("test_"): v for k, v in data.items() if k.startswith("test_")}
    problems = domain.unpack_problems(packed)
    paths = domain.unpack_paths(data["primitive_path_points"], data["primitive_path_offsets"])
    return {
        "problems": problems[:n],
        "problem_ids": np.arange(n),
        "X": data["test_X"][:n],
        "paths": paths,
    }


def _progress_logger(method: str, n: int, every: int) -> Callable[[int, dict], None]:
    """``progress(done, out)`` logging done / solved (/ fallbacks) every ``every`` problems."""
    t_start = time.perf_counter()

    def progress(done: int, out: dict) -> None:
        if done % every and done != n:
            return
        msg = "%s: %d/%d problems done, %d solved"
        args = [method, done, n, int(out["success"][:done].sum())]
        if "fallback_ran" in out:
            msg += ", %d fallbacks"
            args.append(int(out["fallback_ran"][:done].sum()))
        log.info(msg + " (%.1f s)", *args, time.perf_counter() - t_start)

    return progress


def run_method(
    data: dict,
    method: str,
    selector=None,
    *,
    n_problems: int,
    domain: MotionDomain,
    seed: int,
    plan_time_s: float,
    adapt_params=None,
    resolution: float = DEFAULT_RESOLUTION,
    log_every: int = 10,
) -> dict[str, np.ndarray]:
    """Run one online method on the first ``n_problems`` test problems of a study's data.

    Parameters
    ----------
    data : dict of arrays
        A motion study's ``data.npz`` (see :func:`study_inputs`).
    method : str
        The method's name: a planner of :data:`~primsel.motion.planning.PLANNERS` when
        ``selector`` is None.
    selector : selector, optional
        A learner or a collision-count selector (planar_arm only): run select -> adapt
        once -> PRM* fallback (:func:`~primsel.online.pipeline.run_online`).
        None: plan every problem from scratch with planner ``method``
        (:func:`~primsel.online.pipeline.run_planner_baseline`).
    n_problems : int
        How many test problems (fewer if the data has fewer; a warning is logged).
    domain : MotionDomain
        The robot.
    seed : int
        The motion seed of the data (keys the adaptation and planner seeds).
    plan_time_s : float
        The PRM* fallback's time; for a planner, PRM*'s time or RRTConnect's cap.
    adapt_params : object, optional
        The adaptation's settings, ``domain.adapt_params`` of the ``motion.adapt`` section
        (needed with a selector).
    resolution : float
        A planner's resolution e.
    log_every : int
        Log the progress every ``log_every`` problems.

    Returns
    -------
    dict of (n,) arrays
        The run: per-problem arrays of ``run_online`` or ``run_planner_baseline``.
    """
    d = study_inputs(data, n_problems, domain)
    n = len(d["problems"])
    if n < n_problems:
        log.warning("only %d test problems, %d requested", n, n_problems)
    kind = "planner" if selector is None else repr(selector)
    log.info("%s (%s) on %d test problems, seed %d", method, kind, n, seed)
    progress = _progress_logger(method, n, log_every)
    if selector is None:
        out = run_planner_baseline(
            d["problems"],
            domain,
            method,
            plan_time_s,
            seed,
            problem_ids=d["problem_ids"],
            resolution=resolution,
            progress=progress,
        )
    else:
        if adapt_params is None:
            raise ValueError("a selector's pipeline needs adapt_params")
        out = run_online(
            selector,
            d["problems"],
            d["problem_ids"],
            d["X"],
            d["paths"],
            domain,
            adapt_params=adapt_params,
            plan_time_s=plan_time_s,
            seed=seed,
            fallback="prmstar",
            progress=progress,
        )
    t = out["total_s"]
    log.info(
        "%s: success %.3f, mean %.4f s, median %.4f s per problem",
        method,
        out["success"].mean(),
        t.mean(),
        np.median(t),
    )
    return out


__all__ = ["run_method", "study_inputs"]
