"""A transparent film (Blender's Film > Transparent): the world is left out behind the objects but
still lights them, and alpha is the share of a pixel's camera rays that hit something."""
import numpy as np
import pytest
from PIL import Image

from cudapt import _core, image_io, native
from cudapt.scene import Instance, Material, SceneDescription, World
from tests.conftest import camera_looking_at


def ball_in_the_sky():
    """A unit-diameter diffuse ball lit by a uniform sky, filling the middle of the frame."""
    return SceneDescription(materials=[Material("clay", base_color=(0.8, 0.5, 0.3))],
                            instances=[Instance("ball", "sphere", np.eye(4), [0])],
                            camera=camera_looking_at((0, -3, 0), (0, 0, 0), half_fov_deg=15),
                            world=World(color=(0.6, 0.7, 0.9)))


def render(desc, **kw):
    r = _core.Renderer()
    r.start(native.build(desc), native.settings_for(desc, device="cpu", width=32, height=32, samples=16, **kw))
    updates = []
    while r.running:
        updates += r.poll(0.05)
    r.wait()
    updates += r.poll(0.0)
    return r.image(), updates


def test_background_is_left_out_and_alpha_is_coverage():
    desc = ball_in_the_sky()
    opaque, _ = render(desc)
    clear, updates = render(desc, film_transparent=True)
    alpha = clear[..., 3]
    assert np.all(opaque[..., 3] == 1.0)
    assert alpha[0, 0] == 0.0 and alpha[16, 16] == 1.0
    # The ball (diameter 1 at 3 units, the window 2 tan 15 deg high) covers pi/4 (1 / (6 tan 15))^2.
    assert alpha.mean() == pytest.approx(np.pi / 4 / (6 * np.tan(np.radians(15))) ** 2, rel=0.05)
    assert np.all((0.0 <= alpha) & (alpha <= 1.0)) and 0.0 < alpha[alpha < 1].max()  # soft edges
    # Where no camera ray hit, nothing is added; where every one did, the sky lights the ball exactly
    # as on an opaque film (the same paths, the same numbers).
    assert np.all(clear[alpha == 0.0][:, :3] == 0.0)
    inside = alpha == 1.0
    assert np.array_equal(clear[inside], opaque[inside]) and clear[inside][:, :3].mean() > 0.1
    # Each streamed pass carries the alpha too: the last one is the final image.
    x, y, w, h, rgba, spp = updates[-1]
    assert (w, h, spp) == (32, 32, 16) and np.array_equal(rgba, clear)


def test_png_preview_keeps_straight_alpha(tmp_path):
    clear, _ = render(ball_in_the_sky(), film_transparent=True)
    path = str(tmp_path / "ball.png")
    image_io.write_png(path, clear)
    png = np.asarray(Image.open(path))
    assert png.shape == (32, 32, 4)
    np.testing.assert_array_equal(png[..., 3], (clear[..., 3] * 255 + 0.5).astype(np.uint8))
    # An edge pixel's colour is the ball's, not darkened by its coverage.
    edge = np.argwhere((clear[..., 3] > 0.2) & (clear[..., 3] < 0.8))[0]
    straight = clear[tuple(edge)][:3] / clear[tuple(edge)][3]
    np.testing.assert_array_equal(png[tuple(edge)][:3], image_io.to_srgb8(straight[None, None])[0, 0])
    opaque, _ = render(ball_in_the_sky())
    image_io.write_png(path, opaque)
    assert np.asarray(Image.open(path)).shape == (32, 32, 3)
