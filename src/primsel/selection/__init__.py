"""The primitive selectors of paper section III, by name.

``LEARNERS`` holds the paper's eight learners (Tables I-III); :mod:`primsel.selection.registry`
lists them with the selectors that are not from the paper.
"""

from primsel.selection.base import (
    GlobalMetricSelector,
    LocalMetricSelector,
    PrimitiveSelector,
    psd_factor,
    psd_project,
)
from primsel.selection.covariance import (
    CovarianceLocalSelector,
    KISSMEGlobalSelector,
    KISSMELocalSelector,
)
from primsel.selection.direct import DirectGlobalSelector
from primsel.selection.lmnn import LMNNGlobalSelector, LMNNLocalSelector
from primsel.selection.model_selection import choose
from primsel.selection.registry import PAPER_LEARNERS, make_selector, selector_class
from primsel.selection.simple import EuclideanSelector, RandomSelector

LEARNERS: dict[str, type[PrimitiveSelector]] = {
    name: selector_class(name) for name in PAPER_LEARNERS
}


def make_learner(name: str, **params) -> PrimitiveSelector:
    """Construct one of the paper's learners by name (``random``, ``euclidean``, ...).

    Parameters
    ----------
    name : str
        One of :data:`LEARNERS` (the paper's eight; use
        :func:`~primsel.selection.registry.make_selector` for the others).
    **params
        Constructor parameters of the learner.

    Returns
    -------
    PrimitiveSelector
        An unfitted learner.

    Raises
    ------
    ValueError
        If ``name`` is not one of the paper's learners.
    """
    try:
        cls = LEARNERS[name]
    except KeyError:
        raise ValueError(f"unknown learner {name!r}; allowed: {sorted(LEARNERS)}") from None
    return cls(**params)


def load_learner(path) -> PrimitiveSelector:
    """Load any selector saved with ``save``.

    Parameters
    ----------
    path : str or path-like
        An ``.npz`` file written by :meth:`PrimitiveSelector.save`.

    Returns
    -------
    PrimitiveSelector
        The fitted selector, of the class named in the file.
    """
    return PrimitiveSelector.load(path)


__all__ = [
    "LEARNERS",
    "CovarianceLocalSelector",
    "DirectGlobalSelector",
    "EuclideanSelector",
    "GlobalMetricSelector",
    "KISSMEGlobalSelector",
    "KISSMELocalSelector",
    "LMNNGlobalSelector",
    "LMNNLocalSelector",
    "LocalMetricSelector",
    "PrimitiveSelector",
    "RandomSelector",
    "choose",
    "load_learner",
    "make_learner",
    "make_selector",
    "psd_factor",
    "psd_project",
]
