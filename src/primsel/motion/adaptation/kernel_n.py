"""The compiled adaptation kernel for an arm of any number of links n >= 2 (numba).

:mod:`primsel.motion.adaptation.kernel` is the paper's 4-link arm's kernel, with the
joint angles as separate scalars; this module performs the same procedure with the joints
as arrays of n entries (control points (N, n), batches (n, width)), and the driver
(:mod:`primsel.motion.adaptation.driver`) takes it for every arm of other than 4 links. The
organisation (blocks of :data:`~primsel.motion.adaptation.kernel.TRIAL_BLOCK` trials, one
workspace per block, the first check shared by a pair's trials) and the outcomes (equal to
the numpy reference's, :mod:`primsel.motion.adaptation.reference`, whatever the thread
count) are the 4-link kernel's; the collision flags come from
:func:`primsel.motion.adaptation.batch.batch_collide_n` and the exact
:func:`primsel.motion.collision.config_collides_q`.

The perturbation of a range (the draw rule, shared with the reference): its n normals are
the pairs ``normal_pair(key, counter + 2 p)`` for p = 0 .. ceil(n/2) - 1, in order (z_2p,
z_2p+1 of pair p), the second normal of the last pair unused when n is odd, and the counter
then advances by ``2 ceil(n/2)``. At n = 4 these are the 4-link kernel's draws exactly
(pairs at ``counter`` and ``counter + 2``, the counter advanced by 4), and on a 4-link arm
this module's outcomes equal that kernel's (tested).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from primsel.motion.adaptation.batch import CHUNK, batch_collide_n, batch_workspace_n
from primsel.motion.adaptation.kernel import TRIAL_BLOCK, tables_of, wall_clock
from primsel.motion.certify import path_certified
from primsel.motion.collision import config_collides_q, n_steps_q
from primsel.motion.rng import normal_pair, trial_key


@numba.njit(cache=True, inline="always")
def _config_collides(C, i, lengths, tables):
    """Whether configuration C[i] collides (:func:`primsel.motion.collision.config_collides_q`)."""
    return config_collides_q(
        C[i], lengths, tables.cx, tables.cy, tables.r2, tables.link_obs, tables.link_cnt
    )


@numba.njit(cache=True, inline="always")
def _restep(C, lo, hi, ks, resolution):
    """Set ks[s] for segments lo..hi to their steps; return the change in their sum.

    The operations of :func:`primsel.motion.collision.n_steps_q`, in the same order, so the
    steps are equal.
    """
    dk = 0
    nj = C.shape[1]
    for s in range(lo, hi + 1):
        d = 0.0
        for j in range(nj):
            d = max(d, abs(C[s + 1, j] - C[s, j]))
        k = max(1, math.ceil(d / resolution))
        dk += k - ks[s]
        ks[s] = k
    return dk


@numba.njit(cache=True)
def _workspace(n, width, nj):
    """Per-thread workspace of trials on paths of up to ``n`` control points of ``nj`` joints.

    ``(C, ks, col, dlo, dhi, ra, rb, e, Q, P, acc, gap, hit)``: control points (n, nj), the
    per-segment steps, flags and interval bounds (n,), a displacement (nj,), and the batch
    arrays for up to ``width`` configurations (Q (nj, width) float64 and
    :func:`batch_workspace_n`).
    """
    P, acc, gap, hit = batch_workspace_n(nj, width)
    return (
        np.empty((n, nj)),
        np.empty(n, dtype=np.int64),
        np.zeros(n, dtype=np.bool_),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        np.empty(nj),
        np.empty((nj, width)),
        P,
        acc,
        gap,
        hit,
    )


@numba.njit(cache=True)
def _check_intervals(C, lo, hi, nint, ks, col, Q, P, acc, gap, hit, lengths, tables):
    """Re-check the segments of intervals lo[j]..hi[j] (increasing, disjoint); update col.

    Returns ``(checks, d_ncol)`` as the 4-link kernel's: the configurations
    ``C[s] + (t / k) (C[s+1] - C[s])`` in the reference's arithmetic, checked in one batch.
    """
    nj = C.shape[1]
    m = 0
    for j in range(nint):
        for s in range(lo[j], hi[j] + 1):
            k = ks[s]
            for c in range(nj):  # joint by joint: contiguous writes into row c of Q
                q = Q[c]
                a = C[s, c]
                d = C[s + 1, c] - a
                q[m] = a
                for t in range(1, k):
                    q[m + t] = a + (t / k) * d
            m += k
    batch_collide_n(Q, m, lengths, tables, P, acc, gap, hit)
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
def _shift(C, idx, w, e, joint_limit):
    """Add w * e to control point idx, clamped to the joint limits."""
    for j in range(e.shape[0]):
        C[idx, j] = min(max(C[idx, j] + w * e[j], -joint_limit), joint_limit)


@numba.njit(cache=True, inline="always")
def _draw(key, counter, sigma, e):
    """The displacement of one range into e (the draw rule, module docstring); new counter."""
    nj = e.shape[0]
    two = np.uint64(2)
    for p in range((nj + 1) // 2):
        z0, z1 = normal_pair(key, counter)
        counter += two
        e[2 * p] = sigma * z0
        if 2 * p + 1 < nj:
            e[2 * p + 1] = sigma * z1
    return counter


@numba.njit(cache=True)
def _initial_state(C, n, ks, col, work, lengths, tables, resolution):
    """Steps ``ks`` and flags ``col`` of the segments of C[:n]; ``(total, checks, ncol)``."""
    nseg = n - 1
    total = 1
    for i in range(nseg):
        k = n_steps_q(C[i], C[i + 1], resolution)
        ks[i] = k
        total += k
        col[i] = False
    _C, _ks, _col, dlo, dhi, _ra, _rb, _e, Q, P, acc, gap, hit = work
    if total > Q.shape[1]:
        Q = np.empty((C.shape[1], total))
        P, acc, gap, hit = batch_workspace_n(C.shape[1], total)
    dlo[0] = 0
    dhi[0] = nseg - 1
    checks, ncol = _check_intervals(C, dlo, dhi, 1, ks, col, Q, P, acc, gap, hit, lengths, tables)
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
    _C, ks, col, dlo, dhi, ra, rb, e, Q, P, acc, gap, hit = work
    nj = C.shape[1]
    nseg = n - 1
    taper = taper_w.shape[0] - 1
    t0 = wall_clock() if time_limit > 0 else 0.0
    n0 = total
    cap = length_cap * n0
    checks = np.int64(checks)
    max_ratio = 1.0
    counter = np.uint64(0)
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
            counter = _draw(key, counter, sigma, e)
            a = ra[j]
            b = rb[j]
            lo = max(a - taper, 1)
            hi = min(b + taper, n - 2)
            for idx in range(lo, a):
                _shift(C, idx, taper_w[a - idx], e, joint_limit)
            for idx in range(max(a, lo), min(b, hi) + 1):
                _shift(C, idx, 1.0, e, joint_limit)
            for idx in range(b + 1, hi + 1):
                _shift(C, idx, taper_w[idx - b], e, joint_limit)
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
            Q = np.empty((nj, 2 * total))
            P, acc, gap, hit = batch_workspace_n(nj, 2 * total)
        # d. re-check what moved
        chk, dn = _check_intervals(C, dlo, dhi, nd, ks, col, Q, P, acc, gap, hit, lengths, tables)
        checks += chk
        ncol += dn
        if ncol == 0:
            return True, r, checks, False, max_ratio
        if time_limit > 0 and wall_clock() - t0 > time_limit:
            return False, r, checks, False, max_ratio
    return False, max_rounds, checks, False, max_ratio


@numba.njit(cache=True)
def adapt_trial_n(C, key, lengths, tables, settings):
    """Run one adaptation trial in place on control points C of an n-link arm.

    Parameters
    ----------
    C : numpy.ndarray
        (N, n) control points (the primitive path densified at e); overwritten with the
        final control points.
    key : numpy.uint64
        The trial's random key (:func:`primsel.motion.rng.trial_key`).
    lengths : numpy.ndarray
        Link lengths (n,).
    tables : ObstacleTables
        The obstacle tables of the problem (for these ``lengths``).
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
    work = _workspace(n, 2 * n + CHUNK, C.shape[1])
    total, checks, ncol = _initial_state(
        C, n, work[1], work[2], work, lengths, tables, settings.resolution
    )
    if ncol == 0:
        return True, 0, np.int64(checks), False, 1.0
    return _rounds(C, n, key, total, checks, ncol, work, lengths, tables, settings)


@numba.njit(cache=True, parallel=True)
def pairs_initially_free_n(pairs, paths, tables, lengths, resolution, free, endpoint_bad, checks):
    """First collision check of every pair's densified path, in parallel over pairs.

    The n-link form of :func:`primsel.motion.adaptation.kernel.pairs_initially_free`.

    Parameters
    ----------
    pairs : Pairs
        The pairs; ``prob`` and ``prim`` index ``tables`` and ``paths``.
    paths : PackedPaths
        The densified primitive paths, ``dense`` (N, n).
    tables : ObstacleTables
        The obstacle tables, stacked over problems.
    lengths : numpy.ndarray
        Link lengths (n,).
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
    nj = lengths.shape[0]
    for p in numba.prange(pair_prob.shape[0]):
        tp = tables_of(tables, pair_prob[p])
        off = offsets[pair_prim[p]]
        n = offsets[pair_prim[p] + 1] - off
        C = dense[off : off + n]
        bad = _config_collides(C, 0, lengths, tp) or _config_collides(C, n - 1, lengths, tp)
        endpoint_bad[p] = bad
        work = _workspace(n, 2 * n + CHUNK, nj)
        _total, chk, ncol = _initial_state(C, n, work[1], work[2], work, lengths, tp, resolution)
        free[p] = (not bad) and ncol == 0
        checks[p] = chk


@numba.njit(cache=True, parallel=True)
def run_trials_n(trials, pairs, paths, tables, lengths, seed_k, settings, out):
    """Run the adaptation trials ``trials`` of an n-link arm in parallel into ``out``.

    The n-link form of :func:`primsel.motion.adaptation.kernel.run_trials` (same arguments
    and outputs; ``paths.dense`` (N, n), ``lengths`` (n,)).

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
        Link lengths (n,).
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
    nj = lengths.shape[0]
    n_items = item_pair.shape[0]
    nmax = 2
    for j in range(offsets.shape[0] - 1):
        nmax = max(nmax, offsets[j + 1] - offsets[j])
    width = int(min(settings.length_cap, 8.0) * nmax) + CHUNK
    n_blocks = (n_items + TRIAL_BLOCK - 1) // TRIAL_BLOCK
    for blk in numba.prange(n_blocks):
        work = _workspace(nmax, width, nj)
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
                for c in range(nj):
                    C[i, c] = dense[off + i, c]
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
