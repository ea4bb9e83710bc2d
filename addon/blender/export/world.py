"""The world: its Background's node tree (the World Output Cycles renders) compiled into a shader
program (shader_nodes.py) that the core bakes into an equirectangular map, at the resolution of the
largest Environment Texture it reads (1024 x 512 for procedural worlds); a tree that folds to a constant
is a plain colour."""
from __future__ import annotations

from ...scene import World
from ...shader_build import ProgramTooLarge, take_constant_emission
from ...shader_program import ShaderProgram
from . import shader_nodes

PROCEDURAL_BAKE = (1024, 512)
LARGEST_BAKE = (8192, 4096)


def convert(world, warn, textures) -> World:
    """textures: the TextureCache that the world's images are read into."""
    if world is None:
        return World(color=(0.0, 0.0, 0.0))
    result = World(color=tuple(world.color)[:3], strength=1.0)
    if not world.use_nodes or world.node_tree is None:
        return result
    where = f"world '{world.name}'"
    output = shader_nodes.output_node(world.node_tree, "OUTPUT_WORLD")
    if output is None or not output.inputs["Surface"].is_linked:
        result.color = (0.0, 0.0, 0.0)
        return result
    read = []

    def load_image(node):
        index = textures.load(node, warn, where)
        if index is not None:
            read.append(index)
        return index

    try:
        program = shader_nodes.compile_surface(output, where, warn, load_image)
    except ProgramTooLarge as e:
        warn(f"{where}: the node tree {e}; the world is black")
        return World(color=(0.0, 0.0, 0.0))
    varying = ShaderProgram(list(program.instructions))
    color = take_constant_emission(varying)
    if not varying.instructions:
        result.color = color
        return result
    sizes = [textures.textures[i].image.shape[1::-1] for i in read] or [PROCEDURAL_BAKE]
    width, height = max(sizes, key=lambda s: s[0] * s[1])
    result.bake_size = (min(int(width), LARGEST_BAKE[0]), min(int(height), LARGEST_BAKE[1]))
    result.program = program
    return result
