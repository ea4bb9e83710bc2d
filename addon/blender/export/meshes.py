"""Evaluated meshes (modifiers applied) to Mesh: loop triangles, shading normals, the render UV map and
material indices, read with foreach_get into numpy arrays (no per-vertex Python), and the texture space
that Generated coordinates span."""
from __future__ import annotations

import ctypes

import numpy as np

from ...scene import Mesh


def _read(collection, attribute, dtype, shape):
    out = np.empty(int(np.prod(shape)), dtype=dtype)
    collection.foreach_get(attribute, out)
    return out.reshape(shape)


def _triangle_corners(mesh, count: int) -> np.ndarray:
    """Each loop triangle's three corner (loop) indices, (count, 3) int32. Blender keeps them as one
    contiguous int[3] array, but RNA's foreach_get walks it element by element (0.2 s per million
    triangles), so the array is read in place where the elements' addresses show that layout and a sample
    of them agrees with RNA; anything else (another Blender's layout) takes foreach_get."""
    tris = mesh.loop_triangles
    first, last = tris[0].as_pointer(), tris[count - 1].as_pointer()
    if count > 1 and tris[1].as_pointer() - first == 12 and last - first == 12 * (count - 1):
        corners = np.ctypeslib.as_array((ctypes.c_int32 * (3 * count)).from_address(first)).reshape(count, 3).copy()
        sample = np.unique(np.linspace(0, count - 1, min(count, 17)).astype(np.int64))
        if all(tuple(corners[i]) == tuple(tris[int(i)].loops) for i in sample):
            return corners
    return _read(tris, "loops", np.int32, (count, 3))


def _shading_normals(mesh, loops: np.ndarray, indices: np.ndarray) -> np.ndarray | None:
    """Each triangle corner's shading normal, as Cycles takes it from the mesh: none where every face is
    flat (the triangles' own normals shade them), the vertex normals where the mesh is smooth all over,
    the corner normals where sharp edges, flat faces among smooth ones or custom normals split them."""
    domain = getattr(mesh, "normals_domain", "CORNER")
    if domain == "FACE":
        return None
    if domain == "POINT":
        return _read(mesh.vertex_normals, "vector", np.float32, (len(mesh.vertices), 3))[indices]
    return _read(mesh.corner_normals, "vector", np.float32, (len(mesh.loops), 3))[loops]


def _face_values(mesh, name: str, count: int) -> np.ndarray | None:
    """An integer face attribute (material_index) per face, or None where the mesh has none (all 0)."""
    attr = mesh.attributes.get(name)
    if attr is None or attr.domain != "FACE" or attr.data_type != "INT":
        return None
    return _read(attr.data, "value", np.int32, (count,))


def _corner_vertices(mesh) -> np.ndarray:
    """The vertex of each corner (loop). Blender's own attribute reads in one copy; Mesh.loops' RNA
    walks the corners one at a time."""
    attr = mesh.attributes.get(".corner_vert")
    if attr is not None and attr.domain == "CORNER" and attr.data_type == "INT" and len(attr.data) == len(mesh.loops):
        return _read(attr.data, "value", np.int32, (len(mesh.loops),))
    return _read(mesh.loops, "vertex_index", np.int32, (len(mesh.loops),))


def texture_space(finite: np.ndarray, mesh) -> np.ndarray:
    """The mesh's texture space as float32 (lowest corner, extent): the bounding box of its finite
    vertices `finite` when automatic, as Blender makes it (a flat axis is given the extent 2), else the
    mesh's own."""
    if mesh.use_auto_texspace:
        low, high = (finite.min(axis=0), finite.max(axis=0)) if len(finite) else (np.zeros(3), np.zeros(3))
        centre, half = (low + high) / 2.0, (high - low) / 2.0
    else:
        centre = np.array(mesh.texspace_location, np.float64)
        half = np.array(mesh.texspace_size, np.float64)
    half = np.where(half == 0.0, 1.0, np.where(np.abs(half) < 1e-5, np.copysign(1e-5, half), half))
    return np.array([centre - half, 2.0 * half], np.float32)


# Blender attribute types: the property holding the value and how many components it has.
ATTRIBUTE_VALUES = {"FLOAT": ("value", 1), "INT": ("value", 1), "BOOLEAN": ("value", 1), "INT8": ("value", 1),
                    "FLOAT2": ("vector", 2), "FLOAT_VECTOR": ("vector", 3), "FLOAT_COLOR": ("color", 4),
                    "BYTE_COLOR": ("color", 4)}


# The attribute a material reads for a UV map's tangents (the Tangent node's UV Map mode): this prefix and
# the map's name ("" for the render map).
TANGENT_PREFIX = "tangent:"


def _uv_tangents(obj, mesh, uv_name: str, loops, positions, indices, warn) -> np.ndarray | None:
    """The UV map's tangents per corner in object space (T, 3, 3): Blender's MikkTSpace ones, as Cycles
    uses; for a mesh with n-gons (which Blender's MikkTSpace refuses) each triangle's own dP/du, warned."""
    layer = mesh.uv_layers.get(uv_name) if uv_name else next(
        (l for l in mesh.uv_layers if l.active_render), mesh.uv_layers.active)
    if layer is None:
        warn(f"object '{obj.name}': has no UV map '{uv_name}' for the tangents its material reads; they read 0")
        return None
    try:
        mesh.calc_tangents(uvmap=layer.name)
        return _read(mesh.loops, "tangent", np.float32, (len(mesh.loops), 3))[loops]
    except RuntimeError:
        warn(f"object '{obj.name}': Blender computes MikkTSpace tangents for triangles and quads only; its "
             "n-gons take each triangle's own UV tangent")
    uv = _read(layer.uv, "vector", np.float32, (len(mesh.loops), 2))[loops]
    p = positions[indices]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) / det[:, None]
    return np.repeat(t[:, None], 3, axis=1)  # (a degenerate triangle's non-finite values: _attribute zeroes them)


def _attribute(obj, mesh, name: str, loops, vertices, polygons, warn, positions=None) -> np.ndarray | None:
    """Attribute `name` (a UV map, a colour attribute or another mesh attribute; "" for the default colour
    attribute; TANGENT_PREFIX and a UV map's name for its tangents) per triangle corner as float32 (T, 3, 4),
    or None with a warning where the mesh has none. Scalars fill RGB, missing components are 0 and alpha 1,
    as Blender's Attribute node reads them."""
    if name.startswith(TANGENT_PREFIX):
        tangents = _uv_tangents(obj, mesh, name[len(TANGENT_PREFIX):], loops, positions, vertices, warn)
        if tangents is None:
            return None
        corners = np.ones(tangents.shape[:2] + (4,), np.float32)
        corners[..., :3] = tangents
        return np.nan_to_num(corners, nan=0.0, posinf=0.0, neginf=0.0)
    if name in mesh.uv_layers:
        layer = mesh.uv_layers[name]
        data, domain, width = _read(layer.uv, "vector", np.float32, (len(mesh.loops), 2)), "CORNER", 2
    else:
        if name == "":
            colors = mesh.color_attributes
            index = colors.render_color_index
            attr = colors[index] if 0 <= index < len(colors) else None
        else:
            attr = mesh.attributes.get(name)
        if attr is None or attr.data_type not in ATTRIBUTE_VALUES or attr.domain not in ("POINT", "CORNER", "FACE"):
            what = f"attribute '{name}'" if name else "colour attribute"
            warn(f"object '{obj.name}': has no {what} that its material reads (or of a kind cudapt does not "
                 "read); it reads 0")
            return None
        prop, width = ATTRIBUTE_VALUES[attr.data_type]
        count = len(attr.data)
        data = _read(attr.data, prop, np.float32, (count, width) if width > 1 else (count,)).reshape(count, width)
        domain = attr.domain
    index = {"CORNER": loops, "POINT": vertices, "FACE": np.repeat(polygons[:, None], 3, axis=1)}[domain]
    corners = np.zeros(index.shape + (4,), np.float32)
    corners[..., 3] = 1.0
    values = data[index]
    if width == 1:
        corners[..., :3] = values
    else:
        corners[..., :width] = values
    return np.nan_to_num(corners, nan=0.0, posinf=0.0, neginf=0.0)


def convert(obj, warn, attributes=()) -> Mesh | None:
    """The evaluated object's geometry in object space, or None (with a warning) when it has none;
    attributes: the names of the per-corner attributes its materials read."""
    try:
        mesh = obj.to_mesh()
    except RuntimeError as e:
        warn(f"object '{obj.name}': cannot get its mesh ({e}); skipped")
        return None
    try:
        mesh.calc_loop_triangles()
        t = len(mesh.loop_triangles)
        v = len(mesh.vertices)
        if t == 0:
            if v:
                warn(f"object '{obj.name}': mesh '{mesh.name}' has no faces; skipped")
            return None
        positions = _read(mesh.vertices, "co", np.float32, (v, 3))
        loops = _triangle_corners(mesh, t)
        indices = _corner_vertices(mesh)[loops]
        polygons = _read(mesh.loop_triangle_polygons, "value", np.int32, (t,))
        face_materials = _face_values(mesh, "material_index", len(mesh.polygons))
        material_ids = face_materials[polygons] if face_materials is not None else np.zeros(t, np.int32)
        normals = _shading_normals(mesh, loops, indices)
        layer = next((layer for layer in mesh.uv_layers if layer.active_render), mesh.uv_layers.active)
        uvs = _read(layer.uv, "vector", np.float32, (len(mesh.loops), 2))[loops] if layer is not None else None
        bad = ~np.all(np.isfinite(positions), axis=1)
        texspace = texture_space(positions[~bad] if bad.any() else positions, mesh)
        read = {name: _attribute(obj, mesh, name, loops, indices, polygons, warn, positions) for name in attributes}
        read = {name: corners for name, corners in read.items() if corners is not None}
        # Non-finite vertices: drop the triangles that touch them and say how many.
        if bad.any():
            keep = ~bad[indices].any(axis=1)
            warn(f"object '{obj.name}': dropped {int((~keep).sum())} triangles touching {int(bad.sum())} "
                 "non-finite vertices")
            positions = np.where(bad[:, None], 0.0, positions).astype(np.float32)
            indices, material_ids = indices[keep], material_ids[keep]
            normals = normals[keep] if normals is not None else None
            uvs = uvs[keep] if uvs is not None else None
            read = {name: corners[keep] for name, corners in read.items()}
            if len(indices) == 0:
                return None
        if normals is not None:
            normals[~np.isfinite(normals)] = 0.0  # a fresh gathered copy: zeroed in place
        return Mesh(name=obj.name, positions=positions, indices=indices, normals=normals, uvs=uvs,
                    material_ids=np.maximum(material_ids, 0) if material_ids.any() else None, texspace=texspace,
                    attributes=read)
    finally:
        obj.to_mesh_clear()
