"""The render engine Blender lists as "cudapt": F12 and animation renders stream passes or tiles into
the render result; material/world previews render quickly at low sample counts."""
from __future__ import annotations

import time

import bpy
import numpy as np

from .. import _core, native
from ..image_io import PASS_CHANNELS
from ..scene import Camera
from ..settings import make_settings
from ..viewport import ViewportSession
from . import export, properties
from .viewport_draw import draw_image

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


# Cycles' passes cudapt renders beside Combined: name, channels, channel ids, type, the view-layer flag.
PASSES = [(name, len(PASS_CHANNELS[name]), PASS_CHANNELS[name], kind, flag) for name, kind, flag in
          (("Depth", "VALUE", "use_pass_z"), ("Normal", "VECTOR", "use_pass_normal"),
           ("Denoising Albedo", "COLOR", "denoising"), ("Denoising Normal", "VECTOR", "denoising"))]


def wanted_passes(view_layer) -> list:
    """The PASSES the view layer asks for (Denoising Data through Cycles' own view-layer flag)."""
    cycles = getattr(view_layer, "cycles", None)
    flags = {"use_pass_z": view_layer.use_pass_z, "use_pass_normal": view_layer.use_pass_normal,
             "denoising": bool(getattr(cycles, "denoising_store_passes", False))}
    return [p for p in PASSES if flags[p[4]]]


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
        for name, channels, ids, kind, _ in wanted_passes(renderlayer):
            self.register_pass(scene, renderlayer, name, channels, ids, kind)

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
            passes = [] if self.is_preview else wanted_passes(depsgraph.view_layer)
            values["render_passes"] = bool(passes)
            settings = make_settings(values, width=w, height=h)
            native_scene = native.build(exported.description)
        except Exception as e:  # never take Blender down: report and give an empty result
            self.report({"ERROR"}, f"cudapt: {e}")
            return
        # update_render_passes tells the compositor; the render result gets its passes from add_pass.
        for name, channels, ids, _, _ in passes:
            self.add_pass(name, channels, ids, layer=depsgraph.view_layer.name)
        self._run(native_scene, settings)

    def _break_requested(self) -> bool:
        """Esc in Blender (test_break), asked once per poll: the render loop cancels within one poll."""
        return self.test_break()

    @staticmethod
    def _write_passes(result, renderer):
        """The finished render's passes into result (a whole-frame result)."""
        for name, array in renderer.passes().items():
            target = result.layers[0].passes.get(name)
            if target is not None:
                target.rect.foreach_set(to_blender_rows(array))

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
                if self._break_requested():
                    renderer.cancel()
                if not renderer.running and not updates:
                    break
            renderer.wait()
            if settings.render_passes and renderer.statistics()["finished"]:
                if full is None:  # tiles were ended one by one: the passes go in one more whole-frame result
                    full = self.begin_result(0, 0, w, h)
                    full.layers[0].passes["Combined"].rect.foreach_set(to_blender_rows(renderer.image()))
                self._write_passes(full, renderer)
        except Exception as e:
            renderer.cancel()
            self.report({"ERROR"}, f"cudapt: {e}")
        finally:
            if full is not None:
                self.end_result(full)


class ViewportSync:
    """Keeps a ViewportSession in step with the depsgraph: the first update exports everything; later
    ones re-export only what changed (no mesh is converted again unless geometry changed), and a view
    change only moves the camera."""

    def __init__(self, report):
        self.report = report
        self.viewport: ViewportSession | None = None
        self.exported = None
        self.camera = None

    def update(self, depsgraph, width, height, kinds: set | None = None):
        """kinds: what changed (see classify_updates), read from depsgraph.updates when not given."""
        scene = depsgraph.scene
        values = properties.settings_values(scene, preview=True)
        if self.viewport is None:
            self.exported = export.export_scene(depsgraph, width, height)
            for message in self.exported.warnings:
                self.report({"WARNING"}, message)
            self.viewport = ViewportSession(self.exported.description, values, width, height)
            return
        kinds = classify_updates(depsgraph) if kinds is None else kinds
        if not kinds:
            return
        previous = self.exported
        self.exported = export.export_scene(depsgraph, width, height, reuse=None if "geometry" in kinds else previous)
        desc = self.exported.description
        desc.camera = self.viewport.desc.camera  # the view's camera, not the scene camera
        old = previous.description
        # Meshes the export reused are the same objects; a new mesh or texture (a material that now samples
        # another image) needs the scene rebuilt like a geometry edit.
        same_layout = (len(desc.meshes) == len(old.meshes) and all(a is b for a, b in zip(desc.meshes, old.meshes)) and
                       len(desc.materials) == len(old.materials) and
                       [t.name for t in desc.textures] == [t.name for t in old.textures] and
                       native.attribute_ids(desc) == native.attribute_ids(old) and
                       [layout(i) for i in desc.instances] == [layout(i) for i in old.instances])
        if "geometry" in kinds or not same_layout:
            self.viewport.replace_scene(desc)
            return
        lights_changed = kinds & {"light", "transform"} and lights_key(desc.lights) != lights_key(old.lights)
        self.viewport.apply(transforms=[i.to_world for i in desc.instances] if "transform" in kinds else None,
                            materials=desc.materials if "material" in kinds else None,
                            world=desc.world if "world" in kinds else None,
                            lights=desc.lights if lights_changed else None)

    def draw_state(self, width, height, camera) -> ViewportSession:
        self.viewport.resize(width, height)
        if self.camera is None or not same_camera(camera, self.camera):
            self.camera = camera
            self.viewport.set_camera(camera)
        self.viewport.update(0.0)
        return self.viewport

    def close(self):
        if self.viewport is not None:
            self.viewport.close()


def layout(inst) -> tuple:
    """What of an instance only a scene rebuild changes (its transform and materials are set in place)."""
    return inst.shape, inst.materials, inst.visible_camera, inst.visible_shadow, inst.visible_indirect


def lights_key(lights: list) -> list:
    """A comparable form of a light list (their matrices are numpy arrays)."""
    return [(light.to_world.tobytes(), light.name, light.kind, tuple(light.color), light.power, light.radius,
             light.soft_falloff, light.spot_angle, light.spot_blend, light.sun_angle, tuple(light.size))
            for light in lights]


def classify_updates(depsgraph) -> set:
    """What the depsgraph says changed: geometry, transform, material, world, light (a set of those words)."""
    kinds = set()
    for update in depsgraph.updates:
        data = update.id
        if isinstance(data, bpy.types.Material):
            kinds.add("material")
        elif isinstance(data, bpy.types.Light):
            kinds.add("light")
        elif isinstance(data, bpy.types.World):
            kinds.add("world")
        elif isinstance(data, bpy.types.Object) or isinstance(data, bpy.types.Mesh):
            if update.is_updated_geometry:
                kinds.add("geometry")
            if update.is_updated_transform:
                kinds.add("transform")
            if update.is_updated_shading:
                kinds.add("material")
        elif isinstance(data, bpy.types.Collection) or isinstance(data, bpy.types.Scene):
            if update.is_updated_geometry:
                kinds.add("geometry")
    return kinds


def view_camera(view) -> Camera:
    """The viewport's camera from its view and projection matrices (OpenGL conventions)."""
    to_world = np.array(view.view_matrix.inverted(), dtype=np.float64)
    p = np.array(view.window_matrix, dtype=np.float64)
    if view.is_perspective:
        # At distance 1 the frustum spans ((p02 - 1) / p00, (p02 + 1) / p00) in x, likewise in y.
        window = ((p[0, 2] - 1) / p[0, 0], (p[0, 2] + 1) / p[0, 0], (p[1, 2] - 1) / p[1, 1], (p[1, 2] + 1) / p[1, 1])
        return Camera(to_world=to_world, window=window)
    # Orthographic: x_ndc = p00 x + p03 on the view plane, likewise y; the clip range (near is behind the
    # view's origin in Blender's orthographic views) from z_ndc = p22 z + p23 = -1 at z = -near, 1 at -far.
    window = ((-1 - p[0, 3]) / p[0, 0], (1 - p[0, 3]) / p[0, 0], (-1 - p[1, 3]) / p[1, 1], (1 - p[1, 3]) / p[1, 1])
    near, far = (p[2, 3] + 1) / p[2, 2], (p[2, 3] - 1) / p[2, 2]
    to_world[:3, 3] -= to_world[:3, 2] * min(near, 0.0)  # start the rays at the near plane when it is behind
    return Camera(to_world=to_world, window=window, clip=(max(near, 0.0), far - min(near, 0.0)), orthographic=True)


def same_camera(a: Camera, b: Camera) -> bool:
    return (np.array_equal(a.to_world, b.to_world) and tuple(a.window) == tuple(b.window) and
            tuple(a.clip) == tuple(b.clip) and a.orthographic == b.orthographic)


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
