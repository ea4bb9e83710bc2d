import os

import numpy as np
import pytest

from cudapt import native
from cudapt.scene import Camera, Instance, Material, Mesh, SceneDescription, World
from cudapt.settings import make_settings
from cudapt import transforms

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "scenes")
ASSETS = os.path.normpath(os.path.join(ROOT, "..", "shared", "assets"))


@pytest.fixture
def assets():
    """The third-party assets folder beside the checkout; tests using it skip where it is absent."""
    if not os.path.isdir(ASSETS):
        pytest.skip(f"third-party assets not found at {ASSETS} (../shared/assets beside the checkout)")
    return ASSETS


def camera_looking_at(eye, target, up=(0, 0, 1), half_fov_deg=30.0, aspect=1.0, **kw):
    t = np.tan(np.radians(half_fov_deg))
    return Camera(to_world=transforms.look_at(eye, target, up), window=(-t * aspect, t * aspect, -t, t), **kw)


def sphere_mesh(name="sphere", rings=24, radius=0.5) -> Mesh:
    """A smooth UV sphere of 4 rings x rings triangles about the origin; material slot 1 on the upper half."""
    theta, phi = np.linspace(0, np.pi, rings + 1), np.linspace(0, 2 * np.pi, 2 * rings + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    unit = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], axis=-1).reshape(-1, 3)
    row = 2 * rings + 1
    quads = [(i * row + j, (i + 1) * row + j, i * row + j + 1, (i + 1) * row + j + 1)
             for i in range(rings) for j in range(2 * rings)]
    indices = np.array([tri for a, c, b, d in quads for tri in ((a, c, b), (b, c, d))], np.int32)
    normals = unit[indices].astype(np.float32)
    slots = (unit[indices].mean(axis=1)[:, 2] > 0).astype(np.int32)
    return Mesh(name, (radius * unit).astype(np.float32), indices, normals=normals, material_ids=slots)


def furnace_scene(material: Material, radiance=1.0) -> SceneDescription:
    """A unit-diameter sphere of `material` inside a uniform environment."""
    return SceneDescription(
        materials=[material],
        instances=[Instance("ball", "sphere", np.eye(4), [0])],
        camera=camera_looking_at((0, -3, 0), (0, 0, 0), half_fov_deg=12),
        world=World(color=(radiance, radiance, radiance)),
    )


def render(desc: SceneDescription, **settings):
    settings.setdefault("device", "cpu")
    image, stats = native.render(native.build(desc), make_settings(**settings))
    return image, stats
