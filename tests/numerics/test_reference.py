"""cornell.json against the CIS 565 course's own 5000-spp reference render."""
import os

import numpy as np
from PIL import Image

from cudapt import native, scene_json
from tests.conftest import SCENES


def block_means(image, n=8):
    h = image.shape[0] // n
    return image[:h * n, :h * n].reshape(n, h, n, h, 3).mean(axis=(1, 3))


def test_cornell_matches_the_course_reference(assets):
    ref_path = os.path.join(assets, "references", "cis565", "REFERENCE_cornell.5000samp.png")
    size = 160
    with Image.open(ref_path) as im:
        reference = np.asarray(im.convert("RGB").resize((size, size), Image.BOX), dtype=np.float64) / 255.0
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    image, _ = native.render(native.build(desc), native.settings_for(desc, width=size, height=size, samples=192,
                                                                      device="cpu"))
    # The reference PNG is linear radiance clamped to [0, 1] and truncated to 8 bits: do the same.
    ours = np.floor(np.clip(image[..., :3].astype(np.float64), 0, 1) * 255) / 255
    a, b = block_means(ours), block_means(reference)
    # Its renderer shaded the Specular sphere as diffuse; that changes block means by under 0.02.
    assert np.abs(a - b).max() < 0.025
    assert np.abs(ours.mean(axis=(0, 1)) / reference.mean(axis=(0, 1)) - 1).max() < 0.03
