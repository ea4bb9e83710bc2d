"""Image Texture coordinates, evaluated by the shader program: UV maps (the render one and named ones,
exported as mesh attributes), Generated and Object coordinates through Mapping nodes and Reroutes, per
material slot, against Cycles' pictures, with warnings for what is not followed."""

import math

import bpy
import numpy as np
import pytest

import blender_scenes
from cudapt import native
from cudapt.blender import export
from tests.blender.test_shader_nodes import _render_pair


def _textured_plane(name="Plane", location=(0.3, -0.2, 0.0), rotation=(0.0, 0.0, 0.0)):
    """A world-lit scene with a 2x2 plane (at `location`) whose diffuse colour is an Image Texture; returns
    (object, material, texture node)."""
    blender_scenes.world_lit()
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=location, rotation=rotation)
    obj = bpy.context.active_object
    obj.name = name
    mat = bpy.data.materials.new(f"{name} paint")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    output = next(n for n in nodes if n.type == "OUTPUT_MATERIAL")
    for n in list(nodes):
        if n not in (diffuse, output):
            nodes.remove(n)
    mat.node_tree.links.new(diffuse.outputs[0], output.inputs["Surface"])
    tex = nodes.new("ShaderNodeTexImage")
    image = bpy.data.images.new("checker", 4, 4, float_buffer=True)
    image.pixels.foreach_set(np.random.default_rng(1).random(64).astype(np.float32))
    tex.image = image
    mat.node_tree.links.new(tex.outputs["Color"], diffuse.inputs["Color"])
    obj.data.materials.append(mat)
    return obj, mat, tex


def _mapping(mat, tex, source_socket, vector_type="POINT", location=(0, 0, 0), rotation=(0, 0, 0), scale=(1, 1, 1)):
    mapping = mat.node_tree.nodes.new("ShaderNodeMapping")
    mapping.vector_type = vector_type
    if vector_type not in ("VECTOR", "NORMAL"):  # a direction has no location
        mapping.inputs["Location"].default_value = location
    mapping.inputs["Rotation"].default_value = rotation
    mapping.inputs["Scale"].default_value = scale
    if source_socket is not None:
        mat.node_tree.links.new(source_socket, mapping.inputs["Vector"])
    mat.node_tree.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    return mapping


def _export(name="Plane"):
    for mesh in bpy.data.meshes:
        mesh.update()  # edits of UV maps and material indices through Python reach the depsgraph
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 32, 24)
    mesh = next(m for m in exported.description.meshes if m.name == name)
    return exported, mesh


def _layer_uvs(obj, layer=None):
    """The object's UV map (the active render one by default) per loop triangle corner, (T, 3, 2)."""
    mesh = obj.data
    mesh.calc_loop_triangles()
    layer = layer or next(l for l in mesh.uv_layers if l.active_render)
    uv = np.array([d.vector[:] for d in layer.uv])
    return uv[np.array([t.loops[:] for t in mesh.loop_triangles])]


def test_unlinked_vector_samples_the_active_render_uv_map():
    obj, _, _ = _textured_plane()
    second = obj.data.uv_layers.new(name="second")
    for d in second.uv:
        d.vector = (d.vector[0] * 0.5, 0.25)
    obj.data.uv_layers.active = second  # shown in the editor; the render one stays the first
    exported, mesh = _export()
    np.testing.assert_allclose(mesh.uvs, _layer_uvs(obj, obj.data.uv_layers["UVMap"]), atol=1e-7)
    assert not any("Plane paint" in w for w in exported.warnings)


def _image_emission(obj, mat, tex):
    """Turns the textured plane's material into an Emission of its texture, seen straight from above, so
    that the picture is the texture at the coordinates the nodes give."""
    nodes = mat.node_tree.nodes
    emission = nodes.new("ShaderNodeEmission")
    mat.node_tree.links.new(tex.outputs["Color"], emission.inputs["Color"])
    mat.node_tree.links.new(emission.outputs[0], nodes["Material Output"].inputs["Surface"])
    scene = bpy.context.scene
    scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (0, 0, 0, 1)
    for name in ("Ball", "Floor"):
        bpy.data.objects.remove(bpy.data.objects[name])
    cam = scene.camera
    cam.location, cam.rotation_euler = (*obj.location[:2], 5.0), (0.0, 0.0, 0.0)
    cam.data.type, cam.data.ortho_scale = "ORTHO", 1.8
    scene.render.resolution_x = scene.render.resolution_y = 24
    tex.interpolation = "Closest"  # texel edges where both put them, so that the comparison is exact
    return scene


def _matches_cycles(tmp_path, scene, atol=0.02):
    for mesh in bpy.data.meshes:
        mesh.update()
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(reference) > 0.05  # the texture shows
    assert (np.abs(ours - reference) > atol).mean() < 0.02, np.abs(ours - reference).max()


@pytest.mark.parametrize("vector_type", ["POINT", "TEXTURE", "VECTOR", "NORMAL"])
def test_mapping_of_the_uv_map_matches_cycles(tmp_path, vector_type):
    obj, mat, tex = _textured_plane(location=(0.0, 0.0, 0.0))
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    _mapping(mat, tex, coords.outputs["UV"], vector_type, (0.5, -0.25, 0.0), (0.0, 0.0, 0.3), (2.0, 3.0, 1.0))
    _matches_cycles(tmp_path, _image_emission(obj, mat, tex))


def test_reroutes_are_followed(tmp_path):
    obj, mat, tex = _textured_plane(location=(0.0, 0.0, 0.0))
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    reroute = mat.node_tree.nodes.new("NodeReroute")
    mat.node_tree.links.new(coords.outputs["UV"], reroute.inputs[0])
    _mapping(mat, tex, reroute.outputs[0], scale=(2.0, 2.0, 1.0))
    scene = _image_emission(obj, mat, tex)
    _matches_cycles(tmp_path, scene)
    # A Reroute left unconnected is no link: the Mapping's vector is then (0, 0, 0), one texel.
    mat.node_tree.links.remove(reroute.inputs[0].links[0])
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(ours.reshape(-1, 3), axis=0).max() == 0.0
    np.testing.assert_allclose(ours, reference, atol=1e-3)


def test_named_uv_map_node_matches_cycles(tmp_path):
    obj, mat, tex = _textured_plane(location=(0.0, 0.0, 0.0))
    second = obj.data.uv_layers.new(name="second")
    for d in second.uv:
        d.vector = (0.75 - d.vector[1], d.vector[0])
    uvmap = mat.node_tree.nodes.new("ShaderNodeUVMap")
    uvmap.uv_map = "second"
    mat.node_tree.links.new(uvmap.outputs["UV"], tex.inputs["Vector"])
    exported, mesh = _export()
    assert set(mesh.attributes) == {"second"}  # exported because the material reads it
    _matches_cycles(tmp_path, _image_emission(obj, mat, tex))


def test_generated_and_object_coordinates_match_cycles(tmp_path):
    obj, mat, tex = _textured_plane(location=(0.0, 0.0, 0.0))
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    link = mat.node_tree.links.new(coords.outputs["Generated"], tex.inputs["Vector"])
    scene = _image_emission(obj, mat, tex)
    _matches_cycles(tmp_path, scene)
    mat.node_tree.links.remove(link)
    _mapping(mat, tex, coords.outputs["Object"], scale=(0.5, 0.5, 1.0))
    _matches_cycles(tmp_path, scene)


def test_coordinates_per_material_slot_and_shared_meshes_match_cycles(tmp_path):
    obj, mat, tex = _textured_plane(location=(0.0, 0.0, 0.0))
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.subdivide()  # 4 quads, 8 triangles: two slots to share them
    bpy.ops.object.mode_set(mode="OBJECT")
    scene = _image_emission(obj, mat, tex)
    plain = mat.copy()
    plain.name = "plain paint"
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    _mapping(mat, tex, coords.outputs["UV"], scale=(4.0, 4.0, 1.0))
    obj.data.materials.append(plain)
    for k, poly in enumerate(obj.data.polygons):
        poly.material_index = k % 2
    # A linked duplicate, beside it in the view, with only the plain material on its object slot.
    twin = obj.copy()
    scene.collection.objects.link(twin)
    twin.location.x += 2.0
    twin.material_slots[0].link = "OBJECT"
    twin.material_slots[0].material = plain
    scene.camera.location.x += 1.0
    scene.camera.data.ortho_scale = 3.6
    scene.render.resolution_x = 48
    exported, mesh = _export()
    twin_mesh = exported.description.meshes[next(i for i in exported.description.instances if i.name == twin.name).shape]
    assert twin_mesh is mesh  # programs, not per-material UVs: the linked duplicate shares the mesh
    _matches_cycles(tmp_path, scene)


def test_what_is_not_followed_warns():
    obj, mat, tex = _textured_plane()
    tex.projection, tex.interpolation = "BOX", "Cubic"
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    mat.node_tree.links.new(coords.outputs["Normal"], tex.inputs["Vector"])
    exported, mesh = _export()
    text = "\n".join(exported.warnings)
    assert "Cubic interpolation is drawn as linear" in text
    assert "projection" not in text and "coordinates" not in text  # both evaluated, not approximated


def test_missing_uv_map_warns_and_renders():
    obj, mat, tex = _textured_plane()
    uvmap = mat.node_tree.nodes.new("ShaderNodeUVMap")
    uvmap.uv_map = "nowhere"
    mat.node_tree.links.new(uvmap.outputs["UV"], tex.inputs["Vector"])
    exported, mesh = _export()
    assert any("no attribute 'nowhere'" in w for w in exported.warnings), exported.warnings
    desc = exported.description
    image, _ = native.render(native.build(desc), native.settings_for(desc, width=16, height=12, samples=2, device="cpu"))
    assert np.all(np.isfinite(image))


def test_mapped_texture_renders_as_the_same_uvs_written_into_the_mesh():
    """End to end: a Mapping node's scale renders the image a UV map scaled in Blender renders."""
    obj, mat, tex = _textured_plane(location=(0.0, -2.0, 1.2), rotation=(math.pi / 2, 0.0, 0.0))  # facing the camera
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    mapping = _mapping(mat, tex, coords.outputs["UV"], scale=(2.0, 2.0, 1.0))

    def render():
        obj.data.update()
        desc = export.export_scene(bpy.context.evaluated_depsgraph_get(), 32, 24).description
        settings = native.settings_for(desc, width=32, height=24, samples=4, device="cpu")
        return native.render(native.build(desc), settings)[0]

    mapped = render()
    mat.node_tree.nodes.remove(mapping)
    for d in obj.data.uv_layers["UVMap"].uv:
        d.vector = (d.vector[0] * 2.0, d.vector[1] * 2.0)
    scaled = render()
    assert np.array_equal(mapped, scaled)
    mat.node_tree.links.new(coords.outputs["UV"], tex.inputs["Vector"])
    for d in obj.data.uv_layers["UVMap"].uv:
        d.vector = (d.vector[0] * 0.5, d.vector[1] * 0.5)
    assert not np.array_equal(render(), scaled)  # the scale is visible
