"""The numbers at the extremes: scene scale and distance from the origin, degenerate geometry, huge
depth and sample counts, tiny and strip images. No image may hold NaN or Inf."""
import copy
import os

import numpy as np
import pytest

import cudapt
from cudapt import scene_json
from cudapt.scene import Instance, Material, Mesh
from tests.conftest import SCENES, furnace_scene, render


def cornell():
    return scene_json.load(os.path.join(SCENES, "cornell.json"))


def transformed(desc, scale=1.0, offset=(0.0, 0.0, 0.0)):
    out = copy.deepcopy(desc)
    m = np.diag([scale, scale, scale, 1.0])
    m[:3, 3] = offset
    for inst in out.instances:
        inst.to_world = m @ inst.to_world
    cam = out.camera.to_world.copy()
    cam[:3, 3] = scale * cam[:3, 3] + np.asarray(offset)
    out.camera.to_world = cam
    return out


def rel_mse(a, b):
    a, b = a[..., :3].astype(np.float64), b[..., :3].astype(np.float64)
    return float(np.mean((a - b) ** 2 / (b ** 2 + 1e-2)))


KW = dict(width=48, height=48, samples=16, seed=11, device="cpu")


@pytest.mark.parametrize("scale", [1e-4, 1e4, 1e6])
def test_scaled_scene_renders_the_same_image(scale):
    reference, _ = render(cornell(), **KW)
    image, stats = render(transformed(cornell(), scale=scale), **KW)
    assert np.all(np.isfinite(image)) and stats["dropped_samples"] == 0
    assert rel_mse(image, reference) < 1e-3


@pytest.mark.parametrize("distance", [1e3, 1e4, 1e5])
def test_moved_scene_renders_the_same_image(distance):
    reference, _ = render(cornell(), **KW)
    image, _ = render(transformed(cornell(), offset=(distance, -0.7 * distance, 0.3 * distance)), **KW)
    assert rel_mse(image, reference) < 1e-3


def test_degenerate_needle_and_sliver_triangles_render_finite():
    tris = np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0]],          # collinear: zero area
                     [[0, 0, 0], [0, 0, 0], [0, 0, 0]],          # a point
                     [[0, 0, 0], [1e-7, 0, 0], [0, 1e3, 0]],     # needle
                     [[-1, 0, 0], [1, 0, 0], [0, 1e-6, 1e-6]],   # sliver
                     [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]], np.float32)
    desc = furnace_scene(Material("d", base_color=(0.5, 0.5, 0.5)))
    desc.meshes = [Mesh("bad", tris.reshape(-1, 3), np.arange(15, dtype=np.int32).reshape(-1, 3))]
    desc.instances.append(Instance("bad", 0, np.eye(4), [0]))
    image, stats = render(desc, width=16, height=16, samples=4)
    assert np.all(np.isfinite(image)) and stats["dropped_samples"] == 0


def test_coincident_faces_and_camera_inside_glass():
    glass = Material("g", kind="dielectric", base_color=(1, 1, 1), ior=1.5)
    desc = furnace_scene(glass)
    desc.instances.append(Instance("twin", "sphere", np.eye(4), [0]))  # the same sphere twice
    image, _ = render(desc, width=16, height=16, samples=8, max_depth=32, russian_roulette=False)
    assert np.all(np.isfinite(image))
    inside = furnace_scene(glass)
    inside.instances[0].to_world = np.diag([10.0, 10.0, 10.0, 1.0])  # the camera sits inside the ball
    image, _ = render(inside, width=8, height=8, samples=8, max_depth=64, russian_roulette=False)
    assert np.all(np.isfinite(image)) and image[..., :3].mean() > 0.5


def test_a_1e9_emitter_stays_finite_and_the_clamp_bounds_it():
    from cudapt.scene import World
    desc = furnace_scene(Material("sun", kind="emission", emission=(1e9, 1e9, 1e9)), radiance=0.0)
    desc.instances[0].to_world = np.diag([0.05, 0.05, 0.05, 1.0])  # a tiny, very bright ball
    desc.world = World(color=(0.0, 0.0, 0.0))
    image, stats = render(desc, width=32, height=32, samples=4)
    assert np.all(np.isfinite(image)) and image.max() > 1e8 and stats["dropped_samples"] == 0
    clamped, _ = render(desc, width=32, height=32, samples=4, sample_clamp=10.0)
    assert np.all(np.isfinite(clamped)) and clamped[..., :3].max() <= 10.0 + 1e-4


def test_huge_depth_and_many_samples_without_drift():
    desc = furnace_scene(Material("d", base_color=(0.5, 0.5, 0.5)))
    deep, _ = render(desc, width=4, height=4, samples=4, max_depth=10000, russian_roulette=False)
    assert np.all(np.isfinite(deep))
    # 1e6 samples of a constant accumulate exactly (double film): the environment is 1 everywhere.
    sky = furnace_scene(Material("d"))
    sky.instances = []
    image, stats = render(sky, width=4, height=4, samples=1_000_000, max_depth=1)
    assert stats["samples_done"] == 16_000_000
    np.testing.assert_array_equal(image[..., :3], 1.0)


@pytest.mark.parametrize("size", [(1, 1), (16384, 16)])
def test_tiny_and_strip_images(size):
    w, h = size
    image, _ = render(cornell(), width=w, height=h, samples=1, device="cpu")
    assert image.shape == (h, w, 4) and np.all(np.isfinite(image))


def test_huge_request_is_refused_before_allocating():
    with pytest.raises(cudapt.SceneError, match="exceeds the limit"):
        render(cornell(), width=65536, height=65536, samples=1)
