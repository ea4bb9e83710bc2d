"""Frames: the CLI on a .blend (what a farm job runs), and animation renders through the engine."""
import os
import subprocess
import sys

import bpy
import numpy as np

import blender_scenes
from cudapt.image_io import read_image


def animated_blend(tmp_path):
    scene = blender_scenes.world_lit()
    ball = bpy.data.objects["Ball"]
    scene.frame_start, scene.frame_end = 1, 3
    for frame, x in ((1, -1.5), (3, 1.5)):
        ball.location.x = x
        ball.keyframe_insert("location", frame=frame)
    scene.cudapt.samples = 2
    scene.cudapt.device = "CPU"
    path = str(tmp_path / "anim.blend")
    blender_scenes.save(path)
    return scene, path


def test_cli_renders_frame_ranges_with_padding(tmp_path):
    _, path = animated_blend(tmp_path)
    out = str(tmp_path / "frame_####.exr")
    r = subprocess.run([sys.executable, "-m", "cudapt", "render", path, "--frames", "1-3", "-o", out, "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    images = [read_image(str(tmp_path / f"frame_{f:04d}.exr")) for f in (1, 2, 3)]
    assert images[0].shape == (48, 64, 3)
    assert not np.array_equal(images[0], images[2])  # the ball moved
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".cudapt-")]


def test_cli_writes_the_passes_the_view_layer_asks_for(tmp_path):
    import OpenEXR
    scene = blender_scenes.world_lit()
    scene.cudapt.samples = 1
    scene.cudapt.device = "CPU"
    scene.view_layers[0].use_pass_z = True
    path = str(tmp_path / "passes.blend")
    blender_scenes.save(path)
    out = str(tmp_path / "passes.exr")
    r = subprocess.run([sys.executable, "-m", "cudapt", "render", path, "-o", out, "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    channels = OpenEXR.File(out, separate_channels=True).channels()
    assert set(channels) == {"R", "G", "B", "A", "Depth.Z"}  # Depth asked for, Normal and denoising not
    depth = channels["Depth.Z"].pixels
    assert depth.shape == (48, 64) and depth.min() > 0.0 and depth.max() == np.float32(1e10)  # ball, background


def test_cli_blend_errors_exit_non_zero(tmp_path):
    r = subprocess.run([sys.executable, "-m", "cudapt", "render", str(tmp_path / "absent.blend")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode != 0 and "file not found" in r.stderr
    _, path = animated_blend(tmp_path)
    r = subprocess.run([sys.executable, "-m", "cudapt", "render", path, "--frames", "1-2", "-o",
                        str(tmp_path / "no_pattern.exr")], capture_output=True, text=True, timeout=300)
    assert r.returncode != 0 and "need '#'" in r.stderr


def test_animation_render_through_the_engine(tmp_path):
    scene, _ = animated_blend(tmp_path)
    scene.render.engine = "CUDAPT"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.filepath = str(tmp_path / "anim_")
    scene.render.use_persistent_data = True
    bpy.ops.render.render(animation=True)
    written = sorted(p for p in os.listdir(tmp_path) if p.startswith("anim_") and p.endswith(".exr"))
    assert written == ["anim_0001.exr", "anim_0002.exr", "anim_0003.exr"]


def test_cli_on_a_blend_opens_it_with_the_engine_and_previews_through_its_view_transform(tmp_path):
    """No "engine not available" on opening a file set to cudapt; the .png beside the .exr is what Blender's
    colour management makes of it: the plain sRGB curve under Standard, AgX's tone curve under AgX."""
    from PIL import Image

    from cudapt.image_io import to_srgb8
    scene = blender_scenes.world_lit()
    scene.cudapt.samples, scene.cudapt.device = 2, "CPU"
    scene.render.resolution_x, scene.render.resolution_y = 32, 24
    scene.render.engine = "CUDAPT"
    previews = {}
    for transform in ("Standard", "AgX"):
        scene.view_settings.view_transform = transform
        path = str(tmp_path / f"{transform}.blend")
        blender_scenes.save(path)
        out = tmp_path / f"{transform}.exr"
        r = subprocess.run([sys.executable, "-m", "cudapt", "render", path, "-o", str(out)], capture_output=True,
                           text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        assert "not available" not in r.stderr + r.stdout
        previews[transform] = np.asarray(Image.open(tmp_path / f"{transform}.png").convert("RGB"), dtype=np.int16)
        linear = read_image(str(out))  # the same both times: only the view transform differs
    standard = to_srgb8(linear)
    assert np.abs(previews["Standard"] - standard.astype(np.int16)).max() <= 2
    assert np.abs(previews["AgX"] - previews["Standard"]).mean() > 5
