"""Plain numpy implementation of the adaptation procedure (the trial loop's test oracle).

Written for readability, one trial at a time, vectorised only within a round; it follows the
procedure described in :mod:`primsel.motion.adaptation` step by step with the
counter-based generator's numpy twin (the loop's draw rule for the n normals of a
displacement: :func:`perturbation_np`), for any robot: the collision flags of
configurations come from the robot's numpy check (:attr:`LoopRobot.oracle_collisions
<primsel.motion.adaptation.seam.LoopRobot>`), written apart from its compiled checks. For
the planar arm that is :func:`collisions_np`, the IEEE operations of
:func:`primsel.motion.collision.config_collides` (the polynomial ``sincos_np``, the same
segment-circle formula). The compiled loop computes its flags differently
(:mod:`primsel.motion.adaptation.batch`) but provably decides every configuration as this
arithmetic does, so outcomes, round counts and check counts are equal exactly; this module
does not import the loop. It is ~50-100x slower and is used by tests, by the benchmark, and
to calibrate the round budget (what a straightforward implementation does in the paper's
0.1 s).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

from primsel.motion.adaptation.params import DEFAULT_PARAMS, AdaptParams
from primsel.motion.adaptation.seam import LoopRobot
from primsel.motion.collision import check_path_array
from primsel.motion.geometry import sincos_np
from primsel.motion.rng import normal_pair_np, seed_key, trial_key_np


def _steps(C: np.ndarray, resolution: float) -> np.ndarray:
    """k_i = max(1, ceil(max_j |C[i+1,j]-C[i,j]| / e)) for every segment (max is exact)."""
    dmax = np.abs(C[1:] - C[:-1]).max(axis=1)
    return np.maximum(1, np.ceil(dmax / resolution).astype(np.int64))


def perturbation_np(key, counter: int, n_joints: int, sigma: float):
    """The displacement of one colliding range: n normals scaled by sigma (the draw rule).

    The normals are the pairs ``normal_pair_np(key, counter + 2 p)``, p = 0 .. ceil(n/2) - 1,
    in order, the second normal of the last pair unused when n is odd; the counter advances
    by ``2 ceil(n/2)``. At n = 4: the pairs at ``counter`` and ``counter + 2``, advanced by 4.

    Parameters
    ----------
    key : numpy.uint64
        The trial's random key.
    counter : int
        The trial's draw counter before the range.
    n_joints : int
        The arm's number of joints n >= 1.
    sigma : float
        Standard deviation (rad).

    Returns
    -------
    delta : numpy.ndarray
        float64 (n,), ``sigma * z``.
    counter : int
        The counter after the range.
    """
    n_pairs = (n_joints + 1) // 2
    z0, z1 = normal_pair_np(key, counter + 2 * np.arange(n_pairs))
    z = np.empty(2 * n_pairs)
    z[0::2] = z0
    z[1::2] = z1
    return sigma * z[:n_joints], counter + 2 * n_pairs


def densify_np(path: np.ndarray, resolution: float) -> np.ndarray:
    """numpy twin of :func:`primsel.motion.collision.densify` (identical output).

    Parameters
    ----------
    path : numpy.ndarray
        Waypoint path (m, n), any number n of joints.
    resolution : float
        Discretisation resolution e.

    Returns
    -------
    numpy.ndarray
        The dense path (N, n).
    """
    path = check_path_array(path, n_links=None)
    ks = _steps(path, resolution)
    q = _segment_configs(path, np.arange(path.shape[0] - 1), ks)
    return np.vstack([q, path[-1:]])


def _segment_configs(C: np.ndarray, segs: np.ndarray, ks: np.ndarray) -> np.ndarray:
    """Configurations C[s] + (t/k_s)(C[s+1]-C[s]), t = 0..k_s-1, for the segments ``segs``."""
    k = ks[segs]
    seg_of = np.repeat(segs, k)
    kk = np.repeat(k, k)
    start = np.cumsum(k) - k
    t = np.arange(seg_of.size) - np.repeat(start, k)
    f = t.astype(np.float64) / kk.astype(np.float64)
    a = C[seg_of]
    d = C[seg_of + 1] - a
    return a + f[:, None] * d


def collisions_np(q: np.ndarray, lengths: np.ndarray, tables) -> np.ndarray:
    """Collision flags of configurations with the compiled checker's arithmetic.

    Parameters
    ----------
    q : numpy.ndarray
        Configurations (p, n) of an n-link arm.
    lengths : numpy.ndarray
        Link lengths (n,).
    tables : tuple
        ``(cx, cy, r2, link_obs, link_cnt)`` of one problem
        (:func:`primsel.motion.collision.obstacle_tables` for these ``lengths``).

    Returns
    -------
    numpy.ndarray
        bool (p,), True where a configuration collides.
    """
    cx, cy, r2, link_obs, link_cnt = tables
    n = q.shape[0]
    n_links = len(lengths)
    xs = [np.zeros(n)]
    ys = [np.zeros(n)]
    theta = q[:, 0]
    x = np.zeros(n)
    y = np.zeros(n)
    for k in range(n_links):
        if k:
            theta = theta + q[:, k]
        s, c = sincos_np(theta)
        x = lengths[k] * c if k == 0 else x + lengths[k] * c
        y = lengths[k] * s if k == 0 else y + lengths[k] * s
        xs.append(x)
        ys.append(y)
    hit = np.zeros(n, dtype=bool)
    for k in range(n_links):
        obs = link_obs[k, : link_cnt[k]]
        if obs.size == 0:
            continue
        ax, ay = xs[k][:, None], ys[k][:, None]
        dx = xs[k + 1][:, None] - ax
        dy = ys[k + 1][:, None] - ay
        ocx, ocy = cx[obs][None, :], cy[obs][None, :]
        wx = ocx - ax
        wy = ocy - ay
        dd = dx * dx + dy * dy
        t = (wx * dx + wy * dy) / dd
        t = np.minimum(np.maximum(t, 0.0), 1.0)
        ex = ocx - (ax + t * dx)
        ey = ocy - (ay + t * dy)
        hit |= np.any(ex * ex + ey * ey < r2[obs][None, :], axis=1)
    return hit


def _check(C, segs, ks, collides):
    """Collision flag of each segment in ``segs`` and the number of configurations checked."""
    if segs.size == 0:
        return np.zeros(0, dtype=bool), 0
    q = _segment_configs(C, segs, ks)
    hit = collides(q)
    start = np.cumsum(ks[segs]) - ks[segs]
    return np.logical_or.reduceat(hit, start), q.shape[0]


def _ranges(col: np.ndarray, merge_gap: int) -> list[tuple[int, int]]:
    """Maximal colliding runs a..b-1 of segments -> control-point ranges [a, b], merged."""
    padded = np.concatenate([[False], col, [False]]).astype(np.int8)
    edges = np.diff(padded)
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1)  # run covers segments starts..stops-1 -> C [a, stops]
    out: list[list[int]] = []
    for a, b in zip(starts.tolist(), stops.tolist(), strict=True):
        if out and a - out[-1][1] < merge_gap:
            out[-1][1] = b
        else:
            out.append([a, b])
    return [(a, b) for a, b in out]


def adapt_trial_np(
    dense: np.ndarray,
    key,
    collides: Callable[[np.ndarray], np.ndarray],
    params: AdaptParams,
    lower: np.ndarray,
    upper: np.ndarray,
):
    """One adaptation trial on a densified path.

    Parameters
    ----------
    dense : numpy.ndarray
        The primitive path densified at e (N, n): the initial control points (not modified).
    key : numpy.uint64
        The trial's random key (:func:`primsel.motion.rng.trial_key_np`).
    collides : callable
        ``q (p, n) -> bool (p,)``: the collision flags of configurations in the problem
        (for the planar arm, :func:`collisions_np` with the problem's tables).
    params : AdaptParams
        The adaptation parameters.
    lower, upper : numpy.ndarray
        The joint limits (n,) a perturbed control point is clamped to.

    Returns
    -------
    tuple
        ``(success, rounds, checks, cap_hit, max_length_ratio, C)`` with C the final
        control points.
    """
    C = np.array(dense, dtype=np.float64)
    n = C.shape[0]
    endpoints = collides(C[[0, n - 1]])
    if endpoints.any():
        return False, 0, 2, False, 1.0, C
    t0 = time.perf_counter()
    taper_w = params.taper_weights()
    taper = params.taper
    ks = _steps(C, params.resolution)
    n0 = int(ks.sum()) + 1
    cap = params.length_cap * n0
    col, checks = _check(C, np.arange(n - 1), ks, collides)
    if not col.any():
        return True, 0, checks, False, 1.0, C
    max_ratio = 1.0
    counter = 0
    for r in range(1, params.max_rounds + 1):
        dirty = np.zeros(n - 1, dtype=bool)
        for a, b in _ranges(col, params.merge_gap):
            delta, counter = perturbation_np(key, counter, C.shape[1], params.sigma)
            lo, hi = max(a - taper, 1), min(b + taper, n - 2)
            if lo > hi:
                continue
            idx = np.arange(lo, hi + 1)
            w = np.where(
                idx < a,
                taper_w[np.clip(a - idx, 0, taper)],
                np.where(idx > b, taper_w[np.clip(idx - b, 0, taper)], 1.0),
            )
            C[lo : hi + 1] = np.minimum(
                np.maximum(C[lo : hi + 1] + w[:, None] * delta[None, :], lower), upper
            )
            dirty[lo - 1 : hi + 1] = True
        segs = np.flatnonzero(dirty)
        ks[segs] = _steps(C, params.resolution)[segs]
        total = int(ks.sum()) + 1
        max_ratio = max(max_ratio, total / n0)
        if total > cap:
            return False, r, checks, True, max_ratio, C
        seg_col, chk = _check(C, segs, ks, collides)
        col[segs] = seg_col
        checks += chk
        if not col.any():
            return True, r, checks, False, max_ratio, C
        if params.time_limit_s is not None and time.perf_counter() - t0 > params.time_limit_s:
            return False, r, checks, False, max_ratio, C
    return False, params.max_rounds, checks, False, max_ratio, C


def failure_rates_reference(
    paths: Sequence[np.ndarray | None],
    problems: Sequence,
    pair_problem_ids,
    pair_primitive_ids,
    *,
    robot: LoopRobot,
    n_trials: int = 100,
    seed: int = 0,
    stream: str = "adapt",
    params: AdaptParams = DEFAULT_PARAMS,
):
    """Same contract as :func:`primsel.motion.adaptation.failure_rates`, in plain numpy.

    Parameters
    ----------
    paths : sequence of numpy.ndarray or None
        ``paths[j]`` is primitive j's waypoint path (m_j, n), n the robot's joints.
    problems : sequence
        ``problems[i]`` is the problem with id i.
    pair_problem_ids, pair_primitive_ids : array_like of int
        The pairs, (n_pairs,) each.
    robot : LoopRobot
        The robot: its numpy collision check and joint limits are used.
    n_trials : int
        Trials per colliding pair.
    seed : int
        Seed of the random numbers.
    stream : str
        Name of the random stream.
    params : AdaptParams
        The adaptation parameters.

    Returns
    -------
    rates : numpy.ndarray
        float64 (n_pairs,) failure rates.
    stats : dict
        Per-pair ``successes``, ``mean_rounds``, ``mean_checks``, ``cap_hits``,
        ``colliding``, ``endpoint_collisions``, totals (``trials``, ``seconds``,
        ``trials_per_s``) and the per-trial arrays ``trials_detail`` (for exact comparisons).

    Raises
    ------
    ValueError
        If the pair arrays differ in length, or a used path does not have the robot's
        number of joints.
    """
    prob = np.asarray(pair_problem_ids, dtype=np.int64).reshape(-1)
    prim = np.asarray(pair_primitive_ids, dtype=np.int64).reshape(-1)
    if prob.shape != prim.shape:
        raise ValueError("pair id arrays must have the same length")
    skey = seed_key(seed, stream)
    n_pairs = prob.size
    rates = np.zeros(n_pairs)
    successes = np.zeros(n_pairs, dtype=np.int64)
    cap_hits = np.zeros(n_pairs, dtype=np.int64)
    mean_rounds = np.zeros(n_pairs)
    mean_checks = np.zeros(n_pairs)
    colliding = np.zeros(n_pairs, dtype=bool)
    endpoint_bad = np.zeros(n_pairs, dtype=bool)
    detail = {
        k: []
        for k in ("pair", "trial", "success", "rounds", "checks", "cap_hit", "max_length_ratio")
    }
    t_start = time.perf_counter()
    n_items = 0
    for p in range(n_pairs):
        scene = robot.oracle_scene(problems[prob[p]])

        def collides(q, scene=scene):
            return robot.oracle_collisions(q, scene)

        dense = densify_np(
            check_path_array(paths[prim[p]], f"paths[{prim[p]}]", robot.n_joints),
            params.resolution,
        )
        if collides(dense[[0, -1]]).any():
            endpoint_bad[p] = True
            rates[p] = 1.0
            continue
        ks = _steps(dense, params.resolution)
        col, chk = _check(dense, np.arange(dense.shape[0] - 1), ks, collides)
        mean_checks[p] = chk
        if not col.any():
            continue
        colliding[p] = True
        rounds = np.zeros(n_trials, dtype=np.int64)
        checks = np.zeros(n_trials, dtype=np.int64)
        for t in range(n_trials):
            key = trial_key_np(skey, prob[p], prim[p], t)
            ok, r, c, caphit, ratio, _ = adapt_trial_np(
                dense, key, collides, params, robot.lower, robot.upper
            )
            successes[p] += ok
            cap_hits[p] += caphit
            rounds[t] = r
            checks[t] = c
            for name, v in zip(detail, (p, t, ok, r, c, caphit, ratio), strict=True):
                detail[name].append(v)
            n_items += 1
        rates[p] = 1.0 - successes[p] / n_trials
        mean_rounds[p] = rounds.mean()
        mean_checks[p] = checks.mean()
    seconds = time.perf_counter() - t_start
    stats = {
        "colliding": colliding,
        "endpoint_collisions": endpoint_bad,
        "successes": successes,
        "cap_hits": cap_hits,
        "mean_rounds": mean_rounds,
        "mean_checks": mean_checks,
        "trials": n_items,
        "seconds": seconds,
        "trials_per_s": n_items / seconds if n_items else float("nan"),
        "trials_detail": {k: np.asarray(v) for k, v in detail.items()},
    }
    return rates, stats
