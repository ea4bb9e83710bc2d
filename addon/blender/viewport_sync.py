"""The viewport's Rendered mode kept in step with Blender: what changed in the depsgraph is re-exported
and applied to the running ViewportSession (a view change only moves the camera)."""
from __future__ import annotations

import bpy
import numpy as np

from .. import native
from ..scene import Camera
from ..viewport import ViewportSession
from . import export, properties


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
        if values != self.viewport.values:  # a setting changed in the panels: the preview restarts with it
            self.viewport.set_values(values)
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
