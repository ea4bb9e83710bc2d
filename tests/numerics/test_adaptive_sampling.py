"""Adaptive sampling as Cycles': pixels whose two half buffers agree stop taking samples, checked every 16
samples after Min Samples, their neighbours kept sampling with the ones that go on. It must save samples
where the image is smooth, leave the converged image unbiased, and follow Cycles' schedule and rule."""
import json

import numpy as np
import pytest

from cudapt import _core, native, scene_json
from cudapt.settings import make_settings
from tests.conftest import SCENES


def _flat_scene(tmp_path):
    """A camera facing a large emitting wall: every sample of every pixel is the same."""
    scene = {"Materials": {"light": {"TYPE": "Emitting", "RGB": [1.0, 0.8, 0.6], "EMITTANCE": 2.0}},
             "Camera": {"RES": [24, 16], "FOVY": 30, "ITERATIONS": 8, "DEPTH": 4, "FILE": "flat",
                        "EYE": [0, 0, 5], "LOOKAT": [0, 0, 0], "UP": [0, 1, 0]},
             "Objects": [{"TYPE": "cube", "MATERIAL": "light", "TRANS": [0, 0, -1], "ROTAT": [0, 0, 0],
                          "SCALE": [40, 40, 0.1]}]}
    path = tmp_path / "flat.json"
    path.write_text(json.dumps(scene))
    return scene_json.load(str(path))


def _render(desc, device="cpu", **kw):
    """The image, statistics and per-pixel sample counts of a render."""
    settings = native.settings_for(desc, device=device, **kw)
    renderer = _core.Renderer()
    renderer.start(native.build(desc), settings)
    renderer.wait()
    return renderer.image(), renderer.statistics(), renderer.sample_counts()


def test_schedule_follows_cycles():
    auto = _core.probes.adaptive_schedule(make_settings({"samples": 200, "adaptive_sampling": True}))
    # threshold 0.01: min samples ceil(16 / 0.01^0.3) = 64, first check after ((64 + 1) | 15) + 1 = 80
    use, threshold, min_samples, checks = auto
    assert use and threshold == pytest.approx(0.05) and min_samples == 64
    assert checks == [80, 96, 112, 128, 144, 160, 176, 192]
    _, threshold, min_samples, checks = _core.probes.adaptive_schedule(make_settings(
        {"samples": 64, "adaptive_sampling": True, "adaptive_threshold": 0.0, "adaptive_min_samples": 20}))
    assert threshold == pytest.approx(5 * 1 / 64) and min_samples == 20 and checks == [32, 48]
    _, threshold, _, _ = _core.probes.adaptive_schedule(make_settings(
        {"samples": 5000, "adaptive_sampling": True, "adaptive_threshold": 0.0}))
    assert threshold == pytest.approx(5 * 0.001)  # automatic: never below 0.001
    assert not _core.probes.adaptive_schedule(make_settings({"samples": 200}))[0]


def test_pixel_rule_is_cycles_stopping_condition():
    # mean 0.2 per channel over 64 samples; the half buffer's mean differs by d in each channel:
    # error = 3 d / (0.0001 + sqrt(0.6)); threshold 0.05 is met for d below about 0.0129
    def converged(d, exposure=1.0):
        return _core.probes.pixel_converged([0.2 * 64] * 3, 64, [(0.2 + d) * 32] * 3, 32, exposure, 0.05)
    assert converged(0.012) and not converged(0.014)
    assert not converged(0.012, exposure=4.0)  # noise is judged as the image is seen
    bright = lambda d: _core.probes.pixel_converged([2.0 * 64] * 3, 64, [(2.0 + d) * 32] * 3, 32, 1.0, 0.05)
    assert bright(0.09) and not bright(0.11)  # above 1, relative to the brightness itself: 3 d / 6
    assert not _core.probes.pixel_converged([0.0] * 3, 1, [0.0] * 3, 1, 1.0, 0.05)  # one sample: no estimate


def test_pixels_next_to_unconverged_ones_keep_sampling():
    converged = np.ones((6, 7), np.uint8)
    converged[2, 3] = 0
    converged[5, 0] = 0
    stops = _core.probes.adaptive_stops(converged)
    expected = np.ones((6, 7), bool)
    expected[1:4, 2:5] = False
    expected[4:6, 0:2] = False
    np.testing.assert_array_equal(stops, expected)


def test_a_flat_image_stops_at_the_first_check(tmp_path):
    desc = _flat_scene(tmp_path)
    plain, _, _ = _render(desc, samples=256)
    image, stats, counts = _render(desc, samples=256, adaptive_sampling=True)
    assert stats["finished"] and stats["pixels_sampling"] == 0
    assert (counts == 80).all() and stats["samples_done"] == stats["samples_total"] == 24 * 16 * 80
    assert stats["passes_done"] < 10
    np.testing.assert_allclose(image, plain, rtol=1e-6)
    # min samples set: the first check follows it
    _, stats, counts = _render(desc, samples=256, adaptive_sampling=True, adaptive_min_samples=40)
    assert (counts == 48).all()


def test_smooth_regions_stop_early_and_the_image_stays_unbiased():
    desc = scene_json.load(f"{SCENES}/cornell.json")
    reference, _, _ = _render(desc, width=32, height=32, samples=2048, seed=7)
    image, stats, counts = _render(desc, width=32, height=32, samples=1024, seed=1, adaptive_sampling=True,
                                   adaptive_threshold=0.02)
    saved = 1 - counts.mean() / 1024
    print(f"samples saved {saved:.2f}, pixels still sampling {stats['pixels_sampling']}")
    assert saved > 0.4 and counts.max() == 1024 and counts.min() < 100
    assert stats["samples_done"] == counts.sum()
    ratio = image[..., :3].mean() / reference[..., :3].mean()
    blocks = lambda a: a[..., :3].reshape(4, 8, 4, 8, 3).mean(axis=(1, 3))
    worst = np.abs(blocks(image) - blocks(reference)).max() / reference[..., :3].mean()
    print(f"mean ratio {ratio:.4f}, worst 8x8 block {worst:.3f} of the mean")
    # (measured: 0.997-0.999 and 0.02-0.05 at 0.02; at 0.05 the image comes out 1.3% dark, adaptive
    # sampling's known bias: a pixel is likelier to stop while it has missed a rare bright path)
    assert abs(ratio - 1) < 0.01 and worst < 0.06


def test_several_devices_take_every_sample_and_say_so():
    desc = scene_json.load(f"{SCENES}/cornell.json")
    settings = native.settings_for(desc, device="cpu", width=16, height=16, samples=96, adaptive_sampling=True,
                                   adaptive_threshold=0.5)
    _, _, per_device, message = _core.probes.render_on_fake_devices(native.build(desc), settings, [1.0, 1.0])
    assert sum(per_device) == 16 * 16 * 96
    assert "adaptive sampling runs on one device" in message
