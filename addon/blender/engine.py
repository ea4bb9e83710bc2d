"""The render engine Blender lists as "cudapt": F12 and animation renders stream passes or tiles into
the render result; material/world previews render quickly at low sample counts."""
from __future__ import annotations

import time

import bpy
import numpy as np

from .. import _core, native
from ..settings import make_settings
from . import export, properties

PREVIEW_SAMPLES = 16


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


def to_blender_rows(rgba: np.ndarray) -> np.ndarray:
    """Our row 0 is the top; the render result's is the bottom. One flat float32 array for foreach_set."""
    return np.ascontiguousarray(rgba[::-1], dtype=np.float32).ravel()


class CudaptRenderEngine(bpy.types.RenderEngine):
    bl_idname = "CUDAPT"
    bl_label = "cudapt"
    bl_use_preview = True
    bl_use_shading_nodes_custom = False
    bl_use_eevee_viewport = True

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.native_scene = None

    def render(self, depsgraph):
        scene = depsgraph.scene
        width, height = render_size(scene)
        (_, _, w, h), border = border_rect(scene, width, height)
        try:
            exported = export.export_scene(depsgraph, width, height, border)
            for message in exported.warnings:
                self.report({"WARNING"}, message)
            values = properties.settings_values(scene)
            if self.is_preview:
                values["samples"] = min(values["samples"], PREVIEW_SAMPLES)
                values["progressive"] = True
            settings = make_settings(values, width=w, height=h)
            native_scene = native.build(exported.description)
        except Exception as e:  # never take Blender down: report and give an empty result
            self.report({"ERROR"}, f"cudapt: {e}")
            return
        self._run(native_scene, settings)

    def _run(self, native_scene, settings):
        renderer = _core.Renderer()
        try:
            renderer.start(native_scene, settings)
        except Exception as e:
            self.report({"ERROR"}, f"cudapt: {e}")
            return
        if renderer.message:
            self.report({"INFO"}, renderer.message)
        w, h = settings.width, settings.height
        # The render result covers the border region only: coordinates are relative to it.
        full = self.begin_result(0, 0, w, h) if settings.progressive else None
        start = time.perf_counter()
        try:
            while True:
                updates = renderer.poll(0.05)
                for x, y, tw, th, rgba, spp in updates:
                    if full is not None:
                        full.layers[0].passes["Combined"].rect.foreach_set(to_blender_rows(rgba))
                        self.update_result(full)
                    else:
                        result = self.begin_result(x, h - (y + th), tw, th)
                        result.layers[0].passes["Combined"].rect.foreach_set(to_blender_rows(rgba))
                        self.end_result(result)
                stats = renderer.statistics()
                self.update_progress(stats["progress"])
                elapsed = time.perf_counter() - start
                remaining = elapsed * (1 - stats["progress"]) / stats["progress"] if stats["progress"] > 0 else 0
                spp_done = stats["samples_done"] // max(1, w * h)
                self.update_stats("", f"Sample {spp_done}/{settings.samples} | {elapsed:.1f} s | "
                                      f"Remaining {remaining:.1f} s | {stats['device']}")
                if self.test_break():
                    renderer.cancel()
                if not renderer.running and not updates:
                    break
            renderer.wait()
        except Exception as e:
            renderer.cancel()
            self.report({"ERROR"}, f"cudapt: {e}")
        finally:
            if full is not None:
                self.end_result(full)


def compatible_panels():
    """Blender's standard panels (material, world, camera, output, ...) that serve any engine listing
    BLENDER_RENDER: cudapt shows them too, as Cycles does."""
    for name in dir(bpy.types):
        panel = getattr(bpy.types, name)
        engines = getattr(panel, "COMPAT_ENGINES", None)
        if isinstance(engines, set) and "BLENDER_RENDER" in engines:
            yield panel


def register():
    bpy.utils.register_class(CudaptRenderEngine)
    for panel in compatible_panels():
        panel.COMPAT_ENGINES.add("CUDAPT")


def unregister():
    for panel in compatible_panels():
        panel.COMPAT_ENGINES.discard("CUDAPT")
    bpy.utils.unregister_class(CudaptRenderEngine)
