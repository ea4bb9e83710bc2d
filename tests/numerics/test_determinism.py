"""Same seed and settings give identical images whatever the threads, passes or tiles."""
import os

import numpy as np

from cudapt import native, scene_json
from cudapt.settings import make_settings
from tests.conftest import SCENES


def cornell(**kw):
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    return native.render(native.build(desc), make_settings(width=48, height=48, samples=8, device="cpu", **kw))[0]


def test_identical_whatever_the_thread_count():
    a = cornell(threads=1)
    assert np.array_equal(a, cornell(threads=2))
    assert np.array_equal(a, cornell(threads=3, tile_size=7))


def test_progressive_equals_one_shot_and_tiles_equal_full_frame():
    progressive = cornell(progressive=True)
    tiled = cornell(progressive=False, tile_size=16)
    one_tile = cornell(progressive=False, tile_size=4096)
    assert np.array_equal(progressive, tiled)
    assert np.array_equal(tiled, one_tile)


def test_seed_changes_the_noise_not_the_mean():
    a, b = cornell(seed=1), cornell(seed=2)
    assert not np.array_equal(a, b)
    assert abs(a[..., :3].mean() - b[..., :3].mean()) < 0.05 * a[..., :3].mean()
