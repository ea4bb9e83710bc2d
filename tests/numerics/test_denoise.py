"""Denoising the finished render with Intel Open Image Denoise (pyoidn), guided by the albedo and normal
passes: a denoised 16-spp Cornell box is closer to the converged image than the raw 64-spp one, the
noisy render is kept as the Noisy Image pass, alpha is kept, and without pyoidn the render is left as it
is with a warning."""
import sys

import numpy as np
import pytest

from cudapt import native, scene_json
from cudapt.warnings import SceneWarning
from tests.conftest import SCENES

pytest.importorskip("pyoidn", reason="pyoidn (Intel Open Image Denoise) is not installed: pip install pyoidn")


@pytest.fixture(scope="module")
def cornell():
    desc = scene_json.load(f"{SCENES}/cornell.json")
    return desc, native.build(desc)


def render(cornell, **kw):
    desc, scene = cornell
    kw = dict(dict(device="cpu", width=64, height=64, seed=1), **kw)
    return native.render(scene, native.settings_for(desc, **kw))


@pytest.fixture(scope="module")
def reference(cornell):
    return render(cornell, samples=1024, seed=9)[0][..., :3]


def rel_mse(image, reference):
    return float(np.mean((image[..., :3] - reference) ** 2 / (reference ** 2 + 1e-2)))


def test_denoised_16_spp_beats_raw_64_spp(cornell, reference):
    raw16, _ = render(cornell, samples=16)
    raw64, _ = render(cornell, samples=64)
    denoised, stats = render(cornell, samples=16, denoise=True)
    print(f"relMSE raw 16 {rel_mse(raw16, reference):.4f}, raw 64 {rel_mse(raw64, reference):.4f}, "
          f"denoised 16 {rel_mse(denoised, reference):.4f}")
    assert rel_mse(denoised, reference) < 0.5 * rel_mse(raw64, reference)
    # The render as it came out is kept, bit for bit, as Cycles' Noisy Image pass.
    assert list(stats["passes"]) == ["Noisy Image"] and np.array_equal(stats["passes"]["Noisy Image"], raw16)
    assert np.all(np.isfinite(denoised)) and np.all(denoised[..., 3] == 1.0)


@pytest.mark.parametrize("prefilter", ["none", "fast", "accurate"])
@pytest.mark.parametrize("quality", ["high", "fast"])
def test_every_prefilter_and_quality_denoises(cornell, reference, prefilter, quality):
    raw, _ = render(cornell, samples=8)
    denoised, _ = render(cornell, samples=8, denoise=True, denoise_prefilter=prefilter, denoise_quality=quality)
    assert rel_mse(denoised, reference) < 0.25 * rel_mse(raw, reference)


def test_a_transparent_films_alpha_is_kept(cornell):
    raw, _ = render(cornell, samples=8, film_transparent=True)
    denoised, _ = render(cornell, samples=8, film_transparent=True, denoise=True)
    assert np.array_equal(denoised[..., 3], raw[..., 3])


def test_without_pyoidn_the_render_is_left_as_it_is_with_a_warning(cornell, monkeypatch):
    raw, _ = render(cornell, samples=4)
    monkeypatch.setitem(sys.modules, "pyoidn", None)  # import pyoidn now raises ImportError
    with pytest.warns(SceneWarning, match="denoise: Intel Open Image Denoise is not available"):
        image, stats = render(cornell, samples=4, denoise=True)
    assert np.array_equal(image, raw) and stats["passes"] == {}
