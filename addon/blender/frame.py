"""One frame as the renderer takes it, from Blender's depsgraph: the exported scene, the render settings
for the region rendered (border and resolution percentage applied) and the passes the view layer asks
for. F12, the headless command and the JSON export operator all start here."""
from __future__ import annotations

from dataclasses import dataclass

from ..image_io import PASS_CHANNELS
from ..scene import SceneDescription
from . import export, properties

# Cycles' passes cudapt renders beside Combined: name, channels, channel ids, type, the view-layer flag.
PASSES = [(name, len(PASS_CHANNELS[name]), PASS_CHANNELS[name], kind, flag) for name, kind, flag in
          (("Depth", "VALUE", "use_pass_z"), ("Normal", "VECTOR", "use_pass_normal"),
           ("Denoising Albedo", "COLOR", "denoising"), ("Denoising Normal", "VECTOR", "denoising"),
           ("Noisy Image", "COLOR", "noisy"), ("Debug Sample Count", "VALUE", "pass_debug_sample_count"),
           ("Noise", "VALUE", "pass_debug_sample_count"))]  # cudapt's own, beside Cycles' debug pass


@dataclass
class Frame:
    description: SceneDescription
    warnings: list
    values: dict  # RenderSettings values; width and height are the region rendered
    passes: list  # the PASSES entries the view layer asks for


def render_size(scene) -> tuple[int, int]:
    r = scene.render
    scale = r.resolution_percentage / 100.0
    return max(1, int(r.resolution_x * scale)), max(1, int(r.resolution_y * scale))


def border_rect(scene, width, height):
    """The region to render in pixels, Blender's way (origin bottom-left), and its frame fractions."""
    r = scene.render
    if not r.use_border:
        return (0, 0, width, height), None
    x0, x1 = int(r.border_min_x * width), int(r.border_max_x * width)
    y0, y1 = int(r.border_min_y * height), int(r.border_max_y * height)
    x1, y1 = max(x1, x0 + 1), max(y1, y0 + 1)
    return (x0, y0, x1 - x0, y1 - y0), (x0 / width, x1 / width, y0 / height, y1 / height)


def wanted_passes(view_layer, denoise: bool = False) -> list:
    """The PASSES the view layer asks for (Denoising Data through Cycles' own view-layer flag; with it, a
    denoised render keeps its Noisy Image, as Cycles')."""
    cycles = getattr(view_layer, "cycles", None)
    data = bool(getattr(cycles, "denoising_store_passes", False))
    flags = {"use_pass_z": view_layer.use_pass_z, "use_pass_normal": view_layer.use_pass_normal,
             "denoising": data, "noisy": data and denoise,
             "pass_debug_sample_count": bool(getattr(cycles, "pass_debug_sample_count", False))}
    return [p for p in PASSES if flags[p[4]]]


def prepare_frame(depsgraph, view_layer=None) -> Frame:
    """The depsgraph's current frame, ready to build and render (view_layer: whose passes; the
    depsgraph's by default)."""
    scene = depsgraph.scene
    width, height = render_size(scene)
    (_, _, w, h), border = border_rect(scene, width, height)
    exported = export.export_scene(depsgraph, width, height, border)
    values = properties.settings_values(scene)
    passes = wanted_passes(view_layer or depsgraph.view_layer, values["denoise"])
    values.update(width=w, height=h, render_passes=bool(passes))
    return Frame(exported.description, exported.warnings, values, passes)
