"""The CUDA backend against the CPU backend, on the GPU machine. Skipped, saying why, where no CUDA
device exists (CI has none)."""
import glob
import os

import numpy as np
import pytest

import cudapt
from cudapt import _core, native, scene_json
from tests.conftest import SCENES, furnace_scene

available, reason = _core.cuda_status()
pytestmark = pytest.mark.skipif(not available, reason=f"no CUDA device: {reason}")


def render(desc, device, **kw):
    return native.render(native.build(desc), native.settings_for(desc, device=device, **kw))


SCENE_FILES = sorted(glob.glob(os.path.join(SCENES, "*.json")))


@pytest.mark.parametrize("path", SCENE_FILES, ids=[os.path.basename(p) for p in SCENE_FILES])
def test_cuda_agrees_with_cpu(path):
    desc = scene_json.load(path)
    kw = dict(width=64, height=64, samples=512, seed=7)
    gpu, gstats = render(desc, "cuda", **kw)
    assert gstats["device"].startswith("cuda")
    cpu, _ = render(desc, "cpu", threads=16, **kw)
    g, c = gpu[..., :3].astype(np.float64), cpu[..., :3].astype(np.float64)
    assert np.all(np.isfinite(g))
    # Same hashed random numbers: most paths are identical; the rest differ by float rounding (FMA).
    ratio = g.mean() / c.mean()
    assert abs(ratio - 1) < 0.005, f"mean brightness GPU/CPU {ratio:.4f}"
    blocks = lambda a: a.reshape(8, 8, 8, 8, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(blocks(g), blocks(c), rtol=0.03, atol=2e-3)


def test_switches_change_the_schedule_not_the_image():
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    kw = dict(width=96, height=64, samples=16, seed=3)
    base, _ = render(desc, "cuda", **kw)
    for switches in ({"stream_compaction": False}, {"sort_by_material": True},
                     {"stream_compaction": False, "sort_by_material": True}, {"progressive": False, "tile_size": 32}):
        other, _ = render(desc, "cuda", **kw, **switches)
        assert np.array_equal(base, other), switches
    again, _ = render(desc, "cuda", **kw)
    assert np.array_equal(base, again)  # identical across runs on one GPU


def test_generic_kernels_agree_with_specialised():
    desc = scene_json.load(os.path.join(SCENES, "glass.json"))
    kw = dict(width=64, height=64, samples=64, seed=5)
    special, _ = render(desc, "cuda", **kw)
    generic, _ = render(desc, "cuda", kernel_specialization=False, **kw)
    assert abs(special[..., :3].mean() / generic[..., :3].mean() - 1) < 1e-3


def test_furnace_on_gpu():
    image, stats = render(furnace_scene(cudapt.Material("d", base_color=(0.5, 0.5, 0.5))), "cuda", width=32,
                          height=32, samples=8, russian_roulette=False)
    assert image[16, 16, 0] == pytest.approx(0.5, rel=1e-5)
    assert stats["segments"] > 0


def test_environment_texture_matches_cpu():
    desc = scene_json.load(os.path.join(SCENES, "environment.json"))
    kw = dict(width=48, height=36, samples=1, max_depth=1, anti_aliasing=False)
    g, _ = render(desc, "cuda", **kw)
    c, _ = render(desc, "cpu", **kw)
    np.testing.assert_allclose(g, c, rtol=1e-4, atol=1e-5)


def test_many_renders_do_not_grow_device_memory():
    desc = scene_json.load(os.path.join(SCENES, "mesh.json"))
    free = lambda: _core.cuda_devices()[0]["free_memory"]
    render(desc, "cuda", width=32, height=32, samples=2)
    before = free()
    for _ in range(100):
        render(desc, "cuda", width=32, height=32, samples=2)
    assert before - free() < 16 * 2**20


def test_cancel_frees_and_renderer_stays_usable():
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    scene = native.build(desc)
    r = _core.Renderer()
    r.start(scene, native.settings_for(desc, device="cuda", width=512, height=512, samples=100000))
    r.poll(2.0)
    r.cancel()
    r.wait()
    assert r.statistics()["cancelled"]
    r.start(scene, native.settings_for(desc, device="cuda", width=16, height=16, samples=4))
    r.wait()
    assert r.statistics()["finished"]
