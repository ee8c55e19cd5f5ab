"""The paper's simplest rows: random selection and the Euclidean metric."""

from __future__ import annotations

import numpy as np

from primsel.seeding import rng
from primsel.selection.base import GlobalMetricSelector, PrimitiveSelector


class RandomSelector(PrimitiveSelector):
    """Selects a primitive uniformly at random (seeded; the paper's 'Random' row).

    The draw for a query set depends on ``random_state`` and the number of queries
    only, so repeated calls give the same selection.
    """

    name = "random"
    kind = "none"

    def __init__(self, random_state: int = 0):
        self.random_state = random_state

    def _fit(self, P, X, cost, split) -> None:
        pass

    def _distances(self, X) -> np.ndarray:
        return rng(self.random_state, "random-selector", X.shape[0]).random(
            (X.shape[0], self.n_primitives_)
        )


class EuclideanSelector(GlobalMetricSelector):
    """M = I: nearest primitive in raw feature space."""

    name = "euclidean"

    def __init__(self):
        pass

    def _fit(self, P, X, cost, split) -> None:
        self._set_metric(np.eye(P.shape[1]))
