"""Texture coordinates of Image Texture nodes, resolved on export into the mesh's per-corner UVs: the
default or a named UV map, or Generated or Object coordinates, through any chain of Mapping nodes (an
affine map) and Reroutes, read with flat projection as Cycles does (the mapped vector's x and y). The core samples
every texture of a triangle at one UV, so a material whose textures use different coordinates gets
those of its first texture, with a warning."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

IDENTITY = tuple(np.eye(4).ravel())
SPACES = {"UV": "uv", "Generated": "generated", "Object": "object"}


def euler_to_matrix(rx, ry, rz) -> np.ndarray:
    """Blender's XYZ Euler angles (radians) as a rotation matrix."""
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return z @ y @ x


@dataclass(frozen=True)
class Coordinates:
    space: str = "uv"            # uv | generated | object
    uv_map: str = ""             # a UV map's name; "" is the default (render) one
    matrix: tuple = IDENTITY     # 4x4 row-major affine map applied to the coordinates, from Mapping nodes

    @property
    def is_default(self) -> bool:
        return self == Coordinates()


def _socket_value(node, name, warn, where):
    sock = node.inputs[name]  # present in the types that use it (a Vector mapping has no Location)
    if sock.is_linked:
        warn(f"{where}: Mapping '{node.name}': a link into '{name}' is not followed; its value is used")
    return np.array(sock.default_value, dtype=np.float64)


def _mapping_matrix(node, warn, where) -> np.ndarray | None:
    """The Mapping node as a 4x4 affine map (Cycles' svm_mapping), or None for the Normal type."""
    scale = _socket_value(node, "Scale", warn, where)
    rotation = euler_to_matrix(*_socket_value(node, "Rotation", warn, where))
    m = np.eye(4)
    if node.vector_type == "TEXTURE":  # the inverse of Point: R^T (v - L) / S, 0 where a scale is 0
        inverse_scale = np.divide(1.0, scale, out=np.zeros(3), where=scale != 0.0)
        m[:3, :3] = inverse_scale[:, None] * rotation.T
        m[:3, 3] = -m[:3, :3] @ _socket_value(node, "Location", warn, where)
    elif node.vector_type in ("POINT", "VECTOR"):  # R (v S) + L, without L for a vector
        m[:3, :3] = rotation * scale[None, :]
        if node.vector_type == "POINT":
            m[:3, 3] = _socket_value(node, "Location", warn, where)
    else:
        warn(f"{where}: Mapping '{node.name}' of type {node.vector_type} is not applied to texture coordinates")
        return None
    return m


def of_image_texture(node, warn, where) -> Coordinates:
    """The coordinates an Image Texture node samples at; what cudapt cannot follow falls back to the
    default UV map, with a warning."""
    if getattr(node, "projection", "FLAT") != "FLAT":
        warn(f"{where}: Image Texture '{node.name}': {node.projection.lower()} projection is drawn as flat")
    matrix = np.eye(4)
    sock = node.inputs["Vector"]
    into_mapping = False  # whether sock (through Reroutes) feeds a Mapping node rather than the texture
    for _ in range(16):  # a chain of Mapping (and Reroute) nodes ends at the coordinates' source
        if not sock.is_linked:  # (a Reroute left unconnected counts as no link, as in Blender)
            if not into_mapping:
                return Coordinates()
            # An unconnected Mapping input is the constant (0, 0, 0): every point samples one texel.
            return Coordinates(matrix=tuple((matrix @ np.diag([0.0, 0.0, 0.0, 1.0])).ravel()))
        link = sock.links[0]
        source = link.from_node
        if source.type == "REROUTE":
            sock = source.inputs[0]
            continue
        if source.type == "MAPPING":
            m = _mapping_matrix(source, warn, where)
            if m is not None:
                matrix = matrix @ m
            sock, into_mapping = source.inputs["Vector"], True
            continue
        if source.type == "UVMAP":
            return Coordinates("uv", source.uv_map, tuple(matrix.ravel()))
        if source.type == "TEX_COORD" and link.from_socket.name in SPACES:
            if link.from_socket.name == "Object" and source.object is not None:
                warn(f"{where}: Texture Coordinate '{source.name}': Object coordinates of another object "
                     f"('{source.object.name}') are taken in the textured object's own space")
            return Coordinates(SPACES[link.from_socket.name], "", tuple(matrix.ravel()))
        break
    warn(f"{where}: Image Texture '{node.name}': coordinates from '{source.name}' ({source.bl_label}) are not "
         "supported; the default UV map is used")
    return Coordinates()


def _texture_space(positions: np.ndarray, mesh) -> tuple[np.ndarray, np.ndarray]:
    """The mesh's texture space as (lowest corner, extent): the bounding box of its finite vertices when
    automatic, as Blender makes it (a flat axis is given the extent 2), else the mesh's own."""
    if mesh.use_auto_texspace:
        finite = positions[np.all(np.isfinite(positions), axis=1)]
        low, high = (finite.min(axis=0), finite.max(axis=0)) if len(finite) else (np.zeros(3), np.zeros(3))
        centre, half = (low + high) / 2.0, (high - low) / 2.0
    else:
        centre = np.array(mesh.texspace_location, np.float64)
        half = np.array(mesh.texspace_size, np.float64)
    half = np.where(half == 0.0, 1.0, np.where(np.abs(half) < 1e-5, np.copysign(1e-5, half), half))
    return centre - half, 2.0 * half


def corner_uvs(coords: Coordinates, positions, indices, read_uv_map, mesh) -> np.ndarray | None:
    """(T, 3, 2) float32 UVs of the triangles `indices` at `coords`, or None when the UV map is missing.
    read_uv_map(name) gives a UV map's (T, 3, 2) corners for these triangles, or None."""
    if coords.space == "uv":
        uv = read_uv_map(coords.uv_map)
        if uv is None:
            return None
        points = np.concatenate([uv.astype(np.float64), np.zeros(uv.shape[:2] + (1,))], axis=-1)
    else:
        points = positions[indices].astype(np.float64)
        if coords.space == "generated":
            low, extent = _texture_space(positions, mesh)
            points = (points - low) / extent
    m = np.array(coords.matrix).reshape(4, 4)
    mapped = points @ m[:3, :3].T + m[:3, 3]
    return mapped[..., :2].astype(np.float32)
