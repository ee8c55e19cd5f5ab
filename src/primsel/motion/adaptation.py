"""Adapting a primitive's path to a new problem (paper V.B), compiled with numba.

The paper: discretise the path at resolution e, collision-check it against the new problem;
if a configuration collides, perturb "the configurations in collision" with zero-mean
Gaussian noise (std 5 degrees per joint) and repeat until the path is free or the cutoff is
reached; the cost of a (primitive, problem) pair is the failure rate over 100 trials.

Perturbing single configurations (the literal reading) is ill-posed: because 5 degrees > e
the dense path grows ~4x per round and every failure is a length-cap failure within a few
rounds (measured on a prototype, see issue 3). We read "perturb the configurations in
collision" as a **smooth local deformation**, one trial being:

1. Control points ``C`` = the primitive path densified at e (``n`` points). The start
   ``C[0]`` and goal ``C[n-1]`` never move.
2. Segment i joins ``C[i]`` and ``C[i+1]``; it is discretised into
   ``k_i = max(1, ceil(max_j |C[i+1,j] - C[i,j]| / e))`` configurations
   ``C[i] + (t/k_i)(C[i+1]-C[i])``, t = 0..k_i-1 (the dense path is all of them + the goal).
   Segment i *collides* when any of its configurations does.
3. Round 0: check every segment; no collision -> success after 0 rounds.
4. Each round r = 1..max_rounds:
   a. every maximal run of colliding segments a..b-1 is the control-point range [a, b];
      ranges are taken in order and merged while ``next_a - current_b < merge_gap``;
   b. for each range, in order, draw one displacement ``delta ~ N(0, sigma^2 I_4)`` (4
      counter-based normals), add ``w * delta`` to ``C[a-taper .. b+taper]`` (clipped to
      ``1 .. n-2``) with ``w = 1`` on [a, b] and the cosine taper
      ``w = (1 + cos(pi d / (taper+1))) / 2`` at distance d = 1..taper outside it, then clamp
      to the joint limits. Displacements accumulate on C (a random walk), and the dense path
      is rebuilt from C, so nothing ratchets;
   c. re-discretise the segments whose end points moved (re-densify where neighbours are now
      farther apart than e); if the dense path is longer than ``length_cap x`` its initial
      length the trial fails (cap hit);
   d. re-check only those segments; no colliding segment -> success after r rounds.
5. After ``max_rounds`` rounds without success the trial fails (or earlier, when the opt-in
   wall-clock limit ``time_limit_s`` is exceeded; that mode is not reproducible).

``n_checks`` counts configuration checks (every configuration of every re-checked segment:
the checks run as vectorised batches, without early exit). The random numbers of a trial
depend only on (seed, stream, problem id, primitive id, trial index) through
:mod:`primsel.motion.rng`, so results do not depend on how pairs are sharded nor on the
numba thread count. :mod:`primsel.motion.adaptation_reference` is a plain
numpy implementation of the same procedure; tests check the two agree exactly.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numba
import numpy as np

from primsel.motion.arm import (
    DEFAULT_ARM,
    N_LINKS,
    Arm,
    check_path_array,
    config_collides,
    densify,
    n_steps,
    sincos,
)
from primsel.motion.planning import DEFAULT_RESOLUTION
from primsel.motion.problems import Problem
from primsel.motion.rng import normal_pair, seed_key, trial_key

#: Default round budget, calibrated so a failed trial costs about the work of the paper's
#: 0.1 s cutoff (see notes/motion_substrate.md and :func:`adaptation_diagnostics`).
DEFAULT_MAX_ROUNDS = 25


@dataclass(frozen=True)
class AdaptParams:
    """Parameters of the adaptation procedure (module docstring).

    ``sigma_deg``: perturbation std per joint (paper: 5 degrees). ``resolution``: e in rad.
    ``taper``: neighbours on each side that receive a cosine-tapered share of a displacement.
    ``merge_gap``: colliding ranges closer than this (in control-point indices) share one
    displacement. ``max_rounds``: deterministic round budget. ``length_cap``: a trial whose
    dense path exceeds this multiple of its initial length fails. ``time_limit_s``: opt-in
    wall-clock cutoff per trial (None = off, the reproducible default).
    """

    resolution: float = DEFAULT_RESOLUTION
    sigma_deg: float = 5.0
    taper: int = 20
    merge_gap: int = 20
    max_rounds: int = DEFAULT_MAX_ROUNDS
    length_cap: float = 4.0
    time_limit_s: float | None = None

    def __post_init__(self):
        if not self.resolution > 0:
            raise ValueError(f"resolution must be positive, got {self.resolution}")
        if not self.sigma_deg >= 0:
            raise ValueError(f"sigma_deg must be >= 0, got {self.sigma_deg}")
        if self.taper < 0 or self.merge_gap < 0:
            raise ValueError("taper and merge_gap must be >= 0")
        if self.max_rounds < 0:
            raise ValueError(f"max_rounds must be >= 0, got {self.max_rounds}")
        if not self.length_cap >= 1.0:
            raise ValueError(f"length_cap must be >= 1, got {self.length_cap}")
        if self.time_limit_s is not None and not self.time_limit_s > 0:
            raise ValueError(f"time_limit_s must be positive or None, got {self.time_limit_s}")

    @property
    def sigma(self) -> float:
        return math.radians(self.sigma_deg)

    def taper_weights(self) -> np.ndarray:
        """w[d] for d = 0..taper (w[0] = 1), shared by the kernel and the reference."""
        d = np.arange(self.taper + 1, dtype=np.float64)
        _, c = sincos_table(np.pi * d / (self.taper + 1))
        w = 0.5 * (1.0 + c)
        w[0] = 1.0
        return w

    def as_dict(self) -> dict:
        return asdict(self)


#: The default adaptation parameters.
DEFAULT_PARAMS = AdaptParams()


def sincos_table(x: np.ndarray):
    from primsel.motion.arm import sincos_np

    return sincos_np(x)


# ----------------------------------------------------------------------------------------
# Packing inputs for the kernel
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PackedProblems:
    """Problems as padded obstacle tables for the compiled checker (see arm.obstacle_tables)."""

    cx: np.ndarray  # (P, M)
    cy: np.ndarray
    r2: np.ndarray
    link_obs: np.ndarray  # (P, 4, M) int64
    link_cnt: np.ndarray  # (P, 4) int64

    @classmethod
    def build(cls, problems: Sequence[Problem], lengths: np.ndarray) -> PackedProblems:
        if len(problems) == 0:
            raise ValueError("need at least one problem")
        m = max(1, max(p.n_obstacles for p in problems))
        n = len(problems)
        cx = np.zeros((n, m))
        cy = np.zeros((n, m))
        r2 = np.zeros((n, m))
        link_obs = np.zeros((n, N_LINKS, m), dtype=np.int64)
        link_cnt = np.zeros((n, N_LINKS), dtype=np.int64)
        reach = np.cumsum(lengths)
        for i, p in enumerate(problems):
            if not isinstance(p, Problem):
                raise TypeError(f"problems[{i}] is {type(p).__name__}, not Problem")
            k = p.n_obstacles
            cx[i, :k] = p.centres[:, 0]
            cy[i, :k] = p.centres[:, 1]
            r2[i, :k] = p.radii * p.radii
            gap = np.hypot(p.centres[:, 0], p.centres[:, 1]) - p.radii
            for j in range(N_LINKS):
                idx = np.flatnonzero(gap < reach[j])
                link_obs[i, j, : idx.size] = idx
                link_cnt[i, j] = idx.size
        return cls(cx, cy, r2, link_obs, link_cnt)


@dataclass(frozen=True)
class PackedPaths:
    """Primitive paths densified at e, concatenated: ``dense`` (N, 4), ``offsets`` (n+1,)."""

    dense: np.ndarray
    offsets: np.ndarray

    @classmethod
    def build(cls, paths: Sequence[np.ndarray | None], resolution: float) -> PackedPaths:
        dens = []
        for i, p in enumerate(paths):
            if p is None:
                dens.append(np.zeros((0, N_LINKS)))
            else:
                dens.append(densify(check_path_array(p, f"paths[{i}]"), resolution))
        offsets = np.zeros(len(dens) + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([d.shape[0] for d in dens])
        dense = np.ascontiguousarray(np.concatenate(dens)) if dens else np.zeros((0, N_LINKS))
        return cls(dense, offsets)

    def path(self, i: int) -> np.ndarray:
        return self.dense[self.offsets[i] : self.offsets[i + 1]]


# ----------------------------------------------------------------------------------------
# The compiled kernel
# ----------------------------------------------------------------------------------------


@numba.njit(cache=True)
def _now():
    with numba.objmode(t="float64"):
        t = time.perf_counter()
    return t


@numba.njit(cache=True, inline="always")
def _link_hits(P, ka, cx, cy, r2, hit, m):
    """OR into hit[:m] whether the link from point ka to point ka+1 of P hits circle (cx, cy)."""
    for i in range(m):
        ax = P[2 * ka, i]
        ay = P[2 * ka + 1, i]
        dx = P[2 * ka + 2, i] - ax
        dy = P[2 * ka + 3, i] - ay
        wx = cx - ax
        wy = cy - ay
        dd = dx * dx + dy * dy
        t = (wx * dx + wy * dy) / dd
        t = min(max(t, 0.0), 1.0)
        ex = cx - (ax + t * dx)
        ey = cy - (ay + t * dy)
        hit[i] = hit[i] | (ex * ex + ey * ey < r2)


@numba.njit(cache=True)
def batch_collide(Q, m, lengths, cx, cy, r2, link_obs, link_cnt, P, hit):
    """Collision flags hit[:m] of the configurations Q[:, :m] (laid out per joint).

    Same arithmetic as :func:`primsel.motion.arm.config_collides`, organised as loops over
    configurations so LLVM vectorises the kinematics and the segment tests (~2.5x faster
    than checking configuration by configuration). P (10, >= m) is workspace: base and joint
    positions x, y per configuration.
    """
    l0 = lengths[0]
    l1 = lengths[1]
    l2 = lengths[2]
    l3 = lengths[3]
    for i in range(m):
        t = Q[0, i]
        s, c = sincos(t)
        x = l0 * c
        y = l0 * s
        P[0, i] = 0.0
        P[1, i] = 0.0
        P[2, i] = x
        P[3, i] = y
        t = t + Q[1, i]
        s, c = sincos(t)
        x = x + l1 * c
        y = y + l1 * s
        P[4, i] = x
        P[5, i] = y
        t = t + Q[2, i]
        s, c = sincos(t)
        x = x + l2 * c
        y = y + l2 * s
        P[6, i] = x
        P[7, i] = y
        t = t + Q[3, i]
        s, c = sincos(t)
        x = x + l3 * c
        y = y + l3 * s
        P[8, i] = x
        P[9, i] = y
        hit[i] = False
    for k in range(4):
        for j in range(link_cnt[k]):
            o = link_obs[k, j]
            _link_hits(P, k, cx[o], cy[o], r2[o], hit, m)


@numba.njit(cache=True)
def _steps(C, i, resolution):
    return n_steps(
        C[i, 0],
        C[i, 1],
        C[i, 2],
        C[i, 3],
        C[i + 1, 0],
        C[i + 1, 1],
        C[i + 1, 2],
        C[i + 1, 3],
        resolution,
    )


@numba.njit(cache=True)
def _check_segments(C, segs, nsegs, ks, col, Q, P, hit, lengths, cx, cy, r2, link_obs, link_cnt):
    """Re-check segments segs[:nsegs] (increasing); update col; return (checks, d_ncol)."""
    m = 0
    for j in range(nsegs):
        s = segs[j]
        k = ks[s]
        a0 = C[s, 0]
        a1 = C[s, 1]
        a2 = C[s, 2]
        a3 = C[s, 3]
        d0 = C[s + 1, 0] - a0
        d1 = C[s + 1, 1] - a1
        d2 = C[s + 1, 2] - a2
        d3 = C[s + 1, 3] - a3
        for t in range(k):
            f = t / k
            Q[0, m] = a0 + f * d0
            Q[1, m] = a1 + f * d1
            Q[2, m] = a2 + f * d2
            Q[3, m] = a3 + f * d3
            m += 1
    batch_collide(Q, m, lengths, cx, cy, r2, link_obs, link_cnt, P, hit)
    dn = 0
    i = 0
    for j in range(nsegs):
        s = segs[j]
        h = False
        for _t in range(ks[s]):
            h = h | hit[i]
            i += 1
        if h != col[s]:
            dn += 1 if h else -1
            col[s] = h
    return m, dn


@numba.njit(cache=True)
def adapt_trial(
    C,
    key,
    lengths,
    cx,
    cy,
    r2,
    link_obs,
    link_cnt,
    resolution,
    sigma,
    taper_w,
    merge_gap,
    max_rounds,
    length_cap,
    joint_limit,
    time_limit,
):
    """Run one adaptation trial in place on control points C (n, 4).

    Returns (success, rounds, checks, cap_hit, max_length_ratio); C holds the final control
    points. ``time_limit`` <= 0 disables the wall-clock cutoff.
    """
    n = C.shape[0]
    nseg = n - 1
    taper = taper_w.shape[0] - 1
    if config_collides(
        C[0, 0], C[0, 1], C[0, 2], C[0, 3], lengths, cx, cy, r2, link_obs, link_cnt
    ) or config_collides(
        C[n - 1, 0], C[n - 1, 1], C[n - 1, 2], C[n - 1, 3], lengths, cx, cy, r2, link_obs, link_cnt
    ):
        return False, 0, np.int64(2), False, 1.0
    t0 = _now() if time_limit > 0 else 0.0
    ks = np.empty(nseg, dtype=np.int64)
    col = np.zeros(nseg, dtype=np.bool_)
    dirty = np.zeros(nseg, dtype=np.bool_)
    segs = np.empty(nseg, dtype=np.int64)
    ra = np.empty(nseg, dtype=np.int64)
    rb = np.empty(nseg, dtype=np.int64)
    total = 1
    for i in range(nseg):
        k = _steps(C, i, resolution)
        ks[i] = k
        total += k
        segs[i] = i
    n0 = total
    cap = length_cap * n0
    width = 2 * total
    Q = np.empty((4, width))
    P = np.empty((10, width))
    hit = np.empty(width, dtype=np.bool_)
    checks, ncol = _check_segments(
        C, segs, nseg, ks, col, Q, P, hit, lengths, cx, cy, r2, link_obs, link_cnt
    )
    checks = np.int64(checks)
    if ncol == 0:
        return True, 0, checks, False, 1.0
    max_ratio = 1.0
    counter = np.uint64(0)
    four = np.uint64(4)
    two = np.uint64(2)
    for r in range(1, max_rounds + 1):
        # a. colliding runs -> merged control-point ranges
        nr = 0
        i = 0
        while i < nseg:
            if col[i]:
                a = i
                while i < nseg and col[i]:
                    i += 1
                if nr > 0 and a - rb[nr - 1] < merge_gap:
                    rb[nr - 1] = i
                else:
                    ra[nr] = a
                    rb[nr] = i
                    nr += 1
            else:
                i += 1
        # b. one tapered displacement per range
        for j in range(nr):
            z0, z1 = normal_pair(key, counter)
            z2, z3 = normal_pair(key, counter + two)
            counter += four
            e0 = sigma * z0
            e1 = sigma * z1
            e2 = sigma * z2
            e3 = sigma * z3
            a = ra[j]
            b = rb[j]
            lo = max(a - taper, 1)
            hi = min(b + taper, n - 2)
            for idx in range(lo, hi + 1):
                if idx < a:
                    w = taper_w[a - idx]
                elif idx > b:
                    w = taper_w[idx - b]
                else:
                    w = 1.0
                C[idx, 0] = min(max(C[idx, 0] + w * e0, -joint_limit), joint_limit)
                C[idx, 1] = min(max(C[idx, 1] + w * e1, -joint_limit), joint_limit)
                C[idx, 2] = min(max(C[idx, 2] + w * e2, -joint_limit), joint_limit)
                C[idx, 3] = min(max(C[idx, 3] + w * e3, -joint_limit), joint_limit)
            for s in range(lo - 1, hi + 1):
                dirty[s] = True
        # c. re-discretise what moved; length cap
        nd = 0
        for s in range(nseg):
            if dirty[s]:
                dirty[s] = False
                k = _steps(C, s, resolution)
                total += k - ks[s]
                ks[s] = k
                segs[nd] = s
                nd += 1
        ratio = total / n0
        if ratio > max_ratio:
            max_ratio = ratio
        if total > cap:
            return False, r, checks, True, max_ratio
        if total > width:  # workspace grows with the dense path (only without a tight cap)
            width = 2 * total
            Q = np.empty((4, width))
            P = np.empty((10, width))
            hit = np.empty(width, dtype=np.bool_)
        # d. re-check what moved
        chk, dn = _check_segments(
            C, segs, nd, ks, col, Q, P, hit, lengths, cx, cy, r2, link_obs, link_cnt
        )
        checks += chk
        ncol += dn
        if ncol == 0:
            return True, r, checks, False, max_ratio
        if time_limit > 0 and _now() - t0 > time_limit:
            return False, r, checks, False, max_ratio
    return False, max_rounds, checks, False, max_ratio


@numba.njit(cache=True, parallel=True)
def _pairs_initially_free(
    dense,
    offsets,
    pair_prob,
    pair_prim,
    lengths,
    cx,
    cy,
    r2,
    link_obs,
    link_cnt,
    resolution,
    free,
    endpoint_bad,
    checks,
):
    for p in numba.prange(pair_prob.shape[0]):
        prob = pair_prob[p]
        off = offsets[pair_prim[p]]
        n = offsets[pair_prim[p] + 1] - off
        C = dense[off : off + n]
        lo = link_obs[prob]
        lc = link_cnt[prob]
        bad = config_collides(
            C[0, 0], C[0, 1], C[0, 2], C[0, 3], lengths, cx[prob], cy[prob], r2[prob], lo, lc
        ) or config_collides(
            C[n - 1, 0],
            C[n - 1, 1],
            C[n - 1, 2],
            C[n - 1, 3],
            lengths,
            cx[prob],
            cy[prob],
            r2[prob],
            lo,
            lc,
        )
        endpoint_bad[p] = bad
        nseg = n - 1
        ks = np.empty(nseg, dtype=np.int64)
        segs = np.arange(nseg)
        col = np.zeros(nseg, dtype=np.bool_)
        total = 0
        for i in range(nseg):
            ks[i] = _steps(C, i, resolution)
            total += ks[i]
        Q = np.empty((4, total))
        P = np.empty((10, total))
        hit = np.empty(total, dtype=np.bool_)
        chk, ncol = _check_segments(
            C, segs, nseg, ks, col, Q, P, hit, lengths, cx[prob], cy[prob], r2[prob], lo, lc
        )
        free[p] = (not bad) and ncol == 0
        checks[p] = chk


@numba.njit(cache=True, parallel=True)
def _run_trials(
    item_pair,
    item_trial,
    dense,
    offsets,
    pair_prob,
    pair_prim,
    pair_key_prob,
    pair_key_prim,
    seed_k,
    lengths,
    cx,
    cy,
    r2,
    link_obs,
    link_cnt,
    resolution,
    sigma,
    taper_w,
    merge_gap,
    max_rounds,
    length_cap,
    joint_limit,
    time_limit,
    out_success,
    out_rounds,
    out_checks,
    out_cap,
    out_ratio,
):
    for it in numba.prange(item_pair.shape[0]):
        p = item_pair[it]
        prob = pair_prob[p]
        prim = pair_prim[p]
        off = offsets[prim]
        n = offsets[prim + 1] - off
        C = np.empty((n, 4))
        for i in range(n):
            C[i, 0] = dense[off + i, 0]
            C[i, 1] = dense[off + i, 1]
            C[i, 2] = dense[off + i, 2]
            C[i, 3] = dense[off + i, 3]
        key = trial_key(seed_k, pair_key_prob[p], pair_key_prim[p], item_trial[it])
        ok, rounds, chk, caphit, ratio = adapt_trial(
            C,
            key,
            lengths,
            cx[prob],
            cy[prob],
            r2[prob],
            link_obs[prob],
            link_cnt[prob],
            resolution,
            sigma,
            taper_w,
            merge_gap,
            max_rounds,
            length_cap,
            joint_limit,
            time_limit,
        )
        out_success[it] = ok
        out_rounds[it] = rounds
        out_checks[it] = chk
        out_cap[it] = caphit
        out_ratio[it] = ratio


# ----------------------------------------------------------------------------------------
# Public API
# ----------------------------------------------------------------------------------------


def _validate_pairs(pair_problem_ids, pair_primitive_ids, n_problems, n_paths, paths):
    prob = np.ascontiguousarray(pair_problem_ids, dtype=np.int64).reshape(-1)
    prim = np.ascontiguousarray(pair_primitive_ids, dtype=np.int64).reshape(-1)
    if prob.shape != prim.shape:
        raise ValueError(
            f"pair_problem_ids {prob.shape} and pair_primitive_ids {prim.shape} "
            "must have the same length"
        )
    if prob.size and (prob.min() < 0 or prob.max() >= n_problems):
        raise ValueError(f"pair_problem_ids must index the {n_problems} problems")
    if prim.size and (prim.min() < 0 or prim.max() >= n_paths):
        raise ValueError(f"pair_primitive_ids must index the {n_paths} paths")
    for j in np.unique(prim):
        if paths[j] is None:
            raise ValueError(f"primitive {j} has no path (unsolved problem)")
    return prob, prim


def failure_rates(
    paths: Sequence[np.ndarray | None],
    problems: Sequence[Problem],
    pair_problem_ids,
    pair_primitive_ids,
    *,
    n_trials: int = 100,
    seed: int = 0,
    stream: str = "adapt",
    params: AdaptParams = DEFAULT_PARAMS,
    arm: Arm = DEFAULT_ARM,
    return_trials: bool = False,
):
    """Adaptation failure rate of each (primitive path, problem) pair over ``n_trials`` trials.

    ``paths[j]`` is primitive j's waypoint path (m_j, 4); ``problems[i]`` the problem with id
    i; pair p adapts ``paths[pair_primitive_ids[p]]`` to ``problems[pair_problem_ids[p]]``.
    Trial random numbers are keyed by (seed, stream, problem id, primitive id, trial), where the
    ids are these indices: give every pool its own ``stream`` (e.g. "train", "test") so pools
    with overlapping ids draw independent numbers. A pair whose path is already free at e
    costs 0 without trials; a pair whose start or goal collides costs 1 (counted).

    Returns ``(rates, stats)``: rates (n_pairs,) float64 and a dict of per-pair arrays
    (``colliding``, ``successes``, ``failures``, ``cap_hits``, ``mean_rounds``,
    ``mean_checks``, ``endpoint_collisions``) and totals (``seconds``, ``trials``,
    ``trials_per_s``, ``checks``). With ``return_trials`` the per-trial arrays of the
    colliding pairs are added under ``stats['trials']``.
    """
    if n_trials < 1:
        raise ValueError(f"n_trials must be >= 1, got {n_trials}")
    if not isinstance(params, AdaptParams):
        raise TypeError("params must be an AdaptParams")
    prob, prim = _validate_pairs(
        pair_problem_ids, pair_primitive_ids, len(problems), len(paths), paths
    )
    n_pairs = prob.size
    t_start = time.perf_counter()
    lengths = arm.lengths
    # Only pack what the pairs use, so shards stay cheap; the RNG keys use the global ids.
    used_prob, prob_local = np.unique(prob, return_inverse=True)
    used_prim, prim_local = np.unique(prim, return_inverse=True)
    pp = PackedProblems.build([problems[i] for i in used_prob], lengths)
    pk = PackedPaths.build([paths[j] for j in used_prim], params.resolution)
    prob_local = np.ascontiguousarray(prob_local, dtype=np.int64)
    prim_local = np.ascontiguousarray(prim_local, dtype=np.int64)

    free = np.zeros(n_pairs, dtype=np.bool_)
    endpoint_bad = np.zeros(n_pairs, dtype=np.bool_)
    first_checks = np.zeros(n_pairs, dtype=np.int64)
    if n_pairs:
        _pairs_initially_free(
            pk.dense,
            pk.offsets,
            prob_local,
            prim_local,
            lengths,
            pp.cx,
            pp.cy,
            pp.r2,
            pp.link_obs,
            pp.link_cnt,
            params.resolution,
            free,
            endpoint_bad,
            first_checks,
        )
    colliding = ~free & ~endpoint_bad
    cp = np.flatnonzero(colliding)
    item_pair = np.repeat(cp, n_trials).astype(np.int64)
    item_trial = np.tile(np.arange(n_trials, dtype=np.int64), cp.size)
    n_items = item_pair.size
    succ = np.zeros(n_items, dtype=np.bool_)
    rounds = np.zeros(n_items, dtype=np.int64)
    checks = np.zeros(n_items, dtype=np.int64)
    cap = np.zeros(n_items, dtype=np.bool_)
    ratio = np.ones(n_items)
    t_trials = time.perf_counter()
    if n_items:
        _run_trials(
            item_pair,
            item_trial,
            pk.dense,
            pk.offsets,
            prob_local,
            prim_local,
            prob,
            prim,
            seed_key(seed, stream),
            lengths,
            pp.cx,
            pp.cy,
            pp.r2,
            pp.link_obs,
            pp.link_cnt,
            params.resolution,
            params.sigma,
            params.taper_weights(),
            params.merge_gap,
            params.max_rounds,
            params.length_cap,
            arm.joint_limit,
            params.time_limit_s or 0.0,
            succ,
            rounds,
            checks,
            cap,
            ratio,
        )
    trial_seconds = time.perf_counter() - t_trials

    rates = np.where(endpoint_bad, 1.0, 0.0)
    successes = np.zeros(n_pairs, dtype=np.int64)
    cap_hits = np.zeros(n_pairs, dtype=np.int64)
    mean_rounds = np.zeros(n_pairs)
    mean_checks = first_checks.astype(np.float64)
    if cp.size:
        s = succ.reshape(cp.size, n_trials)
        successes[cp] = s.sum(axis=1)
        cap_hits[cp] = cap.reshape(cp.size, n_trials).sum(axis=1)
        mean_rounds[cp] = rounds.reshape(cp.size, n_trials).mean(axis=1)
        mean_checks[cp] = checks.reshape(cp.size, n_trials).mean(axis=1)
        rates[cp] = 1.0 - successes[cp] / n_trials
    failures = np.where(colliding, n_trials - successes, 0)
    failures[endpoint_bad] = n_trials
    seconds = time.perf_counter() - t_start
    stats = {
        "colliding": colliding,
        "endpoint_collisions": endpoint_bad,
        "successes": successes,
        "failures": failures,
        "cap_hits": cap_hits,
        "mean_rounds": mean_rounds,
        "mean_checks": mean_checks,
        "n_pairs": int(n_pairs),
        "n_colliding": int(cp.size),
        "n_endpoint_collisions": int(endpoint_bad.sum()),
        "trials": int(n_items),
        "checks": int(checks.sum() + first_checks[free].sum()),
        "seconds": seconds,
        "trial_seconds": trial_seconds,
        "trials_per_s": n_items / trial_seconds if n_items and trial_seconds > 0 else math.nan,
        "seconds_per_check": trial_seconds / checks.sum() if n_items and checks.sum() else math.nan,
        "n_threads": int(numba.get_num_threads()),
        "params": params.as_dict(),
    }
    if return_trials:
        stats["trials_detail"] = {
            "pair": item_pair,
            "trial": item_trial,
            "success": succ,
            "rounds": rounds,
            "checks": checks,
            "cap_hit": cap,
            "max_length_ratio": ratio,
        }
    return rates, stats


def adapt_once(
    path: np.ndarray,
    problem: Problem,
    *,
    seed: int = 0,
    stream: str = "online",
    problem_id: int = 0,
    primitive_id: int = 0,
    trial: int = 0,
    params: AdaptParams = DEFAULT_PARAMS,
    arm: Arm = DEFAULT_ARM,
):
    """One adaptation trial of ``path`` to ``problem``.

    Returns ``(success, adapted_path, n_rounds, n_checks)``; ``adapted_path`` is the final
    dense path (the densified control points, collision-free at e when ``success``).
    The random numbers are those of trial ``trial`` of the pair (problem_id, primitive_id)
    in :func:`failure_rates` with the same seed and stream.
    """
    path = check_path_array(path)
    if not isinstance(problem, Problem):
        raise TypeError(f"problem must be a Problem, got {type(problem).__name__}")
    pp = PackedProblems.build([problem], arm.lengths)
    C = np.ascontiguousarray(densify(path, params.resolution))
    key = trial_key(
        seed_key(seed, stream), np.uint64(problem_id), np.uint64(primitive_id), np.uint64(trial)
    )
    ok, rounds, chk, _cap, _ratio = adapt_trial(
        C,
        np.uint64(key),
        arm.lengths,
        pp.cx[0],
        pp.cy[0],
        pp.r2[0],
        pp.link_obs[0],
        pp.link_cnt[0],
        params.resolution,
        params.sigma,
        params.taper_weights(),
        params.merge_gap,
        params.max_rounds,
        params.length_cap,
        arm.joint_limit,
        params.time_limit_s or 0.0,
    )
    return bool(ok), densify(C, params.resolution), int(rounds), int(chk)


def adaptation_diagnostics(
    paths: Sequence[np.ndarray | None],
    problems: Sequence[Problem],
    pair_problem_ids,
    pair_primitive_ids,
    *,
    n_trials: int = 100,
    seed: int = 0,
    stream: str = "diagnostics",
    params: AdaptParams = DEFAULT_PARAMS,
    budgets: Sequence[int] = (10, 25, 50, 100, 150, 200),
    caps: Sequence[float] = (1.5, 2.0, 3.0, 4.0, 8.0),
    reference_pairs: int = 8,
    reference_trials: int = 5,
    paper_cutoff_s: float = 0.1,
    full_study_pairs: int = 60_000,
    n_cores: int = 2,
    arm: Arm = DEFAULT_ARM,
) -> dict:
    """Data for the adaptation report: cap, budget calibration and rate histogram.

    One run with the largest budget and no length cap gives, per trial, the success round and
    the largest dense-length ratio reached; since a trial's random numbers do not depend on
    the budget or the cap, the outcome under any smaller budget B and cap c follows exactly:
    success iff it succeeded by round B without exceeding c. From that:

    (a) ``cap``: failure rates with each cap in ``caps`` and without, at ``params.max_rounds``;
    (b) ``budget``: mean rate and graded fraction per budget, and the calibration: seconds per
        round of the straightforward numpy reference (measured on ``reference_pairs`` colliding
        pairs), hence the rounds the reference performs in the paper's ``paper_cutoff_s``,
        beside the compiled kernel's seconds per round and the projected time of the full
        study (``full_study_pairs`` x ``n_trials`` at the measured colliding fraction);
    (c) ``histogram``: counts of failure rates of the colliding pairs in 10 bins at the default
        budget, with the fractions at 0, strictly between, and at 1.
    Returns plain dicts / lists (JSON-serialisable).
    """
    budgets = sorted({int(b) for b in budgets} | {int(params.max_rounds)})
    run_params = AdaptParams(
        **{**params.as_dict(), "max_rounds": max(budgets), "length_cap": 1e9, "time_limit_s": None}
    )
    rates, st = failure_rates(
        paths,
        problems,
        pair_problem_ids,
        pair_primitive_ids,
        n_trials=n_trials,
        seed=seed,
        stream=stream,
        params=run_params,
        arm=arm,
        return_trials=True,
    )
    d = st["trials_detail"]
    colliding = np.flatnonzero(st["colliding"])
    n_col = colliding.size
    out: dict = {
        "n_pairs": st["n_pairs"],
        "n_colliding": int(n_col),
        "colliding_fraction": n_col / max(st["n_pairs"], 1),
        "n_trials": n_trials,
        "params": params.as_dict(),
    }
    if n_col == 0:
        return out
    succ = d["success"].reshape(n_col, n_trials)
    rounds = d["rounds"].reshape(n_col, n_trials)
    ratio = d["max_length_ratio"].reshape(n_col, n_trials)
    checks = d["checks"].reshape(n_col, n_trials)

    def rates_at(budget, cap=np.inf):
        ok = succ & (rounds <= budget) & (ratio <= cap)
        return 1.0 - ok.mean(axis=1)

    def summary(r):
        return {
            "mean_rate": float(r.mean()),
            "frac_zero": float(np.mean(r == 0)),
            "frac_one": float(np.mean(r == 1)),
            "frac_graded": float(np.mean((r > 0) & (r < 1))),
        }

    default_b = int(params.max_rounds)
    base = rates_at(default_b)
    out["cap"] = {
        "default_cap": params.length_cap,
        "no_cap": summary(base),
        "per_cap": [
            {
                "cap": float(c),
                **summary(rates_at(default_b, c)),
                "pairs_changed": int(np.sum(rates_at(default_b, c) != base)),
            }
            for c in caps
        ],
        "max_length_ratio_failed": {
            "median": float(np.median(ratio[~(succ & (rounds <= default_b))]))
            if np.any(~(succ & (rounds <= default_b)))
            else None,
            "p99": float(np.quantile(ratio[~(succ & (rounds <= default_b))], 0.99))
            if np.any(~(succ & (rounds <= default_b)))
            else None,
            "max": float(ratio.max()),
        },
    }
    # mean cost of a failed trial at the default budget, in rounds and checks (the kernel
    # keeps running to max(budgets), so scale the checks of long failures by rounds)
    fail_default = ~(succ & (rounds <= default_b))
    per_round_checks = checks.sum() / max(rounds.sum(), 1)
    # calibration with the straightforward reference
    from primsel.motion.adaptation_reference import failure_rates_reference

    ref_sel = colliding[:reference_pairs]
    pp = np.asarray(pair_problem_ids)[ref_sel]
    pm = np.asarray(pair_primitive_ids)[ref_sel]
    ref_params = AdaptParams(**{**params.as_dict(), "time_limit_s": None})
    _, rst = failure_rates_reference(
        paths,
        problems,
        pp,
        pm,
        n_trials=reference_trials,
        seed=seed,
        stream=stream,
        params=ref_params,
        arm=arm,
    )
    ref_rounds = int(rst["trials_detail"]["rounds"].sum()) if rst["trials"] else 0
    ref_s_per_round = rst["seconds"] / ref_rounds if ref_rounds else float("nan")
    kernel_s_per_round = st["trial_seconds"] / max(int(rounds.sum()), 1)  # wall, all threads
    mean_checks_default = float(
        np.where(rounds <= default_b, checks, per_round_checks * default_b).mean()
    )
    trials_full = full_study_pairs * out["colliding_fraction"] * n_trials
    s_per_check = st["trial_seconds"] / max(int(checks.sum()), 1) * st["n_threads"]
    out["budget"] = {
        "per_budget": [{"budget": b, **summary(rates_at(b))} for b in budgets],
        "default_budget": default_b,
        "success_round_quantiles": {
            q: float(np.quantile(rounds[succ], q)) if succ.any() else None for q in (0.5, 0.9, 0.99)
        },
        "reference_seconds_per_round": ref_s_per_round,
        "reference_rounds_in_cutoff": paper_cutoff_s / ref_s_per_round
        if ref_rounds
        else float("nan"),
        "reference_failure_seconds_at_default": ref_s_per_round * default_b,
        "kernel_seconds_per_round_wall": kernel_s_per_round,
        "kernel_threads": st["n_threads"],
        "checks_per_round": float(per_round_checks),
        "mean_checks_per_trial_at_default": mean_checks_default,
        "kernel_seconds_per_check_one_thread": s_per_check,
        "projected_full_study_seconds": trials_full * mean_checks_default * s_per_check / n_cores,
        "full_study_pairs": full_study_pairs,
        "failed_fraction_at_default": float(fail_default.mean()),
    }
    edges = np.linspace(0.0, 1.0, 11)
    counts, _ = np.histogram(base, bins=edges)
    out["histogram"] = {
        "bin_edges": edges.tolist(),
        "counts": counts.tolist(),
        "rates": base.tolist(),
        **summary(base),
    }
    all_rates = rates.copy()
    all_rates[colliding] = base
    out["rates_all_pairs"] = {
        "mean_rate": float(all_rates.mean()),
        "frac_free": float(np.mean(~st["colliding"] & ~st["endpoint_collisions"])),
    }
    return out
