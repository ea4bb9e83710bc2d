"""Same .blend, same brightness as Cycles (DESIGN.md: light units match Cycles), on what cudapt models
today: world light, lamps (with and without soft falloff), emissive meshes, glass, mirrors, diffuse."""
import functools

import numpy as np
import pytest

import blender_scenes
from tests.blender.conftest import render_to_array


def cycles_settings(scene, samples):
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.sample_clamp_indirect = 0.0  # cudapt does not clamp
    scene.cycles.sample_clamp_direct = 0.0
    scene.cycles.blur_glossy = 0.0  # Filter Glossy roughens sharp glass after diffuse bounces: not modelled


@pytest.mark.parametrize("build, tolerance", [
    (blender_scenes.world_lit, 0.02),
    (blender_scenes.emitter_glass_mirror, 0.02),
    (functools.partial(blender_scenes.lamp_room, soft_falloff=True), 0.02),
    (functools.partial(blender_scenes.lamp_room, soft_falloff=False), 0.02),
    (blender_scenes.default_cube, 0.02),
    (blender_scenes.rough_metal_and_glass, 0.02),
    (functools.partial(blender_scenes.rough_metal_and_glass, distribution="GGX"), 0.02),
], ids=["world_lit", "emitter_glass_mirror", "lamp_room_soft_falloff", "lamp_room_sharp_falloff", "default_cube",
        "rough_metal_and_glass", "rough_metal_and_glass_single_scattering"])
def test_mean_brightness_matches_cycles(tmp_path, build, tolerance):
    assert_brightness_matches_cycles(tmp_path, build(), tolerance)


@pytest.mark.parametrize("shader, inputs", [
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.5, 0.5, 1), "Roughness": 0.2}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.5, 0.5, 1), "Roughness": 0.5}),
    ("BSDF_PRINCIPLED", {"Base Color": (1, 1, 1, 1), "Roughness": 1.0}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.9, 0.6, 0.2, 1), "Roughness": 0.5, "Metallic": 1.0}),
    ("BSDF_GLOSSY", {"Color": (0.8, 0.8, 0.8, 1), "Roughness": 1.0}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.5, 0.5, 1), "Roughness": 0.5, "Coat Weight": 1.0,
                         "Coat Roughness": 0.3, "Coat Tint": (0.9, 0.5, 0.2, 1)}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.9, 0.6, 0.2, 1), "Roughness": 0.4, "Metallic": 1.0, "Coat Weight": 0.5,
                         "Coat Roughness": 0.05, "Coat IOR": 1.6, "Emission Color": (1, 1, 1, 1),
                         "Emission Strength": 0.2}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.5, 0.5, 1), "Roughness": 0.3, "Specular IOR Level": 1.0}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.5, 0.5, 1), "Roughness": 0.3, "Specular IOR Level": 0.0}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.3, 0.3, 0.3, 1), "Roughness": 0.3, "Specular Tint": (1.0, 0.4, 0.1, 1)}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.6, 0.6, 0.6, 1), "Roughness": 0.5, "Diffuse Roughness": 1.0}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.1, 0.1, 0.1, 1), "Roughness": 0.5, "Sheen Weight": 1.0,
                         "Sheen Roughness": 0.5}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.2, 0.2, 1), "Roughness": 0.5, "Sheen Weight": 1.0,
                         "Sheen Roughness": 0.3, "Sheen Tint": (0.5, 0.8, 1.0, 1)}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.3, 0.3, 0.3, 1), "Roughness": 0.3, "Thin Film Thickness": 500.0}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.9, 0.6, 0.2, 1), "Roughness": 0.4, "Metallic": 1.0,
                         "Thin Film Thickness": 250.0, "Thin Film IOR": 1.5}),
], ids=["plastic_0.2", "plastic_0.5", "white_plastic_1.0", "gold_0.5", "glossy_1.0", "tinted_coat", "coated_gold",
        "ior_level_1", "ior_level_0", "specular_tint", "diffuse_roughness", "sheen_on_black", "tinted_sheen",
        "thin_film", "thin_film_on_gold"])
def test_lamp_lit_layers_match_cycles(tmp_path, shader, inputs):
    """Principled's diffuse base weighed by what its specular layer reflects at wo, Multiscatter GGX's
    compensation, and the Coat over it all (emission included, tinted along the refracted view ray), as
    Cycles does them: measured within 0.3% (the reciprocal layering before was 4.7% bright for the grey
    plastic at roughness 0.5; the reciprocal metal lobe 1.2%)."""
    assert_brightness_matches_cycles(tmp_path, blender_scenes.lamp_lit_plane(shader, inputs), 0.01)


@pytest.mark.parametrize("shader, inputs", [
    ("BSDF_PRINCIPLED", {"Base Color": (0.9, 0.6, 0.3, 1), "Metallic": 1.0, "Roughness": 0.4, "Anisotropic": 0.9}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.9, 0.6, 0.3, 1), "Metallic": 1.0, "Roughness": 0.4, "Anisotropic": 0.9,
                         "Anisotropic Rotation": 0.25}),
    ("BSDF_PRINCIPLED", {"Base Color": (0.5, 0.5, 0.5, 1), "Roughness": 0.3, "Anisotropic": 0.7,
                         "Anisotropic Rotation": 0.1}),
    ("BSDF_GLOSSY", {"Color": (0.8, 0.8, 0.8, 1), "Roughness": 0.3, "Anisotropy": 0.8, "Rotation": 0.15}),
    ("BSDF_GLOSSY", {"Color": (0.8, 0.8, 0.8, 1), "Roughness": 0.4, "Anisotropy": -0.6}),
], ids=["brushed_gold", "brushed_gold_turned", "anisotropic_plastic", "anisotropic_glossy", "glossy_negative"])
def test_anisotropic_lobes_match_cycles(tmp_path, shader, inputs):
    """Anisotropic GGX along Cycles' default tangent (radial about the plane's centre here), turned by
    the rotation: the highlight's shape shows in the 8x8 blocks, not only in the mean. The Glossy BSDF
    keeps Cycles' older mapping (positive stretches across the tangent, to 1 / (1 - a)): read with
    Principled's, its turned lobe was 0.71 of Cycles' brightness."""
    from tests.blender.test_shader_nodes import _assert_lit_matches_cycles
    _assert_lit_matches_cycles(tmp_path, blender_scenes.lamp_lit_plane(shader, inputs))


@pytest.mark.parametrize("roughness", [0.2, 0.5, 1.0])
def test_sheen_bsdf_matches_cycles(tmp_path, roughness):
    """The Sheen BSDF alone (Microfiber): its albedo and its LTC shape are both measured from Cycles
    (scripts/make_sheen_albedo.py, make_sheen_ltc.py), so a lamp-lit sheen plane is as bright as Cycles'
    (measured 1.017 at roughness 0.5; a separable, reciprocal lobe with the same albedo gave 0.83)."""
    scene = blender_scenes.lamp_lit_plane("BSDF_SHEEN", {"Color": (0.9, 0.9, 0.9, 1), "Roughness": roughness})
    assert_brightness_matches_cycles(tmp_path, scene, 0.03)


def test_closed_principled_box_matches_cycles(tmp_path):
    assert_brightness_matches_cycles(tmp_path, blender_scenes.principled_box(), 0.015)


def assert_brightness_matches_cycles(tmp_path, scene, tolerance):
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 256)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples = 256
    scene.cudapt.device = "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")
    ratio = ours.mean() / reference.mean()
    print(f"cudapt / Cycles mean brightness {ratio:.4f}")
    assert abs(ratio - 1) < tolerance, f"cudapt / Cycles mean brightness {ratio:.4f}"


def assert_channels_match_cycles(tmp_path, scene, tolerance):
    """Each colour channel's mean within tolerance of Cycles' (128 spp, 48x36)."""
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 128)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 128, "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")
    ratio = ours.mean(axis=(0, 1)) / reference.mean(axis=(0, 1))
    print(f"cudapt / Cycles per channel {ratio}")
    assert np.all(np.abs(ratio - 1) < tolerance), ratio


def test_hdri_lit_scene_matches_cycles(tmp_path, assets):
    # A clay ball and a chrome ball under a measured HDRI with a Mapping rotation (importance-sampled
    # by both renderers).
    import os
    scene = blender_scenes.hdri_lit(os.path.join(assets, "hdri", "venice_sunset_1k.hdr"))
    assert_brightness_matches_cycles(tmp_path, scene, 0.02)


def test_orthographic_transparent_film_matches_cycles(tmp_path):
    """An orthographic camera and Film > Transparent: the same coverage (alpha) and colour as Cycles."""
    import OpenEXR
    scene = blender_scenes.world_lit()
    scene.camera.data.type, scene.camera.data.ortho_scale = "ORTHO", 6.0
    scene.render.film_transparent = True
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 128)
    render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 128, "CPU"
    render_to_array(tmp_path, scene, name="cudapt")
    cycles, ours = (OpenEXR.File(str(tmp_path / f"{n}.exr")).channels()["RGBA"].pixels for n in ("cycles", "cudapt"))
    assert 0.2 < cycles[..., 3].mean() < 0.9  # the sky's share is really transparent
    assert ours[..., 3].mean() == pytest.approx(cycles[..., 3].mean(), abs=0.01)
    ratio = ours[..., :3].mean() / cycles[..., :3].mean()
    assert abs(ratio - 1) < 0.02, f"cudapt / Cycles mean brightness {ratio:.4f}"


def test_mapped_generated_texture_coordinates_match_cycles(tmp_path):
    """A texture at Generated coordinates through a Mapping node lands where Cycles puts it."""
    import math

    import bpy
    import numpy as np
    scene = blender_scenes.world_lit()
    scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
    for name in ("Ball", "Floor"):
        bpy.data.objects.remove(bpy.data.objects[name])
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(0.4, 0.0, 0.0))  # generated spans [-0.6, 1.4] in x
    plane = bpy.context.active_object
    mat = blender_scenes._material("paint", "BSDF_DIFFUSE")
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    tex, mapping, coords = (nodes.new(t) for t in ("ShaderNodeTexImage", "ShaderNodeMapping", "ShaderNodeTexCoord"))
    tex.image = bpy.data.images.new("pattern", 4, 4, float_buffer=True)
    tex.image.pixels.foreach_set(np.random.default_rng(5).uniform(0.1, 0.9, 64).astype(np.float32))
    mapping.inputs["Scale"].default_value = (2.0, 1.5, 1.0)
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(20))
    links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], nodes["Diffuse BSDF"].inputs["Color"])
    plane.data.materials.append(mat)
    cam = scene.camera
    cam.location, cam.rotation_euler = (0.4, 0.0, 5.0), (0.0, 0.0, 0.0)  # straight down at the plane
    cam.data.type, cam.data.ortho_scale = "ORTHO", 2.0
    scene.render.resolution_x = scene.render.resolution_y = 32
    cycles_settings(scene, 64)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 64, "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")
    blocks = lambda a: a.reshape(8, 4, 8, 4, 3).mean(axis=(1, 3))
    assert np.ptp(blocks(reference)) > 0.2  # the pattern shows
    np.testing.assert_allclose(blocks(ours), blocks(reference), atol=0.04)


@pytest.mark.parametrize("flags", [{"visible_camera": False}, {"visible_shadow": False},
                                   {"visible_diffuse": False, "visible_glossy": False, "visible_transmission": False}],
                         ids=["camera", "shadow", "scattered"])
def test_ray_visibility_matches_cycles(tmp_path, flags):
    """The ball hidden from one kind of ray: the floor under it, its shadow and its reflection in the
    floor's light as Cycles renders them."""
    import bpy
    scene = blender_scenes.world_lit()
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.data.energy, lamp.location = 300.0, (1.5, -1.0, 4.0)
    scene.collection.objects.link(lamp)
    for name, value in flags.items():
        setattr(bpy.data.objects["Ball"], name, value)
    assert_brightness_matches_cycles(tmp_path, scene, 0.02)


def test_lamp_without_shadows_matches_cycles(tmp_path):
    """Cast Shadow off: the ball casts no shadow from the lamp, in Cycles as in cudapt."""
    import bpy
    scene = blender_scenes.world_lit()
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.data.energy, lamp.data.use_shadow, lamp.location = 300.0, False, (1.5, -1.0, 4.0)
    scene.collection.objects.link(lamp)
    assert_brightness_matches_cycles(tmp_path, scene, 0.02)


def test_blend_made_in_cycles_renders_the_same_and_shows_its_settings(tmp_path):
    """A .blend made with Cycles (a spot lamp, a camera with depth of field, Film Exposure 2 = +1 stop and
    Transparent, a ball with two material slots) opened and rendered with cudapt: Cycles' image and
    alpha, and each of those settings on cudapt's panels."""
    import bpy
    import OpenEXR
    from tests.blender.test_panels import context_for, names, panels, shown
    scene = blender_scenes.world_lit()
    ball = bpy.data.objects["Ball"]
    ball.data.materials.append(blender_scenes._material("paint", "BSDF_DIFFUSE", {"Color": (0.1, 0.3, 0.8, 1)}))
    for face in ball.data.polygons:
        face.material_index = int(face.center.z > 0)  # the upper half in the second slot
    lamp = bpy.data.objects.new("Spot", bpy.data.lights.new("Spot", "SPOT"))
    lamp.data.energy, lamp.data.spot_size, lamp.location = 400.0, 0.8, (0.0, -2.0, 5.0)
    lamp.rotation_euler = (0.4, 0.0, 0.0)
    scene.collection.objects.link(lamp)
    dof = scene.camera.data.dof
    dof.use_dof, dof.focus_object, dof.aperture_fstop = True, ball, 0.5
    scene.cycles.film_exposure, scene.render.film_transparent = 2.0, True
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 128)
    scene.render.engine = "CYCLES"
    path = str(tmp_path / "made_in_cycles.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 128, "CPU"
    render_to_array(tmp_path, scene, name="cudapt")
    cycles, ours = (OpenEXR.File(str(tmp_path / f"{n}.exr")).channels()["RGBA"].pixels for n in ("cycles", "cudapt"))
    assert 0.2 < cycles[..., 3].mean() < 0.9
    assert ours[..., 3].mean() == pytest.approx(cycles[..., 3].mean(), abs=0.01)
    ratio = ours[..., :3].mean() / cycles[..., :3].mean()
    assert abs(ratio - 1) < 0.03, f"cudapt / Cycles mean brightness {ratio:.4f}"
    # What the panels show is what rendered.
    ball = bpy.data.objects["Ball"]
    assert scene.cudapt.exposure == 2.0
    render = [e for c in panels("render") for e in shown(c, context_for(scene, ball))]
    assert "exposure" in names(render, scene.cudapt) and "film_transparent" in names(render, scene.render)
    camera = [e for c in panels("data") if c.poll(context_for(scene, scene.camera))
              for e in shown(c, context_for(scene, scene.camera))]
    assert {"use_dof", "focus_object", "aperture_fstop"} <= names(camera, scene.camera.data.dof)
    light = bpy.data.objects["Spot"]
    lamp = [e for c in panels("data") if c.poll(context_for(scene, light)) for e in shown(c, context_for(scene, light))]
    assert {"energy", "spot_size", "spot_blend"} <= names(lamp, light.data)
    slots = [e for c in panels("material") if c.poll(context_for(scene, ball)) for e in shown(c, context_for(scene, ball))]
    assert "material_slots" in names(slots, ball) and len(ball.material_slots) == 2


def test_lamp_colour_temperature_matches_cycles(tmp_path):
    """A 2700 K lamp with a tint: Blender's blackbody colour times the tint, per channel as Cycles."""
    import bpy
    scene = blender_scenes.world_lit()
    blender_scenes._world(scene, color=(0.0, 0.0, 0.0))
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.data.energy, lamp.location = 300.0, (1.5, -1.0, 4.0)
    lamp.data.use_temperature, lamp.data.temperature, lamp.data.color = True, 2700.0, (1.0, 0.9, 0.8)
    scene.collection.objects.link(lamp)
    assert_channels_match_cycles(tmp_path, scene, 0.02)


def test_metal_specular_tint_matches_cycles_at_grazing_angles(tmp_path):
    """Principled metal's F82-tint Fresnel: Specular Tint colours the reflection towards grazing angles
    (here it takes a third of Cycles' red away), per channel as Cycles."""
    scene = blender_scenes._reset()
    blender_scenes._world(scene, color=(0.6, 0.7, 0.9))
    blender_scenes._add("plane", "Plane", blender_scenes._material(
        "metal", "BSDF_PRINCIPLED", {"Base Color": (0.9, 0.6, 0.2, 1), "Roughness": 0.2, "Metallic": 1.0,
                                     "Specular Tint": (0.3, 0.6, 1.0, 1)}), size=20)
    blender_scenes._camera(scene, (0, -6, 0.5), (0, 2, 0))
    assert_channels_match_cycles(tmp_path, scene, 0.01)


@pytest.mark.parametrize("inputs", [
    {"Base Color": (0.05, 0.05, 0.05, 1), "Roughness": 0.2, "Thin Film Thickness": 300.0, "Thin Film IOR": 1.33},
    {"Base Color": (0.05, 0.05, 0.05, 1), "Roughness": 0.2, "Thin Film Thickness": 650.0, "Thin Film IOR": 1.6,
     "Specular Tint": (1.0, 0.7, 0.4, 1)},
    {"Base Color": (0.9, 0.6, 0.2, 1), "Roughness": 0.2, "Metallic": 1.0, "Thin Film Thickness": 400.0,
     "Thin Film IOR": 1.45},
], ids=["film_300nm", "film_650nm_tinted", "film_on_gold"])
def test_thin_film_matches_cycles_per_channel(tmp_path, inputs):
    """Principled's Thin Film: the interference colour of the specular layer and of the metal, per
    channel, over the sky-lit plane seen from normal to grazing angles (where the path difference and
    the colours change)."""
    scene = blender_scenes._reset()
    blender_scenes._world(scene, color=(0.6, 0.7, 0.9))
    blender_scenes._add("plane", "Plane", blender_scenes._material("film", "BSDF_PRINCIPLED", inputs), size=20)
    blender_scenes._camera(scene, (0, -6, 2.5), (0, 2, 0))
    assert_channels_match_cycles(tmp_path, scene, 0.01)


@pytest.mark.parametrize("roughness, thickness, film_ior", [(0.0, 500.0, 1.33), (0.3, 350.0, 1.6)],
                         ids=["smooth", "rough"])
def test_thin_film_on_glass_matches_cycles(tmp_path, roughness, thickness, film_ior):
    """A filmed glass ball (Principled, Transmission 1) under a white sky over a dark floor: the film
    colours its reflections on both faces (inside, relative to the glass's index, as Cycles). Measured:
    per channel 0.998-0.999 of Cycles, 99% of the 8x8 block channels within 5% (against the film-less
    ball, Cycles' own blocks differ by up to 33% smooth and 105% rough: 17% and 58% beyond 5%)."""
    import bpy
    scene = blender_scenes._reset()
    blender_scenes._world(scene, color=(1.0, 1.0, 1.0))
    blender_scenes._add("plane", "Floor", blender_scenes._material("dark", "BSDF_DIFFUSE",
                                                                    {"Color": (0.02, 0.02, 0.02, 1)}),
                        size=20, location=(0, 0, -1))
    blender_scenes._add("uv_sphere", "Ball", blender_scenes._material(
        "film", "BSDF_PRINCIPLED", {"Base Color": (1, 1, 1, 1), "Roughness": roughness, "Transmission Weight": 1.0,
                                    "IOR": 1.45, "Thin Film Thickness": thickness, "Thin Film IOR": film_ior}),
        radius=1.0)
    bpy.ops.object.shade_smooth()
    blender_scenes._camera(scene, (0, -4, 0.3), (0, 0, 0))
    ratio, close = channels_and_blocks_against_cycles(tmp_path, scene)
    assert np.all(np.abs(ratio - 1) < 0.01) and close >= 0.97


def channels_and_blocks_against_cycles(tmp_path, scene):
    """cudapt / Cycles per channel and the share of the 8x8 block channels within 5% (256 spp, 48x36)."""
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 256)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")[..., :3]
    scene.cudapt.samples, scene.cudapt.device = 256, "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")[..., :3]
    ratio = ours.mean(axis=(0, 1)) / reference.mean(axis=(0, 1))
    blocks = lambda a: a.reshape(6, 6, 8, 6, 3).mean(axis=(1, 3))
    close = (np.abs(blocks(ours) / np.maximum(blocks(reference), 1e-4) - 1) < 0.05).mean()
    print(f"cudapt / Cycles per channel {ratio}; block channels within 5%: {close:.3f}")
    return ratio, close


def test_cycles_default_clamping_is_followed_and_matches(tmp_path):
    """Cycles' default Clamping (indirect light at 10) is what cudapt renders a Blender scene with too,
    and the bright Principled box under it stays within 1.5% of Cycles (tests/numerics/test_clamping.py
    shows what each clamp removes). Strong clamps are not compared: what a clamp keeps depends on each
    renderer's sampling (light selection), and at an indirect clamp of 0.3 this box measures 1.12 of
    Cycles."""
    scene = blender_scenes.principled_box()
    scene.render.resolution_x, scene.render.resolution_y = 48, 36
    cycles_settings(scene, 256)
    scene.cycles.sample_clamp_direct, scene.cycles.sample_clamp_indirect = 0.0, 10.0
    assert (scene.cudapt.clamp_direct, scene.cudapt.clamp_indirect) == (0.0, 10.0)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")
    scene.cudapt.samples, scene.cudapt.device = 256, "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")
    assert ours.mean() / reference.mean() == pytest.approx(1.0, abs=0.015)


@pytest.mark.parametrize("reflective, refractive", [(False, True), (True, False), (False, False)])
def test_caustics_switches_match_cycles(tmp_path, reflective, refractive):
    """Light Paths > Caustics off, followed from scene.cycles: a glass ball's caustic and a metal ball's
    reflection on the floor go in both engines, and the pictures agree within 2%. (Measured at 512 spp:
    both off takes 5.5% of Cycles' light and 4.4% of cudapt's; the refractive caustic alone is 1.5% of
    Cycles' picture but 0.4% of cudapt's, whose caustic through the glass ball is that much weaker with
    caustics on too: its on-picture is 0.990 of Cycles'.) The caustic paths are rare and bright, so one
    256-sample picture's mean is spread by 2-3% in either engine (with Sobol points cudapt's seed 0 is 5%
    above its seeds 1-7): each side is the mean of independent renders, cudapt's four seeds of 256
    samples and Cycles' two of 512, and the pictures must agree within 2% plus twice the standard error
    of that difference, measured from the renders' own spread."""
    means, errors = {}, {}
    for on in (True, False):
        scene = blender_scenes.glass_ball_caustics()
        scene.render.resolution_x, scene.render.resolution_y = 48, 36
        cycles_settings(scene, 512)
        scene.cycles.caustics_reflective, scene.cycles.caustics_refractive = on or reflective, on or refractive
        references = []
        for seed in range(2):
            scene.cycles.seed = seed
            references.append(render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")[..., :3].mean())
        scene.cudapt.samples, scene.cudapt.device = 256, "CPU"
        assert (scene.cudapt.caustics_reflective, scene.cudapt.caustics_refractive) == (
            on or reflective, on or refractive)
        ours = []
        for seed in range(4):
            scene.cudapt.seed = seed
            ours.append(render_to_array(tmp_path, scene, name="cudapt")[..., :3].mean())
        means[on] = np.mean(ours), np.mean(references)
        errors[on] = np.hypot(np.std(ours, ddof=1) / 2, np.std(references, ddof=1) / np.sqrt(2)) / np.mean(references)
    (ours_on, cycles_on), (ours_off, cycles_off) = means[True], means[False]
    print(f"caustics off / on: cudapt {ours_off / ours_on:.4f}, Cycles {cycles_off / cycles_on:.4f}; "
          f"off: cudapt / Cycles {ours_off / cycles_off:.4f} (standard error {errors[False]:.4f})")
    margin = 0.985 if not (reflective or refractive) else 1.0
    assert ours_off < margin * ours_on and cycles_off < margin * cycles_on
    assert abs(ours_off / cycles_off - 1) < 0.02 + 2 * errors[False]


def test_filter_glossy_matches_cycles_and_lowers_the_noise(tmp_path):
    """Cycles' Filter Glossy at its default (1), followed from scene.cycles: the glass ball's caustic and
    the metal ball's highlight seen through the floor's bounce are blurred as in Cycles, whose blurred
    lobes keep their own (none, when smooth) multiple-scattering compensation (measured at 4096 spp:
    0.997 of Cycles' brightness; 1.034 with the compensation of the blurred roughness), and the picture
    is less noisy than without (the RMS difference of two seeds)."""
    def scene_for(seed, samples):
        scene = blender_scenes.glass_ball_caustics()
        scene.render.resolution_x, scene.render.resolution_y = 24, 18
        cycles_settings(scene, samples)
        scene.cycles.blur_glossy, scene.cycles.seed = 1.0, seed
        scene.cudapt.samples, scene.cudapt.device, scene.cudapt.seed = samples, "CPU", seed
        return scene
    # the caustic's fireflies make a mean of fewer samples vary by a few percent
    reference = render_to_array(tmp_path, scene_for(3, 4096), engine="CYCLES", name="cycles")[..., :3]
    noise, mean = {}, {}
    for blur in (1.0, 0.0):
        images = []
        for seed in (1, 2):
            scene = scene_for(seed, 2048)
            assert scene.cudapt.filter_glossy == 1.0
            scene.cudapt.filter_glossy = blur
            images.append(render_to_array(tmp_path, scene, name="cudapt")[..., :3])
        noise[blur] = float(np.sqrt(np.mean((images[0] - images[1]) ** 2) / 2))
        mean[blur] = float(np.mean(images))
    print(f"filter glossy: cudapt / Cycles {mean[1.0] / reference.mean():.4f}; noise {noise[1.0]:.3f} "
          f"(off: {noise[0.0]:.3f})")
    assert abs(mean[1.0] / reference.mean() - 1) < 0.02
    assert noise[1.0] < 0.9 * noise[0.0]


@pytest.mark.parametrize("shader, inputs, method", [
    ("BSDF_PRINCIPLED", {"Base Color": (0.8, 0.35, 0.25, 1), "Roughness": 0.4, "Subsurface Weight": 1.0,
                         "Subsurface Scale": 0.2}, "RANDOM_WALK"),
    ("BSDF_PRINCIPLED", {"Base Color": (0.8, 0.35, 0.25, 1), "Roughness": 0.4, "Subsurface Weight": 0.6,
                         "Subsurface Scale": 0.2, "Subsurface Anisotropy": 0.7}, "RANDOM_WALK"),
    ("BSDF_PRINCIPLED", {"Base Color": (0.8, 0.35, 0.25, 1), "Roughness": 0.4, "Subsurface Weight": 1.0,
                         "Subsurface Scale": 0.2, "Subsurface IOR": 1.3}, "RANDOM_WALK_SKIN"),
    ("SUBSURFACE_SCATTERING", {"Color": (0.9, 0.8, 0.5, 1), "Scale": 0.5, "Roughness": 0.5}, "RANDOM_WALK"),
], ids=["random_walk", "anisotropic_partial", "skin", "subsurface_node"])
def test_subsurface_scattering_matches_cycles(tmp_path, shader, inputs, method):
    """A subsurface ball under a point lamp and a dim sky over a dark floor: light walks inside the mesh
    (Random Walk, Blender's default; the skin method; the Subsurface Scattering node). Measured per
    channel 0.991-1.003 of Cycles with 92-98% of the 8x8 block channels within 5% (a lamp-lit diffuse
    ball here: 0.9965). Modelled as Blender 5.0 does it: Random Walk's radius taken as 1 / (4 pi) of a
    mean free path and Pixar's albedo fit; read as Blender 5.1's unscaled van de Hulst medium, the large
    radius came out 0.49-0.64 of Cycles' brightness."""
    import bpy
    scene = blender_scenes._reset()
    blender_scenes._world(scene, color=(0.05, 0.05, 0.05))
    blender_scenes._add("plane", "Floor", blender_scenes._material("dark", "BSDF_DIFFUSE",
                                                                    {"Color": (0.05, 0.05, 0.05, 1)}),
                        size=20, location=(0, 0, -1))
    material = blender_scenes._material("skin", shader)
    node = next(n for n in material.node_tree.nodes if n.type == shader)
    setattr(node, "subsurface_method" if shader == "BSDF_PRINCIPLED" else "falloff", method)
    for name, value in inputs.items():  # after the method: Subsurface IOR is there only for the skin method
        node.inputs[name].default_value = value
    blender_scenes._add("uv_sphere", "Ball", material, radius=1.0)
    bpy.ops.object.shade_smooth()
    blender_scenes._lamp(scene, "POINT", "Lamp", (2.5, -2.0, 3.0), energy=1000.0, shadow_soft_size=0.1)
    blender_scenes._camera(scene, (0, -4, 0.3), (0, 0, 0))
    ratio, close = channels_and_blocks_against_cycles(tmp_path, scene)
    assert np.all(np.abs(ratio - 1) < 0.01) and close >= 0.9
