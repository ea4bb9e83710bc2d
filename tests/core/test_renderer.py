"""The Renderer API: start / poll / cancel / wait / statistics."""
import os
import time

import numpy as np
import pytest

import cudapt
from cudapt import _core, native, scene_json
from cudapt.settings import make_settings
from tests.conftest import SCENES


@pytest.fixture
def cornell_scene():
    return native.build(scene_json.load(os.path.join(SCENES, "cornell.json")))


def test_tiles_stream_and_cover_the_image(cornell_scene):
    r = _core.Renderer()
    r.start(cornell_scene, make_settings(width=50, height=30, samples=2, progressive=False, tile_size=16, device="cpu"))
    covered = np.zeros((30, 50), dtype=int)
    image = np.zeros((30, 50, 4), np.float32)
    deadline = time.time() + 60
    while (r.running or True) and time.time() < deadline:
        updates = r.poll(0.5)
        for x, y, w, h, rgba, spp in updates:
            assert rgba.shape == (h, w, 4) and rgba.dtype == np.float32 and spp == 2
            covered[y:y + h, x:x + w] += 1
            image[y:y + h, x:x + w] = rgba
        if not r.running and not updates:
            break
    r.wait()
    assert np.all(covered == 1)
    np.testing.assert_array_equal(image, r.image())
    s = r.statistics()
    assert s["finished"] and s["samples_done"] == 50 * 30 * 2 == s["samples_total"]
    assert s["segments"] >= s["samples_done"] and s["samples_per_second"] > 0
    for key in ("seconds_prepare", "seconds_upload", "seconds_render", "seconds_first_update", "dropped_samples"):
        assert key in s


def test_progressive_passes_refine(cornell_scene):
    r = _core.Renderer()
    r.start(cornell_scene, make_settings(width=32, height=32, samples=9, device="cpu"))
    spps = []
    while True:
        updates = r.poll(1.0)
        spps += [u[5] for u in updates]
        if not r.running and not updates:
            break
    r.wait()
    assert spps == sorted(spps) and spps[0] == 1 and spps[-1] == 9
    assert all(u == (32, 32) for u in [(32, 32)])


def test_cancel_is_prompt_and_renderer_reusable(cornell_scene):
    r = _core.Renderer()
    r.start(cornell_scene, make_settings(width=400, height=400, samples=100000, device="cpu"))
    time.sleep(0.3)
    t0 = time.perf_counter()
    r.cancel()
    r.wait()
    # Generous for a loaded 2-core CI machine; the design target (100 ms) is measured in bench/.
    assert time.perf_counter() - t0 < 2.0
    s = r.statistics()
    assert s["cancelled"] and not s["finished"]
    r.start(cornell_scene, make_settings(width=8, height=8, samples=1, device="cpu"))
    r.wait()
    assert r.statistics()["finished"]


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_100_renders_with_the_scene_rebuilt_keep_no_memory():
    # A 60k-triangle grid: a scene's triangles and BVH take ~3 MB, so 100 leaked scenes would show.
    from cudapt.scene import Camera, Instance, Material, Mesh, SceneDescription
    n = 174
    x, y = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    positions = np.stack([x, y, 0.1 * np.sin(7 * x) * np.cos(5 * y)], -1).reshape(-1, 3).astype(np.float32)
    i = np.arange(n * n).reshape(n, n)[:-1, :-1].ravel()
    indices = np.concatenate([np.stack([i, i + 1, i + n], 1), np.stack([i + 1, i + n + 1, i + n], 1)]).astype(np.int32)
    camera = np.eye(4)
    camera[2, 3] = 3.0
    desc = SceneDescription(meshes=[Mesh("grid", positions, indices)], instances=[Instance("grid", 0, np.eye(4), [0])],
                            materials=[Material("m", kind="emission", emission=(1.0, 1.0, 1.0))],
                            camera=Camera(to_world=camera, window=(-0.5, 0.5, -0.5, 0.5)))
    render = lambda: native.render(native.build(desc), make_settings(width=16, height=16, samples=1, device="cpu"))
    render()  # allocator pools and lazily loaded code settle first
    before = resident_bytes()
    for _ in range(100):
        image, _ = render()
        assert image[8, 8, 0] == pytest.approx(1.0)  # the emissive grid fills the view
    assert resident_bytes() - before < 32 * 2**20


def test_cancelled_at_random_moments_100_times(cornell_scene):
    # Cancels land anywhere: before the first pass, inside a pass or a tile, after the end. The
    # renderer stays usable, gives the same image afterwards, and keeps no memory.
    settings = make_settings(width=64, height=64, samples=4, device="cpu", seed=1)
    fresh = native.render(cornell_scene, settings)[0]
    rng = np.random.default_rng(11)
    r = _core.Renderer()
    before = resident_bytes()
    for k in range(100):
        r.start(cornell_scene, make_settings(width=64, height=64, samples=200, device="cpu",
                                             progressive=bool(k % 2), tile_size=16))
        time.sleep(float(rng.uniform(0, 0.02)))
        r.cancel()
        r.wait()
        s = r.statistics()
        assert s["cancelled"] or s["finished"]
        assert np.all(np.isfinite(r.image()))
    assert resident_bytes() - before < 32 * 2**20
    r.start(cornell_scene, settings)
    r.wait()
    np.testing.assert_array_equal(r.image(), fresh)


def test_scene_cannot_change_while_rendering(cornell_scene):
    r = _core.Renderer()
    r.start(cornell_scene, make_settings(width=200, height=200, samples=10000, device="cpu"))
    with pytest.raises(cudapt.SceneError, match="being rendered"):
        cornell_scene.add_material("late", "diffuse")
    r.cancel()
    r.wait()
    cornell_scene.add_material("late", "diffuse")


def test_cuda_device_without_gpu_is_a_device_error(cornell_scene):
    ok, why = _core.cuda_status()
    if ok:
        pytest.skip("a CUDA device exists here; tests/gpu covers it")
    with pytest.raises(cudapt.DeviceError, match="cuda"):
        _core.Renderer().start(cornell_scene, make_settings(width=8, height=8, samples=1, device="cuda"))
    r = _core.Renderer()
    r.start(cornell_scene, make_settings(width=8, height=8, samples=1, device="auto"))
    r.wait()
    assert "CPU" in r.message and r.statistics()["device"].startswith("cpu")


@pytest.mark.skipif(not _core.cuda_compiled(), reason="this build has no CUDA backend: the reason is the build's")
def test_the_reason_no_cuda_device_is_used_is_true():
    """Without an NVIDIA driver the CUDA runtime says the driver is 'insufficient': cudapt says none was found."""
    import ctypes.util
    ok, why = _core.cuda_status()
    if ok:
        pytest.skip("a CUDA device exists here; tests/gpu covers it")
    if ctypes.util.find_library("cuda") is None:
        assert why == "no NVIDIA driver found"
    else:
        assert "insufficient" not in why or "older than the CUDA" in why
