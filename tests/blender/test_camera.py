"""Orthographic cameras: the scene camera (ortho scale, sensor fit, shift) and the viewport's
orthographic views."""

import bpy
import numpy as np
import pytest
from mathutils import Matrix

import blender_scenes
from cudapt.blender import export
from cudapt.blender.viewport_sync import view_camera
from tests.blender.conftest import render_to_array


def test_orthographic_camera_exports_its_scale_and_renders_true_sizes(tmp_path):
    scene = blender_scenes.world_lit()  # 64 x 48; a ball of radius 1 seen from 7.6 units
    cam = scene.camera.data
    cam.type, cam.ortho_scale, cam.shift_x = "ORTHO", 8.0, 0.1
    exported = export.export_scene(bpy.context.evaluated_depsgraph_get(), 64, 48)
    camera = exported.description.camera
    assert camera.orthographic
    # The wider axis spans ortho_scale units; the shift is a fraction of it.
    np.testing.assert_allclose(camera.window, (-4 + 0.8, 4 + 0.8, -3, 3), atol=1e-6)
    assert not any("camera" in w for w in exported.warnings)
    cam.shift_x = 0.0
    scene.cudapt.samples, scene.cudapt.device = 16, "CPU"
    image = render_to_array(tmp_path, scene)
    # The orange ball (red well above blue) is 2 units wide: 16 of the 64 pixels across 8 units (a 50 mm
    # perspective from this distance would make it about 23).
    orange = (image[..., 0] - image[..., 2]) > 0.15
    assert orange.sum(axis=1).max() == pytest.approx(16, abs=1.5)


def ortho_projection(left, right, bottom, top, near, far) -> Matrix:
    p = np.zeros((4, 4))
    p[0, 0], p[0, 3] = 2 / (right - left), -(right + left) / (right - left)
    p[1, 1], p[1, 3] = 2 / (top - bottom), -(top + bottom) / (top - bottom)
    p[2, 2], p[2, 3] = -2 / (far - near), -(far + near) / (far - near)
    p[3, 3] = 1
    return Matrix(p.tolist())


class OrthoView:
    """What a 3D viewport's region_data gives view_camera in an orthographic view."""
    is_perspective = False

    def __init__(self, eye_z, window, near, far):
        self.view_matrix = Matrix.Translation((0.0, 0.0, -eye_z))  # the view at (0, 0, eye_z) looking down -z
        self.window_matrix = ortho_projection(*window, near, far)


def test_orthographic_viewport_starts_its_rays_at_the_near_plane_behind_the_view():
    # Blender's orthographic views clip from behind their origin (a negative near distance).
    camera = view_camera(OrthoView(10.0, (-2.0, 4.0, -2.0, 1.0), -5.0, 20.0))
    assert camera.orthographic
    np.testing.assert_allclose(camera.window, (-2, 4, -2, 1), atol=1e-6)
    np.testing.assert_allclose(camera.to_world[:3, 3], (0, 0, 15), atol=1e-6)
    np.testing.assert_allclose(camera.to_world[:3, 2], (0, 0, 1), atol=1e-12)
    assert camera.clip == pytest.approx((0.0, 25.0))
    ahead = view_camera(OrthoView(10.0, (-1.0, 1.0, -1.0, 1.0), 0.5, 20.0))  # near plane in front: kept
    np.testing.assert_allclose(ahead.to_world[:3, 3], (0, 0, 10), atol=1e-6)
    assert ahead.clip == pytest.approx((0.5, 20.0))
