"""The render engine headless (bpy module): registration, F12-style renders, export, settings."""

import time

import bpy
import numpy as np
import pytest

import blender_scenes
import cudapt
from cudapt import native, scene_json
from cudapt.blender import export
from tests.blender.conftest import render_to_array


def test_register_unregister_leaves_nothing():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    for _ in range(3):
        cudapt.unregister()
        assert not hasattr(bpy.types.Scene, "cudapt")
        assert not hasattr(bpy.types, "CUDAPT_PT_render")
        with pytest.raises(TypeError):
            bpy.context.scene.render.engine = "CUDAPT"
        cudapt.register()
        bpy.context.scene.render.engine = "CUDAPT"
    assert hasattr(bpy.types.Scene, "cudapt")
    assert bpy.context.scene.cudapt.samples == 64 and bpy.context.scene.cudapt.device == "AUTO"


def test_settings_names_scripts_rely_on():
    props = bpy.context.scene.cudapt
    for name in ("samples", "viewport_samples", "max_bounces", "seed", "device", "progressive", "tile_size",
                 "anti_aliasing", "depth_of_field", "russian_roulette", "fresnel", "stream_compaction",
                 "sort_by_material"):
        assert hasattr(props, name), name


def test_render_world_lit_scene(tmp_path):
    scene = blender_scenes.world_lit()
    scene.cudapt.samples = 8
    scene.cudapt.device = "CPU"
    image = render_to_array(tmp_path, scene)
    assert image.shape == (48, 64, 3)
    assert np.all(np.isfinite(image))
    # The sky shows at the top, the lit floor at the bottom, the orange ball in the middle.
    assert image[0].mean() == pytest.approx(0.6, rel=0.05)
    centre = image[22:26, 30:34].mean(axis=(0, 1))
    assert centre[0] > centre[2]


def test_tiles_border_and_resolution_percentage(tmp_path):
    scene = blender_scenes.world_lit()
    scene.cudapt.samples = 64
    scene.cudapt.anti_aliasing = False  # primary rays through pixel centres: the crop sees the same points
    scene.cudapt.progressive = False
    scene.cudapt.tile_size = 16
    scene.render.resolution_percentage = 50
    full = render_to_array(tmp_path, scene, name="tiles")
    assert full.shape == (24, 32, 3)
    scene.render.use_border = True
    scene.render.use_crop_to_border = True
    scene.render.border_min_x, scene.render.border_max_x = 0.25, 0.75
    scene.render.border_min_y, scene.render.border_max_y = 0.5, 1.0
    crop = render_to_array(tmp_path, scene, name="crop")
    assert crop.shape == (12, 16, 3)
    # The crop is the top middle of the frame: the same image there, up to noise (random numbers are
    # keyed on the region's own pixel coordinates).
    blocks = lambda a: a.reshape(3, 4, 4, 4, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(blocks(crop), blocks(full[:12, 8:24]), rtol=0.1, atol=0.01)


def test_export_round_trip_through_json(tmp_path):
    blender_scenes.instances_and_modifiers()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    exported = export.export_scene(depsgraph, 64, 48)
    a = exported.description
    # Five linked duplicates share one mesh; the modifier stack is applied (more than a cube's 12 triangles).
    names = [i.name for i in a.instances]
    shared = {i.shape for i in a.instances if i.name.startswith("Base")}
    assert len(shared) == 1 and len([n for n in names if n.startswith("Base")]) == 5
    smooth = next(a.meshes[i.shape] for i in a.instances if i.name == "Smooth")
    assert len(smooth.indices) > 200
    out = str(tmp_path / "scene.json")
    scene_json.write(a, out)
    b = scene_json.load(out)
    from tests.core.test_scene_json import assert_same
    assert_same(a, b)
    image, _ = native.render(native.build(b), native.settings_for(b, width=32, height=24, samples=2, device="cpu"))
    assert image[..., :3].mean() > 0


def test_unsupported_node_warns_and_lamps_export(tmp_path):
    scene = blender_scenes.world_lit()
    toon = blender_scenes._material("toon", "BSDF_TOON")
    bpy.data.objects["Ball"].data.materials[0] = toon
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    assert any("material 'toon', node" in w and "not supported" in w for w in exported.warnings)
    point = bpy.data.lights.new("Lamp", "POINT")
    point.energy, point.shadow_soft_size, point.color = 100.0, 0.25, (1.0, 0.5, 0.25)
    point.use_shadow = False  # Cast Shadow
    lamp = bpy.data.objects.new("Lamp", point)
    lamp.location, lamp.visible_glossy = (1, 2, 3), False
    scene.collection.objects.link(lamp)
    area = bpy.data.lights.new("Panel", "AREA")
    area.shape, area.size, area.size_y, area.energy = "RECTANGLE", 2.0, 0.5, 40.0
    panel = bpy.data.objects.new("Panel", area)
    panel.visible_camera = True
    scene.collection.objects.link(panel)
    dark = bpy.data.lights.new("Dark", "SPOT")
    dark.energy = 0.0
    scene.collection.objects.link(bpy.data.objects.new("Dark", dark))
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    lights = {light.name: light for light in exported.description.lights}
    assert sorted(lights) == ["Lamp", "Panel"]
    assert (lights["Lamp"].kind, lights["Lamp"].power, lights["Lamp"].radius) == ("point", 100.0, 0.25)
    assert lights["Lamp"].color == pytest.approx((1.0, 0.5, 0.25))
    assert lights["Lamp"].soft_falloff == bool(getattr(point, "use_soft_falloff", False))
    np.testing.assert_allclose(lights["Lamp"].to_world[:3, 3], (1, 2, 3))
    assert (lights["Panel"].kind, lights["Panel"].size) == ("rectangle", (2.0, 0.5))
    # Ray visibility: the camera sees the panel because it asks, the point lamp as Blender's default says.
    assert lights["Panel"].visible_camera and lights["Lamp"].visible_camera == bool(lamp.visible_camera)
    assert not lights["Lamp"].cast_shadow and lights["Panel"].cast_shadow
    assert any("light 'Lamp': ray visibility other than the camera's is not modelled (glossy off)" in w
               for w in exported.warnings)
    assert any("light 'Dark'" in w and "no power" in w for w in exported.warnings)


def test_what_cycles_renders_and_cudapt_does_not_is_named(tmp_path):
    scene = blender_scenes.world_lit()
    ball = bpy.data.objects["Ball"]
    ball.visible_shadow, ball.visible_glossy = False, False
    bpy.data.objects["Floor"].is_shadow_catcher = True
    ball.light_linking.blocker_collection = bpy.data.collections.new("Blockers")
    leaf = blender_scenes._material("leaf", "BSDF_PRINCIPLED", {"Alpha": 0.5})
    bpy.data.objects["Floor"].data.materials[0] = leaf
    hair = bpy.data.objects.new("Fur", bpy.data.hair_curves.new("Fur"))
    scene.collection.objects.link(hair)
    clay = bpy.data.materials["clay"]
    volume = clay.node_tree.nodes.new("ShaderNodeVolumePrincipled")
    output = next(n for n in clay.node_tree.nodes if n.type == "OUTPUT_MATERIAL")
    clay.node_tree.links.new(volume.outputs[0], output.inputs["Volume"])
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 32, 24)
    text = "\n".join(exported.warnings)
    assert "object 'Ball': only diffuse, glossy and transmission visibility off together are modelled " \
           "(glossy off)" in text
    ball = next(i for i in exported.description.instances if i.name == "Ball")
    assert (ball.visible_camera, ball.visible_shadow, ball.visible_indirect) == (True, False, True)
    assert "object 'Floor': shadow catcher is not modelled" in text
    assert "object 'Ball': light and shadow linking are not modelled" in text
    assert "object 'Fur': hair curves are not rendered by cudapt; skipped" in text
    assert "material 'clay': the volume shader on the Material Output is not modelled" in text
    assert not any("'Alpha'" in w for w in exported.warnings)  # modelled: shadow rays evaluate it too
    assert sorted(i.name for i in exported.description.instances) == ["Ball", "Floor"]
    assert not any("Motion Blur" in w for w in exported.warnings)
    scene.render.use_motion_blur = True
    text = "\n".join(export.export_scene(bpy.context.evaluated_depsgraph_get(), 32, 24).warnings)
    assert "Motion Blur is not modelled" in text
    scene.cudapt.samples, scene.cudapt.device = 2, "CPU"
    assert np.all(np.isfinite(render_to_array(tmp_path, scene)))


def test_transparent_film_renders_alpha(tmp_path):
    import OpenEXR

    from cudapt.blender import properties
    scene = blender_scenes.world_lit()
    scene.render.film_transparent = True
    scene.cudapt.samples, scene.cudapt.device = 4, "CPU"
    assert properties.settings_values(scene)["film_transparent"]
    assert not properties.settings_values(scene, preview=True)["film_transparent"]  # the viewport draws the world
    scene.render.image_settings.color_mode = "RGBA"
    render_to_array(tmp_path, scene)
    rgba = OpenEXR.File(str(tmp_path / "out.exr")).channels()["RGBA"].pixels
    # The sky at the top is left out (alpha 0, no colour); the ball and the floor are opaque.
    assert np.all(rgba[0, :, 3] == 0.0) and np.all(rgba[0, :, :3] == 0.0)
    assert np.all(rgba[-1, :, 3] == 1.0) and rgba[24, 32, 3] == 1.0


def test_microfacet_distribution_exports_per_material():
    # Multiscatter GGX (Blender's default) compensates multiple scattering; GGX asks for single
    # scattering; Beckmann is drawn as GGX, with a warning.
    blender_scenes.rough_metal_and_glass()
    glass = next(n for n in bpy.data.materials["glass"].node_tree.nodes if n.type == "BSDF_GLASS")
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    materials = {m.name: m for m in exported.description.materials}
    assert materials["metal"].multiscatter and materials["glass"].multiscatter
    glass.distribution = "GGX"
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    assert not {m.name: m for m in exported.description.materials}["glass"].multiscatter
    glass.distribution = "BECKMANN"
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    assert not {m.name: m for m in exported.description.materials}["glass"].multiscatter
    assert any("material 'glass'" in w and "BECKMANN" in w for w in exported.warnings)


def test_shading_normals_follow_the_mesh_as_cycles_takes_them():
    # Flat faces: no normals (each triangle's own shades it); smooth: the vertex normals at every corner;
    # a sharp edge among smooth faces: the corner normals, split along it.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=12, ring_count=6)
    ball = bpy.context.active_object
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam

    def exported_mesh():
        exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 16, 16)
        return next(m for m in exported.description.meshes if m.name == ball.name)

    assert ball.data.normals_domain == "FACE" and exported_mesh().normals is None
    bpy.ops.object.shade_smooth()
    mesh = exported_mesh()
    vertex_normals = np.array([v.normal for v in ball.data.vertices], np.float32)
    assert ball.data.normals_domain == "POINT"
    assert np.allclose(mesh.normals, vertex_normals[mesh.indices], atol=1e-6)
    face = ball.data.polygons[len(ball.data.polygons) // 2]
    for key in face.edge_keys:  # sharp all round: the face's corners take its own normal
        ball.data.edges[ball.data.edge_keys.index(key)].use_edge_sharp = True
    ball.data.update()
    mesh = exported_mesh()
    assert ball.data.normals_domain == "CORNER"
    split = ~np.all(np.isclose(mesh.normals, vertex_normals[mesh.indices], atol=1e-4), axis=-1)
    assert 0 < split.sum() < split.size // 4  # the corners around that face only


def test_bad_scenes_render_with_warnings(tmp_path):
    scene = blender_scenes.world_lit()
    # A mesh with no faces, an object with a NaN transform, a missing image, a zero-sized sensor.
    empty = bpy.data.meshes.new("points")
    empty.from_pydata([(0, 0, 0), (1, 0, 0)], [], [])
    scene.collection.objects.link(bpy.data.objects.new("Points", empty))
    bad = bpy.data.objects.new("Broken", bpy.data.objects["Ball"].data)
    scene.collection.objects.link(bad)
    bad.location = (float("nan"), 0, 0)
    scene.camera.data.sensor_width = 0.0
    world = blender_scenes._world(scene)
    tex = world.node_tree.nodes.new("ShaderNodeTexEnvironment")
    tex.image = bpy.data.images.new("gone", 4, 4, float_buffer=True)
    tex.image.source = "FILE"
    tex.image.filepath = str(tmp_path / "missing.hdr")  # as in a .blend whose map was moved away
    bg = next(n for n in world.node_tree.nodes if n.type == "BACKGROUND")
    world.node_tree.links.new(tex.outputs["Color"], bg.inputs["Color"])
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    text = "\n".join(exported.warnings)
    assert "'Points'" in text and "no faces" in text
    assert "'Broken'" in text and "not finite" in text
    assert "could not be loaded" in text or "could not be read" in text
    # Blender clamps a 0 mm sensor to 1 mm: a very narrow but valid camera.
    window = exported.description.camera.window
    assert all(np.isfinite(window)) and 0 < window[1] - window[0] < 0.05
    scene.cudapt.samples = 1
    image = render_to_array(tmp_path, scene)
    assert np.all(np.isfinite(image))


def test_empty_scene_renders_the_world(tmp_path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = 16, 16
    blender_scenes._world(scene, color=(0.25, 0.5, 0.75))
    blender_scenes._camera(scene, (0, -5, 0))  # Blender itself refuses to render without a camera
    scene.cudapt.samples, scene.cudapt.denoise = 1, False  # the world's exact colour, as rendered
    image = render_to_array(tmp_path, scene)
    np.testing.assert_allclose(image.mean(axis=(0, 1)), (0.25, 0.5, 0.75), rtol=1e-4)


def test_cuda_device_list_reaches_the_settings():
    from cudapt.blender.properties import settings_values
    scene = blender_scenes.world_lit()
    scene.cudapt.device, scene.cudapt.cuda_devices = "CUDA", "0, 2"
    assert settings_values(scene)["device"] == "cuda:0,2"
    scene.cudapt.cuda_devices = ""
    assert settings_values(scene)["device"] == "cuda"
    scene.cudapt.device, scene.cudapt.cuda_devices = "AUTO", "1"
    assert settings_values(scene)["device"] == "auto"  # a list applies to CUDA only: auto may fall back


def capture_finished(monkeypatch) -> dict:
    """What the engine writes into the finished whole-frame render result, read back from Blender's own
    result by pass name (filled when the render finishes)."""
    from cudapt.blender.engine import CudaptRenderEngine
    seen = {}
    write = CudaptRenderEngine._write_finished

    def capture(result, image, passes):
        write(result, image, passes)
        h, w = image.shape[:2]
        for p in result.layers[0].passes:
            values = np.empty(w * h * p.channels, np.float32)
            p.rect.foreach_get(values)
            seen[p.name] = values.reshape(h, w, p.channels)[::-1]  # Blender's row 0 is the bottom
    monkeypatch.setattr(CudaptRenderEngine, "_write_finished", staticmethod(capture))
    return seen


def test_denoise_follows_cycles_and_keeps_the_noisy_image(monkeypatch):
    """Cycles' Denoise checkbox (and prefilter) is what F12 renders with until set here; the Combined
    pass is denoised, and with Denoising Data on the render keeps Cycles' Noisy Image pass."""
    pytest.importorskip("pyoidn", reason="pyoidn (Intel Open Image Denoise) is not installed: pip install pyoidn")
    scene = blender_scenes.emitter_glass_mirror()  # lit by a panel: noisy at 4 samples (a uniform world is not)
    scene.render.resolution_x, scene.render.resolution_y = 32, 24
    scene.cycles.use_denoising, scene.cycles.denoising_prefilter = True, "FAST"
    assert scene.cudapt.denoise and scene.cudapt.denoise_prefilter == "fast"
    scene.view_layers[0].cycles.denoising_store_passes = True
    scene.render.engine = "CUDAPT"
    scene.cudapt.samples, scene.cudapt.device = 4, "CPU"
    seen = capture_finished(monkeypatch)
    bpy.ops.render.render()
    assert sorted(seen) == ["Combined", "Denoising Albedo", "Denoising Normal", "Noisy Image"]
    roughness = lambda a: np.abs(np.diff(a[..., :3], axis=1)).mean()
    assert roughness(seen["Combined"]) < 0.5 * roughness(seen["Noisy Image"])
    scene.cudapt.denoise = False  # set here: Cycles' checkbox no longer counts
    assert not scene.cudapt.denoise and scene.cycles.use_denoising


def test_render_passes_reach_the_render_result(monkeypatch):
    # Depth, Normal and Denoising Data as the view layer asks (Cycles' flags); what the engine writes
    # is read back from Blender's own render result.
    from cudapt.blender.engine import CudaptRenderEngine
    scene = blender_scenes.world_lit()
    scene.render.resolution_x, scene.render.resolution_y = 32, 24
    layer = scene.view_layers[0]
    layer.use_pass_z = layer.use_pass_normal = True
    layer.cycles.denoising_store_passes = True
    scene.cycles.use_denoising = False  # Cycles' default is on, which would add the Noisy Image
    scene.render.engine = "CUDAPT"
    scene.cudapt.samples, scene.cudapt.device = 2, "CPU"
    scene.cudapt.anti_aliasing = False  # every sample through the pixel centre: no edge averages
    seen = capture_finished(monkeypatch)
    bpy.ops.render.render()
    assert sorted(seen) == ["Combined", "Denoising Albedo", "Denoising Normal", "Depth", "Normal"]
    depth = seen["Depth"][..., 0]
    assert depth.min() > 0 and (depth == 1e10).any() and (depth < 100).any()  # the ball, the floor, the sky
    lengths = np.linalg.norm(seen["Normal"], axis=-1)
    np.testing.assert_allclose(lengths[depth < 100], 1.0, atol=1e-3)
    assert 0 <= seen["Denoising Albedo"].min() and seen["Denoising Albedo"].max() <= 1


def test_cancel_is_honoured_within_100_ms_and_the_engine_renders_again(monkeypatch, tmp_path):
    # Esc in F12 makes Blender's test_break() true; the engine asks it through _break_requested (bpy
    # resolves RNA methods such as test_break before Python attributes, so that is where a test steps in).
    # It turns true on the third poll of a render that would take a minute, which must end soon after.
    from cudapt.blender.engine import CudaptRenderEngine
    scene = blender_scenes.world_lit()
    scene.cudapt.samples, scene.cudapt.device = 20000, "CPU"
    calls, broke_at = [0], []

    def break_requested(self):
        calls[0] += 1
        if calls[0] >= 3 and not broke_at:
            broke_at.append(time.perf_counter())
        return bool(broke_at)
    monkeypatch.setattr(CudaptRenderEngine, "_break_requested", break_requested)
    scene.render.engine = "CUDAPT"
    bpy.ops.render.render()
    ended = time.perf_counter()
    assert broke_at, "the render loop never asked for a break"
    assert ended - broke_at[0] < 0.1, f"the render ended {1e3 * (ended - broke_at[0]):.0f} ms after the break"
    monkeypatch.undo()
    scene.cudapt.samples = 4
    image = render_to_array(tmp_path, scene)  # the next render works and is complete
    assert np.all(np.isfinite(image)) and image.mean() > 0.1


def test_compositor_denoise_node_works_on_cudapt_renders(tmp_path):
    # Blender 5.0's compositor: Render Layers (Combined + Denoising Albedo / Normal) -> Denoise (OIDN) ->
    # the group output. A 2-spp render comes out smooth with its mean brightness kept.
    scene = blender_scenes.world_lit()
    scene.cudapt.samples, scene.cudapt.device = 2, "CPU"
    scene.cudapt.denoise = False  # the compositor's node denoises here, not the render's own denoiser
    scene.render.engine = "CUDAPT"  # the Render Layers node shows the passes the engine declares
    scene.view_layers[0].cycles.denoising_store_passes = True
    tree = bpy.data.node_groups.new("denoise", "CompositorNodeTree")
    scene.compositing_node_group = tree
    layers, denoise = tree.nodes.new("CompositorNodeRLayers"), tree.nodes.new("CompositorNodeDenoise")
    output = tree.nodes.new("NodeGroupOutput")
    tree.interface.new_socket("Image", in_out="OUTPUT", socket_type="NodeSocketColor")
    tree.links.new(layers.outputs["Image"], denoise.inputs["Image"])
    tree.links.new(layers.outputs["Denoising Albedo"], denoise.inputs["Albedo"])
    tree.links.new(layers.outputs["Denoising Normal"], denoise.inputs["Normal"])
    tree.links.new(denoise.outputs["Image"], output.inputs[0])
    scene.render.use_compositing = True
    denoised = render_to_array(tmp_path, scene, name="denoised")
    scene.render.use_compositing = False
    noisy = render_to_array(tmp_path, scene, name="noisy")
    roughness = lambda image: float(np.abs(np.diff(image, axis=1)).mean())  # pixel-to-pixel change
    assert roughness(denoised) < 0.3 * roughness(noisy)
    assert denoised.mean() == pytest.approx(noisy.mean(), rel=0.02)


def test_max_bounces_follows_cycles_until_set():
    from cudapt.blender import properties
    scene = bpy.context.scene
    scene.cycles.max_bounces = 7
    assert properties.settings_values(scene)["max_depth"] == 9
    scene.cudapt.max_bounces = 3
    assert properties.settings_values(scene)["max_depth"] == 5


def test_image_texture_exports_and_renders(tmp_path):
    blender_scenes.world_lit()
    image = bpy.data.images.new("checker", 2, 2, float_buffer=False)
    # Blender's pixel rows start at the bottom: bottom row red, green; top row blue, white.
    image.pixels.foreach_set(np.array([1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1], np.float32))
    mat = bpy.data.objects["Ball"].data.materials[0]
    tex = mat.node_tree.nodes.new("ShaderNodeTexImage")
    tex.image, tex.extension = image, "MIRROR"
    diffuse = next(n for n in mat.node_tree.nodes if n.type == "BSDF_DIFFUSE")
    mat.node_tree.links.new(tex.outputs["Color"], diffuse.inputs["Color"])
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 32, 24)
    desc = exported.description
    assert len(desc.textures) == 1 and desc.textures[0].wrap == "mirror"
    assert not any("Color" in w and "node link" in w for w in exported.warnings)
    clay = next(m for m in desc.materials if m.name == "clay")
    ops = [ins.op for ins in clay.program.instructions]  # the texture drives the diffuse colour in a program
    assert ops == ["tex_coord", "image", "diffuse"] and clay.program.instructions[1].texture == 0
    assert clay.program.instructions[2].inputs[1] == clay.program.instructions[1].outputs[0]
    np.testing.assert_allclose(desc.textures[0].image[0, 0, :3], (0, 0, 1), atol=1e-6)  # row 0 at the top: blue
    np.testing.assert_allclose(desc.textures[0].image[1, 1, :3], (0, 1, 0), atol=1e-6)
    ball = next(m for m in desc.meshes if m.name == "Ball")
    assert ball.uvs is not None
    image, _ = native.render(native.build(desc), native.settings_for(desc, width=32, height=24, samples=4, device="cpu"))
    assert np.all(np.isfinite(image)) and image[..., :3].mean() > 0


def test_status_line_tells_each_phase_and_the_end(monkeypatch):
    """Exporting, building, uploading, samples with time and memory, then Finished."""
    from cudapt.blender.engine import CudaptRenderEngine
    shown = []
    monkeypatch.setattr(CudaptRenderEngine, "_show", lambda self, text: shown.append(text))
    scene = blender_scenes.world_lit()
    scene.render.resolution_x, scene.render.resolution_y = 16, 12
    scene.cudapt.samples, scene.cudapt.device = 2, "CPU"
    scene.render.engine = "CUDAPT"
    bpy.ops.render.render()
    assert shown[:3] == ["Exporting the scene", "Building the scene", "Building the BVH and uploading"]
    assert any(t.startswith("Sample ") and "Remaining" in t and "cpu (" in t for t in shown)
    assert shown[-1].startswith("Finished | 2 samples | ")


def test_preview_renders_report_no_export_warnings():
    """Blender's material preview scene is Blender's own: its export warnings are not the user's."""
    from types import SimpleNamespace

    from cudapt.blender.engine import CudaptRenderEngine
    reported = []
    for is_preview in (True, False):
        engine = SimpleNamespace(is_preview=is_preview, report=lambda kind, text: reported.append(text))
        CudaptRenderEngine._report_warnings(engine, ["object 'preview_hair': hair is not rendered"])
    assert reported == ["object 'preview_hair': hair is not rendered"]


def test_exported_scene_renders_what_f12_renders(tmp_path):
    """File > Export > cudapt scene writes every setting that makes the picture: a lamp room with
    Cycles' bounce limits (followed), an exposure, a transparent film, alpha cards and a seed renders
    from its JSON bit for bit as F12 renders it."""
    scene = blender_scenes.leaf_shadows(alpha="checker", layers=2)
    scene.cycles.diffuse_bounces, scene.cycles.transparent_max_bounces, scene.cycles.film_exposure = 1, 1, 1.7
    scene.render.film_transparent = True
    scene.render.resolution_x, scene.render.resolution_y = 32, 24
    scene.cudapt.samples, scene.cudapt.device, scene.cudapt.seed, scene.cudapt.sample_clamp = 8, "CPU", 11, 5.0
    import OpenEXR
    scene.render.image_settings.color_mode = "RGBA"
    render_to_array(tmp_path, scene, name="f12")
    f12 = OpenEXR.File(str(tmp_path / "f12.exr")).channels()["RGBA"].pixels
    path = str(tmp_path / "exported.json")
    assert bpy.ops.export_scene.cudapt(filepath=path) == {"FINISHED"}
    desc = scene_json.load(path)
    assert {"max_diffuse_bounces", "max_transparent_bounces", "exposure", "film_transparent", "seed",
            "sample_clamp"} <= set(desc.settings) and "device" not in desc.settings
    image, _ = native.render(native.build(desc), native.settings_for(desc, device="cpu"))
    assert image.shape == f12.shape and 0.0 < f12[..., 3].mean() < 1.0
    assert np.array_equal(image, f12)


def test_time_limit_follows_cycles_until_set():
    scene = blender_scenes.world_lit()
    scene.cycles.time_limit = 2.5
    from cudapt.blender.properties import settings_values
    assert scene.cudapt.time_limit == 2.5 and settings_values(scene)["time_limit"] == 2.5
    scene.cudapt.time_limit = 0.0
    assert settings_values(scene)["time_limit"] == 0.0 and scene.cycles.time_limit == 2.5
