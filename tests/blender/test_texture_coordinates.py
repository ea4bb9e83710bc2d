"""Image Texture coordinates on export: UV maps, Generated and Object coordinates through Mapping nodes,
per material slot, with warnings for what is not followed."""

import math

import bpy
import numpy as np
import pytest

import blender_scenes
from cudapt import native
from cudapt.blender import export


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
    if vector_type != "VECTOR":  # a vector has no location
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


def _corners(obj):
    mesh = obj.data
    co = np.array([v.co[:] for v in mesh.vertices])
    return co[np.array([t.vertices[:] for t in mesh.loop_triangles])]


def test_unlinked_vector_samples_the_active_render_uv_map():
    obj, _, _ = _textured_plane()
    second = obj.data.uv_layers.new(name="second")
    for d in second.uv:
        d.vector = (d.vector[0] * 0.5, 0.25)
    obj.data.uv_layers.active = second  # shown in the editor; the render one stays the first
    exported, mesh = _export()
    np.testing.assert_allclose(mesh.uvs, _layer_uvs(obj, obj.data.uv_layers["UVMap"]), atol=1e-7)
    assert not any("Plane paint" in w for w in exported.warnings)


@pytest.mark.parametrize("vector_type", ["POINT", "TEXTURE", "VECTOR"])
def test_mapping_of_the_uv_map(vector_type):
    obj, mat, tex = _textured_plane()
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    location, rotation, scale = np.array([0.5, -0.25, 0.0]), np.array([0.0, 0.0, 0.3]), np.array([2.0, 3.0, 1.0])
    _mapping(mat, tex, coords.outputs["UV"], vector_type, location, rotation, scale)
    exported, mesh = _export()
    uv = _layer_uvs(obj)
    points = np.concatenate([uv, np.zeros(uv.shape[:2] + (1,))], axis=-1)
    c, s = math.cos(0.3), math.sin(0.3)
    r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    if vector_type == "POINT":
        expected = (points * scale) @ r.T + location
    elif vector_type == "TEXTURE":
        expected = ((points - location) @ r) / scale
    else:
        expected = (points * scale) @ r.T
    np.testing.assert_allclose(mesh.uvs, expected[..., :2], atol=1e-5)
    assert not any("Plane paint" in w for w in exported.warnings), exported.warnings


def test_reroutes_are_followed():
    obj, mat, tex = _textured_plane()
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    reroute = mat.node_tree.nodes.new("NodeReroute")
    mat.node_tree.links.new(coords.outputs["UV"], reroute.inputs[0])
    _mapping(mat, tex, reroute.outputs[0], scale=(2.0, 2.0, 1.0))
    exported, mesh = _export()
    np.testing.assert_allclose(mesh.uvs, _layer_uvs(obj) * 2.0, atol=1e-6)
    assert not any("Plane paint" in w for w in exported.warnings), exported.warnings
    # A Reroute left unconnected is no link: the texture's own default, or the Mapping's (0, 0, 0).
    mat.node_tree.links.remove(reroute.inputs[0].links[0])
    _, mesh = _export()
    assert np.all(mesh.uvs == 0.0)
    mat.node_tree.links.new(reroute.outputs[0], tex.inputs["Vector"])
    _, mesh = _export()
    np.testing.assert_allclose(mesh.uvs, _layer_uvs(obj), atol=1e-7)


def test_named_uv_map_node():
    obj, mat, tex = _textured_plane()
    second = obj.data.uv_layers.new(name="second")
    for d in second.uv:
        d.vector = (0.75 - d.vector[1], d.vector[0])
    uvmap = mat.node_tree.nodes.new("ShaderNodeUVMap")
    uvmap.uv_map = "second"
    mat.node_tree.links.new(uvmap.outputs["UV"], tex.inputs["Vector"])
    _, mesh = _export()
    np.testing.assert_allclose(mesh.uvs, _layer_uvs(obj, second), atol=1e-7)
    assert not np.allclose(mesh.uvs, _layer_uvs(obj))


def test_generated_and_object_coordinates():
    obj, mat, tex = _textured_plane()
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    link = mat.node_tree.links.new(coords.outputs["Generated"], tex.inputs["Vector"])
    _, mesh = _export()
    corners = _corners(obj)  # the plane spans [-1, 1]^2 in object space, flat in z
    np.testing.assert_allclose(mesh.uvs, (corners[..., :2] + 1.0) / 2.0, atol=1e-6)
    mat.node_tree.links.remove(link)
    _mapping(mat, tex, coords.outputs["Object"], scale=(0.5, 0.5, 1.0))
    _, mesh = _export()
    np.testing.assert_allclose(mesh.uvs, corners[..., :2] * 0.5, atol=1e-6)


def test_unconnected_mapping_samples_one_point():
    _, mat, tex = _textured_plane()
    _mapping(mat, tex, None, location=(0.3, 0.6, 0.0), scale=(5, 5, 5))
    _, mesh = _export()
    np.testing.assert_allclose(mesh.uvs.reshape(-1, 2), np.tile([0.3, 0.6], (mesh.uvs.size // 2, 1)), atol=1e-6)


def test_coordinates_per_material_slot_and_shared_meshes():
    obj, mat, tex = _textured_plane()
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.subdivide()  # 4 quads, 8 triangles: two slots to share them
    bpy.ops.object.mode_set(mode="OBJECT")
    plain = mat.copy()
    plain.name = "plain paint"
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    _mapping(mat, tex, coords.outputs["UV"], scale=(4.0, 4.0, 1.0))
    obj.data.materials.append(plain)
    for k, poly in enumerate(obj.data.polygons):
        poly.material_index = k % 2
    # A linked duplicate with only the plain material on its object slot samples the map unscaled.
    twin = obj.copy()
    bpy.context.scene.collection.objects.link(twin)
    twin.material_slots[0].link = "OBJECT"
    twin.material_slots[0].material = plain
    exported, mesh = _export()
    uv = _layer_uvs(obj)
    obj.data.calc_loop_triangles()
    slot = np.array([t.material_index for t in obj.data.loop_triangles])
    expected = np.where((slot == 0)[:, None, None], uv * 4.0, uv)
    np.testing.assert_allclose(mesh.uvs, expected, atol=1e-6)
    twin_instance = next(i for i in exported.description.instances if i.name == twin.name)
    twin_mesh = exported.description.meshes[twin_instance.shape]
    assert twin_mesh is not mesh
    np.testing.assert_allclose(twin_mesh.uvs, uv, atol=1e-6)


def test_what_is_not_followed_warns():
    obj, mat, tex = _textured_plane()
    tex.projection = "BOX"
    coords = mat.node_tree.nodes.new("ShaderNodeTexCoord")
    mat.node_tree.links.new(coords.outputs["Normal"], tex.inputs["Vector"])
    second = mat.node_tree.nodes.new("ShaderNodeTexImage")
    second.image = tex.image
    mat.node_tree.links.new(coords.outputs["Generated"], second.inputs["Vector"])
    diffuse = next(n for n in mat.node_tree.nodes if n.type == "BSDF_DIFFUSE")
    principled = mat.node_tree.nodes.new("ShaderNodeBsdfPrincipled")
    output = next(n for n in mat.node_tree.nodes if n.type == "OUTPUT_MATERIAL")
    mat.node_tree.links.new(tex.outputs["Color"], principled.inputs["Base Color"])
    mat.node_tree.links.new(second.outputs["Color"], principled.inputs["Roughness"])
    mat.node_tree.links.new(principled.outputs[0], output.inputs["Surface"])
    mat.node_tree.nodes.remove(diffuse)
    exported, mesh = _export()
    text = "\n".join(exported.warnings)
    assert "box projection is drawn as flat" in text
    assert "coordinates from 'Texture Coordinate'" in text and "default UV map is used" in text
    assert f"'{second.name}' use other coordinates than '{tex.name}'" in text
    np.testing.assert_allclose(mesh.uvs, _layer_uvs(obj), atol=1e-7)  # the first texture's: the default map


def test_missing_uv_map_warns_and_renders():
    obj, mat, tex = _textured_plane()
    uvmap = mat.node_tree.nodes.new("ShaderNodeUVMap")
    uvmap.uv_map = "nowhere"
    mat.node_tree.links.new(uvmap.outputs["UV"], tex.inputs["Vector"])
    exported, mesh = _export()
    assert any("no UV map 'nowhere'" in w for w in exported.warnings)
    assert np.all(mesh.uvs == 0.0)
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
