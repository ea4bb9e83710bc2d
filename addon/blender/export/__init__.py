"""Blender depsgraph -> SceneDescription, all through numpy (foreach_get): meshes with modifiers
applied, instances shared, materials mapped onto the core's models, lamps, camera, world. Problems are
collected as warnings (object, material, node named once each), never raised, unless nothing sensible
can be rendered."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ... import _core
from ...scene import Instance, SceneDescription
from ...shader_program import attribute_names
from . import camera, lights, materials, meshes, textures, world
from .visibility import instance_visibility


# Object types Cycles renders that cudapt does not (others, such as empties and armatures, render nothing).
UNSUPPORTED_TYPES = {"CURVES": "hair curves", "POINTCLOUD": "point clouds", "VOLUME": "volumes"}


@dataclass
class Export:
    description: SceneDescription
    warnings: list = field(default_factory=list)
    mesh_keys: dict = field(default_factory=dict)  # evaluated source -> index into description.meshes


class Warnings:
    def __init__(self):
        self.messages: list[str] = []
        self._seen: set = set()

    def __call__(self, message: str) -> None:
        if message not in self._seen:
            self._seen.add(message)
            self.messages.append(message)


def object_random(inst) -> float:
    """Object Info's Random, as Cycles makes it: an instance's own random id, else a hash of the object's
    name (Blender's string hash, then lookup3), as a fraction of 2^32 - 1."""
    if inst.is_instance:
        word = inst.random_id & 0xFFFFFFFF
    else:
        name_hash = 0
        for byte in inst.object.name.encode():
            name_hash = (name_hash * 37 + byte) & 0xFFFFFFFF
        word = _core.hash_words([name_hash, 0])
    return word / 0xFFFFFFFF


def export_scene(depsgraph, width: int, height: int, border=None, reuse: Export | None = None) -> Export:
    """reuse: an earlier export of the same depsgraph whose meshes are still valid (no geometry change),
    so a transform or material edit converts no mesh again."""
    warn = Warnings()
    scene = depsgraph.scene
    desc = SceneDescription()
    material_index: dict = {}
    material_attributes: list = []  # per material: the mesh attributes its program reads
    mesh_index: dict = {}
    texture_cache = textures.TextureCache(desc.textures)

    def material_slot(mat) -> int:
        key = mat.name if mat is not None else None
        if key not in material_index:
            material_index[key] = len(desc.materials)
            desc.materials.append(materials.convert(mat, warn, texture_cache))
            program = desc.materials[-1].program
            material_attributes.append(set(attribute_names([program])))
        return material_index[key]

    for inst in depsgraph.object_instances:
        obj = inst.object
        if obj.type == "LIGHT":
            light = lights.convert(obj, np.array(inst.matrix_world, dtype=np.float64), warn)
            if light is not None:
                desc.lights.append(light)
            continue
        if obj.type in UNSUPPORTED_TYPES:
            warn(f"object '{obj.name}': {UNSUPPORTED_TYPES[obj.type]} are not rendered by cudapt; skipped")
            continue
        if obj.type not in {"MESH", "CURVE", "SURFACE", "META", "FONT"}:
            continue
        visibility = instance_visibility(obj, warn)
        matrix = np.array(inst.matrix_world, dtype=np.float64)
        if not np.all(np.isfinite(matrix)):
            warn(f"object '{obj.name}': transform is not finite; skipped")
            continue
        if abs(np.linalg.det(matrix[:3, :3])) < 1e-300:
            continue  # scaled to nothing: not rendered
        slots = [material_slot(s.material) for s in obj.material_slots] or [material_slot(None)]
        # One mesh per evaluated source: instances of an object share it, and so do objects without
        # modifiers that link the same mesh datablock (linked duplicates); modifiers make it the object's own.
        original = obj.original
        if not inst.is_instance and not original.modifiers and original.data is not None:
            key = ("data", original.data.name)
        else:
            key = ("object", obj.name)
        # The attributes its materials read are exported with it (another set: another mesh).
        wanted = sorted(set().union(*(material_attributes[s] for s in slots)))
        if wanted:
            key += (tuple(wanted),)
        if key not in mesh_index and reuse is not None and key in reuse.mesh_keys:
            mesh_index[key] = len(desc.meshes)
            desc.meshes.append(reuse.description.meshes[reuse.mesh_keys[key]])
        if key not in mesh_index:
            mesh = meshes.convert(obj, warn, wanted)
            mesh_index[key] = len(desc.meshes) if mesh is not None else None
            if mesh is not None:
                desc.meshes.append(mesh)
        m = mesh_index[key]
        if m is None:
            continue
        mesh = desc.meshes[m]
        if mesh.material_ids is not None and mesh.material_ids.max() >= len(slots):
            mesh.material_ids = np.minimum(mesh.material_ids, len(slots) - 1)
        desc.instances.append(Instance(name=obj.name, shape=m, to_world=matrix, materials=slots, **visibility,
                                       color=tuple(float(c) for c in obj.color), pass_index=int(obj.pass_index),
                                       random=object_random(inst)))
    if scene.render.use_motion_blur:
        warn("Motion Blur is not modelled: the frame is rendered at its own instant")
    if getattr(getattr(scene, "cycles", None), "use_fast_gi", False):
        warn("Fast GI Approximation is not modelled: indirect light is path traced in full")
    desc.camera = camera.convert(scene, width, height, border, warn)
    desc.world = world.convert(scene.world, warn, texture_cache)
    return Export(desc, warn.messages, {k: v for k, v in mesh_index.items() if v is not None})
