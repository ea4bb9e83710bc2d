import os

import numpy as np
import pytest

from cudapt import native
from cudapt.scene import Camera, Instance, Material, SceneDescription, World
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
