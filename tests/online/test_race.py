"""The race of the library against planning from scratch."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from primsel.motion.certify import path_is_certified
from primsel.motion.features import features
from primsel.motion.planning import plan
from primsel.online.planners import plan_seed
from primsel.online.race import make_rank_fn, race, run_race
from primsel.online.scratch import LIBRARY, NOBODY, SCRATCH, ScratchWorker
from primsel.selection import EuclideanSelector
from primsel.selection.collision_count import FullScanSelector


def _until_stopped(seen: dict, limit_s: float = 30.0):
    """A side that never answers: it waits for the stop, and records that it saw it."""

    def side(stop):
        t_end = time.perf_counter() + limit_s
        while time.perf_counter() < t_end:
            if stop():
                seen["stopped"] = True
                return None
            time.sleep(0.001)
        return None

    return side


def test_the_first_answer_wins_and_stops_the_other_side():
    seen = {}

    def quick(stop):
        time.sleep(0.01)
        return "path"

    out = race({"library": quick, "scratch": _until_stopped(seen)})
    assert out.winner == "library" and out.answer == "path"
    assert seen.get("stopped") is True  # the other side saw the stop and returned
    assert out.first_s <= out.total_s
    assert set(out.side_s) == {"library", "scratch"}
    assert not any(t.name.startswith("race-") for t in threading.enumerate())


def test_a_side_that_fails_leaves_the_race_to_the_other():
    def fails(stop):
        return None

    def slow(stop):
        time.sleep(0.02)
        return 7

    out = race({"library": fails, "scratch": slow})
    assert out.winner == "scratch" and out.answer == 7


def test_no_answer_is_a_race_without_winner():
    out = race({"a": lambda stop: None, "b": lambda stop: None})
    assert out.winner is None and out.answer is None and out.first_s == out.total_s


def test_an_exception_of_a_side_is_raised_after_both_returned():
    seen = {}

    def broken(stop):
        raise RuntimeError("side failed")

    with pytest.raises(RuntimeError, match="side failed"):
        race({"library": broken, "scratch": _until_stopped(seen)})
    assert seen.get("stopped") is True


def test_rrtconnect_polls_the_stop(arm_domain, base_blocker):
    r = plan(
        base_blocker,
        arm_domain,
        planner="rrtconnect",
        time_limit_s=60.0,
        stop=lambda: True,
    )
    assert not r.solved and r.status == "stopped"
    with pytest.raises(ValueError, match="RRTConnect only"):
        plan(base_blocker, arm_domain, planner="prmstar", stop=lambda: False)


def test_the_full_scan_ranks_by_invalid_states(arm_domain, tiny_library):
    paths, problems = tiny_library
    scan = FullScanSelector()
    ranked = scan.prepare(paths, problems, arm_domain, ranked=True)
    best = scan.prepare(paths, problems, arm_domain)
    for i in range(len(problems)):
        order, counts = ranked(i)
        assert sorted(order.tolist()) == list(range(len(paths)))
        assert np.all(np.diff(counts) >= 0)
        assert int(order[0]) == best(i)[0] and int(counts[0]) == best(i)[1]


def test_the_feature_ranking_is_the_selectors_top_k(tiny_library):
    paths, problems = tiny_library
    X = features(problems)
    sel = EuclideanSelector().fit(X[:4], X, np.zeros((len(problems), 4)))
    rank = make_rank_fn(sel, X=X)
    for i in range(len(problems)):
        assert np.array_equal(rank(i, 3), sel.select_topk(X[i : i + 1], 3)[0])


def test_the_worker_plans_what_the_baseline_plans(arm_domain, tiny_library):
    # its own process, its own OMPL generator: the same seed gives the same search
    _, problems = tiny_library
    with ScratchWorker(arm_domain, problems, 0.05, cap_s=5.0) as worker:
        for i in range(4):
            worker.start(i, plan_seed(3, i))
            reply = worker.result()
            alone = plan(
                problems[i],
                arm_domain,
                seed=plan_seed(3, i),
                time_limit_s=5.0,
                planner="rrtconnect",
            )
            assert reply.solved == alone.solved
            if alone.solved:
                assert np.array_equal(reply.path, alone.path)
                assert worker.winner() == SCRATCH
                assert not worker.claim()  # the scratch side had already won


def test_a_library_claim_stops_the_worker(arm_domain, base_blocker):
    with ScratchWorker(arm_domain, [base_blocker], 0.05, cap_s=60.0) as worker:
        t0 = time.monotonic()
        worker.start(0, 1)
        assert worker.winner() == NOBODY
        time.sleep(0.05)
        assert worker.claim()
        assert worker.winner() == LIBRARY and worker.first_time() >= t0
        reply = worker.result()
        assert not reply.solved and reply.status == "stopped"
        assert time.monotonic() - t0 < 30.0  # far inside the cap: it was stopped
        with pytest.raises(RuntimeError, match="no problem"):
            worker.result()


def test_an_error_in_the_worker_is_raised_in_the_caller(arm_domain, base_blocker):
    with ScratchWorker(arm_domain, [base_blocker], 0.05, cap_s=1.0) as worker:
        worker.start(5, 1)  # no such problem
        with pytest.raises(IndexError):
            worker.result()
        worker.start(0, 1)  # the worker still serves
        assert worker.result().status == "unsolved"


@pytest.mark.parametrize(
    ("mode", "scratch_in"),
    [
        ("adapt", "process"),
        ("repair", "process"),
        ("adapt_then_repair", "process"),
        ("adapt_then_repair", "thread"),
    ],
)
def test_every_answer_of_a_race_is_certified(arm, arm_domain, tiny_library, mode, scratch_in):
    paths, problems = tiny_library
    out = run_race(
        FullScanSelector(),
        problems,
        None,
        None,
        paths,
        arm_domain,
        mode=mode,
        top_k=2,
        rrtconnect_cap_s=1.0,
        scratch_in=scratch_in,
        return_paths=True,
    )
    assert out["success"].any()
    for i, p in enumerate(out["paths"]):
        if out["success"][i]:
            pr = problems[i]
            assert path_is_certified(p, arm.lengths, pr.centres, pr.radii)
            assert np.array_equal(p[0], arm.start_q) and np.array_equal(p[-1], arm.goal_q)
        else:
            assert p is None
    won = out["library_won"]
    assert np.array_equal(out["winner"] == 1, won)
    assert np.all(out["selected"][won] >= 0) and np.all(out["selected"][~won] == -1)
    assert np.all(out["attempts"] <= 2)
    assert np.all(out["first_s"] <= out["total_s"])
    if mode == "adapt":
        assert not out["repaired"].any()


def test_the_library_side_alone_repairs_what_adaptation_cannot(arm_domain, tiny_library):
    paths, problems = tiny_library
    kw = {"top_k": 1, "rrtconnect_cap_s": 5.0, "scratch": False}
    adapt = run_race(
        FullScanSelector(), problems, None, None, paths, arm_domain, mode="adapt", **kw
    )
    both = run_race(
        FullScanSelector(),
        problems,
        None,
        None,
        paths,
        arm_domain,
        mode="adapt_then_repair",
        **kw,
    )
    # without a scratch side the library side answers alone: repairing after the
    # adaptation solves every problem the adaptation solved, and more
    assert not (adapt["success"] & ~both["success"]).any()
    assert both["success"].sum() > adapt["success"].sum()
    assert (both["library_won"] == both["success"]).all()


def test_bad_race_settings_name_the_setting(arm_domain, tiny_library):
    paths, problems = tiny_library
    with pytest.raises(ValueError, match="mode"):
        run_race(FullScanSelector(), problems, None, None, paths, arm_domain, mode="fix")
    with pytest.raises(ValueError, match="top_k"):
        run_race(FullScanSelector(), problems, None, None, paths, arm_domain, top_k=0)
    with pytest.raises(ValueError, match="scratch_in"):
        run_race(FullScanSelector(), problems, None, None, paths, arm_domain, scratch_in="gpu")
