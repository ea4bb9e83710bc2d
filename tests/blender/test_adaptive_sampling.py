"""Adaptive sampling in Blender: with Cycles' Noise Threshold on (cudapt takes the threshold and min samples
from scene.cycles), both engines render the same brightness, and cudapt's Debug Sample Count pass (Cycles'
name and flag) shows the pixels it stopped early. (Cycles' own sample-count pass does not reach a file in
bpy 5.0's background mode, so the two engines' counts are not compared here; the rule and schedule are
tests/numerics/test_adaptive_sampling.py's.)"""
import pytest

import blender_scenes
from tests.blender.conftest import render_to_array
from tests.blender.test_cycles_brightness import cycles_settings
from tests.blender.test_engine import capture_finished

bpy = pytest.importorskip("bpy")


def test_adaptive_render_matches_cycles_and_stops_pixels_early(tmp_path, monkeypatch):
    scene = blender_scenes.world_lit()
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 512)
    scene.cycles.use_adaptive_sampling, scene.cycles.adaptive_threshold = True, 0.01
    scene.view_layers[0].cycles.pass_debug_sample_count = True
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 512, "CPU"
    assert scene.cudapt.adaptive_sampling and scene.cudapt.adaptive_threshold == pytest.approx(0.01)
    scene.render.engine = "CUDAPT"
    seen = capture_finished(monkeypatch)
    bpy.ops.render.render()
    counts = seen["Debug Sample Count"][..., 0]
    ratio = seen["Combined"][..., :3].mean() / reference[..., :3].mean()
    print(f"cudapt / Cycles brightness {ratio:.4f}; samples a pixel {counts.mean() * 512:.1f} of 512")
    assert counts.max() == 1.0 and counts.min() < 0.5 and counts.mean() < 0.8  # some went on, most stopped
    assert abs(ratio - 1) < 0.02
