"""Cycles' Time Limit: a render asked for far more samples than fit ends within 5% of the limit (after
the scene is built and uploaded), in whole-frame passes, every pixel with the same samples."""
import numpy as np
import pytest

from cudapt import native, scene_json
from tests.conftest import SCENES


@pytest.mark.parametrize("progressive", [True, False])
def test_render_ends_within_five_percent_of_the_limit(progressive):
    desc = scene_json.load(f"{SCENES}/cornell.json")
    scene = native.build(desc)
    settings = native.settings_for(desc, device="cpu", width=48, height=48, samples=10**6, time_limit=1.5,
                                   progressive=progressive)
    image, stats = native.render(scene, settings)
    assert stats["finished"] and not stats["cancelled"]
    assert abs(stats["seconds_render"] - 1.5) < 0.05 * 1.5, stats["seconds_render"]
    assert 0 < stats["samples_done"] < stats["samples_total"] and stats["samples_done"] % (48 * 48) == 0
    assert np.all(np.isfinite(image)) and image[..., :3].mean() > 0


def test_no_limit_renders_every_sample():
    desc = scene_json.load(f"{SCENES}/cornell.json")
    _, stats = native.render(native.build(desc), native.settings_for(desc, device="cpu", width=16, height=16,
                                                                       samples=8, time_limit=0.0))
    assert stats["samples_done"] == stats["samples_total"] == 16 * 16 * 8
