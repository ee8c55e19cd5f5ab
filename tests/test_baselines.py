"""The baselines of issue 4 (not from the paper): NCA, Lightning-style retrieval, full scan."""

from __future__ import annotations

import math

import numpy as np
import pytest

from primsel.baselines import (
    BASELINES,
    CollisionCountSelector,
    FullScanSelector,
    LightningSelector,
    NCASelector,
    make_baseline,
)
from primsel.evaluation import adaptation_loss
from primsel.learners import LEARNERS, EuclideanSelector, PrimitiveSelector, load_learner
from primsel.motion.arm import Arm, path_collision_mask
from primsel.motion.problems import Problem, ProblemSampler

# --------------------------------------------------------------------------- NCA


def _dim0_points(r, P, n: int, noise: float = 5.0):
    """Points and costs: the cost depends on feature 0 only (|x_0 - p_0|)."""
    X = np.column_stack([r.uniform(0.0, 1.0, n), r.uniform(-noise, noise, n)])
    return X, np.abs(X[:, :1] - P[None, :, 0])


@pytest.fixture(scope="module")
def dim0():
    """5 primitives spread along feature 0; feature 1 is wide noise that misleads Euclidean."""
    r = np.random.default_rng(0)
    P = np.column_stack([np.linspace(0.0, 1.0, 5), r.uniform(-5.0, 5.0, 5)])
    X, cost = _dim0_points(r, P, 400)
    T, T_cost = _dim0_points(r, P, 400)
    return P, X, cost, T, T_cost


def test_nca_beats_euclidean_and_drops_the_noise_dimension(dim0):
    P, X, cost, T, T_cost = dim0
    nca = NCASelector().fit(P, X, cost)
    euc = EuclideanSelector().fit(P, X, cost)
    loss_nca = adaptation_loss(T_cost, nca.select(T))["loss"]
    loss_euc = adaptation_loss(T_cost, euc.select(T))["loss"]
    assert loss_nca < 0.5 * loss_euc
    assert loss_nca < 0.02
    M = nca.M_
    assert M[1, 1] < 0.01 * M[0, 0]  # the noise dimension is down-weighted
    assert nca.fit_report_["n_classes"] == 5
    assert nca.fit_report_["n_iter"] >= 1


def test_nca_metric_is_psd_and_factored(dim0):
    P, X, cost, T, _ = dim0
    nca = NCASelector(n_components=1).fit(P, X, cost)
    M = nca.M_
    assert np.allclose(M, M.T)
    assert np.linalg.eigvalsh(M).min() >= -1e-12
    L = nca.L_
    assert np.allclose(L.T @ L, M)
    assert L.shape[0] == 1  # rank of A^T A with one component
    # selection is the nearest primitive in the mapped space (k-d tree == brute force)
    assert np.array_equal(nca.select(T), np.argmin(nca.distances(T), axis=1))


def test_nca_save_load_round_trip(dim0, tmp_path):
    P, X, cost, T, _ = dim0
    nca = NCASelector(max_iter=20, random_state=3).fit(P, X, cost)
    nca.save(tmp_path / "nca.npz")
    for loader in (load_learner, NCASelector.load, PrimitiveSelector.load):
        back = loader(tmp_path / "nca.npz")
        assert isinstance(back, NCASelector)
        assert back.get_params() == nca.get_params()
        assert np.array_equal(back.M_, nca.M_)
        assert np.array_equal(back.select(T), nca.select(T))
        assert back.fit_report_ == nca.fit_report_
    with pytest.raises(TypeError, match="not a EuclideanSelector"):
        EuclideanSelector.load(tmp_path / "nca.npz")


def test_nca_is_not_a_paper_learner():
    assert "nca_global" not in LEARNERS
    assert BASELINES["nca_global"] is NCASelector
    assert isinstance(make_baseline("nca_global", max_iter=5), NCASelector)
    with pytest.raises(ValueError, match="unknown baseline"):
        make_baseline("lmnn_global")


def test_nca_degenerate_inputs_do_not_crash():
    r = np.random.default_rng(5)
    P = r.random((4, 3))
    X = r.random((30, 3))
    cost = np.full((30, 4), np.nan)
    cost[:, 0] = 1.0
    cost[:, 1] = 2.0
    cost[0, 1] = 0.5  # primitive 1 is optimal for point 0 only: a one-member class
    cost[1, :] = np.nan  # a point without edges
    # primitives 2 and 3 have no edge at all: never optimal
    nca = NCASelector(max_iter=10).fit(P, X, cost)
    rep = nca.fit_report_
    assert rep["n_primitives_never_optimal"] == 2
    assert rep["n_singleton_classes"] == 1
    assert rep["n_unlabelled_points"] == rep["n_points_without_edges"] == 1
    assert rep["n_labelled_points"] == 29
    assert rep["n_classes"] == 2
    assert len(rep["warnings"]) == 3
    assert nca.select(X).shape == (30,)
    assert np.all(np.isfinite(nca.M_))


@pytest.mark.parametrize("n_points", [1, 30])
def test_nca_single_class_falls_back_to_identity(n_points):
    r = np.random.default_rng(6)
    P = r.random((3, 2))
    X = r.random((n_points, 2))
    cost = np.ones((n_points, 3))
    cost[:, 2] = 0.0  # every point prefers primitive 2
    nca = NCASelector().fit(P, X, cost)
    assert nca.fit_report_["n_identity_fallback"] == 1
    assert np.allclose(nca.M_, np.eye(2))


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"n_components": 3}, "exceeds the feature dimension"),
        ({"n_components": 0}, "n_components"),
        ({"max_iter": 0}, "max_iter"),
        ({"tol": -1.0}, "tol"),
        ({"init": "nope"}, "init"),
    ],
)
def test_nca_validates_parameters(dim0, params, match):
    P, X, cost, _, _ = dim0
    with pytest.raises(ValueError, match=match):
        NCASelector(**params).fit(P, X, cost)


# --------------------------------------------------------------------------- collision counting

RES = 0.05


@pytest.fixture(scope="module")
def arm():
    return Arm()


@pytest.fixture(scope="module")
def two_paths(arm):
    """The straight start-goal sweep over the top, and a path that folds the arm to pass."""
    s, g = arm.start_q, arm.goal_q
    f = 2.9
    folded = np.stack(
        [
            s,
            [math.pi / 4, -f, f, -f],
            [3 * math.pi / 4, -f, f, -f],
            [3 * math.pi / 4, math.pi / 4, f, -f],
            g,
        ]
    )
    return [np.stack([s, g]), folded]


def _n_invalid(path, problem, arm):
    return int(path_collision_mask(path, RES, arm.lengths, problem.centres, problem.radii).sum())


def test_full_scan_picks_a_free_path_when_one_exists(two_paths, arm):
    blocks_straight = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))
    far_away = Problem(np.array([[0.0, -1.1]]), np.array([0.05]))
    # preconditions of the hand-built scene
    assert _n_invalid(two_paths[0], blocks_straight, arm) > 0
    assert _n_invalid(two_paths[1], blocks_straight, arm) == 0
    assert _n_invalid(two_paths[0], far_away, arm) == _n_invalid(two_paths[1], far_away, arm) == 0

    idx, invalid, seconds = FullScanSelector(resolution=RES).select_problems(
        two_paths, [blocks_straight, far_away], arm
    )
    assert idx.tolist() == [1, 0]  # the free one; on a tie the lowest index
    assert invalid.tolist() == [0, 0]
    assert seconds.shape == (2,) and np.all(seconds > 0)


def test_full_scan_counts_match_the_readable_check(two_paths, arm):
    sampler = ProblemSampler()
    problems = sampler.sample_many(11, "baselines-test", range(12))
    problems.append(Problem(np.array([[0.0, 0.12]]), np.array([0.05])))  # blocks both
    idx, invalid, _ = CollisionCountSelector(None, resolution=RES).select_problems(
        two_paths, problems, arm
    )
    for i, p in enumerate(problems):
        counts = [_n_invalid(path, p, arm) for path in two_paths]
        assert idx[i] == int(np.argmin(counts))
        assert invalid[i] == min(counts)
    assert invalid[-1] > 0  # nothing free: still the fewest invalid states


@pytest.fixture(scope="module")
def small_library(two_paths, arm):
    """12 paths: the two above and 10 random waypoint paths from start to goal."""
    r = np.random.default_rng(2)
    paths = list(two_paths)
    s, g = arm.start_q, arm.goal_q
    for _ in range(10):
        t = np.linspace(0.0, 1.0, 5)[1:-1, None]
        mid = s + t * (g - s) + r.normal(0.0, 0.8, (3, 4))
        paths.append(np.vstack([s, np.clip(mid, -math.pi, math.pi), g]))
    problems = ProblemSampler().sample_many(4, "baselines-lightning", range(15))
    return paths, problems


@pytest.mark.parametrize("extra", [0, 5])
def test_lightning_with_the_whole_library_is_the_full_scan(small_library, arm, extra):
    paths, problems = small_library
    full = FullScanSelector(resolution=RES).select_problems(paths, problems, arm)
    light = LightningSelector(n_candidates=len(paths) + extra, random_state=9).select_problems(
        paths, problems, arm
    )
    assert np.array_equal(full[0], light[0])
    assert np.array_equal(full[1], light[1])


def test_lightning_is_deterministic_and_seeded(small_library, arm):
    paths, problems = small_library
    m = len(paths)
    a, b, c = (LightningSelector(n_candidates=4, random_state=s) for s in (0, 0, 1))
    cand_a = [a.candidates(m, q).tolist() for q in range(20)]
    assert cand_a == [b.candidates(m, q).tolist() for q in range(20)]
    assert cand_a != [c.candidates(m, q).tolist() for q in range(20)]
    assert all(len(set(x)) == 4 and x == sorted(x) for x in cand_a)
    assert len({tuple(x) for x in cand_a}) > 1  # keyed by the query id too

    res_a = a.select_problems(paths, problems, arm)
    res_b = b.select_problems(paths, problems, arm)
    assert np.array_equal(res_a[0], res_b[0]) and np.array_equal(res_a[1], res_b[1])
    # the chosen path is among the query's candidates and the best of them
    for i, p in enumerate(problems):
        cand = a.candidates(m, i)
        assert res_a[0][i] in cand
        assert res_a[1][i] == min(_n_invalid(paths[j], p, arm) for j in cand)
    # a query keeps its candidates in another batch (stable ids)
    sub = a.select_problems(paths, problems[5:8], arm, query_ids=[5, 6, 7])
    assert np.array_equal(sub[0], res_a[0][5:8])


def test_lightning_never_beats_the_full_scan(small_library, arm):
    paths, problems = small_library
    full = FullScanSelector().select_problems(paths, problems, arm)
    light = LightningSelector(n_candidates=3).select_problems(paths, problems, arm)
    assert np.all(light[1] >= full[1])


def test_collision_count_validates_inputs(two_paths, arm):
    p = Problem(np.array([[0.0, 0.8]]), np.array([0.15]))
    sel = FullScanSelector()
    with pytest.raises(ValueError, match="n_candidates"):
        CollisionCountSelector(n_candidates=0)
    with pytest.raises(ValueError, match="integer n_candidates"):
        LightningSelector(n_candidates=None)
    with pytest.raises(ValueError, match="resolution"):
        FullScanSelector(resolution=0.0)
    with pytest.raises(ValueError, match="random_state"):
        LightningSelector(random_state=-1)
    with pytest.raises(ValueError, match="non-empty"):
        sel.select_problems([], [p], arm)
    with pytest.raises(ValueError, match="None"):
        sel.select_problems([two_paths[0], None], [p], arm)
    with pytest.raises(ValueError, match="shape"):
        sel.select_problems([np.zeros((3, 2))], [p], arm)
    with pytest.raises(TypeError, match="Problem"):
        sel.select_problems(two_paths, [np.zeros((1, 2))], arm)
    with pytest.raises(TypeError, match="Arm"):
        sel.select_problems(two_paths, [p], None)
    with pytest.raises(ValueError, match="query ids"):
        sel.select_problems(two_paths, [p], arm, query_ids=[0, 1])
    with pytest.raises(ValueError, match="query ids"):
        sel.select_problems(two_paths, [p], arm, query_ids=[-1])


def test_registry_names():
    assert set(BASELINES) == {"nca_global", "lightning", "fullscan"}
    assert not set(BASELINES) & set(LEARNERS)
    assert make_baseline("lightning").n_candidates == 10
    assert make_baseline("fullscan").n_candidates is None
