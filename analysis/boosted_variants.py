"""Measure boosted-tree cost selectors: per-primitive HGB vs one HGB with a categorical
primitive column vs one pairwise HGB on [x, p, |x - p|] (plus ridge/constant for context).

The evidence behind docs/predictors.md ("Why one boosted model per primitive"); after a
run, from the repository root:

    OMP_NUM_THREADS=1 .venv/bin/python analysis/boosted_variants.py \
        results/motion/data/<key>/data.npz results/synthetic/high_warp/seed0/data.npz

(<key>: the main study's data folder, in results/motion/settings.md; without arguments the
main study's first seed of config.yaml and two synthetic datasets.)
"""

import sys
import time

import numpy as np
import yaml
from sklearn.ensemble import HistGradientBoostingRegressor

from primsel.selection.cost_predictors import (
    BoostedCostSelector,
    ConstantSelector,
    PairwiseCostSelector,
    RidgeCostSelector,
)
from primsel.selection.evaluation import adaptation_loss

HGB = dict(
    max_iter=100,
    learning_rate=0.1,
    max_leaf_nodes=31,
    min_samples_leaf=20,
    l2_regularization=0.0,
    early_stopping=False,
    random_state=0,
)
MIN_EDGES = 5


def hgb(**extra):
    return HistGradientBoostingRegressor(**HGB, **extra)


class PerPrimitive:
    def fit(self, P, X, cost):
        known = ~np.isnan(cost)
        n_edges = known.sum(0)
        overall = float(np.nanmean(cost))
        self.const = np.where(n_edges > 0, np.nansum(cost, 0) / np.maximum(n_edges, 1), overall)
        self.models = []
        for j in range(cost.shape[1]):
            rows = known[:, j]
            self.models.append(
                hgb().fit(X[rows], cost[rows, j]) if rows.sum() >= MIN_EDGES else None
            )
        return self

    def distances(self, X):
        D = np.empty((X.shape[0], len(self.models)))
        for j, m in enumerate(self.models):
            D[:, j] = self.const[j] if m is None else m.predict(X)
        return D


class Categorical:
    def fit(self, P, X, cost):
        i, j = np.nonzero(~np.isnan(cost))
        self.k = cost.shape[1]
        Z = np.column_stack([X[i], j.astype(float)])
        self.model = hgb(categorical_features=[X.shape[1]]).fit(Z, cost[i, j])
        return self

    def distances(self, X):
        n = X.shape[0]
        Z = np.column_stack([np.repeat(X, self.k, 0), np.tile(np.arange(self.k, dtype=float), n)])
        return self.model.predict(Z).reshape(n, self.k)


def pair_rows(X, P):
    n, k = X.shape[0], P.shape[0]
    Xr, Pr = np.repeat(X, k, 0), np.tile(P, (n, 1))
    return np.hstack([Xr, Pr, np.abs(Xr - Pr)])


class Pairwise:
    def fit(self, P, X, cost):
        i, j = np.nonzero(~np.isnan(cost))
        self.P = P
        Z = np.hstack([X[i], P[j], np.abs(X[i] - P[j])])
        self.model = hgb().fit(Z, cost[i, j])
        return self

    def distances(self, X):
        return self.model.predict(pair_rows(X, self.P)).reshape(X.shape[0], self.P.shape[0])


class Pkg:
    def __init__(self, cls):
        self.cls = cls

    def fit(self, P, X, cost):
        self.sel = self.cls().fit(P, X, cost)
        return self

    def distances(self, X):
        return self.sel.distances(X)


def measure(path):
    z = np.load(path)
    P, X, C, Xt, Ct = (z[k] for k in ("primitives", "train_X", "train_cost", "test_X", "test_cost"))
    print(
        f"\n{path}: k={P.shape[0]} d={P.shape[1]} n_train={X.shape[0]} "
        f"edges={int((~np.isnan(C)).sum())} n_test={Xt.shape[0]}"
    )
    print(f"{'variant':18s} {'test loss':>10s} {'fit s':>8s} {'1-query ms':>11s} {'batch s':>8s}")
    for name, make in (
        ("per_primitive", PerPrimitive),
        ("categorical", Categorical),
        ("pairwise", Pairwise),
        ("pkg:cost_boosted", lambda: Pkg(BoostedCostSelector)),
        ("pkg:cost_pairwise", lambda: Pkg(PairwiseCostSelector)),
        ("ridge", lambda: Pkg(RidgeCostSelector)),
        ("constant", lambda: Pkg(ConstantSelector)),
    ):
        t0 = time.perf_counter()
        m = make().fit(P, X, C)
        fit_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        sel = np.argmin(m.distances(Xt), axis=1)
        batch_s = time.perf_counter() - t0
        loss = adaptation_loss(Ct, sel)["loss"]
        times = []
        for i in range(50):
            t0 = time.perf_counter()
            np.argmin(m.distances(Xt[i : i + 1]), axis=1)
            times.append(time.perf_counter() - t0)
        q_ms = 1e3 * float(np.median(times))
        print(f"{name:18s} {loss:10.4f} {fit_s:8.2f} {q_ms:11.2f} {batch_s:8.3f}", flush=True)


if __name__ == "__main__":
    from primsel.study_settings import resolve

    config = yaml.safe_load(open("config.yaml"))
    first = resolve(config)["settings"][f"motion/seed{config['motion']['seeds'][0]}"]
    paths = sys.argv[1:] or [
        f"results/motion/data/{first['data']}/data.npz",
        "results/synthetic/high_warp/seed0/data.npz",
        "results/synthetic/edges5/seed0/data.npz",
    ]
    for p in paths:
        measure(p)
