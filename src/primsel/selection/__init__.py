"""The primitive selectors of paper section III, by name.

``LEARNERS`` holds the paper's eight learners (Tables I-III); :mod:`primsel.selection.registry`
lists them with the selectors that are not from the paper.

The names below are imported on first use (PEP 562): reading the registry, as the
workflow does when it parses its rules, loads no learner and not SciPy. The imports under
``TYPE_CHECKING`` are what the names resolve to; type checkers and the workflow's code
tracking (:mod:`primsel.codebase`, which reads import statements) see them as written.
"""

from __future__ import annotations

import importlib
from functools import cache
from typing import TYPE_CHECKING

from primsel.selection.registry import PAPER_LEARNERS, make_selector, selector_class

if TYPE_CHECKING:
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
    from primsel.selection.simple import EuclideanSelector, RandomSelector

#: Each lazily imported name and its module.
_LAZY = {
    **dict.fromkeys(
        (
            "GlobalMetricSelector",
            "LocalMetricSelector",
            "PrimitiveSelector",
            "psd_factor",
            "psd_project",
        ),
        "primsel.selection.base",
    ),
    **dict.fromkeys(
        ("CovarianceLocalSelector", "KISSMEGlobalSelector", "KISSMELocalSelector"),
        "primsel.selection.covariance",
    ),
    "DirectGlobalSelector": "primsel.selection.direct",
    "LMNNGlobalSelector": "primsel.selection.lmnn",
    "LMNNLocalSelector": "primsel.selection.lmnn",
    "choose": "primsel.selection.model_selection",
    "EuclideanSelector": "primsel.selection.simple",
    "RandomSelector": "primsel.selection.simple",
}


@cache
def _paper_learners() -> dict[str, type[PrimitiveSelector]]:
    return {name: selector_class(name) for name in PAPER_LEARNERS}


def __getattr__(name: str):
    if name == "LEARNERS":
        value = _paper_learners()
    elif name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # later lookups do not come here
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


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
    learners = _paper_learners()
    try:
        cls = learners[name]
    except KeyError:
        raise ValueError(f"unknown learner {name!r}; allowed: {sorted(learners)}") from None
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
    from primsel.selection.base import PrimitiveSelector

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
