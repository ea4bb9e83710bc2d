"""Environment lookup: Cycles' orientation, bilinear filtering, strength and rotation."""
import numpy as np
import pytest

from cudapt.scene import Material, SceneDescription, World
from tests.conftest import camera_looking_at, render


def sky_scene(image, strength=1.0, rotation=None, target=(0, 0, 1)):
    return SceneDescription(materials=[Material("m")],
                            camera=camera_looking_at((0, 0, 0), target, up=(0, 1, 0) if target[2] else (0, 0, 1),
                                                     half_fov_deg=1.0),
                            world=World(image=image, strength=strength,
                                        rotation=np.eye(3) if rotation is None else rotation))


def halves():
    img = np.zeros((16, 32, 3), np.float32)
    img[:8] = (1.0, 0.0, 0.0)  # top rows: the sky (+z)
    img[8:] = (0.0, 0.0, 1.0)
    return img


def test_top_rows_are_up_and_strength_scales():
    up, _ = render(sky_scene(halves(), strength=2.0), width=4, height=4, samples=4)
    np.testing.assert_allclose(up[..., :3].mean(axis=(0, 1)), (2.0, 0.0, 0.0), atol=1e-6)
    down, _ = render(sky_scene(halves(), target=(0, 0, -1)), width=4, height=4, samples=4)
    np.testing.assert_allclose(down[..., :3].mean(axis=(0, 1)), (0.0, 0.0, 1.0), atol=1e-6)


def test_u_follows_cycles_convention():
    # u = 0.5 - atan2(y, x) / 2pi: looking along +x samples the middle column, along +y the column at u = 0.25.
    img = np.zeros((8, 64, 3), np.float32)
    img[:, :, 0] = (np.arange(64) + 0.5) / 64  # red = u at texel centres
    for target, u in [((1, 0, 0), 0.5), ((0, 1, 0), 0.25), ((0, -1, 0), 0.75)]:
        image, _ = render(sky_scene(img, target=target), width=1, height=1, samples=1, anti_aliasing=False)
        assert image[0, 0, 0] == pytest.approx(u, abs=1e-3)


def test_rotation_turns_the_map():
    # Rotating the map by +90 degrees about z brings what was at +x to +y.
    img = np.zeros((8, 64, 3), np.float32)
    img[:, :, 0] = (np.arange(64) + 0.5) / 64
    rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    image, _ = render(sky_scene(img, rotation=rz, target=(0, 1, 0)), width=1, height=1, samples=1,
                      anti_aliasing=False)
    assert image[0, 0, 0] == pytest.approx(0.5, abs=1e-3)
