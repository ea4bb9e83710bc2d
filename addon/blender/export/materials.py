"""Blender materials onto the core: the node tree Cycles renders (the Material Output targeting Cycles or
All) compiled into a shader program (shader_nodes.py); a tree that folds to one constant closure becomes
a plain material of the core's fixed models. What the core cannot model is named once in a warning
(material, node) with the closest correct behaviour, never an error."""
from __future__ import annotations

from ...scene import Material
from ...shader_build import ProgramTooLarge, plain_material, take_constant_emission
from . import shader_nodes


def convert(mat, warn, textures=None) -> Material:
    """textures: a TextureCache (export/textures.py) that Image Texture nodes are read into."""
    if mat is None:
        return Material(name="(none)", kind="diffuse", base_color=(0.8, 0.8, 0.8))
    m = Material(name=mat.name, kind="diffuse", base_color=tuple(mat.diffuse_color)[:3])
    where = f"material '{mat.name}'"
    if not mat.use_nodes or mat.node_tree is None:
        return m
    output = shader_nodes.output_node(mat.node_tree)
    for socket in ("Volume", "Displacement"):
        if output is not None and output.inputs[socket].is_linked:
            warn(f"{where}: the {socket.lower()} shader on the Material Output is not modelled; left out")
    if output is None or not output.inputs["Surface"].is_linked:
        warn(f"{where}: no surface shader connected for Cycles; rendered black")
        m.base_color = (0.0, 0.0, 0.0)
        return m
    load_image = (lambda node: textures.load(node, warn, where)) if textures is not None else (lambda node: None)
    try:
        program = shader_nodes.compile_surface(output, where, warn, load_image, int(mat.pass_index))
    except ProgramTooLarge as e:
        warn(f"{where}: the node tree {e}; rendered as grey diffuse")
        m.base_color = (0.8, 0.8, 0.8)
        return m
    m.emission = take_constant_emission(program)
    if not plain_material(program, m):
        m.program = program
    return m
