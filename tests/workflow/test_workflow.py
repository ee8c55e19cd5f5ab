"""The Snakemake workflow end to end on a tiny config in a temporary folder."""

import copy
import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from primsel.study_settings import resolve
from workflow.utils import (
    REPO,
    make_workdir,
    motion_dir,
    motion_settings,
    package_copy,
    planned_jobs,
    run_snakemake,
    write_config,
)

# Every test of the tiny build runs on one xdist worker, so the study is built once.
pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("tiny_build")]

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
# every selector the learner rules fit: the paper's learners, then the predictors
FITTED = [*TINY["learners"], *TINY["predictors"]]


# The fixture `built` (the tiny study, built once per session) is in conftest.py.


def jobs_after(built, change):
    """Jobs a dry run plans once ``change(cfg)`` edits a copy of the tiny config (restored)."""
    cfg = copy.deepcopy(TINY)
    change(cfg)
    write_config(built, cfg)
    try:
        return planned_jobs(built)
    finally:
        write_config(built, TINY)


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
    for learner in FITTED:
        ev = json.loads((res / "synthetic" / "basic" / "seed0" / learner / "eval.json").read_text())
        for key in ("train_loss", "test_loss", "test_accuracy", "fit_seconds"):
            assert np.isfinite(ev[key])
        assert ev["learner"] == learner and ev["seed"] == 0
    table = pd.read_csv(res / "tables" / "table1_synthetic.csv")
    assert set(table["learner"]) == set(FITTED)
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
    from primsel.selection import load_learner
    from primsel.selection.evaluation import adaptation_loss

    d = built / "results" / "synthetic" / "noisy" / "seed1"
    model = load_learner(d / "kissme_local" / "model.npz")
    with np.load(d / "data.npz") as z:
        loss = adaptation_loss(z["test_cost"], model.select(z["test_X"]))["loss"]
    ev = json.loads((d / "kissme_local" / "eval.json").read_text())
    assert ev["test_loss"] == pytest.approx(loss, rel=1e-12)


def test_second_run_has_nothing_to_do(built):
    assert planned_jobs(built) == []


def test_changing_one_learner_parameter_reruns_only_its_jobs(built):
    def change(cfg):
        cfg["learner_params"]["kissme_local"]["reg"] = 0.2

    jobs = jobs_after(built, change)
    fits = sorted(w for r, w in jobs if r == "fit_learner")
    assert fits == [
        "dataset=basic, learner=kissme_local",
        "dataset=edges20, learner=kissme_local",
        "dataset=noisy, learner=kissme_local",
    ]
    # one fit per motion data stage: the main study's (the main library size's too) and
    # the other library size's
    settings = motion_settings(built)
    data = {
        settings[f"sweeps/library_size/size~{s}"]["data"]
        for s in TINY["motion"]["scaling"]["sizes"]
    }
    assert settings["motion/seed0"]["data"] in data and len(data) == 2
    assert sorted(w for r, w in jobs if r == "motion_fit_learner") == sorted(
        f"key={key}, learner=kissme_local" for key in data
    )
    assert {r for r, _ in jobs} == {
        "fit_learner",
        "motion_fit_learner",
        "synthetic_table",
        "motion_table",
        "speedup",
        "synthetic_bar_chart",
        "sweep_cell",  # the tiny eps and budget sweeps evaluate kissme_local too
        "sweep_table",
        "motion_baselines",  # measures every learner's selection time
        "motion_baselines_table",
        "motion_topk",
        "scaling_table",
        "motion_online_run",
        "motion_online_race",  # reads every model: the best learned metric may change
        "motion_online_table",
        # report rules render from the data files above
        "speedup_report",
        "motion_baselines_report",
        "motion_topk_report",
        "scaling_report",
        "motion_online_report",
        "summary",
        "all",
    }
    assert [w for r, w in jobs if r == "motion_online_run"] == ["method=kissme_local"]


def test_changing_eps_reruns_the_split_and_what_depends_on_it(built):
    def change(cfg):
        cfg["near_far"]["eps"] = 0.3

    jobs = jobs_after(built, change)
    rules = {r for r, _ in jobs}
    assert "synthetic_dataset" not in rules
    assert {"near_far_split", "fit_learner", "figure1"} <= rules
    assert sum(r == "near_far_split" for r, _ in jobs) == 3
    assert "motion_near_far_split" in rules
    # the expensive motion steps do not depend on eps
    assert not rules & {
        "motion_problems",
        "motion_plan_shard",
        "motion_library",
        "motion_costs_shard",
        "motion_data",
    }
    # the budget sweep refits on its unchanged costs
    assert ("sweep_cell", "sweep=adapt_budget, cell=max_rounds~5") in jobs


def test_sweep_table_and_adding_a_value_runs_only_its_cell(built):
    table = pd.read_csv(built / "results" / "sweeps" / "eps" / "table.csv")
    assert sorted(table["value"].unique()) == [0.0, 0.2]
    assert set(table["learner"]) == {"euclidean", "kissme_local"}
    assert (table["n_seeds"] == 2).all()
    cells = pd.read_csv(built / "results" / "sweeps" / "eps" / "eps~0.2" / "evals.csv")
    assert len(cells) == 2 * 2 and (cells["value"] == 0.2).all()
    # Euclidean does not use the split: eps cannot change its loss
    e = table[table["learner"] == "euclidean"]["test_loss_mean"].to_numpy()
    assert e[0] == pytest.approx(e[1])

    def change(cfg):
        cfg["sweeps"]["eps"]["values"].append(0.5)

    jobs = jobs_after(built, change)
    assert jobs == sorted(
        [
            ("sweep_cell", "sweep=eps, cell=eps~0.5"),
            ("sweep_table", "sweep=eps"),
            ("summary", ""),
            ("all", ""),
        ]
    )


# --------------------------------------------------------------------------- motion study


def test_motion_outputs_have_the_documented_layout(built):
    m = TINY["motion"]
    res = built / "results"
    for path in (
        "tables/table3_motion.csv",
        "tables/table3_motion.md",
        "tables/table3_motion_vs_paper.md",
        "tables/speedup.csv",
        "tables/speedup.md",
        "figures/figure2.png",
        "figures/figure2.pdf",
        "figures/speedup.png",
        "figures/adaptation_histogram.png",
        "motion/adaptation_report.md",
        "tables/table3_baselines.md",
        "tables/topk.md",
        "figures/topk.png",
    ):
        assert (res / path).stat().st_size > 0, path
    k, n_train, n_test = m["pools"]["library"], m["pools"]["train"], m["pools"]["test"]
    with np.load(motion_dir(built) / "data.npz") as z:
        assert z["primitives"].shape == (k, 100)
        assert z["train_X"].shape == (n_train, 100) and z["test_X"].shape == (n_test, 100)
        assert z["test_cost"].shape == (n_test, k) and not np.isnan(z["test_cost"]).any()
        # each training problem has exactly edges_per_problem edges
        assert np.all((~np.isnan(z["train_cost"])).sum(axis=1) == m["edges_per_problem"])
        costs = z["test_cost"]
        assert np.all((costs >= 0) & (costs <= 1))
        # a failure rate over n_trials trials is a multiple of 1 / n_trials
        np.testing.assert_allclose(
            costs * m["adapt"]["n_trials"], np.round(costs * m["adapt"]["n_trials"]), atol=1e-9
        )
        assert z["primitive_path_offsets"].shape == (k + 1,)
        assert np.all(z["primitives"] >= 0)
    table = pd.read_csv(res / "tables" / "table3_motion.csv")
    assert set(table["learner"]) == set(FITTED)
    for row in table.itertuples():
        ev = json.loads((motion_dir(built) / row.learner / "eval.json").read_text())
        assert row.test_loss_mean == pytest.approx(ev["test_loss"], rel=1e-5, abs=1e-9)


def test_motion_library_paths_are_collision_free_in_their_problems(built):
    from primsel.motion.certify import path_is_certified
    from primsel.motion.collision import path_is_free
    from primsel.motion.planar_arm import PlanarArmDomain, make_arm
    from primsel.motion.problem_files import unpack_paths
    from primsel.motion.study import library_problems

    with np.load(motion_dir(built, stage="library") / "library.npz") as z:
        lib = {k: z[k] for k in z.files}
    arm = make_arm(TINY["motion"]["arm"])
    paths = unpack_paths(lib["path_points"], lib["path_offsets"])
    for path, prob in zip(paths, library_problems(lib, PlanarArmDomain.for_arm(arm)), strict=True):
        assert path is not None
        np.testing.assert_allclose(path[0], arm.start_q)
        np.testing.assert_allclose(path[-1], arm.goal_q)
        assert path_is_certified(path, arm.lengths, prob.centres, prob.radii)
        # independently: exact configuration checks at ten times the adaptation resolution
        fine = TINY["motion"]["adapt"]["resolution"] / 10
        assert path_is_free(path, fine, arm.lengths, prob.centres, prob.radii)
    distinct = {tuple(np.round(p, 9).ravel()) for p in paths}
    assert len(distinct) == len(paths)  # motion.pools.distinct_paths


def test_motion_shard_count_does_not_change_the_costs(built, tmp_path):
    """Rerun the cost matrices with other shard counts: identical numbers."""
    work = make_workdir(tmp_path, copy.deepcopy(TINY))
    for stage in ("problems", "library"):
        shutil.copytree(motion_dir(built, stage=stage), motion_dir(work, stage=stage))
    cfg = copy.deepcopy(TINY)
    cfg["motion"]["adapt"]["shards"] = 3
    write_config(work, cfg)
    src, dst = motion_dir(built), motion_dir(work)
    assert src.name == dst.name  # the shard count is not part of the data's key
    run_snakemake(
        work,
        str((dst / "data.npz").relative_to(work)),
        "--allowed-rules",
        "motion_costs_shard",
        "motion_data",
    )
    assert len(list((work / "results" / "motion" / "costs").glob("*/shard2.npz"))) == 2
    with np.load(src / "data.npz") as a, np.load(dst / "data.npz") as b:
        for key in ("train_cost", "test_cost", "train_mean_checks", "test_mean_checks"):
            np.testing.assert_array_equal(a[key], b[key])


def test_editing_a_learner_module_reruns_exactly_its_jobs(built, tmp_path):
    """Package code is a declared input: editing lmnn.py reruns the LMNN jobs only.

    The edit is made in a copy of the package; the build's jobs imported the checkout's.
    """
    env = package_copy(tmp_path)
    path = Path(env["PYTHONPATH"]) / "primsel" / "selection" / "lmnn.py"
    path.write_text(path.read_text() + "\n# an edit\n")
    jobs = planned_jobs(built, env=env)
    fits = {w for r, w in jobs if r in ("fit_learner", "motion_fit_learner")}
    # the default target builds every setting but the adaptation-budget sweep's cells and
    # the MotionBenchMaker scenarios (their own target)
    data = {
        s["data"]
        for n, s in motion_settings(built).items()
        if "adapt_budget" not in n and not n.startswith("mbm/")
    }
    assert fits == {
        f"dataset={d}, learner={lr}"
        for d in ("basic", "noisy", "edges20")
        for lr in ("lmnn_global", "lmnn_local")
    } | {f"key={key}, learner={lr}" for key in data for lr in ("lmnn_global", "lmnn_local")}
    rules = {r for r, _ in jobs}
    assert not rules & {
        "synthetic_dataset",
        "near_far_split",
        "motion_costs_shard",
        "motion_plan_shard",
    }
    assert "figure1" in rules  # the tiny figure 1 draws lmnn_global
    assert planned_jobs(built) == []


def test_baseline_rows_recomputed_from_saved_arrays(built):
    """The full-scan row of the baselines table, recomputed from data.npz alone."""
    from primsel.motion.planar_arm import make_arm
    from primsel.motion.problem_files import unpack_paths, unpack_problems
    from primsel.selection.evaluation import adaptation_loss
    from primsel.selection.registry import make_selector

    table = pd.read_csv(built / "results" / "tables" / "table3_baselines.csv").set_index("method")
    assert {"nca_global", "lightning", "fullscan", *FITTED} <= set(table.index)
    assert not table.loc["fullscan", "from_paper"] and table.loc["euclidean", "from_paper"]
    with np.load(motion_dir(built) / "data.npz") as z:
        d = {k: z[k] for k in z.files}
    paths = unpack_paths(d["primitive_path_points"], d["primitive_path_offsets"])
    problems = unpack_problems(d["test_centres"], d["test_radii"], d["test_counts"])
    idx, invalid, _ = make_selector("fullscan").select_problems(
        paths, problems, make_arm(TINY["motion"]["arm"])
    )
    assert table.loc["fullscan", "test_loss"] == pytest.approx(
        adaptation_loss(d["test_cost"], np.asarray(idx))["loss"], abs=1e-12
    )
    # a problem where some library path is already free gets a free path from the full scan
    free_somewhere = (d["test_cost"] == 0).any(axis=1) & ~d["test_colliding"].all(axis=1)
    assert np.all(invalid[free_somewhere] == 0)


def test_topk_failure_falls_with_k_and_matches_the_costs(built):
    """P(all k fail) from the saved costs and models, recomputed here for one learner."""
    from primsel.selection import load_learner

    topk = pd.read_csv(built / "results" / "tables" / "topk.csv")
    for _, g in topk.groupby("learner"):
        assert np.all(np.diff(g.sort_values("k")["failure_rate"].to_numpy()) <= 1e-12)
    d = motion_dir(built)
    with np.load(d / "data.npz") as z:
        cost, X = z["test_cost"], z["test_X"]
    ranking = load_learner(d / "euclidean" / "model.npz").select_topk(X, 2)
    rows = np.arange(len(cost))
    expect = np.mean(cost[rows, ranking[:, 0]] * cost[rows, ranking[:, 1]])
    got = topk[(topk["learner"] == "euclidean") & (topk["k"] == 2)]["failure_rate"].item()
    assert got == pytest.approx(expect, abs=1e-12)


# --------------------------------------------------------------------------- library scaling


def test_library_sizes_are_prefixes_of_one_pool_with_their_own_edges(built):
    sizes = TINY["motion"]["scaling"]["sizes"]
    main_size = TINY["motion"]["pools"]["library"]
    edges = TINY["motion"]["edges_per_problem"]
    with np.load(motion_dir(built) / "data.npz") as z:
        main = dict(z)
    with np.load(motion_dir(built, stage="library") / "pool.npz") as z:
        pool_X = z["X"]
    assert pool_X.shape[0] == max(sizes)
    for size in sizes:
        cell_dir = motion_dir(built, f"sweeps/library_size/size~{size}")
        assert (cell_dir == motion_dir(built)) == (size == main_size)  # main size: main study
        with np.load(cell_dir / "data.npz") as z:
            cell = dict(z)
        np.testing.assert_array_equal(cell["primitives"], pool_X[:size])
        assert cell["test_cost"].shape == (main["test_cost"].shape[0], size)
        assert not np.isnan(cell["test_cost"]).any()
        # the columns the main library has are the main study's costs
        k = min(size, main_size)
        np.testing.assert_array_equal(cell["test_cost"][:, :k], main["test_cost"][:, :k])
        # every training problem has its edges among this size's primitives
        known = ~np.isnan(cell["train_cost"])
        assert (known.sum(axis=1) == min(edges, size)).all()
        if size == main_size:  # the main size is the main study, array for array
            assert sorted(cell) == sorted(main)
            for key, value in main.items():
                np.testing.assert_array_equal(cell[key], value, err_msg=key)


def test_scaling_table_recomputed_from_the_saved_arrays(built):
    from primsel.selection import load_learner
    from primsel.selection.evaluation import adaptation_loss

    d = built / "results" / "sweeps" / "library_size"
    table = pd.read_csv(d / "table.csv")
    sizes = TINY["motion"]["scaling"]["sizes"]
    assert set(table["size"]) == set(sizes)
    assert set(table["method"]) == {*FITTED, "fullscan"}
    best = table.groupby("size")["best_cost"].first().loc[sorted(sizes)].to_numpy()
    assert np.all(np.diff(best) <= 1e-12), "a larger library cannot have a worse best primitive"
    times = pd.read_csv(d / "selection_time.csv")
    assert len(times) == len(table) and (times["single_median_s"] > 0).all()
    for size in sizes:
        cell = motion_dir(built, f"sweeps/library_size/size~{size}")
        with np.load(cell / "data.npz") as z:
            X, cost = z["test_X"], z["test_cost"]
        for learner in ("euclidean", "lmnn_local"):
            sel = load_learner(cell / learner / "model.npz").select(X)
            row = table[(table["size"] == size) & (table["method"] == learner)].iloc[0]
            assert row["test_loss"] == pytest.approx(adaptation_loss(cost, sel)["loss"])
            assert row["best_cost"] == pytest.approx(cost.min(axis=1).mean())


def test_adding_a_library_size_runs_only_its_jobs(built):
    def change(cfg):
        cfg["motion"]["scaling"]["sizes"].append(4)  # below the largest: no new test columns

    cfg = copy.deepcopy(TINY)
    change(cfg)
    new = resolve(cfg)["settings"]["sweeps/library_size/size~4"]
    old = motion_settings(built)
    # its own training edges and data; the main study's test columns
    assert new["test"] == old["motion/seed0"]["test"]
    assert new["train"] not in {s["train"] for s in old.values()}
    jobs = jobs_after(built, change)
    shards = TINY["motion"]["adapt"]["shards"]
    data = f"key={new['data']}"
    expected = [
        *[("motion_costs_shard", f"key={new['train']}, shard={s}") for s in range(shards)],
        ("motion_data", data),
        ("motion_near_far_split", data),
        *[("motion_fit_learner", f"{data}, learner={name}") for name in FITTED],
        ("motion_settings_index", ""),
        ("scaling_table", ""),
        ("scaling_report", ""),
        ("summary", ""),
        ("all", ""),
    ]
    assert jobs == sorted(expected)


# --------------------------------------------------------------------------- motion sweeps


def test_motion_sweep_at_the_study_budget_reproduces_its_costs(built):
    res = built / "results"
    sweep = TINY["motion_sweeps"]["adapt_budget"]
    n_train, n_test = sweep["n_train"], sweep["n_test"]
    with np.load(motion_dir(built) / "data.npz") as z:
        main = dict(z)
    study_budget = TINY["motion"]["adapt"]["max_rounds"]
    assert study_budget in sweep["values"]
    for value in sweep["values"]:
        with np.load(
            motion_dir(built, f"sweeps/adapt_budget/max_rounds~{value}") / "data.npz"
        ) as z:
            cell = dict(z)
        assert cell["test_cost"].shape == (n_test, main["test_cost"].shape[1])
        np.testing.assert_array_equal(cell["primitives"], main["primitives"])
        if value == study_budget:
            np.testing.assert_array_equal(cell["test_cost"], main["test_cost"][:n_test])
            np.testing.assert_array_equal(cell["train_cost"], main["train_cost"][:n_train])
    table = pd.read_csv(res / "sweeps" / "adapt_budget" / "table.csv")
    assert set(table["learner"]) == set(sweep["learners"])
    assert sorted(table["value"]) == sorted(sweep["values"] * len(sweep["learners"]))


def test_adding_a_motion_sweep_value_runs_only_its_cell(built):
    def change(cfg):
        cfg["motion_sweeps"]["adapt_budget"]["values"].append(20)

    jobs = jobs_after(built, change)
    cfg = copy.deepcopy(TINY)
    change(cfg)
    cell = resolve(cfg)["settings"]["sweeps/adapt_budget/max_rounds~20"]
    shards = TINY["motion"]["adapt"]["shards"]
    # its own costs (both splits) and data on the study's problems and library
    assert all(
        cell[s] == motion_settings(built)["motion/seed0"][s] for s in ("problems", "library")
    )
    costs = [cell["train"], *cell["test"]]
    assert jobs == sorted(
        [
            *[("motion_costs_shard", f"key={k}, shard={s}") for k in costs for s in range(shards)],
            ("motion_data", f"key={cell['data']}"),
            ("motion_settings_index", ""),
            ("sweep_cell", "sweep=adapt_budget, cell=max_rounds~20"),
            ("sweep_table", "sweep=adapt_budget"),
            ("summary", ""),
            ("all", ""),
        ]
    )


# --------------------------------------------------------------------------- online pipeline


def test_online_pipeline_runs_with_its_fallback_and_the_summary_matches_the_runs(built):
    res = built / "results"
    n = TINY["motion"]["online"]["n_problems"]
    selectors = [*FITTED, *TINY["motion"]["online"]["baselines"]]
    rows = pd.read_csv(res / "tables" / "online.csv")
    assert set(rows["method"]) == {*selectors, "prmstar", "rrtconnect"}
    assert (rows.groupby("method").size() == n).all()
    flags = ["adapt_success", "fallback_ran", "fallback_success", "success"]
    sel = rows[rows["method"].isin(selectors)]
    assert set(sel[flags].stack().unique()) <= {True, False}  # planners leave them empty
    sel = sel.astype({name: bool for name in flags})
    # a failed adaptation, and only that, is planned from scratch
    assert (sel["fallback_ran"] == ~sel["adapt_success"]).all()
    assert sel["fallback_ran"].sum() > 0, "the tiny study must exercise the PRM* fallback"
    assert (sel["success"] == (sel["adapt_success"] | sel["fallback_success"])).all()
    # a selected path that is collision-free in the problem needs no adaptation: it succeeds
    with np.load(motion_dir(built) / "data.npz") as z:
        colliding = z["test_colliding"]
    hit = colliding[sel["problem_id"].to_numpy(int), sel["selected"].to_numpy(int)]
    assert sel["adapt_success"].to_numpy()[~hit].all()
    assert not sel["adapt_success"].to_numpy()[hit].all()  # some adaptations fail
    summary = pd.read_csv(res / "tables" / "online_summary.csv")
    summary = summary[summary["problems"] == "all"].set_index("method")
    prm = np.load(res / "motion" / "online" / "prmstar_online.npz")["total_s"]
    for method in ("lmnn_local", "fullscan"):
        run = np.load(res / "motion" / "online" / f"{method}_online.npz")
        assert run["total_s"].shape == (n,)
        # the CSV holds 6 significant digits (primsel.io.write_csv)
        assert summary.at[method, "speedup_vs_prmstar"] == pytest.approx(
            prm.mean() / run["total_s"].mean(), rel=1e-5
        )
        assert summary.at[method, "fallback_rate"] == pytest.approx(
            run["fallback_ran"].mean(), rel=1e-5
        )


def test_the_races_are_recomputed_from_the_saved_runs(built):
    """Every race of the main study's online stage against RRTConnect alone, recomputed
    from race.npz and rrtconnect_online.npz over the problems some method solved."""
    res = built / "results"
    online = res / "motion" / "online"
    roles = json.loads((online / "race_roles.json").read_text())
    assert {"metric", "predictor", "constant", "fullscan"} <= set(roles)
    with np.load(online / "race.npz") as z:
        races = {}
        for key in z.files:
            name, _, array = key.rpartition("/")
            races.setdefault(name, {})[array] = z[key]
    assert set(races) == {f"{sel}+race" for sel in roles.values()}
    runs = [dict(np.load(p)) for p in online.glob("*_online.npz")]
    solved = np.any([r["success"] for r in (*runs, *races.values())], axis=0)
    rrt = dict(np.load(online / "rrtconnect_online.npz"))
    table = pd.read_csv(res / "tables" / "online_race.csv")
    table = table[table["problems"] == "any_solved"].set_index("method")
    for name, run in races.items():
        k = TINY["motion"]["online"]["race"]["top_k"]
        assert run["attempts"].max() <= k
        # a library win names its primitive; a scratch win or no answer names none
        won = run["library_won"]
        assert (run["selected"][won] >= 0).all() and (run["selected"][~won] == -1).all()
        assert (run["success"] == (run["winner"] > 0)).all()
        t_r, t_m = rrt["total_s"][solved], run["total_s"][solved]
        row = table.loc[name]
        assert row["n_problems"] == solved.sum() and row["n_left_out"] == (~solved).sum()
        assert row["speedup"] == pytest.approx(t_r.mean() / t_m.mean(), rel=1e-5)
        assert row["median_speedup"] == pytest.approx(np.median(t_r) / np.median(t_m), rel=1e-5)
        assert row["geomean_speedup"] == pytest.approx(np.exp(np.mean(np.log(t_r / t_m))), rel=1e-5)
        assert row["library_win_share"] == pytest.approx(won[solved].mean(), rel=1e-5)
        lost = solved & run["success"] & rrt["success"] & ~won
        assert row["n_library_lost"] == lost.sum()
        if lost.any():
            assert row["overhead_median"] == pytest.approx(
                np.median(run["total_s"][lost]) / np.median(rrt["total_s"][lost]), rel=1e-5
            )
        assert bool(row["beats_at_margin"]) == (
            row["speedup_lo"] > TINY["motion"]["online"]["race"]["margin"]
        )
    md = (res / "tables" / "online.md").read_text()
    assert "## The race" in md


# --------------------------------------------------------------------------- intervals


def test_table3_interval_columns_recomputed_from_the_saved_arrays(built):
    """The paired columns of Table III against regrets recomputed from data.npz and the
    saved models: the differences are means of per-problem differences, every interval
    holds its estimate and lies within the per-problem range, and "beats" is the interval
    below zero."""
    from primsel.selection import load_learner

    res = built / "results"
    table = pd.read_csv(res / "tables" / "table3_motion.csv").set_index("learner")
    regrets = {}
    for name in FITTED:
        per_seed = []
        for seed in TINY["motion"]["seeds"]:
            d = motion_dir(built, f"motion/seed{seed}")
            with np.load(d / "data.npz") as z:
                X, cost = z["test_X"], z["test_cost"]
            sel = load_learner(d / name / "model.npz").select(X)
            per_seed.append(cost[np.arange(len(sel)), sel] - cost.min(axis=1))
        regrets[name] = np.concatenate(per_seed)
    predictors = [n for n in TINY["predictors"] if n != "constant"]
    best = min(predictors, key=lambda n: regrets[n].mean())
    for name, r in regrets.items():
        row = table.loc[name]
        assert row["test_loss_mean"] == pytest.approx(r.mean(), abs=1e-6)
        assert r.min() - 1e-9 <= row["test_loss_lo"] <= r.mean() + 1e-9
        assert r.mean() - 1e-9 <= row["test_loss_hi"] <= r.max() + 1e-9
        assert row["best_predictor"] == best
        for ref, ref_name in (
            ("euclidean", "euclidean"),
            ("constant", "constant"),
            ("best_predictor", best),
        ):
            d = r - regrets[ref_name]
            assert row[f"diff_vs_{ref}"] == pytest.approx(d.mean(), abs=1e-6)
            lo, hi = row[f"diff_vs_{ref}_lo"], row[f"diff_vs_{ref}_hi"]
            assert d.min() - 1e-9 <= lo <= d.mean() + 1e-9 <= hi + 2e-9 <= d.max() + 3e-9
            assert bool(row[f"beats_{ref}"]) == (hi < 0)
    assert not table.loc["euclidean", "beats_euclidean"]


def test_synthetic_paired_table_recomputed_from_the_evaluations(built):
    """table1's paired comparisons: the per-seed differences of eval.json test losses, a
    Student-t interval computed here with scipy directly, and the best cost predictor."""
    from scipy import stats

    res = built / "results"
    paired = pd.read_csv(res / "tables" / "table1_synthetic_paired.csv")
    seeds = TINY["synthetic"]["seeds"]
    for dataset in TINY["synthetic"]["tables"]["table1_synthetic"]:

        def losses(name, dataset=dataset):
            path = res / "synthetic" / dataset
            return np.array(
                [
                    json.loads((path / f"seed{s}" / name / "eval.json").read_text())["test_loss"]
                    for s in seeds
                ]
            )

        predictors = [n for n in TINY["predictors"] if n != "constant"]
        best = min(predictors, key=lambda n: losses(n).mean())
        for kind, ref in (("euclidean", "euclidean"), ("best cost predictor", best)):
            rows = paired[(paired["dataset"] == dataset) & (paired["reference_kind"] == kind)]
            assert set(rows["reference"]) == {ref}
            assert set(rows["learner"]) == set(FITTED) - {ref}
            for r in rows.itertuples():
                d = losses(r.learner) - losses(ref)
                lo, hi = stats.t.interval(0.9, len(d) - 1, loc=d.mean(), scale=stats.sem(d))
                assert r.diff == pytest.approx(d.mean(), abs=1e-6)
                if np.isfinite(lo):
                    assert (r.diff_lo, r.diff_hi) == pytest.approx((lo, hi), abs=1e-5)
                assert r.beats == bool(
                    np.isfinite(hi) and hi < 0 or (d.std() == 0 and d.mean() < 0)
                )
