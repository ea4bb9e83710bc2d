"""The film's error estimate (its half buffer: every other sample of each pixel) against the true
relative MSE of the image to a converged reference. Measured (bench/NOTES.md v0.4.2): within 1.5x on
the Cornell box and the glass scene from 16 spp with independent samples; it misses on the lamp room
(0.06-0.4: its error is in rare bright samples both halves miss), somewhat on the HDRI scene, and with
Sobol points (which the halves, each a Sobol set of its own, do not describe) by up to 1.5x."""
import numpy as np
import pytest

from cudapt import native, scene_json
from tests.conftest import SCENES


@pytest.mark.parametrize("name", ["cornell", "glass"])
def test_estimate_tracks_the_true_error_across_the_spp_ladder(name):
    desc = scene_json.load(f"{SCENES}/{name}.json")
    scene = native.build(desc)
    settings = lambda spp, seed: native.settings_for(desc, device="cpu", width=48, height=48, samples=spp, seed=seed)
    reference, _ = native.render(scene, settings(4096, 99))
    ratios = []
    for spp in (16, 64, 256):
        image, stats = native.render(scene, settings(spp, 1))
        true = float(np.mean((image[..., :3] - reference[..., :3]) ** 2 / (reference[..., :3] ** 2 + 0.01)))
        ratios.append(stats["error_estimate"] / true)
    print(name, np.round(ratios, 2))
    assert all(1 / 1.5 < r < 1.5 for r in ratios), ratios


def test_no_estimate_before_two_samples():
    desc = scene_json.load(f"{SCENES}/cornell.json")
    scene = native.build(desc)
    _, one = native.render(scene, native.settings_for(desc, device="cpu", width=16, height=16, samples=1))
    assert one["error_estimate"] == 0.0
    _, many = native.render(scene, native.settings_for(desc, device="cpu", width=16, height=16, samples=8))
    assert many["error_estimate"] > 0.0
