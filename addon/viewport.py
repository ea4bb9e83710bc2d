"""The viewport's progressive preview, without bpy: a session owns the native scene and a renderer,
restarts the render when something changes, and refines from coarse to fine (a resolution divider
first, then full resolution up to the sample count). The Blender engine drives it from view_update and
view_draw; tests drive it directly."""
from __future__ import annotations

import numpy as np

from . import _core, native
from .scene import Camera, SceneDescription
from .settings import make_settings
from .viewport_denoise import ViewportDenoiser

DIVIDERS = (4, 1)  # coarse stage first: 1/16 of the pixels at 1 spp
COARSE_SAMPLES = 1


class ViewportSession:
    def __init__(self, desc: SceneDescription, values: dict, width: int, height: int):
        self.values = dict(values)
        self.width, self.height = width, height
        self.desc = desc
        self.scene = native.build(desc)
        self.renderer = _core.Renderer()
        self.denoiser = ViewportDenoiser(self.values)
        self.stage = 0
        self.restarts = 0
        self.image = np.zeros((height, width, 4), np.float32)
        self.samples_shown = 0
        self.divider_shown = 0  # resolution divider of the picture in self.image
        self.denoised_shown = False  # whether self.image is the denoised preview
        self.restart()

    # -- changes: each stops the render, applies the change, and starts again from the coarse stage.
    def resize(self, width: int, height: int) -> None:
        if (width, height) != (self.width, self.height):
            self.width, self.height = width, height
            self.image = np.zeros((height, width, 4), np.float32)
            self.restart()

    def set_camera(self, camera: Camera) -> None:
        """A view change: the top-level BVH is rebuilt at most (the render origin moves), meshes never."""
        self._stop()
        self.desc.camera = camera
        native.set_camera(self.scene, camera)
        self.restart()

    def apply(self, transforms: list | None = None, materials: list | None = None, world=None,
              lights: list | None = None) -> None:
        """Edits that keep the geometry, applied together with one restart."""
        self._stop()
        for i, m in enumerate(transforms or []):
            self.scene.set_instance_transform(i, np.asarray(m, np.float64))
        for i, m in enumerate(materials or []):
            self.scene.set_material(i, **native.material_args(m, native.attribute_ids(self.desc)))
        if world is not None:
            native.set_world(self.scene, world)
        if lights is not None:
            self.desc.lights = lights
            self.scene.clear_lights()
            for light in lights:
                native.add_light(self.scene, light)
        self.restart()

    def set_values(self, values: dict) -> None:
        """Other settings (the panels changed): one restart with them."""
        self._stop()
        self.values.clear()
        self.values.update(values)  # in place: the denoiser reads the same dict
        self.restart()

    def replace_scene(self, desc: SceneDescription) -> None:
        """Geometry changed: a new native scene (mesh BVHs rebuilt)."""
        self._stop()
        self.desc = desc
        self.scene = native.build(desc)
        self.restart()

    # -- rendering
    def restart(self) -> None:
        self._stop()
        self.denoiser.reset()
        self.denoised_shown = False
        self.stage = 0
        self.restarts += 1
        self._start_stage()

    def _start_stage(self) -> None:
        divider = DIVIDERS[self.stage]
        samples = COARSE_SAMPLES if self.stage < len(DIVIDERS) - 1 else self.values.get("samples", 32)
        settings = make_settings(self.values, width=max(1, self.width // divider),
                                 height=max(1, self.height // divider), samples=samples, progressive=True,
                                 render_passes=self.values.get("render_passes") or self.denoiser.guided)
        self.renderer.start(self.scene, settings)

    def _stop(self) -> None:
        if self.renderer.running:
            self.renderer.cancel()
        self.renderer.wait()

    def update(self, timeout_s: float = 0.0) -> bool:
        """Takes the newest pass (or its denoised picture, once ready) into self.image; returns True when
        the picture changed."""
        updates = self.renderer.poll(timeout_s)
        changed = False
        if updates:
            _, _, w, h, rgba, spp = updates[-1]
            divider = DIVIDERS[self.stage]
            if divider > 1:  # coarse stage: each pixel stands for a divider x divider block
                rgba = np.repeat(np.repeat(rgba, divider, axis=0), divider, axis=1)
            elif self.denoiser.wants(spp):
                self.denoiser.submit(rgba, self.renderer.passes() if self.denoiser.guided else {}, spp)
            if not (divider == 1 and self.denoised_shown):  # a denoised picture stays until its successor
                self._show(rgba, spp, divider, denoised=False)
                changed = True
        ready = self.denoiser.take()
        if ready is not None:
            self._show(ready[0], ready[1], 1, denoised=True)
            changed = True
        if not self.renderer.running and self.stage < len(DIVIDERS) - 1:
            self.renderer.wait()
            self.stage += 1
            self._start_stage()
        return changed

    def _show(self, rgba: np.ndarray, samples: int, divider: int, denoised: bool) -> None:
        hh, ww = min(self.height, rgba.shape[0]), min(self.width, rgba.shape[1])
        self.image[:hh, :ww] = rgba[:hh, :ww]
        self.samples_shown = samples
        self.divider_shown = divider
        self.denoised_shown = denoised

    @property
    def done(self) -> bool:
        return self.stage == len(DIVIDERS) - 1 and not self.renderer.running and not self.denoiser.busy

    def close(self) -> None:
        self._stop()
        self.denoiser.close()
