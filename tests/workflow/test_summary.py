"""results/summary.md of the tiny study: its numbers recomputed from the saved files."""

import json
import re

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import stats

from primsel.selection.registry import LABELS, SELECTORS
from workflow.utils import REPO, motion_dir

# The tiny build is shared with test_workflow.py on one xdist worker.
pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("tiny_build")]

TINY = yaml.safe_load((REPO / "tests" / "data" / "tiny_config.yaml").read_text())
FITTED = [*TINY["learners"], *TINY["predictors"]]


def row_label(name: str) -> str:
    """How the summary names a method: its label, starred when not from the paper."""
    return LABELS[name] + ("" if SELECTORS[name].in_paper else " *")


PAPER = pd.read_csv(REPO / "workflow" / "resources" / "paper_results.csv", dtype=str)


def first_table(text: str, heading: str) -> dict[str, list[str]]:
    """Rows (first cell -> the other cells) of the first Markdown table after ``heading``."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(heading))
    rows, seen = {}, False
    for line in lines[start + 1 :]:
        if line.startswith("#") and seen:
            break
        if line.startswith("|"):
            seen = True
            cells = [c.strip() for c in line.strip("|").split("|")]
            if not set(cells[0]) <= {"-"}:
                rows[cells[0]] = cells[1:]
        elif seen:
            break
    assert rows, f"no table after {heading!r}"
    return rows


def paper(table: str, learner: str, dataset: str, metric: str) -> str | None:
    hit = PAPER[
        (PAPER["table"] == table)
        & (PAPER["learner"] == learner)
        & (PAPER["dataset"] == dataset)
        & (PAPER["metric"] == metric)
    ]
    return hit["value"].iloc[0] if len(hit) else None


def read_eval(path) -> dict:
    return json.loads(path.read_text())


@pytest.fixture(scope="module")
def summary(built) -> str:
    return (built / "results" / "summary.md").read_text()


def test_table1_cells_are_seed_means_of_the_evaluations_beside_the_paper(built, summary):
    rows = first_table(summary, "### Table I")
    datasets = TINY["synthetic"]["tables"]["table1_synthetic"]
    assert rows["Learner"] == ["Basic", "Noisy"] and datasets == ["basic", "noisy"]
    seeds = TINY["synthetic"]["seeds"]
    for learner in FITTED:
        for col, dataset in enumerate(datasets):
            losses = [
                read_eval(
                    built / "results" / "synthetic" / dataset / f"seed{s}" / learner / "eval.json"
                )["test_loss"]
                for s in seeds
            ]
            cell = rows[row_label(learner)][col]
            assert cell.startswith(f"{np.mean(losses):.3f} ± {np.std(losses, ddof=1):.3f}"), cell
            ref = paper("table1", learner, dataset, "test_loss")
            if not SELECTORS[learner].in_paper:
                assert ref is None and "(" not in cell
                continue
            assert ref is not None  # the tiny Table I columns are the paper's Basic and Noisy
            assert cell.endswith(f"({ref})"), cell


def test_table2_column_without_a_paper_value_has_none(summary):
    rows = first_table(summary, "### Table II")
    # the tiny Table II has Noisy (not a paper column of Table II) and edges20 (one)
    col = TINY["synthetic"]["tables"]["table2_ablation"].index("noisy")
    assert "(" not in rows["Random"][col]
    col20 = TINY["synthetic"]["tables"]["table2_ablation"].index("edges20")
    assert rows["Random"][col20].endswith(f"({paper('table2', 'random', 'edges20', 'test_loss')})")


def test_table3_losses_are_the_learners_evaluations(built, summary):
    rows = first_table(summary, "### Table III")
    assert rows["Learner"] == [
        "train loss",
        "test loss",
        "test loss [90 % interval]",
        "beats Euclidean",
        "beats constant",
        "paper train",
        "paper test",
    ]
    for learner in FITTED:
        evals = [
            read_eval(motion_dir(built, f"motion/seed{s}") / learner / "eval.json")
            for s in TINY["motion"]["seeds"]
        ]
        train, test, interval, _, _, paper_train, paper_test = rows[row_label(learner)]
        assert train == f"{np.mean([e['train_loss'] for e in evals]):.3f}"
        assert test == f"{np.mean([e['test_loss'] for e in evals]):.3f}"
        assert interval.startswith(f"{test} [")
        if SELECTORS[learner].in_paper:
            assert paper_train == paper("table3", learner, "motion", "train_loss")
            assert paper_test == paper("table3", learner, "motion", "test_loss")
        else:
            assert paper_train == paper_test == "n/a"


def test_top1_failure_rate_is_the_cost_of_the_selected_primitive(built, summary):
    rows = first_table(summary, "### Top-k")
    for learner in FITTED:
        ev = read_eval(motion_dir(built) / learner / "eval.json")
        assert rows[row_label(learner)][0].startswith(f"{ev['test_selected_cost']:.3f} ("), learner


def test_library_statement_counts_the_primitives_of_the_data(built, summary):
    with np.load(motion_dir(built) / "data.npz") as z:
        k = z["primitives"].shape[0]
        n_test = z["test_X"].shape[0]
    assert f"Seed 0: a library of {k} primitives" in summary
    assert f"{n_test} test problems ({n_test * k} pairs)" in summary


def test_library_size_losses_are_the_evaluations_of_each_size(built, summary):
    rows = first_table(summary, "## Library-size scaling")
    sizes = TINY["motion"]["scaling"]["sizes"]
    assert rows["Method"] == [str(s) for s in sizes]
    for learner in FITTED:
        for col, size in enumerate(sizes):
            cell = motion_dir(built, f"sweeps/library_size/size~{size}")
            ev = read_eval(cell / learner / "eval.json")
            assert rows[row_label(learner)][col] == f"{ev['test_loss']:.3f}"


def test_online_rates_are_those_of_the_runs(built, summary):
    rows = first_table(summary, "## The measured online pipeline")
    runs = pd.read_csv(built / "results" / "tables" / "online.csv")
    selectors = [*FITTED, *TINY["motion"]["online"]["baselines"]]
    for method in selectors:
        r = runs[runs["method"] == method]
        assert len(r) == TINY["motion"]["online"]["n_problems"]
        success, fallback = rows[row_label(method)][:2]
        assert success == f"{r['success'].mean():.2f}"
        assert fallback == f"{r['fallback_ran'].mean():.2f}"
    assert rows["PRM* from scratch"][1] == "-"  # a planner has no fallback


def test_sweep_cells_are_means_over_seeds_of_the_cell_evaluations(built, summary):
    """Each cell: the mean over seeds and its Student-t interval, from the cell's evals."""
    level = TINY.get("intervals", {}).get("level", 0.9)  # the schema default
    rows = first_table(summary, "### `eps`")
    sweep = TINY["sweeps"]["eps"]
    for col, value in enumerate(sweep["values"]):
        cell = pd.read_csv(built / "results" / "sweeps" / "eps" / f"eps~{value}" / "evals.csv")
        for learner in sweep["learners"]:
            losses = cell.loc[cell["learner"] == learner, "test_loss"].to_numpy()
            assert len(losses) == len(TINY["synthetic"]["seeds"])
            n, mean = losses.size, losses.mean()
            half = stats.t.ppf(0.5 + level / 2, n - 1) * losses.std(ddof=1) / np.sqrt(n)
            expected = f"{mean:.3f} [{mean - half:.3f}, {mean + half:.3f}]"
            assert rows[row_label(learner)][col] == expected


def test_motion_sweep_cells_carry_the_bootstrap_over_their_test_problems(built, summary):
    rows = first_table(summary, "### `adapt_budget`")
    sweep = TINY["motion_sweeps"]["adapt_budget"]
    for col, value in enumerate(sweep["values"]):
        cell = pd.read_csv(
            built / "results" / "sweeps" / "adapt_budget" / f"max_rounds~{value}" / "evals.csv"
        )
        for learner in sweep["learners"]:
            r = cell[cell["learner"] == learner].iloc[0]
            assert r["test_loss_lo"] <= r["test_loss"] <= r["test_loss_hi"]
            expected = f"{r['test_loss']:.3f} [{r['test_loss_lo']:.3f}, {r['test_loss_hi']:.3f}]"
            assert rows[row_label(learner)][col] == expected


def test_every_linked_file_exists_and_no_tracker_words(built, summary):
    links = re.findall(r"\]\(([^)]+)\)", summary)
    assert len(links) > 20
    for link in links:
        assert (built / "results" / link).is_file(), link
    for heading in ("## Synthetic study", "## Motion study", "## Library-size", "## Sweeps"):
        assert heading in summary
    assert not re.search(r"\bissue\b", summary, re.IGNORECASE)
