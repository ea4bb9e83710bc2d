"""The only caller of _core's scene building: SceneDescription -> _core.Scene, and a blocking render
helper on top of the Renderer's start / poll / wait."""
from __future__ import annotations

from typing import Callable

import numpy as np

from . import _core, denoise
from .scene import Camera, Light, Material, SceneDescription, World
from .settings import make_settings
from .shader_program import attribute_names, encode


def material_args(m: Material, attribute_ids: dict | None = None) -> dict:
    """The keyword arguments of Scene.add_material / set_material for m (attribute_ids: the scene's, from
    attribute_ids())."""
    try:
        program = None if m.program is None else encode(m.program, attribute_ids)
    except ValueError as e:
        raise _core.SceneError(f"material '{m.name}': shader program: {e}") from None
    return dict(name=m.name, kind=m.kind, base_color=m.base_color, specular_color=m.specular_color,
                emission=m.emission, ior=m.ior, roughness=m.roughness, metallic=m.metallic,
                transmission=m.transmission, one_sided_emission=m.one_sided, multiscatter=m.multiscatter,
                textures=dict(m.textures), normal_strength=m.normal_strength,
                program=program)


def attribute_ids(desc: SceneDescription) -> dict:
    """The ids of the mesh attributes the scene's programs read, by name."""
    return {name: k for k, name in enumerate(attribute_names(m.program for m in desc.materials))}


def set_camera(scene: _core.Scene, cam: Camera) -> None:
    scene.set_camera(np.asarray(cam.to_world, dtype=np.float64), list(cam.window), cam.lens_radius,
                     cam.focus_distance, cam.clip[0], cam.clip[1], cam.orthographic)


def set_world(scene: _core.Scene, w: World) -> None:
    if w.program is not None:
        scene.set_world_program(encode(w.program), int(w.bake_size[0]), int(w.bake_size[1]))
        return
    scene.set_world(w.color, w.strength, w.image, np.asarray(w.rotation, dtype=np.float64))


def add_light(scene: _core.Scene, light: Light) -> None:
    scene.add_light(light.name, light.kind, np.asarray(light.to_world, dtype=np.float64),
                    tuple(c * light.power for c in light.color), radius=light.radius,
                    soft_falloff=light.soft_falloff, spot_angle=light.spot_angle, spot_blend=light.spot_blend,
                    sun_angle=light.sun_angle, size_x=light.size[0], size_y=light.size[1],
                    visible_camera=light.visible_camera, cast_shadow=light.cast_shadow)


def build(desc: SceneDescription) -> _core.Scene:
    scene = _core.Scene()
    for t in desc.textures:
        image = np.asarray(t.image, dtype=np.float32)
        if image.ndim == 3 and image.shape[2] == 3:
            image = np.concatenate([image, np.ones(image.shape[:2] + (1,), np.float32)], axis=-1)
        scene.add_texture(t.name, np.ascontiguousarray(image), t.wrap)
    ids = attribute_ids(desc)
    for m in desc.materials:
        scene.add_material(**material_args(m, ids))
    for mesh in desc.meshes:
        index = scene.add_mesh(mesh.name, mesh.positions, mesh.indices, mesh.normals, mesh.material_ids, mesh.uvs,
                               None if mesh.texspace is None else np.asarray(mesh.texspace, np.float32))
        for name, corners in mesh.attributes.items():
            if name in ids:
                scene.add_mesh_attribute(index, ids[name], np.ascontiguousarray(corners, np.float32))
    for inst in desc.instances:
        visibility = dict(visible_camera=inst.visible_camera, visible_shadow=inst.visible_shadow,
                          visible_indirect=inst.visible_indirect, color=list(inst.color), random=inst.random,
                          pass_index=float(inst.pass_index))
        if isinstance(inst.shape, str):
            scene.add_instance(inst.name, inst.shape, np.asarray(inst.to_world), list(inst.materials), **visibility)
        else:
            scene.add_instance(inst.name, "mesh", np.asarray(inst.to_world), list(inst.materials), mesh=inst.shape,
                               **visibility)
    for light in desc.lights:
        add_light(scene, light)
    set_camera(scene, desc.camera)
    set_world(scene, desc.world)
    return scene


def settings_for(desc: SceneDescription, **overrides) -> _core.RenderSettings:
    """The scene file's settings, overridden by the caller's (None means "keep the file's")."""
    from .settings import SETTINGS_BY_NAME
    values = {k: v for k, v in desc.settings.items() if k in SETTINGS_BY_NAME}
    return make_settings(values, **overrides)


def render(scene: _core.Scene, settings: _core.RenderSettings,
           on_update: Callable[[dict], None] | None = None, poll_s: float = 0.1) -> tuple[np.ndarray, dict]:
    """Renders to completion (or until on_update returns False, which cancels) and returns the
    (height, width, 4) float32 image and the statistics; with settings.render_passes, the statistics'
    "passes" holds the render passes by Cycles' name (Renderer.passes())."""
    renderer = _core.Renderer()
    renderer.start(scene, settings)
    cancelled = False
    try:
        while renderer.running:
            renderer.poll(poll_s)
            if on_update is not None and on_update(renderer.statistics()) is False:
                renderer.cancel()
                cancelled = True
        renderer.wait()
    except BaseException:
        renderer.cancel()
        renderer.wait()
        raise
    stats = renderer.statistics()
    stats["message"] = renderer.message
    stats["cancelled"] = cancelled or stats["cancelled"]
    image, passes = finished_output(renderer, settings)
    if settings.render_passes or settings.denoise:
        stats["passes"] = passes if settings.render_passes else {k: v for k, v in passes.items() if k == "Noisy Image"}
    return image, stats


def samples_text(stats: dict, settings: _core.RenderSettings, unit: str = "samples") -> str:
    """The samples an ended render took, for a summary line: where adaptive sampling stopped pixels early,
    per pixel on average."""
    mean = stats["samples_done"] / max(1, settings.width * settings.height)
    if settings.adaptive_sampling and stats["pixels_sampling"] < settings.width * settings.height:
        return f"{settings.samples} {unit}, adaptive: {mean:.1f} a pixel on average"
    return f"{int(mean)} {unit}"


def finished_output(renderer: _core.Renderer, settings: _core.RenderSettings) -> tuple[np.ndarray, dict]:
    """An ended render's image and passes (by Cycles' name), denoised as settings ask once it finished
    (with the Noisy Image pass then); no passes unless settings record them."""
    image = renderer.image()
    if not (settings.render_passes or settings.denoise):
        return image, {}
    passes = renderer.passes()
    if settings.render_passes:  # Cycles' Debug Sample Count: the samples a pixel took over the render's samples
        counts = renderer.sample_counts()
        passes["Debug Sample Count"] = (counts / np.float32(max(settings.samples, 1))).astype(np.float32)[..., None]
        passes["Noise"] = renderer.noise()[..., None]  # the pixel's estimated relMSE (its half buffers)
    if renderer.statistics()["finished"]:
        image, passes = denoise.finish(image, passes, settings)
    return image, passes
