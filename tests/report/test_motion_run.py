"""The summary's clauses on the planned library and the cost matrices, from their summaries."""

from primsel.report.motion_run import costs_statement, library_statement

PLANNING = {
    "library_size": 100,
    "pool_size": 200,
    "n_candidates_planned": 340,
    "n_candidates_considered": 317,
    "n_solved": 327,
    "n_unsolved_discarded": 10,
    "distinct_paths": True,
    "n_duplicates": 107,
    "vertices_mean": 7999.6,
    "path_cost_mean": 3.14159,
}


def test_states_the_candidates_taken_and_what_was_skipped():
    text = library_statement(PLANNING)
    assert text.startswith("a library of 100 primitives, the first of a pool of 200 (")
    assert "PRM* solved 327 of 340 planned candidates" in text
    assert "took the first 317 candidates, skipping 10 unsolved and 107 whose path repeats" in text
    assert "8000 roadmap vertices and path length 3.142 on average)" in text


def test_paper_literal_pool_says_the_repeats_are_kept():
    text = library_statement({**PLANNING, "distinct_paths": False, "n_duplicates": 34})
    assert "skipping 10 unsolved, and keeping 34 whose path repeats an earlier one" in text
    assert "distinct_paths: false" in text


def test_a_summary_without_the_new_counts_still_reads():
    old = {k: v for k, v in PLANNING.items() if k not in ("pool_size", "n_duplicates")}
    text = library_statement(old)
    assert text.startswith("a library of 100 primitives (PRM* solved")
    assert "repeat" not in text and "skipping 10 unsolved;" in text


TRAIN = {"n_problems": 500, "n_pairs": 10000, "mean_rate": 0.25}
TEST = {
    "n_problems": 500,
    "n_pairs": 50000,
    "mean_rate": 0.3125,
    "colliding_fraction": 0.6,
    "problems_no_primitive_adapts": 3,
    "fraction_graded_of_colliding": 0.7,
    "successful_trials": 800,
    "successful_trials_uncertified": 20,
}


def test_costs_clause_states_graded_pairs_and_uncertified_successes():
    text = costs_statement(TRAIN, TEST)
    assert "500 test problems (50000 pairs); mean failure rate 0.250 (train), 0.312" in text
    assert "60% of the test pairs collide at the first check, 70% of those" in text
    assert "of 800 successful test trials, 20 (2.5%) end on a path" in text


def test_costs_clause_of_an_older_run_leaves_the_new_counts_out():
    old = {k: v for k, v in TEST.items() if not k.startswith(("fraction_graded", "successful"))}
    text = costs_statement(TRAIN, old)
    assert "graded" not in text and "certified" not in text
    assert text.endswith("test problems where no primitive ever adapts: 3")
