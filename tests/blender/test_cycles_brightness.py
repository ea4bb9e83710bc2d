"""Same .blend, same brightness as Cycles (DESIGN.md: light units match Cycles), on what cudapt models
today: world light, lamps (with and without soft falloff), emissive meshes, glass, mirrors, diffuse."""
import functools

import pytest

import blender_scenes
from tests.blender.conftest import render_to_array


def cycles_settings(scene, samples):
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.sample_clamp_indirect = 0.0  # cudapt does not clamp
    scene.cycles.sample_clamp_direct = 0.0
    scene.cycles.blur_glossy = 0.0  # Filter Glossy roughens sharp glass after diffuse bounces: not modelled


@pytest.mark.parametrize("build, tolerance", [
    (blender_scenes.world_lit, 0.02),
    (blender_scenes.emitter_glass_mirror, 0.02),
    (functools.partial(blender_scenes.lamp_room, soft_falloff=True), 0.02),
    (functools.partial(blender_scenes.lamp_room, soft_falloff=False), 0.02),
    (blender_scenes.default_cube, 0.02),
    (blender_scenes.rough_metal_and_glass, 0.02),
    (functools.partial(blender_scenes.rough_metal_and_glass, distribution="GGX"), 0.02),
], ids=["world_lit", "emitter_glass_mirror", "lamp_room_soft_falloff", "lamp_room_sharp_falloff", "default_cube",
        "rough_metal_and_glass", "rough_metal_and_glass_single_scattering"])
def test_mean_brightness_matches_cycles(tmp_path, build, tolerance):
    assert_brightness_matches_cycles(tmp_path, build(), tolerance)


def assert_brightness_matches_cycles(tmp_path, scene, tolerance):
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 256)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples = 256
    scene.cudapt.device = "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")
    ratio = ours.mean() / reference.mean()
    print(f"cudapt / Cycles mean brightness {ratio:.4f}")
    assert abs(ratio - 1) < tolerance, f"cudapt / Cycles mean brightness {ratio:.4f}"


def test_hdri_lit_scene_matches_cycles(tmp_path, assets):
    # A clay ball and a chrome ball under a measured HDRI with a Mapping rotation (importance-sampled
    # by both renderers).
    import os
    scene = blender_scenes.hdri_lit(os.path.join(assets, "hdri", "venice_sunset_1k.hdr"))
    assert_brightness_matches_cycles(tmp_path, scene, 0.02)
