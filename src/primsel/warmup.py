"""Fill the compiled kernels' cache before many processes need the same kernels.

A kernel is compiled on its first call and kept in the package's cache
(:mod:`primsel.compiled`); a process that starts while the cache lacks a kernel compiles
it again, even when another process is already compiling it. A workflow's first jobs and a
parallel test session start that way, each compiling the same kernels side by side. Running
each domain once on two small problems first, one process per group of domains, compiles
every kernel once: features, planning with the domain's checkers, path verification, the
failure rates of the adaptation loop, one adaptation trial, and the collision counts of
Lightning and the full scan.

``python -m primsel.warmup [group ...]`` warms the named groups of :data:`WARM_GROUPS`
(default: all, one after another). Results are thrown away; only the cache is kept.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Mapping

import numpy as np

#: Groups of domain configs (``motion`` sections), each warmed by one process: the paper's
#: 4-link arm and the point robot, an n-link arm (its kernels are the n-link forms), and
#: the Panda. Each group compiles in a comparable time, so they finish together.
WARM_GROUPS: dict[str, list[dict]] = {
    "arm": [{"domain": "planar_arm"}, {"domain": "point_disc"}],
    "nlink": [{"domain": "planar_arm", "arm": {"n_links": 5}}],
    "panda": [{"domain": "panda_mbm", "panda": {"scenario": "cage"}}],
}

#: The problem distribution the disc domains sample from here: cluttered enough that the
#: straight path collides, so the adaptation loop runs its rounds.
WARM_PROBLEMS = {
    "min_obstacles": 4,
    "max_obstacles": 6,
    "box": 1.2,
    "min_radius": 0.1,
    "max_radius": 0.25,
    "grid": 4,
}

log = logging.getLogger(__name__)


def warm_domain(motion_cfg: Mapping, n_problems: int = 2) -> float:
    """Run one domain's compiled stages once, on ``n_problems`` problems.

    Parameters
    ----------
    motion_cfg : mapping
        A ``motion`` config section (``domain`` and its own section; the disc domains get
        :data:`WARM_PROBLEMS`).
    n_problems : int
        Problems to plan and adapt between.

    Returns
    -------
    float
        Wall time taken, s.
    """
    from primsel.motion.domain import COUNT_DOMAINS, DISC_DOMAINS, domain_config, make_domain
    from primsel.motion.planning import plan
    from primsel.selection.collision_count import FullScanSelector

    t0 = time.perf_counter()
    cfg = dict(motion_cfg)
    if cfg["domain"] in DISC_DOMAINS:
        cfg.setdefault("problems", WARM_PROBLEMS)
    domain = make_domain(domain_config(cfg))
    params = domain.adapt_params(None)
    problems = domain.sample_many(0, "train", list(range(n_problems)))
    domain.features(problems)
    paths = []
    for i, problem in enumerate(problems):
        res = plan(
            problem,
            domain,
            seed=i,
            termination="vertices",
            time_limit_s=1.0,
            n_vertices=50,
            resolution=params.resolution,
            simplify=True,
        )
        start, goal = domain.endpoints(problem)
        # the straight path when planning fails: it collides, so adaptation has work to do
        path = res.path if res.path is not None else np.stack([start, goal])
        domain.path_is_valid(path, problem, params.resolution)
        paths.append(np.stack([start, goal]) if i == 0 else path)
    ids = np.arange(n_problems)
    domain.failure_rates(
        paths, problems, ids, ids[::-1].copy(), n_trials=2, seed=0, stream="warmup", params=params
    )
    domain.adapt_once(
        paths[0],
        problems[-1],
        seed=0,
        stream="warmup",
        problem_id=n_problems - 1,
        primitive_id=0,
        trial=0,
        params=params,
    )
    if cfg["domain"] in COUNT_DOMAINS:
        FullScanSelector(resolution=params.resolution).select_problems(paths, problems, domain)
    return time.perf_counter() - t0


def warm(groups: list[str] | None = None) -> dict[str, float]:
    """Warm the named groups of :data:`WARM_GROUPS` (default all), in this process.

    Parameters
    ----------
    groups : list of str, optional
        Keys of :data:`WARM_GROUPS`.

    Returns
    -------
    dict
        Each warmed domain config's name (``domain`` and a counter) -> seconds taken.

    Raises
    ------
    ValueError
        Naming an unknown group.
    """
    names = list(WARM_GROUPS) if not groups else list(groups)
    unknown = [g for g in names if g not in WARM_GROUPS]
    if unknown:
        raise ValueError(f"unknown warm-up group(s) {unknown}; known: {list(WARM_GROUPS)}")
    seconds = {}
    for group in names:
        for k, cfg in enumerate(WARM_GROUPS[group]):
            seconds[f"{group}/{k}:{cfg['domain']}"] = warm_domain(cfg)
    return seconds


if __name__ == "__main__":
    for name, s in warm(sys.argv[1:]).items():
        print(f"warmed {name} in {s:.1f} s")
