"""A production-sized benchmark scene made here with numpy (no third-party data): a forest on a
heightfield under a procedural sky — a few high-polygon meshes (trees, rocks) placed thousands of times,
a few hundred materials each with its own texture, hundreds of lamps and emissive lanterns — and the
same scene made unique (every placement baked into world-space triangles) up to a triangle budget.
Issue 20 item 4; bench/production.py measures it.

  forest(scale=1.0)                      # SceneDescription, ~125M triangles through instancing at scale 1
  unique(desc, max_triangles=30_000_000)  # the same, instances baked, as far as the budget goes
"""
from __future__ import annotations

import math

import numpy as np

from cudapt.scene import Camera, Instance, Light, Material, Mesh, SceneDescription, Texture, World

GROUND_SIZE = 400.0  # metres across


def _grid_mesh(name, rows, cols, point, uv_scale=1.0):
    """A (rows+1) x (cols+1) vertex grid through point(u, v) (arrays in [0, 1]) with UVs, as a Mesh."""
    u, v = np.meshgrid(np.linspace(0, 1, cols + 1), np.linspace(0, 1, rows + 1))
    positions = point(u, v).reshape(-1, 3).astype(np.float32)
    i = np.arange((rows + 1) * (cols + 1)).reshape(rows + 1, cols + 1)[:-1, :-1].ravel()
    indices = np.concatenate([np.stack([i, i + 1, i + cols + 2], 1), np.stack([i, i + cols + 2, i + cols + 1], 1)])
    uv = (np.stack([u, v], -1).reshape(-1, 2) * uv_scale).astype(np.float32)
    return Mesh(name=name, positions=positions, indices=indices.astype(np.int32), uvs=uv[indices])


def _bumpy_sphere(name, rings, seed, radius=1.0, bump=0.15, squash=1.0):
    """A UV sphere of 2 x rings x (2 rings) triangles, its radius varied by a few random sine waves."""
    rng = np.random.default_rng(seed)
    waves = rng.normal(size=(6, 3)) * 3.0
    phases = rng.uniform(0, 2 * math.pi, 6)

    def point(u, v):
        theta, phi = v * math.pi, u * 2 * math.pi
        d = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], -1)
        r = radius * (1 + bump * np.mean(np.sin(d @ waves.T + phases), axis=-1))
        return d * r[..., None] * np.array([1.0, 1.0, squash])
    return _grid_mesh(name, rings, 2 * rings, point, uv_scale=4.0)


def _tree(name, rings, seed):
    """A trunk (slot 0) under a bumpy canopy (slot 1): about 4 rings^2 triangles."""
    trunk = _grid_mesh("trunk", 12, 24, lambda u, v: np.stack(
        [0.25 * np.cos(u * 2 * math.pi), 0.25 * np.sin(u * 2 * math.pi), v * 3.0], -1), uv_scale=2.0)
    canopy = _bumpy_sphere("canopy", rings, seed, radius=2.0, bump=0.2, squash=1.3)
    canopy.positions = canopy.positions + np.float32([0, 0, 4.5])
    offset = len(trunk.positions)
    return Mesh(name=name, positions=np.concatenate([trunk.positions, canopy.positions]),
                indices=np.concatenate([trunk.indices, canopy.indices + offset]),
                uvs=np.concatenate([trunk.uvs, canopy.uvs]),
                material_ids=np.concatenate([np.zeros(len(trunk.indices), np.int32),
                                             np.ones(len(canopy.indices), np.int32)]))


def _height(x, y):
    return 3.0 * np.sin(x / 37.0) * np.cos(y / 29.0) + 1.5 * np.sin((x + y) / 13.0)


def _texture(name, rng, tint, size=64):
    """A noisy tinted image (linear RGB), a few octaves of random sines."""
    y, x = np.mgrid[0:size, 0:size] / size * 2 * math.pi
    value = sum(np.sin(rng.integers(1, 8) * x + rng.uniform(0, 6)) * np.sin(rng.integers(1, 8) * y + rng.uniform(0, 6))
                / (k + 1) for k in range(4))
    value = 0.6 + 0.25 * value / 2.1
    return Texture(name=name, image=(value[..., None] * np.asarray(tint, np.float32)).astype(np.float32))


def _sky(width=512, height=256):
    """An equirectangular sky: blue above, pale at the horizon, a bright sun 30 degrees up."""
    v = (np.arange(height) + 0.5) / height
    u = (np.arange(width) + 0.5) / width
    elevation = (0.5 - v)[:, None] * math.pi
    sky = np.zeros((height, width, 3), np.float32)
    up = np.clip(np.sin(elevation), 0, 1)
    sky[...] = (np.array([0.9, 0.95, 1.0]) * (1 - up[..., None]) + np.array([0.25, 0.45, 0.9]) * up[..., None])
    sky[elevation[:, 0] < 0] = (0.2, 0.18, 0.15)
    azimuth = (u - 0.5)[None, :] * 2 * math.pi
    sun = np.cos(elevation - math.radians(30)) * np.cos(azimuth - 1.0)
    sky[sun > math.cos(math.radians(1.5))] = (4000.0, 3800.0, 3400.0)
    return sky


def _placement(x, y, z, angle, scale):
    m = np.eye(4)
    c, s = math.cos(angle), math.sin(angle)
    m[:3, :3] = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) * scale
    m[:3, 3] = (x, y, z)
    return m


def forest(scale: float = 1.0, seed: int = 0, peer: bool = False) -> SceneDescription:
    """The instanced forest. scale multiplies the number of placements (and lamps). peer: the variant
    another renderer loads the same way (bench/production.py): no emissive lanterns (instanced emitters),
    one untextured diffuse material per mesh part, point lamps of no radius, a constant sky and a sun
    lamp instead of the sky image."""
    rng = np.random.default_rng(seed)
    desc = SceneDescription()
    ground = _grid_mesh("ground", 700, 700, lambda u, v: np.stack(
        [(u - 0.5) * GROUND_SIZE, (v - 0.5) * GROUND_SIZE, _height((u - 0.5) * GROUND_SIZE, (v - 0.5) * GROUND_SIZE)], -1),
        uv_scale=80.0)
    desc.meshes = [ground, _tree("tree_a", 110, 1), _tree("tree_b", 90, 2), _tree("tree_c", 70, 3),
                   _bumpy_sphere("rock_a", 40, 4, bump=0.3, squash=0.6), _bumpy_sphere("rock_b", 30, 5, bump=0.4, squash=0.5)]
    kinds = {"bark": (0.35, 0.22, 0.12), "leaf": (0.12, 0.35, 0.08), "rock": (0.4, 0.4, 0.38), "ground": (0.25, 0.3, 0.12)}
    counts = {"bark": 100, "leaf": 100, "rock": 60, "ground": 40}
    first = {}
    for kind, tint in kinds.items():
        first[kind] = len(desc.materials)
        for k in range(counts[kind]):
            if not peer:
                desc.textures.append(_texture(f"{kind}_{k}", rng, tint))
            if peer:
                desc.materials.append(Material(name=f"{kind}_{k}", base_color=tuple(float(c) * 0.6 for c in tint)))
            else:
                desc.materials.append(Material(name=f"{kind}_{k}", kind="principled" if kind == "leaf" else "diffuse",
                                               roughness=0.6, textures={"base_color": len(desc.textures) - 1}))
    desc.materials.append(Material(name="lantern", kind="emission", emission=(40.0, 28.0, 12.0)))
    lantern_material = len(desc.materials) - 1
    desc.instances.append(Instance(name="ground", shape=0, to_world=np.eye(4), materials=[first["ground"]]))

    def pick(kind):
        return first[kind] + (0 if peer else int(rng.integers(counts[kind])))

    def scatter(count):
        x, y = rng.uniform(-0.45, 0.45, (2, count)) * GROUND_SIZE
        return x, y, _height(x, y)
    x, y, z = scatter(int(3000 * scale))
    for k in range(len(x)):
        mesh = 1 + k % 3
        desc.instances.append(Instance(name=f"tree{k}", shape=mesh, to_world=_placement(x[k], y[k], z[k] - 0.2,
                                       rng.uniform(0, 6.3), rng.uniform(0.7, 1.4)),
                                       materials=[pick("bark"), pick("leaf")]))
    x, y, z = scatter(int(2000 * scale))
    for k in range(len(x)):
        desc.instances.append(Instance(name=f"rock{k}", shape=4 + k % 2, to_world=_placement(
            x[k], y[k], z[k], rng.uniform(0, 6.3), rng.uniform(0.3, 1.5)), materials=[pick("rock")]))
    x, y, z = scatter(int(150 * scale))
    for k in range(len(x)):  # lamps on posts: a point lamp each, and (lanterns) a glowing ball beside it
        desc.lights.append(Light(name=f"lamp{k}", kind="point", to_world=_placement(x[k], y[k], z[k] + 2.5, 0, 1),
                                 color=(1.0, 0.8, 0.5), power=300.0, radius=0.0 if peer else 0.1))
        if not peer:
            if "lantern" not in [m.name for m in desc.meshes]:
                desc.meshes.append(_bumpy_sphere("lantern", 8, 6, radius=0.2, bump=0.0))
            desc.instances.append(Instance(name=f"lantern{k}", shape=len(desc.meshes) - 1,
                                           to_world=_placement(x[k] + 0.5, y[k], z[k] + 2.0, 0, 1),
                                           materials=[lantern_material]))
    if peer:
        desc.world = World(color=(0.5, 0.6, 0.8))
        sun = np.eye(4)
        sun[:3, 2] = (math.cos(math.radians(30)) * math.cos(1.0), math.cos(math.radians(30)) * math.sin(1.0),
                      math.sin(math.radians(30)))  # its -Z axis points away from the sun
        sun[:3, 0] = np.cross([0, 0, 1.0], sun[:3, 2]) / np.linalg.norm(np.cross([0, 0, 1.0], sun[:3, 2]))
        sun[:3, 1] = np.cross(sun[:3, 2], sun[:3, 0])
        desc.lights.append(Light(name="sun", kind="sun", to_world=sun, power=3.0))
    else:
        desc.world = World(image=_sky(), strength=1.0)
    eye = np.array([-GROUND_SIZE * 0.3, -GROUND_SIZE * 0.3, 25.0])
    forward = np.array([GROUND_SIZE * 0.2, GROUND_SIZE * 0.2, 0.0]) - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    cam = np.eye(4)
    cam[:3, 0], cam[:3, 1], cam[:3, 2], cam[:3, 3] = right, up, -forward, eye
    desc.camera = Camera(to_world=cam, window=(-0.7, 0.7, -0.39, 0.39))
    return desc


def triangles(desc: SceneDescription) -> tuple[int, int]:
    """(triangles stored in meshes, triangles placed: summed over instances)."""
    stored = sum(len(m.indices) for m in desc.meshes)
    placed = sum(len(desc.meshes[i.shape].indices) for i in desc.instances if not isinstance(i.shape, str))
    return stored, placed


def unique(desc: SceneDescription, max_triangles: int = 30_000_000) -> SceneDescription:
    """The same scene with every mesh placement baked into world space — one mesh per original mesh,
    each placement's materials its own slots — taking placements in order until max_triangles."""
    out = SceneDescription(materials=desc.materials, textures=desc.textures, lights=desc.lights,
                           camera=desc.camera, world=desc.world)
    groups: dict[int, list] = {}
    total = 0
    for inst in desc.instances:
        mesh = desc.meshes[inst.shape]
        if total + len(mesh.indices) > max_triangles:
            break
        total += len(mesh.indices)
        groups.setdefault(inst.shape, []).append(inst)
    for shape, placed in groups.items():
        mesh = desc.meshes[shape]
        slots = max(1, len(placed[0].materials))
        ids = mesh.material_ids if mesh.material_ids is not None else np.zeros(len(mesh.indices), np.int32)
        positions, indices, material_ids, materials = [], [], [], []
        for k, inst in enumerate(placed):
            m = np.asarray(inst.to_world)
            positions.append((mesh.positions @ m[:3, :3].T + m[:3, 3]).astype(np.float32))
            indices.append(mesh.indices + k * len(mesh.positions))
            material_ids.append(ids + k * slots)
            materials.extend(inst.materials)
        out.meshes.append(Mesh(name=mesh.name, positions=np.concatenate(positions), indices=np.concatenate(indices),
                               uvs=np.concatenate([mesh.uvs] * len(placed)) if mesh.uvs is not None else None,
                               material_ids=np.concatenate(material_ids).astype(np.int32)))
        out.instances.append(Instance(name=mesh.name, shape=len(out.meshes) - 1, to_world=np.eye(4), materials=materials))
    return out
