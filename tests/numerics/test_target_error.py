"""A target error (beyond Cycles): the render ends once its estimated relMSE is under the target, and the
true relMSE against a converged reference is then within a factor of 1.5 of it (the estimate's own
accuracy on these scenes, tests/numerics/test_error_estimate.py)."""
import numpy as np
import pytest

from cudapt import native, scene_json
from tests.conftest import SCENES


def _true_relmse(image, reference):
    return float(np.mean((image[..., :3] - reference[..., :3]) ** 2 / (reference[..., :3] ** 2 + 0.01)))


@pytest.mark.parametrize("name", ["cornell", "glass"])
def test_render_stops_at_the_target_error(name):
    desc = scene_json.load(f"{SCENES}/{name}.json")
    scene = native.build(desc)
    settings = lambda **kw: native.settings_for(desc, device="cpu", width=48, height=48, **kw)
    reference, _ = native.render(scene, settings(samples=4096, seed=99))
    for target in (0.01, 0.003):
        image, stats = native.render(scene, settings(samples=100000, seed=1, target_error=target))
        spp = stats["samples_done"] / (48 * 48)
        true = _true_relmse(image, reference)
        print(f"{name} target {target}: {spp:.0f} spp, estimate {stats['error_estimate']:.4f}, true {true:.4f}")
        assert stats["finished"] and spp < 100000 and stats["error_estimate"] <= target
        assert target / 1.5 < true < 1.5 * target, true


def test_the_samples_cap_a_target_out_of_reach():
    desc = scene_json.load(f"{SCENES}/cornell.json")
    _, stats = native.render(native.build(desc), native.settings_for(desc, device="cpu", width=16, height=16,
                                                                       samples=32, target_error=1e-9))
    assert stats["finished"] and stats["samples_done"] == 16 * 16 * 32 and stats["error_estimate"] > 1e-9
