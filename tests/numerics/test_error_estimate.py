"""The film's error estimate (its half buffer: Cycles' class-A half of each pixel's samples) against the
true relative MSE of the image to a converged reference. Measured (bench/NOTES.md v0.4.2, v0.4.3): within
1.5x on the Cornell box and the glass scene from 16 spp with independent samples, and from 64 spp with
Sobol points (1.22-1.38x: the halves, each stratified, still see more error than the whole set has);
it misses on the lamp room (0.06-0.4 with independent samples: its error is in rare bright samples both
halves miss) and somewhat on the HDRI scene."""
import numpy as np
import pytest

from cudapt import native, scene_json
from tests.conftest import SCENES


@pytest.mark.parametrize("name, sampler, ladder", [("cornell", "independent", (16, 64, 256)),
                                                   ("glass", "independent", (16, 64, 256)),
                                                   ("cornell", "sobol", (64, 256)), ("glass", "sobol", (64, 256))])
def test_estimate_tracks_the_true_error_across_the_spp_ladder(name, sampler, ladder):
    desc = scene_json.load(f"{SCENES}/{name}.json")
    scene = native.build(desc)
    settings = lambda spp, seed: native.settings_for(desc, device="cpu", width=48, height=48, samples=spp, seed=seed,
                                                     sampler=sampler)
    reference, _ = native.render(scene, native.settings_for(desc, device="cpu", width=48, height=48, samples=4096,
                                                            seed=99))
    ratios = []
    for spp in ladder:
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


def test_the_noise_pass_is_each_pixels_estimate():
    """The Noise pass: each pixel's estimated relMSE, whose mean is the image's estimate, and which is
    high where the true error is (the noisiest quarter of the pixels by the pass has the larger true error)."""
    from cudapt import _core
    desc = scene_json.load(f"{SCENES}/cornell.json")
    scene = native.build(desc)
    reference, _ = native.render(scene, native.settings_for(desc, device="cpu", width=48, height=48, samples=4096,
                                                            seed=99))
    renderer = _core.Renderer()
    renderer.start(scene, native.settings_for(desc, device="cpu", width=48, height=48, samples=64, seed=1))
    renderer.wait()
    noise, image = renderer.noise(), renderer.image()
    assert noise.shape == (48, 48) and np.all(np.isfinite(noise)) and noise.min() >= 0
    assert noise.mean() == pytest.approx(renderer.statistics()["error_estimate"], rel=1e-5)
    true = np.mean((image[..., :3] - reference[..., :3]) ** 2 / (reference[..., :3] ** 2 + 0.01), axis=-1)
    low, high = np.quantile(noise, [0.25, 0.75])
    assert true[noise >= high].mean() > 2 * true[noise <= low].mean()
