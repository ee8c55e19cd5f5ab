"""The Snakemake workflow end to end on a tiny config in a temporary folder."""

import copy
import json

import numpy as np
import pandas as pd
import pytest
import yaml
from workflow_utils import REPO, make_workdir, planned_jobs, run_snakemake, write_config

pytestmark = pytest.mark.workflow

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The tiny study, built once for the tests of this module."""
    work = make_workdir(tmp_path_factory.mktemp("tiny"), copy.deepcopy(TINY))
    run_snakemake(work)
    return work


def test_every_target_is_built_with_the_documented_layout(built):
    res = built / "results"
    for name in ("table1_synthetic", "table2_ablation"):
        for suffix in (".csv", ".md", "_vs_paper.md", "_fit_seconds.csv"):
            assert (res / "tables" / f"{name}{suffix}").stat().st_size > 0
    for fig in ("figure1", "synthetic_losses"):
        for ext in ("png", "pdf"):
            assert (res / "figures" / f"{fig}.{ext}").stat().st_size > 1000
    with np.load(res / "synthetic" / "noisy" / "seed1" / "data.npz") as z:
        for key in (
            "primitives_raw",
            "primitives",
            "train_raw",
            "train_X",
            "train_cost",
            "test_raw",
            "test_X",
            "test_cost",
        ):
            assert key in z.files
        assert z["train_X"].shape == (60, 5) and z["test_cost"].shape == (30, 4)
    with np.load(res / "synthetic" / "edges20" / "seed0" / "data.npz") as z:
        assert np.isnan(z["train_cost"]).sum() == 60 * 4 - 48
    for learner in TINY["learners"]:
        ev = json.loads((res / "synthetic" / "basic" / "seed0" / learner / "eval.json").read_text())
        for key in ("train_loss", "test_loss", "test_accuracy", "fit_seconds"):
            assert np.isfinite(ev[key])
        assert ev["learner"] == learner and ev["seed"] == 0
    table = pd.read_csv(res / "tables" / "table1_synthetic.csv")
    assert set(table["learner"]) == set(TINY["learners"])
    assert set(table["dataset"]) == {"basic", "noisy"}
    assert (table["n_seeds"] == 2).all()
    for col in ("learner", "dataset", "test_loss_mean", "test_loss_std", "n_seeds"):
        assert col in table.columns


def test_table_equals_the_saved_evaluations(built):
    """The table is the mean/std of the eval.json files, recomputed here independently."""
    table = pd.read_csv(built / "results" / "tables" / "table1_synthetic.csv")
    for row in table.itertuples():
        vals = [
            json.loads(
                (
                    built
                    / "results"
                    / "synthetic"
                    / row.dataset
                    / f"seed{s}"
                    / row.learner
                    / "eval.json"
                ).read_text()
            )["test_loss"]
            for s in TINY["synthetic"]["seeds"]
        ]
        assert row.test_loss_mean == pytest.approx(np.mean(vals), rel=1e-5)
        assert row.test_loss_std == pytest.approx(np.std(vals, ddof=1), rel=1e-5, abs=1e-9)


def test_eval_loss_matches_the_saved_model_and_data(built):
    """Recompute a test loss from model.npz and data.npz alone."""
    from primsel.evaluation import adaptation_loss
    from primsel.learners import load_learner

    d = built / "results" / "synthetic" / "noisy" / "seed1"
    model = load_learner(d / "kissme_local" / "model.npz")
    with np.load(d / "data.npz") as z:
        loss = adaptation_loss(z["test_cost"], model.select(z["test_X"]))["loss"]
    ev = json.loads((d / "kissme_local" / "eval.json").read_text())
    assert ev["test_loss"] == pytest.approx(loss, rel=1e-12)


def test_second_run_has_nothing_to_do(built):
    assert planned_jobs(built) == []


def test_changing_one_learner_parameter_reruns_only_its_jobs(built):
    cfg = copy.deepcopy(TINY)
    cfg["learner_params"]["kissme_local"]["reg"] = 0.2
    write_config(built, cfg)
    try:
        jobs = planned_jobs(built)
    finally:
        write_config(built, TINY)
    fits = sorted(w for r, w in jobs if r == "fit_learner")
    assert fits == [
        "dataset=basic, learner=kissme_local",
        "dataset=edges20, learner=kissme_local",
        "dataset=noisy, learner=kissme_local",
    ]
    assert {r for r, _ in jobs} == {"fit_learner", "synthetic_table", "synthetic_bar_chart", "all"}


def test_changing_eps_reruns_the_split_and_what_depends_on_it(built):
    cfg = copy.deepcopy(TINY)
    cfg["near_far"]["eps"] = 0.3
    write_config(built, cfg)
    try:
        jobs = planned_jobs(built)
    finally:
        write_config(built, TINY)
    rules = {r for r, _ in jobs}
    assert "synthetic_dataset" not in rules
    assert {"near_far_split", "fit_learner", "figure1"} <= rules
    assert sum(r == "near_far_split" for r, _ in jobs) == 3


@pytest.mark.parametrize(
    "mutate, key",
    [
        (lambda c: c["synthetic"].update(n_primitives=-3), "n_primitives"),
        (lambda c: c["synthetic"].update(seeds="zero"), "seeds"),
        (lambda c: c["near_far"].update(eps=-0.1), "eps"),
        (lambda c: c["synthetic"]["datasets"]["basic"].update(alpha=0), "alpha"),
        (lambda c: c["synthetic"]["datasets"]["basic"].update(n_train=0), "n_train"),
        (lambda c: c.update(learners=["random", "lmnn"]), "learners"),
        (lambda c: c["synthetic"]["tables"].update(table1_synthetic=["basic", "nosiy"]), "nosiy"),
        (lambda c: c["learner_params"]["lmnn_global"].update(mu_typo=1), "mu_typo"),
    ],
)
def test_invalid_config_fails_before_any_job_with_the_key(tmp_path, mutate, key):
    cfg = copy.deepcopy(TINY)
    mutate(cfg)
    work = make_workdir(tmp_path, cfg)
    proc = run_snakemake(work, check=False)
    assert proc.returncode != 0
    assert key in proc.stdout + proc.stderr
    assert not (work / "results").exists()
