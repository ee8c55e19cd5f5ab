"""A second motion domain: a point robot in the plane among discs (``motion.domain: point_disc``).

Not from the paper: the smallest domain that exercises the seam of
:mod:`primsel.motion.domain` end to end. The problems are the arm's (disc sets drawn by
:func:`primsel.motion.problems.draw_discs`, the same grid features,
:mod:`primsel.motion.disc_domain`); only the robot differs.

* State: the point ``(x, y)`` in the square ``[-half_width, half_width]^2``; start and goal
  are fixed (config ``motion.point_disc``: ``start``, ``goal``, ``half_width``, ``sigma``,
  ``taper``).
* Collision: a state collides when it lies strictly inside a disc; a straight segment
  collides when its distance to a centre is strictly below the radius (exact, no sampling,
  so the resolution plays no part in planning and path checks). An obstacle containing the
  start or the goal is redrawn by the sampler. The checks live in
  :mod:`primsel.motion.point_checks`.
* Adaptation: the arm's procedure (:mod:`primsel.motion.adaptation`), run by the same trial
  loop with the point's checks (:func:`primsel.motion.point_checks.point_robot`): the path
  densified at ``resolution`` is checked point by point, every colliding range gets one
  displacement ``N(0, sigma^2 I_2)`` (``sigma`` in the plane's units) with a cosine taper
  over ``taper`` neighbours, clamped to the square; ranges are not merged (merge gap 0). A
  successful trial's path is also certified by the exact segment test.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np

from primsel.motion.adaptation.driver import LoopAdaptation
from primsel.motion.adaptation.params import taper_weights
from primsel.motion.adaptation.seam import LoopRobot
from primsel.motion.collision import densify
from primsel.motion.disc_domain import DiscProblemDomain
from primsel.motion.features import feature_grid
from primsel.motion.point_checks import point_robot, segments_hit
from primsel.motion.problems import Problem, draw_discs


@dataclass(frozen=True)
class PointAdaptParams:
    """Parameters of the point robot's adaptation (the trial loop's, in the plane's units).

    Parameters
    ----------
    resolution : float
        Discretisation resolution e (per coordinate).
    sigma : float
        Displacement standard deviation per coordinate.
    taper : int
        Neighbours each side of a colliding range that share its displacement (cosine taper).
    max_rounds : int
        Round budget of a trial.
    length_cap : float
        A trial whose dense path exceeds this multiple of its initial length fails.
    """

    resolution: float = 0.05
    sigma: float = 0.05
    taper: int = 4
    max_rounds: int = 25
    length_cap: float = 4.0
    #: colliding ranges are never merged
    merge_gap: ClassVar[int] = 0
    #: no wall-clock cutoff
    time_limit_s: ClassVar[None] = None

    def __post_init__(self):
        if not self.resolution > 0 or not self.sigma >= 0:
            raise ValueError("need resolution > 0 and sigma >= 0")
        if self.taper < 0 or self.max_rounds < 0 or not self.length_cap >= 1:
            raise ValueError("need taper >= 0, max_rounds >= 0 and length_cap >= 1")

    def taper_weights(self) -> np.ndarray:
        """The cosine taper weights (:func:`primsel.motion.adaptation.params.taper_weights`)."""
        return taper_weights(self.taper)

    def as_dict(self) -> dict:
        """The parameters as a plain dict (JSON-serialisable)."""
        return asdict(self)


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
class PointDiscDomain(LoopAdaptation, DiscProblemDomain):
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

    def endpoints(self, problem) -> tuple[np.ndarray, np.ndarray]:
        """The start and goal of ``problem``: the robot's fixed ones, for every problem.

        Parameters
        ----------
        problem : object
            A problem of this space.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            float64 ``(state_dim,)`` start and goal.
        """
        return self.start_q, self.goal_q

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

    def robot(self) -> LoopRobot:
        """The point in its square as a robot of the trial loop."""
        return point_robot(*self.state_bounds())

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
