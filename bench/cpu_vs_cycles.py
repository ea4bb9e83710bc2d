"""Equal-error time of cudapt's CPU backend against Cycles' CPU renderer, through bpy, on the same .blend
scenes (scenes/blender_scenes.py), adaptive sampling and denoising off on both, every other setting
Blender's default (both follow scene.cycles: bounces, clamping, Filter Glossy).

  python3 bench/cpu_vs_cycles.py [--res 160] [--spp 64] [--scenes cornell lamp_room ...] [--set embree=off ...]

Cycles renders each scene twice at --spp samples with two seeds; half the mean squared difference of
the two is the error of one render (no converged reference needed: both renderers are unbiased), taken
relative as relMSE = mean(var / (r^2 + 0.01)) with r the mean of the renders. cudapt then renders pairs
at doubling or halving sample counts until its error brackets Cycles'; its time at Cycles' error is
interpolated between the two (log time against log error: Sobol points converge faster than 1/N, so
error times time is not a constant). Times are wall seconds of bpy.ops.render.render, sync and BVH
included, as an F12 render pays them. The ratio of the two times is cudapt's equal-error time over
Cycles' (below 1: cudapt gets there first); the mean-brightness ratio checks both render the same image.
"""
import argparse
import functools
import os
import sys
import tempfile
import time

import bpy
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scenes"))
import blender_scenes  # noqa: E402
from errors import seed_pair_rel_mse  # noqa: E402

SCENES = {
    "cornell": blender_scenes.cornell_box,
    "glass_mirror": blender_scenes.emitter_glass_mirror,
    "depth_of_field": blender_scenes.depth_of_field,
    "hdri": functools.partial(blender_scenes.hdri_lit, os.path.join(ROOT, "scenes", "sky.exr")),
    "lamp_room": blender_scenes.lamp_room,
    "million_triangles": blender_scenes.million_triangles,
}


def render(scene, engine: str, seed: int, samples: int, path: str):
    """One F12 render: (linear RGB image, wall seconds of bpy.ops.render.render)."""
    from cudapt.image_io import read_image
    scene.render.engine = engine
    if engine == "CYCLES":
        scene.cycles.samples, scene.cycles.seed = samples, seed
    else:
        scene.cudapt.samples, scene.cudapt.seed = samples, seed
    scene.render.filepath = path
    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    seconds = time.perf_counter() - t0
    return read_image(path)[..., :3].astype(np.float64), seconds


def error_and_time(scene, engine: str, samples: int, workdir: str):
    """Two renders (seeds 1 and 2): (their images, mean wall seconds)."""
    runs = [render(scene, engine, seed, samples, os.path.join(workdir, f"{engine}_{samples}_{seed}.exr"))
            for seed in (1, 2)]
    return [image for image, _ in runs], float(np.mean([t for _, t in runs]))


def measure(name: str, build, res: int, samples: int, workdir: str, sampler: str | None, switches: dict,
            max_renders: int = 12) -> dict:
    scene = build()
    if sampler:
        scene.cudapt.sampler = sampler
    for key, value in switches.items():
        setattr(scene.cudapt, key, value)
    scene.render.resolution_x, scene.render.resolution_y = res, res * 3 // 4
    scene.render.image_settings.file_format, scene.render.image_settings.color_depth = "OPEN_EXR", "32"
    scene.cycles.device = "CPU"
    scene.cycles.use_denoising = scene.cycles.use_adaptive_sampling = False
    scene.cudapt.device = "CPU"
    cycles_pair, cycles_seconds = error_and_time(scene, "CYCLES", samples, workdir)
    reference = np.mean(cycles_pair, axis=0)
    target = seed_pair_rel_mse(*cycles_pair, reference)

    def cudapt_at(count: int):
        """(samples, relMSE, seconds, mean) of a pair of cudapt renders."""
        pair, seconds = error_and_time(scene, "CUDAPT", count, workdir)
        return count, seed_pair_rel_mse(*pair, reference), seconds, float(np.mean(pair))

    # Doubling the count while the error is above Cycles', halving it while below, until it crosses.
    tried = [cudapt_at(samples)]
    rising = tried[0][1] > target
    while (tried[-1][1] > target) == rising and len(tried) < max_renders:
        count = tried[-1][0] * 2 if rising else tried[-1][0] // 2
        if count < 1:
            break
        tried.append(cudapt_at(count))
    if (tried[-1][1] > target) != rising:  # the last two bracket Cycles' error
        (_, e0, t0, _), (_, e1, t1, _) = tried[-2], tried[-1]
        f = (np.log(target) - np.log(e0)) / (np.log(e1) - np.log(e0))
        seconds_at_target = float(np.exp(np.log(t0) + f * (np.log(t1) - np.log(t0))))
    else:  # at 1 spp still below Cycles' error (its time an upper bound), or never reached it
        seconds_at_target = float("nan") if rising else tried[-1][2]
    largest = max(tried, key=lambda t: t[0])
    return {"scene": name, "samples": samples, "cycles_seconds": cycles_seconds, "cycles_rel_mse": target,
            "cudapt": tried, "cudapt_seconds": seconds_at_target, "ratio": seconds_at_target / cycles_seconds,
            "brightness": largest[3] / float(np.mean(reference))}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--res", type=int, default=160, help="image width (height: 3/4 of it)")
    parser.add_argument("--spp", type=int, default=64, help="samples per pixel of every render")
    parser.add_argument("--sampler", choices=["independent", "sobol"], help="cudapt's (default: its default)")
    parser.add_argument("--scenes", nargs="*", default=list(SCENES), choices=list(SCENES))
    parser.add_argument("--set", nargs="*", default=[], metavar="SETTING=on|off",
                        help="cudapt switches to set on every scene (e.g. embree=off)")
    args = parser.parse_args()
    switches = {}
    for item in args.set:
        key, _, value = item.partition("=")
        if value not in ("on", "off"):
            parser.error(f"--set {item}: the value must be on or off")
        switches[key] = value == "on"
    import cudapt
    cudapt.register()
    rows = []
    with tempfile.TemporaryDirectory() as workdir:
        for name in args.scenes:
            r = measure(name, SCENES[name], args.res, args.spp, workdir, args.sampler, switches)
            rows.append(r)
            tried = ", ".join(f"{n} spp {e:.4g} in {t:.2f} s" for n, e, t, _ in r["cudapt"])
            print(f"{name}: Cycles {r['samples']} spp relMSE {r['cycles_rel_mse']:.4g} in {r['cycles_seconds']:.2f} s; "
                  f"cudapt {tried}", flush=True)
    cudapt.unregister()
    print(f"\n{args.res}x{args.res * 3 // 4}, Cycles at {args.spp} spp, 2 renders each (seeds 1, 2), "
          f"{os.cpu_count()} cores, cudapt sampler {args.sampler or 'default'}, switches {switches or 'default'}\n")
    print("| scene | Cycles relMSE | Cycles s | cudapt s at that relMSE | equal-error time cudapt/Cycles | brightness cudapt/Cycles |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['scene']} | {r['cycles_rel_mse']:.4g} | {r['cycles_seconds']:.2f} | {r['cudapt_seconds']:.2f} | "
              f"{r['ratio']:.2f} | {r['brightness']:.3f} |")


if __name__ == "__main__":
    main()
