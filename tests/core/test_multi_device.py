"""One render over several devices: the split hands tiles out as devices ask (a faster device takes
more), each device keeps its own film, and the films combine into the one-device image. Runs here on
stand-in devices (one CPU thread each, slowed down by a factor); tests/gpu runs it on a real card."""
import os

import numpy as np
import pytest

from cudapt import _core, native, scene_json
from cudapt.settings import make_settings
from tests.conftest import SCENES


def scene_and_settings(**kw):
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    settings = native.settings_for(desc, device="cpu", width=64, height=64, samples=8, tile_size=8, seed=3, **kw)
    return native.build(desc), settings


@pytest.mark.parametrize("progressive", [False, True])
def test_fake_devices_give_the_one_device_image(progressive):
    scene, settings = scene_and_settings(progressive=progressive, threads=1)
    single, _ = native.render(scene, settings)
    image, name, per_device, _ = _core.probes.render_on_fake_devices(scene, settings, [1.0, 4.0])
    assert name == "fake:0+fake:1"
    assert sum(per_device) == 64 * 64 * 8
    if progressive:
        # Passes hand the tiles out anew: a pixel's samples may come from both devices, summed.
        np.testing.assert_allclose(image, single, rtol=1e-6, atol=1e-7)
    else:
        # Each tile from one device, in sample order: the same sums, bit for bit.
        np.testing.assert_array_equal(image, single)


def test_the_faster_device_takes_more_of_the_work():
    scene, settings = scene_and_settings(progressive=False)
    _, _, (fast, slow), _ = _core.probes.render_on_fake_devices(scene, settings, [1.0, 6.0])
    assert fast > 2 * slow > 0, (fast, slow)
    # Equal devices share it about evenly.
    _, _, (a, b), _ = _core.probes.render_on_fake_devices(scene, settings, [1.0, 1.0])
    assert min(a, b) > 0.2 * (a + b), (a, b)


def test_device_lists_parse_and_round_trip():
    for spec in ("cuda:0,2", "cuda:1", "cuda:0,0", "cuda", "cpu", "auto"):
        assert make_settings(device=spec).device == spec
    for bad in ("cuda:", "cuda:x", "cuda:0,,1", "gpu", "cuda:-1", "cuda:" + ",".join(["0"] * 17)):
        with pytest.raises(_core.SceneError, match="device"):
            make_settings(device=bad)


@pytest.mark.skipif(_core.cuda_status()[0], reason="a CUDA device exists here; tests/gpu covers device lists")
def test_a_device_list_without_cuda_is_a_device_error():
    scene, settings = scene_and_settings()
    settings.device = "cuda:0,1"
    with pytest.raises(_core.DeviceError, match="device cuda"):
        native.render(scene, settings)
