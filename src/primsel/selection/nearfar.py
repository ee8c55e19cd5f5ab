"""The near/far split of training edges (paper III.D).

A training point x is *near* primitive p_j when the edge (x, p_j) exists and its
cost is within a factor (1 + eps) of the point's best cost among its edges; it
is *far* from p_j when the edge exists and its cost is larger.  Points with no
edge at all are neither near nor far of any primitive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class NearFarSplit:
    """Boolean (n, k) masks: ``near[i, j]`` iff x_i is in T_j, ``far[i, j]`` iff in T-bar_j."""

    near: np.ndarray
    far: np.ndarray
    eps: float

    def __post_init__(self) -> None:
        if self.near.shape != self.far.shape or self.near.ndim != 2:
            raise ValueError(
                f"near and far must be (n, k) masks of one shape, got {self.near.shape} "
                f"and {self.far.shape}"
            )
        if np.any(self.near & self.far):
            raise ValueError("an edge cannot be both near and far")

    @property
    def n_near(self) -> np.ndarray:
        """|T_j| per primitive."""
        return self.near.sum(axis=0)

    @property
    def n_far(self) -> np.ndarray:
        """|T-bar_j| per primitive."""
        return self.far.sum(axis=0)

    def summary(self) -> dict:
        """Counts a log or a report wants: edges, near/far per primitive, degenerate primitives."""
        n_near, n_far = self.n_near, self.n_far
        return {
            "eps": float(self.eps),
            "n_points": int(self.near.shape[0]),
            "n_primitives": int(self.near.shape[1]),
            "n_edges": int(self.near.sum() + self.far.sum()),
            "n_near_edges": int(n_near.sum()),
            "n_far_edges": int(n_far.sum()),
            "n_points_without_edges": int((~(self.near | self.far)).all(axis=1).sum()),
            "n_primitives_without_near": int((n_near == 0).sum()),
            "n_primitives_without_far": int((n_far == 0).sum()),
            "near_per_primitive": n_near.tolist(),
            "far_per_primitive": n_far.tolist(),
        }

    def save(self, path) -> None:
        """Save the masks and ``eps`` to an ``.npz`` file (atomically).

        Parameters
        ----------
        path : str or path-like
            Target ``.npz`` file.
        """
        from primsel.io import save_npz

        save_npz(path, near=self.near, far=self.far, eps=np.float64(self.eps))

    @classmethod
    def load(cls, path) -> NearFarSplit:
        """Load a split written by :meth:`save`.

        Parameters
        ----------
        path : str or path-like
            An ``.npz`` file with ``near``, ``far`` and ``eps``.

        Returns
        -------
        NearFarSplit
        """
        with np.load(path) as z:
            return cls(near=z["near"].astype(bool), far=z["far"].astype(bool), eps=float(z["eps"]))


def best_costs(cost: np.ndarray) -> np.ndarray:
    """c*(x): each point's best cost among its edges (NaN where a point has no edge).

    Parameters
    ----------
    cost : (n, k) array_like
        Costs, NaN where the edge is missing.

    Returns
    -------
    (n,) float ndarray
        Row-wise minimum over the non-NaN costs; NaN for an all-NaN row.
    """
    cost = np.asarray(cost, dtype=float)
    has_edge = ~np.isnan(cost).all(axis=1)
    best = np.full(cost.shape[0], np.nan)
    best[has_edge] = np.nanmin(cost[has_edge], axis=1)
    return best


def near_far_split(cost: np.ndarray, eps: float = 0.1) -> NearFarSplit:
    """Split the edges of an (n, k) cost matrix (NaN = no edge) into near and far.

    near: z <= (1 + eps) * c*(x); far: z > (1 + eps) * c*(x); both only where an edge exists.

    Parameters
    ----------
    cost : (n, k) array_like
        Non-negative adaptation costs, NaN where the edge is not in the training set.
    eps : float
        Relative tolerance, >= 0.

    Returns
    -------
    NearFarSplit
        Disjoint (n, k) boolean masks ``near`` and ``far`` and ``eps``.

    Raises
    ------
    ValueError
        If ``cost`` is not 2-D, ``eps`` is negative (or NaN) or a cost is negative.
    """
    cost = np.asarray(cost, dtype=float)
    if cost.ndim != 2:
        raise ValueError(f"cost must be an (n_points, n_primitives) matrix, got shape {cost.shape}")
    if not eps >= 0:
        raise ValueError(f"eps must be >= 0, got {eps}")
    if np.any(cost[~np.isnan(cost)] < 0):
        raise ValueError("adaptation costs must be non-negative")
    has = ~np.isnan(cost)
    threshold = (1.0 + eps) * best_costs(cost)[:, None]
    with np.errstate(invalid="ignore"):
        near = has & (cost <= threshold)
    far = has & ~near
    return NearFarSplit(near=near, far=far, eps=float(eps))
