"""Cycles' Caustics switches (Blender comparison: tests/blender/test_cycles_brightness.py): where a
diffuse bounce leads, glossy reflection (reflective) or refraction (refractive) is left out; with both on
nothing changes."""
import numpy as np

from cudapt import native, scene_json
from tests.conftest import SCENES


def _render(**kw):
    desc = scene_json.load(f"{SCENES}/environment.json")  # chrome and glass balls on a diffuse floor, a sky
    image, _ = native.render(native.build(desc), native.settings_for(desc, device="cpu", width=48, height=36,
                                                                     samples=64, seed=5, **kw))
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
