"""4x4 float64 transforms (column vectors: p' = M @ p)."""
from __future__ import annotations

import numpy as np

# The seed's scene files are Y up; cudapt (like Blender) is Z up: (x, y, z) -> (x, -z, y).
Y_UP_TO_Z_UP = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])


def translate(t) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = t
    return m


def scale(s) -> np.ndarray:
    return np.diag([float(s[0]), float(s[1]), float(s[2]), 1.0])


def rotate_x(deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rotate_y(deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def rotate_z(deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def rotate_xyz(degrees) -> np.ndarray:
    """The seed's ROTAT: Rx @ Ry @ Rz, in degrees."""
    return rotate_x(degrees[0]) @ rotate_y(degrees[1]) @ rotate_z(degrees[2])


def trs(t, r, s) -> np.ndarray:
    return translate(t) @ rotate_xyz(r) @ scale(s)


def look_at(eye, target, up) -> np.ndarray:
    """Camera to_world: the camera looks down its -Z towards target, +Y towards up."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    back = eye - target
    if not np.all(np.isfinite(back)) or not np.isfinite(np.linalg.norm(back)):
        raise ValueError("EYE and LOOKAT are too far apart to form a view direction")
    if not np.linalg.norm(back) > 0:
        raise ValueError("EYE and LOOKAT coincide")
    back /= np.linalg.norm(back)
    right = np.cross(up, back)
    if not np.linalg.norm(right) > 1e-12:
        raise ValueError("UP is parallel to the view direction")
    right /= np.linalg.norm(right)
    true_up = np.cross(back, right)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, true_up, back, eye
    return m
