"""Every selector's name, label, origin and home module, in one table.

The paper's eight learners (Tables I-III) come first, in the paper's row order; the
selectors that are not from the paper follow and are marked ``in_paper=False``. Everything
that needs a selector's name derives it from here: the config schema's list of learners
(a test asserts they are equal), the workflow's code tracking (a learner's jobs depend on
the files of its module), the table labels and row order.

The table names classes by dotted path and imports nothing, so any module may read it
without pulling in a learner; :func:`selector_class` imports the one asked for.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class SelectorEntry:
    """One selector: how tables name it and where its class lives.

    ``inputs`` is ``"features"`` for :class:`~primsel.selection.base.PrimitiveSelector`
    subclasses (fit on problem features and costs, saved with ``save``) and ``"geometry"``
    for the collision-count selectors, which read stored paths and obstacles instead.
    """

    name: str
    label: str
    module: str
    cls: str
    in_paper: bool
    inputs: str = "features"


SELECTORS: dict[str, SelectorEntry] = {
    e.name: e
    for e in (
        SelectorEntry("random", "Random", "primsel.selection.simple", "RandomSelector", True),
        SelectorEntry(
            "euclidean", "Euclidean", "primsel.selection.simple", "EuclideanSelector", True
        ),
        SelectorEntry(
            "direct_global",
            "Direct learning (global)",
            "primsel.selection.direct",
            "DirectGlobalSelector",
            True,
        ),
        SelectorEntry(
            "covariance_local",
            "Covariance local",
            "primsel.selection.covariance",
            "CovarianceLocalSelector",
            True,
        ),
        SelectorEntry(
            "kissme_global",
            "KISSME global",
            "primsel.selection.covariance",
            "KISSMEGlobalSelector",
            True,
        ),
        SelectorEntry(
            "kissme_local",
            "KISSME local",
            "primsel.selection.covariance",
            "KISSMELocalSelector",
            True,
        ),
        SelectorEntry(
            "lmnn_global", "LMNN global", "primsel.selection.lmnn", "LMNNGlobalSelector", True
        ),
        SelectorEntry(
            "lmnn_local", "LMNN local", "primsel.selection.lmnn", "LMNNLocalSelector", True
        ),
        SelectorEntry(
            "nca_global",
            "NCA (scikit-learn), global",
            "primsel.selection.nca",
            "NCASelector",
            False,
        ),
        SelectorEntry(
            "constant",
            "Constant (lowest mean training cost)",
            "primsel.selection.cost_predictors",
            "ConstantSelector",
            False,
        ),
        SelectorEntry(
            "cost_ridge",
            "Ridge cost per primitive",
            "primsel.selection.cost_predictors",
            "RidgeCostSelector",
            False,
        ),
        SelectorEntry(
            "cost_boosted",
            "Boosted trees cost per primitive",
            "primsel.selection.cost_predictors",
            "BoostedCostSelector",
            False,
        ),
        SelectorEntry(
            "cost_pairwise",
            "Boosted trees cost over (problem, primitive) pairs",
            "primsel.selection.cost_predictors",
            "PairwiseCostSelector",
            False,
        ),
        SelectorEntry(
            "lightning",
            "Lightning-style (random candidates)",
            "primsel.selection.collision_count",
            "LightningSelector",
            False,
            "geometry",
        ),
        SelectorEntry(
            "fullscan",
            "Full scan (fewest invalid states)",
            "primsel.selection.collision_count",
            "FullScanSelector",
            False,
            "geometry",
        ),
    )
}

#: The paper's eight learners, in its row order.
PAPER_LEARNERS: tuple[str, ...] = tuple(n for n, e in SELECTORS.items() if e.in_paper)

#: The selectors that predict the adaptation cost (not from the paper), fitted beside the
#: paper's learners in every table: the constant choice first, then the regressions.
PREDICTORS: tuple[str, ...] = ("constant", "cost_ridge", "cost_boosted", "cost_pairwise")

#: The regressions among :data:`PREDICTORS` (a table's "best cost predictor" is one of these).
COST_PREDICTORS: tuple[str, ...] = PREDICTORS[1:]

#: Row order and labels of every table.
LABELS: dict[str, str] = {n: e.label for n, e in SELECTORS.items()}


def entry(name: str) -> SelectorEntry:
    """The registry entry of ``name``; ``ValueError`` naming the allowed names otherwise.

    Parameters
    ----------
    name : str
        A key of :data:`SELECTORS`.

    Returns
    -------
    SelectorEntry

    Raises
    ------
    ValueError
        If ``name`` is not registered.
    """
    try:
        return SELECTORS[name]
    except KeyError:
        raise ValueError(f"unknown selector {name!r}; allowed: {', '.join(SELECTORS)}") from None


def selector_class(name: str) -> type:
    """The class of selector ``name`` (imports its module).

    Parameters
    ----------
    name : str
        A registered selector name.

    Returns
    -------
    type
        The selector class.

    Raises
    ------
    ValueError
        If ``name`` is not registered.
    """
    e = entry(name)
    return getattr(importlib.import_module(e.module), e.cls)


def make_selector(name: str, **params):
    """Construct any registered selector by name with its constructor parameters.

    Parameters
    ----------
    name : str
        A registered selector name.
    **params
        Constructor parameters of that selector.

    Returns
    -------
    object
        An unfitted selector.

    Raises
    ------
    ValueError
        If ``name`` is not registered.
    """
    return selector_class(name)(**params)


def label(name: str) -> str:
    """Table label of ``name`` (the name itself for anything unregistered).

    Parameters
    ----------
    name : str
        A selector name.

    Returns
    -------
    str
    """
    return LABELS.get(name, name)
