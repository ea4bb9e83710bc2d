"""The CUDA backend against the CPU backend, on the GPU machine. Skipped, saying why, where no CUDA
device exists (CI has none)."""
import glob
import os

import numpy as np
import pytest

import cudapt
from cudapt import _core, native, scene_json
from tests.conftest import SCENES, camera_looking_at, furnace_scene, sphere_mesh

available, reason = _core.cuda_status()
pytestmark = pytest.mark.skipif(not available, reason=f"no CUDA device: {reason}")


def render(desc, device, **kw):
    return native.render(native.build(desc), native.settings_for(desc, device=device, **kw))


SCENE_FILES = sorted(glob.glob(os.path.join(SCENES, "*.json")))


def assert_backends_agree(desc, **kw):
    """The same mean within 0.5% and 8x8 blocks within 3% (64 x 64 pictures) on both backends."""
    gpu, _ = render(desc, "cuda", **kw)
    cpu, _ = render(desc, "cpu", threads=16, **kw)
    g, c = gpu[..., :3].astype(np.float64), cpu[..., :3].astype(np.float64)
    assert np.all(np.isfinite(g)) and abs(g.mean() / c.mean() - 1) < 0.005, f"mean GPU/CPU {g.mean() / c.mean():.4f}"
    blocks = lambda a: a.reshape(8, 8, 8, 8, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(blocks(g), blocks(c), rtol=0.03, atol=2e-3)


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


def test_adaptive_sampling_agrees_with_cpu(tmp_path):
    """The device's own convergence check stops what the CPU's stops: a flat image at the first check on
    both; on the Cornell box both save about as many samples and the images agree."""
    from tests.numerics.test_adaptive_sampling import _flat_scene, _render as render_counts
    flat = _flat_scene(tmp_path)
    for device in ("cuda", "cpu"):
        _, stats, counts = render_counts(flat, device, samples=256, adaptive_sampling=True)
        assert stats["device"].startswith(device) and (counts == 80).all(), device
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    kw = dict(width=64, height=64, samples=1024, seed=1, adaptive_sampling=True, adaptive_threshold=0.02)
    gpu, gstats, gcounts = render_counts(desc, "cuda", **kw)
    cpu, _, ccounts = render_counts(desc, "cpu", **kw)
    assert gstats["samples_done"] == gcounts.sum() and 0.3 < 1 - gcounts.mean() / 1024
    assert abs(gcounts.mean() / ccounts.mean() - 1) < 0.05, (gcounts.mean(), ccounts.mean())
    ratio = gpu[..., :3].mean() / cpu[..., :3].mean()
    assert np.all(np.isfinite(gpu)) and abs(ratio - 1) < 0.01, ratio


def test_caustics_switches_agree_with_cpu():
    desc = scene_json.load(os.path.join(SCENES, "environment.json"))
    assert_backends_agree(desc, width=64, height=64, samples=256, seed=2, caustics_reflective=False,
                          caustics_refractive=False)
    assert_backends_agree(desc, width=64, height=64, samples=256, seed=2, caustics_refractive=False)
    assert_backends_agree(desc, width=64, height=64, samples=256, seed=2, filter_glossy=1.0)


def test_transparent_film_agrees_with_cpu():
    """Alpha is the share of camera rays that hit: the same rays on both backends (up to rounding at
    silhouettes), and the world behind the objects left out on both, streamed passes included."""
    from tests.numerics.test_film_transparent import ball_in_the_sky
    desc = ball_in_the_sky()
    kw = dict(width=64, height=64, samples=256, seed=3, film_transparent=True)
    gpu, _ = render(desc, "cuda", **kw)
    cpu, _ = render(desc, "cpu", **kw)
    assert np.mean(np.abs(gpu[..., 3] - cpu[..., 3])) < 1e-3
    assert np.all(gpu[gpu[..., 3] == 0.0][:, :3] == 0.0)
    ratio = gpu[..., :3].mean() / cpu[..., :3].mean()
    assert abs(ratio - 1) < 0.005, f"mean brightness GPU/CPU {ratio:.4f}"


@pytest.mark.parametrize("flags", [{"visible_camera": False}, {"visible_shadow": False}, {"visible_indirect": False},
                                   {"lamp_casts_shadow": False}],
                         ids=["camera", "shadow", "indirect", "lamp_without_shadows"])
def test_ray_visibility_agrees_with_cpu(flags):
    from tests.numerics.test_ray_visibility import room
    lamp_casts_shadow = flags.pop("lamp_casts_shadow", True)
    desc = room(**flags)
    desc.lights[0].cast_shadow = lamp_casts_shadow
    kw = dict(width=64, height=64, samples=256, seed=5)
    gpu, _ = render(desc, "cuda", **kw)
    cpu, _ = render(desc, "cpu", **kw)
    ratio = gpu[..., :3].mean() / cpu[..., :3].mean()
    assert abs(ratio - 1) < 0.005, f"mean brightness GPU/CPU {ratio:.4f}"
    blocks = lambda a: a[..., :3].reshape(8, 8, 8, 8, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(blocks(gpu), blocks(cpu), rtol=0.03, atol=2e-3)


def random_scene(seed):
    """Spheres, boxes, quads and a triangle soup with random transforms and materials (smooth and rough,
    Principled mixes), lit by emitters, two lamps with a size and a constant world."""
    from cudapt.scene import Instance, Light, Material, Mesh, SceneDescription, World
    from cudapt import transforms
    from tests.conftest import camera_looking_at
    rng = np.random.default_rng(seed)
    kinds = ["diffuse", "diffuse", "mirror", "dielectric", "emission", "principled"]
    materials = []
    for k in range(6):
        kind = kinds[rng.integers(len(kinds))]
        materials.append(Material(f"m{k}", kind=kind, base_color=tuple(rng.uniform(0.2, 0.9, 3)),
                                  specular_color=tuple(rng.uniform(0.5, 1.0, 3)), ior=float(rng.uniform(1.2, 2.0)),
                                  roughness=float(rng.choice([0.0, rng.uniform(0.05, 1.0)])),
                                  metallic=float(rng.uniform()), transmission=float(rng.choice([0.0, 0.7])),
                                  emission=tuple(rng.uniform(0, 4, 3)) if kind == "emission" else (0, 0, 0)))
    lights = [Light("panel", "rectangle", transforms.translate(rng.uniform(-1, 1, 3) + (0, 0, 3)), power=40.0,
                    size=(1.5, 1.0)),
              Light("bulb", "point", transforms.translate(rng.uniform(-2, 2, 3)), power=30.0, radius=0.3,
                    soft_falloff=bool(seed % 2))]
    tris = rng.uniform(-0.5, 0.5, (40, 3, 3)).astype(np.float32)
    meshes = [Mesh("soup", tris.reshape(-1, 3), np.arange(120, dtype=np.int32).reshape(-1, 3))]
    instances = []
    for k in range(12):
        shape = ["sphere", "box", "quad", 0][k % 4]
        m = transforms.trs(rng.uniform(-2, 2, 3), rng.uniform(0, 360, 3), rng.uniform(0.4, 1.5, 3))
        instances.append(Instance(f"i{k}", shape, m, [int(rng.integers(len(materials)))]))
    return SceneDescription(meshes=meshes, instances=instances, materials=materials, lights=lights,
                            camera=camera_looking_at((0, -7, 1), (0, 0, 0), half_fov_deg=25),
                            world=World(color=tuple(rng.uniform(0, 0.5, 3))))


@pytest.mark.parametrize("seed", range(4))
def test_cuda_agrees_with_cpu_on_random_scenes(seed):
    desc = random_scene(seed)
    kw = dict(width=64, height=64, samples=512, seed=seed, max_depth=8)
    gpu, _ = render(desc, "cuda", **kw)
    cpu, _ = render(desc, "cpu", threads=16, **kw)
    g, c = gpu[..., :3].astype(np.float64), cpu[..., :3].astype(np.float64)
    assert abs(g.mean() / c.mean() - 1) < 0.005
    blocks = lambda a: a.reshape(8, 8, 8, 8, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(blocks(g), blocks(c), rtol=0.03, atol=2e-3)


@pytest.mark.parametrize("seed", range(3))
def test_cuda_agrees_with_cpu_on_random_programs(seed):
    """Shader programs using every instruction (tests/core/test_shader_program.py), the texture as a
    texture object and a mesh attribute: the one interpreter on both backends. Bounded programs: an
    unbounded chain turns the backends' last-bit differences into different pictures (bench/NOTES.md);
    a bounded one still sends paths apart, so its blocks are compared within their noise."""
    from tests.core.test_shader_program import random_program_scene
    desc = random_program_scene(seed, bounded=True)
    kw = dict(width=64, height=64, samples=256, max_depth=8)
    gpu, _ = render(desc, "cuda", seed=seed, **kw)
    cpu, _ = render(desc, "cpu", threads=16, seed=seed, **kw)
    other_seed, _ = render(desc, "cpu", threads=16, seed=seed + 1000, **kw)
    g, c, c2 = (a[..., :3].astype(np.float64) for a in (gpu, cpu, other_seed))
    assert np.all(np.isfinite(g)) and abs(g.mean() / c.mean() - 1) < 0.005, f"mean GPU/CPU {g.mean() / c.mean():.4f}"
    z = block_z_scores(g, c, c2)
    assert (z > 4).sum() <= 4, f"{(z > 4).sum()} of {z.size} 8x8 block channels beyond 4 sigma (max {z.max():.1f})"


def block_z_scores(g, c, c2):
    """|GPU - CPU| of each 8x8 block's mean channel in standard deviations of that difference, the
    deviation estimated from two CPU renders of independent seeds (c, c2). A random program's paths
    decorrelate once the backends' rounding sends one ray elsewhere, so the images differ by noise; on
    the CPU alone, constants changed by one part in 1e7 give at most 3 of 192 block channels beyond 4
    sigma, a closure's colour changed gives 22-65 (bench/NOTES.md, v0.4.7)."""
    tiles = lambda a: a.reshape(8, 8, 8, 8, 3)
    sigma = np.sqrt((tiles(c - c2) ** 2).mean(axis=(1, 3)) / 2 / 64)  # of one render's block mean
    difference = tiles(g).mean(axis=(1, 3)) - tiles(c).mean(axis=(1, 3))
    return np.abs(difference) / (np.sqrt(2.0) * sigma + 1e-4)


def _instruction_ops():
    from tests.core.test_shader_program import instruction_variants
    return sorted({op for op, _, _ in instruction_variants()})


@pytest.mark.parametrize("op", _instruction_ops())
def test_each_instruction_agrees_with_cpu(op):
    """Each instruction alone in every mode and variant, over moderate inputs and seen directly as
    emission (bench/instruction_agreement.py): the same pixels on both backends up to float rounding,
    but for a few silhouette pixels whose camera ray hits on one backend only."""
    from tests.core.test_shader_program import instruction_variants, single_instruction_scene
    kw = dict(width=32, height=32, samples=1, max_depth=1, seed=1)
    for name, mode, variant in instruction_variants():
        if name != op:
            continue
        desc = single_instruction_scene(op, mode, variant)
        gpu, _ = render(desc, "cuda", **kw)
        cpu, _ = render(desc, "cpu", **kw)
        close = np.isclose(gpu[..., :3], cpu[..., :3], rtol=1e-3, atol=1e-3).all(axis=-1)
        assert close.mean() >= 0.99, f"{op} {mode} {variant}: {close.mean():.4f} of the pixels agree"


def test_cuda_agrees_with_cpu_on_textures():
    # Every texture slot, as texture objects on the device: a mirrored checker on the base colour,
    # roughness and metallic ramps and a normal map, on a Principled quad under a panel and a world.
    from cudapt import transforms
    from cudapt.scene import Light, Material, Texture
    from tests.numerics.test_textures import textured_quad
    desc = textured_quad(wrap="mirror", uv_scale=2.5)
    ramp = np.linspace(0, 1, 16, dtype=np.float32)
    grey = lambda a: np.ascontiguousarray(np.stack([a, a, a, np.ones_like(a)], axis=-1))
    bumps = np.stack(np.meshgrid(0.5 + 0.3 * np.sin(np.arange(8) / 1.3), 0.5 + 0.3 * np.cos(np.arange(8) / 1.7)),
                     axis=-1).astype(np.float32)
    normals = np.concatenate([bumps, np.full((8, 8, 1), 0.9, np.float32), np.ones((8, 8, 1), np.float32)], axis=-1)
    desc.textures += [Texture("rough", grey(np.tile(ramp, (16, 1)))), Texture("metal", grey(np.tile(ramp[:, None], (1, 16)))),
                      Texture("normals", normals, "extend")]
    desc.materials = [Material("paint", kind="principled", base_color=(0.5, 0.5, 0.5), roughness=0.5,
                               textures={"base_color": 0, "roughness": 1, "metallic": 2, "normal": 3})]
    desc.lights = [Light("panel", "rectangle", transforms.translate((0.3, 0.2, 2.0)), power=20.0, size=(1, 1))]
    assert_backends_agree(desc, width=64, height=64, samples=256, seed=5)


@pytest.mark.parametrize("progressive", [False, True])
def test_one_card_named_twice_renders_the_one_device_image(progressive):
    # Two backends, two copies of the scene, one card: the multi-device split and film combination on
    # real CUDA backends (a several-GPU machine runs the same code with different cards).
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    kw = dict(width=64, height=64, samples=64, seed=2, progressive=progressive, tile_size=16)
    one, _ = render(desc, "cuda:0", **kw)
    two, stats = render(desc, "cuda:0,0", **kw)
    assert stats["device"].count("cuda:0") == 2 and "+" in stats["device"]
    assert sum(stats["device_samples"]) == 64 * 64 * 64 and min(stats["device_samples"]) > 0
    np.testing.assert_allclose(two, one, rtol=1e-5, atol=1e-6)
    with pytest.raises(cudapt.DeviceError, match="no such device"):
        render(desc, "cuda:7", **kw)


def test_stage_times_are_reported():
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    _, stats = render(desc, "cuda", width=64, height=64, samples=8, sort_by_material=True, compaction_threshold=1.0)
    stages = stats["stage_seconds"]
    assert all(stages[k] > 0 for k in ("generate", "intersect", "sort", "shade", "compact", "accumulate"))


def test_switches_change_the_schedule_not_the_image():
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    kw = dict(width=96, height=64, samples=16, seed=3)
    base, _ = render(desc, "cuda", **kw)
    for switches in ({"stream_compaction": False}, {"compaction_threshold": 0.5}, {"sort_by_material": True},
                     {"sort_by_material": True, "sort_window": 4096},
                     {"stream_compaction": False, "sort_by_material": True}, {"progressive": False, "tile_size": 32}):
        other, _ = render(desc, "cuda", **kw, **switches)
        assert np.array_equal(base, other), switches
    again, _ = render(desc, "cuda", **kw)
    assert np.array_equal(base, again)  # identical across runs on one GPU


def test_material_queues_change_the_schedule_not_the_image():
    # Paths on diffuse surfaces are shaded by the kernel a diffuse-only scene gets, the others by the
    # scene's own: the same arithmetic up to the compiler's contraction into FMAs, which differs between
    # the two instantiations as it does for kernel_specialization. So the image is the unqueued one up
    # to rounding (a path in the wrong queue would be black or garbage: far off), and the same across
    # runs and schedules bit for bit.
    desc = scene_json.load(os.path.join(SCENES, "materials.json"))
    kw = dict(width=96, height=64, samples=16, seed=6)
    base, _ = render(desc, "cuda", **kw)
    queued, stats = render(desc, "cuda", material_queues=True, **kw)
    assert stats["stage_seconds"]["queue"] > 0
    q, b = queued[..., :3].astype(np.float64), base[..., :3].astype(np.float64)
    assert abs(q.mean() / b.mean() - 1) < 1e-3
    lit = b > 1e-3
    assert np.median(np.abs(q - b)[lit] / b[lit]) < 1e-4
    for switches in ({"stream_compaction": False}, {"sort_by_material": True}, {}):
        again, _ = render(desc, "cuda", material_queues=True, **kw, **switches)
        assert np.array_equal(again, queued), switches


@pytest.mark.parametrize("passes", [False, True])
def test_path_refill_changes_the_schedule_not_the_image(passes):
    # 4.2M pixel samples in one batch: more than the 2M slots, so finished slots take new camera paths.
    desc = scene_json.load(os.path.join(SCENES, "materials.json"))
    kw = dict(width=512, height=256, samples=32, seed=8, progressive=False, tile_size=4096, render_passes=passes)
    scene = native.build(desc)
    base, base_stats = native.render(scene, native.settings_for(desc, device="cuda", **kw))
    refilled, stats = native.render(scene, native.settings_for(desc, device="cuda", path_refill=True, **kw))
    assert stats["stage_seconds"]["refill"] > 0 and stats["samples_done"] == 512 * 256 * 32
    assert stats["segments"] == base_stats["segments"]
    assert np.array_equal(refilled, base)
    if passes:
        for name, image in base_stats["passes"].items():
            assert np.array_equal(stats["passes"][name], image), name


def test_streamed_passes_are_the_film_image():
    # Each progressive pass's image is resolved on the device; it must be what the film shows at that
    # sample count: the last one equals the final image, an earlier one a render that stopped there.
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    kw = dict(width=96, height=64, seed=4)
    scene = native.build(desc)
    r = _core.Renderer()
    r.start(scene, native.settings_for(desc, device="cuda", samples=8, **kw))
    updates = []
    while r.running or updates == []:
        updates += r.poll(0.5)
    r.wait()
    updates += r.poll(0.0)
    assert [u[5] for u in updates] == [1, 2, 4, 8]
    assert all(u[:4] == (0, 0, 96, 64) for u in updates)
    assert np.array_equal(updates[-1][4], r.image())
    four, _ = render(desc, "cuda", samples=4, **kw)
    assert np.array_equal(updates[2][4], four)


def test_generic_kernels_agree_with_specialised():
    desc = scene_json.load(os.path.join(SCENES, "glass.json"))
    kw = dict(width=64, height=64, samples=64, seed=5)
    special, _ = render(desc, "cuda", **kw)
    generic, _ = render(desc, "cuda", kernel_specialization=False, **kw)
    assert abs(special[..., :3].mean() / generic[..., :3].mean() - 1) < 1e-3


def test_furnace_on_gpu():
    # Exact with BSDF sampling alone (every sample the same value); with light sampling the mean.
    material = cudapt.Material("d", base_color=(0.5, 0.5, 0.5))
    image, stats = render(furnace_scene(material), "cuda", width=32, height=32, samples=8, russian_roulette=False,
                          next_event_estimation=False)
    assert image[16, 16, 0] == pytest.approx(0.5, rel=1e-5)
    assert stats["segments"] > 0
    image, _ = render(furnace_scene(material), "cuda", width=32, height=32, samples=256, russian_roulette=False)
    assert image[13:19, 13:19, :3].mean() == pytest.approx(0.5, rel=0.01)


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


def test_cancelled_at_random_moments_100_times():
    import time
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    scene = native.build(desc)
    settings = native.settings_for(desc, device="cuda", width=64, height=64, samples=4, seed=1)
    fresh, _ = native.render(scene, settings)
    free = lambda: _core.cuda_devices()[0]["free_memory"]
    before = free()
    rng = np.random.default_rng(12)
    r = _core.Renderer()
    for k in range(100):
        r.start(scene, native.settings_for(desc, device="cuda", width=256, height=256, samples=2000,
                                           progressive=bool(k % 2)))
        time.sleep(float(rng.uniform(0, 0.05)))
        r.cancel()
        r.wait()
        assert r.statistics()["cancelled"] or r.statistics()["finished"]
    r.start(scene, settings)
    r.wait()
    np.testing.assert_array_equal(r.image(), fresh)
    del r
    assert before - free() < 16 * 2**20



def test_render_passes_agree_with_cpu():
    desc = scene_json.load(os.path.join(SCENES, "glass.json"))
    images = {}
    for device in ("cuda", "cpu"):
        r = _core.Renderer()
        r.start(native.build(desc), native.settings_for(desc, device=device, width=32, height=32, samples=16, seed=3,
                                                        render_passes=True))
        r.wait()
        images[device] = r.passes()
    assert sorted(images["cuda"]) == ["Denoising Albedo", "Denoising Normal", "Depth", "Normal"]
    for name, cpu in images["cpu"].items():
        np.testing.assert_allclose(images["cuda"][name], cpu, rtol=1e-3, atol=1e-3, err_msg=name)


def test_see_through_shadows_agree_with_cpu():
    """Cards mixing a tinted Transparent closure with a diffuse one, seen by the camera and casting
    coloured part-shadows under a sun and a grey world: the generic shadow kernel that evaluates their
    programs, passes through them by camera and scattered rays, and the transparent bounce limit."""
    from tests.numerics.test_transparent_shadows import card, floor_under
    desc = floor_under([card("half", 0.5), card("amber", 0.8, (1.0, 0.5, 0.25)), card("faint", 0.9)])
    for inst in desc.instances:
        inst.visible_camera = True
    desc.world.color = (0.2, 0.2, 0.2)
    assert_backends_agree(desc, width=64, height=64, samples=256, seed=5, max_depth=8)
    assert_backends_agree(desc, width=64, height=64, samples=256, seed=5, max_depth=8, max_transparent_bounces=1)


def test_error_estimate_agrees_with_cpu():
    """The device keeps the film's half buffer as the CPU does: the same estimate up to rounding."""
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    kw = dict(width=64, height=64, samples=64, seed=4)
    _, gpu = render(desc, "cuda", **kw)
    _, cpu = render(desc, "cpu", **kw)
    assert cpu["error_estimate"] > 0 and abs(gpu["error_estimate"] / cpu["error_estimate"] - 1) < 0.05


def _layered_principled(film=0.0, metallic=0.0, transmission=0.0):
    """Sheen over a rough coat over a red Principled base: the layered lobes of the shader programs
    (with a thin film of `film` nm)."""
    from cudapt.scene import Material
    from cudapt.shader_build import ProgramBuilder, constant
    b = ProgramBuilder()
    one = constant(1.0, "float")
    (sheen,) = b.emit("sheen", [one, constant(0.6, "float"), constant(0.4, "float"),
                                constant((1.0, 1.0, 1.0), "color"), None], ["color"])
    (coat,) = b.emit("coat", [sheen, one, constant(0.2, "float"), constant(1.5, "float"),
                              constant((0.9, 0.9, 1.0), "color"), None], ["color"], flags=("multiscatter",))
    b.closure("principled", coat, [constant((0.8, 0.2, 0.1), "color"), constant(metallic, "float"),
                                   constant(0.4, "float"), constant(1.45, "float"), constant(transmission, "float"),
                                   constant((1.0,) * 3, "color"), constant(0.0, "float"), None,
                                   constant(0.0, "float"), constant(0.0, "float"), None, constant(film, "float"),
                                   constant(1.33, "float"), constant(0.0, "float"), constant((1.0, 0.2, 0.1), "vector"),
                                   constant(0.05, "float"), constant(1.4, "float"), constant(0.0, "float")],
              ("multiscatter",))
    material = Material("layered", kind="principled", base_color=(0.8, 0.2, 0.1))
    material.program = b.finish()
    return material


def test_layered_principled_agrees_with_cpu():
    """Sheen and coat (issue 17's layers) on both backends: a layered sphere in the furnace."""
    assert_backends_agree(furnace_scene(_layered_principled()), width=64, height=64, samples=256, seed=4,
                          max_depth=8)


@pytest.mark.parametrize("metallic, transmission", [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)],
                         ids=["plastic", "metal", "glass"])
def test_thin_film_agrees_with_cpu(metallic, transmission):
    """Thin Film (issue 17) under the same layers, over the plastic, the metal and the glass, on both backends."""
    material = _layered_principled(film=450.0, metallic=metallic, transmission=transmission)
    assert_backends_agree(furnace_scene(material), width=64, height=64, samples=256, seed=6, max_depth=8)


def test_clamping_agrees_with_cpu():
    """Cycles' Clamp Direct / Indirect on both backends, where they change the image (the glass scene's
    caustics and the lamp room's bright bounces)."""
    for name in ("glass.json", "lamp_room.json"):
        desc = scene_json.load(os.path.join(SCENES, name))
        assert_backends_agree(desc, width=64, height=64, samples=256, seed=5, clamp_direct=2.0, clamp_indirect=0.5)


def _subsurface_scene(method):
    """A lamp over a subsurface mesh ball (Principled; its upper half a plain diffuse, so that walks come
    out on another material and the queues must route them) and an analytic ball of the Subsurface
    Scattering node, under a dim sky."""
    from cudapt.scene import Instance, Light, Material
    from cudapt.shader_build import ProgramBuilder, constant
    f = lambda v: constant(v, "float")
    b = ProgramBuilder()
    b.closure("principled", f(1.0), [constant((0.8, 0.4, 0.3), "color"), f(0.0), f(0.4), f(1.45), f(0.0),
                                     constant((1.0,) * 3, "color"), f(0.0), None, f(0.0), f(0.0), None, f(0.0), f(1.33),
                                     f(0.8), constant((1.0, 0.5, 0.25), "vector"), f(1.0), f(1.3), f(0.3)],
              ("multiscatter",), mode=method)
    skin = Material("skin", kind="principled", base_color=(0.8, 0.4, 0.3))
    skin.program = b.finish()
    b = ProgramBuilder()
    b.closure("subsurface", f(1.0), [constant((0.9, 0.8, 0.5), "color"), f(2.0), constant((1.0, 1.0, 1.0), "vector"),
                                     f(1.4), f(0.6), f(0.0), None], mode=method)
    wax = Material("wax", base_color=(0.9, 0.8, 0.5))
    wax.program = b.finish()
    desc = furnace_scene(wax, radiance=0.1)
    desc.instances[0].to_world = np.diag([1.0, 1.0, 1.0, 1.0])
    desc.instances[0].to_world[:3, 3] = (0.6, 0.0, 0.0)
    desc.materials += [skin, Material("white", base_color=(0.7, 0.7, 0.7))]
    desc.meshes = [sphere_mesh()]
    to_world = np.eye(4)
    to_world[:3, 3] = (-0.6, 0.0, 0.0)
    desc.instances.append(Instance("ball", 0, to_world, [1, 2]))
    lamp = np.eye(4)
    lamp[:3, 3] = (1.0, -2.0, 2.0)
    desc.lights = [Light("lamp", "point", lamp, power=300.0, radius=0.1)]
    desc.camera = camera_looking_at((0, -5, 0.5), (0, 0, 0), half_fov_deg=16)
    return desc


@pytest.mark.parametrize("method", ["RANDOM_WALK", "RANDOM_WALK_SKIN"])
@pytest.mark.parametrize("queues", [False, True])
def test_subsurface_agrees_with_cpu(method, queues):
    """Subsurface scattering (issue 17) on both backends: walks inside a mesh and an analytic ball, the
    exits shaded by the subsurface kernel whichever material they come out on (with the material queues
    too)."""
    assert_backends_agree(_subsurface_scene(method), width=64, height=64, samples=512, seed=8, max_depth=8,
                          material_queues=queues)
