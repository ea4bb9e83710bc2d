"""The CPU's Embree BVHs (issue 21): the hits of the shared traversal, the same pictures, built once per
mesh and only for CPU renders."""
import numpy as np
import pytest

from cudapt import _core, native, scene_json
from tests.conftest import SCENES, sphere_mesh

pytestmark = pytest.mark.skipif(not _core.embree_compiled(), reason="this build has no Embree (Debian: libembree-dev)")


def _instanced_scene():
    """A closed sphere mesh twice (moved, scaled, turned), a triangle soup and an analytic box."""
    rng = np.random.default_rng(3)
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    ball = sphere_mesh(rings=32)
    sphere = scene.add_mesh("ball", ball.positions, ball.indices)
    soup = rng.uniform(-0.5, 0.5, (200, 3, 3)).astype(np.float32)
    pieces = scene.add_mesh("soup", soup.reshape(-1, 3), np.arange(600, dtype=np.int32).reshape(-1, 3))
    turned = np.eye(4)
    turned[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] * 1.7
    turned[:3, 3] = (1.5, 0.2, -0.3)
    scene.add_instance("ball", "mesh", np.eye(4), [0], mesh=sphere)
    scene.add_instance("ball moved", "mesh", turned, [0], mesh=sphere)
    moved = np.eye(4)
    moved[:3, 3] = (-1.4, 0.0, 0.5)
    scene.add_instance("soup", "mesh", moved, [0], mesh=pieces)
    box = np.eye(4)
    box[:3, 3] = (0.0, 1.5, 0.0)
    scene.add_instance("box", "box", box, [0])
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    return scene


def test_embree_finds_the_hits_of_the_shared_traversal():
    """Closest hits (distance and instance) and any-hit answers of 20,000 rays, through instances with
    their transforms and beside an analytic shape, agree with the shared traversal's."""
    scene = _instanced_scene()
    rng = np.random.default_rng(7)
    origins = rng.uniform(-4, 4, (20000, 3))
    centres = np.array([(0, 0, 0), (1.5, 0.2, -0.3), (-1.4, 0, 0.5), (0, 1.5, 0)])
    targets = centres[rng.integers(4, size=20000)] + rng.normal(0, 0.4, (20000, 3))
    dirs = (targets - origins).astype(np.float32)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    shared_t, shared_i = scene.trace(origins, dirs)
    embree_t, embree_i = scene.trace(origins, dirs, embree=True)
    assert np.isfinite(shared_t).mean() > 0.5  # most rays do hit something
    same = (shared_i == embree_i) & (np.isfinite(shared_t) == np.isfinite(embree_t))
    assert same.mean() > 0.9995, f"{np.count_nonzero(~same)} rays disagree"
    both = same & np.isfinite(shared_t)
    np.testing.assert_allclose(embree_t[both], shared_t[both], rtol=1e-5, atol=1e-6)
    shared_any = scene.trace(origins, dirs, any_hit=True)[1] >= 0
    embree_any = scene.trace(origins, dirs, any_hit=True, embree=True)[1] >= 0
    assert (shared_any == embree_any).mean() > 0.9995


def test_rays_from_inside_a_closed_mesh_rarely_escape():
    """A subsurface walk inside a closed mesh must not leak out between its triangles: 200,000 rays in
    random directions from inside the ball all hit it through Embree (robust mode), as through the shared
    traversal; of 20,000 aimed exactly at its vertices and edge midpoints, the shared (watertight)
    triangle test lets none through, Embree a few (measured 5: its test is not watertight at vertices,
    Embree's issue #387) — at most 0.1%."""
    scene = _instanced_scene()
    rng = np.random.default_rng(11)
    dirs = rng.normal(size=(200000, 3)).astype(np.float32)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    t, inst = scene.trace(rng.uniform(-0.2, 0.2, (200000, 3)), dirs, embree=True)
    assert np.all(np.isfinite(t)) and np.all(inst == 0)
    ball = sphere_mesh(rings=32)
    corners = ball.positions[ball.indices]
    targets = np.concatenate([corners[:, 0], 0.5 * (corners[:, 0] + corners[:, 1])])
    targets = targets[rng.integers(len(targets), size=20000)]
    origins = rng.uniform(-0.1, 0.1, (20000, 3))
    dirs = (targets - origins).astype(np.float32)
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    for embree, most in ((False, 0), (True, 20)):
        t, inst = scene.trace(origins, dirs, embree=embree)
        escaped = np.count_nonzero(~np.isfinite(t) | (inst != 0))
        print(f"embree={embree}: {escaped} of 20000 rays at vertices and edges escaped")
        assert escaped <= most


def test_pictures_agree_and_each_mesh_is_built_once_for_the_cpu():
    """mesh.json through Embree and through the shared BVH: the same picture within noise (the two
    triangle tests round differently, so paths part at the last bit). The Embree BVHs are built on
    the first CPU render and kept."""
    desc = scene_json.load(f"{SCENES}/mesh.json")
    scene = native.build(desc)
    settings = dict(device="cpu", width=64, height=64, samples=64, threads=2, seed=3)
    shared, _ = native.render(scene, native.settings_for(desc, embree=False, **settings))
    assert scene.bvh_statistics()["host_bvh_builds"] == 0
    embree, _ = native.render(scene, native.settings_for(desc, **settings))
    builds = scene.bvh_statistics()["host_bvh_builds"]
    assert builds == len(desc.meshes)
    native.render(scene, native.settings_for(desc, **settings))
    assert scene.bvh_statistics()["host_bvh_builds"] == builds
    a, b = shared[..., :3].astype(np.float64), embree[..., :3].astype(np.float64)
    assert abs(b.mean() / a.mean() - 1) < 0.01
    blocks = lambda x: x.reshape(8, 8, 8, 8, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(blocks(b), blocks(a), rtol=0.1, atol=5e-3)
