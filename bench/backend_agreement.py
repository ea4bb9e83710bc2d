"""Where the CUDA and CPU backends' images of one scene differ, pixel by pixel (GPU machine):
  python3 bench/backend_agreement.py [--random-programs N] [SCENE.json ...]
Prints, per scene: mean GPU/CPU, the share of pixels equal within 1e-3, the largest values, and the
mean ratio over pixels below 1e6 (so that a few overflowing pixels do not decide)."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from cudapt import native, scene_json  # noqa: E402


def compare(name, desc, **kw):
    images = {}
    for device in ("cuda", "cpu"):
        image, _ = native.render(native.build(desc), native.settings_for(desc, device=device, **kw))
        images[device] = image[..., :3].astype(np.float64)
    g, c = images["cuda"], images["cpu"]
    close = np.isclose(g, c, rtol=1e-3, atol=1e-4).all(axis=-1)
    tame = (np.abs(g) < 1e6).all(axis=-1) & (np.abs(c) < 1e6).all(axis=-1)
    print(f"| {name} | {g.mean() / c.mean():.4f} | {close.mean():.4f} | {g.max():.3g} | {c.max():.3g} | "
          f"{(~tame).sum()} | {g[tame].mean() / c[tame].mean():.4f} |")
    worst = np.unravel_index(np.argmax(np.abs(g - c).max(axis=-1) * tame), close.shape)
    print(f"|  worst tame pixel {worst}: gpu {g[worst]} cpu {c[worst]} |")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--random-programs", type=int, default=0)
    parser.add_argument("scenes", nargs="*")
    args = parser.parse_args()
    print("| scene | mean GPU/CPU | pixels equal | GPU max | CPU max | pixels >= 1e6 | mean ratio below 1e6 |")
    print("|---|---|---|---|---|---|---|")
    kw = dict(width=64, height=64, samples=256, max_depth=8)
    if args.random_programs:
        from tests.core.test_shader_program import random_program_scene
        for seed in range(args.random_programs):
            compare(f"random programs {seed}", random_program_scene(seed), seed=seed, **kw)
            compare(f"bounded random programs {seed}", random_program_scene(seed, bounded=True), seed=seed, **kw)
    for path in args.scenes:
        compare(os.path.basename(path), scene_json.load(path), seed=7, **kw)


if __name__ == "__main__":
    main()
