"""Ablation sweeps of the synthetic study: one parameter varied over a list of values.

A sweep names a dataset of the synthetic study, a parameter and its values; each value is
one *cell*, evaluated for the sweep's learners over the study's seeds.  Sweepable
parameters and where they act:

* ``eps``: the near/far tolerance (paper III.D);
* ``alpha``, ``noise_dims``, ``n_train``, ``n_test``, ``edge_fraction``: the dataset;
* ``mu``, ``margin``, ``reg``, ``max_iter``: the learners that take that hyper-parameter
  (others ignore it and serve as reference lines).
"""

from __future__ import annotations

import inspect
import logging

from primsel.evaluation import evaluate
from primsel.learners import LEARNERS, make_learner
from primsel.nearfar import near_far_split
from primsel.synthetic import SyntheticSpec, make_synthetic

log = logging.getLogger(__name__)

DATASET_PARAMS = ("alpha", "noise_dims", "n_train", "n_test", "edge_fraction")
LEARNER_PARAMS = ("mu", "margin", "reg", "max_iter")
SWEEPABLE = ("eps", *DATASET_PARAMS, *LEARNER_PARAMS)
INTEGER_PARAMS = ("noise_dims", "n_train", "n_test", "max_iter")


def takes(learner: str, param: str) -> bool:
    return param in inspect.signature(LEARNERS[learner].__init__).parameters


def cell_setup(
    param: str, value, spec: dict, eps: float, learner_params: dict[str, dict]
) -> tuple[dict, float, dict[str, dict]]:
    """(dataset spec, eps, learner params) of one cell: the base setup with param = value."""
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


def run_cell(spec: dict, seeds, eps: float, learner_params: dict[str, dict]) -> list[dict]:
    """Evaluate every learner on every seed of one cell: one record per (learner, seed)."""
    spec = SyntheticSpec(**spec)
    records = []
    for seed in seeds:
        data = make_synthetic(spec, seed)
        split = near_far_split(data["train_cost"], eps)
        for name, params in learner_params.items():
            sel = make_learner(name, **params).fit(
                data["primitives"], data["train_X"], data["train_cost"], split=split
            )
            res = evaluate(
                sel, data["train_X"], data["train_cost_full"], data["test_X"], data["test_cost"]
            )
            records.append({"learner": name, "seed": int(seed), **res})
        log.info("seed %d: %d learners evaluated", seed, len(learner_params))
    return records
