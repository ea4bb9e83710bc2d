"""Triangle meshes from OBJ files (through tinyobjloader) and back to OBJ. Loading drops the triangles
that touch non-finite vertices, with one warning per mesh."""
from __future__ import annotations

import os
import re

import numpy as np
import tinyobjloader

from ._core import SceneError
from .scene import Mesh
from .warnings import warn

_NON_FINITE = re.compile(rb"(?i)nan|inf|#ind")
# A face index of ten digits or more: past what tinyobjloader's int holds (it would wrap to a valid vertex).
_HUGE_INDEX = re.compile(rb"(?m)^[ \t]*f[ \t][^\n]*?(?<![\d.eE+-])-?(\d{10,})")


def _check_face_indices(path: str, name: str, data: bytes) -> None:
    m = _HUGE_INDEX.search(data)
    if m and int(m.group(1)) > 2**31 - 1:
        line = data.count(b"\n", 0, m.start()) + 1
        raise SceneError(f"mesh '{name}': {path} line {line}: face index {m.group(1).decode()} is out of range")


def _non_finite_vertices(data: bytes) -> np.ndarray:
    """Indices of `v` records that are not finite. tinyobjloader reads 'nan'/'inf' as ordinary numbers,
    so they are found here first; files without such tokens are not scanned line by line."""
    if not _NON_FINITE.search(data):
        return np.zeros(0, dtype=np.int64)
    bad = []
    index = 0
    for line in data.splitlines():
        parts = line.split()
        if not parts or parts[0] != b"v":
            continue
        try:
            if not all(np.isfinite(float(t)) for t in parts[1:4]):
                bad.append(index)
        except ValueError:
            bad.append(index)
        index += 1
    return np.asarray(bad, dtype=np.int64)


def load_obj(path: str, name: str | None = None) -> tuple[Mesh, list[str]]:
    """One Mesh holding every shape of the file, and the material names of its .mtl (slot order)."""
    name = name or os.path.splitext(os.path.basename(path))[0]
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise SceneError(f"mesh '{name}': cannot read {path}: {e.strerror}") from None
    _check_face_indices(path, name, data)
    reader = tinyobjloader.ObjReader()
    config = tinyobjloader.ObjReaderConfig()
    config.triangulate = True
    if not reader.ParseFromFile(path, config):
        raise SceneError(f"mesh '{name}': cannot read {path}: {reader.Error().strip()}")
    for line in reader.Warning().strip().splitlines():
        if line.strip():
            warn(f"mesh '{name}' ({path}): {line.strip()}")
    # The numpy_* accessors of tinyobjloader 2.0.0rc13 return wrongly strided arrays: use the lists.
    attrib = reader.GetAttrib()
    positions = np.asarray(attrib.vertices, dtype=np.float32).reshape(-1, 3)
    normals_pool = np.asarray(attrib.normals, dtype=np.float32).reshape(-1, 3)
    uv_pool = np.asarray(attrib.texcoords, dtype=np.float32).reshape(-1, 2)
    corners, mat_ids = [], []
    for shape in reader.GetShapes():
        m = shape.mesh
        counts = np.asarray(m.num_face_vertices)
        if counts.size and np.any(counts != 3):
            raise SceneError(f"mesh '{name}': {path} has faces that did not triangulate")
        idx = np.stack([np.asarray(m.vertex_indices(), dtype=np.int64), np.asarray(m.normal_indices(), dtype=np.int64),
                        np.asarray(m.texcoord_indices(), dtype=np.int64)], axis=-1)
        corners.append(idx.reshape(-1, 3))
        mat_ids.append(np.asarray(m.material_ids, dtype=np.int32))
    if not corners or sum(len(c) for c in corners) == 0:
        raise SceneError(f"mesh '{name}': {path} has no triangles")
    corner = np.concatenate(corners).reshape(-1, 3, 3)  # (T, corner, [v, n, t])
    material_ids = np.maximum(np.concatenate(mat_ids), 0)
    vi = corner[:, :, 0]
    keep = np.all((vi >= 0) & (vi < len(positions)), axis=1)
    if not np.all(keep):
        warn(f"mesh '{name}': dropped {int((~keep).sum())} triangles with out-of-range vertex indices")
    bad = _non_finite_vertices(data)
    if bad.size:
        touches = np.isin(vi, bad).any(axis=1) & keep
        if touches.any():
            warn(f"mesh '{name}': dropped {int(touches.sum())} triangles touching "
                 f"{bad.size} non-finite vertices")
        keep &= ~touches
        positions = positions.copy()
        positions[bad[bad < len(positions)]] = 0.0  # unreferenced now; keep the array finite
    corner, material_ids = corner[keep], material_ids[keep]
    vi = corner[:, :, 0]
    if len(corner) == 0:
        raise SceneError(f"mesh '{name}': {path} has no valid triangles")
    normals = None
    ni = corner[:, :, 1]
    if len(normals_pool) and np.all((ni >= 0) & (ni < len(normals_pool))):
        normals = normals_pool[ni].astype(np.float32)
    uvs = None
    ti = corner[:, :, 2]
    if len(uv_pool) and np.all((ti >= 0) & (ti < len(uv_pool))):
        uvs = uv_pool[ti].astype(np.float32)
    mesh = Mesh(name=name, positions=positions, indices=vi.astype(np.int32), normals=normals, uvs=uvs,
                material_ids=material_ids.astype(np.int32))
    material_names = [m.name for m in reader.GetMaterials()]
    return mesh, material_names


def write_obj(mesh: Mesh, path: str, material_names: list[str] | None = None) -> None:
    """Writes mesh with 9 significant digits (float32 round-trips exactly). With material_names, an .mtl
    beside it defines one material per slot, in slot order, so material ids survive the trip."""
    lines = [f"# written by cudapt: {mesh.name}\n"]
    mtl_name = None
    if material_names:
        mtl_name = os.path.splitext(os.path.basename(path))[0] + ".mtl"
        lines.append(f"mtllib {mtl_name}\n")
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in mesh.positions.tolist()]
    t = len(mesh.indices)
    if mesh.normals is not None:
        lines += [f"vn {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in mesh.normals.reshape(-1, 3).tolist()]
    if mesh.uvs is not None:
        lines += [f"vt {u:.9g} {v:.9g}\n" for u, v in mesh.uvs.reshape(-1, 2).tolist()]
    ids = mesh.material_ids if mesh.material_ids is not None else np.zeros(t, dtype=np.int32)
    current = None
    for k, (tri, slot) in enumerate(zip(mesh.indices.tolist(), ids.tolist())):
        if material_names and slot != current:
            lines.append(f"usemtl {material_names[slot]}\n")
            current = slot
        refs = []
        for c in range(3):
            v = tri[c] + 1
            corner = 3 * k + c + 1
            if mesh.normals is not None and mesh.uvs is not None:
                refs.append(f"{v}/{corner}/{corner}")
            elif mesh.normals is not None:
                refs.append(f"{v}//{corner}")
            elif mesh.uvs is not None:
                refs.append(f"{v}/{corner}")
            else:
                refs.append(f"{v}")
        lines.append("f " + " ".join(refs) + "\n")
    with open(path, "w") as f:
        f.writelines(lines)
    if material_names:
        with open(os.path.join(os.path.dirname(path), mtl_name), "w") as f:
            f.writelines(f"newmtl {n}\nKd 0.8 0.8 0.8\n\n" for n in material_names)
