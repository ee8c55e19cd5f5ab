"""The compiled adaptation kernel (numba): segment checks, one trial, the parallel drivers.

This is the paper's 4-link arm's kernel, the joint angles as separate scalars (its fast
path); :mod:`primsel.motion.adaptation.kernel_n` is the same kernel for any number of
links, with the same outcomes on a 4-link arm.

The procedure is described in :mod:`primsel.motion.adaptation`;
:mod:`primsel.motion.adaptation.reference` performs the same operations in plain numpy.
Arguments are grouped in the named tuples of :mod:`primsel.motion.adaptation.packing`;
configurations are checked in batches by :mod:`primsel.motion.adaptation.batch`.

Organisation of :func:`run_trials`: the work items are split into blocks of
:data:`TRIAL_BLOCK` consecutive items, run in parallel; a block allocates one workspace
(control points, per-segment arrays, batch arrays) and reuses it for all its trials. All
trials of a pair start from the same densified path, so the start/goal check and the first
check of every segment (round 0) are computed once per pair and block, and the steps and
flags copied into each further trial; that trial still reports the same ``checks`` (the
first check's configurations are counted as if it ran them, as the reference does). Every
trial's outcome, rounds, checks, cap hit and length ratio therefore equal the numpy
reference's, whatever the thread count: a trial's random numbers come from its
:func:`primsel.motion.rng.trial_key`, and the shared first check is a pure function of the
pair. Each re-checked segment is checked in full (no early exit), so ``checks`` counts every
configuration of every re-checked segment.
"""

from __future__ import annotations

import math
import time

import numba
import numpy as np

from primsel.motion.adaptation.batch import CHUNK, batch_collide, batch_workspace
from primsel.motion.adaptation.packing import ObstacleTables
from primsel.motion.certify import path_certified
from primsel.motion.collision import config_collides, n_steps
from primsel.motion.rng import normal_pair, trial_key

#: Trials per work block of :func:`run_trials`: a block reuses one workspace and computes
#: the first check of a pair once for its consecutive trials.
TRIAL_BLOCK = 64


@numba.njit(cache=True)
def wall_clock():
    """The wall clock inside compiled code (the opt-in per-trial time limit reads it).

    Returns
    -------
    float
        ``time.perf_counter()`` in seconds.
    """
    with numba.objmode(t="float64"):
        t = time.perf_counter()
    return t


@numba.njit(cache=True, inline="always")
def tables_of(tables, i):
    """The obstacle tables of problem i of stacked tables, inside compiled code.

    Parameters
    ----------
    tables : ObstacleTables
        Tables stacked over problems.
    i : int
        The problem's index along the leading axis.

    Returns
    -------
    ObstacleTables
        Views of problem i's tables (the compiled counterpart of ``ObstacleTables.of``).
    """
    return ObstacleTables(
        tables.cx[i], tables.cy[i], tables.r2[i], tables.link_obs[i], tables.link_cnt[i]
    )


@numba.njit(cache=True, inline="always")
def _config_collides(C, i, lengths, tables):
    """Whether configuration C[i] collides (:func:`primsel.motion.collision.config_collides`)."""
    return config_collides(
        C[i, 0],
        C[i, 1],
        C[i, 2],
        C[i, 3],
        lengths,
        tables.cx,
        tables.cy,
        tables.r2,
        tables.link_obs,
        tables.link_cnt,
    )


@numba.njit(cache=True)
def _steps(C, i, resolution):
    """Steps of segment i of C (:func:`primsel.motion.collision.n_steps`)."""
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


@numba.njit(cache=True, inline="always")
def _restep(C, lo, hi, ks, resolution):
    """Set ks[s] for segments lo..hi to their steps; return the change in their sum.

    The operations of :func:`primsel.motion.collision.n_steps`, in the same order, so the
    steps are equal.
    """
    dk = 0
    base = np.uint64(lo)
    one = np.uint64(1)
    for j in range(hi - lo + 1):
        s = base + np.uint64(j)
        d = max(
            max(abs(C[s + one, 0] - C[s, 0]), abs(C[s + one, 1] - C[s, 1])),
            max(abs(C[s + one, 2] - C[s, 2]), abs(C[s + one, 3] - C[s, 3])),
        )
        k = max(1, math.ceil(d / resolution))
        dk += k - ks[s]
        ks[s] = k
    return dk


@numba.njit(cache=True)
def _workspace(n, width):
    """Per-thread workspace of trials on paths of up to ``n`` control points.

    ``(C, ks, col, dlo, dhi, ra, rb, Q, P, gap, hit)``: control points (n, 4), the
    per-segment steps, flags and interval bounds (n,), and the batch arrays for up to
    ``width`` configurations (Q (4, width) float64 and :func:`batch_workspace`).
    """
    P, gap, hit = batch_workspace(width)
    return (
        np.empty((n, 4)),
        np.empty(n, dtype=np.int64),
        np.zeros(n, dtype=np.bool_),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty((4, width)),
        P,
        gap,
        hit,
    )


@numba.njit(cache=True)
def _check_intervals(C, lo, hi, nint, ks, col, Q, P, gap, hit, lengths, tables):
    """Re-check the segments of intervals lo[j]..hi[j] (increasing, disjoint); update col.

    Returns ``(checks, d_ncol)``: the configurations checked and the change in the number of
    colliding segments. ``Q``, ``P``, ``gap``, ``hit`` must hold every configuration of the
    intervals. The configurations are ``C[s] + (t / k) (C[s+1] - C[s])`` in the reference's
    arithmetic, so the exact fallback of the batch check sees the reference's values.
    """
    m = 0
    for j in range(nint):
        for s in range(lo[j], hi[j] + 1):
            k = ks[s]
            a0 = C[s, 0]
            a1 = C[s, 1]
            a2 = C[s, 2]
            a3 = C[s, 3]
            Q[0, m] = a0
            Q[1, m] = a1
            Q[2, m] = a2
            Q[3, m] = a3
            m += 1
            if k == 1:  # the segment's only configuration is its start
                continue
            d0 = C[s + 1, 0] - a0
            d1 = C[s + 1, 1] - a1
            d2 = C[s + 1, 2] - a2
            d3 = C[s + 1, 3] - a3
            for t in range(1, k):
                f = t / k
                Q[0, m] = a0 + f * d0
                Q[1, m] = a1 + f * d1
                Q[2, m] = a2 + f * d2
                Q[3, m] = a3 + f * d3
                m += 1
    batch_collide(Q, m, lengths, tables, P, gap, hit)
    dn = 0
    i = 0
    for j in range(nint):
        for s in range(lo[j], hi[j] + 1):
            h = hit[i]
            i += 1
            for _t in range(1, ks[s]):
                h = h | hit[i]
                i += 1
            if h != col[s]:
                dn += 1 if h else -1
                col[s] = h
    return m, dn


@numba.njit(cache=True, inline="always")
def _shift(C, idx, w, e0, e1, e2, e3, joint_limit):
    """Add w * (e0, e1, e2, e3) to control point idx, clamped to the joint limits."""
    C[idx, 0] = min(max(C[idx, 0] + w * e0, -joint_limit), joint_limit)
    C[idx, 1] = min(max(C[idx, 1] + w * e1, -joint_limit), joint_limit)
    C[idx, 2] = min(max(C[idx, 2] + w * e2, -joint_limit), joint_limit)
    C[idx, 3] = min(max(C[idx, 3] + w * e3, -joint_limit), joint_limit)


@numba.njit(cache=True)
def _initial_state(C, n, ks, col, work, lengths, tables, resolution):
    """Steps ``ks`` and flags ``col`` of the segments of C[:n].

    Returns ``(total, checks, ncol)``: the dense length, the configurations checked and the
    number of colliding segments.
    """
    nseg = n - 1
    total = 1
    for i in range(nseg):
        k = _steps(C, i, resolution)
        ks[i] = k
        total += k
        col[i] = False
    _C, _ks, _col, dlo, dhi, _ra, _rb, Q, P, gap, hit = work
    if total > Q.shape[1]:
        Q = np.empty((4, total))
        P, gap, hit = batch_workspace(total)
    dlo[0] = 0
    dhi[0] = nseg - 1
    checks, ncol = _check_intervals(C, dlo, dhi, 1, ks, col, Q, P, gap, hit, lengths, tables)
    return total, checks, ncol


@numba.njit(cache=True)
def _rounds(C, n, key, total, checks, ncol, work, lengths, tables, settings):
    """Rounds 1.. of a trial whose segment steps and flags are in ``work`` (see adapt_trial)."""
    resolution = settings.resolution
    sigma = settings.sigma
    taper_w = settings.taper_w
    merge_gap = settings.merge_gap
    max_rounds = settings.max_rounds
    length_cap = settings.length_cap
    joint_limit = settings.joint_limit
    time_limit = settings.time_limit
    _C, ks, col, dlo, dhi, ra, rb, Q, P, gap, hit = work
    nseg = n - 1
    taper = taper_w.shape[0] - 1
    t0 = wall_clock() if time_limit > 0 else 0.0
    n0 = total
    cap = length_cap * n0
    checks = np.int64(checks)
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
        nd = 0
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
            for idx in range(lo, a):
                _shift(C, idx, taper_w[a - idx], e0, e1, e2, e3, joint_limit)
            for idx in range(max(a, lo), min(b, hi) + 1):
                _shift(C, idx, 1.0, e0, e1, e2, e3, joint_limit)
            for idx in range(b + 1, hi + 1):
                _shift(C, idx, taper_w[idx - b], e0, e1, e2, e3, joint_limit)
            # segments lo - 1 .. hi moved: extend the last dirty interval or start one
            if nd > 0 and lo - 1 <= dhi[nd - 1] + 1:
                dhi[nd - 1] = max(dhi[nd - 1], hi)
            else:
                dlo[nd] = lo - 1
                dhi[nd] = hi
                nd += 1
        # c. re-discretise what moved; length cap
        for j in range(nd):
            total += _restep(C, dlo[j], dhi[j], ks, resolution)
        ratio = total / n0
        if ratio > max_ratio:
            max_ratio = ratio
        if total > cap:
            return False, r, checks, True, max_ratio
        if total > Q.shape[1]:  # the batch grows with the dense path (only without a tight cap)
            Q = np.empty((4, 2 * total))
            P, gap, hit = batch_workspace(2 * total)
        # d. re-check what moved
        chk, dn = _check_intervals(C, dlo, dhi, nd, ks, col, Q, P, gap, hit, lengths, tables)
        checks += chk
        ncol += dn
        if ncol == 0:
            return True, r, checks, False, max_ratio
        if time_limit > 0 and wall_clock() - t0 > time_limit:
            return False, r, checks, False, max_ratio
    return False, max_rounds, checks, False, max_ratio


@numba.njit(cache=True)
def adapt_trial(C, key, lengths, tables, settings):
    """Run one adaptation trial in place on control points C.

    Parameters
    ----------
    C : numpy.ndarray
        (n, 4) control points (the primitive path densified at e); overwritten with the
        final control points.
    key : numpy.uint64
        The trial's random key (:func:`primsel.motion.rng.trial_key`).
    lengths : numpy.ndarray
        Link lengths (4,).
    tables : ObstacleTables
        The obstacle tables of the problem.
    settings : TrialSettings
        The adaptation parameters.

    Returns
    -------
    tuple
        ``(success, rounds, checks, cap_hit, max_length_ratio)``.
    """
    n = C.shape[0]
    if _config_collides(C, 0, lengths, tables) or _config_collides(C, n - 1, lengths, tables):
        return False, 0, np.int64(2), False, 1.0
    work = _workspace(n, 2 * n + CHUNK)
    total, checks, ncol = _initial_state(
        C, n, work[1], work[2], work, lengths, tables, settings.resolution
    )
    if ncol == 0:
        return True, 0, np.int64(checks), False, 1.0
    return _rounds(C, n, key, total, checks, ncol, work, lengths, tables, settings)


@numba.njit(cache=True, parallel=True)
def pairs_initially_free(pairs, paths, tables, lengths, resolution, free, endpoint_bad, checks):
    """First collision check of every pair's densified path, in parallel over pairs.

    Parameters
    ----------
    pairs : Pairs
        The pairs; ``prob`` and ``prim`` index ``tables`` and ``paths``.
    paths : PackedPaths
        The densified primitive paths.
    tables : ObstacleTables
        The obstacle tables, stacked over problems.
    lengths : numpy.ndarray
        Link lengths (4,).
    resolution : float
        Discretisation resolution e.
    free, endpoint_bad : numpy.ndarray
        bool (n_pairs,) outputs: the path is collision-free at e; its start or goal collides.
    checks : numpy.ndarray
        int64 (n_pairs,) output: configurations checked.
    """
    pair_prob = pairs.prob
    pair_prim = pairs.prim
    dense = paths.dense
    offsets = paths.offsets
    for p in numba.prange(pair_prob.shape[0]):
        tp = tables_of(tables, pair_prob[p])
        off = offsets[pair_prim[p]]
        n = offsets[pair_prim[p] + 1] - off
        C = dense[off : off + n]
        bad = _config_collides(C, 0, lengths, tp) or _config_collides(C, n - 1, lengths, tp)
        endpoint_bad[p] = bad
        work = _workspace(n, 2 * n + CHUNK)
        _total, chk, ncol = _initial_state(C, n, work[1], work[2], work, lengths, tp, resolution)
        free[p] = (not bad) and ncol == 0
        checks[p] = chk


@numba.njit(cache=True, parallel=True)
def run_trials(trials, pairs, paths, tables, lengths, seed_k, settings, out):
    """Run the adaptation trials ``trials`` in parallel, writing their outcomes to ``out``.

    Parameters
    ----------
    trials : Trials
        The work items: pair index and trial index.
    pairs : Pairs
        The pairs; ``key_prob`` and ``key_prim`` key the random numbers with ``seed_k``.
    paths : PackedPaths
        The densified primitive paths (each trial works on a copy).
    tables : ObstacleTables
        The obstacle tables, stacked over problems.
    lengths : numpy.ndarray
        Link lengths (4,).
    seed_k : numpy.uint64
        The seed key (:func:`primsel.motion.rng.seed_key`).
    settings : TrialSettings
        The adaptation parameters.
    out : TrialOutcomes
        Outputs, one entry per work item.
    """
    item_pair = trials.pair
    item_trial = trials.trial
    dense = paths.dense
    offsets = paths.offsets
    out_success = out.success
    out_rounds = out.rounds
    out_checks = out.checks
    out_cap = out.cap_hit
    out_ratio = out.max_length_ratio
    out_certified = out.certified
    pair_prim = pairs.prim
    pair_prob = pairs.prob
    key_prob = pairs.key_prob
    key_prim = pairs.key_prim
    n_items = item_pair.shape[0]
    nmax = 2
    for j in range(offsets.shape[0] - 1):
        nmax = max(nmax, offsets[j + 1] - offsets[j])
    width = int(min(settings.length_cap, 8.0) * nmax) + CHUNK
    n_blocks = (n_items + TRIAL_BLOCK - 1) // TRIAL_BLOCK
    for blk in numba.prange(n_blocks):
        work = _workspace(nmax, width)
        C_all = work[0]
        ks = work[1]
        col = work[2]
        init_ks = np.empty(nmax, dtype=np.int64)
        init_col = np.empty(nmax, dtype=np.bool_)
        cached = -1
        bad = False
        total0 = 0
        checks0 = 0
        ncol0 = 0
        for it in range(blk * TRIAL_BLOCK, min(n_items, (blk + 1) * TRIAL_BLOCK)):
            p = item_pair[it]
            prim = pair_prim[p]
            off = offsets[prim]
            n = offsets[prim + 1] - off
            C = C_all[:n]
            for i in range(n):
                C[i, 0] = dense[off + i, 0]
                C[i, 1] = dense[off + i, 1]
                C[i, 2] = dense[off + i, 2]
                C[i, 3] = dense[off + i, 3]
            tp = tables_of(tables, pair_prob[p])
            if p != cached:  # the start, goal and first check are the same for every trial
                cached = p
                bad = _config_collides(C, 0, lengths, tp) or _config_collides(C, n - 1, lengths, tp)
                if not bad:
                    total0, checks0, ncol0 = _initial_state(
                        C, n, ks, col, work, lengths, tp, settings.resolution
                    )
                    for i in range(n - 1):
                        init_ks[i] = ks[i]
                        init_col[i] = col[i]
            else:
                for i in range(n - 1):
                    ks[i] = init_ks[i]
                    col[i] = init_col[i]
            if bad:
                ok, rounds, chk, caphit, ratio = False, 0, np.int64(2), False, 1.0
            elif ncol0 == 0:
                ok, rounds, chk, caphit, ratio = True, 0, np.int64(checks0), False, 1.0
            else:
                key = trial_key(seed_k, key_prob[p], key_prim[p], item_trial[it])
                ok, rounds, chk, caphit, ratio = _rounds(
                    C, n, key, total0, checks0, ncol0, work, lengths, tp, settings
                )
            if ok:  # success is decided at e; whether the whole motion is free is reported
                out_certified[it] = path_certified(
                    C, lengths, tp.cx, tp.cy, tp.r2, tp.link_obs, tp.link_cnt
                )
            out_success[it] = ok
            out_rounds[it] = rounds
            out_checks[it] = chk
            out_cap[it] = caphit
            out_ratio[it] = ratio
