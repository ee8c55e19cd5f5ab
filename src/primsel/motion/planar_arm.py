"""The paper's motion domain: the planar arm among discs (``motion.domain: planar_arm``).

A thin adapter: the geometry and checkers are :class:`primsel.motion.arm.Arm`'s, the disc
problems :mod:`primsel.motion.problems`' (drawn by the arm's :class:`ProblemSampler`, which
redraws an obstacle touching the arm at its start or goal), features and packing those of
:mod:`primsel.motion.disc_domain`, adaptation :mod:`primsel.motion.adaptation`'s. Config:
``motion.arm`` (``link_lengths``, ``start``, ``goal``, or ``n_links`` for
:meth:`Arm.with_links`) and ``motion.problems`` (obstacle distribution, optional ``clutter``,
and feature grid).

The paper's arm has 4 links; the domain plans, verifies, samples, computes features and
adapts (``failure_rates``, ``adapt_once``: the trial loop on the arm's robot,
:mod:`primsel.motion.adaptation.arm_robot`) for an arm of any n >= 2 links, and :func:`arm_of`
hands the arm of any n to the arm-only parts (the collision-count selectors, the
adaptation diagnostics); it refuses every other domain.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from primsel.motion.adaptation.arm_robot import arm_robot
from primsel.motion.adaptation.driver import LoopAdaptation
from primsel.motion.adaptation.params import DEFAULT_PARAMS, AdaptParams
from primsel.motion.adaptation.seam import LoopRobot
from primsel.motion.arm import DEFAULT_ARM, Arm
from primsel.motion.disc_domain import DiscProblemDomain
from primsel.motion.features import feature_grid
from primsel.motion.geometry import link_collisions
from primsel.motion.problems import Problem, draw_discs

#: Keys of ``motion.adapt`` that make :class:`~primsel.motion.adaptation.AdaptParams`.
ADAPT_KEYS = ("resolution", "sigma_deg", "taper", "merge_gap", "max_rounds", "length_cap")

_EXPLICIT_ARM_KEYS = ("link_lengths", "start", "goal")


def make_arm(arm_cfg: Mapping) -> Arm:
    """The arm of a ``motion.arm`` config section.

    Parameters
    ----------
    arm_cfg : mapping
        Either ``n_links`` (an integer >= 2: :meth:`Arm.with_links`, the study's n-link
        rule) or ``link_lengths``, ``start`` and ``goal`` (lists of n numbers each, n >= 2).

    Returns
    -------
    Arm
        The arm.

    Raises
    ------
    ValueError
        Naming the ``motion.arm`` key: for both forms at once, a missing or unknown key, a
        bad ``n_links``, or lengths, start and goal the arm rejects.
    """
    unknown = sorted(set(arm_cfg) - {"n_links", *_EXPLICIT_ARM_KEYS})
    if unknown:
        raise ValueError(
            f"motion.arm: unknown keys {unknown}; give n_links or link_lengths, start and goal"
        )
    given = [k for k in _EXPLICIT_ARM_KEYS if k in arm_cfg]
    if "n_links" in arm_cfg:
        if given:
            raise ValueError(
                f"motion.arm: give n_links or {', '.join(_EXPLICIT_ARM_KEYS)}, "
                f"not both (got n_links and {', '.join(given)})"
            )
        n = arm_cfg["n_links"]
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
            raise ValueError(f"motion.arm.n_links must be an integer >= 2, got {n!r}")
        return Arm.with_links(int(n))
    missing = [k for k in _EXPLICIT_ARM_KEYS if k not in arm_cfg]
    if missing:
        raise ValueError(
            f"motion.arm needs n_links or all of link_lengths, start and goal; "
            f"missing {', '.join(missing)}"
        )
    try:
        return Arm(
            link_lengths=tuple(arm_cfg["link_lengths"]),
            start=tuple(arm_cfg["start"]),
            goal=tuple(arm_cfg["goal"]),
        )
    except (TypeError, ValueError) as err:
        raise ValueError(f"motion.arm: {err}") from err


@dataclass(frozen=True)
class ProblemSampler:
    """Random problems of the motion study.

    Defaults (documented choices, the paper gives none):

    * obstacle count uniform in ``{min_obstacles, ..., max_obstacles}`` = 1..8;
    * centres uniform in the task-space box ``[-box, box]^2`` with ``box = 1.2`` (20 % beyond
      the arm's reach of 1.0, so obstacles can also sit just outside the reach);
    * radii uniform in ``[0.05, 0.25]`` (from a fifth of a link to a whole link length);
    * an obstacle touching the arm at the start or goal configuration is redrawn
      (centre and radius both), at most ``max_redraws`` times per obstacle;
    * ``clutter`` (default 0, not from the paper): the probability that an obstacle is placed
      near the straight start-goal sweep instead (centre :meth:`Arm.sweep_point` at uniform
      s, u plus an offset uniform in ``[-r, r]^2``, clipped to the box), so the straight
      path is rarely free; at 0 nothing extra is drawn (the problems without the option).
    """

    arm: Arm = Arm()
    min_obstacles: int = 1
    max_obstacles: int = 8
    box: float = 1.2
    min_radius: float = 0.05
    max_radius: float = 0.25
    max_redraws: int = 10_000
    clutter: float = 0.0

    def __post_init__(self):
        if not 0 <= self.min_obstacles <= self.max_obstacles:
            raise ValueError(
                f"need 0 <= min_obstacles <= max_obstacles, got {self.min_obstacles}, "
                f"{self.max_obstacles}"
            )
        if not 0 < self.min_radius <= self.max_radius:
            raise ValueError(
                f"need 0 < min_radius <= max_radius, got {self.min_radius}, {self.max_radius}"
            )
        if not self.box > 0:
            raise ValueError(f"box must be positive, got {self.box}")
        if not 0.0 <= self.clutter <= 1.0:
            raise ValueError(f"clutter must be in [0, 1], got {self.clutter}")

    def _near_sweep(self, g: np.random.Generator, radius: float) -> np.ndarray:
        c = self.arm.sweep_point(g.uniform(), g.uniform()) + g.uniform(-radius, radius, size=2)
        return np.clip(c, -self.box, self.box)

    def _touches_start_or_goal(self, centre: np.ndarray, radius: float) -> bool:
        q = np.stack([self.arm.start_q, self.arm.goal_q])
        hits = link_collisions(q, self.arm.lengths, centre[None, :], np.array([radius]))
        return bool(np.any(hits))

    def sample(self, seed: int, pool: str, problem_id: int) -> Problem:
        """The problem ``problem_id`` of pool ``pool`` under ``seed`` (deterministic).

        Parameters
        ----------
        seed, pool, problem_id : int, str, int
            The study's seed, the pool's stream name ("library", "train", "test") and the
            problem's index in its pool (>= 0).

        Returns
        -------
        Problem
            See :func:`draw_discs`; obstacles touching the arm at start or goal are redrawn.
        """
        return draw_discs(
            seed,
            pool,
            problem_id,
            blocked=self._touches_start_or_goal,
            min_obstacles=self.min_obstacles,
            max_obstacles=self.max_obstacles,
            box=self.box,
            min_radius=self.min_radius,
            max_radius=self.max_radius,
            max_redraws=self.max_redraws,
            near=self._near_sweep if self.clutter > 0 else None,
            near_fraction=self.clutter,
        )

    def sample_many(self, seed: int, pool: str, problem_ids: Sequence[int]) -> list[Problem]:
        """The problems ``problem_ids`` of pool ``pool``: :meth:`sample` of each, in order.

        Parameters
        ----------
        seed, pool : int, str
            The study's seed and the pool's stream name.
        problem_ids : sequence of int
            Indices in the pool (>= 0), e.g. ``range(n)``; each problem depends only on its id.

        Returns
        -------
        list of Problem
            One problem per id.
        """
        return [self.sample(seed, pool, int(i)) for i in problem_ids]

    def grid(self, n: int = 10) -> np.ndarray:
        """The feature grid vertices (n*n, 2) over the task-space box, row-major in y then x.

        Parameters
        ----------
        n : int
            Vertices per side (>= 2).

        Returns
        -------
        numpy.ndarray
            :func:`feature_grid` of ``box`` and ``n``.
        """
        return feature_grid(self.box, n)


def make_sampler(arm: Arm, problems_cfg: Mapping) -> ProblemSampler:
    """The obstacle sampler of a ``motion.problems`` config section for ``arm``.

    Parameters
    ----------
    arm : Arm
        The arm whose start and goal no obstacle may touch.
    problems_cfg : mapping
        ``min_obstacles``, ``max_obstacles``, ``box``, ``min_radius``, ``max_radius`` and
        optionally ``clutter`` (a number in [0, 1], default 0: see :class:`ProblemSampler`).

    Returns
    -------
    ProblemSampler
        The sampler.

    Raises
    ------
    ValueError
        If ``clutter`` is not a number in [0, 1] (naming ``motion.problems.clutter``).
    """
    clutter = problems_cfg.get("clutter", 0.0)
    if (
        isinstance(clutter, bool)
        or not isinstance(clutter, int | float)
        or not 0.0 <= clutter <= 1.0
    ):
        raise ValueError(f"motion.problems.clutter must be a number in [0, 1], got {clutter!r}")
    return ProblemSampler(
        arm=arm,
        min_obstacles=problems_cfg["min_obstacles"],
        max_obstacles=problems_cfg["max_obstacles"],
        box=problems_cfg["box"],
        min_radius=problems_cfg["min_radius"],
        max_radius=problems_cfg["max_radius"],
        clutter=float(clutter),
    )


def make_adapt_params(adapt_cfg: Mapping) -> AdaptParams:
    """The arm's adaptation parameters of a ``motion.adapt`` config section.

    Parameters
    ----------
    adapt_cfg : mapping
        The keys of :data:`ADAPT_KEYS` and ``time_limit_s``.

    Returns
    -------
    AdaptParams
        The parameters.
    """
    return AdaptParams(
        **{k: adapt_cfg[k] for k in ADAPT_KEYS}, time_limit_s=adapt_cfg["time_limit_s"]
    )


@dataclass(frozen=True)
class PlanarArmDomain(LoopAdaptation, DiscProblemDomain):
    """The planar arm as a :class:`~primsel.motion.domain.MotionDomain`.

    Parameters
    ----------
    arm : Arm
        Geometry, start and goal.
    sampler : ProblemSampler or None
        Obstacle distribution (its ``arm`` must be ``arm``); None: the domain cannot sample.
    grid_n : int or None
        Feature grid vertices per side (over the sampler's box); None: no features.
    """

    arm: Arm = DEFAULT_ARM
    sampler: ProblemSampler | None = None
    grid_n: int | None = None
    name: ClassVar[str] = "planar_arm"

    def __post_init__(self):
        if self.sampler is not None and self.sampler.arm != self.arm:
            raise ValueError("the problem sampler must use the domain's arm")

    @classmethod
    def from_config(cls, cfg: Mapping) -> PlanarArmDomain:
        """The domain of ``cfg["arm"]`` and, when present, ``cfg["problems"]``.

        Parameters
        ----------
        cfg : mapping
            The ``motion`` config section or :func:`primsel.motion.domain.domain_config`.

        Returns
        -------
        PlanarArmDomain
            The domain.
        """
        arm = make_arm(cfg["arm"]) if cfg.get("arm") else DEFAULT_ARM
        problems = cfg.get("problems")
        if not problems:
            return cls(arm)
        return cls(arm, make_sampler(arm, problems), int(problems["grid"]))

    @classmethod
    def for_arm(cls, arm: Arm | None = None) -> PlanarArmDomain:
        """The domain of ``arm`` (None: the default arm), without problem settings.

        Parameters
        ----------
        arm : Arm or None
            The arm.

        Returns
        -------
        PlanarArmDomain
            The domain.
        """
        if arm is None:
            return cls()
        if not isinstance(arm, Arm):
            raise TypeError(f"need an Arm, got {type(arm).__name__}")
        return cls(arm)

    # -------------------------------------------------------------- planning space

    @property
    def state_dim(self) -> int:
        """The arm's number of joints."""
        return self.arm.state_dim

    @property
    def start_q(self) -> np.ndarray:
        """The arm's start configuration."""
        return self.arm.start_q

    @property
    def goal_q(self) -> np.ndarray:
        """The arm's goal configuration."""
        return self.arm.goal_q

    def endpoints(self, problem) -> tuple[np.ndarray, np.ndarray]:
        """The start and goal of ``problem``: the arm's fixed ones, for every problem.

        Parameters
        ----------
        problem : object
            A problem of this space.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            float64 ``(state_dim,)`` start and goal.
        """
        return self.arm.start_q, self.arm.goal_q

    def state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The joint limits, see :meth:`Arm.state_bounds`."""
        return self.arm.state_bounds()

    def checkers(self, problem: Problem, resolution: float):
        """Compiled validity and motion checkers, see :meth:`Arm.checkers`.

        Parameters
        ----------
        problem : Problem
            The obstacles.
        resolution : float
            Resolution e (rad per joint); not used (the motion check is certified).

        Returns
        -------
        (callable, callable)
            ``state_free(s) -> bool`` (exact) and ``motion_free(s1, s2) -> bool``
            (the whole motion certified free).
        """
        return self.arm.checkers(problem, resolution)

    def path_is_valid(self, path: np.ndarray, problem: Problem, resolution: float) -> bool:
        """Certified check of every segment of the path, see :meth:`Arm.path_is_valid`.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoints (m, n), n the arm's links.
        problem : Problem
            The obstacles.
        resolution : float
            Resolution e (rad per joint); not used (the check is certified, not sampled).

        Returns
        -------
        bool
            True when every straight segment is certified collision-free
            (:func:`primsel.motion.certify.path_is_certified`).
        """
        return self.arm.path_is_valid(path, problem, resolution)

    # -------------------------------------------------------------- problems

    def _need_sampler(self) -> ProblemSampler:
        if self.sampler is None:
            raise ValueError("this domain was built without motion.problems settings")
        return self.sampler

    def sample(self, seed: int, stream: str, problem_id: int) -> Problem:
        """See :meth:`ProblemSampler.sample`.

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
        return self._need_sampler().sample(seed, stream, problem_id)

    def sample_many(self, seed: int, stream: str, problem_ids: Sequence[int]) -> list[Problem]:
        """See :meth:`ProblemSampler.sample_many`.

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
        return self._need_sampler().sample_many(seed, stream, problem_ids)

    def feature_grid(self) -> np.ndarray:
        """``grid_n`` x ``grid_n`` vertices over the sampler's box."""
        if self.grid_n is None:
            raise ValueError("this domain was built without motion.problems settings")
        return feature_grid(self._need_sampler().box, self.grid_n)

    # -------------------------------------------------------------- adaptation

    def adapt_params(self, adapt_cfg: Mapping | None = None) -> AdaptParams:
        """See :func:`make_adapt_params`.

        Parameters
        ----------
        adapt_cfg : mapping, optional
            The ``motion.adapt`` section; None: :data:`DEFAULT_PARAMS`.

        Returns
        -------
        AdaptParams
            The parameters.
        """
        return DEFAULT_PARAMS if adapt_cfg is None else make_adapt_params(adapt_cfg)

    def robot(self) -> LoopRobot:
        """The arm as a robot of the trial loop (:mod:`primsel.motion.adaptation.arm_robot`)."""
        return arm_robot(self.arm)

    # -------------------------------------------------------------- figure

    def figure_data(self, problem: Problem, path: np.ndarray) -> dict:
        """What Figure 2 draws: the arrays and the robot of
        :func:`primsel.report.motion.plot_problem_figure` (its keyword arguments).

        Parameters
        ----------
        problem : Problem
            A library problem.
        path : numpy.ndarray
            Its path (m, n); the figure draws the arm at 6 of its waypoints.

        Returns
        -------
        dict
            ``arm`` (the drawn robot: ``start_q``, ``goal_q``, ``joint_positions``),
            ``centres``, ``radii``, ``path``, ``grid``, ``feats``, ``box``.
        """
        return {
            "arm": self.arm,
            "centres": problem.centres,
            "radii": problem.radii,
            "path": path,
            "grid": self.feature_grid(),
            "feats": self.features([problem])[0],
            "box": self._need_sampler().box,
        }


def arm_of(robot, needed_by: str) -> Arm:
    """The compiled arm of an :class:`Arm` or of the planar-arm domain.

    The capability check of the arm-only parts (the collision-count selectors, the
    adaptation diagnostics): every other domain is refused with a message naming
    ``motion.domain``.

    Parameters
    ----------
    robot : Arm, PlanarArmDomain or another domain
        What the caller was given.
    needed_by : str
        What needs the arm, for the message (e.g. ``"selector fullscan"``).

    Returns
    -------
    Arm
        ``robot`` itself or the domain's ``arm``.

    Raises
    ------
    ValueError
        If ``robot`` is another motion domain.
    TypeError
        If ``robot`` is neither an arm nor a domain.
    """
    if isinstance(robot, Arm | PlanarArmDomain):
        return robot if isinstance(robot, Arm) else robot.arm
    name = getattr(robot, "name", None)
    if isinstance(name, str):
        raise ValueError(
            f"{needed_by} needs the planar_arm domain (motion.domain: planar_arm), not {name}"
        )
    raise TypeError(
        f"{needed_by} needs an Arm or the planar_arm domain, got {type(robot).__name__}"
    )
