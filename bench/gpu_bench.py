"""GPU benchmark: per scene and per switch, Msamples/s (pixels x spp / s) and Msegments/s (ray segments
traced, counted in the kernels); with --peer, Mitsuba 3 (cuda_ad_rgb) on its cornell_box() beside cudapt
on scenes/mitsuba_cornell.json, same card, same run. Run through bench/gpu.sh on the GPU machine."""
import argparse
import os
import subprocess
import sys

import numpy as np

from cudapt import _core, native, scene_json

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "scenes")

SWITCHES = {
    "default": {},
    "no compaction": {"stream_compaction": False},
    "compact below half": {"compaction_threshold": 0.5},
    "sort by material": {"sort_by_material": True},
    "sort in 64k windows": {"sort_by_material": True, "sort_window": 65536},
    "no roulette": {"russian_roulette": False},
    "material queues": {"material_queues": True},
    "path refill": {"path_refill": True},
    "generic kernels": {"kernel_specialization": False},
    "independent sampler": {"sampler": "independent"},  # the default before v0.4.3 (now Sobol, as Cycles)
    "no light tree": {"light_tree": False},  # power sampling, the default before v0.4.3
    "one pass, no streaming": {"progressive": False, "tile_size": 4096},  # the film is read back once
}


def run(name, res, spp, repeat=2, **kw):
    desc = scene_json.load(os.path.join(SCENES, name))
    scene = native.build(desc)
    settings = native.settings_for(desc, device="cuda", width=res, height=res, samples=spp, **kw)
    native.render(scene, native.settings_for(desc, device="cuda", width=64, height=64, samples=1))  # warm-up
    best = None
    for _ in range(repeat):
        image, stats = native.render(scene, settings)
        if best is None or stats["elapsed"] < best[1]["elapsed"]:
            best = (image, stats)
    return best


def stages(st):
    return " / ".join(f"{1e3 * st['stage_seconds'][k]:.0f}" for k in
                      ("generate", "intersect", "sort", "queue", "shade", "shadow", "compact", "refill", "accumulate"))


def table(rows):
    print("| scene | res | spp | switch | seconds | Msamples/s | Msegments/s | first update s | "
          "ms: generate / intersect / sort / queue / shade / shadow / compact / refill / accumulate |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peer", action="store_true")
    ap.add_argument("--only", help="one scene file of the table (e.g. mitsuba_cornell.json)")
    ap.add_argument("--switch", action="append", choices=list(SWITCHES),
                    help="only these rows of each scene (repeat the option); default: every switch")
    args = ap.parse_args()
    print("device:", _core.cuda_devices()[0]["name"])
    rows = []
    if args.peer:
        image, st = run("mitsuba_cornell.json", 1024, 256, max_depth=8)
        rows.append(("mitsuba_cornell", 1024, 256, "default", f"{st['elapsed']:.3f}",
                     f"{st['samples_per_second'] / 1e6:.1f}", f"{st['segments_per_second'] / 1e6:.1f}",
                     f"{st['seconds_first_update']:.3f}", stages(st)))
        peer_exr = "/tmp/mitsuba_cornell.exr"
        out = subprocess.run([sys.executable, os.path.join(ROOT, ".deps", "mitsuba_cornell.py"), "--variant",
                              "cuda_ad_rgb", "--res", "1024", "--spp", "256", "--depth", "8", "--exr", peer_exr],
                             capture_output=True, text=True)
        print(out.stdout.strip(), out.stderr.strip()[-2000:])
        table(rows)
        if out.returncode == 0:
            line = out.stdout.strip().splitlines()[-1]
            seconds = float(line.split(": ")[1].split(" s")[0])
            print(f"\ntime ratio cudapt / mitsuba (1024^2, 256 spp, depth 8): {st['elapsed'] / seconds:.3f}; "
                  f"samples/s ratio {seconds / st['elapsed']:.2f}")
            import time
            for _ in range(100):
                if os.path.exists(peer_exr):
                    break
                time.sleep(0.05)
            from cudapt.image_io import read_image
            mi_img = read_image(peer_exr)
            print(f"mean brightness cudapt / mitsuba: {image[..., :3].mean() / mi_img.mean():.4f} (per channel "
                  f"{np.round(image[..., :3].mean(axis=(0, 1)) / mi_img.mean(axis=(0, 1)), 4).tolist()})")
        return
    for name, res, spp in (("mitsuba_cornell.json", 1024, 256), ("cornell.json", 1024, 64), ("mesh.json", 1024, 64),
                           ("glass.json", 1024, 64), ("environment.json", 1024, 64), ("materials.json", 1024, 64),
                           ("nodes.json", 1024, 64)):
        if args.only and name != args.only:
            continue
        for label, switches in SWITCHES.items():
            if args.switch and label not in args.switch:
                continue
            _, st = run(name, res, spp, max_depth=8, **switches)
            rows.append((name, res, spp, label, f"{st['elapsed']:.3f}", f"{st['samples_per_second'] / 1e6:.1f}",
                         f"{st['segments_per_second'] / 1e6:.1f}", f"{st['seconds_first_update']:.3f}",
                         stages(st)))
    table(rows)


if __name__ == "__main__":
    main()
