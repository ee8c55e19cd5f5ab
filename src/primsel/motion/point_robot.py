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
* Adaptation (numpy): control points = the path densified at ``resolution`` (at most e per
  coordinate between neighbours); each round, every maximal run of colliding control
  segments gets one displacement ``N(0, sigma^2 I_2)`` on its points plus a cosine taper
  over ``taper`` neighbours each side (start and goal fixed, clipped to the square), then
  the control points are densified again. A trial succeeds when no segment collides,
  fails after ``max_rounds`` rounds or when the path grows beyond ``length_cap`` times its
  initial length. Random numbers: ``primsel.seeding.rng(seed, stream, problem id,
  primitive id, trial)``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np

from primsel.motion.problems import (
    Problem,
    draw_discs,
    feature_grid,
    features,
    pack_paths,
    pack_problems,
    unpack_paths,
    unpack_problems,
)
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
        """The settings of a ``motion.problems`` section (its keys are the fields)."""
        return cls(**{k: cfg[k] for k in cls.__dataclass_fields__})


@dataclass(frozen=True)
class PointDiscDomain:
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
        """Exact point-in-disc and segment-disc checks (``resolution`` is not needed)."""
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
        """True when no segment of the waypoint path enters a disc (exact)."""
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
        """Discs of :func:`~primsel.motion.problems.draw_discs`, none containing start or goal."""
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
        """``[sample(seed, stream, i) for i in problem_ids]``."""
        return [self.sample(seed, stream, int(i)) for i in problem_ids]

    def feature_grid(self) -> np.ndarray:
        """The same grid as the arm's: ``grid`` x ``grid`` vertices over the box."""
        s = self._settings()
        return feature_grid(s.box, s.grid)

    def features(self, problems: Sequence[Problem]) -> np.ndarray:
        """Distances from the grid vertices to the nearest obstacle (0 inside)."""
        return features(list(problems), self.feature_grid())

    def pack_problems(self, problems: Sequence[Problem]) -> dict[str, np.ndarray]:
        """See :func:`primsel.motion.problems.pack_problems`."""
        return pack_problems(problems)

    def unpack_problems(self, packed: Mapping[str, np.ndarray]) -> list[Problem]:
        """Inverse of :meth:`pack_problems`."""
        return unpack_problems(
            packed["centres"], packed["radii"], packed["counts"], packed.get("n_rejected")
        )

    def problem_summary(self, problems: Sequence[Problem]) -> dict:
        """Obstacle and rejected-draw counts of a pool."""
        return {
            "n_obstacles": int(sum(p.n_obstacles for p in problems)),
            "n_rejected_draws": int(sum(p.n_rejected for p in problems)),
        }

    def pack_paths(self, paths: Sequence[np.ndarray | None]) -> dict[str, np.ndarray]:
        """(m, 2) paths, see :func:`primsel.motion.problems.pack_paths`."""
        return pack_paths(paths, dim=2)

    def unpack_paths(self, path_points: np.ndarray, path_offsets: np.ndarray) -> list:
        """See :func:`primsel.motion.problems.unpack_paths`."""
        return unpack_paths(path_points, path_offsets)

    # -------------------------------------------------------------- adaptation

    def adapt_params(self, adapt_cfg: Mapping) -> PointAdaptParams:
        """``resolution``, ``max_rounds``, ``length_cap`` of ``motion.adapt``; the
        domain's ``sigma`` and ``taper`` (the arm's are angles and joint counts)."""
        return PointAdaptParams(
            resolution=float(adapt_cfg["resolution"]),
            sigma=self.sigma,
            taper=self.taper,
            max_rounds=int(adapt_cfg["max_rounds"]),
            length_cap=float(adapt_cfg["length_cap"]),
        )

    def _trial(self, dense: np.ndarray, problem: Problem, g, params: PointAdaptParams):
        """One trial on control points ``dense``: (success, points, rounds, checks, cap)."""
        c = dense.copy()
        cap = params.length_cap * _length(c)
        lo, hi = self.state_bounds()
        ramp = (1 + np.cos(np.pi * np.arange(1, params.taper + 1) / (params.taper + 1))) / 2
        rounds = checks = 0
        while True:
            hit = segments_hit(c[:-1], c[1:], problem.centres, problem.radii)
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
        a disc costs 1. Returns ``(rates, stats)`` with the keys of
        :meth:`primsel.motion.domain.MotionDomain.failure_rates`.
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
                free, _ = self.checkers(problem, params.resolution)
                state_ok[i] = free(self.start_q) and free(self.goal_q)
            path = np.asarray(path, dtype=np.float64)
            if not state_ok[i]:
                endpoint[p], rates[p] = True, 1.0
                continue
            mean_checks[p] = path.shape[0] - 1
            if self.path_is_valid(path, problem, params.resolution):
                checks += path.shape[0] - 1
                continue
            colliding[p] = True
            dense = densify(path, params.resolution)
            t1 = time.perf_counter()
            out = [
                self._trial(dense, problem, keyed_rng(seed, stream, i, j, t), params)
                for t in range(n_trials)
            ]
            trial_seconds += time.perf_counter() - t1
            rates[p] = 1.0 - sum(o[0] for o in out) / n_trials
            cap_hits[p] = sum(o[4] for o in out)
            mean_rounds[p] = np.mean([o[2] for o in out])
            mean_checks[p] = np.mean([o[3] for o in out])
            trials += n_trials
            checks += sum(o[3] for o in out)
        stats = {
            "colliding": colliding,
            "endpoint_collisions": endpoint,
            "cap_hits": cap_hits,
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

    def adapt_once(self, path, problem, *, seed, stream, problem_id, primitive_id, trial, params):
        """Trial ``trial`` of the pair (problem_id, primitive_id), see :meth:`failure_rates`.

        Returns ``(success, dense path, n_rounds, n_checks)``.
        """
        dense = densify(path, params.resolution)
        g = keyed_rng(seed, stream, problem_id, primitive_id, trial)
        ok, c, rounds, checks, _ = self._trial(dense, problem, g, params)
        return bool(ok), c, int(rounds), int(checks)

    # -------------------------------------------------------------- figure

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """The robot's body points (n, 1, 2) for states ``q`` (n, 2): the point itself.

        The drawing of Figure 2 (:func:`primsel.report.motion.plot_problem_figure`) draws
        a robot through this, ``start_q`` and ``goal_q``.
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
