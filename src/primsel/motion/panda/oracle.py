"""The Panda's collision check in plain numpy, written apart from the compiled one.

The tests' oracle and the trial loop's numpy reference check
(:attr:`primsel.motion.adaptation.seam.LoopRobot.oracle_collisions`): homogeneous 4 x 4
transforms chained over a batch of configurations, every sphere against every obstacle
and every sphere pair of the enabled link pairs at once (no bounding spheres, no early
exit), from the :class:`~primsel.motion.panda.robot.PandaModel` and the
:class:`~primsel.motion.panda.scenes.PandaProblem` directly. The decisions are the compiled
check's (:mod:`primsel.motion.panda.checks`) up to rounding at exact contact.
"""

from __future__ import annotations

import numpy as np

from primsel.motion.panda.robot import PandaModel
from primsel.motion.panda.scenes import PandaProblem, obstacle_distances


def _axis_rotations(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(p, 4, 4) homogeneous rotations about unit ``axis`` by ``angles`` (p,)."""
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s = np.sin(angles)[:, None, None]
    c = np.cos(angles)[:, None, None]
    T = np.zeros((angles.shape[0], 4, 4))
    T[:, :3, :3] = np.eye(3) + s * K + (1.0 - c) * (K @ K)
    T[:, 3, 3] = 1.0
    return T


def frame_transforms(model: PandaModel, Q: np.ndarray) -> np.ndarray:
    """World transforms (p, n + 1, 4, 4) of the base and the n joint frames at Q (p, n)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=np.float64))
    p, n = Q.shape
    T = np.empty((p, n + 1, 4, 4))
    T[:, 0] = np.eye(4)
    for j in range(n):
        T[:, j + 1] = (
            T[:, j] @ model.joint_origin[j] @ _axis_rotations(model.joint_axis[j], Q[:, j])
        )
    return T


def sphere_centres_np(model: PandaModel, Q: np.ndarray) -> np.ndarray:
    """World centres (p, S, 3) of the spheres at configurations Q (p, n)."""
    T = frame_transforms(model, Q)[:, model.sphere_frame]  # (p, S, 4, 4)
    local = np.concatenate([model.sphere_centre, np.ones((model.sphere_centre.shape[0], 1))], 1)
    return np.einsum("psij,sj->psi", T, local)[..., :3]


def obstacle_gaps(model: PandaModel, problem: PandaProblem, X: np.ndarray) -> np.ndarray:
    """(p, S, B + C): distance from each sphere to each box, then capsule, minus radii."""
    return obstacle_distances(problem, X) - model.sphere_radius[None, :, None]


def self_sphere_pairs(model: PandaModel) -> tuple[np.ndarray, np.ndarray]:
    """The sphere index pairs (i, j) of the enabled link pairs, each (Q,)."""
    same = model.sphere_link[:, None] == model.self_pairs[:, 0][None, :]
    other = model.sphere_link[:, None] == model.self_pairs[:, 1][None, :]
    enabled = same.astype(int) @ other.T.astype(int)  # (S, S): pairs of listed link pairs
    i, j = np.nonzero(enabled)
    return i, j


def self_gaps(model: PandaModel, X: np.ndarray) -> np.ndarray:
    """(p, Q): centre distance minus both radii for every enabled sphere pair."""
    i, j = self_sphere_pairs(model)
    dist = np.linalg.norm(X[:, i] - X[:, j], axis=-1)
    return dist - model.sphere_radius[i] - model.sphere_radius[j]


def clearance_np(model: PandaModel, problem: PandaProblem, Q: np.ndarray) -> np.ndarray:
    """(p,): the smallest obstacle or self gap of each configuration (<= 0: contact).

    Joint limits are not included (:func:`collisions_np` adds them).
    """
    X = sphere_centres_np(model, Q)
    gaps = [obstacle_gaps(model, problem, X).reshape(X.shape[0], -1), self_gaps(model, X)]
    return np.min(np.concatenate(gaps, axis=1), axis=1, initial=np.inf)


def collisions_np(model: PandaModel, problem: PandaProblem, Q: np.ndarray) -> np.ndarray:
    """bool (p,): configuration i of Q (p, n) is outside the limits or in contact.

    Parameters
    ----------
    model : PandaModel
    problem : PandaProblem
    Q : numpy.ndarray
        (p, n) configurations.

    Returns
    -------
    numpy.ndarray
    """
    Q = np.atleast_2d(np.asarray(Q, dtype=np.float64))
    outside = np.any((Q < model.lower) | (Q > model.upper), axis=1)
    return outside | (clearance_np(model, problem, Q) <= 0.0)


__all__ = [
    "clearance_np",
    "collisions_np",
    "frame_transforms",
    "obstacle_gaps",
    "self_gaps",
    "self_sphere_pairs",
    "sphere_centres_np",
]
