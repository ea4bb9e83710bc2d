"""Evaluated meshes (modifiers applied) to Mesh: loop triangles, corner normals, UVs and material
indices, read with foreach_get into numpy arrays (no per-vertex Python). The UVs are the texture
coordinates each triangle's material samples at (coordinates.py)."""
from __future__ import annotations

import numpy as np

from ...scene import Mesh
from .coordinates import Coordinates, corner_uvs


def _read(collection, attribute, dtype, shape):
    out = np.empty(int(np.prod(shape)), dtype=dtype)
    collection.foreach_get(attribute, out)
    return out.reshape(shape)


def _uvs(obj, mesh, positions, indices, loops, material_ids, slots: list[Coordinates], warn):
    """Per-corner UVs: each triangle's at the coordinates of its material slot; None when every slot
    uses the default UV map and the mesh has none."""
    layers = {layer.name: layer for layer in mesh.uv_layers}
    default = next((layer for layer in mesh.uv_layers if layer.active_render), mesh.uv_layers.active)

    def read_uv_map(name):
        layer = layers.get(name) if name else default
        if layer is None:
            return None
        return _read(layer.uv, "vector", np.float32, (len(mesh.loops), 2))[loops]

    if all(c.is_default for c in slots):
        return read_uv_map("")
    slot_of = np.clip(material_ids, 0, len(slots) - 1)
    uvs = np.zeros(indices.shape + (2,), np.float32)
    for coords in set(slots):
        triangles = np.isin(slot_of, [k for k, c in enumerate(slots) if c == coords])
        if not triangles.any():
            continue
        corners = corner_uvs(coords, positions, indices, read_uv_map, mesh)
        if corners is None:
            warn(f"object '{obj.name}': has no UV map '{coords.uv_map or '(default)'}' that a material's "
                 "texture asks for; those triangles sample the texture at (0, 0)")
            continue
        uvs[triangles] = corners[triangles]
    return uvs


def convert(obj, warn, slots: list[Coordinates] | None = None) -> Mesh | None:
    """The evaluated object's geometry in object space, or None (with a warning) when it has none.
    slots: the texture coordinates of each material slot (default: the default UV map)."""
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
        indices = _read(mesh.loop_triangles, "vertices", np.int32, (t, 3))
        loops = _read(mesh.loop_triangles, "loops", np.int32, (t, 3))
        material_ids = _read(mesh.loop_triangles, "material_index", np.int32, (t,))
        corner_normals = _read(mesh.corner_normals, "vector", np.float32, (len(mesh.loops), 3))
        normals = corner_normals[loops]
        uvs = _uvs(obj, mesh, positions, indices, loops, material_ids, slots or [Coordinates()], warn)
        # Non-finite vertices: drop the triangles that touch them and say how many.
        bad = ~np.all(np.isfinite(positions), axis=1)
        if bad.any():
            keep = ~bad[indices].any(axis=1)
            warn(f"object '{obj.name}': dropped {int((~keep).sum())} triangles touching {int(bad.sum())} "
                 "non-finite vertices")
            positions = np.where(bad[:, None], 0.0, positions).astype(np.float32)
            indices, normals, material_ids = indices[keep], normals[keep], material_ids[keep]
            uvs = uvs[keep] if uvs is not None else None
            if len(indices) == 0:
                return None
        normals = np.where(np.isfinite(normals), normals, 0.0).astype(np.float32)
        return Mesh(name=obj.name, positions=positions, indices=indices, normals=normals, uvs=uvs,
                    material_ids=np.maximum(material_ids, 0) if material_ids.any() else None)
    finally:
        obj.to_mesh_clear()
