"""The seam between the motion study and its robot: the domain interface and its registry.

The study pipeline (problems -> plan -> library -> costs -> ``data.npz``, in
:mod:`primsel.motion.study` and :mod:`primsel.motion.planning`) talks to a
:class:`MotionDomain` only: it samples keyed problems, computes their feature vectors,
plans with OMPL through the domain's state space and checkers, verifies paths, adapts
primitives (failure rates of (problem, primitive) pairs; one trial), packs problems and
paths for ``.npz`` files and supplies what Figure 2 draws.

Domains (``motion.domain`` in the config; :func:`make_domain`):

``planar_arm``
    The paper's 4-link planar arm among discs (:mod:`primsel.motion.planar_arm`);
    parameters under ``motion.arm``.
``point_disc``
    A point robot in the plane among the same discs (:mod:`primsel.motion.point_robot`),
    the smallest second domain; parameters under ``motion.point_disc``.

Every domain also reads ``motion.problems`` (obstacle distribution and feature grid) when
it has to sample problems or compute features. The implementations do not import this
module: they satisfy the protocol structurally, so the registry can import them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

from primsel.motion.planning import PlanningSpace

#: The domain of a config without ``motion.domain``: the paper's arm.
DEFAULT_DOMAIN = "planar_arm"

#: Registered domains: name -> the config section (under ``motion``) of its parameters.
DOMAIN_SECTIONS = {"planar_arm": "arm", "point_disc": "point_disc"}


@runtime_checkable
class MotionDomain(PlanningSpace, Protocol):
    """A robot and its problems, as the motion study uses them.

    Besides the planning space (:class:`~primsel.motion.planning.PlanningSpace`:
    ``state_dim``, ``start_q``, ``goal_q``, ``state_bounds()``, ``checkers(problem,
    resolution)``, ``path_is_valid(path, problem, resolution)``), a domain provides the
    members below. Problems are opaque to the study: it only passes them back to the
    domain. Paths are float64 waypoint arrays (m, state_dim) from start to goal.
    """

    #: registry name (``motion.domain``)
    name: str

    def sample(self, seed: int, stream: str, problem_id: int) -> Any:
        """Problem ``problem_id`` of stream ``stream`` (a pool name) under ``seed``.

        Determined by (seed, stream, problem_id) alone, whichever job draws it.
        """

    def sample_many(self, seed: int, stream: str, problem_ids: Sequence[int]) -> list:
        """``[sample(seed, stream, i) for i in problem_ids]``."""

    def feature_grid(self) -> np.ndarray:
        """The points (d, 2) behind the feature vector (stored as ``grid``)."""

    def features(self, problems: Sequence) -> np.ndarray:
        """Feature vectors (n_problems, d) of ``problems``."""

    def pack_problems(self, problems: Sequence) -> dict[str, np.ndarray]:
        """Problems as arrays whose first axis is the problem; ``n_rejected`` (n,), the
        sampler's redraw counts, is bookkeeping that ``data.npz`` leaves out."""

    def unpack_problems(self, packed: Mapping[str, np.ndarray]) -> list:
        """Inverse of :meth:`pack_problems` (``packed`` holds at least its keys)."""

    def problem_summary(self, problems: Sequence) -> dict:
        """JSON-ready counts describing a pool of problems (for its summary file)."""

    def pack_paths(self, paths: Sequence[np.ndarray | None]) -> dict[str, np.ndarray]:
        """Ragged paths as ``path_points`` (sum m_i, state_dim) + ``path_offsets`` (n+1,);
        ``None`` (unsolved) is an empty path."""

    def unpack_paths(self, path_points: np.ndarray, path_offsets: np.ndarray) -> list:
        """Inverse of :meth:`pack_paths` (empty paths come back as ``None``)."""

    def adapt_params(self, adapt_cfg: Mapping) -> Any:
        """The adaptation parameters from the ``motion.adapt`` config section."""

    def failure_rates(
        self,
        paths: Sequence[np.ndarray | None],
        problems: Sequence,
        pair_problem_ids: np.ndarray,
        pair_primitive_ids: np.ndarray,
        *,
        n_trials: int,
        seed: int,
        stream: str,
        params: Any,
    ) -> tuple[np.ndarray, dict]:
        """Adaptation failure rate of each pair (``paths[pair_primitive_ids[p]]`` adapted to
        ``problems[pair_problem_ids[p]]``) over ``n_trials`` trials.

        Trial random numbers are keyed by (seed, stream, problem id, primitive id, trial).
        Returns ``(rates (n_pairs,), stats)``; ``stats`` holds per-pair arrays
        ``colliding`` (the path collides at the first check), ``endpoint_collisions``,
        ``cap_hits``, ``mean_rounds``, ``mean_checks`` and totals ``n_pairs``,
        ``n_colliding``, ``trials``, ``checks``, ``seconds``, ``trial_seconds``,
        ``n_threads``.
        """

    def adapt_once(
        self,
        path: np.ndarray,
        problem: Any,
        *,
        seed: int,
        stream: str,
        problem_id: int,
        primitive_id: int,
        trial: int,
        params: Any,
    ) -> tuple[bool, np.ndarray, int, int]:
        """One adaptation trial: ``(success, adapted dense path, n_rounds, n_checks)``, the
        trial ``trial`` of the pair in :meth:`failure_rates` with the same seed and stream."""

    def figure_data(self, problem: Any, path: np.ndarray) -> dict:
        """What Figure 2 draws for a library problem and its path: the keyword arguments of
        :func:`primsel.report.motion.plot_problem_figure` (the robot as ``arm``, with
        ``start_q``, ``goal_q`` and ``joint_positions(q) -> (n, k, 2)`` body points).

        Drawing stays in :mod:`primsel.report`, so editing a plot reruns no study job."""


def domain_config(motion_cfg: Mapping, problems: bool = True) -> dict:
    """The part of the ``motion`` config section a domain reads.

    Parameters
    ----------
    motion_cfg : mapping
        The ``motion`` section.
    problems : bool
        Include ``problems`` (obstacle distribution, feature grid): needed to sample
        problems, compute features and draw Figure 2, not to plan or adapt.

    Returns
    -------
    dict
        ``domain`` (the name), the domain's own section, and ``problems`` if asked.
    """
    name = motion_cfg.get("domain", DEFAULT_DOMAIN)
    if name not in DOMAIN_SECTIONS:
        raise ValueError(f"unknown motion domain {name!r}; known: {', '.join(DOMAIN_SECTIONS)}")
    section = DOMAIN_SECTIONS[name]
    out = {"domain": name, section: dict(motion_cfg.get(section) or {})}
    if problems:
        out["problems"] = dict(motion_cfg["problems"])
    return out


def make_domain(cfg: Mapping | None = None) -> MotionDomain:
    """The domain named by ``cfg["domain"]`` (default ``planar_arm``), built from ``cfg``.

    Parameters
    ----------
    cfg : mapping, optional
        The ``motion`` config section, or :func:`domain_config` of it. Without
        ``problems`` the domain can plan, verify and adapt but not sample problems or
        compute features. None: the default arm without problem settings.

    Returns
    -------
    MotionDomain
    """
    cfg = {} if cfg is None else cfg
    name = cfg.get("domain", DEFAULT_DOMAIN)
    if name == "planar_arm":
        from primsel.motion.planar_arm import PlanarArmDomain

        return PlanarArmDomain.from_config(cfg)
    if name == "point_disc":
        from primsel.motion.point_robot import PointDiscDomain

        return PointDiscDomain.from_config(cfg)
    raise ValueError(f"unknown motion domain {name!r}; known: {', '.join(DOMAIN_SECTIONS)}")


def as_domain(obj: Any = None) -> MotionDomain:
    """A domain from a domain, an :class:`~primsel.motion.arm.Arm` or None.

    For callers written against the arm: an ``Arm`` becomes the planar-arm domain of that
    arm (no problem settings), None the default arm's.

    Parameters
    ----------
    obj : MotionDomain, Arm or None

    Returns
    -------
    MotionDomain
    """
    if isinstance(obj, MotionDomain):
        return obj
    from primsel.motion.planar_arm import PlanarArmDomain

    return PlanarArmDomain.for_arm(obj)
