"""The trial loop of the adaptation procedure, compiled with numba, for any robot.

The procedure is described in :mod:`primsel.motion.adaptation`; this module is its only
compiled copy, and :mod:`primsel.motion.adaptation.reference` performs the same operations
in plain numpy. What a robot supplies (its exact configuration check, its batch check, the
certification of a path, the view of one problem's scene) comes through the operations of
:mod:`primsel.motion.adaptation.seam`, which numba resolves by the type of the robot's
kernel and compiles into this loop. Configurations are rows of n joints: control points
(N, n), batches (n, width); arguments are grouped in the named tuples of
:mod:`primsel.motion.adaptation.packing`.

The perturbation of a range (the draw rule, shared with the reference): its n normals are
the pairs ``normal_pair(key, counter + 2 p)`` for p = 0 .. ceil(n/2) - 1, in order (z_2p,
z_2p+1 of pair p), the second normal of the last pair unused when n is odd, and the counter
then advances by ``2 ceil(n/2)``.

Organisation of :func:`run_trials`: the work items are split into blocks of
:data:`TRIAL_BLOCK` consecutive items, run in parallel; a block allocates one workspace
(control points, per-segment arrays, the batch and the robot's batch workspace) and reuses
it for all its trials. All trials of a pair start from the same densified path, so the
start/goal check and the first check of every segment (round 0) are computed once per pair
and block, and the steps and flags copied into each further trial; that trial still reports
the same ``checks`` (the first check's configurations are counted as if it ran them, as the
reference does). Every trial's outcome, rounds, checks, cap hit and length ratio therefore
equal the numpy reference's, whatever the thread count: a trial's random numbers come from
its :func:`primsel.motion.rng.trial_key`, and the shared first check is a pure function of
the pair. Each re-checked segment is checked in full (no early exit), so ``checks`` counts
every configuration of every re-checked segment.
"""

from __future__ import annotations

import math
import time

import numba
import numpy as np

from primsel.motion.adaptation import seam
from primsel.motion.rng import normal_pair, trial_key

#: Trials per work block of :func:`run_trials`: a block reuses one workspace and computes
#: the first check of a pair once for its consecutive trials.
TRIAL_BLOCK = 64

#: Extra batch width beyond twice the path's length, so a batch never starts too small.
BATCH_MARGIN = 16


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
def _steps(robot, C, s, resolution):
    """Steps k of segment s of C: ``max(1, ceil(max_j |C[s+1, j] - C[s, j]| / e))``."""
    d = 0.0
    for j in range(seam.n_joints(robot)):
        d = max(d, abs(C[s + 1, j] - C[s, j]))
    return max(1, math.ceil(d / resolution))


@numba.njit(cache=True, inline="always")
def _restep(robot, C, lo, hi, ks, resolution):
    """Set ks[s] for segments lo..hi to their steps (those of :func:`_steps`); return the
    change in their sum. Unsigned row indices: numba then omits the negative-index
    wraparound in the loop of every round."""
    dk = 0
    base = np.uint64(lo)
    one = np.uint64(1)
    for j in range(hi - lo + 1):
        s = base + np.uint64(j)
        d = 0.0
        for c in range(seam.n_joints(robot)):
            d = max(d, abs(C[s + one, c] - C[s, c]))
        k = max(1, math.ceil(d / resolution))
        dk += k - ks[s]
        ks[s] = k
    return dk


@numba.njit(cache=True)
def _workspace(robot, n, width, nj):
    """Per-thread workspace of trials on paths of up to ``n`` control points of ``nj`` joints.

    ``(C, ks, col, dlo, dhi, ra, rb, e, Q, batch)``: control points (n, nj), the
    per-segment steps, flags and interval bounds (n,), a displacement (nj,), the batch of up
    to ``width`` configurations (nj, width) and the robot's batch workspace for it.
    """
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
        seam.batch_workspace(robot, width),
    )


@numba.njit(cache=True)
def _check_intervals(robot, scene, C, lo, hi, nint, ks, col, Q, batch, hit):
    """Re-check the segments of intervals lo[j]..hi[j] (increasing, disjoint); update col.

    The configurations ``C[s] + (t / k) (C[s+1] - C[s])``, t = 0 .. k - 1, of every segment
    go into one batch. Returns ``(checks, d_ncol)``: the configurations checked and the
    change in the number of colliding segments.
    """
    nj = seam.n_joints(robot)
    m = 0
    for j in range(nint):
        for s in range(lo[j], hi[j] + 1):
            k = ks[s]
            # configuration by configuration, all joints of each (at a fixed n the inner
            # loop unrolls; indexing Q itself, since a row view per joint and segment
            # would cost a reference count each)
            for c in range(nj):
                Q[c, m] = C[s, c]
            for t in range(1, k):
                f = t / k
                for c in range(nj):
                    Q[c, m + t] = C[s, c] + f * (C[s + 1, c] - C[s, c])
            m += k
    seam.batch_collides(robot, scene, Q, m, batch, hit)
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
def _shift(robot, C, idx, w, e, lower, upper):
    """Add w * e to control point idx, clamped to the joint limits."""
    for j in range(seam.n_joints(robot)):
        C[idx, j] = min(max(C[idx, j] + w * e[j], lower[j]), upper[j])


@numba.njit(cache=True, inline="always")
def _draw(robot, key, counter, sigma, e):
    """The displacement of one range into e (the draw rule, module docstring); new counter."""
    nj = seam.n_joints(robot)
    two = np.uint64(2)
    for p in range((nj + 1) // 2):
        z0, z1 = normal_pair(key, counter)
        counter += two
        e[2 * p] = sigma * z0
        if 2 * p + 1 < nj:
            e[2 * p + 1] = sigma * z1
    return counter


@numba.njit(cache=True)
def _batch_for(robot, Q, batch, hit, width):
    """A batch, its robot workspace and flags of at least ``width`` configurations."""
    if width > Q.shape[1]:
        Q = np.empty((Q.shape[0], width))
        batch = seam.batch_workspace(robot, width)
        hit = np.empty(width, dtype=np.bool_)
    return Q, batch, hit


@numba.njit(cache=True)
def _initial_state(robot, scene, C, n, ks, col, work, hit, resolution):
    """Steps ``ks`` and flags ``col`` of the segments of C[:n]; ``(total, checks, ncol)``."""
    nseg = n - 1
    total = 1
    for i in range(nseg):
        k = _steps(robot, C, i, resolution)
        ks[i] = k
        total += k
        col[i] = False
    _C, _ks, _col, dlo, dhi, _ra, _rb, _e, Q, batch = work
    Q, batch, hit = _batch_for(robot, Q, batch, hit, total)
    dlo[0] = 0
    dhi[0] = nseg - 1
    checks, ncol = _check_intervals(robot, scene, C, dlo, dhi, 1, ks, col, Q, batch, hit)
    return total, checks, ncol


@numba.njit(cache=True)
def _rounds(robot, scene, C, n, key, total, checks, ncol, work, hit, settings):
    """Rounds 1.. of a trial whose segment steps and flags are in ``work`` (see adapt_trial)."""
    resolution = settings.resolution
    sigma = settings.sigma
    taper_w = settings.taper_w
    merge_gap = settings.merge_gap
    max_rounds = settings.max_rounds
    length_cap = settings.length_cap
    lower = settings.lower
    upper = settings.upper
    time_limit = settings.time_limit
    _C, ks, col, dlo, dhi, ra, rb, e, Q, batch = work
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
            counter = _draw(robot, key, counter, sigma, e)
            a = ra[j]
            b = rb[j]
            lo = max(a - taper, 1)
            hi = min(b + taper, n - 2)
            for idx in range(lo, a):
                _shift(robot, C, idx, taper_w[a - idx], e, lower, upper)
            for idx in range(max(a, lo), min(b, hi) + 1):
                _shift(robot, C, idx, 1.0, e, lower, upper)
            for idx in range(b + 1, hi + 1):
                _shift(robot, C, idx, taper_w[idx - b], e, lower, upper)
            # segments lo - 1 .. hi moved: extend the last dirty interval or start one
            if nd > 0 and lo - 1 <= dhi[nd - 1] + 1:
                dhi[nd - 1] = max(dhi[nd - 1], hi)
            else:
                dlo[nd] = lo - 1
                dhi[nd] = hi
                nd += 1
        # c. re-discretise what moved; length cap
        for j in range(nd):
            total += _restep(robot, C, dlo[j], dhi[j], ks, resolution)
        ratio = total / n0
        if ratio > max_ratio:
            max_ratio = ratio
        if total > cap:
            return False, r, checks, True, max_ratio
        if total > Q.shape[1]:  # the batch grows with the dense path (only without a tight cap)
            Q, batch, hit = _batch_for(robot, Q, batch, hit, 2 * total)
        # d. re-check what moved
        chk, dn = _check_intervals(robot, scene, C, dlo, dhi, nd, ks, col, Q, batch, hit)
        checks += chk
        ncol += dn
        if ncol == 0:
            return True, r, checks, False, max_ratio
        if time_limit > 0 and wall_clock() - t0 > time_limit:
            return False, r, checks, False, max_ratio
    return False, max_rounds, checks, False, max_ratio


@numba.njit(cache=True)
def _ends_collide(robot, scene, C, n):
    """Whether the start C[0] or the goal C[n - 1] collides."""
    return seam.config_collides(robot, scene, C[0]) or seam.config_collides(robot, scene, C[n - 1])


# nogil: the other side of a race (primsel.online.race) runs meanwhile
@numba.njit(cache=True, nogil=True)
def adapt_trial(robot, scene, C, key, settings):
    """Run one adaptation trial in place on control points C.

    Parameters
    ----------
    robot : NamedTuple
        The robot's kernel (:attr:`primsel.motion.adaptation.seam.LoopRobot.kernel`).
    scene : NamedTuple
        The problem's scene.
    C : numpy.ndarray
        (N, n) control points (the primitive path densified at e); overwritten with the
        final control points.
    key : numpy.uint64
        The trial's random key (:func:`primsel.motion.rng.trial_key`).
    settings : TrialSettings
        The adaptation parameters and joint limits.

    Returns
    -------
    tuple
        ``(success, rounds, checks, cap_hit, max_length_ratio)``.
    """
    n = C.shape[0]
    if _ends_collide(robot, scene, C, n):
        return False, 0, np.int64(2), False, 1.0
    width = 2 * n + BATCH_MARGIN
    work = _workspace(robot, n, width, seam.n_joints(robot))
    hit = np.empty(width, dtype=np.bool_)
    total, checks, ncol = _initial_state(
        robot, scene, C, n, work[1], work[2], work, hit, settings.resolution
    )
    if ncol == 0:
        return True, 0, np.int64(checks), False, 1.0
    return _rounds(robot, scene, C, n, key, total, checks, ncol, work, hit, settings)


@numba.njit(cache=True, parallel=True)
def pairs_initially_free(robot, pairs, paths, scenes, resolution, free, endpoint_bad, checks):
    """First collision check of every pair's densified path, in parallel over pairs.

    Parameters
    ----------
    robot : NamedTuple
        The robot's kernel.
    pairs : Pairs
        The pairs; ``prob`` and ``prim`` index ``scenes`` and ``paths``.
    paths : PackedPaths
        The densified primitive paths, ``dense`` (N, n).
    scenes : NamedTuple
        The problems' scenes, stacked.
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
    nj = seam.n_joints(robot)
    for p in numba.prange(pair_prob.shape[0]):
        scene = seam.scene_of(robot, scenes, pair_prob[p])
        off = offsets[pair_prim[p]]
        n = offsets[pair_prim[p] + 1] - off
        C = dense[off : off + n]
        bad = _ends_collide(robot, scene, C, n)
        endpoint_bad[p] = bad
        width = 2 * n + BATCH_MARGIN
        work = _workspace(robot, n, width, nj)
        hit = np.empty(width, dtype=np.bool_)
        _total, chk, ncol = _initial_state(
            robot, scene, C, n, work[1], work[2], work, hit, resolution
        )
        free[p] = (not bad) and ncol == 0
        checks[p] = chk


@numba.njit(cache=True, parallel=True)
def run_trials(robot, trials, pairs, paths, scenes, seed_k, settings, out):
    """Run the adaptation trials ``trials`` in parallel, writing their outcomes to ``out``.

    Parameters
    ----------
    robot : NamedTuple
        The robot's kernel.
    trials : Trials
        The work items: pair index and trial index.
    pairs : Pairs
        The pairs; ``key_prob`` and ``key_prim`` key the random numbers with ``seed_k``.
    paths : PackedPaths
        The densified primitive paths, ``dense`` (N, n) (each trial works on a copy).
    scenes : NamedTuple
        The problems' scenes, stacked.
    seed_k : numpy.uint64
        The seed key (:func:`primsel.motion.rng.seed_key`).
    settings : TrialSettings
        The adaptation parameters and joint limits.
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
    nj = seam.n_joints(robot)
    n_items = item_pair.shape[0]
    nmax = 2
    for j in range(offsets.shape[0] - 1):
        nmax = max(nmax, offsets[j + 1] - offsets[j])
    width = int(min(settings.length_cap, 8.0) * nmax) + BATCH_MARGIN
    n_blocks = (n_items + TRIAL_BLOCK - 1) // TRIAL_BLOCK
    for blk in numba.prange(n_blocks):
        work = _workspace(robot, nmax, width, nj)
        hit = np.empty(width, dtype=np.bool_)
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
            scene = seam.scene_of(robot, scenes, pair_prob[p])
            if p != cached:  # the start, goal and first check are the same for every trial
                cached = p
                bad = _ends_collide(robot, scene, C, n)
                if not bad:
                    total0, checks0, ncol0 = _initial_state(
                        robot, scene, C, n, ks, col, work, hit, settings.resolution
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
                    robot, scene, C, n, key, total0, checks0, ncol0, work, hit, settings
                )
            if ok:  # success is decided at e; whether the whole motion is free is reported
                out_certified[it] = seam.path_certified(robot, scene, C)
            out_success[it] = ok
            out_rounds[it] = rounds
            out_checks[it] = chk
            out_cap[it] = caphit
            out_ratio[it] = ratio
