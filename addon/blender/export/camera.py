"""The scene camera as Cycles sees it: perspective or orthographic, sensor fit, focal length or
orthographic scale, shift, clipping, depth of field."""
from __future__ import annotations

import math

import numpy as np

from ...scene import Camera


def convert(scene, width: int, height: int, border, warn) -> Camera:
    """border: (min_x, max_x, min_y, max_y) as fractions of the frame (Blender's, y up) or None."""
    cam_obj = scene.camera
    aspect = width / height
    if cam_obj is None or cam_obj.type != "CAMERA":
        warn("scene has no camera: rendering from the origin looking down -Z")
        half = math.tan(math.radians(25.0))
        return Camera(window=(-half * aspect, half * aspect, -half, half))
    cam = cam_obj.data
    to_world = np.array(cam_obj.matrix_world, dtype=np.float64)
    # Remove scale from the camera frame: only its orientation and position matter.
    for c in range(3):
        n = np.linalg.norm(to_world[:3, c])
        if n > 0:
            to_world[:3, c] /= n
    orthographic = cam.type == "ORTHO"
    if cam.type not in ("PERSP", "ORTHO"):
        warn(f"camera '{cam_obj.name}': {cam.type} cameras are not supported; rendered as perspective")
    sensor = cam.sensor_height if cam.sensor_fit == "VERTICAL" else cam.sensor_width
    fit = cam.sensor_fit
    if fit == "AUTO":
        fit = "HORIZONTAL" if aspect >= 1 else "VERTICAL"
    if sensor <= 0 or cam.lens <= 0:
        warn(f"camera '{cam_obj.name}': sensor size and focal length must be positive; using 36 mm / 50 mm")
        sensor, lens = 36.0, 50.0
    else:
        lens = cam.lens
    if orthographic:  # the fitted axis spans ortho_scale scene units
        if not cam.ortho_scale > 0:
            warn(f"camera '{cam_obj.name}': orthographic scale must be positive; using 1")
        half_fit = (cam.ortho_scale if cam.ortho_scale > 0 else 1.0) / 2.0
    else:
        half_fit = sensor / (2.0 * lens)  # tan(fov / 2) along the fitted axis
    if fit == "HORIZONTAL":
        half_w, half_h = half_fit, half_fit / aspect
    else:
        half_w, half_h = half_fit * aspect, half_fit
    # Shift is a fraction of the fitted dimension.
    full_fit = 2.0 * half_fit
    sx, sy = cam.shift_x * full_fit, cam.shift_y * full_fit
    left, right, bottom, top = -half_w + sx, half_w + sx, -half_h + sy, half_h + sy
    if border is not None:
        bx0, bx1, by0, by1 = border
        left, right = left + (right - left) * bx0, left + (right - left) * bx1
        bottom, top = bottom + (top - bottom) * by0, bottom + (top - bottom) * by1
    result = Camera(to_world=to_world, window=(left, right, bottom, top), clip=(cam.clip_start, cam.clip_end),
                    orthographic=orthographic)
    if cam.dof.use_dof:
        fstop = cam.dof.aperture_fstop
        if fstop > 0:
            result.lens_radius = (lens / 1000.0) / (2.0 * fstop)
        focus = cam.dof.focus_distance
        if cam.dof.focus_object is not None:
            target = np.array(cam.dof.focus_object.matrix_world.translation)
            focus = float(np.dot(target - to_world[:3, 3], -to_world[:3, 2]))
        result.focus_distance = max(focus, 1e-6)
    return result
