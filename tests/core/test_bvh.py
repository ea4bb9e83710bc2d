"""BVH traversal against brute force, two-level structure, build statistics."""
import numpy as np
import pytest

from cudapt import _core


def brute_force(origins, dirs, tris):
    """Closest hit t per ray over triangles (T, 3, 3), in float64 (Moller-Trumbore)."""
    best = np.full(len(origins), np.inf)
    for p0, p1, p2 in tris.astype(np.float64):
        e1, e2 = p1 - p0, p2 - p0
        pv = np.cross(dirs, e2)
        det = pv @ e1
        ok = np.abs(det) > 1e-12
        inv = np.where(ok, 1.0 / np.where(ok, det, 1), 0)
        tv = origins - p0
        u = np.sum(tv * pv, axis=1) * inv
        qv = np.cross(tv, e1)
        v = np.sum(dirs * qv, axis=1) * inv
        t = (qv @ e2) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)
        best = np.where(hit & (t < best), t, best)
    return best


@pytest.mark.parametrize("embree", [False, True], ids=["shared", "embree"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mesh_bvh_equals_brute_force(seed, embree):
    """The shared traversal (the GPU's and the CPU's without Embree) and the CPU's Embree BVH alike."""
    if embree and not _core.embree_compiled():
        pytest.skip("this build has no Embree (Debian: libembree-dev)")
    rng = np.random.default_rng(seed)
    n = 300
    centres = rng.uniform(-1, 1, (n, 1, 3))
    tris = (centres + rng.normal(0, 0.15, (n, 3, 3))).astype(np.float32)
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    mesh = scene.add_mesh("soup", tris.reshape(-1, 3), np.arange(3 * n, dtype=np.int32).reshape(-1, 3))
    scene.add_instance("soup", "mesh", np.eye(4), [0], mesh=mesh)
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    origins = rng.uniform(-3, 3, (400, 3))
    targets = rng.uniform(-1, 1, (400, 3))
    dirs = targets - origins
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    t, inst = scene.trace(origins, dirs.astype(np.float32), embree=embree)
    expected = brute_force(origins, dirs.astype(np.float32).astype(np.float64), tris)
    hit = np.isfinite(expected)
    # Rays grazing an edge may go either way between float32 and float64: allow a handful.
    agree = (np.isfinite(t) == hit)
    assert agree.mean() > 0.99
    both = hit & np.isfinite(t)
    np.testing.assert_allclose(t[both], expected[both], rtol=1e-4, atol=1e-5)
    any_t, any_inst = scene.trace(origins, dirs.astype(np.float32), any_hit=True, embree=embree)
    assert np.array_equal(any_inst >= 0, inst >= 0)


def test_instances_share_one_mesh_bvh_and_moving_rebuilds_only_top_level():
    rng = np.random.default_rng(5)
    tris = rng.uniform(-0.5, 0.5, (50, 3, 3)).astype(np.float32)
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    mesh = scene.add_mesh("m", tris.reshape(-1, 3), np.arange(150, dtype=np.int32).reshape(-1, 3))
    for k in range(20):
        m = np.eye(4)
        m[:3, 3] = (3 * k, 0, 0)
        scene.add_instance(f"i{k}", "mesh", m, [0], mesh=mesh)
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    stats = scene.bvh_statistics()
    assert stats["mesh_bvh_builds"] == 1 and len(stats["meshes"]) == 1
    assert stats["top_level"]["primitives"] == 20
    builds = stats["top_level_builds"]
    m = np.eye(4)
    m[:3, 3] = (0, 100, 0)
    scene.set_instance_transform(3, m)
    stats = scene.bvh_statistics()
    assert stats["mesh_bvh_builds"] == 1
    assert stats["top_level_builds"] == builds + 1
    # The moved instance is found where it went.
    t, inst = scene.trace(np.array([[0.0, 100, 10]]), np.array([[0, 0, -1]], np.float32))
    assert inst[0] == 3


def test_camera_move_rebuilds_top_level_only():
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    scene.add_mesh("t", np.eye(3, dtype=np.float32), np.array([[0, 1, 2]], np.int32))
    scene.add_instance("t", "mesh", np.eye(4), [0], mesh=0)
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    before = scene.bvh_statistics()
    cam = np.eye(4)
    cam[:3, 3] = (5, 5, 5)
    scene.set_camera(cam, [-1, 1, -1, 1])
    after = scene.bvh_statistics()
    assert after["mesh_bvh_builds"] == before["mesh_bvh_builds"] == 1
    assert after["top_level_builds"] == before["top_level_builds"] + 1
    assert scene.render_origin == (5.0, 5.0, 5.0)


def test_build_statistics_and_bounded_depth():
    # Every triangle identical: centroids coincide, the builder must still terminate with bounded depth.
    n = 5000
    tris = np.tile(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32), (n, 1))
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    scene.add_mesh("same", tris, np.arange(3 * n, dtype=np.int32).reshape(-1, 3))
    s = scene.bvh_statistics()["meshes"][0]
    assert s["primitives"] == n
    assert s["max_depth"] < 64
    assert s["leaves"] >= n // 4
    assert s["nodes"] == 2 * s["leaves"] - 1
    assert s["sah_cost"] > 0 and s["seconds"] >= 0


def test_a_ray_with_a_zero_or_non_finite_direction_is_an_error_not_a_nan_hit():
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    mesh = scene.add_mesh("tri", np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32), np.array([[0, 1, 2]], np.int32))
    scene.add_instance("tri", "mesh", np.eye(4), [0], mesh=mesh)
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    for direction in ([0, 0, 0], [np.nan, 0, -1], [np.inf, 0, 0]):
        with pytest.raises(_core.SceneError, match="ray 0 has a zero or non-finite direction"):
            scene.trace(np.array([[0.0, 0.0, 1.0]]), np.array([direction], np.float32))


_BUILD_UNDER_LIMIT = """
import resource, sys
import numpy as np
from cudapt import _core
rng = np.random.default_rng(3)
positions = rng.uniform(-1, 1, (3 * 40000, 3)).astype(np.float32)
indices = np.arange(3 * 40000, dtype=np.int32).reshape(-1, 3)
scene = _core.Scene()
scene.add_mesh("soup", positions, indices, None, None, None, None)  # (its BVH is built by the first prepare)
if sys.argv[1] == "limited":
    # Room for the build's arrays but not for a thread's 8 MB stack: the build's threads cannot start.
    size = int(open("/proc/self/statm").read().split()[0]) * resource.getpagesize()
    resource.setrlimit(resource.RLIMIT_AS, (size + (6 << 20), resource.RLIM_INFINITY))
    import threading
    try:
        threading.Thread(target=lambda: None).start()
        sys.exit("a thread could still start under the limit: the test shows nothing")
    except RuntimeError:
        pass
stats = scene.bvh_statistics()["meshes"][0]
print(stats["nodes"], stats["leaves"], stats["max_depth"], round(stats["sah_cost"], 6))
"""


def test_the_build_without_threads_builds_the_same_tree():
    """Where the builder's threads cannot start (an address-space limit), one thread builds the same tree."""
    import subprocess
    import sys
    runs = [subprocess.run([sys.executable, "-c", _BUILD_UNDER_LIMIT, which], capture_output=True, text=True, timeout=120)
            for which in ("free", "limited")]
    assert all(r.returncode == 0 for r in runs), [r.stderr[-2000:] for r in runs]
    assert runs[0].stdout == runs[1].stdout
