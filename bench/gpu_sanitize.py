"""Renders every scene in scenes/ small on the CUDA backend (both switches of compaction and sorting), for
compute-sanitizer's memcheck and racecheck (bench/gpu.sh sanitizer): any device error fails the run."""
import glob
import os

from cudapt import native, scene_json

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

for path in sorted(glob.glob(os.path.join(ROOT, "scenes", "*.json"))):
    desc = scene_json.load(path)
    for extra in ({}, {"sort_by_material": True, "compaction_threshold": 1.0}):
        image, stats = native.render(native.build(desc), native.settings_for(desc, device="cuda", width=16, height=16,
                                                                              samples=2, **extra))
        print(f"{os.path.basename(path)} {extra or 'defaults'}: {stats['device']}, mean {image[..., :3].mean():.4f}")
