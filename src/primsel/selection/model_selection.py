"""Pick a selector for a new primitive library by cross-validated adaptation loss.

:func:`choose` answers the question a user adopting the library asks first: given my
primitives, my problems and the costs I measured, which registered selector should I use?
It cross-validates every feature-based selector of :mod:`primsel.selection.registry` over
the problems and returns the winner, refitted on all problems, with every candidate's
cross-validated losses.

Held-out scoring with missing edges
-----------------------------------
A held-out problem usually has only some of its costs known. The usual loss (eq. 4, as in
:func:`~primsel.selection.evaluation.adaptation_loss`) scores the selected primitive and
drops the problem when that primitive's cost is unknown; under cross-validation this biases
the loss, since a selector is then scored only on the problems where it happened to pick a
known edge, and a selector that picks unknown edges when unsure is scored on the easy
problems only. :func:`heldout_regret` instead restricts the choice to the known edges: the
selector's most preferred primitive among them (smallest ``distances``), whose regret over
the problem's best known cost is then always defined. Every problem with at least one known
edge is scored by every candidate, so the candidates are compared on the same problems;
problems without any known edge cannot be scored and are skipped (and counted).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from primsel.selection.base import PrimitiveSelector, check_fit_inputs
from primsel.selection.nearfar import best_costs, near_far_split
from primsel.selection.registry import SELECTORS, make_selector

#: How :func:`choose` breaks ties, as written into its report.
TIE_BREAK = "lowest mean CV loss, then registry order"


class Choice(NamedTuple):
    """What :func:`choose` returns; unpacks as ``selector, report = choose(...)``.

    Attributes
    ----------
    selector : PrimitiveSelector
        The chosen selector, refitted on every problem.
    report : dict
        The cross-validation report (see :func:`choose`).
    """

    selector: PrimitiveSelector
    report: dict


def feature_selectors() -> tuple[str, ...]:
    """Names of the registered feature-based selectors, in registry order.

    Returns
    -------
    tuple of str
        Every :data:`~primsel.selection.registry.SELECTORS` name with ``inputs ==
        "features"`` (the geometry-based ones need robot geometry and are left out).
    """
    return tuple(n for n, e in SELECTORS.items() if e.inputs == "features")


def heldout_regret(distances, cost) -> np.ndarray:
    """Per-problem regret of the most preferred primitive among the problem's known edges.

    Parameters
    ----------
    distances : (n, k) array_like
        A selector's distances (smaller = preferred); NaN counts as +inf.
    cost : (n, k) array_like
        Costs of the same problems, NaN where unknown.

    Returns
    -------
    (n,) float ndarray
        c(j_i, x_i) - c*(x_i), where j_i is the known edge of problem i with the smallest
        distance (ties: lowest index) and c*(x_i) its best known cost; NaN for a problem
        without any known edge.

    Raises
    ------
    ValueError
        If the two arrays are not 2-D of one shape.
    """
    D = np.asarray(distances, dtype=float)
    cost = np.asarray(cost, dtype=float)
    if D.ndim != 2 or D.shape != cost.shape or D.shape[1] < 1:
        raise ValueError(
            f"distances and cost must be (n, k >= 1) arrays of one shape, got {D.shape} and "
            f"{cost.shape}"
        )
    known = ~np.isnan(cost)
    D = np.where(np.isnan(D), np.inf, D)
    # Sort each row by (unknown edge last, distance), stably: the first column is the most
    # preferred known edge even where every known distance is +inf.
    pick = np.lexsort((D, ~known), axis=-1)[:, 0]
    regret = np.full(cost.shape[0], np.nan)
    rows = known.any(axis=1)
    regret[rows] = cost[rows, pick[rows]] - best_costs(cost[rows])
    return regret


def _check_candidates(candidates, params) -> tuple[list[str], dict]:
    allowed = feature_selectors()
    if candidates is None:
        names = list(allowed)
    else:
        if isinstance(candidates, str):
            raise ValueError(f"candidates must be a list of names, got the string {candidates!r}")
        names = list(candidates)
        if not names:
            raise ValueError("candidates is empty; give at least one selector name")
        for name in names:
            if name in SELECTORS and name not in allowed:
                raise ValueError(
                    f"selector {name!r} needs robot geometry (inputs="
                    f"{SELECTORS[name].inputs!r}) and cannot be chosen from features; "
                    f"allowed: {', '.join(allowed)}"
                )
            if name not in allowed:
                raise ValueError(f"unknown selector {name!r}; allowed: {', '.join(allowed)}")
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"candidates lists {', '.join(dupes)} more than once")
        names.sort(key=allowed.index)
    params = {} if params is None else dict(params)
    extra = [n for n in params if n not in names]
    if extra:
        raise ValueError(
            f"params names selector(s) that are not candidates: {', '.join(map(str, extra))}; "
            f"candidates: {', '.join(names)}"
        )
    for name, kwargs in params.items():
        if not isinstance(kwargs, dict):
            raise ValueError(f"params[{name!r}] must be a dict of constructor arguments")
    return names, params


def _check_int(value, name: str, low: int, high: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if value < low or (high is not None and value > high):
        bound = f">= {low}" if high is None else f"between {low} and {high}"
        raise ValueError(f"{name} must be {bound}, got {value}")
    return int(value)


def choose(
    primitives,
    X,
    cost,
    *,
    candidates=None,
    params=None,
    n_splits: int = 5,
    eps: float = 0.1,
    random_state: int = 0,
) -> Choice:
    """Choose a selector by K-fold cross-validated adaptation loss and fit it on all problems.

    The problems (rows of ``X`` and ``cost``) are split by scikit-learn's
    ``KFold(n_splits, shuffle=True, random_state)``. For each fold every candidate is fitted
    on the training rows (their near/far split computed on those rows with ``eps``; a fold
    that leaves a primitive without training edges is handled by the selectors' own
    fallbacks) and scored on the held-out rows by :func:`heldout_regret`: the regret of its
    most preferred primitive among each held-out problem's known edges (the module docstring
    explains why this, not the loss of the selected primitive, is scored). A fold's loss is
    the mean regret over its scored problems; a candidate's CV loss is the mean over the
    folds with at least one scored problem (std with ddof=0). The winner has the lowest mean
    CV loss; ties (equal means) go to the earlier selector in registry order. It is then
    refitted on every problem.

    Parameters
    ----------
    primitives : (k, d) array_like
        Primitive feature vectors.
    X : (n, d) array_like
        Problem features.
    cost : (n, k) array_like
        Adaptation costs >= 0, NaN where the edge (problem, primitive) is unknown; at least
        one cost must be known.
    candidates : sequence of str, optional
        Registered feature-based selector names to compare; default every one of them
        (:func:`feature_selectors`). They are compared in registry order whatever the
        order given.
    params : dict, optional
        Constructor keyword arguments per candidate name, e.g.
        ``{"cost_ridge": {"min_edges": 3}}``; candidates not named use their defaults.
    n_splits : int
        Number of folds, between 2 and n.
    eps : float
        Near/far tolerance of paper III.D, >= 0, for every fit.
    random_state : int
        Seed of the fold shuffle (not passed to the selectors; use ``params`` for that).

    Returns
    -------
    Choice
        A named tuple ``(selector, report)``: the chosen selector fitted on all rows, and a
        JSON-serialisable dict with ``chosen`` (name), ``candidates`` (names compared, in
        registry order), ``ranking`` (names by mean CV loss, ties in registry order),
        ``cv`` (per name: ``mean_loss``, ``std_loss``, ``fold_losses`` — one per fold, NaN
        for a fold without scored problems — and ``params``), ``n_splits``, ``eps``,
        ``random_state``, ``tie_break``, ``n_problems``, ``fold_n_scored`` (scored
        held-out problems per fold, the same for every candidate) and
        ``n_skipped_no_edge`` (problems without any known edge, never scored).

    Raises
    ------
    ValueError
        On arrays of wrong or mismatched shapes, non-finite features, negative or infinite
        costs, no known cost at all, an unknown or geometry-based candidate name (the
        message names it and the allowed names), duplicate candidates, ``params`` for a
        name that is not a candidate, ``n_splits`` outside [2, n], a negative ``eps`` or a
        non-integer ``random_state``; and whatever a candidate's fit raises on bad
        ``params``.
    """
    from sklearn.model_selection import KFold

    P, X, cost = check_fit_inputs(primitives, X, cost)
    n = X.shape[0]
    names, params = _check_candidates(candidates, params)
    n_splits = _check_int(n_splits, "n_splits", 2, n)
    random_state = _check_int(random_state, "random_state", 0)
    full_split = near_far_split(cost, eps)  # validates eps and the signs of the costs
    if np.isnan(cost).all():
        raise ValueError("cost has no known entry; at least one edge is needed to score")

    folds = KFold(n_splits=n_splits, shuffle=True, random_state=random_state).split(X)
    losses = {name: [] for name in names}
    fold_n_scored = []
    for train, test in folds:
        split = near_far_split(cost[train], eps)
        scored = None
        for name in names:
            sel = make_selector(name, **params.get(name, {}))
            sel.fit(P, X[train], cost[train], split=split)
            regret = heldout_regret(sel.distances(X[test]), cost[test])
            scored = ~np.isnan(regret)
            losses[name].append(float(regret[scored].mean()) if scored.any() else float("nan"))
        fold_n_scored.append(int(scored.sum()))

    cv = {}
    for name in names:
        fl = np.array(losses[name])
        ok = fl[~np.isnan(fl)]  # not empty: some fold holds a problem with a known edge
        cv[name] = {
            "mean_loss": float(ok.mean()),
            "std_loss": float(ok.std()),
            "fold_losses": fl.tolist(),
            "params": params.get(name, {}),
        }
    ranking = sorted(names, key=lambda m: cv[m]["mean_loss"])  # stable: registry order
    chosen = ranking[0]
    selector = make_selector(chosen, **params.get(chosen, {}))
    selector.fit(P, X, cost, split=full_split)
    report = {
        "chosen": chosen,
        "candidates": names,
        "ranking": ranking,
        "cv": cv,
        "n_splits": n_splits,
        "eps": float(eps),
        "random_state": random_state,
        "tie_break": TIE_BREAK,
        "n_problems": n,
        "fold_n_scored": fold_n_scored,
        "n_skipped_no_edge": int(np.isnan(cost).all(axis=1).sum()),
    }
    return Choice(selector, report)


__all__ = ["Choice", "choose", "feature_selectors", "heldout_regret"]
