"""Pinhole and thin-lens camera rays, field of view, anti-aliasing jitter."""
import numpy as np
import pytest

from cudapt import native
from cudapt._core import probes
from cudapt.scene import Material, SceneDescription
from cudapt.settings import make_settings
from tests.conftest import camera_looking_at


def scene(**camera):
    desc = SceneDescription(materials=[Material("m")], camera=camera_looking_at((0, -5, 0), (0, 0, 0), **camera))
    return native.build(desc)


def test_pinhole_rays_share_the_eye_and_aa_jitters():
    s = scene()
    rays = probes.camera_rays(s, make_settings(width=8, height=8), 3, 4, 64)
    np.testing.assert_allclose(rays[:, 0], np.tile([0, -5, 0], (64, 1)), atol=1e-6)
    assert np.ptp(rays[:, 1], axis=0).max() > 1e-3  # jittered inside the pixel
    fixed = probes.camera_rays(s, make_settings(width=8, height=8, anti_aliasing=False), 3, 4, 16)
    assert np.ptp(fixed[:, 1], axis=0).max() == 0.0


def test_half_angle_field_of_view_at_the_top_edge():
    s = scene(half_fov_deg=30)
    settings = make_settings(width=1, height=1001, anti_aliasing=False)
    top = probes.camera_rays(s, settings, 0, 0, 1)[0, 1]
    # Row 0 is the top: the ray leaves about 30 degrees above the axis (+z is up).
    angle = np.degrees(np.arctan2(top[2], top[1]))
    assert angle == pytest.approx(30.0, abs=0.05)


def test_thin_lens_focuses_at_focus_distance():
    s = scene(lens_radius=0.3, focus_distance=4.0)
    settings = make_settings(width=16, height=16, anti_aliasing=False)
    rays = probes.camera_rays(s, settings, 5, 9, 128)
    origins, dirs = rays[:, 0], rays[:, 1]
    assert np.ptp(origins, axis=0).max() > 0.1  # spread over the lens
    # Every ray crosses the plane y = -5 + 4 (focus distance along the view axis) at the same point.
    t = (4.0) / dirs[:, 1]
    points = origins + t[:, None] * dirs
    assert np.ptp(points, axis=0).max() < 1e-4
    off = probes.camera_rays(s, make_settings(width=16, height=16, anti_aliasing=False, depth_of_field=False), 5, 9, 8)
    np.testing.assert_allclose(off[:, 0], np.tile([0, -5, 0], (8, 1)), atol=1e-6)


def ortho_scene(**camera):
    """An orthographic camera at (0, -5, 0) looking down +y, its window 4 x 2 scene units (x, z)."""
    from cudapt import transforms
    from cudapt.scene import Camera, Instance
    cam = Camera(to_world=transforms.look_at((0, -5, 0), (0, 0, 0), (0, 0, 1)), window=(-2, 2, -1, 1),
                 orthographic=True, **camera)
    desc = SceneDescription(materials=[Material("m")], instances=[Instance("ball", "sphere", np.eye(4), [0])],
                            camera=cam)
    return desc, native.build(desc)


def test_orthographic_rays_are_parallel_and_start_across_the_window():
    _, s = ortho_scene()
    settings = make_settings(width=4, height=2, anti_aliasing=False)
    for (x, y), start in {(0, 0): (-1.5, 0.5), (3, 0): (1.5, 0.5), (1, 1): (-0.5, -0.5)}.items():
        rays = probes.camera_rays(s, settings, x, y, 2)
        # Pixel centres of a 4 x 2 image on the 4 x 2 unit window (row 0 at the top: +z).
        np.testing.assert_allclose(rays[:, 0], np.tile([start[0], -5, start[1]], (2, 1)), atol=1e-6)
        np.testing.assert_allclose(rays[:, 1], np.tile([0, 1, 0], (2, 1)), atol=1e-6)


def test_orthographic_thin_lens_focuses_at_focus_distance():
    _, s = ortho_scene(lens_radius=0.2, focus_distance=3.0)
    rays = probes.camera_rays(s, make_settings(width=4, height=2, anti_aliasing=False), 3, 0, 128)
    origins, dirs = rays[:, 0], rays[:, 1]
    assert np.ptp(origins, axis=0).max() > 0.1
    points = origins + (3.0 / dirs[:, 1])[:, None] * dirs
    np.testing.assert_allclose(points, np.tile([1.5, -2, 0.5], (128, 1)), atol=1e-4)


def test_orthographic_render_shows_the_ball_at_its_size():
    """A unit sphere fills a disk of diameter 1 unit wherever it is along the axis (no perspective)."""
    from tests.conftest import render
    desc, _ = ortho_scene()
    desc.materials[0] = Material("glow", kind="emission", emission=(1.0, 1.0, 1.0))
    image, _ = render(desc, width=64, height=32, samples=4)
    covered = (image[..., 0] > 0.5).mean()
    # The disk's share of the 4 x 2 window: pi / 4 / 8.
    assert covered == pytest.approx(np.pi / 4 / 8, rel=0.08)
    desc.instances[0].to_world = np.diag([1.0, 1.0, 1.0, 1.0])
    desc.instances[0].to_world[1, 3] = 3.0  # farther from the camera: the same size
    far, _ = render(desc, width=64, height=32, samples=4)
    assert (far[..., 0] > 0.5).mean() == pytest.approx(covered, abs=0.005)
