"""The Python entry points of the trial loop: :func:`failure_rates`, :func:`adapt_once`.

Both run :mod:`primsel.motion.adaptation.loop` on a robot
(:class:`~primsel.motion.adaptation.seam.LoopRobot`; the paper's arm by default,
:func:`~primsel.motion.adaptation.arm_robot.arm_robot` for another arm) and give the numpy
reference's outcomes (:mod:`primsel.motion.adaptation.reference`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numba
import numpy as np

from primsel.motion.adaptation.arm_robot import DEFAULT_ROBOT
from primsel.motion.adaptation.loop import adapt_trial, pairs_initially_free, run_trials
from primsel.motion.adaptation.packing import (
    PackedPaths,
    Pairs,
    TrialOutcomes,
    Trials,
    TrialSettings,
)
from primsel.motion.adaptation.params import DEFAULT_PARAMS, AdaptParams
from primsel.motion.adaptation.seam import LoopRobot
from primsel.motion.collision import check_path_array, densify
from primsel.motion.rng import seed_key, trial_key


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


def pack_pairs(paths, problems, prob, prim, robot, resolution):
    """The loop's inputs for pairs (problems[prob[p]], paths[prim[p]]).

    Only what the pairs use is packed, so shards stay cheap; the pairs keep the given ids as
    the keys of their random numbers.

    Parameters
    ----------
    paths, problems : sequence
        Waypoint paths (m_j, n) and problems, indexed by ``prim`` and ``prob``.
    prob, prim : numpy.ndarray
        int64 (n_pairs,) problem and path ids (validated by the caller).
    robot : LoopRobot
        The robot (every used path must have its n joints as columns).
    resolution : float
        Resolution e of the densified paths.

    Returns
    -------
    scenes : NamedTuple
        The used problems' scenes, stacked (:attr:`LoopRobot.stack_scenes`).
    packed : PackedPaths
        The used paths, densified at ``resolution``.
    pairs : Pairs
        Local indices into ``scenes`` and ``packed``, and the ids as keys.
    """
    used_prob, prob_local = np.unique(prob, return_inverse=True)
    used_prim, prim_local = np.unique(prim, return_inverse=True)
    scenes = robot.stack_scenes([problems[i] for i in used_prob])
    packed = PackedPaths.build([paths[j] for j in used_prim], resolution, robot.n_joints)
    pairs = Pairs(
        np.ascontiguousarray(prob_local, dtype=np.int64),
        np.ascontiguousarray(prim_local, dtype=np.int64),
        prob,
        prim,
    )
    return scenes, packed, pairs


def failure_rates(
    paths: Sequence[np.ndarray | None],
    problems: Sequence,
    pair_problem_ids,
    pair_primitive_ids,
    *,
    n_trials: int = 100,
    seed: int = 0,
    stream: str = "adapt",
    params: AdaptParams = DEFAULT_PARAMS,
    robot: LoopRobot = DEFAULT_ROBOT,
    return_trials: bool = False,
):
    """Adaptation failure rate of each (primitive path, problem) pair over ``n_trials`` trials.

    Pair p adapts ``paths[pair_primitive_ids[p]]`` to ``problems[pair_problem_ids[p]]``.
    Trial random numbers are keyed by (seed, stream, problem id, primitive id, trial), where
    the ids are these indices: give every pool its own ``stream`` (e.g. "train", "test") so
    pools with overlapping ids draw independent numbers. A pair whose path is already free at
    e costs 0 without trials; a pair whose start or goal collides costs 1 (counted).

    Parameters
    ----------
    paths : sequence of numpy.ndarray or None
        ``paths[j]`` is primitive j's waypoint path (m_j, n), n the robot's joints; None for
        an unsolved problem (no pair may use it).
    problems : sequence
        ``problems[i]`` is the problem with id i.
    pair_problem_ids, pair_primitive_ids : array_like of int
        The pairs, (n_pairs,) each.
    n_trials : int
        Trials per colliding pair.
    seed : int
        Seed of the random numbers.
    stream : str
        Name of the random stream.
    params : AdaptParams
        The adaptation parameters (or a robot's own with the same attributes, e.g.
        :class:`~primsel.motion.point_robot.PointAdaptParams`).
    robot : LoopRobot
        The robot (default the paper's arm).
    return_trials : bool
        Also return the per-trial arrays of the colliding pairs.

    Returns
    -------
    rates : numpy.ndarray
        float64 (n_pairs,) failure rates.
    stats : dict
        Per-pair arrays (``colliding``, ``successes``, ``failures``, ``cap_hits``,
        ``mean_rounds``, ``mean_checks``, ``endpoint_collisions``) and totals (``seconds``,
        ``trials``, ``trials_per_s``, ``checks``, ...). With ``return_trials``,
        ``stats['trials_detail']`` holds the per-trial arrays (``pair``, ``trial``,
        ``success``, ``rounds``, ``checks``, ``cap_hit``, ``max_length_ratio``).

    Raises
    ------
    ValueError
        If ``n_trials < 1``, the pair arrays differ in length or do not
        index ``problems`` and ``paths``, a pair uses a None path, or a used path is invalid
        (not of shape (m, n) for the robot's n joints, or not finite).
    TypeError
        If ``params`` is not an :class:`AdaptParams` or a used problem is not the robot's.
    """
    if n_trials < 1:
        raise ValueError(f"n_trials must be >= 1, got {n_trials}")
    if not callable(getattr(params, "taper_weights", None)):
        raise TypeError("params must be an AdaptParams (or a robot's adaptation parameters)")
    prob, prim = _validate_pairs(
        pair_problem_ids, pair_primitive_ids, len(problems), len(paths), paths
    )
    n_pairs = prob.size
    t_start = time.perf_counter()
    scenes, packed, pairs = pack_pairs(paths, problems, prob, prim, robot, params.resolution)

    free = np.zeros(n_pairs, dtype=np.bool_)
    endpoint_bad = np.zeros(n_pairs, dtype=np.bool_)
    first_checks = np.zeros(n_pairs, dtype=np.int64)
    if n_pairs:
        pairs_initially_free(
            robot.kernel, pairs, packed, scenes, params.resolution, free, endpoint_bad, first_checks
        )
    colliding = ~free & ~endpoint_bad
    cp = np.flatnonzero(colliding)
    trials = Trials(
        np.repeat(cp, n_trials).astype(np.int64),
        np.tile(np.arange(n_trials, dtype=np.int64), cp.size),
    )
    n_items = trials.pair.size
    out = TrialOutcomes.empty(n_items)
    t_trials = time.perf_counter()
    if n_items:
        run_trials(
            robot.kernel,
            trials,
            pairs,
            packed,
            scenes,
            seed_key(seed, stream),
            TrialSettings.build(params, robot.lower, robot.upper),
            out,
        )
    trial_seconds = time.perf_counter() - t_trials

    succ, rounds, checks, cap = out.success, out.rounds, out.checks, out.cap_hit
    rates = np.where(endpoint_bad, 1.0, 0.0)
    successes = np.zeros(n_pairs, dtype=np.int64)
    cap_hits = np.zeros(n_pairs, dtype=np.int64)
    uncertified = np.zeros(n_pairs, dtype=np.int64)
    mean_rounds = np.zeros(n_pairs)
    mean_checks = first_checks.astype(np.float64)
    if cp.size:
        s = succ.reshape(cp.size, n_trials)
        successes[cp] = s.sum(axis=1)
        cap_hits[cp] = cap.reshape(cp.size, n_trials).sum(axis=1)
        uncertified[cp] = (succ & ~out.certified).reshape(cp.size, n_trials).sum(axis=1)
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
        "uncertified_successes": uncertified,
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
            "pair": trials.pair,
            "trial": trials.trial,
            "success": out.success,
            "rounds": out.rounds,
            "checks": out.checks,
            "cap_hit": out.cap_hit,
            "certified": out.certified,
            "max_length_ratio": out.max_length_ratio,
        }
    return rates, stats


def adapt_once(
    path: np.ndarray,
    problem,
    *,
    seed: int = 0,
    stream: str = "online",
    problem_id: int = 0,
    primitive_id: int = 0,
    trial: int = 0,
    params: AdaptParams = DEFAULT_PARAMS,
    robot: LoopRobot = DEFAULT_ROBOT,
):
    """One adaptation trial of ``path`` to ``problem``.

    The random numbers are those of trial ``trial`` of the pair (problem_id, primitive_id)
    in :func:`failure_rates` with the same seed and stream.

    Parameters
    ----------
    path : numpy.ndarray
        Waypoint path (m, n), n the robot's joints.
    problem : object
        The problem to adapt the path to (one of the robot's).
    seed : int
        Seed of the random numbers.
    stream : str
        Name of the random stream.
    problem_id, primitive_id, trial : int
        The ids that key the trial's random numbers.
    params : AdaptParams
        The adaptation parameters.
    robot : LoopRobot
        The robot (default the paper's arm).

    Returns
    -------
    success : bool
        Whether the adapted path is collision-free at e.
    adapted_path : numpy.ndarray
        The final dense path (the densified control points).
    n_rounds : int
        Rounds performed.
    n_checks : int
        Configuration checks performed.

    Raises
    ------
    ValueError
        For an invalid ``path`` (:func:`primsel.motion.collision.check_path_array`).
    TypeError
        If ``problem`` is not one of the robot's problems.
    """
    path = check_path_array(path, n_links=robot.n_joints)
    stacked = robot.stack_scenes([problem])
    scene = type(stacked)(*(a[0] for a in stacked))
    C = np.ascontiguousarray(densify(path, params.resolution))
    key = trial_key(
        seed_key(seed, stream), np.uint64(problem_id), np.uint64(primitive_id), np.uint64(trial)
    )
    settings = TrialSettings.build(params, robot.lower, robot.upper)
    ok, rounds, chk, _cap, _ratio = adapt_trial(robot.kernel, scene, C, np.uint64(key), settings)
    return bool(ok), densify(C, params.resolution), int(rounds), int(chk)


class LoopAdaptation:
    """The adaptation members of a motion domain whose robot runs the trial loop.

    A domain that inherits them provides ``robot() -> LoopRobot``; its
    ``failure_rates`` and ``adapt_once`` (:class:`primsel.motion.domain.MotionDomain`) are
    then :func:`failure_rates` and :func:`adapt_once` on that robot.
    """

    def robot(self) -> LoopRobot:
        """The domain's robot as the trial loop sees it."""
        raise NotImplementedError

    def failure_rates(
        self,
        paths,
        problems,
        pair_problem_ids,
        pair_primitive_ids,
        *,
        n_trials,
        seed,
        stream,
        params,
    ):
        """:func:`failure_rates` of the pairs on the domain's robot.

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            The library's paths.
        problems : sequence
            The problems.
        pair_problem_ids, pair_primitive_ids : numpy.ndarray
            The pairs.
        n_trials : int
            Trials per pair.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        params : object
            The domain's adaptation parameters (:meth:`adapt_params`).

        Returns
        -------
        (numpy.ndarray, dict)
            Rates and stats, see :meth:`primsel.motion.domain.MotionDomain.failure_rates`.
        """
        return failure_rates(
            paths,
            problems,
            pair_problem_ids,
            pair_primitive_ids,
            n_trials=n_trials,
            seed=seed,
            stream=stream,
            params=params,
            robot=self.robot(),
        )

    def adapt_once(self, path, problem, *, seed, stream, problem_id, primitive_id, trial, params):
        """:func:`adapt_once` on the domain's robot.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoint path (m, n).
        problem : object
            The problem.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        problem_id, primitive_id, trial : int
            The ids that key the trial's random numbers.
        params : object
            The domain's adaptation parameters.

        Returns
        -------
        (bool, numpy.ndarray, int, int)
            Success, the adapted dense path, rounds, configuration checks.
        """
        return adapt_once(
            path,
            problem,
            seed=seed,
            stream=stream,
            problem_id=problem_id,
            primitive_id=primitive_id,
            trial=trial,
            params=params,
            robot=self.robot(),
        )
