"""The world: a Background colour and strength, or an Environment Texture (any image Blender loads,
packed or external) with the Mapping node's rotation."""
from __future__ import annotations

import numpy as np

from ...scene import World


def euler_to_matrix(rx, ry, rz) -> np.ndarray:
    """Blender's XYZ Euler angles (radians) as a rotation matrix."""
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return z @ y @ x


def _image_pixels(image, warn, where) -> np.ndarray | None:
    try:
        w, h = image.size
        if w == 0 or h == 0:
            warn(f"{where}: image '{image.name}' could not be loaded ({image.filepath}); using the background colour")
            return None
        px = np.empty(w * h * image.channels, dtype=np.float32)
        image.pixels.foreach_get(px)
    except RuntimeError as e:
        warn(f"{where}: image '{image.name}' could not be read ({e}); using the background colour")
        return None
    px = px.reshape(h, w, image.channels)
    rgb = px[..., :3] if image.channels >= 3 else np.repeat(px[..., :1], 3, axis=-1)
    rgb = np.ascontiguousarray(rgb[::-1])  # Blender's row 0 is the bottom; ours is the top
    bad = ~np.isfinite(rgb)
    if bad.any():
        warn(f"{where}: {int(bad.any(axis=-1).sum())} non-finite pixels in '{image.name}' rendered black")
        rgb = np.where(bad, 0.0, rgb)
    return rgb.astype(np.float32)


def convert(world, warn) -> World:
    if world is None:
        return World(color=(0.0, 0.0, 0.0))
    result = World(color=tuple(world.color)[:3], strength=1.0)
    if not world.use_nodes or world.node_tree is None:
        return result
    where = f"world '{world.name}'"
    output = next((n for n in world.node_tree.nodes if n.type == "OUTPUT_WORLD"), None)
    if output is None or not output.inputs["Surface"].is_linked:
        result.color = (0.0, 0.0, 0.0)
        return result
    bg = output.inputs["Surface"].links[0].from_node
    if bg.type != "BACKGROUND":
        warn(f"{where}: node '{bg.name}' ({bg.bl_label}) is not supported; using a black world")
        result.color = (0.0, 0.0, 0.0)
        return result
    strength = bg.inputs["Strength"]
    result.strength = float(strength.default_value)
    color = bg.inputs["Color"]
    if not color.is_linked:
        result.color = tuple(color.default_value)[:3]
        return result
    tex = color.links[0].from_node
    if tex.type != "TEX_ENVIRONMENT" or tex.image is None:
        warn(f"{where}: colour from node '{tex.name}' ({tex.bl_label}) is not supported; using grey")
        result.color = (0.5, 0.5, 0.5)
        return result
    result.image = _image_pixels(tex.image, warn, where)
    if result.image is None:
        result.color = (0.05, 0.05, 0.05)
    vec = tex.inputs["Vector"]
    if vec.is_linked and vec.links[0].from_node.type == "MAPPING":
        mapping = vec.links[0].from_node
        rot = mapping.inputs["Rotation"].default_value
        # The Mapping node rotates the lookup direction; our rotation maps the map's frame to the world.
        result.rotation = euler_to_matrix(*rot).T
    return result
