"""Shader nodes against Cycles, one node (and its modes) at a time: a plane seen straight from above
whose Emission colour is the node's output, so each pixel is the node's value exactly (no lighting, no
noise), driven across the plane by Generated coordinates so that every input sweeps a range. Then
lit scenes that mix shaders, as the issue's third-party scenes do."""
import math

import bpy
import numpy as np
import pytest

import blender_scenes
from tests.blender.conftest import render_to_array
from tests.blender.test_cycles_brightness import cycles_settings

SIZE = 24


def _by_id(sockets, identifier):
    """A socket by identifier (the Mix node has several sockets of each name)."""
    return next(s for s in sockets if s.identifier == identifier)


def _emission_plane():
    """A 2x2 plane seen orthographically from above, its material an Emission shader; returns
    (scene, material node tree, emission node)."""
    scene = blender_scenes.world_lit()
    for name in ("Ball", "Floor"):
        bpy.data.objects.remove(bpy.data.objects[name])
    scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (0, 0, 0, 1)
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(0.0, 0.0, 0.0))
    plane = bpy.context.active_object
    mat = bpy.data.materials.new("nodes")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    for n in list(nodes):
        if n.type != "OUTPUT_MATERIAL":
            nodes.remove(n)
    emission = nodes.new("ShaderNodeEmission")
    mat.node_tree.links.new(emission.outputs[0], nodes["Material Output"].inputs["Surface"])
    plane.data.materials.append(mat)
    cam = scene.camera
    cam.location, cam.rotation_euler = (0.0, 0.0, 5.0), (0.0, 0.0, 0.0)
    # The view stays inside the plane: Cycles' wider pixel filter would blend in the edge.
    cam.data.type, cam.data.ortho_scale = "ORTHO", 1.8
    scene.render.resolution_x = scene.render.resolution_y = SIZE
    return scene, mat.node_tree, emission


def _render_pair(tmp_path, scene):
    """Cycles' and cudapt's pictures, each pixel sampled at its centre (Cycles' filter made a point, cudapt's
    anti-aliasing off): an emission-only picture is then the nodes' values at the same points."""
    cycles_settings(scene, 1)
    scene.cycles.filter_width = 0.01
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")[..., :3]
    scene.cudapt.samples, scene.cudapt.device, scene.cudapt.anti_aliasing = 1, "CPU", False
    ours = render_to_array(tmp_path, scene, name="cudapt")[..., :3]
    return ours, reference


def _compare(tmp_path, scene, atol=0.01, min_spread=0.05):
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(reference) > min_spread  # the node really varies across the plane
    blocks = lambda a: a.reshape(SIZE // 4, 4, SIZE // 4, 4, 3).mean(axis=(1, 3))
    difference = np.abs(blocks(ours) - blocks(reference))
    print(f"largest 4x4 block difference {difference.max():.4f}")
    np.testing.assert_allclose(blocks(ours), blocks(reference), atol=atol)


def _sweep(tree, lo=-2.0, hi=2.0):
    """Generated x and y mapped onto [lo, hi]: (x socket, y socket)."""
    coords = tree.nodes.new("ShaderNodeTexCoord")
    separate = tree.nodes.new("ShaderNodeSeparateXYZ")
    tree.links.new(coords.outputs["Generated"], separate.inputs[0])
    out = []
    for axis in ("X", "Y"):
        m = tree.nodes.new("ShaderNodeMapRange")
        m.clamp = False
        m.inputs["To Min"].default_value, m.inputs["To Max"].default_value = lo, hi
        tree.links.new(separate.outputs[axis], m.inputs["Value"])
        out.append(m.outputs["Result"])
    return out


def _show_float(tree, emission, socket, scale=0.25, offset=0.5):
    """Emits offset + scale * value, grey, so that signed values stay visible."""
    m = tree.nodes.new("ShaderNodeMath")
    m.operation = "MULTIPLY_ADD"
    tree.links.new(socket, m.inputs[0])
    m.inputs[1].default_value, m.inputs[2].default_value = scale, offset
    tree.links.new(m.outputs[0], emission.inputs["Color"])


MATH_OPERATIONS = ["ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT",
                   "INVERSE_SQRT", "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN", "SIGN",
                   "COMPARE", "SMOOTH_MIN", "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT", "MODULO",
                   "FLOORED_MODULO", "WRAP", "SNAP", "PINGPONG", "SINE", "COSINE", "TANGENT", "ARCSINE", "ARCCOSINE",
                   "ARCTANGENT", "ARCTAN2", "SINH", "COSH", "TANH", "RADIANS", "DEGREES"]


def test_math_node_every_operation_matches_cycles(tmp_path):
    """Every Math operation in one image: a row of planes, one per operation, each showing a(x) op b(y)."""
    scene, tree, emission = _emission_plane()
    plane = bpy.context.active_object
    columns = 7
    rows = math.ceil(len(MATH_OPERATIONS) / columns)
    plane.scale = (1.0 / columns, 1.0 / rows, 1.0)
    materials = []
    for k, operation in enumerate(MATH_OPERATIONS):
        copy = plane.copy()
        copy.data = plane.data.copy()
        scene.collection.objects.link(copy)
        copy.location = (-1 + (2 * (k % columns) + 1) / columns, 1 - (2 * (k // columns) + 1) / rows, 0.0)
        mat = plane.active_material.copy()
        copy.data.materials[0] = mat
        t = mat.node_tree
        x, y = _sweep(t)
        node = t.nodes.new("ShaderNodeMath")
        node.operation = operation
        t.links.new(x, node.inputs[0])
        t.links.new(y, node.inputs[1])
        node.inputs[2].default_value = 0.7
        _show_float(t, t.nodes["Emission"], node.outputs[0], scale=0.1)
        materials.append(mat)
    bpy.data.objects.remove(plane)
    scene.render.resolution_x, scene.render.resolution_y = columns * 8, rows * 8
    ours, reference = _render_pair(tmp_path, scene)
    for k, operation in enumerate(MATH_OPERATIONS):
        r, c = divmod(k, columns)
        cell = lambda a: a[r * 8 + 1:r * 8 + 7, c * 8 + 1:c * 8 + 7]  # inside the cell, away from its edges
        # cudapt emits no negative light (Cycles does): compare where Cycles' value is not below 0.
        shown = cell(reference) >= 0.0
        np.testing.assert_allclose(cell(ours)[shown], cell(reference)[shown], atol=0.02, err_msg=operation)


@pytest.mark.parametrize("blend", ["MIX", "DARKEN", "MULTIPLY", "BURN", "LIGHTEN", "SCREEN", "DODGE", "ADD",
                                   "OVERLAY", "SOFT_LIGHT", "LINEAR_LIGHT", "DIFFERENCE", "EXCLUSION", "SUBTRACT",
                                   "DIVIDE", "HUE", "SATURATION", "COLOR", "VALUE"])
def test_mix_color_blend_modes_match_cycles(tmp_path, blend):
    scene, tree, emission = _emission_plane()
    coords = tree.nodes.new("ShaderNodeTexCoord")
    gradient = tree.nodes.new("ShaderNodeTexGradient")
    tree.links.new(coords.outputs["Generated"], gradient.inputs[0])
    mix = tree.nodes.new("ShaderNodeMix")
    mix.data_type, mix.blend_type, mix.clamp_result = "RGBA", blend, blend in ("ADD", "LINEAR_LIGHT", "SUBTRACT")
    tree.links.new(coords.outputs["Generated"], _by_id(mix.inputs, "A_Color"))
    _by_id(mix.inputs, "B_Color").default_value = (0.9, 0.3, 0.1, 1.0)
    tree.links.new(gradient.outputs["Fac"], _by_id(mix.inputs, "Factor_Float"))
    tree.links.new(_by_id(mix.outputs, "Result_Color"), emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.01)


@pytest.mark.parametrize("node_type, settings", [
    ("ShaderNodeInvert", {}), ("ShaderNodeGamma", {"Gamma": 2.2}), ("ShaderNodeBrightContrast", {"Bright": 0.1,
                                                                                                 "Contrast": 0.4}),
    ("ShaderNodeHueSaturation", {"Hue": 0.3, "Saturation": 1.5, "Value": 0.8}), ("ShaderNodeRGBToBW", {}),
], ids=["invert", "gamma", "bright_contrast", "hue_saturation", "rgb_to_bw"])
def test_colour_nodes_match_cycles(tmp_path, node_type, settings):
    scene, tree, emission = _emission_plane()
    coords = tree.nodes.new("ShaderNodeTexCoord")
    node = tree.nodes.new(node_type)
    for name, value in settings.items():
        node.inputs[name].default_value = value
    tree.links.new(coords.outputs["Generated"], node.inputs["Color"])
    tree.links.new(node.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("mode", ["RGB", "HSV", "HSL"])
def test_separate_and_combine_colour_match_cycles(tmp_path, mode):
    """Separate in one mode, swap the channels, combine in RGB (both directions of the conversion)."""
    scene, tree, emission = _emission_plane()
    coords = tree.nodes.new("ShaderNodeTexCoord")
    separate, combine, back = (tree.nodes.new(t) for t in ("ShaderNodeSeparateColor", "ShaderNodeCombineColor",
                                                           "ShaderNodeCombineColor"))
    separate.mode, combine.mode, back.mode = mode, "RGB", mode
    tree.links.new(coords.outputs["Generated"], separate.inputs[0])
    tree.links.new(separate.outputs[0], combine.inputs[1])
    tree.links.new(separate.outputs[1], combine.inputs[2])
    tree.links.new(separate.outputs[2], combine.inputs[0])
    mix = tree.nodes.new("ShaderNodeMix")
    mix.data_type = "RGBA"
    _by_id(mix.inputs, "Factor_Float").default_value = 0.5
    tree.links.new(combine.outputs[0], _by_id(mix.inputs, "A_Color"))
    tree.links.new(coords.outputs["Generated"], back.inputs[0])  # Generated read as (h, s, v) or (h, s, l)
    tree.links.new(back.outputs[0], _by_id(mix.inputs, "B_Color"))
    tree.links.new(_by_id(mix.outputs, "Result_Color"), emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("interpolation", ["LINEAR", "CONSTANT", "EASE", "B_SPLINE", "CARDINAL"])
def test_color_ramp_matches_cycles(tmp_path, interpolation):
    scene, tree, emission = _emission_plane()
    x, _ = _sweep(tree, -0.2, 1.2)
    ramp = tree.nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.interpolation = interpolation
    ramp.color_ramp.elements[0].color = (0.1, 0.6, 0.2, 1.0)
    ramp.color_ramp.elements[1].color = (0.9, 0.2, 0.7, 1.0)
    middle = ramp.color_ramp.elements.new(0.4)
    middle.color = (0.2, 0.2, 0.9, 1.0)
    tree.links.new(x, ramp.inputs["Fac"])
    tree.links.new(ramp.outputs["Color"], emission.inputs["Color"])
    _compare(tmp_path, scene)


def test_rgb_curves_match_cycles(tmp_path):
    scene, tree, emission = _emission_plane()
    coords = tree.nodes.new("ShaderNodeTexCoord")
    curves = tree.nodes.new("ShaderNodeRGBCurve")
    curves.mapping.curves[0].points.new(0.3, 0.7)
    curves.mapping.curves[3].points.new(0.6, 0.3)
    curves.mapping.update()
    tree.links.new(coords.outputs["Generated"], curves.inputs["Color"])
    tree.links.new(curves.outputs["Color"], emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("operation", ["ADD", "CROSS_PRODUCT", "PROJECT", "REFLECT", "REFRACT", "FACEFORWARD",
                                       "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE", "NORMALIZE", "WRAP", "SNAP",
                                       "MODULO", "FRACTION", "POWER", "SINE", "MINIMUM"])
def test_vector_math_matches_cycles(tmp_path, operation):
    scene, tree, emission = _emission_plane()
    coords = tree.nodes.new("ShaderNodeTexCoord")
    node = tree.nodes.new("ShaderNodeVectorMath")
    node.operation = operation
    tree.links.new(coords.outputs["Generated"], node.inputs[0])
    node.inputs[1].default_value = (0.3, -0.8, 0.35)  # Generated z is 0.5 on the plane: away from steps
    node.inputs[2].default_value = (0.9, 0.2, -0.4)
    node.inputs[3].default_value = 0.7
    out = node.outputs["Value"] if operation in ("DOT_PRODUCT", "DISTANCE", "LENGTH") else node.outputs["Vector"]
    shift = tree.nodes.new("ShaderNodeVectorMath")
    shift.operation = "MULTIPLY_ADD"  # signed results stay visible
    tree.links.new(out, shift.inputs[0])
    shift.inputs[1].default_value, shift.inputs[2].default_value = (0.3, 0.3, 0.3), (0.5, 0.5, 0.5)
    tree.links.new(shift.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.015)


@pytest.mark.parametrize("interpolation", ["LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP"])
def test_map_range_and_clamp_match_cycles(tmp_path, interpolation):
    scene, tree, emission = _emission_plane()
    x, y = _sweep(tree, -0.5, 1.5)
    node = tree.nodes.new("ShaderNodeMapRange")
    node.interpolation_type, node.clamp = interpolation, True
    node.inputs["From Min"].default_value, node.inputs["From Max"].default_value = 0.8, 0.1  # reversed
    node.inputs["To Min"].default_value, node.inputs["To Max"].default_value = 0.2, 0.9
    _by_id(node.inputs, "Steps").default_value = 3.0
    tree.links.new(x, node.inputs["Value"])
    clamp = tree.nodes.new("ShaderNodeClamp")
    clamp.clamp_type = "RANGE"
    clamp.inputs["Min"].default_value, clamp.inputs["Max"].default_value = 0.7, 0.3
    tree.links.new(y, clamp.inputs["Value"])
    combine = tree.nodes.new("ShaderNodeCombineXYZ")
    tree.links.new(node.outputs["Result"], combine.inputs["X"])
    tree.links.new(clamp.outputs["Result"], combine.inputs["Y"])
    tree.links.new(combine.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("texture", ["checker", "gradient"])
def test_procedural_textures_match_cycles(tmp_path, texture):
    scene, tree, emission = _emission_plane()
    if texture == "checker":
        node = tree.nodes.new("ShaderNodeTexChecker")
        node.inputs["Scale"].default_value = 3.0
        node.inputs["Color1"].default_value = (0.9, 0.5, 0.1, 1)
    else:
        node = tree.nodes.new("ShaderNodeTexGradient")
        mapping = tree.nodes.new("ShaderNodeMapping")
        mapping.inputs["Location"].default_value = (-0.5, -0.5, 0.0)
        coords = tree.nodes.new("ShaderNodeTexCoord")
        tree.links.new(coords.outputs["Generated"], mapping.inputs[0])
        tree.links.new(mapping.outputs[0], node.inputs[0])
    tree.links.new(node.outputs["Color"], emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.03)  # the checker's edges are anti-aliased differently


@pytest.mark.parametrize("gradient_type", ["LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL",
                                           "QUADRATIC_SPHERE", "RADIAL"])
def test_gradient_types_match_cycles(tmp_path, gradient_type):
    scene, tree, emission = _emission_plane()
    coords, mapping, node = (tree.nodes.new(t) for t in ("ShaderNodeTexCoord", "ShaderNodeMapping",
                                                          "ShaderNodeTexGradient"))
    node.gradient_type = gradient_type
    mapping.inputs["Location"].default_value = (-0.4, -0.6, 0.0)
    mapping.inputs["Scale"].default_value = (1.5, 1.5, 1.0)
    tree.links.new(coords.outputs["Generated"], mapping.inputs[0])
    tree.links.new(mapping.outputs[0], node.inputs[0])
    tree.links.new(node.outputs["Fac"], emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.015)


@pytest.mark.parametrize("output", ["Generated", "Normal", "UV", "Object", "Camera", "Window", "Reflection"])
def test_texture_coordinate_outputs_match_cycles(tmp_path, output):
    scene, tree, emission = _emission_plane()
    plane = bpy.data.objects["Plane"]
    plane.location, plane.rotation_euler, plane.scale = (0.1, -0.2, 0.3), (0.2, -0.1, 0.4), (1.2, 1.0, 1.0)
    coords = tree.nodes.new("ShaderNodeTexCoord")
    shift = tree.nodes.new("ShaderNodeVectorMath")
    shift.operation = "MULTIPLY_ADD"
    tree.links.new(coords.outputs[output], shift.inputs[0])
    shift.inputs[1].default_value, shift.inputs[2].default_value = (0.25, 0.25, 0.25), (0.5, 0.5, 0.5)
    tree.links.new(shift.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.015, min_spread=0.0)


@pytest.mark.parametrize("shape, mode", [("plane", "geometry"), ("sphere", "geometry"), ("sphere", "X"),
                                         ("sphere", "Y"), ("sphere", "Z"), ("plane", "UV_MAP"),
                                         ("sphere", "UV_MAP")])
def test_tangents_match_cycles(tmp_path, shape, mode):
    """Cycles' default tangent (Geometry's Tangent, what an anisotropic BSDF's unlinked Tangent reads) and
    the Tangent node's: about the object's X, Y or Z axis through its texture space's centre, carried like
    a normal, on a turned and stretched object; or the UV map's MikkTSpace tangents (smoothed over the
    sphere's faces as Cycles' are)."""
    scene, tree, emission = _emission_plane()
    if shape == "sphere":
        bpy.data.objects.remove(bpy.data.objects["Plane"])
        bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=64, ring_count=32, location=(0.1, 0.0, -1.2))
        bpy.ops.object.shade_smooth()
        bpy.context.active_object.data.materials.append(bpy.data.materials["nodes"])
    obj = bpy.context.active_object if shape == "sphere" else bpy.data.objects["Plane"]
    obj.rotation_euler, obj.scale = (0.3, -0.2, 0.5), (1.3, 0.8, 1.0)
    if mode == "geometry":
        tangent = tree.nodes.new("ShaderNodeNewGeometry").outputs["Tangent"]
    else:
        node = tree.nodes.new("ShaderNodeTangent")
        node.direction_type = "UV_MAP" if mode == "UV_MAP" else "RADIAL"
        if mode != "UV_MAP":
            node.axis = mode
        tangent = node.outputs["Tangent"]
    shift = tree.nodes.new("ShaderNodeVectorMath")
    shift.operation = "MULTIPLY_ADD"
    tree.links.new(tangent, shift.inputs[0])
    shift.inputs[1].default_value, shift.inputs[2].default_value = (0.5, 0.5, 0.5), (0.5, 0.5, 0.5)
    tree.links.new(shift.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.02)


def test_uv_tangents_of_n_gons_fall_back_with_a_warning():
    """Blender's MikkTSpace refuses n-gons: a cylinder's caps take each triangle's own UV tangent, said once."""
    from cudapt.blender import export
    scene, tree, emission = _emission_plane()
    bpy.data.objects.remove(bpy.data.objects["Plane"])
    bpy.ops.mesh.primitive_cylinder_add(vertices=8)
    bpy.context.active_object.data.materials.append(bpy.data.materials["nodes"])
    node = tree.nodes.new("ShaderNodeTangent")
    node.direction_type = "UV_MAP"
    tree.links.new(node.outputs["Tangent"], emission.inputs["Color"])
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 16, 16)
    assert any("n-gons take each triangle's own UV tangent" in w for w in exported.warnings)
    (mesh,) = [m for m in exported.description.meshes if m.name == "Cylinder"]
    (tangents,) = mesh.attributes.values()
    assert np.all(np.isfinite(tangents)) and np.abs(tangents[..., :3]).sum(axis=-1).min() > 0.0


@pytest.mark.parametrize("transmission", [0.0, 1.0])
def test_thin_film_is_exported_to_the_principled_closure(transmission):
    """The film reaches the program's Principled closure, transmissive or not, without a warning."""
    from cudapt.blender import export
    scene = blender_scenes._reset()
    inputs = {"Thin Film Thickness": 420.0, "Thin Film IOR": 1.4, "Transmission Weight": transmission}
    blender_scenes._add("plane", "Plane", blender_scenes._material("film", "BSDF_PRINCIPLED", inputs))
    blender_scenes._camera(scene, (0, -4, 2))
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 16, 16)
    (material,) = [m for m in exported.description.materials if m.name == "film"]
    (principled,) = [i for i in material.program.instructions if i.op == "principled"]
    assert [v[0] for v in principled.inputs[12:14]] == pytest.approx([420.0, 1.4])
    assert not exported.warnings


@pytest.mark.parametrize("method", ["RANDOM_WALK", "RANDOM_WALK_SKIN", "BURLEY"])
def test_subsurface_is_exported_with_its_method(method):
    """Principled's Subsurface Weight, Radius, Scale, IOR and Anisotropy reach its closure with the method
    (Christensen-Burley drawn as Random Walk, named in a warning), and the Subsurface Scattering node
    becomes the subsurface closure; such a material keeps its program (the plain models have no walk)."""
    from cudapt.blender import export
    scene = blender_scenes._reset()
    principled = blender_scenes._material("skin", "BSDF_PRINCIPLED")
    node = principled.node_tree.nodes["Principled BSDF"]
    node.subsurface_method = method
    for name, value in {"Subsurface Weight": 0.7, "Subsurface Radius": (0.9, 0.3, 0.2), "Subsurface Scale": 0.3,
                        "Subsurface Anisotropy": 0.4, "Subsurface IOR": 1.3}.items():
        if name in node.inputs:  # (IOR only for the skin method, anisotropy not for Christensen-Burley)
            node.inputs[name].default_value = value
    blender_scenes._add("plane", "Plane", principled)
    wax = blender_scenes._material("wax", "SUBSURFACE_SCATTERING", {"Color": (0.9, 0.8, 0.5, 1), "Scale": 0.2})
    wax.node_tree.nodes["Subsurface Scattering"].falloff = method
    blender_scenes._add("uv_sphere", "Ball", wax, location=(0, 0, 1))
    blender_scenes._camera(scene, (0, -4, 2))
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 16, 16)
    materials = {m.name: m for m in exported.description.materials}
    (closure,) = [i for i in materials["skin"].program.instructions if i.op == "principled"]
    expected = [0.7, (0.9, 0.3, 0.2), 0.3, 1.3 if method == "RANDOM_WALK_SKIN" else 1.4, 0.0 if method == "BURLEY" else 0.4]
    for value, want in zip(closure.inputs[14:], expected):
        want = np.atleast_1d(want)
        assert value[:len(want)] == pytest.approx(want)
    drawn = "RANDOM_WALK" if method == "BURLEY" else method
    assert closure.mode == drawn
    (walk,) = [i for i in materials["wax"].program.instructions if i.op == "subsurface"]
    assert walk.mode == drawn and walk.inputs[2][0] == pytest.approx(0.2)
    burley = [w for w in exported.warnings if "Christensen-Burley" in w]
    assert len(burley) == (2 if method == "BURLEY" else 0) and not [w for w in exported.warnings if "not modelled" in w]


@pytest.mark.parametrize("node_type", ["ShaderNodeFresnel", "ShaderNodeLayerWeight"])
def test_facing_nodes_match_cycles_on_a_sphere(tmp_path, node_type):
    scene, tree, emission = _emission_plane()
    bpy.data.objects.remove(bpy.data.objects["Plane"])
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=64, ring_count=32)
    sphere = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    sphere.data.materials.append(bpy.data.materials["nodes"])
    node = tree.nodes.new(node_type)
    if node_type == "ShaderNodeFresnel":
        node.inputs["IOR"].default_value = 1.8
        colour = node.outputs["Fac"]
    else:
        node.inputs["Blend"].default_value = 0.3
        combine = tree.nodes.new("ShaderNodeCombineXYZ")
        tree.links.new(node.outputs["Fresnel"], combine.inputs["X"])
        tree.links.new(node.outputs["Facing"], combine.inputs["Y"])
        colour = combine.outputs[0]
    tree.links.new(colour, emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.02)


def test_groups_reroutes_and_muted_nodes_follow_blender(tmp_path):
    """A node group (with a nested Reroute) and a muted Math node: flattened and passed through."""
    scene, tree, emission = _emission_plane()
    group = bpy.data.node_groups.new("tint", "ShaderNodeTree")
    group.interface.new_socket("Color", in_out="INPUT", socket_type="NodeSocketColor")
    group.interface.new_socket("Color", in_out="OUTPUT", socket_type="NodeSocketColor")
    gin, gout = group.nodes.new("NodeGroupInput"), group.nodes.new("NodeGroupOutput")
    mix = group.nodes.new("ShaderNodeMix")
    mix.data_type, mix.blend_type = "RGBA", "MULTIPLY"
    _by_id(mix.inputs, "Factor_Float").default_value = 1.0
    _by_id(mix.inputs, "B_Color").default_value = (1.0, 0.5, 0.25, 1.0)
    reroute = group.nodes.new("NodeReroute")
    group.links.new(gin.outputs[0], reroute.inputs[0])
    group.links.new(reroute.outputs[0], _by_id(mix.inputs, "A_Color"))
    group.links.new(_by_id(mix.outputs, "Result_Color"), gout.inputs[0])
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    coords = tree.nodes.new("ShaderNodeTexCoord")
    muted = tree.nodes.new("ShaderNodeVectorMath")
    muted.operation, muted.mute = "NORMALIZE", True
    tree.links.new(coords.outputs["Generated"], muted.inputs[0])
    tree.links.new(muted.outputs[0], node.inputs[0])
    tree.links.new(node.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene)


# --- lit scenes: shaders mixed and added, as real materials do --------------------------------------

def _lit_checker_floor(scene):
    """A checker floor (Principled base colour from a Checker Texture) under a point, a spot and an area
    lamp: the first scene of the issue."""
    floor = bpy.data.objects["Floor"]
    mat = bpy.data.materials.new("checker floor")
    mat.use_nodes = True
    tree = mat.node_tree
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 6.0
    checker.inputs["Color1"].default_value = (0.8, 0.75, 0.7, 1)
    checker.inputs["Color2"].default_value = (0.05, 0.05, 0.06, 1)
    tree.links.new(checker.outputs["Color"], tree.nodes["Principled BSDF"].inputs["Base Color"])
    floor.data.materials.clear()
    floor.data.materials.append(mat)
    for kind, location, energy in (("POINT", (1.5, -1.0, 3.0), 300.0), ("SPOT", (-1.5, -1.5, 3.0), 500.0),
                                   ("AREA", (0.0, 1.5, 2.5), 200.0)):
        lamp = bpy.data.objects.new(kind, bpy.data.lights.new(kind, kind))
        lamp.data.energy, lamp.location = energy, location
        scene.collection.objects.link(lamp)
    return scene


def _mix_and_add(scene):
    """The ball: a Mix Shader of Diffuse and rough Glossy by a Layer Weight, plus an Emission through an
    Add Shader; both halves matter (the old export kept the heavier one)."""
    ball = bpy.data.objects["Ball"]
    ball.data.materials.clear()
    ball.data.materials.append(blender_scenes.layered_material())
    return scene


def _two_outputs(scene):
    """The floor's material has an EEVEE output (active, Principled) and a Cycles one (Diffuse)."""
    floor = bpy.data.objects["Floor"]
    mat = floor.active_material
    tree = mat.node_tree
    eevee = tree.nodes["Material Output"]
    eevee.target = "EEVEE"
    cycles_output = tree.nodes.new("ShaderNodeOutputMaterial")
    cycles_output.target = "CYCLES"
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (0.8, 0.2, 0.2, 1)
    tree.links.new(diffuse.outputs[0], cycles_output.inputs["Surface"])
    eevee.is_active_output = True
    return scene


def _alpha_cards(scene):
    """The ball's Principled Alpha from a checker: half of it lets the world through."""
    ball = bpy.data.objects["Ball"]
    mat = bpy.data.materials.new("cutout")
    mat.use_nodes = True
    tree = mat.node_tree
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 4.0
    checker.inputs["Color1"].default_value, checker.inputs["Color2"].default_value = (1, 1, 1, 1), (0, 0, 0, 1)
    tree.links.new(checker.outputs["Fac"], tree.nodes["Principled BSDF"].inputs["Alpha"])
    ball.data.materials.clear()
    ball.data.materials.append(mat)
    return scene


@pytest.mark.parametrize("build", [_lit_checker_floor, _mix_and_add, _two_outputs, _alpha_cards, None],
                         ids=["checker_floor_three_lamps", "mix_and_add_shaders", "cycles_output_of_two",
                              "principled_alpha", "showcase"])
def test_lit_node_scenes_match_cycles(tmp_path, build):
    """The showcase is scenes/nodes.json's (blender_scenes.shader_nodes)."""
    _assert_lit_matches_cycles(tmp_path, build(blender_scenes.world_lit()) if build else blender_scenes.shader_nodes())


def _assert_lit_matches_cycles(tmp_path, scene, blocks_within=0.9):
    """The issue's measure: mean within 2% of Cycles' and 90% (blocks_within) of the 8x8 blocks within 10%."""
    scene.render.resolution_x, scene.render.resolution_y = 48, 32
    cycles_settings(scene, 128)
    reference = render_to_array(tmp_path, scene, engine="CYCLES", name="cycles")[..., :3]
    scene.cudapt.samples, scene.cudapt.device = 128, "CPU"
    ours = render_to_array(tmp_path, scene, name="cudapt")[..., :3]
    ratio = ours.mean() / reference.mean()
    blocks = lambda a: a.reshape(4, 8, 6, 8, 3).mean(axis=(1, 3, 4))
    close = np.abs(blocks(ours) / np.maximum(blocks(reference), 1e-4) - 1) < 0.1
    print(f"cudapt / Cycles mean {ratio:.4f}; blocks within 10%: {close.mean():.2f}")
    assert abs(ratio - 1) < 0.02
    assert close.mean() >= blocks_within


def test_procedural_world_matches_cycles(tmp_path):
    """A world whose Background colour is a Color Ramp over a Gradient of the direction, plus a checker
    of the direction mixed in: baked by the core and importance-sampled, lighting the ball and floor."""
    scene = blender_scenes.world_lit()
    tree = scene.world.node_tree
    background = tree.nodes["Background"]
    coords, separate, ramp, checker, mix = (tree.nodes.new(t) for t in (
        "ShaderNodeTexCoord", "ShaderNodeSeparateXYZ", "ShaderNodeValToRGB", "ShaderNodeTexChecker", "ShaderNodeMix"))
    ramp.color_ramp.elements[0].color = (0.05, 0.04, 0.03, 1)
    ramp.color_ramp.elements[1].color = (0.3, 0.5, 1.2, 1)
    ramp.color_ramp.elements[0].position = 0.45
    checker.inputs["Scale"].default_value = 3.0
    mix.data_type, mix.blend_type = "RGBA", "MULTIPLY"
    _by_id(mix.inputs, "Factor_Float").default_value = 0.5
    tree.links.new(coords.outputs["Generated"], separate.inputs[0])
    tree.links.new(separate.outputs["Z"], ramp.inputs["Fac"])  # Generated is the direction: z in [-1, 1]
    tree.links.new(coords.outputs["Generated"], checker.inputs["Vector"])
    tree.links.new(ramp.outputs["Color"], _by_id(mix.inputs, "A_Color"))
    tree.links.new(checker.outputs["Color"], _by_id(mix.inputs, "B_Color"))
    tree.links.new(_by_id(mix.outputs, "Result_Color"), background.inputs["Color"])
    background.inputs["Strength"].default_value = 1.5
    _assert_lit_matches_cycles(tmp_path, scene)


@pytest.mark.parametrize("dimensions, noise_type, normalize, distortion", [
    ("3D", "FBM", True, 0.0), ("3D", "FBM", False, 1.5), ("2D", "FBM", True, 0.0), ("1D", "FBM", True, 0.3),
    ("4D", "FBM", True, 0.0), ("3D", "MULTIFRACTAL", False, 0.0), ("3D", "RIDGED_MULTIFRACTAL", False, 0.0),
    ("3D", "HYBRID_MULTIFRACTAL", False, 0.0), ("3D", "HETERO_TERRAIN", False, 0.0)])
def test_noise_texture_matches_cycles(tmp_path, dimensions, noise_type, normalize, distortion):
    """Blender's Perlin noise: the same hash and lattice, so the same pattern, for every dimension and
    fractal type; the Color output's channels are offset noises."""
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new("ShaderNodeTexNoise")
    node.noise_dimensions, node.noise_type, node.normalize = dimensions, noise_type, normalize
    node.inputs["Scale"].default_value, node.inputs["Detail"].default_value = 3.5, 3.7
    node.inputs["Roughness"].default_value, node.inputs["Distortion"].default_value = 0.6, distortion
    _by_id(node.inputs, "W").default_value = 0.37
    if dimensions == "1D":  # W from the position, so that it varies
        x, _ = _sweep(tree, 0.0, 3.0)
        tree.links.new(x, _by_id(node.inputs, "W"))
    # Signed fractal sums shown as 0.5 + 0.2 x: cudapt emits no negative light, Cycles does.
    fac, colour = tree.nodes.new("ShaderNodeMath"), tree.nodes.new("ShaderNodeVectorMath")
    fac.operation = colour.operation = "MULTIPLY_ADD"
    fac.inputs[1].default_value, fac.inputs[2].default_value = 0.2, 0.5
    colour.inputs[1].default_value, colour.inputs[2].default_value = (0.2, 0.2, 0.2), (0.5, 0.5, 0.5)
    tree.links.new(node.outputs["Fac"], fac.inputs[0])
    tree.links.new(node.outputs["Color"], colour.inputs[0])
    mix = tree.nodes.new("ShaderNodeMix")
    mix.data_type = "RGBA"
    _by_id(mix.inputs, "Factor_Float").default_value = 0.5
    tree.links.new(fac.outputs[0], _by_id(mix.inputs, "A_Color"))
    tree.links.new(colour.outputs[0], _by_id(mix.inputs, "B_Color"))
    tree.links.new(_by_id(mix.outputs, "Result_Color"), emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.01)


@pytest.mark.parametrize("dimensions", ["1D", "2D", "3D", "4D"])
def test_white_noise_matches_cycles(tmp_path, dimensions):
    scene, tree, emission = _emission_plane()
    coords, snap, node = (tree.nodes.new(t) for t in ("ShaderNodeTexCoord", "ShaderNodeVectorMath",
                                                       "ShaderNodeTexWhiteNoise"))
    snap.operation = "SNAP"  # cells of 1/6: the hash of one point per cell, as far from rounding as can be
    snap.inputs[1].default_value = (1 / 6, 1 / 6, 0.3)  # Generated z is 0.5 on the plane: not a multiple
    tree.links.new(coords.outputs["Generated"], snap.inputs[0])
    node.noise_dimensions = dimensions
    tree.links.new(snap.outputs[0], _by_id(node.inputs, "Vector"))
    separate = tree.nodes.new("ShaderNodeSeparateXYZ")
    tree.links.new(snap.outputs[0], separate.inputs[0])
    tree.links.new(separate.outputs["X"], _by_id(node.inputs, "W"))
    mix = tree.nodes.new("ShaderNodeMix")
    mix.data_type = "RGBA"
    _by_id(mix.inputs, "Factor_Float").default_value = 0.5
    tree.links.new(node.outputs["Value"], _by_id(mix.inputs, "A_Color"))
    tree.links.new(node.outputs["Color"], _by_id(mix.inputs, "B_Color"))
    tree.links.new(_by_id(mix.outputs, "Result_Color"), emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.01)


@pytest.mark.parametrize("height, invert", [("noise", False), ("checker_ramp", True), ("image", False)])
def test_bump_matches_cycles(tmp_path, height, invert):
    """A glossy-and-diffuse sphere whose normal a Bump bends by a Noise Texture, a smoothed checker or an
    image through Mapping: the height is evaluated at the point and two neighbours, as Cycles does."""
    scene = blender_scenes.world_lit()
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.data.energy, lamp.location = 500.0, (2.0, -2.5, 3.5)
    scene.collection.objects.link(lamp)
    ball = bpy.data.objects["Ball"]
    bpy.context.view_layer.objects.active = ball
    bpy.ops.object.shade_smooth()
    mat, tree = blender_scenes._bare_material("bumpy")
    diffuse, glossy, bump = (tree.nodes.new(t) for t in ("ShaderNodeBsdfDiffuse", "ShaderNodeBsdfGlossy",
                                                           "ShaderNodeBump"))
    diffuse.inputs["Color"].default_value = (0.7, 0.3, 0.2, 1)
    glossy.inputs["Roughness"].default_value = 0.2
    bump.invert, bump.inputs["Strength"].default_value, bump.inputs["Distance"].default_value = invert, 0.8, 0.3
    if height == "noise":
        source = tree.nodes.new("ShaderNodeTexNoise")
        source.inputs["Scale"].default_value = 4.0
        out = source.outputs["Fac"]
    elif height == "checker_ramp":
        source, ramp = tree.nodes.new("ShaderNodeTexChecker"), tree.nodes.new("ShaderNodeTexGradient")
        source.inputs["Scale"].default_value = 3.0
        mix = tree.nodes.new("ShaderNodeMath")
        tree.links.new(source.outputs["Fac"], mix.inputs[0])
        tree.links.new(ramp.outputs["Fac"], mix.inputs[1])
        out = mix.outputs[0]
    else:
        source, mapping, coords = (tree.nodes.new(t) for t in ("ShaderNodeTexImage", "ShaderNodeMapping",
                                                                "ShaderNodeTexCoord"))
        source.image = bpy.data.images.new("heights", 16, 16, float_buffer=True)
        rows = np.sin(np.arange(16) / 2.5)[:, None] * np.cos(np.arange(16) / 1.7)[None, :]
        source.image.pixels.foreach_set(np.repeat(0.5 + 0.5 * rows.ravel(), 4).astype(np.float32))
        mapping.inputs["Scale"].default_value = (3.0, 2.0, 1.0)
        tree.links.new(coords.outputs["UV"], mapping.inputs["Vector"])
        tree.links.new(mapping.outputs["Vector"], source.inputs["Vector"])
        out = source.outputs["Color"]
    tree.links.new(out, bump.inputs["Height"])
    for shader in (diffuse, glossy):
        tree.links.new(bump.outputs["Normal"], shader.inputs["Normal"])
    mix = blender_scenes._mix_shaders(tree, diffuse, glossy)
    mix.inputs["Fac"].default_value = 0.3
    tree.links.new(mix.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    ball.data.materials[0] = mat
    # Every block: the ball without its bump is within 10% of Cycles' in all but two of them.
    _assert_lit_matches_cycles(tmp_path, scene, blocks_within=1.0)


@pytest.mark.parametrize("rotation_type, invert", [("AXIS_ANGLE", False), ("X_AXIS", True), ("Z_AXIS", False),
                                                   ("EULER_XYZ", True)])
def test_vector_rotate_matches_cycles(tmp_path, rotation_type, invert):
    scene, tree, emission = _emission_plane()
    coords, node = tree.nodes.new("ShaderNodeTexCoord"), tree.nodes.new("ShaderNodeVectorRotate")
    node.rotation_type, node.invert = rotation_type, invert
    node.inputs["Center"].default_value = (0.5, 0.4, 0.2)
    _by_id(node.inputs, "Axis").default_value = (0.3, -0.6, 0.8)
    _by_id(node.inputs, "Angle").default_value = 0.9
    _by_id(node.inputs, "Rotation").default_value = (0.4, -0.3, 0.7)
    tree.links.new(coords.outputs["Generated"], node.inputs["Vector"])
    shift = tree.nodes.new("ShaderNodeVectorMath")
    shift.operation = "MULTIPLY_ADD"  # signed results stay visible
    tree.links.new(node.outputs[0], shift.inputs[0])
    shift.inputs[1].default_value, shift.inputs[2].default_value = (0.3, 0.3, 0.3), (0.5, 0.5, 0.5)
    tree.links.new(shift.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("dimensions, feature, metric, detail", [
    ("3D", "F1", "EUCLIDEAN", 0.0), ("3D", "F2", "MANHATTAN", 0.0), ("3D", "SMOOTH_F1", "EUCLIDEAN", 0.0),
    ("3D", "DISTANCE_TO_EDGE", "EUCLIDEAN", 0.0), ("3D", "N_SPHERE_RADIUS", "EUCLIDEAN", 0.0),
    ("3D", "F1", "CHEBYCHEV", 2.5), ("3D", "F1", "MINKOWSKI", 0.0), ("2D", "F1", "EUCLIDEAN", 1.5),
    ("2D", "DISTANCE_TO_EDGE", "EUCLIDEAN", 2.0), ("2D", "F2", "EUCLIDEAN", 0.0)])
def test_voronoi_matches_cycles(tmp_path, dimensions, feature, metric, detail):
    """The same cells as Cycles (Blender's PCG hash of the cell), every feature, metric and octaves:
    Distance (or Radius) in red, the cell Colour's green and the Position's blue."""
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new("ShaderNodeTexVoronoi")
    node.voronoi_dimensions, node.feature, node.distance, node.normalize = dimensions, feature, metric, detail > 0
    for name, value in (("Scale", 4.0), ("Detail", detail), ("Smoothness", 0.6), ("Exponent", 1.5),
                        ("Randomness", 0.9)):
        _by_id(node.inputs, name).default_value = value  # sockets the mode hides too
    combine, separate_color, separate_position = (tree.nodes.new(t) for t in (
        "ShaderNodeCombineXYZ", "ShaderNodeSeparateColor", "ShaderNodeSeparateXYZ"))
    distance = node.outputs["Radius" if feature == "N_SPHERE_RADIUS" else "Distance"]
    tree.links.new(distance, combine.inputs["X"])
    if feature not in ("DISTANCE_TO_EDGE", "N_SPHERE_RADIUS"):
        tree.links.new(node.outputs["Color"], separate_color.inputs[0])
        tree.links.new(separate_color.outputs["Green"], combine.inputs["Y"])
        fraction = tree.nodes.new("ShaderNodeMath")
        fraction.operation = "FRACT"
        tree.links.new(node.outputs["Position"], separate_position.inputs[0])
        tree.links.new(separate_position.outputs["X"], fraction.inputs[0])
        tree.links.new(fraction.outputs[0], combine.inputs["Z"])
    tree.links.new(combine.outputs[0], emission.inputs["Color"])
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(reference) > 0.05
    # Pixels on a cell border may fall on either side in float arithmetic: all but a few agree.
    wrong = np.abs(ours - reference).max(axis=-1) > 0.01
    assert wrong.mean() < 0.02, f"{wrong.mean():.3f} of the pixels differ"


@pytest.mark.parametrize("vector_type", ["POINT", "VECTOR", "NORMAL"])
@pytest.mark.parametrize("spaces", [("WORLD", "OBJECT"), ("OBJECT", "CAMERA"), ("CAMERA", "WORLD")])
def test_vector_transform_matches_cycles(tmp_path, vector_type, spaces):
    scene, tree, emission = _emission_plane()
    plane = bpy.data.objects["Plane"]
    plane.location, plane.rotation_euler, plane.scale = (0.1, -0.2, 0.3), (0.2, -0.1, 0.4), (1.2, 0.8, 1.0)
    coords, node, shift = (tree.nodes.new(t) for t in ("ShaderNodeTexCoord", "ShaderNodeVectorTransform",
                                                        "ShaderNodeVectorMath"))
    node.vector_type, (node.convert_from, node.convert_to) = vector_type, spaces
    tree.links.new(coords.outputs["Object"], node.inputs[0])
    shift.operation = "MULTIPLY_ADD"
    tree.links.new(node.outputs[0], shift.inputs[0])
    shift.inputs[1].default_value, shift.inputs[2].default_value = (0.2, 0.2, 0.2), (0.5, 0.5, 0.5)
    tree.links.new(shift.outputs[0], emission.inputs["Color"])
    _compare(tmp_path, scene, atol=0.015, min_spread=0.0)


@pytest.mark.parametrize("interpolation", ["LINEAR", "STEPPED", "SMOOTHERSTEP"])
def test_map_range_on_vectors_matches_cycles(tmp_path, interpolation):
    scene, tree, emission = _emission_plane()
    coords, node = tree.nodes.new("ShaderNodeTexCoord"), tree.nodes.new("ShaderNodeMapRange")
    node.data_type, node.interpolation_type, node.clamp = "FLOAT_VECTOR", interpolation, True
    for name, value in (("From_Min_FLOAT3", (0.2, 0.1, 0.0)), ("From_Max_FLOAT3", (0.9, 0.7, 1.0)),
                        ("To_Min_FLOAT3", (0.1, 0.9, 0.3)), ("To_Max_FLOAT3", (0.8, 0.2, 0.6)),
                        ("Steps_FLOAT3", (3.0, 5.0, 2.0))):
        _by_id(node.inputs, name).default_value = value
    tree.links.new(coords.outputs["Generated"], _by_id(node.inputs, "Vector"))
    tree.links.new(_by_id(node.outputs, "Vector"), emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("wave_type, direction, profile, distortion", [
    ("BANDS", "X", "SIN", 0.0), ("BANDS", "DIAGONAL", "SAW", 2.0), ("RINGS", "SPHERICAL", "TRI", 0.0),
    ("RINGS", "Z", "SIN", 1.5)])
def test_wave_texture_matches_cycles(tmp_path, wave_type, direction, profile, distortion):
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new("ShaderNodeTexWave")
    node.wave_type, node.wave_profile = wave_type, profile
    if wave_type == "BANDS":
        node.bands_direction = direction
    else:
        node.rings_direction = direction
    node.inputs["Scale"].default_value, node.inputs["Distortion"].default_value = 0.7, distortion
    node.inputs["Detail"].default_value, node.inputs["Phase Offset"].default_value = 2.5, 0.4
    tree.links.new(node.outputs["Color"], emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("depth", [0, 2, 5, 10])
def test_magic_texture_matches_cycles(tmp_path, depth):
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new("ShaderNodeTexMagic")
    node.turbulence_depth = depth
    node.inputs["Scale"].default_value, node.inputs["Distortion"].default_value = 1.3, 1.7
    tree.links.new(node.outputs["Color"], emission.inputs["Color"])
    _compare(tmp_path, scene)


@pytest.mark.parametrize("mortar_smooth, squash", [(0.0, 1.0), (0.4, 1.0), (0.0, 0.6)])
def test_brick_texture_matches_cycles(tmp_path, mortar_smooth, squash):
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new("ShaderNodeTexBrick")
    node.offset, node.offset_frequency, node.squash, node.squash_frequency = 0.4, 2, squash, 3
    node.inputs["Scale"].default_value, node.inputs["Mortar Smooth"].default_value = 3.0, mortar_smooth
    node.inputs["Bias"].default_value = 0.2
    node.inputs["Color1"].default_value, node.inputs["Color2"].default_value = (0.8, 0.3, 0.1, 1), (0.2, 0.5, 0.9, 1)
    tree.links.new(node.outputs["Color"], emission.inputs["Color"])
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(reference) > 0.05
    wrong = np.abs(ours - reference).max(axis=-1) > 0.01  # a brick edge may fall either side of a pixel centre
    assert wrong.mean() < 0.02, f"{wrong.mean():.3f} of the pixels differ"


@pytest.mark.parametrize("output", ["Is Camera Ray", "Is Glossy Ray", "Is Singular Ray", "Is Transmission Ray",
                                    "Ray Depth"])
def test_light_path_outputs_match_cycles(tmp_path, output):
    """The ball emits only to the rays the output picks (Mix of black and orange Emission by it), seen
    directly, in a mirror and through glass: each ray kind Cycles tells apart lights what it lights
    there. (Is Diffuse / Reflection Ray measure 1.11: Cycles' light sampling evaluates such an emitter
    with the flags of the vertex that samples it, cudapt's BSDF rays alone find it; not modelled.)
    The scene is dark and noisy at this sample count: 70% of the blocks within 10%."""
    scene = blender_scenes.emitter_glass_mirror()
    bpy.data.objects["Mirror"].active_material.node_tree.nodes["Glossy BSDF"].inputs["Roughness"].default_value = 0.0
    mat, tree = blender_scenes._bare_material("picky")
    path, emission, black = (tree.nodes.new(t) for t in ("ShaderNodeLightPath", "ShaderNodeEmission",
                                                          "ShaderNodeEmission"))
    emission.inputs["Color"].default_value, emission.inputs["Strength"].default_value = (1.0, 0.5, 0.2, 1), 4.0
    black.inputs["Strength"].default_value = 0.0
    mix = blender_scenes._mix_shaders(tree, black, emission, path.outputs[output])
    tree.links.new(mix.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    blender_scenes._add("uv_sphere", "Picky", mat, radius=0.4, location=(0.2, -1.2, 0.4))
    _assert_lit_matches_cycles(tmp_path, scene, blocks_within=0.7)


def test_object_info_matches_cycles(tmp_path):
    """Three copies of a plane with their own viewport colour, pass index and place: the emission shows
    Object Info's Color, Random, Object Index and Location, as Cycles reads them."""
    scene, tree, emission = _emission_plane()
    plane = bpy.data.objects["Plane"]
    plane.scale = (0.2, 0.2, 1.0)  # 0.4 wide, 0.5 apart: no two overlap
    info, combine, mix = (tree.nodes.new(t) for t in ("ShaderNodeObjectInfo", "ShaderNodeCombineXYZ", "ShaderNodeMix"))
    index = tree.nodes.new("ShaderNodeMath")
    index.operation, index.inputs[1].default_value = "MULTIPLY", 0.1
    tree.links.new(info.outputs["Object Index"], index.inputs[0])
    tree.links.new(info.outputs["Random"], combine.inputs["X"])
    tree.links.new(index.outputs[0], combine.inputs["Y"])
    separate, shift = tree.nodes.new("ShaderNodeSeparateXYZ"), tree.nodes.new("ShaderNodeMath")
    tree.links.new(info.outputs["Location"], separate.inputs[0])
    shift.inputs[1].default_value = 0.6  # locations from -0.5: no negative light
    tree.links.new(separate.outputs["X"], shift.inputs[0])
    tree.links.new(shift.outputs[0], combine.inputs["Z"])
    mix.data_type = "RGBA"
    _by_id(mix.inputs, "Factor_Float").default_value = 0.5
    tree.links.new(info.outputs["Color"], _by_id(mix.inputs, "A_Color"))
    tree.links.new(combine.outputs[0], _by_id(mix.inputs, "B_Color"))
    tree.links.new(_by_id(mix.outputs, "Result_Color"), emission.inputs["Color"])
    for k, (x, color) in enumerate([(-0.5, (0.9, 0.2, 0.1, 1)), (0.0, (0.1, 0.8, 0.3, 1)), (0.5, (0.2, 0.3, 0.9, 1))]):
        copy = plane.copy() if k else plane
        if k:
            scene.collection.objects.link(copy)
        copy.location, copy.color, copy.pass_index = (x, 0.0, 0.0), color, k + 2
    _compare(tmp_path, scene, atol=0.01)


def test_material_index_matches_cycles(tmp_path):
    """Object Info's Material Index is the material's pass index (Material > Settings)."""
    scene, tree, emission = _emission_plane()
    info, scale, gradient = (tree.nodes.new(t) for t in ("ShaderNodeObjectInfo", "ShaderNodeMath",
                                                         "ShaderNodeTexGradient"))
    scale.operation = "MULTIPLY"
    tree.links.new(info.outputs["Material Index"], scale.inputs[0])
    tree.links.new(gradient.outputs["Fac"], scale.inputs[1])  # a ramp, so the picture is not flat
    tree.links.new(scale.outputs[0], emission.inputs["Strength"])
    bpy.data.materials["nodes"].pass_index = 3
    _compare(tmp_path, scene, atol=0.01)


def _pattern_image(n=16, seed=3):
    image = bpy.data.images.new("pattern", n, n, float_buffer=True)
    image.pixels.foreach_set(np.random.default_rng(seed).uniform(0.05, 0.95, n * n * 4).astype(np.float32))
    return image


def _image_at_object_coordinates(tree, emission, rotation=(0.0, 0.0, 0.0)):
    """An Image Texture of a random pattern at the object's coordinates squeezed into [0, 1]^3 (turned by
    rotation first), feeding the emission; returns the texture node."""
    tex, mapping, coords = (tree.nodes.new(t) for t in ("ShaderNodeTexImage", "ShaderNodeMapping", "ShaderNodeTexCoord"))
    tex.image = _pattern_image()
    mapping.inputs["Rotation"].default_value = rotation
    mapping.inputs["Scale"].default_value = (0.5, 0.5, 0.5)
    mapping.inputs["Location"].default_value = (0.5, 0.5, 0.5)
    tree.links.new(coords.outputs["Object"], mapping.inputs["Vector"])
    tree.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    tree.links.new(tex.outputs["Color"], emission.inputs["Color"])
    return tex


@pytest.mark.parametrize("projection", ["SPHERE", "TUBE"])
def test_image_sphere_and_tube_projections_match_cycles(tmp_path, projection):
    scene, tree, emission = _emission_plane()
    tex = _image_at_object_coordinates(tree, emission, rotation=(0.7, 0.4, 0.2))  # the plane's z varies
    tex.projection = projection
    _compare(tmp_path, scene, atol=0.02)


@pytest.mark.parametrize("blend", [0.0, 0.3])
def test_image_box_projection_matches_cycles(tmp_path, blend):
    """A smooth ball seen from above: its normals pick and blend the box's three projections."""
    scene, tree, emission = _emission_plane()
    plane = bpy.data.objects["Plane"]
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.85, segments=64, ring_count=32)
    ball = bpy.context.active_object
    ball.data.materials.append(plane.data.materials[0])
    ball.data.shade_smooth()
    bpy.data.objects.remove(plane)
    tex = _image_at_object_coordinates(tree, emission)
    tex.projection, tex.projection_blend = "BOX", blend
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(reference) > 0.3
    off = np.abs(ours - reference).max(axis=-1) > 0.01
    # Without blending a face ends at a hard edge: a pixel whose normal lies on it (within rounding) may
    # take the other face. Measured: 1 pixel of 576 at blend 0, none at 0.3 (the rest agree within 1e-5).
    assert off.sum() <= (2 if blend == 0 else 0), np.argwhere(off)


@pytest.mark.parametrize("roughness", [0.5, 1.0])
def test_rough_diffuse_matches_cycles(tmp_path, roughness):
    """The Diffuse BSDF's Roughness (Oren-Nayar with energy compensation) on the ball and the floor under
    a lamp and the world: Cycles' brightness and picture, where Lambert would be off at the rim."""
    scene = blender_scenes.world_lit()
    for name in ("clay", "floor"):
        bpy.data.materials[name].node_tree.nodes["Diffuse BSDF"].inputs["Roughness"].default_value = roughness
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.data.energy, lamp.location = 600.0, (-2.5, -3.0, 3.5)
    scene.collection.objects.link(lamp)
    _assert_lit_matches_cycles(tmp_path, scene, blocks_within=1.0)


@pytest.mark.parametrize("feature, detail", [("F1", 0.0), ("F2", 0.0), ("SMOOTH_F1", 0.0), ("DISTANCE_TO_EDGE", 0.0),
                                             ("N_SPHERE_RADIUS", 0.0), ("F1", 2.5), ("DISTANCE_TO_EDGE", 1.5)])
def test_voronoi_1d_matches_cycles(tmp_path, feature, detail):
    """1D Voronoi over W (here Generated x): Blender's float hash of the cell, its 1D edge distance, and W."""
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new("ShaderNodeTexVoronoi")
    node.voronoi_dimensions, node.feature, node.normalize = "1D", feature, detail > 0
    for name, value in (("Scale", 3.0), ("Detail", detail), ("Smoothness", 0.6), ("Randomness", 0.9)):
        _by_id(node.inputs, name).default_value = value
    coords, separate, combine, color = (tree.nodes.new(t) for t in ("ShaderNodeTexCoord", "ShaderNodeSeparateXYZ",
                                                                    "ShaderNodeCombineXYZ", "ShaderNodeSeparateColor"))
    tree.links.new(coords.outputs["Generated"], separate.inputs[0])
    tree.links.new(separate.outputs["X"], node.inputs["W"])
    tree.links.new(node.outputs["Radius" if feature == "N_SPHERE_RADIUS" else "Distance"], combine.inputs["X"])
    if feature not in ("DISTANCE_TO_EDGE", "N_SPHERE_RADIUS"):
        tree.links.new(node.outputs["Color"], color.inputs[0])
        tree.links.new(color.outputs["Green"], combine.inputs["Y"])
        tree.links.new(node.outputs["W"], combine.inputs["Z"])
    tree.links.new(combine.outputs[0], emission.inputs["Color"])
    ours, reference = _render_pair(tmp_path, scene)
    assert np.ptp(reference) > 0.05
    wrong = np.abs(ours - reference).max(axis=-1) > 0.01
    assert wrong.mean() < 0.02, f"{wrong.mean():.3f} of the pixels differ"


@pytest.mark.parametrize("node_type, socket, constant, lo, hi", [
    ("ShaderNodeBlackbody", "Temperature", 4300.0, 1000.0, 11000.0),  # through the table in 1/T
    ("ShaderNodeWavelength", "Wavelength", 600.0, 340.0, 820.0),     # black beyond the visible ends
])
@pytest.mark.parametrize("swept", [False, True])
def test_tabulated_colour_matches_cycles(tmp_path, node_type, socket, constant, lo, hi, swept):
    """Blackbody and Wavelength colours as Cycles gives them: a constant input, and one swept from lo to hi
    across the plane."""
    scene, tree, emission = _emission_plane()
    node = tree.nodes.new(node_type)
    if not swept:
        node.inputs[socket].default_value = constant
        checker = tree.nodes.new("ShaderNodeTexChecker")  # the constant colour on a pattern, so it varies
        tree.links.new(node.outputs[0], checker.inputs["Color1"])
        tree.links.new(checker.outputs["Color"], emission.inputs["Color"])
    else:
        coords, separate, mapped = (tree.nodes.new(t) for t in ("ShaderNodeTexCoord", "ShaderNodeSeparateXYZ",
                                                                "ShaderNodeMapRange"))
        tree.links.new(coords.outputs["Generated"], separate.inputs[0])
        tree.links.new(separate.outputs["X"], mapped.inputs["Value"])
        mapped.inputs["To Min"].default_value, mapped.inputs["To Max"].default_value = lo, hi
        tree.links.new(mapped.outputs[0], node.inputs[socket])
        tree.links.new(node.outputs[0], emission.inputs["Color"])
    emission.inputs["Strength"].default_value = 0.4
    _compare(tmp_path, scene, atol=0.01)
