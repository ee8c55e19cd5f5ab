"""The eight primitive selectors of the paper, by name."""

from primsel.learners.base import (
    GlobalMetricSelector,
    LocalMetricSelector,
    PrimitiveSelector,
    psd_factor,
    psd_project,
)
from primsel.learners.covariance import (
    CovarianceLocalSelector,
    KISSMEGlobalSelector,
    KISSMELocalSelector,
)
from primsel.learners.direct import DirectGlobalSelector
from primsel.learners.lmnn import LMNNGlobalSelector, LMNNLocalSelector
from primsel.learners.simple import EuclideanSelector, RandomSelector

LEARNERS: dict[str, type[PrimitiveSelector]] = {
    cls.name: cls
    for cls in (
        RandomSelector,
        EuclideanSelector,
        DirectGlobalSelector,
        CovarianceLocalSelector,
        KISSMEGlobalSelector,
        KISSMELocalSelector,
        LMNNGlobalSelector,
        LMNNLocalSelector,
    )
}


def make_learner(name: str, **params) -> PrimitiveSelector:
    """Construct a selector by its name (``random``, ``euclidean``, ``direct_global``, ...)."""
    try:
        cls = LEARNERS[name]
    except KeyError:
        raise ValueError(f"unknown learner {name!r}; allowed: {sorted(LEARNERS)}") from None
    return cls(**params)


def load_learner(path) -> PrimitiveSelector:
    """Load any selector saved with ``save``."""
    return PrimitiveSelector.load(path)


__all__ = [
    "LEARNERS",
    "PrimitiveSelector",
    "GlobalMetricSelector",
    "LocalMetricSelector",
    "make_learner",
    "load_learner",
    "psd_project",
    "psd_factor",
]
