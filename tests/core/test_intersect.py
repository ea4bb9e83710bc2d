"""Ray-primitive tests through the shared code (probes) and through whole-scene traversal."""
import numpy as np
import pytest

from cudapt import _core
from cudapt._core import probes


def test_triangle_hit_and_barycentrics():
    hit = probes.intersect_triangle([0.2, 0.3, 1], [0, 0, -1], [0, 0, 0], [1, 0, 0], [0, 1, 0])
    t, b0, b1, b2 = hit
    assert t == pytest.approx(1.0)
    assert (b1, b2) == pytest.approx((0.2, 0.3))
    assert b0 == pytest.approx(0.5)


def test_triangle_miss_behind_and_outside():
    assert probes.intersect_triangle([0.2, 0.3, -1], [0, 0, -1], [0, 0, 0], [1, 0, 0], [0, 1, 0]) is None
    assert probes.intersect_triangle([0.8, 0.8, 1], [0, 0, -1], [0, 0, 0], [1, 0, 0], [0, 1, 0]) is None


def test_triangle_both_windings_hit():
    assert probes.intersect_triangle([0.2, 0.2, 1], [0, 0, -1], [0, 0, 0], [0, 1, 0], [1, 0, 0]) is not None


def test_watertight_shared_edge():
    """Rays aimed exactly at the diagonal shared by two triangles never pass between them."""
    a, b, c, d = [0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]
    rng = np.random.default_rng(3)
    for s in rng.random(2000):
        origin = [float(s), float(s), 1.0]
        direction = [float(x) for x in rng.normal(0, 1e-3, 2)] + [-1.0]
        p = np.array(origin) + np.array(direction)  # where it lands at z = 0 is near the diagonal
        if not (0 < p[0] < 1 and 0 < p[1] < 1):
            continue
        h1 = probes.intersect_triangle(origin, direction, a, b, c)
        h2 = probes.intersect_triangle(origin, direction, a, c, d)
        assert h1 is not None or h2 is not None


def scene_with(shape, to_world):
    s = _core.Scene()
    s.add_material("m", "diffuse")
    s.add_instance("obj", shape, np.asarray(to_world, dtype=np.float64), [0])
    s.set_camera(np.eye(4), [-1, 1, -1, 1])
    return s


def test_sphere_box_quad_distances():
    o = np.array([[0.0, 0.0, 5.0]])
    d = np.array([[0.0, 0.0, -1.0]], dtype=np.float32)
    for shape, expected in [("sphere", 4.5), ("box", 4.5), ("quad", 5.0)]:
        t, inst = scene_with(shape, np.eye(4)).trace(o, d)
        assert t[0] == pytest.approx(expected, rel=1e-6), shape
        assert inst[0] == 0


def test_ray_starting_inside_box_hits_far_face():
    t, _ = scene_with("box", np.eye(4)).trace(np.array([[0.0, 0.0, 0.0]]), np.array([[1, 0, 0]], np.float32))
    assert t[0] == pytest.approx(0.5)


def test_scaled_rotated_sphere_is_an_ellipsoid():
    # diag(4, 2, 1) scaled unit-diameter sphere, rotated 90 degrees about z: semi-axes (1, 2, 0.5) in world x, y, z.
    rot = np.array([[0.0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    m = rot @ np.diag([4.0, 2.0, 1.0, 1.0])
    s = scene_with("sphere", m)
    o = np.array([[10.0, 0, 0], [0, 10.0, 0], [0, 0, 10.0]])
    d = np.array([[-1, 0, 0], [0, -1, 0], [0, 0, -1]], np.float32)
    t, _ = s.trace(o, d)
    np.testing.assert_allclose(t, [10 - 1.0, 10 - 2.0, 10 - 0.5], rtol=1e-6)


def test_any_hit_agrees_on_hit_or_miss():
    s = scene_with("sphere", np.eye(4))
    o = np.array([[0.0, 0, 5], [3.0, 0, 5]])
    d = np.array([[0, 0, -1], [0, 0, -1]], np.float32)
    t, inst = s.trace(o, d, any_hit=True)
    assert inst.tolist() == [0, -1]
