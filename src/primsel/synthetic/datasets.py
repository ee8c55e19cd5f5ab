"""The synthetic datasets of paper V.A (Basic, High Warp, Noisy and the Table II ablations).

k primitives and N points are drawn uniformly in [0, 1]^dim and warped component-wise by
a power alpha (eq. 18); Noisy appends irrelevant U[0, 1] dimensions (eq. 19) to
primitives and points.  adaptcost(x, p) is the Euclidean distance of the *unwarped*
points, so the best primitive of a point is its nearest primitive before the warp.

Common random numbers: the raw draws depend on (seed, role) only, so Basic and High Warp
of one seed share their raw points, x10 extends the baseline's training points, and the
5% edge subset is contained in the 20% one.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.spatial.distance import cdist

from primsel.seeding import rng


@dataclass(frozen=True)
class SyntheticSpec:
    """Parameters of one synthetic dataset (paper defaults: Table I 'Basic')."""

    n_primitives: int = 10
    dim: int = 10
    alpha: float = 2.0
    noise_dims: int = 0
    n_train: int = 1000
    n_test: int = 100
    edge_fraction: float = 1.0

    def __post_init__(self) -> None:
        for name in ("n_primitives", "dim", "n_train", "n_test"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.noise_dims < 0:
            raise ValueError(f"noise_dims must be >= 0, got {self.noise_dims}")
        if not self.alpha > 0:
            raise ValueError(f"alpha must be > 0, got {self.alpha}")
        if not 0 < self.edge_fraction <= 1:
            raise ValueError(f"edge_fraction must be in (0, 1], got {self.edge_fraction}")

    def to_dict(self) -> dict:
        """The fields as a plain dict (``SyntheticSpec(**spec.to_dict()) == spec``)."""
        return asdict(self)


def warp(raw: np.ndarray, alpha: float) -> np.ndarray:
    """f(x) = [x_1^alpha, ..., x_dim^alpha] (eq. 18).

    Parameters
    ----------
    raw : (n, dim) ndarray
        Unwarped points in [0, 1]^dim.
    alpha : float
        Warp exponent, > 0.

    Returns
    -------
    (n, dim) ndarray
        ``raw ** alpha``, still in [0, 1]^dim.
    """
    return np.power(raw, alpha)


def adaptation_cost(points_raw: np.ndarray, primitives_raw: np.ndarray) -> np.ndarray:
    """(n, k) proxy adaptation cost: Euclidean distance in the unwarped space.

    Parameters
    ----------
    points_raw : (n, dim) ndarray
        Unwarped problem points (no noise dimensions).
    primitives_raw : (k, dim) ndarray
        Unwarped primitives.

    Returns
    -------
    (n, k) float ndarray
        ||x_i - p_j||_2, complete (no NaN).
    """
    return cdist(points_raw, primitives_raw)


def keep_edges_mask(n: int, k: int, fraction: float, seed: int) -> np.ndarray:
    """(n, k) mask keeping exactly round(fraction * n * k) edges, chosen uniformly.

    The edges are the first entries of one seeded permutation, so a smaller fraction's
    edges are a subset of a larger one's.

    Parameters
    ----------
    n, k : int
        Number of points and of primitives.
    fraction : float
        Fraction of the n * k edges to keep; all of them at 1 or above.
    seed : int
        Replicate seed (the permutation depends on ``seed``, ``n`` and ``k`` only).

    Returns
    -------
    (n, k) bool ndarray
        True for a kept edge.
    """
    n_keep = int(round(fraction * n * k))
    if fraction >= 1.0 or n_keep >= n * k:
        return np.ones((n, k), dtype=bool)
    order = rng(seed, "synthetic", "edges", n, k).permutation(n * k)
    mask = np.zeros(n * k, dtype=bool)
    mask[order[:n_keep]] = True
    return mask.reshape(n, k)


def make_synthetic(spec: SyntheticSpec, seed: int) -> dict[str, np.ndarray]:
    """Arrays of one dataset replicate (the layout of ``data.npz``).

    primitives_raw (k, dim), primitives (k, dim + noise_dims), train_raw, train_X,
    train_cost (n_train, k; NaN for dropped edges), train_cost_full (complete),
    test_raw, test_X, test_cost (n_test, k; always complete).

    Parameters
    ----------
    spec : SyntheticSpec
        The dataset's parameters.
    seed : int
        Replicate seed; the raw draws depend on (seed, role) only (module doc).

    Returns
    -------
    dict of str to ndarray
        The arrays above: ``*_raw`` of shape (., dim) in [0, 1], features of shape
        (., dim + noise_dims), costs (., k) as Euclidean distances of the raw points.
    """
    k, dim = spec.n_primitives, spec.dim

    def draw(role: str, n: int) -> tuple[np.ndarray, np.ndarray]:
        raw = rng(seed, "synthetic", role).random((n, dim))
        noise = rng(seed, "synthetic", f"noise-{role}").random((n, spec.noise_dims))
        return raw, np.hstack([warp(raw, spec.alpha), noise])

    prim_raw, prim = draw("primitives", k)
    train_raw, train_X = draw("train", spec.n_train)
    test_raw, test_X = draw("test", spec.n_test)
    train_full = adaptation_cost(train_raw, prim_raw)
    keep = keep_edges_mask(spec.n_train, k, spec.edge_fraction, seed)
    return {
        "primitives_raw": prim_raw,
        "primitives": prim,
        "train_raw": train_raw,
        "train_X": train_X,
        "train_cost": np.where(keep, train_full, np.nan),
        "train_cost_full": train_full,
        "test_raw": test_raw,
        "test_X": test_X,
        "test_cost": adaptation_cost(test_raw, prim_raw),
    }
