"""Rendering .blend files without the UI: open the file with bpy, export each frame through the same
exporter the engine uses. Used by `python -m cudapt render scene.blend --frames A-B -o out_####.exr`."""
from __future__ import annotations

import re

import bpy

from . import export, properties
from .engine import border_rect, render_size, wanted_passes


def frame_path(pattern: str, frame: int) -> str:
    """Replaces the last run of '#' with the zero-padded frame number (Blender's convention)."""
    runs = list(re.finditer(r"#+", pattern))
    if not runs:
        return pattern
    m = runs[-1]
    return pattern[:m.start()] + str(frame).zfill(len(m.group())) + pattern[m.end():]


def open_blend(path: str):
    bpy.ops.wm.open_mainfile(filepath=path)
    if not hasattr(bpy.types.Scene, "cudapt"):
        import cudapt
        cudapt.register()
    return bpy.context.scene


def export_frame(scene, frame: int):
    """(SceneDescription, warnings, settings values) of the scene at frame."""
    scene.frame_set(frame)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    width, height = render_size(scene)
    (_, _, w, h), border = border_rect(scene, width, height)
    exported = export.export_scene(depsgraph, width, height, border)
    values = properties.settings_values(scene)
    values["width"], values["height"] = w, h
    return exported.description, exported.warnings, values


def wanted_pass_names(scene) -> list:
    """The render passes the scene's active view layer asks for (Depth, Normal, Denoising ...)."""
    return [p[0] for p in wanted_passes(bpy.context.view_layer or scene.view_layers[0])]
