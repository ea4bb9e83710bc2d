"""Film exposure (Cycles' Film > Exposure): the image read from the film is scaled, its alpha is not, on
both ways the image leaves (streamed passes and the final image)."""
import numpy as np

from tests.numerics.test_film_transparent import ball_in_the_sky, render


def test_exposure_scales_the_image_and_not_alpha():
    desc = ball_in_the_sky()
    plain, _ = render(desc, render_passes=True, film_transparent=True)
    bright, updates = render(desc, render_passes=True, film_transparent=True, exposure=2.0)
    np.testing.assert_allclose(bright[..., :3], 2.0 * plain[..., :3], rtol=1e-6)
    np.testing.assert_array_equal(bright[..., 3], plain[..., 3])
    streamed = updates[-1][4]  # the last progressive pass is the whole image
    np.testing.assert_array_equal(streamed, bright)
    dark, _ = render(desc, exposure=0.0)
    assert np.all(dark[..., :3] == 0.0) and np.all(dark[..., 3] == 1.0)
