"""The point robot's geometry and adaptation (:mod:`primsel.motion.point_robot`), in numpy.

Not from the paper.

* Collision: a state collides when it lies strictly inside a disc; a straight segment
  collides when its distance to a centre is strictly below the radius (exact, no sampling:
  :func:`segments_hit`).
* Adaptation (:func:`adapt_trial`): control points = the path densified at ``resolution``
  (:func:`densify`: at most e per coordinate between neighbours); each round, every maximal
  run of colliding control segments gets one displacement ``N(0, sigma^2 I_2)`` on its
  points plus a cosine taper over ``taper`` neighbours each side (start and goal fixed,
  clipped to the workspace), then the control points are densified again. A trial succeeds
  when no segment collides, fails after ``max_rounds`` rounds or when the path grows beyond
  ``length_cap`` times its initial length; :func:`pair_failure_rates` runs the trials of
  many (problem, primitive) pairs.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from primsel.seeding import rng as keyed_rng


def segments_hit(
    a: np.ndarray, b: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """Which segments ``a[i]``-``b[i]`` pass strictly inside a disc (exact).

    Parameters
    ----------
    a, b : numpy.ndarray
        Segment end points (n, 2); a segment may have zero length (a point).
    centres, radii : numpy.ndarray
        Discs (m, 2) and (m,).

    Returns
    -------
    numpy.ndarray
        bool (n,): the squared distance from the segment to some centre is below r^2.
    """
    a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 2)
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    if c.shape[0] == 0:
        return np.zeros(a.shape[0], dtype=bool)
    d = (b - a)[:, None, :]
    w = c[None, :, :] - a[:, None, :]
    dd = np.sum(d * d, axis=2)
    t = np.clip(np.sum(w * d, axis=2) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    e = w - t[:, :, None] * d
    r = np.asarray(radii, dtype=np.float64).reshape(-1)
    return np.any(np.sum(e * e, axis=2) < (r * r)[None, :], axis=1)


def densify(path: np.ndarray, resolution: float) -> np.ndarray:
    """Waypoints kept, straight segments split so neighbours differ by <= e per coordinate.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoints (m, 2), m >= 2.
    resolution : float
        e, in the units of the plane.

    Returns
    -------
    numpy.ndarray
        Points ``a + (t / k)(b - a)``, t = 0..k-1, ``k = max(1, ceil(max|b - a| / e))`` per
        segment, then the last waypoint.
    """
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[1] != 2 or path.shape[0] < 2:
        raise ValueError(f"a point path must have shape (m, 2) with m >= 2, got {path.shape}")
    diff = np.diff(path, axis=0)
    k = np.maximum(1, np.ceil(np.abs(diff).max(axis=1) / resolution)).astype(np.int64)
    seg = np.repeat(np.arange(k.size), k)
    frac = (np.arange(seg.size) - np.repeat(np.cumsum(k) - k, k)) / np.repeat(k, k)
    out = path[seg] + frac[:, None] * diff[seg]
    return np.vstack([out, path[-1:]])


def _length(path: np.ndarray) -> float:
    return float(np.sum(np.sqrt(np.sum(np.diff(path, axis=0) ** 2, axis=1))))


@dataclass(frozen=True)
class PointAdaptParams:
    """Parameters of the point robot's adaptation (see the module docstring).

    Parameters
    ----------
    resolution : float
        Control-point spacing e (per coordinate).
    sigma : float
        Displacement standard deviation per coordinate.
    taper : int
        Neighbours each side of a colliding run that share its displacement (cosine taper).
    max_rounds : int
        Round budget of a trial.
    length_cap : float
        A trial whose path exceeds this multiple of its initial length fails.
    """

    resolution: float = 0.05
    sigma: float = 0.05
    taper: int = 4
    max_rounds: int = 25
    length_cap: float = 4.0

    def __post_init__(self):
        if not self.resolution > 0 or not self.sigma >= 0:
            raise ValueError("need resolution > 0 and sigma >= 0")
        if self.taper < 0 or self.max_rounds < 0 or not self.length_cap >= 1:
            raise ValueError("need taper >= 0, max_rounds >= 0 and length_cap >= 1")


def adapt_trial(
    dense: np.ndarray,
    centres: np.ndarray,
    radii: np.ndarray,
    g: np.random.Generator,
    params: PointAdaptParams,
    lo: np.ndarray,
    hi: np.ndarray,
) -> tuple[bool, np.ndarray, int, int, bool]:
    """One adaptation trial on the control points ``dense`` (see the module docstring).

    Parameters
    ----------
    dense : numpy.ndarray
        The control points (n, 2): a path densified at ``params.resolution``.
    centres, radii : numpy.ndarray
        The discs (m, 2) and (m,).
    g : numpy.random.Generator
        The trial's random numbers (one 2-vector per colliding run and round).
    params : PointAdaptParams
        The adaptation parameters.
    lo, hi : numpy.ndarray
        The workspace bounds (2,) the points are clipped to.

    Returns
    -------
    success : bool
        No segment collides.
    points : numpy.ndarray
        The final control points.
    n_rounds : int
        Rounds performed.
    n_checks : int
        Segment checks performed.
    cap_hit : bool
        The trial failed on the length cap.
    """
    c = dense.copy()
    cap = params.length_cap * _length(c)
    ramp = (1 + np.cos(np.pi * np.arange(1, params.taper + 1) / (params.taper + 1))) / 2
    rounds = checks = 0
    while True:
        hit = segments_hit(c[:-1], c[1:], centres, radii)
        checks += hit.size
        if not hit.any():
            return True, c, rounds, checks, False
        if rounds == params.max_rounds:
            return False, c, rounds, checks, False
        rounds += 1
        n = c.shape[0]
        edges = np.diff(np.concatenate([[0], hit.astype(np.int8), [0]]))
        for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
            w = np.zeros(n)
            w[a : b + 1] = 1.0  # segments a..b-1 join points a..b
            for d, v in enumerate(ramp, start=1):
                if a - d >= 0:
                    w[a - d] = max(w[a - d], v)
                if b + d < n:
                    w[b + d] = max(w[b + d], v)
            w[0] = w[-1] = 0.0
            c = np.clip(c + w[:, None] * g.normal(0.0, params.sigma, 2), lo, hi)
        c = densify(c, params.resolution)
        if _length(c) > cap:
            return False, c, rounds, checks, True


def pair_failure_rates(
    paths: Sequence[np.ndarray | None],
    problems: Sequence,
    pair_problem_ids,
    pair_primitive_ids,
    *,
    n_trials: int,
    seed: int,
    stream: str,
    params: PointAdaptParams,
    ends: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
) -> tuple[np.ndarray, dict]:
    """Failure rate of each (problem, primitive) pair over ``n_trials`` trials.

    A pair whose path is free costs 0 without trials; one whose start or goal lies in a
    disc costs 1; otherwise trial t of pair (i, j) is :func:`adapt_trial` with the random
    numbers of ``primsel.seeding.rng(seed, stream, i, j, t)``.

    Parameters
    ----------
    paths : sequence of numpy.ndarray or None
        The library's waypoint paths (m, 2) (a path in a pair is not None).
    problems : sequence of Problem
        The problems (``centres``, ``radii``).
    pair_problem_ids, pair_primitive_ids : array_like
        (n_pairs,) int ids of the pairs.
    n_trials : int
        Trials per pair, >= 1.
    seed : int
        Seed of the random numbers.
    stream : str
        Name of the random stream.
    params : PointAdaptParams
        The adaptation parameters.
    ends : numpy.ndarray
        Start and goal (2, 2).
    lo, hi : numpy.ndarray
        The workspace bounds (2,).

    Returns
    -------
    rates : numpy.ndarray
        (n_pairs,) failure rates.
    stats : dict
        The keys of :meth:`primsel.motion.domain.MotionDomain.failure_rates`, and
        ``n_endpoint_collisions``, ``trials_per_s``, ``params``.
    """
    if n_trials < 1:
        raise ValueError(f"n_trials must be >= 1, got {n_trials}")
    prob = np.asarray(pair_problem_ids, dtype=np.int64).reshape(-1)
    prim = np.asarray(pair_primitive_ids, dtype=np.int64).reshape(-1)
    if prob.shape != prim.shape:
        raise ValueError("pair_problem_ids and pair_primitive_ids differ in length")
    if prob.size and (prob.min() < 0 or prob.max() >= len(problems)):
        raise ValueError("a pair's problem id is out of range")
    if prim.size and (prim.min() < 0 or prim.max() >= len(paths)):
        raise ValueError("a pair's primitive id is out of range")
    t0 = time.perf_counter()
    n = prob.size
    rates = np.zeros(n)
    colliding = np.zeros(n, dtype=bool)
    endpoint = np.zeros(n, dtype=bool)
    cap_hits = np.zeros(n, dtype=np.int64)
    successes = np.zeros(n, dtype=np.int64)
    mean_rounds = np.zeros(n)
    mean_checks = np.zeros(n)
    trials = checks = 0
    trial_seconds = 0.0
    state_ok = {}
    for p, (i, j) in enumerate(zip(prob.tolist(), prim.tolist(), strict=True)):
        path, problem = paths[j], problems[i]
        if path is None:
            raise ValueError(f"primitive {j} has no path")
        if i not in state_ok:
            state_ok[i] = not segments_hit(ends, ends, problem.centres, problem.radii).any()
        path = np.asarray(path, dtype=np.float64)
        if not state_ok[i]:
            endpoint[p], rates[p] = True, 1.0
            continue
        mean_checks[p] = path.shape[0] - 1
        if not segments_hit(path[:-1], path[1:], problem.centres, problem.radii).any():
            checks += path.shape[0] - 1
            continue
        colliding[p] = True
        dense = densify(path, params.resolution)
        t1 = time.perf_counter()
        out = [
            adapt_trial(
                dense,
                problem.centres,
                problem.radii,
                keyed_rng(seed, stream, i, j, t),
                params,
                lo,
                hi,
            )
            for t in range(n_trials)
        ]
        trial_seconds += time.perf_counter() - t1
        rates[p] = 1.0 - sum(o[0] for o in out) / n_trials
        cap_hits[p] = sum(o[4] for o in out)
        successes[p] = sum(bool(o[0]) for o in out)
        mean_rounds[p] = np.mean([o[2] for o in out])
        mean_checks[p] = np.mean([o[3] for o in out])
        trials += n_trials
        checks += sum(o[3] for o in out)
    stats = {
        "colliding": colliding,
        "endpoint_collisions": endpoint,
        "cap_hits": cap_hits,
        "successes": successes,
        # every check here is an exact segment test, so a success is certified as it stands
        "uncertified_successes": np.zeros(n, dtype=np.int64),
        "mean_rounds": mean_rounds,
        "mean_checks": mean_checks,
        "n_pairs": int(n),
        "n_colliding": int(colliding.sum()),
        "n_endpoint_collisions": int(endpoint.sum()),
        "trials": int(trials),
        "checks": int(checks),
        "seconds": time.perf_counter() - t0,
        "trial_seconds": trial_seconds,
        "trials_per_s": trials / trial_seconds if trials and trial_seconds > 0 else math.nan,
        "n_threads": 1,
        "params": asdict(params),
    }
    return rates, stats


__all__ = ["PointAdaptParams", "adapt_trial", "densify", "pair_failure_rates", "segments_hit"]
