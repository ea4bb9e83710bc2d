"""Cycles' Caustics switches (Blender comparison: tests/blender/test_cycles_brightness.py): where a
diffuse bounce leads, glossy reflection (reflective) or refraction (refractive) is left out; with both on
nothing changes."""
import numpy as np

from cudapt import native, scene_json
from tests.conftest import SCENES


def _render(seed=5, **kw):
    desc = scene_json.load(f"{SCENES}/environment.json")  # chrome and glass balls on a diffuse floor, a sky
    image, _ = native.render(native.build(desc), native.settings_for(desc, device="cpu", width=48, height=36,
                                                                     samples=64, seed=seed, **kw))
    return image[..., :3]


def test_caustics_off_take_light_away_and_on_changes_nothing():
    default = _render()
    np.testing.assert_array_equal(_render(caustics_reflective=True, caustics_refractive=True), default)
    no_reflective, no_refractive = _render(caustics_reflective=False), _render(caustics_refractive=False)
    neither = _render(caustics_reflective=False, caustics_refractive=False)
    print(default.mean(), no_reflective.mean(), no_refractive.mean(), neither.mean())
    assert no_reflective.mean() < default.mean() and no_refractive.mean() < default.mean()
    assert neither.mean() < min(no_reflective.mean(), no_refractive.mean())
    assert np.all(np.isfinite(neither)) and neither.min() >= 0


def test_filter_glossy_blurs_what_unlikely_paths_see_and_lowers_the_noise():
    """Filter Glossy (Cycles' default 1 in Blender; off by default here): the chrome and glass balls seen
    after the floor's diffuse bounce are blurred, so the picture is less noisy (two seeds' RMS difference)
    and about as bright."""
    rms = lambda a, b: float(np.sqrt(np.mean((a - b) ** 2) / 2))
    sharp = [_render(seed=s) for s in (1, 2)]
    blurred = [_render(seed=s, filter_glossy=1.0) for s in (1, 2)]
    print(rms(*sharp), rms(*blurred), np.mean(sharp), np.mean(blurred))
    assert rms(*blurred) < 0.95 * rms(*sharp)  # measured 0.89x
    assert abs(np.mean(blurred) / np.mean(sharp) - 1) < 0.03
