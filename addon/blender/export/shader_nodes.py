"""A Blender material's node tree compiled into a shader program (shader_build.py), after Blender's own
rules: the Material Output that targets Cycles (or All), node groups flattened, Reroutes followed, muted
nodes passed through their internal links, unconnected inputs as constants, Blender's implicit socket
conversions (a colour read as a float is its luminance, a vector its average). Nodes the core does not
evaluate are named once in a warning and replaced by what Blender gives an unlinked input."""
from __future__ import annotations

import numpy as np

from ... import blackbody_table, wavelength_table
from ...shader_build import ProgramBuilder, Value, constant
from ...shader_program import Table, tables
from .meshes import TANGENT_PREFIX

KINDS = {"VALUE": "float", "INT": "float", "BOOLEAN": "float", "RGBA": "color", "VECTOR": "vector",
         "ROTATION": "vector", "SHADER": "shader"}
TABLE_SIZE = 256  # entries of a baked Color Ramp or curve (as Cycles bakes them)
ZERO = constant(0.0, "float")
ONE = constant(1.0, "float")


def _socket(sockets, key):
    """A socket by position, identifier or name (the first enabled one of that name)."""
    if isinstance(key, int):
        return sockets[key]
    for s in sockets:
        if s.identifier == key:
            return s
    return next((s for s in sockets if s.name == key and s.enabled), None)


def _default(socket) -> Value:
    kind = KINDS.get(socket.type, "float")
    value = getattr(socket, "default_value", 0.0)
    return constant(tuple(value) if hasattr(value, "__len__") else float(value), kind)


class TreeCompiler:
    """Compiles one material's tree. load_image(node) -> texture index (decoded to linear as the image's
    colour space says) or None."""

    def __init__(self, where: str, warn, load_image, pass_index: int = 0):
        self.where, self.warn, self.load_image = where, warn, load_image
        self.pass_index = pass_index  # the material's, which Object Info's Material Index reads
        self.builder = ProgramBuilder()
        self._outputs: dict = {}
        self._depth = 0
        self.shift = "CENTRE"  # where the point-reading nodes read: a Bump's neighbours evaluate its height
        self._point_nodes: dict = {}

    # --- following links -------------------------------------------------------------------------
    def source(self, socket, ctx):
        """The node output feeding socket, through reroutes, groups and muted nodes: (output, ctx), or
        None where it is unconnected (its own default applies)."""
        for _ in range(256):
            links = [l for l in socket.links if l.is_valid and not l.is_muted] if socket.is_linked else []
            if not links:
                return None
            out, node = links[0].from_socket, links[0].from_node
            if node.type == "REROUTE":
                socket = node.inputs[0]
            elif node.type == "GROUP_INPUT":
                if not ctx:
                    return None
                socket, ctx = _socket(ctx[-1].inputs, out.identifier), ctx[:-1]
                if socket is None:
                    return None
            elif node.type == "GROUP":
                tree = node.node_tree
                inner = tree and next((n for n in tree.nodes if n.type == "GROUP_OUTPUT" and n.is_active_output),
                                      None)
                inner = inner or (tree and next((n for n in tree.nodes if n.type == "GROUP_OUTPUT"), None))
                socket = inner and _socket(inner.inputs, out.identifier)
                if socket is None:
                    return None
                ctx = ctx + (node,)
            elif node.mute:
                through = next((l.from_socket for l in node.internal_links if l.to_socket == out), None)
                if through is None:
                    return ("muted", out), ctx
                socket = through
            else:
                return out, ctx
        self.warn(f"{self.where}: node links loop; the input is left unconnected")
        return None

    def input(self, node, key, ctx, kind: str | None = None) -> Value:
        """The value at an input socket, converted to kind (default: the socket's own)."""
        socket = _socket(node.inputs, key)
        if socket is None:
            return ZERO
        kind = kind or KINDS.get(socket.type, "float")
        found = self.source(socket, ctx)
        value = _default(socket) if found is None else self.output(found[0], found[1])
        return self.convert(value, kind)

    def linked(self, node, key, ctx) -> bool:
        socket = _socket(node.inputs, key)
        return socket is not None and self.source(socket, ctx) is not None

    def normal(self, node, key, ctx):
        """A Normal input: None (the shading normal) unless something is connected."""
        return self.input(node, key, ctx, "vector") if self.linked(node, key, ctx) else None

    def convert(self, v: Value, kind: str) -> Value:
        if kind == v.kind or kind == "shader" or v.kind == "shader":
            return v
        if kind == "float" and v.kind == "color":
            return self.builder.emit("rgb_to_bw", [v], ["float"])[0]
        if kind == "float" and v.kind == "vector":
            third = constant((1 / 3, 1 / 3, 1 / 3), "vector")
            return self.builder.emit("vector_math", [v, third, None, None], ["vector", "float"], "DOT_PRODUCT")[1]
        return Value(kind, v.value, v.reg)  # floats are kept in every component; colour and vector alike

    def output(self, out, ctx) -> Value:
        if isinstance(out, tuple):  # an output of a muted node without an internal link
            return constant(0.0, KINDS.get(out[1].type, "float"))
        node = out.node
        key = (tuple(n.as_pointer() for n in ctx), node.as_pointer(), self.shift)
        if key not in self._outputs:
            handler = NODES.get(node.type)
            if handler is None:
                self.warn(f"{self.at(node)}: {node.bl_label} is not supported; its outputs are taken as 0")
                self._outputs[key] = {}
            else:
                self._outputs[key] = handler(self, node, ctx)
        value = self._outputs[key].get(out.identifier)
        return value if value is not None else constant(0.0, KINDS.get(out.type, "float"))

    # --- shaders ---------------------------------------------------------------------------------
    def shader(self, socket, ctx, weight: Value) -> None:
        """Emits the closures of the shader graph at socket, each scaled by weight."""
        found = self.source(socket, ctx)
        if found is None or isinstance(found[0], tuple):
            return  # nothing connected: no closure (black)
        out, ctx = found
        node = out.node
        self._depth += 1
        try:
            if self._depth > 64:
                self.warn(f"{self.where}: shader nodes nest too deeply; the rest is left out")
                return
            handler = SHADERS.get(node.type)
            if handler is None:
                self.warn(f"{self.at(node)}: shader '{node.bl_label}' is not supported; rendered as grey diffuse")
                self.builder.closure("diffuse", weight, [constant((0.8, 0.8, 0.8), "color"), None])
                return
            handler(self, node, ctx, weight)
        finally:
            self._depth -= 1

    def at(self, node) -> str:
        """Where a node's warning points: the material and the node."""
        return f"{self.where}, node '{node.name}'"

    def scale(self, weight: Value, factor: Value) -> Value:
        if factor.constant and factor.value[0] == 1.0:
            return weight
        return self.builder.emit("math", [weight, factor, None], ["float"], "MULTIPLY")[0]

    def distribution(self, node) -> tuple:
        d = getattr(node, "distribution", "MULTI_GGX")
        if d not in ("MULTI_GGX", "GGX"):
            self.warn(f"{self.at(node)}: distribution '{d}' is rendered as GGX")
        return ("multiscatter",) if d == "MULTI_GGX" else ()

    # --- texture coordinates ---------------------------------------------------------------------
    def point_node(self, op: str) -> list:
        """The outputs of tex_coord or geometry, emitted once for each point a Bump reads."""
        key = (op, self.shift)
        if key not in self._point_nodes:
            kinds = ["vector"] * 7 if op == "tex_coord" else ["vector"] * 5 + ["float"]
            self._point_nodes[key] = self.builder.emit(op, [], kinds)
        return self._point_nodes[key]

    def tex_coord(self, output: str) -> Value:
        names = ["Generated", "Normal", "UV", "Object", "Camera", "Window", "Reflection"]
        return self.point_node("tex_coord")[names.index(output)]

    def vector(self, node, ctx, default: str) -> Value:
        """A texture's Vector input, or the coordinates Blender gives it when unconnected: a Texture
        Coordinate output, or "Position" (the shading point in world space)."""
        if self.linked(node, "Vector", ctx):
            return self.input(node, "Vector", ctx, "vector")
        if default == "Position":
            return self.point_node("geometry")[0]
        return self.tex_coord(default)

    def table(self, evaluate, lo=0.0, hi=1.0) -> Table:
        xs = np.linspace(lo, hi, TABLE_SIZE)
        return Table(tuple(tuple(float(c) for c in evaluate(float(x))) for x in xs))


# --- the nodes: each returns {output identifier: Value} ----------------------------------------------

def _value(c, node, ctx):
    return {"Value": _default(node.outputs[0])}


def _rgb(c, node, ctx):
    return {"Color": _default(node.outputs[0])}


def _math(c, node, ctx):
    ins = [c.input(node, k, ctx, "float") for k in range(3)]
    flags = ("clamp_result",) if node.use_clamp else ()
    return {"Value": c.builder.emit("math", ins, ["float"], node.operation, flags)[0]}


def _vector_math(c, node, ctx):
    ins = [c.input(node, k, ctx, "vector") for k in range(3)] + [c.input(node, 3, ctx, "float")]
    if node.operation not in tables()["vector_math"]:
        c.warn(f"{c.at(node)}: operation {node.operation} is not supported; gives 0")
        return {}
    vector, value = c.builder.emit("vector_math", ins, ["vector", "float"], node.operation)
    return {"Vector": vector, "Value": value}


def _mix(c, node, ctx):
    flags = tuple(f for f, on in (("clamp_factor", node.clamp_factor),) if on)
    if node.data_type == "FLOAT":
        ins = [c.input(node, k, ctx, "float") for k in ("Factor_Float", "A_Float", "B_Float")]
        return {"Result_Float": c.builder.emit("mix_float", ins, ["float"], flags=flags)[0]}
    if node.data_type == "VECTOR":
        uniform = node.factor_mode == "UNIFORM"
        fac = c.input(node, "Factor_Float", ctx, "float") if uniform else c.input(node, "Factor_Vector", ctx, "vector")
        ins = [fac, c.input(node, "A_Vector", ctx, "vector"), c.input(node, "B_Vector", ctx, "vector")]
        flags += () if uniform else ("non_uniform",)
        return {"Result_Vector": c.builder.emit("mix_vector", ins, ["vector"], flags=flags)[0]}
    if node.data_type == "RGBA":
        ins = [c.input(node, "Factor_Float", ctx, "float"), c.input(node, "A_Color", ctx, "color"),
               c.input(node, "B_Color", ctx, "color")]
        flags += ("clamp_result",) if node.clamp_result else ()
        return {"Result_Color": c.builder.emit("mix_color", ins, ["color"], node.blend_type, flags)[0]}
    c.warn(f"{c.at(node)}: Mix of {node.data_type.lower()} values is not supported; gives 0")
    return {}


def _mix_rgb(c, node, ctx):
    ins = [c.input(node, "Fac", ctx, "float"), c.input(node, "Color1", ctx, "color"),
           c.input(node, "Color2", ctx, "color")]
    flags = ("clamp_factor",) + (("clamp_result",) if node.use_clamp else ())
    return {"Color": c.builder.emit("mix_color", ins, ["color"], node.blend_type, flags)[0]}


def _map_range(c, node, ctx):
    flags = ("clamp_result",) if node.clamp else ()
    if node.data_type == "FLOAT_VECTOR":
        ins = [c.input(node, k, ctx, "vector") for k in ("Vector", "From_Min_FLOAT3", "From_Max_FLOAT3",
                                                          "To_Min_FLOAT3", "To_Max_FLOAT3", "Steps_FLOAT3")]
        return {"Vector": c.builder.emit("map_range_vector", ins, ["vector"], node.interpolation_type, flags)[0]}
    ins = [c.input(node, k, ctx, "float") for k in ("Value", "From Min", "From Max", "To Min", "To Max", "Steps")]
    return {"Result": c.builder.emit("map_range", ins, ["float"], node.interpolation_type, flags)[0]}


def _clamp(c, node, ctx):
    ins = [c.input(node, k, ctx, "float") for k in ("Value", "Min", "Max")]
    return {"Result": c.builder.emit("clamp", ins, ["float"], node.clamp_type)[0]}


def _simple(op, inputs, output, kind):
    def handler(c, node, ctx):
        ins = [c.input(node, name, ctx, k) for name, k in inputs]
        return {output: c.builder.emit(op, ins, [kind])[0]}
    return handler


def _separate_color(c, node, ctx):
    mode = getattr(node, "mode", "RGB")
    r, g, b = c.builder.emit("separate_color", [c.input(node, "Color", ctx, "color")], ["float"] * 3, mode)
    return {"Red": r, "Green": g, "Blue": b}


def _combine_color(c, node, ctx):
    ins = [c.input(node, k, ctx, "float") for k in ("Red", "Green", "Blue")]
    return {"Color": c.builder.emit("combine_color", ins, ["color"], getattr(node, "mode", "RGB"))[0]}


def _separate_xyz(c, node, ctx):
    x, y, z = c.builder.emit("separate_xyz", [c.input(node, "Vector", ctx, "vector")], ["float"] * 3)
    return {"X": x, "Y": y, "Z": z}


def _tabulated_color(c, x, lo, hi, colors):
    """The colour of x from a table of colours evenly spaced over [lo, hi] (held at its ends), read through
    the ramp instruction; a constant x folds."""
    fraction = c.builder.emit("map_range", [x, constant(lo, "float"), constant(hi, "float"), ZERO, ONE, ZERO],
                              ["float"], "LINEAR", ("clamp_result",))[0]
    table = Table(tuple(tuple(v) + (1.0,) for v in colors))
    return c.builder.emit("ramp", [fraction, table], ["color", "float"], flags=("interpolate",))[0]


def _blackbody(c, node, ctx):
    """Blender's blackbody colour of the Temperature (constant beyond 800 K and 12000 K), tabulated in 1/T,
    where the colour changes evenly."""
    inverse = c.builder.emit("math", [ONE, c.input(node, "Temperature", ctx, "float"), None], ["float"], "DIVIDE")[0]
    return {"Color": _tabulated_color(c, inverse, 1.0 / blackbody_table.HIGH, 1.0 / blackbody_table.LOW,
                                      blackbody_table.COLORS)}


def _wavelength(c, node, ctx):
    """Cycles' colour of the Wavelength (nm), tabulated per nanometre; the table's ends are black, as Cycles
    is outside them."""
    return {"Color": _tabulated_color(c, c.input(node, "Wavelength", ctx, "float"), float(wavelength_table.LOW),
                                      float(wavelength_table.HIGH), wavelength_table.COLORS)}


def _color_ramp(c, node, ctx):
    ramp = node.color_ramp
    table = c.table(lambda x: ramp.evaluate(x))
    flags = ("interpolate",) if ramp.interpolation != "CONSTANT" else ()
    color, alpha = c.builder.emit("ramp", [c.input(node, "Fac", ctx, "float"), table], ["color", "float"],
                                  flags=flags)
    return {"Color": color, "Alpha": alpha}


def _rgb_curves(c, node, ctx):
    mapping = node.mapping
    mapping.initialize()
    lo, hi = mapping.clip_min_x if mapping.use_clip else 0.0, mapping.clip_max_x if mapping.use_clip else 1.0
    if not hi > lo:
        lo, hi = 0.0, 1.0
    curves = mapping.curves
    # Blender applies the combined curve first, then each channel's: baked together per channel.
    table = c.table(lambda x: [mapping.evaluate(curves[k], mapping.evaluate(curves[3], x)) for k in range(3)] + [1.0],
                    lo, hi)
    flags = ("extrapolate",) if mapping.extend == "EXTRAPOLATED" else ()
    ins = [c.input(node, "Fac", ctx, "float"), c.input(node, "Color", ctx, "color"), constant((lo, hi), "vector"),
           table]
    return {"Color": c.builder.emit("curves", ins, ["color"], flags=flags)[0]}


def _checker(c, node, ctx):
    ins = [c.vector(node, ctx, "Generated"), c.input(node, "Color1", ctx, "color"),
           c.input(node, "Color2", ctx, "color"), c.input(node, "Scale", ctx, "float")]
    color, fac = c.builder.emit("checker", ins, ["color", "float"])
    return {"Color": color, "Fac": fac}


def _gradient(c, node, ctx):
    color, fac = c.builder.emit("gradient", [c.vector(node, ctx, "Generated")], ["color", "float"],
                                node.gradient_type)
    return {"Color": color, "Fac": fac}


def _noise(c, node, ctx):
    ins = [c.vector(node, ctx, "Generated")] + [c.input(node, k, ctx, "float") for k in (
        "W", "Scale", "Detail", "Roughness", "Lacunarity", "Offset", "Gain", "Distortion")]
    flags = ("normalize",) if node.normalize else ()
    fac, color = c.builder.emit("noise", ins, ["float", "color"], node.noise_dimensions, flags,
                                variant=node.noise_type)
    return {"Fac": fac, "Color": color}


def _voronoi(c, node, ctx):
    if node.voronoi_dimensions not in ("1D", "2D", "3D"):
        c.warn(f"{c.at(node)}: {node.voronoi_dimensions} Voronoi is drawn as 3D")
    dimensions = node.voronoi_dimensions if node.voronoi_dimensions in ("1D", "2D", "3D") else "3D"
    ins = [c.vector(node, ctx, "Generated")] + [c.input(node, k, ctx, "float") for k in (
        "W", "Scale", "Detail", "Roughness", "Lacunarity", "Smoothness", "Exponent", "Randomness")]
    flags = ("normalize",) if node.normalize else ()
    distance, color, position, radius = c.builder.emit(
        "voronoi", ins, ["float", "color", "vector", "float"], dimensions, flags,
        variant=f"{node.feature}/{node.distance}")
    if dimensions == "1D":  # the core's Position carries W in x
        w = c.builder.emit("separate_xyz", [position], ["float", "float", "float"])[0]
        return {"Distance": distance, "Color": color, "Position": constant((0.0, 0.0, 0.0), "vector"), "Radius": radius,
                "W": w}
    return {"Distance": distance, "Color": color, "Position": position, "Radius": radius, "W": ZERO}


def _wave(c, node, ctx):
    direction = node.bands_direction if node.wave_type == "BANDS" else node.rings_direction
    ins = [c.vector(node, ctx, "Generated")] + [c.input(node, k, ctx, "float") for k in (
        "Scale", "Distortion", "Detail", "Detail Scale", "Detail Roughness", "Phase Offset")]
    color, fac = c.builder.emit("wave", ins, ["color", "float"], node.wave_profile,
                                variant=f"{node.wave_type}/{direction}")
    return {"Color": color, "Fac": fac}


def _brick(c, node, ctx):
    ins = [c.vector(node, ctx, "Generated")] + [c.input(node, k, ctx, "color") for k in ("Color1", "Color2", "Mortar")]
    ins += [c.input(node, k, ctx, "float") for k in ("Scale", "Mortar Size", "Mortar Smooth", "Bias", "Brick Width",
                                                      "Row Height")]
    ins += [constant(v, "float") for v in (node.offset, node.offset_frequency, node.squash, node.squash_frequency)]
    color, fac = c.builder.emit("brick", ins, ["color", "float"])
    return {"Color": color, "Fac": fac}


def _magic(c, node, ctx):
    ins = [c.vector(node, ctx, "Generated"), c.input(node, "Scale", ctx, "float"),
           c.input(node, "Distortion", ctx, "float")]
    color, fac = c.builder.emit("magic", ins, ["color", "float"], str(min(max(node.turbulence_depth, 0), 10)))
    return {"Color": color, "Fac": fac}


def _white_noise(c, node, ctx):
    ins = [c.vector(node, ctx, "Position"), c.input(node, "W", ctx, "float")]
    value, color = c.builder.emit("white_noise", ins, ["float", "color"], node.noise_dimensions)
    return {"Value": value, "Color": color}


def _image(c, node, ctx):
    image = node.image
    if image is None:
        c.warn(f"{c.at(node)}: the Image Texture has no image; it gives black")
        return {}
    texture = c.load_image(node)
    if texture is None:
        return {}
    if node.interpolation not in ("Linear", "Closest"):
        c.warn(f"{c.at(node)}: {node.interpolation} interpolation is drawn as linear")
    flags = ("closest",) if node.interpolation == "Closest" else ()
    vector = c.vector(node, ctx, "UV")
    if node.projection == "BOX":
        color, alpha = c.builder.emit("image_box", [vector, constant(float(node.projection_blend), "float")],
                                      ["color", "float"], flags=flags, texture=texture)
        return {"Color": color, "Alpha": alpha}
    if node.projection in ("SPHERE", "TUBE"):
        vector = c.builder.emit("image_projection", [vector], ["vector"], node.projection)[0]
    color, alpha = c.builder.emit("image", [vector], ["color", "float"], flags=flags, texture=texture)
    return {"Color": color, "Alpha": alpha}


def _environment(c, node, ctx):
    texture = c.load_image(node)
    if texture is None:
        return {}
    if node.interpolation not in ("Linear",):
        c.warn(f"{c.at(node)}: {node.interpolation} interpolation is drawn as linear")
    return {"Color": c.builder.emit("environment", [c.vector(node, ctx, "Position")], ["color"], node.projection,
                                    texture=texture)[0]}


def _tex_coord(c, node, ctx):
    if node.object is not None:
        c.warn(f"{c.at(node)}: coordinates of another object "
               f"('{node.object.name}') are taken in the shaded object's own space")
    return {name: c.tex_coord(name) for name in ("Generated", "Normal", "UV", "Object", "Camera", "Window",
                                                  "Reflection")}


def _attribute(c, name):
    """The mesh attribute called name (exported with the mesh): (Color or Vector, Fac, Alpha)."""
    return c.builder.emit("attribute", [], ["color", "float", "float"], attribute=name)


def _uv_map(c, node, ctx):
    if not node.uv_map:
        return {"UV": c.tex_coord("UV")}
    return {"UV": c.convert(_attribute(c, node.uv_map)[0], "vector")}


def _attribute_node(c, node, ctx):
    if node.attribute_type != "GEOMETRY":
        c.warn(f"{c.at(node)}: {node.attribute_type.lower()} attributes are not supported; gives 0")
        return {}
    color, fac, alpha = _attribute(c, node.attribute_name)
    return {"Color": color, "Vector": c.convert(color, "vector"), "Fac": fac, "Alpha": alpha}


def _color_attribute(c, node, ctx):
    color, _, alpha = _attribute(c, node.layer_name)  # "": the mesh's default colour attribute
    return {"Color": color, "Alpha": alpha}


def _geometry(c, node, ctx):
    names = ["Position", "Normal", "Tangent", "True Normal", "Incoming", "Backfacing"]
    outs = dict(zip(names, c.point_node("geometry")))
    for missing in ("Parametric", "Pointiness", "Random Per Island"):
        if any(l for l in node.outputs[missing].links):
            c.warn(f"{c.at(node)}: output '{missing}' is not supported; gives 0")
    return outs


def _object_info(c, node, ctx):
    location, color, alpha, index, random = c.builder.emit("object_info", [], ["vector", "color", "float", "float",
                                                                             "float"])
    return {"Location": location, "Color": color, "Alpha": alpha, "Object Index": index, "Random": random,
            "Material Index": constant(float(c.pass_index), "float")}


def _fresnel(c, node, ctx):
    ins = [c.input(node, "IOR", ctx, "float"), c.normal(node, "Normal", ctx)]
    return {"Fac": c.builder.emit("fresnel", ins, ["float"])[0]}


def _layer_weight(c, node, ctx):
    ins = [c.input(node, "Blend", ctx, "float"), c.normal(node, "Normal", ctx)]
    fresnel, facing = c.builder.emit("layer_weight", ins, ["float", "float"])
    return {"Fresnel": fresnel, "Facing": facing}


def _mapping(c, node, ctx):
    ins = [c.input(node, k, ctx, "vector") for k in ("Vector", "Location", "Rotation", "Scale")]
    return {"Vector": c.builder.emit("mapping", ins, ["vector"], node.vector_type)[0]}


def _vector_rotate(c, node, ctx):
    ins = [c.input(node, k, ctx, "vector") for k in ("Vector", "Center", "Axis")] + \
          [c.input(node, "Angle", ctx, "float"), c.input(node, "Rotation", ctx, "vector")]
    direction = "INVERSE" if node.invert else "FORWARD"
    return {"Vector": c.builder.emit("vector_rotate", ins, ["vector"], node.rotation_type, variant=direction)[0]}


def _vector_transform(c, node, ctx):
    spaces = f"{node.convert_from}/{node.convert_to}"
    return {"Vector": c.builder.emit("vector_transform", [c.input(node, "Vector", ctx, "vector")], ["vector"],
                                     node.vector_type, variant=spaces)[0]}


def _normal_map(c, node, ctx):
    space = {"BLENDER_OBJECT": "OBJECT", "BLENDER_WORLD": "WORLD"}.get(node.space, node.space)
    color = c.input(node, "Color", ctx, "color")
    if node.space in ("BLENDER_OBJECT", "BLENDER_WORLD"):  # Blender's convention: y and z flipped
        color = c.builder.emit("vector_math", [color, constant((1, -1, -1), "vector"), constant((0, 1, 1), "vector"),
                                               None], ["color", "float"], "MULTIPLY_ADD")[0]
    if node.space == "TANGENT" and node.uv_map:
        c.warn(f"{c.at(node)}: UV map '{node.uv_map}' is read as the default one")
    ins = [c.input(node, "Strength", ctx, "float"), color]
    return {"Normal": c.builder.emit("normal_map", ins, ["vector"], space)[0]}


def _tangent(c, node, ctx):
    if node.direction_type == "RADIAL":
        return {"Tangent": c.builder.emit("tangent", [], ["vector"], node.axis)[0]}
    # The UV map's MikkTSpace tangents, exported with the mesh (meshes.TANGENT_PREFIX), carried to render
    # space as a normal is and made perpendicular to the shading normal, as Cycles' Tangent node does.
    tangent = c.convert(_attribute(c, TANGENT_PREFIX + node.uv_map)[0], "vector")
    (tangent,) = c.builder.emit("vector_transform", [tangent], ["vector"], "NORMAL", variant="OBJECT/WORLD")
    normal = c.point_node("geometry")[1]
    across = c.builder.emit("vector_math", [tangent, normal, None, None], ["vector", "float"], "CROSS_PRODUCT")[0]
    across = c.builder.emit("vector_math", [across, None, None, None], ["vector", "float"], "NORMALIZE")[0]
    return {"Tangent": c.builder.emit("vector_math", [normal, across, None, None], ["vector", "float"],
                                      "CROSS_PRODUCT")[0]}


def _light_path(c, node, ctx):
    names = ["Is Camera Ray", "Is Diffuse Ray", "Is Glossy Ray", "Is Singular Ray", "Is Reflection Ray",
             "Is Transmission Ray", "Ray Length", "Ray Depth", "Diffuse Depth", "Glossy Depth", "Transmission Depth",
             "Is Shadow Ray", "Transparent Depth"]
    outs = dict(zip(names, c.builder.emit("light_path", [], ["float"] * len(names))))
    outs["Is Volume Scatter Ray"] = ZERO  # no volumes
    if any(l for l in node.outputs["Portal Depth"].links):
        c.warn(f"{c.at(node)}: output 'Portal Depth' is not supported (no ray portals); gives 0")
    return outs


def _bump(c, node, ctx):
    """The height at the point and at two neighbours a small step across the surface (bump_point moves
    the point the nodes in between read), then the bent normal."""
    normal = c.normal(node, "Normal", ctx)
    passed = {"Normal": normal if normal is not None else c.point_node("geometry")[1]}
    if not c.linked(node, "Height", ctx):
        return passed
    if c.shift != "CENTRE":  # a Bump inside a Bump's height: Cycles bends by the outer one alone too
        return passed
    width = c.input(node, "Filter Width", ctx, "float") if _socket(node.inputs, "Filter Width") else ONE
    strength, distance = c.input(node, "Strength", ctx, "float"), c.input(node, "Distance", ctx, "float")
    heights = [c.input(node, "Height", ctx, "float")]
    for point in ("X", "Y"):
        c.builder.emit("bump_point", [width], [], point)
        c.shift = point
        heights.append(c.input(node, "Height", ctx, "float"))
        c.shift = "CENTRE"
    c.builder.emit("bump_point", [width], [], "CENTRE")
    mode = "INVERTED" if node.invert else "OUTWARD"
    return {"Normal": c.builder.emit("bump", [strength, distance, width] + heights + [normal], ["vector"], mode)[0]}


NODES = {
    "VALUE": _value, "RGB": _rgb, "MATH": _math, "VECT_MATH": _vector_math, "MIX": _mix, "MIX_RGB": _mix_rgb,
    "MAP_RANGE": _map_range, "CLAMP": _clamp,
    "INVERT": _simple("invert", [("Fac", "float"), ("Color", "color")], "Color", "color"),
    "GAMMA": _simple("gamma", [("Color", "color"), ("Gamma", "float")], "Color", "color"),
    "BRIGHTCONTRAST": _simple("bright_contrast", [("Color", "color"), ("Bright", "float"), ("Contrast", "float")],
                              "Color", "color"),
    "HUE_SAT": _simple("hue_saturation", [("Hue", "float"), ("Saturation", "float"), ("Value", "float"),
                                          ("Fac", "float"), ("Color", "color")], "Color", "color"),
    "RGBTOBW": _simple("rgb_to_bw", [("Color", "color")], "Val", "float"),
    "SEPARATE_COLOR": _separate_color, "COMBINE_COLOR": _combine_color, "SEPXYZ": _separate_xyz,
    "COMBXYZ": _simple("combine_xyz", [("X", "float"), ("Y", "float"), ("Z", "float")], "Vector", "vector"),
    "VALTORGB": _color_ramp, "BLACKBODY": _blackbody, "WAVELENGTH": _wavelength, "CURVE_RGB": _rgb_curves,
    "TEX_CHECKER": _checker, "TEX_GRADIENT": _gradient, "TEX_IMAGE": _image, "TEX_ENVIRONMENT": _environment,
    "TEX_NOISE": _noise, "TEX_WHITE_NOISE": _white_noise, "TEX_VORONOI": _voronoi, "TEX_WAVE": _wave,
    "TEX_MAGIC": _magic, "TEX_BRICK": _brick,
    "TEX_COORD": _tex_coord, "UVMAP": _uv_map, "ATTRIBUTE": _attribute_node, "VERTEX_COLOR": _color_attribute,
    "NEW_GEOMETRY": _geometry, "TANGENT": _tangent, "OBJECT_INFO": _object_info, "FRESNEL": _fresnel,
    "LAYER_WEIGHT": _layer_weight, "MAPPING": _mapping, "VECTOR_ROTATE": _vector_rotate, "VECT_TRANSFORM": _vector_transform, "NORMAL_MAP": _normal_map, "LIGHT_PATH": _light_path,
    "BUMP": _bump,
}


# --- the shaders: each emits closures ----------------------------------------------------------------

def _principled(c, node, ctx, weight):
    alpha = c.input(node, "Alpha", ctx, "float")
    opaque = alpha.constant and alpha.value[0] >= 1.0
    if not opaque:  # Blender's Alpha: the rest of the light passes through, as a Transparent BSDF
        alpha = c.builder.emit("clamp", [alpha, ZERO, ONE], ["float"], "MINMAX")[0]
        rest = c.builder.emit("math", [ONE, alpha, None], ["float"], "SUBTRACT")[0]
        c.builder.closure("transparent", c.scale(weight, rest), [constant((1, 1, 1), "color")])
        weight = c.scale(weight, alpha)
    sheen = c.input(node, "Sheen Weight", ctx, "float")
    if not sheen.constant or sheen.value[0] > 0.0:  # the top layer, over the coat (as Cycles)
        (attenuation,) = c.builder.emit("sheen", [weight, sheen, c.input(node, "Sheen Roughness", ctx, "float"),
                                                  c.input(node, "Sheen Tint", ctx, "color"),
                                                  c.normal(node, "Normal", ctx)], ["color"])
        weight = c.builder.emit("vector_math", [attenuation, None, None, weight], ["color", "float"], "SCALE")[0]
    coat = c.input(node, "Coat Weight", ctx, "float")
    if not coat.constant or coat.value[0] > 0.0:  # over everything below, emission included (as Cycles)
        (attenuation,) = c.builder.emit("coat", [weight, coat, c.input(node, "Coat Roughness", ctx, "float"),
                                                 c.input(node, "Coat IOR", ctx, "float"),
                                                 c.input(node, "Coat Tint", ctx, "color"),
                                                 c.normal(node, "Coat Normal", ctx)], ["color"],
                                        flags=c.distribution(node))
        weight = c.builder.emit("vector_math", [attenuation, None, None, weight], ["color", "float"], "SCALE")[0]
    normal = c.normal(node, "Normal", ctx)
    transmission = c.input(node, "Transmission Weight", ctx, "float")
    ins = [c.input(node, "Base Color", ctx, "color"), c.input(node, "Metallic", ctx, "float"),
           c.input(node, "Roughness", ctx, "float"), _specular_ior(c, node, ctx, transmission), transmission,
           c.input(node, "Specular Tint", ctx, "color"),
           c.input(node, "Diffuse Roughness", ctx, "float") if "Diffuse Roughness" in node.inputs else ZERO, normal]
    ins += _anisotropy(c, node, ctx, "Anisotropic", "Anisotropic Rotation")
    film = c.input(node, "Thin Film Thickness", ctx, "float") if "Thin Film Thickness" in node.inputs else ZERO
    ins += [film, c.input(node, "Thin Film IOR", ctx, "float") if "Thin Film IOR" in node.inputs else constant(1.33, "float")]
    ins += _subsurface_inputs(c, node, ctx)
    c.builder.closure("principled", weight, ins, c.distribution(node), _subsurface_method(c, node, ins[13]))
    c.builder.closure("emission", weight, [c.input(node, "Emission Color", ctx, "color"),
                                           c.input(node, "Emission Strength", ctx, "float")])


SUBSURFACE_INPUTS = [("Subsurface Weight", "float", 0.0), ("Subsurface Radius", "vector", (1.0, 0.2, 0.1)),
                     ("Subsurface Scale", "float", 0.05), ("Subsurface IOR", "float", 1.4),
                     ("Subsurface Anisotropy", "float", 0.0)]


def _subsurface_inputs(c, node, ctx) -> list:
    """A Principled BSDF's subsurface weight, radius, scale, IOR and anisotropy (their defaults where a
    Blender version lacks one)."""
    return [c.input(node, name, ctx, kind) if name in node.inputs else constant(default, kind)
            for name, kind, default in SUBSURFACE_INPUTS]


def _subsurface_method(c, node, weight) -> str:
    """Random Walk or Random Walk (Skin); Christensen-Burley is drawn as Random Walk, named where it is used."""
    method = getattr(node, "subsurface_method" if node.type == "BSDF_PRINCIPLED" else "falloff", "RANDOM_WALK")
    if method == "BURLEY" and (not weight.constant or weight.value[0] > 0.0):
        c.warn(f"{c.at(node)}: Christensen-Burley subsurface scattering is rendered as Random Walk")
    return method if method in ("RANDOM_WALK", "RANDOM_WALK_SKIN") else "RANDOM_WALK"


def _subsurface(c, node, ctx, weight):
    """The Subsurface Scattering node: all of its colour enters the surface and walks inside."""
    c.builder.closure("subsurface", weight, [c.input(node, "Color", ctx, "color"), c.input(node, "Scale", ctx, "float"),
                                             c.input(node, "Radius", ctx, "vector"), c.input(node, "IOR", ctx, "float"),
                                             c.input(node, "Roughness", ctx, "float"),
                                             c.input(node, "Anisotropy", ctx, "float"), c.normal(node, "Normal", ctx)],
                      mode=_subsurface_method(c, node, ONE))


def _specular_ior(c, node, ctx, transmission) -> Value:
    """The IOR of the specular layer: Blender's IOR with Specular IOR Level applied as Cycles does
    (F0 scaled by 2 level, the IOR that reflects that F0). The glass of a transmissive Principled shares it."""
    ior = c.input(node, "IOR", ctx, "float")
    level = c.input(node, "Specular IOR Level", ctx, "float")
    if level.constant and level.value[0] == 0.5:
        return ior
    if not transmission.constant or transmission.value[0] > 0.0:
        c.warn(f"{c.at(node)}: 'Specular IOR Level' also changes the refraction of its transmission")
    math = lambda op, a, b=None: c.builder.emit("math", [a, b, None], ["float"], op)[0]
    r = math("DIVIDE", math("SUBTRACT", ior, ONE), math("ADD", ior, ONE))
    f0 = math("MULTIPLY", math("MULTIPLY", r, r), math("MULTIPLY", level, constant(2.0, "float")))
    root = math("SQRT", math("MINIMUM", math("MAXIMUM", f0, ZERO), constant(0.9999, "float")))
    return math("DIVIDE", math("ADD", ONE, root), math("SUBTRACT", ONE, root))


def _diffuse(c, node, ctx, weight):
    """Lambert where the roughness is 0, else the Oren-Nayar lobe (which is Lambert's below 1e-5 too)."""
    color, roughness = c.input(node, "Color", ctx, "color"), c.input(node, "Roughness", ctx, "float")
    if roughness.constant and roughness.value[0] < 1e-5:
        c.builder.closure("diffuse", weight, [color, c.normal(node, "Normal", ctx)])
    else:
        c.builder.closure("oren_nayar", weight, [color, roughness, c.normal(node, "Normal", ctx)])


def _anisotropy(c, node, ctx, amount_key, rotation_key) -> list:
    """An anisotropic BSDF's last inputs: the anisotropy (Principled's in [0, 1], the Glossy BSDF's in
    [-1, 1]: the core maps each as Cycles does), its rotation and the tangent: the linked one, else
    Cycles' default (Geometry's Tangent)."""
    amount = c.input(node, amount_key, ctx, "float") if amount_key in node.inputs else ZERO
    if amount.constant and amount.value[0] == 0.0:
        return [ZERO, ZERO, None]
    if c.linked(node, "Tangent", ctx):
        tangent = c.input(node, "Tangent", ctx, "vector")
    else:
        tangent = c.point_node("geometry")[2]
    return [amount, c.input(node, rotation_key, ctx, "float"), tangent]


def _glossy(c, node, ctx, weight):
    c.builder.closure("glossy", weight, [c.input(node, "Color", ctx, "color"), c.input(node, "Roughness", ctx, "float"),
                                         c.normal(node, "Normal", ctx)] + _anisotropy(c, node, ctx, "Anisotropy", "Rotation"),
                      c.distribution(node))


def _glass(c, node, ctx, weight):
    if node.type == "BSDF_REFRACTION":
        c.warn(f"{c.at(node)}: the Refraction BSDF is rendered as glass (it reflects too)")
    c.builder.closure("glass", weight, [c.input(node, "Color", ctx, "color"), c.input(node, "Roughness", ctx, "float"),
                                        c.input(node, "IOR", ctx, "float"), c.normal(node, "Normal", ctx)],
                      c.distribution(node))


def _transparent(c, node, ctx, weight):
    c.builder.closure("transparent", weight, [c.input(node, "Color", ctx, "color")])


def _translucent(c, node, ctx, weight):
    c.builder.closure("translucent", weight, [c.input(node, "Color", ctx, "color"), c.normal(node, "Normal", ctx)])


def _sheen(c, node, ctx, weight):
    """The Sheen BSDF: Microfiber's albedo (lobe_sheen.h); Ashikhmin's velvet is drawn as Microfiber."""
    if getattr(node, "distribution", "MICROFIBER") != "MICROFIBER":
        c.warn(f"{c.at(node)}: the {node.distribution.title()} sheen is rendered as Microfiber")
    c.builder.emit("sheen", [weight, ONE, c.input(node, "Roughness", ctx, "float"), c.input(node, "Color", ctx, "color"),
                             c.normal(node, "Normal", ctx)], ["color"])  # (its attenuation is unused)


def _emission(c, node, ctx, weight):
    c.builder.closure("emission", weight, [c.input(node, "Color", ctx, "color"),
                                           c.input(node, "Strength", ctx, "float")])


def _mix_shader(c, node, ctx, weight):
    fac = c.input(node, "Fac", ctx, "float")
    fac = c.builder.emit("clamp", [fac, ZERO, ONE], ["float"], "MINMAX")[0]
    rest = c.builder.emit("math", [ONE, fac, None], ["float"], "SUBTRACT")[0]
    c.shader(node.inputs[1], ctx, c.scale(weight, rest))
    c.shader(node.inputs[2], ctx, c.scale(weight, fac))


def _add_shader(c, node, ctx, weight):
    c.shader(node.inputs[0], ctx, weight)
    c.shader(node.inputs[1], ctx, weight)


SHADERS = {"BSDF_PRINCIPLED": _principled, "BSDF_DIFFUSE": _diffuse, "BSDF_GLOSSY": _glossy,
           "BSDF_ANISOTROPIC": _glossy, "BSDF_GLASS": _glass, "BSDF_REFRACTION": _glass,
           "BSDF_TRANSPARENT": _transparent, "BSDF_TRANSLUCENT": _translucent, "BSDF_SHEEN": _sheen,
           "SUBSURFACE_SCATTERING": _subsurface,
           "EMISSION": _emission,
           "BACKGROUND": _emission, "MIX_SHADER": _mix_shader, "ADD_SHADER": _add_shader}


def output_node(tree, node_type="OUTPUT_MATERIAL"):
    """The output node (Material Output, or World Output by node_type) Cycles renders: the active one
    among those targeting Cycles or All."""
    outputs = [n for n in tree.nodes if n.type == node_type and n.target in ("CYCLES", "ALL")]
    return next((n for n in outputs if n.is_active_output), None) or (outputs[0] if outputs else None)


def compile_surface(output, where, warn, load_image, pass_index=0):
    """The closures of output's Surface (a Material or World Output) as a program (ShaderProgram);
    pass_index: the material's pass index."""
    c = TreeCompiler(where, warn, load_image, pass_index)
    c.shader(output.inputs["Surface"], (), ONE)
    return c.builder.finish()

