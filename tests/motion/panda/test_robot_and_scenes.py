"""The vendored data, the Panda's arrays and kinematics, and the problems' obstacle arrays."""

import importlib.util
import shutil

import numpy as np
import pytest
import yaml
import yourdfpy
from scipy.spatial.transform import Rotation

from primsel.motion.panda.data import REPO_DATA_DIR, data_file, manifest
from primsel.motion.panda.kinematics import sphere_centres
from primsel.motion.panda.oracle import sphere_centres_np
from primsel.motion.panda.robot import READY, panda_model
from primsel.motion.panda.scenes import (
    SCENARIOS,
    VARYING_START,
    PandaScene,
    load_problem,
    load_scenario,
    parse_problem,
    quaternion_matrix,
)

REPO = REPO_DATA_DIR.parents[1]


@pytest.fixture(scope="module")
def model():
    return panda_model()


def test_every_vendored_file_matches_the_manifest_and_the_fetch_script_covers_it():
    spec = importlib.util.spec_from_file_location(
        "fetch", REPO / "scripts/fetch_motionbenchmaker.py"
    )
    fetch = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fetch)
    sums = manifest(REPO_DATA_DIR)
    assert fetch.check(REPO_DATA_DIR, sums) == []
    assert set(fetch.FROM_SDIST) | {
        "LICENSE-MotionBenchMaker.txt",
        "LICENSE-robowflex_resources.txt",
    } == set(sums)
    assert (REPO_DATA_DIR / "README.md").is_file()
    size = sum((REPO_DATA_DIR / name).stat().st_size for name in sums)
    assert size < 1_000_000  # small enough for git


def test_a_changed_file_is_refused(tmp_path):
    for name in ("SHA256SUMS", "panda.srdf"):
        shutil.copy(REPO_DATA_DIR / name, tmp_path / name)
    original = (REPO_DATA_DIR / "panda.srdf").read_bytes()
    assert data_file("panda.srdf", tmp_path) == original
    (tmp_path / "panda.srdf").write_bytes(original + b" ")
    with pytest.raises(ValueError, match="SHA-256"):
        data_file("panda.srdf", tmp_path)
    with pytest.raises(KeyError):
        data_file("nothing.txt", tmp_path)


def test_the_model_has_the_spherised_panda_and_the_srdfs_enabled_pairs(model):
    assert model.joint_names == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert len(model.sphere_radius) == 59
    assert model.sphere_radius.min() == pytest.approx(0.012)
    assert model.sphere_radius.max() == pytest.approx(0.08)
    np.testing.assert_allclose(model.lower[[0, 3, 5]], [-2.9671, -3.1416, -0.0873])
    np.testing.assert_allclose(model.upper[[0, 3, 5]], [2.9671, 0.0873, 3.8223])
    # 11 links carry spheres; the SRDF disables 34 of their 55 pairs
    assert len(model.link_names) == 11 and model.self_pairs.shape == (21, 2)
    names = {frozenset((model.link_names[a], model.link_names[b])) for a, b in model.self_pairs}
    assert frozenset(("panda_link0", "panda_hand")) in names
    assert frozenset(("panda_link6", "panda_link7")) not in names  # adjacent
    # the hand and the fingers ride on the last joint's frame
    frame = dict(zip(model.link_names, model.link_frame, strict=True))
    assert frame["panda_hand"] == frame["panda_leftfinger"] == 7 and frame["panda_link0"] == 0


def yourdfpy_centres(urdf, model, q):
    """Sphere centres from yourdfpy's own forward kinematics, in the model's order."""
    urdf.update_cfg(q)
    out = []
    for link in model.link_names:
        T = urdf.get_transform(link, urdf.base_link)
        out += [(T @ c.origin)[:3, 3] for c in urdf.link_map[link].collisions]
    return np.array(out)


def test_forward_kinematics_equals_yourdfpys_on_random_configurations(model):
    urdf = yourdfpy.URDF.load(
        str(REPO_DATA_DIR / "panda_spherized.urdf"), build_scene_graph=True, load_meshes=False
    )
    g = np.random.default_rng(0)
    Q = np.vstack([READY, g.uniform(model.lower, model.upper, (150, 7))])
    kernel = model.kernel()
    out = np.empty((59, 3))
    X_np = sphere_centres_np(model, Q)
    for i, q in enumerate(Q):
        ref = yourdfpy_centres(urdf, model, q)
        sphere_centres(kernel, q, out)
        np.testing.assert_allclose(out, ref, rtol=0, atol=1e-9)
        np.testing.assert_allclose(X_np[i], ref, rtol=0, atol=1e-9)
    # the centres really move: the configurations are not degenerate
    assert np.ptp(X_np[:, -1, :], axis=0).min() > 0.5


def test_axis_bounds_cover_the_motion_of_every_sphere_centre(model):
    """Turning joint j alone by a small angle moves no centre of link k farther than
    axis_bound[k, j] times the angle."""
    bound = model.kernel().axis_bound
    g = np.random.default_rng(1)
    Q = g.uniform(model.lower, model.upper, (200, 7))
    h = 1e-6
    X = sphere_centres_np(model, Q)
    for j in range(7):
        dQ = Q.copy()
        dQ[:, j] += h
        speed = np.linalg.norm(sphere_centres_np(model, dQ) - X, axis=2) / h  # (p, S)
        allowed = bound[model.sphere_link, j]
        assert np.all(speed <= allowed[None] * (1 + 1e-5) + 1e-9)
    assert np.all(bound[model.link_frame == 0] == 0)


def test_quaternions_are_x_y_z_w_rotations():
    g = np.random.default_rng(2)
    for quat in g.normal(size=(20, 4)):
        np.testing.assert_allclose(
            quaternion_matrix(quat), Rotation.from_quat(quat).as_matrix(), atol=1e-12
        )


EXPECTED_COUNTS = {  # (boxes, capsules) per problem, the box scenario's cylinder a box
    "table_pick": (10, 2),
    "table_under_pick": (10, 2),
    "box": (7, 0),
    "bookshelf_small": (4, 3),
    "bookshelf_tall": (6, 9),
    "bookshelf_thin": (11, 10),
    "cage": (8, 0),
}


@pytest.mark.parametrize("name", SCENARIOS)
def test_each_scenario_has_100_problems_with_its_obstacles_and_start(name, model):
    problems = load_scenario(name)
    assert [p.index for p in problems] == list(range(1, 101))
    assert {(p.n_boxes, p.n_capsules) for p in problems} == {EXPECTED_COUNTS[name]}
    starts = np.array([p.start for p in problems])
    if name in VARYING_START:
        assert name == "table_under_pick" and len(np.unique(starts, axis=0)) == 100
    else:
        np.testing.assert_array_equal(starts, np.tile(READY, (100, 1)))
    goals = np.array([p.goal for p in problems])
    assert len(np.unique(goals, axis=0)) == 100
    assert np.all((goals >= model.lower) & (goals <= model.upper))


def test_a_problem_is_its_yaml_read_directly():
    """Problem 5 of bookshelf_small against its YAML documents parsed here."""
    import bz2
    import io
    import tarfile

    raw = bz2.decompress((REPO_DATA_DIR / "problems.tar.bz2").read_bytes())
    with tarfile.open(fileobj=io.BytesIO(raw)) as tar:
        scene = yaml.safe_load(tar.extractfile("problems/bookshelf_small_panda/scene0005.yaml"))
        request = yaml.safe_load(tar.extractfile("problems/bookshelf_small_panda/request0005.yaml"))
    p = load_problem("bookshelf_small", 5)
    goal = {
        c["joint_name"]: c["position"] for c in request["goal_constraints"][0]["joint_constraints"]
    }
    np.testing.assert_array_equal(p.goal, [goal[f"panda_joint{i}"] for i in range(1, 8)])
    objects = {o["id"]: o for o in scene["world"]["collision_objects"]}
    for i, name in enumerate(p.names[: p.n_boxes]):
        o = objects[name]
        np.testing.assert_allclose(p.box_centre[i], o["primitive_poses"][0]["position"])
        np.testing.assert_allclose(2 * p.box_half[i], o["primitives"][0]["dimensions"])
    for i, name in enumerate(p.names[p.n_boxes :]):
        o = objects[name]
        height, radius = o["primitives"][0]["dimensions"]
        a, b = p.capsule_a[i], p.capsule_b[i]
        np.testing.assert_allclose((a + b) / 2, o["primitive_poses"][0]["position"])
        assert np.linalg.norm(b - a) == pytest.approx(height) and p.capsule_radius[i] == radius
        axis = Rotation.from_quat(o["primitive_poses"][0]["orientation"]).as_matrix()[:, 2]
        np.testing.assert_allclose(np.cross(b - a, axis), 0, atol=1e-12)


def test_cylinders_of_the_box_scenario_are_boxes_unless_asked_otherwise():
    boxed = load_problem("box", 3)
    capsuled = load_problem("box", 3, cylinder_as_box=False)
    assert (boxed.n_boxes, boxed.n_capsules) == (7, 0)
    assert (capsuled.n_boxes, capsuled.n_capsules) == (6, 1)
    i = boxed.names.index(capsuled.names[-1])
    r = capsuled.capsule_radius[0]
    height = np.linalg.norm(capsuled.capsule_b[0] - capsuled.capsule_a[0])
    np.testing.assert_allclose(boxed.box_half[i], [r, r, height / 2])


def test_unsupported_objects_are_refused():
    request = {
        "start_state": {"joint_state": {"name": ["j"], "position": [0.0]}},
        "goal_constraints": [{"joint_constraints": [{"joint_name": "j", "position": 1.0}]}],
    }
    pose = {"position": [0, 0, 0], "orientation": [0, 0, 0, 1]}
    sphere = {"id": "s", "primitives": [{"type": "sphere", "dimensions": [1]}]}
    scene = {"world": {"collision_objects": [sphere | {"primitive_poses": [pose]}]}}
    with pytest.raises(ValueError, match="primitive sphere"):
        parse_problem("x", 1, scene, request, ["j"])
    two = {"id": "b", "primitives": [{"type": "box", "dimensions": [1, 1, 1]}] * 2}
    scene = {"world": {"collision_objects": [two | {"primitive_poses": [pose] * 2}]}}
    with pytest.raises(ValueError, match="one posed primitive"):
        parse_problem("x", 1, scene, request, ["j"])
    with pytest.raises(ValueError, match="goal constrains"):
        parse_problem("x", 1, {"world": {"collision_objects": []}}, request, ["j", "k"])


def test_scenes_stack_padded_with_their_counts():
    problems = [load_problem("cage", 1), load_problem("bookshelf_thin", 1)]
    s = PandaScene.stack(problems)
    assert s.box_centre.shape == (2, 11, 3) and s.capsule_a.shape == (2, 10, 3)
    assert s.n_boxes.tolist() == [8, 11] and s.n_capsules.tolist() == [0, 10]
    one = s.at(1)
    np.testing.assert_array_equal(one.capsule_d[:10], problems[1].capsule_b - problems[1].capsule_a)
    assert one.n_capsules == 10
    with pytest.raises(TypeError, match="not PandaProblem"):
        PandaScene.stack([problems[0], "cage/2"])
