"""Rendering .blend files without the UI: open the file with bpy, export each frame through the same
exporter the engine uses. Used by `python -m cudapt render scene.blend --frames A-B -o out_####.exr`."""
from __future__ import annotations

import os
import re

import bpy
import numpy as np

from .._core import SceneError
from .frame import prepare_frame


def frame_path(pattern: str, frame: int) -> str:
    """Replaces the last run of '#' with the zero-padded frame number (Blender's convention)."""
    runs = list(re.finditer(r"#+", pattern))
    if not runs:
        return pattern
    m = runs[-1]
    return pattern[:m.start()] + str(frame).zfill(len(m.group())) + pattern[m.end():]


def open_blend(path: str):
    """Opens path with the engine registered first, so a file set to cudapt finds its engine on load."""
    if not hasattr(bpy.types.Scene, "cudapt"):
        import cudapt
        cudapt.register()
    try:
        bpy.ops.wm.open_mainfile(filepath=path)
    except RuntimeError as e:  # not a .blend, a truncated one, one from a newer Blender
        why = str(e).strip().splitlines()[0].removeprefix("Error: ")
        raise SceneError(f"{path}: Blender cannot open it ({why})") from None
    return bpy.context.scene


def input_files(blend_path: str) -> list[str]:
    """The open .blend and every image file it reads (what an output must not replace)."""
    files = [os.path.abspath(blend_path)]
    for image in bpy.data.images:
        if image.source in ("FILE", "SEQUENCE", "TILED") and image.filepath and image.packed_file is None:
            files.append(os.path.abspath(bpy.path.abspath(image.filepath)))
    return files


def export_frame(scene, frame: int):
    """The scene at frame (frame.Frame: description, warnings, settings values, passes)."""
    scene.frame_set(frame)
    return prepare_frame(bpy.context.evaluated_depsgraph_get(), bpy.context.view_layer or scene.view_layers[0])


def write_preview(scene, path: str, rgba: np.ndarray) -> None:
    """An 8-bit PNG of the render as Blender would save it: through the scene's colour management (view
    transform, look, exposure, display), by Blender's own writer. The scene's output format is restored."""
    height, width = rgba.shape[:2]
    image = bpy.data.images.new("cudapt preview", width, height, alpha=True, float_buffer=True)
    settings = scene.render.image_settings
    saved = settings.file_format, settings.color_mode, settings.color_depth
    try:
        image.pixels.foreach_set(np.ascontiguousarray(rgba[::-1], dtype=np.float32).ravel())
        settings.file_format = "PNG"
        settings.color_mode = "RGBA" if scene.render.film_transparent else "RGB"
        settings.color_depth = "8"
        image.save_render(path, scene=scene)
    finally:
        settings.file_format = saved[0]
        settings.color_mode, settings.color_depth = saved[1], saved[2]
        bpy.data.images.remove(image)
