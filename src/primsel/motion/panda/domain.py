"""The Panda on one MotionBenchMaker scenario as a motion domain (not from the paper).

``motion.domain: panda_mbm`` with its section ``motion.panda``:

``scenario``
    one of the seven scenarios (:data:`~primsel.motion.panda.scenes.SCENARIOS`);
``split``
    ``library`` and ``train``: the sizes of the first two parts of the scenario's split
    (:mod:`primsel.motion.panda.splits`); the test part has the rest;
``grid``
    ``shape``, ``low``, ``high`` of the feature grid (:mod:`primsel.motion.panda.features`).

The study's pools draw their problems from the split: pool ``library`` (the candidates)
from its library part, ``train`` and ``test`` from theirs, problem id i being the i-th
problem of the part. Planning runs on the exact configuration check and the certified
motion check (:mod:`primsel.motion.panda.checks`, :mod:`primsel.motion.panda.certify`);
a path is valid when every segment is certified.

Adaptation: a stored path runs between its own problem's start and goal, so it is first
retargeted to the new problem's (:func:`primsel.motion.retarget.retarget`), then the
paper's perturbation rounds run on it in the one trial loop with the Panda's checks
(:func:`primsel.motion.panda.loop_robot.panda_robot`). The trial loop packs one path per
primitive, so the pairs of each problem (whose retargeted paths are that problem's own)
run as one call; the random numbers of a trial stay keyed by (seed, stream, problem id,
primitive id, trial), so the grouping changes no number.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from primsel.motion.adaptation.driver import adapt_once, failure_rates
from primsel.motion.adaptation.params import DEFAULT_PARAMS, AdaptParams
from primsel.motion.adaptation.seam import LoopRobot
from primsel.motion.collision import densify
from primsel.motion.panda import features as panda_features
from primsel.motion.panda import packing, splits
from primsel.motion.panda.certify import motion_certified, path_certified
from primsel.motion.panda.checks import config_collides, configs_collide, motion_sampled_collides
from primsel.motion.panda.loop_robot import panda_robot
from primsel.motion.panda.robot import READY, PandaModel, panda_model
from primsel.motion.panda.scenes import (
    INVALID_PROBLEMS,
    SCENARIOS,
    VARYING_START,
    PandaProblem,
    PandaScene,
    load_problem,
)
from primsel.motion.problem_files import pack_paths, unpack_paths
from primsel.motion.retarget import retarget

#: The ``motion.adapt`` keys the domain reads (the planar arm's).
ADAPT_KEYS = (
    "resolution",
    "sigma_deg",
    "taper",
    "merge_gap",
    "max_rounds",
    "length_cap",
    "time_limit_s",
)

#: Samples per unit of joint-space distance of the planner's quick rejection of a motion.
PRECHECK_PER_UNIT = 8.0

#: Default split sizes: 40 library candidates, 30 training problems, the rest for testing.
DEFAULT_SPLIT = {"library": 40, "train": 30}

#: The goal of :meth:`PandaDomain.empty_problem`: ready with the base joint turned.
_EMPTY_GOAL = READY + np.array([0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])

#: Per-pair arrays of the loop's stats that :meth:`PandaDomain.failure_rates` merges.
_PER_PAIR = (
    "colliding",
    "endpoint_collisions",
    "successes",
    "failures",
    "cap_hits",
    "uncertified_successes",
    "mean_rounds",
    "mean_checks",
)
_SUMS = ("n_colliding", "n_endpoint_collisions", "trials", "checks", "seconds", "trial_seconds")


def _model() -> PandaModel:
    return panda_model()


@dataclass(frozen=True)
class PandaDomain:
    """The Panda among the scenes of one MotionBenchMaker scenario.

    Parameters
    ----------
    scenario : str or None
        The scenario; None: a domain that can plan, verify and adapt but not draw problems.
    split_library, split_train : int
        Sizes of the split's library and training parts.
    grid_shape : tuple of int
        Feature grid vertices per axis.
    grid_low, grid_high : tuple of float
        The feature grid's box (m).
    """

    scenario: str | None = None
    split_library: int = DEFAULT_SPLIT["library"]
    split_train: int = DEFAULT_SPLIT["train"]
    grid_shape: tuple[int, int, int] = panda_features.GRID_SHAPE
    grid_low: tuple[float, float, float] = panda_features.GRID_LOW
    grid_high: tuple[float, float, float] = panda_features.GRID_HIGH
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    name: ClassVar[str] = "panda_mbm"
    state_dim: ClassVar[int] = 7

    def __post_init__(self):
        if self.scenario is not None:  # the sizes must leave test problems
            splits.part_sizes(self.scenario, self.split_library, self.split_train)
        panda_features.feature_grid(self.grid_shape, self.grid_low, self.grid_high)

    @classmethod
    def from_config(cls, cfg: Mapping) -> PandaDomain:
        """The domain of ``cfg["panda"]`` (module docstring).

        Parameters
        ----------
        cfg : mapping
            The ``motion`` config section or :func:`primsel.motion.domain.domain_config`.

        Returns
        -------
        PandaDomain

        Raises
        ------
        ValueError
            For an unknown scenario or split sizes that leave no test problem.
        """
        section = dict(cfg.get("panda") or {})
        split = {**DEFAULT_SPLIT, **(section.get("split") or {})}
        grid = section.get("grid") or {}
        return cls(
            scenario=section.get("scenario"),
            split_library=int(split["library"]),
            split_train=int(split["train"]),
            grid_shape=tuple(int(v) for v in grid.get("shape", panda_features.GRID_SHAPE)),
            grid_low=tuple(float(v) for v in grid.get("low", panda_features.GRID_LOW)),
            grid_high=tuple(float(v) for v in grid.get("high", panda_features.GRID_HIGH)),
        )

    # -------------------------------------------------------------- the robot

    def _kernel(self):
        if "kernel" not in self._cache:
            self._cache["kernel"] = _model().kernel()
        return self._cache["kernel"]

    def robot(self) -> LoopRobot:
        """The Panda as a robot of the trial loop."""
        if "robot" not in self._cache:
            self._cache["robot"] = panda_robot(_model())
        return self._cache["robot"]

    # -------------------------------------------------------------- planning space

    def endpoints(self, problem: PandaProblem) -> tuple[np.ndarray, np.ndarray]:
        """The problem's own start and goal.

        Parameters
        ----------
        problem : PandaProblem

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            float64 (7,) start and goal.
        """
        return np.asarray(problem.start, float), np.asarray(problem.goal, float)

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The URDF's joint limits."""
        model = _model()
        return np.array(model.lower, float), np.array(model.upper, float)

    def checkers(self, problem: PandaProblem, resolution: float):
        """The exact configuration check and the certified motion check of ``problem``.

        Parameters
        ----------
        problem : PandaProblem
            The scene.
        resolution : float
            Not used: the motion check is certified, not sampled.

        Returns
        -------
        (callable, callable)
            ``state_free(s)`` and ``motion_free(s1, s2)``, one compiled call each.
        """
        kernel, scene = self._kernel(), PandaScene.of(problem)
        lower, upper = self.state_bounds()

        def as_q(s):
            return np.array([s[j] for j in range(7)], dtype=np.float64)

        def state_free(s):
            q = as_q(s)
            inside = bool(np.all(q >= lower) and np.all(q <= upper))
            return inside and not config_collides(kernel, scene, q)

        def motion_free(s1, s2):
            a, b = as_q(s1), as_q(s2)
            # a sampled contact rejects at once (sound: the motion does collide); only a
            # motion whose samples are free pays for the certificate
            if motion_sampled_collides(kernel, scene, a, b, PRECHECK_PER_UNIT):
                return False
            return bool(motion_certified(kernel, scene, a, b))

        return state_free, motion_free

    def path_is_valid(self, path: np.ndarray, problem: PandaProblem, resolution: float) -> bool:
        """Every segment certified free, every waypoint within the limits.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoints (m, 7).
        problem : PandaProblem
            The scene.
        resolution : float
            Not used (certified).

        Returns
        -------
        bool
        """
        C = np.ascontiguousarray(path, dtype=np.float64)
        if C.ndim != 2 or C.shape[1] != 7 or not np.isfinite(C).all():
            return False
        return bool(path_certified(self._kernel(), PandaScene.of(problem), C))

    # -------------------------------------------------------------- problems

    def _need_scenario(self) -> str:
        if self.scenario is None:
            raise ValueError("this domain was built without motion.panda.scenario")
        return self.scenario

    def split(self, seed: int) -> dict[str, np.ndarray]:
        """The scenario's split under ``seed`` (:func:`primsel.motion.panda.splits.split`)."""
        key = ("split", int(seed))
        if key not in self._cache:
            self._cache[key] = splits.split(
                self._need_scenario(), seed, self.split_library, self.split_train
            )
        return self._cache[key]

    def sample(self, seed: int, stream: str, problem_id: int) -> PandaProblem:
        """Problem ``problem_id`` of the split part ``stream`` under ``seed``.

        Parameters
        ----------
        seed : int
            The study's seed.
        stream : str
            ``"library"``, ``"train"`` or ``"test"``.
        problem_id : int
            The position in the part.

        Returns
        -------
        PandaProblem

        Raises
        ------
        ValueError
            For another stream or an id beyond the part.
        """
        if stream not in splits.PARTS:
            raise ValueError(f"stream must be one of {splits.PARTS} for the Panda, got {stream!r}")
        part = self.split(seed)[stream]
        if not 0 <= problem_id < part.size:
            raise ValueError(
                f"{self.scenario}: the {stream} part has {part.size} problems, asked for id "
                f"{problem_id} (motion.pools must fit motion.panda.split)"
            )
        return load_problem(self._need_scenario(), int(part[problem_id]))

    def sample_many(self, seed: int, stream: str, problem_ids: Sequence[int]) -> list:
        """``[sample(seed, stream, i) for i in problem_ids]``."""
        return [self.sample(seed, stream, int(i)) for i in problem_ids]

    def feature_grid(self) -> np.ndarray:
        """The feature grid's vertices (d, 3)."""
        return panda_features.feature_grid(self.grid_shape, self.grid_low, self.grid_high)

    def features(self, problems: Sequence[PandaProblem]) -> np.ndarray:
        """Grid distances, the goal, and the start where the scenario's starts vary."""
        include_start = self._need_scenario() in VARYING_START
        return panda_features.features(list(problems), self.feature_grid(), include_start)

    def empty_problem(self) -> PandaProblem:
        """No obstacles; from the ready pose to the ready pose with the base turned."""
        z3, z1 = np.zeros((0, 3)), np.zeros(0)
        return PandaProblem(
            scenario=self.scenario or "empty",
            index=0,
            start=READY.copy(),
            goal=_EMPTY_GOAL.copy(),
            box_centre=z3,
            box_axes=np.zeros((0, 3, 3)),
            box_half=z3,
            capsule_a=z3,
            capsule_b=z3,
            capsule_radius=z1,
            names=(),
        )

    def pack_problems(self, problems: Sequence[PandaProblem]) -> dict[str, np.ndarray]:
        """See :func:`primsel.motion.panda.packing.pack_problems`."""
        return packing.pack_problems(problems)

    def unpack_problems(self, packed: Mapping[str, np.ndarray]) -> list[PandaProblem]:
        """See :func:`primsel.motion.panda.packing.unpack_problems`."""
        return packing.unpack_problems(packed, self.scenario or "unknown")

    def problem_summary(self, problems: Sequence[PandaProblem]) -> dict:
        """Obstacle counts of a pool and the scenario's problems left out as invalid."""
        left_out = INVALID_PROBLEMS.get(self.scenario, ()) if self.scenario else ()
        return {
            "n_boxes": int(sum(p.n_boxes for p in problems)),
            "n_capsules": int(sum(p.n_capsules for p in problems)),
            "n_invalid_left_out": len(left_out),
        }

    def pack_paths(self, paths: Sequence[np.ndarray | None]) -> dict[str, np.ndarray]:
        """(m, 7) paths as ``path_points`` and ``path_offsets``."""
        return pack_paths(paths, dim=7)

    def unpack_paths(self, path_points: np.ndarray, path_offsets: np.ndarray) -> list:
        """Inverse of :meth:`pack_paths`."""
        return unpack_paths(path_points, path_offsets)

    # -------------------------------------------------------------- adaptation

    def adapt_params(self, adapt_cfg: Mapping | None = None) -> AdaptParams:
        """The loop's parameters from the ``motion.adapt`` keys of :data:`ADAPT_KEYS`."""
        if adapt_cfg is None:
            return DEFAULT_PARAMS
        return AdaptParams(**{k: adapt_cfg[k] for k in ADAPT_KEYS if k in adapt_cfg})

    def retarget(self, path: np.ndarray, problem: PandaProblem) -> np.ndarray:
        """``path`` moved onto the problem's start and goal, within the joint limits."""
        lower, upper = self.state_bounds()
        return retarget(path, problem.start, problem.goal, lower, upper)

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
        """Failure rates of the pairs: each path retargeted to its pair's problem, then the
        trial loop, one call per problem (module docstring).

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            The library's paths.
        problems : sequence of PandaProblem
            The problems.
        pair_problem_ids, pair_primitive_ids : numpy.ndarray
            The pairs.
        n_trials : int
            Trials per pair.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        params : AdaptParams
            :meth:`adapt_params`.

        Returns
        -------
        (numpy.ndarray, dict)
            See :meth:`primsel.motion.domain.MotionDomain.failure_rates`.
        """
        prob = np.asarray(pair_problem_ids, dtype=np.int64).reshape(-1)
        prim = np.asarray(pair_primitive_ids, dtype=np.int64).reshape(-1)
        if prob.shape != prim.shape:
            raise ValueError("pair_problem_ids and pair_primitive_ids differ in length")
        rates = np.zeros(prob.size)
        stats = {key: None for key in _PER_PAIR}
        totals = dict.fromkeys(_SUMS, 0)
        n_threads = 1
        for i in np.unique(prob):
            sel = np.flatnonzero(prob == i)
            own = [None] * len(paths)
            for j in np.unique(prim[sel]):
                if paths[j] is None:
                    raise ValueError(f"primitive {j} has no path (unsolved problem)")
                own[j] = self.retarget(paths[j], problems[i])
            r, s = failure_rates(
                own,
                problems,
                prob[sel],
                prim[sel],
                n_trials=n_trials,
                seed=seed,
                stream=stream,
                params=params,
                robot=self.robot(),
            )
            rates[sel] = r
            for key in _PER_PAIR:
                if stats[key] is None:
                    stats[key] = np.zeros(prob.size, dtype=s[key].dtype)
                stats[key][sel] = s[key]
            for key in _SUMS:
                totals[key] += s[key]
            n_threads = max(n_threads, s["n_threads"])
        for key in _PER_PAIR:
            if stats[key] is None:
                stats[key] = np.zeros(prob.size)
        stats.update(totals)
        stats["n_pairs"] = int(prob.size)
        stats["n_threads"] = int(n_threads)
        t, c = totals["trial_seconds"], totals["checks"]
        stats["trials_per_s"] = totals["trials"] / t if totals["trials"] and t > 0 else np.nan
        stats["seconds_per_check"] = t / c if totals["trials"] and c else np.nan
        stats["params"] = params.as_dict()
        return rates, stats

    def adapt_once(self, path, problem, *, seed, stream, problem_id, primitive_id, trial, params):
        """One trial of the retargeted path, as trial ``trial`` of :meth:`failure_rates`.

        Parameters
        ----------
        path : numpy.ndarray
            The stored path (m, 7), between its own start and goal.
        problem : PandaProblem
            The problem to adapt it to.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        problem_id, primitive_id, trial : int
            The ids that key the trial's random numbers.
        params : AdaptParams
            :meth:`adapt_params`.

        Returns
        -------
        (bool, numpy.ndarray, int, int)
            Success, the adapted dense path, rounds, configuration checks.
        """
        return adapt_once(
            self.retarget(path, problem),
            problem,
            seed=seed,
            stream=stream,
            problem_id=problem_id,
            primitive_id=primitive_id,
            trial=trial,
            params=params,
            robot=self.robot(),
        )

    # -------------------------------------------------------------- collision counting

    def invalid_state_counter(self, paths: Sequence[np.ndarray], resolution: float):
        """How Lightning and the full scan count a stored path's invalid states here.

        A candidate path is first retargeted to the query problem's start and goal (as the
        adaptation does), then densified at ``resolution`` (rad per joint) and every
        configuration checked exactly.

        Parameters
        ----------
        paths : sequence of numpy.ndarray
            The library's waypoint paths (m_j, 7).
        resolution : float
            Resolution e of the densified paths.

        Returns
        -------
        callable
            ``count(problem, candidates) -> int64 (len(candidates),)``: the invalid states
            of each candidate path in ``problem``.
        """
        kernel = self._kernel()
        paths = [np.asarray(p, dtype=np.float64) for p in paths]

        def count(problem: PandaProblem, candidates) -> np.ndarray:
            scene = PandaScene.of(problem)
            out = np.empty(len(candidates), dtype=np.int64)
            for k, j in enumerate(candidates):
                Q = np.ascontiguousarray(densify(self.retarget(paths[j], problem), resolution))
                hit = np.zeros(Q.shape[0], dtype=np.bool_)
                configs_collide(kernel, scene, Q, hit)
                out[k] = int(hit.sum())
            return out

        return count

    # -------------------------------------------------------------- figure

    def figure_data(self, problem: PandaProblem, path: np.ndarray) -> dict:
        """Figure 2 draws the planar arm's workspace; the Panda has no such figure.

        Raises
        ------
        NotImplementedError
            Always.
        """
        raise NotImplementedError("Figure 2 draws a planar workspace; the Panda's is 3-D")


__all__ = ["ADAPT_KEYS", "DEFAULT_SPLIT", "SCENARIOS", "PandaDomain"]
