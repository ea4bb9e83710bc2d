"""The viewport: depsgraph updates restart the preview without re-converting meshes, and the drawing
code puts the pixels on screen (tested offscreen: the gpu module works after a Workbench render)."""
import time

import bpy
import numpy as np
import pytest

import blender_scenes
from cudapt import _core
from cudapt.blender.viewport_sync import ViewportSync, classify_updates


class Update:
    def __init__(self, id, geometry=False, transform=False, shading=False):
        self.id, self.is_updated_geometry = id, geometry
        self.is_updated_transform, self.is_updated_shading = transform, shading


class Depsgraph:
    """The update list a depsgraph handler would see."""

    def __init__(self, updates):
        self.updates = updates


def settle(viewport, limit_s=60):
    deadline = time.time() + limit_s
    while not viewport.done and time.time() < deadline:
        viewport.update(0.05)
    viewport.update(0.0)


def test_updates_are_classified():
    blender_scenes.world_lit()
    ball = bpy.data.objects["Ball"]
    assert classify_updates(Depsgraph([Update(ball, transform=True)])) == {"transform"}
    assert classify_updates(Depsgraph([Update(ball.data, geometry=True)])) == {"geometry"}
    assert classify_updates(Depsgraph([Update(bpy.data.materials["clay"])])) == {"material"}
    assert classify_updates(Depsgraph([Update(bpy.context.scene.world)])) == {"world"}


def test_edits_restart_without_reconverting_meshes(monkeypatch):
    scene = blender_scenes.world_lit()
    scene.cudapt.viewport_samples = 2
    scene.cudapt.device = "CPU"
    reports = []
    sync = ViewportSync(lambda kind, message: reports.append(message))
    depsgraph = bpy.context.evaluated_depsgraph_get()
    sync.update(depsgraph, 32, 24)
    view = sync.draw_state(32, 24, sync.viewport.desc.camera)
    settle(view)
    first = view.image.copy()
    converted = []
    import cudapt.blender.export.meshes as meshes
    original = meshes.convert
    monkeypatch.setattr(meshes, "convert",
                        lambda obj, warn, *slots: converted.append(obj.name) or original(obj, warn, *slots))
    ball = bpy.data.objects["Ball"]
    ball.location.x += 1.0
    bpy.context.view_layer.update()
    restarts = view.restarts
    sync.update(depsgraph, 32, 24, classify_updates(Depsgraph([Update(ball, transform=True)])))
    assert converted == [] and view.restarts == restarts + 1
    bpy.data.materials["clay"].node_tree.nodes["Diffuse BSDF"].inputs["Color"].default_value = (0.1, 0.9, 0.1, 1)
    sync.update(depsgraph, 32, 24, classify_updates(Depsgraph([Update(bpy.data.materials["clay"])])))
    assert converted == []
    settle(view)
    assert not np.array_equal(first, view.image)
    # The ball's and the floor's BVHs, built once each (Embree's for the ball where the build has it; the
    # 2-triangle floor's is always the shared one).
    counts = view.scene.bvh_statistics()
    assert counts["mesh_bvh_builds"] + counts["host_bvh_builds"] == 2
    assert counts["host_bvh_builds"] == (1 if _core.embree_compiled() else 0)
    sync.update(depsgraph, 32, 24, classify_updates(Depsgraph([Update(ball.data, geometry=True)])))
    assert "Ball" in converted
    # A lamp moved: the lights are replaced, no mesh is converted, one restart.
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    scene.collection.objects.link(lamp)
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()  # a new object: Blender hands view_update a new one
    sync.update(depsgraph, 32, 24, {"geometry"})  # a new object is a geometry change
    assert view.scene.light_statistics()["kinds"]["point"] == 1
    converted.clear()
    lamp.location.z += 1.0
    bpy.context.view_layer.update()
    restarts = view.restarts
    sync.update(depsgraph, 32, 24, classify_updates(Depsgraph([Update(lamp, transform=True)])))
    assert converted == [] and view.restarts == restarts + 1
    assert sync.viewport.desc.lights[0].to_world[2, 3] == pytest.approx(lamp.location.z)
    sync.close()


def test_node_value_edit_sends_the_material_alone():
    """A Mapping node's value changes the material's program only: the scene (meshes, BVHs) stays and the
    new program renders."""
    scene = blender_scenes.world_lit()
    scene.cudapt.viewport_samples = 2
    scene.cudapt.device = "CPU"
    mat = bpy.data.materials["clay"]
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    tex, mapping, coords = (nodes.new(t) for t in ("ShaderNodeTexImage", "ShaderNodeMapping", "ShaderNodeTexCoord"))
    tex.image = bpy.data.images.new("checker", 2, 2, float_buffer=True)
    links.new(coords.outputs["UV"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], nodes["Diffuse BSDF"].inputs["Color"])
    sync = ViewportSync(lambda kind, message: None)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    sync.update(depsgraph, 32, 24)
    native_scene = sync.viewport.scene
    restarts = sync.viewport.restarts
    mapping.inputs["Scale"].default_value = (3.0, 3.0, 1.0)
    bpy.context.view_layer.update()
    sync.update(depsgraph, 32, 24, classify_updates(Depsgraph([Update(mat)])))
    assert sync.viewport.scene is native_scene  # not rebuilt
    assert sync.viewport.restarts == restarts + 1
    sent = next(m for m in sync.exported.description.materials if m.name == "clay").program
    scale = next(ins for ins in sent.instructions if ins.op == "mapping").inputs[3]
    assert scale[:3] == (3.0, 3.0, 1.0)
    sync.close()


def test_draw_image_offscreen():
    scene = blender_scenes.world_lit()
    scene.render.engine = "BLENDER_WORKBENCH"
    bpy.ops.render.render()  # creates the GPU context the gpu module needs in background mode
    import gpu
    from mathutils import Matrix

    from cudapt.blender.viewport_draw import draw_image
    image = np.zeros((8, 16, 4), np.float32)
    image[:4, :, 0] = 1.0  # top half red
    image[4:, :, 2] = 0.5  # bottom half blue
    image[..., 3] = 1.0
    offscreen = gpu.types.GPUOffScreen(16, 8)
    with offscreen.bind():
        framebuffer = gpu.state.active_framebuffer_get()
        framebuffer.clear(color=(0.0, 0.0, 0.0, 0.0))
        with gpu.matrix.push_pop():
            # draw_texture_2d works in pixels: map the 16 x 8 pixel square onto clip space.
            gpu.matrix.load_matrix(Matrix.Identity(4))
            gpu.matrix.load_projection_matrix(Matrix.Translation((-1, -1, 0)) @ Matrix.Diagonal((2 / 16, 2 / 8, 1, 1)))
            draw_image(image)
        pixels = np.array(framebuffer.read_color(0, 0, 16, 8, 4, 0, "FLOAT").to_list(), dtype=np.float32)
    offscreen.free()
    # GL rows are bottom-up: the top of our image is the last row read.
    np.testing.assert_allclose(pixels[::-1], image, atol=2e-3)


def test_viewport_denoising_follows_cycles():
    """Cycles' viewport Denoise (its checkbox, input passes, prefilter, quality and start sample) is what the
    viewport denoises with until set here; the final render's denoise settings stay apart."""
    from cudapt.blender.properties import settings_values
    scene = blender_scenes.cornell_box()
    cycles = scene.cycles
    cycles.use_preview_denoising, cycles.preview_denoising_input_passes = True, "RGB_ALBEDO_NORMAL"
    cycles.preview_denoising_prefilter, cycles.preview_denoising_quality = "ACCURATE", "FAST"
    cycles.preview_denoising_start_sample = 3
    cycles.use_denoising = False
    values = settings_values(scene, preview=True)
    assert (values["viewport_denoise"], values["viewport_denoise_input"], values["viewport_denoise_prefilter"],
            values["viewport_denoise_quality"], values["viewport_denoise_start_sample"]) == \
        (True, "rgb_albedo_normal", "accurate", "fast", 3)
    assert not values["denoise"]
    scene.cudapt.viewport_denoise = False  # set here: Cycles' checkbox no longer counts
    assert not settings_values(scene, preview=True)["viewport_denoise"] and cycles.use_preview_denoising


def test_a_changed_setting_restarts_the_preview_with_it():
    """A setting changed in the panels (a Scene update without geometry, transforms or materials) restarts
    the preview once with the new value, as Cycles' does; an update that changes nothing does not."""
    scene = blender_scenes.world_lit()
    scene.cudapt.viewport_samples, scene.cudapt.device = 2, "CPU"
    sync = ViewportSync(lambda kind, message: None)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    sync.update(depsgraph, 32, 24)
    view = sync.draw_state(32, 24, sync.viewport.desc.camera)
    settle(view)
    restarts = view.restarts
    scene.cudapt.viewport_samples = 3
    sync.update(depsgraph, 32, 24, set())
    assert view.restarts == restarts + 1 and view.values["samples"] == 3
    settle(view)
    assert view.samples_shown == 3
    sync.update(depsgraph, 32, 24, set())
    assert view.restarts == restarts + 1
    sync.close()
