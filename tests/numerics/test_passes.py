"""The render passes beside Combined (Depth, Normal, Denoising Albedo, Denoising Normal) against what a
plane and a mirror must give, and passes leaving Combined unchanged."""
import numpy as np
import pytest

from cudapt import _core, native, transforms
from cudapt.scene import Instance, Material, SceneDescription
from tests.conftest import camera_looking_at
from tests.numerics.test_lights import ALBEDO, lamp, plane_scene


def render_with_passes(desc, **kw):
    r = _core.Renderer()
    r.start(native.build(desc), native.settings_for(desc, device="cpu", anti_aliasing=False, **kw))
    r.wait()
    return r.image(), r.passes()


def test_plane_depth_normal_and_albedo():
    # The plane z = 0 seen straight down from 3 m: depth 3 along the view axis, normal +z, albedo 0.5.
    desc = plane_scene(lamp("point", 2.0, power=50.0))
    image, passes = render_with_passes(desc, width=8, height=8, samples=2, render_passes=True)
    np.testing.assert_allclose(passes["Depth"][..., 0], 3.0, rtol=1e-5)
    np.testing.assert_allclose(passes["Normal"], np.broadcast_to([0, 0, 1], (8, 8, 3)), atol=1e-6)
    np.testing.assert_allclose(passes["Denoising Albedo"], ALBEDO, rtol=1e-6)
    np.testing.assert_allclose(passes["Denoising Normal"], passes["Normal"], atol=1e-6)
    # Combined is the same with passes off, and no passes come back then.
    plain, none = render_with_passes(desc, width=8, height=8, samples=2)
    assert none == {} and np.array_equal(image, plain)


def test_background_and_mirror():
    # A smooth mirror (tint 0.5) facing a diffuse wall (0.8): the denoiser sees through the mirror
    # (albedo 0.4, the wall's normal); depth and normal are the mirror's. Pixels past the mirror see the
    # black world: Cycles' background depth 1e10, zero normal and albedo.
    mirror = Material("mirror", kind="mirror", specular_color=(0.5, 0.5, 0.5))
    wall = Material("wall", base_color=(0.8, 0.8, 0.8))
    desc = SceneDescription(
        materials=[mirror, wall],
        instances=[Instance("mirror", "quad", transforms.scale((1, 1, 1)), [0]),
                   Instance("wall", "quad", transforms.translate((0, 0, 5)) @ transforms.rotate_x(180) @
                            transforms.scale((50, 50, 1)), [1])],
        camera=camera_looking_at((0, 0, 2), (0, 0, 0), up=(0, 1, 0), half_fov_deg=30))
    _, passes = render_with_passes(desc, width=16, height=16, samples=1, render_passes=True, max_depth=4)
    centre = (slice(7, 9), slice(7, 9))
    np.testing.assert_allclose(passes["Depth"][centre], 2.0, rtol=1e-5)
    np.testing.assert_allclose(passes["Normal"][centre], np.broadcast_to([0, 0, 1], (2, 2, 3)), atol=1e-6)
    np.testing.assert_allclose(passes["Denoising Albedo"][centre], 0.4, rtol=1e-5)
    np.testing.assert_allclose(passes["Denoising Normal"][centre], np.broadcast_to([0, 0, -1], (2, 2, 3)), atol=1e-6)
    corner = passes["Depth"][0, 0, 0]
    assert corner == pytest.approx(1e10) and not passes["Normal"][0, 0].any()
    assert not passes["Denoising Albedo"][0, 0].any()
