"""Evidence for reading eq. (11) as a difference of precision matrices.

The printed eq. (11) is M_j = PSD[|T_j| A_j - |T-bar_j| B_j] (no inverses).  This script
evaluates that literal form (and the same with means, A_j - B_j) on Basic / High Warp /
Noisy over 10 seeds and prints the mean ± std test loss, beside the implemented reading
M_j = PSD[(A_j + lambda I)^-1 - (B_j + lambda I)^-1].

    python analysis/kissme_printed_eq11.py
"""

import numpy as np

from primsel.selection import make_learner
from primsel.selection.base import psd_factor, psd_project, sq_local_distances
from primsel.selection.base import sq_mahalanobis_to_primitives as sq_global
from primsel.selection.evaluation import adaptation_loss
from primsel.selection.nearfar import near_far_split
from primsel.synthetic.datasets import SyntheticSpec, make_synthetic

DATASETS = {
    "basic": SyntheticSpec(),
    "high_warp": SyntheticSpec(alpha=5.0),
    "noisy": SyntheticSpec(noise_dims=3),
}


def printed_forms(P, X, split):
    k, d = P.shape
    local, local_means, A_sum, B_sum = [], [], np.zeros((d, d)), np.zeros((d, d))
    for j in range(k):
        Vn, Vf = X[split.near[:, j]] - P[j], X[split.far[:, j]] - P[j]
        local.append(psd_project(Vn.T @ Vn - Vf.T @ Vf))  # |T|A - |T-bar|B
        local_means.append(psd_project(Vn.T @ Vn / max(len(Vn), 1) - Vf.T @ Vf / max(len(Vf), 1)))
        A_sum += Vn.T @ Vn
        B_sum += Vf.T @ Vf
    return np.stack(local), np.stack(local_means), psd_project(A_sum - B_sum)


def main(seeds=range(10)):
    for name, spec in DATASETS.items():
        rows = {
            k: []
            for k in (
                "printed local",
                "printed local (means)",
                "printed global",
                "implemented local",
                "implemented global",
            )
        }
        for seed in seeds:
            d = make_synthetic(spec, seed)
            P, X, C, Xt, Ct = (
                d[k] for k in ("primitives", "train_X", "train_cost", "test_X", "test_cost")
            )
            split = near_far_split(C, 0.1)
            loc, loc_means, glob = printed_forms(P, X, split)

            def loss(sel, Ct=Ct):
                return adaptation_loss(Ct, sel)["loss"]

            rows["printed local"].append(loss(sq_local_distances(Xt, P, loc).argmin(1)))
            rows["printed local (means)"].append(
                loss(sq_local_distances(Xt, P, loc_means).argmin(1))
            )
            rows["printed global"].append(loss(sq_global(Xt, P, psd_factor(glob)).argmin(1)))
            for kind in ("local", "global"):
                sel = make_learner(f"kissme_{kind}").fit(P, X, C, split=split)
                rows[f"implemented {kind}"].append(loss(sel.select(Xt)))
        print(name)
        for key, vals in rows.items():
            print(f"  {key:24s} {np.mean(vals):.3f} ± {np.std(vals, ddof=1):.3f}")


if __name__ == "__main__":
    main()
