"""Parameter sweeps: one parameter varied over a list of values, one *cell* per value.

One mechanism serves both studies. A sweep names a parameter and its values; each cell is
a folder ``results/sweeps/{sweep}/{param}~{value}/`` (``snakemake.utils.Paramspace``) whose
learners are fitted and evaluated by :func:`evaluate_cell`, and whose table row format is
shared.

Synthetic study (``sweeps:`` in the config): a sweep names a dataset; the cell's data are
drawn in the job for every seed of the study. Sweepable:

* ``eps``: the near/far tolerance (paper III.D);
* ``alpha``, ``noise_dims``, ``n_train``, ``n_test``, ``edge_fraction``: the dataset;
* ``mu``, ``margin``, ``reg``, ``max_iter``: the learners that take that hyper-parameter
  (others ignore it and serve as reference lines).

Motion study (``motion_sweeps:``; not from the paper): a cell's ``data.npz`` is computed by
its own job (:mod:`primsel.sweeps.adaptation`: the adaptation costs at one value
of an adaptation setting), then evaluated here like a synthetic cell. The library size is a
sweep of the motion study too: its cells are prefixes of one planned pool
(``motion.scaling``), built by the study's own data and fit rules.
"""

from __future__ import annotations

import inspect
import logging
from collections.abc import Iterable, Mapping

import numpy as np
import pandas as pd

from primsel.intervals import (
    paired_comparison_columns,
    per_problem_regret,
    seed_paired_difference,
)
from primsel.selection.evaluation import evaluate
from primsel.selection.nearfar import near_far_split
from primsel.selection.registry import COST_PREDICTORS, make_selector, selector_class
from primsel.synthetic.datasets import SyntheticSpec, make_synthetic

log = logging.getLogger(__name__)

# --------------------------------------------------------------------------- synthetic

DATASET_PARAMS = ("alpha", "noise_dims", "n_train", "n_test", "edge_fraction")
LEARNER_PARAMS = ("mu", "margin", "reg", "max_iter")
SWEEPABLE = ("eps", *DATASET_PARAMS, *LEARNER_PARAMS)
INTEGER_PARAMS = ("noise_dims", "n_train", "n_test", "max_iter")


def takes(learner: str, param: str) -> bool:
    """Whether the constructor of ``learner`` has a parameter ``param``.

    Parameters
    ----------
    learner : str
        One of the paper's learners (``KeyError`` otherwise).
    param : str
        Parameter name.

    Returns
    -------
    bool
    """
    return param in inspect.signature(selector_class(learner).__init__).parameters


def cell_setup(
    param: str, value, spec: dict, eps: float, learner_params: dict[str, dict]
) -> tuple[dict, float, dict[str, dict]]:
    """(dataset spec, eps, learner params) of one cell: the base setup with param = value.

    Parameters
    ----------
    param : str
        One of :data:`SWEEPABLE`.
    value : float or int
        The cell's value (cast to int for :data:`INTEGER_PARAMS`).
    spec : dict
        Base :class:`~primsel.synthetic.datasets.SyntheticSpec` fields (not modified).
    eps : float
        Base near/far tolerance.
    learner_params : dict
        Learner name -> constructor parameters (not modified); a learner hyper-parameter
        is set only on the learners whose constructor takes it.

    Returns
    -------
    spec : dict
    eps : float
    learner_params : dict
        Copies with ``param`` set to ``value``.

    Raises
    ------
    ValueError
        If ``param`` is not sweepable.
    """
    if param not in SWEEPABLE:
        raise ValueError(f"unknown sweep parameter {param!r}; allowed: {', '.join(SWEEPABLE)}")
    if param in INTEGER_PARAMS:
        value = int(value)
    spec, learner_params = dict(spec), {k: dict(v) for k, v in learner_params.items()}
    if param == "eps":
        eps = float(value)
    elif param in DATASET_PARAMS:
        spec[param] = value
    else:
        for name, params in learner_params.items():
            if takes(name, param):
                params[param] = value
    return spec, eps, learner_params


def synthetic_datasets(spec: dict, seeds: Iterable[int]):
    """(seed, data) of a synthetic cell, drawn lazily one seed at a time.

    Parameters
    ----------
    spec : dict
        :class:`~primsel.synthetic.datasets.SyntheticSpec` fields (validated there).
    seeds : iterable of int
        Replicate seeds.

    Yields
    ------
    seed : int
    data : dict of str to ndarray
        :func:`~primsel.synthetic.datasets.make_synthetic`'s arrays.
    """
    spec = SyntheticSpec(**spec)
    for seed in seeds:
        yield int(seed), make_synthetic(spec, seed)


# --------------------------------------------------------------------------- evaluation


def evaluate_cell(
    datasets: Iterable[tuple[int, dict]],
    eps: float,
    learner_params: dict[str, dict],
    train_cost_key: str = "train_cost",
    intervals: Mapping | None = None,
) -> list[dict]:
    """Fit and evaluate every learner of a cell on each of its datasets.

    Parameters
    ----------
    datasets : iterable of (seed, data)
        ``data`` holds the ``data.npz`` arrays of one replicate (primitives, train_X,
        train_cost, test_X, test_cost, and ``train_cost_key``).
    eps : float
        Near/far tolerance of the split (paper III.D).
    learner_params : dict
        Learner name -> constructor parameters, in table order.
    train_cost_key : str
        Costs the training loss is measured on: ``train_cost_full`` in the synthetic study
        (every training cost is known), ``train_cost`` in the motion study.
    intervals : mapping, optional
        ``level``, ``n_resamples``, ``seed``: add, per dataset, the paired bootstrap over its
        test problems (:func:`~primsel.intervals.paired_comparison_columns`:
        the test loss's interval and the differences against Euclidean, the constant
        choice and the best cost predictor present). For a study of one replicate (the
        motion sweeps), where no spread over seeds exists.

    Returns
    -------
    list of dict
        One record per (seed, learner): ``learner``, ``seed``,
        :func:`~primsel.selection.evaluation.evaluate`'s columns and the interval columns.
    """
    records = []
    for seed, data in datasets:
        split = near_far_split(data["train_cost"], eps)
        regrets, first = {}, len(records)
        for name, params in learner_params.items():
            sel = make_selector(name, **params).fit(
                data["primitives"], data["train_X"], data["train_cost"], split=split
            )
            res = evaluate(
                sel, data["train_X"], data[train_cost_key], data["test_X"], data["test_cost"]
            )
            records.append({"learner": name, "seed": int(seed), **res})
            regrets[name] = per_problem_regret(data["test_cost"], sel.select(data["test_X"]))
            log.info("seed %d, %s: test loss %.4f", seed, name, res["test_loss"])
        if intervals is not None:
            cols = paired_comparison_columns(regrets, best_of=COST_PREDICTORS, **dict(intervals))
            for rec in records[first:]:
                rec.update(cols[rec["learner"]])
    return records


def sweep_table(evals: pd.DataFrame, level: float) -> pd.DataFrame:
    """A sweep's table: test loss per (learner, value), with an interval and a comparison.

    With several seeds (the synthetic sweeps) the interval is the Student-t interval of
    the mean over seeds and the comparison the seed-paired difference against Euclidean;
    with one seed (the motion sweeps) both are the cell's paired bootstrap over its test
    problems (:func:`evaluate_cell` with ``intervals``), the comparison against the
    constant choice.

    Parameters
    ----------
    evals : pandas.DataFrame
        The cells' ``evals.csv`` rows: ``param``, ``value``, ``learner``, ``seed``,
        ``test_loss`` and, for a motion sweep, the interval columns.
    level : float
        Coverage of the seed intervals (the bootstrap's is set where the cells ran).

    Returns
    -------
    pandas.DataFrame
        ``param``, ``learner``, ``value``, ``test_loss_mean``, ``test_loss_std``,
        ``n_seeds``, ``test_loss_lo``, ``test_loss_hi``, ``reference``, ``diff``,
        ``diff_lo``, ``diff_hi`` and ``beats`` (the difference's interval below zero);
        rows in the cells' learner order, then value order.
    """
    rows = []
    for (learner, value), g in evals.groupby(["learner", "value"], sort=False):
        loss = g.sort_values("seed")["test_loss"].to_numpy(dtype=float)
        row = {"param": g["param"].iloc[0], "learner": learner, "value": value}
        row |= {"test_loss_mean": float(loss.mean()), "n_seeds": int(loss.size)}
        row["test_loss_std"] = float(loss.std(ddof=1)) if loss.size > 1 else 0.0
        if loss.size > 1:
            ref = "euclidean" if "euclidean" in set(evals["learner"]) else None
            # the t interval of the mean: the paired difference against zero
            half = seed_paired_difference(loss, np.zeros_like(loss), level=level)
            row |= {"test_loss_lo": half["diff_lo"], "test_loss_hi": half["diff_hi"]}
            if ref is not None:
                other = evals[(evals["learner"] == ref) & (evals["value"] == value)]
                b = other.sort_values("seed")["test_loss"].to_numpy(dtype=float)
                d = seed_paired_difference(loss, b, level=level)
                row |= {"reference": ref} | {k: d[k] for k in ("diff", "diff_lo", "diff_hi")}
                row["beats"] = d["beats"]
        elif "test_loss_lo" in g.columns:
            rec = g.iloc[0]
            ref = "constant" if "diff_vs_constant" in g.columns else "euclidean"
            row |= {"test_loss_lo": rec["test_loss_lo"], "test_loss_hi": rec["test_loss_hi"]}
            if f"diff_vs_{ref}" in g.columns:
                row |= {
                    "reference": ref,
                    "diff": rec[f"diff_vs_{ref}"],
                    "diff_lo": rec[f"diff_vs_{ref}_lo"],
                    "diff_hi": rec[f"diff_vs_{ref}_hi"],
                    "beats": bool(rec[f"beats_{ref}"]),
                }
        rows.append(row)
    table = pd.DataFrame(rows)
    for col in ("test_loss_lo", "test_loss_hi", "diff", "diff_lo", "diff_hi"):
        if col not in table:
            table[col] = np.nan
    if "reference" not in table:
        table["reference"] = ""
    if "beats" not in table:
        table["beats"] = False
    table["reference"] = table["reference"].fillna("")
    table["beats"] = table["beats"].fillna(False).astype(bool)
    cols = ["param", "learner", "value", "test_loss_mean", "test_loss_std", "n_seeds"]
    return table[
        cols + ["test_loss_lo", "test_loss_hi", "reference", "diff", "diff_lo", "diff_hi", "beats"]
    ]
