import numpy as np
import pandas as pd
import pytest

from primsel.report.tables import compare_with_paper, paper_layout_markdown, summarise


def _records():
    out = []
    for seed, (a, b) in enumerate([(0.1, 0.5), (0.3, 0.7), (0.2, 0.6)]):
        out.append(
            dict(
                learner="euclidean",
                dataset="basic",
                seed=seed,
                test_loss=a,
                train_loss=a,
                test_accuracy=0.5,
            )
        )
        out.append(
            dict(
                learner="random",
                dataset="basic",
                seed=seed,
                test_loss=b,
                train_loss=b,
                test_accuracy=0.1,
            )
        )
    return out


def test_summary_is_mean_and_sample_std_in_paper_order():
    s = summarise(_records())
    assert list(s["learner"]) == ["random", "euclidean"]  # the paper's row order
    row = s.set_index("learner").loc["euclidean"]
    assert row["test_loss_mean"] == pytest.approx(0.2)
    assert row["test_loss_std"] == pytest.approx(np.std([0.1, 0.3, 0.2], ddof=1))
    assert row["n_seeds"] == 3
    md = paper_layout_markdown(s, "test_loss", ["basic"], "T")
    assert "| Euclidean | 0.200 ± 0.100 |" in md


def test_comparison_flags_misses_beyond_two_std():
    s = summarise(_records())
    paper = pd.DataFrame(
        [
            ("table1", "euclidean", "basic", "test_loss", 0.25),
            ("table1", "random", "basic", "test_loss", 0.9),
        ],
        columns=["table", "learner", "dataset", "metric", "value"],
    )
    cmp = compare_with_paper(s, paper, "table1").set_index("learner")
    assert not cmp.loc["euclidean", "beyond_2std"]  # |0.2 - 0.25| < 2 * 0.1
    assert cmp.loc["random", "beyond_2std"]  # |0.6 - 0.9| > 2 * 0.1
    assert cmp.loc["random", "ratio"] == pytest.approx(0.6 / 0.9)
