"""The summary's clause on the planned library, from a planning summary."""

from primsel.report.planning import library_statement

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
