"""A second motion domain: a point robot in the plane among discs (``motion.domain: point_disc``).

Not from the paper: the smallest domain that exercises the seam of
:mod:`primsel.motion.domain` end to end. The problems are the arm's (disc sets drawn by
:func:`primsel.motion.problems.draw_discs`, the same grid features); only the robot differs.

* State: the point ``(x, y)`` in the square ``[-half_width, half_width]^2``; start and goal
  are fixed (config ``motion.point_disc``: ``start``, ``goal``, ``half_width``, ``sigma``,
  ``taper``).
* Collision: a state collides when it lies strictly inside a disc; a straight segment
  collides when its distance to a centre is strictly below the radius (exact, no sampling,
  so the resolution plays no part in checking). An obstacle containing the start or the
  goal is redrawn by the sampler.
* Adaptation (numpy, :func:`primsel.motion.point_adaptation.adapt_trial`): control points =
  the path densified at ``resolution`` (at most e per coordinate between neighbours); each
  round, every maximal run of colliding control segments gets one displacement
  ``N(0, sigma^2 I_2)`` on its points plus a cosine taper over ``taper`` neighbours each
  side (start and goal fixed, clipped to the square), then the control points are
  densified again. A trial succeeds when no segment collides, fails after ``max_rounds``
  rounds or when the path grows beyond ``length_cap`` times its initial length. Random
  numbers: ``primsel.seeding.rng(seed, stream, problem id, primitive id, trial)``.

The geometry (:func:`segments_hit`, :func:`densify`) and the trial live in
:mod:`primsel.motion.point_adaptation`; they are importable from here too.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from primsel.motion.point_adaptation import (
    PointAdaptParams,
    adapt_trial,
    densify,
    pair_failure_rates,
    segments_hit,
)
from primsel.motion.problems import (
    DiscProblemDomain,
    Problem,
    draw_discs,
    feature_grid,
)
from primsel.seeding import rng as keyed_rng


@dataclass(frozen=True)
class DiscSettings:
    """The ``motion.problems`` section: obstacle distribution and feature grid."""

    min_obstacles: int = 1
    max_obstacles: int = 8
    box: float = 1.2
    min_radius: float = 0.05
    max_radius: float = 0.25
    grid: int = 10

    @classmethod
    def from_config(cls, cfg: Mapping) -> DiscSettings:
        """The settings of a ``motion.problems`` section.

        Parameters
        ----------
        cfg : mapping
            The section (its keys are the fields; others are ignored).

        Returns
        -------
        DiscSettings
            The settings.
        """
        return cls(**{k: cfg[k] for k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class PointDiscDomain(DiscProblemDomain):
    """The point robot among discs as a :class:`~primsel.motion.domain.MotionDomain`.

    Parameters
    ----------
    start, goal : tuple of float
        Fixed start and goal points.
    half_width : float
        The workspace (and planning bounds) is ``[-half_width, half_width]^2``.
    sigma : float
        Adaptation displacement std per coordinate.
    taper : int
        Adaptation taper width in control points.
    problems : DiscSettings or None
        Obstacle distribution and grid; None: the domain cannot sample or compute features.
    """

    start: tuple[float, float] = (-1.0, 0.0)
    goal: tuple[float, float] = (1.0, 0.0)
    half_width: float = 1.2
    sigma: float = 0.05
    taper: int = 4
    problems: DiscSettings | None = None
    name: ClassVar[str] = "point_disc"
    state_dim: ClassVar[int] = 2

    def __post_init__(self):
        for label in ("start", "goal"):
            q = np.asarray(getattr(self, label), dtype=np.float64)
            if q.shape != (2,) or np.any(np.abs(q) > self.half_width):
                raise ValueError(f"{label} must be a point in the workspace, got {q}")
        if np.array_equal(self.start, self.goal):
            raise ValueError("start and goal must differ")

    @classmethod
    def from_config(cls, cfg: Mapping) -> PointDiscDomain:
        """The domain of ``cfg["point_disc"]`` (optional) and ``cfg["problems"]`` (optional).

        Parameters
        ----------
        cfg : mapping
            The ``motion`` config section or :func:`primsel.motion.domain.domain_config`.

        Returns
        -------
        PointDiscDomain
            The domain.
        """
        own = dict(cfg.get("point_disc") or {})
        for key in ("start", "goal"):
            if key in own:
                own[key] = tuple(float(v) for v in own[key])
        problems = cfg.get("problems")
        return cls(**own, problems=DiscSettings.from_config(problems) if problems else None)

    # -------------------------------------------------------------- planning space

    @property
    def start_q(self) -> np.ndarray:
        """The start point (2,)."""
        return np.asarray(self.start, dtype=np.float64)

    @property
    def goal_q(self) -> np.ndarray:
        """The goal point (2,)."""
        return np.asarray(self.goal, dtype=np.float64)

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The workspace square."""
        return np.full(2, -self.half_width), np.full(2, self.half_width)

    def checkers(self, problem: Problem, resolution: float):
        """Exact point-in-disc and segment-disc checks.

        Parameters
        ----------
        problem : Problem
            The discs.
        resolution : float
            Not needed (the checks are exact); part of the planning-space interface.

        Returns
        -------
        (callable, callable)
            ``state_free(s) -> bool`` and ``motion_free(s1, s2) -> bool``.
        """
        discs = [
            (float(c[0]), float(c[1]), float(r * r))
            for c, r in zip(problem.centres, problem.radii, strict=True)
        ]

        def state_free(s) -> bool:
            x, y = s[0], s[1]
            return all((x - cx) ** 2 + (y - cy) ** 2 >= r2 for cx, cy, r2 in discs)

        def motion_free(s1, s2) -> bool:
            ax, ay = s1[0], s1[1]
            dx, dy = s2[0] - ax, s2[1] - ay
            dd = dx * dx + dy * dy
            for cx, cy, r2 in discs:
                wx, wy = cx - ax, cy - ay
                t = min(max((wx * dx + wy * dy) / dd, 0.0), 1.0) if dd > 0 else 0.0
                ex, ey = wx - t * dx, wy - t * dy
                if ex * ex + ey * ey < r2:
                    return False
            return True

        return state_free, motion_free

    def path_is_valid(self, path: np.ndarray, problem: Problem, resolution: float) -> bool:
        """Whether no segment of the waypoint path enters a disc (exact).

        Parameters
        ----------
        path : numpy.ndarray
            Waypoints (m, 2).
        problem : Problem
            The discs.
        resolution : float
            Not needed (the check is exact).

        Returns
        -------
        bool
            True when the path is free.
        """
        path = np.asarray(path, dtype=np.float64)
        return not segments_hit(path[:-1], path[1:], problem.centres, problem.radii).any()

    # -------------------------------------------------------------- problems

    def _settings(self) -> DiscSettings:
        if self.problems is None:
            raise ValueError("this domain was built without motion.problems settings")
        return self.problems

    def _blocked(self, centre: np.ndarray, radius: float) -> bool:
        ends = np.stack([self.start_q, self.goal_q])
        return bool(np.any(np.sum((ends - centre) ** 2, axis=1) < radius * radius))

    def sample(self, seed: int, stream: str, problem_id: int) -> Problem:
        """Discs of :func:`~primsel.motion.problems.draw_discs`, none containing start or goal.

        Parameters
        ----------
        seed : int
            The study's seed.
        stream : str
            The stream (pool) name.
        problem_id : int
            The problem's id in the stream.

        Returns
        -------
        Problem
            The problem.
        """
        s = self._settings()
        return draw_discs(
            seed,
            stream,
            problem_id,
            blocked=self._blocked,
            min_obstacles=s.min_obstacles,
            max_obstacles=s.max_obstacles,
            box=s.box,
            min_radius=s.min_radius,
            max_radius=s.max_radius,
        )

    def sample_many(self, seed: int, stream: str, problem_ids: Sequence[int]) -> list[Problem]:
        """``[sample(seed, stream, i) for i in problem_ids]``.

        Parameters
        ----------
        seed : int
            The study's seed.
        stream : str
            The stream (pool) name.
        problem_ids : sequence of int
            The ids to draw.

        Returns
        -------
        list of Problem
            The problems.
        """
        return [self.sample(seed, stream, int(i)) for i in problem_ids]

    def feature_grid(self) -> np.ndarray:
        """The same grid as the arm's: ``grid`` x ``grid`` vertices over the box."""
        s = self._settings()
        return feature_grid(s.box, s.grid)

    # -------------------------------------------------------------- adaptation

    def adapt_params(self, adapt_cfg: Mapping | None = None) -> PointAdaptParams:
        """``resolution``, ``max_rounds``, ``length_cap`` of ``motion.adapt``; the
        domain's ``sigma`` and ``taper`` (the arm's are angles and joint counts).

        Parameters
        ----------
        adapt_cfg : mapping, optional
            The ``motion.adapt`` section; None: the defaults of :class:`PointAdaptParams`.

        Returns
        -------
        PointAdaptParams
            The parameters.
        """
        if adapt_cfg is None:
            return PointAdaptParams(sigma=self.sigma, taper=self.taper)
        return PointAdaptParams(
            resolution=float(adapt_cfg["resolution"]),
            sigma=self.sigma,
            taper=self.taper,
            max_rounds=int(adapt_cfg["max_rounds"]),
            length_cap=float(adapt_cfg["length_cap"]),
        )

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
        """Failure rate of each pair over ``n_trials`` trials (see the module docstring).

        A pair whose path is free costs 0 without trials; one whose start or goal lies in
        a disc costs 1.

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            The library's paths (a path in a pair is not None).
        problems : sequence of Problem
            The problems.
        pair_problem_ids, pair_primitive_ids : numpy.ndarray
            The pairs.
        n_trials : int
            Trials per pair, >= 1.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        params : PointAdaptParams
            The adaptation parameters.

        Returns
        -------
        (numpy.ndarray, dict)
            Rates and stats with the keys of
            :meth:`primsel.motion.domain.MotionDomain.failure_rates`.
        """
        lo, hi = self.state_bounds()
        return pair_failure_rates(
            paths,
            problems,
            pair_problem_ids,
            pair_primitive_ids,
            n_trials=n_trials,
            seed=seed,
            stream=stream,
            params=params,
            ends=np.stack([self.start_q, self.goal_q]),
            lo=lo,
            hi=hi,
        )

    def adapt_once(self, path, problem, *, seed, stream, problem_id, primitive_id, trial, params):
        """Trial ``trial`` of the pair (problem_id, primitive_id), see :meth:`failure_rates`.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoints (m, 2).
        problem : Problem
            The discs.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        problem_id, primitive_id, trial : int
            The ids that key the trial's random numbers.
        params : PointAdaptParams
            The adaptation parameters.

        Returns
        -------
        (bool, numpy.ndarray, int, int)
            Success, the final control points, rounds, segment checks.
        """
        dense = densify(path, params.resolution)
        g = keyed_rng(seed, stream, problem_id, primitive_id, trial)
        lo, hi = self.state_bounds()
        ok, c, rounds, checks, _ = adapt_trial(
            dense, problem.centres, problem.radii, g, params, lo, hi
        )
        return bool(ok), c, int(rounds), int(checks)

    # -------------------------------------------------------------- figure

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """The robot's body points for states ``q``: the point itself.

        The drawing of Figure 2 (:func:`primsel.report.motion.plot_problem_figure`) draws
        a robot through this, ``start_q`` and ``goal_q``.

        Parameters
        ----------
        q : numpy.ndarray
            States (n, 2).

        Returns
        -------
        numpy.ndarray
            (n, 1, 2).
        """
        return np.asarray(q, dtype=np.float64).reshape(-1, 1, 2)

    def figure_data(self, problem: Problem, path: np.ndarray) -> dict:
        """What Figure 2 draws (the keyword arguments of
        :func:`primsel.report.motion.plot_problem_figure`): this domain as the robot, the
        path densified at a twentieth of the half width (so the drawn points spread along
        it), the discs and the features.

        Parameters
        ----------
        problem : Problem
            A library problem.
        path : numpy.ndarray
            Waypoints (m, 2).

        Returns
        -------
        dict
            ``arm``, ``centres``, ``radii``, ``path``, ``grid``, ``feats``, ``box``.
        """
        return {
            "arm": self,
            "centres": problem.centres,
            "radii": problem.radii,
            "path": densify(path, self.half_width / 20),
            "grid": self.feature_grid(),
            "feats": self.features([problem])[0],
            "box": self._settings().box,
        }
