"""Blender materials onto the core's models (diffuse, mirror, dielectric, principled, emission). The node tree is
followed from the Material Output's Surface input; what the core cannot model yet is approximated by its
closest model and named once in a warning (material, node), never dropped and never an error."""
from __future__ import annotations

from ...scene import Material


def _input(node, *names, default=None):
    for n in names:
        sock = node.inputs.get(n)
        if sock is not None:
            if sock.is_linked:
                return sock, True
            return sock.default_value, False
    return default, False


def _color(value):
    return tuple(float(c) for c in list(value)[:3])


def _textured(node, m: Material, slot, textures, warn, where, name, colour):
    """When input `name` is driven by an Image Texture, records it in m.textures[slot]; True if so."""
    sock = node.inputs.get(name)
    if sock is None or not sock.is_linked or textures is None:
        return False
    source = sock.links[0].from_node
    if source.type != "TEX_IMAGE":
        return False
    index = textures(source, colour, warn, where)
    if index is not None:
        m.textures[slot] = index
    return True


def _value(node, warn, where, *names, default=0.0):
    v, linked = _input(node, *names, default=default)
    if linked:
        warn(f"{where}: input '{names[0]}' is driven by a node link cudapt does not model (only Image Textures "
             "on base colour, roughness and metallic are); "
             f"its default value is used")
        v = v.default_value if hasattr(v, "default_value") else default
    return v


def _distribution(node, m: Material, warn, where):
    """Blender's microfacet distribution: Multiscatter GGX (default) or GGX; others are drawn as GGX."""
    distribution = getattr(node, "distribution", "MULTI_GGX")
    m.multiscatter = distribution == "MULTI_GGX"
    if distribution not in ("MULTI_GGX", "GGX"):
        warn(f"{where}: distribution '{distribution}' is rendered as GGX")


def _principled(node, m: Material, warn, where, textures) -> Material:
    quiet = lambda message: None  # a textured input's link is not a problem: its default stays the fallback
    base_textured = _textured(node, m, "base_color", textures, warn, where, "Base Color", True)
    metallic_textured = _textured(node, m, "metallic", textures, warn, where, "Metallic", False)
    rough_textured = _textured(node, m, "roughness", textures, warn, where, "Roughness", False)
    base = _color(_value(node, quiet if base_textured else warn, where, "Base Color", default=(0.8, 0.8, 0.8, 1)))
    metallic = float(_value(node, quiet if metallic_textured else warn, where, "Metallic", default=0.0))
    roughness = float(_value(node, quiet if rough_textured else warn, where, "Roughness", default=0.5))
    ior = float(_value(node, warn, where, "IOR", default=1.5))
    transmission = float(_value(node, warn, where, "Transmission Weight", "Transmission", default=0.0))
    emission = _color(_value(node, warn, where, "Emission Color", "Emission", default=(0, 0, 0, 1)))
    strength = float(_value(node, warn, where, "Emission Strength", default=1.0))
    normal = node.inputs.get("Normal")
    if normal is not None and normal.is_linked:
        source = normal.links[0].from_node
        if source.type == "NORMAL_MAP" and source.space == "TANGENT" and \
                _textured(source, m, "normal", textures, warn, where, "Color", False):
            m.normal_strength = max(float(source.inputs["Strength"].default_value), 0.0)
        else:
            warn(f"{where}: only a tangent-space Normal Map with an Image Texture is supported on 'Normal'; ignored")
    m.kind = "principled"
    _distribution(node, m, warn, where)
    m.base_color = base
    m.metallic, m.roughness, m.transmission = (min(max(v, 0.0), 1.0) for v in (metallic, roughness, transmission))
    m.ior = max(ior, 1.0001)
    m.emission = tuple(c * strength for c in emission)
    for layer in ("Coat Weight", "Sheen Weight", "Subsurface Weight"):
        if float(_value(node, warn, where, layer, default=0.0)) > 0.0:
            warn(f"{where}: '{layer}' is not modelled; that layer is left out")
    alpha = node.inputs.get("Alpha")
    if alpha is not None and (alpha.is_linked or float(alpha.default_value) < 1.0):
        warn(f"{where}: 'Alpha' (transparency) is not modelled; the surface is opaque")
    return m


def _shader(node, m: Material, warn, where, textures=None, depth=0) -> Material:
    where_node = f"{where}, node '{node.name}'"
    t = node.type
    if t == "BSDF_PRINCIPLED":
        return _principled(node, m, warn, where_node, textures)
    if t == "BSDF_DIFFUSE":
        textured = _textured(node, m, "base_color", textures, warn, where_node, "Color", True)
        m.kind = "diffuse"
        m.base_color = _color(_value(node, (lambda _: None) if textured else warn, where_node, "Color",
                                     default=(0.8, 0.8, 0.8, 1)))
        return m
    if t in ("BSDF_GLOSSY", "BSDF_ANISOTROPIC"):
        m.kind = "mirror"
        m.specular_color = m.base_color = _color(_value(node, warn, where_node, "Color", default=(0.8, 0.8, 0.8, 1)))
        m.roughness = min(max(float(_value(node, warn, where_node, "Roughness", default=0.5)), 0.0), 1.0)
        _distribution(node, m, warn, where_node)
        return m
    if t in ("BSDF_GLASS", "BSDF_REFRACTION"):
        m.kind, m.specular_color = "dielectric", (1.0, 1.0, 1.0)
        m.base_color = _color(_value(node, warn, where_node, "Color", default=(1, 1, 1, 1)))
        m.ior = float(_value(node, warn, where_node, "IOR", default=1.45))
        m.roughness = min(max(float(_value(node, warn, where_node, "Roughness", default=0.0)), 0.0), 1.0)
        _distribution(node, m, warn, where_node)
        return m
    if t == "EMISSION":
        color = _color(_value(node, warn, where_node, "Color", default=(1, 1, 1, 1)))
        strength = float(_value(node, warn, where_node, "Strength", default=1.0))
        m.kind, m.base_color, m.emission = "emission", color, tuple(c * strength for c in color)
        return m
    if t in ("MIX_SHADER", "ADD_SHADER") and depth < 8:
        shaders = [s for s in node.inputs if s.type == "SHADER"]
        fac = 0.5 if t == "ADD_SHADER" else float(_value(node, warn, where_node, "Fac", default=0.5))
        pick = shaders[1] if fac >= 0.5 and len(shaders) > 1 else shaders[0]
        warn(f"{where_node}: {node.bl_label} approximated by its {'second' if pick is shaders[-1] else 'first'} "
             "shader (the one with more weight)")
        if pick.is_linked:
            return _shader(pick.links[0].from_node, m, warn, where, textures, depth + 1)
        return m
    warn(f"{where_node}: shader '{node.bl_label}' is not supported; rendered as grey diffuse")
    m.kind, m.base_color = "diffuse", (0.8, 0.8, 0.8)
    return m


def convert(mat, warn, textures=None) -> Material:
    """textures: a TextureCache (export/textures.py) that Image Texture nodes are read into."""
    if mat is None:
        return Material(name="(none)", kind="diffuse", base_color=(0.8, 0.8, 0.8))
    m = Material(name=mat.name, kind="diffuse", base_color=tuple(mat.diffuse_color)[:3])
    where = f"material '{mat.name}'"
    if not mat.use_nodes or mat.node_tree is None:
        return m
    output = next((n for n in mat.node_tree.nodes if n.type == "OUTPUT_MATERIAL" and n.is_active_output), None)
    output = output or next((n for n in mat.node_tree.nodes if n.type == "OUTPUT_MATERIAL"), None)
    for socket in ("Volume", "Displacement"):
        if output is not None and output.inputs[socket].is_linked:
            warn(f"{where}: the {socket.lower()} shader on the Material Output is not modelled; left out")
    if output is None or not output.inputs["Surface"].is_linked:
        warn(f"{where}: no surface shader connected; rendered black")
        m.base_color = (0.0, 0.0, 0.0)
        return m
    return _shader(output.inputs["Surface"].links[0].from_node, m, warn, where, textures)
