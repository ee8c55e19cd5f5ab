"""The study pipeline helpers behind the library-size scaling: prefixes, pairs, assembly."""

from __future__ import annotations

import numpy as np
import pytest

from primsel.motion.adaptation import AdaptParams
from primsel.motion.costs import assemble_data, cost_pairs, cost_shard
from primsel.motion.features import features
from primsel.motion.planar_arm import ProblemSampler
from primsel.motion.planning import path_length
from primsel.motion.problem_files import pack_paths, pack_problems
from primsel.motion.problems import Problem
from primsel.motion.study import (
    PATH_TOLERANCE,
    STATUS_CODES,
    build_library,
    library_prefix,
    library_problems,
    plan_shard,
    same_path,
)


def fake_library(problems, paths, d=3):
    return {
        "candidate_ids": np.arange(len(paths), dtype=np.int64) * 2,
        "X": np.arange(len(paths) * d, dtype=float).reshape(len(paths), d),
        **{f"problem_{k}": v for k, v in pack_problems(problems).items()},
        **pack_paths(paths),
    }


def test_library_prefix_cuts_rows_and_packed_paths(tiny_library):
    paths, problems = tiny_library
    lib = fake_library(problems[:4], paths)
    pre = library_prefix(lib, 2)
    assert pre["X"].shape[0] == 2 and pre["candidate_ids"].tolist() == [0, 2]
    assert pre["path_offsets"].tolist() == lib["path_offsets"][:3].tolist()
    np.testing.assert_array_equal(pre["path_points"], np.concatenate(paths[:2]))
    np.testing.assert_array_equal(pre["problem_radii"], lib["problem_radii"][:2])
    full = library_prefix(lib, 4)
    for key, value in lib.items():
        np.testing.assert_array_equal(full[key], value)
    for bad in (0, 5, 2.0):
        with pytest.raises(ValueError, match="prefix"):
            library_prefix(lib, bad)


def test_scaling_pairs_reproduce_the_main_edges_and_add_only_new_test_columns():
    main = cost_pairs("train", 3, 6, 10, 4)
    again = cost_pairs("train", 3, 6, 10, 4, first_test_primitive=10)
    for a, b in zip(main, again, strict=True):
        np.testing.assert_array_equal(a, b)
    prob, prim = cost_pairs("train", 3, 6, 25, 4)
    assert prim.max() < 25 and np.bincount(prob).tolist() == [4] * 6
    prob, prim = cost_pairs("test", 3, 5, 14, 4, first_test_primitive=10)
    assert sorted(set(zip(prob.tolist(), prim.tolist(), strict=True))) == [
        (i, j) for i in range(5) for j in range(10, 14)
    ]
    assert cost_pairs("test", 3, 5, 8, 4, first_test_primitive=10)[0].size == 0  # nothing new
    full = cost_pairs("test", 3, 2, 3, 4)
    assert full[0].tolist() == [0, 0, 0, 1, 1, 1] and full[1].tolist() == [0, 1, 2] * 2
    with pytest.raises(ValueError, match="split"):
        cost_pairs("valid", 3, 5, 8, 4)


def test_a_pairs_cost_does_not_depend_on_which_shard_computes_it(tiny_library, arm_domain):
    """Why columns can be reused between library sizes: costs are keyed by stable ids."""
    paths, problems = tiny_library
    params = AdaptParams(max_rounds=15)
    kw = {"split": "test", "seed": 1, "n_trials": 10, "params": params, "domain": arm_domain}
    prob, prim = (a.ravel() for a in np.meshgrid(range(len(problems)), range(len(paths))))
    every, _ = cost_shard(paths, problems, prob, prim, **kw)
    rate = every["rate"]
    graded = np.flatnonzero(every["colliding"] & (rate > 0) & (rate < 1))
    assert graded.size >= 2  # pairs whose rate the random trials decide
    k, other = graded[0], graded[-1]
    alone, _ = cost_shard(paths, problems, prob[[k]], prim[[k]], **kw)
    assert alone["colliding"][0] and 0 < alone["rate"][0] < 1
    # in a shard of its own with one other pair, listed after it
    pair, _ = cost_shard(paths, problems, prob[[other, k]], prim[[other, k]], **kw)
    for key in ("rate", "mean_rounds", "mean_checks", "cap_hits"):
        assert alone[key][0] == every[key][k] == pair[key][1], key
    assert pair["rate"][0] == rate[other]


# --------------------------------------------------------------------------- the library

#: no obstacle within the arm's reach (1.0): every path in the joint box is free
FREE = Problem(np.array([[1.15, -1.15]]), np.array([0.05]))


def _candidates(paths, problems=None):
    """A planning shard file of the given paths (None: unsolved) and its problems file."""
    problems = problems or [FREE] * len(paths)
    solved = np.array([p is not None for p in paths])
    shard = {
        "ids": np.arange(len(paths), dtype=np.int64),
        "solved": solved,
        "cost": np.array([path_length(p) if p is not None else np.nan for p in paths]),
        "vertices": np.full(len(paths), 50, dtype=np.int64),
        "repaired": np.zeros(len(paths), dtype=bool),
        "status": np.where(solved, STATUS_CODES["solved"], STATUS_CODES["unsolved"]),
        **pack_paths(paths),
    }
    arrays = {f"library_{k}": v for k, v in pack_problems(problems).items()}
    arrays["library_X"] = np.arange(len(paths), dtype=float)[:, None] * np.ones((1, 3))
    return shard, arrays


def _split(shard, at):
    """The shard as two shard files, the second holding the first ``at`` candidates."""
    offsets = shard["path_offsets"]
    parts = []
    for ids in (np.arange(at, shard["ids"].size), np.arange(at)):
        part = {
            k: shard[k][ids] for k in ("ids", "solved", "cost", "vertices", "repaired", "status")
        }
        paths = [shard["path_points"][offsets[i] : offsets[i + 1]] for i in ids]
        part.update(pack_paths([p if p.size else None for p in paths]))
        parts.append(part)
    return parts


@pytest.fixture(scope="module")
def candidate_paths(arm):
    """Candidates 0..7: S, A, S, unsolved, B, S + 1e-12, A + 1e-6, C (S the straight path)."""
    s = np.stack([arm.start_q, arm.goal_q])
    mid = (arm.start_q + arm.goal_q) / 2
    a = np.stack([arm.start_q, mid + [0.3, 0, 0, 0], arm.goal_q])
    b = np.stack([arm.start_q, mid + [0, 0.4, 0, 0], mid + [0, 0, 0.4, 0], arm.goal_q])
    c = np.stack([arm.start_q, mid - [0.3, 0, 0, 0], arm.goal_q])
    a_moved = a.copy()
    a_moved[1, 2] += 1e-6  # beyond the tolerance: another primitive
    s_moved = s + 1e-12  # within it: the same one
    return [s, a, s.copy(), None, b, s_moved, a_moved, c]


def test_same_path_tolerance(candidate_paths):
    s, a, _, _, b, s_moved, a_moved, c = candidate_paths
    assert PATH_TOLERANCE == 1e-9
    assert same_path(s, s_moved) and same_path(s_moved, s)
    assert not same_path(a, a_moved)
    assert not same_path(s, a) and not same_path(a, b) and not same_path(a, c)
    assert same_path(a, a_moved, tol=1e-5)


def test_library_skips_and_counts_repeated_paths_in_id_order(candidate_paths, arm_domain):
    shard, arrays = _candidates(candidate_paths)
    lib, summary, _ = build_library(_split(shard, 3), arrays, 4, arm_domain, 0.05)
    # 2 repeats S and 5 repeats it within 1e-12; 6 differs from 1 by 1e-6: kept
    assert lib["candidate_ids"].tolist() == [0, 1, 4, 6]
    stored = library_prefix(lib, 4)
    offsets = stored["path_offsets"]
    for j, i in enumerate([0, 1, 4, 6]):
        path = stored["path_points"][offsets[j] : offsets[j + 1]]
        np.testing.assert_array_equal(path, candidate_paths[i])
    np.testing.assert_array_equal(lib["X"], arrays["library_X"][[0, 1, 4, 6]])
    assert summary["n_candidates_considered"] == 7
    assert summary["n_duplicates"] == 2 and summary["n_unsolved_discarded"] == 1
    assert summary["n_solved"] == 7 and summary["distinct_paths"] is True
    # the largest pool the candidates give: every distinct path, the last one (7) included
    lib, summary, _ = build_library([shard], arrays, 5, arm_domain, 0.05)
    assert lib["candidate_ids"].tolist() == [0, 1, 4, 6, 7]
    assert summary["n_duplicates"] == 2 and summary["n_candidates_considered"] == 8


def test_paper_literal_library_keeps_repeated_paths(candidate_paths, arm_domain):
    shard, arrays = _candidates(candidate_paths)
    lib, summary, _ = build_library([shard], arrays, 4, arm_domain, 0.05, distinct_paths=False)
    assert lib["candidate_ids"].tolist() == [0, 1, 2, 4]  # the first solved ones
    assert summary["n_duplicates"] == 1 and summary["distinct_paths"] is False
    assert summary["n_candidates_considered"] == 5 and summary["n_unsolved_discarded"] == 1
    lib, _, _ = build_library([shard], arrays, 7, arm_domain, 0.05, distinct_paths=False)
    assert lib["candidate_ids"].tolist() == [0, 1, 2, 4, 5, 6, 7]


def test_too_few_distinct_paths_is_an_error_that_says_so(candidate_paths, arm_domain):
    shard, arrays = _candidates(candidate_paths)
    with pytest.raises(ValueError, match=r"only 5 of 8 .*7 solved, 2 skipped as repeated paths"):
        build_library([shard], arrays, 6, arm_domain, 0.05)
    with pytest.raises(ValueError, match="library_candidates"):
        build_library([shard], arrays, 6, arm_domain, 0.05)
    with pytest.raises(ValueError, match=r"only 7 of 8 .*\(7 solved\), but 8"):
        build_library([shard], arrays, 8, arm_domain, 0.05, distinct_paths=False)


def test_time_mode_never_stores_an_unsolvable_problem(arm_domain, base_blocker):
    problems = [base_blocker, FREE, base_blocker, FREE]
    cfg = {"termination": "time", "time_limit_s": 0.1, "n_vertices": 3, "simplify": True}
    shard, _ = plan_shard(problems, [0, 1, 2], arm_domain, 0, cfg, 0.05)
    assert shard["solved"].tolist() == [False, True, False]
    assert shard["status"][0] == STATUS_CODES["unsolved"]
    assert shard["path_offsets"].tolist()[:2] == [0, 0]  # no path stored for candidate 0
    _, arrays = _candidates([None, None, None], problems[:3])
    lib, summary, _ = build_library([shard], arrays, 1, arm_domain, 0.05)
    assert lib["candidate_ids"].tolist() == [1]
    assert summary["n_unsolved_discarded"] == 1 and summary["n_candidates_considered"] == 2
    with pytest.raises(ValueError, match=r"only 1 of 3 .*\(1 solved"):
        build_library([shard], arrays, 2, arm_domain, 0.05)


@pytest.fixture(scope="module")
def planned_library(arm_domain):
    """A library of 4 distinct PRM* paths from 10 sampled candidates (vertices mode)."""
    problems = ProblemSampler().sample_many(5, "library", range(10))
    cfg = {"termination": "vertices", "time_limit_s": 1.0, "n_vertices": 400, "simplify": True}
    shard, _ = plan_shard(problems, range(10), arm_domain, 5, cfg, 0.05)
    arrays = {f"library_{k}": v for k, v in pack_problems(problems).items()}
    arrays["library_X"] = features(problems)
    lib, summary, _ = build_library([shard], arrays, 4, arm_domain, 0.05)
    return lib, summary


def test_planned_library_paths_are_distinct(planned_library):
    lib, _ = planned_library
    offsets = lib["path_offsets"]
    paths = [lib["path_points"][a:b] for a, b in zip(offsets[:-1], offsets[1:], strict=True)]
    for i in range(len(paths)):
        for j in range(i):
            assert not same_path(paths[i], paths[j]), (i, j)
    assert sum(p.shape[0] > 2 for p in paths) >= 3  # at most one is the straight path


def test_a_primitive_adapted_to_its_own_problem_costs_zero(planned_library, arm_domain):
    lib, _ = planned_library
    problems = library_problems(lib, arm_domain)
    offsets = lib["path_offsets"]
    paths = [lib["path_points"][a:b] for a, b in zip(offsets[:-1], offsets[1:], strict=True)]
    ids = np.arange(len(paths))
    kw = {"split": "test", "seed": 0, "n_trials": 20, "params": AdaptParams(), "domain": arm_domain}
    own, timing = cost_shard(paths, problems, ids, ids, **kw)
    assert own["rate"].tolist() == [0.0] * len(paths)
    assert own["mean_rounds"].tolist() == [0.0] * len(paths)
    assert not own["colliding"].any() and not own["endpoint_collisions"].any()
    # the same paths in the other primitives' problems do collide somewhere
    others, _ = cost_shard(paths, problems, ids, (ids + 1) % ids.size, **kw)
    assert others["colliding"].any()


def _shard(pairs, rates):
    prob, prim = (np.array(c, dtype=np.int64) for c in zip(*pairs, strict=True))
    n = len(pairs)
    return {
        "pair_problem": prob,
        "pair_primitive": prim,
        "rate": np.asarray(rates, dtype=float),
        "colliding": np.ones(n, dtype=bool),
        "endpoint_collisions": np.zeros(n, dtype=bool),
        "cap_hits": np.zeros(n, dtype=np.int64),
        "mean_rounds": np.ones(n),
        "mean_checks": np.full(n, 7.0),
    }


def _problem_arrays(problems, n_train, n_test):
    out = {"grid": np.zeros((4, 2))}
    for split, chunk in (("train", problems[:n_train]), ("test", problems[n_train:][:n_test])):
        for k, v in pack_problems(chunk).items():
            out[f"{split}_{k}"] = v
        out[f"{split}_X"] = np.ones((len(chunk), 3))
    return out


def test_assemble_data_keeps_the_library_columns_and_counts_rows_without_edges(tiny_library):
    paths, problems = tiny_library
    lib = library_prefix(fake_library(problems[:4], paths), 2)
    arrays = _problem_arrays(problems, 3, 2)
    # training: problem 0 has edges 0 and 3 (3 lies beyond the library), problem 2 only 3
    train = _shard([(0, 0), (0, 3), (1, 1), (2, 3)], [0.2, 0.9, 1.0, 0.0])
    test = _shard([(i, j) for i in range(2) for j in range(4)], np.linspace(0, 1, 8))
    data, summary = assemble_data(arrays, lib, [train], [test])
    assert data["test_cost"].shape == (2, 2) and data["train_cost"].shape == (3, 2)
    np.testing.assert_array_equal(data["test_cost"], np.linspace(0, 1, 8).reshape(2, 4)[:, :2])
    np.testing.assert_array_equal(data["train_cost"][0], [0.2, np.nan])
    assert np.isnan(data["train_cost"][2]).all()
    assert summary["train"]["problems_without_edges"] == 1
    assert summary["train"]["n_pairs"] == 2
    np.testing.assert_array_equal(data["primitives"], lib["X"])
    with pytest.raises(ValueError, match="2 of 4 .* missing"):
        assemble_data(arrays, lib, [train], [_shard([(0, 0), (0, 1)], [0.0, 0.5])])
