"""The seam between the motion study and its robot: the domain interface and its registry.

The study pipeline (problems -> plan -> library -> costs -> ``data.npz``, in
:mod:`primsel.motion.study` and :mod:`primsel.motion.planning`) and the online pipeline
(:mod:`primsel.online`) talk to a :class:`MotionDomain` only: it samples keyed
problems, computes their feature vectors, plans with OMPL through the domain's state space
and checkers, verifies paths, adapts primitives (failure rates of (problem, primitive)
pairs; one trial), packs problems and paths for ``.npz`` files and supplies what Figure 2
draws.

Domains (``motion.domain`` in the config; :func:`make_domain`):

``planar_arm``
    The paper's 4-link planar arm among discs (:mod:`primsel.motion.planar_arm`);
    parameters under ``motion.arm``.
``point_disc``
    A point robot in the plane among the same discs (:mod:`primsel.motion.point_robot`),
    the smallest second domain; parameters under ``motion.point_disc``.
``panda_mbm``
    The Franka Emika Panda on one of MotionBenchMaker's scenarios
    (:mod:`primsel.motion.panda.domain`); parameters (scenario, split, feature grid) under
    ``motion.panda``.

The disc domains also read ``motion.problems`` (obstacle distribution and feature grid)
when they have to sample problems or compute features. The implementations do not import this
module: they satisfy the protocol structurally, so the registry can import them.

Beyond the protocol, the planar-arm domain carries the paper's compiled arm (its ``arm``,
returned by :func:`primsel.motion.planar_arm.arm_of`). The arm-only parts need it: the
collision-count selectors (Lightning, the full scan) and the adaptation diagnostics.
:data:`ARM_DOMAINS` names the domains that have it, so the workflow can leave those
parts out for the others without building a domain.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

from primsel.motion.planning import PlanningSpace

#: The domain of a config without ``motion.domain``: the paper's arm.
DEFAULT_DOMAIN = "planar_arm"

#: Registered domains: name -> the config section (under ``motion``) of its parameters.
DOMAIN_SECTIONS = {"planar_arm": "arm", "point_disc": "point_disc", "panda_mbm": "panda"}

#: Domains whose problems are drawn from ``motion.problems`` (the others bring their own).
DISC_DOMAINS = ("planar_arm", "point_disc")

#: Domains whose robot is the paper's compiled arm (the arm-only parts need one).
ARM_DOMAINS = ("planar_arm",)

#: Domains whose collisions the collision-count selectors (Lightning, the full scan) count:
#: the arm's compiled count, or the domain's own ``invalid_state_counter``.
COUNT_DOMAINS = ("planar_arm", "panda_mbm")

#: The ``motion.adapt`` keys each domain's :meth:`MotionDomain.adapt_params` reads; a
#: motion sweep may vary only these (besides ``n_trials`` and ``edges_per_problem``).
ADAPT_KEYS = {
    "planar_arm": (
        "resolution",
        "sigma_deg",
        "taper",
        "merge_gap",
        "max_rounds",
        "length_cap",
        "time_limit_s",
    ),
    "point_disc": ("resolution", "max_rounds", "length_cap"),
    "panda_mbm": (
        "resolution",
        "sigma_deg",
        "taper",
        "merge_gap",
        "max_rounds",
        "length_cap",
        "time_limit_s",
    ),
}


@runtime_checkable
class MotionDomain(PlanningSpace, Protocol):
    """A robot and its problems, as the motion study uses them.

    Besides the planning space (:class:`~primsel.motion.planning.PlanningSpace`:
    ``state_dim``, ``endpoints(problem)``, ``state_bounds()``, ``checkers(problem,
    resolution)``, ``path_is_valid(path, problem, resolution)``), a domain provides the
    members below. Problems are opaque to the study: it only passes them back to the
    domain. Paths are float64 waypoint arrays (m, state_dim) from start to goal.
    """

    #: registry name (``motion.domain``)
    name: str

    def sample(self, seed: int, stream: str, problem_id: int) -> Any:
        """Problem ``problem_id`` of stream ``stream`` (a pool name) under ``seed``.

        Determined by (seed, stream, problem_id) alone, whichever job draws it.

        Parameters
        ----------
        seed : int
            The study's seed.
        stream : str
            The pool (``"library"``, ``"train"``, ``"test"``) or another stream name.
        problem_id : int
            The problem's id in the stream.

        Returns
        -------
        object
            The problem.
        """

    def sample_many(self, seed: int, stream: str, problem_ids: Sequence[int]) -> list:
        """``[sample(seed, stream, i) for i in problem_ids]``.

        Parameters
        ----------
        seed : int
            The study's seed.
        stream : str
            The stream name.
        problem_ids : sequence of int
            The ids to draw.

        Returns
        -------
        list
            The problems, in the order of ``problem_ids``.
        """

    def feature_grid(self) -> np.ndarray:
        """The points (d, 2) behind the feature vector (stored as ``grid``)."""

    def features(self, problems: Sequence) -> np.ndarray:
        """Feature vectors of ``problems``.

        Parameters
        ----------
        problems : sequence
            Problems of this domain.

        Returns
        -------
        numpy.ndarray
            (n_problems, d) float64.
        """

    def empty_problem(self) -> Any:
        """A problem without obstacles (what a warm-up plans or adapts in, untimed)."""

    def pack_problems(self, problems: Sequence) -> dict[str, np.ndarray]:
        """Problems as arrays whose first axis is the problem.

        Parameters
        ----------
        problems : sequence
            Problems of this domain.

        Returns
        -------
        dict of numpy.ndarray
            Name -> (n_problems, ...) array; ``n_rejected`` (n,), the sampler's redraw
            counts, is bookkeeping that ``data.npz`` leaves out.
        """

    def unpack_problems(self, packed: Mapping[str, np.ndarray]) -> list:
        """Inverse of :meth:`pack_problems`.

        Parameters
        ----------
        packed : mapping
            At least the arrays of :meth:`pack_problems` (other keys are ignored;
            ``n_rejected`` may be missing).

        Returns
        -------
        list
            The problems.
        """

    def problem_summary(self, problems: Sequence) -> dict:
        """JSON-ready counts describing a pool of problems (for its summary file).

        Parameters
        ----------
        problems : sequence
            Problems of this domain.

        Returns
        -------
        dict
            Name -> int.
        """

    def pack_paths(self, paths: Sequence[np.ndarray | None]) -> dict[str, np.ndarray]:
        """Ragged paths as two arrays.

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            Waypoint paths (m_i, state_dim); None (unsolved) is stored as an empty path.

        Returns
        -------
        dict of numpy.ndarray
            ``path_points`` (sum m_i, state_dim) and ``path_offsets`` (n+1,).
        """

    def unpack_paths(self, path_points: np.ndarray, path_offsets: np.ndarray) -> list:
        """Inverse of :meth:`pack_paths`.

        Parameters
        ----------
        path_points, path_offsets : numpy.ndarray
            The packed paths.

        Returns
        -------
        list of numpy.ndarray or None
            The paths; empty ones come back as None.
        """

    def adapt_params(self, adapt_cfg: Mapping | None = None) -> Any:
        """The adaptation parameters of a ``motion.adapt`` config section.

        Parameters
        ----------
        adapt_cfg : mapping, optional
            The section (the domain reads its keys of :data:`ADAPT_KEYS`); None: the
            domain's defaults.

        Returns
        -------
        object
            What :meth:`failure_rates` and :meth:`adapt_once` take as ``params``; its
            ``resolution`` is e, the resolution of the adaptation's checks (planning and
            path verification need not sample at e: the arm's are certified).
        """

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
        """Adaptation failure rate of each pair over ``n_trials`` trials.

        Pair p adapts ``paths[pair_primitive_ids[p]]`` to
        ``problems[pair_problem_ids[p]]``; trial random numbers are keyed by (seed,
        stream, problem id, primitive id, trial), so shards and cores never change a rate.

        Parameters
        ----------
        paths : sequence of numpy.ndarray or None
            The library's paths (primitive ids index them; a path in a pair is not None).
        problems : sequence
            The problems (problem ids index them).
        pair_problem_ids, pair_primitive_ids : numpy.ndarray
            (n_pairs,) int ids of the pairs.
        n_trials : int
            Trials per pair, >= 1.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        params : object
            :meth:`adapt_params` of the ``motion.adapt`` section.

        Returns
        -------
        rates : numpy.ndarray
            (n_pairs,) failure rates in [0, 1].
        stats : dict
            Per-pair arrays ``colliding`` (the path collides at the first check),
            ``endpoint_collisions``, ``cap_hits``, ``mean_rounds``, ``mean_checks`` and
            totals ``n_pairs``, ``n_colliding``, ``trials``, ``checks``, ``seconds``,
            ``trial_seconds``, ``n_threads``.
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
        """One adaptation trial: trial ``trial`` of the pair in :meth:`failure_rates` with
        the same seed and stream.

        Parameters
        ----------
        path : numpy.ndarray
            Waypoint path (m, state_dim).
        problem : object
            The problem to adapt it to.
        seed : int
            Seed of the random numbers.
        stream : str
            Name of the random stream.
        problem_id, primitive_id, trial : int
            The ids that key the trial's random numbers.
        params : object
            :meth:`adapt_params` of the ``motion.adapt`` section.

        Returns
        -------
        success : bool
            Whether the adapted path is collision-free by the adaptation's checks (at
            resolution e for the arm; :meth:`path_is_valid` decides whether it is a
            solution).
        adapted_path : numpy.ndarray
            The final dense path (m', state_dim).
        n_rounds : int
            Rounds performed.
        n_checks : int
            Collision checks performed.
        """

    def figure_data(self, problem: Any, path: np.ndarray) -> dict:
        """What Figure 2 draws for a library problem and its path.

        Drawing stays in :mod:`primsel.report`, so editing a plot reruns no study job.

        Parameters
        ----------
        problem : object
            A library problem.
        path : numpy.ndarray
            Its path (m, state_dim).

        Returns
        -------
        dict
            The keyword arguments of :func:`primsel.report.motion.plot_problem_figure`:
            the robot as ``arm`` (with ``start_q``, ``goal_q`` and ``joint_positions(q) ->
            (n, k, 2)`` body points), ``centres``, ``radii``, ``path``, ``grid``,
            ``feats``, ``box``.
        """


def domain_config(motion_cfg: Mapping, problems: bool = True) -> dict:
    """The part of the ``motion`` config section a domain reads.

    Parameters
    ----------
    motion_cfg : mapping
        The ``motion`` section.
    problems : bool
        Include ``problems`` (obstacle distribution, feature grid) for a disc domain:
        needed to sample problems, compute features and draw Figure 2, not to plan or
        adapt.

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
    if problems and name in DISC_DOMAINS:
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
        The domain.
    """
    cfg = {} if cfg is None else cfg
    name = cfg.get("domain", DEFAULT_DOMAIN)
    if name == "planar_arm":
        from primsel.motion.planar_arm import PlanarArmDomain

        return PlanarArmDomain.from_config(cfg)
    if name == "point_disc":
        from primsel.motion.point_robot import PointDiscDomain

        return PointDiscDomain.from_config(cfg)
    if name == "panda_mbm":
        from primsel.motion.panda.domain import PandaDomain

        return PandaDomain.from_config(cfg)
    raise ValueError(f"unknown motion domain {name!r}; known: {', '.join(DOMAIN_SECTIONS)}")
