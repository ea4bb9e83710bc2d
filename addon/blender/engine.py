"""The render engine Blender lists as "cudapt": F12 and animation renders stream passes or tiles into
the render result; material/world previews render quickly at low sample counts."""
from __future__ import annotations

import time

import bpy
import numpy as np

from .. import _core, memory, native
from ..settings import make_settings
from .frame import prepare_frame, wanted_passes
from .viewport_draw import draw_image
from .viewport_sync import ViewportSync, view_camera

PREVIEW_SAMPLES = 16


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
        self.session = None  # a ViewportSync while the viewport shows Rendered mode

    def __del__(self):
        session = getattr(self, "session", None)
        if session is not None:
            session.close()

    # -- viewport (Rendered shading): re-export what changed, restart, draw the newest pass.
    def view_update(self, context, depsgraph):
        region = context.region
        try:
            if self.session is None:
                self.session = ViewportSync(self.report)
            self.session.update(depsgraph, region.width, region.height)
        except Exception as e:
            self.report({"ERROR"}, f"cudapt: {e}")

    def view_draw(self, context, depsgraph):
        if self.session is None or self.session.viewport is None:
            return
        region = context.region
        viewport = self.session.draw_state(region.width, region.height, view_camera(context.region_data))
        scene = depsgraph.scene
        draw_image(viewport.image, lambda: self.bind_display_space_shader(scene), self.unbind_display_space_shader)
        if not viewport.done:
            self.tag_redraw()

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", "COLOR")
        denoise = scene is not None and scene.cudapt.denoise  # (it shows Cycles' checkbox until set here)
        for name, channels, ids, kind, _ in wanted_passes(renderlayer, denoise):
            self.register_pass(scene, renderlayer, name, channels, ids, kind)

    def render(self, depsgraph):
        try:
            self._show("Exporting the scene")
            frame = prepare_frame(depsgraph)
            self._report_warnings(frame.warnings)
            values = frame.values
            passes = [] if self.is_preview else frame.passes
            if self.is_preview:
                values.update(samples=min(values["samples"], PREVIEW_SAMPLES), progressive=True, denoise=False)
            values["render_passes"] = bool(passes)
            settings = make_settings(values)
            self._show("Building the scene")
            native_scene = native.build(frame.description)
        except Exception as e:  # never take Blender down: report and give an empty result
            self.report({"ERROR"}, f"cudapt: {e}")
            return
        # update_render_passes tells the compositor; the render result gets its passes from add_pass.
        for name, channels, ids, _, _ in passes:
            self.add_pass(name, channels, ids, layer=depsgraph.view_layer.name)
        self._run(native_scene, settings)

    def _report_warnings(self, warnings):
        """The export's warnings, except for Blender's own material and world preview scenes (whose
        internal objects are not the user's to fix)."""
        if not self.is_preview:
            for message in warnings:
                self.report({"WARNING"}, message)

    def _break_requested(self) -> bool:
        """Esc in Blender (test_break), asked once per poll: the render loop cancels within one poll."""
        return self.test_break()

    @staticmethod
    def _write_finished(result, image, passes):
        """The finished render's image and passes into result (a whole-frame result)."""
        result.layers[0].passes["Combined"].rect.foreach_set(to_blender_rows(image))
        for name, array in passes.items():
            target = result.layers[0].passes.get(name)
            if target is not None:
                target.rect.foreach_set(to_blender_rows(array))

    def _show(self, text: str):
        """The status line under the image (a method of ours, so tests can read it)."""
        self.update_stats("", text)

    def _report_memory(self):
        device = memory.device_bytes()
        self.update_memory_stats(memory_used=memory.host_bytes() / 2**20, memory_peak=memory.peak_host_bytes() / 2**20)
        return f" | Device memory {memory.mib(device)}" if device else ""

    def _run(self, native_scene, settings):
        renderer = _core.Renderer()
        try:
            self._show("Building the BVH and uploading")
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
        spp_done = 0  # samples of the last update (with adaptive sampling, the pixels still sampling have them)
        try:
            while True:
                updates = renderer.poll(0.05)
                for x, y, tw, th, rgba, spp in updates:
                    spp_done = max(spp_done, spp) if settings.progressive else spp_done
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
                if not settings.progressive:
                    spp_done = stats["samples_done"] // max(1, w * h)
                self._show(f"Sample {spp_done}/{settings.samples} | {elapsed:.1f} s | "
                                      f"Remaining {remaining:.1f} s | {stats['device']}{self._report_memory()}")
                if self._break_requested():
                    renderer.cancel()
                if not renderer.running and not updates:
                    break
            renderer.wait()
            stats = renderer.statistics()
            if (settings.render_passes or settings.denoise) and stats["finished"]:
                if settings.denoise:
                    self._show(f"Denoising | {stats['elapsed']:.1f} s")
                image, passes = native.finished_output(renderer, settings)
                if full is None:  # tiles were ended one by one: these go in one more whole-frame result
                    full = self.begin_result(0, 0, w, h)
                self._write_finished(full, image, passes)
            ended = "Finished" if stats["finished"] else "Cancelled"
            error = f" | relMSE ~{stats['error_estimate']:.2g}" if stats["finished"] else ""
            self._show(f"{ended} | {native.samples_text(stats, settings)} | "
                                  f"{stats['elapsed']:.1f} s{error} | {stats['device']}{self._report_memory()}")
        except Exception as e:
            renderer.cancel()
            self.report({"ERROR"}, f"cudapt: {e}")
        finally:
            if full is not None:
                self.end_result(full)


def register():
    bpy.utils.register_class(CudaptRenderEngine)


def unregister():
    bpy.utils.unregister_class(CudaptRenderEngine)
